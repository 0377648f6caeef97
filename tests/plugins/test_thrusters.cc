// Tests of plugins/thrusters: the pure model (<fathom/marine/thruster_model.h>)
// against analytic results, the configuration reader (thruster_config.h) on a
// model given by lookups, then the plugin in a world with the BlueROV2 Heavy URDF.
#include <fathom/marine/thruster_model.h>

#include <fathom/marine/thruster_config.h>
#include <fathom/signals.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using marine::Command;
using marine::Dynamics;
using marine::Thruster;
using marine::ThrusterBank;
using marine::ThrustCurve;

// BlueROV2 Heavy T200 (VEHICLES.md): F = 2.8126e-6 n^2 forward, -2.4304e-6 n^2 reverse, 3200 RPM.
constexpr double kForward = 2.8126e-6;
constexpr double kReverse = -2.4304e-6;
constexpr double kMaxRpm = 3200.0;
constexpr double kDt = 1e-3;

Thruster T200(Dynamics dynamics = Dynamics::kZeroOrder, double tau = 0.2, double alpha = 0.0) {
  Thruster t;
  t.curve = ThrustCurve::Quadratic(kForward, kReverse);
  t.rotor_min = -kMaxRpm;
  t.rotor_max = kMaxRpm;
  t.dynamics = dynamics;
  t.time_constant = tau;
  t.alpha = alpha;
  return t;
}

ThrusterBank One(const Thruster& t, Command command = Command::kRpm, double delay = 0.0) {
  return ThrusterBank({t}, command, delay);
}

// Steps a one-thruster bank `steps` times with cmd(k); returns the rpm acting at each step.
std::vector<double> RpmTrace(ThrusterBank* bank, int steps, const std::function<double(int)>& cmd, double dt = kDt) {
  std::vector<double> out;
  for (int k = 0; k < steps; ++k) {
    const double c = cmd(k);
    bank->Step(k * dt, dt, &c);
    out.push_back(bank->rpm()[0]);
  }
  return out;
}

using testing::Catch;

// ------------------------------------------------------------ thrust curve

TEST(ThrusterModel, SteadyThrustEqualsTheCurveForEveryDynamics) {
  const double f_fwd = kForward * 1000.0 * 1000.0;  // 2.8126 N
  const double f_rev = kReverse * 1000.0 * 1000.0;  // -2.4304 N
  ASSERT_NEAR(f_fwd, 2.8126, 1e-12);
  ASSERT_NEAR(f_rev, -2.4304, 1e-12);
  for (const Thruster& t : {T200(Dynamics::kZeroOrder), T200(Dynamics::kFirstOrder, 0.2),
                            T200(Dynamics::kYoerger, 0.0, 1e-3)}) {
    for (const double rpm : {1000.0, -1000.0}) {
      ThrusterBank bank = One(t);
      RpmTrace(&bank, 20000, [&](int) { return rpm; });  // 20 s: 100 tau; Yoerger tanh(20)
      const double expected = rpm > 0 ? f_fwd : f_rev;
      EXPECT_NEAR(bank.rpm()[0], rpm, 1e-9 * 1000.0);
      EXPECT_NEAR(bank.thrust()[0], expected, 1e-11 * std::fabs(expected)) << "rpm " << rpm;
    }
  }
}

TEST(ThrusterModel, QuadraticCurveSignsAndRejectsWrongSigns) {
  const ThrustCurve c = ThrustCurve::Quadratic(kForward, kReverse);
  EXPECT_DOUBLE_EQ(c.Thrust(3200.0), 28.801024);
  EXPECT_DOUBLE_EQ(c.Thrust(-3200.0), -24.887296);
  EXPECT_EQ(c.Thrust(0.0), 0.0);
  EXPECT_THROW(ThrustCurve::Quadratic(kForward, 2.4304e-6), std::invalid_argument);  // reverse must be < 0
  EXPECT_THROW(ThrustCurve::Quadratic(-kForward, kReverse), std::invalid_argument);
}

// ------------------------------------------------------------ dynamics

TEST(ThrusterModel, FirstOrderReaches63PercentAtTheTimeConstant) {
  ThrusterBank bank = One(T200(Dynamics::kFirstOrder, 0.2));
  const std::vector<double> rpm = RpmTrace(&bank, 401, [](int) { return 1000.0; });
  // rpm[k] is n(k dt): exact discretisation, so n(tau) = 1 - e^-1 of the step.
  const double at_tau = rpm[200] / 1000.0;
  EXPECT_NEAR(at_tau, 1.0 - std::exp(-1.0), 1e-12);
  EXPECT_NEAR(at_tau, 0.632, 1e-3 * 0.632);
  EXPECT_GT(std::fabs(rpm[199] / 1000.0 - 0.632), 1e-3 * 0.632);  // one step early is visibly off
  EXPECT_NEAR(rpm[400] / 1000.0, 1.0 - std::exp(-2.0), 1e-12);
  EXPECT_EQ(rpm[0], 0.0);  // at rest when the step arrives
  // The same at a 10x coarser step: no discretisation error.
  ThrusterBank coarse = One(T200(Dynamics::kFirstOrder, 0.2));
  const std::vector<double> rc = RpmTrace(&coarse, 21, [](int) { return 1000.0; }, 0.01);
  EXPECT_NEAR(rc[20], rpm[200], 1e-9);
}

// RK4 with a fine step, as an independent reference for the Yoerger solution.
double YoergerRk4(double n, double s, double alpha, double T) {
  const int steps = 100000;
  const double h = T / steps;
  const auto f = [&](double x) { return alpha * (s * std::fabs(s) - x * std::fabs(x)); };
  for (int i = 0; i < steps; ++i) {
    const double k1 = f(n), k2 = f(n + 0.5 * h * k1), k3 = f(n + 0.5 * h * k2), k4 = f(n + h * k3);
    n += h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return n;
}

TEST(ThrusterModel, YoergerExactSolutionMatchesRk4OnEveryBranch) {
  const double alpha = 2e-4;  // 1/(RPM s): linearised time constant 1/(2 alpha n) = 1.25 s at 2000 RPM
  struct Case {
    double n0, s;
  };
  // tanh branch, sign crossing (tan then tanh), coth branch, decay to zero, held, reverse.
  for (const Case c : {Case{0, 2000}, Case{2000, -1500}, Case{3000, 1000}, Case{-500, 0}, Case{800, 800},
                       Case{-100, -3000}, Case{-2500, 700}}) {
    const double T = 0.8;
    const double ref = YoergerRk4(c.n0, c.s, alpha, T);
    const double one = marine::YoergerStep(c.n0, c.s, alpha, T);
    double many = c.n0;
    for (int k = 0; k < 800; ++k) many = marine::YoergerStep(many, c.s, alpha, T / 800);
    EXPECT_NEAR(one, ref, 1e-8 * 3000) << c.n0 << " -> " << c.s;
    EXPECT_NEAR(many, ref, 1e-8 * 3000) << c.n0 << " -> " << c.s;
    if (c.n0 == c.s) {
      EXPECT_EQ(one, c.s);  // held
    } else {
      EXPECT_GT(std::fabs(ref - c.n0), 30.0);   // it moved: the comparison means something
    }
  }
  // Quadratic rotor drag: faster at high speed. From rest to 90 % takes
  // atanh(0.9) / (alpha a): 4x shorter for a 4x larger set-point.
  const double t90_1000 = std::atanh(0.9) / (alpha * 1000), t90_4000 = std::atanh(0.9) / (alpha * 4000);
  EXPECT_NEAR(marine::YoergerStep(0, 1000, alpha, t90_1000), 900, 1e-9);
  EXPECT_NEAR(marine::YoergerStep(0, 4000, alpha, t90_4000), 3600, 1e-9);
}

// ------------------------------------------------------------ limits

TEST(ThrusterModel, SaturationAtMaxRpmHolds) {
  const Thruster t = T200();
  EXPECT_EQ(t.SetPoint(Command::kRpm, 5000), 3200);
  EXPECT_EQ(t.SetPoint(Command::kRpm, -5000), -3200);
  EXPECT_EQ(t.SetPoint(Command::kPercent, 150), 3200);
  EXPECT_EQ(t.SetPoint(Command::kPercent, -150), -3200);
  EXPECT_DOUBLE_EQ(t.SetPoint(Command::kPercent, 50), 1600);
  EXPECT_DOUBLE_EQ(t.SetPoint(Command::kPercent, -25), -800);
  EXPECT_EQ(t.SetPoint(Command::kThrust, 100), 3200);
  EXPECT_EQ(t.SetPoint(Command::kThrust, -100), -3200);
  EXPECT_DOUBLE_EQ(t.max_thrust(), 28.801024);
  EXPECT_DOUBLE_EQ(t.min_thrust(), -24.887296);

  // First order driven far past the limit: never above max_rpm, converges to it.
  ThrusterBank bank = One(T200(Dynamics::kFirstOrder, 0.2));
  const std::vector<double> rpm = RpmTrace(&bank, 5000, [](int) { return 1e6; });
  EXPECT_LE(*std::max_element(rpm.begin(), rpm.end()), 3200.0);
  EXPECT_NEAR(rpm.back(), 3200.0, 1e-6);
  EXPECT_NEAR(bank.thrust()[0], 28.801024, 1e-8);
  // Yoerger likewise, in reverse.
  ThrusterBank y = One(T200(Dynamics::kYoerger, 0, 1e-3));
  const std::vector<double> ry = RpmTrace(&y, 5000, [](int) { return -1e6; });
  EXPECT_GE(*std::min_element(ry.begin(), ry.end()), -3200.0);
  EXPECT_NEAR(ry.back(), -3200.0, 1e-6);
}

TEST(ThrusterModel, DeadZoneGivesZero) {
  Thruster t = T200();
  t.dead_zone = 100;
  ThrusterBank bank = One(t);
  for (const double c : {99.9, -99.9, 50.0, 0.0}) {
    bank.Step(0, kDt, &c);
    EXPECT_EQ(bank.rpm()[0], 0.0) << c;
    EXPECT_EQ(bank.thrust()[0], 0.0) << c;
  }
  double c = 100.0;
  bank.Step(0, kDt, &c);
  EXPECT_NEAR(bank.thrust()[0], kForward * 1e4, 1e-15);
  c = -150.0;
  bank.Step(0, kDt, &c);
  EXPECT_NEAR(bank.thrust()[0], kReverse * 150 * 150, 1e-15);
  // A thrust request whose RPM falls inside the dead zone gives nothing either:
  // 0.02 N needs 84.3 RPM.
  EXPECT_EQ(t.SetPoint(Command::kThrust, 0.02), 0.0);
  EXPECT_NEAR(t.SetPoint(Command::kThrust, 0.05), std::sqrt(0.05 / kForward), 1e-9);
}

TEST(ThrusterModel, DelayShiftsTheResponseByExactlyTheDelay) {
  // Zero order: a command step at t = 0.1 s acts from t = 0.15 s, not a step earlier.
  ThrusterBank z = One(T200(), Command::kRpm, 0.05);
  const std::vector<double> rz = RpmTrace(&z, 300, [](int k) { return k >= 100 ? 1000.0 : 0.0; });
  EXPECT_EQ(rz[149], 0.0);
  EXPECT_EQ(rz[150], 1000.0);

  // First order with an arbitrary command: the delayed trace is the undelayed one 50 steps later.
  const auto cmd = [](int k) { return 2500.0 * std::sin(2 * M_PI * 1.3 * k * kDt) + 300.0 * (k % 170 > 60); };
  ThrusterBank a = One(T200(Dynamics::kFirstOrder, 0.2), Command::kRpm, 0.0);
  ThrusterBank b = One(T200(Dynamics::kFirstOrder, 0.2), Command::kRpm, 0.05);
  const std::vector<double> ra = RpmTrace(&a, 2000, cmd), rb = RpmTrace(&b, 2000, cmd);
  double max_diff = 0.0, max_rpm = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double shifted = k >= 50 ? ra[k - 50] : 0.0;
    max_diff = std::max(max_diff, std::fabs(rb[k] - shifted));
    max_rpm = std::max(max_rpm, std::fabs(rb[k]));
  }
  EXPECT_GT(max_rpm, 1000.0);
  EXPECT_LE(max_diff, 1e-12 * max_rpm);

  // A delay between steps acts as the next whole step (zero-order hold of the command).
  ThrusterBank h = One(T200(), Command::kRpm, 0.0505);
  const std::vector<double> rh = RpmTrace(&h, 300, [](int k) { return k >= 100 ? 1000.0 : 0.0; });
  EXPECT_EQ(rh[150], 0.0);
  EXPECT_EQ(rh[151], 1000.0);

  // Reset forgets the history.
  h.Reset();
  const double c = 0.0;
  h.Step(0.2, kDt, &c);
  EXPECT_EQ(h.rpm()[0], 0.0);
}

// ------------------------------------------------------------ tables and inversion

TEST(ThrusterModel, TableInterpolatesLinearlyAndSaturatesAtItsEnds) {
  const ThrustCurve c = ThrustCurve::Table({-3000, -1000, 0, 1000, 3000}, {-20, -2, 0, 3, 25});
  EXPECT_DOUBLE_EQ(c.Thrust(2000), 14.0);
  EXPECT_DOUBLE_EQ(c.Thrust(-2000), -11.0);
  EXPECT_DOUBLE_EQ(c.Thrust(500), 1.5);
  EXPECT_DOUBLE_EQ(c.Thrust(-1000), -2.0);
  EXPECT_DOUBLE_EQ(c.Thrust(3000), 25.0);
  EXPECT_DOUBLE_EQ(c.Thrust(4000), 25.0);
  EXPECT_EQ(c.rotor_min(), -3000);
  EXPECT_EQ(c.rotor_max(), 3000);
  EXPECT_THROW(ThrustCurve::Table({0, 1000, 900}, {0, 1, 2}), std::invalid_argument);  // rpm not increasing
  EXPECT_THROW(ThrustCurve::Table({-1000, 0, 1000}, {0, 0, -1}), std::invalid_argument);  // thrust decreasing
}

TEST(ThrusterModel, ThrustCommandInversionRoundTrips) {
  const Thruster q = T200();
  for (const double f : {-24.0, -10.0, -0.5, 0.0, 0.5, 10.0, 28.8}) {
    const double n = q.SetPoint(Command::kThrust, f);
    EXPECT_NEAR(q.curve.Thrust(n), f, 1e-12 * std::max(1.0, std::fabs(f))) << f;
    EXPECT_EQ(n > 0, f > 0);
  }
  EXPECT_NEAR(q.SetPoint(Command::kThrust, 10.0), std::sqrt(10.0 / kForward), 1e-9);
  EXPECT_NEAR(q.SetPoint(Command::kThrust, -10.0), -std::sqrt(10.0 / -kReverse), 1e-9);

  // A table with a flat dead band: zero thrust maps to zero RPM, not to the band's edge.
  Thruster t;
  t.curve = ThrustCurve::Table({-3000, -100, 100, 3000}, {-20, 0, 0, 25});
  t.rotor_min = -3000;
  t.rotor_max = 3000;
  EXPECT_EQ(t.SetPoint(Command::kThrust, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(t.SetPoint(Command::kThrust, 1.0), 100.0 + 2900.0 / 25.0);
  for (const double f : {-19.0, -2.0, 1e-3, 1.0, 12.5, 25.0}) {
    const double n = t.SetPoint(Command::kThrust, f);
    EXPECT_NEAR(t.curve.Thrust(n), f, 1e-12 * 25) << f;
  }
  EXPECT_EQ(t.SetPoint(Command::kThrust, 99.0), 3000.0);
  EXPECT_EQ(t.SetPoint(Command::kThrust, -99.0), -3000.0);
}

TEST(ThrusterModel, ParsesT200StyleTables) {
  // pwm, rpm and kgf as in Blue Robotics' T200 data, plus an ignored column.
  const std::string csv =
      "# T200 at 16 V (excerpt)\n"
      "PWM, RPM, Current, thrust_kgf\n"
      "1100, -3200, 19.0, -4.0\n"
      "1300, -1600, 5.0, -1.0\n"
      "1475, 0, 0.0, 0\n"
      "1525, 0, 0.0, 0\n"
      "1700, 1600, 5.0, 1.2\n"
      "1900, 3200, 21.0, 5.0\n";
  const marine::ThrustTable table = marine::ParseThrustTable(csv);
  ASSERT_EQ(table.thrust.size(), 6u);
  EXPECT_DOUBLE_EQ(table.thrust[5], 5.0 * 9.80665);
  const marine::TableModel m = marine::MakeTableModel(table, 1500);
  ASSERT_TRUE(m.rotor_is_rpm);
  EXPECT_DOUBLE_EQ(m.curve.Thrust(2400), 3.1 * 9.80665);
  EXPECT_DOUBLE_EQ(m.curve.Thrust(-800), -0.5 * 9.80665);
  Thruster t;
  t.curve = m.curve;
  t.pwm = m.pwm;
  t.pwm_rotor = m.pwm_rotor;
  t.rotor_min = -3200;
  t.rotor_max = 3200;
  EXPECT_EQ(t.SetPoint(Command::kPwm, 1500), 0.0);  // inside the ESC dead band
  EXPECT_DOUBLE_EQ(t.SetPoint(Command::kPwm, 1800), 2400.0);
  EXPECT_DOUBLE_EQ(t.SetPoint(Command::kPwm, 1200), -2400.0);

  // pwm only: the rotor variable is pwm - neutral.
  const marine::TableModel p =
      marine::MakeTableModel(marine::ParseThrustTable("pwm,thrust\n1100,-40\n1500,0\n1900,50\n"), 1500);
  EXPECT_FALSE(p.rotor_is_rpm);
  EXPECT_DOUBLE_EQ(p.curve.Thrust(200), 25.0);
  EXPECT_EQ(p.curve.rotor_min(), -400);

  const auto bad = [](const std::string& text) {
    return Catch([&] { marine::MakeTableModel(marine::ParseThrustTable(text), 1500); });
  };
  EXPECT_NE(bad("rpm,current\n0,1\n1,2\n").find("thrust"), std::string::npos);
  EXPECT_NE(bad("rpm,thrust\n0,0\n1000,x\n").find("line 3"), std::string::npos);
  EXPECT_NE(bad("rpm,thrust\n0,0\n1000\n").find("cells"), std::string::npos);
  EXPECT_NE(bad("rpm,thrust\n3000,25\n-3000,-20\n0,0\n").find("decrease"), std::string::npos);
  EXPECT_NE(bad("rpm,thrust\n500,1\n3000,25\n").find("rest"), std::string::npos);   // range excludes 0
  EXPECT_NE(bad("rpm,thrust\n-3000,-20\n0,1\n3000,25\n").find("at rest"), std::string::npos);
  EXPECT_NE(bad("pwm,rpm,thrust\n1100,-3000,-20\n1100,0,0\n1900,3000,25\n").find("pwm"), std::string::npos);
}

TEST(ThrusterModel, RejectsNonFiniteCommands) {
  ThrusterBank bank = One(T200());
  const double c = std::nan("");
  EXPECT_THROW(bank.Step(0, kDt, &c), std::domain_error);
}

// ------------------------------------------------------------ wrench assembly

TEST(ThrusterModel, WrenchIsTheConfigurationMatrixTimesThrust) {
  Thruster a = T200(), b = T200();
  a.position = Eigen::Vector3d(1, 0, 0);
  a.direction = Eigen::Vector3d(0, 1, 0);  // yaw +1 per N
  b.position = Eigen::Vector3d(0, 0, 1);
  b.direction = Eigen::Vector3d(1, 0, 0);  // below CO pushing forward: pitch +1 per N
  const marine::ConfigurationMatrix T = marine::MakeConfigurationMatrix({a, b});
  marine::Vector6d ca, cb;
  ca << 0, 1, 0, 0, 0, 1;
  cb << 1, 0, 0, 0, 1, 0;
  EXPECT_EQ(T.col(0), ca);
  EXPECT_EQ(T.col(1), cb);
  const marine::Vector6d w = marine::BodyWrench(T, Eigen::Vector2d(2, 3));
  marine::Vector6d expected;
  expected << 3, 2, 0, 0, 3, 2;
  EXPECT_EQ(w, expected);

  // Through a bank: the wrench of the acting thrusts.
  ThrusterBank bank({a, b}, Command::kThrust, 0.0);
  const double cmd[2] = {2.0, 3.0};
  const marine::Vector6d wb = bank.Step(0, kDt, cmd);
  EXPECT_NEAR((wb - expected).norm(), 0.0, 1e-12);
}

// ------------------------------------------------------- the thruster configuration reader

// A model the reader sees only through its blocks and two lookups (the way the
// host shows it to the plugin): two thruster joints j1, j2 on links l1, l2.
marine::ThrusterModelView TwoThrusterModel(const std::string& block, std::vector<int> lines = {}) {
  marine::ThrusterModelView m;
  m.path = "/models/two.urdf";
  m.blocks.push_back({block, std::move(lines)});
  m.joint_child = [](const std::string& j) -> std::optional<std::string> {
    if (j == "j1") return std::string("l1");
    if (j == "j2") return std::string("l2");
    return std::nullopt;
  };
  m.link = [](const std::string& l) -> std::optional<marine::LinkPose> {
    marine::LinkPose p;
    if (l == "l1") p.position = Eigen::Vector3d(1, 0, 0), p.axis = Eigen::Vector3d(0, 0, 2);  // normalised by the reader
    else if (l == "l2") p.position = Eigen::Vector3d(0, 1, 0), p.axis = Eigen::Vector3d(1, 0, 0);
    else return std::nullopt;
    return p;
  };
  return m;
}

const char* const kTwoBlock =
    "<gazebo>\n"
    "  <plugin filename=\"fathom-thrusters\" name=\"fathom::Thrusters\">\n"
    "    <thruster joint=\"j1\"/>\n"
    "    <thruster joint=\"j2\"/>\n"
    "    <max_rpm>3000</max_rpm>\n"
    "    <forward_coefficient>2e-6</forward_coefficient>\n"
    "    <reverse_coefficient>-1e-6</reverse_coefficient>\n"
    "  </plugin>\n"
    "</gazebo>\n";

TEST(ThrusterConfig, ReadsTheBlockThroughTheLookupsWithOverrides) {
  marine::ThrusterOverrides o;
  o.Set("command", "thrust");
  o.Set("dead_zone", "10");
  const marine::ThrusterConfig c = marine::ReadThrusterConfig(TwoThrusterModel(kTwoBlock), o);
  ASSERT_EQ(c.thrusters.size(), 2u);
  EXPECT_EQ(c.joints, (std::vector<std::string>{"j1", "j2"}));
  EXPECT_EQ(c.command, Command::kThrust);
  EXPECT_EQ(c.delay, 0.0);
  const Thruster& t1 = c.thrusters[0];
  EXPECT_EQ(t1.position, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(t1.direction, Eigen::Vector3d(0, 0, 1));
  EXPECT_EQ(c.thrusters[1].direction, Eigen::Vector3d(1, 0, 0));
  EXPECT_EQ(t1.rotor_min, -3000.0);
  EXPECT_EQ(t1.rotor_max, 3000.0);
  EXPECT_EQ(t1.dead_zone, 10.0);
  EXPECT_EQ(t1.dynamics, Dynamics::kZeroOrder);
  EXPECT_DOUBLE_EQ(t1.max_thrust(), 2e-6 * 3000 * 3000);
  EXPECT_DOUBLE_EQ(t1.min_thrust(), -1e-6 * 3000 * 3000);
  // An override replaces the block's value for every thruster; a joint list replaces the block's.
  o.Set("max_rpm", "2000", 12);
  o.joints.push_back({"thruster.joint", "j2", 13});
  const marine::ThrusterConfig d = marine::ReadThrusterConfig(TwoThrusterModel(kTwoBlock), o);
  ASSERT_EQ(d.joints, (std::vector<std::string>{"j2"}));
  EXPECT_EQ(d.thrusters[0].rotor_max, 2000.0);
}

// The error of `f`: ThrusterConfigError, else a test failure.
marine::ThrusterConfigError ConfigError(const std::function<void()>& f) {
  try {
    f();
  } catch (const marine::ThrusterConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ThrusterConfigError";
  return marine::ThrusterConfigError(marine::ThrusterConfigError::Source::kModel, "", 0, "");
}

TEST(ThrusterConfig, ErrorsNameTheUrdfLineOrTheOverride) {
  // The block as if it started on line 41 of the URDF: element k's line is 40 + its line in the text.
  std::string bad = kTwoBlock;
  bad.replace(bad.find("3000"), 4, "fast");
  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.Parse(bad.c_str()), tinyxml2::XML_SUCCESS);
  std::vector<int> lines = marine::ElementLines(doc.RootElement());
  for (int& l : lines) l += 40;
  marine::ThrusterConfigError e =
      ConfigError([&] { marine::ReadThrusterConfig(TwoThrusterModel(bad, lines), marine::ThrusterOverrides()); });
  EXPECT_EQ(e.source(), marine::ThrusterConfigError::Source::kModel);
  EXPECT_STREQ(e.what(), "/models/two.urdf:45: fathom::Thrusters block, <max_rpm>: expected a number, got 'fast'");
  // Without lines (the plugin host's blocks) the message names the file alone.
  e = ConfigError([&] { marine::ReadThrusterConfig(TwoThrusterModel(bad), marine::ThrusterOverrides()); });
  EXPECT_EQ(std::string(e.what()).rfind("/models/two.urdf: fathom::Thrusters block, <max_rpm>:", 0), 0u) << e.what();

  // An override: its key and line, the message about the value.
  marine::ThrusterOverrides o;
  o.Set("max_rpm", "-5", 7);
  e = ConfigError([&] { marine::ReadThrusterConfig(TwoThrusterModel(kTwoBlock), o); });
  EXPECT_EQ(e.source(), marine::ThrusterConfigError::Source::kOverride);
  EXPECT_EQ(e.key(), "max_rpm");
  EXPECT_EQ(e.line(), 7);
  EXPECT_STREQ(e.what(), "expected max_rpm > 0, got -5");
  marine::ThrusterOverrides typo;
  typo.Set("maxrpm", "1", 3);
  e = ConfigError([&] { marine::ReadThrusterConfig(TwoThrusterModel(kTwoBlock), typo); });
  EXPECT_EQ(e.key(), "maxrpm");
  EXPECT_NE(std::string(e.what()).find("did you mean 'max_rpm'"), std::string::npos) << e.what();

  // A joint the model lacks: the line of its <thruster> element.
  std::string missing = kTwoBlock;
  missing.replace(missing.find("\"j2\""), 4, "\"j9\"");
  ASSERT_EQ(doc.Parse(missing.c_str()), tinyxml2::XML_SUCCESS);
  e = ConfigError([&] {
    marine::ReadThrusterConfig(TwoThrusterModel(missing, marine::ElementLines(doc.RootElement())),
                               marine::ThrusterOverrides());
  });
  EXPECT_STREQ(e.what(), "/models/two.urdf:4: thruster 2 (joint 'j9'): the model has no such joint");
  // No thrusters at all.
  marine::ThrusterModelView bare = TwoThrusterModel("<gazebo/>");
  e = ConfigError([&] { marine::ReadThrusterConfig(bare, marine::ThrusterOverrides()); });
  EXPECT_EQ(std::string(e.what()).rfind("/models/two.urdf: no thrusters:", 0), 0u) << e.what();
}

// ------------------------------------------------------------ the plugin in a world

std::string World(const std::string& plugin, const std::string& model = "@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf",
                  double duration = 10.0) {
  return "<world name=\"thrusters_test\">\n"
         "  <physics step=\"0.001\" duration=\"" + std::to_string(duration) + "\"/>\n"
         "  <vehicle name=\"rov\" model=\"" + model + "\">\n"
         "    " + plugin + "\n"
         "  </vehicle>\n"
         "</world>\n";
}

// The test's way to be the allocator: write the bus signal directly.
double* Command8(const testing::Built& b) {
  return const_cast<double*>(b.sim->signal(0, "thruster_cmd"));
}

TEST(ThrustersPlugin, BlueRovOpposedPairsGivePureSurgeWithoutYaw) {
  testing::Built b = testing::BuildWorld(World("<plugin file=\"thrusters\" command=\"thrust\" dynamics=\"zero_order\"/>"));
  ASSERT_NE(b.sim->signal(0, "thruster_cmd"), nullptr);
  double* cmd = Command8(b);
  // VEHICLES.md: T1, T2 push forward-ish, T3, T4 aft-ish for positive thrust.
  const double f = 10.0;
  const double values[8] = {f, f, -f, -f, 0, 0, 0, 0};
  std::copy(values, values + 8, cmd);
  ASSERT_TRUE(b.sim->Step());
  const double* thrust = b.sim->signal(0, "thruster_thrust");
  for (int i = 0; i < 8; ++i) EXPECT_NEAR(thrust[i], values[i], 1e-12) << i;  // inversion round trip
  const double* rpm = b.sim->signal(0, "thruster_rpm");
  EXPECT_NEAR(rpm[0], std::sqrt(f / kForward), 1e-9);
  EXPECT_NEAR(rpm[2], -std::sqrt(f / -kReverse), 1e-9);  // more RPM in reverse for the same thrust

  const double* w = b.sim->signal(0, FATHOM_SIG_WRENCH);
  const double X = 4.0 * f / std::sqrt(2.0);  // 28.284 N
  EXPECT_NEAR(w[FATHOM_TX], X, 1e-12);
  EXPECT_NEAR(w[FATHOM_TY], 0.0, 1e-12);
  EXPECT_NEAR(w[FATHOM_TZ], 0.0, 1e-12);
  EXPECT_NEAR(w[FATHOM_TK], 0.0, 1e-12);
  EXPECT_NEAR(w[FATHOM_TN], 0.0, 1e-12);                // no yaw
  EXPECT_NEAR(w[FATHOM_TM], 0.0725 * X, 1e-12);         // thrusters 7.25 cm below CO: bow up
  // And it reaches the physics: nu_dot = M_RB^-1 tau at rest (CoG at CO).
  const double* accel = b.sim->signal(0, FATHOM_SIG_ACCEL);
  EXPECT_NEAR(accel[0], X / 11.5, 1e-9);
  EXPECT_NEAR(accel[4], 0.0725 * X / 0.245, 1e-9);
  EXPECT_NEAR(accel[5], 0.0, 1e-12);
}

TEST(ThrustersPlugin, BlueRovConfigurationMatrixFromTheUrdf) {
  testing::Built b = testing::BuildWorld(World("<plugin file=\"thrusters\"/>"));
  const double* g = b.sim->signal(0, "thruster_geometry");
  ASSERT_NE(g, nullptr);
  std::vector<Thruster> th(8);
  for (int i = 0; i < 8; ++i) {
    th[i].position = Eigen::Vector3d(g[6 * i], g[6 * i + 1], g[6 * i + 2]);
    th[i].direction = Eigen::Vector3d(g[6 * i + 3], g[6 * i + 4], g[6 * i + 5]);
  }
  const marine::ConfigurationMatrix T = marine::MakeConfigurationMatrix(th);
  // Yaw row of T1..T4: N_i = x_i d_y - y_i d_x, arms 0.1355 + 0.1 and 0.1475 + 0.1 at 45 deg.
  const double c = 1.0 / std::sqrt(2.0);
  const double exact[4] = {-0.2355 * c, 0.2355 * c, 0.2475 * c, -0.2475 * c};
  const double vehicles_md[4] = {-0.1665, 0.1665, 0.175, -0.175};  // 4 significant digits there
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(T(5, i), exact[i], 1e-9) << "T" << i + 1;
    EXPECT_NEAR(T(5, i), vehicles_md[i], 5e-5) << "T" << i + 1;
  }
  // The whole 6x8 matrix of models/bluerov2_heavy/README.md (4 decimals).
  const double readme[6][8] = {{0.7071, 0.7071, -0.7071, -0.7071, 0, 0, 0, 0},
                               {-0.7071, 0.7071, -0.7071, 0.7071, 0, 0, 0, 0},
                               {0, 0, 0, 0, -1, -1, -1, -1},
                               {0.0513, -0.0513, 0.0513, -0.0513, -0.22, 0.22, -0.22, 0.22},
                               {0.0513, 0.0513, -0.0513, -0.0513, 0.12, 0.12, -0.12, -0.12},
                               {-0.1665, 0.1665, 0.1750, -0.1750, 0, 0, 0, 0}};
  for (int r = 0; r < 6; ++r)
    for (int k = 0; k < 8; ++k) EXPECT_NEAR(T(r, k), readme[r][k], 6e-5) << r << "," << k;

  const double* lim = b.sim->signal(0, "thruster_limits");
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(lim[2 * i], -24.887296, 1e-9);
    EXPECT_NEAR(lim[2 * i + 1], 28.801024, 1e-9);
  }
  const std::vector<std::string> cols = b.sim->log_columns(0);
  for (int i = 1; i <= 8; ++i)
    for (const std::string& name : {"rpm_" + std::to_string(i), "thrust_" + std::to_string(i)})
      EXPECT_NE(std::find(cols.begin(), cols.end(), name), cols.end()) << name;
}

TEST(ThrustersPlugin, UrdfDefaultsGiveFirstOrderRpmCommands) {
  // The URDF block: first order, tau 0.2 s, command in RPM.
  testing::Built b = testing::BuildWorld(World("<plugin file=\"thrusters\"/>"));
  double* cmd = Command8(b);
  for (int i = 4; i < 8; ++i) cmd[i] = 1000.0;  // the four vertical thrusters
  for (int k = 0; k <= 200; ++k) ASSERT_TRUE(b.sim->Step());
  const double* rpm = b.sim->signal(0, "thruster_rpm");
  const double n = 1000.0 * (1.0 - std::exp(-1.0));  // t = tau
  for (int i = 4; i < 8; ++i) EXPECT_NEAR(rpm[i], n, 1e-9) << i;
  EXPECT_EQ(rpm[0], 0.0);
  const double* w = b.sim->signal(0, FATHOM_SIG_WRENCH);
  EXPECT_NEAR(w[FATHOM_TZ], -4.0 * kForward * n * n, 1e-9);  // up is -Z
  for (const int k : {FATHOM_TX, FATHOM_TY, FATHOM_TK, FATHOM_TM, FATHOM_TN}) EXPECT_NEAR(w[k], 0.0, 1e-12) << k;
}

TEST(ThrustersPlugin, PercentCommandAndWorldOverrides) {
  testing::Built b = testing::BuildWorld(World(
      "<plugin file=\"thrusters\" command=\"percent\" max_rpm=\"3000\" dynamics=\"zero_order\" dead_zone=\"200\"/>"));
  double* cmd = Command8(b);
  cmd[0] = 50.0;   // 1500 RPM
  cmd[1] = -50.0;  // -1500 RPM
  cmd[2] = 5.0;    // 150 RPM: inside the dead zone
  cmd[3] = 120.0;  // saturates at 3000
  ASSERT_TRUE(b.sim->Step());
  const double* rpm = b.sim->signal(0, "thruster_rpm");
  const double* thrust = b.sim->signal(0, "thruster_thrust");
  EXPECT_DOUBLE_EQ(rpm[0], 1500.0);
  EXPECT_DOUBLE_EQ(rpm[1], -1500.0);
  EXPECT_EQ(rpm[2], 0.0);
  EXPECT_DOUBLE_EQ(rpm[3], 3000.0);
  EXPECT_NEAR(thrust[0], kForward * 1500 * 1500, 1e-12);
  EXPECT_NEAR(thrust[1], kReverse * 1500 * 1500, 1e-12);
  const double* lim = b.sim->signal(0, "thruster_limits");
  EXPECT_NEAR(lim[1], kForward * 9e6, 1e-12);
}

TEST(ThrustersPlugin, TableFromTheWorldFileWithPwmCommands) {
  const std::string dir = testing::TempDir("thrusters_table");
  std::ofstream(dir + "/t200.csv") << "pwm,rpm,thrust_kgf\n"
                                      "1100,-3200,-4.0\n1475,0,0\n1525,0,0\n1900,3200,5.0\n";
  testing::Built b = testing::BuildWorld(World("<plugin file=\"thrusters\" table=\"" + dir +
                                               "/t200.csv\" command=\"pwm\" dynamics=\"zero_order\"/>"));
  double* cmd = Command8(b);
  for (int i = 0; i < 8; ++i) cmd[i] = 1500.0;
  cmd[4] = 1900.0;
  cmd[5] = 1712.5;  // half way: 1600 RPM, 2.5 kgf
  ASSERT_TRUE(b.sim->Step());
  const double* rpm = b.sim->signal(0, "thruster_rpm");
  const double* thrust = b.sim->signal(0, "thruster_thrust");
  EXPECT_EQ(rpm[0], 0.0);
  EXPECT_DOUBLE_EQ(rpm[4], 3200.0);
  EXPECT_DOUBLE_EQ(rpm[5], 1600.0);
  EXPECT_NEAR(thrust[4], 5.0 * 9.80665, 1e-12);
  EXPECT_NEAR(thrust[5], 2.5 * 9.80665, 1e-12);
  const double* lim = b.sim->signal(0, "thruster_limits");
  EXPECT_NEAR(lim[0], -4.0 * 9.80665, 1e-12);

  // A table narrower than the URDF's max_rpm (3200) is an error, not a silent clip.
  std::ofstream(dir + "/narrow.csv") << "rpm,thrust\n-3000,-20\n0,0\n3000,25\n";
  const std::string m = Catch([&] { testing::BuildWorld(World("<plugin file=\"thrusters\" table=\"" + dir + "/narrow.csv\"/>")); });
  EXPECT_NE(m.find("max_rpm"), std::string::npos) << m;
  EXPECT_NE(m.find("3200"), std::string::npos) << m;
  testing::BuildWorld(World("<plugin file=\"thrusters\" max_rpm=\"3000\" table=\"" + dir + "/narrow.csv\"/>"));
}

// A URDF with gz-sim Thruster blocks only (no fathom block).
std::string GzModel(const std::string& dir) {
  const std::string path = dir + "/gz_only.urdf";
  std::ofstream(path) << R"(<?xml version="1.0"?>
<robot name="gz_only">
  <link name="base_link">
    <inertial><mass value="10"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="prop_a"/>
  <joint name="prop_a_joint" type="continuous">
    <parent link="base_link"/><child link="prop_a"/>
    <origin xyz="-0.5 0.2 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <link name="prop_b"/>
  <joint name="prop_b_joint" type="continuous">
    <parent link="base_link"/><child link="prop_b"/>
    <origin xyz="-0.5 -0.2 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
  </joint>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <joint_name>prop_a_joint</joint_name>
      <thrust_coefficient>7.6877e-3</thrust_coefficient>
      <fluid_density>1000</fluid_density>
      <propeller_diameter>0.076</propeller_diameter>
      <max_thrust_cmd>20</max_thrust_cmd>
      <min_thrust_cmd>-10</min_thrust_cmd>
    </plugin>
  </gazebo>
  <gazebo>
    <plugin filename="gz-sim-thruster-system" name="gz::sim::systems::Thruster">
      <joint_name>prop_b_joint</joint_name>
      <thrust_coefficient>-7.6877e-3</thrust_coefficient>
      <propeller_diameter>0.076</propeller_diameter>
    </plugin>
  </gazebo>
</robot>
)";
  return path;
}

TEST(ThrustersPlugin, ReadsGzSimThrusterBlocksWithoutAFathomBlock) {
  const std::string dir = testing::TempDir("thrusters_gz");
  testing::Built b = testing::BuildWorld(World("<plugin file=\"thrusters\"/>", GzModel(dir)));
  // F = Ct rho D^4 w|w|, w = 2 pi n / 60: the BlueROV README's 7.6877e-3 is 2.8126e-6 N/RPM^2.
  const double k = 7.6877e-3 * 1000 * std::pow(0.076, 4) * std::pow(2 * M_PI / 60, 2);
  EXPECT_NEAR(k, kForward, 1e-4 * kForward);
  const double* lim = b.sim->signal(0, "thruster_limits");
  EXPECT_NEAR(lim[0], -10.0, 1e-9);   // min_thrust_cmd
  EXPECT_NEAR(lim[1], 20.0, 1e-9);    // max_thrust_cmd
  EXPECT_NEAR(lim[2], -1000.0, 1e-9); // gz-sim defaults
  EXPECT_NEAR(lim[3], 1000.0, 1e-9);
  double* cmd = const_cast<double*>(b.sim->signal(0, "thruster_cmd"));
  cmd[0] = 1000.0;
  cmd[1] = -1000.0;  // a counter-rotating propeller (negative Ct) still pushes along +axis for positive thrust
  ASSERT_TRUE(b.sim->Step());  // zero-order, as gz-sim
  const double* thrust = b.sim->signal(0, "thruster_thrust");
  EXPECT_NEAR(thrust[0], k * 1e6, 1e-12);
  EXPECT_NEAR(thrust[1], -k * 1e6, 1e-12);
  const double* w = b.sim->signal(0, FATHOM_SIG_WRENCH);
  EXPECT_NEAR(w[FATHOM_TX], 0.0, 1e-12);
  // FRD: prop_a at y = -0.2 (port) pushing forward, prop_b at y = +0.2 pushing aft: N = -y F_x summed.
  EXPECT_NEAR(w[FATHOM_TN], 0.2 * k * 1e6 * 2, 1e-12);
}

TEST(ThrustersPlugin, RejectsBadConfigurationNamingTheKey) {
  const auto err = [](const std::string& plugin) {
    return Catch([&] { testing::BuildWorld(World(plugin)); });
  };
  std::string m = err("<plugin file=\"thrusters\" dynamics=\"second_order\"/>");
  EXPECT_NE(m.find("dynamics"), std::string::npos) << m;
  EXPECT_NE(m.find("first_order"), std::string::npos) << m;
  EXPECT_NE(m.find("world.world:"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" dynamics=\"yoerger\"/>");
  EXPECT_NE(m.find("alpha"), std::string::npos) << m;
  EXPECT_EQ(err("<plugin file=\"thrusters\" dynamics=\"yoerger\" alpha=\"1e-3\"/>"), "");

  m = err("<plugin file=\"thrusters\" dynamics=\"zero_order\" time_constant=\"0.1\"/>");
  EXPECT_NE(m.find("time_constant"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" time_constant=\"-0.1\"/>");
  EXPECT_NE(m.find("time_constant"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" reverse_coefficient=\"2.4304e-6\"/>");
  EXPECT_NE(m.find("reverse_coefficient"), std::string::npos) << m;
  EXPECT_NE(m.find("< 0"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" command=\"newtons\"/>");
  EXPECT_NE(m.find("command"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" command=\"pwm\"/>");
  EXPECT_NE(m.find("pwm column"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\"><thruster joint=\"thruster9_joint\"/></plugin>");
  EXPECT_NE(m.find("thruster9_joint"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" table=\"no_such_table.csv\"/>");
  EXPECT_NE(m.find("cannot read"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" max_rpms=\"3000\"/>");
  EXPECT_NE(m.find("max_rpm"), std::string::npos) << m;

  m = err("<plugin file=\"thrusters\" delay=\"-1\"/>");
  EXPECT_NE(m.find("delay"), std::string::npos) << m;

  // Running below the physics rate would drop the thrust on the skipped steps.
  m = Catch([&] {
    testing::Built b = testing::BuildWorld(World("<plugin file=\"thrusters\" rate=\"100\"/>"));
    b.sim->Step();
  });
  EXPECT_NE(m.find("physics rate"), std::string::npos) << m;
}

TEST(ThrustersPlugin, WorldThrusterListSelectsJointsInOrder) {
  testing::Built b = testing::BuildWorld(World(
      "<plugin file=\"thrusters\" dynamics=\"zero_order\"><thruster joint=\"thruster3_joint\"/>"
      "<thruster joint=\"thruster1_joint\"/></plugin>"));
  const double* g = b.sim->signal(0, "thruster_geometry");
  ASSERT_EQ(b.sim->spec().vehicles.size(), 1u);
  EXPECT_NEAR(g[0], -0.1475, 1e-12);  // thruster 1 is now T3
  EXPECT_NEAR(g[6], 0.1355, 1e-12);   // thruster 2 is T1
  EXPECT_NEAR(g[3], -1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(g[4], -1.0 / std::sqrt(2.0), 1e-12);
  const std::vector<std::string> cols = b.sim->log_columns(0);
  EXPECT_NE(std::find(cols.begin(), cols.end(), "rpm_2"), cols.end());
  EXPECT_EQ(std::find(cols.begin(), cols.end(), "rpm_3"), cols.end());
}

}  // namespace
}  // namespace fathom
