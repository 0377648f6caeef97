// smc_improved — the thesis's improved sliding-mode controllers (§4.2) for
// surge, sway and yaw, on the 3-DOF model of eq. 3.16 (../smc_common/model3dof.h),
// with the implementation details of the thesis's C++ code (§5.2.2).
//
// Surge and sway control the integrals alpha = int u, beta = int v (4.13), so
// their surfaces are second order; yaw uses psi. Errors are state minus
// reference. Each DOF has a conventional surface s0, an exponentially fading
// term z that makes s(0) = 0 (Pan et al., eq. 2.9), and a reaching law
// s_dot = -k_c s + tau1_av / m:
//
//   surge:  s0_a = (u - u_d) + lambda_u (alpha - alpha_d)                       (4.16)
//           s_a  = s0_a - s0_a(t0) e^(-k_c,u (t - t0))                         (4.15, 4.17)
//           tau_u = -m_v v r + d_u u - m_u [-u_d_dot + lambda_u (u - u_d) + k_c,u s0_a]
//                   + tau_u1_av                                                 (4.24)
//           tau_u1 = -m_u eps_u sgn(s_a),  mu_u tau_u1_av_dot = -tau_u1_av + tau_u1  (4.22-4.23)
//   sway:   s0_b = (v - v_d) + lambda_v (beta - beta_d)                         (4.26)
//           tau_v = m_u u r + d_v v - m_v [-v_d_dot + lambda_v (v - v_d) + k_c,v s0_b]
//                   + tau_v1_av,   tau_v1 = -m_v eps_v sgn(s_b)                 (4.25, 4.28)
//   yaw:    s0_psi = (r - psi_d_dot) + lambda_psi (psi - psi_d)                 (4.31)
//           tau_r = -m_uv u v + d_r r - m_r [-psi_d_ddot + lambda_psi (r - psi_d_dot)
//                   + k_c,psi s0_psi] + tau_r1_av,  tau_r1 = -m_r eps_psi sgn(s_psi)  (4.30, 4.33)
//
// Discrete implementation (thesis code, §5.2.2), one update every dt (the
// plugin's period; the thesis ran at 10 Hz):
//  - alpha~ = alpha - alpha_d by the trapezoidal rule (5.3) on u - u_d:
//      alpha~ += ((u - u_d)[k-1] + (u - u_d)[k]) dt / 2, from 0 at the first
//    update, then saturated at +-integral_limit (0.05 m): the integral
//    saturation anti-windup of §5.2.2. Same for beta~.
//  - psi - psi_d wrapped as eq. 5.2 (../smc_common/discrete.h).
//  - reference derivatives by backward differences (5.4) unless told otherwise
//    (../smc_common/reference_rates.h).
//  - t0 is the time of the first update, where s0(t0) is latched, so s = 0 there.
//  - sgn(0) = +1; the filter is y <- (y - x) e^(-dt w_c) + x, w_c = 2 pi / mu,
//    y = 0 at the start (a cut-off of 1/mu Hz).
//
// Frames and units: body FRD at the origin, yaw from north clockwise; u, v in
// m/s, r in rad/s, yaw in rad; tau_u, tau_v in N, tau_r in N m. s_u, s_v in
// m/s and s_yaw in rad/s; lambda, k_c in 1/s; eps_u, eps_v in m/s^2, eps_psi
// in rad/s^2; mu in s; alpha~, beta~ in m.
//
// What to expect (zero-order hold at period dt, exact model): per update
//   s0[k+1] ~ (1 - k_c dt) s0[k] + dt tau1_av[k] / m,   z[k+1] = e^(-k_c dt) z[k],
// and |tau1_av| <= m eps, so for 0 < k_c dt < 2 the sliding variable ends in
//   |s| <= eps dt / (1 - |1 - k_c dt|)        (= eps / k_c when k_c dt <= 1).
// k_c dt >= 2 makes the discrete loop unstable. Table 5.2 at 10 Hz
// (k_c dt = 1.5): |s_u|, |s_v| <= 0.004 m/s, |s_yaw| <= 0.06 rad/s; Table 5.3
// at 10 Hz: |s_u|, |s_v| <= 0.025 m/s, |s_yaw| <= 0.056 rad/s. For
// 1 < k_c dt < 2 the loop factor 1 - k_c dt is negative and sgn(s) sustains a
// period-2 cycle: s alternates with amplitude
//   s* = eps dt (1 - p) / ((1 + p) (2 - k_c dt)),  p = e^(-dt 2 pi / mu),
// so tau alternates every update (Table 5.2 at 10 Hz: 5.8 N m in yaw on
// MEDUSA). These are per-DOF figures for an exact model, neglecting the
// vehicle's own damping within one update (d dt / m << 1); the Coriolis terms
// are cancelled only at the update instants, so one DOF's cycle leaks into
// the others. A model error adds an unmodelled acceleration b: while
// |b| < eps the switching term absorbs it; beyond, s settles near
// (b -+ eps) / k_c, alpha~ saturates and a steady velocity error remains.
//
// Parameters (attributes of child elements <surge>, <sway>, <yaw>, the element
// names of the pid plugin; defaults: thesis Table 5.2, MEDUSA; Table 5.3,
// BlueROV: see the second example)
//   | key            | default | unit    | meaning                                 |
//   | surge.lambda   | 0.5     | 1/s     | surge surface slope lambda_alpha (> 0)  |
//   | surge.epsilon  | 0.02    | m/s^2   | surge switching gain eps_u (> 0)        |
//   | surge.k_c      | 15      | 1/s     | surge exponential reaching rate (> 0)   |
//   | surge.mu       | 0.2     | s       | surge switching filter, cut-off 1/mu Hz |
//   | sway.lambda .. | 0.5, 0.02, 15, 0.2 | | sway, as surge                        |
//   | yaw.lambda     | 0.5     | 1/s     | yaw surface slope                       |
//   | yaw.epsilon    | 0.3     | rad/s^2 | yaw switching gain                      |
//   | yaw.k_c        | 15      | 1/s     | yaw exponential reaching rate           |
//   | yaw.mu         | 0.8     | s       | yaw switching filter                    |
//   | integral_limit | 0.05    | m       | saturation of alpha~, beta~ (> 0)       |
// plus the model, ref_derivatives and metrics_from parameters of
// ../smc_common/plugin_config.h (vehicle="model" by default: the vehicle's own
// URDF values; model_error="1.25" makes every model value 25 % too large).
//
// Owned DOFs: dofs="u v yaw" by default; a subset (dofs="yaw") computes only
// those laws. Heave, roll or pitch are refused (give them to pid). References
// are read from "ref" (u, v, yaw) and, with ref_derivatives="signal", from
// "ref_dot" (u, v, yaw); the state from "state_meas".
//
// Log columns (owned DOFs only): ref_u err_u s_u z_u err_alpha tau1av_u,
// ref_v err_v s_v z_v err_beta tau1av_v, ref_yaw err_yaw s_yaw z_yaw
// tau1av_yaw (err_alpha = alpha~ in m, z_* the fading term, tau1av_* the
// filtered switching term in N or N m). Metrics (Finish, owned DOFs, updates
// from metrics_from on): rms_err_<d>, max_err_<d>, max_s_<d>, chatter_<d>
// (total variation of tau per second, <fathom/marine/channel_stats.h>).
//
// Examples:
//   <!-- MEDUSA, thesis Table 5.2 (the defaults), 25 % model error -->
//   <plugin file="smc_improved" rate="10" vehicle="medusa" model_error="1.25"/>
//   <!-- BlueROV2 Heavy, thesis Table 5.3, with pid on z, roll, pitch -->
//   <plugin file="smc_improved" rate="10" dofs="u v yaw" vehicle="bluerov2_heavy">
//     <surge lambda="0.3" epsilon="0.02" k_c="0.8" mu="1"/>
//     <sway lambda="0.3" epsilon="0.02" k_c="0.8" mu="1"/>
//     <yaw lambda="1.2" epsilon="0.1" k_c="1.8" mu="1"/>
//   </plugin>
#ifndef FATHOM_CONTROLLERS_SMC_IMPROVED_SMC_IMPROVED_LAW_H_
#define FATHOM_CONTROLLERS_SMC_IMPROVED_SMC_IMPROVED_LAW_H_

#include <cmath>

#include "controllers/smc_common/discrete.h"
#include "controllers/smc_common/model3dof.h"
#include "controllers/smc_common/switching.h"

namespace fathom::smc {

struct ImprovedChannelGains {
  double lambda, epsilon, k_c, mu;
};

struct ImprovedSmcGains {
  ImprovedChannelGains u{0.5, 0.02, 15.0, 0.2};
  ImprovedChannelGains v{0.5, 0.02, 15.0, 0.2};
  ImprovedChannelGains yaw{0.5, 0.3, 15.0, 0.8};
  double integral_limit = 0.05;  // m
};

// Thesis Table 5.3 (BlueROV, C++/ROS).
inline ImprovedSmcGains Table53Gains() {
  ImprovedSmcGains g;
  g.u = {0.3, 0.02, 0.8, 1.0};
  g.v = {0.3, 0.02, 0.8, 1.0};
  g.yaw = {1.2, 0.1, 1.8, 1.0};
  return g;
}

// eq. 4.24
inline double ImprovedSurgeTau(const Model3Dof& m, double lambda, double k_c, const PlanarState& x, double u_d,
                               double u_d_dot, double s0, double tau1_av) {
  return -m.m_v * x.v * x.r + m.d_u(x.u) * x.u - m.m_u * (-u_d_dot + lambda * (x.u - u_d) + k_c * s0) + tau1_av;
}

// eq. 4.25
inline double ImprovedSwayTau(const Model3Dof& m, double lambda, double k_c, const PlanarState& x, double v_d,
                              double v_d_dot, double s0, double tau1_av) {
  return m.m_u * x.u * x.r + m.d_v(x.v) * x.v - m.m_v * (-v_d_dot + lambda * (x.v - v_d) + k_c * s0) + tau1_av;
}

// eq. 4.30
inline double ImprovedYawTau(const Model3Dof& m, double lambda, double k_c, const PlanarState& x,
                             double yaw_d_dot, double yaw_d_ddot, double s0, double tau1_av) {
  return -m.m_uv * x.u * x.v + m.d_r(x.r) * x.r -
         m.m_r * (-yaw_d_ddot + lambda * (x.r - yaw_d_dot) + k_c * s0) + tau1_av;
}

// eq. 4.23, 4.28, 4.33: the switching term before its filter.
inline double SwitchingTerm(double mass, double epsilon, double s) { return -mass * epsilon * Sign(s); }

// Ultimate bound on |s| of the discrete loop (see above); infinite if k_c dt >= 2.
inline double ImprovedSlidingBound(double epsilon, double k_c, double dt) {
  const double a = 1.0 - std::fabs(1.0 - k_c * dt);
  return a > 0.0 ? epsilon * dt / a : INFINITY;
}

struct ImprovedChannel {
  double err = 0.0;       // u - u_d, v - v_d, wrapped psi - psi_d
  double integral = 0.0;  // alpha~, beta~ (m); yaw: 0
  double s0 = 0.0, z = 0.0, s = 0.0;
  double tau1 = 0.0, tau1_av = 0.0;
  double tau = 0.0;
};
struct ImprovedSmcOutput {
  ImprovedChannel u, v, yaw;
};

// The stateful controller: integrals, latched s0(t0), filters.
class ImprovedSmc {
 public:
  ImprovedSmc() : ImprovedSmc(Model3Dof{}, ImprovedSmcGains{}) {}
  ImprovedSmc(const Model3Dof& model, const ImprovedSmcGains& gains)
      : model_(model), gains_(gains), lpf_{LowPassFilter(gains.u.mu), LowPassFilter(gains.v.mu),
                                           LowPassFilter(gains.yaw.mu)} {}

  // One update at time t (s), dt (s) after the previous one. Laws of DOFs not
  // owned are skipped (their channels stay zero); the integrals always run.
  ImprovedSmcOutput Update(double t, double dt, const PlanarState& x, const PlanarReference& ref,
                           const ReferenceRates& rates, bool own_u = true, bool own_v = true, bool own_yaw = true) {
    const double e_u = x.u - ref.u, e_v = x.v - ref.v;
    if (started_) {
      alpha_err_ = Clamp(alpha_err_ + TrapezoidIncrement(last_e_u_, e_u, dt), gains_.integral_limit);
      beta_err_ = Clamp(beta_err_ + TrapezoidIncrement(last_e_v_, e_v, dt), gains_.integral_limit);
    } else {
      t0_ = t;
    }
    last_e_u_ = e_u;
    last_e_v_ = e_v;
    const double since = t - t0_;
    ImprovedSmcOutput o;
    if (own_u) {
      ImprovedChannel& c = o.u;
      c.err = e_u;
      c.integral = alpha_err_;
      c.s0 = e_u + gains_.u.lambda * alpha_err_;
      Surface(0, gains_.u, model_.m_u, since, dt, &c);
      c.tau = ImprovedSurgeTau(model_, gains_.u.lambda, gains_.u.k_c, x, ref.u, rates.u_dot, c.s0, c.tau1_av);
    }
    if (own_v) {
      ImprovedChannel& c = o.v;
      c.err = e_v;
      c.integral = beta_err_;
      c.s0 = e_v + gains_.v.lambda * beta_err_;
      Surface(1, gains_.v, model_.m_v, since, dt, &c);
      c.tau = ImprovedSwayTau(model_, gains_.v.lambda, gains_.v.k_c, x, ref.v, rates.v_dot, c.s0, c.tau1_av);
    }
    if (own_yaw) {
      ImprovedChannel& c = o.yaw;
      c.err = WrapYawError(x.yaw, ref.yaw);
      c.s0 = (x.r - rates.yaw_dot) + gains_.yaw.lambda * c.err;
      Surface(2, gains_.yaw, model_.m_r, since, dt, &c);
      c.tau = ImprovedYawTau(model_, gains_.yaw.lambda, gains_.yaw.k_c, x, rates.yaw_dot, rates.yaw_ddot, c.s0,
                             c.tau1_av);
    }
    started_ = true;
    return o;
  }

  void Reset() { *this = ImprovedSmc(model_, gains_); }
  // Running state: filters, integrals, the start of the run and the previous
  // errors (model and gains are configuration).
  template <class S>
  void State(S& s) {
    s(lpf_[0], lpf_[1], lpf_[2], started_, t0_, s0_init_, alpha_err_, beta_err_, last_e_u_, last_e_v_);
  }
  double alpha_error() const { return alpha_err_; }
  double beta_error() const { return beta_err_; }
  const Model3Dof& model() const { return model_; }
  const ImprovedSmcGains& gains() const { return gains_; }

 private:
  // z, s, the switching term and its filter for channel i (0 u, 1 v, 2 yaw).
  void Surface(int i, const ImprovedChannelGains& g, double mass, double since, double dt, ImprovedChannel* c) {
    if (!started_) s0_init_[i] = c->s0;
    c->z = -s0_init_[i] * std::exp(-g.k_c * since);
    c->s = c->s0 + c->z;
    c->tau1 = SwitchingTerm(mass, g.epsilon, c->s);
    c->tau1_av = lpf_[i].Update(c->tau1, dt);
  }

  Model3Dof model_;
  ImprovedSmcGains gains_;
  LowPassFilter lpf_[3];
  bool started_ = false;
  double t0_ = 0.0;
  double s0_init_[3] = {0.0, 0.0, 0.0};
  double alpha_err_ = 0.0, beta_err_ = 0.0;
  double last_e_u_ = 0.0, last_e_v_ = 0.0;
};

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_IMPROVED_SMC_IMPROVED_LAW_H_
