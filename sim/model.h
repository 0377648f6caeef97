// The compiled world: everything about a run that does not change while it
// runs, built once from a WorldSpec and shared, read-only, by every running
// state made from it (a run, its resets, its clones, a vector of
// environments). MuJoCo's mjModel is the pattern: the model holds the loaded
// vehicle models, their rigid-body mass matrices, the plugin libraries and
// each plugin's configuration (parameters, rate, owned DOFs, scope), the
// step and log schedule; sim/simulation.h holds the state (docs/architecture.md).
#ifndef FATHOM_SIM_MODEL_H_
#define FATHOM_SIM_MODEL_H_

#include <fathom/math/fossen.h>
#include <fathom/plugin.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/plugin_loader.h"
#include "sim/vehicle_model.h"
#include "sim/world_spec.h"

namespace fathom {

// One plugin element of the world file, resolved: its library, when it runs
// and what it owns. Instances are made from this by each running state.
struct PluginModel {
  PluginSpec spec;
  std::shared_ptr<const PluginLibrary> library;
  int vehicle = -1;          // index into Model::vehicles, -1 for a world plugin
  std::string scope;         // "<vehicle>/<name>" or "world/<name>": seeds and messages
  uint64_t period = 1;       // physics steps between updates (1/rate)
  int32_t owned[6] = {0, 0, 0, 0, 0, 0};  // controllers: DOFs X Y Z K M N it owns

  const fathom_plugin_desc& desc() const { return *library->desc; }
  int kind() const { return library->desc->kind; }
  // "plugin 'name' (file) of vehicle 'v'", for messages.
  std::string Label(const std::string& vehicle_name) const;
};

struct VehicleEntry {
  VehicleSpec spec;
  VehicleModel model;
  math::Matrix6d M_RB = math::Matrix6d::Zero();  // about the origin, body FRD
  fathom_vehicle_info info{};                     // what plugins are told (points into this entry)
  std::vector<PluginModel> plugins;               // in world-file order
  bool has_sensor = false;
  bool has_actuator = false;
};

class Model {
 public:
  // Loads every vehicle model and plugin library and validates the plugin
  // elements that can be checked without running them (kinds, DOF ownership,
  // the allocator rule). Throws InputError with file and line.
  static std::shared_ptr<const Model> Compile(const WorldSpec& spec, PluginLoader* loader);

  const WorldSpec& spec() const { return spec_; }
  const std::vector<VehicleEntry>& vehicles() const { return vehicles_; }
  const std::vector<PluginModel>& world_plugins() const { return world_plugins_; }
  uint64_t total_steps() const { return total_steps_; }  // steps to the duration; the run logs total_steps + 1 rows' worth
  uint64_t log_period() const { return log_period_; }    // physics steps per log row
  // Per-instance seed of a plugin for a world seed (stable per scope).
  static uint64_t InstanceSeed(uint64_t world_seed, const std::string& scope);
  // A fingerprint of what a saved state depends on (world, vehicles, plugins
  // and their parameters): RestoreState refuses bytes saved from another model.
  uint64_t fingerprint() const { return fingerprint_; }

  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

 private:
  Model() = default;
  WorldSpec spec_;
  std::vector<VehicleEntry> vehicles_;
  std::vector<PluginModel> world_plugins_;
  uint64_t total_steps_ = 0;
  uint64_t log_period_ = 1;
  uint64_t fingerprint_ = 0;
};

// The wrench component (0..5: X Y Z K M N) a DOF word of dofs="..." names
// ("u", "surge", "x", "X", "yaw", "heading", "N", ...), or -1.
int DofIndex(const std::string& dof);

}  // namespace fathom

#endif  // FATHOM_SIM_MODEL_H_
