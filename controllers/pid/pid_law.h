// pid — the thesis stack's inner-loop PID (DSOR Farol stack, thesis §2.2.1 and
// §5.2), one loop per degree of freedom, several loops per plugin instance.
//
// The law, per loop, at each update of period dt (the plugin's own rate):
//
//   e      = ref - x                          (angles: wrapped, eq. 5.2)
//   e_s    = sat(e, min_error, max_error)     error saturation
//   I     <- sat(I + e_s dt, min_integral, max_integral)   rectangular sum
//   D      = approximate derivative of e_s (or of -x), eq. 2.7, see below
//   out    = kff |ref| ref + kff_d ref_dot + (kff_lin + kff_quad |x|) x
//          + kp e_s + ki I + kd D
//   if out > max_output or out < min_output:  out is clamped and the integral
//          step just taken is undone (I is back to its previous value), so the
//          integral does not grow while the output is saturated (anti-windup).
//
// Feed-forward: kff |ref| ref is the quadratic drag at the reference (thesis
// stack: a surge kff of 52 against X_|u|u = -46.27 kg/m), kff_d ref_dot the
// inertia, and (kff_lin + kff_quad |x|) x a drag compensation at the measured
// value x (kff_lin = -Xu, kff_quad = -Xuu cancel the damping exactly).
//
// Approximate derivative (thesis eq. 2.7, Araki): C(s) = kp (1 + 1/(T_I s) +
// T_D D(s)) with T_D = kd/kp and D(s) = s / (1 + (T_D/gamma) s), i.e. a
// first-order low-pass of time constant tf = T_D/gamma = kd/(kp gamma) on the
// derivative. Discretised with the exact pole (y <- a y + (1 - a) x, a =
// exp(-dt/tf), the stack's own low-pass form) on the backward difference (eq. 5.4):
//
//   D_k = a D_{k-1} + (1 - a) (s_k - s_{k-1}) / dt,   s = e_s (or -x)
//
// tf = 0 (the default) gives a = 0, the plain backward difference the thesis
// stack uses. The first update after configure or reset has no previous sample:
// its derivative is 0 (no kick). A unit step in s gives D_k = (1 - a) a^k / dt,
// whose sum times dt is exactly 1, the area of the continuous s/(1 + tf s) step
// response (1/tf) exp(-t/tf).
//
// Derivative of the error (default, as the thesis stack: a reference step
// kicks the output for one update) or of the measurement (-x: no kick, the
// same damping for a constant reference).
//
// Angles (roll, pitch, yaw loops): the error is wrapped into [-pi, pi] by the
// rule of eq. 5.2 in radians: with e0 = ref - x reduced to (-2 pi, 2 pi),
// e = e0 if |e0| <= |e0 - sgn(e0) 2 pi|, else e0 - sgn(e0) 2 pi (the short way
// round; at exactly +-pi, where eq. 5.2 is silent, e0 is kept). Eq. 5.2 is
// written for psi - psi_d; the rule is odd, so it serves ref - x alike. The
// differences of the derivative are wrapped the same way, so crossing +-pi
// does not spike D.
//
// Loops: one child element of <plugin file="pid"> per DOF. x is read from
// "state_meas", ref and ref_dot from "ref" / "ref_dot" (state layout), and the
// output goes to one component of the body wrench (FRD, at the body origin):
//
//   element     x (state)          output     log columns
//   <surge>     u      m/s         X  N       ref_u     err_u
//   <sway>      v      m/s         Y  N       ref_v     err_v
//   <heave>     w      m/s         Z  N       ref_w     err_w      (velocity loop)
//   <depth>     z      m (NED down) Z N       ref_z     err_z      (position loop)
//   <roll>      roll   rad         K  N m     ref_roll  err_roll   (angle, wrapped)
//   <pitch>     pitch  rad         M  N m     ref_pitch err_pitch  (angle, wrapped)
//   <yaw>       yaw    rad         N  N m     ref_yaw   err_yaw    (angle, wrapped)
//   <yaw_rate>  r      rad/s       N  N m     ref_r     err_r
//
// err_<v> is logged as x - ref = -e (wrapped for angles, before saturation):
// the thesis's tilde sign (psi~ = psi - psi_d, eq. 5.2), the same as the SMC
// plugins' err_ columns, so runs compare column by column. Depth and
// angle loops command body-frame components: exact when level, the usual
// small-angle inner loop otherwise. The loops of one instance share its rate
// (rate="10"); run a second instance for a second rate.
//
// Ownership: a loop must drive a wrench component the instance owns
// (dofs="..."; without dofs= it owns all six) or configuration fails naming
// the loop; owned components without a loop command 0. At most one loop per
// component: <depth> with <heave>, or <yaw> with <yaw_rate>, is an error. At
// least one loop is required.
//
// Attributes of every loop element (all optional; units of the loop):
//   kp ki kd                    0      PID gains
//   kff kff_d kff_lin kff_quad  0      feed-forward gains (see the law)
//   max_error / min_error       none   error saturation; max alone: [-max, max]
//   max_integral / min_integral none   integral saturation (units in s)
//   max_output / min_output     none   output clamp (N or N m)
//   tf                          0 s    derivative low-pass time constant
//   gamma                       -      eq. 2.7 instead of tf: tf = kd/(kp gamma)
//   derivative                  error  "error" or "measurement"
// A bound given alone as min_* leaves the other side open. Error and integral
// ranges must contain 0; min < max.
//
// Metrics (summary.json, per loop): rms_err_<v> and max_err_<v> (over the
// updates), sat_time_<v> (s with the output clamped). Reset clears integrals,
// filters, previous samples and the metric sums.
//
// Example (thesis §5.2.4: SMC on u v yaw, this PID on z roll pitch; BlueROV):
//   <plugin file="smc_improved" rate="10" dofs="u v yaw"> ... </plugin>
//   <plugin file="pid" rate="10" dofs="z roll pitch">
//     <depth kp="40" ki="4" kd="40" max_integral="5" max_output="80"/>
//     <roll kp="5" kd="2" max_output="10"/>
//     <pitch kp="5" kd="2" max_output="10"/>
//   </plugin>
// or the thesis stack's BlueROV gains for the horizontal loops (VEHICLES.md):
//   <plugin file="pid" rate="10" dofs="u v yaw">
//     <surge kp="10" kff="52" max_output="81"/>
//     <sway kp="10" kff="52" max_output="81"/>
//     <yaw kp="1.146" kd="0.859"/>
//   </plugin>
//
// Differences from the Farol stack's code, on purpose: the drag feed-forward
// uses the measured x (the stack passes error + ref = 2 ref - x there); the
// first derivative after a (re)start is 0 (the stack differences against a
// zero previous error); references come from the bus (no timeout logic).
//
// Pure math (no plugin, no Eigen needed); unit-tested in tests/controllers/test_pid.cc.
#ifndef FATHOM_CONTROLLERS_PID_PID_LAW_H_
#define FATHOM_CONTROLLERS_PID_PID_LAW_H_

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace fathom::pid {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Range {
  double min = -kInf;
  double max = kInf;
  double Clamp(double v) const { return std::min(std::max(v, min), max); }
};

enum class DerivativeOf { kError, kMeasurement };

struct Gains {
  double kp = 0.0, ki = 0.0, kd = 0.0;
  double kff = 0.0, kff_d = 0.0, kff_lin = 0.0, kff_quad = 0.0;
  Range error, integral, output;
  double tf = 0.0;  // derivative filter time constant, s (0: backward difference)
  DerivativeOf derivative = DerivativeOf::kError;
  bool angle = false;  // wrap errors (eq. 5.2)
};

// Eq. 5.2 in radians, for any finite e0: the equivalent angle in [-pi, pi]
// (+-pi kept as given when e0 is exactly an odd multiple of pi).
inline double WrapError(double e0) {
  constexpr double kTwoPi = 2.0 * M_PI;
  e0 = std::fmod(e0, kTwoPi);  // (-2 pi, 2 pi), sign of e0
  if (e0 == 0.0) return e0;
  const double alt = e0 - std::copysign(kTwoPi, e0);
  return std::fabs(e0) <= std::fabs(alt) ? e0 : alt;
}

// Every term of one update, for logs and tests.
struct Terms {
  double error = 0.0;      // e (wrapped), before saturation
  double error_sat = 0.0;  // e_s
  double ff = 0.0, ff_d = 0.0, ff_drag = 0.0;
  double p = 0.0, i = 0.0, d = 0.0;
  double derivative = 0.0;  // D
  double unclamped = 0.0;   // out before the clamp
  double out = 0.0;
  bool saturated = false;
};

class Law {
 public:
  Law() = default;
  explicit Law(const Gains& g) : g_(g) {
    if (!(g.tf >= 0.0)) throw std::invalid_argument("pid: derivative time constant tf must be >= 0");
  }

  const Gains& gains() const { return g_; }
  double integral() const { return integral_; }
  double derivative() const { return d_; }

  void Reset() {
    integral_ = 0.0;
    d_ = 0.0;
    prev_ = 0.0;
    has_prev_ = false;
  }
  // Running state: the integral, the filtered derivative and its last input.
  template <class S>
  void State(S& s) {
    s(integral_, d_, prev_, has_prev_);
  }

  // One update: reference, its derivative, the measurement, dt > 0 (s).
  Terms Update(double ref, double ref_dot, double x, double dt) {
    if (!(dt > 0.0)) throw std::invalid_argument("pid: dt must be > 0");
    Terms t;
    t.error = g_.angle ? WrapError(ref - x) : ref - x;
    t.error_sat = g_.error.Clamp(t.error);

    const double integral_before = integral_;
    integral_ = g_.integral.Clamp(integral_ + t.error_sat * dt);

    const double s = g_.derivative == DerivativeOf::kError ? t.error_sat : -x;
    double diff = has_prev_ ? s - prev_ : 0.0;
    if (g_.angle) diff = WrapError(diff);
    const double a = g_.tf > 0.0 ? std::exp(-dt / g_.tf) : 0.0;
    d_ = a * d_ + (1.0 - a) * diff / dt;
    prev_ = s;
    has_prev_ = true;

    t.derivative = d_;
    t.ff = g_.kff * std::fabs(ref) * ref;
    t.ff_d = g_.kff_d * ref_dot;
    t.ff_drag = (g_.kff_lin + g_.kff_quad * std::fabs(x)) * x;
    t.p = g_.kp * t.error_sat;
    t.i = g_.ki * integral_;
    t.d = g_.kd * d_;
    t.unclamped = t.ff + t.ff_d + t.ff_drag + t.p + t.i + t.d;
    t.saturated = t.unclamped > g_.output.max || t.unclamped < g_.output.min;
    if (t.saturated) integral_ = integral_before;  // anti-windup: undo the last step
    t.out = g_.output.Clamp(t.unclamped);
    return t;
  }

 private:
  Gains g_;
  double integral_ = 0.0;
  double d_ = 0.0;      // filtered derivative
  double prev_ = 0.0;   // previous derivative input
  bool has_prev_ = false;
};

}  // namespace fathom::pid

#endif  // FATHOM_CONTROLLERS_PID_PID_LAW_H_
