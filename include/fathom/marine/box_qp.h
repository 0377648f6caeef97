// A small dense solver for the strictly convex box-constrained QP
//
//   min_x  1/2 x'Hx + g'x   subject to  lo <= x <= hi      (H positive definite)
//
// by the primal active-set method (Nocedal & Wright, Numerical Optimization,
// 2nd ed., Algorithm 16.3, specialised to bounds). The working set is the set
// of variables held at a bound; each iteration solves for the free variables
// (a Cholesky factorisation of H restricted to them), then either steps to
// the first bound in the way (and holds that variable there) or, at the
// minimiser of the current working set, releases the held variable whose
// multiplier has the wrong sign. With H positive definite every step lowers
// the objective or grows the working set, so the method ends, at the unique
// minimiser, after finitely many iterations; an iteration cap (10 n + 10)
// guards against round-off.
//
// Warm start: the caller passes the working set of the previous solve. Between
// control steps the active set rarely changes, so a warm solve usually takes
// one iteration (one n x n factorisation).
//
// Multipliers at the solution: a variable at its lower bound has lambda_lo =
// (Hx + g)_i >= 0, one at its upper bound lambda_hi = -(Hx + g)_i >= 0, and a
// free one (Hx + g)_i = 0: the KKT conditions Hx + g - lambda_lo + lambda_hi = 0.
//
// No memory is allocated while solving (workspace sized at construction).
#ifndef FATHOM_MARINE_BOX_QP_H_
#define FATHOM_MARINE_BOX_QP_H_

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fathom::marine {

class BoxQp {
 public:
  BoxQp() = default;
  // H: n x n, symmetric positive definite.
  explicit BoxQp(const Eigen::MatrixXd& H) { SetHessian(H); }

  void SetHessian(const Eigen::MatrixXd& H) {
    if (H.rows() != H.cols()) throw std::invalid_argument("the Hessian must be square");
    H_ = H;
    const Eigen::Index n = H.rows();
    L_.resize(n, n);
    free_.resize(n);
    rhs_.resize(n);
    y_.resize(n);
    grad_.resize(n);
    h_norm_ = H.cwiseAbs().rowwise().sum().maxCoeff();
    if (Eigen::LLT<Eigen::MatrixXd>(H).info() != Eigen::Success)
      throw std::invalid_argument("the Hessian is not positive definite");
  }

  int size() const { return static_cast<int>(H_.rows()); }
  const Eigen::MatrixXd& hessian() const { return H_; }

  // Solves with bounds lo <= hi. `status` (in: warm start, out: the working set)
  // holds -1 (at lo), +1 (at hi) or 0 (free) per variable; `x` (in: a starting
  // point for the free variables, out: the solution). Returns the number of
  // iterations, or -1 if the iteration cap was reached (x is then feasible
  // but not optimal).
  int Solve(const Eigen::VectorXd& g, const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, Eigen::VectorXi* status,
            Eigen::VectorXd* x) {
    const Eigen::Index n = H_.rows();
    Eigen::VectorXi& st = *status;
    Eigen::VectorXd& xv = *x;
    if (st.size() != n) st.setZero(n);
    if (xv.size() != n) xv.setZero(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      if (lo[i] == hi[i]) st[i] = -1;  // a fixed variable stays held
      if (st[i] < 0) xv[i] = lo[i];
      else if (st[i] > 0) xv[i] = hi[i];
      else xv[i] = std::min(std::max(xv[i], lo[i]), hi[i]);
    }
    const double tol = 1e-12 * (g.cwiseAbs().maxCoeff() + h_norm_ * (lo.cwiseAbs().maxCoeff() + hi.cwiseAbs().maxCoeff()) + 1e-300);
    const int max_iter = 10 * static_cast<int>(n) + 10;
    for (int iter = 1; iter <= max_iter; ++iter) {
      // Free set F; minimise over x_F with the held variables fixed:
      // H_FF y = -(g_F + H_FB x_B).
      Eigen::Index m = 0;
      for (Eigen::Index i = 0; i < n; ++i)
        if (st[i] == 0) free_[m++] = i;
      if (m > 0) {
        for (Eigen::Index a = 0; a < m; ++a) {
          const Eigen::Index i = free_[a];
          double r = -g[i];
          for (Eigen::Index j = 0; j < n; ++j)
            if (st[j] != 0) r -= H_(i, j) * xv[j];
          rhs_[a] = r;
          for (Eigen::Index b = 0; b <= a; ++b) L_(a, b) = H_(i, free_[b]);
        }
        if (!Cholesky(m)) return -1;
        SolveCholesky(m);  // y_ = H_FF^-1 rhs_
        // Step p = y - x_F; ratio test against the bounds of the free variables.
        double alpha = 1.0;
        Eigen::Index block = -1;
        int side = 0;
        for (Eigen::Index a = 0; a < m; ++a) {
          const Eigen::Index i = free_[a];
          const double p = y_[a] - xv[i];
          if (p > 0.0 && y_[a] > hi[i]) {
            const double s = (hi[i] - xv[i]) / p;
            if (s < alpha) alpha = s, block = i, side = 1;
          } else if (p < 0.0 && y_[a] < lo[i]) {
            const double s = (lo[i] - xv[i]) / p;
            if (s < alpha) alpha = s, block = i, side = -1;
          }
        }
        for (Eigen::Index a = 0; a < m; ++a) {
          const Eigen::Index i = free_[a];
          const double v = block < 0 ? y_[a] : xv[i] + alpha * (y_[a] - xv[i]);
          xv[i] = std::min(std::max(v, lo[i]), hi[i]);
        }
        if (block >= 0) {
          st[block] = side;
          xv[block] = side > 0 ? hi[block] : lo[block];
          continue;
        }
      }
      // At the minimiser of this working set: release the held variable with
      // the most negative multiplier, if any.
      Gradient(g, xv);
      Eigen::Index worst = -1;
      double worst_value = -tol;
      for (Eigen::Index i = 0; i < n; ++i) {
        if (st[i] == 0 || lo[i] == hi[i]) continue;
        const double lambda = st[i] < 0 ? grad_[i] : -grad_[i];
        if (lambda < worst_value) worst_value = lambda, worst = i;
      }
      if (worst < 0) return iter;
      st[worst] = 0;
    }
    return -1;
  }

  // H x + g at the last solution (valid after Solve).
  const Eigen::VectorXd& gradient() const { return grad_; }
  // gradient() = H x + g, computed as Solve computes it.
  void RefreshGradient(const Eigen::VectorXd& g, const Eigen::VectorXd& x) { Gradient(g, x); }

 private:
  void Gradient(const Eigen::VectorXd& g, const Eigen::VectorXd& x) {
    grad_.noalias() = H_ * x;
    grad_ += g;
  }

  // In-place Cholesky of the lower triangle of L_(0:m, 0:m).
  bool Cholesky(Eigen::Index m) {
    for (Eigen::Index j = 0; j < m; ++j) {
      double d = L_(j, j);
      for (Eigen::Index k = 0; k < j; ++k) d -= L_(j, k) * L_(j, k);
      if (!(d > 0.0)) return false;
      d = std::sqrt(d);
      L_(j, j) = d;
      for (Eigen::Index i = j + 1; i < m; ++i) {
        double v = L_(i, j);
        for (Eigen::Index k = 0; k < j; ++k) v -= L_(i, k) * L_(j, k);
        L_(i, j) = v / d;
      }
    }
    return true;
  }
  // y_ = (L L')^-1 rhs_ on the leading m entries.
  void SolveCholesky(Eigen::Index m) {
    for (Eigen::Index i = 0; i < m; ++i) {
      double v = rhs_[i];
      for (Eigen::Index k = 0; k < i; ++k) v -= L_(i, k) * y_[k];
      y_[i] = v / L_(i, i);
    }
    for (Eigen::Index i = m; i-- > 0;) {
      double v = y_[i];
      for (Eigen::Index k = i + 1; k < m; ++k) v -= L_(k, i) * y_[k];
      y_[i] = v / L_(i, i);
    }
  }

  Eigen::MatrixXd H_, L_;
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> free_;
  Eigen::VectorXd rhs_, y_, grad_;
  double h_norm_ = 0.0;
};

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_BOX_QP_H_
