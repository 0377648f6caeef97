#include "sysid/output_error.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include <ceres/ceres.h>

#include "sysid/dynamics.h"
#include "sysid/equation_error.h"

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

// From sample k to k + 1: the wrench held (zero-order) or linear between the
// two samples (first-order hold), in sub-steps of at most max_step.
template <typename T>
void IntegrateSample(const FitProblem& p, const T* theta, size_t k, T* x) {
  const LogData& L = *p.log;
  for (int i = 0; i < 8; ++i)
    if (!p.modelled[i]) x[i] = T(p.Held(k, i));
  const double dt = L.t[k + 1] - L.t[k];
  const int n = std::max(1, static_cast<int>(std::ceil(dt / p.max_step - 1e-9)));
  const double h = dt / n;
  if (!p.linear_hold) {
    for (int s = 0; s < n; ++s)
      Rk4Step<T>(p.spec.structure, p.prior->rb, theta, L.tau[k].data(), L.tau[k].data(), p.modelled.data(), h, x);
    return;
  }
  double a[6], b[6];
  for (int s = 0; s < n; ++s) {
    const double fa = static_cast<double>(s) / n, fb = static_cast<double>(s + 1) / n;
    for (int i = 0; i < 6; ++i) {
      a[i] = L.tau[k][i] + fa * (L.tau[k + 1][i] - L.tau[k][i]);
      b[i] = L.tau[k][i] + fb * (L.tau[k + 1][i] - L.tau[k][i]);
    }
    Rk4Step<T>(p.spec.structure, p.prior->rb, theta, a, b, p.modelled.data(), h, x);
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
    int r = 0;
    for (size_t k = w.begin; k < w.end; ++k) {
      if (k > w.begin) IntegrateSample<T>(*p, theta, k - 1, x);
      for (int c : p->channels) residual[r++] = loss->Apply(T((x[c] - T(p->log->x[k][c])) / p->sigma[c]));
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
  if (n <= 12) return MakeWindowCost<12>(f, n_theta, n_state, n_residuals);
  if (n <= 16) return MakeWindowCost<16>(f, n_theta, n_state, n_residuals);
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
  for (size_t k = w.begin; k < w.end; ++k) {
    if (k > w.begin) IntegrateSample<double>(p, theta.data(), k - 1, x);
    for (int i = 0; i < 8; ++i) (*out)[k - w.begin][i] = x[i];
  }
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

OutputErrorResult OutputErrorFit(FitProblem* p, const Theta& start, const OutputErrorOptions& options) {
  const LogData& L = *p->log;
  OutputErrorResult result;
  const std::vector<Window> windows = MakeWindows(L, 0, p->fit_end, options.window);
  result.windows = static_cast<int>(windows.size());
  int n_state = 0;
  for (bool m : p->modelled) n_state += m;

  // One buffer for theta and every window state, in this order: Ceres'
  // covariance orders parameter blocks by address, so separate allocations
  // would change its rounding from one call to the next.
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
  auto build = [&](ceres::Problem* problem, bool robust) {
    loss.active = robust;
    for (size_t w = 0; w < windows.size(); ++w) {
      ceres::CostFunction* cost =
          WindowCost(new WindowResidual{p, &start, windows[w], &loss}, static_cast<int>(th.size()), n_state,
                     static_cast<int>((windows[w].end - windows[w].begin) * p->channels.size()));
      problem->AddResidualBlock(cost, nullptr, th.data(), x0[w].data());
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

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-14;
  so.parameter_tolerance = 1e-12;
  so.num_threads = options.threads;
  so.logging_type = ceres::SILENT;
  so.update_state_every_iteration = false;

  // Pass 1: least squares with the data's noise estimate.
  ceres::Solver::Summary summary;
  {
    ceres::Problem problem;
    build(&problem, false);
    Progress cb(options, 1, 0);
    so.callbacks = {&cb};
    ceres::Solve(so, &problem, &summary);
    result.iterations += static_cast<int>(summary.iterations.size()) - 1;
    double ss;
    const std::array<double, 8> r = rms(&problem, &ss);
    for (int c : p->channels) p->sigma[c] = std::max(r[c], p->sigma[c] * 1e-3);
  }
  // Pass 2: residuals scaled by their own RMS, robust loss; covariance here.
  ceres::Problem problem;
  build(&problem, true);
  Progress cb(options, 2, result.iterations);
  so.callbacks = {&cb};
  ceres::Solve(so, &problem, &summary);
  result.iterations += static_cast<int>(summary.iterations.size()) - 1;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.solver_report = summary.BriefReport();
  result.final_cost = summary.final_cost;
  double ss = 0.0;
  result.rms = rms(&problem, &ss);
  const double dof = static_cast<double>(result.residuals) - static_cast<double>(th.size() + windows.size() * n_state);
  result.residual_variance = dof > 0 ? ss / dof : 0.0;

  result.theta = start;
  for (size_t k = 0; k < p->free.size(); ++k) result.theta[p->free[k]] = th[k];

  if (!th.empty()) {
    ceres::Covariance::Options co;
    co.num_threads = options.threads;
    co.algorithm_type = ceres::SPARSE_QR;
    ceres::Covariance cov(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{th.data(), th.data()}};
    if (cov.Compute(blocks, &problem)) {
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> c(th.size(), th.size());
      if (cov.GetCovarianceBlock(th.data(), th.data(), c.data())) {
        result.covariance = c * result.residual_variance;
        result.covariance_ok = result.covariance.allFinite();
      }
    }
  }
  return result;
}

}  // namespace fathom::sysid
