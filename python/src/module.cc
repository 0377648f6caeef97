// _fathom: the C++ half of the Python module `fathom` (python/fathom/ is the
// Python half, docs/python.md the manual). Two classes:
//
//   World      one running state of a compiled world (sim/simulation.h), with
//              Python-side ideal controllers (set_wrench / set_thrust, through
//              the engine's external commands) and Python controllers called in
//              the controllers phase of the step (the engine's controller hook).
//   VecEnv     python/src/vector_env.h's VectorEnvCore: N running states of
//              one compiled model (or per-env models when values are
//              randomized), stepped in C++ across threads with the GIL
//              released; observations and actions are numpy views of buffers
//              it owns (zero-copy, no per-step allocation).
//
// Errors: InputError (bad world, override, argument) -> fathom.InputError (a
// ValueError), DivergedError -> fathom.DivergedError, PluginRuntimeError ->
// fathom.PluginError (both RuntimeError). Messages are the CLI's, file:line first.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <fathom/marine/names.h>
#include <fathom/signals.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "sim/error.h"
#include "sim/model.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"
#include "python/src/vector_env.h"

namespace py = pybind11;

namespace fathom {
namespace {

WorldSpec LoadSpec(const std::string& path, const Overrides& overrides, const py::object& seed,
                   const py::object& duration) {
  WorldSpec spec = LoadWorld(path, overrides);
  if (!seed.is_none()) spec.seed = seed.cast<uint64_t>();
  if (!duration.is_none()) {
    const double d = duration.cast<double>();
    if (!(d > 0) || !std::isfinite(d)) throw InputError("duration: expected a number of seconds > 0, got " + std::to_string(d));
    spec.duration = d;
  }
  return spec;
}


// None = all six; a string "u v yaw"; or a sequence of words or indices.
std::array<bool, 6> ParseDofs(const py::object& dofs) {
  std::array<bool, 6> owned{};
  if (dofs.is_none()) {
    owned.fill(true);
    return owned;
  }
  std::vector<py::object> items;
  if (py::isinstance<py::str>(dofs)) {
    std::string s = dofs.cast<std::string>(), tok;
    for (char& c : s)
      if (c == ',') c = ' ';
    size_t i = 0;
    while (i < s.size()) {
      while (i < s.size() && s[i] == ' ') ++i;
      size_t j = i;
      while (j < s.size() && s[j] != ' ') ++j;
      if (j > i) items.push_back(py::str(s.substr(i, j - i)));
      i = j;
    }
  } else {
    for (py::handle h : dofs) items.push_back(py::reinterpret_borrow<py::object>(h));
  }
  for (const py::object& o : items) {
    if (py::isinstance<py::str>(o)) {
      const std::string w = o.cast<std::string>();
      if (w == "all") {
        owned.fill(true);
        continue;
      }
      const int k = DofIndex(w);
      if (k < 0)
        throw InputError("unknown DOF '" + w + "': expected u v w p q r, x y z roll pitch yaw, X Y Z K M N, "
                         "surge sway heave depth heading, or all");
      owned[static_cast<size_t>(k)] = true;
    } else {
      const int k = o.cast<int>();
      if (k < 0 || k > 5) throw InputError("DOF index " + std::to_string(k) + " out of range 0..5");
      owned[static_cast<size_t>(k)] = true;
    }
  }
  return owned;
}

py::array_t<double> Copy(const double* p, py::ssize_t n) {
  py::array_t<double> a(n);
  std::memcpy(a.mutable_data(), p, sizeof(double) * static_cast<size_t>(n));
  return a;
}

// A contiguous float64 view of `o` with exactly `n` elements (a copy only when
// `o` is not already one).
py::array_t<double, py::array::c_style | py::array::forcecast> Vector(const py::object& o, py::ssize_t n,
                                                                      const std::string& what) {
  auto a = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(o);
  if (!a) throw InputError(what + ": expected a sequence of " + std::to_string(n) + " numbers");
  if (a.size() != n)
    throw InputError(what + ": expected " + std::to_string(n) + " values, got " + std::to_string(a.size()));
  return a;
}

// ---------------------------------------------------------------- World

struct PyController {
  py::object obj;
  int vehicle = 0;
  std::array<bool, 6> owned{};
  uint64_t period = 1;
  bool has_reset = false;
};

class World {
 public:
  World(const std::string& path, const py::object& seed, const Overrides& overrides, const py::object& duration) {
    const WorldSpec spec = LoadSpec(path, overrides, seed, duration);
    sim_ = std::make_unique<Simulation>(CompileShared(spec), spec.seed);
    Init();
  }
  explicit World(std::unique_ptr<Simulation> sim) : sim_(std::move(sim)) { Init(); }

  Simulation& sim() { return *sim_; }
  const Simulation& sim() const { return *sim_; }

  int Vehicle(const py::object& v) const {
    if (py::isinstance<py::int_>(v)) {
      const int i = v.cast<int>();
      if (i < 0 || i >= sim_->num_vehicles()) throw py::index_error("vehicle index " + std::to_string(i) + " out of range");
      return i;
    }
    const std::string name = v.cast<std::string>();
    std::string names;
    for (int i = 0; i < sim_->num_vehicles(); ++i) {
      if (sim_->vehicle_name(i) == name) return i;
      names += (i ? ", '" : "'") + sim_->vehicle_name(i) + "'";
    }
    throw py::key_error("no vehicle '" + name + "' in world " + sim_->spec().name + " (vehicles: " + names + ")");
  }

  bool Step(uint64_t n) {
    bool more = true;
    if (controllers_.empty()) {
      py::gil_scoped_release release;
      for (uint64_t i = 0; i < n && more; ++i) more = sim_->Step();
    } else {
      for (uint64_t i = 0; i < n && more; ++i) more = sim_->Step();
    }
    return more && sim_->step_count() <= sim_->total_steps();
  }

  // Steps for `duration` seconds (to the world's end when None); returns the steps taken.
  uint64_t Run(const py::object& duration) {
    const uint64_t first = sim_->step_count();
    uint64_t n = sim_->total_steps() + 1;
    if (!duration.is_none()) {
      const double d = duration.cast<double>();
      if (!(d >= 0)) throw InputError("run: duration must be >= 0 s");
      n = static_cast<uint64_t>(std::llround(d / sim_->spec().step));
    }
    Step(n);
    return sim_->step_count() - first;
  }

  void Reset(const py::object& seed) {
    if (seed.is_none())
      sim_->Reset();
    else
      sim_->Reset(seed.cast<uint64_t>());
    for (PyController& c : controllers_)
      if (c.has_reset) c.obj.attr("reset")();
  }

  std::unique_ptr<World> Clone() const {
    auto w = std::make_unique<World>(sim_->Clone());
    w->owned_ = owned_;
    w->tau_ = tau_;
    py::object deepcopy = py::module_::import("copy").attr("deepcopy");
    for (const PyController& c : controllers_) {
      PyController d = c;
      d.obj = deepcopy(c.obj);
      w->controllers_.push_back(d);
    }
    w->InstallHook();
    return w;
  }

  // The engine's saved state; with Python controllers, framed with theirs:
  // kPyMagic, the engine's byte count (8 bytes, little-endian), the engine's
  // bytes, then a pickle of (each controller's __dict__, the held commands
  // owned_ and tau_ they and set_wrench wrote). The held commands matter: a
  // controller at 10 Hz holds its output between updates.
  static constexpr char kPyMagic[9] = "FATHOMPY";

  py::bytes SaveState() const {
    const std::vector<unsigned char> b = sim_->SaveState();
    if (controllers_.empty()) return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
    py::list dicts;
    for (const PyController& c : controllers_) {
      if (!py::hasattr(c.obj, "__dict__"))
        throw InputError("save_state: controller " + std::string(py::repr(c.obj)) +
                         " has no __dict__ (its attributes are the state fathom saves)");
      dicts.append(c.obj.attr("__dict__"));
    }
    py::bytes tail;
    try {
      tail = py::module_::import("pickle").attr("dumps")(py::make_tuple(dicts, owned_, tau_));
    } catch (py::error_already_set& e) {
      throw InputError("save_state: a Python controller's attributes cannot be pickled: " + std::string(e.what()));
    }
    std::string out(kPyMagic, 8);
    const uint64_t n = b.size();
    for (int k = 0; k < 8; ++k) out += static_cast<char>((n >> (8 * k)) & 0xff);
    out.append(reinterpret_cast<const char*>(b.data()), b.size());
    out += std::string(tail);
    return py::bytes(out);
  }
  void RestoreState(const py::bytes& b) {
    const std::string s = b;
    const bool framed = s.size() >= 16 && s.compare(0, 8, kPyMagic, 8) == 0;
    if (!framed) {
      if (!controllers_.empty())
        throw InputError("restore_state: these bytes hold no Python controller state, but this world has " +
                         std::to_string(controllers_.size()) + " Python controller(s) (saved before they were added?)");
      sim_->RestoreState(std::vector<unsigned char>(s.begin(), s.end()));
      return;
    }
    uint64_t n = 0;
    for (int k = 0; k < 8; ++k) n |= static_cast<uint64_t>(static_cast<unsigned char>(s[8 + k])) << (8 * k);
    if (n > s.size() - 16) throw InputError("restore_state: truncated state (" + std::to_string(s.size()) + " bytes)");
    py::tuple t = py::module_::import("pickle").attr("loads")(py::bytes(s.substr(16 + n)));
    py::list dicts = t[0];
    if (dicts.size() != controllers_.size())
      throw InputError("restore_state: the state was saved with " + std::to_string(dicts.size()) +
                       " Python controller(s), this world has " + std::to_string(controllers_.size()));
    auto owned = t[1].cast<std::vector<std::array<bool, 6>>>();
    auto tau = t[2].cast<std::vector<std::array<double, 6>>>();
    if (owned.size() != owned_.size() || tau.size() != tau_.size())
      throw InputError("restore_state: the state was saved from a world with another number of vehicles");
    // The engine first: it checks the bytes and leaves the state unchanged when they do not fit.
    sim_->RestoreState(std::vector<unsigned char>(s.begin() + 16, s.begin() + 16 + static_cast<std::ptrdiff_t>(n)));
    for (size_t i = 0; i < controllers_.size(); ++i) {
      py::dict d = controllers_[i].obj.attr("__dict__");
      d.clear();
      d.attr("update")(dicts[i]);
    }
    owned_ = std::move(owned);
    tau_ = std::move(tau);
    for (int i = 0; i < sim_->num_vehicles(); ++i) Push(i);
  }

  py::array_t<double> State(const py::object& v) const {
    py::array_t<double> a(FATHOM_STATE_SIZE);
    sim_->CurrentState(Vehicle(v), a.mutable_data());
    return a;
  }

  py::array_t<double> Signal(const py::object& v, const std::string& name) const {
    const int i = Vehicle(v);
    const double* p = sim_->signal(i, name);
    if (!p) throw py::key_error("vehicle '" + sim_->vehicle_name(i) + "' has no bus signal '" + name + "'");
    return Copy(p, sim_->signal_size(i, name));
  }

  void SetWrench(const py::object& v, const py::object& tau, const py::object& dofs) {
    const int i = Vehicle(v);
    const std::array<bool, 6> own = ParseDofs(dofs);
    auto a = Vector(tau, 6, "set_wrench: tau");
    for (int k = 0; k < 6; ++k)
      if (own[k]) {
        if (!std::isfinite(a.data()[k])) throw InputError("set_wrench: tau[" + std::to_string(k) + "] is not finite");
        owned_[i][k] = true;
        tau_[i][k] = a.data()[k];
      }
    Push(i);
  }

  void SetThrust(const py::object& v, const py::object& f) {
    const int i = Vehicle(v);
    const int n = sim_->signal_size(i, "thruster_cmd");
    if (n <= 0)
      throw InputError("set_thrust: vehicle '" + sim_->vehicle_name(i) +
                       "' has no thrusters (no \"thruster_cmd\" signal: add <plugin file=\"thrusters\"/>)");
    auto a = Vector(f, n, "set_thrust: commands");
    sim_->SetExternalThrust(i, a.data(), n);
  }

  void Release(const py::object& v) {
    const int i = Vehicle(v);
    owned_[i].fill(false);
    sim_->ClearExternal(i);
  }

  void AddController(const py::object& obj, const py::object& vehicle, const py::object& dofs, double rate) {
    PyController c;
    c.obj = obj;
    c.vehicle = Vehicle(vehicle);
    c.owned = ParseDofs(dofs);
    c.period = 1;
    if (rate > 0) c.period = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (rate * sim_->spec().step))));
    c.has_reset = py::hasattr(obj, "reset");
    for (const PyController& o : controllers_)
      if (o.vehicle == c.vehicle)
        for (int k = 0; k < 6; ++k)
          if (o.owned[k] && c.owned[k])
            throw InputError("controller " + std::string(py::repr(obj)) + ": DOF " + marine::kWrenchNames[k] +
                             " of vehicle '" + sim_->vehicle_name(c.vehicle) + "' is owned by another Python controller");
    controllers_.push_back(c);
    InstallHook();
  }

  py::dict Metrics() const {
    py::dict d;
    for (const auto& [scope, plugins] : sim_->metrics()) {
      py::dict pd;
      for (const auto& [plugin, values] : plugins) {
        py::dict vd;
        for (const auto& [name, value] : values) vd[py::str(name)] = value;
        pd[py::str(plugin)] = vd;
      }
      d[py::str(scope)] = pd;
    }
    return d;
  }

 private:
  void Init() {
    owned_.assign(static_cast<size_t>(sim_->num_vehicles()), {});
    tau_.assign(static_cast<size_t>(sim_->num_vehicles()), {});
  }
  void Push(int i) {
    bool own[6];
    for (int k = 0; k < 6; ++k) own[k] = owned_[i][k];
    sim_->SetExternalWrench(i, own, tau_[i].data());
  }
  void InstallHook() {
    if (controllers_.empty()) {
      sim_->SetControllerHook({});
      return;
    }
    sim_->SetControllerHook([this](double t, uint64_t step) { RunControllers(t, step); });
  }
  // In the controllers phase (GIL held: World::Step keeps it when there are controllers).
  void RunControllers(double t, uint64_t step) {
    const double dt = sim_->spec().step;
    for (PyController& c : controllers_) {
      if (step % c.period != 0) continue;
      const int i = c.vehicle;
      py::array_t<double> state = Copy(sim_->signal(i, FATHOM_SIG_STATE_MEAS), FATHOM_STATE_SIZE);
      py::array_t<double> ref = Copy(sim_->signal(i, FATHOM_SIG_REF), FATHOM_STATE_SIZE);
      py::object out = c.obj.attr("compute")(state, ref, t, dt * static_cast<double>(c.period));
      auto a = Vector(out, 6, std::string(py::repr(c.obj)) + ".compute() result");
      for (int k = 0; k < 6; ++k)
        if (c.owned[k]) {
          owned_[i][k] = true;
          tau_[i][k] = a.data()[k];
        }
      Push(i);
    }
  }

  std::unique_ptr<Simulation> sim_;
  std::vector<std::array<bool, 6>> owned_;
  std::vector<std::array<double, 6>> tau_;
  std::vector<PyController> controllers_;
};

// A numpy view of a buffer owned by `owner` (kept alive by the array).
template <class T>
py::array View(T* data, std::vector<py::ssize_t> shape, py::handle owner, bool writeable) {
  py::array a(py::dtype::of<T>(), shape, data, owner);
  if (!writeable) a.attr("setflags")(py::arg("write") = false);
  return a;
}

}  // namespace
}  // namespace fathom

PYBIND11_MODULE(_fathom, m) {
  using namespace fathom;
  m.doc() = "fathom's C++ core (use the `fathom` package)";
  py::register_exception<InputError>(m, "InputError", PyExc_ValueError);
  py::register_exception<DivergedError>(m, "DivergedError", PyExc_RuntimeError);
  py::register_exception<PluginRuntimeError>(m, "PluginError", PyExc_RuntimeError);
  {
    py::list names, wrench;
    for (const char* n : marine::kStateNames) names.append(n);
    for (const char* n : marine::kWrenchNames) wrench.append(n);
    m.attr("STATE_NAMES") = py::tuple(names);
    m.attr("WRENCH_NAMES") = py::tuple(wrench);
  }

  py::class_<World>(m, "World")
      .def(py::init<const std::string&, const py::object&, const Overrides&, const py::object&>(), py::arg("path"),
           py::arg("seed") = py::none(), py::arg("overrides") = Overrides{}, py::arg("duration") = py::none())
      .def("step", &World::Step, py::arg("n") = 1)
      .def("run", &World::Run, py::arg("duration") = py::none())
      .def("reset", &World::Reset, py::arg("seed") = py::none())
      .def("clone", &World::Clone)
      .def("save_state", &World::SaveState)
      .def("restore_state", &World::RestoreState, py::arg("state"))
      .def("state", &World::State, py::arg("vehicle") = 0)
      .def("signal", &World::Signal, py::arg("vehicle"), py::arg("name"))
      .def("set_wrench", &World::SetWrench, py::arg("vehicle"), py::arg("tau"), py::arg("dofs") = py::none())
      .def("set_thrust", &World::SetThrust, py::arg("vehicle"), py::arg("commands"))
      .def("release", &World::Release, py::arg("vehicle"))
      .def("add_controller", &World::AddController, py::arg("controller"), py::arg("vehicle"), py::arg("dofs"),
           py::arg("rate"))
      .def("open_logs", [](World& w, const std::string& dir) { w.sim().OpenLogs(dir); }, py::arg("dir"))
      .def("flush_logs", [](World& w) { w.sim().FlushLogs(); })
      .def("log_columns", [](const World& w, const py::object& v) { return w.sim().log_columns(w.Vehicle(v)); },
           py::arg("vehicle") = 0)
      .def_property_readonly("metrics", &World::Metrics)
      .def_property_readonly("time", [](const World& w) { return w.sim().time(); })
      .def_property_readonly("step_count", [](const World& w) { return w.sim().step_count(); })
      .def_property_readonly("total_steps", [](const World& w) { return w.sim().total_steps(); })
      .def_property_readonly("dt", [](const World& w) { return w.sim().spec().step; })
      .def_property_readonly("duration", [](const World& w) { return w.sim().spec().duration; })
      .def_property_readonly("seed", [](const World& w) { return w.sim().seed(); })
      .def_property_readonly("name", [](const World& w) { return w.sim().spec().name; })
      .def_property_readonly("path", [](const World& w) { return w.sim().spec().path; })
      .def_property_readonly("done", [](const World& w) { return w.sim().step_count() > w.sim().total_steps(); })
      .def_property_readonly("vehicles", [](const World& w) {
        std::vector<std::string> v;
        for (int i = 0; i < w.sim().num_vehicles(); ++i) v.push_back(w.sim().vehicle_name(i));
        return v;
      });

  py::class_<VectorEnvCore>(m, "VecEnv")
      .def(py::init([](const std::string& path, const Overrides& overrides, int num_envs, const std::string& vehicle,
                       const std::string& action, const py::object& dofs, double control_rate, int threads,
                       bool measured) {
             const std::array<bool, 6> owned = ParseDofs(dofs);
             py::gil_scoped_release release;
             return std::make_unique<VectorEnvCore>(path, overrides, num_envs, vehicle, action, owned, control_rate,
                                                    threads, measured);
           }),
           py::arg("path"), py::arg("overrides"), py::arg("num_envs"), py::arg("vehicle"), py::arg("action"),
           py::arg("dofs"), py::arg("control_rate"), py::arg("threads"), py::arg("measured"))
      .def("reset", &VectorEnvCore::Reset, py::arg("which"), py::arg("seeds"),
           py::arg("overrides") = std::vector<Overrides>{}, py::call_guard<py::gil_scoped_release>())
      .def("step", &VectorEnvCore::Step, py::call_guard<py::gil_scoped_release>())
      .def("error", &VectorEnvCore::error)
      .def("state_bytes", [](VectorEnvCore& e, int i) {
        if (i < 0 || i >= e.num_envs()) throw py::index_error("env " + std::to_string(i) + " out of range");
        const std::vector<unsigned char> b = e.sim(i).SaveState();
        return py::bytes(reinterpret_cast<const char*>(b.data()), b.size());
      })
      .def_property_readonly("num_envs", &VectorEnvCore::num_envs)
      .def_property_readonly("action_dim", &VectorEnvCore::action_dim)
      .def_property_readonly("threads", &VectorEnvCore::threads)
      .def_property_readonly("period", &VectorEnvCore::period)
      .def_property_readonly("dt", &VectorEnvCore::dt)
      .def_property_readonly("obs", [](py::object self) {
        VectorEnvCore& e = self.cast<VectorEnvCore&>();
        return View(e.obs(), {e.num_envs(), FATHOM_STATE_SIZE}, self, false);
      })
      .def_property_readonly("actions", [](py::object self) {
        VectorEnvCore& e = self.cast<VectorEnvCore&>();
        return View(e.actions(), {e.num_envs(), std::max(e.action_dim(), 1)}, self, true);
      })
      .def_property_readonly("times", [](py::object self) {
        VectorEnvCore& e = self.cast<VectorEnvCore&>();
        return View(e.times(), {e.num_envs()}, self, false);
      })
      .def_property_readonly("failed", [](py::object self) {
        VectorEnvCore& e = self.cast<VectorEnvCore&>();
        return View(e.failed(), {e.num_envs()}, self, false);
      });
}
