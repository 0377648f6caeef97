// The short form for controller plugins. A whole controller:
//
//   #include <fathom/controller.h>
//   // Depth PD: Z = kp (z_ref - z) - kd w   (NED: z down, w down)
//   struct DepthPd {
//     double kp = 20.0;  // N/m
//     double kd = 8.0;   // N s/m
//     FATHOM_PARAMS(DepthPd, (kp, "N/m", "proportional gain"), (kd, "N s/m", "damping gain"))
//     void Compute(const fathom::ControlInput& in, fathom::Wrench& out) {
//       out.Z = kp * (in.ref.z - in.state.z) - kd * in.state.w;
//     }
//   };
//   FATHOM_CONTROLLER(DepthPd, "depth_pd", "z")
//
// Fields listed in FATHOM_PARAMS become parameters (attributes of <plugin> in
// the world file) with their initialisers as defaults; supported types are
// double, int, bool, std::string, std::vector<double> and std::array<double, N>.
// Optional members: `void Setup(fathom::Host& host)` (after parameters are
// read; throw to reject values; host.LogColumn("err_z", &err) adds a column of
// a member to <vehicle>.csv, logged as it is at each log row); `void
// Finish(fathom::Host& host)` (after the run: host.Metric("rms_err_z", value)
// puts a number in summary.json, under the plugin's name);
// `template <class S> void State(S& s)` listing the
// members Compute changes (an integral, a filter), needed only when the struct
// is not trivially copyable (a std::string or std::vector parameter): a plain
// struct of numbers is saved, restored and reset whole; `void Reset(uint64_t
// seed)`, called after a reset has put every member back to its configured
// value (required if Setup reads host.seed()).
// `in.state` is the measured state ("state_meas"), `in.ref` / `in.ref_dot` the
// references; `out` is the body wrench (FRD, at the origin). Only the DOFs the
// world file gives the controller (dofs="...", default the third macro
// argument) reach the vehicle; the others are ignored, and the host warns once
// when one of them is nonzero (naming the DOF and the dofs="..." to write).
#ifndef FATHOM_CONTROLLER_H_
#define FATHOM_CONTROLLER_H_

#include <fathom/plugin.hpp>

namespace fathom {

struct State {
  double x, y, z, roll, pitch, yaw, u, v, w, p, q, r;
};
static_assert(sizeof(State) == FATHOM_STATE_SIZE * sizeof(double), "State must be 12 packed doubles");

struct Wrench {
  double X, Y, Z, K, M, N;
};
static_assert(sizeof(Wrench) == 6 * sizeof(double), "Wrench must be 6 packed doubles");

struct ControlInput {
  const State& state;    // measured state
  const State& ref;      // references
  const State& ref_dot;  // reference derivatives
  double t;              // s
  double dt;             // s since the previous update
};

namespace detail {

template <class T>
struct TypeName;
template <>
struct TypeName<double> {
  static constexpr const char* kName = "double";
  static constexpr int kSize = 0;
};
template <>
struct TypeName<int> {
  static constexpr const char* kName = "int";
  static constexpr int kSize = 0;
};
template <>
struct TypeName<bool> {
  static constexpr const char* kName = "bool";
  static constexpr int kSize = 0;
};
template <>
struct TypeName<std::string> {
  static constexpr const char* kName = "string";
  static constexpr int kSize = 0;
};
template <>
struct TypeName<std::vector<double>> {
  static constexpr const char* kName = "vector";
  static constexpr int kSize = 0;
};
template <size_t N>
struct TypeName<std::array<double, N>> {
  static constexpr const char* kName = "vector";
  static constexpr int kSize = static_cast<int>(N);
};

inline std::string DefaultString(double v) { return FormatDouble(v); }
inline std::string DefaultString(int v) { return std::to_string(v); }
inline std::string DefaultString(bool v) { return v ? "true" : "false"; }
inline std::string DefaultString(const std::string& v) { return v; }
template <class C>
std::string DefaultString(const C& v) {
  std::string s;
  for (double x : v) s += (s.empty() ? "" : " ") + FormatDouble(x);
  return s;
}

inline void Read(const Params& p, const char* k, double* f) { *f = p.Double(k, *f); }
inline void Read(const Params& p, const char* k, int* f) { *f = p.Int(k, *f); }
inline void Read(const Params& p, const char* k, bool* f) { *f = p.Bool(k, *f); }
inline void Read(const Params& p, const char* k, std::string* f) { *f = p.String(k, *f); }
inline void Read(const Params& p, const char* k, std::vector<double>* f) { *f = p.Vector(k, *f); }
template <size_t N>
void Read(const Params& p, const char* k, std::array<double, N>* f) {
  std::vector<double> v = p.Vector(k, std::vector<double>(f->begin(), f->end()), static_cast<int>(N));
  for (size_t i = 0; i < N; ++i) (*f)[i] = v[i];
}

template <class T>
struct SpecVisitor {
  const T& defaults;
  std::vector<ParamSpec>* out;
  template <class F>
  void operator()(const char* name, F T::*field, const char* unit, const char* help) {
    out->push_back(Param(name, TypeName<F>::kName, DefaultString(defaults.*field), unit, help,
                         TypeName<F>::kSize));
  }
};
template <class T>
struct ReadVisitor {
  const Params& params;
  T& target;
  template <class F>
  void operator()(const char* name, F T::*field, const char*, const char*) {
    Read(params, name, &(target.*field));
  }
};

template <class T, class = void>
struct HasSetup : std::false_type {};
template <class T>
struct HasSetup<T, std::void_t<decltype(std::declval<T&>().Setup(std::declval<Host&>()))>> : std::true_type {};

}  // namespace detail

// Adapts a FATHOM_PARAMS struct with Compute() to the plugin interface.
template <class T>
class ControllerPlugin {
  static_assert(!detail::HasResetNoSeed<T>::value,
                "plugin ABI v2: a controller's Reset() is Reset(uint64_t seed) now, called after every member is "
                "back at its configured value (often it is no longer needed at all)");

 public:
  static std::vector<ParamSpec> Parameters() {
    std::vector<ParamSpec> specs;
    const T defaults{};
    detail::SpecVisitor<T> v{defaults, &specs};
    T::FathomVisitParams(v);
    return specs;
  }
  void Configure(const Params& params, Host& host) {
    detail::ReadVisitor<T> v{params, impl_};
    T::FathomVisitParams(v);
    if constexpr (detail::HasSetup<T>::value) impl_.Setup(host);
    state_ = reinterpret_cast<const ::fathom::State*>(host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE));
    ref_ = reinterpret_cast<const ::fathom::State*>(host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE));
    ref_dot_ = reinterpret_cast<const ::fathom::State*>(host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE));
  }
  // The running state: the struct's own State visitor, else the whole struct.
  template <class S>
  void State(S& s) {
    if constexpr (state_detail::HasStateVisitor<T, S>::value) {
      impl_.State(s);
    } else {
      static_assert(std::is_trivially_copyable_v<T>,
                    "this controller struct is not trivially copyable (a string or vector member?): list the "
                    "members Compute changes in template <class S> void State(S& s) { s(a, b); }");
      s(impl_);
    }
  }
  template <class U = T, class = std::enable_if_t<detail::HasResetSeed<U>::value>>
  void Reset(uint64_t seed) {
    impl_.Reset(seed);
  }
  template <class U = T, class = std::enable_if_t<detail::HasFinish<U>::value>>
  void Finish(Host& host) {
    impl_.Finish(host);
  }
  void Step(const StepInfo& info) {
    Wrench out{};
    std::memcpy(&out, info.wrench_out, sizeof out);
    impl_.Compute(ControlInput{*state_, *ref_, *ref_dot_, info.t, info.dt}, out);
    std::memcpy(info.wrench_out, &out, sizeof out);
  }

 private:
  T impl_{};
  const ::fathom::State* state_ = nullptr;
  const ::fathom::State* ref_ = nullptr;
  const ::fathom::State* ref_dot_ = nullptr;
};

}  // namespace fathom

// --- FATHOM_PARAMS: a preprocessor for-each over (field, unit, help) tuples.
#define FATHOM_PP_CAT_I(a, b) a##b
#define FATHOM_PP_CAT(a, b) FATHOM_PP_CAT_I(a, b)
#define FATHOM_PP_NARG_I(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15, _16, _17, _18, \
                         _19, _20, _21, _22, _23, _24, N, ...)                                          \
  N
#define FATHOM_PP_NARG(...) \
  FATHOM_PP_NARG_I(__VA_ARGS__, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1)
#define FATHOM_PP_FE_1(m, x) m x
#define FATHOM_PP_FE_2(m, x, ...) m x FATHOM_PP_FE_1(m, __VA_ARGS__)
#define FATHOM_PP_FE_3(m, x, ...) m x FATHOM_PP_FE_2(m, __VA_ARGS__)
#define FATHOM_PP_FE_4(m, x, ...) m x FATHOM_PP_FE_3(m, __VA_ARGS__)
#define FATHOM_PP_FE_5(m, x, ...) m x FATHOM_PP_FE_4(m, __VA_ARGS__)
#define FATHOM_PP_FE_6(m, x, ...) m x FATHOM_PP_FE_5(m, __VA_ARGS__)
#define FATHOM_PP_FE_7(m, x, ...) m x FATHOM_PP_FE_6(m, __VA_ARGS__)
#define FATHOM_PP_FE_8(m, x, ...) m x FATHOM_PP_FE_7(m, __VA_ARGS__)
#define FATHOM_PP_FE_9(m, x, ...) m x FATHOM_PP_FE_8(m, __VA_ARGS__)
#define FATHOM_PP_FE_10(m, x, ...) m x FATHOM_PP_FE_9(m, __VA_ARGS__)
#define FATHOM_PP_FE_11(m, x, ...) m x FATHOM_PP_FE_10(m, __VA_ARGS__)
#define FATHOM_PP_FE_12(m, x, ...) m x FATHOM_PP_FE_11(m, __VA_ARGS__)
#define FATHOM_PP_FE_13(m, x, ...) m x FATHOM_PP_FE_12(m, __VA_ARGS__)
#define FATHOM_PP_FE_14(m, x, ...) m x FATHOM_PP_FE_13(m, __VA_ARGS__)
#define FATHOM_PP_FE_15(m, x, ...) m x FATHOM_PP_FE_14(m, __VA_ARGS__)
#define FATHOM_PP_FE_16(m, x, ...) m x FATHOM_PP_FE_15(m, __VA_ARGS__)
#define FATHOM_PP_FE_17(m, x, ...) m x FATHOM_PP_FE_16(m, __VA_ARGS__)
#define FATHOM_PP_FE_18(m, x, ...) m x FATHOM_PP_FE_17(m, __VA_ARGS__)
#define FATHOM_PP_FE_19(m, x, ...) m x FATHOM_PP_FE_18(m, __VA_ARGS__)
#define FATHOM_PP_FE_20(m, x, ...) m x FATHOM_PP_FE_19(m, __VA_ARGS__)
#define FATHOM_PP_FE_21(m, x, ...) m x FATHOM_PP_FE_20(m, __VA_ARGS__)
#define FATHOM_PP_FE_22(m, x, ...) m x FATHOM_PP_FE_21(m, __VA_ARGS__)
#define FATHOM_PP_FE_23(m, x, ...) m x FATHOM_PP_FE_22(m, __VA_ARGS__)
#define FATHOM_PP_FE_24(m, x, ...) m x FATHOM_PP_FE_23(m, __VA_ARGS__)
#define FATHOM_PARAM_VISIT_ONE(field, unit, help) v(#field, &FathomSelf::field, unit, help);

// Up to 24 parameters: FATHOM_PARAMS(Type, (field, "unit", "help"), ...)
#define FATHOM_PARAMS(Type, ...)                                                          \
  using FathomSelf = Type;                                                                \
  template <class FathomVisitor>                                                          \
  static void FathomVisitParams(FathomVisitor& v) {                                       \
    FATHOM_PP_CAT(FATHOM_PP_FE_, FATHOM_PP_NARG(__VA_ARGS__))(FATHOM_PARAM_VISIT_ONE, __VA_ARGS__) \
  }

// Register a controller struct: name as used in world files, default DOFs.
#define FATHOM_CONTROLLER_V(Type, name, dofs, version, summary)                                    \
  extern "C" FATHOM_EXPORT const fathom_plugin_desc* fathom_plugin_entry(void) {                   \
    return ::fathom::detail::Describe<::fathom::ControllerPlugin<Type>>(                           \
        name, FATHOM_KIND_CONTROLLER, version, summary, dofs, &::fathom::ControllerPlugin<Type>::Parameters); \
  }
#define FATHOM_CONTROLLER(Type, name, dofs) FATHOM_CONTROLLER_V(Type, name, dofs, "0.1.0", #Type " controller")

#endif  // FATHOM_CONTROLLER_H_
