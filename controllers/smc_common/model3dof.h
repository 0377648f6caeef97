// The thesis's planar 3-DOF model (eq. 3.16-3.17) as the sliding-mode
// controllers see it. Pure math, no fathom or Eigen types.
//
//   m_u u_dot - m_v v r + d_u u = tau_u
//   m_v v_dot + m_u u r + d_v v = tau_v                                (3.16)
//   m_r r_dot - m_uv u v + d_r r = tau_r
//
//   m_u = m - Xudot, m_v = m - Yvdot, m_r = Iz - Nrdot, m_uv = m_u - m_v,
//   d_u = -Xu - Xuu |u|, d_v = -Yv - Yvv |v|, d_r = -Nr - Nrr |r|     (3.17)
//
// (The thesis prints m_u u_ddot; it means u_dot.) Body FRD at the origin, SI:
// u, v in m/s, r in rad/s, tau_u, tau_v in N, tau_r in N m. The coefficients
// carry SNAME names and Fossen signs (added mass and damping negative), in
// kg, kg m^2, kg/s, kg/m, kg m^2/s, kg m^2.
#ifndef FATHOM_CONTROLLERS_SMC_COMMON_MODEL3DOF_H_
#define FATHOM_CONTROLLERS_SMC_COMMON_MODEL3DOF_H_

#include <array>
#include <cmath>

namespace fathom::smc {

// The eleven SNAME values a 3-DOF model is made of.
struct SnameModel {
  double m = 0, Iz = 0;                 // kg, kg m^2 (about the origin)
  double Xudot = 0, Yvdot = 0, Nrdot = 0;  // kg, kg, kg m^2
  double Xu = 0, Xuu = 0;               // kg/s, kg/m   (Xuu = X_{|u|u})
  double Yv = 0, Yvv = 0;               // kg/s, kg/m
  double Nr = 0, Nrr = 0;               // kg m^2/s, kg m^2
};

// MEDUSA, thesis Table 3.2 (VEHICLES.md; Yvdot as printed).
inline SnameModel MedusaModel() {
  SnameModel s;
  s.m = 30.0;
  s.Iz = 4.14;
  s.Xudot = -25.0;
  s.Yvdot = -2.325;
  s.Nrdot = -8.690;
  s.Xu = -0.2;
  s.Xuu = -19.5;
  s.Yv = -55.117;
  s.Yvv = -147.9;
  s.Nr = -4.14;
  s.Nrr = -6.23;
  return s;
}

// BlueROV2 Heavy, thesis Table 3.3 with Nrdot = -1 (VEHICLES.md).
inline SnameModel BlueRov2HeavyModel() {
  SnameModel s;
  s.m = 11.5;
  s.Iz = 0.245;
  s.Xudot = -27.08;
  s.Yvdot = -25.95;
  s.Nrdot = -1.0;
  s.Xu = -1.17;
  s.Xuu = -46.27;
  s.Yv = -1.17;
  s.Yvv = -46.27;
  s.Nr = -0.5;
  s.Nrr = -1.0;
  return s;
}

// Every value times `factor` (the thesis's deliberate model error, e.g. 1.25).
// m_u, m_v, m_r, m_uv and d_u, d_v, d_r then scale by the same factor.
inline SnameModel Scaled(SnameModel s, double factor) {
  for (double* p : {&s.m, &s.Iz, &s.Xudot, &s.Yvdot, &s.Nrdot, &s.Xu, &s.Xuu, &s.Yv, &s.Yvv, &s.Nr, &s.Nrr})
    *p *= factor;
  return s;
}

struct Model3Dof {
  double m_u = 0, m_v = 0, m_r = 0, m_uv = 0;  // eq. 3.17
  double Xu = 0, Xuu = 0, Yv = 0, Yvv = 0, Nr = 0, Nrr = 0;

  static Model3Dof FromSname(const SnameModel& s) {
    Model3Dof m;
    m.m_u = s.m - s.Xudot;
    m.m_v = s.m - s.Yvdot;
    m.m_r = s.Iz - s.Nrdot;
    m.m_uv = m.m_u - m.m_v;
    m.Xu = s.Xu;
    m.Xuu = s.Xuu;
    m.Yv = s.Yv;
    m.Yvv = s.Yvv;
    m.Nr = s.Nr;
    m.Nrr = s.Nrr;
    return m;
  }
  double d_u(double u) const { return -Xu - Xuu * std::fabs(u); }
  double d_v(double v) const { return -Yv - Yvv * std::fabs(v); }
  double d_r(double r) const { return -Nr - Nrr * std::fabs(r); }
};

// eq. 3.16 solved for (u_dot, v_dot, r_dot).
inline std::array<double, 3> Acceleration(const Model3Dof& m, double u, double v, double r, double tau_u,
                                          double tau_v, double tau_r) {
  return {(tau_u + m.m_v * v * r - m.d_u(u) * u) / m.m_u, (tau_v - m.m_u * u * r - m.d_v(v) * v) / m.m_v,
          (tau_r + m.m_uv * u * v - m.d_r(r) * r) / m.m_r};
}

// What the controllers read: the measured planar state (NED/FRD, yaw in rad)
// and the references with their time derivatives.
struct PlanarState {
  double u = 0, v = 0, r = 0, yaw = 0;
};
struct PlanarReference {
  double u = 0, v = 0, yaw = 0;
};
struct ReferenceRates {
  double u_dot = 0, v_dot = 0;       // m/s^2
  double yaw_dot = 0, yaw_ddot = 0;  // rad/s, rad/s^2
};

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_COMMON_MODEL3DOF_H_
