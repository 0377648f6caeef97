// `fathom identify`: the whole identification of one log against one model
// structure, from the equation-error start to the output-error estimate, its
// uncertainty and its validation on a held-out tail of the log.
//
// Steps (docs/sysid.md):
//   1. excitation check: a DOF whose velocity RMS is below 5x its noise level
//      (or 1e-6) carries no information; its parameters stay at the model's
//      values and are reported "not identifiable (no excitation in v)". No
//      excited DOF at all is an InputError;
//   2. equation error (sysid/equation_error.h) -> initial values;
//   3. output error by multiple shooting (sysid/output_error.h) -> estimate;
//   4. ceres::Covariance -> standard errors, 95 % intervals (estimate +- 1.96
//      sigma), correlations. A parameter is flagged "not identifiable" when the
//      covariance is singular, its relative standard error exceeds 50 %, or it
//      is correlated beyond 0.99 with another;
//   5. validation: the model is simulated over windows of the held-out tail
//      (last `holdout` of the log) and of the fitted part, each from the logged
//      state at the window start; NRMSE = RMSE / std(measured) per channel. The
//      fit is "adequate" when, on the held-out tail, RMSE <= 2 noise + 2 % std
//      for every channel; otherwise the report says the structure does not
//      explain the data (e.g. a decoupled fit of a coupled vehicle).
#ifndef FATHOM_SYSID_IDENTIFY_H_
#define FATHOM_SYSID_IDENTIFY_H_

#include <functional>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "sysid/fit_problem.h"
#include "sysid/output_error.h"
#include "sysid/structure.h"

namespace fathom::sysid {

struct IdentifyOptions {
  Structure structure = Structure::kCoupled3;
  std::string dofs;              // "" = the structure's default
  EstimateOptions estimate;
  double holdout = 0.2;          // fraction of the log's samples, at its end
  double smoothing = 0.5;        // s, Savitzky-Golay window of the equation error
  double max_step = 0.01;        // s, RK4 sub-step
  // How the logged wrench acts between samples: "zoh" (held: a commanded
  // wrench, e.g. scripted_wrench at the log rate) or "linear" (a measured,
  // continuous one: thrust or RPM of thrusters with dynamics); "" = zoh for
  // tau input, linear for thrust and rpm input.
  std::string hold;
  OutputErrorOptions oe;
};

struct ParamResult {
  int index = 0;
  std::string name, gz, unit;
  double value = 0, std_error = NAN, lo = NAN, hi = NAN;
  double initial = 0;            // equation-error estimate
  double prior = 0;              // the model file's value
  bool free = false;             // estimated (else held at the prior)
  bool identifiable = true;
  bool well_determined = false;  // relative standard error <= 5 %
  std::string note;
};

struct ChannelFit {
  int entry = 0;                 // index into kStateNames
  std::string name;              // u v w p q r roll pitch
  double noise = 0;              // estimated noise sigma of the measurement
  double rms = 0;                // RMS of the measurement (fitted part)
  double rmse_fit = 0, nrmse_fit = 0;
  double rmse_holdout = NAN, nrmse_holdout = NAN;
  bool adequate = true;
};

struct IdentifyResult {
  ProblemSpec spec;
  std::vector<ParamResult> params;       // every theta entry the structure has
  std::vector<int> free;                 // indices into params of the estimated ones
  Eigen::MatrixXd correlation;           // of the estimated ones (free order)
  bool covariance_ok = false;
  std::vector<ChannelFit> channels;
  bool adequate = true;
  std::string verdict;
  int ee_iterations = 0, oe_iterations = 0, windows = 0;
  bool converged = false;
  double residual_variance = 0, seconds = 0;
  std::string solver_report;
  size_t fit_samples = 0, holdout_samples = 0;
  double holdout_t0 = NAN;
  // Measured and simulated (window simulations from the logged state) for plots.
  std::vector<double> t;
  std::vector<std::array<double, 8>> measured, simulated;
  std::vector<double> window_starts;
  std::vector<std::string> warnings;
};

// Throws fathom::InputError for a log that cannot be identified at all (too
// short, nothing excited) and std::invalid_argument for bad options.
IdentifyResult Identify(const LogData& log, const ModelPrior& prior, const IdentifyOptions& options);

// The estimated, identifiable coefficients by gz-sim name (URDF write-back;
// the others keep the model file's values).
std::map<std::string, double> GzValues(const IdentifyResult& r);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_IDENTIFY_H_
