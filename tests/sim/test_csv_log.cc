// Tests of sim/csv_log.h: the header row, data rows, shortest round-trip
// numbers (bit-exact read-back), flush and the cannot-create error.
#include "sim/csv_log.h"

#include <sys/resource.h>
#include <unistd.h>

#include <charconv>
#include <chrono>
#include <csignal>
#include <thread>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/atomic_file.h"
#include "sim/error.h"
#include "support/expect_error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> SplitLines(const std::string& text) {
  std::vector<std::string> lines;
  std::string line;
  std::istringstream in(text);
  while (std::getline(in, line)) lines.push_back(line);
  return lines;
}

std::vector<std::string> SplitCells(const std::string& line) {
  std::vector<std::string> cells;
  size_t start = 0;
  while (true) {
    const size_t c = line.find(',', start);
    cells.push_back(line.substr(start, c == std::string::npos ? std::string::npos : c - start));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return cells;
}

uint64_t Bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

double ParseExact(const std::string& s) {
  double v = std::nan("");
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_EQ(r.ec, std::errc()) << "'" << s << "' does not parse";
  EXPECT_EQ(r.ptr, s.data() + s.size()) << "'" << s << "' has trailing characters";
  return v;
}

// Significant decimal digits of a number's text ("1.25e-3" -> 3, "100" -> 1).
int SignificantDigits(const std::string& s) {
  std::string mant = s.substr(0, s.find_first_of("eE"));
  std::string digits;
  for (char c : mant)
    if (c >= '0' && c <= '9') digits += c;
  const size_t first = digits.find_first_not_of('0');
  if (first == std::string::npos) return 1;
  digits = digits.substr(first);
  digits = digits.substr(0, digits.find_last_not_of('0') + 1);
  return static_cast<int>(digits.size());
}

// The fewest significant digits (%.Ng) that read back to v.
int ShortestDigits(double v) {
  for (int p = 1; p <= 17; ++p) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.*g", p, v);
    if (Bits(std::strtod(buf, nullptr)) == Bits(v)) return p;
  }
  return 17;
}

TEST(CsvLog, WritesTheHeaderRow) {
  const std::string path = testing::TempDir() + "/log.csv";
  CsvLog log;
  EXPECT_FALSE(log.is_open());
  log.Open(path, {"t", "x", "tau_X", "my_plugin.value"});
  EXPECT_TRUE(log.is_open());
  EXPECT_EQ(log.columns(), 4u);
  log.Close();
  EXPECT_FALSE(log.is_open());
  EXPECT_EQ(ReadFile(path), "t,x,tau_X,my_plugin.value\n");
}

TEST(CsvLog, WritesRowsInOrder) {
  const std::string path = testing::TempDir() + "/log.csv";
  {
    CsvLog log;
    log.Open(path, {"t", "a", "b"});
    const double r0[] = {0.0, 1.5, -2.0};
    const double r1[] = {0.05, 0.1, 1e-7};
    const double r2[] = {0.1, 123456789.0, -0.0};
    log.Row(r0, 3);
    log.Row(r1, 3);
    log.Row(r2, 3);
  }  // the destructor closes
  EXPECT_EQ(ReadFile(path), "t,a,b\n0,1.5,-2\n0.05,0.1,1e-07\n0.1,123456789,-0\n");
}

TEST(CsvLog, ShortestFormOfKnownNumbers) {
  const std::vector<std::pair<double, std::string>> cases = {
      {0.1, "0.1"},       {1e300, "1e+300"},  {-0.0, "-0"}, {0.0, "0"},
      {1.0 / 3.0, "0.3333333333333333"}, {100.0, "100"}, {2.5e-5, "2.5e-05"},
      {std::numeric_limits<double>::denorm_min(), "5e-324"},
      {std::numeric_limits<double>::max(), "1.7976931348623157e+308"}};
  for (const auto& [v, text] : cases) {
    std::string s;
    AppendDouble(&s, v);
    EXPECT_EQ(s, text);
  }
}

TEST(CsvLog, NumbersReadBackBitExact) {
  // Random bit patterns cover every exponent, subnormals included.
  std::mt19937_64 gen(7);
  std::vector<double> values = {0.0,
                                -0.0,
                                1e300,
                                -1e300,
                                0.1,
                                1.0 / 3.0,
                                std::numeric_limits<double>::denorm_min(),
                                -std::numeric_limits<double>::denorm_min(),
                                std::numeric_limits<double>::min(),
                                std::nextafter(std::numeric_limits<double>::min(), 0.0),  // largest subnormal
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::epsilon(),
                                9007199254740993.0};
  int subnormals = 0;
  while (values.size() < 20000) {
    const uint64_t b = gen();
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (!std::isfinite(v)) continue;
    subnormals += std::fpclassify(v) == FP_SUBNORMAL;
    values.push_back(v);
  }
  // Make sure subnormals are exercised beyond the handful above.
  std::uniform_int_distribution<uint64_t> mant(1, (uint64_t{1} << 52) - 1);
  for (int i = 0; i < 1000; ++i) {
    uint64_t b = mant(gen) | (i % 2 ? uint64_t{1} << 63 : 0);
    double v;
    std::memcpy(&v, &b, sizeof v);
    ASSERT_EQ(std::fpclassify(v), FP_SUBNORMAL);
    values.push_back(v);
    ++subnormals;
  }
  ASSERT_GE(subnormals, 1000);

  const size_t kCols = 5;
  while (values.size() % kCols) values.push_back(1.0);
  const std::string path = testing::TempDir() + "/bits.csv";
  {
    CsvLog log;
    log.Open(path, {"a", "b", "c", "d", "e"});
    for (size_t i = 0; i < values.size(); i += kCols) log.Row(&values[i], kCols);
  }
  const std::vector<std::string> lines = SplitLines(ReadFile(path));
  ASSERT_EQ(lines.size(), 1 + values.size() / kCols);
  EXPECT_EQ(lines[0], "a,b,c,d,e");
  size_t k = 0, longer_than_needed = 0;
  for (size_t r = 1; r < lines.size(); ++r) {
    const std::vector<std::string> cells = SplitCells(lines[r]);
    ASSERT_EQ(cells.size(), kCols) << lines[r];
    for (const std::string& cell : cells) {
      const double v = values[k++];
      EXPECT_EQ(Bits(ParseExact(cell)), Bits(v)) << cell;
      // Shortest: in scientific form no more significant digits than the
      // fewest that round-trip; and never longer than that scientific text
      // (to_chars may pick the fixed form when it has fewer characters).
      const int need = ShortestDigits(v);
      char sci[64];
      std::snprintf(sci, sizeof sci, "%.*e", need - 1, v);
      const bool scientific = cell.find('e') != std::string::npos;
      if ((scientific && SignificantDigits(cell) > need) || cell.size() > std::strlen(sci)) {
        ++longer_than_needed;
        ADD_FAILURE() << cell << " is longer than needed: " << sci;
      }
    }
  }
  EXPECT_EQ(k, values.size());
  EXPECT_EQ(longer_than_needed, 0u);
}

TEST(CsvLog, FlushMakesRowsVisibleBeforeClose) {
  const std::string path = testing::TempDir() + "/flush.csv";
  CsvLog log;
  log.Open(path, {"t", "x"});
  const double row[] = {0.25, 42.0};
  log.Row(row, 2);
  log.Flush();
  EXPECT_TRUE(log.is_open());
  EXPECT_EQ(ReadFile(path), "t,x\n0.25,42\n");
  const double row2[] = {0.5, -1.0};
  log.Row(row2, 2);
  log.Flush();
  EXPECT_EQ(ReadFile(path), "t,x\n0.25,42\n0.5,-1\n");
  log.Close();
  // After close, rows are ignored and flushing is harmless.
  log.Row(row, 2);
  log.Flush();
  EXPECT_EQ(ReadFile(path), "t,x\n0.25,42\n0.5,-1\n");
}

TEST(CsvLog, ReopenTruncates) {
  const std::string path = testing::TempDir() + "/re.csv";
  CsvLog log;
  log.Open(path, {"a"});
  const double one = 1.0;
  log.Row(&one, 1);
  log.Open(path, {"b", "c"});  // closes the first file, starts over
  EXPECT_EQ(log.columns(), 2u);
  log.Close();
  EXPECT_EQ(ReadFile(path), "b,c\n");
}

TEST(CsvLog, CannotCreateNamesThePath) {
  const std::string path = testing::TempDir() + "/no_such_folder/log.csv";
  CsvLog log;
  try {
    log.Open(path, {"t"});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(path), std::string::npos) << msg;
    EXPECT_NE(msg.find("cannot create log file"), std::string::npos) << msg;
    EXPECT_NE(msg.find("No such file or directory"), std::string::npos) << msg;
  }
  EXPECT_FALSE(log.is_open());
}

// Files may grow to `bytes` only while it lives: a write past the limit fails
// with EFBIG (SIGXFSZ ignored), as a full disk fails with ENOSPC.
class FileSizeLimit {
 public:
  explicit FileSizeLimit(rlim_t bytes) {
    getrlimit(RLIMIT_FSIZE, &old_);
    old_handler_ = std::signal(SIGXFSZ, SIG_IGN);
    rlimit r{bytes, old_.rlim_max};
    ok_ = setrlimit(RLIMIT_FSIZE, &r) == 0;
  }
  ~FileSizeLimit() {
    setrlimit(RLIMIT_FSIZE, &old_);
    std::signal(SIGXFSZ, old_handler_);
  }
  bool ok() const { return ok_; }

 private:
  rlimit old_{};
  void (*old_handler_)(int) = nullptr;
  bool ok_ = false;
};

TEST(CsvLog, AFailedWriteIsAnOutputErrorAndTheFileKeepsWholeRows) {
  const std::string path = testing::TempDir() + "/full.csv";
  CsvLog log;
  std::string error;
  {
    FileSizeLimit limit(100000);
    ASSERT_TRUE(limit.ok());
    log.Open(path, {"t", "x", "y"});
    const double row[3] = {0.1, 1.0 / 3.0, -2.0 / 7.0};
    try {
      for (int i = 0; i < 100000; ++i) log.Row(row, 3);  // ~5 MB, far past the limit
      log.Flush();
    } catch (const OutputError& e) {
      error = e.what();
    }
    log.Row(row, 3);  // refused quietly after the failure: no second error, nothing appended
    log.Flush();
  }
  EXPECT_NE(error.find(path + ": cannot write the log: File too large"), std::string::npos) << error;
  const std::string text = ReadFile(path);
  ASSERT_FALSE(text.empty());
  EXPECT_LE(text.size(), 100000u);
  EXPECT_EQ(text.back(), '\n');
  const std::vector<std::string> lines = SplitLines(text);
  EXPECT_GT(lines.size(), 100u);
  EXPECT_EQ(lines[0], "t,x,y");
  for (size_t i = 1; i < lines.size(); ++i) ASSERT_EQ(lines[i], lines[1]) << "line " << i + 1;
  EXPECT_NE(error.find("first " + std::to_string(text.size()) + " bytes"), std::string::npos) << error;
}

TEST(CsvLog, RowsReachTheFileWithinTheFlushIntervalWithoutAFlush) {
  // What a SIGKILL or a crash can lose: at most the rows of the last interval.
  const std::string path = testing::TempDir() + "/interval.csv";
  CsvLog log;
  log.Open(path, {"t"});
  const double v = 1.0;
  log.Row(&v, 1);
  EXPECT_EQ(ReadFile(path), "t\n");  // buffered
  std::this_thread::sleep_for(CsvLog::kFlushInterval + std::chrono::milliseconds(50));
  log.Row(&v, 1);
  EXPECT_EQ(ReadFile(path), "t\n1\n1\n");
}

TEST(CsvLog, EmergencyFlushWritesEveryOpenLogsWholeRows) {
  const std::string a = testing::TempDir() + "/em_a.csv", b = testing::TempDir() + "/em_b.csv";
  CsvLog la, lb;
  la.Open(a, {"t"});
  lb.Open(b, {"u"});
  const double v = 2.5;
  la.Row(&v, 1);
  lb.Row(&v, 1);
  lb.Row(&v, 1);
  CsvLog::EmergencyFlushAll();
  EXPECT_EQ(ReadFile(a), "t\n2.5\n");
  EXPECT_EQ(ReadFile(b), "u\n2.5\n2.5\n");
  la.Close();
  lb.Row(&v, 1);
  CsvLog::EmergencyFlushAll();  // a closed log is no longer on the list
  EXPECT_EQ(ReadFile(b), "u\n2.5\n2.5\n2.5\n");
}

TEST(AtomicFile, AFailedWriteLeavesTheOldFileAndNoTemporary) {
  const std::string path = testing::TempDir() + "/atomic.json";
  WriteFileAtomically(path, "old\n");
  std::string error;
  {
    FileSizeLimit limit(1000);
    ASSERT_TRUE(limit.ok());
    error = testing::OutputErrorOf([&] { WriteFileAtomically(path, std::string(5000, 'x')); });
  }
  EXPECT_NE(error.find(path + ": cannot write " + path + ".tmp: File too large"), std::string::npos) << error;
  EXPECT_EQ(ReadFile(path), "old\n");
  EXPECT_FALSE(std::ifstream(path + ".tmp").good());
  const std::string missing = testing::TempDir() + "/no_such_folder/s.json";
  EXPECT_NE(testing::OutputErrorOf([&] { WriteFileAtomically(missing, "x"); }).find("does the folder exist?"),
            std::string::npos);
}

}  // namespace
}  // namespace fathom

// A column that keeps its value reuses its text; a changed value is written anew.
TEST(CsvLog, HeldValuesAndChangedValuesBothReadBack) {
  const std::string path = ::testing::TempDir() + "/fathom_csv_held_" + std::to_string(::getpid()) + ".csv";
  {
    fathom::CsvLog log;
    log.Open(path, {"a", "b"});
    const double rows[4][2] = {{0.1, -0.0}, {0.1, 0.0}, {0.30000000000000004, 0.0}, {0.1, 1e300}};
    for (const auto& r : rows) log.Row(r, 2);
    log.Close();
  }
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), "a,b\n0.1,-0\n0.1,0\n0.30000000000000004,0\n0.1,1e+300\n");
  std::remove(path.c_str());
}
