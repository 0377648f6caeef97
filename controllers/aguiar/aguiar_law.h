// aguiar — Lyapunov-based path following for underactuated vehicles (thesis
// §2.1.3, eq. 2.2; Aguiar & Hespanha, reviewed by Hung et al. [12] Method 6):
// surge and yaw-rate references plus the dynamics of the virtual target gamma.
//
//   e_B      = R_I^B(psi) (p - p_d(gamma)) - epsilon         body-frame error of the
//                                                             point p - R epsilon
//   [u_d; r_d] = Delta_bar (R_I^B(psi) p_d'(gamma) v_d - K_p f(e_B))        (2.2)
//   gamma_ddot = -k_gamma e_gamma + e_B^T R_I^B(psi) p_d'(gamma) + v_d_dot   (2.2)
//
//   R_I^B(psi) = [cos psi, sin psi; -sin psi, cos psi]    (world NED -> body FRD)
//   Delta      = [1, eps2; 0, -eps1],  Delta_bar = Delta^T (Delta Delta^T)^-1 = Delta^-1
//   e_gamma    = gamma_dot - v_d
//   f(e)       = e (eq. 2.2 as printed, error_shaping="linear")
//                or tanh(e) componentwise (the Farol stack's code the thesis ran,
//                error_shaping="tanh": the correction saturates at K_p, so a
//                vehicle far from the path gets bounded references)
// Why Delta: the point q = p - R(psi) epsilon moves at q_dot = R (Delta [u; r])
// when v = 0, so Delta [u; r] = R^T p_d' v_d - K_p e gives
// e_dot = -S(r) e - K_p e - R^T p_d' e_gamma, and with the gamma_ddot law
// V = |e|^2/2 + e_gamma^2/2 has V_dot = -e^T K_p e - k_gamma e_gamma^2.
// The sway velocity is assumed 0 (the thesis commands v = 0 separately;
// §5.2.4), as in eq. 2.2 and the stack.
//
// gamma is arc length (path.h), so |p_d'| = 1 and v_d is the profile speed in
// m/s; v_d_dot is 0 (piecewise-constant profiles; a step is not
// differentiated). The thesis stack's gains (VEHICLES.md): epsilon = (delta, 0)
// with delta = -1 m (the controlled point 1 m ahead of the vehicle; Delta = I),
// K_p = diag(0.5, 0.5), k_gamma = 0.5.
//
// Reference derivatives (written to "ref_dot"), along the measured motion
// (u, v, r) and the virtual target (gamma_dot):
//   e_dot = -S(r) (e + epsilon) + (u, v) - R^T p_d' gamma_dot,   S(r) = [0 -r; r 0]
//   d/dt (R^T p_d' v_d) = -S(r) R^T p_d' v_d + R^T p_d'' gamma_dot v_d
//   [u_d_dot; r_d_dot] = Delta_bar (d/dt (R^T p_d' v_d) - K_p f'(e) e_dot)
// (f' = 1, or 1 - tanh^2 e componentwise.)
//
// Yaw for inner loops that take a heading (the SMC, a PID <yaw> loop): the
// plugin integrates r_d, psi_d <- psi_d + r_d dt at each update, starting
// from the measured heading; psi_d is kept within yaw_lead_max of the
// measured heading (so a saturated yaw loop does not wind the reference up).
// References written: ref.u = u_d, ref.r = r_d, ref.yaw = psi_d (wrapped),
// ref_dot.u = u_d_dot, ref_dot.r = r_d_dot, ref_dot.yaw = r_d. Nothing else
// (ref.v is not written: give the sway loop its 0 elsewhere or leave it 0).
// Done (gamma = L): u_d = r_d = 0, the derivatives 0, psi_d held.
//
// Parameters (besides the mission's, mission_config.h):
//   epsilon        "-1 0"     m       (eps1, eps2); eps1 != 0
//   kp             "0.5 0.5"  1/s     K_p diagonal, > 0
//   k_gamma        0.5        1/s     > 0
//   error_shaping  linear             linear (eq. 2.2) | tanh (the Farol stack)
//   yaw_lead_max   1.5708     rad     |psi_d - psi| bound for the integrated yaw (> 0; >= pi: none)
//
//   <plugin file="aguiar" rate="10">
//     <path><lawnmower legs="4" length="20" spacing="5" turn_radius="2.5"/></path>
//     <speed u="0.3"/>
//   </plugin>
//
// Pure math (Eigen only); tested in tests/controllers/test_aguiar.cc.
#ifndef FATHOM_CONTROLLERS_AGUIAR_AGUIAR_LAW_H_
#define FATHOM_CONTROLLERS_AGUIAR_AGUIAR_LAW_H_

#include <Eigen/Dense>

#include <cmath>
#include <stdexcept>

#include "controllers/path_common/guidance_state.h"
#include "controllers/path_common/path.h"

namespace fathom::aguiar {

using path::Vec2;
using Mat2 = Eigen::Matrix2d;

enum class Shaping { kLinear, kTanh };

struct Gains {
  Vec2 epsilon = Vec2(-1.0, 0.0);
  Vec2 kp = Vec2(0.5, 0.5);
  double k_gamma = 0.5;
  Shaping shaping = Shaping::kLinear;
};

using Vehicle = path::PlanarVehicle;
using Target = path::TargetPoint;

struct Output {
  double u = 0.0, r = 0.0, gamma_ddot = 0.0;
  double u_dot = 0.0, r_dot = 0.0;
  Vec2 e = Vec2::Zero();  // e_B
};

// R_I^B(psi): world (NED x, y) to body (FRD x, y).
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
inline Mat2 DeltaMatrix(const Vec2& eps) {
  Mat2 D;
  D << 1.0, eps.y(), 0.0, -eps.x();
  return D;
}
inline Mat2 DeltaBar(const Vec2& eps) {
  if (eps.x() == 0.0) throw std::invalid_argument("aguiar: eps1 must be != 0 (Delta would be singular)");
  const Mat2 D = DeltaMatrix(eps);
  return D.transpose() * (D * D.transpose()).inverse();
}

inline Output Law(const Gains& g, const Vehicle& x, const Target& t) {
  const Mat2 R = RotationIB(x.yaw), S = Skew(x.r), Db = DeltaBar(g.epsilon);
  const Mat2 K = g.kp.asDiagonal();
  Output o;
  o.e = R * (x.p - t.pd) - g.epsilon;
  Vec2 f = o.e, df = Vec2::Ones();
  if (g.shaping == Shaping::kTanh) {
    f = Vec2(std::tanh(o.e.x()), std::tanh(o.e.y()));
    df = Vec2(1.0 - f.x() * f.x(), 1.0 - f.y() * f.y());
  }
  const Vec2 tb = R * t.pd1;  // R_I^B p_d'
  const Vec2 ur = Db * (tb * t.vd - K * f);
  o.u = ur.x();
  o.r = ur.y();
  o.gamma_ddot = -g.k_gamma * (t.gamma_dot - t.vd) + o.e.dot(tb) + t.vd_dot;
  const Vec2 e_dot = -S * (o.e + g.epsilon) + x.nu - tb * t.gamma_dot;
  const Vec2 w_dot = -S * tb * t.vd + R * t.pd2 * t.gamma_dot * t.vd + tb * t.vd_dot -
                     K * df.cwiseProduct(e_dot);
  const Vec2 ur_dot = Db * w_dot;
  o.u_dot = ur_dot.x();
  o.r_dot = ur_dot.y();
  return o;
}

}  // namespace fathom::aguiar

#endif  // FATHOM_CONTROLLERS_AGUIAR_AGUIAR_LAW_H_
