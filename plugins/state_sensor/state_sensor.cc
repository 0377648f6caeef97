// state_sensor: the manual is plugins/state_sensor/state_sensor_model.h.
#include <fathom/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "state_sensor_model.h"

namespace {

using fathom::Params;
using fathom::ParamError;
using fathom::sensor::kChannelNames;
using fathom::sensor::kNumChannels;
using fathom::sensor::SensorConfig;

class StateSensor {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    std::vector<fathom::ParamSpec> p = {
        Param("mode", "string", "noise", "", "noise (true state + white noise) or dead_reckoning (DVL + IMU)"),
        Param("seed", "int", "0", "", "random seed; 0 = the host's per-instance seed (from the world seed)"),
        Param("log", "bool", "true", "", "log the measured state as columns x_meas ... r_meas"),
        Param("sample_time", "double", "0", "s", "Ts of the power -> sigma conversion; 0 = the update period"),
        Param("dvl_bias", "vector", "0 0 0", "m/s", "DVL velocity bias, body FRD (dead_reckoning)", 3),
        Param("depth", "string", "dvl", "", "dead_reckoning z: dvl (integrated) or pressure (z + noise.z)"),
        Param("noise.all", "double", "0", "SI", "standard deviation of every measured channel not named"),
        Param("power.all", "double", "0", "SI^2 s", "noise power of every measured channel not named"),
    };
    for (const char* ch : kChannelNames) {
      const std::string c = ch;
      p.push_back(Param("noise." + c, "double", "0", "SI", "standard deviation of " + c));
      p.push_back(Param("power." + c, "double", "0", "SI^2 s",
                        "Simulink band-limited white noise power of " + c + ": sigma = sqrt(power / Ts)"));
    }
    return p;
  }

  void Configure(const Params& params, fathom::Host& host) {
    SensorConfig config;
    const std::string mode = params.String("mode", "noise");
    if (mode == "dead_reckoning") {
      config.mode = SensorConfig::Mode::kDeadReckoning;
    } else if (mode != "noise") {
      throw ParamError("mode", params.Line("mode"),
                       "expected 'noise' or 'dead_reckoning', got '" + mode + "'" + fathom::DidYouMean(mode, {"noise", "dead_reckoning"}));
    }
    const bool dr = config.mode == SensorConfig::Mode::kDeadReckoning;
    if (!dr)
      for (const char* k : {"dvl_bias", "depth"})
        if (params.Has(k))
          throw ParamError(k, params.Line(k), std::string(k) + " applies only to mode=\"dead_reckoning\"");
    const std::string depth = params.String("depth", "dvl");
    params.Check(depth == "dvl" || depth == "pressure", "depth", "'dvl' or 'pressure'");
    config.depth_from_pressure = depth == "pressure";
    const std::vector<double> b = params.Vector("dvl_bias", {0, 0, 0}, 3);
    config.dvl_bias = Eigen::Vector3d(b[0], b[1], b[2]);

    // Which channels are measured (dead reckoning integrates x, y and maybe z).
    bool measured[kNumChannels];
    for (int i = 0; i < kNumChannels; ++i) measured[i] = true;
    if (dr) measured[0] = measured[1] = false, measured[2] = config.depth_from_pressure;

    const double sigma_all = NonNegative(params, "noise.all");
    const double power_all = NonNegative(params, "power.all");
    if (params.Has("noise.all") && params.Has("power.all"))
      throw ParamError("power.all", params.Line("power.all"), "give either noise.all or power.all, not both");
    sample_time_ = NonNegative(params, "sample_time");
    for (int i = 0; i < kNumChannels; ++i) {
      const std::string n = std::string("noise.") + kChannelNames[i];
      const std::string pw = std::string("power.") + kChannelNames[i];
      if (params.Has(n) && params.Has(pw))
        throw ParamError(pw, params.Line(pw),
                         std::string("channel ") + kChannelNames[i] + " has both a sigma (" + n + ") and a power (" +
                             pw + "): give one");
      if (!measured[i] && (params.Has(n) || params.Has(pw))) {
        const std::string key = params.Has(n) ? n : pw;
        throw ParamError(key, params.Line(key),
                         std::string("in dead_reckoning mode ") + kChannelNames[i] +
                             " is integrated from the DVL, not measured" +
                             (i == 2 ? "; use depth=\"pressure\" for a noisy depth sensor" : ""));
      }
      sigma_[i] = 0.0;
      power_[i] = -1.0;  // < 0: given as sigma
      if (!measured[i]) continue;
      if (params.Has(n)) {
        sigma_[i] = NonNegative(params, n);
      } else if (params.Has(pw)) {
        power_[i] = NonNegative(params, pw);
      } else if (params.Has("power.all")) {
        power_[i] = power_all;
      } else {
        sigma_[i] = sigma_all;
      }
    }
    // Powers become sigmas at the sample time (default: the update period).
    const double ts = sample_time_ > 0 ? sample_time_ : host.period();
    for (int i = 0; i < kNumChannels; ++i)
      config.sigma[i] = power_[i] >= 0 ? fathom::sensor::SigmaFromPower(power_[i], ts) : sigma_[i];

    const int seed = params.Int("seed", 0);
    params.Check(seed >= 0, "seed", "an integer >= 0");
    own_seed_ = seed > 0;
    model_ = fathom::sensor::StateSensorModel(config, own_seed_ ? static_cast<uint64_t>(seed) : host.seed());
    state_ = host.Signal(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    meas_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    if (params.Bool("log", true)) {
      for (int i = 0; i < kNumChannels; ++i) {
        const std::string col = std::string(kChannelNames[i]) + "_meas";
        try {
          host.LogColumn(col, meas_ + i);
        } catch (const std::exception&) {
          throw ParamError("log", params.Line("log"),
                           "log column '" + col + "' is taken (a second sensor on this vehicle?): set log=\"false\"");
        }
      }
    }
  }

  // The noise stream and the dead-reckoning fix (the measured state itself is
  // on the bus).
  template <class S>
  void State(S& s) {
    s(model_);
  }

  // seed="0" draws from the host's per-instance seed: the new one from now on.
  void Reset(uint64_t seed) {
    if (!own_seed_) model_.Reseed(seed);
  }

  void Step(const fathom::StepInfo& info) { model_.Measure(state_, info.dt, meas_); }

  void Finish(fathom::Host& host) {
    if (model_.config().mode != SensorConfig::Mode::kDeadReckoning) return;
    // Final dead-reckoning error against the true position (m).
    const Eigen::Vector3d p(state_[0], state_[1], state_[2]);
    const Eigen::Vector3d e = model_.position_estimate() - p;
    host.Metric("position_error", e.norm());
    host.Metric("horizontal_position_error", e.head<2>().norm());
  }

 private:
  static double NonNegative(const Params& params, const std::string& key) {
    const double v = params.Double(key, 0.0);
    params.Check(v >= 0.0, key, "a value >= 0");
    return v;
  }


  fathom::sensor::StateSensorModel model_;
  std::array<double, kNumChannels> sigma_{};
  std::array<double, kNumChannels> power_{};
  double sample_time_ = 0.0;
  bool own_seed_ = false;  // seed= given: the host seed is not used
  const double* state_ = nullptr;
  double* meas_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN(StateSensor, "state_sensor", FATHOM_KIND_SENSOR, "1.0.0",
              "measured state: true state + white noise per channel, or DVL + IMU dead reckoning")
