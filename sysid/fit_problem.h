// What the equation-error and output-error stages share: the log, the prior,
// which parameters are free (theta is passed to Ceres compacted to the free
// entries) and which state entries are integrated and fitted.
#ifndef FATHOM_SYSID_FIT_PROBLEM_H_
#define FATHOM_SYSID_FIT_PROBLEM_H_

#include <array>
#include <vector>

#include "sysid/input_reconstruction.h"
#include "sysid/log_data.h"
#include "sysid/structure.h"

namespace fathom::sysid {

struct FitProblem {
  const LogData* log = nullptr;
  const ModelPrior* prior = nullptr;
  ProblemSpec spec;
  std::vector<int> free;              // theta indices estimated, in order
  std::array<bool, 8> modelled{};     // integrated state entries (u..r roll pitch): the
                                      // structure's DOFs that the log excites
  std::vector<int> channels;          // fitted state entries (== modelled ones)
  std::array<double, 8> noise{};      // measurement noise per state entry (NoiseSigma over [0, fit_end))
  std::array<double, 8> sigma{};      // residual scale per state entry
  size_t fit_end = 0;                 // samples [0, fit_end) are fitted, the rest held out
  double max_step = 0.01;             // RK4 sub-step, s
  const InputTable* input = nullptr;  // the wrench at the RK4 stage times (built with max_step)
  // R^T (NED -> body, row-major) at each sample, from the logged attitude, for
  // the current; empty when no current is modelled (theta's current stays 0).
  std::vector<std::array<double, 9>> current_rotation;

  // Full theta from the compact free vector (other entries from `base`).
  template <typename T>
  void Expand(const T* compact, const Theta& base, T* full) const {
    for (int i = 0; i < kNumTheta; ++i) full[i] = T(base[i]);
    for (size_t k = 0; k < free.size(); ++k) full[free[k]] = compact[k];
  }
  // Value a state entry the structure does not integrate takes at sample k.
  // coupled3 is planar: w, p, q, roll and pitch are 0 there.
  double Held(size_t k, int i) const {
    const bool planar_zero = spec.structure == Structure::kCoupled3 && i != 0 && i != 1 && i != 5;
    return planar_zero ? 0.0 : log->x[k][i];
  }
};

// A multiple-shooting window: samples [begin, end) of one segment.
struct Window {
  size_t begin = 0, end = 0;
};
// Splits [from, to) into windows of about `seconds`, never across a segment
// boundary; a remainder shorter than half a window joins the previous one, and
// pieces of fewer than 3 samples are dropped.
std::vector<Window> MakeWindows(const LogData& log, size_t from, size_t to, double seconds);

// Simulates the model over window w from state x0 (8 entries) with theta;
// writes the state at each sample of the window into out (end - begin rows).
void SimulateWindow(const FitProblem& p, const Theta& theta, const Window& w, const std::array<double, 8>& x0,
                    std::vector<std::array<double, 8>>* out);

// The initial state of each window that fits the measurements there best with
// theta fixed (plain least squares, a few Gauss-Newton steps from the logged
// state, scaled by p.sigma): the validation's starting points, so that the
// noise of one logged sample does not pass for model error.
std::vector<std::array<double, 8>> FitWindowStates(const FitProblem& p, const Theta& theta,
                                                   const std::vector<Window>& windows);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_FIT_PROBLEM_H_
