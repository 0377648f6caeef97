// thrusters: the manual is plugins/thrusters/thruster_model.h.
#include <fathom/plugin.hpp>
#include <tinyxml2.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>

#include "thruster_model.h"

namespace {

namespace fs = std::filesystem;
using fathom::ParamError;
using fathom::Params;
using fathom::thrusters::Command;
using fathom::thrusters::Dynamics;
using fathom::thrusters::Thruster;
using fathom::thrusters::ThrustCurve;

// Keys of the URDF block and of the world-file <plugin> (same names).
const std::vector<std::string> kKeys = {"max_rpm",       "forward_coefficient", "reverse_coefficient", "time_constant",
                                        "alpha",         "dynamics",            "command",             "dead_zone",
                                        "delay",         "table",               "pwm_neutral"};

// A value of the URDF block: text and where it came from.
struct UrdfValue {
  std::string text;
  int line = 0;  // line within the block
};

// The fathom::Thrusters block of the URDF, if any.
struct UrdfBlock {
  bool present = false;
  std::vector<std::string> joints;
  std::map<std::string, UrdfValue> values;
};

// One gz-sim Thruster block.
struct GzThruster {
  std::string joint;
  double coefficient = 0.0;  // N/RPM^2, both directions
  double rpm_min = 0.0, rpm_max = 0.0;
};

bool IsFathomBlock(const tinyxml2::XMLElement* p) {
  const char* f = p->Attribute("filename");
  const char* n = p->Attribute("name");
  return (f && std::string(f) == "fathom-thrusters") || (n && std::string(n) == "fathom::Thrusters");
}
bool IsGzBlock(const tinyxml2::XMLElement* p) {
  const char* f = p->Attribute("filename");
  const char* n = p->Attribute("name");
  const std::string fs = f ? f : "", ns = n ? n : "";
  return fs == "gz-sim-thruster-system" || fs == "ignition-gazebo-thruster-system" ||
         ns == "gz::sim::systems::Thruster" || ns == "ignition::gazebo::systems::Thruster";
}

std::string ElementText(const tinyxml2::XMLElement* e) {
  return fathom::thrusters::Trim(e->GetText() ? e->GetText() : "");
}

class Thrusters {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    return {
        Param("thruster.joint", "string", "", "", "thruster joint; a <thruster joint=\"..\"/> list replaces the URDF's"),
        Param("command", "string", "rpm", "", "thruster_cmd units: rpm | percent (of max_rpm) | thrust (N) | pwm (us)"),
        Param("dynamics", "string", "", "",
              "zero_order | first_order | yoerger; default: the URDF's, else first_order if a time_constant is "
              "given, yoerger if alpha is, else zero_order"),
        Param("time_constant", "double", "", "s", "first-order time constant (default: the URDF's)"),
        Param("alpha", "double", "", "1/(RPM s)", "Yoerger: dn/dt = alpha (n_c|n_c| - n|n|) (default: the URDF's)"),
        Param("max_rpm", "double", "", "RPM", "set-point saturation +-max_rpm (default: the URDF's, else a table's range)"),
        Param("forward_coefficient", "double", "", "N/RPM^2", "F = forward_coefficient RPM^2 for RPM >= 0, > 0 (default: the URDF's)"),
        Param("reverse_coefficient", "double", "", "N/RPM^2", "F = reverse_coefficient RPM^2 for RPM < 0, < 0 (default: the URDF's)"),
        Param("table", "string", "", "", "CSV thrust table (columns rpm and/or pwm, thrust or thrust_kgf), relative to the world file; replaces the coefficients"),
        Param("pwm_neutral", "double", "1500", "us", "pwm-only tables: pulse width at rest"),
        Param("dead_zone", "double", "0", "RPM", "set-points with |n_c| < dead_zone give 0"),
        Param("delay", "double", "0", "s", "transport delay of the command"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    world_step_ = host.world().step;
    const fathom_vehicle_info* vehicle = host.vehicle();
    if (!vehicle) throw ParamError("", 0, "thrusters is a vehicle plugin: put it inside a <vehicle>");
    urdf_path_ = vehicle->model_path ? vehicle->model_path : "";
    world_dir_ = fs::path(host.world().world_path).parent_path().string();
    ReadModelBlocks(host);

    // Which joints.
    std::vector<std::string> joints;
    for (const Params& g : params.Groups("thruster")) {
      if (!g.Has("joint") || g.String("joint").empty())
        throw ParamError("thruster.joint", g.line(), "<thruster>: missing required 'joint'");
      joints.push_back(g.String("joint"));
    }
    const bool world_list = !joints.empty();
    if (!world_list) {
      if (block_.present) {
        joints = block_.joints;
      } else {
        for (const GzThruster& g : gz_) joints.push_back(g.joint);
      }
    }
    if (joints.empty())
      throw ParamError("thruster.joint", params.line(),
                       "no thrusters: the model " + urdf_path_ +
                           " has no fathom::Thrusters block with <thruster joint=\"..\"/> elements and no gz-sim "
                           "Thruster blocks; list them here with <thruster joint=\"..\"/>");
    for (size_t i = 0; i < joints.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (joints[i] == joints[j])
          throw ParamError("thruster.joint", params.Line("thruster.joint"),
                           "joint '" + joints[i] + "' is listed twice (thrusters " + std::to_string(j + 1) + " and " +
                               std::to_string(i + 1) + ")");

    const Settings s = Resolve(params);
    std::vector<Thruster> bank;
    for (size_t i = 0; i < joints.size(); ++i) bank.push_back(MakeThruster(host, params, s, joints[i], i));
    bank_ = fathom::thrusters::ThrusterBank(std::move(bank), s.command, s.delay);

    // Bus and log.
    const int n = bank_.size();
    if (host.SignalSize("thruster_cmd") >= 0 && host.SignalSize("thruster_cmd") != n)
      throw ParamError("", 0,
                       "bus signal 'thruster_cmd' already has " + std::to_string(host.SignalSize("thruster_cmd")) +
                           " elements but this vehicle has " + std::to_string(n) + " thrusters");
    cmd_ = host.Signal("thruster_cmd", n);
    // Announce the unit of thruster_cmd (0 rpm, 1 percent, 2 thrust in N, 3 pwm)
    // so an allocator can refuse a mismatch instead of sending newtons as RPM.
    host.Signal("thruster_cmd_unit", 1)[0] = static_cast<double>(s.command);
    wrench_ = host.Signal(FATHOM_SIG_WRENCH, 6);
    double* geometry = host.Signal("thruster_geometry", 6 * n);
    double* limits = host.Signal("thruster_limits", 2 * n);
    rpm_ = host.Signal("thruster_rpm", n);
    thrust_ = host.Signal("thruster_thrust", n);
    for (int i = 0; i < n; ++i) {
      const Thruster& th = bank_.thrusters()[static_cast<size_t>(i)];
      for (int k = 0; k < 3; ++k) {
        geometry[6 * i + k] = th.position[k];
        geometry[6 * i + 3 + k] = th.direction[k];
      }
      limits[2 * i] = th.min_thrust();
      limits[2 * i + 1] = th.max_thrust();
    }
    for (int i = 0; i < n; ++i) host.LogColumn("rpm_" + std::to_string(i + 1), rpm_ + i);
    for (int i = 0; i < n; ++i) host.LogColumn("thrust_" + std::to_string(i + 1), thrust_ + i);
  }

  // Rotor speeds and the command delay line (thruster_rpm / thruster_thrust,
  // which the log reads, are on the bus).
  template <class S>
  void State(S& s) {
    s(bank_);
  }

  void Step(const fathom::StepInfo& info) {
    // The host zeroes "wrench" every step: skipping steps would drop the thrust.
    if (std::fabs(info.dt - world_step_) > 1e-9 * world_step_)
      throw std::runtime_error("thrusters must run at the physics rate (remove rate= from its <plugin>): it steps every " +
                               fathom::FormatDouble(info.dt) + " s, the physics every " +
                               fathom::FormatDouble(world_step_) + " s");
    const fathom::thrusters::Vector6d w = bank_.Step(info.t, info.dt, cmd_);
    for (int k = 0; k < 6; ++k) wrench_[k] += w[k];
    for (int i = 0; i < bank_.size(); ++i) {
      rpm_[i] = bank_.rpm()[static_cast<size_t>(i)];
      thrust_[i] = bank_.thrust()[i];
    }
  }

 private:
  // Everything but the per-joint geometry, after the world overrides the URDF.
  struct Settings {
    Command command = Command::kRpm;
    Dynamics dynamics = Dynamics::kZeroOrder;
    double time_constant = 0.0, alpha = 0.0, dead_zone = 0.0, delay = 0.0, pwm_neutral = 1500.0;
    std::optional<double> max_rpm, forward, reverse;
    std::optional<fathom::thrusters::TableModel> table;
    std::string table_path;
  };

  std::string BlockWhere(const std::string& key) const {
    return urdf_path_ + ": fathom::Thrusters block, <" + key + ">";
  }

  void ReadModelBlocks(const fathom::Host& host) {
    int fathom_blocks = 0;
    for (const std::string& raw : host.ModelBlocks()) {
      tinyxml2::XMLDocument doc;
      if (doc.Parse(raw.c_str(), raw.size()) != tinyxml2::XML_SUCCESS) continue;  // the loader parsed it already
      const tinyxml2::XMLElement* g = doc.RootElement();
      for (const tinyxml2::XMLElement* p = g ? g->FirstChildElement("plugin") : nullptr; p;
           p = p->NextSiblingElement("plugin")) {
        if (IsFathomBlock(p)) {
          if (++fathom_blocks > 1)
            throw ParamError("", 0,
                             urdf_path_ + ": two fathom::Thrusters blocks; one block lists all of a vehicle's thrusters");
          ReadFathomBlock(p);
        } else if (IsGzBlock(p)) {
          ReadGzBlock(p);
        }
      }
    }
  }

  void ReadFathomBlock(const tinyxml2::XMLElement* p) {
    block_.present = true;
    for (const tinyxml2::XMLElement* c = p->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      if (name == "thruster") {
        for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next())
          if (std::string(a->Name()) != "joint")
            throw ParamError("", 0, BlockWhere("thruster") + ": unknown attribute '" + a->Name() + "' (only joint)");
        const char* j = c->Attribute("joint");
        if (!j || !*j) throw ParamError("", 0, BlockWhere("thruster") + ": missing attribute 'joint'");
        block_.joints.emplace_back(j);
        continue;
      }
      if (std::find(kKeys.begin(), kKeys.end(), name) == kKeys.end()) {
        std::string known = "thruster";
        for (const std::string& k : kKeys) known += ", " + k;
        throw ParamError("", 0, BlockWhere(name) + ": unknown element (known: " + known + ")");
      }
      if (block_.values.count(name)) throw ParamError("", 0, BlockWhere(name) + ": given twice");
      block_.values[name] = {ElementText(c), c->GetLineNum()};
    }
  }

  double GzNumber(const tinyxml2::XMLElement* p, const std::string& joint, const char* key,
                  std::optional<double> def) const {
    const tinyxml2::XMLElement* e = p->FirstChildElement(key);
    if (!e) {
      if (def) return *def;
      throw ParamError("", 0,
                       urdf_path_ + ": gz-sim Thruster block of joint '" + joint + "': missing <" + key + ">");
    }
    double v;
    if (!fathom::ParseNumber(ElementText(e), &v))
      throw ParamError("", 0,
                       urdf_path_ + ": gz-sim Thruster block of joint '" + joint + "', <" + key +
                           ">: expected a number, got '" + ElementText(e) + "'");
    return v;
  }

  void ReadGzBlock(const tinyxml2::XMLElement* p) {
    GzThruster g;
    const tinyxml2::XMLElement* j = p->FirstChildElement("joint_name");
    g.joint = j ? ElementText(j) : "";
    if (g.joint.empty()) throw ParamError("", 0, urdf_path_ + ": gz-sim Thruster block without <joint_name>");
    // gz-sim: F = Ct rho D^4 w|w|, w in rad/s. Its defaults for Ct (1) and D
    // (0.02 m) describe no real thruster, so both are required here.
    const double ct = GzNumber(p, g.joint, "thrust_coefficient", std::nullopt);
    const double rho = GzNumber(p, g.joint, "fluid_density", 1000.0);
    const double d = GzNumber(p, g.joint, "propeller_diameter", std::nullopt);
    const double fmax = GzNumber(p, g.joint, "max_thrust_cmd", 1000.0);
    const double fmin = GzNumber(p, g.joint, "min_thrust_cmd", -1000.0);
    const std::string where = urdf_path_ + ": gz-sim Thruster block of joint '" + g.joint + "': ";
    if (!(ct != 0.0) || !(rho > 0.0) || !(d > 0.0))
      throw ParamError("", 0, where + "thrust_coefficient must be nonzero, fluid_density and propeller_diameter > 0");
    if (!(fmax > 0.0) || !(fmin <= 0.0))
      throw ParamError("", 0, where + "expected min_thrust_cmd <= 0 < max_thrust_cmd");
    const double w_to_rpm = fathom::thrusters::kRpmPerRadPerSecond;
    g.coefficient = std::fabs(ct) * rho * std::pow(d, 4) / (w_to_rpm * w_to_rpm);
    g.rpm_max = std::sqrt(fmax / g.coefficient);
    g.rpm_min = -std::sqrt(-fmin / g.coefficient);
    for (const GzThruster& other : gz_)
      if (other.joint == g.joint) throw ParamError("", 0, where + "two gz-sim Thruster blocks for this joint");
    gz_.push_back(g);
  }

  // World value > URDF block value.
  bool InWorld(const Params& params, const std::string& key) const { return params.Has(key); }
  bool InUrdf(const std::string& key) const { return block_.values.count(key) > 0; }
  std::optional<double> Number(const Params& params, const std::string& key) const {
    if (params.Has(key)) return params.Double(key, 0.0);
    auto it = block_.values.find(key);
    if (it == block_.values.end()) return std::nullopt;
    double v;
    if (!fathom::ParseNumber(it->second.text, &v))
      throw ParamError("", 0, BlockWhere(key) + ": expected a number, got '" + it->second.text + "'");
    return v;
  }
  std::optional<std::string> Text(const Params& params, const std::string& key) const {
    if (params.Has(key)) return params.String(key);
    auto it = block_.values.find(key);
    if (it == block_.values.end()) return std::nullopt;
    return it->second.text;
  }
  // An error about `key`, pointing at the world file if it came from there.
  [[noreturn]] void Fail(const Params& params, const std::string& key, const std::string& message) const {
    if (params.Has(key)) throw ParamError(key, params.Line(key), message);
    throw ParamError("", 0, BlockWhere(key) + ": " + message);
  }
  void CheckRange(const Params& params, const std::string& key, const std::optional<double>& v, bool ok,
                  const std::string& expected) const {
    if (v && !ok) Fail(params, key, "expected " + expected + ", got " + fathom::FormatDouble(*v));
  }

  Settings Resolve(const Params& params) const {
    Settings s;
    // command
    const std::string cmd = Text(params, "command").value_or("rpm");
    if (cmd == "rpm") s.command = Command::kRpm;
    else if (cmd == "percent") s.command = Command::kPercent;
    else if (cmd == "thrust") s.command = Command::kThrust;
    else if (cmd == "pwm") s.command = Command::kPwm;
    else Fail(params, "command", "expected rpm, percent, thrust or pwm, got '" + cmd + "'");

    // dynamics
    const std::optional<double> tau = Number(params, "time_constant");
    const std::optional<double> alpha = Number(params, "alpha");
    std::string dyn;
    if (auto d = Text(params, "dynamics")) dyn = *d;
    else if (tau && alpha) Fail(params, "alpha", "both time_constant and alpha are given: say which with dynamics=\"first_order|yoerger\"");
    else dyn = tau ? "first_order" : alpha ? "yoerger" : "zero_order";
    if (dyn == "zero" || dyn == "zero_order") s.dynamics = Dynamics::kZeroOrder;
    else if (dyn == "first_order") s.dynamics = Dynamics::kFirstOrder;
    else if (dyn == "yoerger") s.dynamics = Dynamics::kYoerger;
    else Fail(params, "dynamics", "expected zero_order, first_order or yoerger, got '" + dyn + "'");
    if (s.dynamics == Dynamics::kFirstOrder) {
      if (!tau) Fail(params, "dynamics", "first_order dynamics need a time_constant (s)");
      CheckRange(params, "time_constant", tau, *tau > 0.0, "a time constant > 0 s");
      s.time_constant = *tau;
    } else if (InWorld(params, "time_constant")) {
      Fail(params, "time_constant", "time_constant is only used by dynamics=\"first_order\"");
    }
    if (s.dynamics == Dynamics::kYoerger) {
      if (!alpha) Fail(params, "dynamics", "yoerger dynamics need alpha (1/(RPM s))");
      CheckRange(params, "alpha", alpha, *alpha > 0.0, "alpha > 0 (1/(RPM s))");
      s.alpha = *alpha;
    } else if (InWorld(params, "alpha")) {
      Fail(params, "alpha", "alpha is only used by dynamics=\"yoerger\"");
    }

    // saturation, dead zone, delay
    s.max_rpm = Number(params, "max_rpm");
    CheckRange(params, "max_rpm", s.max_rpm, s.max_rpm && *s.max_rpm > 0.0, "max_rpm > 0");
    const std::optional<double> dz = Number(params, "dead_zone");
    CheckRange(params, "dead_zone", dz, dz && *dz >= 0.0, "a dead zone >= 0");
    s.dead_zone = dz.value_or(0.0);
    const std::optional<double> delay = Number(params, "delay");
    CheckRange(params, "delay", delay, delay && *delay >= 0.0, "a delay >= 0 s");
    s.delay = delay.value_or(0.0);
    s.pwm_neutral = Number(params, "pwm_neutral").value_or(1500.0);

    // curve: a world table or world coefficients override the URDF's curve.
    const bool world_coeff = InWorld(params, "forward_coefficient") || InWorld(params, "reverse_coefficient");
    if (InWorld(params, "table") && world_coeff)
      Fail(params, "table", "give either a table or forward/reverse coefficients, not both");
    if (!InWorld(params, "table") && !world_coeff && InUrdf("table") &&
        (InUrdf("forward_coefficient") || InUrdf("reverse_coefficient")))
      Fail(params, "table", "the block gives both a table and forward/reverse coefficients");
    const bool use_table = InWorld(params, "table") || (InUrdf("table") && !world_coeff);
    if (use_table) {
      std::string file = *Text(params, "table");
      fs::path p = file;
      if (p.is_relative()) p = fs::path(InWorld(params, "table") ? world_dir_ : fs::path(urdf_path_).parent_path().string()) / p;
      s.table_path = p.lexically_normal().string();
      std::ifstream in(s.table_path, std::ios::binary);
      if (!in) Fail(params, "table", "cannot read the thrust table " + s.table_path);
      std::stringstream ss;
      ss << in.rdbuf();
      try {
        s.table = fathom::thrusters::MakeTableModel(fathom::thrusters::ParseThrustTable(ss.str()), s.pwm_neutral);
      } catch (const std::invalid_argument& e) {
        Fail(params, "table", s.table_path + ": " + e.what());
      }
      if (!s.table->rotor_is_rpm && InWorld(params, "max_rpm"))
        Fail(params, "max_rpm", "the table has no rpm column: its pwm range is the saturation");
      if (!s.table->rotor_is_rpm) s.max_rpm.reset();
      if (s.max_rpm && (-*s.max_rpm < s.table->curve.rotor_min() || *s.max_rpm > s.table->curve.rotor_max()))
        Fail(params, InWorld(params, "max_rpm") ? "max_rpm" : "table",
             "max_rpm " + fathom::FormatDouble(*s.max_rpm) + " reaches beyond the table's rpm range [" +
                 fathom::FormatDouble(s.table->curve.rotor_min()) + ", " +
                 fathom::FormatDouble(s.table->curve.rotor_max()) + "]" +
                 (InWorld(params, "max_rpm") ? std::string()
                                             : std::string(" (max_rpm from the URDF block: give max_rpm=\"...\" "
                                                           "within the table's range)")));
      if (s.command == Command::kPwm && s.table->pwm.empty())
        Fail(params, "command", "command=\"pwm\" needs a table with a pwm column");
      if (s.command == Command::kRpm && !s.table->rotor_is_rpm)
        Fail(params, "command", "command=\"rpm\" needs a table with an rpm column (this one has pwm only)");
    } else {
      s.forward = Number(params, "forward_coefficient");
      s.reverse = Number(params, "reverse_coefficient");
      if (s.command == Command::kPwm) Fail(params, "command", "command=\"pwm\" needs a table with a pwm column");
      if (InWorld(params, "pwm_neutral")) Fail(params, "pwm_neutral", "pwm_neutral is only used with a pwm-only table");
    }
    return s;
  }

  Thruster MakeThruster(const fathom::Host& host, const Params& params, const Settings& s, const std::string& joint,
                        size_t index) const {
    const std::string label = "thruster " + std::to_string(index + 1) + " (joint '" + joint + "')";
    const int line = params.Line("thruster.joint");
    Thruster th;
    const char* child = host.JointChild(joint);
    if (!child) throw ParamError("thruster.joint", line, label + ": the model " + urdf_path_ + " has no such joint");
    fathom::LinkInfo li;
    if (!host.Link(child, &li))
      throw ParamError("thruster.joint", line, label + ": child link '" + std::string(child) + "' not found");
    th.position = Eigen::Vector3d(li.xyz[0], li.xyz[1], li.xyz[2]);
    th.direction = Eigen::Vector3d(li.axis[0], li.axis[1], li.axis[2]);
    if (!(th.direction.norm() > 0.5))
      throw ParamError("thruster.joint", line,
                       label + ": the joint has no axis (fixed?): a thruster joint is continuous or revolute and its "
                               "<axis> is the direction of the force of a positive thrust");
    th.direction.normalize();

    const GzThruster* gz = nullptr;
    if (!block_.present)
      for (const GzThruster& g : gz_)
        if (g.joint == joint) gz = &g;

    if (s.table) {
      th.curve = s.table->curve;
      th.pwm = s.table->pwm;
      th.pwm_rotor = s.table->pwm_rotor;
      th.rotor_min = s.max_rpm ? -*s.max_rpm : th.curve.rotor_min();
      th.rotor_max = s.max_rpm ? *s.max_rpm : th.curve.rotor_max();
    } else {
      const std::optional<double> forward = s.forward ? s.forward : gz ? std::optional<double>(gz->coefficient) : std::nullopt;
      const std::optional<double> reverse = s.reverse ? s.reverse : gz ? std::optional<double>(-gz->coefficient) : std::nullopt;
      if (!forward || !reverse)
        throw ParamError("", 0,
                         label + ": no thrust curve: give forward_coefficient and reverse_coefficient (or a table) in "
                                 "the URDF's fathom::Thrusters block or here");
      try {
        th.curve = ThrustCurve::Quadratic(*forward, *reverse);
      } catch (const std::invalid_argument& e) {
        Fail(params, *forward > 0.0 ? "reverse_coefficient" : "forward_coefficient", e.what());
      }
      if (s.max_rpm) {
        th.rotor_min = -*s.max_rpm;
        th.rotor_max = *s.max_rpm;
      } else if (gz) {
        th.rotor_min = gz->rpm_min;
        th.rotor_max = gz->rpm_max;
      } else {
        throw ParamError("max_rpm", params.line(), label + ": max_rpm is required with a quadratic thrust curve");
      }
    }
    if (s.dead_zone >= th.rotor_max && s.dead_zone > 0.0)
      Fail(params, "dead_zone",
           "dead_zone " + fathom::FormatDouble(s.dead_zone) + " covers the whole range up to " +
               fathom::FormatDouble(th.rotor_max));
    th.dead_zone = s.dead_zone;
    th.dynamics = s.dynamics;
    th.time_constant = s.time_constant;
    th.alpha = s.alpha;
    return th;
  }

  double world_step_ = 0.0;
  std::string urdf_path_, world_dir_;
  UrdfBlock block_;
  std::vector<GzThruster> gz_;
  fathom::thrusters::ThrusterBank bank_;
  const double* cmd_ = nullptr;
  double* wrench_ = nullptr;
  double* rpm_ = nullptr;
  double* thrust_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN(Thrusters, "thrusters", FATHOM_KIND_ACTUATOR, "1.0.0",
              "thruster commands -> rotor dynamics, thrust curves -> body wrench (one instance per vehicle)")
