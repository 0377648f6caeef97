#include "sysid/output_error.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include <ceres/ceres.h>

#include "sysid/dynamics.h"
#include "sysid/equation_error.h"
#include "sysid/error_model.h"

namespace fathom::sysid {

std::vector<Window> MakeWindows(const LogData& log, size_t from, size_t to, double seconds) {
  std::vector<Window> out;
  for (size_t s = 0; s < log.segment_begin.size(); ++s) {
    const size_t b = std::max(from, log.segment_begin[s]);
    const size_t e = std::min(to, s + 1 < log.segment_begin.size() ? log.segment_begin[s + 1] : log.t.size());
    if (e < b + 3) continue;
    const size_t first = out.size();
    size_t k = b;
    while (k < e) {
      size_t j = k + 1;
      while (j < e && log.t[j] - log.t[k] < seconds) ++j;
      if (j < e) ++j;  // include the sample at t_k + seconds
      if (j >= e) j = e;
      out.push_back({k, j});
      k = j;
    }
    // A short remainder joins the previous window of this segment.
    if (out.size() - first >= 2) {
      const Window& last = out.back();
      if (log.t[last.end - 1] - log.t[last.begin] < 0.5 * seconds) {
        out[out.size() - 2].end = last.end;
        out.pop_back();
      }
    }
    if (out.back().end < out.back().begin + 3) out.pop_back();
  }
  return out;
}

namespace {

// From sample k to k + 1 in the sub-steps of the input table, the wrench as
// reconstructed there; the current's rotation linear between the samples.
template <typename T>
void IntegrateSample(const FitProblem& p, const T* theta, const MassSolver<T>& mass, size_t k, T* x) {
  for (int i = 0; i < 8; ++i)
    if (!p.modelled[i]) x[i] = T(p.Held(k, i));
  const double dt = p.log->t[k + 1] - p.log->t[k];
  const InputTable& in = *p.input;
  const int n = in.Substeps(k);
  const double h = dt / n;
  const bool current = !p.current_rotation.empty();
  double rot[3][9];
  for (int s = 0; s < n; ++s) {
    if (current)
      for (int j = 0; j < 3; ++j) {
        const double f = (s + 0.5 * j) / n;
        for (int e = 0; e < 9; ++e)
          rot[j][e] = (1.0 - f) * p.current_rotation[k][e] + f * p.current_rotation[k + 1][e];
      }
    Rk4Step<T>(p.spec.structure, p.prior->rb, theta, in.At(k, 2 * s), in.At(k, 2 * s + 1), in.At(k, 2 * s + 2),
               p.modelled.data(), h, x, current ? rot[0] : nullptr, current ? rot[1] : nullptr,
               current ? rot[2] : nullptr, &mass);
  }
}

// Robust loss per residual, inside the residual: e -> sign(e) sqrt(rho(e^2)),
// so that the squared residual is rho(e^2). A ceres::LossFunction would act on
// the squared norm of the whole window instead (hundreds of residuals).
struct RobustLoss {
  enum Kind { kNone, kHuber, kCauchy } kind = kNone;
  double scale = 3.0;
  bool active = false;  // switched off to evaluate plain residuals

  template <typename T>
  T Apply(const T& e) const {
    using std::log;
    using std::sqrt;
    if (!active || kind == kNone) return e;
    const T a = e < T(0) ? T(-e) : e;
    const T sign = e < T(0) ? T(-1) : T(1);
    if (kind == kHuber) return a <= T(scale) ? e : T(sign * sqrt(T(2.0 * scale) * a - T(scale * scale)));
    return T(sign * T(scale) * sqrt(log(T(1) + (a * a) / T(scale * scale))));
  }
};

struct WindowResidual {
  const FitProblem* p;
  const Theta* base;
  Window w;
  const RobustLoss* loss;

  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    T theta[kNumTheta];
    p->Expand(params[0], *base, theta);
    T x[8];
    for (int i = 0, j = 0; i < 8; ++i) x[i] = p->modelled[i] ? params[1][j++] : T(p->Held(w.begin, i));
    const MassSolver<T> mass(p->spec.structure, p->prior->rb, theta);
    int r = 0;
    for (size_t k = w.begin; k < w.end; ++k) {
      if (k > w.begin) IntegrateSample<T>(*p, theta, mass, k - 1, x);
      for (int c : p->channels) residual[r++] = loss->Apply(T((x[c] - T(p->log->x[k][c])) / p->sigma[c]));
    }
    return true;
  }
};

// The same window with theta fixed (doubles): jets only as wide as the state.
struct WindowStateResidual {
  const FitProblem* p;
  const Theta* theta;
  Window w;

  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    T theta_t[kNumTheta];
    for (int i = 0; i < kNumTheta; ++i) theta_t[i] = T((*theta)[i]);
    T x[8];
    for (int i = 0, j = 0; i < 8; ++i) x[i] = p->modelled[i] ? params[0][j++] : T(p->Held(w.begin, i));
    const MassSolver<T> mass(p->spec.structure, p->prior->rb, theta_t);
    int r = 0;
    for (size_t k = w.begin; k < w.end; ++k) {
      if (k > w.begin) IntegrateSample<T>(*p, theta_t, mass, k - 1, x);
      for (int c : p->channels) residual[r++] = (x[c] - T(p->log->x[k][c])) / p->sigma[c];
    }
    return true;
  }
};

// Jets as wide as the window's parameters (free theta + its state): one pass.
template <int kStride>
ceres::CostFunction* MakeWindowCost(WindowResidual* f, int n_theta, int n_state, int n_residuals) {
  auto* cost = new ceres::DynamicAutoDiffCostFunction<WindowResidual, kStride>(f);
  cost->AddParameterBlock(n_theta);
  cost->AddParameterBlock(n_state);
  cost->SetNumResiduals(n_residuals);
  return cost;
}
ceres::CostFunction* WindowCost(WindowResidual* f, int n_theta, int n_state, int n_residuals) {
  const int n = n_theta + n_state;
  if (n <= 4) return MakeWindowCost<4>(f, n_theta, n_state, n_residuals);
  if (n <= 8) return MakeWindowCost<8>(f, n_theta, n_state, n_residuals);
  if (n <= 12) return MakeWindowCost<12>(f, n_theta, n_state, n_residuals);
  if (n <= 16) return MakeWindowCost<16>(f, n_theta, n_state, n_residuals);
  if (n <= 20) return MakeWindowCost<20>(f, n_theta, n_state, n_residuals);
  if (n <= 26) return MakeWindowCost<26>(f, n_theta, n_state, n_residuals);  // fossen6: 18 + 8
  return MakeWindowCost<32>(f, n_theta, n_state, n_residuals);
}

class Progress : public ceres::IterationCallback {
 public:
  Progress(const OutputErrorOptions& o, int pass, int offset) : o_(o), pass_(pass), offset_(offset) {}
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& s) override {
    if (o_.progress) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "output error, pass %d: iteration %d, cost %.6g, |step| %.3g", pass_,
                    offset_ + s.iteration, s.cost, s.step_norm);
      o_.progress(buf);
    }
    return ceres::SOLVER_CONTINUE;
  }

 private:
  const OutputErrorOptions& o_;
  int pass_, offset_;
};

}  // namespace

void SimulateWindow(const FitProblem& p, const Theta& theta, const Window& w, const std::array<double, 8>& x0,
                    std::vector<std::array<double, 8>>* out) {
  out->assign(w.end - w.begin, {});
  double x[8];
  for (int i = 0; i < 8; ++i) x[i] = p.modelled[i] ? x0[i] : p.Held(w.begin, i);
  const MassSolver<double> mass(p.spec.structure, p.prior->rb, theta.data());
  for (size_t k = w.begin; k < w.end; ++k) {
    if (k > w.begin) IntegrateSample<double>(p, theta.data(), mass, k - 1, x);
    for (int i = 0; i < 8; ++i) (*out)[k - w.begin][i] = x[i];
  }
}

std::vector<std::array<double, 8>> FitWindowStates(const FitProblem& p, const Theta& theta,
                                                   const std::vector<Window>& windows) {
  std::vector<std::array<double, 8>> x0(windows.size());
  int n_state = 0;
  for (bool m : p.modelled) n_state += m;
  std::vector<double> states(windows.size() * std::max(n_state, 1));
  for (size_t w = 0; w < windows.size(); ++w) {
    x0[w] = p.log->x[windows[w].begin];
    for (int i = 0, j = 0; i < 8; ++i)
      if (p.modelled[i]) states[w * n_state + j++] = x0[w][i];
  }
  if (n_state == 0) return x0;
  // One small problem per window (the windows do not share unknowns).
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_QR;
  so.max_num_iterations = 4;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  for (size_t w = 0; w < windows.size(); ++w) {
    ceres::Problem problem;
    auto* cost = new ceres::DynamicAutoDiffCostFunction<WindowStateResidual, 8>(
        new WindowStateResidual{&p, &theta, windows[w]});
    cost->AddParameterBlock(n_state);
    cost->SetNumResiduals(static_cast<int>((windows[w].end - windows[w].begin) * p.channels.size()));
    problem.AddResidualBlock(cost, nullptr, states.data() + w * n_state);
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
  }
  for (size_t w = 0; w < windows.size(); ++w)
    for (int i = 0, j = 0; i < 8; ++i)
      if (p.modelled[i]) {
        const double v = states[w * n_state + j++];
        if (std::isfinite(v)) x0[w][i] = v;
      }
  return x0;
}

double NoiseSigma(const LogData& log, int entry, size_t to) {
  std::vector<double> d;
  for (size_t s = 0; s < log.segment_begin.size(); ++s) {
    const size_t b = log.segment_begin[s];
    const size_t e = std::min(to, s + 1 < log.segment_begin.size() ? log.segment_begin[s + 1] : log.t.size());
    for (size_t k = b + 1; k + 1 < e; ++k)
      d.push_back(log.x[k + 1][entry] - 2.0 * log.x[k][entry] + log.x[k - 1][entry]);
  }
  if (d.empty()) return 0.0;
  auto median = [](std::vector<double> v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  const double m = median(d);
  for (double& x : d) x = std::fabs(x - m);
  return 1.4826 * median(d) / std::sqrt(6.0);
}

OutputErrorResult OutputErrorFit(FitProblem* p, const Theta& start, const OutputErrorOptions& options,
                                 const std::vector<const InputTable*>& candidates) {
  const LogData& L = *p->log;
  OutputErrorResult result;
  if (candidates.empty()) throw std::invalid_argument("OutputErrorFit: no input reconstruction");
  const std::vector<Window> windows = MakeWindows(L, 0, p->fit_end, options.window);
  result.windows = static_cast<int>(windows.size());
  int n_state = 0;
  for (bool m : p->modelled) n_state += m;

  // One buffer for theta and every window state, in this order (one
  // allocation: the solver's results do not depend on where blocks live).
  std::vector<double> buffer(p->free.size() + windows.size() * n_state);
  struct Block {
    double* ptr;
    size_t n;
    double* data() const { return ptr; }
    size_t size() const { return n; }
    bool empty() const { return n == 0; }
    double& operator[](size_t i) const { return ptr[i]; }
  };
  const Block th{buffer.data(), p->free.size()};
  std::vector<Block> x0;
  for (size_t w = 0; w < windows.size(); ++w) x0.push_back({buffer.data() + th.n + w * n_state, size_t(n_state)});
  for (size_t k = 0; k < p->free.size(); ++k) th[k] = start[p->free[k]];
  for (size_t w = 0; w < windows.size(); ++w)
    for (int i = 0, j = 0; i < 8; ++i)
      if (p->modelled[i]) x0[w][j++] = L.x[windows[w].begin][i];

  // Initial noise levels, floored so that noise-free logs stay well scaled.
  for (int c : p->channels) {
    double peak = 0.0;
    for (size_t k = 0; k < p->fit_end; ++k) peak = std::max(peak, std::fabs(L.x[k][c]));
    p->sigma[c] = std::max(p->noise[c], 1e-9 + 1e-7 * peak);
  }

  RobustLoss loss;
  loss.kind = options.loss == "huber" ? RobustLoss::kHuber : options.loss == "cauchy" ? RobustLoss::kCauchy : RobustLoss::kNone;
  loss.scale = options.loss_scale;
  std::vector<ceres::ResidualBlockId> ids;
  auto build = [&](ceres::Problem* problem, bool robust, const std::vector<size_t>* subset = nullptr) {
    loss.active = robust;
    ids.clear();
    std::vector<size_t> all(windows.size());
    for (size_t w = 0; w < all.size(); ++w) all[w] = w;
    for (size_t w : subset ? *subset : all) {
      ceres::CostFunction* cost =
          WindowCost(new WindowResidual{p, &start, windows[w], &loss}, static_cast<int>(th.size()), n_state,
                     static_cast<int>((windows[w].end - windows[w].begin) * p->channels.size()));
      ids.push_back(problem->AddResidualBlock(cost, nullptr, th.data(), x0[w].data()));
    }
    for (size_t k = 0; k < p->free.size(); ++k) {
      double lo, hi;
      ParameterBounds(*p->prior, p->free[k], &lo, &hi);
      // The start must be feasible: equation error respects the same bounds.
      th[k] = std::clamp(th[k], lo, hi);
      if (std::isfinite(lo)) problem->SetParameterLowerBound(th.data(), static_cast<int>(k), lo);
      if (std::isfinite(hi)) problem->SetParameterUpperBound(th.data(), static_cast<int>(k), hi);
    }
  };
  // Per-channel RMS of the plain residuals (physical units) and the sum of
  // squares of the residuals as the solver sees them (robust when active).
  auto rms = [&](ceres::Problem* problem, double* sum_sq) {
    ceres::Problem::EvaluateOptions eo;
    eo.num_threads = options.threads;
    std::vector<double> r;
    problem->Evaluate(eo, nullptr, &r, nullptr, nullptr);
    *sum_sq = 0.0;
    for (double v : r) *sum_sq += v * v;
    const bool was = loss.active;
    loss.active = false;
    problem->Evaluate(eo, nullptr, &r, nullptr, nullptr);
    loss.active = was;
    std::array<double, 8> ss{};
    std::array<size_t, 8> n{};
    const size_t nc = p->channels.size();
    for (size_t i = 0; i < r.size(); ++i) {
      const int c = p->channels[i % nc];
      const double v = r[i] * p->sigma[c];
      ss[c] += v * v;
      ++n[c];
    }
    std::array<double, 8> out{};
    for (int c : p->channels) out[c] = n[c] ? std::sqrt(ss[c] / n[c]) : 0.0;
    result.residuals = r.size();
    return out;
  };

  // The residuals and Jacobian [A_w B_w] of the windows `list` of a problem
  // built from them (build(): blocks in `ids`, in the order of `list`), for
  // sysid/error_model.h.
  const int nt = static_cast<int>(th.size());
  const int nc = static_cast<int>(p->channels.size());
  // Empty when the evaluation fails (a diverged simulation).
  auto jacobians = [&](ceres::Problem* problem, const std::vector<size_t>& list) {
    ceres::Problem::EvaluateOptions eo;
    eo.num_threads = options.threads;
    eo.residual_blocks = ids;
    eo.parameter_blocks = {th.data()};
    for (size_t w : list) eo.parameter_blocks.push_back(x0[w].data());
    std::vector<double> r;
    ceres::CRSMatrix J;
    std::vector<WindowJacobian> wj;
    if (!problem->Evaluate(eo, nullptr, &r, nullptr, &J) || J.rows.size() != r.size() + 1) return wj;
    for (double v : r)
      if (!std::isfinite(v)) return wj;
    wj.resize(list.size());
    int row = 0;
    for (size_t l = 0; l < list.size(); ++l) {
      const size_t w = list[l];
      const int m = static_cast<int>((windows[w].end - windows[w].begin) * nc);
      WindowJacobian& b = wj[l];
      b.r = Eigen::Map<const Eigen::VectorXd>(r.data() + row, m);
      b.A = Eigen::MatrixXd::Zero(m, nt);
      b.B = Eigen::MatrixXd::Zero(m, n_state);
      b.follows_previous = l > 0 && list[l - 1] + 1 == w && windows[w - 1].end == windows[w].begin;
      const int c0 = nt + static_cast<int>(l) * n_state;
      for (int i = 0; i < m; ++i)
        for (int e = J.rows[row + i]; e < J.rows[row + i + 1]; ++e) {
          const int col = J.cols[e];
          if (col < nt) b.A(i, col) = J.values[e];
          else if (col >= c0 && col < c0 + n_state) b.B(i, col - c0) = J.values[e];
        }
      row += m;
    }
    return wj;
  };

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-8;  // |d cost| / cost: a step of 0.015 standard errors with 2e4 residuals
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-9;
  so.num_threads = options.threads;
  so.logging_type = ceres::SILENT;
  so.update_state_every_iteration = false;
  // No projected line search after each trust-region step: with bounds Ceres
  // runs one by default, and its gradient costs a second Jacobian (the whole
  // jet simulation) per iteration. The step is still projected onto the
  // bounds (ParameterBlock::Plus), and near the optimum the trust-region step
  // is accepted as it is: the same minimum for half the Jacobians.
  so.max_num_line_search_step_size_iterations = 0;

  // Pass 1: least squares with the data's noise estimate, with the first
  // candidate reconstruction.
  ceres::Solver::Summary summary;
  auto solve = [&](bool robust, int pass, int max_iterations, const std::vector<size_t>* subset = nullptr) {
    ceres::Problem problem;
    build(&problem, robust, subset);
    Progress cb(options, pass, result.iterations);
    so.callbacks = {&cb};
    so.max_num_iterations = max_iterations;
    ceres::Solve(so, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    return summary.final_cost;
  };
  p->input = candidates[0];
  result.candidate_cost.assign(candidates.size(), NAN);
  const double cost0 = solve(false, 1, options.max_iterations);
  if (candidates.size() == 1) result.candidate_cost[0] = cost0;
  // The reconstruction that explains the data best: from pass 1's estimate,
  // each candidate's minimum of the problem linearised there (one Jacobian
  // each, sysid/error_model.h LinearisedMinimumCost; the problem is nearly
  // quadratic there, and a few solver iterations reach the same cost to 1e-6
  // for three times the Jacobians). Parameters at a bound stay there.
  size_t best = 0;
  if (candidates.size() > 1) {
    // Compared on every third window (at least three), each candidate
    // from the same start: what differs between them is the same everywhere.
    std::vector<size_t> subset;
    for (size_t w = 0; w < windows.size(); w += windows.size() >= 9 ? 3 : 1) subset.push_back(w);
    std::vector<bool> inside(th.size(), true);
    for (size_t k = 0; k < th.size(); ++k) {
      double lo, hi;
      ParameterBounds(*p->prior, p->free[k], &lo, &hi);
      for (double b : {lo, hi})
        if (std::isfinite(b) && std::fabs(th[k] - b) <= 1e-9 * std::max(1.0, std::fabs(b))) inside[k] = false;
    }
    for (size_t c = 0; c < candidates.size(); ++c) {
      p->input = candidates[c];
      ceres::Problem problem;
      build(&problem, false, &subset);
      const std::vector<WindowJacobian> wj = jacobians(&problem, subset);
      result.candidate_cost[c] = wj.empty() ? INFINITY : LinearisedMinimumCost(wj, inside);
      if (result.candidate_cost[c] < result.candidate_cost[best]) best = c;
    }
    p->input = candidates[best];
    if (best != 0) solve(false, 1, options.max_iterations);
  }
  result.reconstruction = static_cast<int>(best);
  {
    ceres::Problem problem;
    build(&problem, false);
    double ss;
    const std::array<double, 8> r = rms(&problem, &ss);
    for (int c : p->channels) p->sigma[c] = std::max(r[c], p->sigma[c] * 1e-3);
  }
  // Pass 2: residuals scaled by their own RMS, robust loss; covariance here.
  ceres::Problem problem;
  build(&problem, true);
  {
    Progress cb(options, 2, result.iterations);
    so.callbacks = {&cb};
    so.max_num_iterations = options.max_iterations;
    ceres::Solve(so, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
  }
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.failed = summary.termination_type == ceres::FAILURE || !std::isfinite(summary.final_cost);
  result.solver_report = summary.BriefReport();
  result.final_cost = summary.final_cost;
  double ss = 0.0;
  result.rms = rms(&problem, &ss);
  const double dof = static_cast<double>(result.residuals) - static_cast<double>(th.size() + windows.size() * n_state);
  result.residual_variance = dof > 0 ? ss / dof : 0.0;

  result.theta = start;
  for (size_t k = 0; k < p->free.size(); ++k) result.theta[p->free[k]] = th[k];
  result.pinned.assign(p->free.size(), false);
  for (size_t k = 0; k < p->free.size(); ++k) {
    double lo, hi;
    ParameterBounds(*p->prior, p->free[k], &lo, &hi);
    for (double b : {lo, hi})
      if (std::isfinite(b) && std::fabs(th[k] - b) <= 1e-9 * std::max(1.0, std::fabs(b))) result.pinned[k] = true;
  }

  // The error model: whiteness of the plain residuals, then the covariance
  // from the Jacobian of the solver's residuals (sysid/error_model.h).
  if (!th.empty() && !result.failed) {
    ceres::Problem::EvaluateOptions eo;
    eo.num_threads = options.threads;
    eo.residual_blocks = ids;
    eo.parameter_blocks = {th.data()};
    for (const Block& b : x0) eo.parameter_blocks.push_back(b.data());
    std::vector<double> r;
    loss.active = false;
    problem.Evaluate(eo, nullptr, &r, nullptr, nullptr);
    std::vector<Eigen::VectorXd> plain;
    size_t row = 0;
    for (const Window& w : windows) {
      const size_t m = (w.end - w.begin) * nc;
      plain.push_back(Eigen::Map<const Eigen::VectorXd>(r.data() + row, static_cast<Eigen::Index>(m)));
      row += m;
    }
    result.whiteness = LjungBox(plain, nc);
    bool white = true;
    for (const Whiteness& wh : result.whiteness) white &= wh.white;
    loss.active = true;
    std::vector<size_t> all(windows.size());
    for (size_t w = 0; w < all.size(); ++w) all[w] = w;
    std::vector<WindowJacobian> wj = jacobians(&problem, all);
    if (wj.empty()) {
      result.failed = true;  // the simulation does not evaluate at the estimate
      return result;
    }
    // The simulation's own step error: every window simulated again with
    // each RK4 step halved (same theta and window state); the output change,
    // scaled as the solver's residuals are (robust loss slope at the plain
    // residual), is delta_w of sysid/error_model.h.
    {
      const InputTable* coarse = p->input;
      const InputTable fine(L, coarse->reconstruction(), p->max_step, 2);
      std::vector<std::array<double, 8>> xa, xb;
      for (size_t w = 0; w < windows.size(); ++w) {
        std::array<double, 8> s0{};
        for (int i = 0, j = 0; i < 8; ++i)
          if (p->modelled[i]) s0[i] = x0[w][j++];
        p->input = coarse;
        SimulateWindow(*p, result.theta, windows[w], s0, &xa);
        p->input = &fine;
        SimulateWindow(*p, result.theta, windows[w], s0, &xb);
        Eigen::VectorXd& d = wj[w].numerical;
        d.resize(wj[w].r.size());
        for (size_t k = 0; k < xa.size(); ++k)
          for (int ci = 0; ci < nc; ++ci) {
            const int c = p->channels[ci];
            const Eigen::Index idx = static_cast<Eigen::Index>(k) * nc + ci;
            const ceres::Jet<double, 1> slope = loss.Apply(ceres::Jet<double, 1>(plain[w][idx], 0));
            d[idx] = slope.v[0] * (xb[k][c] - xa[k][c]) / p->sigma[c];
          }
      }
      p->input = coarse;
    }
    std::vector<bool> active(th.size());
    for (size_t k = 0; k < th.size(); ++k) active[k] = !result.pinned[k];
    result.cov = EstimateCovariance(wj, active, white);
    result.covariance_ok = result.cov.ok;
    result.covariance = result.cov.used;
  }
  return result;
}

}  // namespace fathom::sysid
