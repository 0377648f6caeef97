// Seeded random numbers that are the same on every platform: std::mt19937_64 is
// specified exactly, std::normal_distribution is not, so the Gaussian
// transform is written here (Box-Muller on 53-bit uniforms).
#ifndef FATHOM_MATH_RANDOM_H_
#define FATHOM_MATH_RANDOM_H_

#include <cmath>
#include <cstdint>
#include <random>

namespace fathom::math {

// Standard normal numbers, bit-reproducible: mt19937_64 + Box-Muller.
class Gaussian {
 public:
  explicit Gaussian(uint64_t seed = 0) { Seed(seed); }
  void Seed(uint64_t seed) {
    engine_.seed(seed);
    has_spare_ = 0;
  }
  double operator()() {
    if (has_spare_) {
      has_spare_ = 0;
      return spare_;
    }
    // 53-bit uniforms: u1 in (0, 1] (log finite), u2 in [0, 1).
    const double u1 = (static_cast<double>(engine_() >> 11) + 1.0) * 0x1.0p-53;
    const double u2 = static_cast<double>(engine_() >> 11) * 0x1.0p-53;
    const double r = std::sqrt(-2.0 * std::log(u1));
    const double a = 2.0 * M_PI * u2;
    spare_ = r * std::sin(a);
    has_spare_ = 1;
    return r * std::cos(a);
  }

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  // A whole word, not a bool: plugins save a Gaussian as its bytes
  // (<fathom/state.h>, trivially copyable), and a bool would leave 7 bytes of
  // uninitialised padding in every saved state.
  uint64_t has_spare_ = 0;
};

}  // namespace fathom::math

#endif  // FATHOM_MATH_RANDOM_H_
