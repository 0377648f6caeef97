// smc_simple — the thesis's simple sliding-mode controllers (§4.1) for surge,
// sway and yaw, on the 3-DOF model of eq. 3.16 (../smc_common/model3dof.h).
//
// Errors are state minus reference (eq. 2.11). With the constant-rate reaching
// law s_dot = -eps f(s) (eq. 2.16), f the saturation function of boundary
// layer Delta (eq. 2.27; the relay s/(|s| + delta) of eq. 2.28, or the plain
// sign, as options, see ../smc_common/switching.h):
//
//   surge, first-order surface:   s_u = u - u_d                                  (4.1)
//     tau_u = m_u [u_d_dot - eps_u f(s_u)] - m_v v r + d_u u                     (4.4)
//   sway, first-order surface:    s_v = v - v_d                                  (4.5)
//     tau_v = m_v [v_d_dot - eps_v f(s_v)] + m_u u r + d_v v                     (4.8)
//   yaw, second-order surface:    s_psi = c (psi - psi_d) + r - psi_d_dot        (4.9)
//     tau_r = -m_r [eps_psi f(s_psi) + c (r - psi_d_dot) - psi_d_ddot]
//             - m_uv u v + d_r r                                                 (4.12)
//
// psi - psi_d is wrapped as eq. 5.2 (../smc_common/discrete.h). u_d_dot,
// v_d_dot, psi_d_dot, psi_d_ddot come from ../smc_common/reference_rates.h
// (default: backward differences, eq. 5.4). m_u ... d_r are the controller's
// own model (parameters below), not the simulated vehicle's.
//
// Frames and units: body FRD at the origin, yaw from north clockwise; u, v in
// m/s, r in rad/s, yaw in rad; tau_u, tau_v in N, tau_r in N m. s_u, s_v are
// in m/s (eps_u, eps_v in m/s^2, Delta in m/s); s_psi in rad/s (c in 1/s,
// eps_psi in rad/s^2, Delta in rad/s).
//
// What to expect (switching="sat", zero-order hold at period dt, exact
// model, one DOF): inside the boundary layer the loop is
// s[k+1] = (1 - eps dt / Delta) s[k], outside it s[k+1] = s[k] - eps dt sgn(s[k]).
// From any start s reaches, and stays in,
//   |s| <= max(Delta, eps dt - Delta),
// and tends to 0 only if eps dt < 2 Delta (the layer is resolved). With
// Table 5.1 at 10 Hz (surge eps dt = 0.3 m/s >> 2 Delta = 0.02 m/s) the
// discrete loop chatters by up to 0.29 m/s: the chattering the improved
// controller removes. Rates of eps/(2 Delta) or more resolve the layer (150 Hz
// for surge and sway, 15 Hz for yaw with Table 5.1). The Coriolis terms
// (m_v v r, m_u u r, m_uv u v) are cancelled only at the update instants, so
// one DOF's chattering leaks into the others between updates. With a model
// error the steady state sits inside the layer, s = Delta b / eps for a
// constant unmodelled acceleration b (< eps).
//
// Parameters (attributes of child elements <surge>, <sway>, <yaw>, the
// element names of the pid plugin; defaults: thesis Table 5.1, MEDUSA)
//   | key           | default | unit    | meaning                                  |
//   | surge.epsilon | 3       | m/s^2   | surge reaching rate eps_u (> 0)          |
//   | surge.delta   | 0.01    | m/s     | surge boundary layer Delta / relay delta |
//   | sway.epsilon  | 3       | m/s^2   | sway reaching rate eps_v                 |
//   | sway.delta    | 0.01    | m/s     | sway boundary layer                      |
//   | yaw.c         | 0.5     | 1/s     | yaw surface slope c                      |
//   | yaw.epsilon   | 0.3     | rad/s^2 | yaw reaching rate eps_psi                |
//   | yaw.delta     | 0.01    | rad/s   | yaw boundary layer                       |
//   | switching     | sat     |         | sat (eq. 2.27), relay (eq. 2.28), sign   |
// plus the model, ref_derivatives and metrics_from parameters of
// ../smc_common/plugin_config.h (vehicle="model" by default: the vehicle's own
// URDF values; model_error="1.25" makes every model value 25 % too large).
//
// Owned DOFs: dofs="u v yaw" by default; a subset (dofs="yaw") computes only
// those laws. Heave, roll or pitch are refused (give them to pid). References
// are read from "ref" (u, v, yaw) and, with ref_derivatives="signal", from
// "ref_dot" (u, v, yaw); the state from "state_meas".
//
// Log columns (owned DOFs only): ref_u err_u s_u, ref_v err_v s_v,
// ref_yaw err_yaw s_yaw. Metrics (Finish, owned DOFs, updates from
// metrics_from on): rms_err_<d>, max_err_<d>, max_s_<d>, chatter_<d> (total
// variation of tau per second, <fathom/marine/channel_stats.h>), d = u, v, yaw.
//
// Example (thesis §5.1, MEDUSA, Table 5.1, 25 % model error):
//   <plugin file="smc_simple" rate="10" dofs="u v yaw" vehicle="medusa" model_error="1.25">
//     <surge epsilon="3" delta="0.01"/>
//     <sway epsilon="3" delta="0.01"/>
//     <yaw c="0.5" epsilon="0.3" delta="0.01"/>
//   </plugin>
#ifndef FATHOM_CONTROLLERS_SMC_SIMPLE_SMC_SIMPLE_LAW_H_
#define FATHOM_CONTROLLERS_SMC_SIMPLE_SMC_SIMPLE_LAW_H_

#include "controllers/smc_common/discrete.h"
#include "controllers/smc_common/model3dof.h"
#include "controllers/smc_common/switching.h"

namespace fathom::smc {

struct SimpleSmcGains {
  double epsilon_u = 3.0, delta_u = 0.01;
  double epsilon_v = 3.0, delta_v = 0.01;
  double c_yaw = 0.5, epsilon_yaw = 0.3, delta_yaw = 0.01;
  Switching switching = Switching::kSat;
};

struct SimpleChannel {
  double err = 0.0;  // state - reference (yaw: wrapped, eq. 5.2)
  double s = 0.0;    // sliding variable
  double tau = 0.0;  // N or N m
};

// eq. 4.1, 4.4
inline SimpleChannel SimpleSurgeLaw(const Model3Dof& m, double epsilon, double delta, Switching sw,
                                    const PlanarState& x, double u_d, double u_d_dot) {
  SimpleChannel c;
  c.err = x.u - u_d;
  c.s = c.err;
  c.tau = m.m_u * (u_d_dot - epsilon * Switch(sw, c.s, delta)) - m.m_v * x.v * x.r + m.d_u(x.u) * x.u;
  return c;
}

// eq. 4.5, 4.8
inline SimpleChannel SimpleSwayLaw(const Model3Dof& m, double epsilon, double delta, Switching sw,
                                   const PlanarState& x, double v_d, double v_d_dot) {
  SimpleChannel c;
  c.err = x.v - v_d;
  c.s = c.err;
  c.tau = m.m_v * (v_d_dot - epsilon * Switch(sw, c.s, delta)) + m.m_u * x.u * x.r + m.d_v(x.v) * x.v;
  return c;
}

// eq. 4.9, 4.12
inline SimpleChannel SimpleYawLaw(const Model3Dof& m, double c_yaw, double epsilon, double delta, Switching sw,
                                  const PlanarState& x, double yaw_d, double yaw_d_dot, double yaw_d_ddot) {
  SimpleChannel c;
  c.err = WrapYawError(x.yaw, yaw_d);
  const double r_err = x.r - yaw_d_dot;
  c.s = c_yaw * c.err + r_err;
  c.tau = -m.m_r * (epsilon * Switch(sw, c.s, delta) + c_yaw * r_err - yaw_d_ddot) - m.m_uv * x.u * x.v +
          m.d_r(x.r) * x.r;
  return c;
}

struct SimpleSmcOutput {
  SimpleChannel u, v, yaw;
};

// All three laws (those with own_* false are left zero). Stateless: the
// reference derivatives carry the only memory.
inline SimpleSmcOutput SimpleSmcStep(const Model3Dof& m, const SimpleSmcGains& g, const PlanarState& x,
                                     const PlanarReference& ref, const ReferenceRates& rates, bool own_u = true,
                                     bool own_v = true, bool own_yaw = true) {
  SimpleSmcOutput o;
  if (own_u) o.u = SimpleSurgeLaw(m, g.epsilon_u, g.delta_u, g.switching, x, ref.u, rates.u_dot);
  if (own_v) o.v = SimpleSwayLaw(m, g.epsilon_v, g.delta_v, g.switching, x, ref.v, rates.v_dot);
  if (own_yaw)
    o.yaw = SimpleYawLaw(m, g.c_yaw, g.epsilon_yaw, g.delta_yaw, g.switching, x, ref.yaw, rates.yaw_dot,
                         rates.yaw_ddot);
  return o;
}

// The ultimate bound on |s| of the discrete loop (see above): max(D, eps dt - D).
inline double SimpleSlidingBound(double epsilon, double delta, double dt) {
  const double a = epsilon * dt - delta;
  return a > delta ? a : delta;
}

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_SIMPLE_SMC_SIMPLE_LAW_H_
