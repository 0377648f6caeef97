// The bus side shared by the guidance plugins los, aguiar and romulo
// (adapter code; the laws are in controllers/<name>/<name>_law.h).
//
// Reads "state_meas" (12). Writes, in the state layout of "ref" / "ref_dot"
// (x y z roll pitch yaw u v w p q r), only the entries the law produces; the
// others are left as they are. A guidance plugin owns the ref entries it
// writes: two plugins writing the same entry overwrite each other in plugin
// order (the `references` plugin writes all twelve).
//
// Signals it publishes (besides ref / ref_dot), for the renderer and others:
//   "path_xy"   2k   the whole path as a polyline, x0 y0 x1 y1 ... (NED, m),
//                    points every <= path_spacing (0.2 m) along each section;
//                    written once at configure (k fixed then)
//   "path_ref"  3    x y z of the current reference point (aguiar, romulo:
//                    p_d(gamma); los: the look-ahead point); z = <path depth>
//                    or the vehicle's measured depth
//   "cte"       1    signed cross-track error, m: distance to the nearest point
//                    of the current section, + to starboard of the path
//                    direction (path.h, section_switcher.h)
//   "gamma"     1    the path parameter, m of arc length (aguiar, romulo: the
//                    virtual target; los: the vehicle's along-track progress)
// Log columns: cte, gamma, along_track (m, the vehicle's nearest point),
// section (index of the current section for cte, 0-based), path_ref_x,
// path_ref_y ("path_ref" x y: the trace of the path followed), and the plugin's
// own (docs/controllers/guidance.md).
// Metrics (Finish): those of mission_metrics.h and section_switches (switches
// of the vehicle's section tracker).
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_GUIDANCE_IO_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_GUIDANCE_IO_H_

#include <fathom/plugin.hpp>

#include <cmath>
#include <string>
#include <vector>

#include "mission_config.h"
#include "mission_metrics.h"
#include "path.h"
#include "section_switcher.h"

namespace fathom::path {

class GuidanceIo {
 public:
  static void AddParams(std::vector<ParamSpec>* p) {
    const std::vector<ParamSpec> m = MissionParamSpecs();
    p->insert(p->end(), m.begin(), m.end());
  }

  void Configure(const Params& params, Host& host) {
    mission_ = ReadMission(params);
    tracker_ = PointTracker(mission_.hysteresis);
    metrics_ = MissionMetrics(mission_.approach_tolerance, mission_.path.length());
    state_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    ref_dot_ = host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);
    const std::vector<Vec2> xy = mission_.path.Sample(mission_.spacing);
    double* path_xy = host.Signal("path_xy", static_cast<int>(2 * xy.size()));
    for (size_t i = 0; i < xy.size(); ++i) {
      path_xy[2 * i] = xy[i].x();
      path_xy[2 * i + 1] = xy[i].y();
    }
    path_ref_ = host.Signal("path_ref", 3);
    cte_ = host.Signal("cte", 1);
    gamma_ = host.Signal("gamma", 1);
    host.LogColumn("cte", &log_cte_);
    host.LogColumn("gamma", &log_gamma_);
    host.LogColumn("along_track", &log_along_);
    host.LogColumn("section", &log_section_);
    host.LogColumn("path_ref_x", &path_ref_[0]);  // the path's reference point, for `fathom plot`'s top view
    host.LogColumn("path_ref_y", &path_ref_[1]);
  }

  void Reset() {
    tracker_.Reset();
    metrics_.Reset();
    log_cte_ = log_gamma_ = log_along_ = log_section_ = 0.0;
  }
  // Running state: the section tracker, the metric sums and the logged values
  // (held between updates). projection_ is rewritten by every Track.
  template <class S>
  void State(S& s) {
    s(tracker_, metrics_, log_cte_, log_gamma_, log_along_, log_section_);
  }

  const Mission& mission() const { return mission_; }
  const Path& path() const { return mission_.path; }
  const double* state() const { return state_; }
  double* ref() const { return ref_; }
  double* ref_dot() const { return ref_dot_; }
  Vec2 position() const { return Vec2(state_[FATHOM_X], state_[FATHOM_Y]); }
  double yaw() const { return state_[FATHOM_YAW]; }
  // Body velocity (u, v) and yaw rate r.
  Vec2 nu() const { return Vec2(state_[FATHOM_U], state_[FATHOM_V]); }
  double r() const { return state_[FATHOM_R]; }
  // World velocity of the vehicle (x_dot, y_dot) = R(psi) (u, v).
  Vec2 velocity() const {
    const double c = std::cos(yaw()), s = std::sin(yaw());
    return Vec2(c * state_[FATHOM_U] - s * state_[FATHOM_V], s * state_[FATHOM_U] + c * state_[FATHOM_V]);
  }

  // The vehicle against the path (call once per update, before Publish).
  const Projection& Track() {
    projection_ = tracker_.Update(mission_.path, position());
    return projection_;
  }
  const Projection& projection() const { return projection_; }
  const PointTracker& tracker() const { return tracker_; }

  void Publish(double t, double gamma, const Vec2& ref_point, bool done) {
    path_ref_[0] = ref_point.x();
    path_ref_[1] = ref_point.y();
    path_ref_[2] = std::isnan(mission_.depth) ? state_[FATHOM_Z] : mission_.depth;
    *cte_ = log_cte_ = projection_.nearest.cte;
    *gamma_ = log_gamma_ = gamma;
    log_along_ = projection_.along;
    log_section_ = projection_.section;
    metrics_.Add(t, projection_.nearest.cte, projection_.along, done);
  }

  void Finish(Host& host) const {
    host.Metric("max_abs_cte_after_approach", metrics_.max_abs_cte_after_approach());
    host.Metric("rms_cte_after_approach", metrics_.rms_cte_after_approach());
    host.Metric("mean_abs_cte", metrics_.mean_abs_cte());
    // Times of physics steps, printed on the step grid (71.35, not 71.35000000000001).
    const double dt = host.world().step;
    host.Metric("approach_time", OnGrid(metrics_.approach_time(), dt));
    host.Metric("completion_time", OnGrid(metrics_.completion_time(), dt));
    host.Metric("path_completed", metrics_.path_completed());
    host.Metric("section_switches", tracker_.switches());
  }
  const MissionMetrics& metrics() const { return metrics_; }

 private:
  Mission mission_;
  PointTracker tracker_;
  MissionMetrics metrics_;
  Projection projection_;
  const double* state_ = nullptr;
  double* ref_ = nullptr;
  double* ref_dot_ = nullptr;
  double* path_ref_ = nullptr;
  double* cte_ = nullptr;
  double* gamma_ = nullptr;
  double log_cte_ = 0.0, log_gamma_ = 0.0, log_along_ = 0.0, log_section_ = 0.0;
};

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_GUIDANCE_IO_H_
