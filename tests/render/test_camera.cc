// Tests of render/camera.h: the projection conventions (NED world, pixels from
// the top-left), each camera type's placement, the chase camera's first-order
// smoothing and the plan view's north-up framing. Pure math: no OpenGL.
#include "render/camera.h"

#include <gtest/gtest.h>

#include <cmath>

namespace fathom::render {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector2d Px(const Camera& c, const Eigen::Vector3d& p) {
  Eigen::Vector2d px(-1, -1);
  EXPECT_TRUE(c.Project(p, &px)) << p.transpose();
  return px;
}

TEST(Camera, LookAtPutsTheTargetOnTheOpticalAxis) {
  Camera c;
  c.width = 640;
  c.height = 480;
  c.eye = Eigen::Vector3d(-5, 2, 3);
  c.view = LookAt(c.eye, Eigen::Vector3d(1, -1, 4), Eigen::Vector3d(0, 0, -1));
  c.proj = Perspective(60 * kPi / 180, 640.0 / 480.0, 0.1, 100);
  const Eigen::Vector2d px = Px(c, Eigen::Vector3d(1, -1, 4));
  EXPECT_NEAR(px.x(), 320.0, 1e-9);
  EXPECT_NEAR(px.y(), 240.0, 1e-9);
  // The eye-space frame is orthonormal and right-handed.
  const Eigen::Matrix3d R = c.view.block<3, 3>(0, 0);
  EXPECT_LE((R * R.transpose() - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
}

TEST(Camera, PerspectiveEdgesAndUpAreWhereTheFieldOfViewSays) {
  // Looking north from the origin, NED up (-z) is image up, east is image right.
  Camera c;
  c.width = 800;
  c.height = 400;
  c.view = LookAt(Eigen::Vector3d::Zero(), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 0, -1));
  const double fovy = 50 * kPi / 180;
  c.proj = Perspective(fovy, 2.0, 0.1, 100);
  const double d = 10, half = d * std::tan(fovy / 2);
  EXPECT_NEAR(Px(c, Eigen::Vector3d(d, 0, -half)).y(), 0.0, 1e-9);     // top edge: above (z < 0)
  EXPECT_NEAR(Px(c, Eigen::Vector3d(d, 0, half)).y(), 400.0, 1e-9);    // bottom edge
  EXPECT_NEAR(Px(c, Eigen::Vector3d(d, 2 * half, 0)).x(), 800.0, 1e-9);  // right edge: east
  EXPECT_NEAR(Px(c, Eigen::Vector3d(d, -2 * half, 0)).x(), 0.0, 1e-9);
  Eigen::Vector2d px;
  EXPECT_FALSE(c.Project(Eigen::Vector3d(-1, 0, 0), &px));  // behind the eye
}

TEST(Camera, TopViewIsNorthUpEastRightAndFramesTheExtent) {
  CameraSettings s;
  s.type = CameraType::kTop;
  CameraRig rig(s, 20.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(0, 0, 2);
  t.radius = 0.4;
  t.extent_points = {Eigen::Vector3d(-10, -30, 2), Eigen::Vector3d(10, 30, 2)};
  const Camera c = rig.Update(t, 0.0, 1280, 720);
  EXPECT_TRUE(c.orthographic);
  const Eigen::Vector2d centre = Px(c, Eigen::Vector3d(0, 0, 2));
  EXPECT_NEAR(centre.x(), 640.0, 1e-6);
  EXPECT_NEAR(centre.y(), 360.0, 1e-6);
  const Eigen::Vector2d north = Px(c, Eigen::Vector3d(5, 0, 2)), east = Px(c, Eigen::Vector3d(0, 5, 2));
  EXPECT_LT(north.y(), centre.y() - 1);
  EXPECT_NEAR(north.x(), centre.x(), 1e-6);
  EXPECT_GT(east.x(), centre.x() + 1);
  EXPECT_NEAR(east.y(), centre.y(), 1e-6);
  // Same scale both ways (square pixels), and depth does not move a point in plan view.
  EXPECT_NEAR(centre.y() - north.y(), east.x() - centre.x(), 1e-6);
  EXPECT_NEAR(Px(c, Eigen::Vector3d(5, 0, 15)).y(), north.y(), 1e-6);
  // The extent (60 m east-west is the binding side at 16:9) fits inside the image with its margin.
  for (const Eigen::Vector3d& p : t.extent_points) {
    const Eigen::Vector2d q = Px(c, p);
    EXPECT_GT(q.x(), 0);
    EXPECT_LT(q.x(), 1280);
    EXPECT_GT(q.y(), 0);
    EXPECT_LT(q.y(), 720);
  }
  // Half the image height is max(10, 30 / (16/9)) * 1.08 + margin(2 m) = 20.225 m.
  const double px_per_m = (east.x() - centre.x()) / 5.0;
  EXPECT_NEAR(360.0 / px_per_m, 30.0 / (1280.0 / 720.0) * 1.08 + 2.0, 1e-6);
}

TEST(Camera, TopViewExtentOnlyGrows) {
  CameraSettings s;
  s.type = CameraType::kTop;
  CameraRig rig(s, 20.0);
  CameraTarget t;
  t.radius = 0.4;
  t.extent_points = {Eigen::Vector3d(-20, -20, 0), Eigen::Vector3d(20, 20, 0)};
  const Camera a = rig.Update(t, 0.0, 640, 640);
  t.extent_points.clear();
  const Camera b = rig.Update(t, 1.0, 640, 640);
  EXPECT_LE((a.proj - b.proj).norm(), 1e-12);
  EXPECT_LE((a.view - b.view).norm(), 1e-12);
}

TEST(Camera, ChaseSitsBehindAndAboveAndLooksAtTheVehicle) {
  CameraSettings s;  // chase
  s.distance = 3.0;
  CameraRig rig(s, 30.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(10, 5, 8);
  t.yaw = kPi / 2;  // heading east
  const Camera c = rig.Update(t, 0.0, 1280, 720);
  EXPECT_NEAR(c.eye.x(), 10.0, 1e-9);
  EXPECT_NEAR(c.eye.y(), 5.0 - 0.96 * 3.0, 1e-9);  // west of it: behind
  EXPECT_NEAR(c.eye.z(), 8.0 - 0.28 * 3.0, 1e-9);  // above it (NED z smaller)
  const Eigen::Vector2d px = Px(c, t.position);
  EXPECT_NEAR(px.x(), 640.0, 1e-6);
  EXPECT_NEAR(px.y(), 360.0, 1e-6);
}

TEST(Camera, ChaseHeadingFollowsAFirstOrderLag) {
  CameraSettings s;
  s.distance = 2.0;
  CameraRig rig(s, 100.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(0, 0, 10);
  t.yaw = 0.0;
  rig.Update(t, 0.0, 640, 480);
  t.yaw = 1.0;  // a heading step
  const double dt = 0.3;
  const Camera c = rig.Update(t, dt, 640, 480);
  const double expected = 1.0 * (1.0 - std::exp(-dt / CameraRig::kChaseTau));
  const double yaw = std::atan2(-c.eye.y(), -c.eye.x());  // eye = -0.96 d (cos, sin)(yaw)
  EXPECT_NEAR(yaw, expected, 1e-12);
  // Angle wrap: a step from +179 deg to -179 deg turns 2 deg, not 358.
  CameraRig wrap(s, 100.0);
  t.yaw = kPi - 0.0174533;
  wrap.Update(t, 0.0, 640, 480);
  t.yaw = -kPi + 0.0174533;
  const Camera w = wrap.Update(t, 100.0, 640, 480);  // long after the step: settled
  EXPECT_NEAR(std::atan2(-w.eye.y(), -w.eye.x()), -kPi + 0.0174533, 1e-9);
}

TEST(Camera, EyesStayUnderTheSurfaceAndAboveTheSeabed) {
  CameraSettings s;
  s.distance = 10.0;
  CameraRig rig(s, 5.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(0, 0, 0.5);  // near the surface: the eye would be above it
  EXPECT_NEAR(rig.Update(t, 0, 64, 64).eye.z(), 0.15, 1e-12);
  CameraSettings o = s;
  o.type = CameraType::kOrbit;
  CameraRig orbit(o, 5.0);
  t.position = Eigen::Vector3d(0, 0, 20);  // below the seabed
  EXPECT_NEAR(orbit.Update(t, 0, 64, 64).eye.z(), 4.85, 1e-12);
}

// Over a vehicle at the surface (bounding sphere above the water) chase and
// orbit rise into the air, 0.92 d back and 0.4 d up, never within 0.1 m of
// the surface, still looking at the vehicle.
TEST(Camera, OverASurfaceVehicleTheEyeRisesIntoTheAir) {
  CameraSettings s;
  s.distance = 3.0;
  CameraRig rig(s, 10.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(4, -2, 0.1);
  t.radius = 0.5;  // reaches 0.4 m above the water
  t.yaw = 0.0;     // heading north
  const Camera c = rig.Update(t, 0.0, 1280, 720);
  EXPECT_NEAR(c.eye.x(), 4.0 - 0.92 * 3.0, 1e-12);
  EXPECT_NEAR(c.eye.y(), -2.0, 1e-12);
  EXPECT_NEAR(c.eye.z(), 0.1 - 0.4 * 3.0, 1e-12);  // -1.1: 1.1 m above the water
  const Eigen::Vector2d px = Px(c, t.position);
  EXPECT_NEAR(px.x(), 640.0, 1e-6);
  EXPECT_NEAR(px.y(), 360.0, 1e-6);
  // Close to the surface the eye stays 0.1 m above it.
  CameraSettings near = s;
  near.distance = 0.3;
  CameraRig low(near, 10.0);
  EXPECT_NEAR(low.Update(t, 0.0, 64, 64).eye.z(), -0.1, 1e-12);
  // Orbit too; a submerged vehicle (z = radius) keeps the underwater eye.
  CameraSettings o = s;
  o.type = CameraType::kOrbit;
  CameraRig orbit(o, 10.0);
  EXPECT_LT(orbit.Update(t, 0.0, 64, 64).eye.z(), -1.0);
  t.position.z() = 0.5;
  CameraRig under(s, 10.0);
  EXPECT_NEAR(under.Update(t, 0.0, 64, 64).eye.z(), 0.15, 1e-12);
}

TEST(Camera, OrbitCirclesOnceEvery40Seconds) {
  CameraSettings s;
  s.type = CameraType::kOrbit;
  s.distance = 4.0;
  CameraRig rig(s, 50.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(1, 2, 10);
  const Eigen::Vector3d e0 = rig.Update(t, 0.0, 64, 64).eye;
  const Eigen::Vector3d e10 = rig.Update(t, 10.0, 64, 64).eye;
  const Eigen::Vector3d e40 = rig.Update(t, 40.0, 64, 64).eye;
  EXPECT_NEAR(e0.x(), 1 + 0.96 * 4, 1e-9);  // north of it at t = 0
  EXPECT_NEAR(e10.y(), 2 + 0.96 * 4, 1e-9);  // east after a quarter turn
  EXPECT_LE((e40 - e0).norm(), 1e-9);
}

TEST(Camera, FixedUsesThePoseGiven) {
  CameraSettings s;
  s.type = CameraType::kFixed;
  s.xyz = Eigen::Vector3d(-5, 1, 1);
  s.look_at = Eigen::Vector3d(0, 0, 2);
  CameraRig rig(s, 50.0);
  CameraTarget t;
  t.position = Eigen::Vector3d(100, 100, 100);  // ignored
  const Camera c = rig.Update(t, 3.0, 320, 240);
  EXPECT_LE((c.eye - s.xyz).norm(), 1e-12);
  const Eigen::Vector2d px = Px(c, s.look_at);
  EXPECT_NEAR(px.x(), 160.0, 1e-9);
  EXPECT_NEAR(px.y(), 120.0, 1e-9);
}

TEST(Camera, TypeNames) {
  for (CameraType t : {CameraType::kChase, CameraType::kTop, CameraType::kOrbit, CameraType::kFixed}) {
    CameraType back;
    ASSERT_TRUE(ParseCameraType(CameraTypeName(t), &back));
    EXPECT_EQ(back, t);
  }
  CameraType x;
  EXPECT_FALSE(ParseCameraType("chaser", &x));
}

}  // namespace
}  // namespace fathom::render
