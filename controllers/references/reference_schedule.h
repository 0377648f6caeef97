// references — a guidance plugin writing the bus signals "ref" and "ref_dot"
// (state layout: x y z roll pitch yaw u v w p q r, NED / FRD, SI, rad) from a
// schedule, for step experiments and closed-loop tests.
//
// Segments (child elements, any number, applied in time order):
//   <step at="t" u="0.3" yaw="0.5" .../>   from t on, each variable named takes
//                                          that value (piecewise constant; the
//                                          variables not named keep theirs)
//   <sine var="yaw" from to amplitude frequency phase/>
//        adds amplitude sin(2 pi f (t - from) + phase) to `var` while active,
//        and its derivative 2 pi f amplitude cos(...) to ref_dot
//   <inertial_velocity from="0" to="inf" xdot="0.2" ydot="0.2" heading="reference"/>
//        while active (from <= t < to), replaces u and v by the body-frame
//        velocity of a constant NED velocity reference (xdot_d, ydot_d) — the
//        thesis's "Inertial to Body Frame" block (§5.1.2, eq. 3.13-3.15):
//          [u_d v_d]^T = R(psi)^T [xdot_d ydot_d]^T                       (3.13)
//            u_d =  xdot_d cos psi + ydot_d sin psi
//            v_d = -xdot_d sin psi + ydot_d cos psi
//          [udot_d vdot_d]^T = -S(r) R^T [xdot_d ydot_d]^T + R^T [xddot ydd]^T
//                            = [ r v_d, -r u_d ]^T   (xddot = yddot = 0) (3.14-3.15)
//        heading="reference" (default): psi = the yaw reference and r = its
//          derivative, after the other segments (e.g. the E1 yaw reference
//          psi_d = 1.5 cos(0.4 t), a <sine var="yaw"> with phase pi/2). The
//          thesis's block takes the Reference signal (psi, xdot, ydot and their
//          derivatives, §5.1.2 and Fig. 5.1). If no segment names yaw, the yaw
//          reference already on the bus (another guidance plugin's) is used.
//        heading="measured": psi = measured yaw and r = measured yaw rate from
//          "state_meas" (or "state" when no sensor writes state_meas).
//        Outside its interval u and v are whatever the steps say (0 if none).
// Variables: x y z roll pitch yaw u v w p q r. Angles in rad; yaw references are
// wrapped to (-pi, pi]. Steps have ref_dot = 0 (a jump has no derivative).
// The plugin writes only the variables some segment names (before the first
// step that names one, it is 0), so a guidance plugin can own the others.
//
//   <plugin file="references">
//     <step at="0" u="0.3" z="2" yaw="0"/>
//     <step at="20" yaw="1.57"/>
//     <sine var="z" from="40" to="80" amplitude="0.5" frequency="0.05"/>
//   </plugin>
#ifndef FATHOM_CONTROLLERS_REFERENCES_REFERENCE_SCHEDULE_H_
#define FATHOM_CONTROLLERS_REFERENCES_REFERENCE_SCHEDULE_H_

#include <fathom/marine/names.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fathom::references {

// The state names (x y z roll pitch yaw u v w p q r), and the index of one (-1: none).
inline const std::array<const char*, 12>& VariableNames() { return marine::kStateNames; }
inline int VariableIndex(const std::string& n) { return marine::StateIndex(n); }

struct Step {
  double at = 0.0;
  std::array<bool, 12> set{};
  std::array<double, 12> value{};
};
struct Sine {
  int var = 0;
  double from = 0.0, to = std::numeric_limits<double>::infinity();
  double amplitude = 0.0, frequency = 0.0, phase = 0.0;
};

struct InertialVelocity {
  double from = 0.0, to = std::numeric_limits<double>::infinity();
  double xdot = 0.0, ydot = 0.0;  // NED velocity reference, m/s
  bool measured_heading = false;  // false: psi from the reference; true: measured
};

// Eq. 3.13-3.15 for constant (xdot, ydot): writes u, v into ref and their
// derivatives into ref_dot, given the heading psi and its rate r.
inline void InertialToBody(double xdot, double ydot, double psi, double r, double ref[12],
                           double ref_dot[12]) {
  const double c = std::cos(psi), s = std::sin(psi);
  const double u = xdot * c + ydot * s, v = -xdot * s + ydot * c;
  ref[6] = u;
  ref[7] = v;
  ref_dot[6] = r * v;
  ref_dot[7] = -r * u;
}

class ReferenceSchedule {
 public:
  void AddStep(Step s) {
    steps_.push_back(s);
    std::stable_sort(steps_.begin(), steps_.end(), [](const Step& a, const Step& b) { return a.at < b.at; });
  }
  void AddSine(const Sine& s) { sines_.push_back(s); }
  void AddInertialVelocity(const InertialVelocity& s) { inertial_.push_back(s); }
  bool NeedsMeasuredHeading() const {
    for (const InertialVelocity& s : inertial_)
      if (s.measured_heading) return true;
    return false;
  }

  // Variables any segment names: the entries the plugin writes.
  std::array<bool, 12> Named() const {
    std::array<bool, 12> n{};
    for (const Step& s : steps_)
      for (int i = 0; i < 12; ++i) n[i] = n[i] || s.set[i];
    for (const Sine& s : sines_) n[s.var] = true;
    if (!inertial_.empty()) n[6] = n[7] = true;
    return n;
  }

  // ref and ref_dot at time t. bus_yaw / bus_yaw_dot: the yaw reference already
  // on the bus (used by heading="reference" when no segment names yaw);
  // meas_yaw / meas_r: the measured heading (heading="measured").
  void Evaluate(double t, double ref[12], double ref_dot[12], double bus_yaw = 0.0, double bus_yaw_dot = 0.0,
                double meas_yaw = 0.0, double meas_r = 0.0) const {
    for (int i = 0; i < 12; ++i) ref[i] = ref_dot[i] = 0.0;
    for (const Step& s : steps_) {
      if (s.at > t) break;
      for (int i = 0; i < 12; ++i)
        if (s.set[i]) ref[i] = s.value[i];
    }
    for (const Sine& s : sines_) {
      if (t < s.from || t >= s.to) continue;
      const double w = 2.0 * M_PI * s.frequency, a = w * (t - s.from) + s.phase;
      ref[s.var] += s.amplitude * std::sin(a);
      ref_dot[s.var] += s.amplitude * w * std::cos(a);
    }
    const bool yaw_named = Named()[5];
    for (const InertialVelocity& s : inertial_) {
      if (t < s.from || t >= s.to) continue;
      double psi = yaw_named ? ref[5] : bus_yaw, r = yaw_named ? ref_dot[5] : bus_yaw_dot;
      if (s.measured_heading) psi = meas_yaw, r = meas_r;
      InertialToBody(s.xdot, s.ydot, psi, r, ref, ref_dot);
    }
    ref[5] = std::remainder(ref[5], 2.0 * M_PI);
    if (ref[5] <= -M_PI) ref[5] += 2.0 * M_PI;
  }

 private:
  std::vector<Step> steps_;
  std::vector<Sine> sines_;
  std::vector<InertialVelocity> inertial_;
};

}  // namespace fathom::references

#endif  // FATHOM_CONTROLLERS_REFERENCES_REFERENCE_SCHEDULE_H_
