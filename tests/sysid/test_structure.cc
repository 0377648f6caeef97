// sysid/structure.h (structures, parameter table, problem spec, URDF prior)
// and sysid/dynamics.h (the templated identification model).
//
// The prior is checked against the numbers written in the model files
// (models/bluerov2_heavy, models/medusa) and hand-made URDFs. The dynamics are
// checked independently against include/fathom/math/fossen.h: a
// math::FossenModel is built from the same rigid body and theta, and
// math::Acceleration (LDLT solve of the full 6x6 model) must agree with
// SolveAcceleration(ModelRhs(...)); the coupled3 and decoupled structures
// against their definitions written out (3x3 block of the same model, and the
// per-DOF scalar equation); the Jet path against the double path and central
// finite differences; Rk4Step (wrench held or ramped over the step) against
// an RK4 written here on math::Acceleration.
#include "support/expect_error.h"
#include "sysid/structure.h"

#include <gtest/gtest.h>

#include <ceres/jet.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>

#include <fathom/math/fossen.h>

#include "sim/error.h"
#include "support/world_fixture.h"
#include "sysid/dynamics.h"

namespace fathom::sysid {
namespace {

using fathom::testing::InputErrorOf;
using fathom::testing::InvalidArgumentOf;

using math::Matrix6d;
using math::Vector6d;

constexpr double kG = 9.81;
constexpr double kRho = 1000.0;

// --- Structure names, parameter table -----------------------------------

TEST(Structure, ParseAndNameRoundTrip) {
  for (Structure s : {Structure::kDecoupled, Structure::kCoupled3, Structure::kFossen6})
    EXPECT_EQ(ParseStructure(StructureName(s)), s);
  EXPECT_STREQ(StructureName(Structure::kDecoupled), "decoupled");
  EXPECT_STREQ(StructureName(Structure::kCoupled3), "coupled3");
  EXPECT_STREQ(StructureName(Structure::kFossen6), "fossen6");
  for (const char* bad : {"fossen", "Coupled3", "", "coupled3 "}) {
    const std::string m = InvalidArgumentOf([&] { ParseStructure(bad); });
    EXPECT_NE(m.find("decoupled, coupled3 or fossen6"), std::string::npos) << m;
    EXPECT_NE(m.find(std::string("'") + bad + "'"), std::string::npos) << m;
  }
}

TEST(Structure, ParameterTable) {
  const auto& p = Parameters();
  EXPECT_STREQ(p[0].name, "Xudot");
  EXPECT_STREQ(p[0].gz, "xDotU");
  EXPECT_STREQ(p[7].name, "Yv");
  EXPECT_STREQ(p[7].gz, "yV");
  EXPECT_STREQ(p[17].name, "Nrr");
  EXPECT_STREQ(p[17].gz, "nRabsR");
  EXPECT_STREQ(p[kThrustGain].name, "thrust_gain");
  EXPECT_STREQ(p[kBuoyancy].name, "B");
  EXPECT_STREQ(p[kCobX + 2].name, "z_b");
  EXPECT_EQ(HydroIndex(0, 0), 0);
  EXPECT_EQ(HydroIndex(1, 2), 8);
  EXPECT_EQ(HydroIndex(2, 5), 17);
  for (int i = 0; i < 18; ++i) EXPECT_GT(std::string(p[i].gz).size(), 0u) << i;
  for (int i = 18; i < kNumTheta; ++i) EXPECT_STREQ(p[i].gz, "") << i;
  EXPECT_STREQ(kStateNames[0], "u");
  EXPECT_STREQ(kStateNames[5], "r");
  EXPECT_STREQ(kStateNames[7], "pitch");
}

// --- MakeProblemSpec -------------------------------------------------------

using Dofs = std::array<bool, 6>;
constexpr Dofs kUvrDofs = {true, true, false, false, false, true};
constexpr Dofs kAllDofs = {true, true, true, true, true, true};

int CountFree(const ProblemSpec& s, int from, int to) {
  int n = 0;
  for (int i = from; i < to; ++i) n += s.free[i];
  return n;
}

TEST(ProblemSpec, Defaults) {
  const ProblemSpec c3 = MakeProblemSpec(Structure::kCoupled3, "", {});
  EXPECT_EQ(c3.structure, Structure::kCoupled3);
  EXPECT_EQ(c3.dofs, kUvrDofs);
  EXPECT_FALSE(c3.integrate_attitude);

  const ProblemSpec f6 = MakeProblemSpec(Structure::kFossen6, "", {});
  EXPECT_EQ(f6.dofs, kAllDofs);
  EXPECT_TRUE(f6.integrate_attitude);
  EXPECT_EQ(MakeProblemSpec(Structure::kFossen6, "all", {}).dofs, kAllDofs);
  EXPECT_EQ(MakeProblemSpec(Structure::kFossen6, "u,v,w,p,q,r", {}).dofs, kAllDofs);
  EXPECT_EQ(MakeProblemSpec(Structure::kCoupled3, "all", {}).dofs, kUvrDofs);
  EXPECT_EQ(MakeProblemSpec(Structure::kCoupled3, "r,v,u", {}).dofs, kUvrDofs);

  const ProblemSpec dec = MakeProblemSpec(Structure::kDecoupled, "", {});
  EXPECT_EQ(dec.dofs, kUvrDofs);
  EXPECT_FALSE(dec.integrate_attitude);
  const ProblemSpec uw = MakeProblemSpec(Structure::kDecoupled, "u,w", {});
  EXPECT_EQ(uw.dofs, (Dofs{true, false, true, false, false, false}));
  EXPECT_FALSE(uw.integrate_attitude);
  // Roll or pitch rates: the restoring moment needs the attitude integrated.
  EXPECT_TRUE(MakeProblemSpec(Structure::kDecoupled, "p", {}).integrate_attitude);
  EXPECT_TRUE(MakeProblemSpec(Structure::kDecoupled, "u,q", {}).integrate_attitude);
  EXPECT_FALSE(MakeProblemSpec(Structure::kDecoupled, "r", {}).integrate_attitude);
  const ProblemSpec all = MakeProblemSpec(Structure::kDecoupled, "all", {});
  EXPECT_EQ(all.dofs, kAllDofs);
  EXPECT_TRUE(all.integrate_attitude);
}

TEST(ProblemSpec, Errors) {
  std::string m = InvalidArgumentOf([] { MakeProblemSpec(Structure::kCoupled3, "u,w", {}); });
  EXPECT_NE(m.find("coupled3"), std::string::npos) << m;
  EXPECT_NE(m.find("u,v,r"), std::string::npos) << m;
  EXPECT_THROW(MakeProblemSpec(Structure::kCoupled3, "u,v", {}), std::invalid_argument);
  m = InvalidArgumentOf([] { MakeProblemSpec(Structure::kFossen6, "u", {}); });
  EXPECT_NE(m.find("fossen6"), std::string::npos) << m;
  EXPECT_NE(m.find("all"), std::string::npos) << m;
  m = InvalidArgumentOf([] { MakeProblemSpec(Structure::kDecoupled, "u,x", {}); });
  EXPECT_NE(m.find("'x'"), std::string::npos) << m;
  EXPECT_NE(m.find("u v w p q r"), std::string::npos) << m;
  EXPECT_THROW(MakeProblemSpec(Structure::kDecoupled, "U", {}), std::invalid_argument);
  EXPECT_THROW(MakeProblemSpec(Structure::kDecoupled, "u,,v", {}), std::invalid_argument);
  EstimateOptions b;
  b.buoyancy = true;
  m = InvalidArgumentOf([&] { MakeProblemSpec(Structure::kCoupled3, "", b); });
  EXPECT_NE(m.find("fossen6"), std::string::npos) << m;
  EXPECT_THROW(MakeProblemSpec(Structure::kDecoupled, "u", b), std::invalid_argument);
  EstimateOptions cob;
  cob.cob = true;
  EXPECT_THROW(MakeProblemSpec(Structure::kDecoupled, "p", cob), std::invalid_argument);
  EXPECT_NO_THROW(MakeProblemSpec(Structure::kFossen6, "", b));
  EXPECT_NO_THROW(MakeProblemSpec(Structure::kFossen6, "", cob));
}

TEST(ProblemSpec, FreeFlags) {
  const ProblemSpec f6 = MakeProblemSpec(Structure::kFossen6, "", {});
  EXPECT_EQ(CountFree(f6, 0, 18), 18);
  EXPECT_EQ(CountFree(f6, 18, kNumTheta), 0);

  const ProblemSpec c3 = MakeProblemSpec(Structure::kCoupled3, "", {});
  EXPECT_EQ(CountFree(c3, 0, kNumTheta), 9);
  for (int i : {0, 1, 5, 6, 7, 11, 12, 13, 17}) EXPECT_TRUE(c3.free[i]) << i;

  const ProblemSpec w = MakeProblemSpec(Structure::kDecoupled, "w", {});
  EXPECT_EQ(CountFree(w, 0, kNumTheta), 3);
  EXPECT_TRUE(w.free[2] && w.free[8] && w.free[14]);

  // The thrust gain only where the restoring terms fix the force scale.
  EstimateOptions k;
  k.thrust_gain = true;
  const ProblemSpec fk = MakeProblemSpec(Structure::kFossen6, "", k);
  EXPECT_TRUE(fk.free[kThrustGain]);
  EXPECT_EQ(CountFree(fk, 0, kNumTheta), 19);
  std::string m = InvalidArgumentOf([&] { MakeProblemSpec(Structure::kCoupled3, "", k); });
  EXPECT_NE(m.find("thrust_gain"), std::string::npos) << m;
  EXPECT_NE(m.find("coupled3"), std::string::npos) << m;
  m = InvalidArgumentOf([&] { MakeProblemSpec(Structure::kDecoupled, "u", k); });
  EXPECT_NE(m.find("decoupled"), std::string::npos) << m;

  EstimateOptions kb = k;
  kb.buoyancy = true;
  const ProblemSpec fkb = MakeProblemSpec(Structure::kFossen6, "", kb);
  EXPECT_TRUE(fkb.free[kThrustGain] && fkb.free[kBuoyancy]);
  EXPECT_FALSE(fkb.free[kCobX]);
  EXPECT_EQ(CountFree(fkb, 0, kNumTheta), 20);
  EstimateOptions kc = k;
  kc.cob = true;
  const ProblemSpec fkc = MakeProblemSpec(Structure::kFossen6, "", kc);
  EXPECT_FALSE(fkc.free[kBuoyancy]);
  EXPECT_TRUE(fkc.free[kCobX] && fkc.free[kCobX + 1] && fkc.free[kCobX + 2]);
  EXPECT_EQ(CountFree(fkc, 0, kNumTheta), 22);
  EstimateOptions bc;
  bc.buoyancy = bc.cob = true;
  const ProblemSpec fbc = MakeProblemSpec(Structure::kFossen6, "", bc);
  EXPECT_FALSE(fbc.free[kThrustGain]);
  EXPECT_EQ(CountFree(fbc, 0, kNumTheta), 22);
  // All three: nothing fixes the scale.
  EstimateOptions all;
  all.thrust_gain = all.buoyancy = all.cob = true;
  EXPECT_THROW(MakeProblemSpec(Structure::kFossen6, "", all), std::invalid_argument);

  EstimateOptions b;
  b.buoyancy = true;
  const ProblemSpec fb = MakeProblemSpec(Structure::kFossen6, "", b);
  EXPECT_TRUE(fb.free[kBuoyancy]);
  EXPECT_FALSE(fb.free[kThrustGain]);
  EXPECT_FALSE(fb.free[kCobX]);
  EXPECT_EQ(CountFree(fb, 0, kNumTheta), 19);
}

// --- LoadModelPrior --------------------------------------------------------

TEST(ModelPrior, BlueRov2Heavy) {
  const std::string urdf = testing::ModelPath("bluerov2_heavy");
  const ModelPrior p = LoadModelPrior(urdf, kG, kRho);
  EXPECT_EQ(p.urdf, urdf);
  EXPECT_TRUE(p.has_hydro_block);
  EXPECT_TRUE(p.has_restoring_block);
  EXPECT_DOUBLE_EQ(p.theta[0], -27.08);   // xDotU
  EXPECT_DOUBLE_EQ(p.theta[1], -25.95);   // yDotV
  EXPECT_DOUBLE_EQ(p.theta[2], -29.9081); // zDotW
  EXPECT_DOUBLE_EQ(p.theta[5], -1.0);     // nDotR
  EXPECT_DOUBLE_EQ(p.theta[6], -1.17);    // xU
  EXPECT_DOUBLE_EQ(p.theta[8], -1.113);   // zW
  EXPECT_DOUBLE_EQ(p.theta[11], -0.5);    // nR
  EXPECT_DOUBLE_EQ(p.theta[12], -46.27);  // xUabsU
  EXPECT_DOUBLE_EQ(p.theta[14], -50.278); // zWabsW
  EXPECT_DOUBLE_EQ(p.theta[17], -1.0);    // nRabsR
  EXPECT_EQ(p.theta[kThrustGain], 1.0);
  EXPECT_NEAR(p.theta[kBuoyancy], kRho * kG * 0.0115, 1e-12);
  // <center_of_buoyancy>0 0 0.02</center_of_buoyancy> is FLU: 2 cm above, z_b < 0 in FRD.
  EXPECT_EQ(p.theta[kCobX], 0.0);
  EXPECT_EQ(p.theta[kCobX + 1], 0.0);
  EXPECT_NEAR(p.theta[kCobX + 2], -0.02, 1e-15);
  EXPECT_NEAR(p.rb.W, 11.5 * kG, 1e-12);
  EXPECT_EQ(p.rb.r_g, Eigen::Vector3d::Zero());
  EXPECT_TRUE(p.rb.diagonal);
  const double diag[6] = {11.5, 11.5, 11.5, 0.21, 0.245, 0.245};
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(p.rb.M_RB(i, i), diag[i], 1e-15) << i;
  EXPECT_EQ((p.rb.M_RB - Matrix6d(p.rb.M_RB.diagonal().asDiagonal())).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((p.rb.M_RB_sym - p.rb.M_RB).cwiseAbs().maxCoeff(), 0.0);

  // gravity and water density are the arguments, not constants.
  const ModelPrior q = LoadModelPrior(urdf, 9.8, 1025.0);
  EXPECT_NEAR(q.rb.W, 11.5 * 9.8, 1e-12);
  EXPECT_NEAR(q.theta[kBuoyancy], 1025.0 * 9.8 * 0.0115, 1e-12);
}

TEST(ModelPrior, Medusa) {
  const ModelPrior p = LoadModelPrior(testing::ModelPath("medusa"), kG, kRho);
  EXPECT_TRUE(p.has_hydro_block);
  EXPECT_TRUE(p.has_restoring_block);
  EXPECT_DOUBLE_EQ(p.theta[0], -25.0);
  EXPECT_DOUBLE_EQ(p.theta[1], -2.325);
  EXPECT_DOUBLE_EQ(p.theta[6], -0.2);
  EXPECT_DOUBLE_EQ(p.theta[7], -55.117);
  EXPECT_NEAR(p.theta[kBuoyancy], kRho * kG * 0.033388, 1e-12);
  EXPECT_NEAR(p.theta[kCobX + 2], -0.05, 1e-15);
  EXPECT_NEAR(p.rb.M_RB(0, 0), 30.0, 1e-15);
  EXPECT_NEAR(p.rb.M_RB(5, 5), 4.14, 1e-15);
  EXPECT_TRUE(p.rb.diagonal);
}

class PriorFileTest : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir("sysid_structure"); }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string WriteUrdf(const std::string& name, const std::string& inertial_origin, const std::string& blocks) {
    const std::string path = dir_ + "/" + name;
    std::ofstream(path) << "<?xml version=\"1.0\"?>\n<robot name=\"box\">\n  <link name=\"base_link\">\n"
                           "    <inertial><origin xyz=\""
                        << inertial_origin
                        << "\" rpy=\"0 0 0\"/><mass value=\"20\"/>\n"
                           "      <inertia ixx=\"1\" ixy=\"0.1\" ixz=\"0.05\" iyy=\"2\" iyz=\"-0.02\" izz=\"3\"/>"
                           "</inertial>\n"
                           "    <collision><geometry><box size=\"0.5 0.4 0.3\"/></geometry></collision>\n"
                           "  </link>\n"
                        << blocks << "</robot>\n";
    return path;
  }
  std::string dir_;
};

TEST_F(PriorFileTest, OffsetCogAndNoBlocks) {
  // CoG (0.01, 0.02, -0.05) FLU = (0.01, -0.02, 0.05) FRD; the products of
  // inertia flip sign where exactly one of the two axes flips (xy, xz).
  const std::string urdf = WriteUrdf("offset.urdf", "0.01 0.02 -0.05", "");
  const ModelPrior p = LoadModelPrior(urdf, kG, kRho);
  EXPECT_FALSE(p.has_hydro_block);
  EXPECT_FALSE(p.has_restoring_block);
  for (int i = 0; i < 18; ++i) EXPECT_EQ(p.theta[i], 0.0) << i;
  EXPECT_EQ(p.theta[kThrustGain], 1.0);
  EXPECT_NEAR(p.rb.W, 20.0 * kG, 1e-12);
  EXPECT_EQ(p.theta[kBuoyancy], p.rb.W);  // no restoring block: neutral
  const Eigen::Vector3d r_g(0.01, -0.02, 0.05);
  EXPECT_LT((p.rb.r_g - r_g).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(p.theta[kCobX + i], p.rb.r_g[i]) << i;  // r_b = r_g
  Eigen::Matrix3d I_frd;
  I_frd << 1.0, -0.1, -0.05,
           -0.1, 2.0, -0.02,
           -0.05, -0.02, 3.0;
  const Matrix6d expected = math::RigidBodyMass(20.0, r_g, I_frd);
  EXPECT_LT((p.rb.M_RB - expected).cwiseAbs().maxCoeff(), 1e-14) << p.rb.M_RB;
  EXPECT_FALSE(p.rb.diagonal);
  EXPECT_LT((p.rb.M_RB_sym - 0.5 * (expected + expected.transpose())).cwiseAbs().maxCoeff(), 1e-14);
  // Spot values by hand: M_RB(0,4) = -m (-z_g) ... = m z_g, M_RB(1,5) = m x_g.
  EXPECT_NEAR(p.rb.M_RB(0, 4), 20.0 * 0.05, 1e-14);
  EXPECT_NEAR(p.rb.M_RB(1, 5), 20.0 * 0.01, 1e-14);
}

TEST_F(PriorFileTest, PartialBlocksAndDisplacedMass) {
  const std::string blocks =
      "  <gazebo><plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">\n"
      "    <link_name>base_link</link_name><xDotU>-7.5</xDotU><nR>-0.75</nR><yVabsV>-12</yVabsV>\n"
      "  </plugin></gazebo>\n"
      "  <gazebo><plugin filename=\"fathom-restoring\" name=\"fathom::Restoring\">\n"
      "    <displaced_mass>21</displaced_mass><center_of_buoyancy>0.01 -0.02 0.1</center_of_buoyancy>\n"
      "  </plugin></gazebo>\n";
  const ModelPrior p = LoadModelPrior(WriteUrdf("partial.urdf", "0 0 0", blocks), kG, kRho);
  EXPECT_TRUE(p.has_hydro_block);
  EXPECT_TRUE(p.has_restoring_block);
  for (int i = 0; i < 18; ++i) {
    const double e = i == 0 ? -7.5 : i == 11 ? -0.75 : i == 13 ? -12.0 : 0.0;
    EXPECT_EQ(p.theta[i], e) << i;
  }
  EXPECT_NEAR(p.theta[kBuoyancy], kG * 21.0, 1e-12);
  EXPECT_NEAR(p.theta[kCobX], 0.01, 1e-15);
  EXPECT_NEAR(p.theta[kCobX + 1], 0.02, 1e-15);
  EXPECT_NEAR(p.theta[kCobX + 2], -0.1, 1e-15);
}

TEST_F(PriorFileTest, BadNumbersAreInputErrors) {
  const std::string hydro = WriteUrdf(
      "bad_hydro.urdf", "0 0 0",
      "  <gazebo><plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">\n"
      "    <link_name>base_link</link_name><xDotU>abc</xDotU>\n  </plugin></gazebo>\n");
  std::string m = InputErrorOf([&] { LoadModelPrior(hydro, kG, kRho); });
  EXPECT_NE(m.find(hydro), std::string::npos) << m;
  EXPECT_NE(m.find("xDotU"), std::string::npos) << m;
  const std::string cob = WriteUrdf("bad_cob.urdf", "0 0 0",
                                    "  <gazebo><plugin filename=\"fathom-restoring\" name=\"fathom::Restoring\">\n"
                                    "    <volume>0.02</volume><center_of_buoyancy>0 0</center_of_buoyancy>\n"
                                    "  </plugin></gazebo>\n");
  m = InputErrorOf([&] { LoadModelPrior(cob, kG, kRho); });
  EXPECT_NE(m.find(cob), std::string::npos) << m;
  EXPECT_NE(m.find("center_of_buoyancy"), std::string::npos) << m;
  m = InputErrorOf([&] { LoadModelPrior(dir_ + "/missing.urdf", kG, kRho); });
  EXPECT_NE(m.find("missing.urdf"), std::string::npos) << m;
  // Trailing garbage is not a number either, nor is a bad volume.
  const std::string tail = WriteUrdf(
      "tail_hydro.urdf", "0 0 0",
      "  <gazebo><plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">\n"
      "    <link_name>base_link</link_name><xDotU> -27.08abc </xDotU>\n  </plugin></gazebo>\n");
  m = InputErrorOf([&] { LoadModelPrior(tail, kG, kRho); });
  EXPECT_NE(m.find("xDotU"), std::string::npos) << m;
  const std::string vol = WriteUrdf("bad_volume.urdf", "0 0 0",
                                    "  <gazebo><plugin filename=\"fathom-restoring\" name=\"fathom::Restoring\">\n"
                                    "    <volume>lots</volume>\n  </plugin></gazebo>\n");
  m = InputErrorOf([&] { LoadModelPrior(vol, kG, kRho); });
  EXPECT_NE(m.find("<volume>"), std::string::npos) << m;
}

// --- dynamics.h against fossen.h ---------------------------------------------

// The BlueROV2 Heavy prior with the restoring and gain entries moved off their
// defaults, so that every term of the model is exercised.
Theta TestTheta(const ModelPrior& p) {
  Theta th = p.theta;
  th[kThrustGain] = 0.9;
  th[kBuoyancy] = 1.03 * p.rb.W;
  th[kCobX] = 0.004;
  th[kCobX + 1] = -0.003;
  th[kCobX + 2] = -0.02;
  return th;
}

const ModelPrior& BlueRovPrior() {
  static const ModelPrior p = LoadModelPrior(testing::ModelPath("bluerov2_heavy"), kG, kRho);
  return p;
}

// The BlueROV2 body with its CoG moved off the origin: full M_RB (LU path).
RigidBody OffsetBody() {
  const RigidBody& base = BlueRovPrior().rb;
  RigidBody rb = base;
  const double m = base.M_RB(0, 0);
  rb.r_g = Eigen::Vector3d(0.01, -0.02, 0.05);
  rb.M_RB = math::RigidBodyMass(m, rb.r_g, base.M_RB.bottomRightCorner<3, 3>());
  rb.M_RB_sym = rb.M_RB;
  rb.diagonal = false;
  return rb;
}

math::FossenModel Reference(const RigidBody& rb, const Theta& th) {
  math::FossenModel m;
  m.M_RB = rb.M_RB;
  Vector6d dots, lin, quad;
  for (int i = 0; i < 6; ++i) {
    dots[i] = th[HydroIndex(0, i)];
    lin[i] = th[HydroIndex(1, i)];
    quad[i] = th[HydroIndex(2, i)];
  }
  m.M_A = math::DiagonalAddedMass(dots);
  m.D_lin = Matrix6d(lin.asDiagonal());
  m.D_quad = math::DiagonalQuadratic(quad);
  m.W = rb.W;
  m.B = th[kBuoyancy];
  m.r_g = rb.r_g;
  m.r_b = Eigen::Vector3d(th[kCobX], th[kCobX + 1], th[kCobX + 2]);
  return m;
}

struct Sample {
  Vector6d nu, tau;
  double roll, pitch;
};

Sample RandomSample(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Sample s;
  for (int i = 0; i < 6; ++i) s.nu[i] = u(*rng);  // |u| <= 1 m/s, |p| <= 1 rad/s
  for (int i = 0; i < 3; ++i) s.tau[i] = 50.0 * u(*rng);
  for (int i = 3; i < 6; ++i) s.tau[i] = 10.0 * u(*rng);
  s.roll = 0.5 * u(*rng);
  s.pitch = 0.5 * u(*rng);
  return s;
}

Vector6d Eta(double roll, double pitch) {
  Vector6d eta = Vector6d::Zero();
  eta[3] = roll;
  eta[4] = pitch;
  return eta;
}

Vector6d SysidAcceleration(Structure s, const RigidBody& rb, const Theta& th, const Sample& x) {
  return SolveAcceleration<double>(s, rb, th.data(),
                                   ModelRhs<double>(s, rb, th.data(), x.nu, x.roll, x.pitch, x.tau.data()));
}

void ExpectFossen6MatchesFossenH(const RigidBody& rb) {
  const Theta th = TestTheta(BlueRovPrior());
  const math::FossenModel model = Reference(rb, th);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 25; ++trial) {
    const Sample x = RandomSample(&rng);
    const Vector6d a = SysidAcceleration(Structure::kFossen6, rb, th, x);
    const Vector6d ref =
        math::Acceleration(model, Eta(x.roll, x.pitch), x.nu, Vector6d::Zero(), th[kThrustGain] * x.tau);
    EXPECT_LE((a - ref).norm(), 1e-10 * ref.norm()) << "trial " << trial << "\n" << a.transpose() << "\n"
                                                    << ref.transpose();
    // M a = rhs with the structure's own mass product.
    const Vector6d rhs = ModelRhs<double>(Structure::kFossen6, rb, th.data(), x.nu, x.roll, x.pitch, x.tau.data());
    EXPECT_LE((MassTimes<double>(Structure::kFossen6, rb, th.data(), a) - rhs).norm(), 1e-11 * rhs.norm());
  }
}

TEST(Dynamics, Fossen6MatchesFossenHDiagonalBody) {
  ASSERT_TRUE(BlueRovPrior().rb.diagonal);
  ExpectFossen6MatchesFossenH(BlueRovPrior().rb);
}

TEST(Dynamics, Fossen6MatchesFossenHOffsetCog) { ExpectFossen6MatchesFossenH(OffsetBody()); }

void ExpectCoupled3MatchesBlock(const RigidBody& rb) {
  Theta th = TestTheta(BlueRovPrior());
  th[kBuoyancy] = rb.W;  // neutral: the planar rows of g vanish when level
  const math::FossenModel model = Reference(rb, th);
  const Matrix6d M = model.M_RB + model.M_A;
  const int keep[3] = {0, 1, 5};
  Eigen::Matrix3d M3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M3(i, j) = M(keep[i], keep[j]);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 25; ++trial) {
    Sample x = RandomSample(&rng);
    x.nu[2] = x.nu[3] = x.nu[4] = 0.0;
    x.roll = x.pitch = 0.0;
    const Vector6d rhs =
        math::EquationOfMotionRhs(model, Eta(0, 0), x.nu, Vector6d::Zero(), th[kThrustGain] * x.tau);
    const Eigen::Vector3d a3 = M3.lu().solve(Eigen::Vector3d(rhs[0], rhs[1], rhs[5]));
    const Vector6d a = SysidAcceleration(Structure::kCoupled3, rb, th, x);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(a[keep[i]], a3[i], 1e-10 * a3.norm()) << "trial " << trial << " row " << keep[i];
    EXPECT_EQ(a[2], 0.0);
    EXPECT_EQ(a[3], 0.0);
    EXPECT_EQ(a[4], 0.0);
    // The Coriolis coupling is there (the answer is not the decoupled one).
    const Vector6d dec = SysidAcceleration(Structure::kDecoupled, rb, th, x);
    EXPECT_GT((Eigen::Vector3d(dec[0], dec[1], dec[5]) - a3).norm(), 1e-3 * a3.norm()) << trial;
  }
}

TEST(Dynamics, Coupled3MatchesTheBlockOfFossenHDiagonalBody) { ExpectCoupled3MatchesBlock(BlueRovPrior().rb); }

TEST(Dynamics, Coupled3MatchesTheBlockOfFossenHOffsetCog) { ExpectCoupled3MatchesBlock(OffsetBody()); }

void ExpectDecoupledPerDof(const RigidBody& rb) {
  const Theta th = TestTheta(BlueRovPrior());
  const Eigen::Vector3d r_b(th[kCobX], th[kCobX + 1], th[kCobX + 2]);
  std::mt19937 rng(13);
  for (int trial = 0; trial < 25; ++trial) {
    const Sample x = RandomSample(&rng);
    const Vector6d g = math::Restoring(rb.W, th[kBuoyancy], rb.r_g, r_b, x.roll, x.pitch);
    const Vector6d a = SysidAcceleration(Structure::kDecoupled, rb, th, x);
    for (int i = 0; i < 6; ++i) {
      const double n = x.nu[i];
      const double expected = (th[kThrustGain] * x.tau[i] + th[HydroIndex(1, i)] * n +
                               th[HydroIndex(2, i)] * n * std::abs(n) - g[i]) /
                              (rb.M_RB(i, i) - th[HydroIndex(0, i)]);
      EXPECT_NEAR(a[i], expected, 1e-10 * std::max(1.0, std::abs(expected))) << "trial " << trial << " dof " << i;
    }
  }
}

TEST(Dynamics, DecoupledIsPerDofDiagonalBody) { ExpectDecoupledPerDof(BlueRovPrior().rb); }

TEST(Dynamics, DecoupledIsPerDofOffsetCog) { ExpectDecoupledPerDof(OffsetBody()); }

// --- ceres::Jet ----------------------------------------------------------------

constexpr int kJetN = kNumTheta + 8;  // theta, nu, roll, pitch
using J = ceres::Jet<double, kJetN>;

// f(theta, nu, roll, pitch): [ModelRhs; SolveAcceleration(ModelRhs)].
template <typename T>
Eigen::Matrix<T, 12, 1> RhsAndAcceleration(Structure s, const RigidBody& rb, const T* z, const double* tau) {
  const T* theta = z;
  Vec6<T> nu;
  for (int i = 0; i < 6; ++i) nu[i] = z[kNumTheta + i];
  const Vec6<T> rhs = ModelRhs<T>(s, rb, theta, nu, z[kNumTheta + 6], z[kNumTheta + 7], tau);
  const Vec6<T> a = SolveAcceleration<T>(s, rb, theta, rhs);
  Eigen::Matrix<T, 12, 1> out;
  out << rhs, a;
  return out;
}

void ExpectJetMatchesFiniteDifferences(Structure s, const RigidBody& rb) {
  const Theta th = TestTheta(BlueRovPrior());
  std::mt19937 rng(17);
  for (int trial = 0; trial < 4; ++trial) {
    Sample x = RandomSample(&rng);
    if (s == Structure::kCoupled3) {
      x.nu[2] = x.nu[3] = x.nu[4] = 0.0;
      x.roll = x.pitch = 0.0;
    }
    double z[kJetN];
    for (int i = 0; i < kNumTheta; ++i) z[i] = th[i];
    for (int i = 0; i < 6; ++i) z[kNumTheta + i] = x.nu[i];
    z[kNumTheta + 6] = x.roll;
    z[kNumTheta + 7] = x.pitch;
    J zj[kJetN];
    for (int i = 0; i < kJetN; ++i) zj[i] = J(z[i], i);
    const Eigen::Matrix<J, 12, 1> fj = RhsAndAcceleration<J>(s, rb, zj, x.tau.data());
    const Eigen::Matrix<double, 12, 1> f = RhsAndAcceleration<double>(s, rb, z, x.tau.data());
    for (int r = 0; r < 12; ++r)
      EXPECT_NEAR(fj[r].a, f[r], 1e-14 * std::max(1.0, std::abs(f[r]))) << StructureName(s) << " row " << r;
    double nonzero = 0.0;
    for (int c = 0; c < kJetN; ++c) {
      const double h = 1e-5 * std::max(1.0, std::abs(z[c]));
      double zp[kJetN], zm[kJetN];
      std::copy(z, z + kJetN, zp);
      std::copy(z, z + kJetN, zm);
      zp[c] += h;
      zm[c] -= h;
      const Eigen::Matrix<double, 12, 1> fd = (RhsAndAcceleration<double>(s, rb, zp, x.tau.data()) -
                                               RhsAndAcceleration<double>(s, rb, zm, x.tau.data())) /
                                              (2.0 * h);
      for (int r = 0; r < 12; ++r) {
        const double ad = fj[r].v[c];
        nonzero += ad != 0.0;
        // Coupled3 computes only the planar rows u, v, r: the w, p, q rows
        // of its rhs are 0, and so are their derivatives.
        if (s == Structure::kCoupled3 && r >= 2 && r <= 4) {
          EXPECT_EQ(f[r], 0.0);
          EXPECT_EQ(ad, 0.0);
        }
        EXPECT_NEAR(ad, fd[r], 1e-6 * std::max(std::abs(ad), 1e-2))
            << StructureName(s) << " trial " << trial << " d row " << r << " / d z" << c;
      }
    }
    EXPECT_GT(nonzero, 30) << "the Jet carries derivatives";
  }
}

TEST(Dynamics, JetMatchesDoubleAndFiniteDifferencesFossen6) {
  ExpectJetMatchesFiniteDifferences(Structure::kFossen6, BlueRovPrior().rb);
  ExpectJetMatchesFiniteDifferences(Structure::kFossen6, OffsetBody());
}

TEST(Dynamics, JetMatchesDoubleAndFiniteDifferencesCoupled3) {
  ExpectJetMatchesFiniteDifferences(Structure::kCoupled3, BlueRovPrior().rb);
  ExpectJetMatchesFiniteDifferences(Structure::kCoupled3, OffsetBody());
}

TEST(Dynamics, JetMatchesDoubleAndFiniteDifferencesDecoupled) {
  ExpectJetMatchesFiniteDifferences(Structure::kDecoupled, OffsetBody());
}

// --- Rk4Step ---------------------------------------------------------------------

using State = Eigen::Matrix<double, 8, 1>;
using Deriv = std::function<State(double, const State&)>;

// Classic RK4 of x' = f(t, x) over one step h from t = 0.
State Rk4(const Deriv& f, const State& x, double h) {
  const State k1 = f(0.0, x), k2 = f(0.5 * h, x + 0.5 * h * k1), k3 = f(0.5 * h, x + 0.5 * h * k2),
              k4 = f(h, x + h * k3);
  return x + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
}

// The wrench going linearly from tau_a (t = 0) to tau_b (t = h).
Vector6d Ramp(const Vector6d& tau_a, const Vector6d& tau_b, double t, double h) {
  return tau_a + (t / h) * (tau_b - tau_a);
}

// [nu_dot; roll_dot; pitch_dot] of fossen.h: math::Acceleration and the first
// two rows of Tzyx.
State FossenDerivative(const math::FossenModel& model, const Vector6d& tau, const State& x) {
  const Vector6d nu = x.head<6>();
  State d;
  d.head<6>() = math::Acceleration(model, Eta(x[6], x[7]), nu, Vector6d::Zero(), tau);
  const Eigen::Vector3d rates = math::Tzyx(x[6], x[7]) * nu.tail<3>();
  d[6] = rates[0];
  d[7] = rates[1];
  return d;
}

// Rk4Step from x0 with the wrench tau_a -> tau_b.
State SysidStep(Structure s, const RigidBody& rb, const Theta& th, const Vector6d& tau_a, const Vector6d& tau_b,
                const bool* modelled, double h, const State& x0) {
  double x[8];
  for (int i = 0; i < 8; ++i) x[i] = x0[i];
  Rk4Step<double>(s, rb, th.data(), tau_a.data(), tau_b.data(), modelled, h, x);
  State out;
  for (int i = 0; i < 8; ++i) out[i] = x[i];
  return out;
}

void ExpectRk4Fossen6(const RigidBody& rb) {
  const Theta th = TestTheta(BlueRovPrior());
  const math::FossenModel model = Reference(rb, th);
  const bool modelled[8] = {true, true, true, true, true, true, true, true};
  const double h = 1e-3, k = th[kThrustGain];
  std::mt19937 rng(19);
  for (int trial = 0; trial < 10; ++trial) {
    const Sample s = RandomSample(&rng);
    const Vector6d tau_b = RandomSample(&rng).tau;
    State x0;
    x0 << s.nu, s.roll, s.pitch;
    // Zero-order hold (tau_a == tau_b).
    const State ref_zoh = Rk4([&](double, const State& x) { return FossenDerivative(model, k * s.tau, x); }, x0, h);
    const State zoh = SysidStep(Structure::kFossen6, rb, th, s.tau, s.tau, modelled, h, x0);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(zoh[i], ref_zoh[i], 1e-12) << "zoh trial " << trial << " state " << i;
    // The step moved the state by far more than the tolerance, and RK4
    // differs from one Euler step by more than it.
    EXPECT_GT((ref_zoh - x0).norm(), 1e-5);
    const State euler = x0 + h * FossenDerivative(model, k * s.tau, x0);
    EXPECT_GT((euler - ref_zoh).cwiseAbs().maxCoeff(), 1e-9);
    // A linear ramp of the wrench over the step.
    const State ref = Rk4(
        [&](double t, const State& x) { return FossenDerivative(model, k * Ramp(s.tau, tau_b, t, h), x); }, x0, h);
    const State ramp = SysidStep(Structure::kFossen6, rb, th, s.tau, tau_b, modelled, h, x0);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(ramp[i], ref[i], 1e-12) << "ramp trial " << trial << " state " << i;
    EXPECT_GT((ref - ref_zoh).cwiseAbs().maxCoeff(), 1e-9);  // the ramp matters
  }
}

TEST(Dynamics, Rk4StepMatchesIndependentRk4Fossen6) {
  ExpectRk4Fossen6(BlueRovPrior().rb);
  ExpectRk4Fossen6(OffsetBody());
}

TEST(Dynamics, Rk4StepCoupled3HoldsTheOtherStates) {
  const RigidBody rb = OffsetBody();
  Theta th = TestTheta(BlueRovPrior());
  th[kBuoyancy] = rb.W;
  const math::FossenModel model = Reference(rb, th);
  const Matrix6d M = model.M_RB + model.M_A;
  const int keep[3] = {0, 1, 5};
  Eigen::Matrix3d M3;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) M3(i, j) = M(keep[i], keep[j]);
  const bool modelled[8] = {true, true, false, false, false, true, false, false};
  const double h = 1e-3;
  std::mt19937 rng(23);
  for (int trial = 0; trial < 10; ++trial) {
    Sample s = RandomSample(&rng);
    s.nu[2] = s.nu[3] = s.nu[4] = 0.0;
    const Vector6d tau_b = RandomSample(&rng).tau;
    auto f = [&](double t, const State& x) {
      const Vector6d tau = th[kThrustGain] * Ramp(s.tau, tau_b, t, h);
      const Vector6d rhs = math::EquationOfMotionRhs(model, Eta(0, 0), x.head<6>(), Vector6d::Zero(), tau);
      const Eigen::Vector3d a3 = M3.lu().solve(Eigen::Vector3d(rhs[0], rhs[1], rhs[5]));
      State d = State::Zero();
      d[0] = a3[0];
      d[1] = a3[1];
      d[5] = a3[2];
      return d;
    };
    State x0;
    x0 << s.nu, 0.0, 0.0;
    const State ref = Rk4(f, x0, h);
    const State x = SysidStep(Structure::kCoupled3, rb, th, s.tau, tau_b, modelled, h, x0);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(x[i], ref[i], 1e-12) << "trial " << trial << " state " << i;
    for (int i : {2, 3, 4, 6, 7}) EXPECT_EQ(x[i], x0[i]) << i;
  }
}

TEST(Dynamics, Rk4StepDecoupledHeldEntries) {
  // u and p modelled, roll and pitch integrated, v w q r held at their
  // (nonzero) logged values: they still enter the Euler-angle rates.
  const RigidBody& rb = BlueRovPrior().rb;
  const Theta th = TestTheta(BlueRovPrior());
  const Eigen::Vector3d r_b(th[kCobX], th[kCobX + 1], th[kCobX + 2]);
  const bool modelled[8] = {true, false, false, true, false, false, true, true};
  const double h = 1e-3;
  std::mt19937 rng(29);
  for (int trial = 0; trial < 10; ++trial) {
    const Sample s = RandomSample(&rng);
    const Vector6d tau_b = RandomSample(&rng).tau;
    auto f = [&](double t, const State& x) {
      const Vector6d tau = Ramp(s.tau, tau_b, t, h);
      const Vector6d g = math::Restoring(rb.W, th[kBuoyancy], rb.r_g, r_b, x[6], x[7]);
      State d = State::Zero();
      for (int i : {0, 3})
        d[i] = (th[kThrustGain] * tau[i] + th[HydroIndex(1, i)] * x[i] +
                th[HydroIndex(2, i)] * x[i] * std::abs(x[i]) - g[i]) /
               (rb.M_RB(i, i) - th[HydroIndex(0, i)]);
      const Eigen::Vector3d rates = math::Tzyx(x[6], x[7]) * x.segment<3>(3);
      d[6] = rates[0];
      d[7] = rates[1];
      return d;
    };
    State x0;
    x0 << s.nu, s.roll, s.pitch;
    const State ref = Rk4(f, x0, h);
    const State x = SysidStep(Structure::kDecoupled, rb, th, s.tau, tau_b, modelled, h, x0);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(x[i], ref[i], 1e-12) << "trial " << trial << " state " << i;
    for (int i : {1, 2, 4, 5}) EXPECT_EQ(x[i], x0[i]) << i;
  }
}

TEST(Dynamics, StateDerivativeZeroesHeldAttitudeRates) {
  // Held roll and pitch have rate 0 (xdot is written, whatever it held).
  const RigidBody& rb = BlueRovPrior().rb;
  const Theta th = TestTheta(BlueRovPrior());
  const double x[8] = {0.5, -0.2, 0.1, 0.3, -0.4, 0.2, 0.25, -0.15};
  const double tau[6] = {10, -5, 3, 1, -2, 0.5};
  for (Structure s : {Structure::kDecoupled, Structure::kCoupled3, Structure::kFossen6}) {
    const bool modelled[8] = {true, true, false, false, false, true, false, false};
    double xdot[8];
    std::fill(xdot, xdot + 8, std::nan(""));
    StateDerivative<double>(s, rb, th.data(), x, tau, modelled, xdot);
    for (int i : {2, 3, 4, 6, 7}) EXPECT_EQ(xdot[i], 0.0) << StructureName(s) << " " << i;
    for (int i : {0, 1, 5}) EXPECT_TRUE(std::isfinite(xdot[i]) && xdot[i] != 0.0) << StructureName(s) << " " << i;
  }
}

TEST(Dynamics, Rk4StepDecoupledSurgeWithHeldAttitude) {
  // Only u modelled; roll and pitch held at nonzero values, W != B: the
  // surge restoring force (W - B) sin(pitch) uses the held pitch at every stage.
  const RigidBody& rb = BlueRovPrior().rb;
  const Theta th = TestTheta(BlueRovPrior());
  const Eigen::Vector3d r_b(th[kCobX], th[kCobX + 1], th[kCobX + 2]);
  const bool modelled[8] = {true, false, false, false, false, false, false, false};
  const double h = 1e-3;
  std::mt19937 rng(31);
  for (int trial = 0; trial < 10; ++trial) {
    const Sample s = RandomSample(&rng);
    const Vector6d tau_b = RandomSample(&rng).tau;
    const double g_u = math::Restoring(rb.W, th[kBuoyancy], rb.r_g, r_b, s.roll, s.pitch)[0];
    ASSERT_GT(std::abs(g_u), 1e-3);
    auto f = [&](double t, const State& x) {
      State d = State::Zero();
      d[0] = (th[kThrustGain] * Ramp(s.tau, tau_b, t, h)[0] + th[6] * x[0] + th[12] * x[0] * std::abs(x[0]) - g_u) /
             (rb.M_RB(0, 0) - th[0]);
      return d;
    };
    State x0;
    x0 << s.nu, s.roll, s.pitch;
    const State ref = Rk4(f, x0, h);
    const State x = SysidStep(Structure::kDecoupled, rb, th, s.tau, tau_b, modelled, h, x0);
    for (int i = 0; i < 8; ++i) EXPECT_NEAR(x[i], ref[i], 1e-12) << "trial " << trial << " state " << i;
    for (int i = 1; i < 8; ++i) EXPECT_EQ(x[i], x0[i]) << i;
  }
}

}  // namespace
}  // namespace fathom::sysid
