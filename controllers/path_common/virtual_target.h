// The virtual target of the Lyapunov path-following laws (aguiar eq. 2.2,
// romulo eq. 2.3): the path parameter gamma (m of arc length, path.h) with
// second-order dynamics gamma_ddot given by the law, integrated at the
// guidance's period dt like the Farol stack does (semi-implicit Euler):
//
//   gamma_dot <- gamma_dot + gamma_ddot dt
//   gamma     <- gamma + gamma_dot dt
//
// held on the path: below 0, gamma = 0 and gamma_dot = max(gamma_dot, 0)
// (the stack's saturation at gamma_min); at the end L, gamma = L,
// gamma_dot = 0 and the mission is done (the stack stops when
// gamma >= gamma_max). Starts at gamma = 0, gamma_dot = 0.
//
// Reference: the current section comes from GammaSwitcher (hysteresis,
// section_switcher.h) and is evaluated at s = gamma - g_i, possibly just
// before its start (inside the band): p_d, p_d' (unit tangent), p_d''.
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_VIRTUAL_TARGET_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_VIRTUAL_TARGET_H_

#include <algorithm>

#include "path.h"
#include "section_switcher.h"

namespace fathom::path {

class VirtualTarget {
 public:
  void Reset() { gamma_ = gamma_dot_ = 0.0; done_ = false; }
  template <class S>
  void State(S& s) {
    s(gamma_, gamma_dot_, done_);
  }
  double gamma() const { return gamma_; }
  double gamma_dot() const { return gamma_dot_; }
  bool done() const { return done_; }

  void Step(double gamma_ddot, double dt, double length) {
    if (done_) return;
    gamma_dot_ += gamma_ddot * dt;
    gamma_ += gamma_dot_ * dt;
    if (gamma_ < 0.0) {
      gamma_ = 0.0;
      gamma_dot_ = std::max(gamma_dot_, 0.0);
    }
    if (gamma_ >= length) {
      gamma_ = length;
      gamma_dot_ = 0.0;
      done_ = true;
    }
  }

 private:
  double gamma_ = 0.0, gamma_dot_ = 0.0;
  bool done_ = false;
};

struct PathPoint {
  int section = 0;
  double s = 0.0;  // local parameter on that section (may be < 0 in the band)
  Vec2 p = Vec2::Zero(), d1 = Vec2::Zero(), d2 = Vec2::Zero();  // p_d, p_d', p_d''
  double heading = 0.0, curvature = 0.0;
};

inline PathPoint ReferenceAt(const Path& path, GammaSwitcher* switcher, double gamma) {
  PathPoint r;
  r.section = switcher->Update(path, gamma);
  const Section& sec = path.section(r.section);
  r.s = gamma - path.start(r.section);
  r.p = sec.Position(r.s);
  r.d1 = sec.Tangent(r.s);
  r.d2 = sec.SecondDerivative(r.s);
  r.heading = sec.Heading(r.s);
  r.curvature = sec.curvature();
  return r;
}

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_VIRTUAL_TARGET_H_
