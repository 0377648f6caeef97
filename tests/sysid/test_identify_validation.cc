// fathom identify against the truth: logs made by fathom itself (worlds/sysid/)
// with the models' known coefficients, identified back with each structure.
//   noise-free (true state): every estimated parameter within 2 % of the truth;
//   with the worlds' sensor noise (sigma 0.01 m/s, 0.005 rad/s): every
//     well-determined parameter (relative std error <= 5 %) within 10 %, and the
//     truth inside the reported 95 % interval for >= 90 % of all parameters over
//     several seeds;
//   a wrong structure is reported inadequate; damaged logs still identify.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "sim/error.h"
#include "support/world_fixture.h"
#include "sysid/identify.h"
#include "sysid/log_data.h"
#include "sysid/structure.h"

namespace fathom::sysid {
namespace {

using fathom::testing::SourceDir;
using fathom::testing::TempDir;

EstimateOptions GainOnly() {
  EstimateOptions e;
  e.thrust_gain = true;
  return e;
}

std::string Model(const std::string& name) { return SourceDir() + "/models/" + name + "/" + name + ".urdf"; }

// Runs worlds/sysid/<world>.world with `seed`; returns the vehicle's log path.
std::string MakeLog(const std::string& world, const std::string& vehicle, int seed, double duration = 0) {
  const std::string out = TempDir("sysid_" + world + "_" + std::to_string(seed));
  std::string cmd = std::string(FATHOM_EXE) + " run " + SourceDir() + "/worlds/sysid/" + world + ".world --out " +
                    out + " --force --quiet --seed " + std::to_string(seed);
  if (duration > 0) cmd += " --duration " + std::to_string(duration);
  EXPECT_EQ(std::system(cmd.c_str()), 0) << cmd;
  return out + "/" + vehicle + ".csv";
}

struct Fit {
  LogData log;
  ModelPrior truth;
  IdentifyResult result;
};

Fit Identify(const std::string& csv, const std::string& model, Structure s, const std::string& dofs, bool true_state,
             const EstimateOptions& estimate = {}) {
  Fit f;
  f.truth = LoadModelPrior(model, 9.81, 1000.0);
  LogOptions lo;
  lo.true_state = true_state;
  lo.model_urdf = model;
  const ProblemSpec spec = MakeProblemSpec(s, dofs, estimate);
  std::array<bool, 8> need{};
  for (int i = 0; i < 6; ++i) need[i] = spec.dofs[i];
  need[6] = need[7] = spec.integrate_attitude;
  f.log = LoadLog(csv, lo, need, spec.dofs);
  IdentifyOptions opt;
  opt.structure = s;
  opt.dofs = dofs;
  opt.estimate = estimate;
  f.result = sysid::Identify(f.log, f.truth, opt);
  return f;
}

double RelErr(const ParamResult& p, const ModelPrior& truth) {
  return std::fabs(p.value - truth.theta[p.index]) / std::fabs(truth.theta[p.index]);
}

void ExpectWithin(const Fit& f, double tol, const std::string& what) {
  ASSERT_FALSE(f.result.params.empty());
  double worst = 0.0;
  std::string worst_name;
  for (const ParamResult& p : f.result.params)
    if (p.free && RelErr(p, f.truth) > worst) worst = RelErr(p, f.truth), worst_name = p.name;
  std::cout << "[max error] " << what << ": " << 100 * worst << " % (" << worst_name << "), "
            << f.result.oe_iterations << " output-error iterations\n";
  for (const ParamResult& p : f.result.params) {
    ASSERT_TRUE(p.free) << what << " " << p.name << ": " << p.note;
    EXPECT_LT(RelErr(p, f.truth), tol) << what << " " << p.name << " = " << p.value << ", truth "
                                       << f.truth.theta[p.index];
  }
  EXPECT_TRUE(f.result.adequate) << what << ": " << f.result.verdict;
  EXPECT_TRUE(f.result.converged) << what << ": " << f.result.solver_report;
}

TEST(IdentifyNoiseFree, BlueRovCoupled3Within2Percent) {
  ExpectWithin(Identify(MakeLog("bluerov_coupled3", "rov", 1), Model("bluerov2_heavy"), Structure::kCoupled3, "", true),
               0.02, "BlueROV coupled3");
}

TEST(IdentifyNoiseFree, MedusaCoupled3Within2Percent) {
  ExpectWithin(Identify(MakeLog("medusa_coupled3", "medusa", 1), Model("medusa"), Structure::kCoupled3, "", true),
               0.02, "MEDUSA coupled3");
}

TEST(IdentifyNoiseFree, BlueRovFossen6Within2Percent) {
  const Fit f = Identify(MakeLog("bluerov_fossen6", "rov", 1), Model("bluerov2_heavy"), Structure::kFossen6, "", true);
  EXPECT_EQ(f.result.params.size(), 18u);
  ExpectWithin(f, 0.02, "BlueROV fossen6");
}

TEST(IdentifyNoiseFree, BlueRovDecoupledSurgeAndYawWithin2Percent) {
  ExpectWithin(Identify(MakeLog("bluerov_surge", "rov", 1), Model("bluerov2_heavy"), Structure::kDecoupled, "u", true),
               0.02, "BlueROV decoupled u");
  ExpectWithin(Identify(MakeLog("bluerov_yaw", "rov", 1), Model("bluerov2_heavy"), Structure::kDecoupled, "r", true),
               0.02, "BlueROV decoupled r");
}

// A log from thrusters with first-order dynamics: the delivered thrust_i,
// converted with the model's geometry and held linearly between samples.
TEST(IdentifyNoiseFree, FromThrusterDataWithin2Percent) {
  const Fit f =
      Identify(MakeLog("bluerov_thrusters", "rov", 1), Model("bluerov2_heavy"), Structure::kCoupled3, "", true);
  EXPECT_EQ(f.log.input.rfind("thrust (8 thrusters", 0), 0u) << f.log.input;
  ExpectWithin(f, 0.02, "BlueROV from thrusters");
}

// Copies a log with the wrench columns scaled: the thrust gain absorbs it.
// fossen6 only: the restoring moments (W and r_b fixed) set the force scale.
TEST(IdentifyNoiseFree, ThrustGainOfAMiscalibratedWrench) {
  const std::string csv = MakeLog("bluerov_fossen6", "rov", 1);
  std::ifstream in(csv);
  const std::string scaled = TempDir("sysid_gain") + "/rov.csv";
  std::ofstream out(scaled);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f, rebuilt;
    for (int c = 0; std::getline(ss, f, ','); ++c) {
      // tau_X .. tau_N are columns 13 .. 18 of fathom's log.
      if (c >= 13 && c <= 18) {
        char buf[32];
        std::snprintf(buf, sizeof buf, "%.17g", 1.25 * std::stod(f));
        f = buf;
      }
      rebuilt += (c ? "," : "") + f;
    }
    out << rebuilt << "\n";
  }
  out.close();
  EstimateOptions e;
  e.thrust_gain = true;
  const Fit f = Identify(scaled, Model("bluerov2_heavy"), Structure::kFossen6, "", true, e);
  ASSERT_EQ(f.result.params.size(), 19u);
  for (const ParamResult& p : f.result.params) {
    if (p.index == kThrustGain) {
      EXPECT_NEAR(p.value, 0.8, 0.008) << p.note;
    } else {
      EXPECT_LT(RelErr(p, f.truth), 0.02) << p.name << " = " << p.value;
    }
  }
  // Where nothing fixes the scale, identify says so instead of guessing.
  const std::string why = fathom::testing::Catch([] { MakeProblemSpec(Structure::kCoupled3, "", GainOnly()); });
  EXPECT_NE(why.find("not identifiable"), std::string::npos) << why;
}

// fossen6 with a wrong buoyancy and centre of buoyancy in the model file.
TEST(IdentifyNoiseFree, BuoyancyAndCentreOfBuoyancy) {
  const std::string dir = TempDir("sysid_cob");
  std::ifstream in(Model("bluerov2_heavy"));
  std::stringstream text;
  text << in.rdbuf();
  std::string urdf = text.str();
  const auto replace = [&](const std::string& a, const std::string& b) {
    const size_t at = urdf.find(a);
    ASSERT_NE(at, std::string::npos) << a;
    urdf.replace(at, a.size(), b);
  };
  replace("<volume>0.0115</volume>", "<volume>0.0125</volume>");
  replace("<center_of_buoyancy>0 0 0.02</center_of_buoyancy>", "<center_of_buoyancy>0.01 0.01 0.05</center_of_buoyancy>");
  std::ofstream(dir + "/wrong.urdf") << urdf;
  EstimateOptions e;
  e.buoyancy = e.cob = true;
  const std::string csv = MakeLog("bluerov_fossen6", "rov", 1);
  const Fit f = Identify(csv, dir + "/wrong.urdf", Structure::kFossen6, "", true, e);
  const ModelPrior truth = LoadModelPrior(Model("bluerov2_heavy"), 9.81, 1000.0);
  ASSERT_EQ(f.result.params.size(), 22u);
  for (const ParamResult& p : f.result.params) {
    if (p.index == kBuoyancy) {
      EXPECT_NEAR(p.value / truth.theta[kBuoyancy], 1.0, 0.005) << p.value;
    } else if (p.index >= kCobX) {
      EXPECT_NEAR(p.value, truth.theta[p.index], 0.001) << p.name;  // m (FRD: z_b = -0.02)
    } else {
      EXPECT_LT(std::fabs(p.value - truth.theta[p.index]) / std::fabs(truth.theta[p.index]), 0.02) << p.name;
    }
  }
  EXPECT_TRUE(f.result.adequate) << f.result.verdict;
}

// Noisy logs over seeds: the estimates and their intervals are honest.
struct Coverage {
  int inside = 0, total = 0;
  void Add(const Fit& f, const std::string& what) {
    for (const ParamResult& p : f.result.params) {
      ASSERT_TRUE(p.free);
      ASSERT_TRUE(std::isfinite(p.std_error)) << what << " " << p.name;
      const double truth = f.truth.theta[p.index];
      if (p.well_determined) {
        EXPECT_LT(RelErr(p, f.truth), 0.10) << what << " " << p.name << " = " << p.value << " +- " << p.std_error
                                            << ", truth " << truth;
      } else {
        // A poorly determined parameter must say so, and its interval is what counts.
        EXPECT_FALSE(p.note.empty()) << what << " " << p.name;
      }
      inside += p.lo <= truth && truth <= p.hi;
      ++total;
    }
    EXPECT_TRUE(f.result.adequate) << what << ": " << f.result.verdict;
    // Residuals normalised by their own RMS: the variance estimate is ~1.
    EXPECT_NEAR(f.result.residual_variance, 1.0, 0.1) << what;
  }
};

TEST(IdentifyNoisy, Coupled3TruthInsideIntervalsOverSeeds) {
  Coverage c;
  int well = 0;
  for (int seed = 1; seed <= 4; ++seed) {
    const Fit b = Identify(MakeLog("bluerov_coupled3", "rov", seed), Model("bluerov2_heavy"), Structure::kCoupled3, "", false);
    c.Add(b, "BlueROV seed " + std::to_string(seed));
    const Fit m = Identify(MakeLog("medusa_coupled3", "medusa", seed), Model("medusa"), Structure::kCoupled3, "", false);
    c.Add(m, "MEDUSA seed " + std::to_string(seed));
    for (const Fit* f : {&b, &m})
      for (const ParamResult& p : f->result.params) well += p.well_determined;
  }
  std::cout << "[coverage] coupled3, 4 seeds x 2 vehicles: " << c.inside << " of " << c.total
            << " 95 % intervals hold the truth; " << well << " well determined\n";
  EXPECT_GE(c.inside, 0.9 * c.total) << c.inside << " of " << c.total << " intervals hold the truth";
  // The excitation determines most parameters well (the exception is MEDUSA's
  // tiny Xu = -0.2 kg/s, whose force is below the noise wherever it dominates).
  EXPECT_GE(well, 0.8 * c.total);
}

TEST(IdentifyNoisy, Fossen6WithinTenPercentAndIntervals) {
  Coverage c;
  const Fit f = Identify(MakeLog("bluerov_fossen6", "rov", 7), Model("bluerov2_heavy"), Structure::kFossen6, "", false);
  c.Add(f, "BlueROV fossen6 seed 7");
  std::cout << "[coverage] fossen6: " << c.inside << " of " << c.total << " 95 % intervals hold the truth\n";
  EXPECT_GE(c.inside, 0.9 * c.total) << c.inside << " of " << c.total;
}

TEST(IdentifyStructure, DecoupledFitOfCoupledVehicleIsReportedInadequate) {
  const std::string csv = MakeLog("bluerov_coupled3", "rov", 1);
  const Fit right = Identify(csv, Model("bluerov2_heavy"), Structure::kCoupled3, "", false);
  const Fit wrong = Identify(csv, Model("bluerov2_heavy"), Structure::kDecoupled, "u,v,r", false);
  EXPECT_TRUE(right.result.adequate) << right.result.verdict;
  EXPECT_FALSE(wrong.result.adequate);
  EXPECT_NE(wrong.result.verdict.find("INADEQUATE"), std::string::npos) << wrong.result.verdict;
  EXPECT_NE(wrong.result.verdict.find("coupled3"), std::string::npos) << wrong.result.verdict;
  for (size_t c = 0; c < 3; ++c)
    EXPECT_GT(wrong.result.channels[c].nrmse_holdout, 3.0 * right.result.channels[c].nrmse_holdout)
        << wrong.result.channels[c].name;
}

// Irregular sampling (every 7th row dropped where the wrench did not change at
// it: a dropped change of the held wrench would be lost input, not irregular
// timing), NaN rows and a 3 s gap.
TEST(IdentifyLogs, DamagedLogStillIdentifies) {
  const std::string csv = MakeLog("bluerov_coupled3", "rov", 1);
  std::ifstream in(csv);
  const std::string damaged = TempDir("sysid_damaged") + "/rov.csv";
  std::ofstream out(damaged);
  std::string line;
  std::getline(in, line);
  out << line << "\n";
  int k = 0, nan_rows = 0;
  std::string prev_tau;
  const auto tau_of = [](const std::string& row) {  // columns 13 .. 18
    size_t a = 0;
    for (int c = 0; c < 13; ++c) a = row.find(',', a) + 1;
    size_t b = a;
    for (int c = 0; c < 6; ++c) b = row.find(',', b) + 1;
    return row.substr(a, b - a);
  };
  while (std::getline(in, line)) {
    ++k;
    const double t = std::stod(line.substr(0, line.find(',')));
    const std::string tau = tau_of(line);
    const bool same_wrench = tau == prev_tau;
    prev_tau = tau;
    if ((k % 7 == 0 && same_wrench) || (t >= 60.0 && t < 63.0)) continue;
    if (k % 97 == 0) {
      // u becomes NaN in this row.
      std::stringstream ss(line);
      std::string f, rebuilt;
      for (int c = 0; std::getline(ss, f, ','); ++c) rebuilt += (c ? "," : "") + (c == 7 ? std::string("nan") : f);
      out << rebuilt << "\n";
      ++nan_rows;
      continue;
    }
    out << line << "\n";
  }
  out << "180.02,1,2";  // a truncated last row
  out.close();
  const Fit f = Identify(damaged, Model("bluerov2_heavy"), Structure::kCoupled3, "", true);
  EXPECT_EQ(f.log.skipped_nan, static_cast<size_t>(nan_rows));
  EXPECT_EQ(f.log.skipped_truncated, 1u);
  EXPECT_EQ(f.log.gaps, 1u);
  EXPECT_EQ(f.log.segment_begin.size(), 2u);
  ExpectWithin(f, 0.02, "damaged BlueROV log");
}

TEST(IdentifyLogs, UnexcitedDofIsHeldAndSaysSo) {
  // Surge-only log fitted for u and r: r never moves.
  const Fit f = Identify(MakeLog("bluerov_surge", "rov", 1), Model("bluerov2_heavy"), Structure::kDecoupled, "u,r", true);
  for (const ParamResult& p : f.result.params) {
    const bool yaw = p.name[0] == 'N';
    EXPECT_EQ(p.free, !yaw) << p.name;
    if (yaw) {
      EXPECT_FALSE(p.identifiable);
      EXPECT_NE(p.note.find("no excitation in r"), std::string::npos) << p.note;
      EXPECT_EQ(p.value, f.truth.theta[p.index]);  // kept at the model's value
    } else {
      EXPECT_LT(RelErr(p, f.truth), 0.02) << p.name;
    }
  }
}

TEST(IdentifyLogs, NoExcitationOrTooShortIsAnInputError) {
  const std::string dir = TempDir("sysid_bad");
  {
    std::ofstream flat(dir + "/flat.csv");
    flat << "t,u,v,r,tau_X,tau_Y,tau_N\n";
    for (int k = 0; k <= 3000; ++k) flat << k * 0.02 << ",0,0,0,0,0,0\n";
    std::ofstream shrt(dir + "/short.csv");
    shrt << "t,u,v,r,tau_X,tau_Y,tau_N\n";
    for (int k = 0; k < 10; ++k) shrt << k * 0.02 << "," << 0.01 * k << ",0,0,1,0,0\n";
  }
  const std::string flat = fathom::testing::Catch([&] {
    Identify(dir + "/flat.csv", Model("bluerov2_heavy"), Structure::kCoupled3, "", false);
  });
  EXPECT_NE(flat.find("nothing to identify"), std::string::npos) << flat;
  EXPECT_NE(flat.find("flat.csv"), std::string::npos) << flat;
  const std::string shrt = fathom::testing::Catch([&] {
    Identify(dir + "/short.csv", Model("bluerov2_heavy"), Structure::kCoupled3, "", false);
  });
  EXPECT_NE(shrt.find("too short"), std::string::npos) << shrt;
}

TEST(IdentifyLogs, SameLogSameEstimateBitForBit) {
  const std::string csv = MakeLog("bluerov_yaw", "rov", 3, 40);
  const Fit a = Identify(csv, Model("bluerov2_heavy"), Structure::kDecoupled, "r", false);
  const Fit b = Identify(csv, Model("bluerov2_heavy"), Structure::kDecoupled, "r", false);
  ASSERT_EQ(a.result.params.size(), b.result.params.size());
  for (size_t i = 0; i < a.result.params.size(); ++i) {
    EXPECT_EQ(a.result.params[i].value, b.result.params[i].value);
    EXPECT_EQ(a.result.params[i].std_error, b.result.params[i].std_error);
  }
}

}  // namespace
}  // namespace fathom::sysid
