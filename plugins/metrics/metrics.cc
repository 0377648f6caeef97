// metrics: the manual is plugins/metrics/run_metrics.h.
#include <fathom/marine/channel_stats.h>
#include <fathom/marine/names.h>
#include <fathom/plugin.hpp>

#include <array>
#include <sstream>
#include <string>
#include <vector>

#include "run_metrics.h"

namespace {

using fathom::Param;
using fathom::ParamError;
using fathom::ParamSpec;
using fathom::Params;
namespace m = fathom::metrics;

const auto& kVars = fathom::marine::kStateNames;  // x y z roll pitch yaw u v w p q r
const auto& kTau = fathom::marine::kWrenchNames;   // X Y Z K M N
bool IsAngle(int i) { return i == FATHOM_ROLL || i == FATHOM_PITCH || i == FATHOM_YAW; }

class Metrics {
 public:
  static std::vector<ParamSpec> Parameters() {
    return {
        Param("refs", "string", "auto", "",
              "variables to track (x y z roll pitch yaw u v w p q r), or auto = those whose ref is ever nonzero"),
        Param("from", "double", "0", "s", "metrics start time"),
        Param("band", "double", "0.05", "", "settling band, fraction of the step size, in (0, 1)"),
        Param("step_threshold", "double", "0.01", "SI",
              "smallest jump of ref between two physics steps that counts as a step"),
        Param("min_hold", "double", "1", "s",
              "a step needs this long since the previous jump of its variable and before the next one; "
              "jumps closer together are a moving reference, not analysed as steps"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    from_ = params.Double("from", 0.0);
    duration_ = host.world().duration;
    dt_ = host.world().step;
    period_ = host.period();
    params.Check(from_ >= 0.0 && from_ < duration_, "from", "a time in [0, duration)");
    band_ = params.Double("band", 0.05);
    params.Check(band_ > 0.0 && band_ < 1.0, "band", "a fraction in (0, 1)");
    threshold_ = params.Double("step_threshold", 0.01);
    params.Check(threshold_ > 0.0, "step_threshold", "a number > 0");
    const double min_hold = params.Double("min_hold", 1.0);
    params.Check(min_hold >= 0.0 && min_hold < 1e9, "min_hold", "a time >= 0 s");
    min_hold_steps_ = static_cast<uint64_t>(std::ceil(min_hold / dt_ - 1e-9));
    const std::string refs = params.String("refs", "auto");
    auto_ = refs == "auto";
    if (!auto_) {
      std::istringstream in(refs);
      std::string w;
      std::vector<std::string> names(kVars.begin(), kVars.end());
      while (in >> w) {
        const int idx = fathom::marine::StateIndex(w);
        if (idx < 0)
          throw ParamError("refs", params.Line("refs"),
                           "unknown reference variable '" + w + "'" + fathom::DidYouMean(w, names));
        if (vars_[idx].tracked)
          throw ParamError("refs", params.Line("refs"), "variable '" + w + "' is listed twice");
        vars_[idx].tracked = true;
      }
      if (refs.find_first_not_of(" \t\n") == std::string::npos)
        throw ParamError("refs", params.Line("refs"), "expected variable names or auto, got ''");
    }
    state_ = host.Signal(FATHOM_SIG_STATE, 12);
    ref_ = host.Signal(FATHOM_SIG_REF, 12);
    tau_ = host.Signal(FATHOM_SIG_TAU, 6);
    const int nt = host.SignalSize("thruster_thrust");
    if (nt > 0) {
      if (host.SignalSize("thruster_limits") != 2 * nt)
        throw ParamError("", params.line(),
                         "bus signal 'thruster_limits' should have " + std::to_string(2 * nt) +
                             " elements (min,max per thruster) for the " + std::to_string(nt) + " thrusters");
      thrust_ = host.Signal("thruster_thrust", nt);
      limits_ = host.Signal("thruster_limits", 2 * nt);
      sat_steps_.assign(static_cast<size_t>(nt), 0);
      host.LogColumn("m_sat_count", &sat_count_);
    }
    for (int i = 0; i < 12; ++i)
      if (vars_[i].tracked) host.LogColumn(std::string("m_err_") + kVars[i], &vars_[i].err);
  }

  // Everything accumulated for the summary, and the logged values.
  template <class S>
  void State(S& s) {
    s(vars_, chatter_, sat_steps_, sat_any_steps_, sat_count_);
  }

  void Step(const fathom::StepInfo& info) {
    const double t = info.t;
    const bool on = t >= from_ - 1e-12;
    for (int i = 0; i < 12; ++i) {
      Var& v = vars_[i];
      if (!auto_ && !v.tracked) continue;
      const double ref = ref_[i];
      const double y = state_[i];
      if (on) {
        v.err = IsAngle(i) ? m::WrapAngle(ref - y) : ref - y;
        v.stats.Add(v.err);
        if (ref != 0.0) v.active = true;
        if (v.has_prev) {
          const double jump = IsAngle(i) ? m::WrapAngle(ref - v.prev_ref) : ref - v.prev_ref;
          if (std::fabs(jump) > threshold_) {
            // Jumps closer together than min_hold: a reference that keeps moving
            // (a guidance plugin's, updated at its rate), not steps.
            const bool crowded = v.jumped && info.step - v.last_jump_k < min_hold_steps_;
            if (crowded) v.moved = true;
            CloseStep(&v);
            v.jumped = true;
            v.last_jump_k = info.step;
            v.open = true;
            v.moved = crowded;
            v.step_t0 = t;
            v.step_k0 = info.step;
            v.step_ref = ref;
            v.step = m::StepAnalyzer(jump, band_);
          } else if (v.open && !v.moved &&
                     std::fabs(IsAngle(i) ? m::WrapAngle(ref - v.step_ref) : ref - v.step_ref) >
                         kHeldTolerance * (1.0 + std::fabs(v.step_ref))) {
            v.moved = true;  // the reference did not hold after its jump: not a step response
          }
        }
        if (v.open && !v.moved) v.step.Add(t - v.step_t0, IsAngle(i) ? m::WrapAngle(y - ref) : y - ref);
      }
      v.prev_ref = ref;
      v.has_prev = true;
    }
    if (!on) return;
    for (int c = 0; c < 6; ++c) chatter_[c].Add(t, 0.0, 0.0, tau_[c]);
    // The last sample (t = duration) starts no step: it adds no saturated time.
    if (thrust_ && t < duration_ - 0.5 * info.dt) {
      int count = 0;
      for (size_t k = 0; k < sat_steps_.size(); ++k)
        if (m::Saturated(thrust_[k], limits_[2 * k], limits_[2 * k + 1])) {
          ++sat_steps_[k];
          ++count;
        }
      if (count > 0) ++sat_any_steps_;
      sat_count_ = count;
    }
  }

  void Finish(fathom::Host& host) {
    for (int i = 0; i < 12; ++i) {
      Var& v = vars_[i];
      CloseStep(&v);
      if (!(v.tracked || (auto_ && (v.active || !v.results.empty())))) continue;
      const std::string n = kVars[i];
      host.Metric("rms_err_" + n, v.stats.rms());
      host.Metric("max_err_" + n, v.stats.max_abs());
      host.Metric("mean_abs_err_" + n, v.stats.mean_abs());
      std::string not_risen, not_settled;
      for (size_t j = 0; j < v.results.size(); ++j) {
        const m::StepResult& r = v.results[j];
        const std::string p = "step" + std::to_string(j + 1) + "_" + n + "_";
        const std::string at =
            std::to_string(j + 1) + " (t=" + fathom::FormatDouble(fathom::GridTime(v.step_steps[j], dt_)) + " s)";
        host.Metric(p + "overshoot_pct", r.overshoot_pct);
        if (r.rose)
          host.Metric(p + "rise_s", fathom::RoundDuration(r.rise_s));
        else
          not_risen += (not_risen.empty() ? "" : ", ") + at;
        if (r.settled)
          host.Metric(p + "settle_s", fathom::RoundDuration(r.settle_s));
        else
          not_settled += (not_settled.empty() ? "" : ", ") + at;
      }
      // One line per variable and kind, however many steps.
      if (!not_risen.empty())
        host.Warn("metrics: " + n + " never reached 90 % of its step in step " + not_risen +
                  "; their step<j>_" + n + "_rise_s are not reported");
      if (!not_settled.empty())
        host.Warn("metrics: " + n + " did not settle within the band after step " + not_settled +
                  "; their step<j>_" + n + "_settle_s are not reported");
    }
    for (int c = 0; c < 6; ++c) host.Metric(std::string("chatter_tau_") + kTau[c], chatter_[c].chatter());
    if (thrust_) {
      for (size_t k = 0; k < sat_steps_.size(); ++k)
        host.Metric("sat_time_" + std::to_string(k + 1), fathom::GridTime(sat_steps_[k], period_));
      host.Metric("sat_time_any", fathom::GridTime(sat_any_steps_, period_));
    }
  }

 private:
  // A reference that changes after its jump by more than this (relative to
  // 1 + |ref|) was not held: a moving reference (guidance), not a step.
  static constexpr double kHeldTolerance = 1e-9;

  struct Var {
    bool tracked = false, active = false;
    double err = 0.0;
    m::ErrorStats stats;
    bool has_prev = false;
    double prev_ref = 0.0;
    bool open = false, moved = false, jumped = false;
    double step_t0 = 0.0, step_ref = 0.0;
    uint64_t step_k0 = 0, last_jump_k = 0;
    m::StepAnalyzer step;  // the open step, in constant memory
    std::vector<m::StepResult> results;  // one per step whose reference held
    std::vector<uint64_t> step_steps;    // the physics step each of them started at
    // All but `tracked` (configured) changes during the run.
    template <class S>
    void State(S& s) {
      s(active, err, stats, has_prev, prev_ref, open, moved, jumped, step_t0, step_ref, step_k0, last_jump_k, step,
        results, step_steps);
    }
  };

  // A step whose reference moved before the next jump, or whose jumps came
  // closer together than min_hold (a guidance plugin's continuously changing
  // reference), is dropped without a word: rise and settling times mean
  // nothing there, and the tracking errors cover it.
  void CloseStep(Var* v) {
    if (!v->open) return;
    if (!v->moved && v->step.samples() > 0) {
      v->results.push_back(v->step.Result());
      v->step_steps.push_back(v->step_k0);
    }
    v->open = false;
  }

  double duration_ = 0.0, dt_ = 0.001, period_ = 0.001;  // run length, physics step, update period (s)
  double from_ = 0.0, band_ = 0.05, threshold_ = 0.01;
  uint64_t min_hold_steps_ = 1000;
  bool auto_ = true;
  std::array<Var, 12> vars_;
  const double* state_ = nullptr;
  const double* ref_ = nullptr;
  const double* tau_ = nullptr;
  const double* thrust_ = nullptr;
  const double* limits_ = nullptr;
  std::array<fathom::marine::ChannelStats, 6> chatter_;
  std::vector<uint64_t> sat_steps_;  // saturated physics steps per thruster
  uint64_t sat_any_steps_ = 0;
  double sat_count_ = 0.0;
};

}  // namespace

FATHOM_PLUGIN(Metrics, "metrics", FATHOM_KIND_ENVIRONMENT, "1.0.0",
              "run metrics: tracking errors, step overshoot/rise/settling, tau chattering, thruster saturation");
