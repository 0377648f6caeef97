// Run metrics of one controlled DOF, accumulated at the controller's updates.
//
//   rms_err  = sqrt(mean(e[k]^2))
//   max_err  = max |e[k]|
//   max_s    = max |s[k]|                  (sliding variable)
//   chatter  = sum_{k>=1} |tau[k] - tau[k-1]| / (t_last - t_first)
// `chatter` is the total variation of the commanded force (moment) per second
// of run, in N/s (N m/s): a smooth response adds about |tau_end - tau_start|
// over the whole run, a control that switches by +-A every update adds
// 2 A per update. 0 with fewer than two updates.
#ifndef FATHOM_MARINE_CHANNEL_STATS_H_
#define FATHOM_MARINE_CHANNEL_STATS_H_

#include <algorithm>
#include <cmath>

namespace fathom::marine {

class ChannelStats {
 public:
  void Add(double t, double err, double s, double tau) {
    if (n_ == 0) {
      t_first_ = t;
    } else {
      variation_ += std::fabs(tau - last_tau_);
    }
    t_last_ = t;
    last_tau_ = tau;
    sum_sq_ += err * err;
    max_err_ = std::max(max_err_, std::fabs(err));
    max_s_ = std::max(max_s_, std::fabs(s));
    ++n_;
  }
  long count() const { return n_; }
  double rms_err() const { return n_ ? std::sqrt(sum_sq_ / static_cast<double>(n_)) : 0.0; }
  double max_err() const { return max_err_; }
  double max_s() const { return max_s_; }
  double chatter() const { return t_last_ > t_first_ ? variation_ / (t_last_ - t_first_) : 0.0; }
  void Reset() { *this = ChannelStats(); }
  // Running state: all of it (accumulated over the run).
  template <class S>
  void State(S& s) {
    s(n_, t_first_, t_last_, last_tau_, sum_sq_, max_err_, max_s_, variation_);
  }

 private:
  long n_ = 0;
  double t_first_ = 0, t_last_ = 0, last_tau_ = 0;
  double sum_sq_ = 0, max_err_ = 0, max_s_ = 0, variation_ = 0;
};

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_CHANNEL_STATS_H_
