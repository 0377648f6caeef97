// Reading a vehicle's thrusters (marine-model layer): the URDF's
// fathom::Thrusters block or its gz-sim Thruster blocks, each thruster joint's
// child-link pose and axis, parameter overrides, thrust tables -> the
// thrusters of thruster_model.h, validated, or an error naming what is wrong
// and where. One reader for the thrusters plugin (overrides: the world file's
// <plugin file="thrusters" .../>), `fathom identify` and `fathom vehicle`
// (overrides: their own settings), so they cannot read a model differently.
//
// Pure apart from reading a thrust table file: the caller hands over the
// model's <gazebo> blocks and two lookups (joint -> child link, link -> pose
// in body FRD), the way the plugin host gives them to plugins. Needs tinyxml2
// (see gazebo_block.h).
//
// Configuration: the URDF's block (numbers are defaults for every thruster,
// thrusters numbered 1..n in block order; position and direction come from each
// joint: its child link's origin and the joint axis):
//   <gazebo>
//     <plugin filename="fathom-thrusters" name="fathom::Thrusters">
//       <thruster joint="thruster1_joint"/>  ...
//       <max_rpm>3200</max_rpm>
//       <forward_coefficient>2.8126e-6</forward_coefficient>
//       <reverse_coefficient>-2.4304e-6</reverse_coefficient>
//       <time_constant>0.2</time_constant>
//     </plugin>
//   </gazebo>
// Without that block, gz-sim Thruster blocks (gz-sim-thruster-system) are read
// instead, one thruster per block in block order: F = Ct rho D^4 w|w| (w in rad/s)
// gives forward_coefficient = |Ct| rho D^4 (2 pi/60)^2 = -reverse_coefficient, and
// min/max_thrust_cmd (default -1000/1000 N, as gz-sim) give min/max_rpm; dynamics
// default to zero_order. Every parameter below may also be given as an
// override (the world file's <plugin file="thrusters">), which replaces the
// URDF's value for all thrusters.
//
//   parameter            default                unit        meaning
//   thruster.joint       URDF block             -           <thruster joint=".."/> list replacing the URDF's
//   command              rpm                    -           rpm | percent | thrust | pwm
//   dynamics             first_order if a       -           zero_order (or zero) | first_order | yoerger
//                        time_constant is set,
//                        yoerger if alpha is,
//                        else zero_order
//   time_constant        -                      s           first_order time constant (> 0)
//   alpha                -                      1/(RPM s)   yoerger coefficient (> 0)
//   max_rpm              -                      RPM         saturation +-max_rpm (required for a quadratic
//                                                           curve; a table's rpm range otherwise)
//   forward_coefficient  -                      N/RPM^2     quadratic curve, n >= 0 (> 0)
//   reverse_coefficient  -                      N/RPM^2     quadratic curve, n < 0 (< 0)
//   table                -                      -           CSV thrust table (replaces the coefficients);
//                                                           relative to the file that names it
//   pwm_neutral          1500                   us          pwm-only tables: the rest pulse width
//   dead_zone            0                      RPM         |n_c| < dead_zone -> 0
//   delay                0                      s           transport delay of the command
//
// Frames: positions and directions are body FRD at the body origin (m, unit
// vectors), exactly what the lookups return; the reader does not convert.
//
// Errors: ThrusterConfigError. source() kOverride: an override is wrong (or
// one is needed), key() names it and line() is its line; the message does
// not repeat the key. kModel: the URDF is wrong; the message starts with
// "URDF:LINE: " (just "URDF: " when the blocks carry no lines) and key() is "".
#ifndef FATHOM_MARINE_THRUSTER_CONFIG_H_
#define FATHOM_MARINE_THRUSTER_CONFIG_H_

#include <fathom/input_file.h>
#include <fathom/marine/gazebo_block.h>
#include <fathom/marine/thruster_model.h>
#include <fathom/text.h>
#include <tinyxml2.h>

#include <Eigen/Core>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fathom::marine {

// A link frame as the plugin host gives it (fathom_link_info): body FRD at the
// body origin.
struct LinkPose {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // link origin, m
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // link -> body FRD
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();  // the link's parent joint axis (unit; zero if fixed)
};

// The vehicle model as the reader sees it.
struct ThrusterModelView {
  std::string path;                // the URDF: named in messages; a table= in it is relative to its folder
  std::vector<ModelBlock> blocks;  // its <gazebo> blocks, in file order
  std::function<std::optional<std::string>(const std::string& joint)> joint_child;  // joint -> child link
  std::function<std::optional<LinkPose>(const std::string& link)> link;             // link -> pose
};

// One override, keyed as the thrusters plugin's parameters.
struct ThrusterOverride {
  std::string key, value;
  int line = 0;  // where it was given (0: unknown)
};

struct ThrusterOverrides {
  std::vector<ThrusterOverride> values;  // keys of ThrusterParameterKeys(), each at most once
  // A <thruster joint=".."/> list replacing the URDF's, in order: key
  // "thruster.joint", value the joint name ("" = the joint is missing).
  std::vector<ThrusterOverride> joints;
  std::string base_dir;  // a relative table= override resolves against it ("": the working directory)
  int line = 0;          // where the overrides were given: errors about a key they do not hold

  const ThrusterOverride* Find(const std::string& key) const {
    for (const ThrusterOverride& o : values)
      if (o.key == key) return &o;
    return nullptr;
  }
  void Set(const std::string& key, const std::string& value, int at = 0) {
    for (ThrusterOverride& o : values)
      if (o.key == key) {
        o.value = value;
        o.line = at;
        return;
      }
    values.push_back({key, value, at});
  }
};

// What the reader returns: the thrusters in order, with their joints.
struct ThrusterConfig {
  std::vector<std::string> joints;  // thruster i's joint
  std::vector<Thruster> thrusters;
  Command command = Command::kRpm;
  double delay = 0.0;      // s
  std::string table_path;  // the thrust table read ("" if none)
};

class ThrusterConfigError : public std::invalid_argument {
 public:
  enum class Source { kModel, kOverride };
  ThrusterConfigError(Source source, std::string key, int line, const std::string& message)
      : std::invalid_argument(message), source_(source), key_(std::move(key)), line_(line) {}
  Source source() const { return source_; }
  const std::string& key() const { return key_; }
  int line() const { return line_; }

 private:
  Source source_;
  std::string key_;
  int line_;
};

// The parameter keys (URDF block elements and overrides alike), besides the
// <thruster joint=".."/> list.
inline const std::vector<std::string>& ThrusterParameterKeys() {
  static const std::vector<std::string> kKeys = {"max_rpm", "forward_coefficient", "reverse_coefficient",
                                                 "time_constant", "alpha", "dynamics", "command", "dead_zone",
                                                 "delay", "table", "pwm_neutral"};
  return kKeys;
}

// Whether a <plugin> element of a <gazebo> block is fathom's thrusters block,
// or a gz-sim Thruster block.
inline bool IsThrustersBlock(const tinyxml2::XMLElement* p) {
  const char* f = p->Attribute("filename");
  const char* n = p->Attribute("name");
  return (f && std::string(f) == "fathom-thrusters") || (n && std::string(n) == "fathom::Thrusters");
}
inline bool IsGzThrusterBlock(const tinyxml2::XMLElement* p) {
  const char* f = p->Attribute("filename");
  const char* n = p->Attribute("name");
  const std::string fs = f ? f : "", ns = n ? n : "";
  return fs == "gz-sim-thruster-system" || fs == "ignition-gazebo-thruster-system" ||
         ns == "gz::sim::systems::Thruster" || ns == "ignition::gazebo::systems::Thruster";
}

namespace thruster_config_detail {

namespace fs = std::filesystem;

inline std::string Num(double v) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

inline std::string ElementText(const tinyxml2::XMLElement* e) { return Trim(e->GetText() ? e->GetText() : ""); }

class Reader {
 public:
  Reader(const ThrusterModelView& model, const ThrusterOverrides& overrides) : m_(model), o_(overrides) {}

  ThrusterConfig Read() {
    ReadModelBlocks();
    const std::vector<std::string>& keys = ThrusterParameterKeys();
    for (const ThrusterOverride& k : o_.values)
      if (std::find(keys.begin(), keys.end(), k.key) == keys.end())
        throw ThrusterConfigError(ThrusterConfigError::Source::kOverride, k.key, k.line ? k.line : o_.line,
                                  "not a thrusters parameter" + DidYouMean(k.key, keys));

    // Which joints.
    std::vector<JointRef> joints;
    for (const ThrusterOverride& j : o_.joints) {
      if (j.value.empty())
        throw ThrusterConfigError(ThrusterConfigError::Source::kOverride, "thruster.joint", j.line ? j.line : o_.line,
                                  "<thruster>: missing required 'joint'");
      joints.push_back({j.value, true, j.line ? j.line : o_.line});
    }
    if (joints.empty()) {
      if (block_.present) {
        joints = block_.joints;
      } else {
        for (const GzThruster& g : gz_) joints.push_back({g.joint, false, g.line});
      }
    }
    if (joints.empty()) {
      if (block_.present)
        ModelFail(block_.line, "fathom::Thrusters block: no thrusters: it lists no <thruster joint=\"..\"/>");
      ModelFail(0,
                "no thrusters: the URDF has no fathom::Thrusters block (<gazebo><plugin filename=\"fathom-thrusters\"> "
                "listing <thruster joint=\"..\"/>) and no gz-sim Thruster blocks (docs/plugins/thrusters.md); a "
                "world file can also list them: <plugin file=\"thrusters\"><thruster joint=\"..\"/></plugin>");
    }
    for (size_t i = 0; i < joints.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (joints[i].name == joints[j].name)
          JointFail(joints[i], "joint '" + joints[i].name + "' is listed twice (thrusters " + std::to_string(j + 1) +
                                   " and " + std::to_string(i + 1) + ")");

    Resolve();
    ThrusterConfig cfg;
    for (size_t i = 0; i < joints.size(); ++i) {
      cfg.joints.push_back(joints[i].name);
      cfg.thrusters.push_back(MakeThruster(joints[i], i));
    }
    cfg.command = s_.command;
    cfg.delay = s_.delay;
    cfg.table_path = s_.table_path;
    return cfg;
  }

 private:
  struct JointRef {
    std::string name;
    bool from_override = false;
    int line = 0;  // override line, or URDF line
  };
  struct UrdfValue {
    std::string text;
    int line = 0;  // URDF line (0: unknown)
  };
  // The fathom::Thrusters block, if any.
  struct UrdfBlock {
    bool present = false;
    int line = 0;
    std::vector<JointRef> joints;
    std::map<std::string, UrdfValue> values;
  };
  // One gz-sim Thruster block.
  struct GzThruster {
    std::string joint;
    int line = 0;
    double coefficient = 0.0;  // N/RPM^2, both directions
    double rpm_min = 0.0, rpm_max = 0.0;
  };
  // Everything but the per-joint geometry, after the overrides replace the URDF's values.
  struct Settings {
    Command command = Command::kRpm;
    Dynamics dynamics = Dynamics::kZeroOrder;
    double time_constant = 0.0, alpha = 0.0, dead_zone = 0.0, delay = 0.0, pwm_neutral = 1500.0;
    std::optional<double> max_rpm, forward, reverse;
    std::optional<TableModel> table;
    std::string table_path;
  };

  // ---- errors
  [[noreturn]] void ModelFail(int line, const std::string& message) const {
    const std::string where = line > 0 ? m_.path + ":" + std::to_string(line) + ": " : m_.path + ": ";
    throw ThrusterConfigError(ThrusterConfigError::Source::kModel, "", 0, where + message);
  }
  [[noreturn]] void OverrideFail(const std::string& key, const std::string& message) const {
    const ThrusterOverride* o = o_.Find(key);
    throw ThrusterConfigError(ThrusterConfigError::Source::kOverride, key, o && o->line ? o->line : o_.line, message);
  }
  [[noreturn]] void JointFail(const JointRef& j, const std::string& message) const {
    if (j.from_override)
      throw ThrusterConfigError(ThrusterConfigError::Source::kOverride, "thruster.joint", j.line, message);
    ModelFail(j.line, message);
  }
  // An error about `key`: at the override if there is one, else at the URDF block.
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const {
    if (o_.Find(key)) OverrideFail(key, message);
    const auto it = block_.values.find(key);
    ModelFail(it != block_.values.end() ? it->second.line : block_.line,
              "fathom::Thrusters block, <" + key + ">: " + message);
  }
  // A value nobody gave that is needed: at the URDF block if there is one, else the overrides.
  [[noreturn]] void Missing(const std::string& key, const std::string& message) const {
    if (block_.present && !o_.Find(key)) ModelFail(block_.line, "fathom::Thrusters block: " + message);
    OverrideFail(key, message);
  }
  void CheckRange(const std::string& key, const std::optional<double>& v, bool ok, const std::string& expected) const {
    if (v && !ok) Fail(key, "expected " + expected + ", got " + Num(*v));
  }

  // ---- the URDF's blocks
  void ReadModelBlocks() {
    int fathom_blocks = 0;
    for (const ModelBlock& b : m_.blocks) {
      tinyxml2::XMLDocument doc;
      if (doc.Parse(b.xml.c_str(), b.xml.size()) != tinyxml2::XML_SUCCESS) continue;  // the loader parsed it already
      const tinyxml2::XMLElement* g = doc.RootElement();
      const BlockLines lines(g, b.lines);
      for (const tinyxml2::XMLElement* p = g ? g->FirstChildElement("plugin") : nullptr; p;
           p = p->NextSiblingElement("plugin")) {
        if (IsThrustersBlock(p)) {
          if (++fathom_blocks > 1)
            ModelFail(lines.Line(p), "two fathom::Thrusters blocks; one block lists all of a vehicle's thrusters");
          ReadFathomBlock(p, lines);
        } else if (IsGzThrusterBlock(p)) {
          ReadGzBlock(p, lines);
        }
      }
    }
  }

  void ReadFathomBlock(const tinyxml2::XMLElement* p, const BlockLines& lines) {
    block_.present = true;
    block_.line = lines.Line(p);
    for (const tinyxml2::XMLElement* c = p->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string name = c->Name();
      const int line = lines.Line(c);
      if (name == "thruster") {
        for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next())
          if (std::string(a->Name()) != "joint")
            ModelFail(line, "fathom::Thrusters block, <thruster>: unknown attribute '" + std::string(a->Name()) +
                                "' (only joint)");
        const char* j = c->Attribute("joint");
        if (!j || !*j) ModelFail(line, "fathom::Thrusters block, <thruster>: missing attribute 'joint'");
        block_.joints.push_back({j, false, line});
        continue;
      }
      const std::vector<std::string>& keys = ThrusterParameterKeys();
      if (std::find(keys.begin(), keys.end(), name) == keys.end()) {
        std::string known = "thruster";
        for (const std::string& k : keys) known += ", " + k;
        ModelFail(line, "fathom::Thrusters block, <" + name + ">: unknown element (known: " + known + ")");
      }
      if (block_.values.count(name)) ModelFail(line, "fathom::Thrusters block, <" + name + ">: given twice");
      block_.values[name] = {ElementText(c), line};
    }
  }

  double GzNumber(const tinyxml2::XMLElement* p, const BlockLines& lines, const std::string& joint, const char* key,
                  std::optional<double> def) const {
    const tinyxml2::XMLElement* e = p->FirstChildElement(key);
    if (!e) {
      if (def) return *def;
      ModelFail(lines.Line(p), "gz-sim Thruster block of joint '" + joint + "': missing <" + key + ">");
    }
    double v;
    if (!ParseNumber(ElementText(e), &v))
      ModelFail(lines.Line(e), "gz-sim Thruster block of joint '" + joint + "', <" + key + ">: expected a number, got '" +
                                   ElementText(e) + "'");
    return v;
  }

  void ReadGzBlock(const tinyxml2::XMLElement* p, const BlockLines& lines) {
    GzThruster g;
    const tinyxml2::XMLElement* j = p->FirstChildElement("joint_name");
    g.joint = j ? ElementText(j) : "";
    g.line = j ? lines.Line(j) : lines.Line(p);
    if (g.joint.empty()) ModelFail(lines.Line(p), "gz-sim Thruster block without <joint_name>");
    // gz-sim: F = Ct rho D^4 w|w|, w in rad/s. Its defaults for Ct (1) and D
    // (0.02 m) describe no real thruster, so both are required here.
    const double ct = GzNumber(p, lines, g.joint, "thrust_coefficient", std::nullopt);
    const double rho = GzNumber(p, lines, g.joint, "fluid_density", 1000.0);
    const double d = GzNumber(p, lines, g.joint, "propeller_diameter", std::nullopt);
    const double fmax = GzNumber(p, lines, g.joint, "max_thrust_cmd", 1000.0);
    const double fmin = GzNumber(p, lines, g.joint, "min_thrust_cmd", -1000.0);
    const std::string where = "gz-sim Thruster block of joint '" + g.joint + "': ";
    if (!(ct != 0.0) || !(rho > 0.0) || !(d > 0.0))
      ModelFail(lines.Line(p), where + "thrust_coefficient must be nonzero, fluid_density and propeller_diameter > 0");
    if (!(fmax > 0.0) || !(fmin <= 0.0)) ModelFail(lines.Line(p), where + "expected min_thrust_cmd <= 0 < max_thrust_cmd");
    const double w_to_rpm = kRpmPerRadPerSecond;
    g.coefficient = std::fabs(ct) * rho * std::pow(d, 4) / (w_to_rpm * w_to_rpm);
    g.rpm_max = std::sqrt(fmax / g.coefficient);
    g.rpm_min = -std::sqrt(-fmin / g.coefficient);
    for (const GzThruster& other : gz_)
      if (other.joint == g.joint) ModelFail(lines.Line(p), where + "two gz-sim Thruster blocks for this joint");
    gz_.push_back(g);
  }

  // ---- values: an override replaces the URDF block's value
  bool InOverrides(const std::string& key) const { return o_.Find(key) != nullptr; }
  bool InUrdf(const std::string& key) const { return block_.values.count(key) > 0; }
  std::optional<double> Number(const std::string& key) const {
    if (const ThrusterOverride* o = o_.Find(key)) {
      double v;
      if (!ParseNumber(o->value, &v)) OverrideFail(key, "expected a number, got '" + o->value + "'");
      return v;
    }
    auto it = block_.values.find(key);
    if (it == block_.values.end()) return std::nullopt;
    double v;
    if (!ParseNumber(it->second.text, &v))
      ModelFail(it->second.line, "fathom::Thrusters block, <" + key + ">: expected a number, got '" + it->second.text + "'");
    return v;
  }
  std::optional<std::string> Text(const std::string& key) const {
    if (const ThrusterOverride* o = o_.Find(key)) return o->value;
    auto it = block_.values.find(key);
    if (it == block_.values.end()) return std::nullopt;
    return it->second.text;
  }

  void Resolve() {
    Settings& s = s_;
    // command
    const std::string cmd = Text("command").value_or("rpm");
    if (cmd == "rpm") s.command = Command::kRpm;
    else if (cmd == "percent") s.command = Command::kPercent;
    else if (cmd == "thrust") s.command = Command::kThrust;
    else if (cmd == "pwm") s.command = Command::kPwm;
    else Fail("command", "expected rpm, percent, thrust or pwm, got '" + cmd + "'");

    // dynamics
    const std::optional<double> tau = Number("time_constant");
    const std::optional<double> alpha = Number("alpha");
    std::string dyn;
    if (auto d = Text("dynamics")) dyn = *d;
    else if (tau && alpha) Fail("alpha", "both time_constant and alpha are given: say which with dynamics=\"first_order|yoerger\"");
    else dyn = tau ? "first_order" : alpha ? "yoerger" : "zero_order";
    if (dyn == "zero" || dyn == "zero_order") s.dynamics = Dynamics::kZeroOrder;
    else if (dyn == "first_order") s.dynamics = Dynamics::kFirstOrder;
    else if (dyn == "yoerger") s.dynamics = Dynamics::kYoerger;
    else Fail("dynamics", "expected zero_order, first_order or yoerger, got '" + dyn + "'");
    if (s.dynamics == Dynamics::kFirstOrder) {
      if (!tau) Fail("dynamics", "first_order dynamics need a time_constant (s)");
      CheckRange("time_constant", tau, *tau > 0.0, "a time constant > 0 s");
      s.time_constant = *tau;
    } else if (InOverrides("time_constant")) {
      Fail("time_constant", "time_constant is only used by dynamics=\"first_order\"");
    }
    if (s.dynamics == Dynamics::kYoerger) {
      if (!alpha) Fail("dynamics", "yoerger dynamics need alpha (1/(RPM s))");
      CheckRange("alpha", alpha, *alpha > 0.0, "alpha > 0 (1/(RPM s))");
      s.alpha = *alpha;
    } else if (InOverrides("alpha")) {
      Fail("alpha", "alpha is only used by dynamics=\"yoerger\"");
    }

    // saturation, dead zone, delay
    s.max_rpm = Number("max_rpm");
    CheckRange("max_rpm", s.max_rpm, s.max_rpm && *s.max_rpm > 0.0, "max_rpm > 0");
    const std::optional<double> dz = Number("dead_zone");
    CheckRange("dead_zone", dz, dz && *dz >= 0.0, "a dead zone >= 0");
    s.dead_zone = dz.value_or(0.0);
    const std::optional<double> delay = Number("delay");
    CheckRange("delay", delay, delay && *delay >= 0.0, "a delay >= 0 s");
    s.delay = delay.value_or(0.0);
    s.pwm_neutral = Number("pwm_neutral").value_or(1500.0);

    // curve: an override table or override coefficients replace the URDF's curve.
    const bool override_coeff = InOverrides("forward_coefficient") || InOverrides("reverse_coefficient");
    if (InOverrides("table") && override_coeff)
      Fail("table", "give either a table or forward/reverse coefficients, not both");
    if (!InOverrides("table") && !override_coeff && InUrdf("table") &&
        (InUrdf("forward_coefficient") || InUrdf("reverse_coefficient")))
      Fail("table", "the block gives both a table and forward/reverse coefficients");
    const bool use_table = InOverrides("table") || (InUrdf("table") && !override_coeff);
    if (use_table) {
      const std::string file = *Text("table");
      fs::path p = file;
      if (p.is_relative()) p = fs::path(InOverrides("table") ? o_.base_dir : fs::path(m_.path).parent_path().string()) / p;
      s.table_path = p.lexically_normal().string();
      std::string text;
      constexpr InputFileKind kThrustTable{"thrust table", kMaxDataFileBytes};
      const std::string problem = ReadInputFile(s.table_path, kThrustTable, &text);
      if (!problem.empty()) Fail("table", s.table_path + ": " + problem);
      try {
        s.table = MakeTableModel(ParseThrustTable(text), s.pwm_neutral);
      } catch (const std::invalid_argument& e) {
        Fail("table", s.table_path + ": " + e.what());
      }
      if (!s.table->rotor_is_rpm && InOverrides("max_rpm"))
        Fail("max_rpm", "the table has no rpm column: its pwm range is the saturation");
      if (!s.table->rotor_is_rpm) s.max_rpm.reset();
      if (s.max_rpm && (-*s.max_rpm < s.table->curve.rotor_min() || *s.max_rpm > s.table->curve.rotor_max()))
        Fail(InOverrides("max_rpm") ? "max_rpm" : "table",
             "max_rpm " + Num(*s.max_rpm) + " reaches beyond the table's rpm range [" + Num(s.table->curve.rotor_min()) +
                 ", " + Num(s.table->curve.rotor_max()) + "]" +
                 (InOverrides("max_rpm") ? std::string()
                                         : std::string(" (max_rpm from the URDF block: give max_rpm=\"...\" "
                                                       "within the table's range)")));
      if (s.command == Command::kPwm && s.table->pwm.empty())
        Fail("command", "command=\"pwm\" needs a table with a pwm column");
      if (s.command == Command::kRpm && !s.table->rotor_is_rpm)
        Fail("command", "command=\"rpm\" needs a table with an rpm column (this one has pwm only)");
    } else {
      s.forward = Number("forward_coefficient");
      s.reverse = Number("reverse_coefficient");
      if (s.command == Command::kPwm) Fail("command", "command=\"pwm\" needs a table with a pwm column");
      if (InOverrides("pwm_neutral")) Fail("pwm_neutral", "pwm_neutral is only used with a pwm-only table");
    }
  }

  Thruster MakeThruster(const JointRef& joint, size_t index) const {
    const Settings& s = s_;
    const std::string label = "thruster " + std::to_string(index + 1) + " (joint '" + joint.name + "')";
    Thruster th;
    const std::optional<std::string> child = m_.joint_child ? m_.joint_child(joint.name) : std::nullopt;
    if (!child)
      JointFail(joint, label + (joint.from_override ? ": the model " + m_.path + " has no such joint"
                                                    : ": the model has no such joint"));
    const std::optional<LinkPose> li = m_.link ? m_.link(*child) : std::nullopt;
    if (!li) JointFail(joint, label + ": child link '" + *child + "' not found");
    th.position = li->position;
    th.direction = li->axis;
    if (!(th.direction.norm() > 0.5))
      JointFail(joint, label + ": the joint has no axis (fixed?): a thruster joint is continuous or revolute and its "
                               "<axis> is the direction of the force of a positive thrust");
    th.direction.normalize();

    const GzThruster* gz = nullptr;
    if (!block_.present)
      for (const GzThruster& g : gz_)
        if (g.joint == joint.name) gz = &g;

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
        Missing(forward ? "reverse_coefficient" : "forward_coefficient",
                label + ": no thrust curve: give forward_coefficient and reverse_coefficient (or a table) in the "
                        "URDF's fathom::Thrusters block or as thrusters parameters");
      try {
        th.curve = ThrustCurve::Quadratic(*forward, *reverse);
      } catch (const std::invalid_argument& e) {
        Fail(*forward > 0.0 ? "reverse_coefficient" : "forward_coefficient", e.what());
      }
      if (s.max_rpm) {
        th.rotor_min = -*s.max_rpm;
        th.rotor_max = *s.max_rpm;
      } else if (gz) {
        th.rotor_min = gz->rpm_min;
        th.rotor_max = gz->rpm_max;
      } else {
        Missing("max_rpm", label + ": max_rpm is required with a quadratic thrust curve");
      }
    }
    if (s.dead_zone >= th.rotor_max && s.dead_zone > 0.0)
      Fail("dead_zone", "dead_zone " + Num(s.dead_zone) + " covers the whole range up to " + Num(th.rotor_max));
    th.dead_zone = s.dead_zone;
    th.dynamics = s.dynamics;
    th.time_constant = s.time_constant;
    th.alpha = s.alpha;
    return th;
  }

  const ThrusterModelView& m_;
  const ThrusterOverrides& o_;
  UrdfBlock block_;
  std::vector<GzThruster> gz_;
  Settings s_;
};

}  // namespace thruster_config_detail

// The thrusters of `model` with `overrides` applied. Throws ThrusterConfigError.
inline ThrusterConfig ReadThrusterConfig(const ThrusterModelView& model, const ThrusterOverrides& overrides) {
  return thruster_config_detail::Reader(model, overrides).Read();
}

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_THRUSTER_CONFIG_H_
