// A running world: Bullet, the vehicles, their plugin instances, the fixed
// step phases (ARCHITECTURE.md, "The step") and the log.
#ifndef FATHOM_SIM_SIMULATION_H_
#define FATHOM_SIM_SIMULATION_H_

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <fathom/plugin.h>

#include "sim/plugin_loader.h"
#include "sim/world_spec.h"

namespace fathom {

class Vehicle;
class PluginInstance;
class PhysicsWorld;
class Bus;

struct RunStats {
  uint64_t steps = 0;     // physics steps taken
  double sim_time = 0.0;  // s
  double wall_time = 0.0; // s
};

class Simulation {
 public:
  // Builds Bullet, loads the models, loads and configures the plugins.
  // Throws InputError on bad input.
  Simulation(const WorldSpec& spec, PluginLoader* loader);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Write one CSV per vehicle into `dir` (which must exist), rows at the log rate.
  void OpenLogs(const std::string& dir);
  // Runs to the world's duration. `progress(t)` is called every few thousand
  // steps. Throws DivergedError / PluginRuntimeError; logs are flushed either way.
  RunStats Run(const std::function<void(double t)>& progress = {});
  // Advance one physics step (tests). Returns false at the end.
  bool Step();
  void FlushLogs();

  const WorldSpec& spec() const { return spec_; }
  double time() const;
  uint64_t step_count() const { return step_; }
  uint64_t total_steps() const { return total_steps_; }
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
  // Metrics plugins reported at the end of the run: vehicle -> plugin -> name -> value.
  const std::map<std::string, std::map<std::string, std::map<std::string, double>>>& metrics() const {
    return metrics_;
  }

 private:
  void RunPhase(int kind, bool last);
  void CheckFinite(const Vehicle& v) const;
  void Finish();

  WorldSpec spec_;
  fathom_world_info world_info_{};
  std::vector<const char*> vehicle_names_;
  double time_ = 0.0;  // logged "t"
  PluginLoader* loader_;
  std::unique_ptr<PhysicsWorld> physics_;
  std::unique_ptr<Bus> world_bus_;
  std::vector<std::unique_ptr<Vehicle>> vehicles_;
  std::vector<std::unique_ptr<PluginInstance>> world_plugins_;
  uint64_t step_ = 0;
  uint64_t total_steps_ = 0;
  uint64_t log_period_ = 1;
  bool finished_ = false;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> metrics_;
  friend class PluginInstance;
};

}  // namespace fathom

#endif  // FATHOM_SIM_SIMULATION_H_
