// state_sensor: the noise model (pure math) and the plugin in a world.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "plugins/state_sensor/state_sensor_model.h"
#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using sensor::Gaussian;
using sensor::kNumChannels;
using sensor::SensorConfig;
using sensor::StateSensorModel;

using testing::Catch;

// ---------------------------------------------------------------- the model

TEST(Gaussian, StandardNormalMoments) {
  Gaussian g(12345);
  const int n = 1000000;
  double s1 = 0, s2 = 0, s4 = 0, within1 = 0;
  for (int i = 0; i < n; ++i) {
    const double x = g();
    s1 += x;
    s2 += x * x;
    s4 += x * x * x * x;
    within1 += std::fabs(x) < 1.0;
  }
  EXPECT_NEAR(s1 / n, 0.0, 4.0 / std::sqrt(n));               // 4 sigma of the mean
  EXPECT_NEAR(s2 / n, 1.0, 4.0 * std::sqrt(2.0 / n));          // var of x^2 is 2
  EXPECT_NEAR(s4 / n, 3.0, 4.0 * std::sqrt(96.0 / n));         // var of x^4 is 96
  EXPECT_NEAR(within1 / n, 0.682689, 4.0 * std::sqrt(0.2166 / n));
}

TEST(Gaussian, SameSeedSameSequenceOtherSeedOther) {
  Gaussian a(7), b(7), c(8);
  int differ = 0;
  for (int i = 0; i < 1000; ++i) {
    const double x = a(), y = b(), z = c();
    EXPECT_EQ(x, y);  // bit-identical
    differ += x != z;
  }
  EXPECT_EQ(differ, 1000);
}

TEST(Gaussian, KnownFirstValuesAreStable) {
  // Pinned so that a change of generator or transform (which would change
  // every noisy run of every world) is noticed. Tolerance: libm rounding only.
  Gaussian g(1);
  EXPECT_NEAR(g(), 1.312851528985562, 1e-14);
  EXPECT_NEAR(g(), 1.5159465040060625, 1e-14);
  EXPECT_NEAR(g(), 1.2506039211781217, 1e-14);
  EXPECT_NEAR(g(), 0.16617138105239221, 1e-14);
}

TEST(WrapToPi, MapsIntoHalfOpenInterval) {
  EXPECT_DOUBLE_EQ(sensor::WrapToPi(0.3), 0.3);
  EXPECT_NEAR(sensor::WrapToPi(3.0 * M_PI / 2.0), -M_PI / 2.0, 1e-15);
  EXPECT_NEAR(sensor::WrapToPi(-3.0 * M_PI / 2.0), M_PI / 2.0, 1e-15);
  EXPECT_NEAR(sensor::WrapToPi(7.0), 7.0 - 2.0 * M_PI, 1e-15);
  EXPECT_EQ(sensor::WrapToPi(-M_PI), M_PI);  // -pi is outside (-pi, pi]
  EXPECT_EQ(sensor::WrapToPi(M_PI), M_PI);
}

TEST(SigmaFromPower, SimulinkBandLimitedWhiteNoise) {
  // Thesis §5.1.5: power 1e-6 at Simulink's default sample time 0.1 s.
  EXPECT_DOUBLE_EQ(sensor::SigmaFromPower(1e-6, 0.1), std::sqrt(1e-5));
  EXPECT_NEAR(sensor::SigmaFromPower(1e-6, 0.1), 3.16227766e-3, 1e-11);
  EXPECT_DOUBLE_EQ(sensor::SigmaFromPower(1e-6, 0.001), 0.031622776601683791);
}

TEST(StateSensorModel, NoiseMeanAndSigmaOver1e5Samples) {
  SensorConfig c;
  c.sigma[sensor::kU] = 0.02;
  c.sigma[sensor::kYaw] = 0.001;
  c.sigma[sensor::kZ] = 0.5;
  StateSensorModel m(c, 42);
  const double truth[12] = {1, 2, 3, 0.1, -0.2, 0.3, 0.5, 0.1, -0.05, 0.01, 0.02, 0.03};
  const int n = 100000;
  double sum[12] = {}, sq[12] = {};
  double cross = 0;  // u-yaw correlation
  for (int k = 0; k < n; ++k) {
    double out[12];
    m.Measure(truth, 0.01, out);
    for (int i = 0; i < 12; ++i) {
      const double e = out[i] - truth[i];
      sum[i] += e;
      sq[i] += e * e;
    }
    cross += (out[sensor::kU] - truth[sensor::kU]) / 0.02 * (out[sensor::kYaw] - truth[sensor::kYaw]) / 0.001;
  }
  for (int i : {sensor::kU, sensor::kYaw, sensor::kZ}) {
    const double sigma = c.sigma[i];
    const double mean = sum[i] / n;
    const double sd = std::sqrt(sq[i] / n - mean * mean);
    EXPECT_NEAR(mean, 0.0, 4.0 * sigma / std::sqrt(n)) << sensor::kChannelNames[i];
    EXPECT_NEAR(sd / sigma, 1.0, 0.01) << sensor::kChannelNames[i];  // sampling error 0.22 %
  }
  // Channels without noise are exact.
  for (int i : {sensor::kX, sensor::kY, sensor::kRoll, sensor::kPitch, sensor::kV, sensor::kW, sensor::kP,
                sensor::kQ, sensor::kR}) {
    EXPECT_EQ(sum[i], 0.0) << sensor::kChannelNames[i];
    EXPECT_EQ(sq[i], 0.0) << sensor::kChannelNames[i];
  }
  EXPECT_NEAR(cross / n, 0.0, 4.0 / std::sqrt(n));  // independent channels
}

TEST(StateSensorModel, ResetReplaysTheSameNoise) {
  SensorConfig c;
  c.sigma.fill(0.1);
  StateSensorModel m(c, 3);
  const double truth[12] = {};
  std::vector<double> first;
  for (int k = 0; k < 50; ++k) {
    double out[12];
    m.Measure(truth, 0.1, out);
    first.insert(first.end(), out, out + 12);
  }
  m.Reset();
  for (int k = 0; k < 50; ++k) {
    double out[12];
    m.Measure(truth, 0.1, out);
    for (int i = 0; i < 12; ++i) ASSERT_EQ(out[i], first[12 * k + i]);
  }
}

TEST(StateSensorModel, ChannelNoiseDoesNotDependOnOtherChannels) {
  SensorConfig a, b;
  a.sigma[sensor::kU] = 0.01;
  b.sigma[sensor::kU] = 0.01;
  b.sigma[sensor::kV] = 0.3;
  b.sigma[sensor::kR] = 0.2;
  StateSensorModel ma(a, 9), mb(b, 9);
  const double truth[12] = {};
  for (int k = 0; k < 100; ++k) {
    double oa[12], ob[12];
    ma.Measure(truth, 0.1, oa);
    mb.Measure(truth, 0.1, ob);
    ASSERT_EQ(oa[sensor::kU], ob[sensor::kU]);
  }
}

TEST(StateSensorModel, NoisyAnglesAreWrapped) {
  SensorConfig c;
  c.sigma[sensor::kYaw] = 0.05;
  c.sigma[sensor::kRoll] = 0.05;
  StateSensorModel m(c, 5);
  const double truth[12] = {0, 0, 0, -M_PI + 1e-3, 0, M_PI - 1e-3, 0, 0, 0, 0, 0, 0};
  int crossed = 0;
  for (int k = 0; k < 2000; ++k) {
    double out[12];
    m.Measure(truth, 0.1, out);
    for (int i : {sensor::kRoll, sensor::kYaw}) {
      ASSERT_GT(out[i], -M_PI);
      ASSERT_LE(out[i], M_PI);
      // The error, taken the short way round, is the small noise.
      ASSERT_LT(std::fabs(sensor::WrapToPi(out[i] - truth[i])), 0.05 * 6);
    }
    crossed += out[sensor::kYaw] < 0;
  }
  EXPECT_GT(crossed, 900);  // about half the draws cross +pi and wrap to near -pi
  EXPECT_LT(crossed, 1100);
}

TEST(StateSensorModel, DeadReckoningIsExactWithoutNoise) {
  SensorConfig c;
  c.mode = SensorConfig::Mode::kDeadReckoning;
  StateSensorModel m(c, 1);
  // Constant body velocity with roll, pitch and yaw: p_k = p_0 + k dt R v.
  const double truth[12] = {1, -2, 3, 0.2, -0.1, 2.5, 0.4, -0.3, 0.1, 0, 0, 0};
  const Eigen::Vector3d v(0.4, -0.3, 0.1);
  const Eigen::Vector3d p0(1, -2, 3);
  const Eigen::Vector3d step = math::Rzyx(0.2, -0.1, 2.5) * v * 0.05;
  double out[12];
  for (int k = 0; k <= 400; ++k) {
    m.Measure(truth, 0.05, out);
    const Eigen::Vector3d expected = p0 + static_cast<double>(k) * step;
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(out[i], expected[i], 1e-12) << "k=" << k;
  }
  for (int i = 3; i < 12; ++i) EXPECT_EQ(out[i], truth[i]);
}

TEST(StateSensorModel, DvlBiasDriftsAsBiasTimesTime) {
  SensorConfig c;
  c.mode = SensorConfig::Mode::kDeadReckoning;
  c.dvl_bias = Eigen::Vector3d(0.01, -0.002, 0.0);
  StateSensorModel m(c, 1);
  const double truth[12] = {0, 0, 5, 0, 0, M_PI / 2, 0, 0, 0, 0, 0, 0};  // at rest, facing east
  double out[12];
  for (int k = 0; k <= 1000; ++k) m.Measure(truth, 0.1, out);  // 100 s
  // Body x is east, body y is south: drift = 100 s * (0.002 north, 0.01 east).
  EXPECT_NEAR(out[0], 0.2, 1e-12);
  EXPECT_NEAR(out[1], 1.0, 1e-12);
  EXPECT_NEAR(out[2], 5.0, 1e-12);
  EXPECT_NEAR(out[sensor::kU], 0.01, 1e-15);  // the DVL reports the biased velocity
}

TEST(StateSensorModel, DeadReckoningErrorIsARandomWalk) {
  // DVL white noise sigma on u and v: after N updates of dt each, each
  // horizontal position error has standard deviation sigma dt sqrt(N).
  SensorConfig c;
  c.mode = SensorConfig::Mode::kDeadReckoning;
  c.sigma[sensor::kU] = c.sigma[sensor::kV] = 0.02;
  const double dt = 0.1;
  const int n_steps = 400, n_runs = 3000;
  const double truth[12] = {0, 0, 0, 0, 0, 0.4, 0.3, 0, 0, 0, 0, 0};
  double sq_half = 0, sq_end = 0;
  for (int run = 0; run < n_runs; ++run) {
    StateSensorModel m(c, 1000 + run);
    double out[12];
    for (int k = 0; k <= n_steps; ++k) {
      m.Measure(truth, dt, out);
      const Eigen::Vector3d p_true = static_cast<double>(k) * dt * math::Rzyx(0, 0, 0.4) *
                                     Eigen::Vector3d(0.3, 0, 0);
      const double ex = out[0] - p_true.x(), ey = out[1] - p_true.y();
      if (k == n_steps / 4) sq_half += ex * ex + ey * ey;
      if (k == n_steps) sq_end += ex * ex + ey * ey;
    }
  }
  const double sd_end = std::sqrt(sq_end / (2.0 * n_runs));  // per axis
  const double sd_quarter = std::sqrt(sq_half / (2.0 * n_runs));
  const double expected = 0.02 * dt * std::sqrt(n_steps);
  EXPECT_NEAR(sd_end / expected, 1.0, 0.04);  // sampling error ~1.3 %
  EXPECT_NEAR(sd_end / sd_quarter, 2.0, 0.1);  // grows as sqrt(T)
}

// ---------------------------------------------------------------- in a world

// A BlueROV2 Heavy without hydrodynamics (no forces act: it coasts) and a sensor.
std::string World(const std::string& sensor, const std::string& velocity = "uvw=\"0.3 0.1 -0.05\"",
                  const std::string& duration = "2", int seed = 11, const std::string& integrator = "rk4") {
  return "<world name=\"sensor\" seed=\"" + std::to_string(seed) + "\">\n<physics step=\"0.001\" integrator=\"" +
         integrator + "\" duration=\"" + duration + "\"/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n" +
         "<pose xyz=\"1 -2 3\" rpy=\"0 0 0.7\"/>\n<velocity " + velocity + "/>\n" + sensor + "\n</vehicle>\n</world>\n";
}

struct Trace {
  std::vector<std::array<double, 12>> state, meas;  // after each step
};
Trace RunTrace(const std::string& xml) {
  Trace tr;
  testing::RunWorld(xml, 1000000, [&](const Simulation& sim) {
    std::array<double, 12> s, m;
    const double* meas = sim.signal(0, FATHOM_SIG_STATE_MEAS);
    for (int i = 0; i < 12; ++i) {
      s[i] = sim.state(0)[i];
      m[i] = meas[i];
    }
    tr.state.push_back(s);
    tr.meas.push_back(m);
  });
  return tr;
}

TEST(StateSensorPlugin, WithoutNoiseMeasuredEqualsTrue) {
  const Trace tr = RunTrace(World("<plugin file=\"state_sensor\"/>"));
  ASSERT_GT(tr.state.size(), 1000u);
  for (size_t k = 0; k < tr.state.size(); ++k)
    for (int i = 0; i < 12; ++i) ASSERT_EQ(tr.meas[k][i], tr.state[k][i]) << k << " " << i;
}

TEST(StateSensorPlugin, PowerBecomesSigmaAtTheSensorRateAndMatchesTheModel) {
  // rate 10 Hz: Ts = 0.1 s, sigma = sqrt(1e-6 / 0.1). With seed="5" the noise is
  // exactly the model's sequence: 12 draws per update, channel u is draw 6.
  const Trace tr = RunTrace(World("<plugin file=\"state_sensor\" rate=\"10\" seed=\"5\"><power u=\"1e-6\"/></plugin>"));
  const double sigma = std::sqrt(1e-6 / 0.1);
  Gaussian g(5);
  int updates = 0;
  for (size_t k = 0; k < tr.state.size(); k += 100) {
    double n[12];
    for (double& x : n) x = g();
    EXPECT_NEAR(tr.meas[k][FATHOM_U] - tr.state[k][FATHOM_U], sigma * n[6], 1e-15) << "step " << k;
    ++updates;
  }
  EXPECT_EQ(updates, 21);  // t = 0, 0.1, ..., 2.0 (the last step senses too)
}

TEST(StateSensorPlugin, HoldsBetweenUpdatesAtItsRate) {
  const Trace tr = RunTrace(World("<plugin file=\"state_sensor\" rate=\"20\"><noise u=\"0.01\" x=\"0.01\"/></plugin>"));
  // 20 Hz at a 1 ms step: a new measurement at steps 0, 50, 100, ... and the
  // value holds in between, although the true state moves every step.
  int changes = 0;
  for (size_t k = 1; k < tr.state.size(); ++k) {
    const bool changed = tr.meas[k] != tr.meas[k - 1];
    ASSERT_EQ(changed, k % 50 == 0) << "step " << k;
    changes += changed;
    // Held from the last update step.
    const size_t last = k - k % 50;
    ASSERT_EQ(tr.meas[k][FATHOM_Y], tr.state[last][FATHOM_Y]);
    ASSERT_NE(tr.state[k][FATHOM_X], tr.state[k - 1][FATHOM_X]);
  }
  EXPECT_EQ(changes, 40);
}

TEST(StateSensorPlugin, DeterministicPerSeedAndDifferentAcrossSeeds) {
  const std::string s = "<plugin file=\"state_sensor\"><noise all=\"0.01\"/></plugin>";
  const Trace a = RunTrace(World(s, "uvw=\"0.3 0.1 -0.05\"", "1", 11));
  const Trace b = RunTrace(World(s, "uvw=\"0.3 0.1 -0.05\"", "1", 11));
  const Trace c = RunTrace(World(s, "uvw=\"0.3 0.1 -0.05\"", "1", 12));
  ASSERT_EQ(a.meas.size(), b.meas.size());
  int differ = 0;
  for (size_t k = 0; k < a.meas.size(); ++k) {
    ASSERT_EQ(a.meas[k], b.meas[k]) << "step " << k;
    for (int i = 0; i < 12; ++i) differ += a.meas[k][i] != c.meas[k][i];
  }
  EXPECT_EQ(differ, static_cast<int>(12 * a.meas.size()));
}

TEST(StateSensorPlugin, NoiseStatisticsInAWorld) {
  // Vehicle at rest; 20001 updates of yaw and w noise.
  const Trace tr =
      RunTrace(World("<plugin file=\"state_sensor\"><noise yaw=\"0.002\" w=\"0.05\"/></plugin>", "uvw=\"0 0 0\"", "20"));
  const int n = static_cast<int>(tr.meas.size());
  for (auto [i, sigma] : {std::pair<int, double>{FATHOM_YAW, 0.002}, {FATHOM_W, 0.05}}) {
    double s1 = 0, s2 = 0;
    for (int k = 0; k < n; ++k) {
      const double e = tr.meas[k][i] - tr.state[k][i];
      s1 += e;
      s2 += e * e;
    }
    EXPECT_NEAR(s1 / n, 0.0, 4.0 * sigma / std::sqrt(n));
    EXPECT_NEAR(std::sqrt(s2 / n) / sigma, 1.0, 0.03);  // sampling error 0.5 %
  }
}

TEST(StateSensorPlugin, DeadReckoningWithoutNoiseFollowsTheStraightLineTo1e9) {
  // Coasting while spinning about z: a straight line in NED, but body velocity
  // and yaw change every step, so the rotation into NED is exercised.
  const Trace tr = RunTrace(World("<plugin file=\"state_sensor\" mode=\"dead_reckoning\"/>",
                                  "uvw=\"0.4 -0.2 0.1\" pqr=\"0 0 0.3\"", "20"));
  ASSERT_EQ(tr.state.size(), 20001u);
  double max_err = 0;
  for (size_t k = 0; k < tr.state.size(); ++k)
    for (int i = 0; i < 3; ++i) max_err = std::max(max_err, std::fabs(tr.meas[k][i] - tr.state[k][i]));
  EXPECT_LT(max_err, 1e-9);
  // It did move and turn.
  EXPECT_GT(std::hypot(tr.state.back()[0] - 1.0, tr.state.back()[1] + 2.0), 8.0);
  double min_u = 1.0;
  for (const auto& s : tr.state) min_u = std::min(min_u, s[FATHOM_U]);
  EXPECT_LT(min_u, -0.3);  // half a turn: surge reversed
}

TEST(StateSensorPlugin, DeadReckoningWithoutNoiseFollowsACurvedAcceleratingPath) {
  // A constant body force and yaw moment: the vehicle speeds up and turns, so
  // NED velocity changes every step. The newest sample over the interval that
  // ends at it is how the Euler engine integrates too, so there it is exact;
  // using the previous sample instead would be off by dt * (change of
  // velocity), here 1.6 mm. With RK4 the truth is the exact integral, and the
  // backward rectangle rule is off by (dt/2) (v_NED(T) - v_NED(0)) + O(dt^2)
  // (Euler-Maclaurin).
  const std::string plugins = "<plugin file=\"state_sensor\" mode=\"dead_reckoning\"/>\n"
                              "<plugin file=\"scripted_wrench\"><constant wrench=\"3 1 -0.5 0 0 0.02\"/></plugin>";
  const Trace euler = RunTrace(World(plugins, "uvw=\"0.1 0 0\"", "10", 11, "euler"));
  double max_err = 0;
  for (size_t k = 0; k < euler.state.size(); ++k)
    for (int i = 0; i < 3; ++i) max_err = std::max(max_err, std::fabs(euler.meas[k][i] - euler.state[k][i]));
  EXPECT_LT(max_err, 1e-9);
  const auto& s = euler.state.back();
  EXPECT_GT(std::hypot(s[FATHOM_U], s[FATHOM_V]), 1.0);  // accelerated (from 0.1 m/s)
  EXPECT_GT(std::fabs(s[FATHOM_R]), 0.5);                // and turning

  const Trace rk4 = RunTrace(World(plugins, "uvw=\"0.1 0 0\"", "10", 11, "rk4"));
  const auto v_ned = [](const std::array<double, 12>& x) {
    return (fathom::math::Rzyx(x[FATHOM_ROLL], x[FATHOM_PITCH], x[FATHOM_YAW]) *
            Eigen::Vector3d(x[FATHOM_U], x[FATHOM_V], x[FATHOM_W]))
        .eval();
  };
  // The first sample is at t = dt (after the first step); the estimate starts at the true position then.
  const Eigen::Vector3d predicted = 0.5 * 0.001 * (v_ned(rk4.state.back()) - v_ned(rk4.state.front()));
  Eigen::Vector3d err;
  for (int i = 0; i < 3; ++i) err[i] = rk4.meas.back()[i] - rk4.state.back()[i];
  EXPECT_GT(predicted.norm(), 5e-4);
  EXPECT_LT((err - predicted).norm(), 0.02 * predicted.norm()) << err.transpose() << " vs " << predicted.transpose();
}

TEST(StateSensorPlugin, DeadReckoningBiasDriftIsExactAtTheSensorRate) {
  // Coasting north-east at yaw 0.7 with a 1 cm/s surge bias, 10 Hz, 20 s:
  // 200 integration intervals of 0.1 s -> drift 0.2 m along the heading.
  const Trace tr = RunTrace(World("<plugin file=\"state_sensor\" rate=\"10\" mode=\"dead_reckoning\" "
                                  "dvl_bias=\"0.01 0 0\"/>",
                                  "uvw=\"0.3 0 0\"", "20"));
  const auto& s = tr.state.back();
  const auto& m = tr.meas.back();
  EXPECT_NEAR(m[0] - s[0], 0.2 * std::cos(0.7), 1e-9);
  EXPECT_NEAR(m[1] - s[1], 0.2 * std::sin(0.7), 1e-9);
  EXPECT_NEAR(m[2] - s[2], 0.0, 1e-9);
  EXPECT_NEAR(m[FATHOM_U], 0.31, 1e-12);
}

TEST(StateSensorPlugin, DeadReckoningDriftGrowsWithNoise) {
  // DVL noise 0.01 m/s on u and v at 10 Hz: expected per-axis error
  // sigma sqrt(T dt) = 0.01 sqrt(4) = 0.02 m after 40 s, 0.01 m after 10 s.
  double sq10 = 0, sq40 = 0;
  const int runs = 12;
  for (int seed = 1; seed <= runs; ++seed) {
    const Trace tr = RunTrace(World("<plugin file=\"state_sensor\" rate=\"10\" mode=\"dead_reckoning\">"
                                    "<noise u=\"0.01\" v=\"0.01\" yaw=\"0.001\"/></plugin>",
                                    "uvw=\"0.2 0 0\"", "40", seed));
    for (auto [k, sq] : {std::pair<size_t, double*>{10000, &sq10}, {40000, &sq40}})
      *sq += std::pow(tr.meas[k][0] - tr.state[k][0], 2) + std::pow(tr.meas[k][1] - tr.state[k][1], 2);
  }
  const double rms10 = std::sqrt(sq10 / (2 * runs)), rms40 = std::sqrt(sq40 / (2 * runs));
  EXPECT_GT(rms10, 1e-4);    // noise makes it drift at all
  EXPECT_GT(rms40, rms10);   // and the drift grows
  // 24 degrees of freedom: the estimate is within +-35 % of 0.02 m with high probability.
  EXPECT_NEAR(rms40 / 0.02, 1.0, 0.35);
}

TEST(StateSensorPlugin, DeadReckoningPressureDepth) {
  const Trace tr = RunTrace(World("<plugin file=\"state_sensor\" mode=\"dead_reckoning\" depth=\"pressure\" "
                                  "dvl_bias=\"0 0 0.05\"><noise z=\"0.01\"/></plugin>",
                                  "uvw=\"0.2 0 0\"", "2"));
  // z is the true depth plus 1 cm noise, not the biased integration (which would be 0.1 m off).
  double max_err = 0;
  for (size_t k = 0; k < tr.meas.size(); ++k)
    max_err = std::max(max_err, std::fabs(tr.meas[k][2] - tr.state[k][2]));
  EXPECT_GT(max_err, 0.01);
  EXPECT_LT(max_err, 0.06);
}

TEST(StateSensorPlugin, LogsMeasuredColumns) {
  auto b = testing::BuildWorld(World("<plugin file=\"state_sensor\"/>"));
  const auto cols = b.sim->log_columns(0);
  EXPECT_NE(std::find(cols.begin(), cols.end(), "yaw_meas"), cols.end());
  auto c = testing::BuildWorld(World("<plugin file=\"state_sensor\" log=\"false\"/>"));
  const auto cols2 = c.sim->log_columns(0);
  EXPECT_EQ(std::find(cols2.begin(), cols2.end(), "yaw_meas"), cols2.end());
}

TEST(StateSensorPlugin, ReportsDeadReckoningError) {
  auto b = testing::BuildWorld(World("<plugin file=\"state_sensor\" mode=\"dead_reckoning\" dvl_bias=\"0 0.01 0\"/>",
                                     "uvw=\"0 0 0\"", "3"));
  b.sim->Run();
  const double e = b.sim->metrics().at("rov").at("state_sensor").at("position_error");
  EXPECT_NEAR(e, 0.03, 1e-9);  // 3000 intervals of 1 ms at 1 cm/s
}

TEST(StateSensorPlugin, RejectsBadConfigurationNamingTheKey) {
  const auto err = [](const std::string& plugin) {
    return Catch([&] { testing::BuildWorld(World(plugin)); });
  };
  std::string m = err("<plugin file=\"state_sensor\" mode=\"dead_reckonig\"/>");
  EXPECT_NE(m.find("mode"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'dead_reckoning'"), std::string::npos) << m;
  EXPECT_NE(m.find("world.world:"), std::string::npos) << m;  // file:line

  m = err("<plugin file=\"state_sensor\" mode=\"dead_reckoning\"><noise x=\"0.1\"/></plugin>");
  EXPECT_NE(m.find("noise.x"), std::string::npos) << m;
  EXPECT_NE(m.find("integrated"), std::string::npos) << m;

  m = err("<plugin file=\"state_sensor\" mode=\"dead_reckoning\"><noise z=\"0.1\"/></plugin>");
  EXPECT_NE(m.find("depth=\"pressure\""), std::string::npos) << m;

  m = err("<plugin file=\"state_sensor\"><noise u=\"0.1\"/><power u=\"1e-6\"/></plugin>");
  EXPECT_NE(m.find("power.u"), std::string::npos) << m;
  EXPECT_NE(m.find("both"), std::string::npos) << m;

  m = err("<plugin file=\"state_sensor\"><noise yaw=\"-0.1\"/></plugin>");
  EXPECT_NE(m.find("noise.yaw"), std::string::npos) << m;
  EXPECT_NE(m.find(">= 0"), std::string::npos) << m;

  m = err("<plugin file=\"state_sensor\" dvl_bias=\"0.1 0 0\"/>");
  EXPECT_NE(m.find("dead_reckoning"), std::string::npos) << m;

  m = err("<plugin file=\"state_sensor\"><noise yaww=\"0.1\"/></plugin>");  // host: unknown key
  EXPECT_NE(m.find("noise.yaww"), std::string::npos) << m;
}

}  // namespace
}  // namespace fathom
