#include "sim/simulation.h"

#include <btBulletDynamicsCommon.h>
#include <fathom/marine/names.h>
#include <fathom/math/fossen.h>
#include <fathom/plugin.h>
#include <fathom/signals.h>
#include <fathom/state.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>

#include "sim/bus.h"
#include "sim/csv_log.h"
#include "sim/error.h"
#include "sim/frames.h"
#include "sim/physics_world.h"
#include "sim/plugin_host.h"
#include "sim/rigid_body.h"
#include "sim/sanity_bounds.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;
using math::Matrix6d;
using marine::kStateNames;

// Whether x[0..n) are all finite: a value is NaN or infinite exactly when its
// exponent bits are all set, and then adding one to the exponent field carries
// into the sign bit: four integer operations per value, no branch. One 8-byte
// load per value on purpose: the values were just stored one by one by the
// plugin, and a 16-byte vector load spanning two such stores cannot be
// forwarded from the store buffer (it waits for them: measured slower).
#if defined(__GNUC__) && !defined(__clang__)
__attribute__((optimize("no-tree-vectorize")))
#endif
inline bool AllFinite(const double* x, int n) {
  constexpr uint64_t kExponent = 0x7ff0000000000000ull, kExponentOne = 0x0010000000000000ull;
  uint64_t carry = 0;
  for (int i = 0; i < n; ++i) {
    uint64_t bits;
    std::memcpy(&bits, x + i, sizeof bits);
    carry |= (bits & kExponent) + kExponentOne;
  }
  return carry >> 63 == 0;
}

// A saved state starts with these, then the model's fingerprint.
constexpr char kStateMagic[8] = {'F', 'A', 'T', 'H', 'O', 'M', 'S', 'T'};
constexpr uint32_t kStateFormat = 2;  // 2: the energy ledger

}  // namespace

// One vehicle's share of the running state.
struct Simulation::VehicleRun {
  const VehicleEntry* entry = nullptr;
  std::unique_ptr<RigidBody> body;
  Bus bus;
  double* state = nullptr;
  double* state_meas = nullptr;
  double* tau = nullptr;
  double* wrench = nullptr;
  double* added_mass = nullptr;
  double* accel = nullptr;
  double* current = nullptr;
  double* ref = nullptr;
  double* ref_dot = nullptr;
  const double* cmd = nullptr;  // "thruster_cmd" when an allocator or actuator made it
  int cmd_size = 0;
  double* potential = nullptr;  // "potential_energy" when a plugin publishes it
  std::vector<std::unique_ptr<PluginInstance>> plugins;
  // The contributors to "wrench", in the order they add to it: [0] the held
  // actuator (or tau) wrench, then the world's environment plugins, then this
  // vehicle's. `c` is each one's contribution at the current step or stage.
  struct Source {
    PluginCall* call = nullptr;  // nullptr: actuators
    bool staged = false;               // evaluated at every RK4 stage
    double c[6] = {0, 0, 0, 0, 0, 0};
  };
  std::vector<Source> sources;
  // The vehicle's actuator plugins, for the RK4 stages: each one's
  // contribution at the step (held at the stages unless it is staged), and
  // the wrench they start from (tau without actuators, else zero, plus any
  // world actuator). Used only when some actuator is staged.
  struct Actuator {
    PluginCall* call = nullptr;
    bool staged = false;
    double c[6] = {0, 0, 0, 0, 0, 0};
  };
  std::vector<Actuator> actuators;
  bool actuators_staged = false;
  double actuator_base[6] = {0, 0, 0, 0, 0, 0};
  // This vehicle's plugins of each kind (phase), in order.
  std::vector<PluginCall*> phase[FATHOM_KIND_ENVIRONMENT + 1];
  EnergyLedger ledger;
  // The attitude of the state the step starts from (read with it; RK4's q0).
  Eigen::Matrix3d R0;
  // One RK4 step: the start (p0, q0 = R_NED_FRD as w x y z, nu0), the stage
  // state, the weighted sum of the stage derivatives, and the bus signals the
  // stages overwrite (put back afterwards).
  bool rk4 = false;
  bool in_contact = false;
  Eigen::Vector3d p0, p, dp_sum;
  Eigen::Vector4d q0, q, dq_sum;
  Eigen::Matrix3d Rq;  // R(q) of the stage state
  math::Vector6d nu0, nu, dnu_sum;
  double saved[12 + 6 + 6 + 36];
  double before[6];  // the wrench before an environment plugin runs (RunEnvironment)
  struct Column {
    std::string name;
    const double* value;
  };
  std::vector<Column> columns;
  CsvLog log;
  std::vector<double> row;
  // M_RB + M_A of this step (Observe forms it, the step factorises it).
  Matrix6d M;
  // (M_RB + M_RB') / 2, the matrix C_RB(nu) nu is built from (math::CoriolisForce).
  Matrix6d M_RB_sym;
  // The factorisation of the last M_RB + M_A (a cache: NaN = none yet).
  Matrix6d M_factored = Matrix6d::Constant(std::nan(""));
  Eigen::PartialPivLU<Matrix6d> lu;
  // The host-side ideal controller (SetExternalWrench / SetExternalThrust).
  bool ext_owned[6] = {false, false, false, false, false, false};
  double ext_tau[6] = {0, 0, 0, 0, 0, 0};
  std::vector<double> ext_cmd;  // empty: none
  double* thruster_cmd = nullptr;

  const std::string& name() const { return entry->spec.name; }
};

// One plugin instance in the call table, with the outputs checked after each
// of its calls: the signals its kind writes that it holds (a plugin writes a
// bus signal only through the pointer the host gave it), found once after
// configure (again if it asks for another signal later).
struct Simulation::PluginCall {
  PluginInstance* plugin = nullptr;
  struct Output {
    const double* x;
    int n;
    const char* signal;
    const char* const* names;  // nullptr: components by index
    const VehicleRun* vehicle;
    bool at_stages;  // also after a stage evaluation (not M_A: held over the step)
  };
  std::vector<Output> outputs;
  size_t signals_seen = 0;  // plugin->signals().size() when `outputs` were found
  bool controller = false;  // checked by its held wrench instead
};

// What plugin instances reach of this simulation.
class Simulation::Environment final : public PluginEnvironment {
 public:
  Environment(Simulation* sim, bool echo) : sim_(sim), echo_(echo) {}
  Bus* ResolveBus(int vehicle, std::string* name) override {
    if (vehicle >= 0) return &sim_->vehicles_[static_cast<size_t>(vehicle)]->bus;
    // World plugins reach a vehicle's bus as "vehicle/signal".
    const size_t slash = name->find('/');
    if (slash == std::string::npos) return sim_->world_bus_.get();
    const int v = Find(name->substr(0, slash));
    if (v < 0) return nullptr;
    *name = name->substr(slash + 1);
    return &sim_->vehicles_[static_cast<size_t>(v)]->bus;
  }
  bool AddLogColumn(int vehicle, const std::string& column, const double* value) override {
    std::string n = column;
    if (vehicle < 0) {
      const size_t slash = n.find('/');
      if (slash == std::string::npos || (vehicle = Find(n.substr(0, slash))) < 0) return false;
      n = n.substr(slash + 1);
    }
    VehicleRun& v = *sim_->vehicles_[static_cast<size_t>(vehicle)];
    for (const VehicleRun::Column& c : v.columns)
      if (c.name == n) return false;
    if (n.empty() || n.find_first_of(",\n\"") != std::string::npos || v.log.is_open()) return false;
    v.columns.push_back({n, value});
    return true;
  }
  void ReportMetric(int vehicle, const std::string& instance, const std::string& name, double value) override {
    const std::string scope = vehicle >= 0 ? sim_->vehicles_[static_cast<size_t>(vehicle)]->name() : "world";
    sim_->metrics_[scope][instance][name] = value;
  }
  bool EchoWarnings() const override { return echo_; }
  void set_echo(bool echo) { echo_ = echo; }

 private:
  int Find(const std::string& vehicle) const {
    for (size_t i = 0; i < sim_->vehicles_.size(); ++i)
      if (sim_->vehicles_[i]->name() == vehicle) return static_cast<int>(i);
    return -1;
  }
  Simulation* sim_;
  bool echo_;
};

Simulation::Simulation(const WorldSpec& spec, PluginLoader* loader) : model_(Model::Compile(spec, loader)) {
  seed_ = model_->spec().seed;
  Build(true);
}

Simulation::Simulation(std::shared_ptr<const Model> model) : Simulation(model, model->spec().seed) {}

Simulation::Simulation(std::shared_ptr<const Model> model, uint64_t seed) : Simulation(std::move(model), seed, true) {}

Simulation::Simulation(std::shared_ptr<const Model> model, uint64_t seed, bool echo_warnings)
    : model_(std::move(model)), seed_(seed) {
  Build(echo_warnings);
}

void Simulation::BuildBodies() {
  for (auto& v : vehicles_) v->body.reset();
  physics_ = std::make_unique<PhysicsWorld>();
  for (auto& v : vehicles_) {
    const VehicleSpec& vs = v->entry->spec;
    v->body = std::make_unique<RigidBody>(v->entry->model, physics_->world(), Eigen::Vector3d(vs.xyz.data()),
                                          Eigen::Vector3d(vs.rpy.data()), Eigen::Vector3d(vs.uvw.data()),
                                          Eigen::Vector3d(vs.pqr.data()));
    if (vs.planar) v->body->MakePlanar();
    if (!model_->spec().contacts) v->body->DisableContacts();
  }
}

void Simulation::Build(bool echo_warnings) {
  const WorldSpec& w = model_->spec();
  env_ = std::make_unique<Environment>(this, echo_warnings);
  log_period_ = Divisor(model_->log_period());
  world_bus_ = std::make_unique<Bus>();
  world_info_.name = w.name.c_str();
  world_info_.world_path = w.path.c_str();
  world_info_.step = w.step;
  world_info_.duration = w.duration;
  world_info_.gravity = w.gravity;
  world_info_.water_density = w.water_density;
  world_info_.seed = seed_;

  for (const VehicleEntry& entry : model_->vehicles()) {
    auto v = std::make_unique<VehicleRun>();
    v->entry = &entry;
    v->M_RB_sym = 0.5 * (entry.M_RB + entry.M_RB.transpose());
    v->state = v->bus.Get(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    v->state_meas = v->bus.Get(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    v->ref = v->bus.Get(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    v->ref_dot = v->bus.Get(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);
    v->tau = v->bus.Get(FATHOM_SIG_TAU, 6);
    v->wrench = v->bus.Get(FATHOM_SIG_WRENCH, 6);
    v->added_mass = v->bus.Get(FATHOM_SIG_ADDED_MASS, 36);
    v->accel = v->bus.Get(FATHOM_SIG_ACCEL, 6);
    v->current = v->bus.Get(FATHOM_SIG_CURRENT, 6);
    v->columns.push_back({"t", &time_});
    for (int i = 0; i < FATHOM_STATE_SIZE; ++i) v->columns.push_back({kStateNames[i], v->state + i});
    for (int k = 0; k < 6; ++k) v->columns.push_back({std::string("tau_") + marine::kWrenchNames[k], v->tau + k});
    vehicles_.push_back(std::move(v));
  }
  BuildBodies();
  for (auto& v : vehicles_) {
    v->body->ReadState(v->state);
    std::memcpy(v->state_meas, v->state, sizeof(double) * FATHOM_STATE_SIZE);
  }
  for (const auto& v : vehicles_) vehicle_names_.push_back(v->name().c_str());
  world_info_.num_vehicles = static_cast<int32_t>(vehicle_names_.size());
  world_info_.vehicle_names = vehicle_names_.data();

  for (size_t i = 0; i < vehicles_.size(); ++i)
    for (const PluginModel& pm : model_->vehicles()[i].plugins)
      vehicles_[i]->plugins.push_back(std::make_unique<PluginInstance>(*model_, pm, env_.get(), &world_info_, seed_));
  for (const PluginModel& pm : model_->world_plugins())
    world_plugins_.push_back(std::make_unique<PluginInstance>(*model_, pm, env_.get(), &world_info_, seed_));
  // Configure after every vehicle exists, so world plugins can reach them.
  // Actuators go first: they publish the thruster geometry allocators read.
  for (auto& p : world_plugins_) p->Configure();
  for (auto& v : vehicles_) {
    for (auto& p : v->plugins)
      if (p->kind() == FATHOM_KIND_ACTUATOR) p->Configure();
    for (auto& p : v->plugins)
      if (p->kind() != FATHOM_KIND_ACTUATOR) p->Configure();
  }
  // The call table, in the order the phases run them.
  const auto add_call = [&](PluginInstance* p, std::vector<PluginCall*>* phase) {
    calls_.push_back(std::make_unique<PluginCall>());
    calls_.back()->plugin = p;
    calls_.back()->controller = p->kind() == FATHOM_KIND_CONTROLLER;
    if (p->kind() >= FATHOM_KIND_SENSOR && p->kind() <= FATHOM_KIND_ENVIRONMENT) phase[p->kind()].push_back(calls_.back().get());
  };
  for (auto& p : world_plugins_) add_call(p.get(), world_phase_);
  for (auto& v : vehicles_)
    for (auto& p : v->plugins) add_call(p.get(), v->phase);
  StateWriter out(&configured_buses_);
  world_bus_->Save(out);
  for (const auto& v : vehicles_) v->bus.Save(out);

  // The wrench's contributors, for the RK4 stages and the energy ledger.
  for (auto& v : vehicles_) {
    std::vector<EnergyLedger::Source> roles{{"actuators", EnergyLedger::Role::kActuators}};
    v->sources.assign(1, VehicleRun::Source{});
    const auto add = [&](PluginCall* c) {
      PluginInstance* p = c->plugin;
      VehicleRun::Source src;
      src.call = c;
      src.staged = spec().integrator == WorldSpec::Integrator::kRk4 && p->evaluated_at_stages();
      v->sources.push_back(src);
      const bool mine = p->plugin().vehicle >= 0;
      roles.push_back({p->plugin().spec.name, mine && p->publishes_potential() ? EnergyLedger::Role::kConservative
                                              : std::string(p->plugin().desc().name) == "hydrodynamics"
                                                  ? EnergyLedger::Role::kDamping
                                                  : EnergyLedger::Role::kDisturbance});
    };
    for (PluginCall* c : world_phase_[FATHOM_KIND_ENVIRONMENT]) add(c);
    for (PluginCall* c : v->phase[FATHOM_KIND_ENVIRONMENT]) add(c);
    for (PluginCall* c : v->phase[FATHOM_KIND_ACTUATOR]) {
      VehicleRun::Actuator a;
      a.call = c;
      a.staged = spec().integrator == WorldSpec::Integrator::kRk4 && c->plugin->evaluated_at_stages();
      v->actuators_staged = v->actuators_staged || a.staged;
      v->actuators.push_back(a);
    }
    v->potential = v->bus.Size(FATHOM_SIG_POTENTIAL) == 1 ? v->bus.Get(FATHOM_SIG_POTENTIAL, 1) : nullptr;
    v->cmd_size = std::max(0, v->bus.Size("thruster_cmd"));
    v->cmd = v->cmd_size > 0 ? v->bus.Get("thruster_cmd", v->cmd_size) : nullptr;
    v->ledger = EnergyLedger(std::move(roles));
  }
  for (auto& c : calls_) FindOutputs(*c);
}

Simulation::~Simulation() {
  try {
    CloseLogs();
  } catch (const OutputError&) {
    // Reported by the run's own FlushLogs; a destructor cannot.
  }
  // Plugin instances before the buses they point into.
  world_plugins_.clear();
  for (auto& v : vehicles_) v->plugins.clear();
}

double Simulation::time() const { return static_cast<double>(step_) * spec().step; }
const std::string& Simulation::vehicle_name(int i) const { return vehicles_[static_cast<size_t>(i)]->name(); }
const double* Simulation::state(int i) const { return vehicles_[static_cast<size_t>(i)]->state; }
const EnergyLedger& Simulation::energy(int i) const { return vehicles_[static_cast<size_t>(i)]->ledger; }
const double* Simulation::signal(int i, const std::string& name) const {
  Bus& bus = vehicles_[static_cast<size_t>(i)]->bus;
  const int n = bus.Size(name);
  return n < 0 ? nullptr : bus.Get(name, n);
}
int Simulation::signal_size(int i, const std::string& name) const {
  return vehicles_[static_cast<size_t>(i)]->bus.Size(name);
}
std::vector<std::string> Simulation::log_columns(int i) const {
  std::vector<std::string> out;
  for (const auto& c : vehicles_[static_cast<size_t>(i)]->columns) out.push_back(c.name);
  return out;
}

void Simulation::OpenLogs(const std::string& dir) {
  for (auto& v : vehicles_) {
    std::vector<std::string> names;
    for (const auto& c : v->columns) names.push_back(c.name);
    v->log.Open((fs::path(dir) / (v->name() + ".csv")).string(), names);
    v->row.resize(names.size());
  }
}

void Simulation::FlushLogs() {
  for (auto& v : vehicles_) v->log.Flush();
}

void Simulation::CloseLogs() {
  for (auto& v : vehicles_) v->log.Close();
}

void Simulation::Reset(uint64_t seed) {
  CloseLogs();
  ResetTo(seed);
}

void Simulation::ResetTo(uint64_t seed) {
  seed_ = seed;
  world_info_.seed = seed;
  step_ = 0;
  time_ = 0.0;
  finished_ = false;
  metrics_.clear();
  BuildBodies();
  StateReader in(configured_buses_.data(), configured_buses_.size());
  bool ok = world_bus_->Load(in);
  for (auto& v : vehicles_) {
    ok = ok && v->bus.Load(in);
    v->M_factored.setConstant(std::nan(""));
    v->ledger = EnergyLedger(v->ledger.sources());
    for (auto& src : v->sources) std::fill(std::begin(src.c), std::end(src.c), 0.0);
  }
  if (!ok) throw std::logic_error("Simulation::Reset: the configured buses did not read back");
  for (auto& p : world_plugins_) p->Reset(seed);
  for (auto& v : vehicles_)
    for (auto& p : v->plugins) p->Reset(seed);
}

std::unique_ptr<Simulation> Simulation::Clone() const {
  // Configured like this one (its warnings were shown already), then given this state.
  // A fresh object: nothing to keep if the bytes failed, so Load without RestoreState's backup.
  std::unique_ptr<Simulation> c(new Simulation(model_, seed_, false));
  c->Load(SaveState());
  for (size_t i = 0; i < vehicles_.size(); ++i) {
    const VehicleRun& from = *vehicles_[i];
    VehicleRun& to = *c->vehicles_[i];
    std::copy(from.ext_owned, from.ext_owned + 6, to.ext_owned);
    std::copy(from.ext_tau, from.ext_tau + 6, to.ext_tau);
    to.ext_cmd = from.ext_cmd;
    to.thruster_cmd = to.ext_cmd.empty() ? nullptr : to.bus.Get("thruster_cmd", static_cast<int>(to.ext_cmd.size()));
  }
  return c;
}

void Simulation::SetExternalWrench(int i, const bool owned[6], const double tau[6]) {
  VehicleRun& v = *vehicles_[static_cast<size_t>(i)];
  std::copy(owned, owned + 6, v.ext_owned);
  std::copy(tau, tau + 6, v.ext_tau);
}

bool Simulation::SetExternalThrust(int i, const double* cmd, int n) {
  VehicleRun& v = *vehicles_[static_cast<size_t>(i)];
  if (n <= 0 || v.bus.Size("thruster_cmd") != n) return false;
  v.thruster_cmd = v.bus.Get("thruster_cmd", n);
  v.ext_cmd.assign(cmd, cmd + n);
  return true;
}

void Simulation::CurrentState(int i, double out[12]) const {
  const VehicleRun& v = *vehicles_[static_cast<size_t>(i)];
  v.body->ReadState(out);
  if (v.entry->spec.planar) {  // as Step() projects it
    out[FATHOM_Z] = v.entry->spec.xyz[2];
    out[FATHOM_ROLL] = out[FATHOM_PITCH] = 0.0;
    out[FATHOM_W] = out[FATHOM_P] = out[FATHOM_Q] = 0.0;
  }
}

void Simulation::ClearExternal(int i) {
  VehicleRun& v = *vehicles_[static_cast<size_t>(i)];
  std::fill(v.ext_owned, v.ext_owned + 6, false);
  v.ext_cmd.clear();
  v.thruster_cmd = nullptr;
}

std::vector<unsigned char> Simulation::SaveState() const {
  std::vector<unsigned char> bytes;
  StateWriter out(&bytes);
  out(kStateMagic, kStateFormat, model_->fingerprint(), seed_, step_, time_, finished_, metrics_);
  world_bus_->Save(out);
  for (const auto& p : world_plugins_) p->SaveState(out);
  for (const auto& v : vehicles_) {
    v->body->SaveState(out);
    v->bus.Save(out);
    for (const auto& p : v->plugins) p->SaveState(out);
    const_cast<EnergyLedger&>(v->ledger).State(out);
    for (const auto& src : v->sources) out(src.c);  // held contributions of rated plugins
  }
  return bytes;
}

void Simulation::RestoreState(const std::vector<unsigned char>& bytes) {
  // Bytes that fail part-way leave this state as it was.
  const std::vector<unsigned char> before = SaveState();
  try {
    Load(bytes);
  } catch (...) {
    Load(before);
    throw;
  }
}

void Simulation::Load(const std::vector<unsigned char>& bytes) {
  StateReader in(bytes.data(), bytes.size());
  char magic[8] = {};
  uint32_t format = 0;
  uint64_t fingerprint = 0;
  in(magic, format, fingerprint);
  if (!in.ok() || std::memcmp(magic, kStateMagic, sizeof magic) != 0)
    throw InputError("saved state: not a fathom simulation state");
  if (format != kStateFormat)
    throw InputError("saved state: format " + std::to_string(format) + ", this fathom reads format " +
                     std::to_string(kStateFormat));
  if (fingerprint != model_->fingerprint())
    throw InputError("saved state: it was saved from another world (other vehicles, plugins or parameters) than " +
                     spec().path);
  uint64_t seed = 0, step = 0;
  double time = 0.0;
  bool finished = false;
  std::map<std::string, std::map<std::string, std::map<std::string, double>>> metrics;
  in(seed, step, time, finished, metrics);
  if (!in.ok()) throw InputError("saved state: truncated");
  // Saved with another seed: what plugins derived from the seed at configure
  // (not part of their running state) must be that seed's.
  if (seed != seed_) ResetTo(seed);
  // A fresh Bullet world (no stale contact cache), then the saved bodies.
  BuildBodies();
  bool ok = world_bus_->Load(in);
  for (auto& p : world_plugins_) p->LoadState(in);
  for (auto& v : vehicles_) {
    ok = ok && v->body->LoadState(in) && v->bus.Load(in);
    if (!ok) break;
    for (auto& p : v->plugins) p->LoadState(in);
    v->ledger.State(in);
    for (auto& src : v->sources) in(src.c);
    ok = in.ok();
    v->M_factored.setConstant(std::nan(""));
  }
  if (!ok || !in.done()) throw InputError("saved state: the buses or bodies do not match this world, or it is truncated");
  seed_ = seed;
  world_info_.seed = seed;
  step_ = step;
  time_ = time;
  finished_ = finished;
  metrics_ = std::move(metrics);
}

void Simulation::CheckFinite(const VehicleRun& v) const {
  for (int i = 0; i < FATHOM_STATE_SIZE; ++i) {
    const double x = v.state[i];
    const double bound = i < 3 ? kMaxPosition : i < 6 ? INFINITY : i < 9 ? kMaxLinearVelocity : kMaxAngularVelocity;
    if (!std::isfinite(x) || std::fabs(x) > bound) {
      char buf[256];
      if (!std::isfinite(x))
        std::snprintf(buf, sizeof buf, "vehicle '%s': %s is %s at t=%.6g s", v.name().c_str(), kStateNames[i],
                      std::isnan(x) ? "NaN" : "infinite", time());
      else
        std::snprintf(buf, sizeof buf, "vehicle '%s': |%s| = %.6g exceeds the sanity bound %.6g at t=%.6g s",
                      v.name().c_str(), kStateNames[i], std::fabs(x), bound, time());
      throw DivergedError(buf);
    }
  }
}

void Simulation::RunPhase(int kind) {
  const double t = time();
  for (PluginCall* c : world_phase_[kind])
    if (c->plugin->Due(step_)) {
      c->plugin->Step(t, step_);
      CheckOutputs(*c, t);
    }
  if (kind == FATHOM_KIND_CONTROLLER && controller_hook_) controller_hook_(t, step_);
  for (auto& v : vehicles_) {
    if (kind == FATHOM_KIND_ACTUATOR && v->actuators_staged) {
      // Each actuator's contribution, for the RK4 stages (RunEnvironment).
      std::memcpy(v->actuator_base, v->wrench, sizeof v->actuator_base);
      for (auto& a : v->actuators) {
        std::memcpy(v->before, v->wrench, sizeof v->before);
        if (a.call->plugin->Due(step_)) {
          a.call->plugin->Step(t, step_);
          CheckOutputs(*a.call, t);
        }
        for (int k = 0; k < 6; ++k) a.c[k] = v->wrench[k] - v->before[k];
      }
      continue;
    }
    for (PluginCall* c : v->phase[kind])
      if (c->plugin->Due(step_)) {
        c->plugin->Step(t, step_);
        CheckOutputs(*c, t);
        if (kind == FATHOM_KIND_CONTROLLER) c->plugin->WarnUnownedOutput(t);
      }
    if (kind == FATHOM_KIND_CONTROLLER) {
      // Owned DOFs of every controller into "tau" (zero-order hold between updates).
      for (const PluginCall* c : v->phase[FATHOM_KIND_CONTROLLER])
        for (int k = 0; k < 6; ++k)
          if (c->plugin->owned()[k]) v->tau[k] = c->plugin->wrench_out()[k];
      // Then the host-side ideal controller's DOFs, over the plugins'.
      for (int k = 0; k < 6; ++k)
        if (v->ext_owned[k]) v->tau[k] = v->ext_tau[k];
    }
    if (kind == FATHOM_KIND_ALLOCATOR && v->thruster_cmd)
      std::copy(v->ext_cmd.begin(), v->ext_cmd.end(), v->thruster_cmd);
  }
}

bool Simulation::Step() {
  const uint64_t total = total_steps();
  if (step_ > total) return false;
  time_ = time();
  const bool last = step_ == total;
  for (auto& v : vehicles_) {
    v->body->ReadState(v->state, &v->p0, &v->R0, &v->nu0);
    if (v->entry->spec.planar) {
      // ProjectPlanar keeps the body on its plane after every step; the
      // planar state is exactly level at its depth.
      v->state[FATHOM_Z] = v->entry->spec.xyz[2];
      v->state[FATHOM_ROLL] = v->state[FATHOM_PITCH] = 0.0;
      v->state[FATHOM_W] = v->state[FATHOM_P] = v->state[FATHOM_Q] = 0.0;
    }
    CheckFinite(*v);
    if (!v->entry->has_sensor) std::memcpy(v->state_meas, v->state, sizeof(double) * FATHOM_STATE_SIZE);
  }
  RunPhase(FATHOM_KIND_SENSOR);
  RunPhase(FATHOM_KIND_GUIDANCE);
  RunPhase(FATHOM_KIND_CONTROLLER);
  RunPhase(FATHOM_KIND_ALLOCATOR);
  for (auto& v : vehicles_)
    for (int k = 0; k < 6; ++k) v->wrench[k] = v->entry->has_actuator ? 0.0 : v->tau[k];
  RunPhase(FATHOM_KIND_ACTUATOR);
  RunEnvironment(time(), 1);
  for (auto& v : vehicles_) Observe(*v);
  // Record: the state at t with everything computed for the step that starts at t.
  if (log_period_.Divides(step_))
    for (auto& v : vehicles_) {
      if (!v->log.is_open()) continue;
      for (size_t i = 0; i < v->columns.size(); ++i) v->row[i] = *v->columns[i].value;
      v->log.Row(v->row.data(), v->row.size());
    }
  if (last) {
    ++step_;
    Finish();
    return false;
  }
  const double h = spec().step;
  MarkContacts();
  bool any_rk4 = false;
  for (auto& v : vehicles_) {
    // (M_RB + M_A) nu_dot = tau_ext - C_RB(nu) nu; M_A and the hydrodynamic
    // forces come from the environment plugins through the bus.
    const Matrix6d& M = v->M;  // formed by Observe from this step's M_A
    if (!(M.array() == v->M_factored.array()).all()) {
      v->lu.compute(M);
      v->M_factored = M;
      if (!(std::fabs(v->lu.determinant()) > 0.0))
        throw DivergedError("vehicle '" + v->name() + "': the mass matrix M_RB + M_A is singular");
    }
    const math::Vector6d nu = Eigen::Map<const math::Vector6d>(v->state + 6);
    const math::Vector6d nu_dot = Acceleration(*v, nu, v->wrench);
    Eigen::Map<math::Vector6d>(v->accel) = nu_dot;
    v->rk4 = spec().integrator == WorldSpec::Integrator::kRk4 && !v->in_contact;
    if (v->rk4) {
      any_rk4 = true;
      continue;
    }
    // Euler: Bullet realises nu_dot over the step; the work of each source by
    // the left rectangle rule (the method's own quadrature).
    for (size_t i = 0; i < v->sources.size(); ++i)
      v->ledger.AddWork(i, h * nu.dot(Eigen::Map<const math::Vector6d>(v->sources[i].c)));
    if (v->in_contact) v->ledger.CountContactStep();
    v->body->ApplyAcceleration(nu_dot, nu);
  }
  if (any_rk4) IntegrateRk4(h);
  // Bullet steps when some vehicle takes the Euler step (its integrator, or a
  // contact). When every vehicle is free-floating and integrated by RK4, a
  // Bullet step would only move them without forces before they are
  // overwritten, so it is skipped: collision detection for the next step is
  // MarkContacts' broad phase at the new poses.
  bool any_euler = false;
  for (const auto& v : vehicles_) any_euler = any_euler || !v->rk4;
  if (any_euler) {
    SyncBodies();
    physics_->world()->stepSimulation(h, 0);
  }
  for (auto& v : vehicles_) {
    // RK4 vehicles: their state is fathom's (Bullet, if it stepped, moved them without forces).
    if (v->rk4) v->body->WritePose(v->p, frames::RotationFromQuaternion(v->q), v->nu);
    if (v->entry->spec.planar) v->body->ProjectPlanar();
  }
  ++step_;
  return true;
}

math::Vector6d Simulation::Acceleration(const VehicleRun& v, const math::Vector6d& nu, const double* wrench) const {
  const math::Vector6d rhs = Eigen::Map<const math::Vector6d>(wrench) - math::CoriolisForceSym(v.M_RB_sym, nu);
  math::Vector6d nu_dot = v.lu.solve(rhs);
  if (v.entry->spec.planar) {
    // Thesis eq. 3.16: the planar restriction drops heave, roll and pitch. With
    // w = p = q = 0 the surge, sway and yaw rows of the 6x6 system then solve
    // the 3x3 block of M exactly.
    const int keep[3] = {0, 1, 5};
    Eigen::Matrix3d M3;
    Eigen::Vector3d r3;
    for (int i = 0; i < 3; ++i) {
      r3[i] = rhs[keep[i]];
      for (int j = 0; j < 3; ++j) M3(i, j) = v.M_factored(keep[i], keep[j]);
    }
    const Eigen::Vector3d a3 = M3.partialPivLu().solve(r3);
    nu_dot.setZero();
    for (int i = 0; i < 3; ++i) nu_dot[keep[i]] = a3[i];
  }
  return nu_dot;
}

void Simulation::FindOutputs(PluginCall& c) const {
  const PluginInstance& p = *c.plugin;
  c.outputs.clear();
  c.signals_seen = p.signals().size();
  const auto add = [&](const VehicleRun& v, const double* x, int n, const char* signal, const char* const* names,
                       bool at_stages) {
    for (const double* held : p.signals())
      if (held == x) {
        c.outputs.push_back({x, n, signal, names, &v, at_stages});
        return;
      }
  };
  // A vehicle plugin writes only its vehicle's signals; a world plugin may write any.
  const size_t first = p.plugin().vehicle >= 0 ? static_cast<size_t>(p.plugin().vehicle) : 0;
  const size_t last = p.plugin().vehicle >= 0 ? first + 1 : vehicles_.size();
  for (size_t i = first; i < last; ++i) {
    const VehicleRun& v = *vehicles_[i];
    switch (p.kind()) {
      case FATHOM_KIND_SENSOR: add(v, v.state_meas, FATHOM_STATE_SIZE, "state_meas", kStateNames.data(), true); break;
      case FATHOM_KIND_GUIDANCE:
        add(v, v.ref, FATHOM_STATE_SIZE, "ref", kStateNames.data(), true);
        add(v, v.ref_dot, FATHOM_STATE_SIZE, "ref_dot", kStateNames.data(), true);
        break;
      case FATHOM_KIND_ALLOCATOR:
        if (v.cmd) add(v, v.cmd, v.cmd_size, "thruster_cmd", nullptr, true);
        break;
      case FATHOM_KIND_ACTUATOR: add(v, v.wrench, 6, "wrench", marine::kWrenchNames.data(), true); break;
      case FATHOM_KIND_ENVIRONMENT:
        add(v, v.wrench, 6, "wrench", marine::kWrenchNames.data(), true);
        add(v, v.current, 6, "current", nullptr, true);
        add(v, v.added_mass, 36, "added_mass", nullptr, false);  // stages hold M_A
        break;
      default: break;
    }
  }
}

void Simulation::CheckOutputs(PluginCall& c, double t, const char* when) {
  const PluginInstance& p = *c.plugin;
  // The common case (all finite) without a branch per value; the message
  // only when something is not.
  bool finite = true;
  if (c.controller) {
    for (int k = 0; k < 6; ++k) finite = finite && (!p.owned()[k] || std::isfinite(p.wrench_out()[k]));
  } else {
    if (c.signals_seen != p.signals().size()) FindOutputs(c);  // it asked for a signal after configure
    const bool at_step = *when == '\0';
    for (const PluginCall::Output& o : c.outputs) finite = finite && (!(at_step || o.at_stages) || AllFinite(o.x, o.n));
  }
  if (!finite) ReportOutputs(c, t, when);
}

void Simulation::ReportOutputs(const PluginCall& c, double t, const char* when) const {
  const PluginInstance& p = *c.plugin;
  const auto fail = [&](const std::string& where, double x) {
    char buf[96];
    std::snprintf(buf, sizeof buf, " at t=%.9g s", t);
    throw PluginRuntimeError(spec().path + ": " + p.Label() + " wrote " + (std::isnan(x) ? "NaN" : "an infinite value") +
                             " to " + where + when + buf + " (every plugin output must be finite)");
  };
  if (c.controller) {
    for (int k = 0; k < 6; ++k)
      if (p.owned()[k] && !std::isfinite(p.wrench_out()[k]))
        fail(std::string("its wrench ") + marine::kWrenchNames[k], p.wrench_out()[k]);
  }
  const bool at_step = *when == '\0';
  for (const PluginCall::Output& o : c.outputs) {
    if (c.controller || !(at_step || o.at_stages)) continue;
    for (int i = 0; i < o.n; ++i)
      if (!std::isfinite(o.x[i]))
        fail(std::string(o.signal) + " " + (o.names ? o.names[i] : std::to_string(i)) + " of vehicle '" +
                 o.vehicle->name() + "'",
             o.x[i]);
  }
  throw std::logic_error("Simulation::ReportOutputs: every output of " + p.Label() + " is finite");
}

void Simulation::RunEnvironment(double t, int stage) {
  // Stage 1 is phase 7 of the step (every vehicle): each plugin due this step
  // runs, and what it adds to each vehicle's wrench is recorded as its source's
  // contribution c; a plugin with a rate that is not due holds its last c
  // (part of the running state). Stages 2-4 are the RK4 stages (RK4 vehicles
  // only): the wrench starts from the held actuator wrench, the staged plugins
  // are evaluated at the stage state on the bus, the others' c are held.
  const bool at_step = stage == 1;
  const auto active = [&](const VehicleRun& v) { return at_step || v.rk4; };
  for (auto& v : vehicles_) {
    if (!active(*v)) continue;
    if (at_step) {
      std::memcpy(v->sources[0].c, v->wrench, sizeof v->sources[0].c);
      if (v->potential) *v->potential = 0.0;  // publishers add theirs
    } else if (v->actuators_staged) {
      // The actuators at the stage: staged ones evaluated, the others held.
      std::memcpy(v->wrench, v->actuator_base, sizeof v->actuator_base);
      for (const auto& a : v->actuators) {
        if (a.staged) {
          a.call->plugin->Evaluate(t, step_, stage);
          CheckOutputs(*a.call, t, " in a stage evaluation");
        } else {
          for (int k = 0; k < 6; ++k) v->wrench[k] += a.c[k];
        }
      }
      std::memcpy(v->sources[0].c, v->wrench, sizeof v->sources[0].c);
    } else {
      std::memcpy(v->wrench, v->sources[0].c, sizeof v->sources[0].c);
    }
  }
  const auto run = [&](PluginCall& c) {
    if (at_step) {
      c.plugin->Step(t, step_);
      CheckOutputs(c, t);
    } else {
      c.plugin->Evaluate(t, step_, stage);
      CheckOutputs(c, t, " in a stage evaluation");
    }
  };
  // Source i of v after p ran (fresh) or held.
  const auto account = [](VehicleRun& v, size_t i, bool fresh) {
    double* c = v.sources[i].c;
    for (int k = 0; k < 6; ++k) {
      if (fresh)
        c[k] = v.wrench[k] - v.before[k];
      else
        v.wrench[k] += c[k];
    }
  };
  size_t j = 1;  // the first world plugin's source
  for (PluginCall* c : world_phase_[FATHOM_KIND_ENVIRONMENT]) {
    // A stage happens only with an RK4 vehicle, so vehicles_[0] exists then.
    const bool fresh = at_step ? c->plugin->Due(step_) : vehicles_[0]->sources[j].staged;
    for (auto& v : vehicles_)
      if (active(*v)) std::memcpy(v->before, v->wrench, sizeof v->before);
    if (fresh) run(*c);
    for (auto& v : vehicles_)
      if (active(*v)) account(*v, j, fresh);
    ++j;
  }
  for (auto& v : vehicles_) {
    if (!active(*v)) continue;
    size_t i = j;
    for (PluginCall* c : v->phase[FATHOM_KIND_ENVIRONMENT]) {
      const bool fresh = at_step ? c->plugin->Due(step_) : v->sources[i].staged;
      std::memcpy(v->before, v->wrench, sizeof v->before);
      if (fresh) run(*c);
      account(*v, i, fresh);
      ++i;
    }
  }
}

void Simulation::IntegrateRk4(double h) {
  // Classical RK4 on y = (p_NED, q, nu), q the unit quaternion of R_NED_FRD:
  //   p_dot = R(q) v,  q_dot = 1/2 q (x) [0; omega],  nu_dot = M^-1 (wrench(y, t) - C_RB(nu) nu).
  // Stage 1 is the step itself (the environment was evaluated at y0 in phase 7).
  static constexpr double kA[4] = {0.0, 0.5, 0.5, 1.0};
  static constexpr double kB[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  const double t = time();
  // R = R(v.q) (the caller forms it once per stage).
  const auto derivative = [](const VehicleRun& v, const Eigen::Matrix3d& R, const Eigen::Vector3d& lin,
                             Eigen::Vector3d* dp, Eigen::Vector4d* dq) {
    const Eigen::Vector3d w = v.nu.tail<3>();
    const Eigen::Vector4d& q = v.q;  // w x y z
    *dp = R * lin;
    *dq = 0.5 * Eigen::Vector4d(-q[1] * w[0] - q[2] * w[1] - q[3] * w[2], q[0] * w[0] + q[2] * w[2] - q[3] * w[1],
                                q[0] * w[1] + q[3] * w[0] - q[1] * w[2], q[0] * w[2] + q[1] * w[1] - q[2] * w[0]);
  };
  for (auto& v : vehicles_) {
    // Every vehicle's signals the stages overwrite (world plugins write to all of them).
    double* s = v->saved;
    std::memcpy(s, v->state, 12 * sizeof(double));
    std::memcpy(s + 12, v->wrench, 6 * sizeof(double));
    std::memcpy(s + 18, v->current, 6 * sizeof(double));
    std::memcpy(s + 24, v->added_mass, 36 * sizeof(double));
    if (!v->rk4) continue;
    // p0, R0, nu0: read with the state at the start of Step (nothing moved the body since).
    const Eigen::Quaterniond q(v->R0);
    v->q0 = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    if (v->entry->spec.planar) v->nu0[FATHOM_W - 6] = v->nu0[FATHOM_P - 6] = v->nu0[FATHOM_Q - 6] = 0.0;
    v->p = v->p0;
    v->q = v->q0;
    v->nu = v->nu0;
    // Stage 1.
    Eigen::Vector3d dp;
    Eigen::Vector4d dq;
    derivative(*v, frames::RotationFromQuaternion(v->q), v->nu.head<3>(), &dp, &dq);
    const math::Vector6d dnu = Eigen::Map<const math::Vector6d>(v->accel);
    v->dp_sum = kB[0] * dp;
    v->dq_sum = kB[0] * dq;
    v->dnu_sum = kB[0] * dnu;
    for (size_t i = 0; i < v->sources.size(); ++i)
      v->ledger.AddWork(i, h * kB[0] * v->nu.dot(Eigen::Map<const math::Vector6d>(v->sources[i].c)));
    // Stage 2's state.
    v->p = v->p0 + h * kA[1] * dp;
    v->q = v->q0 + h * kA[1] * dq;
    v->nu = v->nu0 + h * kA[1] * dnu;
  }
  for (int stage = 2; stage <= 4; ++stage) {
    for (auto& v : vehicles_) {
      if (!v->rk4) continue;
      // The stage state on the bus, as the host reads a state (planar: level at its depth).
      v->Rq = frames::RotationFromQuaternion(v->q);
      const Eigen::Vector3d rpy = frames::RpyFromRotation(v->Rq);
      for (int k = 0; k < 3; ++k) {
        v->state[k] = v->p[k];
        v->state[3 + k] = rpy[k];
      }
      for (int k = 0; k < 6; ++k) v->state[6 + k] = v->nu[k];
      if (v->entry->spec.planar) {
        v->state[FATHOM_Z] = v->entry->spec.xyz[2];
        v->state[FATHOM_ROLL] = v->state[FATHOM_PITCH] = 0.0;
      }
    }
    RunEnvironment(t + kA[stage - 1] * h, stage);
    for (auto& v : vehicles_) {
      if (!v->rk4) continue;
      Eigen::Vector3d dp;
      Eigen::Vector4d dq;
      derivative(*v, v->Rq, v->nu.head<3>(), &dp, &dq);  // v->q is the stage's still
      const math::Vector6d dnu = Acceleration(*v, v->nu, v->wrench);
      const double b = kB[stage - 1];
      v->dp_sum += b * dp;
      v->dq_sum += b * dq;
      v->dnu_sum += b * dnu;
      for (size_t i = 0; i < v->sources.size(); ++i)
        v->ledger.AddWork(i, h * b * v->nu.dot(Eigen::Map<const math::Vector6d>(v->sources[i].c)));
      if (stage < 4) {
        const double a = kA[stage];
        v->p = v->p0 + h * a * dp;
        v->q = v->q0 + h * a * dq;
        v->nu = v->nu0 + h * a * dnu;
      }
    }
  }
  for (auto& v : vehicles_) {
    const double* s = v->saved;
    std::memcpy(v->state, s, 12 * sizeof(double));
    std::memcpy(v->wrench, s + 12, 6 * sizeof(double));
    std::memcpy(v->current, s + 18, 6 * sizeof(double));
    std::memcpy(v->added_mass, s + 24, 36 * sizeof(double));
    if (!v->rk4) continue;
    v->p = v->p0 + h * v->dp_sum;
    v->q = (v->q0 + h * v->dq_sum).normalized();
    v->nu = v->nu0 + h * v->dnu_sum;
  }
}

void Simulation::SyncBodies() {
  for (auto& v : vehicles_) v->body->Sync();
}

void Simulation::MarkContacts() {
  // A vehicle whose bounding box overlaps another body's is near contact: it
  // takes this step with Bullet's contact solver (Euler). One vehicle alone
  // cannot touch anything: no broad phase then.
  for (auto& v : vehicles_) v->in_contact = false;
  if (vehicles_.size() < 2 || spec().integrator != WorldSpec::Integrator::kRk4 || !spec().contacts) return;
  SyncBodies();
  const btBroadphasePairArray& pairs = physics_->OverlappingPairs();
  for (int i = 0; i < pairs.size(); ++i) {
    const btBroadphaseProxy* pa = pairs[i].m_pProxy0;
    const btBroadphaseProxy* pb = pairs[i].m_pProxy1;
    const auto* a = static_cast<const btCollisionObject*>(pa->m_clientObject);
    const auto* b = static_cast<const btCollisionObject*>(pb->m_clientObject);
    if (a->hasContactResponse() == false || b->hasContactResponse() == false) continue;
    // The broad phase's tree keeps fattened boxes and removes stale pairs
    // lazily: the boxes themselves must overlap now.
    if (!TestAabbAgainstAabb2(pa->m_aabbMin, pa->m_aabbMax, pb->m_aabbMin, pb->m_aabbMax)) continue;
    for (auto& v : vehicles_)
      if (v->body->body() == a || v->body->body() == b) v->in_contact = true;
  }
}

void Simulation::Observe(VehicleRun& v) {
  const math::Vector6d nu = Eigen::Map<const math::Vector6d>(v.state + 6);
  v.M = v.entry->M_RB + Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(v.added_mass);
  const double kinetic = 0.5 * nu.dot(v.M * nu);
  v.ledger.Observe(time(), kinetic, v.potential ? *v.potential : 0.0);
}

void Simulation::Finish() {
  if (finished_) return;
  finished_ = true;
  for (auto& p : world_plugins_) p->Finish();
  for (auto& v : vehicles_)
    for (auto& p : v->plugins) p->Finish();
  if (env_->EchoWarnings())
    for (const auto& v : vehicles_) {
      const std::string w = v->ledger.Warning(v->name(), spec().step);
      if (!w.empty()) std::cerr << "fathom: warning: " << w << "\n";
    }
  FlushLogs();
}

RunStats Simulation::Run(const std::function<void(double)>& progress, const std::function<void()>& after_step,
                         const volatile std::sig_atomic_t* stop) {
  RunStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t first = step_;
  const uint64_t total = total_steps();
  try {
    while (step_ <= total) {
      const bool more = Step();
      if (after_step) after_step();
      if (!more) break;
      if (stop && *stop) {
        stats.stopped_by = *stop;
        break;
      }
      if (progress && step_ % 2000 == 0) progress(time());
    }
  } catch (...) {
    try {
      FlushLogs();
    } catch (const OutputError&) {
      // The error being thrown is the one to report.
    }
    throw;
  }
  stats.steps = std::min(step_, total) - std::min(first, total);
  stats.sim_time = static_cast<double>(stats.steps) * spec().step;
  stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace fathom
