// Test plugin: exercises the host API. Environment kind, vehicle-level.
// Adds a constant body wrench, registers a log column "probe_count", reports
// metrics, and fails on demand (fail_at, reject).
#include <fathom/plugin.hpp>

namespace {
class Probe {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    return {fathom::Param("wrench", "vector", "0 0 0 0 0 0", "N, N m", "body wrench added each step", 6),
            fathom::Param("fail_at", "double", "-1", "s", "fail in step at this time (< 0: never)"),
            fathom::Param("reject", "bool", "false", "", "fail in configure"),
            fathom::Param("link", "string", "", "", "a link whose x position is logged as probe_link_x"),
            fathom::Param("added_mass", "double", "0", "kg", "isotropic added mass in surge/sway/heave"),
            fathom::Param("column", "string", "probe_count", "", "name of the step-count log column")};
  }
  void Configure(const fathom::Params& p, fathom::Host& host) {
    const auto w = p.Vector("wrench", {0, 0, 0, 0, 0, 0}, 6);
    for (int i = 0; i < 6; ++i) wrench_[i] = w[i];
    fail_at_ = p.Double("fail_at", -1);
    if (p.Bool("reject", false)) throw fathom::ParamError("reject", p.Line("reject"), "rejected on purpose");
    out_ = host.Signal(FATHOM_SIG_WRENCH, 6);
    host.LogColumn(p.String("column", "probe_count"), &count_);
    const std::string link = p.String("link");
    if (!link.empty()) {
      fathom::LinkInfo li;
      if (!host.Link(link, &li)) throw fathom::ParamError("link", p.Line("link"), "no link '" + link + "'");
      link_x_ = li.xyz[0];
      host.LogColumn("probe_link_x", &link_x_);
    }
    const double ma = p.Double("added_mass", 0.0);
    double* M = host.Signal(FATHOM_SIG_ADDED_MASS, 36);
    for (int i = 0; i < 3; ++i) M[7 * i] += ma;
    seed_ = static_cast<double>(host.seed() % 1000000);
    period_ = host.period();
  }
  // The step count, and the seed it reports (a reset gives a new one; a state
  // loaded into an instance configured with another seed brings its own).
  template <class S>
  void State(S& s) {
    s(count_, seed_);
  }
  void Reset(uint64_t seed) { seed_ = static_cast<double>(seed % 1000000); }
  void Step(const fathom::StepInfo& info) {
    if (fail_at_ >= 0 && info.t >= fail_at_) throw std::runtime_error("failing on purpose");
    for (int i = 0; i < 6; ++i) out_[i] += wrench_[i];
    count_ += 1.0;
  }
  void Finish(fathom::Host& host) {
    host.Metric("steps", count_);
    host.Metric("seed_mod", seed_);
    host.Metric("period", period_);
  }

 private:
  double wrench_[6] = {};
  double* out_ = nullptr;
  double count_ = 0, link_x_ = 0, fail_at_ = -1, seed_ = 0, period_ = 0;
};
}  // namespace

FATHOM_PLUGIN(Probe, "test_probe", FATHOM_KIND_ENVIRONMENT, "0.0.1", "host API probe for tests")
