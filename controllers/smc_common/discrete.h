// Discrete-time pieces of the thesis's C++ implementation (§5.2.2).
//
// Yaw error, eq. 5.2 (in radians): e0 = psi - psi_d, e2 = e0 - sgn(e0) 2 pi,
//   e = e2 if |e0| > |e2|, else e0   (sgn(0) = +1; a tie keeps e0, so +-pi stay).
//   Eq. 5.2 corrects one turn, enough when both angles lie in one 2 pi range.
//   WrapYawError first reduces e0 by whole turns (fmod), which is the identity
//   for |e0| < 2 pi, so it equals eq. 5.2 there and also handles references
//   that wind up (circles). Result in [-pi, pi].
// Trapezoidal integral, eq. 5.3:  I += (a_prev + a) dt / 2.
// Backward difference, eq. 5.4:   a_dot = (a - a_prev) / dt.
// Low-pass filter of the switching term (eq. 2.31, mu x_dot = -x + input),
//   discretised as the thesis code does (matched z-transform, DSOR
//   LowPassFilter): y <- (y - x) e^(-dt w_c) + x with w_c = 2 pi / mu, y(0) = 0.
//   Note w_c = 2 pi / mu: the cut-off is 1/mu Hz ("cutting frequency 1/mu Hz",
//   §4.2.1), i.e. a time constant mu / (2 pi), not mu.
#ifndef FATHOM_CONTROLLERS_SMC_COMMON_DISCRETE_H_
#define FATHOM_CONTROLLERS_SMC_COMMON_DISCRETE_H_

#include <cmath>

#include "switching.h"

namespace fathom::smc {

constexpr double kTwoPi = 6.283185307179586476925286766559;

// Eq. 5.2 exactly as written (radians): one turn of correction.
inline double YawErrorEq52(double yaw, double yaw_ref) {
  const double e0 = yaw - yaw_ref;
  const double e2 = e0 - Sign(e0) * kTwoPi;
  return std::fabs(e0) > std::fabs(e2) ? e2 : e0;
}

// Eq. 5.2 applied to an angle difference reduced by whole turns first.
inline double WrapAngle(double e) {
  const double r = std::fmod(e, kTwoPi);  // (-2 pi, 2 pi), sign of e
  const double e2 = r - Sign(r) * kTwoPi;
  return std::fabs(r) > std::fabs(e2) ? e2 : r;
}
inline double WrapYawError(double yaw, double yaw_ref) { return WrapAngle(yaw - yaw_ref); }

// Eq. 5.3: the increment of the integral over one step.
inline double TrapezoidIncrement(double a_prev, double a, double dt) { return 0.5 * (a_prev + a) * dt; }

// Eq. 5.4.
inline double BackwardDifference(double a, double a_prev, double dt) { return (a - a_prev) / dt; }

inline double Clamp(double x, double limit) { return x > limit ? limit : (x < -limit ? -limit : x); }

// First-order low-pass filter, matched z-transform (see above).
class LowPassFilter {
 public:
  // mu > 0 in s: the cut-off frequency is 1/mu Hz.
  explicit LowPassFilter(double mu = 1.0) : omega_c_(kTwoPi / mu) {}
  double Update(double x, double dt) {
    y_ = (y_ - x) * std::exp(-dt * omega_c_) + x;
    return y_;
  }
  double output() const { return y_; }
  void Reset() { y_ = 0.0; }
  // Running state: the output (the cut-off is configuration).
  template <class S>
  void State(S& s) {
    s(y_);
  }

 private:
  double omega_c_;
  double y_ = 0.0;
};

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_COMMON_DISCRETE_H_
