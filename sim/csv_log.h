// CSV log writer: a header row, then one row of doubles per call. Numbers are
// written in the shortest form that reads back to the same double
// (std::to_chars), so logs are exact and byte-for-byte deterministic.
#ifndef FATHOM_SIM_CSV_LOG_H_
#define FATHOM_SIM_CSV_LOG_H_

#include <cstdio>
#include <string>
#include <vector>

namespace fathom {

class CsvLog {
 public:
  CsvLog() = default;
  ~CsvLog() { Close(); }
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;

  // Throws InputError when the file cannot be created.
  void Open(const std::string& path, const std::vector<std::string>& columns);
  void Row(const double* values, size_t n);
  void Flush();
  void Close();
  bool is_open() const { return f_ != nullptr; }
  size_t columns() const { return columns_; }

 private:
  std::FILE* f_ = nullptr;
  size_t columns_ = 0;
  std::string path_;
  std::string line_;
};

// Appends the shortest round-trip text of v.
void AppendDouble(std::string* out, double v);

}  // namespace fathom

#endif  // FATHOM_SIM_CSV_LOG_H_
