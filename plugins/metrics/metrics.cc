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
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    from_ = params.Double("from", 0.0);
    duration_ = host.world().duration;
    params.Check(from_ >= 0.0 && from_ < duration_, "from", "a time in [0, duration)");
    band_ = params.Double("band", 0.05);
    params.Check(band_ > 0.0 && band_ < 1.0, "band", "a fraction in (0, 1)");
    threshold_ = params.Double("step_threshold", 0.01);
    params.Check(threshold_ > 0.0, "step_threshold", "a number > 0");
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
      sat_time_.assign(static_cast<size_t>(nt), 0.0);
      host.LogColumn("m_sat_count", &sat_count_);
    }
    for (int i = 0; i < 12; ++i)
      if (vars_[i].tracked) host.LogColumn(std::string("m_err_") + kVars[i], &vars_[i].err);
  }

  // Everything accumulated for the summary, and the logged values.
  template <class S>
  void State(S& s) {
    s(vars_, chatter_, sat_time_, sat_any_, sat_count_);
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
            CloseStep(&v);
            v.open = true;
            v.step_t0 = t;
            v.step_size = jump;
          }
        }
        if (v.open) {
          v.win_t.push_back(t - v.step_t0);
          v.win_d.push_back(IsAngle(i) ? m::WrapAngle(y - ref) : y - ref);
        }
      }
      v.prev_ref = ref;
      v.has_prev = true;
    }
    if (!on) return;
    for (int c = 0; c < 6; ++c) chatter_[c].Add(t, 0.0, 0.0, tau_[c]);
    // The last sample (t = duration) starts no step: it adds no saturated time.
    if (thrust_ && t < duration_ - 0.5 * info.dt) {
      int count = 0;
      for (size_t k = 0; k < sat_time_.size(); ++k)
        if (m::Saturated(thrust_[k], limits_[2 * k], limits_[2 * k + 1])) {
          sat_time_[k] += info.dt;
          ++count;
        }
      if (count > 0) sat_any_ += info.dt;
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
      for (size_t j = 0; j < v.results.size(); ++j) {
        const m::StepResult& r = v.results[j];
        const std::string p = "step" + std::to_string(j + 1) + "_" + n + "_";
        host.Metric(p + "overshoot_pct", r.overshoot_pct);
        if (r.rose)
          host.Metric(p + "rise_s", r.rise_s);
        else
          host.Warn("metrics: step " + std::to_string(j + 1) + " of " + n + " at t=" +
                    fathom::FormatDouble(v.step_times[j]) + " s never reached 90 %; " + p + "rise_s not reported");
        if (r.settled)
          host.Metric(p + "settle_s", r.settle_s);
        else
          host.Warn("metrics: step " + std::to_string(j + 1) + " of " + n + " at t=" +
                    fathom::FormatDouble(v.step_times[j]) + " s did not settle within the band; " + p +
                    "settle_s not reported");
      }
    }
    for (int c = 0; c < 6; ++c) host.Metric(std::string("chatter_tau_") + kTau[c], chatter_[c].chatter());
    if (thrust_) {
      for (size_t k = 0; k < sat_time_.size(); ++k) host.Metric("sat_time_" + std::to_string(k + 1), sat_time_[k]);
      host.Metric("sat_time_any", sat_any_);
    }
  }

 private:
  struct Var {
    bool tracked = false, active = false;
    double err = 0.0;
    m::ErrorStats stats;
    bool has_prev = false;
    double prev_ref = 0.0;
    bool open = false;
    double step_t0 = 0.0, step_size = 0.0;
    std::vector<double> win_t, win_d;
    std::vector<m::StepResult> results;
    std::vector<double> step_times;
    // All but `tracked` (configured) changes during the run.
    template <class S>
    void State(S& s) {
      s(active, err, stats, has_prev, prev_ref, open, step_t0, step_size, win_t, win_d, results, step_times);
    }
  };

  void CloseStep(Var* v) {
    if (!v->open) return;
    v->results.push_back(m::AnalyzeStep(v->win_t, v->win_d, v->step_size, band_));
    v->step_times.push_back(v->step_t0);
    v->open = false;
    v->win_t.clear();
    v->win_d.clear();
  }

  double duration_ = 0.0;
  double from_ = 0.0, band_ = 0.05, threshold_ = 0.01;
  bool auto_ = true;
  std::array<Var, 12> vars_;
  const double* state_ = nullptr;
  const double* ref_ = nullptr;
  const double* tau_ = nullptr;
  const double* thrust_ = nullptr;
  const double* limits_ = nullptr;
  std::array<fathom::marine::ChannelStats, 6> chatter_;
  std::vector<double> sat_time_;
  double sat_any_ = 0.0;
  double sat_count_ = 0.0;
};

}  // namespace

FATHOM_PLUGIN(Metrics, "metrics", FATHOM_KIND_ENVIRONMENT, "1.0.0",
              "run metrics: tracking errors, step overshoot/rise/settling, tau chattering, thruster saturation");
