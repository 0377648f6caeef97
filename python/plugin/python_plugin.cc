// python — a controller-kind plugin whose controller is a Python class:
//
//   <plugin file="python" module="heading.py" class="Heading" params="kp=2 kd=1"
//           rate="10" dofs="u yaw"/>
//
// `module` is a .py file (relative to the world file), `class` a class in it
// with compute(state, ref, t, dt) -> 6 wrench values (X Y Z K M N, body FRD)
// and optionally reset(); `params` become keyword arguments of the class
// ("name=value ...", numbers as floats, anything else as a string). state is
// the measured state ("state_meas"), ref the references, both 12 numbers
// (x y z roll pitch yaw u v w p q r); t the time, dt the update period. Only the
// DOFs in dofs= reach the vehicle (default: all). The same class works as a
// fathom.World(controllers=[...]) controller.
//
// The plugin embeds the interpreter: in the fathom CLI it loads libpython and
// starts Python once; inside a Python process (fathom.World) it uses the
// running one. An exception in the Python code stops the run as a plugin
// failure (exit code 4) with the Python traceback. The Python object's own
// state is its attributes (its __dict__): they are pickled into fathom's saved
// running state, so a reset puts them back as the constructor left them (then
// calls reset()), and a clone or a restore carries them over. An attribute
// that cannot be pickled makes save_state fail with the Python error.
//
// The CPython calls live in fathom_python_impl.so (python_impl.cc), in the
// folder python/ next to this plugin: it is loaded at configure time, after
// libpython when the process has no interpreter.
#include <dlfcn.h>

#include <fathom/plugin.hpp>
#include <fathom/text.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#ifndef FATHOM_LIBPYTHON
#define FATHOM_LIBPYTHON "libpython3.so"
#endif

namespace {

namespace fs = std::filesystem;
using fathom::ParamError;

struct Api {
  void (*init)() = nullptr;
  void* (*create)(const char*, const char*, const char*, char*, size_t) = nullptr;
  int (*compute)(void*, const double*, const double*, double, double, double*, char*, size_t) = nullptr;
  int (*reset)(void*, char*, size_t) = nullptr;
  int (*dumps)(void*, char**, size_t*, char*, size_t) = nullptr;
  int (*loads)(void*, const char*, size_t, char*, size_t) = nullptr;
  void (*release)(void*) = nullptr;
};

// The folder this plugin was loaded from.
std::string ThisDir() {
  Dl_info info{};
  if (!dladdr(reinterpret_cast<void*>(&ThisDir), &info) || !info.dli_fname) return ".";
  return fs::absolute(fs::path(info.dli_fname)).parent_path().string();
}

const Api& LoadApi() {
  static Api api;
  static std::string error;
  static bool tried = false;
  if (tried) {
    if (!error.empty()) throw std::runtime_error(error);
    return api;
  }
  tried = true;
  // A Python process exports the interpreter's symbols; the CLI has none.
  if (!dlsym(RTLD_DEFAULT, "Py_IsInitialized") && !dlopen(FATHOM_LIBPYTHON, RTLD_NOW | RTLD_GLOBAL)) {
    error = std::string("cannot load ") + FATHOM_LIBPYTHON + " (install python3-dev / libpython3): " + dlerror();
    throw std::runtime_error(error);
  }
  const std::string impl = (fs::path(ThisDir()) / "python" / "fathom_python_impl.so").string();
  void* h = dlopen(impl.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!h) {
    error = "cannot load " + impl + ": " + dlerror();
    throw std::runtime_error(error);
  }
  api.init = reinterpret_cast<void (*)()>(dlsym(h, "fathom_py_init"));
  api.create = reinterpret_cast<decltype(api.create)>(dlsym(h, "fathom_py_create"));
  api.compute = reinterpret_cast<decltype(api.compute)>(dlsym(h, "fathom_py_compute"));
  api.reset = reinterpret_cast<decltype(api.reset)>(dlsym(h, "fathom_py_reset"));
  api.release = reinterpret_cast<decltype(api.release)>(dlsym(h, "fathom_py_release"));
  api.dumps = reinterpret_cast<decltype(api.dumps)>(dlsym(h, "fathom_py_dumps"));
  api.loads = reinterpret_cast<decltype(api.loads)>(dlsym(h, "fathom_py_loads"));
  if (!api.init || !api.create || !api.compute || !api.reset || !api.release || !api.dumps || !api.loads) {
    error = impl + ": missing entry points";
    throw std::runtime_error(error);
  }
  api.init();
  return api;
}

std::string PyQuote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    if (c == '\\' || c == '\'') out += '\\';
    out += c;
  }
  return out + "'";
}

// "kp=2 kd=1 name=abc" -> "{'kp': 2.0, 'kd': 1.0, 'name': 'abc'}"
std::string KwargsOf(const std::string& text, int line) {
  std::string out = "{";
  size_t i = 0;
  bool first = true;
  while (i < text.size()) {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    size_t j = i;
    while (j < text.size() && !std::isspace(static_cast<unsigned char>(text[j]))) ++j;
    if (j == i) break;
    const std::string tok = text.substr(i, j - i);
    i = j;
    const size_t eq = tok.find('=');
    if (eq == std::string::npos || eq == 0)
      throw ParamError("params", line, "expected name=value pairs, got '" + tok + "'");
    const std::string key = tok.substr(0, eq), value = tok.substr(eq + 1);
    for (char c : key)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_'))
        throw ParamError("params", line, "'" + key + "' is not a Python identifier");
    double d;
    const bool numeric = fathom::ParseNumber(value, &d);
    out += (first ? "" : ", ") + PyQuote(key) + ": " + (numeric ? "float(" + PyQuote(value) + ")" : PyQuote(value));
    first = false;
  }
  return out + "}";
}

class PythonController {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    using fathom::RequiredParam;
    return {
        RequiredParam("module", "string", "", "the .py file, relative to the world file"),
        RequiredParam("class", "string", "", "the controller class in it"),
        Param("params", "string", "", "", "keyword arguments of the class: name=value ..."),
    };
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    const Api& api = LoadApi();
    fs::path module = params.String("module");
    if (module.is_relative()) module = fs::path(host.world().world_path).parent_path() / module;
    if (!fs::exists(module)) throw ParamError("module", params.Line("module"), module.string() + ": no such file");
    const std::string kwargs = KwargsOf(params.String("params"), params.Line("params"));
    char err[8192] = {};
    void* obj = api.create(module.string().c_str(), params.String("class").c_str(), kwargs.c_str(), err, sizeof err);
    if (!obj) throw std::runtime_error(module.string() + ": " + err);
    obj_ = std::shared_ptr<void>(obj, [](void* o) { LoadApi().release(o); });
    state_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
  }

  // The Python object's attributes, pickled (see the header).
  template <class S>
  void State(S& s) {
    std::string bytes;
    if constexpr (std::is_same_v<S, fathom::StateWriter>) bytes = Dumps();
    s(bytes);
    if constexpr (std::is_same_v<S, fathom::StateReader>)
      if (s.ok()) Loads(bytes);
  }

  void Reset(uint64_t) {
    char err[8192] = {};
    if (LoadApi().reset(obj_.get(), err, sizeof err) != 0) throw std::runtime_error(err);
  }

  std::string Dumps() const {
    char err[8192] = {};
    char* data = nullptr;
    size_t n = 0;
    if (LoadApi().dumps(obj_.get(), &data, &n, err, sizeof err) != 0) throw std::runtime_error(err);
    std::string out(data, n);
    std::free(data);
    return out;
  }
  void Loads(const std::string& bytes) {
    char err[8192] = {};
    if (LoadApi().loads(obj_.get(), bytes.data(), bytes.size(), err, sizeof err) != 0) throw std::runtime_error(err);
  }

  void Step(const fathom::StepInfo& info) {
    char err[8192] = {};
    if (LoadApi().compute(obj_.get(), state_, ref_, info.t, info.dt, info.wrench_out, err, sizeof err) != 0)
      throw std::runtime_error(err);
  }

 private:
  std::shared_ptr<void> obj_;
  const double* state_ = nullptr;
  const double* ref_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN_DOFS(PythonController, "python", FATHOM_KIND_CONTROLLER, "0.1.0",
                   "a controller written in Python: compute(state, ref, t, dt) -> wrench", "all")
