// Optimised (constrained) thrust allocation: the QP of thesis eq. 2.45,
//
//   min_{f, s, fbar}  J = f'Wf + s'Qs + beta fbar
//   subject to        T_S f = tau_S + s
//                     f_min <= f <= f_max
//                     -fbar <= f_i <= fbar   (i = 1..n)
//
// f (n, N) thrusts, s (m) slack: the part of the wrench not delivered, fbar
// the largest |f_i|. W = diag(w) > 0 weighs the thrusters, Q = diag(q) >= 0
// the wrench rows (Q >> W keeps T f close to tau: thesis §2.3.2), beta >= 0
// the peak thrust. Eq. 2.46-2.47 write the same problem over z = [f; s; fbar].
//
// How it is solved. s is eliminated (s = T_S f - tau_S), which leaves a
// problem in f alone:
//
//   min_f  1/2 f'Hf + g'f + beta ||f||_inf   over  f_min <= f <= f_max,
//   H = 2 (W + T_S'Q T_S)  (positive definite since W is),  g = -2 T_S'Q tau_S
//
// (J = 1/2 f'Hf + g'f + beta ||f||_inf + tau_S'Q tau_S).
// * beta = 0 (the thesis stack's default): a box-constrained QP in n
//   variables, solved by BoxQp (box_qp.h), warm-started from the previous
//   step's active set.
// * beta > 0: with the peak held at fbar = t the problem is the same box QP
//   with bounds [max(f_min, -t), min(f_max, t)]; its value V(t) is convex in t
//   and the optimal peak t* minimises V(t) + beta t. V'(t) = -sum of the
//   multipliers of the bounds at +-t, and V' is affine in t while the active
//   set stays the same, so a Newton step on V'(t) + beta = 0 lands exactly on
//   t* once the active set is right. The Newton steps are safeguarded by a
//   bracket (bisection when a step leaves it) and stop at the thrust limits
//   |f_min_i|, f_max_i on the way, where V' may jump (t* often sits exactly on
//   one: the peak thruster saturates). t* = 0 (all thrusters off) is
//   recognised in closed form. The result is exact to round-off, not a
//   regularised approximation.
//
// Feasible tau and nothing at a limit (beta = 0): f = (W + T'QT)^-1 T'Q tau
// = W^-1 T'(T W^-1 T' + Q^-1)^-1 tau, which tends to the pseudo-inverse
// solution T_w^+ tau of eq. 2.42 as Q^-1 -> 0: with finite Q the QP leaves a
// slack s = -Q^-1 (T W^-1 T' + Q^-1)^-1 tau even when tau is feasible. It is
// not small for a row whose thrusters have short arms: the BlueROV's yaw row
// has (T T')_NN = 0.117, so thesis Q1's q_N = 20 delivers only 70 % of a
// feasible yaw moment (4 % short with q_N = 200).
//
// The solution carries the Lagrange multipliers of eq. 2.45 (nu = 2Qs for the
// equality), so its optimality can be checked against the KKT conditions:
//   2Wf + T_S'nu - lambda_lo + lambda_hi - mu_lo + mu_hi = 0,  beta = sum(mu_lo + mu_hi),
//   lambda, mu >= 0, each zero unless its constraint is active.
#ifndef FATHOM_MARINE_QP_ALLOCATOR_H_
#define FATHOM_MARINE_QP_ALLOCATOR_H_

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

#include <fathom/marine/box_qp.h>

namespace fathom::marine {

struct QpSolution {
  Eigen::VectorXd f;          // thrusts (N)
  Eigen::VectorXd s;          // slack T_S f - tau_S
  double fbar = 0.0;          // peak |f_i| (with beta = 0: max |f_i|)
  Eigen::VectorXd lambda_lo;  // multipliers of f >= f_min
  Eigen::VectorXd lambda_hi;  // multipliers of f <= f_max
  Eigen::VectorXd mu_lo;      // multipliers of f_i >= -fbar
  Eigen::VectorXd mu_hi;      // multipliers of f_i <= fbar
  Eigen::VectorXi flag;       // +1 at f_max, -1 at f_min, 0 otherwise
  double cost = 0.0;          // J of eq. 2.45
  int iterations = 0;         // active-set iterations, all box solves together
  int box_solves = 0;         // 1 for beta = 0
  bool converged = true;
};

class QpAllocator {
 public:
  QpAllocator() = default;
  // T: the allocated rows (m x n); w (n) > 0; q (m) >= 0; beta >= 0;
  // lo, hi (n): lo <= 0 <= hi, lo < hi.
  QpAllocator(const Eigen::MatrixXd& T, const Eigen::VectorXd& w, const Eigen::VectorXd& q, double beta,
              const Eigen::VectorXd& lo, const Eigen::VectorXd& hi)
      : T_(T), w_(w), q_(q), beta_(beta), lo_(lo), hi_(hi) {
    const Eigen::Index n = T.cols(), m = T.rows();
    if (w.size() != n || lo.size() != n || hi.size() != n)
      throw std::invalid_argument("one weight and one limit pair per thruster expected");
    if (q.size() != m) throw std::invalid_argument("one Q weight per allocated row expected");
    if (!((w.array() > 0.0).all())) throw std::invalid_argument("W weights must be > 0");
    if (!((q.array() >= 0.0).all())) throw std::invalid_argument("Q weights must be >= 0");
    if (!(beta >= 0.0) || !std::isfinite(beta)) throw std::invalid_argument("beta must be >= 0");
    for (Eigen::Index i = 0; i < n; ++i)
      if (!(lo[i] <= 0.0 && 0.0 <= hi[i] && lo[i] < hi[i]))
        throw std::invalid_argument("thruster " + std::to_string(i + 1) + ": limits must satisfy min <= 0 <= max, min < max");
    Eigen::MatrixXd H = 2.0 * (T.transpose() * q.asDiagonal() * T);
    H.diagonal() += 2.0 * w;
    box_.SetHessian(H);
    TtQ2_ = -2.0 * T.transpose() * q.asDiagonal();
    g_.setZero(n);
    blo_.resize(n);
    bhi_.resize(n);
    x_.setZero(n);
    status_.setZero(n);
    sol_.f.setZero(n);
    sol_.s.setZero(m);
    sol_.lambda_lo.setZero(n);
    sol_.lambda_hi.setZero(n);
    sol_.mu_lo.setZero(n);
    sol_.mu_hi.setZero(n);
    sol_.flag.setZero(n);
    kinks_.resize(2 * n);
    d_.resize(n);
    free_idx_.resize(n);
  }

  int thrusters() const { return static_cast<int>(T_.cols()); }
  int rows() const { return static_cast<int>(T_.rows()); }
  const Eigen::MatrixXd& hessian() const { return box_.hessian(); }

  // Forget the warm start (the next solve starts with every thruster free).
  void Reset() {
    status_.setZero();
    x_.setZero();
    t_prev_ = -1.0;
    repeat_ = false;
    sol_current_ = false;
  }
  // Running state: the warm start (working set, last solution, last peak
  // bound) and the tau it solved. Everything else is configuration or
  // rewritten by every Solve.
  template <class S>
  void State(S& s) {
    s(status_, x_, t_prev_, last_tau_, repeat_);
    sol_current_ = false;  // a cache, not state: recomputed after a load (or a save)
  }

  // Solves for tau_S (m); warm-started from the previous call.
  const QpSolution& Solve(const Eigen::VectorXd& tau) {
    if (tau.size() != T_.rows()) throw std::invalid_argument("tau has the wrong size");
    // The same tau again after a repeat (below): that repeat's solution, its
    // gradient and g_ are what this call would compute, to the bit.
    if (sol_current_ && TauIsLast(tau)) return sol_;
    sol_current_ = false;
    g_.noalias() = TtQ2_ * tau;
    sol_.iterations = 0;
    sol_.box_solves = 0;
    sol_.converged = true;
    if (beta_ == 0.0 && repeat_ && TauIsLast(tau)) {
      // The tau of the last solve (a controller at a lower rate than the
      // allocator holds its output), from that solve's own solution: the
      // active-set method's first iteration would factorise the same free
      // set, solve for the same x (every free value inside its bounds, so
      // no step is blocked) and find no multiplier to release. Its result,
      // to the bit, is the last one, after one iteration; only the gradient
      // is recomputed (it is not part of the saved state).
      box_.RefreshGradient(g_, x_);
      sol_.iterations = 1;
      sol_.box_solves = 1;
      Finish(tau, std::numeric_limits<double>::infinity(), x_.cwiseAbs().maxCoeff());
      sol_current_ = true;
      return sol_;
    }
    // Peak unconstrained: the box QP with the thrust limits only.
    BoxSolve(lo_, hi_);
    const double t0 = x_.cwiseAbs().maxCoeff();
    if (beta_ == 0.0) {
      repeat_ = sol_.converged;
      last_tau_ = tau;
      Finish(tau, std::numeric_limits<double>::infinity(), t0);
      return sol_;
    }
    if (t0 == 0.0 || ZeroIsOptimal()) {
      FinishAtZero(tau);
      return sol_;
    }
    SolvePeak(t0);
    Finish(tau, t_prev_, t_prev_);
    return sol_;
  }

  const QpSolution& solution() const { return sol_; }

 private:
  bool TauIsLast(const Eigen::VectorXd& tau) const {
    return last_tau_.size() == tau.size() &&
           std::memcmp(last_tau_.data(), tau.data(), sizeof(double) * static_cast<size_t>(tau.size())) == 0;
  }
  void BoxSolve(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    const int it = box_.Solve(g_, lo, hi, &status_, &x_);
    ++sol_.box_solves;
    if (it < 0) {
      sol_.converged = false;
      sol_.iterations += 10 * thrusters() + 10;
    } else {
      sol_.iterations += it;
    }
  }

  // f = 0 is optimal iff the gradient at 0 can be balanced by the unit
  // l1-ball of radius beta plus the normal cone of the box at 0.
  bool ZeroIsOptimal() const {
    double need = 0.0;
    for (Eigen::Index i = 0; i < g_.size(); ++i) need += ZeroNeed(i);
    return need <= beta_;
  }
  double ZeroNeed(Eigen::Index i) const {
    const double gi = g_[i];
    const bool down = lo_[i] < 0.0, up = hi_[i] > 0.0;
    if (down && up) return std::fabs(gi);
    if (up) return std::max(-gi, 0.0);   // lo = 0: a positive gradient is held by the bound
    if (down) return std::max(gi, 0.0);  // hi = 0
    return 0.0;
  }

  // Finds t* in (0, t0): V'(t) + beta = 0 (or the kink that brackets it).
  void SolvePeak(double t0) {
    // Kinks of V': the thrust limits inside (0, t0), sorted.
    Eigen::Index nk = 0;
    for (Eigen::Index i = 0; i < lo_.size(); ++i) {
      if (hi_[i] > 0.0 && hi_[i] < t0) kinks_[nk++] = hi_[i];
      if (-lo_[i] > 0.0 && -lo_[i] < t0) kinks_[nk++] = -lo_[i];
    }
    std::sort(kinks_.data(), kinks_.data() + nk);
    const double scale = box_.hessian().cwiseAbs().rowwise().sum().maxCoeff() * t0 + g_.cwiseAbs().maxCoeff();
    const double tol = 1e-12 * (scale * static_cast<double>(lo_.size()) + beta_);
    // t0 itself may be the optimum: when the peak thruster sits at its limit
    // (t0 = f_max_i) and lowering the peak costs more than beta.
    Classify(t0);
    if (beta_ - m_strict_ - m_tie_ <= tol) {
      t_prev_ = t0;
      return;
    }
    double lo_t = 0.0, hi_t = t0;
    double t = (t_prev_ > 0.0 && t_prev_ < t0) ? t_prev_ : 0.5 * t0;
    bool done = false;
    for (int iter = 0; iter < 200 && !done; ++iter) {
      SetPeakBounds(t);
      BoxSolve(blo_, bhi_);
      t_prev_ = t;  // x_ and status_ now belong to this t
      Classify(t);
      const double phi_up = beta_ - m_strict_;             // right derivative of V + beta t
      const double phi_down = beta_ - m_strict_ - m_tie_;  // left derivative
      if (phi_up >= -tol && phi_down <= tol) {             // 0 in the subdifferential: t* = t
        done = true;
        break;
      }
      double phi;
      bool with_ties;
      if (phi_up < -tol) {
        lo_t = t;  // V + beta t still falls to the right
        phi = phi_up;
        with_ties = false;
      } else {
        hi_t = t;
        phi = phi_down;
        with_ties = true;
      }
      if (!(hi_t - lo_t > 4.0 * std::numeric_limits<double>::epsilon() * t0)) {
        done = true;  // the bracket has closed on t (to round-off)
        break;
      }
      const double kappa = Curvature(t, with_ties);
      double next = kappa > 0.0 ? t - phi / kappa : std::numeric_limits<double>::quiet_NaN();
      // Stop at the first thrust limit crossed: V' may jump there.
      if (std::isfinite(next)) {
        if (next > t) {
          for (Eigen::Index k = 0; k < nk; ++k)
            if (kinks_[k] > t && kinks_[k] < next) {
              next = kinks_[k];
              break;
            }
        } else {
          for (Eigen::Index k = nk; k-- > 0;)
            if (kinks_[k] < t && kinks_[k] > next) {
              next = kinks_[k];
              break;
            }
        }
      }
      if (!(next > lo_t && next < hi_t)) next = 0.5 * (lo_t + hi_t);
      t = next;
    }
    if (!done) sol_.converged = false;
  }

  void SetPeakBounds(double t) {
    for (Eigen::Index i = 0; i < lo_.size(); ++i) {
      blo_[i] = std::max(lo_[i], -t);
      bhi_[i] = std::min(hi_[i], t);
    }
  }

  // Sums the multipliers of the +-t bounds: strictly tighter than the thrust
  // limit (m_strict_) and tied with it (m_tie_).
  void Classify(double t) {
    const Eigen::VectorXd& grad = box_.gradient();
    m_strict_ = m_tie_ = 0.0;
    for (Eigen::Index i = 0; i < lo_.size(); ++i) {
      if (status_[i] > 0) {
        const double m = std::max(-grad[i], 0.0);
        if (t < hi_[i]) m_strict_ += m;
        else if (t == hi_[i]) m_tie_ += m;
      } else if (status_[i] < 0) {
        const double m = std::max(grad[i], 0.0);
        if (-t > lo_[i]) m_strict_ += m;
        else if (-t == lo_[i]) m_tie_ += m;
      }
    }
  }

  // d/dt (V'(t)) on the current active set: s_A'(H_AA - H_AF H_FF^-1 H_FA)s_A,
  // A the variables that follow +-t (with the tied ones when moving down).
  double Curvature(double t, bool with_ties) {
    const Eigen::MatrixXd& H = box_.hessian();
    const Eigen::Index n = H.rows();
    // d = df/dt: +-1 on A, 0 on held-at-limit variables, -H_FF^-1 H_FA s_A on F.
    Eigen::VectorXd& d = d_;
    d.setZero(n);
    bool any = false;
    for (Eigen::Index i = 0; i < n; ++i) {
      if (status_[i] > 0 && (t < hi_[i] || (with_ties && t == hi_[i]))) d[i] = 1.0, any = true;
      if (status_[i] < 0 && (-t > lo_[i] || (with_ties && -t == lo_[i]))) d[i] = -1.0, any = true;
    }
    if (!any) return 0.0;
    Eigen::Index m = 0;
    for (Eigen::Index i = 0; i < n; ++i)
      if (status_[i] == 0) free_idx_[m++] = i;
    if (m > 0) {
      Eigen::MatrixXd& Hff = hff_;
      Hff.resize(m, m);
      Eigen::VectorXd& r = rff_;
      r.resize(m);
      for (Eigen::Index a = 0; a < m; ++a) {
        double v = 0.0;
        for (Eigen::Index j = 0; j < n; ++j) v -= H(free_idx_[a], j) * d[j];
        r[a] = v;
        for (Eigen::Index b = 0; b < m; ++b) Hff(a, b) = H(free_idx_[a], free_idx_[b]);
      }
      llt_.compute(Hff);
      llt_.solveInPlace(r);
      for (Eigen::Index a = 0; a < m; ++a) d[free_idx_[a]] = r[a];
    }
    double kappa = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) kappa += d[i] * H(i, j) * d[j];
    return kappa;
  }

  void Finish(const Eigen::VectorXd& tau, double t, double fbar) {
    const Eigen::Index n = lo_.size();
    QpSolution& s = sol_;
    s.f = x_;
    s.s.noalias() = T_ * x_;
    s.s -= tau;
    s.fbar = beta_ > 0.0 ? fbar : x_.cwiseAbs().maxCoeff();
    const Eigen::VectorXd& grad = box_.gradient();
    // Share of a tied bound's multiplier that belongs to the peak constraint.
    double theta = 0.0;
    if (beta_ > 0.0 && std::isfinite(t)) {
      Classify(t);
      theta = m_tie_ > 0.0 ? std::min(std::max((beta_ - m_strict_) / m_tie_, 0.0), 1.0) : 0.0;
    }
    for (Eigen::Index i = 0; i < n; ++i) {
      s.lambda_lo[i] = s.lambda_hi[i] = s.mu_lo[i] = s.mu_hi[i] = 0.0;
      s.flag[i] = 0;
      if (status_[i] > 0) {
        const double m = std::max(-grad[i], 0.0);
        if (t < hi_[i]) s.mu_hi[i] = m;
        else if (t == hi_[i]) s.mu_hi[i] = theta * m, s.lambda_hi[i] = (1.0 - theta) * m;
        else s.lambda_hi[i] = m;
        if (x_[i] == hi_[i] && hi_[i] > 0.0) s.flag[i] = 1;
      } else if (status_[i] < 0) {
        const double m = std::max(grad[i], 0.0);
        if (-t > lo_[i]) s.mu_lo[i] = m;
        else if (-t == lo_[i]) s.mu_lo[i] = theta * m, s.lambda_lo[i] = (1.0 - theta) * m;
        else s.lambda_lo[i] = m;
        if (x_[i] == lo_[i] && lo_[i] < 0.0) s.flag[i] = -1;
      }
    }
    s.cost = x_.dot(w_.asDiagonal() * x_) + s.s.dot(q_.asDiagonal() * s.s) + beta_ * s.fbar;
  }

  // All thrusters off: multipliers from the optimality condition at 0; the
  // part of beta the gradient does not need goes to both peak bounds of the
  // first thruster (they are both active at fbar = 0).
  void FinishAtZero(const Eigen::VectorXd& tau) {
    const Eigen::Index n = lo_.size();
    QpSolution& s = sol_;
    x_.setZero();
    s.f.setZero();
    s.s = -tau;
    s.fbar = 0.0;
    double used = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      s.lambda_lo[i] = s.lambda_hi[i] = s.mu_lo[i] = s.mu_hi[i] = 0.0;
      s.flag[i] = 0;
      const double gi = g_[i];  // gradient at f = 0
      const bool down = lo_[i] < 0.0, up = hi_[i] > 0.0;
      // Stationarity: g_i - lambda_lo + lambda_hi - mu_lo + mu_hi = 0.
      if (gi < 0.0) {
        if (up) s.mu_hi[i] = -gi, used += -gi;
        else s.lambda_hi[i] = -gi;
      } else if (gi > 0.0) {
        if (down) s.mu_lo[i] = gi, used += gi;
        else s.lambda_lo[i] = gi;
      }
      status_[i] = 0;
    }
    const double rest = 0.5 * std::max(beta_ - used, 0.0);
    s.mu_lo[0] += rest;
    s.mu_hi[0] += rest;
    s.cost = tau.dot(q_.asDiagonal() * tau);
    t_prev_ = -1.0;
  }

  Eigen::MatrixXd T_;
  Eigen::VectorXd w_, q_;
  double beta_ = 0.0;
  Eigen::VectorXd lo_, hi_;
  BoxQp box_;
  Eigen::MatrixXd TtQ2_;  // -2 T'Q
  Eigen::VectorXd g_, blo_, bhi_, x_, kinks_, d_, rff_;
  Eigen::MatrixXd hff_;
  // Factorised once here (of the empty matrix) so that its ComputationInfo is
  // set: a default-constructed Eigen::LLT leaves it uninitialised, and the
  // implicit copy and move of a default QpAllocator (qp_allocation.cc
  // assigns a configured one over its member) would read it: undefined
  // behaviour UBSan reports as "load of value 4095 ... ComputationInfo".
  Eigen::LLT<Eigen::MatrixXd> llt_{Eigen::MatrixXd()};
  Eigen::Matrix<Eigen::Index, Eigen::Dynamic, 1> free_idx_;
  Eigen::VectorXi status_;
  double t_prev_ = -1.0;
  Eigen::VectorXd last_tau_;  // the tau x_ and status_ solve (beta = 0), when repeat_
  bool repeat_ = false;
  // sol_ (and the gradient) are the repeat's for last_tau_: a further call
  // with it returns them as they are. Not running state (State clears it).
  bool sol_current_ = false;
  double m_strict_ = 0.0, m_tie_ = 0.0;
  QpSolution sol_;
};

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_QP_ALLOCATOR_H_
