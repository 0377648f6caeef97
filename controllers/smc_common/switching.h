// Switching functions of the sliding-mode reaching laws (thesis §2.2.5).
//
//   Sign(s)      = -1 for s < 0, +1 for s >= 0. Eq. 2.26 gives sgn(0) = 0; the
//                  thesis's own code (and fathom) uses sgn(0) = +1.
//   Sat(s, D)    = 1 for s > D, s / D for |s| <= D, -1 for s < -D     (2.27)
//                  D > 0 is the boundary layer.
//   Relay(s, d)  = s / (|s| + d), d > 0                               (2.28)
#ifndef FATHOM_CONTROLLERS_SMC_COMMON_SWITCHING_H_
#define FATHOM_CONTROLLERS_SMC_COMMON_SWITCHING_H_

#include <cmath>

namespace fathom::smc {

inline double Sign(double s) { return s < 0.0 ? -1.0 : 1.0; }

inline double Sat(double s, double boundary) {
  if (s > boundary) return 1.0;
  if (s < -boundary) return -1.0;
  return s / boundary;
}

inline double Relay(double s, double delta) { return s / (std::fabs(s) + delta); }

enum class Switching { kSat, kRelay, kSign };

// `width` is the boundary layer D (kSat) or d (kRelay); kSign ignores it.
inline double Switch(Switching kind, double s, double width) {
  switch (kind) {
    case Switching::kSat: return Sat(s, width);
    case Switching::kRelay: return Relay(s, width);
    case Switching::kSign: return Sign(s);
  }
  return Sign(s);
}

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_COMMON_SWITCHING_H_
