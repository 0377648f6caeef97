// tests/support/fossen_reference.h — independent reference solutions of the Fossen model
// for tests (header-only). No Bullet, no plugins: classic fixed-step RK4 on the full
// 12-state ODE, and the thesis's planar 3-DOF model written out literally.
//
// State: eta = [x y z roll pitch yaw] (NED, m, rad), nu = [u v w p q r] (body FRD).
//   eta_dot = J(eta) nu,
//   nu_dot  = fathom::math::Acceleration(model, eta, nu, nu_c, tau(t, eta, nu)),
// with the current given in NED, v_c(t), and seen in the body frame as
//   nu_c = [R(eta)^T v_c(t); 0 0 0].
#ifndef FATHOM_TESTS_SUPPORT_FOSSEN_REFERENCE_H_
#define FATHOM_TESTS_SUPPORT_FOSSEN_REFERENCE_H_

#include <cmath>
#include <functional>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "fathom/math/fossen.h"

namespace fathom {
namespace test_support {

using math::FossenModel;
using math::Matrix6d;
using math::Vector6d;

// Body-frame generalized force [N, N m] as a function of time and state.
using TauFn = std::function<Vector6d(double t, const Vector6d& eta, const Vector6d& nu)>;
// Current velocity in NED [m/s] as a function of time.
using CurrentFn = std::function<Eigen::Vector3d(double t)>;

struct ReferenceState {
  double t = 0.0;
  Vector6d eta = Vector6d::Zero();
  Vector6d nu = Vector6d::Zero();
};

inline TauFn ZeroTau() {
  return [](double, const Vector6d&, const Vector6d&) { return Vector6d::Zero().eval(); };
}
inline CurrentFn ZeroCurrent() {
  return [](double) { return Eigen::Vector3d::Zero().eval(); };
}

// Current in NED -> body-frame generalized current velocity (angular part zero).
inline Vector6d BodyCurrent(const Vector6d& eta, const Eigen::Vector3d& v_c_ned) {
  Vector6d nu_c = Vector6d::Zero();
  nu_c.head<3>() = math::Rzyx(eta(3), eta(4), eta(5)).transpose() * v_c_ned;
  return nu_c;
}

// Time derivative of the 12-state [eta; nu].
inline void FossenDerivative(const FossenModel& model, double t, const Vector6d& eta,
                             const Vector6d& nu, const TauFn& tau_fn,
                             const CurrentFn& current_fn, Vector6d* eta_dot,
                             Vector6d* nu_dot) {
  const Vector6d nu_c = BodyCurrent(eta, current_fn ? current_fn(t) : Eigen::Vector3d::Zero());
  const Vector6d tau = tau_fn ? tau_fn(t, eta, nu) : Vector6d::Zero();
  *eta_dot = math::Jacobian(eta) * nu;
  *nu_dot = math::Acceleration(model, eta, nu, nu_c, tau);
}

// Classic RK4 with fixed step dt over [0, duration]. The number of steps is
// round(duration / dt) (the last step is not shortened). Records the state at t = 0,
// every `record_every` steps, and always the final state. Throws std::invalid_argument
// on a non-positive dt or record_every, and std::domain_error (from Tzyx) if the pitch
// reaches +-pi/2.
inline std::vector<ReferenceState> IntegrateReference(const FossenModel& model,
                                                      Vector6d eta0, Vector6d nu0,
                                                      double duration, double dt,
                                                      const TauFn& tau_fn,
                                                      const CurrentFn& current_fn,
                                                      int record_every = 1) {
  if (!(dt > 0.0) || record_every < 1 || !(duration >= 0.0)) {
    throw std::invalid_argument("IntegrateReference: need dt > 0, duration >= 0, record_every >= 1");
  }
  const long steps = std::lround(duration / dt);
  std::vector<ReferenceState> out;
  out.reserve(static_cast<size_t>(steps / record_every + 2));
  Vector6d eta = eta0, nu = nu0;
  out.push_back({0.0, eta, nu});
  Vector6d k1e, k1n, k2e, k2n, k3e, k3n, k4e, k4n;
  for (long i = 0; i < steps; ++i) {
    // t from the step index, so that long runs do not accumulate round-off in t.
    const double t = static_cast<double>(i) * dt;
    FossenDerivative(model, t, eta, nu, tau_fn, current_fn, &k1e, &k1n);
    FossenDerivative(model, t + 0.5 * dt, eta + 0.5 * dt * k1e, nu + 0.5 * dt * k1n, tau_fn,
                     current_fn, &k2e, &k2n);
    FossenDerivative(model, t + 0.5 * dt, eta + 0.5 * dt * k2e, nu + 0.5 * dt * k2n, tau_fn,
                     current_fn, &k3e, &k3n);
    FossenDerivative(model, t + dt, eta + dt * k3e, nu + dt * k3n, tau_fn, current_fn, &k4e,
                     &k4n);
    eta += (dt / 6.0) * (k1e + 2.0 * k2e + 2.0 * k3e + k4e);
    nu += (dt / 6.0) * (k1n + 2.0 * k2n + 2.0 * k3n + k4n);
    const long n = i + 1;
    if (n % record_every == 0 || n == steps) {
      out.push_back({static_cast<double>(n) * dt, eta, nu});
    }
  }
  return out;
}

// Thesis eq. 3.16-3.17, literally (planar surge-sway-yaw, no current, no restoring):
//   m_u u_dot - m_v v r + d_u u = tau_u
//   m_v v_dot + m_u u r + d_v v = tau_v
//   m_r r_dot - m_uv u v + d_r r = tau_r
// with m_u = m - Xudot, m_v = m - Yvdot, m_r = Iz - Nrdot, m_uv = m_u - m_v,
// d_u = -Xu - Xuu |u|, d_v = -Yv - Yvv |v|, d_r = -Nr - Nrr |r| (Fossen-negative Xu, Xuu...).
// Returns [u_dot v_dot r_dot].
inline Eigen::Vector3d Planar3DofAcceleration(double m_u, double m_v, double m_r, double Xu,
                                              double Xuu, double Yv, double Yvv, double Nr,
                                              double Nrr, const Eigen::Vector3d& uvr,
                                              const Eigen::Vector3d& tau) {
  const double u = uvr(0), v = uvr(1), r = uvr(2);
  const double m_uv = m_u - m_v;
  const double d_u = -Xu - Xuu * std::abs(u);
  const double d_v = -Yv - Yvv * std::abs(v);
  const double d_r = -Nr - Nrr * std::abs(r);
  return Eigen::Vector3d((tau(0) + m_v * v * r - d_u * u) / m_u,
                         (tau(1) - m_u * u * r - d_v * v) / m_v,
                         (tau(2) + m_uv * u * v - d_r * r) / m_r);
}

// Parameters of the planar model (thesis Table 3.2 / 3.3 style).
struct Planar3DofModel {
  double m_u = 1.0, m_v = 1.0, m_r = 1.0;
  double Xu = 0.0, Xuu = 0.0, Yv = 0.0, Yvv = 0.0, Nr = 0.0, Nrr = 0.0;
};

// State [x y yaw u v r]; kinematics thesis eq. 3.12, dynamics eq. 3.16.
using Planar3DofTauFn = std::function<Eigen::Vector3d(double t, const Eigen::Matrix<double, 6, 1>& s)>;

inline Eigen::Matrix<double, 6, 1> Planar3DofDerivative(const Planar3DofModel& p,
                                                        const Eigen::Matrix<double, 6, 1>& s,
                                                        const Eigen::Vector3d& tau) {
  const double psi = s(2), u = s(3), v = s(4), r = s(5);
  Eigen::Matrix<double, 6, 1> ds;
  ds(0) = u * std::cos(psi) - v * std::sin(psi);
  ds(1) = u * std::sin(psi) + v * std::cos(psi);
  ds(2) = r;
  ds.tail<3>() = Planar3DofAcceleration(p.m_u, p.m_v, p.m_r, p.Xu, p.Xuu, p.Yv, p.Yvv, p.Nr,
                                        p.Nrr, s.tail<3>(), tau);
  return ds;
}

// Fixed-step RK4 of the planar model; returns the state after round(duration / dt) steps.
inline Eigen::Matrix<double, 6, 1> IntegratePlanar3Dof(const Planar3DofModel& p,
                                                       Eigen::Matrix<double, 6, 1> s,
                                                       double duration, double dt,
                                                       const Planar3DofTauFn& tau_fn) {
  if (!(dt > 0.0)) throw std::invalid_argument("IntegratePlanar3Dof: need dt > 0");
  const long steps = std::lround(duration / dt);
  for (long i = 0; i < steps; ++i) {
    const double t = static_cast<double>(i) * dt;
    const auto k1 = Planar3DofDerivative(p, s, tau_fn(t, s));
    const Eigen::Matrix<double, 6, 1> s2 = s + 0.5 * dt * k1;
    const auto k2 = Planar3DofDerivative(p, s2, tau_fn(t + 0.5 * dt, s2));
    const Eigen::Matrix<double, 6, 1> s3 = s + 0.5 * dt * k2;
    const auto k3 = Planar3DofDerivative(p, s3, tau_fn(t + 0.5 * dt, s3));
    const Eigen::Matrix<double, 6, 1> s4 = s + dt * k3;
    const auto k4 = Planar3DofDerivative(p, s4, tau_fn(t + dt, s4));
    s += (dt / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return s;
}

}  // namespace test_support
}  // namespace fathom

#endif  // FATHOM_TESTS_SUPPORT_FOSSEN_REFERENCE_H_
