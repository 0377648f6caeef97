// sim/divisible.h: Divisor::Divides(n) is n % d == 0 for every n and d, the
// multiplication path (n, d < 2^32) and the division path alike.
#include "sim/divisible.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

namespace fathom {
namespace {

TEST(Divisor, EqualsTheRemainderTest) {
  std::mt19937_64 rng(7);
  const uint64_t big = uint64_t{1} << 32;
  for (uint64_t d : {uint64_t{1}, uint64_t{2}, uint64_t{3}, uint64_t{7}, uint64_t{50}, uint64_t{100}, uint64_t{1000},
                     uint64_t{4096}, uint64_t{999983}, big - 1, big, big + 1, uint64_t{1} << 40}) {
    const Divisor div(d);
    // Every n up to 3000, the multiples of d and their neighbours near 2^32,
    // and random n over the whole range.
    for (uint64_t n = 0; n < 3000; ++n) ASSERT_EQ(div.Divides(n), n % d == 0) << n << " / " << d;
    for (uint64_t m = big / d - 2; m < big / d + 3; ++m)
      for (uint64_t n : {m * d - 1, m * d, m * d + 1}) ASSERT_EQ(div.Divides(n), n % d == 0) << n << " / " << d;
    for (int i = 0; i < 20000; ++i) {
      const uint64_t n = i % 2 ? rng() : rng() % big;
      ASSERT_EQ(div.Divides(n), n % d == 0) << n << " / " << d;
      ASSERT_TRUE(div.Divides((n % (big / d + 1)) * d)) << n << " / " << d;
    }
  }
}

}  // namespace
}  // namespace fathom
