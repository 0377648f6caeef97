// n % d == 0 without a division, for the schedule tests of every step (a
// plugin's rate, the log's): a 64-bit division costs tens of cycles, this a
// multiplication. Lemire, Kaser and Kurz, "Faster remainder by direct
// computation" (2019): for n, d < 2^32, d divides n exactly when
// n * c <= c - 1 (mod 2^64) with c = ceil(2^64 / d). Larger values take the
// division.
#ifndef FATHOM_SIM_DIVISIBLE_H_
#define FATHOM_SIM_DIVISIBLE_H_

#include <cstdint>

namespace fathom {

class Divisor {
 public:
  explicit Divisor(uint64_t d) : d_(d), c_(UINT64_MAX / d + 1) {}  // d >= 1 (d = 1: c = 0)
  bool Divides(uint64_t n) const { return (n | d_) >> 32 == 0 ? n * c_ <= c_ - 1 : n % d_ == 0; }
  uint64_t value() const { return d_; }

 private:
  uint64_t d_, c_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_DIVISIBLE_H_
