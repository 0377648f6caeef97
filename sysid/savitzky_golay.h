// Savitzky-Golay smoothing and differentiation on (possibly irregular) samples.
//
// For every sample i the polynomial of degree `order` that best fits (least
// squares) the samples i-h .. i+h of the same segment is evaluated at t_i: its
// value is the smoothed signal, its slope the derivative. On a uniform grid this
// is exactly the classic Savitzky-Golay filter (Savitzky & Golay 1964); on an
// irregular grid it is the same local fit with the real time stamps, so gaps in
// the sampling need no resampling. Near segment ends the window is shifted
// inside the segment (never across a gap), as scipy's savgol_filter(mode='interp').
//
// Units: whatever y is in; the derivative is in y per unit of t.
// Pure math (Eigen only). Used by the equation-error estimate in sysid/.
#ifndef FATHOM_SYSID_SAVITZKY_GOLAY_H_
#define FATHOM_SYSID_SAVITZKY_GOLAY_H_

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <Eigen/Dense>

namespace fathom::sysid {

struct SmoothedSignal {
  std::vector<double> value;       // smoothed y
  std::vector<double> derivative;  // dy/dt
};

// t strictly increasing within [begin, end); half_window h >= 1; order < 2h + 1.
// Samples outside [begin, end) are not touched (the caller runs it per segment).
inline void SavitzkyGolaySegment(const std::vector<double>& t, const std::vector<double>& y, size_t begin,
                                 size_t end, int half_window, int order, SmoothedSignal* out) {
  if (half_window < 1 || order < 0 || order >= 2 * half_window + 1)
    throw std::invalid_argument("SavitzkyGolay: need half_window >= 1 and order < 2 half_window + 1");
  out->value.resize(y.size());
  out->derivative.resize(y.size());
  const size_t n = end - begin;
  if (n == 0) return;
  const size_t w = std::min<size_t>(2 * half_window + 1, n);
  const int deg = std::min<int>(order, static_cast<int>(w) - 1);
  Eigen::MatrixXd A(w, deg + 1);
  Eigen::VectorXd b(w);
  for (size_t i = begin; i < end; ++i) {
    // Window [lo, lo + w) centred on i where possible.
    size_t lo = i >= begin + half_window ? i - half_window : begin;
    if (lo + w > end) lo = end - w;
    // Scale time by the window span for a well-conditioned Vandermonde matrix.
    const double span = std::max(t[lo + w - 1] - t[lo], 1e-300);
    for (size_t k = 0; k < w; ++k) {
      const double s = (t[lo + k] - t[i]) / span;
      double p = 1.0;
      for (int d = 0; d <= deg; ++d, p *= s) A(k, d) = p;
      b(k) = y[lo + k];
    }
    const Eigen::VectorXd c = A.colPivHouseholderQr().solve(b);
    out->value[i] = c(0);
    out->derivative[i] = deg >= 1 ? c(1) / span : 0.0;
  }
}

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_SAVITZKY_GOLAY_H_
