// CSV log writer: a header row, then one row of doubles per call. Numbers are
// written in the shortest form that reads back to the same double
// (std::to_chars), so logs are exact and
// byte-for-byte deterministic. A column whose value is the same as in the
// last row reuses its text.
//
// The file only ever holds whole rows: rows collect in a buffer that goes to
// the file with write(2) when it passes 64 KiB, at least once a second of wall
// time, and on Flush/Close, so a process killed at any moment (SIGKILL, a
// crash) leaves a valid CSV up to its last complete row and loses at most the
// last second. Every write is checked: a failed or short write (a full disk)
// cuts the file back to its last whole row and throws OutputError naming the
// file and the OS error; the log then refuses further rows.
//
// EmergencyFlushAll() is for the crash handler (app/run_guard.h): it writes
// every open log's complete buffered rows with write(2) only (no allocation,
// no locks), so it may run in a signal handler when the crash happened outside
// the log's own code.
#ifndef FATHOM_SIM_CSV_LOG_H_
#define FATHOM_SIM_CSV_LOG_H_

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace fathom {

class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog();
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Throws InputError when the file cannot be created, OutputError when its
  // header cannot be written.
  void Open(const std::string& path, const std::vector<std::string>& columns);
  // Throws OutputError when a flush it triggers fails.
  void Row(const double* values, size_t n);
  // Writes the buffered rows. Throws OutputError.
  void Flush();
  // Flush, then close. Throws OutputError.
  void Close();
  bool is_open() const { return fd_ >= 0; }
  size_t columns() const { return columns_; }
  const std::string& path() const { return path_; }

  // Writes the complete rows every open log holds in its buffer. Async-signal-safe.
  static void EmergencyFlushAll();

  static constexpr size_t kBufferBytes = 64 * 1024;
  static constexpr std::chrono::milliseconds kFlushInterval{1000};

 private:
  void WriteBuffer();  // throws OutputError
  void Link();
  void Unlink();

  int fd_ = -1;
  bool failed_ = false;
  size_t columns_ = 0;
  uint64_t written_ = 0;          // bytes in the file: whole rows only
  std::string path_;
  std::string buf_;               // whole rows not yet written
  // Each column's last value and its text (the shortest round-trip form is
  // at most 24 characters).
  struct Cell {
    uint64_t bits = 0;
    unsigned char len = 0;  // 0: none yet
    char text[31];
  };
  std::vector<Cell> cells_;
  std::chrono::steady_clock::time_point last_flush_{};
  CsvLog* prev_ = nullptr;        // the open logs, for EmergencyFlushAll
  CsvLog* next_ = nullptr;
};

// Appends the shortest round-trip text of v.
void AppendDouble(std::string* out, double v);

}  // namespace fathom

#endif  // FATHOM_SIM_CSV_LOG_H_
