// The numbers of a sweep's design, apart from any file: a parameter's grid
// values, its quantile function, and the unit draws of a random or Latin
// hypercube design. Pure functions: same input, same numbers, on any machine.
//
// Unit draws: std::mt19937_64 (its output sequence is fixed by the C++
// standard) seeded with the design seed; each 64-bit output x gives
// u = (floor(x / 2^11) + 0.5) / 2^53, in (0, 1) and never 0 or 1.
//   random: row i, column j is the (i*d + j)-th u.
//   lhs:    for each column j in turn, a Fisher-Yates permutation pi_j of
//           0..n-1 (k from n-1 down to 1, swap k with floor(u*(k+1))), then for
//           each row i, u_ij = (pi_j(i) + u) / n: exactly one draw in each of
//           the n strata [k/n, (k+1)/n) of every column.
// Quantiles (the value of a parameter at u):
//   uniform lo hi       lo + u (hi - lo)
//   log_uniform lo hi   exp(ln lo + u (ln hi - ln lo))
//   normal mean std     mean + std * Phi^-1(u)  (GSL's gsl_cdf_ugaussian_Pinv)
//   a list of n values  the value at index floor(u n)
// Grid values: linear lo hi n: lo + k (hi - lo)/(n - 1), k = 0..n-1 (lo alone for
// n = 1, hi exactly at k = n-1); log: exp of the linear values of ln lo, ln hi,
// with lo and hi exact.
#ifndef FATHOM_SWEEP_DESIGN_H_
#define FATHOM_SWEEP_DESIGN_H_

#include <cstdint>
#include <vector>

#include "sweep/sweep_spec.h"

namespace fathom::sweep {

// n rows of d unit draws.
std::vector<std::vector<double>> UnitDraws(SweepSpec::Design design, int n, int d, uint64_t seed);
// The value of a random parameter (uniform, normal, log_uniform) at u.
double Quantile(const Parameter& p, double u);
// The values of a linear or log range.
std::vector<double> RangeValues(const Parameter& p);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_DESIGN_H_
