// current: the Gauss-Markov process and profile (pure math), and the plugin in a world.
#include <gtest/gtest.h>

#include <fathom/math/fossen.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plugins/current/current_model.h"
#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using current::CurrentConfig;
using current::CurrentModel;
using current::DepthProfile;
using current::GaussMarkov;
using current::Gaussian;

using testing::Catch;

// ---------------------------------------------------------------- the model

struct Moments {
  double mean, var, autocorr;  // autocorr at `lag` steps
};
Moments RunProcess(GaussMarkov g, double h, int n, int lag, uint64_t seed) {
  Gaussian gauss(seed);
  std::vector<double> x(n);
  for (int k = 0; k < n; ++k) x[k] = g.Update(h, gauss()) - g.mean();
  double s1 = 0, s2 = 0, sl = 0;
  for (int k = 0; k < n; ++k) {
    s1 += x[k];
    s2 += x[k] * x[k];
    if (k + lag < n) sl += x[k] * x[k + lag];
  }
  const double mean = s1 / n, var = s2 / n - mean * mean;
  return {mean, var, (sl / (n - lag) - mean * mean) / var};
}

TEST(GaussMarkov, StationaryVarianceIsSigmaSquaredOverTwoMu) {
  // mu = 0.5 1/s, sigma = 0.1: variance 0.01 (std 0.1 m/s), correlation time 2 s.
  // 2e6 steps of 10 ms = 1e4 correlation times: sampling error of the variance ~1.4 %.
  const GaussMarkov g(0.3, 0.5, 0.1);
  EXPECT_DOUBLE_EQ(g.StationaryVariance(), 0.01);
  const Moments m = RunProcess(g, 0.01, 2000000, 100, 17);
  EXPECT_NEAR(m.var / 0.01, 1.0, 0.05);
  EXPECT_NEAR(m.mean, 0.0, 0.01);            // ~4 standard errors (0.1 * sqrt(2 * 2 s / 2e4 s))
  EXPECT_NEAR(m.autocorr, std::exp(-0.5), 0.02);  // lag 1 s: exp(-mu * 1 s)
}

TEST(GaussMarkov, StatisticsDoNotDependOnTheStep) {
  // Exact discretisation: the same variance and correlation at h = 0.5 s (mu h = 0.25),
  // where an Euler step would give sigma^2 h / (1 - (1 - mu h)^2) = 0.0114 (+14 %).
  const GaussMarkov g(0.0, 0.5, 0.1);
  const Moments m = RunProcess(g, 0.5, 400000, 2, 23);  // 1e5 correlation times
  EXPECT_NEAR(m.var / 0.01, 1.0, 0.03);
  EXPECT_NEAR(m.autocorr, std::exp(-0.5), 0.01);
}

TEST(GaussMarkov, MeanRevertsExponentially) {
  // Started 1 m/s above the mean: E[x(t)] = exp(-mu t), over 4000 realisations.
  const double mu = 0.5, h = 0.01;
  double sum1 = 0, sum2 = 0, sum4 = 0;
  const int runs = 4000;
  for (int r = 0; r < runs; ++r) {
    GaussMarkov g(0.2, mu, 0.1);
    g.set_value(1.2);
    Gaussian gauss(500 + r);
    for (int k = 1; k <= 400; ++k) {
      g.Update(h, gauss());
      if (k == 100) sum1 += g.value() - 0.2;
      if (k == 200) sum2 += g.value() - 0.2;
      if (k == 400) sum4 += g.value() - 0.2;
    }
  }
  // Standard error <= 0.1 / sqrt(4000) = 0.0016.
  EXPECT_NEAR(sum1 / runs, std::exp(-0.5), 0.007);
  EXPECT_NEAR(sum2 / runs, std::exp(-1.0), 0.007);
  EXPECT_NEAR(sum4 / runs, std::exp(-2.0), 0.007);
}

TEST(GaussMarkov, WithoutNoiseDecaysDeterministically) {
  GaussMarkov g(1.0, 0.2, 0.0);
  g.set_value(2.0);
  for (int k = 0; k < 50; ++k) g.Update(0.1, 123.0);  // the draw is multiplied by sigma = 0
  EXPECT_NEAR(g.value(), 1.0 + std::exp(-0.2 * 5.0), 1e-14);
}

TEST(GaussMarkov, RandomWalkWhenMuIsZero) {
  // mu = 0: variance grows as sigma^2 t.
  double sq = 0;
  const int runs = 4000;
  for (int r = 0; r < runs; ++r) {
    GaussMarkov g(0.0, 0.0, 0.2);
    Gaussian gauss(r + 1);
    for (int k = 0; k < 100; ++k) g.Update(0.1, gauss());  // t = 10 s
    sq += g.value() * g.value();
  }
  EXPECT_TRUE(std::isinf(GaussMarkov(0, 0, 0.2).StationaryVariance()));
  EXPECT_NEAR(sq / runs / (0.04 * 10.0), 1.0, 0.1);  // sampling error 2.2 %
}

TEST(GaussMarkov, BoundsHold) {
  GaussMarkov g(0.3, 0.1, 0.5, 0.25, 0.4);  // stationary std 1.1 >> the band
  Gaussian gauss(3);
  int at_min = 0, at_max = 0;
  for (int k = 0; k < 100000; ++k) {
    const double v = g.Update(0.01, gauss());
    ASSERT_GE(v, 0.25);
    ASSERT_LE(v, 0.4);
    at_min += v == 0.25;
    at_max += v == 0.4;
  }
  EXPECT_GT(at_min, 1000);  // both bounds are reached and hold the value
  EXPECT_GT(at_max, 1000);
}

TEST(DepthProfile, InterpolatesLinearlyAndClampsAtTheEnds) {
  DepthProfile p;
  p.Add(0.0, Eigen::Vector3d(1, 0, 0));
  p.Add(10.0, Eigen::Vector3d(0.5, 1, 0));
  p.Add(30.0, Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(p(-5.0), Eigen::Vector3d(1, 0, 0));  // above the first point (out of the water)
  EXPECT_EQ(p(0.0), Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(p(2.0).isApprox(Eigen::Vector3d(0.9, 0.2, 0), 1e-15));
  EXPECT_TRUE(p(10.0).isApprox(Eigen::Vector3d(0.5, 1, 0), 1e-15));
  EXPECT_TRUE(p(25.0).isApprox(Eigen::Vector3d(0.125, 0.25, -0.75), 1e-15));
  EXPECT_EQ(p(30.0), Eigen::Vector3d(0, 0, -1));
  EXPECT_EQ(p(1000.0), Eigen::Vector3d(0, 0, -1));
  DepthProfile one;
  one.Add(5.0, Eigen::Vector3d(0.2, 0.3, 0.4));
  EXPECT_EQ(one(0.0), one(50.0));
}

TEST(CurrentModel, SphericalFormPointsWhereItSays) {
  // Toward the east, 30 degrees below the horizontal.
  const Eigen::Vector3d v = current::NedFromSpherical(0.4, M_PI / 2, M_PI / 6);
  EXPECT_NEAR(v.x(), 0.0, 1e-16);
  EXPECT_NEAR(v.y(), 0.4 * std::cos(M_PI / 6), 1e-16);
  EXPECT_NEAR(v.z(), 0.2, 1e-16);  // down
}

TEST(CurrentModel, BodyFromNedMatchesFossenRotation) {
  const Eigen::Vector3d v(0.3, -0.2, 0.05);
  for (const Eigen::Vector3d& rpy : {Eigen::Vector3d(0, 0, M_PI / 2), Eigen::Vector3d(0.3, -0.4, 2.1)}) {
    const Eigen::Vector3d b = current::BodyFromNed(rpy.x(), rpy.y(), rpy.z(), v);
    EXPECT_TRUE(b.isApprox(math::Rzyx(rpy.x(), rpy.y(), rpy.z()).transpose() * v, 1e-15));
  }
  // Yawed 90 degrees (facing east), a northward current comes from the port side: v = -V.
  const Eigen::Vector3d b = current::BodyFromNed(0, 0, M_PI / 2, Eigen::Vector3d(0.5, 0, 0));
  EXPECT_NEAR(b.x(), 0.0, 1e-16);
  EXPECT_NEAR(b.y(), -0.5, 1e-16);
}

TEST(CurrentModel, SeedDeterminesTheSequence) {
  CurrentConfig c;
  c.spherical = true;
  c.speed = 0.3;
  c.process[0] = {true, 0.1, 0.05, 0.0, 1.0};
  c.process[1] = {true, 0.1, 0.05, -current::kInf, current::kInf};
  CurrentModel a(c, 7), b(c, 7), d(c, 8);
  int differ = 0;
  for (int k = 0; k < 1000; ++k) {
    a.Advance(0.01);
    b.Advance(0.01);
    d.Advance(0.01);
    ASSERT_EQ(a.VelocityNed(0), b.VelocityNed(0));
    differ += a.VelocityNed(0) != d.VelocityNed(0);
  }
  EXPECT_EQ(differ, 1000);
  a.Reset();
  CurrentModel e(c, 7);
  for (int k = 0; k < 10; ++k) {
    a.Advance(0.01);
    e.Advance(0.01);
  }
  EXPECT_EQ(a.VelocityNed(0), e.VelocityNed(0));  // Reset replays
}

// ---------------------------------------------------------------- in a world

std::string Vehicle(const std::string& name, const std::string& pose, const std::string& extra = "") {
  return "<vehicle name=\"" + name + "\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n<pose " + pose +
         "/>\n" + extra + "</vehicle>\n";
}
std::string World(const std::string& body, const std::string& duration = "1", int seed = 5) {
  return "<world name=\"cur\" seed=\"" + std::to_string(seed) + "\">\n<physics step=\"0.001\" duration=\"" + duration +
         "\"/>\n" + body + "</world>\n";
}

TEST(CurrentPlugin, ConstantCurrentRotatedIntoBodyForAYawedVehicle) {
  auto b = testing::BuildWorld(World(Vehicle("rov", "xyz=\"0 0 2\" rpy=\"0 0 1.5707963267948966\"") +
                                     "<plugin file=\"current\" velocity=\"0.5 0 0\"/>\n"));
  b.sim->Step();
  const double* c = b.sim->signal(0, FATHOM_SIG_CURRENT);
  // Facing east, a northward current flows from port to starboard... toward -y? No:
  // body y is starboard = south when facing east, so north is -y.
  EXPECT_NEAR(c[0], 0.0, 1e-15);
  EXPECT_NEAR(c[1], -0.5, 1e-15);
  EXPECT_NEAR(c[2], 0.0, 1e-15);
  for (int k = 3; k < 6; ++k) EXPECT_EQ(c[k], 0.0);
}

TEST(CurrentPlugin, FollowsTheAttitudeOfATumblingVehicleEveryStep) {
  const Eigen::Vector3d v_ned(0.2, -0.3, 0.05);
  int checked = 0;
  testing::RunWorld(World(Vehicle("rov", "xyz=\"0 0 2\" rpy=\"0.3 -0.2 2.0\"",
                                  "<velocity pqr=\"0.4 0.2 -0.6\"/>\n") +
                              "<plugin file=\"current\" velocity=\"0.2 -0.3 0.05\"/>\n"),
                    1000000, [&](const Simulation& sim) {
                      if (sim.step_count() > sim.total_steps()) return;  // the last step has no environment phase
                      const double* s = sim.state(0);
                      const double* c = sim.signal(0, FATHOM_SIG_CURRENT);
                      const Eigen::Vector3d expected = math::Rzyx(s[3], s[4], s[5]).transpose() * v_ned;
                      for (int k = 0; k < 3; ++k) ASSERT_NEAR(c[k], expected[k], 1e-15);
                      ++checked;
                    });
  EXPECT_EQ(checked, 1000);
}

TEST(CurrentPlugin, DepthProfileGivesEachVehicleItsOwnCurrent) {
  // Factor 1 at 0 m, 0.5 at 10 m, 0 at 30 m: 0.9 at 2 m, 0.25 at 20 m, 0 at 50 m.
  auto b = testing::BuildWorld(World(Vehicle("a", "xyz=\"0 0 2\"") + Vehicle("b", "xyz=\"5 0 20\"") +
                                     Vehicle("c", "xyz=\"9 0 50\"") +
                                     "<plugin file=\"current\" speed=\"0.4\" direction=\"0\">\n"
                                     "  <profile depth=\"0\" factor=\"1\"/>\n"
                                     "  <profile depth=\"10\" factor=\"0.5\"/>\n"
                                     "  <profile depth=\"30\" factor=\"0\"/>\n"
                                     "</plugin>\n"));
  b.sim->Step();
  EXPECT_NEAR(b.sim->signal(0, FATHOM_SIG_CURRENT)[0], 0.36, 1e-15);
  EXPECT_NEAR(b.sim->signal(1, FATHOM_SIG_CURRENT)[0], 0.10, 1e-15);
  EXPECT_EQ(b.sim->signal(2, FATHOM_SIG_CURRENT)[0], 0.0);
  // Log columns per vehicle, NED.
  const auto cols = b.sim->log_columns(1);
  EXPECT_NE(std::find(cols.begin(), cols.end(), "current_n"), cols.end());
  EXPECT_NE(std::find(cols.begin(), cols.end(), "current_d"), cols.end());
}

TEST(CurrentPlugin, VelocityProfile) {
  auto b = testing::BuildWorld(World(Vehicle("a", "xyz=\"0 0 15\"") +
                                     "<plugin file=\"current\">\n"
                                     "  <profile depth=\"10\" velocity=\"0.2 0 0\"/>\n"
                                     "  <profile depth=\"20\" velocity=\"0 0.4 0.02\"/>\n"
                                     "</plugin>\n"));
  b.sim->Step();
  const double* c = b.sim->signal(0, FATHOM_SIG_CURRENT);
  EXPECT_NEAR(c[0], 0.1, 1e-15);
  EXPECT_NEAR(c[1], 0.2, 1e-15);
  EXPECT_NEAR(c[2], 0.01, 1e-15);
}

// The NED current of vehicle 0 after each step.
std::vector<Eigen::Vector3d> CurrentTrace(const std::string& xml) {
  std::vector<Eigen::Vector3d> out;
  testing::RunWorld(xml, 1000000, [&](const Simulation& sim) {
    if (sim.step_count() > sim.total_steps()) return;
    const double* s = sim.state(0);
    const double* c = sim.signal(0, FATHOM_SIG_CURRENT);
    out.push_back(math::Rzyx(s[3], s[4], s[5]) * Eigen::Vector3d(c[0], c[1], c[2]));
  });
  return out;
}

TEST(CurrentPlugin, GaussMarkovInAWorldIsTheModelAdvancedByTheUpdatePeriod) {
  // rate 10 Hz: the processes advance by 0.1 s per update and the current holds
  // in between. seed="9": the plugin's sequence is the model's.
  const std::string gm =
      "<plugin file=\"current\" rate=\"10\" seed=\"9\" speed=\"0.3\" direction=\"0.5\">\n"
      "  <gauss_markov variable=\"speed\" mu=\"0.2\" sigma=\"0.05\" min=\"0.1\" max=\"0.5\"/>\n"
      "  <gauss_markov variable=\"direction\" mu=\"0.1\" sigma=\"0.02\"/>\n"
      "</plugin>\n";
  const auto trace = CurrentTrace(World(Vehicle("rov", "xyz=\"0 0 2\" rpy=\"0 0 0.3\"") + gm, "3"));
  ASSERT_EQ(trace.size(), 3000u);
  CurrentConfig c;
  c.spherical = true;
  c.speed = 0.3;
  c.direction = 0.5;
  c.process[0] = {true, 0.2, 0.05, 0.1, 0.5};
  c.process[1] = {true, 0.1, 0.02, -current::kInf, current::kInf};
  CurrentModel m(c, 9);
  for (size_t k = 0; k < trace.size(); ++k) {
    if (k % 100 == 0 && k > 0) m.Advance(0.1);
    const Eigen::Vector3d expected = m.VelocityNed(2.0);
    for (int i = 0; i < 3; ++i) ASSERT_NEAR(trace[k][i], expected[i], 1e-15) << "step " << k;
  }
  EXPECT_GT((trace.back() - trace.front()).norm(), 1e-3);  // it did vary
}

TEST(CurrentPlugin, DeterministicPerSeed) {
  const std::string gm =
      "<plugin file=\"current\" velocity=\"0.2 0.2 0\">\n"
      "  <gauss_markov variable=\"speed\" mu=\"0.5\" sigma=\"0.1\"/>\n"
      "  <gauss_markov variable=\"elevation\" mu=\"0.5\" sigma=\"0.05\" min=\"-0.2\" max=\"0.2\"/>\n"
      "</plugin>\n";
  const auto a = CurrentTrace(World(Vehicle("rov", "xyz=\"0 0 2\"") + gm, "0.5", 1));
  const auto b = CurrentTrace(World(Vehicle("rov", "xyz=\"0 0 2\"") + gm, "0.5", 1));
  const auto c = CurrentTrace(World(Vehicle("rov", "xyz=\"0 0 2\"") + gm, "0.5", 2));
  ASSERT_EQ(a.size(), 500u);
  int differ = 0;
  for (size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k], b[k]);
    differ += a[k] != c[k];
  }
  EXPECT_EQ(differ, 499);  // all but the first step, which is the mean in both
  // Starts at the given velocity.
  EXPECT_NEAR(a[0].x(), 0.2, 1e-15);
  EXPECT_NEAR(a[0].y(), 0.2, 1e-15);
  EXPECT_NEAR(a[0].z(), 0.0, 1e-15);
}

TEST(CurrentPlugin, RejectsBadConfigurationNamingTheKey) {
  const auto err = [](const std::string& plugin) {
    return Catch([&] { testing::BuildWorld(World(Vehicle("rov", "xyz=\"0 0 2\"") + plugin)); });
  };
  std::string m = err("<plugin file=\"current\" velocity=\"0.1 0 0\" speed=\"0.2\"/>");
  EXPECT_NE(m.find("'speed'"), std::string::npos) << m;
  EXPECT_NE(m.find("world.world:"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\"><gauss_markov variable=\"sped\" mu=\"1\" sigma=\"1\"/></plugin>");
  EXPECT_NE(m.find("gauss_markov.variable"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'speed'"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\"><gauss_markov variable=\"speed\" sigma=\"1\"/></plugin>");
  EXPECT_NE(m.find("gauss_markov.mu"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\"><gauss_markov variable=\"speed\" mu=\"-1\" sigma=\"1\"/></plugin>");
  EXPECT_NE(m.find("gauss_markov.mu"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.6\">"
          "<gauss_markov variable=\"speed\" mu=\"1\" sigma=\"1\" max=\"0.5\"/></plugin>");
  EXPECT_NE(m.find("gauss_markov.max"), std::string::npos) << m;
  EXPECT_NE(m.find("outside"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\">"
          "<gauss_markov variable=\"speed\" mu=\"1\" sigma=\"1\" min=\"0.5\" max=\"0.1\"/></plugin>");
  EXPECT_NE(m.find("max > min"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\"><profile depth=\"10\" factor=\"1\"/>"
          "<profile depth=\"5\" factor=\"0\"/></plugin>");
  EXPECT_NE(m.find("profile.depth"), std::string::npos) << m;
  EXPECT_NE(m.find("increase"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\"><profile depth=\"0\" factor=\"1\"/>"
          "<profile depth=\"5\" velocity=\"0 0 0\"/></plugin>");
  EXPECT_NE(m.find("same form"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"0.2\"><profile depth=\"0\" velocity=\"1 0 0\"/></plugin>");
  EXPECT_NE(m.find("no effect"), std::string::npos) << m;

  m = err("<plugin file=\"current\" speed=\"-0.2\"/>");
  EXPECT_NE(m.find("speed"), std::string::npos) << m;

  m = err("<plugin file=\"current\" velocity=\"0.1 0\"/>");  // host: size
  EXPECT_NE(m.find("3 numbers"), std::string::npos) << m;

  m = err("<plugin file=\"current\" velocity=\"0.1 0 0\"/><plugin file=\"current\" name=\"c2\" speed=\"0.1\"/>");
  EXPECT_NE(m.find("second current"), std::string::npos) << m;
}

// "A current alone makes a neutrally buoyant vehicle drift to the current velocity."
TEST(CurrentPlugin, NeutrallyBuoyantVehicleDriftsToTheCurrentVelocity) {
  const std::string hydro = std::string(FATHOM_PLUGIN_DIR) + "/fathom_hydrodynamics.so";
  if (!std::filesystem::exists(hydro)) GTEST_SKIP() << "hydrodynamics plugin not built";
  // A BlueROV2 at rest, yawed 0.6 rad, in a 0.32 m/s current toward the
  // north-east with a small downward component, no gravity or buoyancy
  // (neutral). Damping acts on nu_r = nu - nu_c, so the vehicle accelerates
  // until it moves with the water. The last approach is set by the linear
  // damping: tau = (m - Zwdot) / -Zw = 41.4 kg / 1.113 kg/s = 37 s.
  const Eigen::Vector3d v_c(0.2, 0.25, 0.02);
  const auto run = testing::RunWorld(
      World(Vehicle("rov", "xyz=\"0 0 5\" rpy=\"0 0 0.6\"", "<plugin file=\"hydrodynamics\"/>\n") +
                "<plugin file=\"current\" velocity=\"0.2 0.25 0.02\"/>\n",
            "300"),
      1000);
  const auto ned_velocity = [](const std::array<double, 12>& s) {
    return Eigen::Vector3d(math::Rzyx(s[3], s[4], s[5]) * Eigen::Vector3d(s[6], s[7], s[8]));
  };
  const Eigen::Vector3d v_end = ned_velocity(run.final(0));
  EXPECT_LT((v_end - v_c).norm(), 1e-4 * v_c.norm()) << v_end.transpose();  // measured 3e-5
  // On its way at 30 s, closer at 100 s: it approaches, it does not overshoot.
  const Eigen::Vector3d v30 = ned_velocity(run.samples[0][30].state);
  const Eigen::Vector3d v100 = ned_velocity(run.samples[0][100].state);
  EXPECT_GT((v30 - v_c).norm(), (v100 - v_c).norm());
  EXPECT_GT((v100 - v_c).norm(), (v_end - v_c).norm());
  EXPECT_GT(v30.dot(v_c) / v_c.squaredNorm(), 0.5);
  EXPECT_LT(v_end.dot(v_c) / v_c.squaredNorm(), 1.0 + 1e-9);
}

}  // namespace
}  // namespace fathom
