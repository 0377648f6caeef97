// Summary statistics against hand calculations and tabulated t quantiles.
#include <gtest/gtest.h>

#include <cmath>

#include "sweep/stats.h"

namespace fathom::sweep {
namespace {

TEST(SweepStats, HandCalculation) {
  // 2 4 4 4 5 5 7 9: mean 5, sum of squares 32, sample std sqrt(32/7).
  const Stats s = Describe({2, 4, 4, 4, 5, 5, 7, 9, std::nan(""), INFINITY});
  EXPECT_EQ(s.n, 8);
  EXPECT_DOUBLE_EQ(s.mean, 5.0);
  EXPECT_NEAR(s.std, std::sqrt(32.0 / 7.0), 1e-15);
  EXPECT_EQ(s.min, 2.0);
  EXPECT_EQ(s.max, 9.0);
  // t(0.975, 7) = 2.364624251592785 (tables: 2.3646).
  const double half = 2.364624251592785 * std::sqrt(32.0 / 7.0) / std::sqrt(8.0);
  EXPECT_NEAR(s.ci_lo, 5.0 - half, 1e-12);
  EXPECT_NEAR(s.ci_hi, 5.0 + half, 1e-12);
}

TEST(SweepStats, TwoValuesAndFewer) {
  // n = 2: t(0.975, 1) = 12.706204736174707.
  const Stats s = Describe({1, 3});
  EXPECT_DOUBLE_EQ(s.std, std::sqrt(2.0));
  EXPECT_NEAR(s.ci_hi, 2.0 + 12.706204736174707 * std::sqrt(2.0) / std::sqrt(2.0), 1e-10);
  const Stats one = Describe({4});
  EXPECT_EQ(one.n, 1);
  EXPECT_EQ(one.mean, 4.0);
  EXPECT_TRUE(std::isnan(one.std));
  EXPECT_TRUE(std::isnan(one.ci_lo));
  const Stats none = Describe({});
  EXPECT_EQ(none.n, 0);
  EXPECT_TRUE(std::isnan(none.mean));
}

}  // namespace
}  // namespace fathom::sweep
