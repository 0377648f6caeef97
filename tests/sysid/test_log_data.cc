// sysid::LoadLog / ParseColumnMapping: the CSV logs `fathom identify` reads.
// Each test writes a small CSV into a fresh temporary folder, loads it and
// checks the samples, the counters and the errors (fathom::InputError naming
// file, line and column). The thrust-input cases use the BlueROV2 Heavy model
// and check against sysid::ThrusterWrench and by hand (four vertical
// thrusters pushing up, the four horizontal ones cancelling).
#include "support/expect_error.h"
#include "sysid/log_data.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/error.h"
#include "support/world_fixture.h"
#include "sysid/thruster_wrench.h"

namespace fathom::sysid {
namespace {

using fathom::testing::InputErrorOf;
using fathom::testing::InvalidArgumentOf;

constexpr std::array<bool, 8> kUvr = {true, true, false, false, false, true, false, false};
constexpr std::array<bool, 8> kUvrAttitude = {true, true, false, false, false, true, true, true};
constexpr std::array<bool, 6> kTauUvr = {true, true, false, false, false, true};
constexpr std::array<bool, 6> kNoTau = {false, false, false, false, false, false};

const char* const kFullHeader = "t,u,v,w,p,q,r,roll,pitch,tau_X,tau_Y,tau_Z,tau_K,tau_M,tau_N";

std::string BlueRov() { return testing::ModelPath("bluerov2_heavy"); }

class LogDataTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir("sysid_log_data"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Writes `text` verbatim to dir/name and returns the path.
  std::string Write(const std::string& name, const std::string& text) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  std::string dir_;
};

std::string Num(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Sample k of a synthetic log: all 15 fathom columns, distinct values.
std::vector<double> FullRow(int k) {
  return {0.1 * k,          1.0 + 0.01 * k,  -0.2 + 0.02 * k, 0.03 * k,       0.001 * k,
          -0.002 * k,       0.05 + 0.004 * k, 0.01 * k,       -0.005 * k,     10.0 + k,
          -5.0 + 0.5 * k,   2.0 * k,         0.1 * k,         -0.2 * k,       3.0 - 0.3 * k};
}

std::string Join(const std::vector<double>& row) {
  std::string s;
  for (size_t i = 0; i < row.size(); ++i) s += (i ? "," : "") + Num(row[i]);
  return s;
}

std::string FullLog(int n) {
  std::string s = std::string(kFullHeader) + "\n";
  for (int k = 0; k < n; ++k) s += Join(FullRow(k)) + "\n";
  return s;
}

TEST_F(LogDataTest, ReadsFathomColumnNames) {
  const std::string path = Write("full.csv", FullLog(6));
  const LogData d = LoadLog(path, LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.path, path);
  EXPECT_EQ(d.rows, 6u);
  ASSERT_EQ(d.t.size(), 6u);
  ASSERT_EQ(d.x.size(), 6u);
  ASSERT_EQ(d.tau.size(), 6u);
  for (int k = 0; k < 6; ++k) {
    const std::vector<double> row = FullRow(k);
    EXPECT_EQ(d.t[k], row[0]) << k;
    // Every state and wrench column present is read, needed or not.
    for (int i = 0; i < 8; ++i) EXPECT_EQ(d.x[k][i], row[1 + i]) << k << " state " << i;
    for (int i = 0; i < 6; ++i) EXPECT_EQ(d.tau[k][i], row[9 + i]) << k << " tau " << i;
  }
  EXPECT_EQ(d.skipped_nan + d.skipped_time + d.skipped_truncated, 0u);
  EXPECT_EQ(d.segment_begin, std::vector<size_t>{0});
  EXPECT_EQ(d.gaps, 0u);
  EXPECT_NEAR(d.median_dt, 0.1, 1e-12);
  EXPECT_EQ(d.input, "tau");
  EXPECT_TRUE(d.attitude_logged);
  EXPECT_EQ(d.columns.at("u"), "u");
  EXPECT_EQ(d.columns.at("tau_N"), "tau_N");
  EXPECT_EQ(d.columns.at("t"), "t");
}

TEST_F(LogDataTest, ColumnOrderQuotesSpacesAndCrlf) {
  // Other order, an unrelated column, quoted header names, CRLF line ends.
  const std::string path = Write("crlf.csv",
                                 "\"depth\", \"r\" ,\"t\",u,v,tau_N,tau_Y,tau_X\r\n"
                                 "9,0.5,0.0,1.25,-0.5,3,2,1\r\n"
                                 "9, 0.25 ,0.1,1.5,-0.25,6,5,4\r\n");
  const LogData d = LoadLog(path, LogOptions{}, kUvr, kTauUvr);
  ASSERT_EQ(d.t.size(), 2u);
  EXPECT_EQ(d.t[1], 0.1);
  EXPECT_EQ(d.x[0][0], 1.25);
  EXPECT_EQ(d.x[0][1], -0.5);
  EXPECT_EQ(d.x[1][5], 0.25);
  EXPECT_EQ(d.x[0][2], 0.0);  // w absent, not needed: 0
  EXPECT_EQ(d.tau[0][0], 1.0);
  EXPECT_EQ(d.tau[0][1], 2.0);
  EXPECT_EQ(d.tau[1][5], 6.0);
  EXPECT_EQ(d.tau[1][2], 0.0);
  EXPECT_FALSE(d.attitude_logged);
}

TEST(ParseColumnMapping, AcceptsKnownNames) {
  std::map<std::string, std::string> map;
  ParseColumnMapping("u=dvl_vx", &map);
  ParseColumnMapping("t=time_s", &map);
  ParseColumnMapping("thrust_3=motor3_N", &map);
  ParseColumnMapping("rpm_12=esc12", &map);
  ParseColumnMapping("tau_N=yaw_moment=x", &map);  // only the first '=' splits
  EXPECT_EQ(map.size(), 5u);
  EXPECT_EQ(map.at("u"), "dvl_vx");
  EXPECT_EQ(map.at("t"), "time_s");
  EXPECT_EQ(map.at("thrust_3"), "motor3_N");
  EXPECT_EQ(map.at("rpm_12"), "esc12");
  EXPECT_EQ(map.at("tau_N"), "yaw_moment=x");
  ParseColumnMapping("u=other", &map);  // a later mapping replaces
  EXPECT_EQ(map.at("u"), "other");
}

TEST(ParseColumnMapping, Errors) {
  std::map<std::string, std::string> map;
  std::string m = InvalidArgumentOf([&] { ParseColumnMapping("u", &map); });
  EXPECT_NE(m.find("NAME=COLUMN"), std::string::npos) << m;
  EXPECT_NE(m.find("'u'"), std::string::npos) << m;
  m = InvalidArgumentOf([&] { ParseColumnMapping("=dvl_vx", &map); });
  EXPECT_NE(m.find("NAME=COLUMN"), std::string::npos) << m;
  m = InvalidArgumentOf([&] { ParseColumnMapping("u=", &map); });
  EXPECT_NE(m.find("NAME=COLUMN"), std::string::npos) << m;
  m = InvalidArgumentOf([&] { ParseColumnMapping("rol=imu_roll", &map); });
  EXPECT_NE(m.find("'rol'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'roll'"), std::string::npos) << m;
  EXPECT_NE(m.find("thrust_<i>"), std::string::npos) << m;  // says what it reads
  m = InvalidArgumentOf([&] { ParseColumnMapping("tau_x=fx", &map); });
  EXPECT_NE(m.find("did you mean 'tau_X'"), std::string::npos) << m;
  EXPECT_THROW(ParseColumnMapping("thrust_=a", &map), std::invalid_argument);
  EXPECT_THROW(ParseColumnMapping("thrust_a=a", &map), std::invalid_argument);
  EXPECT_THROW(ParseColumnMapping("rpm=a", &map), std::invalid_argument);
  EXPECT_TRUE(map.empty());  // nothing stored by a failed parse
}

TEST_F(LogDataTest, MapRenamesColumns) {
  const std::string path = Write("user.csv",
                                 "time_s,dvl_vx,dvl_vy,gyro_z,fx,fy,mz\n"
                                 "0.0,0.5,0.1,0.01,10,1,0.5\n"
                                 "0.2,0.6,0.2,0.02,11,2,0.25\n");
  LogOptions o;
  for (const char* a : {"t=time_s", "u=dvl_vx", "v=dvl_vy", "r=gyro_z", "tau_X=fx", "tau_Y=fy", "tau_N=mz"})
    ParseColumnMapping(a, &o.map);
  const LogData d = LoadLog(path, o, kUvr, kTauUvr);
  ASSERT_EQ(d.t.size(), 2u);
  EXPECT_EQ(d.t[1], 0.2);
  EXPECT_EQ(d.x[1][0], 0.6);
  EXPECT_EQ(d.x[1][1], 0.2);
  EXPECT_EQ(d.x[1][5], 0.02);
  EXPECT_EQ(d.tau[0][0], 10.0);
  EXPECT_EQ(d.tau[1][1], 2.0);
  EXPECT_EQ(d.tau[1][5], 0.25);
  EXPECT_EQ(d.columns.at("u"), "dvl_vx");
  EXPECT_EQ(d.columns.at("t"), "time_s");
  EXPECT_EQ(d.columns.at("tau_N"), "mz");

  // A mapping to a column the log does not have names both, with a suggestion.
  LogOptions bad = o;
  bad.map["v"] = "dvl_vyy";
  const std::string m = InputErrorOf([&] { LoadLog(path, bad, kUvr, kTauUvr); });
  EXPECT_NE(m.find(path + ":1:"), std::string::npos) << m;
  EXPECT_NE(m.find("--map v=dvl_vyy"), std::string::npos) << m;
  EXPECT_NE(m.find("no column 'dvl_vyy'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'dvl_vy'"), std::string::npos) << m;
}

TEST_F(LogDataTest, PrefersMeasuredStateUnlessTrueState) {
  const std::string path = Write("meas.csv",
                                 "t,u,u_meas,v,r,r_meas,tau_X,tau_Y,tau_N\n"
                                 "0,1.0,1.1,0.5,0.2,0.21,1,2,3\n"
                                 "0.1,2.0,2.1,0.6,0.3,0.31,1,2,3\n");
  const LogData meas = LoadLog(path, LogOptions{}, kUvr, kTauUvr);
  ASSERT_EQ(meas.t.size(), 2u);
  EXPECT_EQ(meas.x[1][0], 2.1);
  EXPECT_EQ(meas.x[1][1], 0.6);  // no v_meas: v
  EXPECT_EQ(meas.x[1][5], 0.31);
  EXPECT_EQ(meas.columns.at("u"), "u_meas");
  EXPECT_EQ(meas.columns.at("v"), "v");

  LogOptions truth;
  truth.true_state = true;
  const LogData t = LoadLog(path, truth, kUvr, kTauUvr);
  EXPECT_EQ(t.x[1][0], 2.0);
  EXPECT_EQ(t.x[1][5], 0.3);
  EXPECT_EQ(t.columns.at("u"), "u");

  // An explicit --map wins over u_meas.
  LogOptions mapped;
  mapped.map["u"] = "u";
  const LogData m = LoadLog(path, mapped, kUvr, kTauUvr);
  EXPECT_EQ(m.x[1][0], 2.0);
  EXPECT_EQ(m.x[1][5], 0.31);
}

TEST_F(LogDataTest, AttitudeOptionalUnlessNeeded) {
  const std::string path = Write("level.csv",
                                 "t,u,v,r,tau_X,tau_Y,tau_N\n"
                                 "0,1,2,3,4,5,6\n"
                                 "0.1,1,2,3,4,5,6\n");
  const LogData d = LoadLog(path, LogOptions{}, kUvr, kTauUvr);
  EXPECT_FALSE(d.attitude_logged);
  ASSERT_EQ(d.x.size(), 2u);
  EXPECT_EQ(d.x[1][6], 0.0);
  EXPECT_EQ(d.x[1][7], 0.0);

  const std::string m = InputErrorOf([&] { LoadLog(path, LogOptions{}, kUvrAttitude, kTauUvr); });
  EXPECT_NE(m.find(path + ":1:"), std::string::npos) << m;
  EXPECT_NE(m.find("no column 'roll'"), std::string::npos) << m;

  // Only roll logged: not "attitude logged".
  const std::string roll_only = Write("roll.csv",
                                      "t,u,v,r,roll,tau_X,tau_Y,tau_N\n"
                                      "0,1,2,3,0.25,4,5,6\n"
                                      "0.1,1,2,3,0.5,4,5,6\n");
  const LogData r = LoadLog(roll_only, LogOptions{}, kUvr, kTauUvr);
  EXPECT_FALSE(r.attitude_logged);
  EXPECT_EQ(r.x[1][6], 0.5);

  const std::string both = Write("att.csv",
                                 "t,u,v,r,roll,pitch,tau_X,tau_Y,tau_N\n"
                                 "0,1,2,3,0.25,-0.125,4,5,6\n"
                                 "0.1,1,2,3,0.5,-0.25,4,5,6\n");
  const LogData a = LoadLog(both, LogOptions{}, kUvrAttitude, kTauUvr);
  EXPECT_TRUE(a.attitude_logged);
  EXPECT_EQ(a.x[1][6], 0.5);
  EXPECT_EQ(a.x[1][7], -0.25);
}

TEST_F(LogDataTest, SkipsRowsWithNanOrEmptyFields) {
  const std::string path = Write("nan.csv",
                                 "t,u,v,r,tau_X,tau_Y,tau_N,note\n"
                                 "0.0,1,2,3,4,5,6,a\n"
                                 "0.1,nan,2,3,4,5,6,b\n"   // NaN in a state
                                 "0.2,1,,3,4,5,6,c\n"      // empty field
                                 "0.3,1,2,3,4,5,inf,d\n"   // inf in the wrench
                                 "0.4,1,2,3,4,5,6,nan\n"   // NaN in an unused column: kept
                                 "0.5,1,2,3,4,5,6,\n"      // empty unused field: kept
                                 "NaN,1,2,3,4,5,6,g\n"     // NaN time
                                 "0.7,1.5,2,3,4,5,6,h\n");
  const LogData d = LoadLog(path, LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.rows, 8u);
  EXPECT_EQ(d.skipped_nan, 4u);
  EXPECT_EQ(d.skipped_time, 0u);
  EXPECT_EQ(d.skipped_truncated, 0u);
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 0.4, 0.5, 0.7}));
  EXPECT_EQ(d.x[3][0], 1.5);
}

TEST_F(LogDataTest, TruncatedLastRowSkippedButShortMiddleRowIsAnError) {
  const std::string trunc = Write("trunc.csv", FullLog(4) + "0.4,1.0,2.0");  // writer killed mid-row
  const LogData d = LoadLog(trunc, LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.rows, 5u);
  EXPECT_EQ(d.skipped_truncated, 1u);
  EXPECT_EQ(d.skipped_nan, 0u);
  ASSERT_EQ(d.t.size(), 4u);
  EXPECT_EQ(d.t.back(), FullRow(3)[0]);

  // The same with a final newline.
  const LogData d2 = LoadLog(Write("trunc2.csv", FullLog(4) + "0.4,1.0,2.0\n"), LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d2.skipped_truncated, 1u);
  EXPECT_EQ(d2.t.size(), 4u);

  // ... and with blank lines after it.
  const LogData d3 = LoadLog(Write("trunc3.csv", FullLog(4) + "0.4,1.0,2.0\n\n\n"), LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d3.skipped_truncated, 1u);
  EXPECT_EQ(d3.t.size(), 4u);

  // Short row at line 4 (header = line 1), more rows after it.
  std::string text = std::string(kFullHeader) + "\n" + Join(FullRow(0)) + "\n" + Join(FullRow(1)) + "\n" +
                     "0.2,1.0,2.0\n" + Join(FullRow(3)) + "\n";
  const std::string mid = Write("mid.csv", text);
  const std::string m = InputErrorOf([&] { LoadLog(mid, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m.find(mid + ":4:"), std::string::npos) << m;
  EXPECT_NE(m.find("3 fields, the header has 15"), std::string::npos) << m;

  // A long row in the middle too.
  text = std::string(kFullHeader) + "\n" + Join(FullRow(0)) + ",99\n" + Join(FullRow(1)) + "\n";
  const std::string longrow = Write("long.csv", text);
  const std::string m2 = InputErrorOf([&] { LoadLog(longrow, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m2.find(longrow + ":2:"), std::string::npos) << m2;
  EXPECT_NE(m2.find("16 fields"), std::string::npos) << m2;
}

TEST_F(LogDataTest, NonNumberNamesLineAndColumn) {
  const std::string path = Write("abc.csv",
                                 "t,u,v,r,tau_X,tau_Y,tau_N,label\n"
                                 "0.0,1,2,3,4,5,6,start\n"  // text in an unused column is fine
                                 "0.1,1,abc,3,4,5,6,x\n");
  const std::string m = InputErrorOf([&] { LoadLog(path, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m.find(path + ":3:"), std::string::npos) << m;
  EXPECT_NE(m.find("column 'v'"), std::string::npos) << m;
  EXPECT_NE(m.find("'abc' is not a number"), std::string::npos) << m;

  // Trailing garbage after a number is not a number either.
  const std::string path2 = Write("garbage.csv",
                                  "t,u,v,r,tau_X,tau_Y,tau_N\n"
                                  "0.0,1,2,3,4,5,6\n"
                                  "0.1,1,2,3,4,5,6\n"
                                  "0.2,1,2,3,4.5N,5,6\n");
  const std::string m2 = InputErrorOf([&] { LoadLog(path2, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m2.find(path2 + ":4:"), std::string::npos) << m2;
  EXPECT_NE(m2.find("column 'tau_X'"), std::string::npos) << m2;
}

TEST_F(LogDataTest, SkipsTimeGoingBackwards) {
  const std::string path = Write("back.csv",
                                 "t,u,v,r,tau_X,tau_Y,tau_N\n"
                                 "0.0,0,0,0,0,0,0\n"
                                 "0.1,1,0,0,0,0,0\n"
                                 "0.2,2,0,0,0,0,0\n"
                                 "0.15,3,0,0,0,0,0\n"  // backwards
                                 "0.2,4,0,0,0,0,0\n"   // equal to the last kept
                                 "0.3,5,0,0,0,0,0\n"
                                 "0.4,6,0,0,0,0,0\n");
  const LogData d = LoadLog(path, LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.rows, 7u);
  EXPECT_EQ(d.skipped_time, 2u);
  EXPECT_EQ(d.t, (std::vector<double>{0.0, 0.1, 0.2, 0.3, 0.4}));
  std::vector<double> u;
  for (const auto& x : d.x) u.push_back(x[0]);
  EXPECT_EQ(u, (std::vector<double>{0, 1, 2, 5, 6}));
  EXPECT_EQ(d.gaps, 0u);
}

TEST_F(LogDataTest, GapsStartSegments) {
  // Median step 0.1; a step of 0.45 (< 5x) stays in the segment, 0.6 and 1.5
  // (> 5x) start new ones.
  const std::vector<double> t = {0.0, 0.1, 0.2, 0.3, 0.75, 0.85, 0.95, 1.05, 1.65, 1.75,
                                 1.85, 1.95, 2.05, 3.55, 3.65, 3.75, 3.85};
  std::string text = "t,u,v,r,tau_X,tau_Y,tau_N\n";
  for (double ti : t) text += Num(ti) + ",1,2,3,4,5,6\n";
  const LogData d = LoadLog(Write("gaps.csv", text), LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.t, t);
  EXPECT_NEAR(d.median_dt, 0.1, 1e-12);
  EXPECT_EQ(d.gaps, 2u);
  EXPECT_EQ(d.segment_begin, (std::vector<size_t>{0, 8, 13}));
}

TEST_F(LogDataTest, KeepsIrregularTimes) {
  const std::vector<double> t = {0.0, 0.1, 0.25, 0.3, 0.42, 0.5, 0.71, 0.8};
  std::string text = "t,u,v,r,tau_X,tau_Y,tau_N\n";
  for (size_t k = 0; k < t.size(); ++k) text += Num(t[k]) + "," + Num(0.5 * k) + ",0,0,1,0,0\n";
  const LogData d = LoadLog(Write("irr.csv", text), LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.t, t);  // no resampling
  for (size_t k = 0; k < t.size(); ++k) EXPECT_EQ(d.x[k][0], 0.5 * k);
  // Sorted steps 0.05 0.08 0.09 0.1 0.12 0.15 0.21: median (element 3) 0.1.
  EXPECT_NEAR(d.median_dt, 0.1, 1e-12);
  EXPECT_EQ(d.segment_begin, std::vector<size_t>{0});
}

TEST_F(LogDataTest, MissingColumnListsTheLogAndSuggestsMap) {
  const std::string path = Write("notau.csv",
                                 "t,u,v,r,tau_X,tau_Y,tau_n\n"
                                 "0,1,2,3,4,5,6\n");
  const std::string m = InputErrorOf([&] { LoadLog(path, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m.find(path + ":1:"), std::string::npos) << m;
  EXPECT_NE(m.find("no column 'tau_N'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'tau_n'"), std::string::npos) << m;
  EXPECT_NE(m.find("the log has: t u v r tau_X tau_Y tau_n"), std::string::npos) << m;
  EXPECT_NE(m.find("--map tau_N=COLUMN"), std::string::npos) << m;

  // Missing time and a needed velocity the same way.
  const std::string not_t = Write("not.csv", "time,u,v,r,tau_X,tau_Y,tau_N\n0,1,2,3,4,5,6\n");
  const std::string mt = InputErrorOf([&] { LoadLog(not_t, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(mt.find("no column 't'"), std::string::npos) << mt;
  EXPECT_NE(mt.find("--map t=COLUMN"), std::string::npos) << mt;
  const std::string nov = Write("nov.csv", "t,u,r,tau_X,tau_Y,tau_N\n0,1,3,4,5,6\n");
  const std::string mv = InputErrorOf([&] { LoadLog(nov, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(mv.find("no column 'v'"), std::string::npos) << mv;

  // A wrench row that is not needed may be absent.
  const LogData d = LoadLog(path, LogOptions{}, kUvr, {true, true, false, false, false, false});
  EXPECT_EQ(d.tau[0][5], 0.0);
  EXPECT_EQ(d.tau[0][0], 4.0);
}

TEST_F(LogDataTest, UnreadableOrEmptyLog) {
  const std::string missing = dir_ + "/does_not_exist.csv";
  std::string m = InputErrorOf([&] { LoadLog(missing, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m.find(missing), std::string::npos) << m;
  EXPECT_NE(m.find("cannot read"), std::string::npos) << m;
  const std::string empty = Write("empty.csv", "");
  m = InputErrorOf([&] { LoadLog(empty, LogOptions{}, kUvr, kTauUvr); });
  EXPECT_NE(m.find(empty + ":1:"), std::string::npos) << m;
  EXPECT_NE(m.find("header"), std::string::npos) << m;
  // Header only: no samples, no segments.
  const LogData d = LoadLog(Write("header.csv", std::string(kFullHeader) + "\n"), LogOptions{}, kUvr, kTauUvr);
  EXPECT_EQ(d.rows, 0u);
  EXPECT_TRUE(d.t.empty());
  EXPECT_TRUE(d.segment_begin.empty());
}

// --- Per-thruster input, BlueROV2 Heavy (8 thrusters) --------------------

std::string ThrustHeader(bool with_tau) {
  std::string s = "t,u,v,r";
  for (int i = 1; i <= 8; ++i) s += ",thrust_" + std::to_string(i);
  if (with_tau) s += ",tau_X,tau_Y,tau_N";
  return s + "\n";
}

TEST_F(LogDataTest, ThrustInputBlueRov) {
  const std::vector<double> mixed = {3.0, -2.0, 7.5, 0.25, 1.0, -4.0, 6.0, 2.5};
  std::string text = ThrustHeader(false) + "0,0,0,0";
  for (int i = 0; i < 8; ++i) text += ",10";
  text += "\n0.1,0,0,0";
  for (double f : mixed) text += "," + Num(f);
  text += "\n";
  const std::string path = Write("thrust.csv", text);
  LogOptions o;
  o.input = LogInput::kThrust;
  o.model_urdf = BlueRov();
  const LogData d = LoadLog(path, o, kUvr, kTauUvr);
  ASSERT_EQ(d.tau.size(), 2u);
  // All thrusters at 10 N: the horizontal four cancel, the vertical four push
  // up (FRD -z), 4 x 10 N, no moment.
  const double expected[6] = {0, 0, -40, 0, 0, 0};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(d.tau[0][i], expected[i], 1e-9) << i;
  const ThrusterWrench w = ThrusterWrench::FromModel(BlueRov());
  ASSERT_EQ(w.count(), 8);
  const Eigen::Matrix<double, 6, 1> w10 = w.Wrench(std::vector<double>(8, 10.0), ThrusterInput::kThrust);
  const Eigen::Matrix<double, 6, 1> wm = w.Wrench(mixed, ThrusterInput::kThrust);
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(d.tau[0][i], w10[i], 1e-12) << i;
    EXPECT_NEAR(d.tau[1][i], wm[i], 1e-12) << i;
  }
  EXPECT_GT(std::abs(wm[0]) + std::abs(wm[5]), 1.0);  // the mixed row is not trivial
  EXPECT_EQ(d.input.rfind("thrust (8 thrusters", 0), 0u) << d.input;
  EXPECT_EQ(d.columns.at("thrust_8"), "thrust_8");

  // A thruster column missing.
  const std::string seven = Write("seven.csv",
                                  "t,u,v,r,thrust_1,thrust_2,thrust_3,thrust_4,thrust_5,thrust_6,thrust_7\n"
                                  "0,0,0,0,1,1,1,1,1,1,1\n");
  const std::string m = InputErrorOf([&] { LoadLog(seven, o, kUvr, kTauUvr); });
  EXPECT_NE(m.find("no column 'thrust_8'"), std::string::npos) << m;
}

TEST_F(LogDataTest, RpmInputBlueRov) {
  const std::vector<double> rpm = {2000, -1500, 1000, 0, 2500, -2500, 3000, -800};
  std::string text = "t,u,v,r";
  for (int i = 1; i <= 8; ++i) text += ",rpm_" + std::to_string(i);
  text += "\n0,0,0,0";
  for (double n : rpm) text += "," + Num(n);
  text += "\n";
  LogOptions o;
  o.input = LogInput::kRpm;
  o.model_urdf = BlueRov();
  const LogData d = LoadLog(Write("rpm.csv", text), o, kUvr, kTauUvr);
  const Eigen::Matrix<double, 6, 1> w = ThrusterWrench::FromModel(BlueRov()).Wrench(rpm, ThrusterInput::kRpm);
  ASSERT_EQ(d.tau.size(), 1u);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(d.tau[0][i], w[i], 1e-12) << i;
  EXPECT_GT(w.norm(), 1.0);
  EXPECT_EQ(d.input.rfind("rpm (8 thrusters", 0), 0u) << d.input;
}

TEST_F(LogDataTest, AutoInputPicksThrustWithAModelElseTau) {
  // Both thrust_i and tau_* in the log, the tau_* deliberately different.
  std::string text = ThrustHeader(true) + "0,0,0,0";
  for (int i = 0; i < 8; ++i) text += ",10";
  text += ",1,2,3\n";
  const std::string path = Write("both.csv", text);

  LogOptions with_model;
  with_model.model_urdf = BlueRov();
  const LogData thrust = LoadLog(path, with_model, kUvr, kTauUvr);
  EXPECT_EQ(thrust.input.rfind("thrust", 0), 0u) << thrust.input;
  EXPECT_NEAR(thrust.tau[0][2], -40.0, 1e-9);
  EXPECT_NEAR(thrust.tau[0][0], 0.0, 1e-9);

  const LogData tau = LoadLog(path, LogOptions{}, kUvr, kTauUvr);  // no model
  EXPECT_EQ(tau.input, "tau");
  EXPECT_EQ(tau.tau[0][0], 1.0);
  EXPECT_EQ(tau.tau[0][1], 2.0);
  EXPECT_EQ(tau.tau[0][5], 3.0);
  EXPECT_EQ(tau.tau[0][2], 0.0);

  // A model but no thrust columns: tau.
  const LogData only_tau =
      LoadLog(Write("tau.csv", "t,u,v,r,tau_X,tau_Y,tau_N\n0,0,0,0,1,2,3\n"), with_model, kUvr, kTauUvr);
  EXPECT_EQ(only_tau.input, "tau");
  EXPECT_EQ(only_tau.tau[0][5], 3.0);

  // Explicit tau with a model and thrust columns: tau.
  LogOptions explicit_tau = with_model;
  explicit_tau.input = LogInput::kTau;
  EXPECT_EQ(LoadLog(path, explicit_tau, kUvr, kTauUvr).tau[0][0], 1.0);
}

TEST_F(LogDataTest, ThrustInputNeedsAModelWithThrusters) {
  std::string text = ThrustHeader(false) + "0,0,0,0,1,1,1,1,1,1,1,1\n";
  const std::string path = Write("t.csv", text);
  LogOptions o;
  o.input = LogInput::kThrust;
  // A model file that does not exist.
  o.model_urdf = dir_ + "/nope.urdf";
  std::string m = InputErrorOf([&] { LoadLog(path, o, kUvr, kNoTau); });
  EXPECT_NE(m.find("nope.urdf"), std::string::npos) << m;
  // A model without thrusters.
  o.model_urdf = Write("bare.urdf",
                       "<robot name=\"bare\"><link name=\"base_link\"><inertial><origin xyz=\"0 0 0\"/>"
                       "<mass value=\"10\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                       "</inertial></link></robot>\n");
  m = InputErrorOf([&] { LoadLog(path, o, kUvr, kNoTau); });
  EXPECT_NE(m.find("bare.urdf"), std::string::npos) << m;
  // "auto" with that model and a log without thrust_i columns never loads
  // the thrusters: tau, no error.
  o.input = LogInput::kAuto;
  const std::string tau_path = Write("tau.csv", "t,u,v,r,tau_X\n0,0,0,0,5\n");
  const LogData d = LoadLog(tau_path, o, kUvr, {true, false, false, false, false, false});
  EXPECT_EQ(d.input, "tau");
  EXPECT_EQ(d.tau[0][0], 5.0);
}

}  // namespace
}  // namespace fathom::sysid
