// metrics plugin: the pure step/error/saturation math on synthetic signals with
// analytic answers, and whole runs through the world fixture.
#include <fathom/marine/channel_stats.h>
#include <fathom/plugin.hpp>
#include <fathom/text.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <type_traits>
#include <string>
#include <vector>

#include "plugins/metrics/run_metrics.h"
#include "tests/support/world_fixture.h"

namespace {

namespace m = fathom::metrics;
using fathom::testing::BuildWorld;
using fathom::testing::Catch;

constexpr double kPi = 3.14159265358979323846;

// Samples t = 0, dt, ..., T and d = f(t).
template <class F>
void Sample(double dt, double T, F f, std::vector<double>* t, std::vector<double>* d) {
  t->clear();
  d->clear();
  const long n = std::lround(T / dt);
  for (long k = 0; k <= n; ++k) {
    t->push_back(k * dt);
    d->push_back(f(k * dt));
  }
}

TEST(MetricsMath, FirstOrderStepRiseSettleNoOvershoot) {
  // y = y0 + D (1 - exp(-t/tau)): d = y - y_new = -D exp(-t/tau).
  const double tau = 0.7;
  for (double D : {0.3, -2.0}) {
    std::vector<double> t, d;
    Sample(1e-3, 10.0, [&](double s) { return -D * std::exp(-s / tau); }, &t, &d);
    const m::StepResult r = m::AnalyzeStep(t, d, D, 0.05);
    EXPECT_EQ(r.overshoot_pct, 0.0) << D;
    ASSERT_TRUE(r.rose);
    EXPECT_NEAR(r.rise_s, tau * std::log(9.0), 1e-6) << D;
    ASSERT_TRUE(r.settled);
    EXPECT_NEAR(r.settle_s, tau * std::log(20.0), 1e-6) << D;
    // A 2 % band: tau ln 50.
    EXPECT_NEAR(m::AnalyzeStep(t, d, D, 0.02).settle_s, tau * std::log(50.0), 1e-6) << D;
  }
}

TEST(MetricsMath, SecondOrderUnderdampedOvershootAndSettling) {
  // y = 1 - exp(-z w t) / sqrt(1 - z^2) sin(wd t + acos z), unit step scaled by D.
  const double z = 0.3, w = 2.0, wd = w * std::sqrt(1 - z * z), phi = std::acos(z);
  const auto err = [&](double s) { return -std::exp(-z * w * s) / std::sqrt(1 - z * z) * std::sin(wd * s + phi); };
  for (double D : {0.5, -1.5}) {
    std::vector<double> t, d;
    Sample(1e-3, 30.0, [&](double s) { return D * err(s); }, &t, &d);
    const m::StepResult r = m::AnalyzeStep(t, d, D, 0.05);
    const double os = 100.0 * std::exp(-z * kPi / std::sqrt(1 - z * z));  // 37.23 %
    EXPECT_NEAR(r.overshoot_pct, os, 1e-4) << D;
    ASSERT_TRUE(r.rose);
    // Rise 10-90 %: the crossings of y = 0.1 and 0.9, found by bisection.
    const auto first_cross = [&](double lvl) {
      double a = 0, b = kPi / wd;  // y rises monotonically up to the first peak
      for (int i = 0; i < 200; ++i) {
        const double c = 0.5 * (a + b);
        (1 + err(c) < lvl ? a : b) = c;
      }
      return 0.5 * (a + b);
    };
    EXPECT_NEAR(r.rise_s, first_cross(0.9) - first_cross(0.1), 1e-6) << D;
    // Settling: the true last exit of |y - 1| <= 0.05 (bisection on the last
    // out-of-band sample interval).
    long last = -1;
    for (size_t k = 0; k < t.size(); ++k)
      if (std::fabs(err(t[k])) > 0.05) last = static_cast<long>(k);
    ASSERT_GE(last, 0);
    double a = t[last], b = t[last + 1];
    for (int i = 0; i < 200; ++i) {
      const double c = 0.5 * (a + b);
      (std::fabs(err(c)) > 0.05 ? a : b) = c;
    }
    ASSERT_TRUE(r.settled);
    EXPECT_NEAR(r.settle_s, 0.5 * (a + b), 2e-6) << D;
    // Envelope bound: settled no later than exp(-z w t)/sqrt(1-z^2) = 0.05.
    EXPECT_LT(r.settle_s, std::log(1 / (0.05 * std::sqrt(1 - z * z))) / (z * w));
    EXPECT_GT(r.settle_s, 3.0);
  }
}

TEST(MetricsMath, NotReachedNotSettledAndAlwaysInBand) {
  std::vector<double> t, d;
  // Gets to 80 % only: no rise time, never settles.
  Sample(1e-2, 5.0, [](double s) { return -1.0 + 0.8 * (1 - std::exp(-s)); }, &t, &d);
  m::StepResult r = m::AnalyzeStep(t, d, 1.0, 0.05);
  EXPECT_FALSE(r.rose);
  EXPECT_FALSE(r.settled);
  EXPECT_EQ(r.overshoot_pct, 0.0);
  // Inside the band from the first sample: settles at 0; already at the target: rise 0.
  Sample(1e-2, 5.0, [](double) { return 0.01; }, &t, &d);
  r = m::AnalyzeStep(t, d, 1.0, 0.05);
  ASSERT_TRUE(r.settled);
  EXPECT_EQ(r.settle_s, 0.0);
  ASSERT_TRUE(r.rose);
  EXPECT_EQ(r.rise_s, 0.0);
  EXPECT_NEAR(r.overshoot_pct, 1.0, 1e-12);
}

// The analysis as it was before it streamed (a stored window, two passes):
// the independent reference the streaming StepAnalyzer must equal bit for bit.
m::StepResult StoredWindowReference(const std::vector<double>& t, const std::vector<double>& d, double size,
                                    double band) {
  m::StepResult r;
  const size_t n = std::min(t.size(), d.size());
  if (n == 0 || size == 0.0) return r;
  const double s = size > 0 ? 1.0 : -1.0, mag = std::fabs(size);
  const auto p = [&](size_t k) { return 1.0 + s * d[k] / mag; };
  double peak = 0.0;
  for (size_t k = 0; k < n; ++k) peak = std::max(peak, s * d[k]);
  r.overshoot_pct = 100.0 * peak / mag;
  const auto cross = [&](double lvl) {
    if (p(0) >= lvl) return t[0];
    for (size_t k = 1; k < n; ++k)
      if (p(k) >= lvl) return t[k - 1] + (t[k] - t[k - 1]) * (lvl - p(k - 1)) / (p(k) - p(k - 1));
    return -1.0;
  };
  const double t10 = cross(0.1), t90 = cross(0.9);
  if (t90 >= 0.0) r.rose = true, r.rise_s = t90 - t10;
  const double lim = band * mag;
  if (std::fabs(d[n - 1]) <= lim) {
    r.settled = true;
    size_t last_out = n;
    for (size_t k = n; k-- > 0;)
      if (std::fabs(d[k]) > lim) {
        last_out = k;
        break;
      }
    if (last_out == n) {
      r.settle_s = t[0];
    } else {
      const double a = d[last_out], b = d[last_out + 1], edge = a > 0 ? lim : -lim;
      r.settle_s = t[last_out] + (t[last_out + 1] - t[last_out]) * (a - edge) / (a - b);
    }
  }
  return r;
}

TEST(MetricsMath, StreamingStepAnalysisEqualsTheStoredWindowInConstantMemory) {
  static_assert(std::is_trivially_copyable_v<m::StepAnalyzer>, "the open step is saved as plain bytes");
  const size_t bytes = sizeof(m::StepAnalyzer);
  // Damped oscillations of many shapes, both step signs, noise, several bands.
  uint64_t seed = 12345;
  const auto uniform = [&] {
    seed = seed * 6364136223846793005ull + 1442695040888963407ull;
    return static_cast<double>(seed >> 11) / 9007199254740992.0;
  };
  int compared = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double D = (uniform() < 0.5 ? -1 : 1) * (0.1 + 5 * uniform());
    const double zeta = 0.05 + 1.5 * uniform(), wn = 0.5 + 4 * uniform(), noise = 0.02 * uniform() * std::fabs(D);
    const double band = 0.01 + 0.1 * uniform(), dt = 1e-3 * (1 + 9 * uniform()), T = 2 + 20 * uniform();
    std::vector<double> t, d;
    m::StepAnalyzer a(D, band);
    for (double tt = 0; tt < T; tt += dt) {
      const double wd = wn * std::sqrt(std::max(1e-6, 1 - zeta * zeta));
      const double y = -D * std::exp(-zeta * wn * tt) * std::cos(wd * tt) + noise * (uniform() - 0.5);
      t.push_back(tt), d.push_back(y);
      a.Add(tt, y);
    }
    const m::StepResult ref = StoredWindowReference(t, d, D, band), got = a.Result();
    ASSERT_EQ(got.overshoot_pct, ref.overshoot_pct) << trial;
    ASSERT_EQ(got.rose, ref.rose) << trial;
    ASSERT_EQ(got.rise_s, ref.rise_s) << trial;
    ASSERT_EQ(got.settled, ref.settled) << trial;
    ASSERT_EQ(got.settle_s, ref.settle_s) << trial;
    compared += ref.rose + ref.settled;
  }
  EXPECT_GT(compared, 300);  // most trials rise and many settle: the branches are all exercised
  EXPECT_LE(bytes, 128u);    // whatever the window's length
}

TEST(MetricsMath, TimesOnTheStepGrid) {
  EXPECT_EQ(fathom::FormatDouble(7135 * 0.01), "71.35000000000001");  // what a plain product prints
  EXPECT_EQ(fathom::FormatDouble(fathom::GridTime(7135, 0.01)), "71.35");
  EXPECT_EQ(fathom::FormatDouble(fathom::GridTime(300, 0.001)), "0.3");
  EXPECT_EQ(fathom::FormatDouble(fathom::GridTime(3, 0.1)), "0.3");
  EXPECT_EQ(fathom::FormatDouble(fathom::GridTime(86400000, 0.001)), "86400");
  EXPECT_EQ(fathom::FormatDouble(fathom::OnGrid(71.35000000000001, 0.01)), "71.35");
  EXPECT_EQ(fathom::GridTime(5, 1.0 / 3.0), 5 * (1.0 / 3.0));  // not a short decimal: the plain product
  EXPECT_EQ(fathom::FormatDouble(fathom::RoundDuration(0.1 + 0.2)), "0.3");
  EXPECT_EQ(fathom::FormatDouble(fathom::RoundDuration(1.2345678)), "1.234568");
}

TEST(MetricsMath, ErrorStatsOfASine) {
  // e = A sin(2 pi k / N) over whole periods: rms A/sqrt2, max A, mean|e| -> 2A/pi.
  m::ErrorStats s;
  const double A = 1.7;
  const int N = 100000;
  for (int k = 0; k < N; ++k) s.Add(A * std::sin(2 * kPi * k / N));
  EXPECT_NEAR(s.rms(), A / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.max_abs(), A, 1e-12);
  EXPECT_NEAR(s.mean_abs(), 2 * A / kPi, 1e-8);
  EXPECT_EQ(s.count(), N);
}

TEST(MetricsMath, WrapAndSaturation) {
  EXPECT_NEAR(m::WrapAngle(3 * kPi / 2), -kPi / 2, 1e-15);
  EXPECT_NEAR(m::WrapAngle(-3 * kPi / 2), kPi / 2, 1e-15);
  EXPECT_NEAR(m::WrapAngle(-kPi), kPi, 1e-15);
  EXPECT_NEAR(m::WrapAngle(0.3), 0.3, 1e-15);
  // Range -40..50 N: tolerance 0.09 N.
  EXPECT_TRUE(m::Saturated(50.0, -40.0, 50.0));
  EXPECT_TRUE(m::Saturated(49.92, -40.0, 50.0));
  EXPECT_FALSE(m::Saturated(49.90, -40.0, 50.0));
  EXPECT_TRUE(m::Saturated(-39.92, -40.0, 50.0));
  EXPECT_FALSE(m::Saturated(-39.9, -40.0, 50.0));
  EXPECT_FALSE(m::Saturated(0.0, -40.0, 50.0));
}

TEST(MetricsMath, ChatterOfASquareWave) {
  // +-A, frequency f, sampled at dt over 2 s: 2 jumps of 2A per period = 4 A f.
  fathom::marine::ChannelStats c;
  const double A = 2.0, f = 5.0, dt = 1e-3;
  const int half = 100;  // samples per half period
  for (int k = 0; k <= 2000; ++k) c.Add(k * dt, 0, 0, (k / half) % 2 == 0 ? A : -A);
  EXPECT_NEAR(c.chatter(), 4 * A * f, 1e-12);  // 40 N/s
}

// ---- whole runs ------------------------------------------------------------

std::string RovWorld(const std::string& metrics_attrs, double duration = 25.0) {
  return "<world name=\"m\"><physics step=\"0.001\" duration=\"" + std::to_string(duration) +
         "\"/>"
         "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"><pose xyz=\"0 0 5\"/>"
         "<plugin file=\"references\"><step at=\"0\" u=\"0\"/><step at=\"5\" u=\"0.3\"/></plugin>"
         "<plugin file=\"pid\" rate=\"10\" dofs=\"u\"><surge kp=\"10\" kff=\"52\" max_output=\"81\"/></plugin>"
         "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\"/>"
         "<plugin file=\"metrics\" " +
         metrics_attrs + "/></vehicle></world>";
}

using MetricMap = std::map<std::string, double>;

MetricMap RunMetrics(const std::string& xml, std::vector<double>* u_log = nullptr) {
  auto b = BuildWorld(xml);
  while (b.sim->Step()) {
    if (u_log) u_log->push_back(b.sim->state(0)[FATHOM_U]);
  }
  const auto& all = b.sim->metrics();
  EXPECT_EQ(all.count("rov"), 1u);
  if (!all.count("rov") || !all.at("rov").count("metrics")) return {};
  return all.at("rov").at("metrics");
}

TEST(MetricsWorld, SurgeStepOfBlueRov2) {
  std::vector<double> u;
  const MetricMap mm = RunMetrics(RovWorld("refs=\"u\""), &u);
  for (const char* k : {"rms_err_u", "max_err_u", "mean_abs_err_u", "step1_u_overshoot_pct", "step1_u_rise_s",
                        "step1_u_settle_s", "chatter_tau_X", "chatter_tau_N"})
    EXPECT_EQ(mm.count(k), 1u) << k;
  EXPECT_EQ(mm.count("step2_u_rise_s"), 0u);  // one step only (the one at t=0 is no jump)
  EXPECT_EQ(mm.count("rms_err_z"), 0u);       // not listed
  EXPECT_EQ(mm.count("sat_time_any"), 0u);    // no thrusters
  const double rise = mm.at("step1_u_rise_s"), settle = mm.at("step1_u_settle_s");
  std::printf("u step: rise %.4f s, settle %.4f s, overshoot %.4f %%, rms %.5f, max %.5f, chatter X %.4f N/s\n", rise,
              settle, mm.at("step1_u_overshoot_pct"), mm.at("rms_err_u"), mm.at("max_err_u"), mm.at("chatter_tau_X"));
  // About 2.2 time constants of M/(kp + damping) ~ 1 s.
  EXPECT_GT(rise, 1.0);
  EXPECT_LT(rise, 4.0);
  EXPECT_GE(settle, rise);
  EXPECT_LT(settle, 20.0);
  // Before the step the error is 0, then it starts at 0.3: the max is the step.
  EXPECT_NEAR(mm.at("max_err_u"), 0.3, 1e-9);
  EXPECT_GT(mm.at("rms_err_u"), 0.0);
  EXPECT_LT(mm.at("rms_err_u"), 0.3);
  // Cross-check the rise time against the sampled surge speed (after Step k the
  // state is the one read at its start, t = k dt): 10 % and 90 % of 0.3.
  double t10 = -1, t90 = -1;
  for (size_t k = 5000; k < u.size(); ++k) {
    const double t = k * 1e-3;
    if (t10 < 0 && u[k] >= 0.03) t10 = t;
    if (t90 < 0 && u[k] >= 0.27) t90 = t;
  }
  ASSERT_GT(t90, 0);
  EXPECT_NEAR(rise, t90 - t10, 2.5e-3);
  // Only the PID's surge force changes: chatter in the others is 0.
  EXPECT_GT(mm.at("chatter_tau_X"), 0.0);
  EXPECT_EQ(mm.at("chatter_tau_Y"), 0.0);
  EXPECT_EQ(mm.at("chatter_tau_N"), 0.0);

  // auto: the same numbers, u being the only nonzero reference.
  const MetricMap ma = RunMetrics(RovWorld(""));
  EXPECT_EQ(ma.at("step1_u_rise_s"), rise);
  EXPECT_EQ(ma.at("rms_err_u"), mm.at("rms_err_u"));
  EXPECT_EQ(ma.count("rms_err_z"), 0u);
  EXPECT_EQ(ma.count("rms_err_yaw"), 0u);

  // from after the step: no step analysed, errors only from 15 s on.
  const MetricMap mf = RunMetrics(RovWorld("refs=\"u\" from=\"15\""));
  EXPECT_EQ(mf.count("step1_u_rise_s"), 0u);
  EXPECT_LT(mf.at("max_err_u"), 0.3 * 0.05);
}

TEST(MetricsWorld, LogColumns) {
  const auto has = [](const std::vector<std::string>& c, const std::string& n) {
    return std::find(c.begin(), c.end(), n) != c.end();
  };
  auto b = BuildWorld(RovWorld("refs=\"u yaw\"", 1.0));
  const std::vector<std::string> cols = b.sim->log_columns(0);
  EXPECT_TRUE(has(cols, "m_err_u"));
  EXPECT_TRUE(has(cols, "m_err_yaw"));
  EXPECT_FALSE(has(cols, "m_err_z"));
  EXPECT_FALSE(has(cols, "m_sat_count"));  // no thrusters
  auto a = BuildWorld(RovWorld("", 1.0));
  for (const std::string& c : a.sim->log_columns(0)) EXPECT_NE(c.rfind("m_", 0), 0u) << c;
}

TEST(MetricsWorld, ConstantScriptedWrenchHasZeroChatter) {
  const MetricMap mm = RunMetrics(
      "<world name=\"c\"><physics step=\"0.001\" duration=\"5\"/>"
      "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"><pose xyz=\"0 0 5\"/>"
      "<plugin file=\"scripted_wrench\"><constant wrench=\"20 0 0 0 0 3\"/></plugin>"
      "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\"/>"
      "<plugin file=\"metrics\" refs=\"u\"/></vehicle></world>");
  ASSERT_EQ(mm.count("chatter_tau_X"), 1u);
  EXPECT_EQ(mm.at("chatter_tau_X"), 0.0);
  EXPECT_EQ(mm.at("chatter_tau_N"), 0.0);
  // No reference: the error is -u, its max the largest surge speed.
  EXPECT_GT(mm.at("max_err_u"), 0.1);
}

// 1000 N of surge is beyond the BlueROV2's eight thrusters. With
// saturation="clip" every thruster is clipped after the thruster lag and
// stays there (the vertical four cancel the pitch moment of the horizontal
// thrust, which acts off the body origin); with "scale" only the binding pair
// (3 and 4, pushing against their smaller reverse limit) sits at a limit.
// The per-thruster times must equal a count made here from the bus signals.
void CheckSaturation(const std::string& policy, int expected_saturated) {
  SCOPED_TRACE(policy);
  auto b = BuildWorld(
      "<world name=\"s\"><physics step=\"0.001\" duration=\"3\"/>"
      "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"><pose xyz=\"0 0 5\"/>"
      "<plugin file=\"scripted_wrench\"><constant wrench=\"1000 0 0 0 0 0\"/></plugin>"
      "<plugin file=\"static_allocation\" saturation=\"" + policy + "\"/><plugin file=\"thrusters\" command=\"thrust\"/>"
      "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\"/>"
      "<plugin file=\"metrics\"/></vehicle></world>");
  const int n = b.sim->signal_size(0, "thruster_thrust");
  ASSERT_EQ(n, 8);
  std::vector<double> sat(n, 0.0);
  double any = 0.0;
  for (bool more = true; more;) {
    more = b.sim->Step();
    if (!more) break;  // the last sample (t = duration) adds no time
    const double* th = b.sim->signal(0, "thruster_thrust");
    const double* lim = b.sim->signal(0, "thruster_limits");
    bool a = false;
    for (int i = 0; i < n; ++i)
      if (m::Saturated(th[i], lim[2 * i], lim[2 * i + 1])) {
        sat[i] += 1e-3;
        a = true;
      }
    if (a) any += 1e-3;
  }
  const auto& mm = b.sim->metrics().at("rov").at("metrics");
  int saturated = 0;
  for (int i = 0; i < n; ++i) {
    const double v = mm.at("sat_time_" + std::to_string(i + 1));
    EXPECT_NEAR(v, sat[i], 1e-9) << i;
    if (v > 0) {
      ++saturated;
      EXPECT_GT(v, 1.0) << i;
      EXPECT_LT(v, 3.0) << i;
    }
  }
  EXPECT_EQ(saturated, expected_saturated);
  EXPECT_NEAR(mm.at("sat_time_any"), any, 1e-9);
  std::printf("%s:", policy.c_str());
  for (int i = 0; i < n; ++i) std::printf(" sat_time_%d %.3f", i + 1, mm.at("sat_time_" + std::to_string(i + 1)));
  std::printf(" sat_time_any %.3f s\n", mm.at("sat_time_any"));
  EXPECT_EQ(mm.count("sat_time_9"), 0u);
}

TEST(MetricsWorld, ThrusterSaturationTime) {
  CheckSaturation("clip", 8);
  CheckSaturation("scale", 2);
}

// A reference that keeps moving after a jump (a sine, as a guidance plugin's
// is) is no step response: no step metrics and not one warning, however many
// jumps cross step_threshold; a held step in the same run is still analysed.
TEST(MetricsWorld, MovingReferencesAreNoStepsAndMakeNoNoise) {
  const std::string xml = R"(<world name="m"><physics step="0.01" duration="40"/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf"><pose xyz="0 0 5"/>
      <plugin file="references"><step at="0" u="0" z="5"/><step at="5" z="6"/>
        <sine var="yaw" amplitude="1" frequency="0.05"/></plugin>
      <plugin file="pid" rate="10" dofs="z"><depth kp="200" kd="150"/></plugin>
      <plugin file="hydrodynamics"/><plugin file="restoring"/>
      <plugin file="metrics" refs="z yaw" step_threshold="0.001"/></vehicle></world>)";
  ::testing::internal::CaptureStderr();
  const MetricMap mm = RunMetrics(xml);
  const std::string err = ::testing::internal::GetCapturedStderr();
  // yaw changes by 2 pi 0.05 0.01 ~ 3.1e-3 rad per step at most: > step_threshold on most steps.
  for (const auto& [k, v] : mm) EXPECT_EQ(k.find("_yaw_"), std::string::npos) << k;
  EXPECT_EQ(mm.count("rms_err_yaw"), 1u);   // the tracking error still counts
  EXPECT_EQ(mm.count("step1_z_overshoot_pct"), 1u);
  EXPECT_EQ(mm.count("step2_z_overshoot_pct"), 0u);
  EXPECT_EQ(err.find("yaw"), std::string::npos) << err;
}

// Steps that never rise nor settle: one warning line per variable and kind,
// listing the steps with their times on the step grid (t=0.3, not
// 0.30000000000000004; 1.35, not 1.3500000000000001). The steps are 1.05 s
// apart, more than min_hold (1 s); two more jumps 0.05 s apart (a moving reference) count as none.
TEST(MetricsWorld, UnfinishedStepsWarnOncePerVariableWithGridTimes) {
  const std::string xml = R"(<world name="m"><physics step="0.01" duration="3"/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf"><pose xyz="0 0 5"/>
      <plugin file="references"><step at="0" u="0"/><step at="0.3" u="0.5"/><step at="1.35" u="1"/>
        <step at="2.5" u="2"/><step at="2.55" u="3"/></plugin>
      <plugin file="metrics" refs="u"/></vehicle></world>)";
  ::testing::internal::CaptureStderr();
  const MetricMap mm = RunMetrics(xml);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(mm.count("step1_u_overshoot_pct"), 1u);
  EXPECT_EQ(mm.count("step2_u_overshoot_pct"), 1u);
  EXPECT_EQ(mm.count("step3_u_overshoot_pct"), 0u);  // 2.5 and 2.55: 0.05 s apart, a moving reference
  EXPECT_EQ(mm.count("step1_u_rise_s"), 0u);
  const std::string rise = "metrics: u never reached 90 % of its step in step 1 (t=0.3 s), 2 (t=1.35 s); their "
                           "step<j>_u_rise_s are not reported\n";
  const std::string settle = "metrics: u did not settle within the band after step 1 (t=0.3 s), 2 (t=1.35 s); "
                             "their step<j>_u_settle_s are not reported\n";
  EXPECT_NE(err.find(rise), std::string::npos) << err;
  EXPECT_NE(err.find(settle), std::string::npos) << err;
  size_t lines = 0;
  for (char c : err) lines += c == '\n';
  EXPECT_EQ(lines, 2u) << err;
}

TEST(MetricsWorld, BadParametersNameTheKey) {
  std::string e = Catch([] { BuildWorld(RovWorld("refs=\"u yawx\"")); });
  EXPECT_NE(e.find("refs"), std::string::npos) << e;
  EXPECT_NE(e.find("yaw"), std::string::npos) << e;
  e = Catch([] { BuildWorld(RovWorld("band=\"1.5\"")); });
  EXPECT_NE(e.find("band"), std::string::npos) << e;
  e = Catch([] { BuildWorld(RovWorld("from=\"30\"")); });
  EXPECT_NE(e.find("from"), std::string::npos) << e;
  e = Catch([] { BuildWorld(RovWorld("step_threshold=\"0\"")); });
  EXPECT_NE(e.find("step_threshold"), std::string::npos) << e;
}

}  // namespace
