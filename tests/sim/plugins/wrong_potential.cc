// Test plugin for the energy ledger (tests/sim/test_energy_ledger.cc): a heave
// spring about depth `center` that publishes the potential
//   U = 1/2 k (z - center)^2                    ("potential_energy")
// but applies the NED force  f = -factor k (z - center) e_z  at the body
// origin (in body FRD: R' f). With factor = 1 the force is -grad U and the
// ledger balances; with factor = 2 (the default, a deliberately broken plugin)
// the force is twice what its potential says and the ledger must not balance.
// Environment kind, vehicle-level; Step and a const Evaluate (RK4 stages).
#include <fathom/plugin.hpp>

#include <cmath>

namespace {
class WrongPotential {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    return {fathom::Param("k", "double", "23", "N/m", "spring constant of the published potential"),
            fathom::Param("factor", "double", "2", "", "applied force = -factor k (z - center)"),
            fathom::Param("center", "double", "0", "m", "NED depth where the spring is relaxed")};
  }
  void Configure(const fathom::Params& p, fathom::Host& host) {
    if (!host.vehicle()) throw std::runtime_error("wrong_potential is a vehicle plugin");
    k_ = p.Double("k", 23.0);
    factor_ = p.Double("factor", 2.0);
    center_ = p.Double("center", 0.0);
    state_ = host.Signal(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    wrench_ = host.Signal(FATHOM_SIG_WRENCH, 6);
    potential_ = host.Signal(FATHOM_SIG_POTENTIAL, 1);
  }
  template <class S>
  void State(S&) {}
  void Step(const fathom::StepInfo&) {
    AddForce();
    const double dz = state_[FATHOM_Z] - center_;
    *potential_ += 0.5 * k_ * dz * dz;  // the host zeroes it each step; publishers add
  }
  void Evaluate(const fathom::StageInfo&) const { AddForce(); }

 private:
  void AddForce() const {
    const double phi = state_[FATHOM_ROLL], theta = state_[FATHOM_PITCH];
    const double fz = -factor_ * k_ * (state_[FATHOM_Z] - center_);  // NED z
    // R' e_z = (-sin theta, sin phi cos theta, cos phi cos theta), R = Rzyx(phi, theta, psi).
    wrench_[0] += fz * -std::sin(theta);
    wrench_[1] += fz * std::sin(phi) * std::cos(theta);
    wrench_[2] += fz * std::cos(phi) * std::cos(theta);
  }

  double k_ = 23.0, factor_ = 2.0, center_ = 0.0;
  const double* state_ = nullptr;
  double* wrench_ = nullptr;
  double* potential_ = nullptr;
};
}  // namespace

FATHOM_PLUGIN(WrongPotential, "test_wrong_potential", FATHOM_KIND_ENVIRONMENT, "0.0.1",
              "heave spring whose force is factor times what its published potential says (ledger tests)")
