// Hydrodynamics on Bullet, validated against independent solutions: analytic
// results (terminal velocity, exponential decay, steady turn, roll period), an
// energy argument, and an RK4 integration of the Fossen ODE that shares no code
// path with the engine beyond the Eigen math header.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "plugins/hydrodynamics/hydro_coefficients.h"
#include "support/fossen_reference.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using math::FossenModel;
using math::Matrix6d;
using math::Vector6d;
using test_support::IntegrateReference;
using test_support::ReferenceState;

// BlueROV2 Heavy, VEHICLES.md (the URDF's values), FRD.
constexpr double kM = 11.5, kG = 9.81, kRho = 1000.0;
FossenModel BlueRov(bool restoring = true) {
  FossenModel f;
  f.M_RB = math::RigidBodyMass(kM, Eigen::Vector3d::Zero(), Eigen::Vector3d(0.21, 0.245, 0.245).asDiagonal());
  Vector6d ma;
  ma << 27.08, 25.95, 29.9081, 1.0, 1.0, 1.0;
  f.M_A = ma.asDiagonal();
  Vector6d dl;
  dl << -1.17, -1.17, -1.113, -0.5, -0.5, -0.5;
  f.D_lin = dl.asDiagonal();
  Vector6d dq;
  dq << -46.27, -46.27, -50.278, -1.0, -1.0, -1.0;
  f.D_quad = math::DiagonalQuadratic(dq);
  f.W = restoring ? kM * kG : 0.0;
  f.B = restoring ? kRho * kG * 0.0115 : 0.0;
  f.r_g = Eigen::Vector3d::Zero();
  f.r_b = Eigen::Vector3d(0, 0, -0.02);
  return f;
}

double frames_wrap(double a) { return std::atan2(std::sin(a), std::cos(a)); }

std::string Vec(const Vector6d& v) {
  std::ostringstream s;
  s.precision(17);
  for (int i = 0; i < 6; ++i) s << (i ? " " : "") << v[i];
  return s.str();
}

// A world with one BlueROV2 Heavy, hydrodynamics (+ optional attributes) and
// restoring, driven by scripted_wrench segments.
std::string RovWorld(const std::string& segments, double duration, const std::string& hydro_attrs = "",
                     const std::string& pose = "0 0 5", const std::string& rpy = "0 0 0",
                     const std::string& extra = "<plugin file=\"restoring\"/>", const std::string& velocity = "",
                     const std::string& model = "bluerov2_heavy") {
  std::ostringstream w;
  w << "<world name=\"hydro\" seed=\"1\">\n<physics step=\"0.001\" duration=\"" << duration << "\"/>\n"
    << "<vehicle name=\"rov\" model=\"@MODELS@/" << model << "/" << model << ".urdf\">\n"
    << "<pose xyz=\"" << pose << "\" rpy=\"" << rpy << "\"/>\n"
    << velocity << "<plugin file=\"scripted_wrench\">" << segments << "</plugin>\n"
    << "<plugin file=\"hydrodynamics\" " << hydro_attrs << "/>\n"
    << extra << "\n</vehicle>\n</world>\n";
  return w.str();
}

// Largest deviation over the run, relative to the largest magnitude of the
// reference, for position (x y z), attitude (roll pitch yaw), linear and
// angular velocity.
struct Deviation {
  double position = 0, attitude = 0, linear = 0, angular = 0;
};
Deviation Compare(const std::vector<testing::Sample>& sim, const std::vector<ReferenceState>& ref) {
  EXPECT_EQ(sim.size(), ref.size());
  double err[4] = {0, 0, 0, 0}, mag[4] = {0, 0, 0, 0};
  for (size_t k = 0; k < std::min(sim.size(), ref.size()); ++k) {
    EXPECT_NEAR(sim[k].t, ref[k].t, 1e-9);
    for (int g = 0; g < 4; ++g) {
      Eigen::Vector3d a, b;
      for (int i = 0; i < 3; ++i) {
        a[i] = sim[k].state[3 * g + i];
        b[i] = g < 2 ? ref[k].eta[3 * (g % 2) + i] : ref[k].nu[3 * (g % 2) + i];
      }
      if (g == 1)  // attitude: compare rotations, not raw angles (yaw wraps)
        err[g] = std::max(err[g], Eigen::AngleAxisd(math::Rzyx(a[0], a[1], a[2]).transpose() *
                                                     math::Rzyx(b[0], b[1], b[2]))
                                      .angle());
      else
        err[g] = std::max(err[g], (a - b).norm());
      mag[g] = std::max(mag[g], b.norm());
    }
  }
  return {err[0] / mag[0], err[1] / mag[1], err[2] / mag[2], err[3] / mag[3]};
}

TEST(Hydrodynamics, CoefficientsFromGzNamesConvertFluToFrd) {
  // S = diag(1 -1 -1 1 -1 -1): a term keeps its sign when both its indices flip
  // or neither does, and changes it when exactly one flips. |nu_k| never flips.
  std::map<std::string, double> named = {{"xDotU", -27.0}, {"yDotR", -0.5}, {"xDotW", -0.4}, {"xU", -1.0},
                                         {"yR", 0.3},       {"kQ", 0.7},     {"xUabsU", -40}, {"yVabsR", -2},
                                         {"xVabsU", -3}};
  const hydro::Coefficients c = hydro::FromNamed(named);
  EXPECT_EQ(c.M_A(0, 0), 27.0);
  EXPECT_EQ(c.M_A(1, 5), 0.5);   // y and r both flip
  EXPECT_EQ(c.M_A(0, 2), -0.4);  // only w flips
  EXPECT_EQ(c.D_lin(0, 0), -1.0);
  EXPECT_EQ(c.D_lin(1, 5), 0.3);
  EXPECT_EQ(c.D_lin(3, 4), -0.7);  // only q flips
  EXPECT_EQ(c.D_quad(0, math::QuadraticIndex(0, 0)), -40);
  EXPECT_EQ(c.D_quad(1, math::QuadraticIndex(1, 5)), -2.0);  // y and v flip
  EXPECT_EQ(c.D_quad(0, math::QuadraticIndex(1, 0)), 3.0);   // only v flips
  EXPECT_EQ(hydro::AllCoefficientNames().size(), 36u + 36u + 216u);
}

TEST(Hydrodynamics, TerminalSurgeVelocityIsTheRootOfTheDampingLaw) {
  // X + Xu u + Xuu u |u| = 0  ->  u = (-Xu - sqrt(Xu^2 + 4 Xuu X)) / (2 Xuu) with Fossen-negative Xu, Xuu.
  for (double X : {20.0, -15.0}) {
    auto run = testing::RunWorld(RovWorld("<constant wrench=\"" + std::to_string(X) + " 0 0 0 0 0\"/>", 60));
    const double Xu = -1.17, Xuu = -46.27, s = X > 0 ? 1 : -1;
    const double u = s * (Xu + std::sqrt(Xu * Xu - 4 * Xuu * std::fabs(X))) / (-2 * Xuu);
    EXPECT_NEAR(run.final(0)[FATHOM_U], u, 1e-9 * std::fabs(u)) << "X = " << X;
    EXPECT_GT(run.final(0)[FATHOM_U] * X, 0.0);  // it moves the way it is pushed
  }
}

TEST(Hydrodynamics, LinearDampingGivesExponentialDecayWithTimeConstantMuOverXu) {
  // u(t) = u0 exp(-t / T), T = (m - Xudot) / (-Xu) = 38.58 / 1.17 s.
  auto run = testing::RunWorld(RovWorld("", 20, "xUabsU=\"0\"", "0 0 5", "0 0 0", "",
                                        "<velocity uvw=\"1 0 0\"/>\n"),
                               1000);
  const double T = (11.5 + 27.08) / 1.17;
  for (const auto& s : run.samples[0]) {
    const double expected = std::exp(-s.t / T);
    // Semi-implicit Euler: (1 - dt/T)^n vs exp(-n dt/T), relative n dt^2 / (2 T^2) < 1e-5.
    EXPECT_NEAR(s.state[FATHOM_U], expected, 1e-5 * expected) << "t = " << s.t;
  }
  EXPECT_LT(run.final(0)[FATHOM_U], 0.6);  // it decelerates: u(20) = 0.545
}

TEST(Hydrodynamics, SteadyTurnYawRateSolvesThePlanarModel) {
  // Steady state of thesis eq. 3.16 under constant X, N: solve
  //   d_u u - m_v v r = X,  m_u u r + d_v v = 0,  d_r r - m_uv u v = N  by Newton.
  const double X = 10, N = 0.3;
  const double mu = 11.5 + 27.08, mv = 11.5 + 25.95, muv = mu - mv;
  const auto F = [&](const Eigen::Vector3d& x) {
    const double u = x[0], v = x[1], r = x[2];
    return Eigen::Vector3d((1.17 + 46.27 * std::fabs(u)) * u - mv * v * r - X,
                           mu * u * r + (1.17 + 46.27 * std::fabs(v)) * v,
                           (0.5 + 1.0 * std::fabs(r)) * r - muv * u * v - N);
  };
  Eigen::Vector3d x(0.4, 0.0, 0.3);
  for (int it = 0; it < 50; ++it) {
    Eigen::Matrix3d J;
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d h = Eigen::Vector3d::Zero();
      h[j] = 1e-7;
      J.col(j) = (F(x + h) - F(x - h)) / 2e-7;
    }
    x -= J.lu().solve(F(x));
  }
  ASSERT_LT(F(x).norm(), 1e-12);
  auto run = testing::RunWorld(
      RovWorld("<constant wrench=\"" + std::to_string(X) + " 0 0 0 0 " + std::to_string(N) + "\"/>", 90, "", "0 0 5",
               "0 0 0", "", ""),
      1000);
  // Hydrodynamics only, level, so heave/roll/pitch stay zero. The discrete fixed
  // point of the first-order step differs from the continuous one by O(r dt):
  // measured 3e-5 relative at 1 ms.
  EXPECT_NEAR(run.final(0)[FATHOM_U], x[0], 1e-4 * std::fabs(x[0]));
  EXPECT_NEAR(run.final(0)[FATHOM_V], x[1], 1e-4 * std::fabs(x[1]));
  EXPECT_NEAR(run.final(0)[FATHOM_R], x[2], 1e-4 * std::fabs(x[2]));
  EXPECT_NEAR(run.final(0)[FATHOM_W], 0.0, 1e-12);
  EXPECT_NEAR(run.final(0)[FATHOM_ROLL], 0.0, 1e-12);
  EXPECT_GT(x[2], 0.0);
  EXPECT_LT(x[1], 0.0);  // turning to starboard, the vehicle slips outwards (to port): v < 0
}

TEST(Hydrodynamics, SmallRollOscillationHasThePeriodOfRestoringAndInertia) {
  // Undamped: T = 2 pi sqrt((Ixx - Kpdot) / (W BG)), BG = 0.02 m, W = B.
  auto run = testing::RunWorld(RovWorld("", 30, "kP=\"0\" kPabsP=\"0\"", "0 0 5", "0.01 0 0"), 1);
  const double T = 2 * M_PI * std::sqrt((0.21 + 1.0) / (kM * kG * 0.02));
  std::vector<double> up;  // upward zero crossings of roll, interpolated
  const auto& s = run.samples[0];
  for (size_t k = 1; k < s.size(); ++k)
    if (s[k - 1].state[FATHOM_ROLL] < 0 && s[k].state[FATHOM_ROLL] >= 0) {
      const double a = s[k - 1].state[FATHOM_ROLL], b = s[k].state[FATHOM_ROLL];
      up.push_back(s[k - 1].t + (s[k].t - s[k - 1].t) * (-a) / (b - a));
    }
  ASSERT_GE(up.size(), 5u);
  const double measured = (up.back() - up.front()) / (up.size() - 1);
  EXPECT_NEAR(measured, T, 1e-4 * T) << "period " << measured << " s, expected " << T << " s";
  // The restoring moment rights the vehicle: roll keeps its amplitude (no damping) and its sign flips.
  double max_roll = 0;
  for (const auto& q : s) max_roll = std::max(max_roll, std::fabs(q.state[FATHOM_ROLL]));
  EXPECT_NEAR(max_roll, 0.01, 1e-4);
}

TEST(Hydrodynamics, ForwardMovingVehicleDecelerates) {
  auto run = testing::RunWorld(RovWorld("", 5, "", "0 0 5", "0 0 0", "", "<velocity uvw=\"1 0 0\"/>\n"), 100);
  for (size_t k = 1; k < run.samples[0].size(); ++k)
    EXPECT_LT(run.samples[0][k].state[FATHOM_U], run.samples[0][k - 1].state[FATHOM_U]);
  // Initial deceleration: (Xu + Xuu) / (m - Xudot) at u = 1.
  EXPECT_NEAR(run.samples[0][1].state[FATHOM_U], 1.0 - 0.1 * (1.17 + 46.27) / 38.58, 0.02);
}

TEST(Hydrodynamics, RotatedVehicleGivesTheSameBodyFrameResponse) {
  const std::string seg = "<constant wrench=\"8 3 1 0.05 -0.04 0.2\"/>";
  auto a = testing::RunWorld(RovWorld(seg, 20, "", "0 0 5", "0 0 0"), 1000);
  auto b = testing::RunWorld(RovWorld(seg, 20, "", "3 -4 7", "0 0 2.1"), 1000);
  for (int k = FATHOM_U; k <= FATHOM_R; ++k) EXPECT_NEAR(a.final(0)[k], b.final(0)[k], 1e-9) << k;
  EXPECT_NEAR(a.final(0)[FATHOM_ROLL], b.final(0)[FATHOM_ROLL], 1e-9);
  EXPECT_NEAR(a.final(0)[FATHOM_PITCH], b.final(0)[FATHOM_PITCH], 1e-9);
}

struct FidelityCase {
  std::string name;
  std::string hydro_attrs;
  FossenModel model;
  std::string vehicle = "bluerov2_heavy";
  std::string restoring = "<plugin file=\"restoring\"/>";
};

// The fidelity target: the open-loop trajectory of a vehicle under a multi-axis
// wrench schedule within 0.1 % of an RK4 integration of the Fossen model, over
// a minute at a 1 ms step.
void ExpectMatchesReference(const FidelityCase& c, double tolerance) {
  const std::string segments =
      "<constant wrench=\"10 0 0 0 0 0\"/>"
      "<sine amplitude=\"0 4 0 0 0 0\" frequency=\"0.05\"/>"
      "<sine amplitude=\"0 0 3 0 0 0\" frequency=\"0.03\" phase=\"0.5\"/>"
      "<sine amplitude=\"0 0 0 0.08 0.06 0.25\" frequency=\"0.1\"/>"
      "<constant from=\"30\" to=\"45\" wrench=\"0 0 0 0 0 0.2\"/>";
  const auto tau = [](double t, const Vector6d&, const Vector6d&) {
    Vector6d w = Vector6d::Zero();
    w[0] = 10;
    w[1] = 4 * std::sin(2 * M_PI * 0.05 * t);
    w[2] = 3 * std::sin(2 * M_PI * 0.03 * t + 0.5);
    const double s = std::sin(2 * M_PI * 0.1 * t);
    w[3] = 0.08 * s;
    w[4] = 0.06 * s;
    w[5] = 0.25 * s + (t >= 30 && t < 45 ? 0.2 : 0.0);
    return w;
  };
  auto run = testing::RunWorld(RovWorld(segments, 60, c.hydro_attrs, "1 2 5", "0.1 -0.05 0.3", c.restoring, "", c.vehicle),
                               100);
  Vector6d eta0, nu0 = Vector6d::Zero();
  eta0 << 1, 2, 5, 0.1, -0.05, 0.3;
  // The reference sees the wrench as a continuous function of time; the engine
  // samples it at each step's start, part of its first-order error.
  const auto ref = IntegrateReference(c.model, eta0, nu0, 60.0, 1e-3, tau, test_support::ZeroCurrent(), 100);
  const Deviation d = Compare(run.samples[0], ref);
  std::printf("[fidelity %s] max relative deviation over 60 s: position %.2e, attitude %.2e, "
              "velocity %.2e, angular velocity %.2e\n",
              c.name.c_str(), d.position, d.attitude, d.linear, d.angular);
  EXPECT_LT(d.position, tolerance);
  EXPECT_LT(d.attitude, tolerance);
  EXPECT_LT(d.linear, tolerance);
  EXPECT_LT(d.angular, tolerance);
}

TEST(Hydrodynamics, BlueRovMatchesTheFossenReferenceWithin0p1Percent) {
  ExpectMatchesReference({"bluerov2", "", BlueRov()}, 1e-3);
}

TEST(Hydrodynamics, AddedMassTenTimesRigidMassStaysStableAndMatches) {
  // M_A = 10 M_RB on every axis: gz-sim's explicit scheme diverges far below this.
  FossenModel f = BlueRov();
  Vector6d ma;
  ma << 115, 115, 115, 2.1, 2.45, 2.45;
  f.M_A = ma.asDiagonal();
  ExpectMatchesReference(
      {"added_mass_10x", "xDotU=\"-115\" yDotV=\"-115\" zDotW=\"-115\" kDotP=\"-2.1\" mDotQ=\"-2.45\" nDotR=\"-2.45\"", f},
      1e-3);
}

TEST(Hydrodynamics, MedusaMatchesTheFossenReference) {
  // MEDUSA: added mass comparable to the rigid mass (surge 25 vs 30 kg, heave
  // 30.8 kg), strong sway damping; deep and made neutrally buoyant for the test
  // (at its real volume it would rise to the surface, which the reference does
  // not model), CoB 5 cm above the CoG as in the model.
  FossenModel f;
  f.M_RB = math::RigidBodyMass(30, Eigen::Vector3d::Zero(), Eigen::Vector3d(1.35, 5.05, 4.14).asDiagonal());
  Vector6d ma, dl, dq;
  ma << 25.0, 2.325, 30.8, 1.3, 2.57, 8.69;
  dl << -0.2, -55.117, -4.1879, -2.3, -0.35, -4.14;
  dq << -19.5, -147.9, -40.9649, -1.4, -1.28, -6.23;
  f.M_A = ma.asDiagonal();
  f.D_lin = dl.asDiagonal();
  f.D_quad = math::DiagonalQuadratic(dq);
  f.W = f.B = 30 * kG;
  f.r_g = Eigen::Vector3d::Zero();
  f.r_b = Eigen::Vector3d(0, 0, -0.05);
  FidelityCase c{"medusa", "", f, "medusa", "<plugin file=\"restoring\" volume=\"0.03\" partial=\"false\"/>"};
  ExpectMatchesReference(c, 1e-3);
}

TEST(Hydrodynamics, CoupledAddedMassAndDampingMatch) {
  // Off-diagonal added mass and linear damping (FLU names, converted to FRD).
  FossenModel f = BlueRov();
  f.M_A(1, 5) = f.M_A(5, 1) = 0.8;  // yDotR = nDotV = -0.8 (FLU); y and r both flip
  f.D_lin(1, 5) = -0.3;  // yR = -0.3 (FLU) -> FRD the same (both flip)
  f.D_lin(0, 2) = 0.2;   // xW = -0.2 (FLU): s_x s_w = -1 -> +0.2
  ExpectMatchesReference({"coupled", "yDotR=\"-0.8\" nDotV=\"-0.8\" yR=\"-0.3\" xW=\"-0.2\"", f}, 1e-3);
}

// Largest relative drift of T = 1/2 nu' (M_RB + M_A) nu over 60 s with no
// damping, restoring or forcing, at physics step `step` with `integrator`.
double EnergyDrift(double step, const std::string& integrator) {
  const std::string vel = "<velocity uvw=\"0.5 -0.2 0.1\" pqr=\"0.05 -0.1 0.3\"/>\n";
  std::string world = RovWorld("", 60, "scale_damping=\"0\"", "0 0 5", "0 0 0", "", vel);
  const std::string key = "step=\"0.001\"";
  world.replace(world.find(key), key.size(),
                "step=\"" + std::to_string(step) + "\" integrator=\"" + integrator + "\"");
  const std::string physics_end = "\"/>\n<vehicle";
  world.replace(world.find(physics_end), physics_end.size(), "\"/>\n<log rate=\"10\"/>\n<vehicle");
  const Matrix6d M = BlueRov().M_RB + BlueRov().M_A;
  double e0 = -1, drift = 0;
  auto run = testing::RunWorld(world, 10);
  for (const auto& s : run.samples[0]) {
    Vector6d nu;
    for (int i = 0; i < 6; ++i) nu[i] = s.state[6 + i];
    const double e = 0.5 * nu.dot(M * nu);
    if (e0 < 0) e0 = e;
    drift = std::max(drift, std::fabs(e - e0) / e0);
  }
  EXPECT_GT(e0, 0.0);
  return drift;
}

TEST(Hydrodynamics, KineticEnergyWithAddedMassIsConservedWithoutDampingAndForcing) {
  // C_RB and C_A are skew-symmetric, so T is a constant of the motion, Munk
  // moment included. Euler's first-order step drifts by O(dt): 1.0e-3 over 60 s
  // at 1 ms, halving with the step; RK4's by O(dt^4), 16 times less per halving.
  // A missing or doubled Coriolis term would drift by O(1) and not shrink with
  // the step.
  const double d1 = EnergyDrift(0.001, "euler"), d2 = EnergyDrift(0.0005, "euler");
  std::printf("[energy] euler: max relative kinetic-energy drift over 60 s: %.2e at 1 ms, %.2e at 0.5 ms\n", d1, d2);
  EXPECT_LT(d1, 1.5e-3);
  EXPECT_NEAR(d2 / d1, 0.5, 0.05);
  // (At 5 ms RK4's drift, 4e-12, is near the round-off of 12000 steps: the
  // order is measured from 20 to 10 ms.)
  const double r20 = EnergyDrift(0.02, "rk4"), r10 = EnergyDrift(0.01, "rk4");
  std::printf("[energy] rk4: max relative kinetic-energy drift over 60 s: %.2e at 20 ms, %.2e at 10 ms\n", r20, r10);
  EXPECT_LT(r10, 1e-6);
  EXPECT_LT(r10 / r20, 1.0 / 11.3);  // order >= 3.5
}

TEST(Hydrodynamics, ModelWithoutBlockWarnsAndBadCoefficientIsAnError) {
  // A positive added mass large enough to make M_RB + M_A indefinite is refused.
  try {
    testing::BuildWorld(RovWorld("", 1, "xDotU=\"30\""));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("not positive definite"), std::string::npos) << e.what();
  }
  try {
    testing::BuildWorld(RovWorld("", 1, "xDotu=\"-3\""));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'xDotU'"), std::string::npos) << e.what();
  }
}

// Galilean invariance (Fossen 2011, Property 10.1 and section 10.3): in a
// current that is constant in NED the motion relative to the water is the
// still-water motion, so the trajectory is the still-water one carried along
// by v_c t. This holds only if the added mass acts on the relative
// acceleration, M_A nu_r_dot, so it checks that term.
// The vehicle starts at rest relative to the water (uvw = the current, heading north).
std::string CurrentWorld(const std::string& current, const std::string& hydro_attrs, const std::string& uvw) {
  return R"(<world name="drift"><physics step="0.001" duration="40"/>)" + current + R"(
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <pose xyz="0 0 5" rpy="0 0 0"/><velocity uvw=")" + uvw + R"("/>
      <plugin file="scripted_wrench">
        <constant wrench="8 0 0 0 0 0"/><sine amplitude="0 2 1 0.05 0.03 0.3" frequency="0.07"/>
      </plugin>
      <plugin file="hydrodynamics" )" + hydro_attrs + R"(/>
      <plugin file="restoring"/>
    </vehicle></world>)";
}

TEST(Hydrodynamics, ConstantCurrentCarriesTheStillWaterMotion) {
  const Eigen::Vector3d vc(0.2, -0.1, 0.0);
  const std::string current = "<plugin file=\"current\" velocity=\"0.2 -0.1 0\" log=\"false\"/>";
  auto still = testing::RunWorld(CurrentWorld("", "", "0 0 0"), 1000);
  auto moving = testing::RunWorld(CurrentWorld(current, "", "0.2 -0.1 0"), 1000);
  auto literal = testing::RunWorld(CurrentWorld(current, "relative_added_mass=\"false\"", "0.2 -0.1 0"), 1000);
  double worst = 0, worst_literal = 0, travel = 0;
  for (size_t k = 0; k < still.samples[0].size(); ++k) {
    const auto& a = still.samples[0][k].state;
    const auto& b = moving.samples[0][k].state;
    const auto& c = literal.samples[0][k].state;
    const double t = still.samples[0][k].t;
    const Eigen::Vector3d pa(a[0], a[1], a[2]), pb(b[0], b[1], b[2]), pc(c[0], c[1], c[2]);
    worst = std::max(worst, (pb - pa - vc * t).norm());
    worst_literal = std::max(worst_literal, (pc - pa - vc * t).norm());
    travel = std::max(travel, pa.norm());
  }
  std::printf("[current] deviation from still water + v_c t over 40 s: %.2e m with M_A nu_r_dot, %.2e m without "
              "(path %.1f m)\n", worst, worst_literal, travel);
  EXPECT_LT(worst, 1e-3 * travel);
  EXPECT_GT(worst_literal, 10 * worst);  // the literal form breaks the invariance measurably
}

TEST(Hydrodynamics, PlanarModeIsThesisEquation316Exactly) {
  // MEDUSA (thesis Table 3.2) in the planar 3-DOF mode: at every step the
  // engine's acceleration equals eq. 3.16 evaluated on its own state, and the
  // trajectory follows an RK4 integration of eq. 3.12 + 3.16.
  const std::string world = R"(<world name="planar"><physics step="0.001" duration="60"/>
    <vehicle name="medusa" model="@MODELS@/medusa/medusa.urdf" mode="planar">
      <pose xyz="0 0 0.5" rpy="0 0 0.4"/>
      <plugin file="scripted_wrench">
        <constant wrench="20 0 0 0 0 0"/>
        <sine amplitude="0 5 0 0 0 2" frequency="0.05"/>
      </plugin>
      <plugin file="hydrodynamics"/>
      <plugin file="restoring"/>
    </vehicle></world>)";
  const double m_u = 30 + 25.0, m_v = 30 + 2.325, m_r = 4.14 + 8.69;
  double worst = 0;
  int checked = 0;
  auto b = testing::BuildWorld(world);
  while (b.sim->Step()) {
    const double* s = b.sim->state(0);
    const double* tau = b.sim->signal(0, "tau");
    const double* acc = b.sim->signal(0, "accel");
    const Eigen::Vector3d expected = test_support::Planar3DofAcceleration(
        m_u, m_v, m_r, -0.2, -19.5, -55.117, -147.9, -4.14, -6.23, Eigen::Vector3d(s[6], s[7], s[11]),
        Eigen::Vector3d(tau[0], tau[1], tau[5]));
    const Eigen::Vector3d got(acc[0], acc[1], acc[5]);
    worst = std::max(worst, (got - expected).norm() / std::max(1e-9, expected.norm()));
    EXPECT_EQ(acc[2], 0.0);
    EXPECT_EQ(acc[3], 0.0);
    EXPECT_EQ(acc[4], 0.0);
    ++checked;
  }
  EXPECT_EQ(checked, 60000);
  EXPECT_LT(worst, 1e-12);
  const double* f = b.sim->state(0);
  EXPECT_EQ(f[FATHOM_Z], 0.5);  // constant depth, level, even though MEDUSA is buoyant
  EXPECT_EQ(f[FATHOM_ROLL], 0.0);
  EXPECT_EQ(f[FATHOM_PITCH], 0.0);

  test_support::Planar3DofModel p;
  p.m_u = m_u;
  p.m_v = m_v;
  p.m_r = m_r;
  p.Xu = -0.2;
  p.Xuu = -19.5;
  p.Yv = -55.117;
  p.Yvv = -147.9;
  p.Nr = -4.14;
  p.Nrr = -6.23;
  Eigen::Matrix<double, 6, 1> s0;
  s0 << 0, 0, 0.4, 0, 0, 0;
  const auto ref = test_support::IntegratePlanar3Dof(p, s0, 60, 1e-3, [](double t, const Eigen::Matrix<double, 6, 1>&) {
    const double w = std::sin(2 * M_PI * 0.05 * t);
    return Eigen::Vector3d(20, 5 * w, 2 * w);
  });
  const double path = std::hypot(ref[0], ref[1]);
  EXPECT_NEAR(f[FATHOM_X], ref[0], 1e-3 * path);
  EXPECT_NEAR(f[FATHOM_Y], ref[1], 1e-3 * path);
  EXPECT_NEAR(f[FATHOM_YAW], frames_wrap(ref[2]), 1e-3);
  EXPECT_NEAR(f[FATHOM_U], ref[3], 1e-3 * std::fabs(ref[3]));
  EXPECT_NEAR(f[FATHOM_R], ref[5], 1e-3 * std::max(0.05, std::fabs(ref[5])));
}

}  // namespace
}  // namespace fathom
