// The identification models as templated functions (double for simulation and
// reports, ceres::Jet for automatic differentiation).
//
//   M(theta) nu_dot = rhs(theta; nu, roll, pitch, tau)
//   rhs = k tau + D_lin nu + D_quad nu|nu| - g(eta) - [C_RB(nu) nu + C_A(nu) nu]
// with diagonal M_A = -diag(Xudot ...), D_lin = diag(Xu ...), D_quad = diag(Xuu ...)
// (Fossen signs), g from include/fathom/math/fossen.h with the buoyancy B and
// r_b of theta, and the Coriolis terms only in the coupled structures. Body FRD,
// SI units. A constant current (theta's current_N/E/D, NED, m/s) enters as in
// fathom's simulator (thesis eq. 3.10): damping and C_A act on nu_r = nu - nu_c,
// nu_c = [R^T v_c; 0], with R from the logged attitude (FitProblem::CurrentRotation);
// M_A multiplies nu_dot. Per structure (sysid/structure.h):
//   decoupled  M diagonal, no Coriolis: each DOF on its own;
//   coupled3   w = p = q = 0 and roll = pitch = 0; the u, v, r rows solve the
//              3x3 block of M (thesis eq. 3.16, as fathom's planar mode);
//   fossen6    the full 6x6 solve.
// The integrated state is x = [u v w p q r roll pitch]; DOFs a structure does
// not model keep their logged values over a sample interval (`held`).
#ifndef FATHOM_SYSID_DYNAMICS_H_
#define FATHOM_SYSID_DYNAMICS_H_

#include <cmath>

#include <Eigen/Dense>
#include <fathom/math/fossen.h>

#include "sysid/structure.h"

namespace fathom::sysid {

template <typename T>
using Vec6 = Eigen::Matrix<T, 6, 1>;
template <typename T>
using Mat6 = Eigen::Matrix<T, 6, 6>;

// The added mass m_a = -[Xudot ... Nrdot] (physical, positive) of theta.
template <typename T>
Vec6<T> AddedMass(const T* theta) {
  Vec6<T> ma;
  for (int i = 0; i < 6; ++i) ma[i] = -theta[HydroIndex(0, i)];
  return ma;
}

// C(M, nu) nu for M = [M11 M12; M21 M22] from its momenta a1, a2, without
// forming the matrix (this runs inside the autodiff of every sample).
template <typename T>
Vec6<T> CoriolisTimesNu(const Eigen::Matrix<T, 3, 1>& a1, const Eigen::Matrix<T, 3, 1>& a2, const Vec6<T>& nu) {
  return math::CoriolisTimesNuT<T>(a1, a2, nu);
}

// rhs -= C(M, nu) nu for the momenta a = [a1; a2] of M (CoriolisTimesNu
// written out on scalars, without Eigen temporaries of jets):
// C nu = [w x a1; v x a1 + w x a2], nu = [v; w].
template <typename T>
void SubtractCoriolis(const T* a, const T* nu, Vec6<T>* rhs) {
  const T &u = nu[0], &v = nu[1], &w = nu[2], &p = nu[3], &q = nu[4], &r = nu[5];
  const T &a1x = a[0], &a1y = a[1], &a1z = a[2], &a2x = a[3], &a2y = a[4], &a2z = a[5];
  (*rhs)[0] -= q * a1z - r * a1y;
  (*rhs)[1] -= r * a1x - p * a1z;
  (*rhs)[2] -= p * a1y - q * a1x;
  (*rhs)[3] -= v * a1z - w * a1y + q * a2z - r * a2y;
  (*rhs)[4] -= w * a1x - u * a1z + r * a2x - p * a2z;
  (*rhs)[5] -= u * a1y - v * a1x + p * a2y - q * a2x;
}

// rhs of M(theta) nu_dot = rhs for the structure at (nu, roll, pitch), wrench tau.
// rbody: R^T (NED -> body, row-major 3x3) for the current, nullptr = no current.
template <typename T>
Vec6<T> ModelRhs(Structure s, const RigidBody& rb, const T* theta, const Vec6<T>& nu, const T& roll, const T& pitch,
                 const double* tau, const double* rbody = nullptr) {
  using std::abs;
  Vec6<T> nu_r = nu;
  if (rbody) {
    for (int i = 0; i < 3; ++i)
      nu_r[i] -= T(rbody[3 * i]) * theta[kCurrentN] + T(rbody[3 * i + 1]) * theta[kCurrentN + 1] +
                 T(rbody[3 * i + 2]) * theta[kCurrentN + 2];
    if (s == Structure::kCoupled3) nu_r[2] = T(0);
  }
  Vec6<T> rhs;
  if (s == Structure::kCoupled3) {
    // Planar (w = p = q = 0, level): only the u, v and r rows, written out
    // (the Kirchhoff form below reduced to omega = (0, 0, r); rows w, p, q 0).
    const int dof[3] = {0, 1, 5};
    for (int i : dof)
      rhs[i] = theta[kThrustGain] * tau[i] + theta[HydroIndex(1, i)] * nu_r[i] +
               theta[HydroIndex(2, i)] * nu_r[i] * abs(nu_r[i]);
    rhs[2] = rhs[3] = rhs[4] = T(0);
    const T& u = nu[0];
    const T& v = nu[1];
    const T& r = nu[5];
    // Rigid body: a1 = (M_RB_sym nu)_xy.
    const T a1x = rb.M_RB_sym(0, 0) * u + rb.M_RB_sym(0, 1) * v + rb.M_RB_sym(0, 5) * r;
    const T a1y = rb.M_RB_sym(1, 0) * u + rb.M_RB_sym(1, 1) * v + rb.M_RB_sym(1, 5) * r;
    rhs[0] += r * a1y;
    rhs[1] -= r * a1x;
    rhs[5] -= u * a1y - v * a1x;
    // Added mass on nu_r: a1 = (-Xudot u_r, -Yvdot v_r).
    const T b1x = -theta[0] * nu_r[0], b1y = -theta[1] * nu_r[1];
    rhs[0] += r * b1y;
    rhs[1] -= r * b1x;
    rhs[5] -= nu_r[0] * b1y - nu_r[1] * b1x;
    return rhs;
  }
  for (int i = 0; i < 6; ++i)
    rhs[i] = theta[kThrustGain] * tau[i] + theta[HydroIndex(1, i)] * nu_r[i] +
             theta[HydroIndex(2, i)] * nu_r[i] * abs(nu_r[i]);
  if (s != Structure::kCoupled3) {  // level and neutral in the planar rows: g = 0 there
    const Eigen::Matrix<T, 3, 1> r_g = rb.r_g.template cast<T>();
    const Eigen::Matrix<T, 3, 1> r_b(theta[kCobX], theta[kCobX + 1], theta[kCobX + 2]);
    rhs -= math::RestoringT<T>(T(rb.W), theta[kBuoyancy], r_g, r_b, roll, pitch);
  }
  if (s == Structure::kDecoupled) return rhs;
  const Vec6<T> ma = AddedMass(theta);
  Vec6<T> prb;  // [a1; a2] of M_RB: a constant matrix times nu, its zeros skipped
  for (int i = 0; i < 6; ++i) {
    prb[i] = T(0);
    for (int j = 0; j < 6; ++j)
      if (rb.M_RB_sym(i, j) != 0.0) prb[i] += rb.M_RB_sym(i, j) * nu[j];
  }
  Vec6<T> pa;
  for (int i = 0; i < 6; ++i) pa[i] = ma[i] * nu_r[i];
  SubtractCoriolis<T>(prb.data(), nu.data(), &rhs);
  SubtractCoriolis<T>(pa.data(), nu_r.data(), &rhs);
  return rhs;
}

// M(theta) v for the structure (decoupled: the diagonal of M only).
template <typename T, typename V>
Vec6<T> MassTimes(Structure s, const RigidBody& rb, const T* theta, const V& v) {
  const Vec6<T> ma = AddedMass(theta);
  Vec6<T> out;
  for (int i = 0; i < 6; ++i) {
    out[i] = ma[i] * v[i];
    if (s == Structure::kDecoupled || rb.diagonal) {
      out[i] += rb.M_RB(i, i) * v[i];
    } else {
      for (int j = 0; j < 6; ++j) out[i] += rb.M_RB(i, j) * v[j];
    }
  }
  return out;
}

// Solves M(theta) a = rhs: diagonal when the structure or the rigid body is,
// else the 3x3 block (coupled3) or the full 6x6 system (LU).
template <typename T>
Vec6<T> SolveAcceleration(Structure s, const RigidBody& rb, const T* theta, const Vec6<T>& rhs) {
  const Vec6<T> ma = AddedMass(theta);
  Vec6<T> a = Vec6<T>::Zero();
  if (s == Structure::kDecoupled || rb.diagonal) {
    for (int i = 0; i < 6; ++i) a[i] = rhs[i] / (rb.M_RB(i, i) + ma[i]);
    if (s == Structure::kCoupled3) a[2] = a[3] = a[4] = T(0);
    return a;
  }
  if (s == Structure::kCoupled3) {
    const int keep[3] = {0, 1, 5};
    Eigen::Matrix<T, 3, 3> M3;
    Eigen::Matrix<T, 3, 1> r3;
    for (int i = 0; i < 3; ++i) {
      r3[i] = rhs[keep[i]];
      for (int j = 0; j < 3; ++j) M3(i, j) = T(rb.M_RB(keep[i], keep[j]));
      M3(i, i) += ma[keep[i]];
    }
    const Eigen::Matrix<T, 3, 1> a3 = M3.partialPivLu().solve(r3);
    for (int i = 0; i < 3; ++i) a[keep[i]] = a3[i];
    return a;
  }
  Mat6<T> M = rb.M_RB.template cast<T>();
  for (int i = 0; i < 6; ++i) M(i, i) += ma[i];
  return M.partialPivLu().solve(rhs);
}

// SolveAcceleration with the inverse formed once per theta (a window's
// simulation solves with the same M at every stage): diagonal when the
// structure or the rigid body is, else the inverse of the 3x3 block
// (coupled3) or of the 6x6 M, embedded in 6x6.
template <typename T>
struct MassSolver {
  bool diagonal = true;
  Vec6<T> inv_diag;
  Mat6<T> inv;
  MassSolver(Structure s, const RigidBody& rb, const T* theta) {
    const Vec6<T> ma = AddedMass(theta);
    diagonal = s == Structure::kDecoupled || rb.diagonal;
    if (diagonal) {
      for (int i = 0; i < 6; ++i) inv_diag[i] = T(1) / (rb.M_RB(i, i) + ma[i]);
      if (s == Structure::kCoupled3) inv_diag[2] = inv_diag[3] = inv_diag[4] = T(0);
      return;
    }
    inv = Mat6<T>::Zero();
    if (s == Structure::kCoupled3) {
      const int keep[3] = {0, 1, 5};
      Eigen::Matrix<T, 3, 3> M3;
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 3; ++j) M3(i, j) = T(rb.M_RB(keep[i], keep[j]));
        M3(i, i) += ma[keep[i]];
      }
      const Eigen::Matrix<T, 3, 3> I3 = M3.partialPivLu().inverse();
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) inv(keep[i], keep[j]) = I3(i, j);
      return;
    }
    Mat6<T> M = rb.M_RB.template cast<T>();
    for (int i = 0; i < 6; ++i) M(i, i) += ma[i];
    inv = M.partialPivLu().inverse();
  }
  Vec6<T> Solve(const Vec6<T>& rhs) const {
    if (diagonal) return inv_diag.cwiseProduct(rhs);
    return inv * rhs;
  }
};

// Time derivative of x = [nu(6) roll pitch]. `modelled[i]` false: entry i is
// held (derivative 0, it keeps the logged value over the interval).
template <typename T>
void StateDerivative(Structure s, const RigidBody& rb, const T* theta, const T* x, const double* tau,
                     const bool* modelled, T* xdot, const double* rbody = nullptr,
                     const MassSolver<T>* mass = nullptr) {
  using std::cos;
  using std::sin;
  Vec6<T> nu;
  for (int i = 0; i < 6; ++i) nu[i] = x[i];
  const Vec6<T> rhs = ModelRhs<T>(s, rb, theta, nu, x[6], x[7], tau, rbody);
  const Vec6<T> a = mass ? mass->Solve(rhs) : SolveAcceleration<T>(s, rb, theta, rhs);
  for (int i = 0; i < 6; ++i) xdot[i] = modelled[i] ? a[i] : T(0);
  if (!modelled[6] && !modelled[7]) { xdot[6] = xdot[7] = T(0); return; }  // held: rate 0 (never garbage)
  // Euler-angle rates (Fossen 2011 eq. 2.29), roll and pitch rows.
  const T cphi = cos(x[6]), sphi = sin(x[6]);
  const T tth = sin(x[7]) / cos(x[7]);
  xdot[6] = modelled[6] ? T(nu[3] + sphi * tth * nu[4] + cphi * tth * nu[5]) : T(0);
  xdot[7] = modelled[7] ? T(cphi * nu[4] - sphi * nu[5]) : T(0);
}

// One classic RK4 step of length h with the wrench tau_a at its start, tau_mid
// at its middle and tau_b at its end (sysid/input_reconstruction.h); rb_a,
// rb_mid, rb_b the current's rotations there (nullptr: no current).
template <typename T>
void Rk4Step(Structure s, const RigidBody& rb, const T* theta, const double* tau_a, const double* tau_mid,
             const double* tau_b, const bool* modelled, double h, T* x, const double* rb_a = nullptr,
             const double* rb_mid = nullptr, const double* rb_b = nullptr, const MassSolver<T>* mass = nullptr) {
  // Constants multiply as doubles (a jet times T(c) would be a full jet product).
  T k1[8], k2[8], k3[8], k4[8], y[8];
  StateDerivative<T>(s, rb, theta, x, tau_a, modelled, k1, rb_a, mass);
  for (int i = 0; i < 8; ++i) y[i] = x[i] + (0.5 * h) * k1[i];
  StateDerivative<T>(s, rb, theta, y, tau_mid, modelled, k2, rb_mid, mass);
  for (int i = 0; i < 8; ++i) y[i] = x[i] + (0.5 * h) * k2[i];
  StateDerivative<T>(s, rb, theta, y, tau_mid, modelled, k3, rb_mid, mass);
  for (int i = 0; i < 8; ++i) y[i] = x[i] + h * k3[i];
  StateDerivative<T>(s, rb, theta, y, tau_b, modelled, k4, rb_b, mass);
  for (int i = 0; i < 8; ++i) x[i] += (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
}

// The same with the wrench linear from tau_a to tau_b over the step (tau_a ==
// tau_b: zero-order hold).
template <typename T>
void Rk4Step(Structure s, const RigidBody& rb, const T* theta, const double* tau_a, const double* tau_b,
             const bool* modelled, double h, T* x) {
  double tau_mid[6];
  for (int i = 0; i < 6; ++i) tau_mid[i] = 0.5 * (tau_a[i] + tau_b[i]);
  Rk4Step<T>(s, rb, theta, tau_a, tau_mid, tau_b, modelled, h, x);
}

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_DYNAMICS_H_
