// One plugin instance in one running state: the host side of plugin ABI v3.
// It validates the world file's parameters against the plugin's descriptor,
// creates and configures the instance, steps, resets and finishes it, and
// saves and restores its state (the plugin's bytes and the controller output
// the host holds for it). The callbacks of fathom_host land here and reach the
// rest of the simulation only through PluginEnvironment.
#ifndef FATHOM_SIM_PLUGIN_HOST_H_
#define FATHOM_SIM_PLUGIN_HOST_H_

#include <fathom/plugin.h>
#include <fathom/state.h>

#include <map>
#include <string>
#include <vector>

#include "sim/divisible.h"
#include "sim/model.h"

namespace fathom {

class Bus;

// What an instance may reach of the running state it belongs to.
class PluginEnvironment {
 public:
  // The bus a signal name refers to: the instance's vehicle's (vehicle >= 0),
  // else the world bus, or vehicle v's for "v/name" (then *name loses the
  // prefix). nullptr if there is none.
  virtual Bus* ResolveBus(int vehicle, std::string* name) = 0;
  // Adds a log column to a vehicle's log (a world plugin names it "v/column").
  // False if the name is taken or not allowed, or the log is already open.
  virtual bool AddLogColumn(int vehicle, const std::string& name, const double* value) = 0;
  // A metric for summary.json, under the vehicle (or "world") and the instance name.
  virtual void ReportMetric(int vehicle, const std::string& instance, const std::string& name, double value) = 0;
  // Whether warnings reach stderr (a clone's configure repeats its original's).
  virtual bool EchoWarnings() const = 0;

 protected:
  ~PluginEnvironment() = default;
};

class PluginInstance {
 public:
  // `world` outlives the instance; `seed` is the world seed.
  PluginInstance(const Model& model, const PluginModel& plugin, PluginEnvironment* env,
                 const fathom_world_info* world, uint64_t seed);
  ~PluginInstance();
  PluginInstance(const PluginInstance&) = delete;
  PluginInstance& operator=(const PluginInstance&) = delete;

  // Validates the parameters, creates and configures. Throws InputError.
  void Configure();
  // Throws PluginRuntimeError naming the plugin, the time and its errors.
  void Step(double t, uint64_t step);
  // The stage evaluation of an environment plugin (plugin ABI v3): the
  // intermediate state of step `step` at time t is on the bus. Throws
  // PluginRuntimeError.
  void Evaluate(double t, uint64_t step, int stage);
  // Evaluated at every stage: an environment plugin with `evaluate` that runs
  // every step. Otherwise its contribution is held over the step.
  bool evaluated_at_stages() const { return desc_->evaluate != nullptr && plugin_.period == 1; }
  // It asked for the bus signal "potential_energy": its force derives from
  // that potential (the energy ledger counts the potential's change instead
  // of its work).
  bool publishes_potential() const { return publishes_potential_; }
  // Back to right after Configure, with the per-instance seed of `world_seed`.
  // Throws PluginRuntimeError.
  void Reset(uint64_t world_seed);
  void Finish();
  // The instance's share of a saved state. LoadState throws InputError.
  void SaveState(StateWriter& out) const;
  void LoadState(StateReader& in);

  int kind() const { return plugin_.kind(); }
  // Whether it runs at `step` (step % period == 0, sim/divisible.h).
  bool Due(uint64_t step) const { return period_.Divides(step); }
  // The bus signals it was given (fathom_host::signal), each once, in the order first asked for.
  const std::vector<const double*>& signals() const { return signals_; }
  const double* wrench_out() const { return wrench_out_; }
  // Controllers, after each Step: the first time its output is nonzero on a
  // DOF it does not own (which never reaches the vehicle), warns once on
  // stderr naming the plugin, the DOFs and the dofs="..." that would own them.
  void WarnUnownedOutput(double t);
  const int32_t* owned() const { return plugin_.owned; }
  const PluginModel& plugin() const { return plugin_; }
  const std::string& Label() const { return label_; }

 private:
  void CheckType(const fathom_param_info& info, const ParamEntry& p) const;
  [[noreturn]] void ThrowErrors(const std::string& what);
  std::string RuntimeMessage(const std::string& what) const;
  void AddError(const char* key, int line, const std::string& message);
  // Calls f (a call into the plugin, returning its status) marked as
  // `callback` at time t (sim/plugin_call.h); anything it throws through the
  // C ABI becomes an error of this instance and status 1.
  template <class F>
  int32_t Call(const char* callback, double t, F&& f);

  static double* SignalCb(void* ctx, const char* name, int32_t size);
  static int32_t SignalSizeCb(void* ctx, const char* name);
  static int32_t LogColumnCb(void* ctx, const char* name, const double* value);
  static void MetricCb(void* ctx, const char* name, double value);
  static void ErrorCb(void* ctx, const char* key, int32_t line, const char* message);
  static void WarnCb(void* ctx, const char* message);
  static int32_t LinkCb(void* ctx, const char* link_name, fathom_link_info* out);
  static const char* JointChildCb(void* ctx, const char* joint_name);
  static const char* ModelBlockCb(void* ctx, int32_t index);
  static int32_t CollisionCb(void* ctx, int32_t index, fathom_shape_info* out);

  const Model& model_;
  const PluginModel& plugin_;
  const VehicleEntry* vehicle_;  // nullptr for a world plugin
  PluginEnvironment* env_;
  const fathom_plugin_desc* desc_;
  std::string label_;  // Label(), also what sim/plugin_call.h names while the instance runs
  fathom_host host_;
  void* self_ = nullptr;
  Divisor period_;  // plugin_.period
  std::vector<const double*> signals_;
  double wrench_out_[6] = {0, 0, 0, 0, 0, 0};  // controllers: the held output (running state)
  bool publishes_potential_ = false;
  bool warned_unowned_ = false;  // not running state: a reset or restore does not repeat the warning
  std::map<int, std::vector<double>> mesh_buffers_;
  std::vector<std::string> errors_;
  std::vector<std::string> error_prefixes_;
  mutable std::vector<unsigned char> scratch_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_PLUGIN_HOST_H_
