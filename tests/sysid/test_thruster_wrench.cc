// sysid::ThrusterWrench: per-thruster commands -> body wrench, as the thrusters
// plugin computes it. Expected numbers are derived by hand from the BlueROV2
// Heavy URDF (models/bluerov2_heavy/bluerov2_heavy.urdf), and end to end from
// a fathom world where the plugin itself applies the thrust.
#include "sysid/thruster_wrench.h"

#include <gtest/gtest.h>

#include <fathom/signals.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/error.h"
#include "support/log_table.h"
#include "support/world_fixture.h"

namespace fathom::sysid {
namespace {

using Vector6 = Eigen::Matrix<double, 6, 1>;

// The URDF's fathom::Thrusters block.
constexpr double kForward = 2.8126e-6;   // N/RPM^2
constexpr double kReverse = -2.4304e-6;  // N/RPM^2
constexpr double kMaxRpm = 3200.0;

std::string BlueRov() { return testing::ModelPath("bluerov2_heavy"); }

// One ThrusterWrench for the file: FromModel loads and reads the URDF.
const ThrusterWrench& Rov() {
  static const ThrusterWrench w = ThrusterWrench::FromModel(BlueRov());
  return w;
}

// Column [d ; r x d] of T by hand from a joint's <origin xyz> and <axis xyz>
// (URDF, FLU): FRD flips y and z of both.
Vector6 Column(double x, double y, double z, double ax, double ay, double az) {
  const Eigen::Vector3d r(x, -y, -z);
  const Eigen::Vector3d d = Eigen::Vector3d(ax, -ay, -az).normalized();
  Vector6 c;
  c << d, r.cross(d);
  return c;
}

// Thruster i (1-based) of the BlueROV2 Heavy, written out by hand:
//   thruster1 origin (0.1355, -0.1, -0.0725), axis (s, s, 0), s = 1/sqrt 2
//     FRD r = (0.1355, 0.1, 0.0725), d = (s, -s, 0)
//     r x d = (ry dz - rz dy, rz dx - rx dz, rx dy - ry dx)
//           = (0.0725 s, 0.0725 s, -(0.1355 + 0.1) s)
//   thruster3 origin (-0.1475, -0.1, -0.0725), axis (-s, s, 0)
//     FRD r = (-0.1475, 0.1, 0.0725), d = (-s, -s, 0)
//     r x d = (0.0725 s, -0.0725 s, (0.1475 + 0.1) s)
//   thruster5 origin (0.12, -0.22, -0.005), axis (0, 0, 1)
//     FRD r = (0.12, 0.22, 0.005), d = (0, 0, -1)
//     r x d = (-0.22, 0.12, 0)
//   thruster8 origin (-0.12, 0.22, -0.005), axis (0, 0, 1)
//     FRD r = (-0.12, -0.22, 0.005), d = (0, 0, -1)
//     r x d = (0.22, -0.12, 0)
Vector6 HandColumn(int i) {
  const double s = std::sqrt(0.5);
  Vector6 c;
  switch (i) {
    case 1: c << s, -s, 0, 0.0725 * s, 0.0725 * s, -0.2355 * s; break;
    case 3: c << -s, -s, 0, 0.0725 * s, -0.0725 * s, 0.2475 * s; break;
    case 5: c << 0, 0, -1, -0.22, 0.12, 0; break;
    case 8: c << 0, 0, -1, 0.22, -0.12, 0; break;
    default: ADD_FAILURE() << "no hand column for thruster " << i;
  }
  return c;
}

// Steady thrust of the URDF's curve, the plugin's formula
// (<fathom/marine/thruster_model.h>, ThrustCurve::Thrust).
double Curve(double rpm) { return (rpm >= 0.0 ? kForward : kReverse) * rpm * rpm; }

std::vector<double> One(int i, double value) {
  std::vector<double> c(8, 0.0);
  c[static_cast<size_t>(i)] = value;
  return c;
}

TEST(ThrusterWrench, ReadsTheBlueRovThrustersFromTheUrdf) {
  const ThrusterWrench& w = Rov();
  ASSERT_EQ(w.count(), 8);
  ASSERT_EQ(w.configuration().cols(), 8);
  // Columns of T against the hand derivation (and against the URDF numbers
  // fed through the FLU -> FRD flip).
  EXPECT_LT((w.configuration().col(0) - HandColumn(1)).norm(), 1e-12);
  EXPECT_LT((w.configuration().col(2) - HandColumn(3)).norm(), 1e-12);
  EXPECT_LT((w.configuration().col(4) - HandColumn(5)).norm(), 1e-12);
  EXPECT_LT((w.configuration().col(7) - HandColumn(8)).norm(), 1e-12);
  EXPECT_LT((w.configuration().col(1) - Column(0.1355, 0.1, -0.0725, 0.70710678, -0.70710678, 0)).norm(), 1e-12);
  EXPECT_LT((w.configuration().col(3) - Column(-0.1475, 0.1, -0.0725, -0.70710678, -0.70710678, 0)).norm(), 1e-12);
  EXPECT_LT((w.position(0) - Eigen::Vector3d(0.1355, 0.1, 0.0725)).norm(), 1e-15);
  EXPECT_LT((w.direction(5) - Eigen::Vector3d(0, 0, -1)).norm(), 1e-15);
  // Limits: the curve at -/+max_rpm.
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(w.max_thrust(i), kForward * kMaxRpm * kMaxRpm, 1e-12) << i;
    EXPECT_NEAR(w.min_thrust(i), kReverse * kMaxRpm * kMaxRpm, 1e-12) << i;
  }
  EXPECT_THROW(w.position(8), std::out_of_range);
  EXPECT_THROW(w.Thrust(-1, 100.0), std::out_of_range);
}

TEST(ThrusterWrench, ThrustCommandsGiveTTimesF) {
  const ThrusterWrench& w = Rov();
  const double f = 10.0;  // N, inside the limits: F(F^-1(f)) = f to round-off
  // All thrusters equal: the horizontal four cancel in X, Y, K, M, N (their
  // moment arms are symmetric), the vertical four add up in Z (pushing up, -z).
  Vector6 all;
  all << 0, 0, -4 * f, 0, 0, 0;
  EXPECT_LT((w.Wrench(std::vector<double>(8, f), ThrusterInput::kThrust) - all).norm(), 1e-12);
  // One thruster at a time: its hand column times f.
  for (int i : {1, 3, 5, 8})
    EXPECT_LT((w.Wrench(One(i - 1, f), ThrusterInput::kThrust) - f * HandColumn(i)).norm(), 1e-12) << i;
  // A mixed command: T f with T from configuration().
  const std::vector<double> c = {3.0, -2.0, 7.5, 0.25, -11.0, 4.0, 0.0, 20.0};
  const Eigen::VectorXd fc = Eigen::Map<const Eigen::VectorXd>(c.data(), 8);
  EXPECT_LT((w.Wrench(c, ThrusterInput::kThrust) - w.configuration() * fc).norm(), 1e-12);
  EXPECT_LT((w.Thrusts(c, ThrusterInput::kThrust) - fc).norm(), 1e-12);
  // X by hand from the four horizontal columns: s (3 - 2 - 7.5 - 0.25).
  EXPECT_NEAR(w.Wrench(c, ThrusterInput::kThrust)[0], std::sqrt(0.5) * (3.0 - 2.0 - 7.5 - 0.25), 1e-12);
  // Beyond the limits the plugin saturates: the limit thrust acts.
  EXPECT_NEAR(w.Wrench(One(4, 100.0), ThrusterInput::kThrust)[2], -kForward * kMaxRpm * kMaxRpm, 1e-12);
  EXPECT_NEAR(w.Wrench(One(4, -100.0), ThrusterInput::kThrust)[2], -kReverse * kMaxRpm * kMaxRpm, 1e-12);
}

TEST(ThrusterWrench, RpmFollowsThePluginCurve) {
  const ThrusterWrench& w = Rov();
  // F = forward_coefficient n^2 for n >= 0, reverse_coefficient n^2 (< 0) for n < 0.
  EXPECT_NEAR(w.Thrust(0, 2000.0), 2.8126e-6 * 4e6, 1e-12);   // 11.2504 N
  EXPECT_NEAR(w.Thrust(3, -1500.0), -2.4304e-6 * 2.25e6, 1e-12);  // -5.4684 N
  EXPECT_EQ(w.Thrust(5, 0.0), 0.0);
  for (double rpm : {-3200.0, -2500.0, -700.0, -1.0, 1.0, 350.0, 1234.5, 3199.0, 3200.0})
    for (int i : {0, 4, 7}) EXPECT_NEAR(w.Thrust(i, rpm), Curve(rpm), 1e-12 * (1 + std::fabs(Curve(rpm)))) << rpm;
  // Saturation at max_rpm, as the plugin's set-point stage.
  EXPECT_NEAR(w.Thrust(2, 5000.0), Curve(kMaxRpm), 1e-12);
  EXPECT_NEAR(w.Thrust(2, -5000.0), Curve(-kMaxRpm), 1e-12);
  // RPM input: T F(n).
  const std::vector<double> n = {1000, -2000, 3000, -500, 2500, 0, -3100, 1800};
  Eigen::VectorXd f(8);
  for (int i = 0; i < 8; ++i) f[i] = Curve(n[static_cast<size_t>(i)]);
  EXPECT_LT((w.Thrusts(n, ThrusterInput::kRpm) - f).norm(), 1e-12);
  EXPECT_LT((w.Wrench(n, ThrusterInput::kRpm) - w.configuration() * f).norm(), 1e-12);
  // Thruster 5 alone at 2000 RPM: Z = -F, K = -0.22 F, M = 0.12 F.
  const double f5 = 2.8126e-6 * 4e6;
  Vector6 e5;
  e5 << 0, 0, -f5, -0.22 * f5, 0.12 * f5, 0;
  EXPECT_LT((w.Wrench(One(4, 2000.0), ThrusterInput::kRpm) - e5).norm(), 1e-12);
}

TEST(ThrusterWrench, RefusesBadCommands) {
  const ThrusterWrench& w = Rov();
  const std::string m = testing::Catch([&] { w.Wrench(std::vector<double>(6, 1.0), ThrusterInput::kThrust); });
  EXPECT_NE(m.find("6 thruster commands"), std::string::npos) << m;
  EXPECT_NE(m.find("8 thrusters"), std::string::npos) << m;
  EXPECT_THROW(w.Wrench(std::vector<double>(6, 1.0), ThrusterInput::kThrust), InputError);
  std::vector<double> c(8, 1.0);
  c[2] = NAN;
  const std::string m2 = testing::Catch([&] { w.Wrench(c, ThrusterInput::kRpm); });
  EXPECT_NE(m2.find("thruster 3 is not a finite number"), std::string::npos) << m2;
  // A refused call leaves the conversion working.
  EXPECT_NEAR(w.Thrust(0, 2000.0), Curve(2000.0), 1e-12);
}

TEST(ThrusterWrench, ModelWithoutThrustersIsAnInputErrorNamingIt) {
  const std::string dir = testing::TempDir("thruster_wrench_bare");
  const std::string path = dir + "/bare.urdf";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<robot name="bare">
  <link name="base_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
</robot>
)";
  EXPECT_THROW(ThrusterWrench::FromModel(path), InputError);
  const std::string m = testing::Catch([&] { ThrusterWrench::FromModel(path); });
  EXPECT_NE(m.find(path + ": no thrusters"), std::string::npos) << m;
  EXPECT_NE(m.find("fathom::Thrusters"), std::string::npos) << m;
  EXPECT_EQ(m.find("fathom-vehicle.world"), std::string::npos) << m;  // not the private world
  const std::string missing = testing::Catch([&] { ThrusterWrench::FromModel(dir + "/missing.urdf"); });
  EXPECT_NE(missing.find(dir + "/missing.urdf"), std::string::npos) << missing;
  std::filesystem::remove_all(dir);
}

// The BlueROV2 URDF with its curve replaced by a thrust table.
std::string TableModel(const std::string& dir, const std::string& table) {
  std::ifstream in(BlueRov());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string urdf = ss.str();
  const std::string fwd = "<forward_coefficient>2.8126e-6</forward_coefficient>";
  const std::string rev = "<reverse_coefficient>-2.4304e-6</reverse_coefficient>";
  const size_t a = urdf.find(fwd), b = urdf.find(rev);
  EXPECT_NE(a, std::string::npos);
  EXPECT_NE(b, std::string::npos);
  urdf.replace(b, rev.size(), "");
  urdf.replace(a, fwd.size(), "<table>curve.csv</table>");
  std::ofstream(dir + "/curve.csv") << table;
  const std::string path = dir + "/table.urdf";
  std::ofstream(path) << urdf;
  return path;
}

// A bad value in the URDF's thruster block: the message names the file and
// the line of the element, read straight from the URDF (no world around it).
TEST(ThrusterWrench, BadBlockValueNamesTheUrdfFileAndLine) {
  const std::string dir = testing::TempDir("thruster_wrench_badline");
  std::ifstream in(BlueRov());
  std::stringstream ss;
  ss << in.rdbuf();
  std::string urdf = ss.str();
  const std::string good = "<max_rpm>3200</max_rpm>";
  const size_t at = urdf.find(good);
  ASSERT_NE(at, std::string::npos);
  urdf.replace(at, good.size(), "<max_rpm>fast</max_rpm>");
  const int line = 1 + static_cast<int>(std::count(urdf.begin(), urdf.begin() + static_cast<long>(at), '\n'));
  const std::string path = dir + "/bad.urdf";
  std::ofstream(path) << urdf;
  const std::string m = testing::Catch([&] { ThrusterWrench::FromModel(path); });
  EXPECT_NE(m.find(path + ":" + std::to_string(line) + ": fathom::Thrusters block, <max_rpm>: expected a number, got 'fast'"),
            std::string::npos)
      << m;
  EXPECT_THROW(ThrusterWrench::FromModel(path), InputError);
  // A bad parameter of the caller names the parameter and the URDF.
  const std::string p = testing::Catch([&] { ReadThrusters(LoadVehicleModel(BlueRov()), {{"max_rpm", "-1"}}); });
  EXPECT_NE(p.find(BlueRov()), std::string::npos) << p;
  EXPECT_NE(p.find("parameter 'max_rpm': expected max_rpm > 0, got -1"), std::string::npos) << p;
  std::filesystem::remove_all(dir);
}

TEST(ThrusterWrench, UsesTheModelsThrustTable) {
  const std::string dir = testing::TempDir("thruster_wrench_table");
  // max_rpm 3200 (the URDF's) within the table's range; piecewise linear.
  const ThrusterWrench w = ThrusterWrench::FromModel(
      TableModel(dir, "rpm,thrust\n-3500,-30\n-1000,-4\n0,0\n1000,5\n2000,15\n3500,40\n"));
  EXPECT_NEAR(w.Thrust(0, 1500.0), 10.0, 1e-12);             // half way 1000 -> 2000
  EXPECT_NEAR(w.Thrust(1, -500.0), -2.0, 1e-12);             // half way 0 -> -1000
  EXPECT_NEAR(w.Thrust(2, 4000.0), 15 + 25 * 1200.0 / 1500.0, 1e-12);  // saturated at 3200 RPM
  EXPECT_NEAR(w.max_thrust(0), 35.0, 1e-12);
  // Thrust input inverts the table: inside the range, f comes back.
  EXPECT_NEAR(w.Wrench(One(4, 12.0), ThrusterInput::kThrust)[2], -12.0, 1e-12);
  std::filesystem::remove_all(dir);
}

TEST(ThrusterWrench, PwmOnlyTableTakesThrustButNotRpm) {
  const std::string dir = testing::TempDir("thruster_wrench_pwm");
  const ThrusterWrench w =
      ThrusterWrench::FromModel(TableModel(dir, "pwm,thrust\n1100,-20\n1500,0\n1900,25\n"));
  EXPECT_NEAR(w.Wrench(One(5, 10.0), ThrusterInput::kThrust)[2], -10.0, 1e-12);
  const std::string m = testing::Catch([&] { w.Thrust(0, 1000.0); });
  EXPECT_NE(m.find("RPM cannot be converted"), std::string::npos) << m;
  EXPECT_NE(m.find("rpm column"), std::string::npos) << m;
  std::filesystem::remove_all(dir);
}

// --------------------------------------------------------------- end to end

// A thrusters-only BlueROV2 world (the wrench on the bus is the plugin's
// alone), commands written straight to the bus as an allocator would.
std::string PluginWorld(const std::string& thrusters) {
  return R"(<world name="thruster_wrench"><physics step="0.001" duration="2"/><log rate="100"/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf"><pose xyz="0 0 5" rpy="0 0 0"/>
      )" + thrusters + R"(
    </vehicle></world>)";
}

// Thrust commands (N) at time t: sinusoids of different frequencies and
// phases, large enough to saturate some thrusters part of the time.
std::vector<double> Commands(double t) {
  std::vector<double> c(8);
  for (int i = 0; i < 8; ++i) c[static_cast<size_t>(i)] = (12.0 + 3.0 * i) * std::sin((1.3 + 0.7 * i) * t + 0.4 * i);
  return c;
}

struct Logged {
  std::vector<std::vector<double>> cmd;  // per step: what was written to thruster_cmd
  std::vector<Vector6> applied;          // per step: the plugin's wrench on the bus
  testing::LogTable log;
};

Logged RunPlugin(const std::string& thrusters) {
  testing::Built b = testing::BuildWorld(PluginWorld(thrusters));
  const std::string dir = testing::TempDir("thruster_wrench_run");
  b.sim->OpenLogs(dir);
  double* cmd = const_cast<double*>(b.sim->signal(0, "thruster_cmd"));
  const double* wrench = b.sim->signal(0, FATHOM_SIG_WRENCH);
  EXPECT_NE(cmd, nullptr);
  EXPECT_NE(wrench, nullptr);
  Logged out;
  if (!cmd || !wrench) return out;
  for (bool more = true; more;) {
    const std::vector<double> c = Commands(b.sim->time());
    std::copy(c.begin(), c.end(), cmd);
    more = b.sim->Step();
    out.cmd.push_back(c);
    out.applied.push_back(Eigen::Map<const Vector6>(wrench));
  }
  b.sim->FlushLogs();
  out.log = testing::ReadLogCsv(dir + "/rov.csv");
  std::filesystem::remove_all(dir);
  return out;
}

// The thruster columns of each logged row, converted, against T times the
// logged thrust (the applied wrench is not a log column; thrust_i is the
// thrust that acted during the step starting at the row's t).
void CheckLogColumns(const ThrusterWrench& w, const testing::LogTable& log, double* max_thrust_seen) {
  ASSERT_GT(log.rows.size(), 150u);
  for (int i = 1; i <= 8; ++i) {
    ASSERT_TRUE(log.Has("rpm_" + std::to_string(i)));
    ASSERT_TRUE(log.Has("thrust_" + std::to_string(i)));
  }
  // The worst row of each comparison (one failure, not hundreds).
  double rpm_to_thrust = 0.0, rpm_to_wrench = 0.0, thrust_to_wrench = 0.0;
  for (const auto& row : log.rows) {
    std::vector<double> rpm(8), thrust(8);
    for (int i = 0; i < 8; ++i) {
      rpm[static_cast<size_t>(i)] = row[static_cast<size_t>(log.Index("rpm_" + std::to_string(i + 1)))];
      thrust[static_cast<size_t>(i)] = row[static_cast<size_t>(log.Index("thrust_" + std::to_string(i + 1)))];
      *max_thrust_seen = std::max(*max_thrust_seen, std::fabs(thrust[static_cast<size_t>(i)]));
    }
    const Eigen::VectorXd f = Eigen::Map<const Eigen::VectorXd>(thrust.data(), 8);
    const Vector6 expected = w.configuration() * f;
    rpm_to_thrust = std::max(rpm_to_thrust, (w.Thrusts(rpm, ThrusterInput::kRpm) - f).norm());
    rpm_to_wrench = std::max(rpm_to_wrench, (w.Wrench(rpm, ThrusterInput::kRpm) - expected).norm());
    thrust_to_wrench = std::max(thrust_to_wrench, (w.Wrench(thrust, ThrusterInput::kThrust) - expected).norm());
  }
  // The logged rotor speed through the curve is the logged thrust.
  EXPECT_LT(rpm_to_thrust, 1e-12);
  EXPECT_LT(rpm_to_wrench, 1e-12);
  EXPECT_LT(thrust_to_wrench, 1e-11);  // F(F^-1(f)): sqrt and square round
}

TEST(ThrusterWrench, ReproducesTheWrenchThePluginApplies) {
  const ThrusterWrench& w = Rov();
  const Logged run = RunPlugin(R"(<plugin file="thrusters" command="thrust" dynamics="zero_order"/>)");
  ASSERT_EQ(run.cmd.size(), 2001u);
  // Every step: the commands converted = the wrench the plugin put on the bus.
  int saturated = 0;
  double worst = 0.0;
  size_t worst_step = 0;
  for (size_t k = 0; k < run.cmd.size(); ++k) {
    const double e = (w.Wrench(run.cmd[k], ThrusterInput::kThrust) - run.applied[k]).norm();
    if (e > worst) worst = e, worst_step = k;
    for (double c : run.cmd[k]) saturated += c > w.max_thrust(0) || c < w.min_thrust(0);
  }
  EXPECT_LT(worst, 1e-12) << "step " << worst_step;
  EXPECT_GT(saturated, 100);  // the saturation was exercised
  double max_thrust_seen = 0.0;
  CheckLogColumns(w, run.log, &max_thrust_seen);
  EXPECT_NEAR(max_thrust_seen, w.max_thrust(0), 1e-9);
}

// With the URDF's first-order dynamics (time_constant 0.2 s) the logged RPM
// still converts exactly, but the commands do not give the applied wrench:
// the lag is not modelled (the header's caveat).
TEST(ThrusterWrench, FirstOrderThrustersLagTheirCommands) {
  const ThrusterWrench& w = Rov();
  const Logged run = RunPlugin(R"(<plugin file="thrusters" command="thrust"/>)");
  ASSERT_EQ(run.cmd.size(), 2001u);
  double max_thrust_seen = 0.0;
  CheckLogColumns(w, run.log, &max_thrust_seen);
  double worst = 0.0;
  for (size_t k = 0; k < run.cmd.size(); ++k)
    worst = std::max(worst, (w.Wrench(run.cmd[k], ThrusterInput::kThrust) - run.applied[k]).norm());
  EXPECT_GT(worst, 5.0);  // N or N m: the rotors lag the commands by ~0.2 s
}

}  // namespace
}  // namespace fathom::sysid
