// Path-following metrics from the guidance's own updates (summary.json).
//
// Every update adds the signed cross-track error cte (to the nearest point of
// the current section, path.h / section_switcher.h), the along-track progress
// and whether the mission is done (the guidance's progress variable reached
// the end of the path). Updates after the mission is done do not count,
// except for path_completed.
//
// "After the initial approach" (the thesis's "maximum absolute cross-track
// error after the initial approximation to the desired path", §5.2.4): the
// approach ends at the first update where the vehicle reaches the path,
// that is |cte| <= approach_tolerance (default 0.1 m) or cte has changed sign
// since the first update (it crossed the path). That update and all later
// ones, until the mission is done, are "after the approach": an overshoot
// beyond the path after the first crossing counts, as do the corners. A
// vehicle that starts on the path (|cte| <= tolerance) has no approach.
//
//   max_abs_cte_after_approach   m    max |cte| after the approach
//   rms_cte_after_approach       m    sqrt(mean cte^2) after the approach
//   mean_abs_cte                 m    mean |cte| over all updates until done
//   approach_time                s    time of the update that ended the approach
//   completion_time              s    time the mission was done
//   path_completed               -    max along-track progress / path length (0..1)
// The first three of "after the approach" and the times are NaN (null in
// summary.json) when the event never happened.
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_MISSION_METRICS_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_MISSION_METRICS_H_

#include <algorithm>
#include <cmath>
#include <limits>

namespace fathom::path {

constexpr double kDefaultApproachTolerance = 0.1;

class MissionMetrics {
 public:
  explicit MissionMetrics(double approach_tolerance = kDefaultApproachTolerance, double path_length = 1.0)
      : tol_(approach_tolerance), length_(path_length) {}
  void Reset() { *this = MissionMetrics(tol_, length_); }
  // Running state: all but the tolerance and the path length.
  template <class S>
  void State(S& s) {
    s(n_, n_after_, first_sign_, approached_, finished_, sum_abs_, sum_sq_after_, max_after_, approach_time_,
      completion_time_, progress_);
  }

  void Add(double t, double cte, double along, bool done) {
    progress_ = std::max(progress_, along);
    if (finished_) return;
    if (n_ == 0) first_sign_ = cte >= 0.0;
    if (!approached_ && (std::fabs(cte) <= tol_ || (cte >= 0.0) != first_sign_)) {
      approached_ = true;
      approach_time_ = t;
    }
    ++n_;
    sum_abs_ += std::fabs(cte);
    if (approached_) {
      ++n_after_;
      sum_sq_after_ += cte * cte;
      max_after_ = std::max(max_after_, std::fabs(cte));
    }
    if (done) {
      finished_ = true;
      completion_time_ = t;
    }
  }

  bool approached() const { return approached_; }
  bool finished() const { return finished_; }
  double max_abs_cte_after_approach() const { return n_after_ ? max_after_ : kNaN; }
  double rms_cte_after_approach() const { return n_after_ ? std::sqrt(sum_sq_after_ / n_after_) : kNaN; }
  double mean_abs_cte() const { return n_ ? sum_abs_ / n_ : kNaN; }
  double approach_time() const { return approached_ ? approach_time_ : kNaN; }
  double completion_time() const { return finished_ ? completion_time_ : kNaN; }
  double path_completed() const { return length_ > 0 ? std::clamp(progress_ / length_, 0.0, 1.0) : kNaN; }

 private:
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double tol_, length_;
  long n_ = 0, n_after_ = 0;
  bool first_sign_ = true, approached_ = false, finished_ = false;
  double sum_abs_ = 0.0, sum_sq_after_ = 0.0, max_after_ = 0.0;
  double approach_time_ = 0.0, completion_time_ = 0.0, progress_ = 0.0;
};

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_MISSION_METRICS_H_
