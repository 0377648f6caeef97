// Test plugin: reads the host's seed in Configure but defines no
// Reset(uint64_t seed), so it could not be reset to another seed. The wrapper
// must refuse it at configure time, saying what to add.
#include <fathom/plugin.hpp>

namespace {
class SeedNoReset {
 public:
  static std::vector<fathom::ParamSpec> Parameters() { return {}; }
  void Configure(const fathom::Params&, fathom::Host& host) { state_ = host.seed(); }
  template <class S>
  void State(S& s) {
    s(state_);
  }
  void Step(const fathom::StepInfo&) { state_ = state_ * 6364136223846793005ull + 1; }

 private:
  uint64_t state_ = 0;
};
}  // namespace

FATHOM_PLUGIN(SeedNoReset, "test_seed_no_reset", FATHOM_KIND_ENVIRONMENT, "0.0.1", "seed without Reset(seed)")
