// Summary statistics of a sample, for the sweep's tables (summary.md):
//   n     the finite values (NaN and Inf are left out)
//   mean  sum / n
//   std   the sample standard deviation, sqrt(sum (x - mean)^2 / (n - 1)); NaN for n < 2
//   min, max
//   ci    the 95 % confidence interval of the mean, mean -+ t * std / sqrt(n)
//         with t the 0.975 quantile of Student's t with n - 1 degrees of
//         freedom (GSL's gsl_cdf_tdist_Pinv); NaN for n < 2
// An empty sample gives n = 0 and NaN everywhere else.
#ifndef FATHOM_SWEEP_STATS_H_
#define FATHOM_SWEEP_STATS_H_

#include <vector>

namespace fathom::sweep {

struct Stats {
  int n = 0;
  double mean, std, min, max, ci_lo, ci_hi;
};

Stats Describe(const std::vector<double>& values);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_STATS_H_
