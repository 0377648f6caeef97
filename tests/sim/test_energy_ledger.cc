// The energy ledger (sim/energy_ledger.h, issue 12 part 3), against numbers
// derived by hand:
//  - a constant force from rest: work = F x = 1/2 m u^2 = kinetic change;
//  - a positively buoyant vehicle rising: the potential change is
//    -W dz_G + B dz_B of its start and end states, restoring's work is minus it;
//  - a too-large step: Euler's drift is caught (the warning names the vehicle
//    and a time window), RK4 at the same step balances;
//  - a broken plugin whose force is twice what its potential says
//    (tests/sim/plugins/wrong_potential.cc): the mismatch is exactly the energy
//    its potential leaves out; the consistent version balances;
//  - the ledger is running state: save/restore and reset give it bit for bit;
//  - `fathom run` writes it to summary.json.
#include <gtest/gtest.h>

#include <fathom/math/fossen.h>
#include <fathom/signals.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "sim/energy_ledger.h"
#include "sim/model.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;
using testing::BuildWorld;
using testing::ReadFile;
using testing::SourceDir;
using testing::TempDir;

// BlueROV2 Heavy (models/bluerov2_heavy/bluerov2_heavy.urdf): mass, gravity, density.
constexpr double kMass = 11.5, kG = 9.81, kRho = 1000.0;

std::string Num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

// One BlueROV2 Heavy named "rov" with `plugins`, at `pose` (NED) with `velocity`.
std::string RovWorld(const std::string& physics, const std::string& plugins, const std::string& pose = "0 0 5",
                     const std::string& velocity = "", const std::string& log = "") {
  std::ostringstream w;
  w << "<world name=\"ledger\" seed=\"1\">\n<physics " << physics << "/>\n"
    << log << "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
    << "<pose xyz=\"" << pose << "\" rpy=\"0 0 0\"/>\n"
    << velocity << plugins << "\n</vehicle>\n</world>\n";
  return w.str();
}

// The ledger source named `name` (a plugin's world name), -1 if none.
int SourceIndex(const EnergyLedger& e, const std::string& name) {
  for (size_t i = 0; i < e.sources().size(); ++i)
    if (e.sources()[i].name == name) return static_cast<int>(i);
  return -1;
}

double Rel(double a, double b) { return std::fabs(a - b) / std::max(std::fabs(b), 1e-300); }

// The window of the warning: "... first exceeded the tolerance at t=A s and
// grew most between t=B s and t=C s ...".
struct Window {
  double first = -1, from = -1, to = -1;
};
bool ParseWindow(const std::string& warning, Window* w) {
  const size_t pos = warning.find("first exceeded the tolerance at t=");
  if (pos == std::string::npos) return false;
  return std::sscanf(warning.c_str() + pos, "first exceeded the tolerance at t=%lf s and grew most between t=%lf s and t=%lf s",
                     &w->first, &w->from, &w->to) == 3;
}

// Runs to the end, returning what the run wrote to stderr.
std::string RunCapturingStderr(Simulation& sim) {
  ::testing::internal::CaptureStderr();
  sim.Run();
  return ::testing::internal::GetCapturedStderr();
}

// (a) A constant body force F = 23 N in surge on the bare vehicle (no
// hydrodynamics, no restoring: M = M_RB, m = 11.5 kg) from rest for 2 s:
// a = F/m = 2 m/s^2, u(2) = 4 m/s, x(2) = 4 m, and
//   W = F x = 92 J = 1/2 m u^2 = dT.
// RK4 integrates constant acceleration exactly, and its stage quadrature of
// nu' F is exact for the linear u(t): everything to round-off.
TEST(EnergyLedger, ConstantForceFromRestIsForceTimesDistanceIsKineticEnergy) {
  auto b = BuildWorld(RovWorld("step=\"0.001\" duration=\"2\"",
                               "<plugin file=\"scripted_wrench\"><constant wrench=\"23 0 0 0 0 0\"/></plugin>"));
  b.sim->Run();
  const EnergyLedger& e = b.sim->energy(0);
  const double* s = b.sim->state(0);  // the state the ledger saw last, t = 2
  const double F = 23.0, x = s[FATHOM_X], u = s[FATHOM_U];
  EXPECT_NEAR(x, 4.0, 1e-9);
  EXPECT_NEAR(u, 4.0, 1e-9);
  ASSERT_EQ(e.sources().size(), 1u);  // actuators only
  EXPECT_EQ(e.sources()[0].role, EnergyLedger::Role::kActuators);
  EXPECT_LT(Rel(e.work(0), F * x), 1e-9) << e.work(0) << " vs F x = " << F * x;
  EXPECT_LT(Rel(e.work(0), 0.5 * kMass * u * u), 1e-9) << e.work(0);
  EXPECT_LT(Rel(e.kinetic_change(), 0.5 * kMass * u * u), 1e-9) << e.kinetic_change();
  EXPECT_LT(Rel(e.work(0), 92.0), 1e-9) << e.work(0);
  EXPECT_EQ(e.potential_change(), 0.0);
  EXPECT_LT(std::fabs(e.mismatch()), 1e-9 * 92.0) << e.mismatch();
  EXPECT_LT(Rel(e.scale(), 92.0), 1e-9) << e.scale();
  EXPECT_TRUE(e.ok());
  EXPECT_EQ(e.Warning("rov", 0.001), "");
}

// (a') The same push with integrator="euler": Bullet's semi-implicit Euler
// gives u_k = a k h exactly and the ledger takes the work by the left
// rectangle, W = sum_k h F u_k = F a h^2 N(N-1)/2, while T_N = 1/2 m (a N h)^2,
// so the books are off by exactly m a^2 h^2 N / 2 = 0.046 J (N = 2000,
// h = 1 ms): 5e-4 of the 92 J, under the tolerance.
TEST(EnergyLedger, ConstantForceWithEulerIsOffByTheRectangleRule) {
  auto b = BuildWorld(RovWorld("step=\"0.001\" duration=\"2\" integrator=\"euler\"",
                               "<plugin file=\"scripted_wrench\"><constant wrench=\"23 0 0 0 0 0\"/></plugin>"));
  b.sim->Run();
  const EnergyLedger& e = b.sim->energy(0);
  const double a = 2.0, h = 0.001, N = 2000, F = 23.0;
  EXPECT_LT(Rel(e.kinetic_change(), 0.5 * kMass * (a * N * h) * (a * N * h)), 1e-9) << e.kinetic_change();
  EXPECT_LT(Rel(e.work(0), F * a * h * h * N * (N - 1) / 2), 1e-9) << e.work(0);
  EXPECT_LT(Rel(e.mismatch(), kMass * a * a * h * h * N / 2), 1e-6) << e.mismatch();
  EXPECT_TRUE(e.ok());
}

// (b) Restoring made 2 N positively buoyant (B - W = 2 N), hydrodynamics on,
// released at rest 5 m deep for 10 s: it rises about 1.8 m and stays under.
// By hand, in NED with the surface at 0 and the vehicle wholly submerged,
//   U = -W z_G + B z_B,  z_G = z + R.row(2) r_g,  z_B = z + R.row(2) r_b,
// r_g = 0, r_b = (0, 0, -0.02) FRD (the URDF's CoB, 2 cm above the CoG), so
//   dU = (B - W)(z1 - z0) + 0.02 B (1 - cos(roll) cos(pitch)).
TEST(EnergyLedger, BuoyantAscentPotentialIsTheHandValue) {
  const double W = kMass * kG, volume = (W + 2.0) / (kRho * kG);
  auto b = BuildWorld(RovWorld("step=\"0.001\" duration=\"10\"",
                               "<plugin file=\"hydrodynamics\"/>\n<plugin file=\"restoring\" volume=\"" + Num(volume) +
                                   "\"/>"));
  b.sim->Run();
  const EnergyLedger& e = b.sim->energy(0);
  const double B = kRho * kG * volume;  // as restoring computes it
  EXPECT_NEAR(B - W, 2.0, 1e-12);
  const double* s = b.sim->state(0);  // the last state the ledger saw (t = 10)
  const Eigen::Vector3d r_g(0, 0, 0), r_b(0, 0, -0.02);
  const auto U = [&](const double* st) {
    const Eigen::Matrix3d R = math::Rzyx(st[FATHOM_ROLL], st[FATHOM_PITCH], st[FATHOM_YAW]);
    return -W * (st[FATHOM_Z] + R.row(2).dot(r_g)) + B * (st[FATHOM_Z] + R.row(2).dot(r_b));
  };
  double s0[12] = {0, 0, 5, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  const double hand = U(s) - U(s0);
  const double z1 = s[FATHOM_Z];
  EXPECT_LT(z1, 5.0 - 1.0);  // it rose
  EXPECT_GT(z1, 1.0);        // and stayed well under (the frame is ~0.25 m tall)
  // For the pure translation it is: the attitude stays level.
  EXPECT_LT(std::fabs(s[FATHOM_ROLL]) + std::fabs(s[FATHOM_PITCH]), 1e-9);
  EXPECT_LT(Rel(hand, (B - W) * (z1 - 5.0)), 1e-9) << hand;
  EXPECT_LT(Rel(e.potential_change(), hand), 1e-9) << e.potential_change() << " vs hand " << hand;
  // Kinetic energy with added mass, diagonal M_RB + M_A from the URDF.
  const double Mdiag[6] = {kMass + 27.08, kMass + 25.95, kMass + 29.9081, 0.21 + 1.0, 0.245 + 1.0, 0.245 + 1.0};
  double T = 0;
  for (int k = 0; k < 6; ++k) T += 0.5 * Mdiag[k] * s[6 + k] * s[6 + k];
  EXPECT_LT(Rel(e.kinetic_change(), T), 1e-9) << e.kinetic_change() << " vs hand " << T;
  const int restoring = SourceIndex(e, "restoring"), hydro = SourceIndex(e, "hydrodynamics");
  ASSERT_GE(restoring, 0);
  ASSERT_GE(hydro, 0);
  EXPECT_EQ(e.sources()[restoring].role, EnergyLedger::Role::kConservative);
  EXPECT_EQ(e.sources()[hydro].role, EnergyLedger::Role::kDamping);
  // Restoring's work by the RK4 stage quadrature: minus the potential change.
  EXPECT_LT(Rel(e.work(restoring), -e.potential_change()), 1e-8) << e.work(restoring);
  EXPECT_GT(-e.work(hydro), 0.0);  // dissipation
  // Where the released energy went: mostly into the water, a little kept.
  EXPECT_LT(Rel(-e.work(hydro), -e.potential_change() - e.kinetic_change()), 1e-7) << e.work(hydro);
  EXPECT_EQ(e.work(0), 0.0);  // no actuator
  EXPECT_TRUE(e.ok());
  EXPECT_LT(e.relative_mismatch(), 1e-9) << e.mismatch();
  std::printf("[ buoyant ] z1 %.9f dU %.12g hand %.12g (rel %.2g) W_restoring %.12g (rel to -dU %.2g) W_hydro %.12g dT %.12g "
              "(hand rel %.2g) mismatch %.3g rel %.3g\n",
              z1, e.potential_change(), hand, Rel(e.potential_change(), hand), e.work(restoring),
              Rel(e.work(restoring), -e.potential_change()), e.work(hydro), e.kinetic_change(),
              Rel(e.kinetic_change(), T), e.mismatch(), e.relative_mismatch());
}

// (c) A tumbling vehicle with added mass and no damping (scale_damping="0":
// M_A and C_A only, which do no work) and no restoring conserves
// T = 1/2 nu' M nu exactly; at a 20 ms step Euler drifts out of the
// tolerance and the ledger says so, RK4 at the same step keeps the books.
std::string TumblingWorld(const std::string& integrator, double duration) {
  return RovWorld("step=\"0.02\" duration=\"" + Num(duration) + "\" integrator=\"" + integrator + "\"",
                  "<plugin file=\"hydrodynamics\" scale_damping=\"0\"/>", "0 0 5",
                  "<velocity uvw=\"0.5 -0.2 0.1\" pqr=\"0.05 -0.1 0.3\"/>\n", "<log rate=\"10\"/>\n");
}

TEST(EnergyLedger, TooLargeStepWithEulerIsCaughtAndNamed) {
  auto b = BuildWorld(TumblingWorld("euler", 60));
  const std::string err = RunCapturingStderr(*b.sim);
  const EnergyLedger& e = b.sim->energy(0);
  const int hydro = SourceIndex(e, "hydrodynamics");
  ASSERT_GE(hydro, 0);
  // C_A(nu) is skew: no work at any nu, so every joule of mismatch is drift.
  EXPECT_LT(std::fabs(e.work(hydro)), 1e-9 * e.scale()) << e.work(hydro);
  EXPECT_FALSE(e.ok());
  EXPECT_GT(e.relative_mismatch(), EnergyLedger::kTolerance);
  EXPECT_DOUBLE_EQ(e.mismatch(), e.kinetic_change() - e.work(0) - e.work(hydro));
  const std::string w = e.Warning("rov", 0.02);
  ASSERT_FALSE(w.empty());
  EXPECT_EQ(w.rfind("vehicle 'rov': the energy ledger is off by", 0), 0u) << w;
  EXPECT_NE(w.find("(0.02 s)"), std::string::npos) << w;
  Window win;
  ASSERT_TRUE(ParseWindow(w, &win)) << w;
  EXPECT_GE(win.first, 0.0);
  EXPECT_LE(win.first, 60.0);
  EXPECT_GE(win.from, 0.0);
  EXPECT_LT(win.from, win.to);
  EXPECT_LE(win.to, 60.0 + 1e-9);
  EXPECT_NEAR(win.to - win.from, EnergyLedger::kWindow, 0.02 + 1e-9);
  EXPECT_LE(win.first, win.to);
  // Simulation::Finish printed it.
  EXPECT_NE(err.find("fathom: warning: vehicle 'rov': the energy ledger is off by"), std::string::npos) << err;
  EXPECT_NE(err.find("grew most between t="), std::string::npos) << err;
  std::printf("[ euler 20 ms ] dT %.6g J (T0 %.6g), rel mismatch %.4g, first %.4g s, window %.4g..%.4g s\n",
              e.kinetic_change(), e.scale(), e.relative_mismatch(), win.first, win.from, win.to);
}

TEST(EnergyLedger, TooLargeStepWithRk4StillBalances) {
  auto b = BuildWorld(TumblingWorld("rk4", 60));
  const std::string err = RunCapturingStderr(*b.sim);
  const EnergyLedger& e = b.sim->energy(0);
  const int hydro = SourceIndex(e, "hydrodynamics");
  ASSERT_GE(hydro, 0);
  EXPECT_LT(std::fabs(e.work(hydro)), 1e-9 * e.scale()) << e.work(hydro);
  // T0 by hand: diagonal M_RB + M_A, uvw 0.5 -0.2 0.1, pqr 0.05 -0.1 0.3.
  const double T0 = 0.5 * ((kMass + 27.08) * 0.25 + (kMass + 25.95) * 0.04 + (kMass + 29.9081) * 0.01 +
                           1.21 * 0.0025 + 1.245 * 0.01 + 1.245 * 0.09);
  EXPECT_GE(e.scale(), T0 * (1 - 1e-12));
  EXPECT_LT(e.scale(), T0 * (1 + 1e-6));
  EXPECT_TRUE(e.ok());
  EXPECT_LT(e.relative_mismatch(), 1e-7) << e.mismatch();
  EXPECT_EQ(e.Warning("rov", 0.02), "");
  EXPECT_EQ(err.find("energy ledger"), std::string::npos) << err;
  std::printf("[ rk4 20 ms ] T0 %.9g J, dT %.4g J, rel mismatch %.4g\n", T0, e.kinetic_change(),
              e.relative_mismatch());
}

// (d) A spring in heave about 5 m depth (tests/sim/plugins/wrong_potential.cc),
// the bare vehicle released 1 m below it. The plugin publishes
// U = 1/2 k dz^2 but applies -factor k dz. The motion is dz = cos(w t),
// w = sqrt(factor k / m), and T + factor/2 k dz^2 is conserved, so the ledger's
//   mismatch = dT + dU = (factor - 1)/2 k (dz0^2 - dz^2):
// with k = 23 N/m and factor 2, w = 2 rad/s and at t = 4 s the mismatch is
// 11.5 sin^2(8) = 11.26 J; with factor 1 it is 0.
struct Spring {
  double dz_end, mismatch, work, dU, dT, relative;
  bool ok;
  std::string warning, err;
};
Spring RunSpring(double factor) {
  auto b = BuildWorld(RovWorld("step=\"0.001\" duration=\"4\"",
                               "<plugin file=\"test_wrong_potential\" k=\"23\" center=\"5\" factor=\"" + Num(factor) +
                                   "\"/>",
                               "0 0 6"));
  Spring r;
  r.err = RunCapturingStderr(*b.sim);
  const EnergyLedger& e = b.sim->energy(0);
  const int i = SourceIndex(e, "test_wrong_potential");
  EXPECT_GE(i, 0);
  if (i < 0) return r;
  EXPECT_EQ(e.sources()[i].role, EnergyLedger::Role::kConservative);
  r.dz_end = b.sim->state(0)[FATHOM_Z] - 5.0;
  r.mismatch = e.mismatch();
  r.work = e.work(i);
  r.dU = e.potential_change();
  r.dT = e.kinetic_change();
  r.relative = e.relative_mismatch();
  r.ok = e.ok();
  r.warning = e.Warning("rov", 0.001);
  return r;
}

TEST(EnergyLedger, PluginWhoseForceIsNotItsPotentialIsCaught) {
  const double k = 23.0;
  const Spring r = RunSpring(2.0);
  EXPECT_NEAR(r.dz_end, std::cos(8.0), 1e-9);  // w = 2 rad/s, t = 4 s
  EXPECT_LT(Rel(r.dU, 0.5 * k * (r.dz_end * r.dz_end - 1.0)), 1e-12) << r.dU;
  const double hand = 0.5 * k * (1.0 - std::cos(8.0) * std::cos(8.0));  // 11.5 sin^2 8
  EXPECT_LT(Rel(r.mismatch, hand), 1e-8) << r.mismatch << " vs hand " << hand;
  // The work the plugin really did is factor times what its potential says.
  EXPECT_LT(Rel(r.work, -2.0 * r.dU), 1e-8) << r.work;
  EXPECT_LT(Rel(r.work, r.dT), 1e-8) << r.work;
  EXPECT_FALSE(r.ok);
  EXPECT_GT(r.relative, 0.05);
  EXPECT_EQ(r.warning.rfind("vehicle 'rov': the energy ledger is off by", 0), 0u) << r.warning;
  EXPECT_NE(r.warning.find("does not match its own potential"), std::string::npos) << r.warning;
  Window win;
  EXPECT_TRUE(ParseWindow(r.warning, &win)) << r.warning;
  // The first step out of tolerance: the mismatch grows from 0 as dz leaves 1.
  EXPECT_GE(win.first, 0.0);
  EXPECT_LT(win.first, 0.5);
  // The mismatch is 11.5 sin^2(2t): over the 1 s windows it grows by 11.5 times
  // 0.827, -0.254, -0.495, +0.901, so most between t = 3 s and t = 4 s.
  EXPECT_NEAR(win.from, 3.0, 1e-9);
  EXPECT_NEAR(win.to, 4.0, 1e-9);
  EXPECT_NE(r.err.find("fathom: warning: vehicle 'rov': the energy ledger is off by"), std::string::npos) << r.err;
  std::printf("[ wrong potential ] dz_end %.12f mismatch %.12g (hand %.12g), rel %.4g, first %.4g s, window %.4g..%.4g s\n",
              r.dz_end, r.mismatch, hand, r.relative, win.first, win.from, win.to);
}

TEST(EnergyLedger, PluginWhoseForceIsItsPotentialBalances) {
  const Spring r = RunSpring(1.0);
  EXPECT_NEAR(r.dz_end, std::cos(std::sqrt(2.0) * 4.0), 1e-9);  // w = sqrt(2) rad/s
  EXPECT_LT(Rel(r.work, -r.dU), 1e-9) << r.work;
  EXPECT_LT(Rel(r.dT, -r.dU), 1e-9) << r.dT;
  EXPECT_TRUE(r.ok);
  EXPECT_LT(r.relative, 1e-10) << r.mismatch;
  EXPECT_EQ(r.warning, "");
  EXPECT_EQ(r.err.find("energy ledger"), std::string::npos) << r.err;
  std::printf("[ consistent potential ] mismatch %.3g J, rel %.3g\n", r.mismatch, r.relative);
}

// (e) The ledger is running state: a run saved half-way and restored into a
// fresh state, or reset and rerun, ends with the same books, bit for bit.
void ExpectSameBits(double a, double b, const std::string& what) {
  EXPECT_EQ(std::memcmp(&a, &b, sizeof a), 0) << what << ": " << Num(a) << " vs " << Num(b);
}
void ExpectSameLedger(const EnergyLedger& a, const EnergyLedger& b, double step) {
  ASSERT_EQ(a.sources().size(), b.sources().size());
  for (size_t i = 0; i < a.sources().size(); ++i) {
    EXPECT_EQ(a.sources()[i].name, b.sources()[i].name);
    ExpectSameBits(a.work(i), b.work(i), "work of " + a.sources()[i].name);
  }
  ExpectSameBits(a.kinetic_change(), b.kinetic_change(), "kinetic_change");
  ExpectSameBits(a.potential_change(), b.potential_change(), "potential_change");
  ExpectSameBits(a.mismatch(), b.mismatch(), "mismatch");
  ExpectSameBits(a.scale(), b.scale(), "scale");
  EXPECT_EQ(a.contact_steps(), b.contact_steps());
  EXPECT_EQ(a.ok(), b.ok());
  EXPECT_EQ(a.Warning("v", step), b.Warning("v", step));  // first exceedance and worst window too
}

void CheckDeterminism(const std::shared_ptr<const Model>& model) {
  const double step = model->spec().step;
  Simulation full(model);
  RunCapturingStderr(full);
  const EnergyLedger uninterrupted = full.energy(0);
  ASSERT_GT(std::fabs(uninterrupted.kinetic_change()) + std::fabs(uninterrupted.work(0)), 0.0);

  Simulation first(model);
  for (uint64_t k = 0; k < model->total_steps() / 2; ++k) ASSERT_TRUE(first.Step());
  const std::vector<unsigned char> bytes = first.SaveState();
  Simulation second(model);
  second.RestoreState(bytes);
  RunCapturingStderr(second);
  ExpectSameLedger(second.energy(0), uninterrupted, step);
  // A clone at half time, and the original itself, run on to the same books.
  std::unique_ptr<Simulation> clone = first.Clone();
  RunCapturingStderr(*clone);
  ExpectSameLedger(clone->energy(0), uninterrupted, step);
  RunCapturingStderr(first);
  ExpectSameLedger(first.energy(0), uninterrupted, step);

  // Reset: the books are empty again, and the rerun keeps them the same way.
  full.Reset(model->spec().seed);
  EXPECT_EQ(full.energy(0).mismatch(), 0.0);
  for (size_t i = 0; i < full.energy(0).sources().size(); ++i) EXPECT_EQ(full.energy(0).work(i), 0.0);
  RunCapturingStderr(full);
  ExpectSameLedger(full.energy(0), uninterrupted, step);
}

TEST(EnergyLedger, SaveRestoreAndResetKeepTheBooksBitForBit) {
  PluginLoader loader(testing::TestSearchPath());
  {
    SCOPED_TRACE("default.world, 10 s (scripted wrench, hydrodynamics, restoring)");
    CheckDeterminism(Model::Compile(
        LoadWorldFile(SourceDir() + "/worlds/default.world", {{"physics.duration", "10"}}), &loader));
  }
  {
    SCOPED_TRACE("tumbling, euler at 20 ms (unbalanced: the warning's window too)");
    const std::string path = testing::WriteWorld(TumblingWorld("euler", 20));
    auto model = Model::Compile(LoadWorldFile(path), &loader);
    fs::remove_all(fs::path(path).parent_path());
    CheckDeterminism(model);
  }
}

// (f) `fathom run` writes the ledger into summary.json.
TEST(EnergyLedger, SummaryJsonHasTheLedger) {
  const std::string dir = TempDir("fathom_ledger");
  const std::string out = dir + "/run";
  const std::string cmd = std::string(FATHOM_EXE) + " run " + SourceDir() + "/worlds/default.world --out " + out +
                          " --force --quiet >" + dir + "/stdout 2>" + dir + "/stderr";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadFile(dir + "/stderr");
  const nlohmann::json j = nlohmann::json::parse(ReadFile(out + "/summary.json"));
  ASSERT_TRUE(j["vehicles"]["rov"].contains("energy")) << j.dump(2);
  const nlohmann::json& e = j["vehicles"]["rov"]["energy"];
  EXPECT_TRUE(e["balanced"].get<bool>()) << e.dump(2);
  EXPECT_FALSE(e.contains("warning")) << e.dump(2);
  const double act = e["actuator_work"].get<double>(), diss = e["hydrodynamic_dissipation"].get<double>();
  EXPECT_GT(act, 0.0);
  EXPECT_GT(diss, 0.0);
  EXPECT_LT(e["relative_mismatch"].get<double>(), EnergyLedger::kTolerance);
  // The categories add up to the mismatch.
  const double books = e["kinetic_change"].get<double>() + e["potential_change"].get<double>() - act -
                       e["disturbance_work"].get<double>() + diss;
  EXPECT_NEAR(books, e["mismatch"].get<double>(), 1e-9 * e["scale"].get<double>()) << e.dump(2);
  EXPECT_EQ(ReadFile(dir + "/stderr").find("energy ledger"), std::string::npos);
  std::printf("[ summary.json ] actuator_work %.6g J, dissipation %.6g J, dT %.4g, dU %.4g, rel mismatch %.3g\n", act,
              diss, e["kinetic_change"].get<double>(), e["potential_change"].get<double>(),
              e["relative_mismatch"].get<double>());
  fs::remove_all(dir);
}

// Two host bugs the ledger exposed (issue 12 part 3), fixed in
// sim/simulation.cc: the comments say what was wrong before.
//
// 1. An environment plugin with a rate= adds its force only at its own steps:
//    RunEnvironment records a contribution of 0 on the steps in between (the
//    host zeroes "wrench" every step and nothing re-adds the held part), so
//    restoring at 10 Hz on a 1 kHz step acts with 1/100 of its force, while the
//    docs say its output holds between updates. Fully submerged and level, the
//    restoring force is constant, so held over 100 ms it is exact: the ascent
//    must be the one without a rate, and the ledger balanced (it was off by a
//    factor of ~80 before: restoring's work 4.4e-4 J against -dU 0.044 J).
TEST(EnergyLedger, RatedEnvironmentPluginHoldsItsForce) {
  const double W = kMass * kG, volume = (W + 2.0) / (kRho * kG);
  const auto run = [&](const std::string& rate) {
    auto b = BuildWorld(RovWorld("step=\"0.001\" duration=\"10\"",
                                 "<plugin file=\"hydrodynamics\"/>\n<plugin file=\"restoring\" " + rate + " volume=\"" +
                                     Num(volume) + "\"/>"));
    RunCapturingStderr(*b.sim);
    return std::make_pair(b.sim->state(0)[FATHOM_Z], b.sim->energy(0).ok());
  };
  const auto every = run(""), rated = run("rate=\"10\"");
  EXPECT_NEAR(rated.first, every.first, 1e-6);
  EXPECT_TRUE(rated.second);
}

// 2. Two plugins on one vehicle that publish "potential_energy" share one bus
//    double: the later one's value replaces the earlier one's (restoring
//    assigns it), and both count as conservative, so the earlier one's work
//    drops out of the books. restoring (2 N buoyant) with a consistent spring
//    warned before the fix (relative mismatch 7e-3 or 7e-2, by plugin order).
TEST(EnergyLedger, TwoPotentialPublishersBalance) {
  const double W = kMass * kG, volume = (W + 2.0) / (kRho * kG);
  const std::string restoring = "<plugin file=\"restoring\" volume=\"" + Num(volume) + "\"/>";
  const std::string spring = "<plugin file=\"test_wrong_potential\" k=\"23\" center=\"5\" factor=\"1\"/>";
  for (const std::string& plugins : {restoring + spring, spring + restoring}) {
    auto b = BuildWorld(RovWorld("step=\"0.001\" duration=\"4\"", plugins, "0 0 6"));
    RunCapturingStderr(*b.sim);
    EXPECT_TRUE(b.sim->energy(0).ok()) << plugins << ": " << b.sim->energy(0).Warning("rov", 0.001);
  }
}

}  // namespace
}  // namespace fathom
