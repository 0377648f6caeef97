// A fathom CSV log read back for assertions: column names and rows of doubles.
#ifndef FATHOM_TESTS_SUPPORT_LOG_TABLE_H_
#define FATHOM_TESTS_SUPPORT_LOG_TABLE_H_

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fathom::testing {

struct LogTable {
  std::vector<std::string> names;
  std::vector<std::vector<double>> rows;
  int Index(const std::string& n) const {
    for (size_t i = 0; i < names.size(); ++i)
      if (names[i] == n) return static_cast<int>(i);
    return -1;
  }
  bool Has(const std::string& n) const { return Index(n) >= 0; }
  // The column `n` for rows with from <= t < to (t is column 0).
  std::vector<double> Col(const std::string& n, double from = -1e300, double to = 1e300) const {
    const int i = Index(n);
    EXPECT_GE(i, 0) << "no log column " << n;
    std::vector<double> out;
    if (i < 0) return out;
    for (const auto& r : rows)
      if (r[0] >= from - 1e-9 && r[0] < to - 1e-9) out.push_back(r[i]);
    return out;
  }
};

inline LogTable ReadLogCsv(const std::string& path) {
  LogTable log;
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) return log;
  std::stringstream h(line);
  for (std::string c; std::getline(h, c, ',');) log.names.push_back(c);
  while (std::getline(in, line)) {
    std::vector<double> row;
    std::stringstream s(line);
    for (std::string c; std::getline(s, c, ',');) row.push_back(std::strtod(c.c_str(), nullptr));
    log.rows.push_back(row);
  }
  return log;
}

inline double MaxAbs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::fabs(x));
  return m;
}

}  // namespace fathom::testing

#endif  // FATHOM_TESTS_SUPPORT_LOG_TABLE_H_
