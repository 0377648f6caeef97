#include "sim/plugin_host.h"

#include <fathom/signals.h>
#include <fathom/text.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <optional>
#include <set>

#include "sim/bus.h"
#include "sim/error.h"
#include "sim/frames.h"
#include "sim/plugin_call.h"

namespace fathom {
namespace {

PluginInstance* Self(void* ctx) { return static_cast<PluginInstance*>(ctx); }

std::string FormatTime(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", t);
  return buf;
}

// The message of an exception that crossed the C ABI from a plugin built
// without <fathom/plugin.hpp> (which catches everything itself).
std::string EscapedException() {
  try {
    throw;
  } catch (const std::exception& e) {
    return std::string("threw an exception through the C plugin ABI: ") + e.what();
  } catch (...) {
    return "threw an exception (not a std::exception) through the C plugin ABI";
  }
}

}  // namespace

template <class F>
int32_t PluginInstance::Call(const char* callback, double t, F&& f) {
  PluginCallScope call(label_.c_str(), callback, t);
  try {
    return f();
  } catch (...) {
    AddError(nullptr, 0, EscapedException());
    return 1;
  }
}

PluginInstance::PluginInstance(const Model& model, const PluginModel& plugin, PluginEnvironment* env,
                               const fathom_world_info* world, uint64_t seed)
    : model_(model),
      plugin_(plugin),
      vehicle_(plugin.vehicle >= 0 ? &model.vehicles()[static_cast<size_t>(plugin.vehicle)] : nullptr),
      env_(env),
      desc_(plugin.library->desc),
      label_(plugin.Label(vehicle_ ? vehicle_->spec.name : std::string())),
      period_(plugin.period) {
  std::memset(&host_, 0, sizeof host_);
  host_.struct_size = sizeof host_;
  host_.ctx = this;
  host_.world = world;
  host_.vehicle = vehicle_ ? &vehicle_->info : nullptr;
  host_.seed = Model::InstanceSeed(seed, plugin.scope);
  for (int k = 0; k < 6; ++k) host_.owned[k] = plugin.owned[k];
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
  host_.period = static_cast<double>(plugin.period) * model.spec().step;
}

PluginInstance::~PluginInstance() {
  if (!self_) return;
  Call("destroy", -1.0, [&] {  // what it might throw has no one to be reported to
    desc_->destroy(self_);
    return 0;
  });
}


void PluginInstance::Configure() {
  const std::string& file = model_.spec().path;
  const PluginSpec& spec = plugin_.spec;
  std::vector<std::string> names;
  for (int i = 0; i < desc_->num_params; ++i) names.emplace_back(desc_->params[i].name);
  std::set<std::string> given;
  for (const ParamEntry& p : spec.params) {
    const fathom_param_info* info = nullptr;
    bool group = false;  // an empty element <g/> whose declared keys are "g.*"
    for (int i = 0; i < desc_->num_params; ++i) {
      if (p.key == desc_->params[i].name) info = &desc_->params[i];
      group |= p.value.empty() && std::strncmp(desc_->params[i].name, (p.key + ".").c_str(), p.key.size() + 1) == 0;
    }
    if (!info && group) continue;
    if (!info) throw InputError(file, p.line, Label() + ": unknown parameter '" + p.key + "'" + DidYouMean(p.key, names));
    CheckType(*info, p);
    given.insert(p.key);
  }
  for (int i = 0; i < desc_->num_params; ++i) {
    const fathom_param_info& info = desc_->params[i];
    if (!info.default_value && std::strchr(info.name, '.') == nullptr && !given.count(info.name))
      throw InputError(file, spec.line, Label() + ": missing required parameter '" + info.name + "' (" + info.type +
                                            ", " + info.help + ")");
  }
  std::vector<fathom_param> raw;
  for (const ParamEntry& p : spec.params) raw.push_back({p.key.c_str(), p.value.c_str(), p.line, p.index});
  Call("create", -1.0, [&] {
    self_ = desc_->create(&host_);
    return 0;
  });
  if (!self_) ThrowErrors("could not be created");
  const int32_t rc =
      Call("configure", -1.0, [&] { return desc_->configure(self_, raw.data(), static_cast<int32_t>(raw.size())); });
  if (rc != 0 || !errors_.empty()) ThrowErrors("rejected its configuration");
}

std::string PluginInstance::RuntimeMessage(const std::string& what) const {
  std::string msg = model_.spec().path + ": " + Label() + " " + what;
  for (const std::string& e : errors_) msg += ": " + e;
  return msg;
}

void PluginInstance::Step(double t, uint64_t step) {
  fathom_step_info info{t, static_cast<double>(plugin_.period) * model_.spec().step, step,
                        desc_->kind == FATHOM_KIND_CONTROLLER ? wrench_out_ : nullptr};
  const int32_t rc = Call("step", t, [&] { return desc_->step(self_, &info); });
  if (rc != 0 || !errors_.empty()) throw PluginRuntimeError(RuntimeMessage("failed at t=" + FormatTime(t) + " s"));
}

void PluginInstance::Evaluate(double t, uint64_t step, int stage) {
  const double dt = model_.spec().step;
  const fathom_stage_info info{t, static_cast<double>(step) * dt, dt, step, stage};
  const int32_t rc = Call("evaluate", t, [&] { return desc_->evaluate(self_, &info); });
  if (rc != 0 || !errors_.empty())
    throw PluginRuntimeError(RuntimeMessage("failed in a stage evaluation at t=" + FormatTime(t) + " s"));
}

void PluginInstance::Reset(uint64_t world_seed) {
  host_.seed = Model::InstanceSeed(world_seed, plugin_.scope);
  std::memset(wrench_out_, 0, sizeof wrench_out_);
  const int32_t rc = Call("reset", -1.0, [&] { return desc_->reset(self_, host_.seed); });
  if (rc != 0 || !errors_.empty()) throw PluginRuntimeError(RuntimeMessage("failed to reset"));
}

void PluginInstance::Finish() {
  if (!self_ || !desc_->finish) return;
  Call("finish", -1.0, [&] {
    desc_->finish(self_);
    return 0;
  });
}

void PluginInstance::SaveState(StateWriter& out) const {
  PluginCallScope call(label_.c_str(), "save_state", -1.0);
  int32_t rc = 1;
  try {
    const uint64_t n = desc_->state_size(self_);
    scratch_.assign(static_cast<size_t>(n), 0);
    rc = desc_->save_state(self_, scratch_.data(), n);
  } catch (...) {
    rc = 1;
  }
  if (rc != 0)
    throw PluginRuntimeError(RuntimeMessage("could not save its state"));
  out(wrench_out_, scratch_);
}

void PluginInstance::LoadState(StateReader& in) {
  in(wrench_out_, scratch_);
  if (!in.ok()) throw InputError("saved state: truncated at " + Label());
  const int32_t rc = Call("load_state", -1.0, [&] { return desc_->load_state(self_, scratch_.data(), scratch_.size()); });
  if (rc != 0 || !errors_.empty()) {
    std::string msg = "saved state: " + Label() + " refused its state";
    for (const std::string& e : errors_) msg += ": " + e;
    errors_.clear();
    error_prefixes_.clear();
    throw InputError(msg);
  }
}

void PluginInstance::CheckType(const fathom_param_info& info, const ParamEntry& p) const {
  const std::string type = info.type ? info.type : "string";
  std::string expected;
  if (type == "double") {
    double v = 0.0;
    if (!ParseNumber(p.value, &v)) expected = "a number";
  } else if (type == "int") {
    long v = 0;
    if (!ParseInteger(p.value, &v)) expected = "an integer";
  } else if (type == "bool") {
    if (p.value != "true" && p.value != "false" && p.value != "1" && p.value != "0") expected = "true or false";
  } else if (type == "vector") {
    std::vector<double> v;
    if (!ParseNumbers(p.value, &v) || v.empty() || (info.size > 0 && static_cast<int>(v.size()) != info.size))
      expected = info.size > 0 ? std::to_string(info.size) + " numbers separated by spaces"
                               : "numbers separated by spaces";
  }
  if (!expected.empty())
    throw InputError(model_.spec().path, p.line,
                     Label() + ": parameter '" + p.key + "': expected " + expected + ", got '" + p.value + "'");
}

void PluginInstance::ThrowErrors(const std::string& what) {
  if (errors_.empty()) throw InputError(model_.spec().path, plugin_.spec.line, Label() + " " + what);
  std::string msg = error_prefixes_.front() + Label() + ": " + errors_.front();
  for (size_t i = 1; i < errors_.size(); ++i) msg += "\n" + error_prefixes_[i] + Label() + ": " + errors_[i];
  throw InputError(msg);
}

void PluginInstance::AddError(const char* key, int line, const std::string& message) {
  std::string m;
  if (key && *key) m = "parameter '" + std::string(key) + "': ";
  m += message;
  int l = line;
  if (l <= 0 && key)
    for (const ParamEntry& p : plugin_.spec.params)
      if (p.key == key) {
        l = p.line;
        break;
      }
  if (l <= 0) l = plugin_.spec.line;
  errors_.push_back(m);
  error_prefixes_.push_back(InputError::Where(model_.spec().path, l));
}

double* PluginInstance::SignalCb(void* ctx, const char* name, int32_t size) {
  PluginInstance* self = Self(ctx);
  std::string n = name ? name : "";
  Bus* bus = self->env_->ResolveBus(self->plugin_.vehicle, &n);
  if (!bus || size <= 0) {
    self->AddError(nullptr, 0, "no bus for signal '" + std::string(name ? name : "") + "'");
    return nullptr;
  }
  double* p = bus->Get(n, size);
  // Once per signal: a plugin may ask again at every step (the pointer stays
  // valid), which must neither grow the list nor redo the output table.
  if (p && std::find(self->signals_.begin(), self->signals_.end(), p) == self->signals_.end())
    self->signals_.push_back(p);
  if (n == FATHOM_SIG_POTENTIAL && self->plugin_.vehicle >= 0) self->publishes_potential_ = true;
  if (!p)
    self->AddError(nullptr, 0,
                   "signal '" + n + "' has " + std::to_string(bus->Size(n)) + " elements, asked for " + std::to_string(size));
  return p;
}

int32_t PluginInstance::SignalSizeCb(void* ctx, const char* name) {
  PluginInstance* self = Self(ctx);
  std::string n = name ? name : "";
  Bus* bus = self->env_->ResolveBus(self->plugin_.vehicle, &n);
  return bus ? bus->Size(n) : -1;
}

int32_t PluginInstance::LogColumnCb(void* ctx, const char* name, const double* value) {
  PluginInstance* self = Self(ctx);
  return self->env_->AddLogColumn(self->plugin_.vehicle, name ? name : "", value) ? 0 : 1;
}

void PluginInstance::MetricCb(void* ctx, const char* name, double value) {
  PluginInstance* self = Self(ctx);
  self->env_->ReportMetric(self->plugin_.vehicle, self->plugin_.spec.name, name ? name : "", value);
}

void PluginInstance::ErrorCb(void* ctx, const char* key, int32_t line, const char* message) {
  Self(ctx)->AddError(key, line, message ? message : "error");
}

namespace {
std::string ShortNumber(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
}  // namespace

void PluginInstance::WarnUnownedOutput(double t) {
  if (warned_unowned_ || plugin_.kind() != FATHOM_KIND_CONTROLLER) return;
  // The common case first, without building any text (a step allocates nothing).
  bool any = false;
  for (int k = 0; k < 6; ++k) any = any || (!plugin_.owned[k] && wrench_out_[k] != 0.0 && std::isfinite(wrench_out_[k]));
  if (!any) return;
  static const char* const kDof[6] = {"u", "v", "z", "roll", "pitch", "yaw"};
  static const char* const kWhat[6] = {"surge force X", "sway force Y", "heave force Z",
                                       "roll moment K", "pitch moment M", "yaw moment N"};
  std::string dropped, owned, words;
  for (int k = 0; k < 6; ++k) {
    if (plugin_.owned[k]) {
      owned += std::string(owned.empty() ? "" : " ") + kDof[k];
    } else if (wrench_out_[k] != 0.0 && std::isfinite(wrench_out_[k])) {
      dropped += std::string(dropped.empty() ? "" : ", ") + kWhat[k] + " (" + kDof[k] + ") = " +
                 ShortNumber(wrench_out_[k]);
      words += std::string(" ") + kDof[k];
    }
  }
  if (dropped.empty()) return;
  warned_unowned_ = true;
  if (!env_->EchoWarnings()) return;
  char when[64];
  std::snprintf(when, sizeof when, "at t=%.9g s", t);
  std::cerr << "fathom: warning: " << model_.spec().path << ":" << plugin_.spec.line << ": " << Label()
            << " computes " << dropped << " " << when << ", but it owns only dofs=\"" << owned
            << "\", so this never reaches the vehicle. To apply it, give the controller those DOFs: dofs=\"" << owned
            << words << "\" (each DOF has one controller; take them from another one if it owns them)\n";
}

void PluginInstance::WarnCb(void* ctx, const char* message) {
  PluginInstance* self = Self(ctx);
  if (self->env_->EchoWarnings())
    std::cerr << "fathom: warning: " << self->Label() << ": " << (message ? message : "") << "\n";
}

int32_t PluginInstance::LinkCb(void* ctx, const char* link_name, fathom_link_info* out) {
  const VehicleEntry* v = Self(ctx)->vehicle_;
  if (!v || !link_name || !out) return 0;
  const std::optional<LinkFrameFrd> link = LinkInBodyFrd(v->model, link_name);
  if (!link) return 0;
  for (int i = 0; i < 3; ++i) {
    out->xyz[i] = link->xyz[i];
    out->axis[i] = link->axis[i];
    for (int j = 0; j < 3; ++j) out->R[3 * i + j] = link->R(i, j);
  }
  return 1;
}

const char* PluginInstance::JointChildCb(void* ctx, const char* joint) {
  const VehicleEntry* v = Self(ctx)->vehicle_;
  if (!v || !joint) return nullptr;
  auto it = v->model.joint_child.find(joint);
  return it == v->model.joint_child.end() ? nullptr : it->second.c_str();
}

const char* PluginInstance::ModelBlockCb(void* ctx, int32_t index) {
  const VehicleEntry* v = Self(ctx)->vehicle_;
  if (!v || index < 0 || index >= static_cast<int32_t>(v->model.gazebo_blocks.size())) return nullptr;
  return v->model.gazebo_blocks[static_cast<size_t>(index)].c_str();
}

int32_t PluginInstance::CollisionCb(void* ctx, int32_t index, fathom_shape_info* out) {
  PluginInstance* self = Self(ctx);
  const VehicleEntry* v = self->vehicle_;
  if (!v || !out || index < 0 || index >= static_cast<int32_t>(v->model.collisions.size())) return 0;
  const Shape& s = v->model.collisions[static_cast<size_t>(index)];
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
      out->num_indices = static_cast<int32_t>(s.indices.size());
      out->indices = s.indices.empty() ? nullptr : s.indices.data();
      break;
    }
  }
  for (int i = 0; i < 3; ++i) {
    out->xyz[i] = p[i];
    for (int j = 0; j < 3; ++j) out->R[3 * i + j] = R(i, j);
  }
  return 1;
}

}  // namespace fathom
