// Property and reference tests of fathom/math/fossen.h and tests/support/fossen_reference.h.
// Every property test also asserts that the quantity it checks is non-trivial (non-zero
// matrices, known signs and magnitudes), so a zero or sign-flipped implementation fails.
#include "fathom/math/fossen.h"

#include <cmath>
#include <random>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "support/fossen_reference.h"

namespace fathom {
namespace math {
namespace {

using test_support::BodyCurrent;
using test_support::IntegratePlanar3Dof;
using test_support::IntegrateReference;
using test_support::Planar3DofAcceleration;
using test_support::Planar3DofModel;
using test_support::ReferenceState;
using test_support::ZeroCurrent;
using test_support::ZeroTau;

constexpr double kPi = 3.14159265358979323846;
constexpr double kGravity = 9.81;

// ---------------------------------------------------------------------------------------
// Helpers

class Rng {
 public:
  explicit Rng(unsigned seed) : gen_(seed) {}
  double Uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(gen_); }
  Eigen::Vector3d Vec3(double s = 1.0) { return {Uniform(-s, s), Uniform(-s, s), Uniform(-s, s)}; }
  Vector6d Vec6(double s = 1.0) {
    Vector6d v;
    for (int i = 0; i < 6; ++i) v(i) = Uniform(-s, s);
    return v;
  }
  // Symmetric positive definite with sizeable off-diagonal terms.
  template <int N>
  Eigen::Matrix<double, N, N> Spd(double scale) {
    Eigen::Matrix<double, N, N> a;
    for (int i = 0; i < N; ++i)
      for (int j = 0; j < N; ++j) a(i, j) = Uniform(-1.0, 1.0);
    Eigen::Matrix<double, N, N> spd = scale * (a * a.transpose());
    spd += 0.1 * scale * Eigen::Matrix<double, N, N>::Identity();
    return spd;
  }

 private:
  std::mt19937 gen_;
};

template <typename A, typename B>
::testing::AssertionResult MatrixNear(const A& actual, const B& expected, double rel_tol) {
  const double scale = std::max(1.0, expected.norm());
  const double err = (actual - expected).norm();
  if (err <= rel_tol * scale) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "error " << err << " > " << rel_tol << " * " << scale
                                       << "\nactual:\n" << actual << "\nexpected:\n" << expected;
}

// BlueROV2 Heavy (VEHICLES.md, thesis Table 3.3 + thesis stack values).
struct BlueRov {
  double m = 11.5, Ixx = 0.21, Iyy = 0.245, Iz = 0.245;
  double Xudot = -27.08, Yvdot = -25.95, Zwdot = -29.9081, Kpdot = -1.0, Mqdot = -1.0,
         Nrdot = -1.0;
  double Xu = -1.17, Yv = -1.17, Zw = -1.113, Kp = -0.5, Mq = -0.5, Nr = -0.5;
  double Xuu = -46.27, Yvv = -46.27, Zww = -50.278, Kpp = -1.0, Mqq = -1.0, Nrr = -1.0;

  double m_u() const { return m - Xudot; }
  double m_v() const { return m - Yvdot; }
  double m_r() const { return Iz - Nrdot; }

  // r_g = r_b = 0, W = B (neutral, no restoring moment).
  FossenModel Model(bool quadratic = true) const {
    FossenModel model;
    model.M_RB =
        RigidBodyMass(m, Eigen::Vector3d::Zero(), Eigen::Vector3d(Ixx, Iyy, Iz).asDiagonal());
    Vector6d dots;
    dots << Xudot, Yvdot, Zwdot, Kpdot, Mqdot, Nrdot;
    model.M_A = DiagonalAddedMass(dots);
    Vector6d lin;
    lin << Xu, Yv, Zw, Kp, Mq, Nr;
    model.D_lin = lin.asDiagonal();
    Vector6d quad;
    quad << Xuu, Yvv, Zww, Kpp, Mqq, Nrr;
    if (quadratic) model.D_quad = DiagonalQuadratic(quad);
    model.W = model.B = m * kGravity;
    return model;
  }
};

// ---------------------------------------------------------------------------------------
// Kinematics

TEST(Skew, IsCrossProductAndSkewSymmetric) {
  Eigen::Matrix3d expected;
  expected << 0, -3, 2, 3, 0, -1, -2, 1, 0;
  EXPECT_EQ(Skew(Eigen::Vector3d(1, 2, 3)), expected);
  Rng rng(1);
  for (int i = 0; i < 100; ++i) {
    const Eigen::Vector3d a = rng.Vec3(3.0), b = rng.Vec3(3.0);
    EXPECT_TRUE(MatrixNear(Skew(a) * b, a.cross(b), 1e-14));
    EXPECT_EQ(Skew(a).transpose(), -Skew(a));
  }
}

TEST(Rzyx, IsOrthonormalWithDeterminantOne) {
  Rng rng(2);
  for (int i = 0; i < 100; ++i) {
    const double roll = rng.Uniform(-kPi, kPi), pitch = rng.Uniform(-1.5, 1.5),
                 yaw = rng.Uniform(-kPi, kPi);
    const Eigen::Matrix3d r = Rzyx(roll, pitch, yaw);
    EXPECT_TRUE(MatrixNear(r.transpose() * r, Eigen::Matrix3d::Identity(), 1e-14));
    EXPECT_NEAR(r.determinant(), 1.0, 1e-14);
    // Composition order Rz(yaw) Ry(pitch) Rx(roll).
    const Eigen::Matrix3d composed =
        (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
         Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
            .toRotationMatrix();
    EXPECT_TRUE(MatrixNear(r, composed, 1e-14));
  }
}

TEST(Rzyx, KnownRotations) {
  // Yaw +90 deg (clockwise seen from above in NED): body forward points east.
  EXPECT_TRUE(MatrixNear(Rzyx(0, 0, kPi / 2) * Eigen::Vector3d::UnitX(),
                         Eigen::Vector3d::UnitY(), 1e-15));
  // Pitch +90 deg is nose up: body forward points up = NED -z.
  EXPECT_TRUE(MatrixNear(Rzyx(0, kPi / 2, 0) * Eigen::Vector3d::UnitX(),
                         -Eigen::Vector3d::UnitZ(), 1e-15));
  // Roll +90 deg is starboard down: body starboard points down = NED +z.
  EXPECT_TRUE(MatrixNear(Rzyx(kPi / 2, 0, 0) * Eigen::Vector3d::UnitY(),
                         Eigen::Vector3d::UnitZ(), 1e-15));
}

TEST(Tzyx, IdentityAtLevelAndConsistentWithRotationRate) {
  EXPECT_EQ(Tzyx(0, 0), Eigen::Matrix3d::Identity());
  // R_dot = R S(omega) with Theta_dot = T omega, checked by central differences.
  Rng rng(3);
  for (int i = 0; i < 50; ++i) {
    const Eigen::Vector3d theta(rng.Uniform(-kPi, kPi), rng.Uniform(-1.3, 1.3),
                                rng.Uniform(-kPi, kPi));
    const Eigen::Vector3d omega = rng.Vec3(1.0);
    const Eigen::Vector3d theta_dot = Tzyx(theta(0), theta(1)) * omega;
    const double h = 1e-6;
    const Eigen::Vector3d tp = theta + h * theta_dot, tm = theta - h * theta_dot;
    const Eigen::Matrix3d r_dot =
        (Rzyx(tp(0), tp(1), tp(2)) - Rzyx(tm(0), tm(1), tm(2))) / (2 * h);
    EXPECT_TRUE(MatrixNear(r_dot, Rzyx(theta(0), theta(1), theta(2)) * Skew(omega), 1e-8));
  }
}

TEST(Tzyx, ThrowsAtGimbalLock) {
  EXPECT_THROW(Tzyx(0.3, kPi / 2), std::domain_error);
  EXPECT_THROW(Tzyx(0.3, -kPi / 2), std::domain_error);
  EXPECT_THROW(Tzyx(0.3, std::nan("")), std::domain_error);
  Vector6d eta = Vector6d::Zero();
  eta(4) = kPi / 2;
  EXPECT_THROW(Jacobian(eta), std::domain_error);
  EXPECT_NO_THROW(Tzyx(0.3, 1.57));
}

TEST(Jacobian, MapsBodyVelocityToNed) {
  Vector6d eta = Vector6d::Zero();
  eta(5) = kPi / 2;  // heading east
  Vector6d nu;
  nu << 1.0, 0.5, 0.2, 0.0, 0.0, 0.3;
  Vector6d eta_dot_expected;
  eta_dot_expected << -0.5, 1.0, 0.2, 0.0, 0.0, 0.3;  // starboard (0.5) points south
  EXPECT_TRUE(MatrixNear(Jacobian(eta) * nu, eta_dot_expected, 1e-15));
}

// ---------------------------------------------------------------------------------------
// Rigid-body mass

TEST(RigidBodyMass, HandComputedExample) {
  // m = 2, r_g = (0.1, 0, 0.2), I_g = diag(1, 2, 3):
  // m S(r_g) = [0 -0.4 0; 0.4 0 -0.2; 0 0.2 0],
  // I_o = I_g + m (|r_g|^2 I - r_g r_g') = [1.08 0 -0.04; 0 2.1 0; -0.04 0 3.02].
  const Matrix6d mrb =
      RigidBodyMass(2.0, Eigen::Vector3d(0.1, 0.0, 0.2), Eigen::Vector3d(1, 2, 3).asDiagonal());
  Matrix6d expected;
  expected << 2.0, 0.0, 0.0, 0.0, 0.4, 0.0,
              0.0, 2.0, 0.0, -0.4, 0.0, 0.2,
              0.0, 0.0, 2.0, 0.0, -0.2, 0.0,
              0.0, -0.4, 0.0, 1.08, 0.0, -0.04,
              0.4, 0.0, -0.2, 0.0, 2.1, 0.0,
              0.0, 0.2, 0.0, -0.04, 0.0, 3.02;
  EXPECT_TRUE(MatrixNear(mrb, expected, 1e-15));
}

TEST(RigidBodyMass, SymmetricPositiveDefiniteAndEqualsCgTransform) {
  Rng rng(4);
  for (int i = 0; i < 100; ++i) {
    const double m = rng.Uniform(0.5, 50.0);
    const Eigen::Vector3d r_g = rng.Vec3(0.5);
    const Eigen::Matrix3d I_g = rng.Spd<3>(1.0);
    const Matrix6d mrb = RigidBodyMass(m, r_g, I_g);
    EXPECT_EQ(mrb, mrb.transpose());
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(mrb);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
    // Independent route (Fossen's H-matrix, MSS rbody.m): M_CO = H' M_CG H,
    // H = [I S(r_g)'; 0 I].
    Matrix6d h = Matrix6d::Identity();
    h.topRightCorner<3, 3>() = Skew(r_g).transpose();
    Matrix6d m_cg = Matrix6d::Zero();
    m_cg.topLeftCorner<3, 3>() = m * Eigen::Matrix3d::Identity();
    m_cg.bottomRightCorner<3, 3>() = I_g;
    EXPECT_TRUE(MatrixNear(mrb, h.transpose() * m_cg * h, 1e-13));
  }
}

// ---------------------------------------------------------------------------------------
// Coriolis

::testing::AssertionResult SkewAndNoWork(const Matrix6d& c, const Vector6d& nu) {
  const double scale = c.norm();
  if (!(scale > 1e-3)) return ::testing::AssertionFailure() << "C is (near) zero: " << scale;
  const double asym = (c + c.transpose()).norm();
  if (asym > 1e-12 * scale)
    return ::testing::AssertionFailure() << "C + C' = " << asym << " (|C| = " << scale << ")";
  const double work = nu.dot(c * nu);
  if (std::abs(work) > 1e-12 * scale * nu.squaredNorm())
    return ::testing::AssertionFailure() << "nu' C nu = " << work;
  return ::testing::AssertionSuccess();
}

TEST(Coriolis, RigidBodyIsSkewSymmetricAndDoesNoWork) {
  Rng rng(5);
  for (int i = 0; i < 200; ++i) {
    const Matrix6d mrb =
        RigidBodyMass(rng.Uniform(1.0, 30.0), rng.Vec3(0.3), rng.Spd<3>(2.0));
    const Vector6d nu = rng.Vec6(2.0);
    EXPECT_TRUE(SkewAndNoWork(CoriolisFromMass(mrb, nu), nu));
  }
}

TEST(Coriolis, RigidBodyMatchesNewtonEulerAboutCo) {
  // C_RB(nu) nu = [ m (w x v + w x (w x r_g)) ; w x (I_o w) + m r_g x (w x v) ].
  Rng rng(6);
  for (int i = 0; i < 100; ++i) {
    const double m = rng.Uniform(1.0, 30.0);
    const Eigen::Vector3d r_g = rng.Vec3(0.3);
    const Eigen::Matrix3d I_g = rng.Spd<3>(2.0);
    const Matrix6d mrb = RigidBodyMass(m, r_g, I_g);
    const Eigen::Matrix3d I_o = mrb.bottomRightCorner<3, 3>();
    const Vector6d nu = rng.Vec6(2.0);
    const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();
    Vector6d expected;
    expected.head<3>() = m * (w.cross(v) + w.cross(w.cross(r_g)));
    expected.tail<3>() = w.cross(I_o * w) + m * r_g.cross(w.cross(v));
    EXPECT_TRUE(MatrixNear(CoriolisFromMass(mrb, nu) * nu, expected, 1e-12));
  }
}

TEST(Coriolis, AddedMassFullMatrixIsSkewSymmetricAndDoesNoWork) {
  Rng rng(7);
  for (int i = 0; i < 200; ++i) {
    const Matrix6d ma = rng.Spd<6>(10.0);  // dense: all 36 entries non-zero
    ASSERT_GT(std::abs(ma(0, 5)), 0.0);
    const Vector6d nu_r = rng.Vec6(1.5);
    EXPECT_TRUE(SkewAndNoWork(CoriolisFromMass(ma, nu_r), nu_r));
  }
}

TEST(Coriolis, UsesOnlySymmetricPartOfMass) {
  Rng rng(8);
  const Matrix6d sym = rng.Spd<6>(5.0);
  Matrix6d a;
  for (int j = 0; j < 6; ++j) a.col(j) = rng.Vec6(1.0);
  const Matrix6d anti = a - a.transpose();
  ASSERT_GT(anti.norm(), 1.0);
  const Vector6d nu = rng.Vec6(1.0);
  EXPECT_TRUE(MatrixNear(CoriolisFromMass(sym + anti, nu), CoriolisFromMass(sym, nu), 1e-14));
  EXPECT_TRUE(SkewAndNoWork(CoriolisFromMass(sym + anti, nu), nu));
}

TEST(Coriolis, DiagonalAddedMassMatchesFossenExpansion) {
  const double Xudot = -27.08, Yvdot = -25.95, Zwdot = -29.9, Kpdot = -1.1, Mqdot = -1.3,
               Nrdot = -0.9;
  Vector6d dots;
  dots << Xudot, Yvdot, Zwdot, Kpdot, Mqdot, Nrdot;
  const Matrix6d ma = DiagonalAddedMass(dots);
  EXPECT_DOUBLE_EQ(ma(0, 0), 27.08);
  const double u = 0.7, v = -0.4, w = 0.2, p = 0.1, q = -0.3, r = 0.5;
  Vector6d nu;
  nu << u, v, w, p, q, r;
  Matrix6d expected;
  expected << 0, 0, 0, 0, -Zwdot * w, Yvdot * v,
              0, 0, 0, Zwdot * w, 0, -Xudot * u,
              0, 0, 0, -Yvdot * v, Xudot * u, 0,
              0, -Zwdot * w, Yvdot * v, 0, -Nrdot * r, Mqdot * q,
              Zwdot * w, 0, -Xudot * u, Nrdot * r, 0, -Kpdot * p,
              -Yvdot * v, Xudot * u, 0, -Mqdot * q, Kpdot * p, 0;
  EXPECT_TRUE(MatrixNear(CoriolisFromMass(ma, nu), expected, 1e-15));
  // Munk moment: a body moving forward with a sway component yaws. Moment on the body
  // N = -(C_A nu)_5 = (Yvdot - Xudot) u v + (Mqdot - Kpdot) p q = -0.3164 + 0.006.
  EXPECT_NEAR(-(CoriolisFromMass(ma, nu) * nu)(5),
              (Yvdot - Xudot) * u * v + (Mqdot - Kpdot) * p * q, 1e-14);
  EXPECT_NEAR(-(CoriolisFromMass(ma, nu) * nu)(5), -0.3104, 1e-12);
}

// ---------------------------------------------------------------------------------------
// Damping

TEST(Damping, ZeroRelativeVelocityGivesZeroForce) {
  Rng rng(9);
  Matrix6d d_lin;
  Matrix6x36d d_quad;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) d_lin(i, j) = rng.Uniform(-10, 10);
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 36; ++j) d_quad(i, j) = rng.Uniform(-10, 10);
  EXPECT_EQ(LinearDamping(d_lin, Vector6d::Zero()), Vector6d::Zero());
  EXPECT_EQ(QuadraticDamping(d_quad, Vector6d::Zero()), Vector6d::Zero());
  // ...but not for a non-zero one (the coefficients are really used).
  const Vector6d nu = rng.Vec6(1.0);
  EXPECT_GT(LinearDamping(d_lin, nu).norm(), 1e-3);
  EXPECT_GT(QuadraticDamping(d_quad, nu).norm(), 1e-3);
}

TEST(Damping, NegativeDiagonalCoefficientsDissipatePower) {
  Rng rng(10);
  for (int trial = 0; trial < 1000; ++trial) {
    Vector6d lin, quad;
    for (int i = 0; i < 6; ++i) {
      lin(i) = rng.Uniform(-20.0, -0.01);
      quad(i) = rng.Uniform(-50.0, -0.01);
    }
    const Vector6d nu_r = rng.Vec6(2.0);
    const Vector6d tau =
        LinearDamping(Matrix6d(lin.asDiagonal()), nu_r) + QuadraticDamping(DiagonalQuadratic(quad), nu_r);
    double expected_power = 0.0;
    for (int i = 0; i < 6; ++i)
      expected_power += lin(i) * nu_r(i) * nu_r(i) + quad(i) * std::pow(std::abs(nu_r(i)), 3);
    const double power = nu_r.dot(tau);
    EXPECT_LT(power, 0.0);
    EXPECT_NEAR(power, expected_power, 1e-12 * std::abs(expected_power));
    // Each component opposes its own velocity.
    for (int i = 0; i < 6; ++i) EXPECT_LT(tau(i) * nu_r(i), 0.0);
  }
}

TEST(Damping, DiagonalQuadraticIsNuTimesAbsNu) {
  Vector6d coeff;
  coeff << -46.27, -46.27, -50.278, -1.0, -2.0, -3.0;
  Vector6d nu;
  nu << 0.5, -0.4, 0.3, -0.2, 0.1, -1.5;
  Vector6d expected;
  for (int i = 0; i < 6; ++i) expected(i) = coeff(i) * nu(i) * std::abs(nu(i));
  EXPECT_TRUE(MatrixNear(QuadraticDamping(DiagonalQuadratic(coeff), nu), expected, 1e-15));
  EXPECT_NEAR(expected(0), -11.5675, 1e-12);  // -46.27 * 0.25: drag opposes +u
  EXPECT_GT(expected(1), 0.0);                 // and +Y for -v
  const Matrix6x36d d = DiagonalQuadratic(coeff);
  EXPECT_EQ(d(0, 0), coeff(0));    // xUabsU
  EXPECT_EQ(d(1, 7), coeff(1));    // yVabsV
  EXPECT_EQ(d(5, 35), coeff(5));   // nRabsR
  EXPECT_EQ(d.cwiseAbs().sum(), coeff.cwiseAbs().sum());  // nothing else set
}

TEST(Damping, QuadraticLayoutMatchesGzSimNames) {
  // gz-sim: <{f}{J}abs{K}> multiplies nu_J |nu_K| in force f; here D_quad(f, 6 J + K).
  Vector6d nu;
  nu << 2.0, -0.5, 0.25, 0.1, -0.2, 0.3;
  Matrix6x36d d = Matrix6x36d::Zero();
  d(0, QuadraticIndex(0, 1)) = -3.0;  // xUabsV: X = -3 u |v| = -3 * 2 * 0.5 = -3
  Vector6d expected = Vector6d::Zero();
  expected(0) = -3.0;  // (v |u| would give +3)
  EXPECT_TRUE(MatrixNear(QuadraticDamping(d, nu), expected, 1e-15));

  d.setZero();
  d(1, QuadraticIndex(2, 0)) = 4.0;  // yWabsU: Y = 4 w |u| = 4 * 0.25 * 2 = 2
  d(5, QuadraticIndex(5, 1)) = -2.0;  // nRabsV: N = -2 r |v| = -2 * 0.3 * 0.5 = -0.3
  expected.setZero();
  expected(1) = 2.0;
  expected(5) = -0.3;
  EXPECT_EQ(QuadraticIndex(2, 0), 12);
  EXPECT_EQ(QuadraticIndex(5, 1), 31);
  EXPECT_TRUE(MatrixNear(QuadraticDamping(d, nu), expected, 1e-15));
}

TEST(Damping, LinearCrossTermLayout) {
  Matrix6d d = Matrix6d::Zero();
  d(1, 5) = -2.5;  // Yr (gz-sim <yR>): Y = Yr r
  Vector6d nu = Vector6d::Zero();
  nu(5) = 0.4;
  Vector6d expected = Vector6d::Zero();
  expected(1) = -1.0;
  EXPECT_TRUE(MatrixNear(LinearDamping(d, nu), expected, 1e-15));
}

// ---------------------------------------------------------------------------------------
// Restoring

TEST(Restoring, NeutralWithCoincidentCentresIsZero) {
  Rng rng(11);
  for (int i = 0; i < 100; ++i) {
    const double w = rng.Uniform(10.0, 500.0);
    const Eigen::Vector3d r = rng.Vec3(0.2);
    const Vector6d g = Restoring(w, w, r, r, rng.Uniform(-kPi, kPi), rng.Uniform(-1.5, 1.5));
    EXPECT_LE(g.norm(), 1e-13 * w);
  }
}

TEST(Restoring, MatchesVectorFormForRandomBodies) {
  // g = -[f_g + f_b; r_g x f_g + r_b x f_b], f_g = R' [0 0 W], f_b = -R' [0 0 B]
  // (Fossen 2011 eq. 4.5); independent of yaw.
  Rng rng(12);
  for (int i = 0; i < 100; ++i) {
    const double w = rng.Uniform(10.0, 500.0), b = rng.Uniform(10.0, 500.0);
    const Eigen::Vector3d r_g = rng.Vec3(0.3), r_b = rng.Vec3(0.3);
    const double roll = rng.Uniform(-kPi, kPi), pitch = rng.Uniform(-1.5, 1.5),
                 yaw = rng.Uniform(-kPi, kPi);
    const Eigen::Matrix3d rt = Rzyx(roll, pitch, yaw).transpose();
    const Eigen::Vector3d f_g = rt * Eigen::Vector3d(0, 0, w);
    const Eigen::Vector3d f_b = rt * Eigen::Vector3d(0, 0, -b);
    Vector6d expected;
    expected.head<3>() = -(f_g + f_b);
    expected.tail<3>() = -(r_g.cross(f_g) + r_b.cross(f_b));
    EXPECT_TRUE(MatrixNear(Restoring(w, b, r_g, r_b, roll, pitch), expected, 1e-13));
  }
}

TEST(Restoring, CobAboveCogRightsRollAndPitch) {
  const BlueRov rov;
  const double w = rov.m * kGravity;
  const double h = 0.02;  // CoB 2 cm above CoG (VEHICLES.md assumption)
  const Eigen::Vector3d r_g = Eigen::Vector3d::Zero(), r_b(0.0, 0.0, -h);
  const double roll = 0.3;
  const Vector6d g_roll = Restoring(w, w, r_g, r_b, roll, 0.0);
  // g on the left: +g(3) is a negative (righting) moment on the body for positive roll.
  EXPECT_GT(g_roll(3), 0.0);
  EXPECT_NEAR(g_roll(3), (r_g.z() - r_b.z()) * w * std::sin(roll), 1e-12 * w);
  EXPECT_NEAR(g_roll(3), 0.666782, 1e-6);  // 0.02 * 112.815 * sin(0.3)
  EXPECT_LE(g_roll.head<3>().norm(), 1e-13 * w);
  EXPECT_NEAR(g_roll(4), 0.0, 1e-15);
  EXPECT_NEAR(g_roll(5), 0.0, 1e-15);

  const double pitch = -0.2;  // nose down
  const Vector6d g_pitch = Restoring(w, w, r_g, r_b, 0.0, pitch);
  EXPECT_LT(g_pitch(4), 0.0);  // moment on body -g(4) > 0: pitches the nose back up
  EXPECT_NEAR(g_pitch(4), h * w * std::sin(pitch), 1e-12 * w);

  // The same through the equation of motion, at rest: p_dot < 0 with the exact magnitude.
  FossenModel model = rov.Model();
  model.r_g = r_g;
  model.r_b = r_b;
  Vector6d eta = Vector6d::Zero();
  eta(3) = roll;
  eta(5) = 1.0;  // yaw does not matter
  const Vector6d nu_dot = Acceleration(model, eta, Vector6d::Zero(), Vector6d::Zero(),
                                       Vector6d::Zero());
  EXPECT_LT(nu_dot(3), 0.0);
  EXPECT_NEAR(nu_dot(3), -h * w * std::sin(roll) / (rov.Ixx - rov.Kpdot), 1e-12);
  EXPECT_LE(nu_dot.head<3>().norm(), 1e-12);
}

TEST(Restoring, HeavyBodySinksAndLightBodyRises) {
  const BlueRov rov;
  FossenModel model = rov.Model();
  model.W = rov.m * kGravity;
  model.B = model.W - 5.0;  // 5 N negatively buoyant
  const Vector6d g = Restoring(model.W, model.B, model.r_g, model.r_b, 0.0, 0.0);
  EXPECT_NEAR(g(2), -5.0, 1e-12);
  Vector6d nu_dot =
      Acceleration(model, Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero());
  EXPECT_NEAR(nu_dot(2), 5.0 / (rov.m - rov.Zwdot), 1e-13);  // +w is down: it sinks
  model.B = model.W + 5.0;
  nu_dot =
      Acceleration(model, Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero());
  EXPECT_NEAR(nu_dot(2), -5.0 / (rov.m - rov.Zwdot), 1e-13);
}

// ---------------------------------------------------------------------------------------
// Equation of motion

TEST(Acceleration, SurgeForceFromRestAndDampingDecelerates) {
  const BlueRov rov;
  const FossenModel model = rov.Model();
  Vector6d tau = Vector6d::Zero();
  tau(0) = 10.0;
  Vector6d nu_dot = Acceleration(model, Vector6d::Zero(), Vector6d::Zero(), Vector6d::Zero(), tau);
  EXPECT_NEAR(nu_dot(0), 10.0 / 38.58, 1e-14);
  EXPECT_LE(nu_dot.tail<5>().norm(), 1e-14);

  Vector6d nu = Vector6d::Zero();
  nu(0) = 0.5;
  nu_dot = Acceleration(model, Vector6d::Zero(), nu, Vector6d::Zero(), Vector6d::Zero());
  EXPECT_NEAR(nu_dot(0), (rov.Xu * 0.5 + rov.Xuu * 0.25) / rov.m_u(), 1e-14);
  EXPECT_LT(nu_dot(0), 0.0);
}

TEST(Acceleration, DriftingWithTheCurrentFeelsNoForce) {
  const BlueRov rov;
  FossenModel model = rov.Model();
  model.r_g = Eigen::Vector3d(0.01, -0.02, 0.03);  // CoG offset must not matter with w = 0
  model.r_b = model.r_g;
  Vector6d nu_c = Vector6d::Zero();
  nu_c.head<3>() = Eigen::Vector3d(0.3, -0.2, 0.1);
  Vector6d eta;
  eta << 1, 2, 3, 0.2, -0.1, 0.7;
  const Vector6d nu_dot = Acceleration(model, eta, nu_c, nu_c, Vector6d::Zero());
  EXPECT_LE(nu_dot.norm(), 1e-15);
  // Whereas a vehicle at rest in the same current is pushed along it.
  const Vector6d push = Acceleration(model, eta, Vector6d::Zero(), nu_c, Vector6d::Zero());
  EXPECT_GT(push(0), 0.0);
  EXPECT_LT(push(1), 0.0);
  EXPECT_GT(push(2), 0.0);
}

TEST(Acceleration, PlanarRestrictionEqualsThesis3Dof) {
  const BlueRov rov;
  const FossenModel model = rov.Model();
  Rng rng(13);
  for (int i = 0; i < 500; ++i) {
    const double u = rng.Uniform(-1.5, 1.5), v = rng.Uniform(-1.0, 1.0),
                 r = rng.Uniform(-1.0, 1.0);
    const Eigen::Vector3d tau3(rng.Uniform(-80, 80), rng.Uniform(-80, 80), rng.Uniform(-10, 10));
    Vector6d eta;
    eta << rng.Uniform(-10, 10), rng.Uniform(-10, 10), rng.Uniform(0, 5), 0.0, 0.0,
        rng.Uniform(-kPi, kPi);
    Vector6d nu;
    nu << u, v, 0.0, 0.0, 0.0, r;
    Vector6d tau = Vector6d::Zero();
    tau(0) = tau3(0);
    tau(1) = tau3(1);
    tau(5) = tau3(2);
    const Vector6d nu_dot = Acceleration(model, eta, nu, Vector6d::Zero(), tau);
    const Eigen::Vector3d expected =
        Planar3DofAcceleration(rov.m_u(), rov.m_v(), rov.m_r(), rov.Xu, rov.Xuu, rov.Yv,
                               rov.Yvv, rov.Nr, rov.Nrr, Eigen::Vector3d(u, v, r), tau3);
    EXPECT_TRUE(MatrixNear(Eigen::Vector3d(nu_dot(0), nu_dot(1), nu_dot(5)), expected, 1e-12));
    // Heave, roll and pitch stay at rest: the planar subspace is invariant.
    EXPECT_LE(std::abs(nu_dot(2)) + std::abs(nu_dot(3)) + std::abs(nu_dot(4)), 1e-12);
  }
  // One hand-checked point, sign of every coupling term: u = 1, v = 0.5, r = 0.2.
  const Eigen::Vector3d a = Planar3DofAcceleration(38.58, 37.45, 1.245, -1.17, -46.27, -1.17,
                                                   -46.27, -0.5, -1.0,
                                                   Eigen::Vector3d(1.0, 0.5, 0.2),
                                                   Eigen::Vector3d(0, 0, 0));
  EXPECT_NEAR(a(0), (37.45 * 0.5 * 0.2 - (1.17 + 46.27) * 1.0) / 38.58, 1e-14);
  EXPECT_NEAR(a(1), (-38.58 * 1.0 * 0.2 - (1.17 + 46.27 * 0.5) * 0.5) / 37.45, 1e-14);
  EXPECT_NEAR(a(2), ((38.58 - 37.45) * 0.5 - (0.5 + 0.2) * 0.2) / 1.245, 1e-14);
}

TEST(Acceleration, SolvesNonSymmetricAddedMass) {
  Rng rng(14);
  FossenModel model;
  model.M_RB = RigidBodyMass(10.0, rng.Vec3(0.1), rng.Spd<3>(0.5));
  model.M_A = rng.Spd<6>(3.0);
  model.M_A(0, 4) += 0.8;  // non-symmetric (e.g. identified) added mass
  model.M_A(3, 1) -= 0.5;
  model.D_lin = -Matrix6d::Identity();
  model.D_quad = DiagonalQuadratic(-Vector6d::Ones());
  model.W = 100.0;
  model.B = 98.0;
  model.r_b = Eigen::Vector3d(0, 0, -0.05);
  const Vector6d eta = rng.Vec6(0.5), nu = rng.Vec6(1.0), nu_c = rng.Vec6(0.2),
                 tau = rng.Vec6(20.0);
  const Vector6d nu_dot = Acceleration(model, eta, nu, nu_c, tau);
  const Vector6d rhs = EquationOfMotionRhs(model, eta, nu, nu_c, tau);
  EXPECT_TRUE(MatrixNear((model.M_RB + model.M_A) * nu_dot, rhs, 1e-12));
  EXPECT_GT(rhs.norm(), 1.0);
}

TEST(Acceleration, RhsIsTheThesisForm) {
  // rhs = tau - C_RB(nu) nu - C_A(nu_r) nu_r + D_lin nu_r + quad(nu_r) - g(eta).
  Rng rng(15);
  const BlueRov rov;
  FossenModel model = rov.Model();
  model.r_g = Eigen::Vector3d(0.0, 0.0, 0.02);
  model.B = model.W + 1.0;
  const Vector6d eta = rng.Vec6(0.5), nu = rng.Vec6(1.0), tau = rng.Vec6(20.0);
  Vector6d nu_c = Vector6d::Zero();
  nu_c.head<3>() = rng.Vec3(0.3);
  const Vector6d nu_r = nu - nu_c;
  const Vector6d expected = tau - CoriolisFromMass(model.M_RB, nu) * nu -
                            CoriolisFromMass(model.M_A, nu_r) * nu_r + model.D_lin * nu_r +
                            QuadraticDamping(model.D_quad, nu_r) -
                            Restoring(model.W, model.B, model.r_g, model.r_b, eta(3), eta(4));
  EXPECT_TRUE(MatrixNear(EquationOfMotionRhs(model, eta, nu, nu_c, tau), expected, 1e-14));
  // C_RB must be evaluated at nu, not nu_r: with a current the two differ.
  const Vector6d wrong = expected + CoriolisFromMass(model.M_RB, nu) * nu -
                         CoriolisFromMass(model.M_RB, nu_r) * nu_r;
  EXPECT_GT((wrong - expected).norm(), 1e-3);
}

TEST(SolveMass, ThrowsOnSingularOrNonFinite) {
  Matrix6d m = Matrix6d::Identity();
  m(2, 2) = 0.0;
  EXPECT_THROW(SolveMass(m, Vector6d::Ones()), std::domain_error);
  m = Matrix6d::Identity();
  m(1, 1) = std::nan("");
  EXPECT_THROW(SolveMass(m, Vector6d::Ones()), std::domain_error);
  EXPECT_TRUE(MatrixNear(SolveMass(2.0 * Matrix6d::Identity(), Vector6d::Ones()),
                         Vector6d::Constant(0.5), 1e-15));
}

TEST(KineticEnergy, HandValue) {
  Vector6d d;
  d << 2, 3, 4, 5, 6, 7;
  Vector6d nu;
  nu << 1, -1, 0.5, 0, 2, -0.5;
  // 0.5 (2 + 3 + 1 + 0 + 24 + 1.75)
  EXPECT_DOUBLE_EQ(KineticEnergy(Matrix6d(d.asDiagonal()), nu), 15.875);
}

// ---------------------------------------------------------------------------------------
// Reference integrator

TEST(Reference, FreeBodyConservesEnergyAndKirchhoffImpulse) {
  // No damping, forcing, restoring or current: the Kirchhoff equations. Kinetic energy,
  // the NED linear impulse R a1 and the angular impulse R a2 + p x R a1 are invariants
  // (a = M nu). Energy alone would hold for any skew C; the impulses pin C down.
  Rng rng(16);
  FossenModel model;
  model.M_RB = RigidBodyMass(11.5, Eigen::Vector3d(0.02, -0.01, 0.03), rng.Spd<3>(0.3));
  model.M_A = rng.Spd<6>(5.0);
  const Matrix6d m = model.M_RB + model.M_A;
  Vector6d eta0;
  eta0 << 0.5, -1.0, 2.0, 0.1, -0.2, 0.3;
  const Vector6d nu0 = rng.Vec6(0.8);
  const auto traj = IntegrateReference(model, eta0, nu0, 10.0, 1e-3, ZeroTau(), ZeroCurrent(), 100);
  ASSERT_EQ(traj.size(), 101u);
  auto impulses = [&](const ReferenceState& s, Eigen::Vector3d* lin, Eigen::Vector3d* ang) {
    const Vector6d a = m * s.nu;
    const Eigen::Matrix3d r = Rzyx(s.eta(3), s.eta(4), s.eta(5));
    *lin = r * a.head<3>();
    *ang = r * a.tail<3>() + s.eta.head<3>().cross(*lin);
  };
  Eigen::Vector3d lin0, ang0, lin, ang;
  impulses(traj.front(), &lin0, &ang0);
  const double e0 = KineticEnergy(m, nu0);
  ASSERT_GT(e0, 0.1);
  for (const ReferenceState& s : traj) {
    EXPECT_NEAR(KineticEnergy(m, s.nu), e0, 1e-9 * e0);
    impulses(s, &lin, &ang);
    EXPECT_TRUE(MatrixNear(lin, lin0, 1e-9));
    EXPECT_TRUE(MatrixNear(ang, ang0, 1e-9));
  }
  // The motion is not trivial: the body velocity really changed.
  EXPECT_GT((traj.back().nu - nu0).norm(), 0.05);
}

TEST(Reference, LinearDampingDecaysExponentially) {
  const BlueRov rov;
  const FossenModel model = rov.Model(/*quadratic=*/false);
  const double u0 = 0.8;
  Vector6d nu0 = Vector6d::Zero();
  nu0(0) = u0;
  const auto traj =
      IntegrateReference(model, Vector6d::Zero(), nu0, 10.0, 1e-3, ZeroTau(), ZeroCurrent(), 1000);
  ASSERT_EQ(traj.size(), 11u);
  const double tc = (rov.m - rov.Xudot) / (-rov.Xu);  // 32.97 s
  for (const ReferenceState& s : traj) {
    const double u = u0 * std::exp(-s.t / tc);
    EXPECT_NEAR(s.nu(0), u, 1e-9 * u);
    const double x = u0 * tc * (1.0 - std::exp(-s.t / tc));
    EXPECT_NEAR(s.eta(0), x, 1e-9 * std::max(x, 1e-3));
    EXPECT_LE(s.nu.tail<5>().norm() + s.eta.tail<5>().norm(), 1e-15);
  }
  EXPECT_DOUBLE_EQ(traj.back().t, 10.0);
  EXPECT_NEAR(traj.back().nu(0), 0.59072, 1e-5);  // 0.8 exp(-10 / 32.974)
}

TEST(Reference, TerminalVelocityIsRootOfDragBalance) {
  const BlueRov rov;
  const FossenModel model = rov.Model();
  for (double x_force : {20.0, -20.0, 80.0}) {
    const auto tau = [x_force](double, const Vector6d&, const Vector6d&) {
      Vector6d t = Vector6d::Zero();
      t(0) = x_force;
      return t;
    };
    const auto traj = IntegrateReference(model, Vector6d::Zero(), Vector6d::Zero(), 30.0, 1e-3,
                                         tau, ZeroCurrent(), 30000);
    ASSERT_EQ(traj.size(), 2u);
    // |X| + Xu u + Xuu u^2 = 0 for the speed; positive root, sign of X.
    const double a = rov.Xuu, b = rov.Xu, c = std::abs(x_force);
    const double speed = (-b - std::sqrt(b * b - 4 * a * c)) / (2 * a);
    ASSERT_GT(speed, 0.0);
    const double u_term = std::copysign(speed, x_force);
    EXPECT_NEAR(traj.back().nu(0), u_term, 1e-6 * speed);
    EXPECT_NEAR(x_force + rov.Xu * traj.back().nu(0) +
                    rov.Xuu * traj.back().nu(0) * std::abs(traj.back().nu(0)),
                0.0, 1e-5);
  }
  // X = 20 N gives about 0.645 m/s (hand value).
  EXPECT_NEAR((1.17 - std::sqrt(1.17 * 1.17 + 4 * 46.27 * 20)) / (2 * -46.27), 0.6450, 1e-3);
}

TEST(Reference, VehicleAtRestIsCarriedByTheCurrent) {
  const BlueRov rov;
  FossenModel model = rov.Model();
  model.D_lin *= 20.0;  // stiff damping so that 60 s is many time constants
  const Eigen::Vector3d v_c(0.3, 0.1, -0.05);
  Vector6d eta0 = Vector6d::Zero();
  eta0(5) = 0.7;
  const auto traj = IntegrateReference(model, eta0, Vector6d::Zero(), 60.0, 1e-2, ZeroTau(),
                                       [&](double) { return v_c; }, 6000);
  const ReferenceState& s = traj.back();
  const Eigen::Vector3d v_ned = Rzyx(s.eta(3), s.eta(4), s.eta(5)) * s.nu.head<3>();
  EXPECT_TRUE(MatrixNear(v_ned, v_c, 1e-6));
  EXPECT_LE(s.nu.tail<3>().norm(), 1e-6);
  EXPECT_TRUE(MatrixNear(BodyCurrent(s.eta, v_c), s.nu, 1e-6));
  // It moved downstream: north and east positive, upward (z negative).
  EXPECT_GT(s.eta(0), 10.0);
  EXPECT_GT(s.eta(1), 3.0);
  EXPECT_LT(s.eta(2), -1.0);
}

TEST(Reference, SixDofPlanarTrajectoryMatchesThesis3DofIntegration) {
  const BlueRov rov;
  const FossenModel model = rov.Model();
  Planar3DofModel p;
  p.m_u = rov.m_u();
  p.m_v = rov.m_v();
  p.m_r = rov.m_r();
  p.Xu = rov.Xu;
  p.Xuu = rov.Xuu;
  p.Yv = rov.Yv;
  p.Yvv = rov.Yvv;
  p.Nr = rov.Nr;
  p.Nrr = rov.Nrr;
  auto tau3 = [](double t) {
    return Eigen::Vector3d(30.0 * std::sin(0.3 * t), 10.0 * std::cos(0.5 * t), 1.0);
  };
  const auto tau6 = [&](double t, const Vector6d&, const Vector6d&) {
    const Eigen::Vector3d f = tau3(t);
    Vector6d out = Vector6d::Zero();
    out << f(0), f(1), 0.0, 0.0, 0.0, f(2);
    return out;
  };
  Vector6d eta0 = Vector6d::Zero();
  eta0 << 1.0, -2.0, 0.5, 0.0, 0.0, 0.4;
  Vector6d nu0 = Vector6d::Zero();
  nu0 << 0.3, -0.1, 0.0, 0.0, 0.0, 0.2;
  const auto traj = IntegrateReference(model, eta0, nu0, 20.0, 1e-3, tau6, ZeroCurrent(), 20000);
  Eigen::Matrix<double, 6, 1> s0;
  s0 << 1.0, -2.0, 0.4, 0.3, -0.1, 0.2;
  const Eigen::Matrix<double, 6, 1> s = IntegratePlanar3Dof(
      p, s0, 20.0, 1e-3, [&](double t, const Eigen::Matrix<double, 6, 1>&) { return tau3(t); });
  const ReferenceState& f = traj.back();
  Eigen::Matrix<double, 6, 1> six;
  six << f.eta(0), f.eta(1), f.eta(5), f.nu(0), f.nu(1), f.nu(5);
  EXPECT_TRUE(MatrixNear(six, s, 1e-9));
  EXPECT_NEAR(f.eta(2), 0.5, 1e-12);  // depth untouched
  EXPECT_GT(std::abs(f.eta(5) - 0.4), 1.0);  // it really turned
}

TEST(Reference, RejectsBadArguments) {
  const FossenModel model = BlueRov().Model();
  EXPECT_THROW(IntegrateReference(model, Vector6d::Zero(), Vector6d::Zero(), 1.0, 0.0, ZeroTau(),
                                  ZeroCurrent(), 1),
               std::invalid_argument);
  EXPECT_THROW(IntegrateReference(model, Vector6d::Zero(), Vector6d::Zero(), 1.0, 0.1, ZeroTau(),
                                  ZeroCurrent(), 0),
               std::invalid_argument);
}

}  // namespace
TEST(FossenMath, CoriolisForceIsTheMatrixTimesNu) {
  // CoriolisForce forms no matrix; it must equal CoriolisFromMass(M, nu) * nu,
  // for a full, non-symmetric M too (both use its symmetric part).
  Matrix6d M;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) M(i, j) = std::sin(1.0 + 7 * i + 3 * j) + (i == j ? 5.0 : 0.0);
  Vector6d nu;
  nu << 0.4, -0.3, 0.2, 0.15, -0.25, 0.35;
  const Vector6d a = CoriolisForce(M, nu), b = CoriolisFromMass(M, nu) * nu;
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(a(i), b(i), 1e-14 * (1 + std::fabs(b(i)))) << i;
  EXPECT_NEAR(nu.dot(a), 0.0, 1e-14);  // no work
}

}  // namespace math
}  // namespace fathom
