// The reference derivatives the sliding-mode laws need: u_d_dot, v_d_dot,
// psi_d_dot, psi_d_ddot.
//
// kDifference (the thesis's C++ code, eq. 5.4): backward differences of the
//   references at the controller's own rate,
//     u_d_dot[k]    = (u_d[k] - u_d[k-1]) / dt,      same for v_d,
//     psi_d_dot[k]  = wrap(psi_d[k] - psi_d[k-1]) / dt   (wrap: eq. 5.2, so a
//                     reference crossing +-pi gives no spike),
//     psi_d_ddot[k] = (psi_d_dot[k] - psi_d_dot[k-1]) / dt.
//   All are 0 at the first update (k = 0), and psi_d_ddot also at k = 1, as in
//   the thesis code. A reference step between updates therefore gives a
//   one-update pulse Delta/dt (and a +-Delta/dt^2 doublet in psi_d_ddot): the
//   discrete feed-forward of a step.
// kSignal: from the guidance's "ref_dot" signal: u_d_dot = ref_dot.u,
//   v_d_dot = ref_dot.v, psi_d_dot = ref_dot.yaw, and psi_d_ddot the backward
//   difference (5.4) of ref_dot.yaw (0 at the first update): "ref_dot" carries
//   no second derivative, and ref_dot.r is psi_d_ddot only for a guidance that
//   also sets ref.r = psi_d_dot.
// kNone: all four are 0 (pure regulation to piecewise-constant references).
#ifndef FATHOM_CONTROLLERS_SMC_COMMON_REFERENCE_RATES_H_
#define FATHOM_CONTROLLERS_SMC_COMMON_REFERENCE_RATES_H_

#include "discrete.h"
#include "model3dof.h"

namespace fathom::smc {

enum class RateSource { kDifference, kSignal, kNone };

class ReferenceRateEstimator {
 public:
  explicit ReferenceRateEstimator(RateSource source = RateSource::kDifference) : source_(source) {}

  // Call once per controller update, dt = time since the previous update.
  // `ref_dot` holds ref_dot.u, ref_dot.v, ref_dot.yaw (used by kSignal only).
  ReferenceRates Update(const PlanarReference& ref, const PlanarReference& ref_dot, double dt) {
    ReferenceRates out;
    if (source_ == RateSource::kDifference) {
      if (updates_ > 0) {
        diff_.u_dot = BackwardDifference(ref.u, last_.u, dt);
        diff_.v_dot = BackwardDifference(ref.v, last_.v, dt);
        const double yaw_dot = WrapAngle(ref.yaw - last_.yaw) / dt;
        if (updates_ > 1) diff_.yaw_ddot = BackwardDifference(yaw_dot, diff_.yaw_dot, dt);
        diff_.yaw_dot = yaw_dot;
      }
      out = diff_;
    } else if (source_ == RateSource::kSignal) {
      out.u_dot = ref_dot.u;
      out.v_dot = ref_dot.v;
      out.yaw_dot = ref_dot.yaw;
      out.yaw_ddot = updates_ > 0 ? BackwardDifference(ref_dot.yaw, last_dot_.yaw, dt) : 0.0;
    }
    last_ = ref;
    last_dot_ = ref_dot;
    ++updates_;
    return out;
  }
  void Reset() { *this = ReferenceRateEstimator(source_); }
  // Running state: the previous references and differences (source_ is configuration).
  template <class S>
  void State(S& s) {
    s(last_, last_dot_, diff_, updates_);
  }
  RateSource source() const { return source_; }

 private:
  RateSource source_;
  PlanarReference last_, last_dot_;
  ReferenceRates diff_;
  long updates_ = 0;
};

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_COMMON_REFERENCE_RATES_H_
