// los: the manual is controllers/los/los_law.h (and docs/controllers/guidance.md).
#include <fathom/plugin.hpp>

#include <string>
#include <vector>

#include "controllers/path_common/guidance_io.h"
#include "los_law.h"

namespace {

using fathom::Param;
using fathom::ParamSpec;
namespace path = fathom::path;
namespace los = fathom::los;

class Los {
 public:
  static std::vector<ParamSpec> Parameters() {
    std::vector<ParamSpec> p = {Param("lookahead", "double", "2", "m", "look-ahead distance Delta along the path")};
    path::GuidanceIo::AddParams(&p);
    return p;
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    lookahead_ = params.Double("lookahead", 2.0);
    params.Check(lookahead_ > 0, "lookahead", "a distance > 0 m");
    io_.Configure(params, host);
    host.LogColumn("g_ref_u", &u_);
    host.LogColumn("g_ref_yaw", &yaw_);
    host.LogColumn("g_ref_r", &r_);
  }

  // The tracker and metrics, the end flag and the references (the yaw one is
  // held after the end; all are logged, held between updates).
  template <class S>
  void State(S& s) {
    s(io_, done_, u_, yaw_, r_);
  }

  void Step(const fathom::StepInfo& info) {
    const path::Projection& proj = io_.Track();
    const path::Vec2 p = io_.position();
    los::Output o = los::Guide(io_.path(), proj, p, io_.velocity(), lookahead_);
    done_ = done_ || proj.past_end;
    if (done_) {
      u_ = r_ = 0.0;  // stop; the yaw reference keeps its last value
    } else {
      u_ = io_.mission().SpeedAt(proj.section);
      yaw_ = o.yaw;
      r_ = o.yaw_rate;
    }
    double* ref = io_.ref();
    double* ref_dot = io_.ref_dot();
    ref[FATHOM_U] = u_;
    ref[FATHOM_YAW] = yaw_;
    ref[FATHOM_R] = r_;
    ref_dot[FATHOM_U] = 0.0;
    ref_dot[FATHOM_YAW] = r_;
    io_.Publish(info.t, proj.along, o.target, done_);
  }

  void Finish(fathom::Host& host) { io_.Finish(host); }

 private:
  path::GuidanceIo io_;
  double lookahead_ = 2.0;
  bool done_ = false;
  double u_ = 0.0, yaw_ = 0.0, r_ = 0.0;
};

}  // namespace

FATHOM_PLUGIN(Los, "los", FATHOM_KIND_GUIDANCE, "1.0.0",
              "line-of-sight path following (eq. 2.1): yaw toward a look-ahead point, surge at the profile speed")
