// smc_simple: the manual is controllers/smc_simple/smc_simple_law.h.
#include <fathom/marine/channel_stats.h>
#include <fathom/plugin.hpp>

#include "controllers/smc_common/plugin_config.h"
#include "controllers/smc_common/reference_rates.h"
#include "smc_simple_law.h"

namespace {

using fathom::Params;
namespace smc = fathom::smc;

const char* const kNames[3] = {"u", "v", "yaw"};

class SmcSimple {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::FormatDouble;
    using fathom::Param;
    const smc::SimpleSmcGains d;
    std::vector<fathom::ParamSpec> p = {
        Param("surge.epsilon", "double", FormatDouble(d.epsilon_u), "m/s^2", "surge reaching rate epsilon (> 0)"),
        Param("surge.delta", "double", FormatDouble(d.delta_u), "m/s", "surge boundary layer (sat) or relay delta (> 0)"),
        Param("sway.epsilon", "double", FormatDouble(d.epsilon_v), "m/s^2", "sway reaching rate epsilon (> 0)"),
        Param("sway.delta", "double", FormatDouble(d.delta_v), "m/s", "sway boundary layer (sat) or relay delta (> 0)"),
        Param("yaw.c", "double", FormatDouble(d.c_yaw), "1/s", "yaw surface slope c (> 0)"),
        Param("yaw.epsilon", "double", FormatDouble(d.epsilon_yaw), "rad/s^2", "yaw reaching rate epsilon (> 0)"),
        Param("yaw.delta", "double", FormatDouble(d.delta_yaw), "rad/s",
              "yaw boundary layer (sat) or relay delta (> 0)"),
        Param("switching", "string", "sat", "", "sat (eq. 2.27), relay (eq. 2.28) or sign"),
    };
    for (const fathom::ParamSpec& s : smc::CommonParamSpecs()) p.push_back(s);
    return p;
  }

  void Configure(const Params& p, fathom::Host& host) {
    smc::SimpleSmcGains& g = gains_;
    g.epsilon_u = smc::PositiveParam(p, "surge.epsilon", g.epsilon_u);
    g.delta_u = smc::PositiveParam(p, "surge.delta", g.delta_u);
    g.epsilon_v = smc::PositiveParam(p, "sway.epsilon", g.epsilon_v);
    g.delta_v = smc::PositiveParam(p, "sway.delta", g.delta_v);
    g.c_yaw = smc::PositiveParam(p, "yaw.c", g.c_yaw);
    g.epsilon_yaw = smc::PositiveParam(p, "yaw.epsilon", g.epsilon_yaw);
    g.delta_yaw = smc::PositiveParam(p, "yaw.delta", g.delta_yaw);
    const std::string sw = p.String("switching", "sat");
    if (sw == "sat") {
      g.switching = smc::Switching::kSat;
    } else if (sw == "relay") {
      g.switching = smc::Switching::kRelay;
    } else if (sw == "sign") {
      g.switching = smc::Switching::kSign;
    } else {
      p.Check(false, "switching", "sat, relay or sign");
    }
    model_ = smc::ReadModel(p, host).model;
    rates_ = smc::ReferenceRateEstimator(smc::ReadRateSource(p));
    metrics_from_ = p.Double("metrics_from", 0.0);
    owned_ = smc::ReadOwned(host, "smc_simple");

    state_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    ref_dot_ = host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);

    smc::SimpleChannel* ch[3] = {&out_.u, &out_.v, &out_.yaw};
    for (int i = 0; i < 3; ++i) {
      if (!Owns(i)) continue;
      const std::string d = kNames[i];
      host.LogColumn("ref_" + d, &ref_log_[i]);
      host.LogColumn("err_" + d, &ch[i]->err);
      host.LogColumn("s_" + d, &ch[i]->s);
    }
  }

  // The reference differences, the logged values (held between updates) and
  // the metric sums. The laws themselves are memoryless.
  template <class S>
  void State(S& s) {
    s(rates_, out_, stats_[0], stats_[1], stats_[2], ref_log_);
  }

  void Step(const fathom::StepInfo& info) {
    const smc::PlanarState x{state_[FATHOM_U], state_[FATHOM_V], state_[FATHOM_R], state_[FATHOM_YAW]};
    const smc::PlanarReference ref{ref_[FATHOM_U], ref_[FATHOM_V], ref_[FATHOM_YAW]};
    const smc::PlanarReference ref_dot{ref_dot_[FATHOM_U], ref_dot_[FATHOM_V], ref_dot_[FATHOM_YAW]};
    const smc::ReferenceRates rates = rates_.Update(ref, ref_dot, info.dt);
    out_ = smc::SimpleSmcStep(model_, gains_, x, ref, rates, owned_.u, owned_.v, owned_.yaw);
    ref_log_[0] = ref.u;
    ref_log_[1] = ref.v;
    ref_log_[2] = ref.yaw;

    double* w = info.wrench_out;
    for (int k = 0; k < 6; ++k) w[k] = 0.0;
    const smc::SimpleChannel* ch[3] = {&out_.u, &out_.v, &out_.yaw};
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

  smc::SimpleSmcGains gains_;
  smc::Model3Dof model_;
  smc::ReferenceRateEstimator rates_;
  smc::OwnedChannels owned_;
  smc::SimpleSmcOutput out_;
  fathom::marine::ChannelStats stats_[3];
  double ref_log_[3] = {0, 0, 0};
  double metrics_from_ = 0.0;
  const double* state_ = nullptr;
  const double* ref_ = nullptr;
  const double* ref_dot_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN_DOFS(SmcSimple, "smc_simple", FATHOM_KIND_CONTROLLER, "1.0.0",
                   "simple sliding-mode control of surge, sway, yaw (thesis §4.1, eq. 4.4, 4.8, 4.12)", "u v yaw")
