#include "sweep/stats.h"

#include <gsl/gsl_cdf.h>

#include <algorithm>
#include <cmath>

namespace fathom::sweep {

Stats Describe(const std::vector<double>& values) {
  const double nan = std::nan("");
  Stats s{0, nan, nan, nan, nan, nan, nan};
  std::vector<double> x;
  for (double v : values)
    if (std::isfinite(v)) x.push_back(v);
  s.n = static_cast<int>(x.size());
  if (x.empty()) return s;
  double sum = 0;
  for (double v : x) sum += v;
  s.mean = sum / s.n;
  s.min = *std::min_element(x.begin(), x.end());
  s.max = *std::max_element(x.begin(), x.end());
  if (s.n < 2) return s;
  double ss = 0;
  for (double v : x) ss += (v - s.mean) * (v - s.mean);
  s.std = std::sqrt(ss / (s.n - 1));
  const double half = gsl_cdf_tdist_Pinv(0.975, s.n - 1) * s.std / std::sqrt(static_cast<double>(s.n));
  s.ci_lo = s.mean - half;
  s.ci_hi = s.mean + half;
  return s;
}

}  // namespace fathom::sweep
