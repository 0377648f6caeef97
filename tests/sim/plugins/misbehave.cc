// Test plugin: misbehaves on purpose, the ways a real plugin can go wrong, so
// the host's containment can be tested (tests/integration/abnormal_end_test.py):
// from simulated time `at` on, its step (or its configure, with at < 0) does
// `mode`:
//   segfault        writes through a null pointer (SIGSEGV)
//   abort           calls std::abort() (SIGABRT)
//   stack_overflow  recurses without end (SIGSEGV on the guard page)
//   fpe             divides an integer by zero (SIGFPE)
//   throw_int       throw 42; (not a std::exception)
//   hang            loops for ever
//   exit            calls exit(0)
//   sleep           sleeps `seconds` of wall time once, then goes on
// Until then it is an environment plugin that adds nothing.
#include <fathom/plugin.hpp>

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

// Deep enough and not a tail call: the optimiser must keep every frame.
int Recurse(volatile int* depth) {
  volatile char pad[1024];
  pad[0] = static_cast<char>(*depth);
  ++*depth;
  return Recurse(depth) + pad[0];
}

class Misbehave {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    return {fathom::RequiredParam("mode", "string", "", "what to do: segfault, abort, stack_overflow, fpe, throw_int, "
                                                        "hang, exit, sleep"),
            fathom::Param("at", "double", "0.5", "s", "from this simulated time on (< 0: in configure)"),
            fathom::Param("seconds", "double", "1", "s", "sleep: wall time to sleep")};
  }
  void Configure(const fathom::Params& p, fathom::Host&) {
    mode_ = p.String("mode");
    at_ = p.Double("at", 0.5);
    seconds_ = p.Double("seconds", 1.0);
    if (at_ < 0) Misbehaviour();
  }
  template <class S>
  void State(S& s) {
    s(slept_);
  }
  void Step(const fathom::StepInfo& info) {
    if (info.t >= at_ && at_ >= 0) Misbehaviour();
  }

 private:
  void Misbehaviour() {
    if (mode_ == "segfault") {
      volatile int* p = nullptr;
      *p = 1;
    } else if (mode_ == "abort") {
      std::abort();
    } else if (mode_ == "stack_overflow") {
      volatile int depth = 0;
      std::printf("%d\n", Recurse(&depth));
    } else if (mode_ == "fpe") {
      volatile int zero = 0, one = 1;  // both volatile: GCC turns 1 / x into a comparison
      volatile int x = one / zero;
      (void)x;
    } else if (mode_ == "throw_int") {
      throw 42;
    } else if (mode_ == "hang") {
      for (volatile unsigned long i = 0;; i = i + 1) {
      }
    } else if (mode_ == "exit") {
      std::exit(0);
    } else if (mode_ == "sleep") {
      if (slept_ == 0.0) ::usleep(static_cast<useconds_t>(seconds_ * 1e6));
      slept_ = 1.0;
    }
  }
  std::string mode_;
  double at_ = 0.5, seconds_ = 1.0, slept_ = 0.0;
};

}  // namespace

FATHOM_PLUGIN(Misbehave, "test_misbehave", FATHOM_KIND_ENVIRONMENT, "1.0.0", "misbehaves on purpose (tests)")
