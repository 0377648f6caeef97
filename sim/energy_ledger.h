// The energy ledger of one vehicle: where the mechanical energy of a run came
// from and went, and how well the integrator kept the books.
//
// With M = M_RB + M_A constant and symmetric, and C_RB(nu) skew-symmetric, the
// equations of motion give exactly
//   d/dt (1/2 nu' M nu) = nu' tau,    tau = sum of every source's wrench,
// so over a run
//   dT + dU = W_actuators + W_disturbances + W_hydrodynamics + ... ,
// where T = 1/2 nu' M nu is the kinetic energy with added mass, U the
// potential of the conservative sources (restoring publishes its weight and
// buoyancy potential on the bus, "potential_energy"; its work is replaced by
// -dU), and W_i = integral of nu' tau_i dt the work of each other source, taken
// with the integrator's own quadrature (RK4: the stage weights; Euler: the
// left rectangle). Their difference, the mismatch, is the integration error of
// the run (and of any source whose force is not what its potential says), so
// a too-large step or a broken plugin shows without a reference solution.
//
// The mismatch is judged against the energy that moved through the vehicle:
// scale = max(max_t T, sum_i integral |nu' tau_i| dt). Beyond kTolerance of
// it, the run gets a warning naming the vehicle, when the tolerance was first
// exceeded and the window (kWindow seconds) in which the mismatch grew most.
// Contact impulses (Bullet) do work the ledger cannot see: steps in contact
// are counted and the warning says so.
#ifndef FATHOM_SIM_ENERGY_LEDGER_H_
#define FATHOM_SIM_ENERGY_LEDGER_H_

#include <fathom/state.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fathom {

class EnergyLedger {
 public:
  static constexpr double kTolerance = 1e-3;  // relative to scale()
  static constexpr double kWindow = 1.0;      // s

  // What a source is, for the summary's categories.
  enum class Role { kActuators, kDamping, kConservative, kDisturbance };
  struct Source {
    std::string name;
    Role role;
  };

  EnergyLedger() = default;
  explicit EnergyLedger(std::vector<Source> sources);

  // At every step's start state, after the environment: the time, the kinetic
  // energy with added mass and the potential (0 without a publisher).
  void Observe(double t, double kinetic, double potential);
  // Work dW (J) source i did over (part of) the step.
  void AddWork(size_t i, double dW) {
    work_[i] += dW;
    abs_work_[i] += dW < 0 ? -dW : dW;
  }
  void CountContactStep() { ++contact_steps_; }

  const std::vector<Source>& sources() const { return sources_; }
  double work(size_t i) const { return work_[i]; }
  double kinetic_change() const { return kinetic_ - kinetic0_; }
  double potential_change() const { return potential_ - potential0_; }
  // dT + dU - (work of every non-conservative source).
  double mismatch() const;
  double scale() const;
  double relative_mismatch() const;
  bool ok() const;
  uint64_t contact_steps() const { return contact_steps_; }
  // Empty when ok(); else the warning (names the vehicle `vehicle`).
  std::string Warning(const std::string& vehicle, double step) const;

  template <class S>
  void State(S& s) {
    s(work_, abs_work_, started_, kinetic0_, potential0_, kinetic_, potential_, kinetic_max_, first_exceeded_,
      window_start_, window_mismatch0_, worst_from_, worst_to_, worst_growth_, contact_steps_, t_);
  }

 private:
  void CloseWindow();

  std::vector<Source> sources_;
  std::vector<double> work_, abs_work_;
  bool started_ = false;
  double kinetic0_ = 0, potential0_ = 0, kinetic_ = 0, potential_ = 0, kinetic_max_ = 0;
  double first_exceeded_ = -1;  // s; < 0: never
  double window_start_ = 0, window_mismatch0_ = 0;
  double worst_from_ = 0, worst_to_ = 0, worst_growth_ = 0;
  uint64_t contact_steps_ = 0;
  double t_ = 0;
};

}  // namespace fathom

#endif  // FATHOM_SIM_ENERGY_LEDGER_H_
