// pid: the law (pure math) term by term, then closed loops on a BlueROV2.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "controllers/pid/pid_law.h"
#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using pid::DerivativeOf;
using pid::Gains;
using pid::Law;
using pid::Terms;
using pid::WrapError;

constexpr double kDeg = M_PI / 180.0;

using testing::Catch;

// ------------------------------------------------------------ angle wrapping

// Eq. 5.2 exactly as printed (degrees), for e0 in (-360, 360) away from the tie.
double Eq52Degrees(double e0) {
  const double sgn = e0 > 0 ? 1.0 : (e0 < 0 ? -1.0 : 0.0);
  return std::fabs(e0) < std::fabs(e0 - sgn * 360.0) ? e0 : e0 - sgn * 360.0;
}

TEST(PidLaw, WrapErrorIsEq52) {
  // The cases of eq. 5.2: keep the error when it is the short way, else go
  // the other way round.
  EXPECT_NEAR(WrapError(10 * kDeg), 10 * kDeg, 1e-15);
  EXPECT_NEAR(WrapError(-10 * kDeg), -10 * kDeg, 1e-15);
  EXPECT_NEAR(WrapError(170 * kDeg), 170 * kDeg, 1e-15);
  EXPECT_NEAR(WrapError(350 * kDeg), -10 * kDeg, 1e-14);
  EXPECT_NEAR(WrapError(-350 * kDeg), 10 * kDeg, 1e-14);
  EXPECT_NEAR(WrapError(190 * kDeg), -170 * kDeg, 1e-14);
  EXPECT_NEAR(WrapError(-190 * kDeg), 170 * kDeg, 1e-14);
  EXPECT_EQ(WrapError(0.0), 0.0);
  // Exactly half a turn (eq. 5.2 is silent): kept as given.
  EXPECT_EQ(WrapError(M_PI), M_PI);
  EXPECT_EQ(WrapError(-M_PI), -M_PI);
  // Beyond one turn (references that are not wrapped): whole turns go first.
  EXPECT_NEAR(WrapError(4 * M_PI + 0.1), 0.1, 1e-14);
  EXPECT_NEAR(WrapError(-6 * M_PI - 3.0), -3.0, 1e-13);
  EXPECT_NEAR(WrapError(2 * M_PI + 3.5), 3.5 - 2 * M_PI, 1e-14);
  // A sweep against the literal formula.
  for (double d = -359.5; d < 360; d += 0.5) {
    if (std::fabs(std::fabs(d) - 180.0) < 1e-9) continue;
    ASSERT_NEAR(WrapError(d * kDeg), Eq52Degrees(d) * kDeg, 1e-13) << d;
  }
}

TEST(PidLaw, YawErrorAcrossPiIsTheShortWay) {
  Gains g;
  g.kp = 2.0;
  g.angle = true;
  Law law(g);
  // Heading 3.0 rad, reference -3.0 rad: 0.283 rad to turn positive (through
  // +-pi), not 6 rad negative.
  const Terms t = law.Update(-3.0, 0.0, 3.0, 0.1);
  EXPECT_NEAR(t.error, 2 * M_PI - 6.0, 1e-14);
  EXPECT_NEAR(t.out, 2.0 * (2 * M_PI - 6.0), 1e-13);
  EXPECT_GT(t.out, 0.0);
  // The mirror case turns negative.
  Law law2(g);
  EXPECT_NEAR(law2.Update(3.0, 0.0, -3.0, 0.1).error, 6.0 - 2 * M_PI, 1e-14);
}

TEST(PidLaw, DerivativeDoesNotSpikeWhenTheHeadingWraps) {
  Gains g;
  g.kd = 1.0;
  g.angle = true;
  for (DerivativeOf what : {DerivativeOf::kError, DerivativeOf::kMeasurement}) {
    g.derivative = what;
    Law law(g);
    law.Update(0.0, 0.0, 3.1, 0.1);
    // The heading moved +0.0832 rad through +pi and now reads -3.1 rad.
    const Terms t = law.Update(0.0, 0.0, -3.1, 0.1);
    EXPECT_NEAR(t.derivative, -(2 * M_PI - 6.2) / 0.1, 1e-12) << static_cast<int>(what);
  }
}

// ------------------------------------------------------------ P, I, D terms

TEST(PidLaw, ProportionalTerm) {
  Gains g;
  g.kp = 2.0;
  Law law(g);
  const Terms t = law.Update(1.0, 0.0, 0.25, 0.1);
  EXPECT_EQ(t.error, 0.75);
  EXPECT_EQ(t.p, 1.5);
  EXPECT_EQ(t.out, 1.5);
  EXPECT_FALSE(t.saturated);
  // Sign: a measurement above the reference pushes back.
  EXPECT_EQ(law.Update(1.0, 0.0, 1.5, 0.1).out, -1.0);
}

TEST(PidLaw, IntegralTermIsTheRectangularSumIncludingThisStep) {
  Gains g;
  g.ki = 3.0;
  Law law(g);
  for (int n = 1; n <= 5; ++n) {
    const Terms t = law.Update(0.5, 0.0, 0.0, 0.1);  // e = 0.5
    EXPECT_NEAR(law.integral(), n * 0.05, 1e-15);
    EXPECT_NEAR(t.i, 3.0 * n * 0.05, 1e-14);
    EXPECT_NEAR(t.out, t.i, 1e-15);
  }
  // dt enters the sum: the same error for 0.25 s adds 0.125.
  law.Update(0.5, 0.0, 0.0, 0.25);
  EXPECT_NEAR(law.integral(), 0.25 + 0.125, 1e-15);
}

TEST(PidLaw, DerivativeTermIsTheBackwardDifferenceWithoutFilter) {
  Gains g;
  g.kd = 2.0;
  Law law(g);
  // First update: no previous sample, no kick.
  EXPECT_EQ(law.Update(0.5, 0.0, 0.0, 0.1).d, 0.0);
  const Terms t = law.Update(0.7, 0.0, 0.0, 0.1);  // e: 0.5 -> 0.7
  EXPECT_NEAR(t.derivative, 2.0, 1e-13);
  EXPECT_NEAR(t.d, 4.0, 1e-13);
  EXPECT_NEAR(t.out, 4.0, 1e-13);
}

TEST(PidLaw, DerivativeOfMeasurementIgnoresReferenceSteps) {
  Gains g;
  g.kd = 1.0;
  Law on_error(g);
  g.derivative = DerivativeOf::kMeasurement;
  Law on_meas(g);
  on_error.Update(0.0, 0.0, 0.1, 0.1);
  on_meas.Update(0.0, 0.0, 0.1, 0.1);
  // The reference steps 0 -> 1 while x moves 0.1 -> 0.3.
  const Terms te = on_error.Update(1.0, 0.0, 0.3, 0.1);
  const Terms tm = on_meas.Update(1.0, 0.0, 0.3, 0.1);
  EXPECT_NEAR(te.derivative, ((1.0 - 0.3) - (0.0 - 0.1)) / 0.1, 1e-12);  // 8: the kick
  EXPECT_NEAR(tm.derivative, -(0.3 - 0.1) / 0.1, 1e-12);                 // -2: damping only
  // With a constant reference both are the same.
  EXPECT_NEAR(on_error.Update(1.0, 0.0, 0.4, 0.1).derivative, on_meas.Update(1.0, 0.0, 0.4, 0.1).derivative, 1e-12);
}

TEST(PidLaw, Eq27ApproximateDerivativeStepResponse) {
  // kp = 2, kd = 1: T_D = 0.5 s; gamma = 10 gives tf = T_D/gamma = 0.05 s.
  Gains g;
  g.kp = 0.0;  // look at D alone
  g.kd = 1.0;
  g.tf = (1.0 / 2.0) / 10.0;
  const double dt = 0.01, a = std::exp(-dt / g.tf);
  Law law(g);
  EXPECT_EQ(law.Update(0.0, 0.0, 0.0, dt).d, 0.0);  // e = 0 before the step
  double area = 0.0;
  for (int k = 1; k <= 400; ++k) {
    const Terms t = law.Update(1.0, 0.0, 0.0, dt);  // unit step in e at update 1
    // Discrete: (1 - a) a^(k-1) / dt, which is exactly the mean over the
    // interval of the continuous response (1/tf) exp(-t/tf) of s/(1 + tf s).
    const double t0 = (k - 1) * dt, t1 = k * dt;
    const double mean = (std::exp(-t0 / g.tf) - std::exp(-t1 / g.tf)) / dt;
    ASSERT_NEAR(t.derivative, (1.0 - a) * std::pow(a, k - 1) / dt, 1e-12) << k;
    ASSERT_NEAR(t.derivative, mean, 1e-12) << k;
    area += t.derivative * dt;
  }
  EXPECT_NEAR(area, 1.0, 1e-12);  // the step's height
  // First value 18.13/s, far below the unfiltered 100/s.
  Law raw(Gains{0, 0, 1});
  raw.Update(0.0, 0.0, 0.0, dt);
  EXPECT_NEAR(raw.Update(1.0, 0.0, 0.0, dt).derivative, 100.0, 1e-12);
  Law again(g);
  again.Update(0.0, 0.0, 0.0, dt);
  EXPECT_NEAR(again.Update(1.0, 0.0, 0.0, dt).derivative, (1 - std::exp(-0.2)) / dt, 1e-12);
}

// ------------------------------------------------------------ saturations

TEST(PidLaw, ErrorSaturationLimitsPIAndD) {
  Gains g;
  g.kp = 10.0;
  g.ki = 1.0;
  g.kd = 1.0;
  g.error = {-0.2, 0.2};
  Law law(g);
  Terms t = law.Update(1.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(t.error, 1.0);  // the raw error is reported
  EXPECT_EQ(t.error_sat, 0.2);
  EXPECT_NEAR(t.p, 2.0, 1e-15);
  EXPECT_NEAR(law.integral(), 0.02, 1e-15);
  // While the error stays saturated its derivative is 0.
  t = law.Update(2.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(t.derivative, 0.0);
  t = law.Update(-5.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(t.error_sat, -0.2);
  EXPECT_NEAR(t.derivative, -4.0, 1e-12);  // (-0.2 - 0.2) / 0.1
}

TEST(PidLaw, IntegralSaturation) {
  Gains g;
  g.ki = 2.0;
  g.integral = {-0.1, 0.3};
  Law law(g);
  for (int n = 0; n < 20; ++n) law.Update(1.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(law.integral(), 0.3);
  EXPECT_NEAR(law.Update(1.0, 0.0, 0.0, 0.1).i, 0.6, 1e-15);
  for (int n = 0; n < 20; ++n) law.Update(-1.0, 0.0, 0.0, 0.1);
  EXPECT_EQ(law.integral(), -0.1);
}

TEST(PidLaw, OutputClampAndAntiWindupUndoTheLastIntegralStep) {
  Gains g;
  g.kp = 1.0;
  g.ki = 1.0;
  g.output = {-0.5, 1.2};
  Law law(g);
  // e = 1: out = 1 + I, I += 0.1 per update.
  Terms t = law.Update(1.0, 0.0, 0.0, 0.1);
  EXPECT_NEAR(t.out, 1.1, 1e-15);
  t = law.Update(1.0, 0.0, 0.0, 0.1);
  EXPECT_NEAR(law.integral(), 0.2, 1e-15);
  EXPECT_FALSE(t.saturated);
  for (int n = 0; n < 50; ++n) {
    t = law.Update(1.0, 0.0, 0.0, 0.1);
    ASSERT_TRUE(t.saturated);
    ASSERT_NEAR(t.unclamped, 1.3, 1e-14);  // computed with the step, then undone
    ASSERT_EQ(t.out, 1.2);
    ASSERT_NEAR(law.integral(), 0.2, 1e-15) << "the integral must not grow while saturated";
  }
  // When the error reverses, the output leaves saturation at once (no windup
  // to unwind): I = 0.2 - 0.05.
  t = law.Update(1.0, 0.0, 1.5, 0.1);
  EXPECT_FALSE(t.saturated);
  EXPECT_NEAR(t.out, -0.5 + 0.15, 1e-14);
  // The lower bound clamps too.
  t = law.Update(-3.0, 0.0, 0.0, 0.1);
  EXPECT_TRUE(t.saturated);
  EXPECT_EQ(t.out, -0.5);
  EXPECT_NEAR(law.integral(), 0.15, 1e-15);
}

// ------------------------------------------------------------ feed-forward

TEST(PidLaw, FeedForwardTerms) {
  Gains g;
  g.kff = 52.0;
  g.kff_d = 38.58;
  g.kff_lin = 1.17;
  g.kff_quad = 46.27;
  Law law(g);
  const Terms t = law.Update(0.3, 0.1, -0.2, 0.1);
  EXPECT_NEAR(t.ff, 52.0 * 0.09, 1e-13);
  EXPECT_NEAR(t.ff_d, 3.858, 1e-13);
  EXPECT_NEAR(t.ff_drag, (1.17 + 46.27 * 0.2) * -0.2, 1e-13);
  EXPECT_NEAR(t.out, 4.68 + 3.858 - 2.0848, 1e-12);
  // |ref| ref keeps the sign of the reference.
  EXPECT_NEAR(law.Update(-0.3, 0.0, 0.0, 0.1).ff, -4.68, 1e-13);
}

TEST(PidLaw, ResetClearsIntegralAndDerivativeHistory) {
  Gains g;
  g.kp = 1.0;
  g.ki = 1.0;
  g.kd = 1.0;
  g.tf = 0.3;
  Law law(g);
  for (int n = 0; n < 7; ++n) law.Update(1.0, 0.0, 0.1 * n, 0.1);
  ASSERT_NE(law.integral(), 0.0);
  law.Reset();
  Law fresh(g);
  const Terms a = law.Update(0.4, 0.0, 0.1, 0.1), b = fresh.Update(0.4, 0.0, 0.1, 0.1);
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.d, 0.0);
  EXPECT_EQ(law.integral(), fresh.integral());
}

TEST(PidLaw, RejectsNonPositiveDt) {
  Law law(Gains{1.0});
  EXPECT_THROW(law.Update(1.0, 0.0, 0.0, 0.0), std::invalid_argument);
}

// ------------------------------------------------------------ in a world

// BlueROV2 Heavy, 6 DOF, hydrodynamics and restoring; `plugins` inside the vehicle.
std::string World(const std::string& duration, const std::string& rpy, const std::string& plugins,
                  const std::string& extra = "") {
  return "<world name=\"pid\" seed=\"1\">\n<physics step=\"0.001\" duration=\"" + duration +
         "\"/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n<pose xyz=\"0 0 2\" rpy=\"" +
         rpy + "\"/>\n<plugin file=\"hydrodynamics\"/>\n<plugin file=\"restoring\"/>\n" + plugins + "</vehicle>\n" +
         extra + "</world>\n";
}

struct Trace {
  std::vector<double> t;
  std::vector<std::array<double, 12>> state;  // read at the start of step k
  std::vector<std::array<double, 6>> tau;     // commanded during step k
};
Trace RunTrace(const std::string& xml) {
  Trace tr;
  testing::RunWorld(xml, 1000000000, [&](const Simulation& sim) {
    std::array<double, 12> s;
    std::array<double, 6> w;
    for (int i = 0; i < 12; ++i) s[i] = sim.state(0)[i];
    for (int i = 0; i < 6; ++i) w[i] = sim.signal(0, FATHOM_SIG_TAU)[i];
    tr.t.push_back(sim.time() - sim.spec().step);
    tr.state.push_back(s);
    tr.tau.push_back(w);
  });
  return tr;
}

TEST(PidWorld, SurgeReachesTheSteadyStateTheLawPredicts) {
  // VEHICLES.md gains: kp 10 N s/m, kff 52 kg/m, +-81 N. At steady state the
  // PID force balances the damping (thesis eq. 3.16, v = r = 0):
  //   52 |u_d| u_d + 10 (u_d - u) = (1.17 + 46.27 |u|) u,  u_d = 0.3 m/s
  // => 46.27 u^2 + 11.17 u - 7.68 = 0, u = 0.30422 m/s: the feed-forward
  // (52 > 46.27) overshoots the reference by 4.2 mm/s.
  const Trace tr = RunTrace(World("30", "0 0 0",
                                  "<plugin file=\"references\"><step at=\"0\" u=\"0.3\"/></plugin>\n"
                                  "<plugin file=\"pid\" rate=\"10\">\n"
                                  "  <surge kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
                                  "</plugin>\n"));
  const double ud = 0.3, A = 46.27, B = 1.17 + 10.0, C = -(52.0 * ud * ud + 10.0 * ud);
  const double u_ss = (-B + std::sqrt(B * B - 4 * A * C)) / (2 * A);
  ASSERT_NEAR(u_ss, 0.304209, 1e-6);
  const auto& end = tr.state.back();
  std::printf("[ measured ] u(30 s) = %.7f m/s, predicted %.7f m/s\n", end[FATHOM_U], u_ss);
  EXPECT_NEAR(end[FATHOM_U], u_ss, 1e-5);
  EXPECT_NEAR(tr.tau.back()[0], (1.17 + 46.27 * u_ss) * u_ss, 1e-3);
  // Only surge is commanded; the vehicle stays level and on course.
  for (int k = 1; k < 6; ++k) EXPECT_EQ(tr.tau.back()[k], 0.0);
  EXPECT_NEAR(end[FATHOM_YAW], 0.0, 1e-6);
  EXPECT_NEAR(end[FATHOM_PITCH], 0.0, 1e-4);
  // First update: feed-forward 4.68 N + P 3 N; below the 81 N clamp.
  EXPECT_NEAR(tr.tau[0][0], 52.0 * 0.09 + 10.0 * 0.3, 1e-12);
  // 10 Hz: the command is held for 100 physics steps between updates.
  for (size_t k = 1; k < tr.tau.size(); ++k)
    if (k % 100 != 0) ASSERT_EQ(tr.tau[k][0], tr.tau[k - 1][0]) << "step " << k;
  EXPECT_NE(tr.tau[100][0], tr.tau[99][0]);
}

TEST(PidWorld, OutputClampAt81NewtonsOnALargeStep) {
  // u_d = 1.5 m/s: 52 * 2.25 + 10 * 1.5 = 132 N > 81 N, clamped.
  const Trace tr = RunTrace(World("2", "0 0 0",
                                  "<plugin file=\"references\"><step at=\"0\" u=\"1.5\"/></plugin>\n"
                                  "<plugin file=\"pid\" rate=\"10\" dofs=\"u\">\n"
                                  "  <surge kp=\"10\" ki=\"1\" kff=\"52\" max_output=\"81\"/>\n"
                                  "</plugin>\n"));
  EXPECT_EQ(tr.tau[0][0], 81.0);
  EXPECT_EQ(tr.tau[1500][0], 81.0);
}

// Heave alone (level vehicle): m_w w_dot = Z - (1.113 + 50.278 |w|) w, z_dot = w,
// the law at 10 Hz with a zero-order hold, RK4 at the 1 ms physics step.
std::vector<double> DepthReference(const pid::Gains& g, double z0, double z_ref, double from, double to,
                                   double force, double duration) {
  const double m_w = 11.5 + 29.9081, h = 0.001;
  Law law(g);
  double z = z0, w = 0.0, cmd = 0.0;
  std::vector<double> out;
  const long n = std::lround(duration / h);
  for (long k = 0; k <= n; ++k) {
    const double t = k * h;
    out.push_back(z);
    if (k % 100 == 0) cmd = law.Update(z_ref, 0.0, z, 0.1).out;
    const double Z = cmd + (t >= from - 1e-9 && t < to - 1e-9 ? force : 0.0);
    const auto f = [&](double ww) { return (Z - (1.113 + 50.278 * std::fabs(ww)) * ww) / m_w; };
    const double k1 = f(w), k2 = f(w + 0.5 * h * k1), k3 = f(w + 0.5 * h * k2), k4 = f(w + h * k3);
    z += h * (w + h * (k1 + k2 + k3) / 6.0);
    w += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6.0;
  }
  return out;
}

TEST(PidWorld, DepthHoldsAgainstAHeaveDisturbance) {
  // Start at z = 2 m, hold z = 3 m (NED: 1 m deeper). From 30 s to 60 s a
  // 5 N downward body force: P alone would leave 5/60 = 0.083 m; the integral
  // (limit 2 m s, 40 N) removes it.
  const std::string pid =
      "<plugin file=\"references\"><step at=\"0\" z=\"3\"/></plugin>\n"
      "<plugin file=\"pid\" rate=\"10\" dofs=\"z\">\n"
      "  <depth kp=\"60\" ki=\"20\" kd=\"60\" max_integral=\"2\" max_output=\"80\"/>\n"
      "</plugin>\n";
  const Trace tr = RunTrace(World("90", "0 0 0", pid,
                                  "<disturbance vehicle=\"rov\" frame=\"body\" from=\"30\" to=\"60\" "
                                  "wrench=\"0 0 5 0 0 0\"/>\n"));
  pid::Gains g;
  g.kp = 60;
  g.ki = 20;
  g.kd = 60;
  g.integral = {-2, 2};
  g.output = {-80, 80};
  const std::vector<double> ref = DepthReference(g, 2.0, 3.0, 30.0, 60.0, 5.0, 90.0);
  ASSERT_EQ(ref.size(), tr.state.size());
  double dev = 0.0, worst = 0.0;
  for (size_t k = 0; k < ref.size(); ++k) {
    dev = std::max(dev, std::fabs(tr.state[k][FATHOM_Z] - ref[k]));
    if (tr.t[k] >= 30.0 && tr.t[k] < 40.0) worst = std::max(worst, tr.state[k][FATHOM_Z] - 3.0);
  }
  std::printf("[ measured ] depth: max |z - z_1dof| = %.3g m; peak excursion under 5 N = %.5f m\n", dev, worst);
  // 2.24e-4 m of it is Bullet's semi-implicit Euler against RK4 at 1 ms (h w
  // at the peak heave speed); a command late by one 0.1 s update is ~1 cm off.
  EXPECT_LT(dev, 3e-4) << "the 6-DOF world follows the heave-only closed loop";
  const auto z_at = [&](double t) { return tr.state[static_cast<size_t>(std::llround(t * 1000))][FATHOM_Z]; };
  EXPECT_GT(tr.tau[0][2], 0.0) << "deeper reference: push down (+Z)";
  EXPECT_NEAR(tr.tau[0][2], 62.0, 1e-12);  // first update: P 60 N + I 20 * (1 m * 0.1 s), D 0
  EXPECT_NEAR(z_at(29.0), 3.0, 1e-3);
  EXPECT_GT(worst, 0.05) << "the disturbance pushes the vehicle down first";
  EXPECT_NEAR(z_at(59.0), 3.0, 1e-3);
  EXPECT_NEAR(tr.state.back()[FATHOM_Z], 3.0, 1e-3);
  // Holding 5 N: the integral term carries it (Ki I = -5 N) at 59 s.
  EXPECT_NEAR(tr.tau[59000][2], -5.0, 0.05);
}

class PidYawWrap : public ::testing::TestWithParam<const char*> {};

TEST_P(PidYawWrap, TurnsAcrossPlusMinusPiTheShortWay) {
  // Heading 3.0 rad, reference -3.0 rad: the short way is +0.283 rad through
  // +-pi; the long way (-6 rad) would pass through 0.
  const Trace tr = RunTrace(World("30", "0 0 3.0",
                                  "<plugin file=\"references\"><step at=\"0\" yaw=\"-3.0\"/></plugin>\n"
                                  "<plugin file=\"pid\" rate=\"10\" dofs=\"yaw\">\n"
                                  "  <yaw kp=\"1.146\" kd=\"0.859\" derivative=\"" +
                                      std::string(GetParam()) + "\"/>\n</plugin>\n"));
  EXPECT_GT(tr.tau[0][5], 0.0) << "turn positive (clockwise seen from above)";
  bool crossed = false;
  for (size_t k = 0; k < tr.state.size(); ++k) {
    const double psi = tr.state[k][FATHOM_YAW];
    ASSERT_GT(std::fabs(psi), 2.9) << "t = " << tr.t[k] << ": went the long way";
    crossed |= psi < 0.0;
  }
  EXPECT_TRUE(crossed);
  EXPECT_NEAR(WrapError(tr.state.back()[FATHOM_YAW] + 3.0), 0.0, 1e-4);
}
INSTANTIATE_TEST_SUITE_P(Derivative, PidYawWrap, ::testing::Values("error", "measurement"));

// Thesis §5.2.4: heading hold under a 1 N m yaw disturbance from 20 s to 40 s.
// At the end of the disturbance r = 0, so the controller's moment is -1 N m:
//   kp e + ki I = -1 N m, with I held at its limit -max_integral:
//   e = -(1 - ki max_integral) / kp.
double DisturbedYawError(const std::string& yaw_loop, Trace* out = nullptr) {
  Trace tr = RunTrace(World("80", "0 0 0",
                            "<plugin file=\"references\"><step at=\"0\" yaw=\"0\"/></plugin>\n"
                            "<plugin file=\"pid\" rate=\"10\" dofs=\"yaw\">\n" +
                                yaw_loop + "\n</plugin>\n",
                            "<disturbance vehicle=\"rov\" frame=\"body\" from=\"20\" to=\"40\" "
                            "wrench=\"0 0 0 0 0 1\"/>\n"));
  const double e = 0.0 - tr.state[39900][FATHOM_YAW];
  if (out) *out = std::move(tr);
  return e;
}

TEST(PidWorld, ThesisDisturbanceWithVehiclesGainsLeavesTheProportionalError) {
  // kp 1.146 N m/rad, kd 0.859 N m s/rad, no integral: e = -1/1.146 rad = -50.0 deg.
  Trace tr;
  const double e = DisturbedYawError("<yaw kp=\"1.146\" kd=\"0.859\"/>", &tr);
  std::printf("[ measured ] yaw error at 39.9 s, no integral: %.5f rad = %.3f deg (predicted %.3f deg)\n", e,
              e / kDeg, -1.0 / 1.146 / kDeg);
  EXPECT_NEAR(e, -1.0 / 1.146, 1e-3);
  EXPECT_NEAR(tr.state[19900][FATHOM_YAW], 0.0, 1e-6) << "undisturbed before 20 s";
  EXPECT_NEAR(tr.state.back()[FATHOM_YAW], 0.0, 1e-3) << "back on heading after the disturbance";
}

TEST(PidWorld, ThesisDisturbanceSaturatedIntegralLeavesAConstantError) {
  // ki 0.2 N m/(rad s) with |I| <= 1.5 rad s holds at most 0.3 N m: the other
  // 0.7 N m must come from the P term, e = -0.7/1.146 rad = -35.0 deg,
  // constant while the disturbance lasts (the thesis's observation; its 69 deg
  // cannot come from these gains: see the report in docs/controllers/pid.md).
  Trace tr;
  const double e = DisturbedYawError("<yaw kp=\"1.146\" ki=\"0.2\" kd=\"0.859\" max_integral=\"1.5\"/>", &tr);
  const double predicted = -(1.0 - 0.2 * 1.5) / 1.146;
  std::printf("[ measured ] yaw error at 39.9 s, saturated integral: %.5f rad = %.3f deg (predicted %.3f deg)\n", e,
              e / kDeg, predicted / kDeg);
  EXPECT_NEAR(e, predicted, 1e-3);
  // Constant: the same from 35 s to 40 s.
  for (int k = 35000; k < 40000; k += 100) ASSERT_NEAR(-tr.state[k][FATHOM_YAW], predicted, 2e-3) << k;
  // Without the limit the integral takes the whole 1 N m: the error vanishes.
  const double e_free = DisturbedYawError("<yaw kp=\"1.146\" ki=\"0.2\" kd=\"0.859\"/>");
  std::printf("[ measured ] yaw error at 39.9 s, unsaturated integral: %.5f rad\n", e_free);
  EXPECT_LT(std::fabs(e_free), 0.1 * std::fabs(predicted));
}

TEST(PidWorld, StandardConfigurationTwoInstancesAtTwoRates) {
  // Horizontal loops at 20 Hz, vertical ones at 10 Hz, one vehicle.
  const Trace tr =
      RunTrace(World("40", "0.1 -0.1 0",
                     "<plugin file=\"references\"><step at=\"0\" u=\"0.3\" yaw=\"0.5\" z=\"2.5\"/></plugin>\n"
                     "<plugin file=\"pid\" name=\"horizontal\" rate=\"20\" dofs=\"u v yaw\">\n"
                     "  <surge kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
                     "  <sway kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
                     "  <yaw kp=\"1.146\" kd=\"0.859\"/>\n"
                     "</plugin>\n"
                     "<plugin file=\"pid\" name=\"vertical\" rate=\"10\" dofs=\"z roll pitch\">\n"
                     "  <depth kp=\"60\" ki=\"20\" kd=\"60\" max_integral=\"2\" max_output=\"80\"/>\n"
                     "  <roll kp=\"5\" kd=\"2\" max_output=\"10\"/>\n"
                     "  <pitch kp=\"5\" kd=\"2\" max_output=\"10\"/>\n"
                     "</plugin>\n"));
  const auto& s = tr.state.back();
  EXPECT_NEAR(s[FATHOM_YAW], 0.5, 2e-3);
  EXPECT_NEAR(s[FATHOM_Z], 2.5, 2e-3);
  EXPECT_NEAR(s[FATHOM_ROLL], 0.0, 2e-3);
  EXPECT_NEAR(s[FATHOM_PITCH], 0.0, 2e-3);
  EXPECT_NEAR(s[FATHOM_U], 0.304, 3e-3);
  // Each instance holds its command for its own period.
  int changes_x = 0, changes_z = 0;
  for (size_t k = 1; k < tr.tau.size(); ++k) {
    if (tr.tau[k][0] != tr.tau[k - 1][0]) {
      ++changes_x;
      ASSERT_EQ(k % 50, 0u) << "surge (20 Hz) changed at step " << k;
    }
    if (tr.tau[k][2] != tr.tau[k - 1][2]) {
      ++changes_z;
      ASSERT_EQ(k % 100, 0u) << "depth (10 Hz) changed at step " << k;
    }
  }
  EXPECT_GT(changes_x, 400);
  EXPECT_GT(changes_z, 200);
}

TEST(PidWorld, LogColumnsAndMetricsOnlyForConfiguredLoops) {
  auto b = testing::BuildWorld(World("5", "0 0 0",
                                     "<plugin file=\"references\"><step at=\"0\" u=\"0.2\" yaw=\"0.3\"/></plugin>\n"
                                     "<plugin file=\"pid\" rate=\"10\" dofs=\"u v yaw\">\n"
                                     "  <surge kp=\"10\" kff=\"52\"/>\n"
                                     "  <yaw kp=\"1.146\" kd=\"0.859\"/>\n"
                                     "</plugin>\n"));
  const std::vector<std::string> cols = b.sim->log_columns(0);
  const auto has = [&](const std::string& c) { return std::find(cols.begin(), cols.end(), c) != cols.end(); };
  EXPECT_TRUE(has("ref_u"));
  EXPECT_TRUE(has("err_u"));
  EXPECT_TRUE(has("ref_yaw"));
  EXPECT_TRUE(has("err_yaw"));
  EXPECT_FALSE(has("ref_v")) << "sway is owned but has no loop";
  EXPECT_FALSE(has("err_z"));
  const std::string dir = testing::TempDir();
  b.sim->OpenLogs(dir);
  while (b.sim->Step()) {
  }
  b.sim->FlushLogs();
  // The first row (t = 0, after the first update): err is x - ref, the
  // thesis's and the SMC's sign.
  std::ifstream csv(dir + "/rov.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(csv, header) && std::getline(csv, row));
  const auto split = [](const std::string& line) {
    std::vector<std::string> out;
    std::stringstream ss(line);
    for (std::string c; std::getline(ss, c, ',');) out.push_back(c);
    return out;
  };
  const std::vector<std::string> names = split(header), values = split(row);
  ASSERT_EQ(names.size(), values.size());
  const auto value = [&](const std::string& c) {
    const size_t i = std::find(names.begin(), names.end(), c) - names.begin();
    return i < values.size() ? std::stod(values[i]) : NAN;
  };
  EXPECT_EQ(value("t"), 0.0);
  EXPECT_NEAR(value("ref_u"), 0.2, 1e-12);
  EXPECT_NEAR(value("err_u"), -0.2, 1e-12);
  EXPECT_NEAR(value("ref_yaw"), 0.3, 1e-12);
  EXPECT_NEAR(value("err_yaw"), -0.3, 1e-12);
  const auto& m = b.sim->metrics().at("rov").at("pid");
  EXPECT_GT(m.at("rms_err_u"), 0.0);
  EXPECT_NEAR(m.at("max_err_u"), 0.2, 1e-12);  // the first update: u = 0
  EXPECT_NEAR(m.at("max_err_yaw"), 0.3, 1e-12);
  EXPECT_LT(m.at("rms_err_yaw"), 0.3);
  EXPECT_EQ(m.at("sat_time_u"), 0.0);
  EXPECT_EQ(m.count("rms_err_v"), 0u);
  // Owned DOF without a loop: 0.
  EXPECT_EQ(b.sim->signal(0, FATHOM_SIG_TAU)[1], 0.0);
}

// ------------------------------------------------------------ configuration errors

std::string BuildError(const std::string& plugin_xml) {
  return Catch([&] {
    testing::BuildWorld(World("1", "0 0 0", "<plugin file=\"references\"><step u=\"0\"/></plugin>\n" + plugin_xml));
  });
}

TEST(PidConfig, LoopOnADofTheInstanceDoesNotOwn) {
  const std::string m = BuildError("<plugin file=\"pid\" dofs=\"z roll pitch\">\n<depth kp=\"1\"/>\n<surge kp=\"1\"/>\n"
                                   "</plugin>\n");
  EXPECT_NE(m.find("<surge>"), std::string::npos) << m;
  EXPECT_NE(m.find("does not own"), std::string::npos) << m;
  EXPECT_NE(m.find("world.world:10:"), std::string::npos) << m;  // the <surge> line
}

TEST(PidConfig, TwoLoopsOnOneWrenchComponent) {
  std::string m = BuildError("<plugin file=\"pid\">\n<yaw kp=\"1\"/>\n<yaw_rate kp=\"1\"/>\n</plugin>\n");
  EXPECT_NE(m.find("<yaw_rate> and <yaw>"), std::string::npos) << m;
  EXPECT_NE(m.find("N (yaw moment)"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\">\n<depth kp=\"1\"/>\n<heave kp=\"1\"/>\n</plugin>\n");
  EXPECT_NE(m.find("<depth> and <heave>"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\">\n<yaw kp=\"1\"/>\n<yaw kp=\"2\"/>\n</plugin>\n");
  EXPECT_NE(m.find("given twice"), std::string::npos) << m;
}

TEST(PidConfig, NoLoopIsAnError) {
  const std::string m = BuildError("<plugin file=\"pid\" dofs=\"z\"/>\n");
  EXPECT_NE(m.find("no loop configured"), std::string::npos) << m;
}

TEST(PidConfig, DefaultOwnershipIsAllAndConflictsNameTheFix) {
  // Two instances without dofs= both claim everything: the host says so.
  const std::string m = BuildError("<plugin file=\"pid\" name=\"a\"><yaw kp=\"1\"/></plugin>\n"
                                   "<plugin file=\"pid\" name=\"b\"><depth kp=\"1\"/></plugin>\n");
  EXPECT_NE(m.find("both own DOF"), std::string::npos) << m;
  EXPECT_NE(m.find("dofs="), std::string::npos) << m;
}

TEST(PidConfig, BadValuesNameTheKey) {
  std::string m = BuildError("<plugin file=\"pid\"><yaw kp=\"1\" derivative=\"meas\"/></plugin>\n");
  EXPECT_NE(m.find("yaw.derivative"), std::string::npos) << m;
  EXPECT_NE(m.find("error or measurement"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><yaw kp=\"1\" kd=\"1\" tf=\"0.1\" gamma=\"10\"/></plugin>\n");
  EXPECT_NE(m.find("yaw.gamma"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><yaw kd=\"1\" gamma=\"10\"/></plugin>\n");
  EXPECT_NE(m.find("needs kp > 0"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><surge kp=\"1\" min_output=\"5\" max_output=\"2\"/></plugin>\n");
  EXPECT_NE(m.find("surge.min_output"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><surge kp=\"1\" max_output=\"-2\"/></plugin>\n");
  EXPECT_NE(m.find("surge.max_output"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><surge kp=\"1\" min_integral=\"0.5\"/></plugin>\n");
  EXPECT_NE(m.find("contain 0"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><surge kp=\"1\" tf=\"-1\"/></plugin>\n");
  EXPECT_NE(m.find("surge.tf"), std::string::npos) << m;
  m = BuildError("<plugin file=\"pid\"><surge kq=\"1\"/></plugin>\n");
  EXPECT_NE(m.find("surge.kq"), std::string::npos) << m;  // the host: unknown parameter
}

}  // namespace
}  // namespace fathom
