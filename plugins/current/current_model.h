// current — an environment-kind world plugin: the ocean current each vehicle
// sits in. It enters the dynamics only through the relative velocity
// nu_r = nu - nu_c of the hydrodynamics plugin (damping, added-mass Coriolis);
// with no hydrodynamics plugin a current has no effect.
//
// Output, for every vehicle v (or only the vehicle it is declared in):
//   "v/current" (6) = [ R(Theta)^T v_c(t, z) ; 0 0 0 ]
// the water velocity at the vehicle's origin in body FRD (m/s), angular part
// zero (an irrotational current). R = Rz(yaw) Ry(pitch) Rx(roll) is body FRD ->
// NED (Fossen 2011 eq. 2.18), Theta and z from "v/state".
//
// The NED current v_c (m/s) is built from a speed V, a direction beta (the
// heading the water flows TOWARD, from north, clockwise, rad) and an elevation
// alpha (angle below the horizontal, positive = flowing down, rad):
//   v_c = V [cos(alpha) cos(beta), cos(alpha) sin(beta), sin(alpha)]
// or given directly as velocity="n e d". Then:
//
// 1. Time variation: each of V, beta, alpha may be a first-order Gauss-Markov
//    process around its given value m (Fossen 2011 §8.3: V_dot + mu V = w,
//    saturated to [V_min, V_max]; UUV Simulator's GaussMarkovProcess):
//      x = value - m,   x_dot = -mu x + sigma w(t),   w unit white noise,
//    stationary variance sigma^2 / (2 mu), correlation time 1/mu. It is
//    discretised exactly (no Euler error, so the statistics do not depend on
//    the step h):
//      x_{k+1} = a x_k + sigma sqrt((1 - a^2) / (2 mu)) n_k,  a = exp(-mu h),
//      (mu = 0: a random walk, x_{k+1} = x_k + sigma sqrt(h) n_k),
//    n_k ~ N(0, 1), then value = clamp(m + x, min, max). It starts at m.
//    Compared with the references: Fossen's Euler form V_{k+1} = V_k + h (w_k - mu V_k)
//    is the same to first order in mu h. UUV Simulator updates
//    var <- (1 - h mu) var + A (U[0,1) - 0.5), which reverts toward 0 rather than
//    the mean and whose noise does not scale with h; its noise amplitude A at
//    update period h corresponds to sigma = A / sqrt(12 h) here (uniform
//    variance A^2/12 per step).
// 2. Depth profile (z = the vehicle's NED depth, m): points (z_i, f_i) scale
//    the current, v_c(t, z) = f(z) v_c(t); or points (z_i, v_i) give the NED
//    velocity itself, v_c(z) = v(z). Linear between points, held constant
//    above the first and below the last point.
//
// Random numbers: mt19937_64 + Box-Muller (bit-reproducible); every update
// draws three normals (speed, direction, elevation, in that order) whichever
// processes are enabled. Seeded from the host's per-instance seed (from the
// world seed) unless seed= is given. The processes advance by the plugin's
// update period each update (every physics step without rate=); with a rate=
// the body-frame current is also held between updates.
//
// Parameters (all optional):
//   name                     type    default     unit   meaning
//   velocity                 vector  (0 0 0)     m/s    NED current; excludes speed/direction/elevation
//   speed                    double  0           m/s    V
//   direction                double  0           rad    beta, toward which the water flows
//   elevation                double  0           rad    alpha, positive down
//   gauss_markov.variable    string  (required)  -      speed | direction | elevation (one element each)
//   gauss_markov.mu          double  (required)  1/s    mean-reversion rate, >= 0
//   gauss_markov.sigma       double  (required)  unit/sqrt(s)  noise intensity, >= 0
//   gauss_markov.min         double  speed: 0, else -inf    lower bound
//   gauss_markov.max         double  +inf                   upper bound
//   profile.depth            double  (required)  m      depth of a profile point (increasing)
//   profile.factor           double  -           -      scale at that depth, or
//   profile.velocity         vector  -           m/s    NED velocity at that depth
//   seed                     int     0           -      0 = the host's per-instance seed
//   log                      bool    true        -      log current_n/e/d (NED at the vehicle)
// Only one current plugin per world.
//
// Example: a 0.3 m/s current toward the east, gusting with a 10 s correlation
// time, weakening to a third at 40 m:
//   <plugin file="current" speed="0.3" direction="1.5708">
//     <gauss_markov variable="speed" mu="0.1" sigma="0.02" min="0" max="0.6"/>
//     <gauss_markov variable="direction" mu="0.05" sigma="0.01"/>
//     <profile depth="0" factor="1"/>
//     <profile depth="40" factor="0.33"/>
//   </plugin>
#ifndef FATHOM_PLUGINS_CURRENT_CURRENT_MODEL_H_
#define FATHOM_PLUGINS_CURRENT_CURRENT_MODEL_H_

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <fathom/math/fossen.h>
#include <fathom/math/random.h>

namespace fathom::current {

using math::Gaussian;

constexpr double kInf = std::numeric_limits<double>::infinity();


// First-order Gauss-Markov process around `mean`, exactly discretised, clamped.
class GaussMarkov {
 public:
  GaussMarkov() = default;
  GaussMarkov(double mean, double mu, double sigma, double min = -kInf, double max = kInf)
      : mean_(mean), mu_(mu), sigma_(sigma), min_(min), max_(max), value_(mean) {}

  double value() const { return value_; }
  double mean() const { return mean_; }
  void set_value(double v) { value_ = std::clamp(v, min_, max_); }
  void Reset() { value_ = mean_; }
  // Running state: the value (the rest is configuration).
  template <class S>
  void State(S& s) {
    s(value_);
  }
  // sigma^2 / (2 mu): the variance the unbounded process settles to (inf for mu = 0).
  double StationaryVariance() const { return mu_ > 0 ? sigma_ * sigma_ / (2.0 * mu_) : kInf; }

  // Advance by h seconds with the standard normal draw n.
  double Update(double h, double n) {
    double a, s;
    if (mu_ > 0) {
      a = std::exp(-mu_ * h);
      s = sigma_ * std::sqrt(-std::expm1(-2.0 * mu_ * h) / (2.0 * mu_));  // 1 - a^2 without cancellation
    } else {
      a = 1.0;
      s = sigma_ * std::sqrt(h);
    }
    value_ = std::clamp(mean_ + a * (value_ - mean_) + s * n, min_, max_);
    return value_;
  }

 private:
  double mean_ = 0.0, mu_ = 0.0, sigma_ = 0.0, min_ = -kInf, max_ = kInf;
  double value_ = 0.0;
};

// Piecewise-linear function of depth, constant beyond the end points.
class DepthProfile {
 public:
  // Depths strictly increasing; at least one point.
  void Add(double depth, const Eigen::Vector3d& value) {
    depths_.push_back(depth);
    values_.push_back(value);
  }
  bool empty() const { return depths_.empty(); }
  size_t size() const { return depths_.size(); }

  Eigen::Vector3d operator()(double z) const {
    if (z <= depths_.front()) return values_.front();
    if (z >= depths_.back()) return values_.back();
    const size_t hi = static_cast<size_t>(std::upper_bound(depths_.begin(), depths_.end(), z) - depths_.begin());
    const size_t lo = hi - 1;
    const double s = (z - depths_[lo]) / (depths_[hi] - depths_[lo]);
    return values_[lo] + s * (values_[hi] - values_[lo]);
  }

 private:
  std::vector<double> depths_;
  std::vector<Eigen::Vector3d> values_;
};

// NED velocity from speed, direction (toward, from north) and elevation (down).
inline Eigen::Vector3d NedFromSpherical(double speed, double direction, double elevation) {
  return speed * Eigen::Vector3d(std::cos(elevation) * std::cos(direction),
                                 std::cos(elevation) * std::sin(direction), std::sin(elevation));
}


// v_c in body FRD: R^T v_c_NED.
inline Eigen::Vector3d BodyFromNed(double roll, double pitch, double yaw, const Eigen::Vector3d& v_ned) {
  return math::Rzyx(roll, pitch, yaw).transpose() * v_ned;
}

struct CurrentConfig {
  // Constant part: either a NED vector or speed/direction/elevation.
  bool spherical = false;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
  double speed = 0.0, direction = 0.0, elevation = 0.0;
  // Gauss-Markov processes (index 0 speed, 1 direction, 2 elevation).
  struct Process {
    bool enabled = false;
    double mu = 0.0, sigma = 0.0, min = -kInf, max = kInf;
  };
  Process process[3];
  enum class Profile { kNone, kFactor, kVelocity };
  Profile profile_kind = Profile::kNone;
  DepthProfile profile;  // factor profiles store (f, f, f)
};

class CurrentModel {
 public:
  CurrentModel() = default;
  CurrentModel(const CurrentConfig& c, uint64_t seed) : config_(c), seed_(seed) {
    const double means[3] = {c.speed, c.direction, c.elevation};
    for (int i = 0; i < 3; ++i) {
      const CurrentConfig::Process& p = c.process[i];
      gm_[i] = p.enabled ? GaussMarkov(means[i], p.mu, p.sigma, p.min, p.max) : GaussMarkov(means[i], 0, 0);
      varying_ |= p.enabled;
    }
    Reset();
  }

  void Reset() {
    gauss_.Seed(seed_);
    for (GaussMarkov& g : gm_) g.Reset();
  }
  // Another seed for the noise from now on (Reset replays it).
  void Reseed(uint64_t seed) {
    seed_ = seed;
    gauss_.Seed(seed_);
  }
  // Running state: the random stream and the three processes.
  template <class S>
  void State(S& s) {
    s(gauss_, gm_[0], gm_[1], gm_[2]);
  }

  // Move the processes on by h seconds (three draws, always).
  void Advance(double h) {
    for (int i = 0; i < 3; ++i) {
      const double n = gauss_();
      if (config_.process[i].enabled) gm_[i].Update(h, n);
    }
  }

  double speed() const { return gm_[0].value(); }
  double direction() const { return gm_[1].value(); }
  double elevation() const { return gm_[2].value(); }

  // NED current at depth z (m, down), now.
  Eigen::Vector3d VelocityNed(double z) const {
    if (config_.profile_kind == CurrentConfig::Profile::kVelocity) return config_.profile(z);
    Eigen::Vector3d v = config_.spherical || varying_ ? NedFromSpherical(speed(), direction(), elevation())
                                                      : config_.velocity;
    if (config_.profile_kind == CurrentConfig::Profile::kFactor) v *= config_.profile(z).x();
    return v;
  }

 private:
  CurrentConfig config_;
  uint64_t seed_ = 0;
  Gaussian gauss_;
  GaussMarkov gm_[3];
  bool varying_ = false;
};

}  // namespace fathom::current

#endif  // FATHOM_PLUGINS_CURRENT_CURRENT_MODEL_H_
