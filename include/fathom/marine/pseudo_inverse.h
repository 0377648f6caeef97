// Static thrust allocation: the weighted pseudo-inverse of thesis §2.3.2
// (eq. 2.37-2.44) and what to do when it asks a thruster for more than it has.
//
// Problem (eq. 2.37): min_f f'Wf  subject to  T_S f = tau_S, with W = diag(w)
// positive (the relative cost of each thruster). Its solution (eq. 2.42):
//
//   f = T_w^+ tau_S,   T_w^+ = W^-1 T_S' (T_S W^-1 T_S')^-1
//
// and with W = I the Moore-Penrose pseudo-inverse T^+ = T_S'(T_S T_S')^-1
// (eq. 2.43). T_S W^-1 T_S' must be invertible: the rows in S must be
// independent (rank T_S = |S|); WeightedPseudoInverse throws otherwise. It is
// evaluated as W^-1/2 (T_S W^-1/2)^+ through an SVD, the same matrix as eq. 2.42
// computed without forming the possibly ill-conditioned T_S W^-1 T_S'.
//
// Eq. 2.44, u = K^-1 T_w^+ tau, turns thrust into the actuator command. Here
// that step belongs to the thrusters plugin (command="thrust" inverts the
// thrust curve, F = k n|n| for the T200), so the allocator outputs thrust in N.
//
// Saturation: f is then fitted to the per-thruster limits f_min <= f <= f_max
// (f_min <= 0 <= f_max, from the thrust curve at -/+ max_rpm):
//   clip   f_i <- min(max(f_i, f_min_i), f_max_i) for each thruster alone. The
//          others keep their values (thesis §5.2.5, "the remaining thrusters'
//          values stay unchanged"), so T f is no longer parallel to tau: the
//          wrench loses accuracy in an unpredictable direction.
//   scale  f <- a f with a = min(1, min_i a_i), a_i = f_max_i/f_i (f_i > 0) or
//          f_min_i/f_i (f_i < 0): the whole vector shrinks until the most
//          loaded thruster sits at its limit. T f = a tau_S keeps the
//          direction of the wrench (the thesis stack's policy: DSOR's static
//          allocator with normalize on).
// Inside the limits both return f unchanged, so T_S f = tau_S exactly.
#ifndef FATHOM_MARINE_PSEUDO_INVERSE_H_
#define FATHOM_MARINE_PSEUDO_INVERSE_H_

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fathom/marine/configuration_matrix.h>

namespace fathom::marine {

enum class Saturation { kClip, kScale };

// T_w^+ (n x m) for T (m x n, m <= n) and thruster weights w (n, > 0).
// Throws std::invalid_argument when the rows of T are dependent.
inline Eigen::MatrixXd WeightedPseudoInverse(const Eigen::MatrixXd& T, const Eigen::VectorXd& w) {
  if (w.size() != T.cols()) throw std::invalid_argument("one weight per thruster expected");
  if (!((w.array() > 0.0).all())) throw std::invalid_argument("thruster weights must be > 0");
  const Eigen::VectorXd w_isqrt = w.array().rsqrt();  // W^-1/2
  const Eigen::MatrixXd A = T * w_isqrt.asDiagonal();  // T W^-1/2
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  const Eigen::VectorXd& s = svd.singularValues();
  const int rank = Rank(A);
  if (rank < T.rows())
    throw std::invalid_argument("the allocated rows of T have rank " + std::to_string(rank) + " < " +
                                std::to_string(T.rows()) + ": those wrench components cannot be set independently");
  const Eigen::MatrixXd A_pinv = svd.matrixV() * s.cwiseInverse().asDiagonal() * svd.matrixU().transpose();
  return w_isqrt.asDiagonal() * A_pinv;
}

struct Saturated {
  Eigen::VectorXd f;     // N, within [f_min, f_max]
  Eigen::VectorXi flag;  // +1 at f_max, -1 at f_min, 0 inside (per thruster)
  double scale = 1.0;    // the factor a of the scale policy (1 for clip)
};

// Fits f into [lo, hi] (lo <= 0 <= hi) by `policy`.
inline Saturated Saturate(const Eigen::VectorXd& f, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                          Saturation policy) {
  const Eigen::Index n = f.size();
  Saturated out;
  out.f = f;
  out.flag = Eigen::VectorXi::Zero(n);
  if (policy == Saturation::kScale) {
    double a = 1.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (f[i] > hi[i]) a = std::min(a, hi[i] / f[i]);
      if (f[i] < lo[i]) a = std::min(a, lo[i] / f[i]);
    }
    out.scale = std::max(a, 0.0);
    out.f = out.scale * f;
  }
  // Clip (after scaling only round-off is left to clip) and flag the
  // thrusters whose request reached a limit; a thruster resting at a zero
  // limit is not flagged.
  for (Eigen::Index i = 0; i < n; ++i) {
    const double tol = 1e-12 * std::max(std::fabs(lo[i]), std::fabs(hi[i]));
    if (f[i] > 0.0 && out.f[i] >= hi[i] - tol) {
      out.f[i] = hi[i];
      out.flag[i] = 1;
    } else if (f[i] < 0.0 && out.f[i] <= lo[i] + tol) {
      out.f[i] = lo[i];
      out.flag[i] = -1;
    }
  }
  return out;
}

// f = T_w^+ tau_S, then saturated.
class StaticAllocator {
 public:
  StaticAllocator() = default;
  // T: the allocated rows (m x n); w: weights (n); lo, hi: limits (n), lo <= 0 <= hi.
  StaticAllocator(const Eigen::MatrixXd& T, const Eigen::VectorXd& w, const Eigen::VectorXd& lo,
                  const Eigen::VectorXd& hi, Saturation policy)
      : T_(T), pinv_(WeightedPseudoInverse(T, w)), lo_(lo), hi_(hi), policy_(policy) {
    if (lo.size() != T.cols() || hi.size() != T.cols()) throw std::invalid_argument("one limit pair per thruster expected");
    for (Eigen::Index i = 0; i < lo.size(); ++i)
      if (!(lo[i] <= 0.0 && 0.0 <= hi[i] && lo[i] < hi[i]))
        throw std::invalid_argument("thruster " + std::to_string(i + 1) + ": limits must satisfy min <= 0 <= max, min < max");
  }

  // tau_S: the allocated rows of the commanded wrench (m).
  Saturated Allocate(const Eigen::VectorXd& tau) const { return Saturate(pinv_ * tau, lo_, hi_, policy_); }

  const Eigen::MatrixXd& T() const { return T_; }
  const Eigen::MatrixXd& pseudo_inverse() const { return pinv_; }
  Saturation policy() const { return policy_; }

 private:
  Eigen::MatrixXd T_, pinv_;
  Eigen::VectorXd lo_, hi_;
  Saturation policy_ = Saturation::kScale;
};

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_PSEUDO_INVERSE_H_
