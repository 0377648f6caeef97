// smc_improved (thesis §4.2, §5.2.2) and the shared helpers in
// controllers/smc_common: pure-law tests call the headers directly; world
// tests run the plugin on the thesis's planar 3-DOF model (mode="planar",
// eq. 3.16) of MEDUSA and the BlueROV2 Heavy with the references plugin.
#include <fathom/marine/channel_stats.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "controllers/smc_common/discrete.h"
#include "controllers/smc_common/model3dof.h"
#include "controllers/smc_common/reference_rates.h"
#include "controllers/smc_common/switching.h"
#include "controllers/smc_improved/smc_improved_law.h"
#include "support/log_table.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using smc::ImprovedSmc;
using smc::ImprovedSmcGains;
using smc::Model3Dof;
using smc::PlanarReference;
using smc::PlanarState;
using smc::ReferenceRates;

constexpr double kPi = 3.14159265358979323846;

// ---------------------------------------------------------------- helpers

using Log = testing::LogTable;
using testing::MaxAbs;
double Mean(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return v.empty() ? 0.0 : s / static_cast<double>(v.size());
}
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }
double Max(const std::vector<double>& v) { return *std::max_element(v.begin(), v.end()); }

struct Result {
  Log log;
  std::map<std::string, double> metrics;  // of the plugin named `plugin`
};


Result RunWorldLog(const std::string& xml, const std::string& vehicle = "m", const std::string& plugin = "smc_improved") {
  testing::Built b = testing::BuildWorld(xml);
  const std::string dir = testing::TempDir("smc_improved");
  b.sim->OpenLogs(dir);
  b.sim->Run();
  b.sim->FlushLogs();
  Result r;
  r.log = testing::ReadLogCsv(dir + "/" + vehicle + ".csv");
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  const auto& m = b.sim->metrics();
  if (m.count(vehicle) && m.at(vehicle).count(plugin)) r.metrics = m.at(vehicle).at(plugin);
  return r;
}

// A planar vehicle (thesis eq. 3.16) with hydrodynamics, the references
// plugin and one controller element. Log rows at the controller's rate, so
// every row is one controller update.
std::string Num(double v) { char b[32]; std::snprintf(b, sizeof b, "%.17g", v); return b; }

std::string PlanarWorld(const std::string& controller, const std::string& refs, double duration, double log_rate,
                        const std::string& model = "medusa", const std::string& world_extra = "",
                        const std::string& pose = "", const std::string& vehicle = "m") {
  return "<world name=\"smc\">\n"
         "  <physics step=\"0.001\" duration=\"" + Num(duration) + "\"/>\n"
         "  <log rate=\"" + Num(log_rate) + "\"/>\n"
         "  <vehicle name=\"" + vehicle + "\" model=\"@MODELS@/" + model + "/" + model + ".urdf\" mode=\"planar\">\n" +
         (pose.empty() ? "" : "    <pose rpy=\"" + pose + "\"/>\n") +
         "    <plugin file=\"hydrodynamics\"/>\n"
         "    <plugin file=\"references\">" + refs + "</plugin>\n"
         "    " + controller + "\n"
         "  </vehicle>\n" + world_extra +
         "</world>\n";
}

const char* kStepRefs = R"(<step at="0" u="0.5" v="0" yaw="0.5"/>)";
const char* kTable53 =
    R"(<surge lambda="0.3" epsilon="0.02" k_c="0.8" mu="1"/><sway lambda="0.3" epsilon="0.02" k_c="0.8" mu="1"/>)"
    R"(<yaw lambda="1.2" epsilon="0.1" k_c="1.8" mu="1"/>)";

Model3Dof Medusa() { return Model3Dof::FromSname(smc::MedusaModel()); }

// ------------------------------------------------------ shared pure helpers

TEST(SmcCommon, SignIsPlusOneAtZeroAndSatRelayFollowEq227Eq228) {
  EXPECT_EQ(smc::Sign(0.0), 1.0);
  EXPECT_EQ(smc::Sign(-0.0), 1.0);
  EXPECT_EQ(smc::Sign(-1e-300), -1.0);
  EXPECT_EQ(smc::Sign(1e-300), 1.0);
  EXPECT_EQ(smc::Sat(0.5, 0.01), 1.0);
  EXPECT_EQ(smc::Sat(-0.5, 0.01), -1.0);
  EXPECT_DOUBLE_EQ(smc::Sat(0.004, 0.01), 0.4);
  EXPECT_DOUBLE_EQ(smc::Sat(-0.01, 0.01), -1.0);  // the boundary belongs to the linear zone
  EXPECT_DOUBLE_EQ(smc::Relay(0.3, 0.1), 0.75);
  EXPECT_DOUBLE_EQ(smc::Relay(-0.3, 0.1), -0.75);
  EXPECT_EQ(smc::Relay(0.0, 0.1), 0.0);
  EXPECT_NEAR(smc::Relay(1.0, 1e-9), 1.0, 1e-8);  // eq. 2.29: -> sgn as delta -> 0
  EXPECT_EQ(smc::Switch(smc::Switching::kSign, 0.0, 0.1), 1.0);
  EXPECT_DOUBLE_EQ(smc::Switch(smc::Switching::kSat, 0.05, 0.1), 0.5);
  EXPECT_DOUBLE_EQ(smc::Switch(smc::Switching::kRelay, 0.1, 0.1), 0.5);
}

TEST(SmcCommon, YawErrorWrapEq52) {
  // The thesis's cases: angles in [0, 2 pi) (Farol) or (-pi, pi] (fathom).
  EXPECT_NEAR(smc::YawErrorEq52(3.0, -3.0), 6.0 - 2 * kPi, 1e-15);   // across +-pi: the short way
  EXPECT_NEAR(smc::YawErrorEq52(-3.0, 3.0), 2 * kPi - 6.0, 1e-15);
  EXPECT_NEAR(smc::YawErrorEq52(0.1, 6.2), 0.1 - 6.2 + 2 * kPi, 1e-15);  // [0, 2 pi) convention
  EXPECT_NEAR(smc::YawErrorEq52(6.2, 0.1), 6.1 - 2 * kPi, 1e-15);
  EXPECT_EQ(smc::YawErrorEq52(0.3, 0.1), 0.3 - 0.1);  // no wrap needed: unchanged
  EXPECT_EQ(smc::YawErrorEq52(0.1, 0.3), 0.1 - 0.3);
  EXPECT_EQ(smc::YawErrorEq52(0.5, 0.5), 0.0);      // sgn(0) = +1: |0| < |0 - 2pi|, keeps 0
  EXPECT_EQ(smc::YawErrorEq52(kPi, 0.0), kPi);      // a tie keeps e0
  EXPECT_EQ(smc::YawErrorEq52(-kPi, 0.0), -kPi);
  // WrapYawError is eq. 5.2 for |e0| < 2 pi ...
  for (double e0 = -6.28; e0 <= 6.28; e0 += 0.0137) EXPECT_EQ(smc::WrapAngle(e0), smc::YawErrorEq52(e0, 0.0)) << e0;
  // ... and also handles several turns (references that wind up), which eq. 5.2 does not.
  EXPECT_NEAR(smc::WrapYawError(0.2 + 6 * kPi, 0.0), 0.2, 1e-12);
  EXPECT_NEAR(smc::WrapYawError(-0.2, 4 * kPi), -0.2, 1e-12);
  EXPECT_NEAR(smc::YawErrorEq52(0.2 + 6 * kPi, 0.0), 0.2 + 4 * kPi, 1e-12);  // one turn only
  for (double e0 = -20.0; e0 <= 20.0; e0 += 0.1) {
    const double e = smc::WrapAngle(e0);
    EXPECT_LE(std::fabs(e), kPi + 1e-12);
    EXPECT_NEAR(std::remainder(e - e0, 2 * kPi), 0.0, 1e-12);
  }
}

TEST(SmcCommon, TrapezoidIntegralEq53AndBackwardDifferenceEq54) {
  EXPECT_DOUBLE_EQ(smc::TrapezoidIncrement(1.0, 3.0, 0.1), 0.2);
  EXPECT_DOUBLE_EQ(smc::BackwardDifference(3.0, 1.0, 0.1), 20.0);
  // Trapezoid rule on t^2 over [0, 1] with h = 0.1: 1/3 + h^2/6 exactly.
  double sum = 0.0;
  for (int k = 1; k <= 10; ++k) sum += smc::TrapezoidIncrement(std::pow(0.1 * (k - 1), 2), std::pow(0.1 * k, 2), 0.1);
  EXPECT_NEAR(sum, 1.0 / 3.0 + 0.01 / 6.0, 1e-14);
}

TEST(SmcCommon, LowPassFilterIsTheThesisMatchedZFilter) {
  // y <- (y - x) e^(-dt w_c) + x, w_c = 2 pi / mu, y(0) = 0: step response x (1 - p^k).
  const double mu = 0.8, dt = 0.1, p = std::exp(-dt * 2 * kPi / mu);
  smc::LowPassFilter f(mu);
  for (int k = 1; k <= 20; ++k) EXPECT_NEAR(f.Update(-3.849, dt), -3.849 * (1.0 - std::pow(p, k)), 1e-13) << k;
  // Cut-off 1/mu Hz: the gain of the continuous filter 1/(1 + s/w_c) at f = 1/mu Hz is 1/sqrt(2).
  smc::LowPassFilter g(mu);
  double peak = 0.0;
  const double h = 1e-4, f_hz = 1.0 / mu;
  for (int k = 0; k < 200000; ++k) {
    const double y = g.Update(std::sin(2 * kPi * f_hz * k * h), h);
    if (k > 150000) peak = std::max(peak, std::fabs(y));
  }
  EXPECT_NEAR(peak, 1.0 / std::sqrt(2.0), 2e-3);
  g.Reset();
  EXPECT_EQ(g.output(), 0.0);
}

TEST(SmcCommon, ReferenceRatesByBackwardDifference) {
  smc::ReferenceRateEstimator d(smc::RateSource::kDifference);
  const double dt = 0.1, a = 0.3;  // yaw_d = 0.5 a t^2, u_d = 0.2 t, v_d = -0.1 t
  for (int k = 0; k < 6; ++k) {
    const double t = k * dt;
    const ReferenceRates r = d.Update({0.2 * t, -0.1 * t, 0.5 * a * t * t}, {9, 9, 9}, dt);
    if (k == 0) {  // the first update has no previous sample: all zero (thesis code)
      EXPECT_EQ(r.u_dot, 0.0);
      EXPECT_EQ(r.v_dot, 0.0);
      EXPECT_EQ(r.yaw_dot, 0.0);
      EXPECT_EQ(r.yaw_ddot, 0.0);
      continue;
    }
    EXPECT_NEAR(r.u_dot, 0.2, 1e-12);
    EXPECT_NEAR(r.v_dot, -0.1, 1e-12);
    EXPECT_NEAR(r.yaw_dot, a * (t - 0.5 * dt), 1e-12);  // the backward difference lags dt/2
    EXPECT_NEAR(r.yaw_ddot, k >= 2 ? a : 0.0, 1e-10);   // second difference from the third update
  }
  // A yaw reference crossing +-pi: the wrapped difference (eq. 5.2) gives the true rate.
  smc::ReferenceRateEstimator w(smc::RateSource::kDifference);
  w.Update({0, 0, 3.1}, {}, dt);
  EXPECT_NEAR(w.Update({0, 0, -3.1}, {}, dt).yaw_dot, (2 * kPi - 6.2) / dt, 1e-12);
  // A step between updates: a one-update pulse Delta/dt, then 0 again.
  smc::ReferenceRateEstimator s(smc::RateSource::kDifference);
  s.Update({0, 0, 0}, {}, dt);
  EXPECT_NEAR(s.Update({0.5, 0, 0}, {}, dt).u_dot, 5.0, 1e-12);
  EXPECT_EQ(s.Update({0.5, 0, 0}, {}, dt).u_dot, 0.0);
  // Reset: back to "no previous sample".
  s.Reset();
  EXPECT_EQ(s.Update({7, 7, 1}, {}, dt).u_dot, 0.0);
}

TEST(SmcCommon, ReferenceRatesFromSignalOrNone) {
  smc::ReferenceRateEstimator sig(smc::RateSource::kSignal);
  ReferenceRates r = sig.Update({1, 2, 3}, {0.1, 0.2, 0.3}, 0.1);
  EXPECT_EQ(r.u_dot, 0.1);
  EXPECT_EQ(r.v_dot, 0.2);
  EXPECT_EQ(r.yaw_dot, 0.3);
  EXPECT_EQ(r.yaw_ddot, 0.0);  // first update
  r = sig.Update({1, 2, 3}, {0.1, 0.2, 0.35}, 0.1);
  EXPECT_NEAR(r.yaw_ddot, 0.5, 1e-12);  // backward difference of ref_dot.yaw
  smc::ReferenceRateEstimator none(smc::RateSource::kNone);
  none.Update({0, 0, 0}, {1, 1, 1}, 0.1);
  r = none.Update({5, 5, 1}, {1, 1, 1}, 0.1);
  EXPECT_EQ(r.u_dot, 0.0);
  EXPECT_EQ(r.v_dot, 0.0);
  EXPECT_EQ(r.yaw_dot, 0.0);
  EXPECT_EQ(r.yaw_ddot, 0.0);
}

TEST(SmcCommon, ChannelStatsChatterIsTotalVariationPerSecond) {
  marine::ChannelStats s;
  // tau switching +-2 every 0.1 s for 1 s: 10 jumps of 4 over 1 s = 40 /s.
  for (int k = 0; k <= 10; ++k) s.Add(0.1 * k, k % 2 ? 0.1 : -0.1, k % 2 ? 0.3 : -0.2, k % 2 ? 2.0 : -2.0);
  EXPECT_NEAR(s.chatter(), 40.0, 1e-12);
  EXPECT_NEAR(s.rms_err(), 0.1, 1e-15);
  EXPECT_DOUBLE_EQ(s.max_err(), 0.1);
  EXPECT_DOUBLE_EQ(s.max_s(), 0.3);
  EXPECT_EQ(s.count(), 11);
  // A smooth ramp from 0 to 5 over 10 s: 0.5 /s.
  marine::ChannelStats ramp;
  for (int k = 0; k <= 100; ++k) ramp.Add(0.1 * k, 0, 0, 0.05 * k);
  EXPECT_NEAR(ramp.chatter(), 0.5, 1e-12);
  marine::ChannelStats one;
  one.Add(1.0, 1.0, 1.0, 1.0);
  EXPECT_EQ(one.chatter(), 0.0);
}

TEST(SmcCommon, ModelCoefficientsEq317AndModelError) {
  const Model3Dof m = Medusa();
  EXPECT_DOUBLE_EQ(m.m_u, 55.0);
  EXPECT_DOUBLE_EQ(m.m_v, 32.325);
  EXPECT_DOUBLE_EQ(m.m_r, 12.83);
  EXPECT_DOUBLE_EQ(m.m_uv, 55.0 - 32.325);
  EXPECT_DOUBLE_EQ(m.d_u(-0.5), 0.2 + 19.5 * 0.5);  // d_u = -Xu - Xuu |u|
  EXPECT_DOUBLE_EQ(m.d_v(0.2), 55.117 + 147.9 * 0.2);
  EXPECT_DOUBLE_EQ(m.d_r(-0.1), 4.14 + 6.23 * 0.1);
  const Model3Dof b = Model3Dof::FromSname(smc::BlueRov2HeavyModel());
  EXPECT_DOUBLE_EQ(b.m_u, 38.58);
  EXPECT_DOUBLE_EQ(b.m_v, 37.45);
  EXPECT_DOUBLE_EQ(b.m_r, 1.245);
  // model_error multiplies every value, so every model quantity scales alike.
  const Model3Dof e = Model3Dof::FromSname(smc::Scaled(smc::MedusaModel(), 1.25));
  EXPECT_NEAR(e.m_u, 1.25 * m.m_u, 1e-12);
  EXPECT_NEAR(e.m_v, 1.25 * m.m_v, 1e-12);
  EXPECT_NEAR(e.m_r, 1.25 * m.m_r, 1e-12);
  EXPECT_NEAR(e.m_uv, 1.25 * m.m_uv, 1e-12);
  EXPECT_NEAR(e.d_u(0.3), 1.25 * m.d_u(0.3), 1e-12);
  EXPECT_NEAR(e.d_r(0.3), 1.25 * m.d_r(0.3), 1e-12);
  // Acceleration inverts eq. 3.16.
  const auto a = smc::Acceleration(m, 0.4, -0.1, 0.05, 10.0, -3.0, 1.0);
  EXPECT_NEAR(m.m_u * a[0] - m.m_v * (-0.1) * 0.05 + m.d_u(0.4) * 0.4, 10.0, 1e-12);
  EXPECT_NEAR(m.m_v * a[1] + m.m_u * 0.4 * 0.05 + m.d_v(-0.1) * -0.1, -3.0, 1e-12);
  EXPECT_NEAR(m.m_r * a[2] - m.m_uv * 0.4 * -0.1 + m.d_r(0.05) * 0.05, 1.0, 1e-12);
}

// ----------------------------------------------------------- the laws

// eq. 4.24, 4.25, 4.30 at one state, MEDUSA model, lambda 0.5, k_c 15. The
// expected values were computed by hand (exact rational arithmetic):
//   d_u = 0.2 + 19.5*0.4 = 8, tau_u = -32.325*(-0.1)(0.05) + 8*0.4
//         - 55*(-0.02 + 0.5*(-0.1) + 15*(-0.07)) - 0.3 = 64.661625
//   d_v = 55.117 + 147.9*0.1 = 69.907, tau_v = 55*0.4*0.05 + 69.907*(-0.1)
//         - 32.325*(0.01 + 0.5*(-0.2) + 15*0.04) + 0.2 = -22.17645
//   d_r = 4.14 + 6.23*0.05 = 4.4515, tau_r = -22.675*0.4*(-0.1) + 4.4515*0.05
//         - 12.83*(-0.004 + 0.5*(0.05 - 0.03) + 15*0.09) - 0.5 = -16.767905
TEST(SmcImprovedLaw, HandComputedTauEq424Eq425Eq430) {
  const Model3Dof m = Medusa();
  const PlanarState x{0.4, -0.1, 0.05, 0.3};
  EXPECT_NEAR(smc::ImprovedSurgeTau(m, 0.5, 15.0, x, 0.5, 0.02, -0.07, -0.3), 64.661625, 1e-12);
  EXPECT_NEAR(smc::ImprovedSwayTau(m, 0.5, 15.0, x, 0.1, -0.01, 0.04, 0.2), -22.17645, 1e-12);
  EXPECT_NEAR(smc::ImprovedYawTau(m, 0.5, 15.0, x, 0.03, 0.004, 0.09, -0.5), -16.767905, 1e-12);
  EXPECT_DOUBLE_EQ(smc::SwitchingTerm(55.0, 0.02, 0.0), -1.1);  // sgn(0) = +1
  EXPECT_DOUBLE_EQ(smc::SwitchingTerm(55.0, 0.02, -1e-9), 1.1);
}

TEST(SmcImprovedLaw, FirstUpdateLatchesTheSurfaceAtZero) {
  const Model3Dof m = Medusa();
  const ImprovedSmcGains g;  // Table 5.2
  ImprovedSmc c(m, g);
  const PlanarState x{0.4, -0.1, 0.05, 0.3};
  const PlanarReference ref{0.5, 0.1, 0.2};
  const ReferenceRates rates{0.02, -0.01, 0.03, 0.004};
  const double dt = 0.1;
  const auto o = c.Update(2.0, dt, x, ref, rates);
  // alpha~ = beta~ = 0 at the first update: s0 is the velocity error.
  EXPECT_EQ(o.u.integral, 0.0);
  EXPECT_NEAR(o.u.s0, -0.1, 1e-15);
  EXPECT_NEAR(o.v.s0, -0.2, 1e-15);
  EXPECT_NEAR(o.yaw.s0, (0.05 - 0.03) + 0.5 * 0.1, 1e-15);
  // z(t0) = -s0(t0): s = 0, sgn(0) = +1.
  for (const smc::ImprovedChannel* ch : {&o.u, &o.v, &o.yaw}) {
    EXPECT_EQ(ch->s, 0.0);
    EXPECT_EQ(ch->z, -ch->s0);
  }
  const double p_u = std::exp(-dt * 2 * kPi / 0.2), p_r = std::exp(-dt * 2 * kPi / 0.8);
  EXPECT_DOUBLE_EQ(o.u.tau1, -55.0 * 0.02);
  EXPECT_NEAR(o.u.tau1_av, -55.0 * 0.02 * (1 - p_u), 1e-14);
  EXPECT_NEAR(o.yaw.tau1_av, -12.83 * 0.3 * (1 - p_r), 1e-14);
  EXPECT_NEAR(o.u.tau, smc::ImprovedSurgeTau(m, 0.5, 15, x, 0.5, 0.02, -0.1, o.u.tau1_av), 1e-12);
  EXPECT_NEAR(o.v.tau, smc::ImprovedSwayTau(m, 0.5, 15, x, 0.1, -0.01, -0.2, o.v.tau1_av), 1e-12);
  EXPECT_NEAR(o.yaw.tau, smc::ImprovedYawTau(m, 0.5, 15, x, 0.03, 0.004, 0.07, o.yaw.tau1_av), 1e-12);
  // Second update, 0.1 s later: alpha~ by the trapezoid rule, z decays as e^(-k_c (t - t0)).
  const PlanarState x2{0.45, -0.05, 0.02, 0.31};
  const auto o2 = c.Update(2.1, dt, x2, ref, rates);
  EXPECT_NEAR(o2.u.integral, 0.5 * (-0.1 + -0.05) * dt, 1e-15);
  EXPECT_NEAR(o2.v.integral, 0.5 * (-0.2 + -0.15) * dt, 1e-15);
  EXPECT_NEAR(o2.u.s0, -0.05 + 0.5 * o2.u.integral, 1e-15);
  EXPECT_NEAR(o2.u.z, 0.1 * std::exp(-15.0 * 0.1), 1e-15);
  EXPECT_NEAR(o2.yaw.s0, (0.02 - 0.03) + 0.5 * 0.11, 1e-15);
  EXPECT_NEAR(o2.yaw.z, -0.07 * std::exp(-1.5), 1e-15);
  EXPECT_NEAR(o2.u.s, o2.u.s0 + o2.u.z, 1e-15);
  EXPECT_EQ(o2.u.tau1, smc::SwitchingTerm(55.0, 0.02, o2.u.s));
  EXPECT_NEAR(o2.u.tau1_av, (o.u.tau1_av - o2.u.tau1) * p_u + o2.u.tau1, 1e-14);
}

// With the exact model, each law makes s0_dot = -k_c s0 + tau1_av / m at the
// update instant (eq. 4.21, written for s0 since z_dot = -k_c z).
TEST(SmcImprovedLaw, ExactModelImposesTheExponentialReachingLaw) {
  const Model3Dof m = Medusa();
  ImprovedSmcGains g;
  g.u = {0.7, 0.05, 3.0, 0.3};
  g.v = {0.4, 0.03, 2.0, 0.5};
  g.yaw = {0.9, 0.2, 4.0, 0.8};
  ImprovedSmc c(m, g);
  const PlanarReference ref{0.5, 0.1, -0.4};
  const ReferenceRates rates{0.05, -0.02, 0.1, -0.03};
  c.Update(0.0, 0.1, {0.1, 0.0, 0.0, 0.0}, ref, rates);
  const PlanarState x{0.35, -0.12, 0.07, -0.2};
  const auto o = c.Update(0.1, 0.1, x, ref, rates);
  const auto a = smc::Acceleration(m, x.u, x.v, x.r, o.u.tau, o.v.tau, o.yaw.tau);
  EXPECT_NEAR(a[0] - rates.u_dot + g.u.lambda * (x.u - ref.u), -g.u.k_c * o.u.s0 + o.u.tau1_av / m.m_u, 1e-12);
  EXPECT_NEAR(a[1] - rates.v_dot + g.v.lambda * (x.v - ref.v), -g.v.k_c * o.v.s0 + o.v.tau1_av / m.m_v, 1e-12);
  EXPECT_NEAR(a[2] - rates.yaw_ddot + g.yaw.lambda * (x.r - rates.yaw_dot),
              -g.yaw.k_c * o.yaw.s0 + o.yaw.tau1_av / m.m_r, 1e-12);
}

TEST(SmcImprovedLaw, IntegralSaturationAntiWindup) {
  ImprovedSmc c(Medusa(), ImprovedSmcGains{});
  const PlanarReference ref{0.5, 0.0, 0.0};
  const double dt = 0.1;
  std::vector<double> alpha, beta;
  // 20 updates with u 0.1 above and v 0.1 below the reference: +-0.01 m per update.
  for (int k = 0; k < 20; ++k) {
    const auto o = c.Update(k * dt, dt, {0.6, -0.1, 0, 0}, ref, {});
    alpha.push_back(o.u.integral);
    beta.push_back(o.v.integral);
  }
  for (int k = 0; k <= 5; ++k) {
    EXPECT_NEAR(alpha[k], 0.01 * k, 1e-15) << k;
    EXPECT_NEAR(beta[k], -0.01 * k, 1e-15) << k;
  }
  for (int k = 6; k < 20; ++k) {
    EXPECT_EQ(alpha[k], 0.05) << k;  // held at the limit, not wound up to 0.19
    EXPECT_EQ(beta[k], -0.05) << k;
  }
  // The error reverses: the integral leaves the limit at once (no windup to unwind).
  auto o = c.Update(2.0, dt, {0.4, 0.1, 0, 0}, ref, {});
  EXPECT_NEAR(o.u.integral, 0.05, 1e-15);  // trapezoid: (0.1 + -0.1) / 2
  o = c.Update(2.1, dt, {0.4, 0.1, 0, 0}, ref, {});
  EXPECT_NEAR(o.u.integral, 0.04, 1e-15);
  EXPECT_NEAR(o.v.integral, -0.04, 1e-15);
  for (int k = 0; k < 30; ++k) o = c.Update(2.2 + k * dt, dt, {0.4, 0.1, 0, 0}, ref, {});
  EXPECT_EQ(o.u.integral, -0.05);
  EXPECT_EQ(o.v.integral, 0.05);
  EXPECT_EQ(c.alpha_error(), -0.05);
  // Another limit.
  ImprovedSmcGains g;
  g.integral_limit = 0.02;
  ImprovedSmc d(Medusa(), g);
  for (int k = 0; k < 10; ++k) o = d.Update(k * dt, dt, {0.6, 0, 0, 0}, ref, {});
  EXPECT_EQ(o.u.integral, 0.02);
}

TEST(SmcImprovedLaw, OnlyOwnedLawsAreComputedAndResetRestarts) {
  ImprovedSmc c(Medusa(), ImprovedSmcGains{});
  const PlanarState x{0.4, -0.1, 0.05, 0.3};
  const PlanarReference ref{0.5, 0.1, 0.2};
  const auto o = c.Update(0.0, 0.1, x, ref, {}, false, false, true);
  EXPECT_EQ(o.u.tau, 0.0);
  EXPECT_EQ(o.v.tau, 0.0);
  EXPECT_NE(o.yaw.tau, 0.0);
  ImprovedSmc fresh(Medusa(), ImprovedSmcGains{});
  const auto f1 = fresh.Update(5.0, 0.1, x, ref, {});
  const auto f2 = fresh.Update(5.1, 0.1, {0.42, -0.08, 0.04, 0.29}, ref, {});
  ImprovedSmc used(Medusa(), ImprovedSmcGains{});
  for (int k = 0; k < 7; ++k) used.Update(k * 0.1, 0.1, {0.1 * k, 0.2, -0.1, 1.0}, ref, {});
  used.Reset();
  const auto r1 = used.Update(5.0, 0.1, x, ref, {});
  const auto r2 = used.Update(5.1, 0.1, {0.42, -0.08, 0.04, 0.29}, ref, {});
  EXPECT_EQ(r1.u.tau, f1.u.tau);
  EXPECT_EQ(r2.u.tau, f2.u.tau);
  EXPECT_EQ(r2.v.tau, f2.v.tau);
  EXPECT_EQ(r2.yaw.tau, f2.yaw.tau);
}

TEST(SmcImprovedLaw, DiscreteSlidingBound) {
  EXPECT_NEAR(smc::ImprovedSlidingBound(0.02, 15.0, 0.1), 0.004, 1e-15);  // Table 5.2, 10 Hz
  EXPECT_NEAR(smc::ImprovedSlidingBound(0.3, 15.0, 0.1), 0.06, 1e-15);
  EXPECT_NEAR(smc::ImprovedSlidingBound(0.02, 0.8, 0.1), 0.025, 1e-15);   // Table 5.3: eps / k_c
  EXPECT_NEAR(smc::ImprovedSlidingBound(0.1, 1.8, 0.1), 0.1 / 1.8, 1e-15);
  EXPECT_TRUE(std::isinf(smc::ImprovedSlidingBound(0.3, 15.0, 0.2)));     // k_c dt = 3: unstable
}

// ----------------------------------------------------------- world tests

// Table 5.2 (the defaults), MEDUSA, 10 Hz, steps u 0.5 m/s, v 0, yaw 0.5 rad.
TEST(SmcImprovedWorld, MedusaTable52DrivesSurgeSwayYawToStepReferences) {
  const Result r = RunWorldLog(PlanarWorld(R"(<plugin file="smc_improved" rate="10" vehicle="medusa"/>)", kStepRefs, 60, 10));
  const Log& L = r.log;
  ASSERT_EQ(L.rows.size(), 601u);
  // The references reach the controller (and its log).
  EXPECT_EQ(Min(L.Col("ref_u")), 0.5);
  EXPECT_EQ(Max(L.Col("ref_yaw")), 0.5);
  // After the transient (t >= 30 s) the errors stay small and average out.
  EXPECT_LT(MaxAbs(L.Col("err_u", 30)), 0.005);
  EXPECT_LT(MaxAbs(L.Col("err_v", 30)), 0.01);
  EXPECT_LT(MaxAbs(L.Col("err_yaw", 30)), 5e-4);
  EXPECT_LT(std::fabs(Mean(L.Col("err_u", 30))), 2e-4);
  EXPECT_LT(std::fabs(Mean(L.Col("err_yaw", 30))), 1e-4);
  // The state itself (not just the logged error) is at the references.
  const std::vector<double> u = L.Col("u", 30), yaw = L.Col("yaw", 30);
  EXPECT_NEAR(Mean(u), 0.5, 2e-4);
  EXPECT_NEAR(Mean(yaw), 0.5, 1e-4);
  // err_* columns are state minus reference.
  const std::vector<double> e = L.Col("err_u", 30);
  for (size_t i = 0; i < u.size(); ++i) EXPECT_NEAR(e[i], u[i] - 0.5, 1e-15);
  // Metrics from Finish.
  EXPECT_NEAR(r.metrics.at("max_err_u"), 0.5, 1e-12);  // the first update, u = 0
  EXPECT_GT(r.metrics.at("rms_err_yaw"), 0.0);
  for (const char* k : {"rms_err_v", "max_s_u", "chatter_u", "chatter_v", "chatter_yaw"}) EXPECT_TRUE(r.metrics.count(k)) << k;
}

// The sliding variable ends in the band the discrete analysis predicts
// (smc_improved_law.h): with k_c dt = 1.5 (Table 5.2 at 10 Hz) the loop
// s[k+1] = -0.5 s[k] + dt tau1_av / m, driven by sgn(s) through the filter
// (pole p = e^(-dt 2 pi / mu)), settles in a period-2 cycle of amplitude
//   s* = eps dt (1 - p) / ((1 + p) (2 - k_c dt)) <= bound eps dt / (2 - k_c dt).
// The cycle formula neglects the vehicle's own damping within one update
// (d dt / m ~ 0.03 for MEDUSA surge at 0.5 m/s and yaw): 5 % tolerance.
// One DOF per run (dofs="u" / "yaw"), so no other channel's chatter leaks in.
TEST(SmcImprovedWorld, SlidingVariableSettlesInThePredictedBand) {
  const double dt = 0.1;
  struct Case {
    const char* dof;
    double epsilon, k_c, mu;
  } cases[] = {{"u", 0.02, 15.0, 0.2}, {"yaw", 0.3, 15.0, 0.8}};
  for (const Case& c : cases) {
    const Result r = RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="10" vehicle="medusa" dofs=")") +
                                         c.dof + "\"/>",
                                     kStepRefs, 60, 10));
    const double p = std::exp(-dt * 2 * kPi / c.mu);
    const double bound = smc::ImprovedSlidingBound(c.epsilon, c.k_c, dt);
    const double cycle = c.epsilon * dt * (1 - p) / ((1 + p) * (2 - c.k_c * dt));
    const std::vector<double> s = r.log.Col(std::string("s_") + c.dof, 30);
    const double s_max = MaxAbs(s);
    std::printf("[ smc ] improved %s: max|s| (t >= 30 s) = %.6g, predicted cycle %.6g, bound %.6g\n", c.dof, s_max,
                cycle, bound);
    EXPECT_LE(s_max, bound) << c.dof;
    EXPECT_NEAR(s_max, cycle, 0.05 * cycle) << c.dof;
    // A period-2 cycle: s alternates in sign every update.
    for (size_t i = 1; i < s.size(); ++i) EXPECT_LT(s[i] * s[i - 1], 0.0) << c.dof << " row " << i;
    // Only the owned DOF is logged and commanded.
    EXPECT_EQ(r.log.Has("s_u"), std::string(c.dof) == "u");
    EXPECT_EQ(r.log.Has("s_yaw"), std::string(c.dof) == "yaw");
    EXPECT_FALSE(r.log.Has("s_v"));
    EXPECT_EQ(MaxAbs(r.log.Col("tau_Y")), 0.0);
    EXPECT_EQ(r.metrics.count("chatter_v"), 0u);
  }
}

// BlueROV2 Heavy, Table 5.3, 10 Hz: k_c dt < 1, so |s| <= eps / k_c; all three
// DOFs at once. The errors vanish to well below the band.
TEST(SmcImprovedWorld, BlueRovTable53ConvergesInsideTheBand) {
  const Result r = RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="10" vehicle="bluerov2_heavy">)") +
                                       kTable53 + "</plugin>",
                                   kStepRefs, 90, 10, "bluerov2_heavy"));
  const Log& L = r.log;
  const double bu = smc::ImprovedSlidingBound(0.02, 0.8, 0.1), by = smc::ImprovedSlidingBound(0.1, 1.8, 0.1);
  EXPECT_NEAR(bu, 0.025, 1e-15);
  EXPECT_LE(MaxAbs(L.Col("s_u", 30)), bu);
  EXPECT_LE(MaxAbs(L.Col("s_v", 30)), bu);
  EXPECT_LE(MaxAbs(L.Col("s_yaw", 30)), by);
  std::printf("[ smc ] BlueROV Table 5.3: max|s| u %.3g v %.3g yaw %.3g (bounds %.3g %.3g %.3g)\n",
              MaxAbs(L.Col("s_u", 30)), MaxAbs(L.Col("s_v", 30)), MaxAbs(L.Col("s_yaw", 30)), bu, bu, by);
  EXPECT_LT(MaxAbs(L.Col("err_u", 60)), 1e-3);
  EXPECT_LT(MaxAbs(L.Col("err_v", 60)), 2e-3);
  EXPECT_LT(MaxAbs(L.Col("err_yaw", 60)), 1e-4);
  // s(0) = 0 by construction and s = s0 + z; z decays as e^(-k_c t).
  EXPECT_EQ(L.Col("s_yaw")[0], 0.0);
  EXPECT_NEAR(L.Col("z_yaw")[10], L.Col("z_yaw")[0] * std::exp(-1.8 * 1.0), 1e-12);
  EXPECT_NEAR(L.Col("z_u")[0], 0.5, 1e-15);  // -s0(0) = -(0 - 0.5)
}

// 25 % model error (every model value x1.25 or x0.75), MEDUSA, Table 5.2, 10 Hz.
TEST(SmcImprovedWorld, MedusaConvergesWithTwentyFivePercentModelError) {
  for (const char* f : {"1.25", "0.75"}) {
    const Result r = RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="10" vehicle="medusa" model_error=")") +
                                         f + "\" metrics_from=\"30\"/>",
                                     kStepRefs, 60, 10));
    const Log& L = r.log;
    const double mu = Mean(L.Col("err_u", 30)), mv = Mean(L.Col("err_v", 30)), my = Mean(L.Col("err_yaw", 30));
    std::printf("[ smc ] MEDUSA model_error %s: steady mean error u %.3g m/s v %.3g m/s yaw %.3g rad; "
                "max |e| u %.3g v %.3g yaw %.3g\n",
                f, mu, mv, my, MaxAbs(L.Col("err_u", 30)), MaxAbs(L.Col("err_v", 30)), MaxAbs(L.Col("err_yaw", 30)));
    EXPECT_LT(std::fabs(mu), 1e-3) << f;
    EXPECT_LT(std::fabs(mv), 1e-3) << f;
    EXPECT_LT(std::fabs(my), 1e-3) << f;
    EXPECT_LT(MaxAbs(L.Col("err_u", 30)), 0.03) << f;
    EXPECT_LT(MaxAbs(L.Col("err_v", 30)), 0.05) << f;
    EXPECT_LT(MaxAbs(L.Col("err_yaw", 30)), 1e-3) << f;
    EXPECT_NEAR(r.metrics.at("max_err_u"), MaxAbs(L.Col("err_u", 30)), 1e-15);  // metrics_from = 30
  }
}

// BlueROV2 Heavy, Table 5.3, 25 % model error. The surge drag bias
// (f - 1) d_u(u) u / (f m_u) = 0.072 m/s^2 exceeds eps_u = 0.02, so s_u
// settles off zero, alpha~ saturates at the 0.05 m limit, and a steady surge
// error remains. With tau = true drag, v = r = 0, sgn(s) = +-1 and
// alpha~ = +-0.05, eq. 4.24 gives the fixed point
//   e (lambda + k_c) = (f - 1) d_u(u) u / (f m_u) -+ (eps + k_c lambda 0.05),  u = 0.5 + e,
// with the true d_u, m_u. Sway and yaw (no drag at zero velocity) converge.
TEST(SmcImprovedWorld, BlueRovModelErrorLeavesThePredictedSteadySurgeError) {
  const smc::Model3Dof truth = Model3Dof::FromSname(smc::BlueRov2HeavyModel());
  for (const double f : {1.25, 0.75}) {
    const Result r = RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="10" vehicle="bluerov2_heavy" model_error=")") +
                                         Num(f) + "\">" + kTable53 + "</plugin>",
                                     kStepRefs, 90, 10, "bluerov2_heavy"));
    const Log& L = r.log;
    const double sign = f > 1 ? 1.0 : -1.0;
    double e = 0.0;
    for (int it = 0; it < 100; ++it) {
      const double u = 0.5 + e;
      e = ((f - 1) * truth.d_u(u) * u / (f * truth.m_u) - sign * (0.02 + 0.8 * 0.3 * 0.05)) / (0.3 + 0.8);
    }
    const std::vector<double> eu = L.Col("err_u", 60);
    std::printf("[ smc ] BlueROV model_error %.2f: steady surge error %.6g m/s (predicted %.6g), alpha~ %.3g m, "
                "max |e| v %.3g yaw %.3g\n",
                f, eu.back(), e, L.Col("err_alpha", 60).back(), MaxAbs(L.Col("err_v", 60)),
                MaxAbs(L.Col("err_yaw", 60)));
    EXPECT_NEAR(eu.back(), e, 1e-5) << f;
    EXPECT_NEAR(Max(eu) - Min(eu), 0.0, 1e-6) << f;  // steady, not oscillating
    for (double a : L.Col("err_alpha", 60)) EXPECT_EQ(a, sign * 0.05) << f;
    EXPECT_LT(MaxAbs(L.Col("err_v", 60)), 2e-3) << f;
    EXPECT_LT(MaxAbs(L.Col("err_yaw", 60)), 1e-3) << f;
  }
}

// Anti-windup in a closed loop: a -10 N surge disturbance from 20 s to 40 s on
// the BlueROV (Table 5.3). With the thesis's 0.05 m limit alpha~ saturates at
// -0.05 and, after the disturbance, the speed returns with little overshoot;
// without it (integral_limit = 1000) alpha~ winds up to about -1 m and the
// release overshoots by more than 0.15 m/s.
TEST(SmcImprovedWorld, IntegralSaturationSaturatesAndRecovers) {
  const std::string dist = R"(  <disturbance vehicle="m" frame="body" from="20" to="40" wrench="-10 0 0 0 0 0"/>)"
                           "\n";
  const auto run = [&](const char* limit) {
    return RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="10" vehicle="bluerov2_heavy" integral_limit=")") +
                               limit + "\">" + kTable53 + "</plugin>",
                           R"(<step at="0" u="0.5" v="0" yaw="0"/>)", 90, 10, "bluerov2_heavy", dist));
  };
  const Result sat = run("0.05"), wind = run("1000");
  const std::vector<double> a = sat.log.Col("err_alpha");
  EXPECT_GE(Min(a), -0.05);
  EXPECT_LE(Max(a), 0.05);
  EXPECT_EQ(Min(sat.log.Col("err_alpha", 20, 40)), -0.05);  // it saturates ...
  EXPECT_EQ(sat.log.Col("err_alpha", 39.9, 40).at(0), -0.05);
  EXPECT_LT(MaxAbs(sat.log.Col("err_alpha", 80)), 1e-3);     // ... and recovers
  EXPECT_LT(MaxAbs(sat.log.Col("err_u", 80)), 1e-3);
  const double overshoot_sat = Max(sat.log.Col("err_u", 40));
  const double overshoot_wind = Max(wind.log.Col("err_u", 40));
  std::printf("[ smc ] anti-windup: overshoot after release %.4g m/s (limit 0.05) vs %.4g m/s (no limit, alpha~ "
              "down to %.3g m)\n",
              overshoot_sat, overshoot_wind, Min(wind.log.Col("err_alpha")));
  EXPECT_LT(overshoot_sat, 0.02);
  EXPECT_GT(overshoot_wind, 0.15);
  EXPECT_LT(Min(wind.log.Col("err_alpha")), -0.5);
  EXPECT_LT(MaxAbs(wind.log.Col("err_u", 80)), 2e-3);  // it recovers too, slower and with overshoot
}

// Eq. 5.2 in the loop: from yaw 3.0 rad to a reference of -3.0 rad the short
// way is +0.283 rad through +-pi, not -6 rad back through 0.
TEST(SmcImprovedWorld, YawErrorWrapTakesTheShortWayThroughPi) {
  const Result r = RunWorldLog(PlanarWorld(R"(<plugin file="smc_improved" rate="10" vehicle="medusa" dofs="yaw"/>)",
                                   R"(<step at="0" yaw="-3.0"/>)", 30, 10, "medusa", "", "0 0 3.0"));
  const std::vector<double> e = r.log.Col("err_yaw"), yaw = r.log.Col("yaw");
  EXPECT_NEAR(e[0], 6.0 - 2 * kPi, 1e-12);  // -0.283: wrapped, not 6.0
  EXPECT_LE(MaxAbs(e), 2 * kPi - 6.0 + 1e-9);
  // The vehicle never passes through yaw 0: it stays within 0.3 rad of +-pi.
  for (double y : yaw) EXPECT_GT(std::fabs(y), kPi - 0.3);
  EXPECT_NEAR(yaw.back(), -3.0, 1e-3);
  EXPECT_GT(Max(yaw), 3.0);  // it crossed +pi -> -pi on the way
  EXPECT_LT(Min(yaw), -3.0 + 1e-3);
}

// The reference-derivative modes on a sinusoidal yaw reference (the E1 shape
// 1.5 cos(0.4 t)): ref_dot (exact) beats backward differences (which lag by
// dt/2), and no derivative at all cannot track a moving reference.
TEST(SmcImprovedWorld, ReferenceDerivativeModesOnASineYaw) {
  const char* refs =
      R"(<step at="0" u="0.3"/><sine var="yaw" from="0" amplitude="1.5" frequency="0.06366197723675814" phase="1.5707963267948966"/>)";
  std::map<std::string, double> rms;
  for (const char* mode : {"signal", "difference", "none"}) {
    const Result r = RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="20" vehicle="medusa" metrics_from="20" ref_derivatives=")") +
                                         mode + "\"/>",
                                     refs, 60, 20));
    rms[mode] = r.metrics.at("rms_err_yaw");
  }
  std::printf("[ smc ] sine yaw rms error: signal %.3g, difference %.3g, none %.3g rad\n", rms["signal"],
              rms["difference"], rms["none"]);
  EXPECT_LT(rms["signal"], 1e-3);
  EXPECT_LT(rms["signal"], 0.2 * rms["difference"]);
  EXPECT_LT(rms["difference"], 0.02);
  EXPECT_GT(rms["none"], 0.3);
}

// vehicle="model" (the default) reads the URDF: identical to the preset.
TEST(SmcImprovedWorld, ModelFromTheUrdfEqualsThePreset) {
  for (const char* v : {"medusa", "bluerov2_heavy"}) {
    const Result a = RunWorldLog(PlanarWorld(std::string(R"(<plugin file="smc_improved" rate="10" vehicle=")") + v + "\"/>",
                                     kStepRefs, 10, 10, v));
    const Result b = RunWorldLog(PlanarWorld(R"(<plugin file="smc_improved" rate="10"/>)", kStepRefs, 10, 10, v));
    ASSERT_EQ(a.log.rows.size(), b.log.rows.size());
    for (size_t i = 0; i < a.log.rows.size(); ++i)
      for (const char* c : {"tau_X", "tau_Y", "tau_N"})
        ASSERT_EQ(a.log.rows[i][a.log.Index(c)], b.log.rows[i][b.log.Index(c)]) << v << " " << c << " row " << i;
  }
  // An explicit SNAME value replaces the preset's: Xudot -35 instead of -25 on MEDUSA.
  const Result c = RunWorldLog(PlanarWorld(R"(<plugin file="smc_improved" rate="10" vehicle="medusa" Xudot="-35"/>)", kStepRefs,
                                   1, 10));
  const Result d = RunWorldLog(PlanarWorld(R"(<plugin file="smc_improved" rate="10" vehicle="medusa"/>)", kStepRefs, 1, 10));
  // First update (u = v = r = 0, u_d_dot = 0, s0 = -0.5, sgn(0) = +1):
  // tau_u = -m_u [lambda (-0.5) + k_c (-0.5)] - m_u eps (1 - p), proportional to m_u = m - Xudot.
  const double p = std::exp(-0.1 * 2 * kPi / 0.2);
  EXPECT_NEAR(c.log.Col("tau_X")[0], 65.0 * (0.5 * 0.5 + 15 * 0.5 - 0.02 * (1 - p)), 1e-9);
  EXPECT_NEAR(d.log.Col("tau_X")[0], 55.0 * (0.5 * 0.5 + 15 * 0.5 - 0.02 * (1 - p)), 1e-9);
}

// The standard configuration (thesis §5.2.2): the 6-DOF BlueROV2 Heavy with
// thrusters (first order, 0.2 s), SMC (Table 5.3) on u v yaw, pid on z roll
// pitch, static allocation.
TEST(SmcImprovedWorld, SixDofBlueRovWithPidOnDepthRollPitch) {
  const std::string xml = R"(<world name="full">
  <physics step="0.001" duration="60"/>
  <log rate="10"/>
  <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
    <pose xyz="0 0 2"/>
    <plugin file="hydrodynamics"/>
    <plugin file="restoring"/>
    <plugin file="thrusters" command="thrust"/>
    <plugin file="references"><step at="0" u="0.5" v="0" yaw="0.5" z="2"/></plugin>
    <plugin file="smc_improved" rate="10" dofs="u v yaw" vehicle="bluerov2_heavy">)" +
                          std::string(kTable53) + R"(</plugin>
    <plugin file="pid" rate="10" dofs="z roll pitch">
      <depth kp="40" ki="4" kd="40" max_integral="5" max_output="80"/>
      <roll kp="5" kd="2" max_output="10"/>
      <pitch kp="5" kd="2" max_output="10"/>
    </plugin>
    <plugin file="static_allocation"/>
  </vehicle>
</world>)";
  const Result r = RunWorldLog(xml, "rov");
  const Log& L = r.log;
  std::printf("[ smc ] 6-DOF BlueROV: max |e| (t >= 30 s) u %.3g v %.3g yaw %.3g, depth %.3g\n",
              MaxAbs(L.Col("err_u", 30)), MaxAbs(L.Col("err_v", 30)), MaxAbs(L.Col("err_yaw", 30)),
              MaxAbs(L.Col("err_z", 30)));
  EXPECT_LT(MaxAbs(L.Col("err_u", 30)), 0.005);
  EXPECT_LT(MaxAbs(L.Col("err_v", 30)), 0.01);
  EXPECT_LT(MaxAbs(L.Col("err_yaw", 30)), 0.01);
  EXPECT_LT(MaxAbs(L.Col("err_z", 30)), 0.01);
  EXPECT_NEAR(Mean(L.Col("u", 30)), 0.5, 0.005);
  EXPECT_NEAR(Mean(L.Col("yaw", 30)), 0.5, 0.005);
}

TEST(SmcImprovedWorld, ConfigurationErrorsNameTheKey) {
  const auto error = [](const std::string& plugin) {
    try {
      testing::BuildWorld(PlanarWorld(plugin, kStepRefs, 1, 10));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa"><surge epsilon="-1"/></plugin>)").find("surge.epsilon"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa"><yaw mu="0"/></plugin>)").find("yaw.mu"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa" integral_limit="0"/>)").find("integral_limit"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusaa"/>)").find("model, medusa, bluerov2_heavy or none"),
            std::string::npos);
  const std::string none = error(R"(<plugin file="smc_improved" vehicle="none" m="30" Iz="4"/>)");
  EXPECT_NE(none.find("Xudot"), std::string::npos) << none;
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa" Xudot="40"/>)").find("m_u = m - Xudot"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa" model_error="0"/>)").find("model_error"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa" ref_derivatives="exact"/>)").find("ref_derivatives"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa" dofs="u v yaw z"/>)").find("heave, roll or pitch"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_improved" vehicle="medusa"><surge lamda="1"/></plugin>)").find("surge.lambda"),
            std::string::npos);  // the host's "did you mean"
  // A full custom model is accepted.
  EXPECT_EQ(error(R"(<plugin file="smc_improved" vehicle="none" m="30" Iz="4.14" Xudot="-25" Yvdot="-2.325" Nrdot="-8.69" Xu="-0.2" Xuu="-19.5" Yv="-55.117" Yvv="-147.9" Nr="-4.14" Nrr="-6.23"/>)"),
            "no error");
}

}  // namespace
}  // namespace fathom
