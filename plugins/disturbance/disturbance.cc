// disturbance: the manual is plugins/disturbance/disturbance_model.h.
#include <fathom/plugin.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "disturbance_model.h"

namespace {

using fathom::Params;
using fathom::ParamError;
using fathom::disturbance::Disturbance;
using fathom::disturbance::Vector6d;


std::string Join(const std::vector<std::string>& names) {
  std::string s;
  for (size_t i = 0; i < names.size(); ++i) s += (i ? ", '" : "'") + names[i] + "'";
  return s;
}

Vector6d Vec6(const Params& p, const std::string& key) {
  const std::vector<double> v = p.Vector(key, {0, 0, 0, 0, 0, 0}, 6);
  return Eigen::Map<const Vector6d>(v.data());
}

class DisturbancePlugin {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    return {
        Param("vehicle", "string", "", "", "vehicle it acts on (default: the only vehicle)"),
        Param("frame", "string", "body", "", "body (FRD, turns with the vehicle) or world (NED axes)"),
        Param("from", "double", "0", "s", "start time (inclusive)"),
        Param("to", "double", "inf", "s", "end time (exclusive), after from"),
        Param("wrench", "vector", "", "N, N m", "constant wrench X Y Z K M N", 6),
        Param("amplitude", "vector", "", "N, N m", "sine amplitude per component (instead of wrench)", 6),
        Param("frequency", "double", "", "Hz", "sine frequency > 0 (with amplitude)"),
        Param("phase", "double", "0", "rad", "sine phase at t = from"),
        Param("offset", "vector", "0 0 0 0 0 0", "N, N m", "added to the sine", 6),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    Disturbance d;
    // The vehicle.
    std::vector<std::string> names;
    for (int i = 0; i < host.world().num_vehicles; ++i) names.emplace_back(host.world().vehicle_names[i]);
    std::string vehicle = params.String("vehicle", "");
    if (host.vehicle()) {
      const std::string own = host.vehicle()->name;
      if (!vehicle.empty() && vehicle != own)
        throw ParamError("vehicle", params.Line("vehicle"),
                         "this disturbance is inside vehicle '" + own + "' but names vehicle '" + vehicle +
                             "': move it under <world> to act on another vehicle");
      vehicle = own;
    } else if (!params.Has("vehicle")) {
      if (names.size() != 1)
        throw ParamError("vehicle", params.line(),
                         names.empty() ? std::string("the world has no vehicle to disturb")
                                       : "missing 'vehicle': the world has " + std::to_string(names.size()) +
                                             " vehicles (" + Join(names) + ")");
      vehicle = names.front();
    } else if (std::find(names.begin(), names.end(), vehicle) == names.end()) {
      throw ParamError("vehicle", params.Line("vehicle"),
                       "no vehicle named '" + vehicle + "' in this world" + fathom::DidYouMean(vehicle, names));
    }

    const std::string frame = params.String("frame", "body");
    if (frame != "body" && frame != "world")
      throw ParamError("frame", params.Line("frame"),
                       "expected 'body' or 'world', got '" + frame + "'" + fathom::DidYouMean(frame, {"body", "world"}));
    d.frame = frame == "world" ? Disturbance::Frame::kWorld : Disturbance::Frame::kBody;

    d.from = params.Double("from", 0.0);
    d.to = params.Double("to", std::numeric_limits<double>::infinity());
    if (!(d.to > d.from))
      throw ParamError("to", params.Line("to"),
                       "expected an end time after from=" + fathom::FormatDouble(d.from) + " s, got to=" +
                           params.String("to"));

    const bool constant = params.Has("wrench"), sine = params.Has("amplitude");
    if (constant == sine)
      throw ParamError(constant ? "amplitude" : "wrench", params.Line(constant ? "amplitude" : "wrench"),
                       constant ? "give either wrench (constant) or amplitude (sine), not both"
                                : "missing the shape: wrench=\"X Y Z K M N\" (constant) or amplitude=... "
                                  "frequency=... (sine)");
    if (constant) {
      d.shape = Disturbance::Shape::kConstant;
      d.wrench = Vec6(params, "wrench");
      for (const char* k : {"frequency", "phase", "offset"})
        if (params.Has(k))
          throw ParamError(k, params.Line(k), std::string("'") + k + "' belongs to the sine shape (amplitude=...)");
    } else {
      d.shape = Disturbance::Shape::kSine;
      d.amplitude = Vec6(params, "amplitude");
      d.offset = Vec6(params, "offset");
      if (!params.Has("frequency"))
        throw ParamError("frequency", params.line(), "missing 'frequency' (Hz) of the sine");
      d.frequency = params.Double("frequency", 0.0);
      params.Check(d.frequency > 0, "frequency", "a frequency > 0 Hz");
      d.phase = params.Double("phase", 0.0);
    }
    d_ = d;

    step_ = host.world().step;
    tol_ = 1e-6 * step_;
    const std::string prefix = host.vehicle() ? "" : vehicle + "/";
    state_ = host.Signal((prefix + FATHOM_SIG_STATE).c_str(), FATHOM_STATE_SIZE);
    wrench_ = host.Signal((prefix + FATHOM_SIG_WRENCH).c_str(), 6);
    total_ = host.Signal((prefix + "disturbance").c_str(), 6);
    // The first disturbance of a vehicle logs the sum; later ones find the columns taken.
    static const char* const kCols[6] = {"dist_X", "dist_Y", "dist_Z", "dist_K", "dist_M", "dist_N"};
    const fathom_host* h = host.raw();
    for (int i = 0; i < 6; ++i) h->log_column(h->ctx, (prefix + kCols[i]).c_str(), total_ + i);
    last_.fill(0.0);
  }

  // What this disturbance added to the vehicle's running sum last step (the
  // sum itself is on the bus, which the host saves and restores).
  template <class S>
  void State(S& s) {
    s(last_);
  }

  void Step(const fathom::StepInfo& info) {
    if (std::fabs(info.dt - step_) > 1e-9 * step_)
      throw std::runtime_error("a disturbance must run every physics step (its wrench is rebuilt each step): "
                               "remove rate= from this plugin");
    const Vector6d w = Add(info.t, info.t);
    for (int i = 0; i < 6; ++i) {
      total_[i] += w[i] - last_[i];
      last_[i] = w[i];
    }
  }
  // At an RK4 stage: the wrench at the stage's time and attitude.
  void Evaluate(const fathom::StageInfo& stage) const { Add(stage.t, stage.t0); }

 private:
  // The window is tested at the step's start t_step (see disturbance_model.h).
  Vector6d Add(double t, double t_step) const {
    const Vector6d w = fathom::disturbance::BodyWrench(d_, t, state_[FATHOM_ROLL], state_[FATHOM_PITCH],
                                                       state_[FATHOM_YAW], tol_, t_step);
    for (int i = 0; i < 6; ++i) wrench_[i] += w[i];
    return w;
  }

  Disturbance d_;
  double step_ = 0.0, tol_ = 0.0;
  const double* state_ = nullptr;
  double* wrench_ = nullptr;
  double* total_ = nullptr;
  std::array<double, 6> last_{};
};

}  // namespace

FATHOM_PLUGIN(DisturbancePlugin, "disturbance", FATHOM_KIND_ENVIRONMENT, "1.0.0",
              "external wrench on a vehicle over a time window: constant or sine, body or world frame")
