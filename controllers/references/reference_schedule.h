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

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

namespace fathom::references {

inline const std::array<const char*, 12>& VariableNames() {
  static const std::array<const char*, 12> kNames = {"x", "y", "z", "roll", "pitch", "yaw",
                                                     "u", "v", "w", "p", "q", "r"};
  return kNames;
}
inline int VariableIndex(const std::string& n) {
  for (int i = 0; i < 12; ++i)
    if (n == VariableNames()[i]) return i;
  return -1;
}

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

class ReferenceSchedule {
 public:
  void AddStep(Step s) {
    steps_.push_back(s);
    std::stable_sort(steps_.begin(), steps_.end(), [](const Step& a, const Step& b) { return a.at < b.at; });
  }
  void AddSine(const Sine& s) { sines_.push_back(s); }

  // Variables any segment names: the entries the plugin writes.
  std::array<bool, 12> Named() const {
    std::array<bool, 12> n{};
    for (const Step& s : steps_)
      for (int i = 0; i < 12; ++i) n[i] = n[i] || s.set[i];
    for (const Sine& s : sines_) n[s.var] = true;
    return n;
  }

  // ref and ref_dot at time t.
  void Evaluate(double t, double ref[12], double ref_dot[12]) const {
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
    ref[5] = std::remainder(ref[5], 2.0 * M_PI);
    if (ref[5] <= -M_PI) ref[5] += 2.0 * M_PI;
  }

 private:
  std::vector<Step> steps_;
  std::vector<Sine> sines_;
};

}  // namespace fathom::references

#endif  // FATHOM_CONTROLLERS_REFERENCES_REFERENCE_SCHEDULE_H_
