// Implementation of <fathom/plugin.hpp>: turns a plugin class into the C
// descriptor of plugin ABI v3. Not for plugin authors to use directly (it is a
// header only because FATHOM_PLUGIN instantiates it in the plugin's library).
#ifndef FATHOM_DETAIL_PLUGIN_ADAPTER_H_
#define FATHOM_DETAIL_PLUGIN_ADAPTER_H_

#include <fathom/plugin.h>
#include <fathom/state.h>

#include <cstdlib>
#include <cstring>
#include <exception>
#if defined(__GLIBCXX__) || defined(_LIBCPPABI_VERSION) || defined(__GNUC__)
#include <cxxabi.h>
#define FATHOM_HAVE_CXXABI 1
#endif
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace fathom::detail {

template <class T, class = void>
struct HasResetSeed : std::false_type {};
template <class T>
struct HasResetSeed<T, std::void_t<decltype(std::declval<T&>().Reset(uint64_t{0}))>> : std::true_type {};
template <class T, class = void>
struct HasResetNoSeed : std::false_type {};
template <class T>
struct HasResetNoSeed<T, std::void_t<decltype(std::declval<T&>().Reset())>> : std::true_type {};
template <class T, class = void>
struct HasFinish : std::false_type {};
template <class T>
struct HasFinish<T, std::void_t<decltype(std::declval<T&>().Finish(std::declval<Host&>()))>> : std::true_type {};

template <class T, class = void>
struct HasConstEvaluate : std::false_type {};
template <class T>
struct HasConstEvaluate<
    T, std::void_t<decltype(std::declval<const T&>().Evaluate(std::declval<const StageInfo&>()))>>
    : std::true_type {};
template <class T, class = void>
struct HasEvaluate : std::false_type {};
template <class T>
struct HasEvaluate<T, std::void_t<decltype(std::declval<T&>().Evaluate(std::declval<const StageInfo&>()))>>
    : std::true_type {};

template <class T>
struct Instance {
  explicit Instance(const fathom_host* h) : host(h) {}
  Host host;
  T plugin;
  std::vector<unsigned char> initial;  // the running state right after Configure
  std::vector<unsigned char> scratch;  // state_size's serialisation, reused by save_state
};

inline void Report(const Host& host, const char* key, int line, const char* message) {
  host.raw()->error(host.raw()->ctx, key, line, message);
}

// What the exception being handled says: what() of a std::exception, else
// its type ("threw an exception of type int"). Call from a catch block.
inline std::string CurrentExceptionMessage() {
  try {
    throw;
  } catch (const std::exception& e) {
    return e.what();
  } catch (...) {
#ifdef FATHOM_HAVE_CXXABI
    if (const std::type_info* t = abi::__cxa_current_exception_type()) {
      int status = 0;
      char* name = abi::__cxa_demangle(t->name(), nullptr, nullptr, &status);
      std::string s = "threw an exception of type " + std::string(status == 0 && name ? name : t->name()) +
                      " (not a std::exception)";
      std::free(name);
      return s;
    }
#endif
    return "threw an exception that is not a std::exception";
  }
}

// Reports the exception being handled through the host. Call from catch (...):
// nothing a plugin throws crosses the C ABI.
inline void ReportCurrentException(const Host& host) {
  try {
    const std::string m = CurrentExceptionMessage();
    Report(host, nullptr, 0, m.c_str());
  } catch (...) {
    Report(host, nullptr, 0, "threw an exception (and reporting it failed: out of memory?)");
  }
}

template <class T>
struct Adapter {
  static_assert(state_detail::HasStateVisitor<T, StateWriter>::value &&
                    state_detail::HasStateVisitor<T, StateReader>::value,
                "a fathom plugin lists its running state: template <class S> void State(S& s) { s(member, ...); } "
                "(or an empty one if Step changes nothing); see <fathom/state.h>");
  static_assert(!HasResetNoSeed<T>::value,
                "plugin ABI v2: Reset() is Reset(uint64_t seed) now, and the wrapper already puts the State "
                "members back to their configured values before calling it");

  static_assert(HasConstEvaluate<T>::value || !HasEvaluate<T>::value,
                "Evaluate(const fathom::StageInfo&) must be const: a stage evaluation has no side effects "
                "(<fathom/plugin.hpp>)");

  static void Save(T& plugin, std::vector<unsigned char>* out) {
    out->clear();
    StateWriter w(out);
    plugin.State(w);
  }

  static void* Create(const fathom_host* h) {
    try {
      return new Instance<T>(h);
    } catch (...) {
      try {
        h->error(h->ctx, nullptr, 0, CurrentExceptionMessage().c_str());
      } catch (...) {
        h->error(h->ctx, nullptr, 0, "threw an exception in its constructor");
      }
      return nullptr;
    }
  }
  static int32_t Configure(void* self, const fathom_param* p, int32_t n) {
    auto* in = static_cast<Instance<T>*>(self);
    try {
      in->plugin.Configure(Params(p, n), in->host);
      if constexpr (!HasResetSeed<T>::value) {
        if (in->host.seed_read())
          throw std::logic_error(
              "the plugin reads host.seed() in Configure but defines no Reset(uint64_t seed): it could not be "
              "reset to another seed (plugin ABI v2; add Reset(uint64_t seed) that re-seeds its random streams)");
      }
      Save(in->plugin, &in->initial);
      return 0;
    } catch (const ParamError& e) {
      Report(in->host, e.key().c_str(), e.line(), e.what());
    } catch (...) {
      ReportCurrentException(in->host);
    }
    return 1;
  }
  static int32_t Reset(void* self, uint64_t seed) {
    auto* in = static_cast<Instance<T>*>(self);
    try {
      StateReader r(in->initial.data(), in->initial.size());
      in->plugin.State(r);
      if (!r.done()) throw std::logic_error("its configured state did not read back");
      if constexpr (HasResetSeed<T>::value) in->plugin.Reset(seed);
      (void)seed;
      return 0;
    } catch (...) {
      ReportCurrentException(in->host);
    }
    return 1;
  }
  static int32_t Step(void* self, const fathom_step_info* info) {
    auto* in = static_cast<Instance<T>*>(self);
    try {
      in->plugin.Step(StepInfo{info->t, info->dt, info->step, info->wrench_out});
      return 0;
    } catch (...) {
      ReportCurrentException(in->host);
    }
    return 1;
  }
  static int32_t Evaluate(const void* self, const fathom_stage_info* info) {
    const auto* in = static_cast<const Instance<T>*>(self);
    try {
      if constexpr (HasConstEvaluate<T>::value)
        in->plugin.Evaluate(StageInfo{info->t, info->t0, info->dt, info->step, info->stage});
      return 0;
    } catch (...) {
      ReportCurrentException(in->host);
    }
    return 1;
  }
  static void Finish(void* self) {
    if constexpr (HasFinish<T>::value) {
      auto* in = static_cast<Instance<T>*>(self);
      try {
        in->plugin.Finish(in->host);
      } catch (...) {
        ReportCurrentException(in->host);
      }
    }
  }
  static uint64_t StateSize(const void* self) {
    auto* in = const_cast<Instance<T>*>(static_cast<const Instance<T>*>(self));
    try {
      Save(in->plugin, &in->scratch);
    } catch (...) {
      ReportCurrentException(in->host);
      in->scratch.clear();
    }
    return in->scratch.size();
  }
  static int32_t SaveState(const void* self, void* out, uint64_t size) {
    auto* in = const_cast<Instance<T>*>(static_cast<const Instance<T>*>(self));
    try {
      Save(in->plugin, &in->scratch);
    } catch (...) {
      ReportCurrentException(in->host);
      return 1;
    }
    if (in->scratch.size() != size) {
      Report(in->host, nullptr, 0, "save_state: the state changed size since state_size");
      return 1;
    }
    if (size) std::memcpy(out, in->scratch.data(), in->scratch.size());
    return 0;
  }
  static int32_t LoadState(void* self, const void* data, uint64_t size) {
    auto* in = static_cast<Instance<T>*>(self);
    try {
      // A bad buffer leaves the instance as it was: keep what it had.
      Save(in->plugin, &in->scratch);
      StateReader r(data, static_cast<size_t>(size));
      in->plugin.State(r);
      if (r.done()) return 0;
      StateReader back(in->scratch.data(), in->scratch.size());
      in->plugin.State(back);
      Report(in->host, nullptr, 0,
             ("load_state: " + std::to_string(size) + " bytes are not a state of this plugin").c_str());
    } catch (...) {
      ReportCurrentException(in->host);
    }
    return 1;
  }
  static void Destroy(void* self) {
    try {
      delete static_cast<Instance<T>*>(self);
    } catch (...) {
      // A destructor that throws: nothing left to report it to.
    }
  }
};

// Owns the strings behind a descriptor's param table. One per plugin library,
// a static object of the library itself: built on the first call of the entry
// point, destroyed when the library is unloaded (dlclose runs its static
// destructors), so loading and unloading a plugin any number of times leaks
// nothing.
struct DescStorage {
  std::vector<ParamSpec> specs;
  std::vector<fathom_param_info> infos;
  fathom_plugin_desc desc{};
};

template <class T>
const fathom_plugin_desc* Describe(const char* name, int kind, const char* version, const char* summary,
                                   const char* default_dofs, std::vector<ParamSpec> (*params)()) {
  static DescStorage storage;  // built once, in place (infos point into specs)
  static const bool built = [&] {
    DescStorage& s = storage;
    s.specs = params();
    for (const ParamSpec& p : s.specs)
      s.infos.push_back({p.name.c_str(), p.type.c_str(), p.size, p.required ? nullptr : p.default_value.c_str(),
                          p.unit.c_str(), p.help.c_str()});
    fathom_plugin_desc& d = s.desc;
    d.abi_version = FATHOM_ABI_VERSION;
    d.struct_size = sizeof(fathom_plugin_desc);
    d.name = name;
    d.version = version;
    d.kind = kind;
    d.summary = summary;
    d.default_dofs = default_dofs;
    d.params = s.infos.data();
    d.num_params = static_cast<int32_t>(s.infos.size());
    d.create = &Adapter<T>::Create;
    d.configure = &Adapter<T>::Configure;
    d.reset = &Adapter<T>::Reset;
    d.step = &Adapter<T>::Step;
    if constexpr (HasConstEvaluate<T>::value) d.evaluate = &Adapter<T>::Evaluate;
    d.finish = &Adapter<T>::Finish;
    d.state_size = &Adapter<T>::StateSize;
    d.save_state = &Adapter<T>::SaveState;
    d.load_state = &Adapter<T>::LoadState;
    d.destroy = &Adapter<T>::Destroy;
    return true;
  }();
  (void)built;
  return &storage.desc;
}

}  // namespace fathom::detail

#endif  // FATHOM_DETAIL_PLUGIN_ADAPTER_H_
