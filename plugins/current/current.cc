// current: the manual is plugins/current/current_model.h.
#include <fathom/plugin.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "current_model.h"

namespace {

using fathom::Params;
using fathom::ParamError;
using fathom::current::CurrentConfig;
using fathom::current::kInf;

const std::vector<std::string> kVariables = {"speed", "direction", "elevation"};


class Current {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    return {
        Param("velocity", "vector", "0 0 0", "m/s", "NED current velocity (excludes speed/direction/elevation)", 3),
        Param("speed", "double", "0", "m/s", "current speed V"),
        Param("direction", "double", "0", "rad", "heading the water flows toward, from north, clockwise"),
        Param("elevation", "double", "0", "rad", "angle below the horizontal, positive = flowing down"),
        Param("gauss_markov.variable", "string", "", "", "speed, direction or elevation (required)"),
        Param("gauss_markov.mu", "double", "", "1/s", "mean-reversion rate >= 0 (required)"),
        Param("gauss_markov.sigma", "double", "", "unit/sqrt(s)",
              "noise intensity >= 0 (required); stationary std sigma/sqrt(2 mu)"),
        Param("gauss_markov.min", "double", "", "unit", "lower bound (speed: 0; others: none)"),
        Param("gauss_markov.max", "double", "", "unit", "upper bound (none)"),
        Param("profile.depth", "double", "", "m", "depth of a profile point, increasing (required)"),
        Param("profile.factor", "double", "", "", "scale of the current at that depth"),
        Param("profile.velocity", "vector", "", "m/s", "NED current at that depth", 3),
        Param("seed", "int", "0", "", "random seed; 0 = the host's per-instance seed (from the world seed)"),
        Param("log", "bool", "true", "", "log current_n, current_e, current_d per vehicle"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    CurrentConfig c;
    const bool has_velocity = params.Has("velocity");
    for (const char* k : {"speed", "direction", "elevation"})
      if (has_velocity && params.Has(k))
        throw ParamError(k, params.Line(k), std::string("give the current either as velocity or as speed/direction/"
                                                        "elevation, not both ('") + k + "' and 'velocity')");
    const std::vector<double> v = params.Vector("velocity", {0, 0, 0}, 3);
    c.velocity = Eigen::Vector3d(v[0], v[1], v[2]);
    if (has_velocity) {
      // The same vector in spherical form, for the Gauss-Markov processes.
      c.speed = c.velocity.norm();
      c.direction = c.speed > 0 ? std::atan2(c.velocity.y(), c.velocity.x()) : 0.0;
      c.elevation = c.speed > 0 ? std::asin(std::clamp(c.velocity.z() / c.speed, -1.0, 1.0)) : 0.0;
    } else {
      c.spherical = true;
      c.speed = params.Double("speed", 0.0);
      c.direction = params.Double("direction", 0.0);
      c.elevation = params.Double("elevation", 0.0);
      params.Check(c.speed >= 0, "speed", "a speed >= 0 m/s (reverse the direction instead)");
      params.Check(std::fabs(c.elevation) <= M_PI / 2, "elevation", "an angle in [-pi/2, pi/2] rad");
    }

    const double means[3] = {c.speed, c.direction, c.elevation};
    for (const Params& g : params.Groups("gauss_markov")) {
      const auto key = [](const std::string& k) { return "gauss_markov." + k; };
      const auto fail = [&](const std::string& k, const std::string& m) {
        throw ParamError(key(k), g.Line(k), "<gauss_markov>: " + m);
      };
      for (const char* k : {"variable", "mu", "sigma"})
        if (!g.Has(k)) fail(k, std::string("missing required '") + k + "'");
      const std::string var = g.String("variable");
      const auto it = std::find(kVariables.begin(), kVariables.end(), var);
      if (it == kVariables.end()) fail("variable", "unknown variable '" + var + "'" + fathom::DidYouMean(var, kVariables));
      const int i = static_cast<int>(it - kVariables.begin());
      CurrentConfig::Process& p = c.process[i];
      if (p.enabled) fail("variable", "a second process for '" + var + "': one <gauss_markov> per variable");
      p.enabled = true;
      p.mu = g.Double("mu", 0.0);
      p.sigma = g.Double("sigma", 0.0);
      p.min = g.Double("min", i == 0 ? 0.0 : -kInf);
      p.max = g.Double("max", kInf);
      if (!(p.mu >= 0)) fail("mu", "expected a rate >= 0 1/s, got " + g.String("mu"));
      if (!(p.sigma >= 0)) fail("sigma", "expected a noise intensity >= 0, got " + g.String("sigma"));
      if (!(p.min < p.max))
        fail("max", "expected max > min, got min=" + fathom::FormatDouble(p.min) +
                        " max=" + fathom::FormatDouble(p.max));
      if (means[i] < p.min || means[i] > p.max)
        fail(means[i] < p.min ? "min" : "max",
             "the mean " + var + " " + fathom::FormatDouble(means[i]) + " is outside [min, max] = [" +
                 fathom::FormatDouble(p.min) + ", " + fathom::FormatDouble(p.max) + "]");
      if (i == 2 && (p.min < -M_PI / 2 || p.max > M_PI / 2))
        fail(p.min < -M_PI / 2 ? "min" : "max", "elevation bounds must lie in [-pi/2, pi/2] rad");
      if (i == 0 && p.min < 0) fail("min", "a speed bound >= 0 m/s");
      if (has_velocity) c.spherical = true;
    }

    double last_depth = -kInf;
    for (const Params& g : params.Groups("profile")) {
      const auto fail = [&](const std::string& k, const std::string& m) {
        throw ParamError("profile." + k, g.Line(k), "<profile>: " + m);
      };
      if (!g.Has("depth")) fail("depth", "missing required 'depth'");
      const double z = g.Double("depth", 0.0);
      if (!(z > last_depth))
        fail("depth", "depths must increase from one <profile> point to the next, got " + fathom::FormatDouble(z) +
                          " after " + fathom::FormatDouble(last_depth));
      last_depth = z;
      const bool f = g.Has("factor"), vel = g.Has("velocity");
      if (f == vel) fail(f ? "velocity" : "factor", "give either factor or velocity");
      const auto kind = f ? CurrentConfig::Profile::kFactor : CurrentConfig::Profile::kVelocity;
      if (c.profile_kind != CurrentConfig::Profile::kNone && c.profile_kind != kind)
        fail(f ? "factor" : "velocity", "all <profile> points must use the same form (factor or velocity)");
      c.profile_kind = kind;
      if (f) {
        const double s = g.Double("factor", 1.0);
        c.profile.Add(z, Eigen::Vector3d(s, s, s));
      } else {
        const std::vector<double> pv = g.Vector("velocity", {}, 3);
        c.profile.Add(z, Eigen::Vector3d(pv[0], pv[1], pv[2]));
      }
    }
    if (c.profile_kind == CurrentConfig::Profile::kVelocity) {
      // The profile is the whole current; a base current would be ignored silently.
      for (const char* k : {"velocity", "speed", "direction", "elevation", "gauss_markov.variable"})
        if (params.Has(k))
          throw ParamError(k, params.Line(k),
                           std::string("'") + k + "' has no effect with <profile velocity=...> points, which give "
                                                  "the current at each depth; use <profile factor=...> to scale it");
    }

    const int seed = params.Int("seed", 0);
    params.Check(seed >= 0, "seed", "an integer >= 0");
    own_seed_ = seed > 0;
    model_ = fathom::current::CurrentModel(c, own_seed_ ? static_cast<uint64_t>(seed) : host.seed());

    // One current per world: a second plugin would overwrite the first.
    double* count = host.Signal("current_plugins", 1);
    if (++*count > 1)
      throw ParamError("", params.line(), "a second current plugin in this world: combine them into one");

    const bool log = params.Bool("log", true);
    std::vector<std::string> names;
    if (host.vehicle()) {
      names.push_back("");  // the own vehicle's bus, no prefix
    } else {
      for (int i = 0; i < host.world().num_vehicles; ++i) names.push_back(std::string(host.world().vehicle_names[i]) + "/");
    }
    targets_.clear();
    targets_.resize(names.size());
    for (size_t i = 0; i < names.size(); ++i) {
      Target& t = targets_[i];
      t.state = host.Signal((names[i] + FATHOM_SIG_STATE).c_str(), FATHOM_STATE_SIZE);
      t.current = host.Signal((names[i] + FATHOM_SIG_CURRENT).c_str(), 6);
    }
    // Columns after every pointer is stable (targets_ no longer resizes).
    if (log)
      for (size_t i = 0; i < names.size(); ++i) {
        static const char* const kCols[3] = {"current_n", "current_e", "current_d"};
        for (int k = 0; k < 3; ++k) host.LogColumn(names[i] + kCols[k], &targets_[i].ned[k]);
      }
  }

  // The processes and their random stream; the logged NED current of each
  // vehicle, which holds between updates with a rate=.
  template <class S>
  void State(S& s) {
    s(model_);
    for (Target& t : targets_) s(t.ned);
  }

  // seed="0" draws from the host's per-instance seed: the new one from now on.
  void Reset(uint64_t seed) {
    if (!own_seed_) model_.Reseed(seed);
  }

  void Step(const fathom::StepInfo& info) {
    for (Target& t : targets_) {
      const Eigen::Vector3d v_ned = Write(t);
      for (int k = 0; k < 3; ++k) t.ned[k] = v_ned[k];
    }
    model_.Advance(info.dt);  // the value for the next update
  }
  // At an RK4 stage: the current at the stage's depth and attitude, with the
  // random processes held over the step.
  void Evaluate(const fathom::StageInfo&) const {
    for (const Target& t : targets_) Write(t);
  }

 private:
  struct Target {
    const double* state = nullptr;
    double* current = nullptr;
    std::array<double, 3> ned{};
  };
  // The body-frame current on t's bus at its state; returns it in NED.
  Eigen::Vector3d Write(const Target& t) const {
    const double* s = t.state;
    const Eigen::Vector3d v_ned = model_.VelocityNed(s[FATHOM_Z]);
    const Eigen::Vector3d v_b = fathom::current::BodyFromNed(s[FATHOM_ROLL], s[FATHOM_PITCH], s[FATHOM_YAW], v_ned);
    for (int k = 0; k < 3; ++k) {
      t.current[k] = v_b[k];
      t.current[3 + k] = 0.0;
    }
    return v_ned;
  }
  fathom::current::CurrentModel model_;
  bool own_seed_ = false;  // seed= given: the host seed is not used
  std::vector<Target> targets_;
};

}  // namespace

FATHOM_PLUGIN(Current, "current", FATHOM_KIND_ENVIRONMENT, "1.0.0",
              "ocean current: constant, Gauss-Markov in time, depth profile; written to each vehicle's 'current'")
