// pid: the manual is controllers/pid/pid_law.h.
#include <fathom/marine/names.h>
#include <fathom/plugin.hpp>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "pid_law.h"

namespace {

using fathom::Param;
using fathom::ParamError;
using fathom::ParamSpec;
using fathom::Params;
namespace pid = fathom::pid;

// One loop kind: its element name, the state it measures (its log variable
// is that state's name), the wrench component it drives and units.
struct LoopDef {
  const char* name;
  int state;
  int wrench;
  bool angle;
  const char* in;   // unit of the controlled variable
  const char* out;  // unit of the output
};
constexpr int kNumLoops = 8;
const std::array<LoopDef, kNumLoops> kLoops = {{
    {"surge", FATHOM_U, FATHOM_TX, false, "m/s", "N"},
    {"sway", FATHOM_V, FATHOM_TY, false, "m/s", "N"},
    {"heave", FATHOM_W, FATHOM_TZ, false, "m/s", "N"},
    {"depth", FATHOM_Z, FATHOM_TZ, false, "m", "N"},
    {"roll", FATHOM_ROLL, FATHOM_TK, true, "rad", "N m"},
    {"pitch", FATHOM_PITCH, FATHOM_TM, true, "rad", "N m"},
    {"yaw", FATHOM_YAW, FATHOM_TN, true, "rad", "N m"},
    {"yaw_rate", FATHOM_R, FATHOM_TN, false, "rad/s", "N m"},
}};
// The log variable of a loop: u v w z roll pitch yaw r.
std::string Var(const LoopDef& L) { return fathom::marine::kStateNames[static_cast<size_t>(L.state)]; }
// The wrench components (X Y Z K M N), and a dofs= word that owns each.
const char* const kWrenchWhat[6] = {"surge force", "sway force", "heave force",
                                    "roll moment", "pitch moment", "yaw moment"};
std::string WrenchName(int k) {
  return std::string(fathom::marine::kWrenchNames[static_cast<size_t>(k)]) + " (" + kWrenchWhat[k] + ")";
}
const char* const kDofWord[6] = {"u", "v", "z", "roll", "pitch", "yaw"};

class Pid {
 public:
  static std::vector<ParamSpec> Parameters() {
    std::vector<ParamSpec> p;
    for (const LoopDef& L : kLoops) {
      const std::string n = std::string(L.name) + ".", in = L.in, out = L.out;
      const auto add = [&](const char* key, const char* type, const char* def, const std::string& unit,
                           const std::string& help) { p.push_back(Param(n + key, type, def, unit, help)); };
      add("kp", "double", "0", out + "/(" + in + ")", "proportional gain");
      add("ki", "double", "0", out + "/(" + in + " s)", "integral gain");
      add("kd", "double", "0", out + " s/(" + in + ")", "derivative gain");
      add("kff", "double", "0", out + "/(" + in + ")^2", "feed-forward gain on |ref| ref");
      add("kff_d", "double", "0", out + " s/(" + in + ")", "feed-forward gain on ref_dot");
      add("kff_lin", "double", "0", out + "/(" + in + ")", "feed-forward gain on x (linear drag)");
      add("kff_quad", "double", "0", out + "/(" + in + ")^2", "feed-forward gain on |x| x (quadratic drag)");
      add("max_error", "double", "inf", in, "error saturation: upper bound (alone: symmetric)");
      add("min_error", "double", "-max_error", in, "error saturation: lower bound");
      add("max_integral", "double", "inf", in + " s", "integral saturation: upper bound (alone: symmetric)");
      add("min_integral", "double", "-max_integral", in + " s", "integral saturation: lower bound");
      add("max_output", "double", "inf", out, "output clamp: upper bound (alone: symmetric)");
      add("min_output", "double", "-max_output", out, "output clamp: lower bound");
      add("tf", "double", "0", "s", "derivative low-pass time constant; 0 = backward difference (eq. 2.7)");
      add("gamma", "double", "-", "", "eq. 2.7 derivative limit: tf = kd/(kp gamma); instead of tf");
      add("derivative", "string", "error", "", "error or measurement: what the D term differentiates");
    }
    return p;
  }

  void Configure(const Params& params, fathom::Host& host) {
    int wrench_loop[6] = {-1, -1, -1, -1, -1, -1};
    int wrench_line[6] = {0, 0, 0, 0, 0, 0};
    int count = 0;
    for (int i = 0; i < kNumLoops; ++i) {
      const LoopDef& L = kLoops[i];
      const std::vector<Params> groups = params.Groups(L.name);
      if (groups.empty()) continue;
      if (groups.size() > 1)
        throw ParamError(L.name, groups[1].line(),
                         std::string("<") + L.name + "> is given twice; one loop per DOF and instance");
      const Params& g = groups[0];
      if (!host.owns(L.wrench))
        throw ParamError(L.name, g.line(),
                         std::string("<") + L.name + "> drives " + WrenchName(L.wrench) +
                             ", which this instance does not own: add '" + kDofWord[L.wrench] +
                             "' to the plugin's dofs=\"...\" or remove the loop");
      if (wrench_loop[L.wrench] >= 0)
        throw ParamError(L.name, g.line(),
                         std::string("<") + L.name + "> and <" + kLoops[wrench_loop[L.wrench]].name + "> (line " +
                             std::to_string(wrench_line[L.wrench]) + ") both drive " + WrenchName(L.wrench) +
                             ": one loop per wrench component");
      wrench_loop[L.wrench] = i;
      wrench_line[L.wrench] = g.line();
      Loop& loop = loops_[i];
      loop.active = true;
      loop.law = pid::Law(ReadGains(L, g));
      ++count;
      const pid::Gains& k = loop.law.gains();
      if (k.kp == 0 && k.ki == 0 && k.kd == 0 && k.kff == 0 && k.kff_d == 0 && k.kff_lin == 0 && k.kff_quad == 0)
        host.Warn(std::string("<") + L.name + "> has all gains zero: it commands 0");
    }
    if (count == 0)
      throw ParamError("", params.line(),
                       "no loop configured: add a child element per DOF, e.g. <depth kp=\"40\" kd=\"40\"/> "
                       "(loops: surge sway heave depth roll pitch yaw yaw_rate)");
    for (int k = 0; k < 6; ++k) owned_[k] = host.owns(k);
    state_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    ref_dot_ = host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);
    for (int i = 0; i < kNumLoops; ++i) {
      if (!loops_[i].active) continue;
      host.LogColumn("ref_" + Var(kLoops[i]), &loops_[i].ref_log);
      host.LogColumn("err_" + Var(kLoops[i]), &loops_[i].err_log);
    }
  }

  // Each loop's own State (listing the std::array whole would copy the gains too).
  template <class S>
  void State(S& s) {
    for (Loop& l : loops_) s(l);
  }

  void Step(const fathom::StepInfo& info) {
    for (int k = 0; k < 6; ++k)
      if (owned_[k]) info.wrench_out[k] = 0.0;  // owned DOFs without a loop command 0
    for (int i = 0; i < kNumLoops; ++i) {
      Loop& l = loops_[i];
      if (!l.active) continue;
      const LoopDef& L = kLoops[i];
      const pid::Terms t = l.law.Update(ref_[L.state], ref_dot_[L.state], state_[L.state], info.dt);
      info.wrench_out[L.wrench] = t.out;
      l.ref_log = ref_[L.state];
      l.err_log = -t.error;  // logged as x - ref, the thesis's (and the SMC's) sign
      l.sum_sq += t.error * t.error;
      l.max_abs = std::max(l.max_abs, std::fabs(t.error));
      if (t.saturated) l.sat_time += info.dt;
      ++l.updates;
    }
  }

  void Finish(fathom::Host& host) {
    for (int i = 0; i < kNumLoops; ++i) {
      const Loop& l = loops_[i];
      if (!l.active || l.updates == 0) continue;
      const std::string v = Var(kLoops[i]);
      host.Metric("rms_err_" + v, std::sqrt(l.sum_sq / static_cast<double>(l.updates)));
      host.Metric("max_err_" + v, l.max_abs);
      host.Metric("sat_time_" + v, l.sat_time);
    }
  }

 private:
  struct Loop {
    bool active = false;
    pid::Law law;
    double ref_log = 0.0, err_log = 0.0;
    double sum_sq = 0.0, max_abs = 0.0, sat_time = 0.0;
    long updates = 0;
    // The law's memory, the logged values (held between updates) and the
    // metric sums; `active` and the gains are configuration.
    template <class S>
    void State(S& s) {
      s(law, ref_log, err_log, sum_sq, max_abs, sat_time, updates);
    }
  };

  // "<loop>.<key>" for error messages.
  static std::string Key(const LoopDef& L, const std::string& key) { return std::string(L.name) + "." + key; }

  static double Number(const LoopDef& L, const Params& g, const std::string& key, double def) {
    try {
      return g.Double(key, def);
    } catch (const ParamError& e) {
      throw ParamError(Key(L, key), e.line(), e.what());
    }
  }

  // max_<what> alone: [-max, max] (max > 0); min_<what> alone: [min, inf);
  // both: [min, max], min < max. Error and integral ranges must contain 0.
  static pid::Range ReadRange(const LoopDef& L, const Params& g, const std::string& what) {
    const std::string kmax = "max_" + what, kmin = "min_" + what;
    pid::Range r;
    const bool has_max = g.Has(kmax), has_min = g.Has(kmin);
    if (has_max) r.max = Number(L, g, kmax, 0.0);
    if (has_min) r.min = Number(L, g, kmin, 0.0);
    if (has_max && !has_min) {
      if (!(r.max > 0.0))
        throw ParamError(Key(L, kmax), g.Line(kmax),
                         "expected a bound > 0 (alone it is symmetric: [-" + kmax + ", " + kmax + "]), got '" +
                             g.String(kmax) + "'");
      r.min = -r.max;
    }
    if (has_max && has_min && !(r.min < r.max))
      throw ParamError(Key(L, kmin), g.Line(kmin),
                       "expected " + kmin + " < " + kmax + " (" + g.String(kmax) + "), got '" + g.String(kmin) + "'");
    if (what != "output") {
      if (has_min && !(r.min <= 0.0))
        throw ParamError(Key(L, kmin), g.Line(kmin), "expected a bound <= 0 (the range must contain 0), got '" +
                                                         g.String(kmin) + "'");
      if (has_max && !(r.max >= 0.0))
        throw ParamError(Key(L, kmax), g.Line(kmax), "expected a bound >= 0 (the range must contain 0), got '" +
                                                         g.String(kmax) + "'");
    }
    return r;
  }

  static pid::Gains ReadGains(const LoopDef& L, const Params& g) {
    pid::Gains k;
    k.kp = Number(L, g, "kp", 0.0);
    k.ki = Number(L, g, "ki", 0.0);
    k.kd = Number(L, g, "kd", 0.0);
    k.kff = Number(L, g, "kff", 0.0);
    k.kff_d = Number(L, g, "kff_d", 0.0);
    k.kff_lin = Number(L, g, "kff_lin", 0.0);
    k.kff_quad = Number(L, g, "kff_quad", 0.0);
    k.error = ReadRange(L, g, "error");
    k.integral = ReadRange(L, g, "integral");
    k.output = ReadRange(L, g, "output");
    k.angle = L.angle;
    if (g.Has("tf") && g.Has("gamma"))
      throw ParamError(Key(L, "gamma"), g.Line("gamma"),
                       "give the derivative filter as tf (time constant) or gamma (eq. 2.7), not both");
    if (g.Has("tf")) {
      k.tf = Number(L, g, "tf", 0.0);
      if (!(k.tf >= 0.0))
        throw ParamError(Key(L, "tf"), g.Line("tf"), "expected a time constant >= 0 s, got '" + g.String("tf") + "'");
    }
    if (g.Has("gamma")) {
      const double gamma = Number(L, g, "gamma", 0.0);
      if (!(gamma > 0.0))
        throw ParamError(Key(L, "gamma"), g.Line("gamma"), "expected gamma > 0, got '" + g.String("gamma") + "'");
      if (!(k.kp > 0.0) || k.kd == 0.0)
        throw ParamError(Key(L, "gamma"), g.Line("gamma"),
                         "gamma sets tf = kd/(kp gamma) (eq. 2.7): it needs kp > 0 and kd != 0; give tf instead");
      k.tf = std::fabs(k.kd / k.kp) / gamma;
    }
    const std::string d = g.String("derivative", "error");
    if (d == "error")
      k.derivative = pid::DerivativeOf::kError;
    else if (d == "measurement")
      k.derivative = pid::DerivativeOf::kMeasurement;
    else
      throw ParamError(Key(L, "derivative"), g.Line("derivative"), "expected error or measurement, got '" + d + "'");
    return k;
  }

  std::array<Loop, kNumLoops> loops_{};
  bool owned_[6] = {false, false, false, false, false, false};
  const double* state_ = nullptr;
  const double* ref_ = nullptr;
  const double* ref_dot_ = nullptr;
};

}  // namespace

// Default ownership "all": an instance without dofs= owns every DOF, commands
// its loops and 0 elsewhere; next to another controller, give dofs="...".
FATHOM_PLUGIN_DOFS(Pid, "pid", FATHOM_KIND_CONTROLLER, "1.0.0",
                   "thesis-stack PID per DOF: feed-forward, P, I, D (eq. 2.7), saturations, anti-windup",
                   "all")
