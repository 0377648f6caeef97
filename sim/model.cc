#include "sim/model.h"

#include <fathom/marine/names.h>
#include <fathom/text.h>

#include <cmath>
#include <cstring>
#include <map>
#include <sstream>

#include "sim/error.h"
#include "sim/frames.h"
#include "sim/run_length.h"
#include "sim/start_overlap.h"

namespace fathom {
namespace {

uint64_t Fnv1a(const std::string& s, uint64_t h = 1469598103934665603ull) {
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

const std::vector<std::string> kDofWords = {"u", "v", "w", "x", "y", "z", "roll", "pitch", "yaw", "p", "q", "r",
                                            "surge", "sway", "heave", "depth", "heading", "all"};

uint64_t PeriodOf(const PluginSpec& ps, double step) {
  if (!(ps.rate > 0)) return 1;
  const auto p = static_cast<uint64_t>(std::llround(1.0 / (ps.rate * step)));
  return p == 0 ? 1 : p;
}

}  // namespace

int DofIndex(const std::string& d) {
  static const std::map<std::string, int> kMap = {
      {"x", 0}, {"u", 0}, {"surge", 0}, {"X", 0},   {"y", 1},    {"v", 1},       {"sway", 1},  {"Y", 1},
      {"z", 2}, {"w", 2}, {"heave", 2}, {"depth", 2}, {"Z", 2},  {"roll", 3},    {"p", 3},     {"K", 3},
      {"pitch", 4}, {"q", 4}, {"M", 4}, {"yaw", 5}, {"r", 5},    {"heading", 5}, {"N", 5}};
  auto it = kMap.find(d);
  return it == kMap.end() ? -1 : it->second;
}

std::string PluginModel::Label(const std::string& vehicle_name) const {
  std::string s = "plugin '" + spec.name + "'";
  if (spec.name != desc().name) s += " (" + std::string(desc().name) + ")";
  if (vehicle >= 0) s += " of vehicle '" + vehicle_name + "'";
  return s;
}

uint64_t Model::InstanceSeed(uint64_t world_seed, const std::string& scope) {
  return SplitMix64(world_seed ^ Fnv1a(scope));
}

std::shared_ptr<const Model> Model::Compile(const WorldSpec& spec, PluginLoader* loader) {
  std::shared_ptr<Model> m(new Model());
  m->spec_ = spec;
  const WorldSpec& w = m->spec_;
  const double steps = std::round(w.duration / w.step);
  if (!(steps <= static_cast<double>(kMaxStepsEver))) {
    std::ostringstream msg;
    msg << "<physics>: " << steps << " physics steps (duration " << w.duration << " s / step " << w.step
        << " s) is more than any run can take (2^53 = " << static_cast<double>(kMaxStepsEver)
        << ", where the step count stops being exact; at a nominal "
        << 1e6 * kNominalSecondsPerVehicleStep << " us per vehicle step it would take about "
        << ReadableSeconds(steps * kNominalSecondsPerVehicleStep * static_cast<double>(std::max<size_t>(1, w.vehicles.size())))
        << "): lengthen the step or shorten the duration";
    throw InputError(w.path, w.physics_line, msg.str());
  }
  m->total_steps_ = static_cast<uint64_t>(steps);
  if (m->total_steps_ == 0) throw InputError(w.path, 0, "the duration is shorter than one physics step");
  m->log_period_ = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (w.log_rate * w.step))));

  const auto load = [&](const PluginSpec& ps) {
    try {
      return loader->Load(loader->Resolve(ps.file, w.dir));
    } catch (const InputError& e) {
      throw InputError(w.path, ps.line, "<plugin file=\"" + ps.file + "\">: " + e.what());
    }
  };

  m->vehicles_.resize(w.vehicles.size());
  for (size_t vi = 0; vi < w.vehicles.size(); ++vi) {
    const VehicleSpec& vs = w.vehicles[vi];
    VehicleEntry& v = m->vehicles_[vi];
    v.spec = vs;
    try {
      v.model = LoadVehicleModel(vs.model);
    } catch (const InputError& e) {
      throw InputError(w.path, vs.line, "vehicle '" + vs.name + "': " + e.what());
    }
    // <vehicle mass_scale>: every body quantity below (M_RB, the plugins'
    // vehicle info, Bullet's body) reads the scaled mass and inertia.
    v.model.mass *= vs.mass_scale;
    v.model.inertia_com *= vs.mass_scale;
    // The body origin's rigid-body mass matrix, in FRD (sim/rigid_body.h uses the same).
    const Eigen::Matrix3d& F = frames::FrdFromFlu();
    const Eigen::Vector3d r_g = F * v.model.com;
    const Eigen::Matrix3d I_g = F * v.model.inertia_com * F;
    v.M_RB = math::RigidBodyMass(v.model.mass, r_g, I_g);
    v.info.mass = v.model.mass;
    for (int i = 0; i < 3; ++i) {
      v.info.cog[i] = r_g[i];
      for (int j = 0; j < 3; ++j) v.info.inertia_cog[3 * i + j] = I_g(i, j);
    }
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) v.info.mrb[6 * i + j] = v.M_RB(i, j);

    int owner[6] = {-1, -1, -1, -1, -1, -1};
    for (const PluginSpec& ps : vs.plugins) {
      PluginModel pm;
      pm.spec = ps;
      pm.library = load(ps);
      pm.vehicle = static_cast<int>(vi);
      pm.scope = vs.name + "/" + ps.name;
      pm.period = PeriodOf(ps, w.step);
      const int kind = pm.kind();
      const std::string label = pm.Label(vs.name);
      if (kind == FATHOM_KIND_CONTROLLER) {
        std::vector<std::string> dofs = ps.dofs;
        if (!ps.dofs_given) {
          std::istringstream in(pm.desc().default_dofs ? pm.desc().default_dofs : "");
          std::string tok;
          while (in >> tok) dofs.push_back(tok);
          if (dofs.empty()) dofs.push_back("all");
        }
        for (const std::string& d : dofs) {
          // "all", or one DOF: the range [first, last] of wrench components.
          int first = 0, last = 5;
          if (d != "all") {
            first = last = DofIndex(d);
            if (first < 0)
              throw InputError(w.path, ps.line, label + ": unknown DOF '" + d + "' in dofs" + DidYouMean(d, kDofWords));
          }
          for (int k = first; k <= last; ++k) {
            if (owner[k] == static_cast<int>(v.plugins.size()))  // this plugin: "u u", or "all" and "u"
              throw InputError(w.path, ps.line,
                               label + ": dofs names DOF " + marine::kWrenchNames[k] + " (" +
                                   marine::kStateNames[6 + k] + ") twice (\"all\" includes every DOF)");
            if (owner[k] >= 0) {
              const PluginModel& other = v.plugins[static_cast<size_t>(owner[k])];
              throw InputError(w.path, ps.line,
                               label + " and " + other.Label(vs.name) + " (line " + std::to_string(other.spec.line) +
                                   ") both own DOF " + marine::kWrenchNames[k] + " (" + marine::kStateNames[6 + k] +
                                   "): each DOF has one controller; split them with dofs=\"...\"");
            }
            owner[k] = static_cast<int>(v.plugins.size());
            pm.owned[k] = 1;
          }
        }
      } else if (ps.dofs_given) {
        throw InputError(w.path, ps.line, label + ": dofs= is for controllers; this plugin is a " + KindName(kind));
      }
      v.has_sensor |= kind == FATHOM_KIND_SENSOR;
      v.has_actuator |= kind == FATHOM_KIND_ACTUATOR;
      v.plugins.push_back(std::move(pm));
    }
    bool has_controller = false, has_allocator = false;
    for (const PluginModel& p : v.plugins) {
      has_controller |= p.kind() == FATHOM_KIND_CONTROLLER;
      has_allocator |= p.kind() == FATHOM_KIND_ALLOCATOR;
    }
    if (has_controller && v.has_actuator && !has_allocator)
      throw InputError(w.path, vs.line,
                       "vehicle '" + vs.name + "' has controllers and an actuator plugin but no allocator: the "
                       "commanded wrench tau would never reach the thrusters. Add an allocator plugin, or drop the "
                       "actuator to apply tau directly");
  }
  // The vector is final: the info strings can point into it now.
  for (VehicleEntry& v : m->vehicles_) {
    v.info.name = v.spec.name.c_str();
    v.info.model_path = v.model.path.c_str();
  }
  for (const PluginSpec& ps : w.plugins) {
    PluginModel pm;
    pm.spec = ps;
    pm.library = load(ps);
    pm.scope = "world/" + ps.name;
    pm.period = PeriodOf(ps, w.step);
    if (ps.dofs_given) throw InputError(w.path, ps.line, pm.Label("") + ": dofs= is for vehicle controllers");
    m->world_plugins_.push_back(std::move(pm));
  }

  // What a saved state must match: the schedule, the vehicles and every
  // plugin instance with its library and parameters (not the seed).
  uint64_t h = Fnv1a(w.path);
  const auto mix = [&](const std::string& s) { h = Fnv1a(s + '\x1f', h); };
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %llu %d %d", w.step, w.log_rate,
                static_cast<unsigned long long>(m->total_steps_), static_cast<int>(w.integrator),
                static_cast<int>(w.contacts));
  mix(buf);
  const auto mix_plugin = [&](const PluginModel& p) {
    mix(p.scope);
    mix(p.library->path);
    mix(p.desc().version);
    for (const ParamEntry& e : p.spec.params) mix(e.key + "=" + e.value);
  };
  for (const VehicleEntry& v : m->vehicles_) {
    mix(v.spec.name);
    mix(v.model.path);
    std::snprintf(buf, sizeof buf, "%.17g", v.spec.mass_scale);
    mix(buf);
    for (const PluginModel& p : v.plugins) mix_plugin(p);
  }
  for (const PluginModel& p : m->world_plugins_) mix_plugin(p);
  m->fingerprint_ = h;
  if (w.contacts) CheckStartOverlaps(*m);
  return m;
}

}  // namespace fathom
