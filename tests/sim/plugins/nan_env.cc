// Test environment plugin: adds an infinite yaw moment to "wrench" from t >=
// at (at its steps and its RK4 stages alike).
#include <fathom/plugin.hpp>

#include <limits>

class NanEnv {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    return {fathom::Param("at", "double", "0.5", "s", "time from which the moment is infinite")};
  }
  void Configure(const fathom::Params& p, fathom::Host& host) {
    at_ = p.Double("at", 0.5);
    wrench_ = host.Signal(FATHOM_SIG_WRENCH, 6);
  }
  template <class S>
  void State(S&) {}
  void Step(const fathom::StepInfo& info) { Add(info.t); }
  void Evaluate(const fathom::StageInfo& stage) const { Add(stage.t); }

 private:
  void Add(double t) const {
    if (t >= at_) wrench_[FATHOM_TN] += std::numeric_limits<double>::infinity();
  }
  double at_ = 0.5;
  double* wrench_ = nullptr;
};
FATHOM_PLUGIN(NanEnv, "test_nan_env", FATHOM_KIND_ENVIRONMENT, "0.0.1", "an infinite yaw moment from t >= at")
