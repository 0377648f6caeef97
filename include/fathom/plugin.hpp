// Header-only C++ wrapper over the C plugin ABI (<fathom/plugin.h>, version 3).
//
// A plugin is a class with
//   static std::vector<fathom::ParamSpec> Parameters();   // or FATHOM_PARAMS(...)
//   void Configure(const fathom::Params& params, fathom::Host& host);
//   template <class S> void State(S& s) { s(a_, b_); }    // its running state (<fathom/state.h>)
//   void Reset(uint64_t seed);                            // optional, see below
//   void Step(const fathom::StepInfo& info);
//   void Evaluate(const fathom::StageInfo& stage) const;   // optional, actuator/environment plugins
//   void Finish(fathom::Host& host);                       // optional
// and one line registering it:
//   FATHOM_PLUGIN(MyPlugin, "my_plugin", FATHOM_KIND_ENVIRONMENT, "1.0.0", "what it does");
//
// State: everything Step changes, listed once; the wrapper saves, restores
// and resets it for the host (reset = the values right after Configure). A
// plugin without running state writes `template <class S> void State(S&) {}`;
// leaving State out is a compile error, so no plugin forgets it.
// Reset(uint64_t seed) runs after the state is back at its configured values;
// it is required when Configure reads host.seed() (re-seed the random streams
// from the new seed there), and refused at configure time when missing.
//
// Evaluate: the stage evaluation of the 4th-order integrator (<fathom/plugin.h>,
// `evaluate`). The host has put an intermediate state of the step on the bus;
// add this plugin's force at that state and at time stage.t to "wrench", as
// Step does, without changing anything else: it is const, so the compiler
// keeps the running state untouched (write only through the bus pointers
// "wrench", "current" or "added_mass"). Typically Step calls the same const
// helper and then updates its running state. Without Evaluate the plugin's
// contribution is held over the step, like a controller's output.
//
// Exceptions never cross the ABI: anything thrown from Configure, Reset or Step
// is reported through the host with the key and line it names, and the run
// stops. Controllers have a shorter form in <fathom/controller.h>.
#ifndef FATHOM_PLUGIN_HPP_
#define FATHOM_PLUGIN_HPP_

#include <fathom/plugin.h>
#include <fathom/signals.h>
#include <fathom/state.h>
#include <fathom/text.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <map>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fathom {

// An error about one parameter; the host prints file, line, plugin and key.
class ParamError : public std::runtime_error {
 public:
  ParamError(std::string key, int line, const std::string& message)
      : std::runtime_error(message), key_(std::move(key)), line_(line) {}
  const std::string& key() const { return key_; }
  int line() const { return line_; }

 private:
  std::string key_;
  int line_;
};

// One accepted parameter, as listed by `fathom plugins`.
struct ParamSpec {
  std::string name;
  std::string type;  // double | int | bool | string | vector
  int size = 0;      // vector: element count, 0 = any
  std::string default_value;
  bool required = false;
  std::string unit;
  std::string help;
};

inline ParamSpec Param(std::string name, std::string type, std::string default_value,
                       std::string unit, std::string help, int size = 0) {
  ParamSpec s;
  s.name = std::move(name);
  s.type = std::move(type);
  s.size = size;
  s.default_value = std::move(default_value);
  s.unit = std::move(unit);
  s.help = std::move(help);
  return s;
}
inline ParamSpec RequiredParam(std::string name, std::string type, std::string unit,
                               std::string help, int size = 0) {
  ParamSpec s = Param(std::move(name), std::move(type), "", std::move(unit), std::move(help), size);
  s.required = true;
  return s;
}

inline std::string FormatDouble(double v) {
  char buf[32];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

// The parameters of one plugin element, flattened (see fathom_param).
class Params {
 public:
  struct Entry {
    std::string key, value;
    int line = 0, index = 0;
  };
  Params() = default;
  Params(const fathom_param* p, int n, int element_line = 0) : line_(element_line) {
    for (int i = 0; i < n; ++i) entries_.push_back({p[i].key, p[i].value, p[i].line, p[i].index});
  }

  bool Has(const std::string& key) const { return Find(key) != nullptr; }
  int Line(const std::string& key) const {
    const Entry* e = Find(key);
    return e ? e->line : line_;
  }
  int line() const { return line_; }
  const std::vector<Entry>& entries() const { return entries_; }

  std::string String(const std::string& key, const std::string& def = "") const {
    const Entry* e = Find(key);
    return e ? e->value : def;
  }
  double Double(const std::string& key, double def) const {
    const Entry* e = Find(key);
    if (!e) return def;
    double v;
    if (!ParseNumber(e->value, &v)) throw ParamError(key, e->line, "expected a number, got '" + e->value + "'");
    return v;
  }
  double RequiredDouble(const std::string& key) const {
    Require(key);
    return Double(key, 0.0);
  }
  int Int(const std::string& key, int def) const {
    const Entry* e = Find(key);
    if (!e) return def;
    long v = 0;
    if (!ParseInteger(e->value, &v)) throw ParamError(key, e->line, "expected an integer, got '" + e->value + "'");
    return static_cast<int>(v);
  }
  bool Bool(const std::string& key, bool def) const {
    const Entry* e = Find(key);
    if (!e) return def;
    if (e->value == "true" || e->value == "1") return true;
    if (e->value == "false" || e->value == "0") return false;
    throw ParamError(key, e->line, "expected true or false, got '" + e->value + "'");
  }
  // size 0: any count (at least one number).
  std::vector<double> Vector(const std::string& key, std::vector<double> def, int size = 0) const {
    const Entry* e = Find(key);
    if (!e) return def;
    std::vector<double> v;
    if (!ParseNumbers(e->value, &v) || v.empty())
      throw ParamError(key, e->line, "expected numbers separated by spaces, got '" + e->value + "'");
    if (size > 0 && static_cast<int>(v.size()) != size)
      throw ParamError(key, e->line,
                       "expected " + std::to_string(size) + " numbers, got " + std::to_string(v.size()));
    return v;
  }
  void Require(const std::string& key) const {
    if (!Has(key)) throw ParamError(key, line_, "required parameter '" + key + "' is missing");
  }
  // Range check helper: throws naming the key.
  void Check(bool ok, const std::string& key, const std::string& expected) const {
    if (!ok) throw ParamError(key, Line(key), "expected " + expected + ", got '" + String(key) + "'");
  }

  // The repeated child elements <name ...> in document order, each as a Params
  // whose keys have the "name." prefix removed.
  std::vector<Params> Groups(const std::string& name) const {
    std::map<int, Params> by_index;
    const std::string prefix = name + ".";
    for (const Entry& e : entries_) {
      if (e.key.compare(0, prefix.size(), prefix) != 0 && e.key != name) continue;
      Params& g = by_index[e.index];
      if (g.entries_.empty()) g.line_ = e.line;
      Entry sub = e;
      sub.key = e.key == name ? "" : e.key.substr(prefix.size());
      g.entries_.push_back(sub);
    }
    std::vector<Params> out;
    for (auto& kv : by_index) out.push_back(std::move(kv.second));
    return out;
  }

 private:
  const Entry* Find(const std::string& key) const {
    for (const Entry& e : entries_)
      if (e.key == key) return &e;
    return nullptr;
  }
  std::vector<Entry> entries_;
  int line_ = 0;
};

struct LinkInfo {
  double xyz[3];
  double R[9];
  double axis[3];
};

struct ShapeInfo {
  int type;             // FATHOM_SHAPE_*
  double size[3];       // see fathom_shape_info
  double xyz[3];        // body FRD, m
  double R[9];          // shape -> body FRD, row-major
  std::vector<double> vertices;  // meshes: xyz triples, shape frame
  std::vector<uint32_t> indices; // meshes: triangles, three vertex indices each
};

// The host as a plugin sees it.
class Host {
 public:
  explicit Host(const fathom_host* h) : h_(h) {}
  double* Signal(const char* name, int size) const {
    double* p = h_->signal(h_->ctx, name, size);
    if (!p)
      throw std::runtime_error(std::string("bus signal '") + name + "' exists with another size than " +
                               std::to_string(size));
    return p;
  }
  int SignalSize(const char* name) const { return h_->signal_size(h_->ctx, name); }
  void LogColumn(const std::string& name, const double* value) const {
    if (h_->log_column(h_->ctx, name.c_str(), value) != 0)
      throw std::runtime_error("log column '" + name + "' is already taken");
  }
  void Metric(const std::string& name, double value) const { h_->metric(h_->ctx, name.c_str(), value); }
  void Warn(const std::string& message) const { h_->warn(h_->ctx, message.c_str()); }
  bool Link(const std::string& name, LinkInfo* out) const {
    fathom_link_info li;
    if (!h_->link(h_->ctx, name.c_str(), &li)) return false;
    std::memcpy(out, &li, sizeof li);
    return true;
  }
  const char* JointChild(const std::string& joint) const { return h_->joint_child(h_->ctx, joint.c_str()); }
  std::vector<std::string> ModelBlocks() const {
    std::vector<std::string> out;
    for (int i = 0;; ++i) {
      const char* b = h_->model_block(h_->ctx, i);
      if (!b) break;
      out.emplace_back(b);
    }
    return out;
  }
  std::vector<ShapeInfo> Collisions() const {
    std::vector<ShapeInfo> out;
    fathom_shape_info si;
    for (int i = 0; h_->collision && h_->collision(h_->ctx, i, &si); ++i) {
      ShapeInfo s;
      s.type = si.type;
      std::memcpy(s.size, si.size, sizeof s.size);
      std::memcpy(s.xyz, si.xyz, sizeof s.xyz);
      std::memcpy(s.R, si.R, sizeof s.R);
      if (si.vertices) s.vertices.assign(si.vertices, si.vertices + 3 * si.num_vertices);
      if (si.indices) s.indices.assign(si.indices, si.indices + si.num_indices);
      out.push_back(std::move(s));
    }
    return out;
  }
  // The per-instance seed (derived from the world seed). A plugin that reads
  // it in Configure must define Reset(uint64_t seed) to re-seed from it.
  uint64_t seed() const {
    seed_read_ = true;
    return h_->seed;
  }
  bool seed_read() const { return seed_read_; }
  // Update period in seconds (1/rate, or the physics step).
  double period() const { return h_->period; }
  bool owns(int dof) const { return h_->owned[dof] != 0; }
  const fathom_world_info& world() const { return *h_->world; }
  const fathom_vehicle_info* vehicle() const { return h_->vehicle; }
  const fathom_host* raw() const { return h_; }

 private:
  const fathom_host* h_;
  mutable bool seed_read_ = false;
};

struct StepInfo {
  double t;
  double dt;
  uint64_t step;
  double* wrench_out;  // controllers only
};

// One intermediate stage of a physics step (see Evaluate above).
struct StageInfo {
  double t;       // time of this stage, s
  double t0;      // start of the step, s
  double dt;      // the physics step, s
  uint64_t step;  // the step this stage belongs to
  int stage;      // 2, 3, 4 (RK4)
};

}  // namespace fathom

#include <fathom/detail/plugin_adapter.h>

// Register a plugin class (one per shared library). Controllers give the DOFs
// they own when the world file does not say (e.g. "all", "z", "u v yaw").
#define FATHOM_PLUGIN_DOFS(Type, name, kind, version, summary, dofs)                            \
  extern "C" FATHOM_EXPORT const fathom_plugin_desc* fathom_plugin_entry(void) {                \
    return ::fathom::detail::Describe<Type>(name, kind, version, summary, dofs, &Type::Parameters); \
  }
#define FATHOM_PLUGIN(Type, name, kind, version, summary) FATHOM_PLUGIN_DOFS(Type, name, kind, version, summary, "")

#endif  // FATHOM_PLUGIN_HPP_
