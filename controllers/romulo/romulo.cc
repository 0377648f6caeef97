// romulo: the manual is controllers/romulo/romulo_law.h (and docs/controllers/guidance.md).
#include <fathom/plugin.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "controllers/path_common/guidance_io.h"
#include "controllers/path_common/virtual_target.h"
#include "romulo_law.h"

namespace {

using fathom::Param;
using fathom::ParamError;
using fathom::ParamSpec;
namespace path = fathom::path;
namespace romulo = fathom::romulo;

enum class YawMode { kFace, kTangent, kHold, kNone };
constexpr double kFaceHoldRadius = 0.05;  // m: closer than this to the point, the yaw is held

class Romulo {
 public:
  static std::vector<ParamSpec> Parameters() {
    std::vector<ParamSpec> p = {
        Param("kp", "vector", "0.5 0.5", "1/s", "K_p diagonal", 2),
        Param("k_gamma", "double", "0.2", "1/s", "virtual-target speed gain"),
        Param("max_speed", "double", "inf", "m/s", "clamp of |u_d| and |v_d| (the stack: 0.5)"),
        Param("yaw", "string", "tangent", "", "face | tangent | hold | none"),
        Param("face", "vector", "circle centre", "m", "x y of the point to face (yaw=\"face\")", 2),
    };
    path::GuidanceIo::AddParams(&p);
    return p;
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    const std::vector<double> kp = params.Vector("kp", {0.5, 0.5}, 2);
    g_.kp = path::Vec2(kp[0], kp[1]);
    params.Check(g_.kp.x() > 0 && g_.kp.y() > 0, "kp", "two gains > 0");
    g_.k_gamma = params.Double("k_gamma", 0.2);
    params.Check(g_.k_gamma > 0, "k_gamma", "a gain > 0");
    if (params.Has("max_speed")) {
      g_.max_speed = params.Double("max_speed", 0.0);
      params.Check(g_.max_speed > 0, "max_speed", "a speed > 0 m/s");
    }
    io_.Configure(params, host);
    const std::string yaw = params.String("yaw", "tangent");
    if (yaw == "face")
      mode_ = YawMode::kFace;
    else if (yaw == "tangent")
      mode_ = YawMode::kTangent;
    else if (yaw == "hold")
      mode_ = YawMode::kHold;
    else if (yaw == "none")
      mode_ = YawMode::kNone;
    else
      throw ParamError("yaw", params.Line("yaw"),
                       "expected face, tangent, hold or none, got '" + yaw + "'" +
                           fathom::DidYouMean(yaw, {"face", "tangent", "hold", "none"}));
    if (params.Has("face")) {
      if (mode_ != YawMode::kFace)
        throw ParamError("face", params.Line("face"), "face=\"x y\" is for yaw=\"face\" (yaw is '" + yaw + "')");
      const std::vector<double> c = params.Vector("face", {}, 2);
      face_ = path::Vec2(c[0], c[1]);
    } else if (mode_ == YawMode::kFace) {
      if (!io_.mission().has_circle)
        throw ParamError("face", params.line(), "yaw=\"face\" needs face=\"x y\" (the path has no <circle> centre)");
      face_ = io_.mission().circle_center;
    }
    switcher_ = path::GammaSwitcher(io_.mission().hysteresis);
    host.LogColumn("gamma_dot", &log_gamma_dot_);
    host.LogColumn("ref_section", &log_ref_section_);
    host.LogColumn("g_ref_u", &u_);
    host.LogColumn("g_ref_v", &v_);
    if (mode_ != YawMode::kNone) {
      host.LogColumn("g_ref_yaw", &yaw_);
      host.LogColumn("g_ref_r", &r_);
    }
  }

  // The tracker and metrics, the reference-section switcher, the virtual
  // target, the references (yaw is held in some modes) and the logged values.
  template <class S>
  void State(S& s) {
    s(io_, switcher_, target_, started_, u_, v_, yaw_, r_, log_gamma_dot_, log_ref_section_);
  }

  void Step(const fathom::StepInfo& info) {
    io_.Track();
    const path::Path& P = io_.path();
    const path::Vec2 p = io_.position();
    if (!started_) {
      yaw_ = io_.yaw();
      started_ = true;
    }
    const double gamma = target_.gamma();
    const path::PathPoint pd = path::ReferenceAt(P, &switcher_, gamma);
    double u_dot = 0.0, v_dot = 0.0, gamma_ddot = 0.0;
    const double gamma_dot = target_.gamma_dot();
    if (target_.done()) {
      u_ = v_ = 0.0;
    } else {
      romulo::Vehicle x{p, io_.yaw(), io_.nu(), io_.r()};
      romulo::Target t{pd.p, pd.d1, pd.d2, io_.mission().SpeedAt(pd.section), 0.0, gamma_dot};
      const romulo::Output o = romulo::Law(g_, x, t);
      u_ = o.u;
      v_ = o.v;
      u_dot = o.u_dot;
      v_dot = o.v_dot;
      gamma_ddot = o.gamma_ddot;
      target_.Step(o.gamma_ddot, info.dt, P.length());
    }
    double* ref = io_.ref();
    double* ref_dot = io_.ref_dot();
    ref[FATHOM_U] = u_;
    ref[FATHOM_V] = v_;
    ref_dot[FATHOM_U] = u_dot;
    ref_dot[FATHOM_V] = v_dot;
    switch (mode_) {
      case YawMode::kFace:
        if ((face_ - p).norm() > kFaceHoldRadius) {
          yaw_ = path::WrapAngle(romulo::FaceYaw(p, face_));
          r_ = romulo::FaceYawRate(p, face_, io_.velocity());
        } else {
          r_ = 0.0;
        }
        break;
      case YawMode::kTangent: {
        const bool moving = !target_.done();
        yaw_ = path::WrapAngle(pd.heading);
        r_ = moving ? pd.curvature * gamma_dot : 0.0;
        ref_dot[FATHOM_R] = moving ? pd.curvature * gamma_ddot : 0.0;
        break;
      }
      case YawMode::kHold:
        r_ = 0.0;
        break;
      case YawMode::kNone:
        break;
    }
    if (mode_ != YawMode::kNone) {
      ref[FATHOM_YAW] = yaw_;
      ref[FATHOM_R] = r_;
      ref_dot[FATHOM_YAW] = r_;
    }
    log_gamma_dot_ = target_.gamma_dot();
    log_ref_section_ = pd.section;
    io_.Publish(info.t, gamma, pd.p, target_.done());
  }

  void Finish(fathom::Host& host) {
    io_.Finish(host);
    host.Metric("ref_section_switches", switcher_.switches());
  }

 private:
  romulo::Gains g_;
  YawMode mode_ = YawMode::kTangent;
  path::Vec2 face_ = path::Vec2::Zero();
  path::GuidanceIo io_;
  path::GammaSwitcher switcher_;
  path::VirtualTarget target_;
  bool started_ = false;
  double u_ = 0.0, v_ = 0.0, yaw_ = 0.0, r_ = 0.0, log_gamma_dot_ = 0.0, log_ref_section_ = 0.0;
};

}  // namespace

FATHOM_PLUGIN(Romulo, "romulo", FATHOM_KIND_GUIDANCE, "1.0.0",
              "Romulo path following (eq. 2.3): surge and sway references, virtual target gamma, yaw modes")
