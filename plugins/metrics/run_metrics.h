// metrics — an environment plugin (vehicle level, runs every physics step after
// the controllers, the allocator and the actuators) that measures how the run
// went and reports it to summary.json (host.Metric, at the end) and the log.
//
// Signals read (nothing is written):
//   "state" (12)  true state x y z roll pitch yaw u v w p q r (NED / FRD, SI, rad)
//   "ref"   (12)  references, same layout
//   "tau"    (6)  commanded body wrench X Y Z K M N (N, N m)
//   "thruster_thrust" (n), "thruster_limits" (2n: min,max per thruster,
//   interleaved)  only if the thrusters plugin is configured before metrics.
//
// Definitions (all over the samples with t >= from, one per physics step dt):
//   tracking error    e_v[k] = ref_v[k] - state_v[k]; roll, pitch, yaw wrapped
//                     to (-pi, pi]
//   rms_err_<v>       sqrt(mean e^2)          max_err_<v>  max |e|
//   mean_abs_err_<v>  mean |e|
//   step              a jump |ref_v[k] - ref_v[k-1]| > step_threshold between two
//                     consecutive physics steps (wrapped for angles), at t >= from.
//                     Step j of variable v (j = 1, 2, ...) has size
//                     D = ref_new - ref_old and is analysed on the window from
//                     its time t_s to the next step of v or the end of the run,
//                     in terms of the error to the new value, d = state - ref_new
//                     (wrapped), which starts near -D:
//   step<j>_<v>_overshoot_pct  100 max_k (sgn(D) d[k]) / |D|, 0 if the output
//                     never passes the new value
//   step<j>_<v>_rise_s   10-90 % rise time: first time the output reaches
//                     ref_old + 0.9 D minus first time it reaches ref_old + 0.1 D
//                     (crossings linearly interpolated between samples)
//   step<j>_<v>_settle_s  time after t_s of the last entry into the band
//                     |d| <= band |D| (linear interpolation at the last exit);
//                     0 if the output never leaves the band
//                     A rise or settling time that does not happen in its window
//                     (the output never reaches 90 %, or is outside the band at
//                     the window's end) is not reported; the plugin warns instead,
//                     one line per variable listing those steps.
//                     A step whose reference does not hold after its jump (it
//                     changes by more than 1e-9 (1 + |ref|) before the next
//                     jump), or that comes less than min_hold after the
//                     previous jump of its variable or less than min_hold before
//                     the next (a guidance plugin's moving reference, updated at
//                     its rate), is not a step response: it is skipped,
//                     unnumbered and silently.
//                     The window is analysed as it arrives (StepAnalyzer): the
//                     plugin's memory does not grow with the length of a step.
//   times             step start times in messages are on the physics-step grid
//                     (GridTime of <fathom/text.h>: t=71.35, not
//                     71.35000000000001), rise_s and settle_s are rounded to the
//                     microsecond, sat_time_* are the saturated update count
//                     times the update period (GridTime).
//   chatter_tau_<c>   total variation of tau component c per second,
//                     sum_k |tau_c[k] - tau_c[k-1]| / (t_last - t_first), N/s or
//                     N m/s, c = X Y Z K M N; the definition of the SMC plugins'
//                     chatter_<d> (<fathom/marine/channel_stats.h>, reused).
//                     A smooth command adds about |tau_end - tau_start| over the
//                     run; a square wave of amplitude A and frequency f gives 4 A f.
//   sat_time_<i>      seconds thruster i (1-based, as the thrust_<i> log column)
//                     spends at a thrust limit: thrust >= max - 0.001 (max - min)
//                     or thrust <= min + 0.001 (max - min); each saturated
//                     physics step counts dt
//   sat_time_any      seconds during which at least one thruster is saturated
//                     (the last sample, t = duration, starts no step and adds none)
//
// Log columns: m_err_<v> (e_v, for the variables listed in `refs`; 0 before
// `from`), m_sat_count (number of thrusters saturated now, if thrusters exist).
//
// Parameters:
//   name            type    default  unit  meaning
//   refs            string  auto           variables to track, from
//                                          x y z roll pitch yaw u v w p q r, e.g.
//                                          "u yaw z"; "auto" = every variable whose
//                                          reference is nonzero at some t >= from
//                                          (no m_err_ columns in auto mode)
//   from            double  0        s     metrics start time
//   band            double  0.05           settling band, fraction of |D|, (0, 1)
//   step_threshold  double  0.01     SI    smallest jump of ref between two steps
//                                          that counts as a step (> 0)
//   min_hold        double  1        s     least time between two jumps of a
//                                          variable for either to be a step (>= 0)
//
//   <plugin file="metrics" refs="u yaw" from="2" band="0.02"/>
#ifndef FATHOM_PLUGINS_METRICS_RUN_METRICS_H_
#define FATHOM_PLUGINS_METRICS_RUN_METRICS_H_

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace fathom::metrics {

constexpr double kPi = 3.14159265358979323846;

// Wrap to (-pi, pi].
inline double WrapAngle(double a) {
  double w = std::fmod(a + kPi, 2.0 * kPi);
  if (w <= 0.0) w += 2.0 * kPi;
  return w - kPi;
}

// rms, max and mean of |e| over the samples added.
class ErrorStats {
 public:
  void Add(double e) {
    sum_sq_ += e * e;
    sum_abs_ += std::fabs(e);
    max_abs_ = std::max(max_abs_, std::fabs(e));
    ++n_;
  }
  long count() const { return n_; }
  double rms() const { return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0; }
  double max_abs() const { return max_abs_; }
  double mean_abs() const { return n_ ? sum_abs_ / static_cast<double>(n_) : 0.0; }

 private:
  long n_ = 0;
  double sum_sq_ = 0.0, sum_abs_ = 0.0, max_abs_ = 0.0;
};

struct StepResult {
  double overshoot_pct = 0.0;
  bool rose = false;     // reached 90 % in the window
  double rise_s = 0.0;
  bool settled = false;  // inside the band at the end of the window
  double settle_s = 0.0;
};

// Analyses one step as its samples arrive, in constant memory (a step that
// stays open for a whole 24-hour mission costs the same as a 1-second one).
// Add(t, d) takes the samples in order: t relative to the step (t[0] = 0,
// increasing), d the error to the new reference value (output - ref_new,
// wrapped for angles). `size` is the step D = ref_new - ref_old (nonzero),
// `band` the settling band as a fraction of |D|. Result() gives exactly what
// the definitions in the header comment say (the same arithmetic as a pass
// over the stored window would do).
class StepAnalyzer {
 public:
  StepAnalyzer() = default;
  StepAnalyzer(double size, double band) : size_(size), band_(band) {}

  void Add(double t, double d) {
    if (size_ == 0.0) return;
    const double s = size_ > 0 ? 1.0 : -1.0, mag = std::fabs(size_), lim = band_ * mag;
    // Progress p = 1 + sgn(D) d / |D|: 0 at the old value, 1 at the new one.
    const double p = 1.0 + s * d / mag;
    peak_ = std::max(peak_, s * d);
    const auto cross = [&](double lvl, double* at) {  // first crossing of lvl, interpolated
      if (*at >= 0.0 || p < lvl) return;
      *at = n_ == 0 ? t : prev_t_ + (t - prev_t_) * (lvl - prev_p_) / (p - prev_p_);
    };
    cross(0.1, &t10_);
    cross(0.9, &t90_);
    const bool in = std::fabs(d) <= lim;
    if (n_ == 0) {
      first_t_ = t;
    } else if (in && !prev_in_) {
      // The entry into the band after the last sample outside it (linear
      // interpolation at the edge it left on).
      const double edge = prev_d_ > 0 ? lim : -lim;
      entry_t_ = prev_t_ + (t - prev_t_) * (prev_d_ - edge) / (prev_d_ - d);
    }
    if (!in) ever_out_ = true;
    prev_in_ = in;
    prev_t_ = t, prev_d_ = d, prev_p_ = p;
    ++n_;
  }

  long samples() const { return n_; }

  StepResult Result() const {
    StepResult r;
    if (n_ == 0 || size_ == 0.0) return r;
    r.overshoot_pct = 100.0 * peak_ / std::fabs(size_);
    if (t90_ >= 0.0) {
      r.rose = true;
      r.rise_s = t90_ - t10_;
    }
    if (prev_in_) {
      r.settled = true;
      r.settle_s = ever_out_ ? entry_t_ : first_t_;
    }
    return r;
  }

 private:
  double size_ = 0.0, band_ = 0.05;
  long n_ = 0;
  double peak_ = 0.0, t10_ = -1.0, t90_ = -1.0;
  double first_t_ = 0.0, entry_t_ = 0.0;
  bool ever_out_ = false, prev_in_ = false;
  double prev_t_ = 0.0, prev_d_ = 0.0, prev_p_ = 0.0;
};

// The same analysis over a stored window: t and d as for StepAnalyzer::Add.
inline StepResult AnalyzeStep(const std::vector<double>& t, const std::vector<double>& d, double size,
                              double band) {
  StepAnalyzer a(size, band);
  const size_t n = std::min(t.size(), d.size());
  for (size_t k = 0; k < n; ++k) a.Add(t[k], d[k]);
  return a.Result();
}

// Saturation of one thruster: at a limit within 0.1 % of its range.
inline bool Saturated(double thrust, double min_thrust, double max_thrust) {
  const double tol = 1e-3 * (max_thrust - min_thrust);
  return thrust >= max_thrust - tol || thrust <= min_thrust + tol;
}

}  // namespace fathom::metrics

#endif  // FATHOM_PLUGINS_METRICS_RUN_METRICS_H_
