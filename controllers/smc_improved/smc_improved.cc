// smc_improved: the manual is controllers/smc_improved/smc_improved_law.h.
#include <fathom/marine/channel_stats.h>
#include <fathom/plugin.hpp>

#include "controllers/smc_common/plugin_config.h"
#include "controllers/smc_common/reference_rates.h"
#include "smc_improved_law.h"

namespace {

using fathom::Params;
namespace smc = fathom::smc;

struct ChannelDef {
  const char* group;  // parameter element: <surge lambda=...>
  const char* name;   // log and metric suffix: s_u, chatter_u
  smc::ImprovedChannelGains smc::ImprovedSmcGains::*gains;
};
const ChannelDef kChannels[3] = {{"surge", "u", &smc::ImprovedSmcGains::u},
                                 {"sway", "v", &smc::ImprovedSmcGains::v},
                                 {"yaw", "yaw", &smc::ImprovedSmcGains::yaw}};

class SmcImproved {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::FormatDouble;
    using fathom::Param;
    const smc::ImprovedSmcGains d;
    std::vector<fathom::ParamSpec> p;
    for (const ChannelDef& c : kChannels) {
      const smc::ImprovedChannelGains& g = d.*c.gains;
      const bool yaw = std::string(c.name) == "yaw";
      const std::string n = c.group;
      p.push_back(Param(n + ".lambda", "double", FormatDouble(g.lambda), "1/s", "surface slope lambda (> 0)"));
      p.push_back(Param(n + ".epsilon", "double", FormatDouble(g.epsilon), yaw ? "rad/s^2" : "m/s^2",
                        "switching gain epsilon (> 0)"));
      p.push_back(Param(n + ".k_c", "double", FormatDouble(g.k_c), "1/s", "exponential reaching rate k_c (> 0)"));
      p.push_back(Param(n + ".mu", "double", FormatDouble(g.mu), "s",
                        "switching-term low-pass filter: cut-off 1/mu Hz (> 0)"));
    }
    p.push_back(Param("integral_limit", "double", FormatDouble(d.integral_limit), "m",
                      "saturation of alpha~ and beta~ (integral anti-windup, > 0)"));
    for (const fathom::ParamSpec& s : smc::CommonParamSpecs()) p.push_back(s);
    return p;
  }

  void Configure(const Params& p, fathom::Host& host) {
    smc::ImprovedSmcGains g;
    for (const ChannelDef& c : kChannels) {
      smc::ImprovedChannelGains& cg = g.*c.gains;
      const std::string n = c.group;
      cg.lambda = smc::PositiveParam(p, n + ".lambda", cg.lambda);
      cg.epsilon = smc::PositiveParam(p, n + ".epsilon", cg.epsilon);
      cg.k_c = smc::PositiveParam(p, n + ".k_c", cg.k_c);
      cg.mu = smc::PositiveParam(p, n + ".mu", cg.mu);
    }
    g.integral_limit = smc::PositiveParam(p, "integral_limit", g.integral_limit);
    const smc::ModelConfig model = smc::ReadModel(p, host);
    rates_ = smc::ReferenceRateEstimator(smc::ReadRateSource(p));
    metrics_from_ = p.Double("metrics_from", 0.0);
    owned_ = smc::ReadOwned(host, "smc_improved");
    controller_ = smc::ImprovedSmc(model.model, g);

    const double dt = host.period();
    for (int i = 0; i < 3; ++i) {
      const smc::ImprovedChannelGains& cg = g.*kChannels[i].gains;
      if (Owns(i) && cg.k_c * dt >= 2.0)
        host.Warn(std::string(kChannels[i].group) + ".k_c = " + fathom::FormatDouble(cg.k_c) + " at dt = " +
                  fathom::FormatDouble(dt) + " s gives k_c dt >= 2: the discrete reaching law is unstable");
    }

    state_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    ref_dot_ = host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);

    if (owned_.u) {
      host.LogColumn("ref_u", &log_.ref[0]);
      host.LogColumn("err_u", &log_.out.u.err);
      host.LogColumn("s_u", &log_.out.u.s);
      host.LogColumn("z_u", &log_.out.u.z);
      host.LogColumn("err_alpha", &log_.out.u.integral);
      host.LogColumn("tau1av_u", &log_.out.u.tau1_av);
    }
    if (owned_.v) {
      host.LogColumn("ref_v", &log_.ref[1]);
      host.LogColumn("err_v", &log_.out.v.err);
      host.LogColumn("s_v", &log_.out.v.s);
      host.LogColumn("z_v", &log_.out.v.z);
      host.LogColumn("err_beta", &log_.out.v.integral);
      host.LogColumn("tau1av_v", &log_.out.v.tau1_av);
    }
    if (owned_.yaw) {
      host.LogColumn("ref_yaw", &log_.ref[2]);
      host.LogColumn("err_yaw", &log_.out.yaw.err);
      host.LogColumn("s_yaw", &log_.out.yaw.s);
      host.LogColumn("z_yaw", &log_.out.yaw.z);
      host.LogColumn("tau1av_yaw", &log_.out.yaw.tau1_av);
    }
  }

  // The law's filters and integrals, the reference differences, the metric
  // sums and the logged values (held between updates).
  template <class S>
  void State(S& s) {
    s(controller_, rates_, stats_[0], stats_[1], stats_[2], log_);
  }

  void Step(const fathom::StepInfo& info) {
    const smc::PlanarState x{state_[FATHOM_U], state_[FATHOM_V], state_[FATHOM_R], state_[FATHOM_YAW]};
    const smc::PlanarReference ref{ref_[FATHOM_U], ref_[FATHOM_V], ref_[FATHOM_YAW]};
    const smc::PlanarReference ref_dot{ref_dot_[FATHOM_U], ref_dot_[FATHOM_V], ref_dot_[FATHOM_YAW]};
    const smc::ReferenceRates rates = rates_.Update(ref, ref_dot, info.dt);
    log_.out = controller_.Update(info.t, info.dt, x, ref, rates, owned_.u, owned_.v, owned_.yaw);
    log_.ref[0] = ref.u;
    log_.ref[1] = ref.v;
    log_.ref[2] = ref.yaw;

    double* w = info.wrench_out;
    for (int k = 0; k < 6; ++k) w[k] = 0.0;
    const smc::ImprovedChannel* ch[3] = {&log_.out.u, &log_.out.v, &log_.out.yaw};
    const int index[3] = {FATHOM_TX, FATHOM_TY, FATHOM_TN};
    for (int i = 0; i < 3; ++i) {
      if (!Owns(i)) continue;
      w[index[i]] = ch[i]->tau;
      if (info.t >= metrics_from_ - 1e-9) stats_[i].Add(info.t, ch[i]->err, ch[i]->s, ch[i]->tau);
    }
  }

  void Finish(fathom::Host& host) { smc::ReportChannelMetrics(host, owned_, stats_); }

 private:
  bool Owns(int i) const { return owned_.owns(i); }

  struct Log {
    double ref[3] = {0, 0, 0};
    smc::ImprovedSmcOutput out;
  };

  smc::ImprovedSmc controller_;
  smc::ReferenceRateEstimator rates_;
  smc::OwnedChannels owned_;
  fathom::marine::ChannelStats stats_[3];
  double metrics_from_ = 0.0;
  Log log_;
  const double* state_ = nullptr;
  const double* ref_ = nullptr;
  const double* ref_dot_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN_DOFS(SmcImproved, "smc_improved", FATHOM_KIND_CONTROLLER, "1.0.0",
                   "improved sliding-mode control of surge, sway, yaw (thesis §4.2, eq. 4.24, 4.25, 4.30)",
                   "u v yaw")
