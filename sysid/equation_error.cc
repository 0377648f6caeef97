#include "sysid/equation_error.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <ceres/ceres.h>

#include "sysid/dynamics.h"
#include "sysid/savitzky_golay.h"

namespace fathom::sysid {

void ParameterBounds(const ModelPrior& prior, int i, double* lower, double* upper) {
  const double inf = std::numeric_limits<double>::infinity();
  if (i < 6) {
    *lower = -50.0 * prior.rb.M_RB(i, i);
    *upper = 0.0;
  } else if (i < 18) {
    *lower = -inf;
    *upper = 0.0;
  } else if (i == kThrustGain) {
    *lower = 0.2;
    *upper = 5.0;
  } else if (i == kBuoyancy) {
    *lower = 0.0;
    *upper = 5.0 * prior.rb.W;
  } else if (i < kCurrentN) {
    *lower = -1.0;
    *upper = 1.0;
  } else {
    *lower = -3.0;
    *upper = 3.0;
  }
}

namespace {

struct Sample {
  double nu[6], nu_dot[6], roll, pitch, tau[6];
  const double* rbody;  // the current's rotation, nullptr without
};

// Residual of one row (DOF) of one sample: its imbalance, scaled. One row per
// residual block, so that the robust loss acts on each on its own.
struct ImbalanceResidual {
  const FitProblem* p;
  const Theta* base;
  const Sample* s;
  int row;
  double scale;

  template <typename T>
  bool operator()(T const* const* params, T* residual) const {
    T theta[kNumTheta];
    p->Expand(params[0], *base, theta);
    Vec6<T> nu;
    for (int i = 0; i < 6; ++i) nu[i] = T(s->nu[i]);
    const Structure st = p->spec.structure;
    const Vec6<T> rhs = ModelRhs<T>(st, p->prior->rb, theta, nu, T(s->roll), T(s->pitch), s->tau, s->rbody);
    const Vec6<T> m_nu_dot = MassTimes<T>(st, p->prior->rb, theta, s->nu_dot);
    residual[0] = (m_nu_dot[row] - rhs[row]) / scale;
    return true;
  }
};

// The imbalance of one row when it is linear in the free entries:
// (a . x + b) / scale, with a and b evaluated once.
class LinearRow : public ceres::CostFunction {
 public:
  LinearRow(std::vector<double> a, double b) : a_(std::move(a)), b_(b) {
    set_num_residuals(1);
    mutable_parameter_block_sizes()->push_back(static_cast<int>(a_.size()));
  }
  bool Evaluate(double const* const* params, double* residual, double** jacobians) const override {
    double r = b_;
    for (size_t j = 0; j < a_.size(); ++j) r += a_[j] * params[0][j];
    residual[0] = r;
    if (jacobians && jacobians[0])
      for (size_t j = 0; j < a_.size(); ++j) jacobians[0][j] = a_[j];
    return true;
  }

 private:
  std::vector<double> a_;
  double b_;
};

}  // namespace

EquationErrorResult EquationErrorEstimate(const FitProblem& p, const Theta& base, double smoothing_window) {
  const LogData& log = *p.log;
  EquationErrorResult result;
  result.smoothing_window = smoothing_window;
  const int half = std::max(2, static_cast<int>(std::lround(0.5 * smoothing_window / log.median_dt)));

  // Smoothed velocities and their derivatives, per segment, on the fitted part.
  std::vector<Sample> samples(p.fit_end);
  std::vector<double> y(log.t.size());
  SmoothedSignal sg;
  for (int i = 0; i < 6; ++i) {
    for (size_t k = 0; k < log.t.size(); ++k) y[k] = log.x[k][i];
    for (size_t s = 0; s < log.segment_begin.size(); ++s) {
      const size_t b = log.segment_begin[s];
      const size_t e = std::min(p.fit_end, s + 1 < log.segment_begin.size() ? log.segment_begin[s + 1] : log.t.size());
      if (b >= e) continue;
      SavitzkyGolaySegment(log.t, y, b, e, half, 3, &sg);
      for (size_t k = b; k < e; ++k) {
        samples[k].nu[i] = sg.value[k];
        samples[k].nu_dot[i] = sg.derivative[k];
      }
    }
  }
  std::array<double, 6> scale{};
  for (size_t k = 0; k < p.fit_end; ++k) {
    samples[k].rbody = p.current_rotation.empty() ? nullptr : p.current_rotation[k].data();
    samples[k].roll = p.spec.structure == Structure::kCoupled3 ? 0.0 : log.x[k][6];
    samples[k].pitch = p.spec.structure == Structure::kCoupled3 ? 0.0 : log.x[k][7];
    for (int i = 0; i < 6; ++i) {
      samples[k].tau[i] = log.tau[k][i];
      scale[i] += log.tau[k][i] * log.tau[k][i];
      if (p.spec.structure == Structure::kCoupled3 && (i == 2 || i == 3 || i == 4))
        samples[k].nu[i] = samples[k].nu_dot[i] = 0.0;
    }
  }
  // A row's scale: the RMS of its wrench, or of its rigid-body inertial term
  // m_ii nu_dot_i when that is larger (a row driven only through the coupling
  // or the restoring moment, e.g. roll and pitch with tau_K = tau_M = 0, whose
  // imbalance the wrench does not measure: scaled by 1e-6 its residuals all sat
  // in the Huber loss's linear part, and the fit took its 50 iterations).
  std::array<double, 6> inertial{};
  for (size_t k = 0; k < p.fit_end; ++k)
    for (int i = 0; i < 6; ++i) {
      const double f = p.prior->rb.M_RB(i, i) * samples[k].nu_dot[i];
      inertial[i] += f * f;
    }
  for (int i = 0; i < 6; ++i)
    scale[i] = std::max(std::sqrt(std::max(scale[i], inertial[i]) / std::max<size_t>(p.fit_end, 1)), 1e-6);

  std::vector<double> x(p.free.size());
  // A generic start, not the prior: the problem is linear in theta, so the
  // estimate does not depend on it (only the bounds must hold).
  for (size_t k = 0; k < p.free.size(); ++k) {
    const int i = p.free[k];
    x[k] = i < 18 ? -0.1 * p.prior->rb.M_RB(i % 6, i % 6) : base[i];
  }
  // The imbalance is linear in theta except for B r_b (both free) and a free
  // current (inside the damping): then each row is evaluated with autodiff,
  // else its coefficients once (the rows of a linear least-squares problem).
  bool linear = !(p.spec.free[kBuoyancy] && p.spec.free[kCobX]);
  for (int i : p.free) linear &= i < kCurrentN;
  ceres::Problem problem;
  const size_t nf = p.free.size();
  std::vector<double> zero(nf, 0.0), unit(nf, 0.0);
  for (size_t k = 0; k < p.fit_end; ++k) {
    if (linear) {
      const ImbalanceResidual f{&p, &base, &samples[k], 0, 1.0};
      auto row = [&](const std::vector<double>& v, int dof) {
        ImbalanceResidual g = f;
        g.row = dof;
        g.scale = scale[dof];
        const double* params[1] = {v.data()};
        double r = 0.0;
        g(params, &r);
        return r;
      };
      for (int i = 0; i < 6; ++i) {
        if (!p.modelled[i]) continue;
        const double b = row(zero, i);
        std::vector<double> a(nf);
        for (size_t j = 0; j < nf; ++j) {
          unit[j] = 1.0;
          a[j] = row(unit, i) - b;
          unit[j] = 0.0;
        }
        problem.AddResidualBlock(new LinearRow(std::move(a), b), new ceres::HuberLoss(3.0), x.data());
      }
      continue;
    }
    for (int i = 0; i < 6; ++i) {
      if (!p.modelled[i]) continue;  // only the excited DOFs' rows carry information
      auto* cost = new ceres::DynamicAutoDiffCostFunction<ImbalanceResidual, 16>(
          new ImbalanceResidual{&p, &base, &samples[k], i, scale[i]});
      cost->AddParameterBlock(static_cast<int>(x.size()));
      cost->SetNumResiduals(1);
      problem.AddResidualBlock(cost, new ceres::HuberLoss(3.0), x.data());
    }
  }
  for (size_t k = 0; k < p.free.size(); ++k) {
    double lo, hi;
    ParameterBounds(*p.prior, p.free[k], &lo, &hi);
    if (std::isfinite(lo)) problem.SetParameterLowerBound(x.data(), static_cast<int>(k), lo);
    if (std::isfinite(hi)) problem.SetParameterUpperBound(x.data(), static_cast<int>(k), hi);
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.max_num_line_search_step_size_iterations = 0;  // as in output_error.cc: one Jacobian per step
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.theta = base;
  for (size_t k = 0; k < p.free.size(); ++k) result.theta[p.free[k]] = x[k];
  return result;
}

}  // namespace fathom::sysid
