// fathom/math/fossen.h — pure math of the 6-DOF Fossen model (header-only, Eigen only).
//
// Conventions (marine, SNAME):
//   world frame  NED (x north, y east, z down);  body frame FRD (x forward, y starboard,
//   z down) with origin at the body origin CO (not necessarily the CoG);
//   eta = [x y z roll pitch yaw]   position of CO in NED [m], ZYX Euler angles [rad];
//   nu  = [u v w p q r]            body-frame linear [m/s] and angular [rad/s] velocity;
//   tau = [X Y Z K M N]            body-frame force [N] and moment about CO [N m].
//
// Equation of motion (thesis eq. 3.10, with current):
//   (M_RB + M_A) nu_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau,
//   nu_r = nu - nu_c.
// Coefficient signs follow Fossen/SNAME: added-mass derivatives (Xudot, ...) and damping
// derivatives (Xu, Xuu, ...) are NEGATIVE numbers. M_A itself is the physical, positive
// matrix M_A = -[Xudot ...]. The damping functions here return the hydrodynamic *force*
// tau_damp = -D(nu_r) nu_r, built directly from the negative derivatives, so it opposes
// motion and sits on the right-hand side.
//
// References: T. I. Fossen, "Handbook of Marine Craft Hydrodynamics and Motion Control",
// Wiley 2011 (equation numbers below refer to it); MSS toolbox (m2c.m, gvect.m).
#ifndef FATHOM_MATH_FOSSEN_H_
#define FATHOM_MATH_FOSSEN_H_

#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>

namespace fathom {
namespace math {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Matrix6x36d = Eigen::Matrix<double, 6, 36>;

// Below this |cos(pitch)| the Euler-angle rate transform is treated as singular.
constexpr double kEulerSingularityTolerance = 1e-9;

// Skew-symmetric cross-product matrix, S(a) b = a x b, S(a)' = -S(a) (Fossen 2011 §2.1).
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& a) {
  Eigen::Matrix3d s;
  s << 0.0, -a.z(), a.y(),
       a.z(), 0.0, -a.x(),
       -a.y(), a.x(), 0.0;
  return s;
}

// Rotation body (FRD) -> NED, R = Rz(yaw) Ry(pitch) Rx(roll) (Fossen 2011 eq. 2.18).
// v_NED = R v_body. Dimensionless, angles in rad.
inline Eigen::Matrix3d Rzyx(double roll, double pitch, double yaw) {
  const double cphi = std::cos(roll), sphi = std::sin(roll);
  const double cth = std::cos(pitch), sth = std::sin(pitch);
  const double cpsi = std::cos(yaw), spsi = std::sin(yaw);
  Eigen::Matrix3d r;
  r << cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth,
       spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi,
       -sth, cth * sphi, cth * cphi;
  return r;
}

// Euler-angle rate transform, [roll_dot pitch_dot yaw_dot] = T [p q r]
// (Fossen 2011 §2.2.1, MSS Tzyx.m). Singular at pitch = +-pi/2 (gimbal lock): throws
// std::domain_error when |cos(pitch)| < kEulerSingularityTolerance rather than
// returning huge numbers that would silently corrupt an integration.
inline Eigen::Matrix3d Tzyx(double roll, double pitch) {
  const double cth = std::cos(pitch);
  if (!(std::abs(cth) >= kEulerSingularityTolerance)) {  // also catches NaN
    throw std::domain_error("fathom::math::Tzyx: singular at pitch = +-pi/2 (pitch = " +
                            std::to_string(pitch) + " rad)");
  }
  const double cphi = std::cos(roll), sphi = std::sin(roll);
  const double tth = std::sin(pitch) / cth;
  Eigen::Matrix3d t;
  t << 1.0, sphi * tth, cphi * tth,
       0.0, cphi, -sphi,
       0.0, sphi / cth, cphi / cth;
  return t;
}

// 6-DOF kinematics eta_dot = J(eta) nu, J = diag(R(Theta), T(Theta))
// (Fossen 2011 §2.2.1). Throws std::domain_error at pitch = +-pi/2 (see Tzyx).
inline Matrix6d Jacobian(const Vector6d& eta) {
  Matrix6d j = Matrix6d::Zero();
  j.topLeftCorner<3, 3>() = Rzyx(eta(3), eta(4), eta(5));
  j.bottomRightCorner<3, 3>() = Tzyx(eta(3), eta(4));
  return j;
}

// Rigid-body mass matrix about CO (Fossen 2011 eq. 3.44):
//   M_RB = [ m I3        -m S(r_g) ]
//          [ m S(r_g)     I_o      ],   I_o = I_g - m S(r_g)^2  (parallel-axis theorem).
// m [kg]; r_g [m] = CoG relative to CO in body axes; I_g [kg m^2] = inertia tensor about
// the CoG in body axes (symmetric, positive definite).
inline Matrix6d RigidBodyMass(double m, const Eigen::Vector3d& r_g,
                              const Eigen::Matrix3d& I_g) {
  const Eigen::Matrix3d s = Skew(r_g);
  const Eigen::Matrix3d eye = Eigen::Matrix3d::Identity();
  Matrix6d mrb;
  mrb.topLeftCorner<3, 3>() = m * eye;
  mrb.topRightCorner<3, 3>() = -m * s;
  mrb.bottomLeftCorner<3, 3>() = m * s;
  // -S(r)^2 = |r|^2 I - r r', written so that the result is exactly symmetric (the LDLT
  // path of SolveMass and users comparing M == M' rely on it); I_g is symmetrized for the
  // same reason (an inertia tensor is symmetric, asymmetry can only be round-off).
  mrb.bottomRightCorner<3, 3>() =
      0.5 * (I_g + I_g.transpose()) + m * (r_g.squaredNorm() * eye - r_g * r_g.transpose());
  return mrb;
}

// Physical added-mass matrix from the diagonal SNAME derivatives
// [Xudot Yvdot Zwdot Kpdot Mqdot Nrdot] (negative numbers): M_A = -diag(...).
inline Matrix6d DiagonalAddedMass(const Vector6d& dot_derivatives) {
  return Matrix6d((-dot_derivatives).asDiagonal());
}

// Coriolis-centripetal matrix from a 6x6 inertia matrix (Fossen 2011 Thm 3.2, eq. 3.46
// for M_RB; eq. 6.43 for M_A; MSS m2c.m). With Ms = 0.5 (M + M') (only the symmetric
// part stores kinetic energy, 0.5 nu' M nu = 0.5 nu' Ms nu):
//   a1 = Ms11 nu1 + Ms12 nu2,  a2 = Ms21 nu1 + Ms22 nu2,
//   C(nu) = [ 0        -S(a1) ]
//           [ -S(a1)   -S(a2) ].
// C is skew-symmetric for every nu, hence nu' C(nu) nu = 0 (it does no work). Use
// C_RB = CoriolisFromMass(M_RB, nu) and C_A = CoriolisFromMass(M_A, nu_r).
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 6> CoriolisFromMassT(const Eigen::Matrix<Scalar, 6, 6>& M,
                                              const Eigen::Matrix<Scalar, 6, 1>& nu) {
  using Vec3 = Eigen::Matrix<Scalar, 3, 1>;
  const Eigen::Matrix<Scalar, 6, 6> ms = Scalar(0.5) * (M + M.transpose());
  const Vec3 nu1 = nu.template head<3>();
  const Vec3 nu2 = nu.template tail<3>();
  const Vec3 a1 = ms.template topLeftCorner<3, 3>() * nu1 + ms.template topRightCorner<3, 3>() * nu2;
  const Vec3 a2 = ms.template bottomLeftCorner<3, 3>() * nu1 + ms.template bottomRightCorner<3, 3>() * nu2;
  auto skew = [](const Vec3& a) {
    Eigen::Matrix<Scalar, 3, 3> k;
    k << Scalar(0), -a.z(), a.y(), a.z(), Scalar(0), -a.x(), -a.y(), a.x(), Scalar(0);
    return k;
  };
  Eigen::Matrix<Scalar, 6, 6> c = Eigen::Matrix<Scalar, 6, 6>::Zero();
  c.template topRightCorner<3, 3>() = -skew(a1);
  c.template bottomLeftCorner<3, 3>() = -skew(a1);
  c.template bottomRightCorner<3, 3>() = -skew(a2);
  return c;
}
inline Matrix6d CoriolisFromMass(const Matrix6d& M, const Vector6d& nu) {
  return CoriolisFromMassT<double>(M, nu);
}

// C(M, nu) nu without forming the matrix, for a1 = M11 nu1 + M12 nu2 and
// a2 = M21 nu1 + M22 nu2 of the symmetric part of M:
//   C nu = [-a1 x nu2; -a1 x nu1 - a2 x nu2]   (= CoriolisFromMass(M, nu) * nu).
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> CoriolisTimesNuT(const Eigen::Matrix<Scalar, 3, 1>& a1,
                                             const Eigen::Matrix<Scalar, 3, 1>& a2,
                                             const Eigen::Matrix<Scalar, 6, 1>& nu) {
  const Eigen::Matrix<Scalar, 3, 1> nu1 = nu.template head<3>(), nu2 = nu.template tail<3>();
  Eigen::Matrix<Scalar, 6, 1> c;
  c.template head<3>() = -a1.cross(nu2);
  c.template tail<3>() = -a1.cross(nu1) - a2.cross(nu2);
  return c;
}
// The same from ms = (M + M')/2 formed by the caller (once, for a constant M:
// the rigid-body and added mass): the same numbers, without forming it again.
inline Vector6d CoriolisForceSym(const Matrix6d& ms, const Vector6d& nu) {
  const Vector6d a = ms * nu;
  return CoriolisTimesNuT<double>(a.head<3>(), a.tail<3>(), nu);
}
inline Vector6d CoriolisForce(const Matrix6d& M, const Vector6d& nu) {
  const Matrix6d ms = 0.5 * (M + M.transpose());
  return CoriolisForceSym(ms, nu);
}

// Linear hydrodynamic damping force, tau_lin = D_lin nu_r [N, N m], where D_lin holds
// the SNAME linear derivatives with Fossen signs: D_lin(i, j) = d(force_i)/d(nu_j), e.g.
// D_lin(0,0) = Xu, D_lin(1,5) = Yr (gz-sim names xU, yR). Negative diagonal => the
// result opposes motion. This is -D_L nu_r of Fossen 2011 §6.4 (where D_L = -D_lin > 0).
inline Vector6d LinearDamping(const Matrix6d& D_lin, const Vector6d& nu_r) {
  return D_lin * nu_r;
}

// Column of the 6x36 quadratic-damping matrix holding the coefficient of
// nu_j * |nu_k| (j = signed velocity, k = velocity under abs), 0-based [u v w p q r].
// Same flattening as gz-sim's Hydrodynamics system, which stores <{f}{J}abs{K}> at
// index f*36 + j*6 + k of a 216-array; here row = f, column = 6 j + k.
constexpr int QuadraticIndex(int j, int k) { return 6 * j + k; }

// Quadratic ("abs") hydrodynamic damping force [N, N m]:
//   tau_quad(i) = sum_{j,k} D_quad(i, 6 j + k) * nu_r(j) * |nu_r(k)|
//               = D_quad * kron(nu_r, |nu_r|).
// Layout (same as gz-sim Hydrodynamics): row i = force component (x y z k m n), column
// 6 j + k = (signed velocity j, abs velocity k), each from U V W P Q R. So the SDF name
// <xUabsU> goes to (0, 0), <xUabsV> (force X, coefficient of u |v|) to (0, 1),
// <yVabsV> to (1, 7), <nRabsR> to (5, 35). Fossen signs (Xuu < 0) => opposes motion.
inline Vector6d QuadraticDamping(const Matrix6x36d& D_quad, const Vector6d& nu_r) {
  Eigen::Matrix<double, 36, 1> kron;
  const Vector6d abs_nu = nu_r.cwiseAbs();
  for (int j = 0; j < 6; ++j) kron.segment<6>(6 * j) = nu_r(j) * abs_nu;
  return D_quad * kron;
}

// 6x36 quadratic damping with only the diagonal terms nu_i |nu_i|:
// coefficients [Xuu Yvv Zww Kpp Mqq Nrr] (thesis's X_{|u|u} ..., gz-sim xUabsU ... nRabsR).
inline Matrix6x36d DiagonalQuadratic(const Vector6d& Xuu_Yvv_Zww_Kpp_Mqq_Nrr) {
  Matrix6x36d d = Matrix6x36d::Zero();
  for (int i = 0; i < 6; ++i) d(i, QuadraticIndex(i, i)) = Xuu_Yvv_Zww_Kpp_Mqq_Nrr(i);
  return d;
}

// Restoring forces g(eta) of a fully submerged body (Fossen 2011 eq. 4.6, MSS gvect.m),
// moments about CO in body axes. W = m g [N] weight, B = rho g V [N] buoyancy, r_g / r_b
// [m] = CoG / CoB relative to CO (FRD; "CoB above CoG" means z_b < z_g). g(eta) is on
// the LEFT of the equation of motion, so the generalized force on the body is -g(eta).
// Example: W = B, r_g = 0, r_b = (0, 0, -h): g(3) = h W cos(pitch) sin(roll) > 0 for
// roll > 0, i.e. a righting (negative) roll moment -g(3) on the body.
// Templated on the scalar (e.g. ceres::Jet for the identification in sysid/).
template <typename Scalar>
Eigen::Matrix<Scalar, 6, 1> RestoringT(const Scalar& W, const Scalar& B, const Eigen::Matrix<Scalar, 3, 1>& r_g,
                                       const Eigen::Matrix<Scalar, 3, 1>& r_b, const Scalar& roll,
                                       const Scalar& pitch) {
  using std::cos;
  using std::sin;
  const Scalar sphi = sin(roll), cphi = cos(roll);
  const Scalar sth = sin(pitch), cth = cos(pitch);
  const Eigen::Matrix<Scalar, 3, 1> wb = W * r_g - B * r_b;  // first moments (x_g W - x_b B, ...)
  Eigen::Matrix<Scalar, 6, 1> g;
  g << (W - B) * sth,
       -(W - B) * cth * sphi,
       -(W - B) * cth * cphi,
       -wb.y() * cth * cphi + wb.z() * cth * sphi,
       wb.z() * sth + wb.x() * cth * cphi,
       -wb.x() * cth * sphi - wb.y() * sth;
  return g;
}
inline Vector6d Restoring(double W, double B, const Eigen::Vector3d& r_g,
                          const Eigen::Vector3d& r_b, double roll, double pitch) {
  return RestoringT<double>(W, B, r_g, r_b, roll, pitch);
}

// Parameters of the 6-DOF model, all in body axes about CO (SI).
//   M_RB   rigid-body mass (RigidBodyMass), M_A physical added mass (positive definite,
//          = -[Xudot ...]; may be non-symmetric, only its symmetric part enters C_A),
//   D_lin  linear damping derivatives (Fossen signs, see LinearDamping),
//   D_quad quadratic damping derivatives (Fossen signs, layout see QuadraticDamping),
//   W, B   weight and buoyancy [N], r_g, r_b CoG and CoB relative to CO [m].
struct FossenModel {
  Matrix6d M_RB = Matrix6d::Identity();
  Matrix6d M_A = Matrix6d::Zero();
  Matrix6d D_lin = Matrix6d::Zero();
  Matrix6x36d D_quad = Matrix6x36d::Zero();
  double W = 0.0;
  double B = 0.0;
  Eigen::Vector3d r_g = Eigen::Vector3d::Zero();
  Eigen::Vector3d r_b = Eigen::Vector3d::Zero();
};

// Generalized force on the right-hand side of (M_RB + M_A) nu_dot = rhs (thesis eq. 3.10):
//   rhs = tau - C_RB(nu) nu - C_A(nu_r) nu_r + D_lin nu_r + quad(nu_r) - g(eta),
//   nu_r = nu - nu_c (nu_c = current velocity in body axes, normally angular part 0).
// Exposed separately so an adapter can reuse it with its own mass factorization.
inline Vector6d EquationOfMotionRhs(const FossenModel& model, const Vector6d& eta,
                                    const Vector6d& nu, const Vector6d& nu_c,
                                    const Vector6d& tau) {
  const Vector6d nu_r = nu - nu_c;
  return tau - CoriolisFromMass(model.M_RB, nu) * nu -
         CoriolisFromMass(model.M_A, nu_r) * nu_r + LinearDamping(model.D_lin, nu_r) +
         QuadraticDamping(model.D_quad, nu_r) -
         Restoring(model.W, model.B, model.r_g, model.r_b, eta(3), eta(4));
}

// Solves M x = rhs for the 6x6 system inertia. LDLT when M is symmetric and the
// factorization is positive (the usual case), partial-pivot LU otherwise (non-symmetric
// M_A). Throws std::domain_error when M is singular or not finite.
inline Vector6d SolveMass(const Matrix6d& M, const Vector6d& rhs) {
  if (!M.allFinite()) throw std::domain_error("fathom::math::SolveMass: M not finite");
  const double scale = M.cwiseAbs().maxCoeff();
  if (!(scale > 0.0)) throw std::domain_error("fathom::math::SolveMass: M is zero");
  if ((M - M.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * scale) {
    const Eigen::LDLT<Matrix6d> ldlt(M);
    if (ldlt.info() == Eigen::Success && ldlt.isPositive() &&
        ldlt.vectorD().minCoeff() > 1e-13 * scale) {
      return ldlt.solve(rhs);
    }
  }
  const Eigen::PartialPivLU<Matrix6d> lu(M);
  if (!(lu.rcond() > 1e-13)) {
    throw std::domain_error("fathom::math::SolveMass: singular system inertia M_RB + M_A");
  }
  return lu.solve(rhs);
}

// Body-frame acceleration nu_dot [m/s^2, rad/s^2] of the 6-DOF model (thesis eq. 3.10):
//   nu_dot = (M_RB + M_A)^-1 (tau - C_RB(nu) nu - C_A(nu_r) nu_r + D_lin nu_r
//                             + quad(nu_r) - g(eta)),   nu_r = nu - nu_c.
// Note M_A multiplies nu_dot (not nu_r_dot), as in the thesis; the two agree for a
// current that is constant in the body frame. eta only enters through roll and pitch.
inline Vector6d Acceleration(const FossenModel& model, const Vector6d& eta,
                             const Vector6d& nu, const Vector6d& nu_c, const Vector6d& tau) {
  return SolveMass(model.M_RB + model.M_A, EquationOfMotionRhs(model, eta, nu, nu_c, tau));
}

// Kinetic energy T = 0.5 nu' M nu [J]; with M = M_RB + M_A it is conserved by the
// undamped, unforced, current-free model because C_RB and C_A are skew-symmetric.
inline double KineticEnergy(const Matrix6d& M, const Vector6d& nu) {
  return 0.5 * nu.dot(M * nu);
}

}  // namespace math
}  // namespace fathom

#endif  // FATHOM_MATH_FOSSEN_H_
