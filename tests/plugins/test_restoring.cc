// Restoring forces: submerged volumes against independent quadrature, the
// fully submerged wrench against Fossen's g(eta), and floating at the surface.
#include <gtest/gtest.h>

#include <fathom/math/fossen.h>

#include <cmath>
#include <random>

#include "plugins/restoring/restoring_model.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using restoring::BodyShape;
using restoring::MakeBox;
using restoring::MakePrism;
using restoring::SubmergedPart;
using restoring::SubmergedSphere;
using restoring::Transformed;

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> a(-M_PI, M_PI), b(-1.2, 1.2);
  return math::Rzyx(a(rng), b(rng), a(rng));
}

// Midpoint quadrature over the shape's own frame: independent of the clipping.
template <class Inside>
restoring::VolumeCentroid Quadrature(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n,
                                     const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double z_s,
                                     Inside inside) {
  const Eigen::Vector3d h = (hi - lo) / n;
  const double dv = h.prod();
  restoring::VolumeCentroid out;
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d q = lo + Eigen::Vector3d((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        if (!inside(q)) continue;
        const Eigen::Vector3d w = R * q + t;
        if (w.z() < z_s) continue;
        out.volume += dv;
        m += dv * w;
      }
  if (out.volume > 0) out.centroid = m / out.volume;
  return out;
}

TEST(SubmergedVolume, BoxFullyAndHalfSubmergedIsExact) {
  const Eigen::Vector3d size(1, 2, 3);
  const auto box = MakeBox(size);
  const auto full = SubmergedPart(Transformed(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 10)), 0.0);
  EXPECT_NEAR(full.volume, 6.0, 1e-12);
  EXPECT_NEAR((full.centroid - Eigen::Vector3d(1, 2, 10)).norm(), 0.0, 1e-12);
  const auto half = SubmergedPart(Transformed(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0)), 0.0);
  EXPECT_NEAR(half.volume, 3.0, 1e-12);
  EXPECT_NEAR(half.centroid.z(), 0.75, 1e-12);  // centroid of the lower half (NED: below is +z)
  const auto dry = SubmergedPart(Transformed(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -2)), 0.0);
  EXPECT_EQ(dry.volume, 0.0);
}

TEST(SubmergedVolume, TiltedBoxMatchesQuadrature) {
  std::mt19937_64 rng(5);
  const Eigen::Vector3d size(0.457, 0.575, 0.254);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d t(0.3, -0.2, std::uniform_real_distribution<double>(-0.2, 0.2)(rng));
    const auto exact = SubmergedPart(Transformed(MakeBox(size), R, t), 0.0);
    const auto quad = Quadrature(-0.5 * size, 0.5 * size, 120, R, t, 0.0, [](const Eigen::Vector3d&) { return true; });
    EXPECT_NEAR(exact.volume, quad.volume, 2e-3 * size.prod()) << trial;
    if (quad.volume > 0.05 * size.prod())
      EXPECT_NEAR((exact.centroid - quad.centroid).norm(), 0.0, 3e-3) << trial;
  }
}

TEST(SubmergedVolume, PrismHasTheCylinderVolumeAndHalvesExactly) {
  const double r = 0.07, L = 1.0;
  const auto prism = MakePrism(r, L);
  const auto full = SubmergedPart(Transformed(prism, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 5)), 0.0);
  EXPECT_NEAR(full.volume, M_PI * r * r * L, 1e-13);
  // Axis vertical, half below the surface.
  const auto half = SubmergedPart(Transformed(prism, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()), 0.0);
  EXPECT_NEAR(half.volume, 0.5 * M_PI * r * r * L, 1e-13);
  // Axis horizontal, centre at the surface: half by symmetry.
  const Eigen::Matrix3d Ry = math::Rzyx(0, M_PI / 2, 0);
  const auto side = SubmergedPart(Transformed(prism, Ry, Eigen::Vector3d::Zero()), 0.0);
  EXPECT_NEAR(side.volume, 0.5 * M_PI * r * r * L, 1e-4 * M_PI * r * r * L);
  // Horizontal, a quarter of the radius below the surface: the circular segment area.
  const double d = 0.25 * r;  // centre above the surface by d -> submerged segment of height r - d
  const double seg = r * r * std::acos(d / r) - d * std::sqrt(r * r - d * d);
  const auto part = SubmergedPart(Transformed(prism, Ry, Eigen::Vector3d(0, 0, -d)), 0.0);
  EXPECT_NEAR(part.volume, seg * L, 1e-2 * seg * L);  // the 32-gon against the circle
}

TEST(SubmergedVolume, SphereCapMatchesQuadrature) {
  const double r = 0.3;
  for (double zc : {-0.4, -0.2, 0.0, 0.1, 0.25, 0.5}) {
    const auto cap = SubmergedSphere(Eigen::Vector3d(1, 1, zc), r, 0.0);
    const auto quad = Quadrature(Eigen::Vector3d::Constant(-r), Eigen::Vector3d::Constant(r), 120,
                                 Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 1, zc), 0.0,
                                 [r](const Eigen::Vector3d& q) { return q.norm() <= r; });
    EXPECT_NEAR(cap.volume, quad.volume, 2e-3 * (4.0 / 3.0) * M_PI * r * r * r) << zc;
    if (quad.volume > 1e-3) EXPECT_NEAR(cap.centroid.z(), quad.centroid.z(), 3e-3) << zc;
  }
  EXPECT_NEAR(SubmergedSphere(Eigen::Vector3d(0, 0, 1), r, 0.0).volume, 4.0 / 3.0 * M_PI * r * r * r, 1e-15);
}

TEST(RestoringModel, FullySubmergedEqualsFossenRestoring) {
  restoring::RestoringModel m;
  m.W = 112.8;
  m.B = 114.0;
  m.r_g = Eigen::Vector3d(0.01, -0.02, 0.03);
  m.r_b = Eigen::Vector3d(-0.01, 0.0, -0.02);
  BodyShape box;
  box.poly = MakeBox(Eigen::Vector3d(0.4, 0.5, 0.25));
  m.AddShape(box);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d rpy(std::uniform_real_distribution<double>(-M_PI, M_PI)(rng),
                              std::uniform_real_distribution<double>(-1.4, 1.4)(rng),
                              std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
    const Eigen::Matrix3d R = math::Rzyx(rpy[0], rpy[1], rpy[2]);
    const Eigen::Vector3d p(0, 0, 10);  // deep: fully submerged
    const auto sub = restoring::Submersion(m, p, R);
    EXPECT_EQ(sub.fraction, 1.0);
    const auto tau = restoring::RestoringWrench(m, sub, R);
    const auto g = math::Restoring(m.W, m.B, m.r_g, m.r_b, rpy[0], rpy[1]);
    EXPECT_LT((tau + g).norm(), 1e-12 * g.norm()) << trial;
  }
}

TEST(RestoringModel, CentreOfBuoyancyMovesWithTheSubmergedPart) {
  restoring::RestoringModel m;
  m.W = m.B = 100;
  BodyShape box;
  box.poly = MakeBox(Eigen::Vector3d(1, 1, 1));
  m.AddShape(box);
  // Half submerged, level: the submerged half's centroid is 0.25 below the centre.
  const auto s = restoring::Submersion(m, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  EXPECT_NEAR(s.fraction, 0.5, 1e-12);
  EXPECT_NEAR(s.center_of_buoyancy.z(), 0.25, 1e-12);
  const auto tau = restoring::RestoringWrench(m, s, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(tau[2], 100 - 50, 1e-12);  // net weight 50 N down: it sinks towards its waterline
}

std::string FloatingMedusa(const std::string& rpy) {
  return R"(<world name="float"><physics step="0.001" duration="300"/>
    <vehicle name="medusa" model="@MODELS@/medusa/medusa.urdf">
      <pose xyz="0 0 0" rpy=")" +
         rpy + R"("/>
      <plugin file="hydrodynamics"/>
      <plugin file="restoring"/>
    </vehicle></world>)";
}

TEST(Restoring, MedusaFloatsAtItsWaterlineAndRollsBackUpright) {
  auto b = testing::BuildWorld(FloatingMedusa("0.3 0.1 0.7"));
  b.sim->Run();
  const double* s = b.sim->state(0);
  // Floating: the buoyancy of the submerged part equals the weight, m / rho =
  // 0.030 m^3 of the 0.033388 m^3 hull volume, and the vehicle is level again.
  EXPECT_NEAR(s[FATHOM_ROLL], 0.0, 1e-3);
  EXPECT_NEAR(s[FATHOM_PITCH], 0.0, 1e-3);
  EXPECT_NEAR(s[FATHOM_W], 0.0, 1e-4);
  EXPECT_NEAR(s[FATHOM_P], 0.0, 1e-4);
  EXPECT_NEAR(s[FATHOM_R], 0.0, 1e-4);
  // Equilibrium depth: solve V_sub(z) = m / rho for the level hull by bisection on the model itself.
  restoring::RestoringModel m;
  m.W = 30 * 9.81;
  m.B = 1000 * 9.81 * 0.033388;
  BodyShape upper, lower, frame;
  const Eigen::Matrix3d Ry = math::Rzyx(0, M_PI / 2, 0);
  upper.poly = Transformed(MakePrism(0.07, 1.0), Ry, Eigen::Vector3d(0, 0, -0.25));  // FRD: up is -z
  lower.poly = Transformed(MakePrism(0.07, 1.0), Ry, Eigen::Vector3d(0, 0, 0.15));
  frame.poly = Transformed(MakeBox(Eigen::Vector3d(0.2, 0.05, 0.26)), Eigen::Matrix3d::Identity(),
                           Eigen::Vector3d(0, 0, -0.05));
  m.AddShape(upper);
  m.AddShape(lower);
  m.AddShape(frame);
  double lo = -0.5, hi = 0.5;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    const double f = restoring::Submersion(m, Eigen::Vector3d(0, 0, mid), Eigen::Matrix3d::Identity()).fraction;
    (f * m.B > m.W ? hi : lo) = mid;
  }
  EXPECT_NEAR(s[FATHOM_Z], 0.5 * (lo + hi), 1e-4);
  // The waterline crosses the upper hull (axis 0.25 m above the origin, radius 0.07 m).
  EXPECT_GT(s[FATHOM_Z], 0.25 - 0.07);
  EXPECT_LT(s[FATHOM_Z], 0.25 + 0.07);
}

TEST(Restoring, NeutralBlueRovHoldsDepthAndAHeavyOneSinksAtTerminalSpeed) {
  const auto world = [](const std::string& attrs) {
    return "<world name=\"n\"><physics step=\"0.001\" duration=\"40\"/>"
           "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"><pose xyz=\"0 0 5\"/>"
           "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\" " +
           attrs + "/></vehicle></world>";
  };
  auto neutral = testing::RunWorld(world(""), 1000);
  // W = 11.5 g and B = 1000 g 0.0115 differ only by round-off.
  EXPECT_NEAR(neutral.final(0)[FATHOM_Z], 5.0, 1e-10);
  EXPECT_NEAR(neutral.final(0)[FATHOM_W], 0.0, 1e-12);
  // 2 N net weight: terminal heave speed is the root of 2 + Zw w + Zww w|w| = 0.
  const double net = 2.0, volume = (11.5 * 9.81 - net) / (1000 * 9.81);
  auto heavy = testing::RunWorld(world("volume=\"" + std::to_string(volume) + "\""), 1000);
  const double Zw = -1.113, Zww = -50.278;
  const double w = (Zw + std::sqrt(Zw * Zw - 4 * Zww * net)) / (-2 * Zww);
  // std::to_string rounds the volume to 6 decimals: 5e-7 m^3 is 5e-3 N of buoyancy.
  EXPECT_NEAR(heavy.final(0)[FATHOM_W], w, 2e-3 * w);
  EXPECT_GT(heavy.final(0)[FATHOM_Z], 5.0);  // down is +z in NED: it sank
}

}  // namespace
}  // namespace fathom
