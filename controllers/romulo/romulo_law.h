// romulo — Lyapunov-based path following for fully actuated vehicles (thesis
// §2.1.3, eq. 2.3; reviewed by Hung et al. [12] §5): surge and sway
// references plus the dynamics of the virtual target gamma. The heading is
// free: a separate yaw mode sets it (below; §5.2.4 keeps the vehicle facing
// the circle's centre).
//
//   e_B        = R_I^B(psi) (p - p_d(gamma))
//   [u_d; v_d] = R_I^B(psi) p_d'(gamma) v_d - K_p e_B                     (2.3)
//   gamma_ddot = -k_gamma e_gamma + e_B^T R_I^B(psi) p_d'(gamma) + v_d_dot  (2.3)
//
// R_I^B(psi) = [cos psi, sin psi; -sin psi, cos psi], e_gamma = gamma_dot - v_d
// (v_d is the profile speed, m/s, gamma being arc length; v_d_dot = 0).
// With the body velocity (u, v) = (u_d, v_d) exactly,
// e_dot = -S(r) e - K_p e - R^T p_d' e_gamma and V = |e|^2/2 + e_gamma^2/2
// decreases: V_dot = -e^T K_p e - k_gamma e_gamma^2, whatever the heading.
// Gains (VEHICLES.md, thesis stack): K_p = diag(0.5, 0.5), k_gamma = 0.2.
// max_speed (optional) clamps |u_d| and |v_d| separately, as the stack's
// +-0.5 m/s clamp does (off by default; a clamped component has derivative 0).
//
// Reference derivatives ("ref_dot"), along the measured motion:
//   e_dot = -S(r) e + (u, v) - R^T p_d' gamma_dot,   S(r) = [0 -r; r 0]
//   [u_d_dot; v_d_dot] = -S(r) R^T p_d' v_d + R^T p_d'' gamma_dot v_d - K_p e_dot
//
// Yaw modes (attribute yaw=):
//   face     psi_d = atan2(c_y - y, c_x - x): face the point c (face="x y";
//            default: the centre of the path's <circle>), the inspection
//            mission of §5.2.4; r_d = d/dt psi_d along the measured velocity,
//            (d_x d_dot_y - d_y d_dot_x)/|d|^2 with d = c - p, d_dot = -R(psi)(u, v);
//            held within 0.05 m of c
//   tangent  psi_d = heading of p_d'(gamma) (default), r_d = kappa gamma_dot,
//            ref_dot.r = kappa gamma_ddot
//   hold     psi_d = the heading measured at the first update, r_d = 0
//   none     yaw, r and their derivatives are not written
// References written: ref.u, ref.v, ref_dot.u, ref_dot.v, and per the yaw
// mode ref.yaw (wrapped), ref.r, ref_dot.yaw = r_d (and ref_dot.r for tangent).
// Done (gamma = L): u_d = v_d = 0 with derivatives 0; the yaw mode goes on
// (tangent: held).
//
// Parameters (besides the mission's, mission_config.h):
//   kp         "0.5 0.5"  1/s   K_p diagonal, > 0
//   k_gamma    0.2        1/s   > 0
//   max_speed  inf        m/s   clamp of |u_d| and |v_d| (> 0)
//   yaw        tangent          face | tangent | hold | none
//   face       circle centre    x y of the point to face (yaw="face")
//
//   <plugin file="romulo" rate="10" yaw="face">
//     <path><circle center="0 0" radius="5"/></path>
//     <speed u="0.3"/>
//   </plugin>
//
// Pure math (Eigen only); tested in tests/controllers/test_romulo.cc.
#ifndef FATHOM_CONTROLLERS_ROMULO_ROMULO_LAW_H_
#define FATHOM_CONTROLLERS_ROMULO_ROMULO_LAW_H_

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <limits>

#include "controllers/path_common/guidance_state.h"
#include "controllers/path_common/path.h"

namespace fathom::romulo {

using path::Vec2;
using Mat2 = Eigen::Matrix2d;

struct Gains {
  Vec2 kp = Vec2(0.5, 0.5);
  double k_gamma = 0.2;
  double max_speed = std::numeric_limits<double>::infinity();
};

using Vehicle = path::PlanarVehicle;
using Target = path::TargetPoint;

struct Output {
  double u = 0.0, v = 0.0, gamma_ddot = 0.0;
  double u_dot = 0.0, v_dot = 0.0;
  Vec2 e = Vec2::Zero();
};

inline Mat2 RotationIB(double psi) {
  Mat2 R;
  R << std::cos(psi), std::sin(psi), -std::sin(psi), std::cos(psi);
  return R;
}
inline Mat2 Skew(double r) {
  Mat2 S;
  S << 0.0, -r, r, 0.0;
  return S;
}

inline Output Law(const Gains& g, const Vehicle& x, const Target& t) {
  const Mat2 R = RotationIB(x.yaw), S = Skew(x.r);
  const Mat2 K = g.kp.asDiagonal();
  Output o;
  o.e = R * (x.p - t.pd);
  const Vec2 tb = R * t.pd1;
  const Vec2 uv = tb * t.vd - K * o.e;
  o.gamma_ddot = -g.k_gamma * (t.gamma_dot - t.vd) + o.e.dot(tb) + t.vd_dot;
  const Vec2 e_dot = -S * o.e + x.nu - tb * t.gamma_dot;
  const Vec2 uv_dot = -S * tb * t.vd + R * t.pd2 * t.gamma_dot * t.vd + tb * t.vd_dot - K * e_dot;
  o.u = std::clamp(uv.x(), -g.max_speed, g.max_speed);
  o.v = std::clamp(uv.y(), -g.max_speed, g.max_speed);
  o.u_dot = o.u == uv.x() ? uv_dot.x() : 0.0;
  o.v_dot = o.v == uv.y() ? uv_dot.y() : 0.0;
  return o;
}

// Yaw that faces the point c, and its rate for the vehicle moving at p_dot.
inline double FaceYaw(const Vec2& p, const Vec2& c) { return std::atan2(c.y() - p.y(), c.x() - p.x()); }
inline double FaceYawRate(const Vec2& p, const Vec2& c, const Vec2& p_dot) {
  const Vec2 d = c - p, dd = -p_dot;
  const double n2 = d.squaredNorm();
  return n2 > 0.0 ? (d.x() * dd.y() - d.y() * dd.x()) / n2 : 0.0;
}

}  // namespace fathom::romulo

#endif  // FATHOM_CONTROLLERS_ROMULO_ROMULO_LAW_H_
