// Equation-error estimate (the initial value for the output-error fit).
//
// With nu and nu_dot from a Savitzky-Golay fit of the measured velocities
// (cubic, 0.5 s window by default), the model's imbalance
//   e_k = M(theta) nu_dot_k - rhs(theta; nu_k, roll_k, pitch_k, tau_k)
// is linear in theta; Ceres minimises sum_k rho(|e_k / s|^2) with the sign
// bounds (s = RMS of the logged wrench per DOF, rho Huber). It needs no initial
// guess and is fast, but biased by the smoothing and by noise in nu_dot, hence
// only the starting point (Klein & Morelli, Aircraft System Identification,
// 2006, ch. 5 equation error and ch. 6 output error).
#ifndef FATHOM_SYSID_EQUATION_ERROR_H_
#define FATHOM_SYSID_EQUATION_ERROR_H_

#include "sysid/fit_problem.h"

namespace fathom::sysid {

struct EquationErrorResult {
  Theta theta{};
  int iterations = 0;
  double smoothing_window = 0.0;  // s
};

// Bounds from ParameterBounds; `base` fills the entries that are not free.
EquationErrorResult EquationErrorEstimate(const FitProblem& p, const Theta& base, double smoothing_window);

// Physical bounds of theta entry i (lower, upper): hydrodynamic derivatives <= 0,
// added mass above -50 M_RB(i, i), thrust gain in [0.2, 5], B in [0, 5 W],
// r_b within 1 m.
void ParameterBounds(const ModelPrior& prior, int i, double* lower, double* upper);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_EQUATION_ERROR_H_
