// sysid::SavitzkyGolaySegment: local polynomial fits on irregular samples.
// Expected values are closed forms: a polynomial of degree <= order is
// reproduced exactly (value and slope) wherever the window sits; a quadratic
// fit of a cubic on a uniform symmetric window has the derivative bias
// a3 dt^2 sum k^4 / sum k^2 = a3 dt^2 (3h^2 + 3h - 1) / 5 and no value bias;
// on a uniform grid the weights are the classic Savitzky-Golay tables.
#include "sysid/savitzky_golay.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace fathom::sysid {
namespace {

double Cubic(double t) { return 1.0 + 2.0 * t - 0.5 * t * t + 0.3 * t * t * t; }
double CubicSlope(double t) { return 2.0 - t + 0.9 * t * t; }

// Strictly increasing, irregular: steps between 0.04 and 0.16.
std::vector<double> IrregularTimes(int n) {
  std::vector<double> t(n);
  for (int k = 0; k < n; ++k) t[k] = 0.1 * k + 0.03 * std::sin(1.7 * k);
  return t;
}

TEST(SavitzkyGolay, Order3ReproducesCubicOnIrregularGrid) {
  const std::vector<double> t = IrregularTimes(40);
  std::vector<double> y(t.size());
  for (size_t k = 0; k < t.size(); ++k) y[k] = Cubic(t[k]);
  for (int h : {2, 4, 7}) {
    SmoothedSignal out;
    SavitzkyGolaySegment(t, y, 0, t.size(), h, 3, &out);
    ASSERT_EQ(out.value.size(), t.size());
    ASSERT_EQ(out.derivative.size(), t.size());
    // Every sample, the end ones (shifted window) included.
    for (size_t k = 0; k < t.size(); ++k) {
      EXPECT_NEAR(out.value[k], Cubic(t[k]), 1e-9) << "h " << h << " k " << k;
      EXPECT_NEAR(out.derivative[k], CubicSlope(t[k]), 1e-9) << "h " << h << " k " << k;
    }
  }
}

TEST(SavitzkyGolay, Order2OnCubicHasTheKnownBias) {
  // y = t^3 on a uniform grid: interior value exact, slope biased by
  // dt^2 (3h^2 + 3h - 1) / 5.
  const double dt = 0.05;
  const int n = 30, h = 4;
  std::vector<double> t(n), y(n);
  for (int k = 0; k < n; ++k) {
    t[k] = 1.0 + dt * k;
    y[k] = t[k] * t[k] * t[k];
  }
  SmoothedSignal out;
  SavitzkyGolaySegment(t, y, 0, n, h, 2, &out);
  const double bias = dt * dt * (3.0 * h * h + 3.0 * h - 1.0) / 5.0;  // 11.8 dt^2
  for (int k = h; k < n - h; ++k) {
    EXPECT_NEAR(out.value[k], y[k], 1e-9) << k;
    EXPECT_NEAR(out.derivative[k], 3.0 * t[k] * t[k] + bias, 1e-9) << k;
  }
  // The bias is real (not within the tolerance): order 3 removes it.
  EXPECT_GT(bias, 1e-2);
  SmoothedSignal exact;
  SavitzkyGolaySegment(t, y, 0, n, h, 3, &exact);
  EXPECT_NEAR(exact.derivative[n / 2], 3.0 * t[n / 2] * t[n / 2], 1e-9);
}

TEST(SavitzkyGolay, UniformGridGivesClassicWeights) {
  // Impulse response at the centre of a 5-point quadratic window:
  // value weights (-3 12 17 12 -3) / 35, slope weights (-2 -1 0 1 2) / (10 dt).
  const double dt = 0.2;
  const int n = 21, i0 = 10;
  std::vector<double> t(n), y(n, 0.0);
  for (int k = 0; k < n; ++k) t[k] = dt * k;
  y[i0] = 1.0;
  SmoothedSignal out;
  SavitzkyGolaySegment(t, y, 0, n, 2, 2, &out);
  const double value_w[5] = {-3, 12, 17, 12, -3};
  const double slope_w[5] = {-2, -1, 0, 1, 2};
  for (int j = -2; j <= 2; ++j) {
    // out[i0 - j] = sum_m w_m y[i0 - j + m] = w_j.
    EXPECT_NEAR(out.value[i0 - j], value_w[j + 2] / 35.0, 1e-12) << j;
    EXPECT_NEAR(out.derivative[i0 - j], slope_w[j + 2] / (10.0 * dt), 1e-12) << j;
  }
  EXPECT_NEAR(out.value[i0 + 3], 0.0, 1e-15);
  EXPECT_NEAR(out.value[i0 - 3], 0.0, 1e-15);
}

TEST(SavitzkyGolay, ReducesWhiteNoise) {
  // 21-point quadratic fit: at the centre the output variance is
  // c0 s^2, c0 = 3 (3m^2 + 3m - 1) / ((2m - 1)(2m + 1)(2m + 3)) = 0.1076 (m = 10),
  // so the std is 0.33 s.
  const int n = 4000, m = 10;
  const double s = 0.1, level = 5.0;
  std::mt19937 rng(12345);
  std::normal_distribution<double> noise(0.0, s);
  std::vector<double> t(n), y(n);
  for (int k = 0; k < n; ++k) {
    t[k] = 0.01 * k + 0.002 * std::sin(0.37 * k);  // mildly irregular
    y[k] = level + noise(rng);
  }
  SmoothedSignal out;
  SavitzkyGolaySegment(t, y, 0, n, m, 2, &out);
  double in_ss = 0.0, out_ss = 0.0, out_sum = 0.0;
  for (int k = m; k < n - m; ++k) {
    in_ss += (y[k] - level) * (y[k] - level);
    out_ss += (out.value[k] - level) * (out.value[k] - level);
    out_sum += out.value[k] - level;
  }
  const int count = n - 2 * m;
  const double in_std = std::sqrt(in_ss / count), out_std = std::sqrt(out_ss / count);
  EXPECT_NEAR(in_std, s, 0.05 * s);  // the input really has noise s
  EXPECT_LT(out_std, 0.6 * s);
  const double c0 = 3.0 * (3.0 * m * m + 3.0 * m - 1.0) / ((2.0 * m - 1) * (2.0 * m + 1) * (2.0 * m + 3));
  EXPECT_NEAR(out_std, std::sqrt(c0) * s, 0.15 * std::sqrt(c0) * s);
  EXPECT_NEAR(out_sum / count, 0.0, 0.02 * s);  // no bias on a constant
}

TEST(SavitzkyGolay, RespectsSegmentBounds) {
  // Two segments of different cubics with a jump between them; samples
  // outside [begin, end) keep what the caller had.
  const std::vector<double> t = IrregularTimes(50);
  const size_t begin = 10, end = 30;
  std::vector<double> y(t.size());
  for (size_t k = 0; k < t.size(); ++k) y[k] = k >= begin && k < end ? Cubic(t[k]) : 1e6 + 1e5 * t[k] * t[k];
  SmoothedSignal out;
  out.value.assign(t.size(), -777.0);
  out.derivative.assign(t.size(), -888.0);
  SavitzkyGolaySegment(t, y, begin, end, 5, 3, &out);
  for (size_t k = 0; k < t.size(); ++k) {
    if (k >= begin && k < end) {
      // Exact only if no sample of the other segments entered a window.
      EXPECT_NEAR(out.value[k], Cubic(t[k]), 1e-9) << k;
      EXPECT_NEAR(out.derivative[k], CubicSlope(t[k]), 1e-9) << k;
    } else {
      EXPECT_EQ(out.value[k], -777.0) << k;
      EXPECT_EQ(out.derivative[k], -888.0) << k;
    }
  }
}

TEST(SavitzkyGolay, ShortSegmentsLowerTheDegree) {
  const std::vector<double> t = {0.0, 0.3, 0.5, 1.2, 1.3};
  // Three samples with order 3: the degree drops to 2, a quadratic is exact.
  std::vector<double> y(t.size());
  for (size_t k = 0; k < t.size(); ++k) y[k] = 2.0 - 3.0 * t[k] + 1.5 * t[k] * t[k];
  SmoothedSignal out;
  SavitzkyGolaySegment(t, y, 1, 4, 4, 3, &out);
  for (size_t k = 1; k < 4; ++k) {
    EXPECT_NEAR(out.value[k], y[k], 1e-12) << k;
    EXPECT_NEAR(out.derivative[k], -3.0 + 3.0 * t[k], 1e-12) << k;
  }
  // One sample: the value itself, slope 0.
  SavitzkyGolaySegment(t, y, 4, 5, 4, 3, &out);
  EXPECT_DOUBLE_EQ(out.value[4], y[4]);
  EXPECT_EQ(out.derivative[4], 0.0);
  // An empty segment is a no-op.
  EXPECT_NO_THROW(SavitzkyGolaySegment(t, y, 2, 2, 4, 3, &out));
}

TEST(SavitzkyGolay, RejectsBadArguments) {
  const std::vector<double> t = IrregularTimes(20), y(20, 1.0);
  SmoothedSignal out;
  EXPECT_THROW(SavitzkyGolaySegment(t, y, 0, 20, 0, 0, &out), std::invalid_argument);
  EXPECT_THROW(SavitzkyGolaySegment(t, y, 0, 20, -1, 1, &out), std::invalid_argument);
  EXPECT_THROW(SavitzkyGolaySegment(t, y, 0, 20, 3, -1, &out), std::invalid_argument);
  EXPECT_THROW(SavitzkyGolaySegment(t, y, 0, 20, 2, 5, &out), std::invalid_argument);  // order = 2h + 1
  EXPECT_THROW(SavitzkyGolaySegment(t, y, 0, 20, 1, 7, &out), std::invalid_argument);
  EXPECT_NO_THROW(SavitzkyGolaySegment(t, y, 0, 20, 2, 4, &out));  // order = 2h: interpolation
  for (size_t k = 0; k < 20; ++k) EXPECT_NEAR(out.value[k], 1.0, 1e-12) << k;
}

}  // namespace
}  // namespace fathom::sysid
