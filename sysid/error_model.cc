#include "sysid/error_model.h"

#include <algorithm>
#include <cmath>

#include <gsl/gsl_cdf.h>

namespace fathom::sysid {

std::vector<Whiteness> LjungBox(const std::vector<Eigen::VectorXd>& residuals, int channels, int lags) {
  std::vector<Whiteness> out(channels);
  for (int c = 0; c < channels; ++c) {
    double sum = 0.0;
    size_t n = 0;
    for (const Eigen::VectorXd& r : residuals)
      for (Eigen::Index j = c; j < r.size(); j += channels) sum += r[j], ++n;
    if (n < 3) continue;
    const double mean = sum / static_cast<double>(n);
    double c0 = 0.0;
    for (const Eigen::VectorXd& r : residuals)
      for (Eigen::Index j = c; j < r.size(); j += channels) c0 += (r[j] - mean) * (r[j] - mean);
    Whiteness& w = out[c];
    w.lags = static_cast<int>(std::min<size_t>(lags, n / 10));
    if (!(c0 > 0.0) || w.lags < 1) continue;
    const double nd = static_cast<double>(n);
    for (int l = 1; l <= w.lags; ++l) {
      double cl = 0.0;
      for (const Eigen::VectorXd& r : residuals)
        for (Eigen::Index j = c + static_cast<Eigen::Index>(l) * channels; j < r.size(); j += channels)
          cl += (r[j] - mean) * (r[j - static_cast<Eigen::Index>(l) * channels] - mean);
      const double rho = cl / c0;
      if (l == 1) w.rho1 = rho;
      w.q += rho * rho / (nd - l);
    }
    w.q *= nd * (nd + 2.0);
    w.p = gsl_cdf_chisq_Q(w.q, w.lags);
    w.white = w.p >= 0.01;
  }
  return out;
}

namespace {

// Inverse of a symmetric positive semi-definite H after Jacobi scaling; false
// when it is numerically singular.
bool InverseSpd(const Eigen::MatrixXd& H, Eigen::MatrixXd* inv) {
  const Eigen::Index n = H.rows();
  Eigen::VectorXd d(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(H(i, i) > 0.0) || !std::isfinite(H(i, i))) return false;
    d[i] = 1.0 / std::sqrt(H(i, i));
  }
  const Eigen::MatrixXd Hs = d.asDiagonal() * H * d.asDiagonal();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
  if (es.info() != Eigen::Success) return false;
  const Eigen::VectorXd ev = es.eigenvalues();
  if (!(ev.minCoeff() > 1e-12 * ev.maxCoeff())) return false;
  *inv = d.asDiagonal() * (es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose()) *
         d.asDiagonal();
  return inv->allFinite();
}

}  // namespace

namespace {

// Window w's theta columns `cols` with its state projected out,
// (I - B (B'B)^+ B') A.
Eigen::MatrixXd ProjectState(const WindowJacobian& w, const std::vector<Eigen::Index>& cols) {
  const Eigen::Index n = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd A(w.A.rows(), n);
  for (Eigen::Index k = 0; k < n; ++k) A.col(k) = w.A.col(cols[k]);
  if (w.B.cols() > 0) {
    const Eigen::MatrixXd BtB = w.B.transpose() * w.B;
    const Eigen::MatrixXd BtA = w.B.transpose() * A;
    A -= w.B * BtB.completeOrthogonalDecomposition().solve(BtA);
  }
  return A;
}

}  // namespace

double LinearisedMinimumCost(const std::vector<WindowJacobian>& windows, const std::vector<bool>& active) {
  std::vector<Eigen::Index> cols;
  for (size_t i = 0; i < active.size(); ++i)
    if (active[i]) cols.push_back(static_cast<Eigen::Index>(i));
  const Eigen::Index n = static_cast<Eigen::Index>(cols.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  double ss = 0.0;
  for (const WindowJacobian& w : windows) {
    // The window state's own least-squares step first: P r.
    Eigen::VectorXd r = w.r;
    if (w.B.cols() > 0) {
      const Eigen::MatrixXd BtB = w.B.transpose() * w.B;
      r -= w.B * BtB.completeOrthogonalDecomposition().solve(Eigen::VectorXd(w.B.transpose() * w.r));
    }
    ss += r.squaredNorm();
    if (n == 0) continue;
    const Eigen::MatrixXd A = ProjectState(w, cols);
    H.noalias() += A.transpose() * A;
    g.noalias() += A.transpose() * r;
  }
  if (!std::isfinite(ss) || !H.allFinite() || !g.allFinite()) return INFINITY;
  double drop = 0.0;
  if (n > 0) {
    const Eigen::VectorXd step = H.completeOrthogonalDecomposition().solve(g);
    if (step.allFinite()) drop = g.dot(step);
  }
  return 0.5 * std::max(0.0, ss - drop);
}

ThetaCovariance EstimateCovariance(const std::vector<WindowJacobian>& windows, const std::vector<bool>& active,
                                   bool residuals_white) {
  ThetaCovariance out;
  const Eigen::Index n_all = static_cast<Eigen::Index>(active.size());
  std::vector<Eigen::Index> cols;
  for (Eigen::Index i = 0; i < n_all; ++i)
    if (active[i]) cols.push_back(i);
  const Eigen::Index n = static_cast<Eigen::Index>(cols.size());
  out.classic = out.robust = out.used = Eigen::MatrixXd::Constant(n_all, n_all, NAN);
  out.inflation = Eigen::VectorXd::Constant(n_all, NAN);
  out.numerical = Eigen::VectorXd::Constant(n_all, NAN);
  if (n == 0 || windows.empty()) return out;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  std::vector<Eigen::VectorXd> g;
  std::vector<Eigen::MatrixXd> Hw;
  Eigen::VectorXd gn = Eigen::VectorXd::Zero(n);  // sum_w At_w' delta_w
  bool have_numerical = true;
  double ss = 0.0;
  double rows = 0.0, states = 0.0;
  for (const WindowJacobian& w : windows) {
    const Eigen::MatrixXd A = ProjectState(w, cols);
    Hw.push_back(A.transpose() * A);
    H.noalias() += Hw.back();
    g.push_back(A.transpose() * w.r);
    if (w.numerical.size() == w.r.size()) gn.noalias() += A.transpose() * w.numerical;
    else have_numerical = false;
    ss += w.r.squaredNorm();
    rows += static_cast<double>(w.r.size());
    states += static_cast<double>(w.B.cols());
  }
  Eigen::MatrixXd Hinv;
  if (!InverseSpd(H, &Hinv)) return out;
  const double dof = rows - static_cast<double>(n) - states;
  out.s2 = dof > 0 ? ss / dof : 0.0;
  const Eigen::MatrixXd classic = out.s2 * Hinv;
  // Leave-one-window-out shifts d_w = (H - H_w)^-1 g_w (the one-step
  // jackknife, CR3): with a few dozen windows the plain sandwich H^-1 S H^-1
  // is biased low; the jackknife corrects for each window's own leverage.
  std::vector<Eigen::VectorXd> d(g.size());
  for (size_t w = 0; w < g.size(); ++w) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(H - Hw[w]);
    d[w] = ldlt.info() == Eigen::Success ? Eigen::VectorXd(ldlt.solve(g[w])) : Eigen::VectorXd(Hinv * g[w]);
    if (!d[w].allFinite()) d[w] = Hinv * g[w];
  }
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);
  for (size_t w = 0; w < d.size(); ++w) {
    S.noalias() += d[w] * d[w].transpose();
    if (w > 0 && windows[w].follows_previous)
      S.noalias() += 0.5 * (d[w] * d[w - 1].transpose() + d[w - 1] * d[w].transpose());
  }
  const double G = static_cast<double>(g.size());
  out.clusters = static_cast<int>(g.size());
  const Eigen::MatrixXd robust = (G > 1 ? (G - 1) / G : 1.0) * S;
  // Never narrower than either per parameter: the classic covariance is
  // right for white residuals, and the jackknife sandwich guards against
  // correlation the Ljung-Box test misses (in one parameter's direction, or
  // between channels); with white residuals the two agree up to the
  // sandwich's scatter. Correlated residuals: the sandwich's correlations and
  // t(G-1) intervals.
  // The step error of the estimate (Richardson, RK4: 16/15 of the half-step shift).
  Eigen::VectorXd b = Eigen::VectorXd::Zero(n);
  if (have_numerical) b = (16.0 / 15.0) * (Hinv * gn).cwiseAbs();
  if (!b.allFinite()) b.setZero();
  Eigen::MatrixXd used = classic;
  {
    Eigen::VectorXd sd(n);
    for (Eigen::Index i = 0; i < n; ++i) sd[i] = std::sqrt(std::max(robust(i, i), classic(i, i)) + b[i] * b[i]);
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j) {
        const double rij = robust(i, j) / std::sqrt(robust(i, i) * robust(j, j));
        used(i, j) = (std::isfinite(rij) ? rij : (i == j ? 1.0 : 0.0)) * sd[i] * sd[j];
      }
    if (!residuals_white) {
      out.widened = true;
      out.quantile = G > 1 ? gsl_cdf_tdist_Pinv(0.975, G - 1) : 1.96;
    } else {
      for (Eigen::Index i = 0; i < n; ++i)
        for (Eigen::Index j = 0; j < n; ++j)
          used(i, j) = classic(i, j) / std::sqrt(classic(i, i) * classic(j, j)) * sd[i] * sd[j];
    }
  }
  for (Eigen::Index a = 0; a < n; ++a) {
    out.inflation[cols[a]] = std::sqrt(robust(a, a) / classic(a, a));
    if (have_numerical) out.numerical[cols[a]] = b[a];
    for (Eigen::Index b = 0; b < n; ++b) {
      out.classic(cols[a], cols[b]) = classic(a, b);
      out.robust(cols[a], cols[b]) = robust(a, b);
      out.used(cols[a], cols[b]) = used(a, b);
    }
  }
  out.ok = used.allFinite();
  return out;
}

}  // namespace fathom::sysid
