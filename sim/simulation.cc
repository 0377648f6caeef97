#include "sim/simulation.h"

#include <btBulletDynamicsCommon.h>
#include <fathom/math/fossen.h>
#include <fathom/plugin.h>
#include <fathom/signals.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <set>
#include <sstream>

#include "sim/bus.h"
#include "sim/csv_log.h"
#include "sim/error.h"
#include "sim/frames.h"
#include "sim/rigid_body.h"
#include "sim/suggest.h"
#include "sim/vehicle_model.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;
using math::Matrix6d;

const char* const kStateNames[12] = {"x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"};
const char* const kWrenchNames[6] = {"X", "Y", "Z", "K", "M", "N"};

// Sanity bounds beyond which a run counts as diverged.
constexpr double kMaxPosition = 1e6;         // m
constexpr double kMaxLinearVelocity = 1e3;   // m/s
constexpr double kMaxAngularVelocity = 1e3;  // rad/s

uint64_t Fnv1a(const std::string& s) {
  uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}
uint64_t SplitMix64(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  return x ^ (x >> 31);
}

// DOF names a world file may use in dofs="...", mapped to wrench components.
int DofIndex(const std::string& d) {
  static const std::map<std::string, int> kMap = {
      {"x", 0}, {"u", 0}, {"surge", 0}, {"X", 0},   {"y", 1},    {"v", 1},       {"sway", 1},  {"Y", 1},
      {"z", 2}, {"w", 2}, {"heave", 2}, {"depth", 2}, {"Z", 2},  {"roll", 3},    {"p", 3},     {"K", 3},
      {"pitch", 4}, {"q", 4}, {"M", 4}, {"yaw", 5}, {"r", 5},    {"heading", 5}, {"N", 5}};
  auto it = kMap.find(d);
  return it == kMap.end() ? -1 : it->second;
}
const std::vector<std::string> kDofWords = {"u", "v", "w", "x", "y", "z", "roll", "pitch", "yaw", "p", "q", "r",
                                            "surge", "sway", "heave", "depth", "heading", "all"};

}  // namespace

class PhysicsWorld {
 public:
  PhysicsWorld()
      : dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(btVector3(0, 0, 0));
  }
  btDiscreteDynamicsWorld* world() { return &world_; }

 private:
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
};

class Vehicle {
 public:
  VehicleSpec spec;
  VehicleModel model;
  std::unique_ptr<RigidBody> body;
  Bus bus;
  fathom_vehicle_info info{};
  double* state = nullptr;
  double* state_meas = nullptr;
  double* tau = nullptr;
  double* wrench = nullptr;
  double* added_mass = nullptr;
  double* accel = nullptr;
  std::vector<std::unique_ptr<PluginInstance>> plugins;
  bool has_sensor = false;
  bool has_actuator = false;
  struct Column {
    std::string name;
    const double* value;
  };
  std::vector<Column> columns;
  CsvLog log;
  std::vector<double> row;
  Matrix6d M_RB = Matrix6d::Zero();
  Matrix6d M_factored = Matrix6d::Constant(std::nan(""));
  Eigen::PartialPivLU<Matrix6d> lu;
};

class PluginInstance {
 public:
  PluginInstance(Simulation* sim, Vehicle* vehicle, const PluginSpec& spec, const PluginLibrary& lib)
      : sim_(sim), vehicle_(vehicle), spec_(spec), lib_(lib), desc_(lib.desc) {
    const double step = sim->spec_.step;
    period_ = spec.rate > 0 ? static_cast<uint64_t>(std::llround(1.0 / (spec.rate * step))) : 1;
    if (period_ == 0) period_ = 1;
    std::memset(&host_, 0, sizeof host_);
    host_.struct_size = sizeof host_;
    host_.ctx = this;
    host_.world = &sim->world_info_;
    host_.vehicle = vehicle ? &vehicle->info : nullptr;
    const std::string scope = (vehicle ? vehicle->spec.name : std::string("world")) + "/" + spec.name;
    host_.seed = SplitMix64(sim->spec_.seed ^ Fnv1a(scope));
    host_.signal = &SignalCb;
    host_.signal_size = &SignalSizeCb;
    host_.log_column = &LogColumnCb;
    host_.metric = &MetricCb;
    host_.error = &ErrorCb;
    host_.warn = &WarnCb;
    host_.link = &LinkCb;
    host_.joint_child = &JointChildCb;
    host_.model_block = &ModelBlockCb;
    host_.collision = &CollisionCb;
    host_.period = static_cast<double>(period_) * step;
  }
  ~PluginInstance() {
    if (self_) desc_->destroy(self_);
  }

  int kind() const { return desc_->kind; }
  const PluginSpec& spec() const { return spec_; }
  const char* plugin_name() const { return desc_->name; }
  bool Due(uint64_t step) const { return step % period_ == 0; }
  const double* wrench_out() const { return wrench_out_; }
  const int32_t* owned() const { return host_.owned; }
  void SetOwned(int dof) { host_.owned[dof] = 1; }

  std::string Label() const {
    std::string s = "plugin '" + spec_.name + "'";
    if (spec_.name != desc_->name) s += " (" + std::string(desc_->name) + ")";
    if (vehicle_) s += " of vehicle '" + vehicle_->spec.name + "'";
    return s;
  }

  // Validate parameters against the descriptor, then create and configure.
  void Configure() {
    const std::string& file = sim_->spec_.path;
    std::vector<std::string> names;
    for (int i = 0; i < desc_->num_params; ++i) names.emplace_back(desc_->params[i].name);
    std::set<std::string> given;
    for (const ParamEntry& p : spec_.params) {
      const fathom_param_info* info = nullptr;
      bool group = false;  // an empty element <g/> whose declared keys are "g.*"
      for (int i = 0; i < desc_->num_params; ++i) {
        if (p.key == desc_->params[i].name) info = &desc_->params[i];
        group |= p.value.empty() && std::strncmp(desc_->params[i].name, (p.key + ".").c_str(), p.key.size() + 1) == 0;
      }
      if (!info && group) continue;
      if (!info)
        throw InputError(file, p.line,
                         Label() + ": unknown parameter '" + p.key + "'" + DidYouMean(p.key, names));
      CheckType(*info, p);
      given.insert(p.key);
    }
    for (int i = 0; i < desc_->num_params; ++i) {
      const fathom_param_info& info = desc_->params[i];
      if (!info.default_value && std::strchr(info.name, '.') == nullptr && !given.count(info.name))
        throw InputError(file, spec_.line, Label() + ": missing required parameter '" + info.name + "' (" +
                                               info.type + ", " + info.help + ")");
    }
    self_ = desc_->create(&host_);
    if (!self_) ThrowErrors("could not be created");
    std::vector<fathom_param> raw;
    for (const ParamEntry& p : spec_.params) raw.push_back({p.key.c_str(), p.value.c_str(), p.line, p.index});
    if (desc_->configure(self_, raw.data(), static_cast<int32_t>(raw.size())) != 0 || !errors_.empty())
      ThrowErrors("rejected its configuration");
  }

  void Step(double t, uint64_t step) {
    fathom_step_info info{t, static_cast<double>(period_) * sim_->spec_.step, step,
                          desc_->kind == FATHOM_KIND_CONTROLLER ? wrench_out_ : nullptr};
    if (desc_->step(self_, &info) != 0 || !errors_.empty()) {
      std::string msg = sim_->spec_.path + ": " + Label() + " failed at t=" + FormatTime(t) + " s";
      for (const std::string& e : errors_) msg += ": " + e;
      throw PluginRuntimeError(msg);
    }
  }
  void Reset() {
    if (self_ && desc_->reset) desc_->reset(self_);
  }
  void Finish() {
    if (self_ && desc_->finish) desc_->finish(self_);
  }

 private:
  static std::string FormatTime(double t) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", t);
    return buf;
  }

  void CheckType(const fathom_param_info& info, const ParamEntry& p) const {
    const std::string type = info.type ? info.type : "string";
    std::string expected;
    if (type == "double") {
      char* end = nullptr;
      const double v = std::strtod(p.value.c_str(), &end);
      while (end && (*end == ' ' || *end == '\t')) ++end;
      if (p.value.empty() || *end != '\0' || !std::isfinite(v)) expected = "a number";
    } else if (type == "int") {
      char* end = nullptr;
      std::strtol(p.value.c_str(), &end, 10);
      if (p.value.empty() || *end != '\0') expected = "an integer";
    } else if (type == "bool") {
      if (p.value != "true" && p.value != "false" && p.value != "1" && p.value != "0") expected = "true or false";
    } else if (type == "vector") {
      std::istringstream in(p.value);
      std::string tok;
      int n = 0;
      bool ok = true;
      while (in >> tok) {
        char* end = nullptr;
        const double v = std::strtod(tok.c_str(), &end);
        ok &= (*end == '\0' && std::isfinite(v));
        ++n;
      }
      if (!ok || n == 0 || (info.size > 0 && n != info.size))
        expected = info.size > 0 ? std::to_string(info.size) + " numbers separated by spaces"
                                 : "numbers separated by spaces";
    }
    if (!expected.empty())
      throw InputError(sim_->spec_.path, p.line,
                       Label() + ": parameter '" + p.key + "': expected " + expected + ", got '" + p.value + "'");
  }

  [[noreturn]] void ThrowErrors(const std::string& what) {
    if (errors_.empty()) throw InputError(sim_->spec_.path, spec_.line, Label() + " " + what);
    std::string msg = error_prefixes_.front() + Label() + ": " + errors_.front();
    for (size_t i = 1; i < errors_.size(); ++i) msg += "\n" + error_prefixes_[i] + Label() + ": " + errors_[i];
    throw InputError(msg);
  }

  Bus* BusFor(std::string* name) {
    if (vehicle_) return &vehicle_->bus;
    // World plugins reach a vehicle's bus as "vehicle/signal".
    const size_t slash = name->find('/');
    if (slash == std::string::npos) return sim_->world_bus_.get();
    const std::string vname = name->substr(0, slash);
    for (auto& v : sim_->vehicles_)
      if (v->spec.name == vname) {
        *name = name->substr(slash + 1);
        return &v->bus;
      }
    return nullptr;
  }

  static PluginInstance* Self(void* ctx) { return static_cast<PluginInstance*>(ctx); }
  static double* SignalCb(void* ctx, const char* name, int32_t size) {
    PluginInstance* self = Self(ctx);
    std::string n = name ? name : "";
    Bus* bus = self->BusFor(&n);
    if (!bus || size <= 0) {
      self->AddError(nullptr, 0, "no bus for signal '" + std::string(name ? name : "") + "'");
      return nullptr;
    }
    double* p = bus->Get(n, size);
    if (!p)
      self->AddError(nullptr, 0, "signal '" + n + "' has " + std::to_string(bus->Size(n)) + " elements, asked for " +
                                     std::to_string(size));
    return p;
  }
  static int32_t SignalSizeCb(void* ctx, const char* name) {
    std::string n = name ? name : "";
    Bus* bus = Self(ctx)->BusFor(&n);
    return bus ? bus->Size(n) : -1;
  }
  static int32_t LogColumnCb(void* ctx, const char* name, const double* value) {
    PluginInstance* self = Self(ctx);
    std::string n = name ? name : "";
    Vehicle* v = self->vehicle_;
    if (!v) {
      const size_t slash = n.find('/');
      for (auto& cand : self->sim_->vehicles_)
        if (slash != std::string::npos && cand->spec.name == n.substr(0, slash)) v = cand.get();
      if (!v) return 1;
      n = n.substr(slash + 1);
    }
    for (const Vehicle::Column& c : v->columns)
      if (c.name == n) return 1;
    if (n.empty() || n.find_first_of(",\n\"") != std::string::npos || v->log.is_open()) return 1;
    v->columns.push_back({n, value});
    return 0;
  }
  static void MetricCb(void* ctx, const char* name, double value) {
    PluginInstance* self = Self(ctx);
    const std::string scope = self->vehicle_ ? self->vehicle_->spec.name : "world";
    self->sim_->metrics_[scope][self->spec_.name][name ? name : ""] = value;
  }
  static void ErrorCb(void* ctx, const char* key, int32_t line, const char* message) {
    Self(ctx)->AddError(key, line, message ? message : "error");
  }
  void AddError(const char* key, int line, const std::string& message) {
    std::string m;
    if (key && *key) m = "parameter '" + std::string(key) + "': ";
    m += message;
    int l = line;
    if (l <= 0 && key)
      for (const ParamEntry& p : spec_.params)
        if (p.key == key) {
          l = p.line;
          break;
        }
    if (l <= 0) l = spec_.line;
    errors_.push_back(m);
    error_prefixes_.push_back(InputError::Where(sim_->spec_.path, l));
  }
  static void WarnCb(void* ctx, const char* message) {
    std::cerr << "fathom: warning: " << Self(ctx)->Label() << ": " << (message ? message : "") << "\n";
  }
  static int32_t LinkCb(void* ctx, const char* link_name, fathom_link_info* out) {
    Vehicle* v = Self(ctx)->vehicle_;
    if (!v || !link_name || !out) return 0;
    auto it = v->model.links.find(link_name);
    if (it == v->model.links.end()) return 0;
    const Eigen::Matrix3d& F = frames::FrdFromFlu();
    const Eigen::Vector3d p = F * it->second.pose.translation();
    const Eigen::Matrix3d R = F * it->second.pose.linear();
    const Eigen::Vector3d a = F * it->second.axis;
    for (int i = 0; i < 3; ++i) {
      out->xyz[i] = p[i];
      out->axis[i] = a[i];
      for (int j = 0; j < 3; ++j) out->R[3 * i + j] = R(i, j);
    }
    return 1;
  }
  static const char* JointChildCb(void* ctx, const char* joint) {
    Vehicle* v = Self(ctx)->vehicle_;
    if (!v || !joint) return nullptr;
    auto it = v->model.joint_child.find(joint);
    return it == v->model.joint_child.end() ? nullptr : it->second.c_str();
  }
  static const char* ModelBlockCb(void* ctx, int32_t index) {
    Vehicle* v = Self(ctx)->vehicle_;
    if (!v || index < 0 || index >= static_cast<int32_t>(v->model.gazebo_blocks.size())) return nullptr;
    return v->model.gazebo_blocks[index].c_str();
  }

  static int32_t CollisionCb(void* ctx, int32_t index, fathom_shape_info* out) {
    PluginInstance* self = Self(ctx);
    Vehicle* v = self->vehicle_;
    if (!v || !out || index < 0 || index >= static_cast<int32_t>(v->model.collisions.size())) return 0;
    const Shape& s = v->model.collisions[index];
    const Eigen::Matrix3d& F = frames::FrdFromFlu();
    // The shape's own frame keeps its URDF axes; its pose is expressed in FRD.
    const Eigen::Vector3d p = F * s.pose.translation();
    const Eigen::Matrix3d R = F * s.pose.linear();
    std::memset(out, 0, sizeof *out);
    switch (s.type) {
      case Shape::Type::kBox:
        out->type = FATHOM_SHAPE_BOX;
        for (int i = 0; i < 3; ++i) out->size[i] = s.box_size[i];
        break;
      case Shape::Type::kCylinder:
        out->type = FATHOM_SHAPE_CYLINDER;
        out->size[0] = s.radius;
        out->size[1] = s.length;
        break;
      case Shape::Type::kSphere:
        out->type = FATHOM_SHAPE_SPHERE;
        out->size[0] = s.radius;
        break;
      case Shape::Type::kMesh: {
        out->type = FATHOM_SHAPE_MESH;
        auto& buf = self->mesh_buffers_[index];
        buf.clear();
        for (const Eigen::Vector3d& q : s.vertices) buf.insert(buf.end(), {q.x(), q.y(), q.z()});
        out->num_vertices = static_cast<int32_t>(s.vertices.size());
        out->vertices = buf.data();
        break;
      }
    }
    for (int i = 0; i < 3; ++i) {
      out->xyz[i] = p[i];
      for (int j = 0; j < 3; ++j) out->R[3 * i + j] = R(i, j);
    }
    return 1;
  }

  Simulation* sim_;
  Vehicle* vehicle_;
  std::map<int, std::vector<double>> mesh_buffers_;
  PluginSpec spec_;
  const PluginLibrary& lib_;
  const fathom_plugin_desc* desc_;
  fathom_host host_;
  void* self_ = nullptr;
  uint64_t period_ = 1;
  double wrench_out_[6] = {0, 0, 0, 0, 0, 0};
  std::vector<std::string> errors_;
  std::vector<std::string> error_prefixes_;
};

Simulation::Simulation(const WorldSpec& spec, PluginLoader* loader)
    : spec_(spec), loader_(loader), physics_(std::make_unique<PhysicsWorld>()), world_bus_(std::make_unique<Bus>()) {
  world_info_.name = spec_.name.c_str();
  world_info_.world_path = spec_.path.c_str();
  world_info_.step = spec_.step;
  world_info_.duration = spec_.duration;
  world_info_.gravity = spec_.gravity;
  world_info_.water_density = spec_.water_density;
  world_info_.seed = spec_.seed;
  total_steps_ = static_cast<uint64_t>(std::llround(spec_.duration / spec_.step));
  if (total_steps_ == 0) throw InputError(spec_.path, 0, "the duration is shorter than one physics step");
  log_period_ = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (spec_.log_rate * spec_.step))));

  const auto load = [&](const PluginSpec& ps) -> const PluginLibrary& {
    try {
      return loader_->Load(loader_->Resolve(ps.file, spec_.dir));
    } catch (const InputError& e) {
      throw InputError(spec_.path, ps.line, "<plugin file=\"" + ps.file + "\">: " + e.what());
    }
  };

  for (const VehicleSpec& vs : spec_.vehicles) {
    auto v = std::make_unique<Vehicle>();
    v->spec = vs;
    try {
      v->model = LoadVehicleModel(vs.model);
    } catch (const InputError& e) {
      throw InputError(spec_.path, vs.line, "vehicle '" + vs.name + "': " + e.what());
    }
    v->body = std::make_unique<RigidBody>(v->model, physics_->world(), Eigen::Vector3d(vs.xyz.data()),
                                          Eigen::Vector3d(vs.rpy.data()), Eigen::Vector3d(vs.uvw.data()),
                                          Eigen::Vector3d(vs.pqr.data()));
    if (vs.planar) v->body->MakePlanar();
    v->M_RB = math::RigidBodyMass(v->body->mass(), v->body->cog_frd(), v->body->inertia_cog_frd());
    v->info.name = v->spec.name.c_str();
    v->info.model_path = v->model.path.c_str();
    v->info.mass = v->body->mass();
    for (int i = 0; i < 3; ++i) {
      v->info.cog[i] = v->body->cog_frd()[i];
      for (int j = 0; j < 3; ++j) v->info.inertia_cog[3 * i + j] = v->body->inertia_cog_frd()(i, j);
    }
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) v->info.mrb[6 * i + j] = v->M_RB(i, j);
    v->state = v->bus.Get(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    v->state_meas = v->bus.Get(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    v->bus.Get(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    v->bus.Get(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);
    v->tau = v->bus.Get(FATHOM_SIG_TAU, 6);
    v->wrench = v->bus.Get(FATHOM_SIG_WRENCH, 6);
    v->added_mass = v->bus.Get(FATHOM_SIG_ADDED_MASS, 36);
    v->accel = v->bus.Get(FATHOM_SIG_ACCEL, 6);
    v->bus.Get(FATHOM_SIG_CURRENT, 6);
    v->body->ReadState(v->state);
    std::memcpy(v->state_meas, v->state, sizeof(double) * 12);

    v->columns.push_back({"t", &time_});
    for (int i = 0; i < 12; ++i) v->columns.push_back({kStateNames[i], v->state + i});
    for (int i = 0; i < 6; ++i) v->columns.push_back({std::string("tau_") + kWrenchNames[i], v->tau + i});

    Vehicle* vp = v.get();
    vehicles_.push_back(std::move(v));
    int owner[6] = {-1, -1, -1, -1, -1, -1};
    for (const PluginSpec& ps : vs.plugins) {
      const PluginLibrary& lib = load(ps);
      auto inst = std::make_unique<PluginInstance>(this, vp, ps, lib);
      const int kind = lib.desc->kind;
      if (kind == FATHOM_KIND_CONTROLLER) {
        std::vector<std::string> dofs = ps.dofs;
        if (!ps.dofs_given) {
          std::istringstream in(lib.desc->default_dofs ? lib.desc->default_dofs : "");
          std::string tok;
          while (in >> tok) dofs.push_back(tok);
          if (dofs.empty()) dofs.push_back("all");
        }
        for (const std::string& d : dofs) {
          std::vector<int> idx;
          if (d == "all") {
            idx = {0, 1, 2, 3, 4, 5};
          } else {
            const int k = DofIndex(d);
            if (k < 0)
              throw InputError(spec_.path, ps.line,
                               inst->Label() + ": unknown DOF '" + d + "' in dofs" + DidYouMean(d, kDofWords));
            idx = {k};
          }
          for (int k : idx) {
            if (owner[k] >= 0) {
              const PluginInstance& other = *vp->plugins[owner[k]];
              throw InputError(spec_.path, ps.line,
                               inst->Label() + " and " + other.Label() + " (line " + std::to_string(other.spec().line) +
                                   ") both own DOF " + kWrenchNames[k] + " (" + kStateNames[6 + k] +
                                   "): each DOF has one controller; split them with dofs=\"...\"");
            }
            owner[k] = static_cast<int>(vp->plugins.size());
            inst->SetOwned(k);
          }
        }
      } else if (ps.dofs_given) {
        throw InputError(spec_.path, ps.line,
                         inst->Label() + ": dofs= is for controllers; this plugin is a " + KindName(kind));
      }
      vp->has_sensor |= kind == FATHOM_KIND_SENSOR;
      vp->has_actuator |= kind == FATHOM_KIND_ACTUATOR;
      vp->plugins.push_back(std::move(inst));
    }
    bool has_controller = false, has_allocator = false;
    for (const auto& p : vp->plugins) {
      has_controller |= p->kind() == FATHOM_KIND_CONTROLLER;
      has_allocator |= p->kind() == FATHOM_KIND_ALLOCATOR;
    }
    if (has_controller && vp->has_actuator && !has_allocator)
      throw InputError(spec_.path, vs.line,
                       "vehicle '" + vs.name + "' has controllers and an actuator plugin but no allocator: the "
                       "commanded wrench tau would never reach the thrusters. Add an allocator plugin, or drop the "
                       "actuator to apply tau directly");
  }
  for (auto& v : vehicles_) vehicle_names_.push_back(v->spec.name.c_str());
  world_info_.num_vehicles = static_cast<int32_t>(vehicle_names_.size());
  world_info_.vehicle_names = vehicle_names_.data();
  for (const PluginSpec& ps : spec_.plugins) {
    const PluginLibrary& lib = load(ps);
    auto inst = std::make_unique<PluginInstance>(this, nullptr, ps, lib);
    if (ps.dofs_given) throw InputError(spec_.path, ps.line, inst->Label() + ": dofs= is for vehicle controllers");
    world_plugins_.push_back(std::move(inst));
  }
  // Configure after every vehicle exists, so world plugins can reach them.
  // Actuators go first: they publish the thruster geometry allocators read.
  for (auto& p : world_plugins_) p->Configure();
  for (auto& v : vehicles_) {
    for (auto& p : v->plugins)
      if (p->kind() == FATHOM_KIND_ACTUATOR) p->Configure();
    for (auto& p : v->plugins)
      if (p->kind() != FATHOM_KIND_ACTUATOR) p->Configure();
  }
}

Simulation::~Simulation() {
  FlushLogs();
  // Plugin instances go before the loader unloads their libraries (it outlives us).
  world_plugins_.clear();
  for (auto& v : vehicles_) v->plugins.clear();
}

double Simulation::time() const { return static_cast<double>(step_) * spec_.step; }
const std::string& Simulation::vehicle_name(int i) const { return vehicles_[i]->spec.name; }
const double* Simulation::state(int i) const { return vehicles_[i]->state; }
const double* Simulation::signal(int i, const std::string& name) const {
  Bus& bus = vehicles_[i]->bus;
  const int n = bus.Size(name);
  return n < 0 ? nullptr : bus.Get(name, n);
}
int Simulation::signal_size(int i, const std::string& name) const { return vehicles_[i]->bus.Size(name); }
std::vector<std::string> Simulation::log_columns(int i) const {
  std::vector<std::string> out;
  for (const auto& c : vehicles_[i]->columns) out.push_back(c.name);
  return out;
}

void Simulation::OpenLogs(const std::string& dir) {
  for (auto& v : vehicles_) {
    std::vector<std::string> names;
    for (const auto& c : v->columns) names.push_back(c.name);
    v->log.Open((fs::path(dir) / (v->spec.name + ".csv")).string(), names);
    v->row.resize(names.size());
  }
}

void Simulation::FlushLogs() {
  for (auto& v : vehicles_) v->log.Flush();
}

void Simulation::CheckFinite(const Vehicle& v) const {
  for (int i = 0; i < 12; ++i) {
    const double x = v.state[i];
    const double bound = i < 3 ? kMaxPosition : i < 6 ? INFINITY : i < 9 ? kMaxLinearVelocity : kMaxAngularVelocity;
    if (!std::isfinite(x) || std::fabs(x) > bound) {
      char buf[256];
      if (!std::isfinite(x))
        std::snprintf(buf, sizeof buf, "vehicle '%s': %s is %s at t=%.6g s", v.spec.name.c_str(), kStateNames[i],
                      std::isnan(x) ? "NaN" : "infinite", time());
      else
        std::snprintf(buf, sizeof buf, "vehicle '%s': |%s| = %.6g exceeds the sanity bound %.6g at t=%.6g s",
                      v.spec.name.c_str(), kStateNames[i], std::fabs(x), bound, time());
      throw DivergedError(buf);
    }
  }
}

void Simulation::RunPhase(int kind, bool /*last*/) {
  const double t = time();
  for (auto& p : world_plugins_)
    if (p->kind() == kind && p->Due(step_)) p->Step(t, step_);
  for (auto& v : vehicles_) {
    for (auto& p : v->plugins)
      if (p->kind() == kind && p->Due(step_)) p->Step(t, step_);
    if (kind == FATHOM_KIND_CONTROLLER) {
      // Owned DOFs of every controller into "tau" (zero-order hold between updates).
      for (auto& p : v->plugins) {
        if (p->kind() != FATHOM_KIND_CONTROLLER) continue;
        for (int k = 0; k < 6; ++k)
          if (p->owned()[k]) v->tau[k] = p->wrench_out()[k];
      }
    }
  }
}

bool Simulation::Step() {
  if (step_ > total_steps_) return false;
  time_ = time();
  const bool last = step_ == total_steps_;
  for (auto& v : vehicles_) {
    v->body->ReadState(v->state);
    if (v->spec.planar) {
      // ProjectPlanar keeps the body on its plane after every step; the
      // planar state is exactly level at its depth.
      v->state[FATHOM_Z] = v->spec.xyz[2];
      v->state[FATHOM_ROLL] = v->state[FATHOM_PITCH] = 0.0;
      v->state[FATHOM_W] = v->state[FATHOM_P] = v->state[FATHOM_Q] = 0.0;
    }
    CheckFinite(*v);
    if (!v->has_sensor) std::memcpy(v->state_meas, v->state, sizeof(double) * 12);
  }
  RunPhase(FATHOM_KIND_SENSOR, last);
  RunPhase(FATHOM_KIND_GUIDANCE, last);
  RunPhase(FATHOM_KIND_CONTROLLER, last);
  RunPhase(FATHOM_KIND_ALLOCATOR, last);
  for (auto& v : vehicles_) {
    for (int k = 0; k < 6; ++k) v->wrench[k] = v->has_actuator ? 0.0 : v->tau[k];
  }
  RunPhase(FATHOM_KIND_ACTUATOR, last);
  RunPhase(FATHOM_KIND_ENVIRONMENT, last);
  // Record: the state at t with everything computed for the step that starts at t.
  if (step_ % log_period_ == 0)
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
  for (auto& v : vehicles_) {
    // (M_RB + M_A) nu_dot = tau_ext - C_RB(nu) nu; M_A and the hydrodynamic
    // forces come from the environment plugins through the bus.
    const math::Vector6d nu = Eigen::Map<const math::Vector6d>(v->state + 6);
    const Matrix6d M = v->M_RB + Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>>(v->added_mass);
    if (!(M.array() == v->M_factored.array()).all()) {
      v->lu.compute(M);
      v->M_factored = M;
      if (!(std::fabs(v->lu.determinant()) > 0.0))
        throw DivergedError("vehicle '" + v->spec.name + "': the mass matrix M_RB + M_A is singular");
    }
    const math::Vector6d rhs =
        Eigen::Map<const math::Vector6d>(v->wrench) - math::CoriolisFromMass(v->M_RB, nu) * nu;
    math::Vector6d nu_dot = v->lu.solve(rhs);
    if (v->spec.planar) {
      // Thesis eq. 3.16: the planar restriction drops heave, roll and pitch. With
      // w = p = q = 0 the surge, sway and yaw rows of the 6x6 system then solve
      // the 3x3 block of M exactly.
      const int keep[3] = {0, 1, 5};
      Eigen::Matrix3d M3;
      Eigen::Vector3d r3;
      for (int i = 0; i < 3; ++i) {
        r3[i] = rhs[keep[i]];
        for (int j = 0; j < 3; ++j) M3(i, j) = M(keep[i], keep[j]);
      }
      const Eigen::Vector3d a3 = M3.partialPivLu().solve(r3);
      nu_dot.setZero();
      for (int i = 0; i < 3; ++i) nu_dot[keep[i]] = a3[i];
    }
    Eigen::Map<math::Vector6d>(v->accel) = nu_dot;
    v->body->ApplyAcceleration(nu_dot, nu);
  }
  physics_->world()->stepSimulation(spec_.step, 0);
  for (auto& v : vehicles_)
    if (v->spec.planar) v->body->ProjectPlanar();
  ++step_;
  return true;
}

void Simulation::Finish() {
  if (finished_) return;
  finished_ = true;
  for (auto& p : world_plugins_) p->Finish();
  for (auto& v : vehicles_)
    for (auto& p : v->plugins) p->Finish();
  FlushLogs();
}

RunStats Simulation::Run(const std::function<void(double)>& progress) {
  RunStats stats;
  const auto t0 = std::chrono::steady_clock::now();
  const uint64_t first = step_;
  try {
    while (Step()) {
      if (progress && step_ % 2000 == 0) progress(time());
    }
  } catch (...) {
    FlushLogs();
    throw;
  }
  stats.steps = std::min(step_, total_steps_) - std::min(first, total_steps_);
  stats.sim_time = static_cast<double>(stats.steps) * spec_.step;
  stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return stats;
}

}  // namespace fathom
