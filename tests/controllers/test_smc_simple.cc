// smc_simple (thesis §4.1): pure-law tests on controllers/smc_simple/smc_simple_law.h,
// world tests on the thesis's planar 3-DOF MEDUSA (mode="planar", eq. 3.16), and
// the simple-versus-improved chattering comparison (thesis §5.1.6, Figure 5.4).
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

#include "controllers/smc_common/model3dof.h"
#include "controllers/smc_common/switching.h"
#include "controllers/smc_simple/smc_simple_law.h"
#include "support/log_table.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using smc::Model3Dof;
using smc::PlanarReference;
using smc::PlanarState;
using smc::ReferenceRates;
using smc::SimpleSmcGains;
using smc::Switching;

// ---------------------------------------------------------------- helpers

using Log = testing::LogTable;
using testing::MaxAbs;

struct Result {
  Log log;
  std::map<std::string, double> metrics;
};


Result RunWorldLog(const std::string& xml, const std::string& plugin) {
  testing::Built b = testing::BuildWorld(xml);
  const std::string dir = testing::TempDir("smc_simple");
  b.sim->OpenLogs(dir);
  b.sim->Run();
  b.sim->FlushLogs();
  Result r;
  r.log = testing::ReadLogCsv(dir + "/m.csv");
  std::error_code ec;
  std::filesystem::remove_all(dir, ec);
  const auto& m = b.sim->metrics();
  if (m.count("m") && m.at("m").count(plugin)) r.metrics = m.at("m").at(plugin);
  return r;
}

std::string Num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

// MEDUSA in the planar mode with hydrodynamics, the references plugin and one
// controller; log rows at `log_rate` (the controller's rate: one row per update).
std::string MedusaWorld(const std::string& controller, double duration, double log_rate,
                        const std::string& refs = R"(<step at="0" u="0.5" v="0" yaw="0.5"/>)") {
  return "<world name=\"smc\">\n"
         "  <physics step=\"0.001\" duration=\"" + Num(duration) + "\"/>\n"
         "  <log rate=\"" + Num(log_rate) + "\"/>\n"
         "  <vehicle name=\"m\" model=\"@MODELS@/medusa/medusa.urdf\" mode=\"planar\">\n"
         "    <plugin file=\"hydrodynamics\"/>\n"
         "    <plugin file=\"references\">" + refs + "</plugin>\n"
         "    " + controller + "\n"
         "  </vehicle>\n"
         "</world>\n";
}

Model3Dof Medusa() { return Model3Dof::FromSname(smc::MedusaModel()); }

// ------------------------------------------------------------- the laws

// eq. 4.4, 4.8, 4.12 at one state, MEDUSA model; hand-computed (exact rational
// arithmetic). x = (u 0.4, v -0.1, r 0.05, yaw 0.3), references (0.5, 0.1, 0.2),
// u_d_dot 0.02, v_d_dot -0.01, psi_d_dot 0.03, psi_d_ddot 0.004.
//   surge, eps 3, Delta 0.2: s = -0.1 (inside the layer, sat = -0.5):
//     tau_u = 55 (0.02 + 1.5) - 32.325 (-0.1)(0.05) + 8 * 0.4 = 86.961625
//   sway, eps 3, Delta 0.01: s = -0.2 (outside, sat = -1):
//     tau_v = 32.325 (-0.01 + 3) + 55 * 0.4 * 0.05 + 69.907 (-0.1) = 90.76105
//   yaw, c 0.5, eps 0.3, Delta 0.1: s = 0.5 * 0.1 + 0.05 - 0.03 = 0.07 (sat = 0.7):
//     tau_r = -12.83 (0.3 * 0.7 + 0.5 * 0.02 - 0.004) - 22.675 * 0.4 (-0.1) + 4.4515 * 0.05 = -1.641705
//   surge with the relay, delta 0.05: theta = -0.1 / 0.15:
//     tau_u = 55 (0.02 + 2) + 0.161625 + 3.2 = 114.461625
TEST(SmcSimpleLaw, HandComputedTauEq44Eq48Eq412) {
  const Model3Dof m = Medusa();
  const PlanarState x{0.4, -0.1, 0.05, 0.3};
  const smc::SimpleChannel u = smc::SimpleSurgeLaw(m, 3.0, 0.2, Switching::kSat, x, 0.5, 0.02);
  EXPECT_NEAR(u.s, -0.1, 1e-15);
  EXPECT_NEAR(u.err, -0.1, 1e-15);
  EXPECT_NEAR(u.tau, 86.961625, 1e-12);
  const smc::SimpleChannel v = smc::SimpleSwayLaw(m, 3.0, 0.01, Switching::kSat, x, 0.1, -0.01);
  EXPECT_NEAR(v.s, -0.2, 1e-15);
  EXPECT_NEAR(v.tau, 90.76105, 1e-12);
  const smc::SimpleChannel r = smc::SimpleYawLaw(m, 0.5, 0.3, 0.1, Switching::kSat, x, 0.2, 0.03, 0.004);
  EXPECT_NEAR(r.err, 0.1, 1e-15);
  EXPECT_NEAR(r.s, 0.07, 1e-15);
  EXPECT_NEAR(r.tau, -1.641705, 1e-12);
  EXPECT_NEAR(smc::SimpleSurgeLaw(m, 3.0, 0.05, Switching::kRelay, x, 0.5, 0.02).tau, 114.461625, 1e-12);
  // The plain sign: -0.1 < 0, same as sat outside the layer.
  EXPECT_NEAR(smc::SimpleSurgeLaw(m, 3.0, 0.05, Switching::kSign, x, 0.5, 0.02).tau,
              55 * (0.02 + 3.0) + 0.161625 + 3.2, 1e-12);
  // SimpleSmcStep computes the three (or only the owned) laws.
  SimpleSmcGains g;
  g.delta_u = 0.2;
  g.delta_yaw = 0.1;
  const auto all = smc::SimpleSmcStep(m, g, x, {0.5, 0.1, 0.2}, {0.02, -0.01, 0.03, 0.004});
  EXPECT_NEAR(all.u.tau, 86.961625, 1e-12);
  EXPECT_NEAR(all.v.tau, 90.76105, 1e-12);
  EXPECT_NEAR(all.yaw.tau, -1.641705, 1e-12);
  const auto yaw_only = smc::SimpleSmcStep(m, g, x, {0.5, 0.1, 0.2}, {}, false, false, true);
  EXPECT_EQ(yaw_only.u.tau, 0.0);
  EXPECT_EQ(yaw_only.v.tau, 0.0);
  EXPECT_NE(yaw_only.yaw.tau, 0.0);
}

// With the exact model each law imposes s_dot = -eps f(s) (eq. 4.3, 4.7, 4.11).
TEST(SmcSimpleLaw, ExactModelImposesTheConstantRateReachingLaw) {
  const Model3Dof m = Medusa();
  const PlanarState x{0.35, 0.12, -0.07, 2.9};
  const PlanarReference ref{0.5, -0.1, -2.9};  // yaw error wraps across +-pi: 5.8 - 2 pi
  const ReferenceRates rates{0.05, -0.02, 0.1, -0.03};
  for (Switching sw : {Switching::kSat, Switching::kRelay, Switching::kSign}) {
    SimpleSmcGains g;
    g.switching = sw;
    g.delta_u = 0.3;
    g.delta_yaw = 0.5;
    const auto o = smc::SimpleSmcStep(m, g, x, ref, rates);
    const auto a = smc::Acceleration(m, x.u, x.v, x.r, o.u.tau, o.v.tau, o.yaw.tau);
    EXPECT_NEAR(a[0] - rates.u_dot, -g.epsilon_u * smc::Switch(sw, o.u.s, g.delta_u), 1e-12);
    EXPECT_NEAR(a[1] - rates.v_dot, -g.epsilon_v * smc::Switch(sw, o.v.s, g.delta_v), 1e-12);
    EXPECT_NEAR(o.yaw.err, 5.8 - 2 * M_PI, 1e-12);
    EXPECT_NEAR(g.c_yaw * (x.r - rates.yaw_dot) + a[2] - rates.yaw_ddot,
                -g.epsilon_yaw * smc::Switch(sw, o.yaw.s, g.delta_yaw), 1e-12);
  }
}

// The discrete loop s[k+1] = s[k] - a sat(s[k] / D), a = eps dt, ends in
// |s| <= max(D, a - D) from any start, and reaches 0 only if a < 2 D.
TEST(SmcSimpleLaw, DiscreteBoundaryLayerBound) {
  EXPECT_NEAR(smc::SimpleSlidingBound(3.0, 0.01, 0.1), 0.29, 1e-15);  // Table 5.1 surge, 10 Hz
  EXPECT_NEAR(smc::SimpleSlidingBound(0.3, 0.01, 0.1), 0.02, 1e-15);  // yaw, 10 Hz
  EXPECT_NEAR(smc::SimpleSlidingBound(0.3, 0.01, 0.02), 0.01, 1e-15);  // yaw, 50 Hz: the layer
  for (const double a : {0.3, 0.03, 0.015, 0.006}) {
    const double D = 0.01, bound = smc::SimpleSlidingBound(a, D, 1.0);
    double worst = 0.0;
    for (double s0 = -1.0; s0 <= 1.0; s0 += 0.0173) {
      double s = s0;
      for (int k = 0; k < 2000; ++k) {
        s -= a * smc::Sat(s, D);
        if (k > 1000) worst = std::max(worst, std::fabs(s));
      }
    }
    EXPECT_LE(worst, bound + 1e-15) << a;
    if (a < 2 * D) EXPECT_LT(worst, 1e-12) << a;  // stable linear zone: s -> 0
    else EXPECT_GT(worst, D) << a;               // it chatters outside the layer
  }
}

// ----------------------------------------------------------- world tests

// One DOF per run (dofs="u" / "yaw"), Table 5.1 at 10 Hz: the band of the
// discrete analysis holds in the simulated vehicle, and the loop chatters
// outside the boundary layer (eps dt > 2 Delta). At 50 Hz the yaw layer is
// resolved (eps dt = 0.006 < 2 Delta) and s goes to zero.
TEST(SmcSimpleWorld, SlidingVariableStaysInThePredictedBand) {
  struct Case {
    const char* dof;
    double rate, epsilon;
    bool chatters;
  } cases[] = {{"u", 10, 3.0, true}, {"v", 10, 3.0, true}, {"yaw", 10, 0.3, true}, {"yaw", 50, 0.3, false}};
  for (const Case& c : cases) {
    const Result r = RunWorldLog(MedusaWorld(std::string("<plugin file=\"smc_simple\" vehicle=\"medusa\" rate=\"") +
                                                 Num(c.rate) + "\" dofs=\"" + c.dof + "\"/>",
                                             60, c.rate, R"(<step at="0" u="0.5" v="0.2" yaw="0.5"/>)"),
                                 "smc_simple");
    const double bound = smc::SimpleSlidingBound(c.epsilon, 0.01, 1.0 / c.rate);
    const double s_max = MaxAbs(r.log.Col(std::string("s_") + c.dof, 30));
    std::printf("[ smc ] simple %s at %g Hz: max|s| (t >= 30 s) = %.4g, bound %.4g\n", c.dof, c.rate, s_max, bound);
    EXPECT_LE(s_max, bound) << c.dof << " " << c.rate;
    if (c.chatters) {
      EXPECT_GT(s_max, 0.01) << c.dof;  // outside the boundary layer
    } else {
      EXPECT_LT(s_max, 1e-6) << c.dof;
    }
    EXPECT_FALSE(r.log.Has(std::string(c.dof) == "u" ? "s_yaw" : "s_u"));
  }
}

// Where the boundary layer is resolved (200 Hz: eps_u dt = 0.015 < 2 Delta) the
// simple SMC drives u, v, yaw to the steps. With a model error f, the steady
// state sits inside the layer where sat(s) = s / Delta, at
//   e_u = Delta (f - 1) d_u(u) u / (f m_u eps_u)      (true d_u, m_u; v = r = 0).
TEST(SmcSimpleWorld, ConvergesWhenTheLayerIsResolvedAndPredictedModelErrorOffset) {
  const Model3Dof truth = Medusa();
  for (const double f : {1.0, 1.25, 0.75}) {
    const Result r = RunWorldLog(
        MedusaWorld("<plugin file=\"smc_simple\" vehicle=\"medusa\" rate=\"200\" model_error=\"" + Num(f) + "\"/>", 60,
                    20),
        "smc_simple");
    double e = 0.0;
    for (int it = 0; it < 50; ++it) e = 0.01 * (f - 1) * truth.d_u(0.5 + e) * (0.5 + e) / (f * truth.m_u * 3.0);
    const std::vector<double> eu = r.log.Col("err_u", 30);
    std::printf("[ smc ] simple 200 Hz model_error %.2f: steady error u %.4g m/s (predicted %.4g), max |e| v %.3g "
                "yaw %.3g\n",
                f, eu.back(), e, MaxAbs(r.log.Col("err_v", 30)), MaxAbs(r.log.Col("err_yaw", 30)));
    EXPECT_NEAR(eu.back(), e, 1e-8 + 1e-3 * std::fabs(e)) << f;
    EXPECT_LT(MaxAbs(r.log.Col("err_v", 30)), 1e-6) << f;
    EXPECT_LT(MaxAbs(r.log.Col("err_yaw", 30)), 1e-5) << f;
  }
}

// The thesis's comparison (§5.1.6, Figure 5.4): on the same run the simple SMC
// (Table 5.1) chatters far more than the improved one (Table 5.2). Chattering
// = total variation of tau per second (chatter_<d>, from 20 s on). At 20 Hz
// every DOF shows it. At 10 Hz surge and sway do, but the improved yaw is no
// smoother: its k_c dt = 15 * 0.1 = 1.5 puts the discrete reaching law in a
// period-2 cycle (see test_smc_improved), worth about 5.8 N m every update.
TEST(SmcComparison, SimpleChattersMoreThanImproved) {
  std::map<std::string, std::map<double, std::map<std::string, double>>> chatter;
  for (const char* ctrl : {"smc_simple", "smc_improved"})
    for (const double rate : {10.0, 20.0}) {
      const Result r = RunWorldLog(MedusaWorld(std::string("<plugin file=\"") + ctrl +
                                                   "\" vehicle=\"medusa\" metrics_from=\"20\" rate=\"" + Num(rate) + "\"/>",
                                               60, rate),
                                   ctrl);
      for (const char* d : {"u", "v", "yaw"}) chatter[ctrl][rate][d] = r.metrics.at(std::string("chatter_") + d);
    }
  for (const double rate : {10.0, 20.0})
    std::printf("[ smc ] chatter at %g Hz (N/s, N m/s): simple u %.4g v %.4g yaw %.4g | improved u %.4g v %.4g "
                "yaw %.4g\n",
                rate, chatter["smc_simple"][rate]["u"], chatter["smc_simple"][rate]["v"],
                chatter["smc_simple"][rate]["yaw"], chatter["smc_improved"][rate]["u"],
                chatter["smc_improved"][rate]["v"], chatter["smc_improved"][rate]["yaw"]);
  for (const char* d : {"u", "v", "yaw"}) EXPECT_GT(chatter["smc_simple"][20][d], 3 * chatter["smc_improved"][20][d]) << d;
  for (const char* d : {"u", "v"}) EXPECT_GT(chatter["smc_simple"][10][d], 10 * chatter["smc_improved"][10][d]) << d;
  const double ratio_yaw_10 = chatter["smc_simple"][10]["yaw"] / chatter["smc_improved"][10]["yaw"];
  EXPECT_GT(ratio_yaw_10, 0.5);
  EXPECT_LT(ratio_yaw_10, 2.0);
}

TEST(SmcSimpleWorld, SwitchingOptionsAndErrors) {
  const auto run = [](const char* sw) {
    return RunWorldLog(MedusaWorld(std::string("<plugin file=\"smc_simple\" vehicle=\"medusa\" rate=\"200\" switching=\"") +
                                       sw + "\" dofs=\"u\"><surge delta=\"0.05\"/></plugin>",
                                   20, 200),
                       "smc_simple");
  };
  const Result sat = run("sat"), relay = run("relay"), sign = run("sign");
  // Sat and relay settle; sign chatters at eps dt = 0.015 m/s in u.
  EXPECT_LT(MaxAbs(sat.log.Col("err_u", 10)), 1e-6);
  EXPECT_LT(MaxAbs(relay.log.Col("err_u", 10)), 1e-3);
  EXPECT_GT(MaxAbs(sign.log.Col("err_u", 10)), 1e-3);
  EXPECT_GT(sign.metrics.at("chatter_u"), 100 * relay.metrics.at("chatter_u"));
  EXPECT_NE(relay.log.Col("tau_X")[3], sat.log.Col("tau_X")[3]);
  const auto error = [](const std::string& plugin) {
    try {
      testing::BuildWorld(MedusaWorld(plugin, 1, 10));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error(R"(<plugin file="smc_simple" vehicle="medusa" switching="tanh"/>)").find("sat, relay or sign"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_simple" vehicle="medusa"><yaw c="0"/></plugin>)").find("yaw.c"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_simple" vehicle="medusa"><sway delta="-1"/></plugin>)").find("sway.delta"),
            std::string::npos);
  EXPECT_NE(error(R"(<plugin file="smc_simple" vehicle="medusa" dofs="pitch"/>)").find("heave, roll or pitch"),
            std::string::npos);
  EXPECT_EQ(error(R"(<plugin file="smc_simple"/>)"), "no error");  // vehicle="model": MEDUSA's URDF
}

TEST(SmcSimpleWorld, LogColumnsAndMetrics) {
  const Result r = RunWorldLog(MedusaWorld(R"(<plugin file="smc_simple" vehicle="medusa" rate="10"/>)", 5, 10),
                               "smc_simple");
  for (const char* c : {"ref_u", "err_u", "s_u", "ref_v", "err_v", "s_v", "ref_yaw", "err_yaw", "s_yaw"})
    EXPECT_TRUE(r.log.Has(c)) << c;
  EXPECT_EQ(r.log.Col("ref_yaw")[0], 0.5);
  EXPECT_EQ(r.log.Col("err_yaw")[0], -0.5);
  EXPECT_NEAR(r.log.Col("s_yaw")[0], 0.5 * -0.5, 1e-15);  // c psi~ + r - psi_d_dot at rest
  // rms_err_u from Finish equals the one computed from the log (log rate = controller rate).
  const std::vector<double> e = r.log.Col("err_u");
  double sq = 0.0;
  for (double x : e) sq += x * x;
  EXPECT_NEAR(r.metrics.at("rms_err_u"), std::sqrt(sq / e.size()), 1e-12);
  double tv = 0.0;
  const std::vector<double> tau = r.log.Col("tau_X");
  for (size_t i = 1; i < tau.size(); ++i) tv += std::fabs(tau[i] - tau[i - 1]);
  EXPECT_NEAR(r.metrics.at("chatter_u"), tv / 5.0, 1e-9);
}

}  // namespace
}  // namespace fathom
