#include "sim/csv_log.h"

#include <cerrno>
#include <charconv>
#include <cstring>

#include "sim/error.h"

namespace fathom {

void AppendDouble(std::string* out, double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, r.ptr);
}

void CsvLog::Open(const std::string& path, const std::vector<std::string>& columns) {
  Close();
  f_ = std::fopen(path.c_str(), "wb");
  if (!f_) throw InputError(path + ": cannot create log file: " + std::strerror(errno));
  path_ = path;
  columns_ = columns.size();
  std::string header;
  for (size_t i = 0; i < columns.size(); ++i) header += (i ? "," : "") + columns[i];
  header += '\n';
  std::fwrite(header.data(), 1, header.size(), f_);
}

void CsvLog::Row(const double* values, size_t n) {
  if (!f_) return;
  line_.clear();
  for (size_t i = 0; i < n; ++i) {
    if (i) line_ += ',';
    AppendDouble(&line_, values[i]);
  }
  line_ += '\n';
  std::fwrite(line_.data(), 1, line_.size(), f_);
}

void CsvLog::Flush() {
  if (f_) std::fflush(f_);
}

void CsvLog::Close() {
  if (f_) std::fclose(f_);
  f_ = nullptr;
}

}  // namespace fathom
