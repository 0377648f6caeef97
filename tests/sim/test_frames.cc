// Tests of sim/frames.h: the ENU/FLU <-> NED/FRD changes of axes, ZYX Euler
// angles and angle wrapping. The axis changes are signed permutations, so
// their round trips are exact (EXPECT_EQ, not NEAR).
#include "sim/frames.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace fathom::frames {
namespace {

constexpr double kPi = 3.14159265358979323846;

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  Eigen::Vector3d Vec3(double s) { return {Uniform(-s, s), Uniform(-s, s), Uniform(-s, s)}; }
  // A random proper rotation (uniform unit quaternion).
  Eigen::Matrix3d Rotation() {
    Eigen::Quaterniond q(Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1), Uniform(-1, 1));
    return q.normalized().toRotationMatrix();
  }

 private:
  std::mt19937 gen_;
};

void ExpectExactlyEqual(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  for (int i = 0; i < 3; ++i) EXPECT_EQ(a[i], b[i]) << "component " << i;
}

TEST(Frames, NedEnuRoundTripIsExact) {
  Rng rng(1);
  for (int k = 0; k < 1000; ++k) {
    const double scale = std::pow(10.0, rng.Uniform(-300, 300));
    const Eigen::Vector3d v = rng.Vec3(scale);
    ExpectExactlyEqual(EnuToNed(NedToEnu(v)), v);
    ExpectExactlyEqual(NedToEnu(EnuToNed(v)), v);
  }
}

TEST(Frames, FrdFluRoundTripIsExact) {
  Rng rng(2);
  for (int k = 0; k < 1000; ++k) {
    const double scale = std::pow(10.0, rng.Uniform(-300, 300));
    const Eigen::Vector3d v = rng.Vec3(scale);
    ExpectExactlyEqual(FluToFrd(FrdToFlu(v)), v);
    ExpectExactlyEqual(FrdToFlu(FluToFrd(v)), v);
  }
}

TEST(Frames, AxisChangesMapTheNamedAxes) {
  // ENU (east, north, up) -> NED (north, east, down).
  ExpectExactlyEqual(EnuToNed({1, 0, 0}), {0, 1, 0});  // east
  ExpectExactlyEqual(EnuToNed({0, 1, 0}), {1, 0, 0});  // north
  ExpectExactlyEqual(EnuToNed({0, 0, 1}), {0, 0, -1});  // up = -down
  // FLU (forward, left, up) -> FRD (forward, right, down).
  ExpectExactlyEqual(FluToFrd({1, 0, 0}), {1, 0, 0});
  ExpectExactlyEqual(FluToFrd({0, 1, 0}), {0, -1, 0});
  ExpectExactlyEqual(FluToFrd({0, 0, 1}), {0, 0, -1});
}

TEST(Frames, BothAxisChangesAreProperRotations) {
  for (const Eigen::Matrix3d* m : {&NedFromEnu(), &FrdFromFlu()}) {
    EXPECT_EQ(m->determinant(), 1.0);
    EXPECT_TRUE(((*m) * m->transpose()).isApprox(Eigen::Matrix3d::Identity(), 0.0)) << *m;
    // Self-inverse.
    EXPECT_EQ((*m) * (*m), Eigen::Matrix3d::Identity()) << *m;
  }
}

TEST(Frames, NedYaw90FacesEast) {
  const Eigen::Matrix3d R_ned_frd = RotationFromRpy(0.0, 0.0, kPi / 2);
  // Body forward (FRD x) points east: NED y.
  const Eigen::Vector3d fwd_ned = R_ned_frd * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(fwd_ned.x(), 0.0, 1e-15);
  EXPECT_NEAR(fwd_ned.y(), 1.0, 1e-15);
  EXPECT_NEAR(fwd_ned.z(), 0.0, 1e-15);
  // Starboard (FRD y) points south.
  const Eigen::Vector3d stbd_ned = R_ned_frd * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(stbd_ned.x(), -1.0, 1e-15);
  EXPECT_NEAR(stbd_ned.y(), 0.0, 1e-15);
  // In ENU the same body's forward (FLU x) is ENU x (east).
  const Eigen::Matrix3d R_enu_flu = EnuFluFromNedFrd(R_ned_frd);
  const Eigen::Vector3d fwd_enu = R_enu_flu * Eigen::Vector3d::UnitX();
  EXPECT_NEAR(fwd_enu.x(), 1.0, 1e-15);
  EXPECT_NEAR(fwd_enu.y(), 0.0, 1e-15);
  EXPECT_NEAR(fwd_enu.z(), 0.0, 1e-15);
  // And its left (FLU y) is ENU north (y).
  const Eigen::Vector3d left_enu = R_enu_flu * Eigen::Vector3d::UnitY();
  EXPECT_NEAR(left_enu.y(), 1.0, 1e-15);
  EXPECT_NEAR(R_enu_flu.determinant(), 1.0, 1e-15);
}

TEST(Frames, RotationFromRpyIsZyx) {
  // R = Rz(yaw) Ry(pitch) Rx(roll), checked against an explicit product.
  const double r = 0.3, p = -0.4, y = 1.1;
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  Ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  Rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  const Eigen::Matrix3d expected = Rz * Ry * Rx;
  EXPECT_LT((RotationFromRpy(r, p, y) - expected).cwiseAbs().maxCoeff(), 1e-15);
  // Positive pitch raises the nose: body x gets a negative NED z (up).
  EXPECT_LT((RotationFromRpy(0, 0.2, 0) * Eigen::Vector3d::UnitX()).z(), -0.19);
  // Positive roll lowers starboard: body y gets a positive NED z (down).
  EXPECT_GT((RotationFromRpy(0.2, 0, 0) * Eigen::Vector3d::UnitY()).z(), 0.19);
}

TEST(Frames, RpyRoundTripOverRandomAngles) {
  Rng rng(3);
  double worst_scaled = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double roll = rng.Uniform(-kPi, kPi), yaw = rng.Uniform(-kPi, kPi);
    const double pitch = rng.Uniform(-kPi / 2 + 1e-3, kPi / 2 - 1e-3);
    const Eigen::Vector3d rpy = RpyFromRotation(RotationFromRpy(roll, pitch, yaw));
    // Near gimbal lock every recovered angle loses ~eps / cos(pitch) (asin and
    // atan2 of entries of size cos(pitch)); away from it, a few eps.
    const double tol = 2e-15 / std::cos(pitch);
    EXPECT_NEAR(rpy[0], roll, tol);
    EXPECT_NEAR(rpy[1], pitch, tol);
    EXPECT_NEAR(rpy[2], yaw, tol);
    const double err = std::max({std::fabs(rpy[0] - roll), std::fabs(rpy[1] - pitch), std::fabs(rpy[2] - yaw)});
    worst_scaled = std::max(worst_scaled, err * std::cos(pitch));
  }
  std::printf("worst |error| * cos(pitch) = %.3g\n", worst_scaled);
  // And away from gimbal lock, to the last few bits.
  for (int k = 0; k < 20000; ++k) {
    const double roll = rng.Uniform(-kPi, kPi), yaw = rng.Uniform(-kPi, kPi);
    const double pitch = rng.Uniform(-1.0, 1.0);
    const Eigen::Vector3d rpy = RpyFromRotation(RotationFromRpy(roll, pitch, yaw));
    EXPECT_NEAR(rpy[0], roll, 4e-15);
    EXPECT_NEAR(rpy[1], pitch, 4e-15);
    EXPECT_NEAR(rpy[2], yaw, 4e-15);
  }
}

TEST(Frames, RpyFromRotationRanges) {
  // Yaw and roll in (-pi, pi], pitch in [-pi/2, pi/2]: a rotation by yaw = pi
  // comes back as +pi.
  const Eigen::Vector3d a = RpyFromRotation(RotationFromRpy(0, 0, kPi));
  EXPECT_NEAR(a[2], kPi, 1e-15);
  // Pitch exactly +-pi/2 is clamped into the asin domain, not NaN.
  const Eigen::Vector3d b = RpyFromRotation(RotationFromRpy(0, kPi / 2, 0));
  EXPECT_TRUE(std::isfinite(b[0]) && std::isfinite(b[1]) && std::isfinite(b[2]));
  EXPECT_NEAR(b[1], kPi / 2, 1e-7);
  Eigen::Matrix3d R = RotationFromRpy(0, -kPi / 2, 0);
  R(2, 0) = 1.0 + 1e-15;  // rounding beyond +-1 must not give NaN
  EXPECT_NEAR(RpyFromRotation(R)[1], -kPi / 2, 1e-15);
}

TEST(Frames, AttitudeConversionsAreInverses) {
  Rng rng(4);
  for (int k = 0; k < 1000; ++k) {
    const Eigen::Matrix3d R = rng.Rotation();
    // Signed permutations on both sides: exact.
    EXPECT_EQ(EnuFluFromNedFrd(NedFrdFromEnuFlu(R)), R);
    EXPECT_EQ(NedFrdFromEnuFlu(EnuFluFromNedFrd(R)), R);
    // The converted attitude maps converted vectors consistently:
    // R_ned_frd v_frd = to_ned(R_enu_flu v_flu).
    const Eigen::Vector3d v_flu = rng.Vec3(1.0);
    const Eigen::Matrix3d R_ned_frd = NedFrdFromEnuFlu(R);
    const Eigen::Vector3d lhs = R_ned_frd * FluToFrd(v_flu);
    const Eigen::Vector3d rhs = EnuToNed(R * v_flu);
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_NEAR(R_ned_frd.determinant(), 1.0, 1e-14);
  }
}

TEST(Frames, LevelBodyFacingNorthIsEnuYaw90) {
  // NED/FRD identity: facing north, level.
  const Eigen::Matrix3d R_enu_flu = EnuFluFromNedFrd(Eigen::Matrix3d::Identity());
  // ENU yaw is measured from east, counter-clockwise: north = +90 deg.
  const Eigen::Vector3d rpy_enu = RpyFromRotation(R_enu_flu);
  EXPECT_NEAR(rpy_enu[0], 0.0, 1e-15);
  EXPECT_NEAR(rpy_enu[1], 0.0, 1e-15);
  EXPECT_NEAR(rpy_enu[2], kPi / 2, 1e-15);
  const Eigen::Vector3d fwd = R_enu_flu * Eigen::Vector3d::UnitX();
  ExpectExactlyEqual(fwd, {0, 1, 0});  // north in ENU
  // And back: ENU yaw 0 (facing east) is NED yaw +90 deg.
  const Eigen::Vector3d rpy_ned = RpyFromRotation(NedFrdFromEnuFlu(Eigen::Matrix3d::Identity()));
  EXPECT_NEAR(rpy_ned[2], kPi / 2, 1e-15);
}

TEST(Frames, WrapAngleBoundaries) {
  EXPECT_EQ(WrapAngle(kPi), kPi);
  EXPECT_EQ(WrapAngle(-kPi), kPi);  // the interval is (-pi, pi]
  EXPECT_EQ(WrapAngle(3 * kPi), kPi);
  EXPECT_EQ(WrapAngle(-3 * kPi), kPi);
  EXPECT_EQ(WrapAngle(5 * kPi), kPi);
  EXPECT_EQ(WrapAngle(0.0), 0.0);
  EXPECT_EQ(WrapAngle(2 * kPi), 0.0);
  EXPECT_NEAR(WrapAngle(7.0), 7.0 - 2 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(kPi + 0.25), -kPi + 0.25, 1e-15);
  // Just inside -pi stays just inside.
  const double just_inside = std::nextafter(-kPi, 0.0);
  EXPECT_GT(WrapAngle(just_inside), -kPi);
  EXPECT_LT(WrapAngle(just_inside), -kPi + 1e-15);
  Rng rng(5);
  for (int k = 0; k < 10000; ++k) {
    const double a = rng.Uniform(-1e3, 1e3);
    const double w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    const double turns = (a - w) / (2 * kPi);
    EXPECT_NEAR(turns, std::round(turns), 1e-12) << a;
  }
}

TEST(Frames, WrapAngleLeavesInRangeValuesUnchanged) {
  // Representable exactly through (a + pi) - pi: unchanged bit for bit.
  for (double a : {0.5, -0.5, 1.0, -1.0, 2.0, -2.0, 3.0, -3.0}) EXPECT_EQ(WrapAngle(a), a);
}

TEST(Frames, WrapAngleKeepsSmallAnglesExactly) {
  // An angle already in (-pi, pi] must come back unchanged, with its relative
  // precision: a 1e-10 rad heading error is 1e-10, not 1.00000008e-10.
  for (double a : {1e-3, -1e-3, 0.1, -0.1, 1e-10, -1e-10, 1e-20, std::numeric_limits<double>::denorm_min()})
    EXPECT_EQ(WrapAngle(a), a) << "WrapAngle(" << a << ") = " << WrapAngle(a);
  EXPECT_EQ(WrapAngle(std::nextafter(kPi, 0.0)), std::nextafter(kPi, 0.0));
}

}  // namespace
}  // namespace fathom::frames
