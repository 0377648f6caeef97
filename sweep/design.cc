#include "sweep/design.h"

#include <gsl/gsl_cdf.h>

#include <cmath>
#include <numeric>
#include <random>

namespace fathom::sweep {
namespace {

double Unit(std::mt19937_64& g) { return (static_cast<double>(g() >> 11) + 0.5) * 0x1.0p-53; }

std::vector<double> Spaced(double lo, double hi, int n) {
  std::vector<double> v(n);
  for (int k = 0; k < n; ++k) v[k] = n == 1 ? lo : lo + k * (hi - lo) / (n - 1);
  if (n > 1) v[n - 1] = hi;
  return v;
}

}  // namespace

std::vector<std::vector<double>> UnitDraws(SweepSpec::Design design, int n, int d, uint64_t seed) {
  std::mt19937_64 g(seed);
  std::vector<std::vector<double>> u(n, std::vector<double>(d));
  if (design == SweepSpec::Design::kLatinHypercube) {
    for (int j = 0; j < d; ++j) {
      std::vector<int> perm(n);
      std::iota(perm.begin(), perm.end(), 0);
      for (int k = n - 1; k >= 1; --k) std::swap(perm[k], perm[static_cast<int>(Unit(g) * (k + 1))]);
      for (int i = 0; i < n; ++i) u[i][j] = (perm[i] + Unit(g)) / n;
    }
  } else {
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < d; ++j) u[i][j] = Unit(g);
  }
  return u;
}

double Quantile(const Parameter& p, double u) {
  switch (p.kind) {
    case Parameter::Kind::kUniform: return p.a + u * (p.b - p.a);
    case Parameter::Kind::kLogUniform: return std::exp(std::log(p.a) + u * (std::log(p.b) - std::log(p.a)));
    case Parameter::Kind::kNormal: return p.a + p.b * gsl_cdf_ugaussian_Pinv(u);
    default: return std::nan("");
  }
}

std::vector<double> RangeValues(const Parameter& p) {
  if (p.kind == Parameter::Kind::kLinear) return Spaced(p.a, p.b, p.count);
  std::vector<double> v = Spaced(std::log(p.a), std::log(p.b), p.count);
  for (double& x : v) x = std::exp(x);
  v.front() = p.a;
  if (p.count > 1) v.back() = p.b;
  return v;
}

}  // namespace fathom::sweep
