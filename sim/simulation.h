// A running world: one running state of a compiled Model (sim/model.h) and
// the fixed step phases that advance it (docs/architecture.md, "The step").
//
// The state is everything that changes: the Bullet bodies, every bus, every
// plugin instance's running state (through the plugin ABI), the controllers'
// held outputs, the random streams inside plugins, time, the step counter and
// the metrics of a finished run. The model is shared and never changes, so
// Reset, Clone and SaveState/RestoreState are cheap and exact: a reset run, a
// clone, or a run restored mid-way and continued writes the same log rows, bit
// for bit, as a fresh run (tests/sim/test_model_state.cc). One limit: Bullet's
// contact cache (persistent manifolds, its warm start) is not part of the
// state, so a run saved while two vehicles touch continues slightly differently.
//
// Integrators (<physics integrator>): "rk4" (the default) steps every
// free-floating vehicle with fathom's classical RK4 on position, unit
// quaternion and body velocities, solving (M_RB + M_A) nu_dot = wrench -
// C_RB(nu) nu at each of the four stages, with the environment plugins
// evaluated at each stage's state and time (plugin ABI v3 `evaluate`) and the
// sensors, guidance, controllers, allocators and actuators held over the step;
// Bullet keeps the bodies for collision detection. A vehicle whose bounding box
// touches another body's at the start of a step is stepped the contact-safe
// way for that step: "euler", Bullet's semi-implicit Euler with its contact
// solver, which is also the whole method with integrator="euler".
#ifndef FATHOM_SIM_SIMULATION_H_
#define FATHOM_SIM_SIMULATION_H_

#include <fathom/plugin.h>

#include <Eigen/Core>
#include <csignal>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/divisible.h"
#include "sim/energy_ledger.h"
#include "sim/model.h"
#include "sim/plugin_loader.h"
#include "sim/world_spec.h"

namespace fathom {

class PhysicsWorld;
class PluginInstance;
class Bus;

struct RunStats {
  uint64_t steps = 0;     // physics steps taken
  double sim_time = 0.0;  // s
  double wall_time = 0.0; // s
  int stopped_by = 0;     // the value of *stop that ended the run early (a signal number), 0 if it ran to the end
};

class Simulation {
 public:
  // Compiles the world (Model::Compile) and makes its initial state with the
  // world's seed. Throws InputError on bad input.
  Simulation(const WorldSpec& spec, PluginLoader* loader);
  // A new initial state of a compiled model, with `seed` (the world's own seed
  // when not given). Throws InputError if a plugin rejects its configuration.
  explicit Simulation(std::shared_ptr<const Model> model);
  Simulation(std::shared_ptr<const Model> model, uint64_t seed);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Back to t = 0 with world seed `seed`: bodies at their start poses, buses
  // as configured, every plugin reset (plugin ABI), metrics cleared. Logs
  // that were open are flushed and closed (they hold the episode before);
  // OpenLogs again to log the next one. Throws PluginRuntimeError.
  void Reset(uint64_t seed);
  void Reset() { Reset(seed_); }
  // An independent copy of this running state (same model): stepping either
  // does not affect the other. The copy has no open logs.
  std::unique_ptr<Simulation> Clone() const;
  // The whole running state as bytes, for RestoreState on this simulation or
  // on any other state of the same model (same world, plugins and
  // parameters; same build of fathom and its plugins).
  std::vector<unsigned char> SaveState() const;
  // Throws InputError if the bytes are not a state of this model. Open logs
  // stay open and continue with the rows after the restored time.
  void RestoreState(const std::vector<unsigned char>& bytes);

  // Write one CSV per vehicle into `dir` (which must exist), rows at the log
  // rate from the current time on.
  void OpenLogs(const std::string& dir);
  // Runs to the world's duration. `progress(t)` is called every few thousand
  // steps, `after_step()` after every step. When `stop` is given and becomes
  // nonzero (a signal handler sets it), the run ends after the step in
  // progress, with RunStats::stopped_by set. Throws DivergedError /
  // PluginRuntimeError / OutputError; logs are flushed either way.
  RunStats Run(const std::function<void(double t)>& progress = {}, const std::function<void()>& after_step = {},
               const volatile std::sig_atomic_t* stop = nullptr);
  // Advance one physics step. Returns false at the end.
  bool Step();
  void FlushLogs();

  const Model& model() const { return *model_; }
  const std::shared_ptr<const Model>& shared_model() const { return model_; }
  const WorldSpec& spec() const { return model_->spec(); }
  uint64_t seed() const { return seed_; }
  double time() const;
  uint64_t step_count() const { return step_; }
  uint64_t total_steps() const { return model_->total_steps(); }
  int num_vehicles() const { return static_cast<int>(vehicles_.size()); }
  const std::string& vehicle_name(int i) const;
  // Current true state of vehicle i (x y z roll pitch yaw u v w p q r).
  const double* state(int i) const;
  // Bus signal of vehicle i, nullptr if absent.
  const double* signal(int i, const std::string& name) const;
  // Number of elements of that signal, -1 if absent.
  int signal_size(int i, const std::string& name) const;
  // Log column names of vehicle i.
  std::vector<std::string> log_columns(int i) const;

  // A host-side ideal controller (the Python module's set_wrench/set_thrust).
  // Every step, after the controllers phase, the DOFs X Y Z K M N with
  // owned[k] set take tau[k] in "tau", over any controller plugin's output;
  // after the allocators phase, "thruster_cmd" takes `cmd`. The commands are
  // held until set again or cleared. They are host input, not running state:
  // SaveState/RestoreState and Reset leave them as they are; Clone copies them.
  void SetExternalWrench(int i, const bool owned[6], const double tau[6]);
  // false (and nothing set) if vehicle i has no "thruster_cmd" of n elements.
  bool SetExternalThrust(int i, const double* cmd, int n);
  void ClearExternal(int i);
  // Called once per step in the controllers phase, after the world plugins,
  // before the vehicles' controller plugins and the external commands above, with the
  // step's time and index: a host-side controller (Python) computes there from
  // this step's "state_meas" and "ref" and sets its commands, exactly as a
  // controller plugin would. Not copied by Clone; empty to remove.
  void SetControllerHook(std::function<void(double t, uint64_t step)> hook) { controller_hook_ = std::move(hook); }
  // The true state of vehicle i now, at time() (the "state" signal holds the
  // state at the start of the last step): read from the body.
  void CurrentState(int i, double out[12]) const;
  // Vehicle i's energy ledger (sim/energy_ledger.h), up to the current step.
  const EnergyLedger& energy(int i) const;
  // Metrics plugins reported at the end of the run: vehicle -> plugin -> name -> value.
  const std::map<std::string, std::map<std::string, std::map<std::string, double>>>& metrics() const {
    return metrics_;
  }

 private:
  struct VehicleRun;
  struct PluginCall;
  class Environment;

  Simulation(std::shared_ptr<const Model> model, uint64_t seed, bool echo_warnings);
  void Load(const std::vector<unsigned char>& bytes);
  void ResetTo(uint64_t seed);  // Reset without closing the logs
  void Build(bool echo_warnings);
  void BuildBodies();
  void RunPhase(int kind);
  // The environment phase at the step (stage 1) or at an RK4 stage (2-4) at time t.
  void RunEnvironment(double t, int stage);
  // Throws PluginRuntimeError naming c's plugin if what it just wrote holds NaN or Inf.
  void CheckOutputs(PluginCall& c, double t, const char* when = "");
  [[noreturn]] void ReportOutputs(const PluginCall& c, double t, const char* when) const;
  // The outputs CheckOutputs checks after c's calls (the signals of its kind it holds).
  void FindOutputs(PluginCall& c) const;
  void SyncBodies();  // the RK4 poses into Bullet (before Bullet reads them)
  void MarkContacts();
  void IntegrateRk4(double h);
  void Observe(VehicleRun& v);
  // nu_dot of vehicle v at velocity nu under `wrench` (its current factorised M).
  Eigen::Matrix<double, 6, 1> Acceleration(const VehicleRun& v, const Eigen::Matrix<double, 6, 1>& nu,
                                           const double* wrench) const;
  void CheckFinite(const VehicleRun& v) const;
  void Finish();
  void CloseLogs();

  std::shared_ptr<const Model> model_;
  uint64_t seed_ = 0;
  fathom_world_info world_info_{};
  std::vector<const char*> vehicle_names_;
  double time_ = 0.0;  // logged "t"
  std::unique_ptr<Environment> env_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<Bus> world_bus_;
  std::vector<std::unique_ptr<VehicleRun>> vehicles_;
  std::vector<std::unique_ptr<PluginInstance>> world_plugins_;
  // The call table: every instance with the outputs checked after its calls,
  // and the world plugins of each kind (phase), in order.
  std::vector<std::unique_ptr<PluginCall>> calls_;
  std::vector<PluginCall*> world_phase_[FATHOM_KIND_ENVIRONMENT + 1];
  std::vector<unsigned char> configured_buses_;  // every bus right after configure (Reset restores it)
  Divisor log_period_{1};  // model_->log_period()
  uint64_t step_ = 0;
  bool finished_ = false;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> metrics_;
  std::function<void(double t, uint64_t step)> controller_hook_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_SIMULATION_H_
