// CSV as the sweep writes and reads it (plan.csv, results.csv): RFC 4180,
// comma-separated, a field quoted with "..." (and " doubled) when it holds a
// comma, a quote, a line break or leading/trailing blanks; rows end in "\n".
#ifndef FATHOM_SWEEP_CSV_TABLE_H_
#define FATHOM_SWEEP_CSV_TABLE_H_

#include <string>
#include <vector>

namespace fathom::sweep {

struct CsvTable {
  std::vector<std::string> header;
  std::vector<std::vector<std::string>> rows;
  // Index of a header column, -1 if absent.
  int Column(const std::string& name) const;
};

std::string CsvRow(const std::vector<std::string>& fields);
std::string CsvText(const CsvTable& t);
// Throws InputError naming `path` and the line on a malformed table (an open
// quote, a row with another number of fields than the header).
CsvTable ParseCsv(const std::string& text, const std::string& path);
CsvTable ReadCsv(const std::string& path);

// The shortest text that reads back to the same double (as the logs write numbers).
std::string FormatDouble(double v);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_CSV_TABLE_H_
