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
    named_ = schedule_.Named();
    ref_ = host.Signal(FATHOM_SIG_REF, FATHOM_STATE_SIZE);
    ref_dot_ = host.Signal(FATHOM_SIG_REF_DOT, FATHOM_STATE_SIZE);
  }

  void Step(const fathom::StepInfo& info) {
    double r[12], rd[12];
    schedule_.Evaluate(info.t, r, rd);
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
};

}  // namespace

FATHOM_PLUGIN(References, "references", FATHOM_KIND_GUIDANCE, "1.0.0",
              "piecewise-constant and sine references of any state variable")
