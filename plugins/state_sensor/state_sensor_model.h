// state_sensor — a sensor-kind vehicle plugin: turns the true state into the
// measured state that guidance and controllers read.
//
// Signals: reads "state" (12), writes "state_meas" (12), both
//   x y z (NED, m)  roll pitch yaw (rad)  u v w (body FRD, m/s)  p q r (body FRD, rad/s).
// The host steps the plugin at its rate= (every physics step without one);
// between updates "state_meas" holds its value (zero-order hold).
//
// mode="noise" (default; thesis §5.1.5, Simulink "Sensor" block):
//   y_i = x_i + sigma_i n_i,      n_i ~ N(0, 1) independent, a fresh draw per update.
//   Noisy roll and yaw are wrapped to (-pi, pi]; pitch is left unwrapped
//   (wrapping it would turn a small error into a flip of pi).
//
// mode="dead_reckoning" (thesis §6.1, the tank experiment: "position is computed
// through the integration of the vehicle's velocity, measured by a DVL, and the
// vehicle's attitude, measured by its IMU"):
//   IMU   Theta_m = Theta + sigma n            (roll, pitch, yaw; roll/yaw wrapped)
//         omega_m = omega + sigma n            (p, q, r)
//   DVL   v_m     = v + b_dvl + sigma n        (u, v, w, body FRD)
//   position, from a fix at the first update (the true position then, as a
//   vehicle zeroed at the start of a tank run), then each update k
//         p_k = p_{k-1} + (t_k - t_{k-1}) R(Theta_m,k) v_m,k
//   with R = Rz(yaw) Ry(pitch) Rx(roll) (body FRD -> NED, Fossen 2011 eq. 2.18).
//   The newest sample covers the interval that ends at it (backward rectangle
//   rule); this is also how the physics engine advances the position
//   (semi-implicit Euler), so with zero noise and zero bias, run every physics
//   step, the estimate equals the true position to round-off even on curved
//   paths, and every metre of drift is due to the sensor errors. With depth="pressure"
//   z comes from a pressure sensor instead: z_m = z + sigma_z n.
//   Position error grows as a random walk: sigma_u sqrt(T dt) per axis after T
//   seconds from DVL white noise, and b T from a DVL bias.
//
// Noise is given per channel as a standard deviation sigma (<noise .../>), or as
// the noise power (PSD) P of a Simulink Band-Limited White Noise block
// (<power .../>): that block draws N(0, P / Ts) at its sample time Ts, so
//   sigma = sqrt(P / Ts),
// with Ts = sample_time= if given, else the sensor's update period (1/rate).
// The thesis's P = 1e-6 with Simulink's default Ts = 0.1 s is sigma = 3.16e-3.
//
// Random numbers: std::mt19937_64 (bit-exact by the C++ standard) turned into
// Gaussians with the Box-Muller transform here (std::normal_distribution is
// implementation-defined). Every update draws all 12 channels whatever their
// sigma, so one channel's noise does not depend on which others are enabled.
// Same seed, same noise; the seed is the host's per-instance seed (derived from
// the world seed and the vehicle/plugin names) unless seed= is given.
//
// Parameters (all optional):
//   name                 type    default  unit       meaning
//   mode                 string  noise    -          noise | dead_reckoning
//   noise.<ch>           double  0        SI         standard deviation of channel <ch>
//                                                    (x y z roll pitch yaw u v w p q r)
//   noise.all            double  0        SI         every channel not given by name
//   power.<ch>, power.all double 0        SI^2 s     Simulink noise power instead of sigma
//   sample_time          double  0        s          Ts of the power conversion; 0 = 1/rate
//   dvl_bias             vector  0 0 0    m/s        DVL bias, body FRD (dead_reckoning)
//   depth                string  dvl      -          dead_reckoning z: dvl (integrated) or
//                                                    pressure (z + noise.z)
//   seed                 int     0        -          0 = the host's per-instance seed
//   log                  bool    true     -          log columns x_meas ... r_meas
// A channel may not be given both as noise and power. In dead_reckoning mode
// noise.x / noise.y (and noise.z unless depth="pressure") are errors: those
// channels are not measured but integrated.
//
// Examples:
//   <plugin file="state_sensor"><noise u="0.001" v="0.001" yaw="0.001"/></plugin>
//   <plugin file="state_sensor" rate="10"><power all="1e-6"/></plugin>  <!-- thesis §5.1.5 -->
//   <plugin file="state_sensor" rate="10" mode="dead_reckoning" dvl_bias="0.002 0 0" depth="pressure">
//     <noise u="0.003" v="0.003" w="0.003" yaw="0.005" r="0.001" z="0.01"/>
//   </plugin>
#ifndef FATHOM_PLUGINS_STATE_SENSOR_STATE_SENSOR_MODEL_H_
#define FATHOM_PLUGINS_STATE_SENSOR_STATE_SENSOR_MODEL_H_

#include <array>
#include <cmath>
#include <cstdint>
#include <random>

#include <Eigen/Core>
#include <fathom/marine/names.h>
#include <fathom/math/fossen.h>
#include <fathom/math/random.h>

namespace fathom::sensor {

using math::Gaussian;

constexpr int kNumChannels = 12;
// Channel i is state i: x y z roll pitch yaw u v w p q r.
inline constexpr const std::array<const char*, kNumChannels>& kChannelNames = marine::kStateNames;
enum Channel { kX = 0, kY, kZ, kRoll, kPitch, kYaw, kU, kV, kW, kP, kQ, kR };

// Angle wrapped to (-pi, pi].
inline double WrapToPi(double a) {
  double w = std::remainder(a, 2.0 * M_PI);  // [-pi, pi]
  if (w <= -M_PI) w += 2.0 * M_PI;
  return w;
}

// sigma of a Simulink Band-Limited White Noise block of power P at sample time Ts.
inline double SigmaFromPower(double power, double sample_time) { return std::sqrt(power / sample_time); }


struct SensorConfig {
  enum class Mode { kNoise, kDeadReckoning };
  Mode mode = Mode::kNoise;
  std::array<double, kNumChannels> sigma{};  // standard deviation per channel, SI
  Eigen::Vector3d dvl_bias = Eigen::Vector3d::Zero();  // m/s, body FRD
  bool depth_from_pressure = false;  // dead reckoning: z = true z + noise instead of integrated
};


class StateSensorModel {
 public:
  StateSensorModel() = default;
  StateSensorModel(const SensorConfig& config, uint64_t seed) : config_(config), seed_(seed) { Reset(); }

  const SensorConfig& config() const { return config_; }
  void set_sigma(const std::array<double, kNumChannels>& sigma) { config_.sigma = sigma; }

  // Back to the state after construction: same noise sequence, no position fix.
  void Reset() {
    gauss_.Seed(seed_);
    have_fix_ = false;
    p_hat_.setZero();
  }
  // Another seed for the noise from now on (Reset replays it).
  void Reseed(uint64_t seed) {
    seed_ = seed;
    gauss_.Seed(seed_);
  }
  // Running state: the random stream and the dead-reckoning fix.
  template <class S>
  void State(S& s) {
    s(gauss_, have_fix_, p_hat_);
  }

  // One update. `dt` is the time since the previous update (ignored on the first).
  void Measure(const double truth[kNumChannels], double dt, double out[kNumChannels]) {
    double n[kNumChannels];
    for (double& v : n) v = gauss_();
    const auto& s = config_.sigma;
    for (int i = 0; i < kNumChannels; ++i) out[i] = truth[i] + s[i] * n[i];
    out[kRoll] = WrapToPi(out[kRoll]);
    out[kYaw] = WrapToPi(out[kYaw]);
    if (config_.mode == SensorConfig::Mode::kNoise) return;

    for (int i = 0; i < 3; ++i) out[kU + i] += config_.dvl_bias[i];
    const Eigen::Vector3d v_m(out[kU], out[kV], out[kW]);
    if (!have_fix_) {
      p_hat_ = Eigen::Vector3d(truth[kX], truth[kY], truth[kZ]);
      have_fix_ = true;
    } else {
      p_hat_ += dt * (math::Rzyx(out[kRoll], out[kPitch], out[kYaw]) * v_m);
    }
    out[kX] = p_hat_.x();
    out[kY] = p_hat_.y();
    if (!config_.depth_from_pressure) out[kZ] = p_hat_.z();  // else: truth + noise, set above
  }

  // Dead reckoning: the integrated position (NED), valid after the first update.
  const Eigen::Vector3d& position_estimate() const { return p_hat_; }

 private:
  SensorConfig config_;
  uint64_t seed_ = 0;
  Gaussian gauss_;
  bool have_fix_ = false;
  Eigen::Vector3d p_hat_ = Eigen::Vector3d::Zero();
};

}  // namespace fathom::sensor

#endif  // FATHOM_PLUGINS_STATE_SENSOR_STATE_SENSOR_MODEL_H_
