// aguiar: the manual is controllers/aguiar/aguiar_law.h (and docs/controllers/guidance.md).
#include <fathom/plugin.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "controllers/path_common/guidance_io.h"
#include "controllers/path_common/virtual_target.h"
#include "aguiar_law.h"

namespace {

using fathom::Param;
using fathom::ParamError;
using fathom::ParamSpec;
namespace path = fathom::path;
namespace aguiar = fathom::aguiar;

path::Vec2 ReadPair(const fathom::Params& params, const std::string& key, const path::Vec2& def) {
  const std::vector<double> v = params.Vector(key, {def.x(), def.y()}, 2);
  return path::Vec2(v[0], v[1]);
}

class Aguiar {
 public:
  static std::vector<ParamSpec> Parameters() {
    std::vector<ParamSpec> p = {
        Param("epsilon", "vector", "-1 0", "m", "(eps1, eps2); the stack's delta = eps1 = -1 m, eps2 = 0", 2),
        Param("kp", "vector", "0.5 0.5", "1/s", "K_p diagonal", 2),
        Param("k_gamma", "double", "0.5", "1/s", "virtual-target speed gain"),
        Param("error_shaping", "string", "linear", "", "linear (eq. 2.2) or tanh (the Farol stack's code)"),
        Param("yaw_lead_max", "double", "1.5708", "rad", "bound of |psi_d - psi| for the integrated yaw; >= pi: none"),
    };
    path::GuidanceIo::AddParams(&p);
    return p;
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    g_.epsilon = ReadPair(params, "epsilon", g_.epsilon);
    params.Check(g_.epsilon.x() != 0.0, "epsilon", "eps1 != 0 (Delta = [1 eps2; 0 -eps1] must be invertible)");
    g_.kp = ReadPair(params, "kp", g_.kp);
    params.Check(g_.kp.x() > 0 && g_.kp.y() > 0, "kp", "two gains > 0");
    g_.k_gamma = params.Double("k_gamma", 0.5);
    params.Check(g_.k_gamma > 0, "k_gamma", "a gain > 0");
    const std::string shaping = params.String("error_shaping", "linear");
    if (shaping == "linear")
      g_.shaping = aguiar::Shaping::kLinear;
    else if (shaping == "tanh")
      g_.shaping = aguiar::Shaping::kTanh;
    else
      throw ParamError("error_shaping", params.Line("error_shaping"), "expected linear or tanh, got '" + shaping + "'");
    lead_max_ = params.Double("yaw_lead_max", 0.5 * path::kPi);
    params.Check(lead_max_ > 0, "yaw_lead_max", "an angle > 0 rad (pi or more: no bound)");
    io_.Configure(params, host);
    switcher_ = path::GammaSwitcher(io_.mission().hysteresis);
    host.LogColumn("gamma_dot", &log_gamma_dot_);
    host.LogColumn("ref_section", &log_ref_section_);
    host.LogColumn("g_ref_u", &u_);
    host.LogColumn("g_ref_r", &r_);
    host.LogColumn("g_ref_yaw", &yaw_);
  }

  // The tracker and metrics, the reference-section switcher, the virtual
  // target, the integrated yaw reference and the logged values.
  template <class S>
  void State(S& s) {
    s(io_, switcher_, target_, started_, u_, r_, yaw_, log_gamma_dot_, log_ref_section_);
  }

  void Step(const fathom::StepInfo& info) {
    io_.Track();
    const path::Path& P = io_.path();
    if (!started_) {
      yaw_ = io_.yaw();
      started_ = true;
    }
    const double gamma = target_.gamma();
    const path::PathPoint pd = path::ReferenceAt(P, &switcher_, gamma);
    double u_dot = 0.0, r_dot = 0.0;
    if (target_.done()) {
      u_ = r_ = 0.0;
    } else {
      aguiar::Vehicle x{io_.position(), io_.yaw(), io_.nu(), io_.r()};
      aguiar::Target t{pd.p, pd.d1, pd.d2, io_.mission().SpeedAt(pd.section), 0.0, target_.gamma_dot()};
      const aguiar::Output o = aguiar::Law(g_, x, t);
      u_ = o.u;
      r_ = o.r;
      u_dot = o.u_dot;
      r_dot = o.r_dot;
      target_.Step(o.gamma_ddot, info.dt, P.length());
      // The heading reference: r_d integrated, kept within lead_max of the heading.
      const double lead = path::WrapAngle(yaw_ + r_ * info.dt - io_.yaw());
      yaw_ = path::WrapAngle(io_.yaw() + std::clamp(lead, -lead_max_, lead_max_));
    }
    double* ref = io_.ref();
    double* ref_dot = io_.ref_dot();
    ref[FATHOM_U] = u_;
    ref[FATHOM_R] = r_;
    ref[FATHOM_YAW] = yaw_;
    ref_dot[FATHOM_U] = u_dot;
    ref_dot[FATHOM_R] = r_dot;
    ref_dot[FATHOM_YAW] = r_;
    log_gamma_dot_ = target_.gamma_dot();
    log_ref_section_ = pd.section;
    io_.Publish(info.t, gamma, pd.p, target_.done());
  }

  void Finish(fathom::Host& host) {
    io_.Finish(host);
    host.Metric("ref_section_switches", switcher_.switches());
  }

 private:
  aguiar::Gains g_;
  double lead_max_ = 0.5 * path::kPi;
  path::GuidanceIo io_;
  path::GammaSwitcher switcher_;
  path::VirtualTarget target_;
  bool started_ = false;
  double u_ = 0.0, r_ = 0.0, yaw_ = 0.0, log_gamma_dot_ = 0.0, log_ref_section_ = 0.0;
};

}  // namespace

FATHOM_PLUGIN(Aguiar, "aguiar", FATHOM_KIND_GUIDANCE, "1.0.0",
              "Aguiar path following (eq. 2.2): surge and yaw-rate references, virtual target gamma")
