// references: the manual is controllers/references/reference_schedule.h.
#include <fathom/plugin.hpp>

#include "reference_schedule.h"

namespace {

using fathom::ParamError;
namespace refs = fathom::references;

class References {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    std::vector<fathom::ParamSpec> p = {Param("step.at", "double", "0", "s", "time the step takes effect")};
    for (const char* v : refs::VariableNames())
      p.push_back(Param(std::string("step.") + v, "double", "-", "m, rad, m/s, rad/s",
                        std::string("reference of ") + v + " from this step on"));
    p.push_back(Param("sine.var", "string", "", "", "variable: x y z roll pitch yaw u v w p q r (required)"));
    p.push_back(Param("sine.from", "double", "0", "s", "start"));
    p.push_back(Param("sine.to", "double", "inf", "s", "end"));
    p.push_back(Param("sine.amplitude", "double", "", "unit of var", "amplitude (required)"));
    p.push_back(Param("sine.frequency", "double", "", "Hz", "frequency (required, > 0)"));
    p.push_back(Param("sine.phase", "double", "0", "rad", "phase at from"));
    p.push_back(Param("inertial_velocity.from", "double", "0", "s", "start"));
    p.push_back(Param("inertial_velocity.to", "double", "inf", "s", "end"));
    p.push_back(Param("inertial_velocity.xdot", "double", "0", "m/s", "NED x velocity reference"));
    p.push_back(Param("inertial_velocity.ydot", "double", "0", "m/s", "NED y velocity reference"));
    p.push_back(Param("inertial_velocity.heading", "string", "reference", "",
                      "psi of eq. 3.13: reference (yaw reference) or measured (state_meas)"));
    return p;
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    for (const fathom::Params& g : params.Groups("step")) {
      refs::Step s;
      s.at = g.Double("at", 0.0);
      bool any = false;
      for (int i = 0; i < 12; ++i) {
        const std::string name = refs::VariableNames()[i];
        if (!g.Has(name)) continue;
        s.set[i] = true;
        s.value[i] = g.Double(name, 0.0);
        any = true;
      }
      if (!any) throw ParamError("step", g.line(), "<step> sets no reference: give e.g. u=\"0.3\" or yaw=\"1.57\"");
      schedule_.AddStep(s);
    }
    for (const fathom::Params& g : params.Groups("sine")) {
      refs::Sine s;
      s.var = refs::VariableIndex(g.String("var"));
      if (s.var < 0)
        throw ParamError("sine.var", g.Line("var"), "expected one of x y z roll pitch yaw u v w p q r, got '" +
                                                         g.String("var") + "'");
      if (!g.Has("amplitude") || !g.Has("frequency"))
        throw ParamError("sine", g.line(), "<sine> needs amplitude and frequency");
      s.from = g.Double("from", 0.0);
      s.to = g.Double("to", s.to);
      s.amplitude = g.Double("amplitude", 0.0);
      s.frequency = g.Double("frequency", 0.0);
      s.phase = g.Double("phase", 0.0);
      if (!(s.frequency > 0)) throw ParamError("sine.frequency", g.Line("frequency"), "expected a frequency > 0 Hz");
      if (!(s.to > s.from)) throw ParamError("sine.to", g.Line("to"), "expected a time after from");
      schedule_.AddSine(s);
    }
    for (const fathom::Params& g : params.Groups("inertial_velocity")) {
      refs::InertialVelocity s;
      s.from = g.Double("from", 0.0);
      s.to = g.Double("to", s.to);
      s.xdot = g.Double("xdot", 0.0);
      s.ydot = g.Double("ydot", 0.0);
      const std::string h = g.String("heading", "reference");
      if (h != "reference" && h != "measured")
        throw ParamError("inertial_velocity.heading", g.Line("heading"),
                         "expected reference or measured, got '" + h + "'");
      s.measured_heading = h == "measured";
      if (!(s.to > s.from)) throw ParamError("inertial_velocity.to", g.Line("to"), "expected a time after from");
      schedule_.AddInertialVelocity(s);
    }
    named_ = schedule_.Named();
    if (schedule_.NeedsMeasuredHeading()) {
      meas_ = host.Signal(FATHOM_SIG_STATE_MEAS, FATHOM_STATE_SIZE);
      state_ = host.Signal(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    }
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    ref_dot_ = host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);
  }

  // The references are a function of t (and the bus) alone: no running state.
  template <class S>
  void State(S&) {}

  void Step(const fathom::StepInfo& info) {
    double r[12], rd[12];
    double yaw = 0.0, yaw_rate = 0.0;
    if (meas_ != nullptr) {
      // "state_meas" is all zero until a sensor writes it; fall back to "state".
      bool written = false;
      for (int i = 0; i < 12; ++i) written = written || meas_[i] != 0.0;
      const double* m = written ? meas_ : state_;
      yaw = m[FATHOM_YAW];
      yaw_rate = m[FATHOM_R];
    }
    schedule_.Evaluate(info.t, r, rd, ref_[FATHOM_YAW], ref_dot_[FATHOM_YAW], yaw, yaw_rate);
    for (int i = 0; i < 12; ++i)
      if (named_[i]) {
        ref_[i] = r[i];
        ref_dot_[i] = rd[i];
      }
  }

 private:
  refs::ReferenceSchedule schedule_;
  std::array<bool, 12> named_{};
  double* ref_ = nullptr;
  double* ref_dot_ = nullptr;
  const double* meas_ = nullptr;
  const double* state_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN(References, "references", FATHOM_KIND_GUIDANCE, "1.0.0",
              "piecewise-constant and sine references of any state variable, and NED-velocity references")
