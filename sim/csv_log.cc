#include "sim/csv_log.h"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>

#include "sim/error.h"

namespace fathom {
namespace {

// The open logs. Changed only by the thread that opens and closes logs; read
// by EmergencyFlushAll.
std::atomic<CsvLog*> g_open_logs{nullptr};

}  // namespace

void AppendDouble(std::string* out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

CsvLog::~CsvLog() {
  try {
    Close();
  } catch (const OutputError&) {
    // Reported by the explicit Flush/Close of a run; a destructor cannot.
  }
}

void CsvLog::Link() {
  next_ = g_open_logs.load(std::memory_order_relaxed);
  prev_ = nullptr;
  if (next_) next_->prev_ = this;
  g_open_logs.store(this, std::memory_order_release);
}

void CsvLog::Unlink() {
  if (prev_) prev_->next_ = next_;
  else g_open_logs.store(next_, std::memory_order_release);
  if (next_) next_->prev_ = prev_;
  prev_ = next_ = nullptr;
}

void CsvLog::Open(const std::string& path, const std::vector<std::string>& columns) {
  Close();
  fd_ = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd_ < 0) throw InputError(path + ": cannot create log file: " + std::strerror(errno));
  path_ = path;
  columns_ = columns.size();
  failed_ = false;
  written_ = 0;
  buf_.clear();
  buf_.reserve(kBufferBytes + 4096);
  cells_.assign(columns.size(), Cell{});
  for (size_t i = 0; i < columns.size(); ++i) {
    if (i) buf_ += ',';
    buf_ += columns[i];
  }
  buf_ += '\n';
  Link();
  WriteBuffer();
}

void CsvLog::Row(const double* values, size_t n) {
  if (fd_ < 0 || failed_) return;
  const size_t cached = std::min(n, cells_.size());
  for (size_t i = 0; i < n; ++i) {
    if (i) buf_ += ',';
    if (i >= cached) {
      AppendDouble(&buf_, values[i]);
      continue;
    }
    // A column whose value did not change since the last row (a signal held
    // between updates at a lower rate) reuses its text.
    Cell& c = cells_[i];
    uint64_t bits;
    std::memcpy(&bits, values + i, sizeof bits);
    if (c.len == 0 || c.bits != bits) {
      const auto r = std::to_chars(c.text, c.text + sizeof c.text, values[i]);
      c.len = static_cast<unsigned char>(r.ptr - c.text);
      c.bits = bits;
    }
    buf_.append(c.text, c.len);
  }
  buf_ += '\n';
  if (buf_.size() >= kBufferBytes || std::chrono::steady_clock::now() - last_flush_ >= kFlushInterval) WriteBuffer();
}

void CsvLog::WriteBuffer() {
  last_flush_ = std::chrono::steady_clock::now();
  size_t done = 0;
  while (done < buf_.size()) {
    const ssize_t w = ::write(fd_, buf_.data() + done, buf_.size() - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    const int err = w < 0 ? errno : ENOSPC;  // write(2) returning 0 for a regular file: no room
    failed_ = true;
    // Cut back to the last whole row, so the file stays a valid CSV.
    if (::ftruncate(fd_, static_cast<off_t>(written_)) == 0) ::lseek(fd_, static_cast<off_t>(written_), SEEK_SET);
    buf_.clear();
    throw OutputError(path_ + ": cannot write the log: " + std::strerror(err) + " (the file keeps its first " +
                      std::to_string(written_) + " bytes, whole rows only)");
  }
  written_ += done;
  buf_.clear();
}

void CsvLog::Flush() {
  if (fd_ >= 0 && !failed_ && !buf_.empty()) WriteBuffer();
}

void CsvLog::Close() {
  if (fd_ < 0) return;
  std::string error;
  try {
    Flush();
  } catch (const OutputError& e) {
    error = e.what();
  }
  Unlink();
  const int rc = ::close(fd_);
  const int err = errno;
  fd_ = -1;
  buf_.clear();
  if (!error.empty()) throw OutputError(error);
  if (rc != 0 && err != EINTR) throw OutputError(path_ + ": cannot write the log: " + std::strerror(err));
}

void CsvLog::EmergencyFlushAll() {
  for (CsvLog* l = g_open_logs.load(std::memory_order_acquire); l; l = l->next_) {
    if (l->fd_ < 0 || l->failed_) continue;
    const char* p = l->buf_.data();
    size_t left = l->buf_.size();
    while (left > 0) {
      const ssize_t w = ::write(l->fd_, p, left);
      if (w < 0 && errno == EINTR) continue;
      if (w <= 0) {
        ::ftruncate(l->fd_, static_cast<off_t>(l->written_));
        break;
      }
      p += w;
      left -= static_cast<size_t>(w);
      l->written_ += static_cast<uint64_t>(w);
    }
    l->buf_.clear();  // no allocation: keeps capacity
  }
}

}  // namespace fathom
