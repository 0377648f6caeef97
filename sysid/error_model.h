// The error model of the output-error estimate: are the residuals white, and
// which covariance of theta do they support.
//
// Whiteness: the Ljung-Box statistic per fitted channel,
//   Q = n (n + 2) sum_{l=1..L} rho_l^2 / (n - l),
// with rho_l the lag-l autocorrelation of the channel's residuals, pairs taken
// within a multiple-shooting window only (the windows restart from free
// states), n the channel's residual count and L = 20 lags (0.4 s at 50 Hz).
// Under white residuals Q ~ chi^2(L); p = P(chi^2(L) > Q) (GSL). A channel is
// called correlated when p < 0.01.
//
// Covariance (theta's free entries, the window states marginalised): with the
// Jacobian [A_w B_w] of window w's residuals r_w (theta columns A_w, its own
// initial state B_w), the theta part with the window state projected out is
//   At_w = (I - B_w (B_w' B_w)^+ B_w') A_w,  H = sum_w At_w' At_w.
//   classic  s^2 H^-1, s^2 = sum r^2 / (N - n_theta - n_states): right for white
//            residuals (what ceres::Covariance gives);
//   robust   (G-1)/G sum_w d_w d_w' + 1/2 sum_{adjacent w, w+1} (d_w d_w+1' + d_w+1 d_w'),
//            d_w = (H - At_w' At_w)^-1 At_w' r_w: a heteroscedasticity-and-
//            autocorrelation-consistent sandwich whose blocks are the shooting
//            windows (all correlation inside a window, Bartlett weight 1/2
//            between neighbours of one segment; Newey & West 1987), in its
//            jackknife form (CR3; MacKinnon & White 1985, Cameron & Miller 2015),
//            which the plain H^-1 (sum g_w g_w') H^-1 underestimates with a few
//            dozen windows; intervals with t(G-1).
// Why this and not a block bootstrap over the windows: it is the analytic
// counterpart of that bootstrap (the same blocks) for the price of one
// Jacobian, where the bootstrap needs a refit per replicate (hundreds of
// seconds against the 5 s budget), and it needs no random numbers.
// Used: per parameter the larger of the two standard errors (the sandwich
// guards against correlation the test misses); when every channel is white
// with the classic correlations and normal intervals, otherwise ("widened")
// with the sandwich's correlations and Student's t with G - 1 degrees of
// freedom (the sandwich is estimated from G windows).
//
// Numerical error of the simulation (what no residual-based error model sees:
// on a noise-free log the step error of the model's own RK4 is a smooth,
// deterministic signal that the estimate partly absorbs as a bias, with
// residuals far below it). Richardson: with delta_w = (x_{h/2} - x_h) / sigma
// the change of window w's simulated outputs when every RK4 step is halved
// (same theta and window state), the fit with the halved step would move theta
// by -H^-1 sum_w At_w' delta_w (one Gauss-Newton step, window states projected
// out as above); RK4's error is O(h^4), so the step error of the estimate is
//   b = 16/15 H^-1 sum_w At_w' delta_w
// (Richardson 1911; Hairer, Norsett & Wanner 1993, II.4). |b_i| is added to
// the standard error in quadrature, sqrt(se_i^2 + b_i^2) (a systematic
// error of known size, not corrected: GUM 2008 F.2.4.5); the correlations stay
// the statistical ones. On noisy logs b is orders below se and changes nothing.
#ifndef FATHOM_SYSID_ERROR_MODEL_H_
#define FATHOM_SYSID_ERROR_MODEL_H_

#include <vector>

#include <Eigen/Dense>

namespace fathom::sysid {

// One window's residuals (sample-major: sample j, channel c at j * channels + c)
// and their Jacobian with respect to theta (A) and the window's state (B).
struct WindowJacobian {
  Eigen::VectorXd r;
  Eigen::MatrixXd A, B;
  bool follows_previous = false;  // starts where the previous window ends (same segment)
  Eigen::VectorXd numerical;      // delta_w (same layout as r), empty: not estimated
};

struct Whiteness {
  double q = 0.0, p = 1.0;  // Ljung-Box statistic and p-value
  double rho1 = 0.0;        // lag-1 autocorrelation
  int lags = 0;
  bool white = true;        // p >= 0.01
};
// Per channel; plain (non-robust) residuals, same layout as WindowJacobian::r.
std::vector<Whiteness> LjungBox(const std::vector<Eigen::VectorXd>& residuals, int channels, int lags = 20);

struct ThetaCovariance {
  bool ok = false;               // H invertible
  Eigen::MatrixXd classic, robust, used;
  bool widened = false;          // `used` is the robust one
  double s2 = 0.0;               // residual variance
  int clusters = 0;              // G
  double quantile = 1.96;        // of the 95 % interval
  Eigen::VectorXd inflation;     // sqrt(robust_ii / classic_ii)
  Eigen::VectorXd numerical;     // |b_i|, the step error of the estimate (in `used`; NaN: not estimated)
};
// `active`: columns of A that take part (parameters pinned at a bound do not).
ThetaCovariance EstimateCovariance(const std::vector<WindowJacobian>& windows, const std::vector<bool>& active,
                                   bool residuals_white);

// The minimum of the linearised problem, 1/2 min |r + A dtheta + B_w dx_w|^2
// over the `active` theta columns and every window's state (one Gauss-Newton
// step, no bounds): 1/2 (sum_w |P_w r_w|^2 - g' H^-1 g), P_w the projection
// off B_w, g = sum_w At_w' r_w. What a converged fit from this point would
// reach on a nearly quadratic problem (the input reconstructions' comparison,
// sysid/output_error.h).
double LinearisedMinimumCost(const std::vector<WindowJacobian>& windows, const std::vector<bool>& active);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_ERROR_MODEL_H_
