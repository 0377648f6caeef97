// Output-error refinement by multiple shooting.
//
// The fitted part of the log is cut into windows (5 s by default). Each window
// has its own initial state x0_w (the integrated entries of u v w p q r roll
// pitch, initialised from the log), and the model is integrated over the window
// (RK4, sub-steps <= max_step, the logged wrench held between samples) from it.
// Ceres minimises
//   sum_w sum_{k in w} sum_c rho( ((x_c(t_k; theta, x0_w) - y_c,k) / sigma_c)^2 )
// over theta and all x0_w (DENSE_SCHUR eliminates the window states), with the
// sign bounds and a robust loss rho (Huber or Cauchy at `loss_scale` sigma).
// This is the maximum-likelihood estimate for white measurement noise; the
// windows keep the integration from drifting away on long logs, as single
// shooting does (Bock & Plitt 1984; Klein & Morelli 2006 ch. 6).
// sigma_c is the noise level per channel: first the caller's estimate from the
// data (FitProblem::noise, from NoiseSigma), then, after a first solve, the RMS
// residual of that channel.
//
// Input reconstruction: pass 1 runs with the first candidate wrench
// reconstruction (sysid/input_reconstruction.h); then every candidate gets 3
// iterations from that estimate (where the problem is nearly quadratic) on
// every third window, and the one with the lowest cost there is kept (pass 1
// continues with it when it is not the first).
// Error model and covariance: sysid/error_model.h (Ljung-Box per channel; the
// classic or the window-HAC sandwich covariance, window states marginalised;
// the simulation's RK4 step error from every window simulated again with the
// step halved, Richardson, added to the standard errors).
// Ceres runs without its projected line search (one Jacobian per iteration,
// not two; the steps are still projected onto the bounds).
#ifndef FATHOM_SYSID_OUTPUT_ERROR_H_
#define FATHOM_SYSID_OUTPUT_ERROR_H_

#include <functional>
#include <string>

#include <Eigen/Dense>

#include "sysid/error_model.h"
#include "sysid/fit_problem.h"

namespace fathom::sysid {

struct OutputErrorOptions {
  double window = 5.0;          // s
  std::string loss = "huber";   // huber, cauchy or none
  double loss_scale = 3.0;      // in units of sigma
  int max_iterations = 50;
  int threads = 1;              // > 1 is faster but not bit-reproducible
  std::function<void(const std::string&)> progress;  // called once per iteration, may be empty
};

struct OutputErrorResult {
  Theta theta{};
  int iterations = 0;               // both passes
  int windows = 0;
  size_t residuals = 0;
  double final_cost = 0.0;
  double residual_variance = 0.0;   // s^2 of the normalised residuals
  std::array<double, 8> rms{};      // RMS residual per state entry (fitted part, fitted x0)
  bool covariance_ok = false;
  Eigen::MatrixXd covariance;       // of the free entries (p.free order): cov.used
  ThetaCovariance cov;              // classic, robust, which one is used, why
  std::vector<Whiteness> whiteness; // per fitted channel (p.channels order)
  std::vector<bool> pinned;         // free entry at one of its bounds (no covariance)
  int reconstruction = 0;           // index of the chosen candidate
  std::vector<double> candidate_cost;  // cost with each candidate on the comparison windows
  std::string solver_report;        // Ceres' brief report of the last pass
  bool converged = false;
  bool failed = false;              // Ceres failed or the cost is not finite
};

// Sets p->input to the chosen candidate.
OutputErrorResult OutputErrorFit(FitProblem* p, const Theta& start, const OutputErrorOptions& options,
                                 const std::vector<const InputTable*>& candidates);

// Robust noise level of a channel: 1.4826 MAD of the second differences / sqrt(6)
// (exact for white noise on a smooth signal; steps in the input only touch a few
// differences). Over samples [0, to), per segment.
double NoiseSigma(const LogData& log, int entry, size_t to);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_OUTPUT_ERROR_H_
