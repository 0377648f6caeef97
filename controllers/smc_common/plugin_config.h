// Parameters shared by the smc_simple and smc_improved plugins: the
// controller's own 3-DOF model, the reference-derivative source, the owned
// DOFs and the metrics window. Adapter code (reads fathom::Params); the laws
// themselves are in the *_law.h headers.
//
// Model (all optional):
//   vehicle      "model" (default): m and Iz from the vehicle (mass, M_RB(6,6)
//                about the body origin) and the coefficients from the URDF's
//                gz-sim Hydrodynamics block (xDotU yDotV nDotR xU xUabsU yV
//                yVabsV nR nRabsR; missing elements are 0, as in gz-sim).
//                Coefficients a world file gives the hydrodynamics plugin are
//                not seen: give them here too.
//                "medusa" / "bluerov2_heavy": thesis Tables 3.2 / 3.3
//                (VEHICLES.md). "none": all eleven values below are required.
//   m Iz Xudot Yvdot Nrdot Xu Xuu Yv Yvv Nr Nrr
//                SNAME values (Fossen signs) replacing the preset's, one by one.
//   model_error  factor on every model value after the above (default 1;
//                1.25 = the thesis's 25 % model uncertainty).
// Derivatives of the references (reference_rates.h):
//   ref_derivatives  "difference" (default, eq. 5.4) | "signal" | "none"
// Metrics:
//   metrics_from  s, default 0: updates before this time are left out of the
//                 Finish metrics (to exclude the initial transient).
#ifndef FATHOM_CONTROLLERS_SMC_COMMON_PLUGIN_CONFIG_H_
#define FATHOM_CONTROLLERS_SMC_COMMON_PLUGIN_CONFIG_H_

#include <fathom/marine/channel_stats.h>
#include <fathom/plugin.hpp>

#include <string>
#include <vector>

#include "model3dof.h"
#include "reference_rates.h"

namespace fathom::smc {

struct SnameField {
  const char* name;      // parameter name
  const char* gz;        // gz-sim Hydrodynamics element, or nullptr
  const char* unit;
  double SnameModel::*field;
};
inline const std::vector<SnameField>& SnameFields() {
  static const std::vector<SnameField> kFields = {
      {"m", nullptr, "kg", &SnameModel::m},
      {"Iz", nullptr, "kg m^2", &SnameModel::Iz},
      {"Xudot", "xDotU", "kg", &SnameModel::Xudot},
      {"Yvdot", "yDotV", "kg", &SnameModel::Yvdot},
      {"Nrdot", "nDotR", "kg m^2", &SnameModel::Nrdot},
      {"Xu", "xU", "kg/s", &SnameModel::Xu},
      {"Xuu", "xUabsU", "kg/m", &SnameModel::Xuu},
      {"Yv", "yV", "kg/s", &SnameModel::Yv},
      {"Yvv", "yVabsV", "kg/m", &SnameModel::Yvv},
      {"Nr", "nR", "kg m^2/s", &SnameModel::Nr},
      {"Nrr", "nRabsR", "kg m^2", &SnameModel::Nrr},
  };
  return kFields;
}

inline std::vector<ParamSpec> CommonParamSpecs() {
  std::vector<ParamSpec> p = {
      Param("vehicle", "string", "model", "",
            "controller model: model (the vehicle's URDF), medusa, bluerov2_heavy, or none (give all SNAME values)"),
      Param("model_error", "double", "1", "", "factor on every model value (1.25 = thesis's 25 % uncertainty)"),
      Param("ref_derivatives", "string", "difference", "",
            "reference derivatives: difference (eq. 5.4), signal (ref_dot), none (zero)"),
      Param("metrics_from", "double", "0", "s", "metrics use the updates from this time on"),
  };
  for (const SnameField& f : SnameFields())
    p.push_back(Param(f.name, "double", "vehicle", f.unit,
                      std::string("controller model value, Fossen sign; vehicle=\"model\" reads ") +
                          (f.gz ? std::string("the URDF's <") + f.gz + ">" : std::string("the vehicle's ") +
                                                                                  (f.field == &SnameModel::m ? "mass" : "M_RB(6,6)"))));
  return p;
}

namespace detail {

inline std::string StripXmlComments(std::string s) {
  for (size_t a; (a = s.find("<!--")) != std::string::npos;) {
    const size_t b = s.find("-->", a);
    s.erase(a, b == std::string::npos ? std::string::npos : b + 3 - a);
  }
  return s;
}

// The text of <tag>...</tag> in `xml`, if present.
inline bool ElementText(const std::string& xml, const std::string& tag, std::string* out) {
  const std::string open = "<" + tag + ">";
  const size_t a = xml.find(open);
  if (a == std::string::npos) return false;
  const size_t b = xml.find("</", a + open.size());
  if (b == std::string::npos) return false;
  *out = xml.substr(a + open.size(), b - a - open.size());
  return true;
}

// The model from the vehicle: host mass and M_RB, URDF Hydrodynamics block.
inline SnameModel ModelFromVehicle(const Host& host, int line) {
  const fathom_vehicle_info* v = host.vehicle();
  if (!v) throw ParamError("vehicle", line, "vehicle='model' needs a vehicle: put the controller inside a <vehicle>");
  std::string block;
  for (const std::string& raw : host.ModelBlocks()) {
    const std::string b = StripXmlComments(raw);
    if (b.find("Hydrodynamics") != std::string::npos || b.find("hydrodynamics-system") != std::string::npos) {
      block = b;
      break;
    }
  }
  if (block.empty())
    throw ParamError("vehicle", line,
                     std::string("vehicle='model': ") + v->model_path +
                         " has no gz-sim Hydrodynamics block; give vehicle='medusa', 'bluerov2_heavy' or 'none' "
                         "with the SNAME values (m, Iz, Xudot, ...)");
  SnameModel s;
  s.m = v->mass;
  s.Iz = v->mrb[35];
  for (const SnameField& f : SnameFields()) {
    if (!f.gz) continue;
    std::string text;
    if (!ElementText(block, f.gz, &text)) continue;
    double x;
    if (!fathom::ParseNumber(text, &x))
      throw ParamError("vehicle", line,
                       std::string(v->model_path) + ": Hydrodynamics <" + f.gz + ">: expected a number, got '" + text +
                           "'");
    s.*f.field = x;
  }
  return s;
}

}  // namespace detail

struct ModelConfig {
  SnameModel sname;  // after overrides and model_error
  Model3Dof model;
  std::string source;
};

inline ModelConfig ReadModel(const Params& p, const Host& host) {
  const std::string vehicle = p.String("vehicle", "model");
  SnameModel s;
  if (vehicle == "model") {
    s = detail::ModelFromVehicle(host, p.Line("vehicle"));
  } else if (vehicle == "medusa") {
    s = MedusaModel();
  } else if (vehicle == "bluerov2_heavy") {
    s = BlueRov2HeavyModel();
  } else if (vehicle == "none") {
    for (const SnameField& f : SnameFields())
      if (!p.Has(f.name))
        throw ParamError(f.name, p.line(), std::string("vehicle='none' needs every model value: '") + f.name +
                                               "' is missing");
  } else {
    p.Check(false, "vehicle", "model, medusa, bluerov2_heavy or none");
  }
  for (const SnameField& f : SnameFields()) s.*f.field = p.Double(f.name, s.*f.field);
  const double factor = p.Double("model_error", 1.0);
  p.Check(factor > 0.0, "model_error", "a factor > 0");
  ModelConfig c;
  c.sname = Scaled(s, factor);
  c.model = Model3Dof::FromSname(c.sname);
  c.source = vehicle;
  const auto positive = [&](double x, const char* key, const char* what) {
    if (!(x > 0.0))
      throw ParamError(key, p.Line(key),
                       std::string(what) + " = " + FormatDouble(x) + " must be > 0 (the added-mass values are negative)");
  };
  positive(c.model.m_u, "Xudot", "m_u = m - Xudot");
  positive(c.model.m_v, "Yvdot", "m_v = m - Yvdot");
  positive(c.model.m_r, "Nrdot", "m_r = Iz - Nrdot");
  return c;
}

inline RateSource ReadRateSource(const Params& p) {
  const std::string s = p.String("ref_derivatives", "difference");
  if (s == "difference") return RateSource::kDifference;
  if (s == "signal") return RateSource::kSignal;
  if (s == "none") return RateSource::kNone;
  p.Check(false, "ref_derivatives", "difference, signal or none");
  return RateSource::kDifference;
}

// The DOFs this instance owns among surge (X), sway (Y) and yaw (N). Heave,
// roll or pitch are an error: these controllers have no law for them.
struct OwnedChannels {
  bool u = false, v = false, yaw = false;
  // Channel i: 0 surge, 1 sway, 2 yaw.
  bool owns(int i) const { return i == 0 ? u : i == 1 ? v : yaw; }
};
inline OwnedChannels ReadOwned(const Host& host, const char* plugin) {
  if (host.owns(FATHOM_TZ) || host.owns(FATHOM_TK) || host.owns(FATHOM_TM))
    throw std::runtime_error(std::string(plugin) +
                             " controls only u, v and yaw, but dofs= gives it heave, roll or pitch: use dofs=\"u v "
                             "yaw\" (or a subset) and another controller (pid) for z, roll, pitch");
  OwnedChannels o;
  o.u = host.owns(FATHOM_TX);
  o.v = host.owns(FATHOM_TY);
  o.yaw = host.owns(FATHOM_TN);
  if (!o.u && !o.v && !o.yaw)
    throw std::runtime_error(std::string(plugin) + " owns none of u, v, yaw: give dofs=\"u v yaw\" or a subset");
  return o;
}

// A parameter that must be > 0.
inline double PositiveParam(const Params& p, const std::string& key, double def) {
  const double v = p.Double(key, def);
  p.Check(v > 0.0, key, "a value > 0");
  return v;
}

// Per owned channel: rms_err_<d>, max_err_<d>, max_s_<d>, chatter_<d> into summary.json.
inline void ReportChannelMetrics(Host& host, const OwnedChannels& owned, const marine::ChannelStats (&stats)[3]) {
  static const char* const kNames[3] = {"u", "v", "yaw"};
  for (int i = 0; i < 3; ++i) {
    if (!owned.owns(i)) continue;
    const std::string d = kNames[i];
    host.Metric("rms_err_" + d, stats[i].rms_err());
    host.Metric("max_err_" + d, stats[i].max_err());
    host.Metric("max_s_" + d, stats[i].max_s());
    host.Metric("chatter_" + d, stats[i].chatter());
  }
}

}  // namespace fathom::smc

#endif  // FATHOM_CONTROLLERS_SMC_COMMON_PLUGIN_CONFIG_H_
