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
//   4. input reconstruction (sysid/input_reconstruction.h): hold, linear or
//      bandlimited, the one with the lowest pass-1 cost unless forced; the
//      report replays the final model with each;
//   5. error model (sysid/error_model.h): Ljung-Box per channel; white ->
//      classic covariance, else the window-HAC sandwich (never narrower) and
//      t(G-1) intervals. Parameters pinned at a bound get no interval
//      ("at its bound"); relative standard error > 50 % -> "not identifiable";
//      "well determined" needs <= 5 %, a credible interval (white residuals or
//      the widened covariance) and no |correlation| >= 0.99 with another;
//   6. validation: the model is simulated over windows of the held-out tail
//      (last `holdout` of the log) and of the fitted part, each from the state
//      at the window start that fits that window best with theta fixed (not
//      from one noisy logged sample); NRMSE = RMSE / std(measured) per channel.
//      Model error per channel e = sqrt(max(0, RMSE_fit^2 - noise^2)). The fit
//      is "adequate" when, for every channel, the held-out RMSE <= 1.5
//      sqrt(noise^2 + e^2) (the held-out error is explained by the noise and
//      the reported model error) or below 1 % of the held-out std
//      (negligible), and e <= 5 % of the channel's std;
//   7. current: without --current, an inadequate fit is repeated with a
//      constant NED current fitted; when that removes most of the model error
//      of u and v, the current is reported (value and the option to use).
// A diverged fit (non-finite estimate or simulation, Ceres failure) throws
// fathom::DivergedError: nothing is written.
// decoupled fits each DOF on its own (p and q together when they integrate
// the attitude), as its equations are.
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
  double max_step = 0.02;        // s, RK4 sub-step (one per sample at 50 Hz)
  // How the logged wrench acts between samples: "" or "auto" (chosen from the
  // data), or forced: "hold" ("zoh"), "linear", "bandlimited".
  std::string input_model;
  // "" (still water; a current is detected and reported), "fit" (a constant
  // current estimated) or "N,E[,D]" (a known constant current, NED m/s).
  std::string current;
  bool no_current_check = false;  // skip step 7 (it is itself an identification)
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
  bool well_determined = false;  // see step 5
  bool pinned = false;           // at one of its bounds
  double inflation = NAN;        // robust / classic standard error
  double numerical = NAN;        // step error of the simulation (Richardson), included in std_error
  std::string note;
};

struct ChannelFit {
  int entry = 0;                 // index into kStateNames
  std::string name;              // u v w p q r roll pitch
  double noise = 0;              // estimated noise sigma of the measurement
  double rms = 0;                // RMS of the measurement (fitted part)
  double rmse_fit = 0, nrmse_fit = 0;
  double rmse_holdout = NAN, nrmse_holdout = NAN;
  double model_error = 0;        // sqrt(max(0, rmse_fit^2 - noise^2))
  double std_fit = 0;            // std of the measurement (fitted part)
  Whiteness whiteness;           // Ljung-Box of the fitted residuals
  std::string reconstruction;    // the input reconstruction of this channel's fit
  bool adequate = true;
};

// The final model replayed with one input reconstruction.
struct ReconstructionCheck {
  std::string name;
  double cost = NAN;                       // pass-1 cost (sum of the groups')
  std::array<double, 8> rmse_fit{}, rmse_holdout{};
  bool chosen = false;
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
  std::string reconstruction;            // chosen input reconstruction(s)
  bool reconstruction_forced = false;
  std::vector<ReconstructionCheck> reconstructions;
  bool covariance_widened = false;       // the sandwich covariance is used
  int clusters = 0;                      // windows behind the sandwich
  double interval_quantile = 1.96;
  std::string current;                   // "none", "fitted" or "given"
  bool current_suspected = false;        // detected in the residuals, not modelled
  std::array<double, 3> current_detected{};  // its estimate, NED m/s
};

// Throws fathom::InputError for a log that cannot be identified at all (too
// short, nothing excited) and std::invalid_argument for bad options.
IdentifyResult Identify(const LogData& log, const ModelPrior& prior, const IdentifyOptions& options);

// The estimated, identifiable coefficients by gz-sim name (URDF write-back;
// the others keep the model file's values).
std::map<std::string, double> GzValues(const IdentifyResult& r);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_IDENTIFY_H_
