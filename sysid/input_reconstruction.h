// How the logged wrench acts between its samples (`fathom identify --input-model`).
//
// A log holds the wrench only at its sample times; the model is integrated
// between them (RK4, sub-steps of at most max_step), so it needs the wrench at
// every RK4 stage time. Three reconstructions:
//   hold         tau(t) = tau_k on [t_k, t_k+1): exact for a command updated at
//                the log rate (fathom's scripted_wrench worlds, a controller's
//                output held by its actuators);
//   linear       straight lines between the samples (first-order hold);
//   bandlimited  the 12-point central Lagrange interpolation (degree 11; the
//                stencil shifts to stay inside a segment, on the sample index:
//                irregular sampling is treated as uniform within an interval).
//                It is the maximally flat low-pass fractional-delay filter
//                (Hermanowicz 1992): for a band-limited force sampled well
//                above its band, as logs are (content below 0.1 fs), its error
//                is below 1e-9 of the signal, where a windowed sinc of the same
//                length leaves 1e-5 to 1e-6 (it is tuned for content up to
//                Nyquist). Right for a continuously varying measured or
//                commanded force sampled at the log rate.
// Holding a continuous force delays it by half a sample on average; on a
// 50 Hz log of multisine forces that leaves a time-correlated model error of
// 0.003-0.006 m/s that biases the estimates and, with a white-noise error
// model, makes the intervals 10-40x too narrow (issue 15). identify chooses the
// reconstruction from the data (sysid/identify.h) unless it is forced.
//
// The table depends on the log only, not on theta: it is built once and every
// residual evaluation reads it.
#ifndef FATHOM_SYSID_INPUT_RECONSTRUCTION_H_
#define FATHOM_SYSID_INPUT_RECONSTRUCTION_H_

#include <array>
#include <string>
#include <vector>

#include "sysid/log_data.h"

namespace fathom::sysid {

enum class InputReconstruction { kHold, kLinear, kBandLimited };
constexpr InputReconstruction kAllReconstructions[3] = {InputReconstruction::kHold, InputReconstruction::kLinear,
                                                        InputReconstruction::kBandLimited};

const char* ReconstructionName(InputReconstruction r);  // hold, linear, bandlimited
// Accepts hold (or zoh), linear and bandlimited; throws std::invalid_argument.
InputReconstruction ParseReconstruction(const std::string& s);

// The wrench at the RK4 stage times of every sample interval [t_k, t_k+1]:
// the interval has Substeps(k) sub-steps of equal length, and At(k, j) is the
// wrench at t_k + j / (2 Substeps(k)) (t_k+1 - t_k), j = 0 .. 2 Substeps(k).
// Substeps(k) = refine * ceil((t_k+1 - t_k) / max_step): refine = 2 halves
// every step of the refine = 1 table exactly (the Richardson estimate of the
// simulation's step error, sysid/error_model.h).
class InputTable {
 public:
  InputTable() = default;
  InputTable(const LogData& log, InputReconstruction r, double max_step, int refine = 1);
  InputReconstruction reconstruction() const { return r_; }
  int Substeps(size_t k) const { return static_cast<int>((offset_[k + 1] - offset_[k]) / 2); }
  const double* At(size_t k, int j) const { return values_[offset_[k] + j].data(); }

 private:
  InputReconstruction r_ = InputReconstruction::kHold;
  std::vector<size_t> offset_;                 // first entry of interval k (size n, last = end)
  std::vector<std::array<double, 6>> values_;
};

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_INPUT_RECONSTRUCTION_H_
