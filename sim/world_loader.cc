#include "sim/world_loader.h"

#include <tinyxml2.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <optional>
#include <set>
#include <sstream>

#include "sim/error.h"
#include "sim/install_paths.h"
#include "sim/sanity_bounds.h"
#include "sim/xml_comments.h"
#include "sim/xml_error.h"
#include <fathom/input_file.h>
#include <fathom/text.h>

namespace fathom {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLAttribute;
using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// Validation helpers bound to one file.
class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const XMLElement* e, const std::string& msg) const {
    throw InputError(file_, e ? e->GetLineNum() : 0, msg);
  }

  void Attributes(const XMLElement* e, const std::vector<std::string>& allowed,
                  const std::vector<std::string>& required = {}) const {
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      bool ok = false;
      for (const std::string& n : allowed) ok |= (n == a->Name());
      if (!ok)
        Fail(e, "<" + std::string(e->Name()) + ">: unknown attribute '" + a->Name() + "'" +
                    DidYouMean(a->Name(), allowed));
    }
    for (const std::string& r : required)
      if (!e->Attribute(r.c_str()))
        Fail(e, "<" + std::string(e->Name()) + ">: missing required attribute '" + r + "'");
  }

  // Children must be among `allowed`; `single` ones may appear at most once.
  void Children(const XMLElement* e, const std::vector<std::string>& allowed,
                const std::vector<std::string>& single = {}) const {
    std::map<std::string, int> count;
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      bool ok = false;
      for (const std::string& n : allowed) ok |= (n == c->Name());
      if (!ok)
        Fail(c, "unknown element <" + std::string(c->Name()) + "> in <" + e->Name() + ">" +
                    DidYouMean(c->Name(), allowed));
      if (++count[c->Name()] > 1)
        for (const std::string& s : single)
          if (s == c->Name()) Fail(c, "<" + s + "> may appear only once in <" + e->Name() + ">");
    }
    if (const char* text = e->GetText()) {
      std::string t(text);
      if (t.find_first_not_of(" \t\r\n") != std::string::npos)
        Fail(e, "<" + std::string(e->Name()) + "> takes no text, got '" + t + "'");
    }
  }

  double Number(const XMLElement* e, const char* attr, double def, double lo, double hi,
                bool lo_open = false) const {
    const char* v = e->Attribute(attr);
    if (!v) return def;
    double x = 0.0;
    if (!ParseNumber(v, &x))
      Fail(e, "<" + std::string(e->Name()) + " " + attr + ">: expected a number, got '" + v + "'");
    if (x < lo || x > hi || (lo_open && x == lo)) {
      std::ostringstream r;
      r << (lo_open ? "> " : ">= ") << lo << " and <= " << hi;
      Fail(e, "<" + std::string(e->Name()) + " " + attr + ">: expected a value " + r.str() + ", got " + v);
    }
    return x;
  }

  std::array<double, 3> Vector3(const XMLElement* e, const char* attr) const {
    std::array<double, 3> out{};
    const char* v = e->Attribute(attr);
    if (!v) return out;
    std::vector<double> xs;
    if (!ParseNumbers(v, &xs) || xs.size() != 3)
      Fail(e, "<" + std::string(e->Name()) + " " + attr + ">: expected 3 numbers separated by spaces, got '" + v +
                  "'");
    for (int i = 0; i < 3; ++i) out[i] = xs[i];
    return out;
  }

  // Vector3, each component within +-bound (a sanity bound of the running
  // state, sim/sanity_bounds.h: a start beyond it would "diverge" at t = 0).
  std::array<double, 3> BoundedVector3(const XMLElement* e, const char* attr, const char* const names[3],
                                       double bound, const char* unit) const {
    const std::array<double, 3> out = Vector3(e, attr);
    for (int i = 0; i < 3; ++i)
      if (std::fabs(out[i]) > bound) {
        std::ostringstream m;
        m << "<" << e->Name() << " " << attr << ">: |" << names[i] << "| = " << std::fabs(out[i]) << " " << unit
          << " is beyond the sanity bound " << bound << " " << unit << " of a running vehicle";
        Fail(e, m.str());
      }
    return out;
  }

  uint64_t Unsigned(const XMLElement* e, const char* attr, uint64_t def) const {
    const char* v = e->Attribute(attr);
    if (!v) return def;
    std::string s(v);
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19)
      Fail(e, "<" + std::string(e->Name()) + " " + attr + ">: expected a non-negative integer, got '" + s + "'");
    return std::strtoull(v, nullptr, 10);
  }

  std::string Name(const XMLElement* e, const char* attr) const {
    const char* v = e->Attribute(attr);
    std::string s = v ? v : "";
    if (s.empty() || s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") !=
                         std::string::npos)
      Fail(e, "<" + std::string(e->Name()) + " " + attr + ">: expected a name of letters, digits, '_' or '-', got '" +
                  s + "'");
    return s;
  }

  // A rate in Hz that divides the physics rate exactly.
  void CheckRate(const XMLElement* e, const char* attr, double rate, double step) const {
    if (rate <= 0.0) return;
    const double ratio = 1.0 / (rate * step);
    if (ratio < 1.0 - 1e-9 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio) {
      std::ostringstream m;
      m << "<" << e->Name() << " " << attr << ">: " << rate << " Hz must divide the physics rate " << 1.0 / step
        << " Hz (physics step " << step << " s) into a whole number of steps";
      Fail(e, m.str());
    }
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

const std::vector<std::string> kPluginReserved = {"file", "name", "rate", "dofs"};

// Children of a plugin element as parameters (see fathom_param): attributes
// "child.attr", text "child", deeper nesting joined with '.'. An element with no
// attributes, text or children still yields its key with an empty value, so an
// empty <constant/> reaches the plugin (as a group with nothing in it).
void FlattenChildren(const XMLElement* e, const std::string& prefix, int index, std::vector<ParamEntry>* out) {
  std::map<std::string, int> seen;
  for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
    const int i = seen[c->Name()]++;
    const int idx = prefix.empty() ? i : index;
    const std::string key = prefix + c->Name();
    const size_t before = out->size();
    for (const XMLAttribute* a = c->FirstAttribute(); a; a = a->Next())
      out->push_back({key + "." + a->Name(), a->Value(), c->GetLineNum(), idx});
    if (const char* text = c->GetText()) {
      std::string t(text);
      if (t.find_first_not_of(" \t\r\n") != std::string::npos) out->push_back({key, t, c->GetLineNum(), idx});
    }
    FlattenChildren(c, key + ".", idx, out);
    if (out->size() == before) out->push_back({key, "", c->GetLineNum(), idx});
  }
}

PluginSpec ReadPlugin(const Checker& ck, const XMLElement* e, double step) {
  PluginSpec p;
  p.line = e->GetLineNum();
  const char* file = e->Attribute("file");
  if (!file || !*file) ck.Fail(e, "<plugin>: missing required attribute 'file'");
  p.file = file;
  p.name = e->Attribute("name") ? ck.Name(e, "name") : p.file;
  if (!e->Attribute("name")) {
    // Default instance name: the file's stem.
    p.name = fs::path(p.file).stem().string();
    if (p.name.rfind("fathom_", 0) == 0) p.name = p.name.substr(7);
  }
  p.rate = ck.Number(e, "rate", 0.0, 0.0, 1e6, true);
  ck.CheckRate(e, "rate", p.rate, step);
  if (const char* d = e->Attribute("dofs")) {
    p.dofs_given = true;
    std::istringstream in(d);
    std::string tok;
    while (in >> tok) p.dofs.push_back(tok);
    if (p.dofs.empty()) ck.Fail(e, "<plugin dofs>: expected DOF names such as 'u v yaw' or 'all', got ''");
  }
  if (const char* text = e->GetText()) {
    const std::string t(text);
    if (t.find_first_not_of(" \t\r\n") != std::string::npos)
      ck.Fail(e, "<plugin> takes no text, got '" + t + "': give parameters as attributes or child elements");
  }
  for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
    bool reserved = false;
    for (const std::string& r : kPluginReserved) reserved |= (r == a->Name());
    if (!reserved) p.params.push_back({a->Name(), a->Value(), e->GetLineNum(), 0});
  }
  FlattenChildren(e, "", 0, &p.params);
  return p;
}

// <render seabed="20" visibility="20"><camera name="..." type="..." .../></render>
void ReadRender(const Checker& ck, const XMLElement* e, WorldSpec* w) {
  RenderSpec& r = w->render;
  r.line = e->GetLineNum();
  ck.Attributes(e, {"seabed", "visibility"});
  ck.Children(e, {"camera"});
  r.seabed = ck.Number(e, "seabed", -1.0, 0.0, 1e5, true);
  r.visibility = ck.Number(e, "visibility", r.visibility, 0.0, 1e5, true);
  const std::vector<std::string> types = {"chase", "top", "orbit", "fixed"};
  std::vector<std::string> vehicles;
  for (const VehicleSpec& v : w->vehicles) vehicles.push_back(v.name);
  std::set<std::string> names;
  for (const XMLElement* c = e->FirstChildElement("camera"); c; c = c->NextSiblingElement("camera")) {
    RenderCameraSpec cam;
    cam.line = c->GetLineNum();
    ck.Attributes(c, {"name", "type", "vehicle", "xyz", "look_at", "fov", "distance"}, {"name", "type"});
    ck.Children(c, {});
    cam.name = ck.Name(c, "name");
    if (!names.insert(cam.name).second) ck.Fail(c, "a camera named '" + cam.name + "' exists already");
    cam.type = c->Attribute("type");
    bool known = false;
    for (const std::string& t : types) known |= t == cam.type;
    if (!known)
      ck.Fail(c, "<camera type>: unknown camera type '" + cam.type + "'" + DidYouMean(cam.type, types));
    const bool fixed = cam.type == "fixed";
    if (fixed && (!c->Attribute("xyz") || !c->Attribute("look_at")))
      ck.Fail(c, "<camera type=\"fixed\">: needs xyz=\"x y z\" and look_at=\"x y z\" (NED, m)");
    if (!fixed && (c->Attribute("xyz") || c->Attribute("look_at")))
      ck.Fail(c, "<camera>: xyz and look_at are for type=\"fixed\" cameras");
    if (fixed && c->Attribute("distance")) ck.Fail(c, "<camera>: distance is for chase and orbit cameras");
    cam.xyz = ck.Vector3(c, "xyz");
    cam.look_at = ck.Vector3(c, "look_at");
    if (fixed && cam.xyz == cam.look_at) ck.Fail(c, "<camera>: xyz and look_at are the same point");
    cam.fov = ck.Number(c, "fov", cam.fov, 0.0, 170.0, true);
    cam.distance = ck.Number(c, "distance", 0.0, 0.0, 1e4, true);
    if (const char* v = c->Attribute("vehicle")) {
      cam.vehicle = v;
      bool found = false;
      for (const std::string& n : vehicles) found |= n == cam.vehicle;
      if (!found) ck.Fail(c, "<camera vehicle>: no vehicle named '" + cam.vehicle + "'" + DidYouMean(cam.vehicle, vehicles));
    }
    r.cameras.push_back(std::move(cam));
  }
}

// --- --set overrides on the DOM, before validation.

std::vector<std::pair<std::string, std::string>> SplitPath(const std::string& path) {
  std::vector<std::pair<std::string, std::string>> segs;
  size_t i = 0;
  while (i <= path.size()) {
    std::string name, sel;
    while (i < path.size() && path[i] != '.' && path[i] != '[') name += path[i++];
    if (i < path.size() && path[i] == '[') {
      const size_t close = path.find(']', i);
      if (close == std::string::npos) throw InputError("--set " + path + ": missing ']'");
      sel = path.substr(i + 1, close - i - 1);
      i = close + 1;
    }
    if (name.empty()) throw InputError("--set " + path + ": empty path segment");
    segs.emplace_back(name, sel);
    if (i < path.size() && path[i] != '.') throw InputError("--set " + path + ": expected '.' after ']'");
    ++i;
  }
  return segs;
}

void ApplyOverride(XMLDocument* doc, const SetOverride& o) {
  XMLElement* cur = doc->RootElement();
  auto segs = SplitPath(o.path);
  if (!segs.empty() && segs.front().first == "world" && segs.front().second.empty() && segs.size() > 1)
    segs.erase(segs.begin());  // "world.seed" and "seed" both work
  const std::string where = "--set " + o.path + ": ";
  const std::string& last_attr = segs.back().first;
  for (size_t k = 0; k + 1 < segs.size(); ++k) {
    const auto& [name, sel] = segs[k];
    std::vector<XMLElement*> matches;
    std::vector<std::string> names_here, labels;
    for (XMLElement* c = cur->FirstChildElement(); c; c = c->NextSiblingElement()) {
      names_here.push_back(c->Name());
      if (name != c->Name()) continue;
      matches.push_back(c);
      const char* label = c->Attribute("name") ? c->Attribute("name") : c->Attribute("file");
      if (label) labels.push_back(label);
    }
    // An optional element the world leaves out (<physics>, <water>, <log>,
    // <render>): --set changes what the file has and does not add elements, so
    // say that and how to add it.
    static const std::set<std::string> kOptional = {"physics", "water", "log", "render"};
    if (matches.empty() && cur == doc->RootElement() && kOptional.count(name))
      throw InputError(where + "the world has no <" + name + "> element, and --set changes only what the file has: add <" +
                       name + " " + last_attr + "=\"...\"/> to <world> in the world file");
    if (matches.empty()) {
      std::sort(names_here.begin(), names_here.end());
      names_here.erase(std::unique(names_here.begin(), names_here.end()), names_here.end());
      throw InputError(where + "no <" + name + "> in <" + cur->Name() + ">" + DidYouMean(name, names_here));
    }
    XMLElement* next = nullptr;
    if (sel.empty()) {
      if (matches.size() > 1)
        throw InputError(where + std::to_string(matches.size()) + " <" + name + "> elements in <" + cur->Name() +
                         ">: select one, e.g. " + name + "[0] or " + name + "[" +
                         (labels.empty() ? "1" : labels.front()) + "]");
      next = matches.front();
    } else if (sel.find_first_not_of("0123456789") == std::string::npos) {
      const size_t idx = sel.size() > 9 ? matches.size() : std::stoul(sel);
      if (idx >= matches.size())
        throw InputError(where + "index " + sel + " out of range: " + std::to_string(matches.size()) + " <" + name +
                         "> element(s)");
      next = matches[idx];
    } else {
      for (XMLElement* m : matches)
        if (m->Attribute("name") && sel == m->Attribute("name")) {
          next = m;
          break;
        }
      for (XMLElement* m : matches) {
        if (next && next->Attribute("name")) break;
        if (!m->Attribute("name") && m->Attribute("file") && sel == m->Attribute("file")) {
          if (next) throw InputError(where + "several <" + name + "> with file '" + sel + "': select by index");
          next = m;
        }
      }
      if (!next) throw InputError(where + "no <" + name + "> named '" + sel + "'" + DidYouMean(sel, labels));
    }
    cur = next;
  }
  const std::string& last = segs.back().first;
  if (!segs.back().second.empty()) throw InputError(where + "the last segment must name an attribute");
  // A child element with text (e.g. <Q>..</Q>) takes the value as text; else an attribute.
  XMLElement* text_child = cur->FirstChildElement(last.c_str());
  if (text_child && !cur->Attribute(last.c_str()) && !text_child->FirstChildElement() &&
      !text_child->FirstAttribute()) {
    text_child->SetText(o.value.c_str());
  } else {
    cur->SetAttribute(last.c_str(), o.value.c_str());
  }
}

WorldSpec Parse(XMLDocument& doc, const std::string& path, const std::vector<SetOverride>& overrides) {
  const std::string shown = path;
  Checker ck(shown);
  XMLElement* root = doc.RootElement();
  if (!root) throw InputError(shown, 0, "empty file: expected a <world> element");
  if (std::string(root->Name()) != "world")
    ck.Fail(root, "expected the root element <world>, got <" + std::string(root->Name()) + ">" +
                      DidYouMean(root->Name(), {"world"}));
  if (const XMLElement* extra = root->NextSiblingElement())
    ck.Fail(extra, "<" + std::string(extra->Name()) + "> after </world>: a world file has one <world> element");
  for (const SetOverride& o : overrides) ApplyOverride(&doc, o);

  WorldSpec w;
  std::optional<PluginSpec> water_current;
  std::error_code ec;
  const fs::path abs = fs::absolute(path, ec);
  w.path = (ec ? fs::path(path) : abs).lexically_normal().string();
  w.dir = fs::path(w.path).parent_path().string();
  ck.Attributes(root, {"name", "seed"}, {"name"});
  w.name = ck.Name(root, "name");
  w.seed = ck.Unsigned(root, "seed", 0);
  ck.Children(root, {"physics", "water", "log", "vehicle", "plugin", "disturbance", "render"},
              {"physics", "water", "log", "render"});

  if (const XMLElement* e = root->FirstChildElement("physics")) {
    ck.Attributes(e, {"step", "duration", "gravity", "integrator", "contacts"});
    ck.Children(e, {});
    w.physics_line = e->GetLineNum();
    if (const char* c = e->Attribute("contacts")) {
      const std::string v = c;
      if (v != "true" && v != "false")
        ck.Fail(e, "<physics contacts>: expected 'true' (vehicles collide, the default) or 'false' (they pass "
                   "through each other), got '" + v + "'");
      w.contacts = v == "true";
    }
    if (const char* in = e->Attribute("integrator")) {
      const std::string v = in;
      if (v == "rk4")
        w.integrator = WorldSpec::Integrator::kRk4;
      else if (v == "euler")
        w.integrator = WorldSpec::Integrator::kEuler;
      else
        ck.Fail(e, "<physics integrator>: expected 'rk4' (4th order, the default) or 'euler' (Bullet's "
                   "semi-implicit Euler), got '" + v + "'" + DidYouMean(v, {"rk4", "euler"}));
    }
    w.step = ck.Number(e, "step", w.step, 0.0, 0.1, true);
    w.duration = ck.Number(e, "duration", w.duration, 0.0, 1e7, true);
    w.gravity = ck.Number(e, "gravity", w.gravity, 0.0, 100.0);
  }
  if (const XMLElement* e = root->FirstChildElement("water")) {
    ck.Attributes(e, {"density", "current"});
    ck.Children(e, {});
    w.water_density = ck.Number(e, "density", w.water_density, 0.0, 1e5, true);
    if (e->Attribute("current")) {
      // <water current="vx vy vz"/>: a constant NED current, i.e. one current plugin.
      const std::array<double, 3> c = ck.Vector3(e, "current");
      std::ostringstream v;
      v.precision(17);
      v << c[0] << " " << c[1] << " " << c[2];
      PluginSpec ps;
      ps.line = e->GetLineNum();
      ps.file = "current";
      ps.name = "water_current";
      ps.params.push_back({"velocity", v.str(), e->GetLineNum(), 0});
      water_current = ps;
    }
  }
  if (const XMLElement* e = root->FirstChildElement("log")) {
    ck.Attributes(e, {"rate"});
    ck.Children(e, {});
    w.log_rate = ck.Number(e, "rate", w.log_rate, 0.0, 1e6, true);
    ck.CheckRate(e, "rate", w.log_rate, w.step);
  } else {
    // Default: 20 Hz, or every step when the physics runs slower than that.
    if (1.0 / w.step < w.log_rate) w.log_rate = 1.0 / w.step;
    const double ratio = 1.0 / (w.log_rate * w.step);
    if (ratio < 1.0 - 1e-9 || std::fabs(ratio - std::round(ratio)) > 1e-6 * ratio) {
      std::ostringstream m;
      m << "the default log rate " << w.log_rate << " Hz does not divide the physics rate " << 1.0 / w.step
        << " Hz: add <log rate=\"...\"/> with a rate that does";
      ck.Fail(root->FirstChildElement("physics"), m.str());
    }
  }

  std::set<std::string> vehicle_names;
  for (const XMLElement* v = root->FirstChildElement("vehicle"); v; v = v->NextSiblingElement("vehicle")) {
    VehicleSpec vs;
    vs.line = v->GetLineNum();
    ck.Attributes(v, {"name", "model", "mode", "mass_scale"}, {"name", "model"});
    vs.mass_scale = ck.Number(v, "mass_scale", 1.0, 0.0, 100.0, true);
    if (const char* mode = v->Attribute("mode")) {
      const std::string m = mode;
      if (m != "6dof" && m != "planar")
        ck.Fail(v, "<vehicle mode>: expected '6dof' or 'planar', got '" + m + "'" + DidYouMean(m, {"6dof", "planar"}));
      vs.planar = m == "planar";
    }
    vs.name = ck.Name(v, "name");
    if (!vehicle_names.insert(vs.name).second) ck.Fail(v, "a vehicle named '" + vs.name + "' exists already");
    std::string model_attr = v->Attribute("model");
    const bool uri = model_attr.rfind("model://", 0) == 0;
    if (uri) model_attr = model_attr.substr(8);
    fs::path model = model_attr;
    // A name (no folder, no file extension, or model://NAME) is looked up on the
    // model path, as gz-sim resolves model URIs: $FATHOM_MODEL_PATH, then fathom's
    // own models (sim/install_paths.h). Anything else is a file relative to the world.
    if (uri || (model_attr.find('/') == std::string::npos && !model.has_extension() && !model_attr.empty())) {
      std::string looked;
      vs.model = FindModelByName(model_attr, &looked);
      if (vs.model.empty())
        ck.Fail(v, "<vehicle model>: no model named '" + model_attr +
                       "' on the model path ($FATHOM_MODEL_PATH, then fathom's own models; NAME/NAME.urdf, "
                       "NAME/model.urdf or NAME.urdf); looked in:" +
                       (looked.empty() ? std::string("\n  (no folders)") : looked) +
                       "\n(a file is a path relative to the world file, e.g. ../models/" + model_attr + "/" +
                       model_attr + ".urdf)");
    } else {
      if (model_attr.empty()) ck.Fail(v, "<vehicle model>: the path is empty: expected a URDF model file");
      if (model.is_relative()) model = fs::path(w.dir) / model;
      vs.model = model.lexically_normal().string();
      const std::string problem = CheckInputFile(vs.model, kModelFile);
      if (!problem.empty())
        ck.Fail(v, "<vehicle model>: " + vs.model + ": " + problem + " (paths are relative to the world file)");
    }
    ck.Children(v, {"pose", "velocity", "plugin"}, {"pose", "velocity"});
    if (const XMLElement* p = v->FirstChildElement("pose")) {
      ck.Attributes(p, {"xyz", "rpy"});
      ck.Children(p, {});
      static const char* const kXyz[3] = {"x", "y", "z"};
      vs.xyz = ck.BoundedVector3(p, "xyz", kXyz, kMaxPosition, "m");
      vs.rpy = ck.Vector3(p, "rpy");
    }
    if (const XMLElement* p = v->FirstChildElement("velocity")) {
      ck.Attributes(p, {"uvw", "pqr"});
      ck.Children(p, {});
      static const char* const kUvw[3] = {"u", "v", "w"}, *const kPqr[3] = {"p", "q", "r"};
      vs.uvw = ck.BoundedVector3(p, "uvw", kUvw, kMaxLinearVelocity, "m/s");
      vs.pqr = ck.BoundedVector3(p, "pqr", kPqr, kMaxAngularVelocity, "rad/s");
    }
    if (vs.planar && (vs.rpy[0] != 0 || vs.rpy[1] != 0 || vs.uvw[2] != 0 || vs.pqr[0] != 0 || vs.pqr[1] != 0))
      ck.Fail(v, "vehicle '" + vs.name + "' is planar: it must start level (roll = pitch = 0) with w = p = q = 0");
    std::set<std::string> plugin_names;
    for (const XMLElement* p = v->FirstChildElement("plugin"); p; p = p->NextSiblingElement("plugin")) {
      PluginSpec ps = ReadPlugin(ck, p, w.step);
      if (!plugin_names.insert(ps.name).second)
        ck.Fail(p, "vehicle '" + vs.name + "' has two plugins named '" + ps.name + "': give one a name=\"...\"");
      vs.plugins.push_back(std::move(ps));
    }
    w.vehicles.push_back(std::move(vs));
  }
  std::set<std::string> plugin_names;
  if (water_current) {
    plugin_names.insert(water_current->name);
    w.plugins.push_back(*water_current);
  }
  for (const XMLElement* p = root->FirstChildElement("plugin"); p; p = p->NextSiblingElement("plugin")) {
    PluginSpec ps = ReadPlugin(ck, p, w.step);
    if (!plugin_names.insert(ps.name).second)
      ck.Fail(p, "the world has two plugins named '" + ps.name + "': give one a name=\"...\"");
    w.plugins.push_back(std::move(ps));
  }
  // <disturbance .../> is one world-level instance of the disturbance plugin
  // whose parameters are the element's attributes and children.
  int n_dist = 0;
  for (const XMLElement* d = root->FirstChildElement("disturbance"); d; d = d->NextSiblingElement("disturbance")) {
    PluginSpec ps;
    ps.line = d->GetLineNum();
    ps.file = "disturbance";
    do ps.name = "disturbance_" + std::to_string(n_dist++);
    while (plugin_names.count(ps.name));
    plugin_names.insert(ps.name);
    if (d->Attribute("file") || d->Attribute("rate") || d->Attribute("dofs"))
      ck.Fail(d, "<disturbance>: 'file', 'rate' and 'dofs' belong to <plugin>, not here");
    if (d->Attribute("name")) ck.Fail(d, "<disturbance>: unknown attribute 'name'");
    for (const XMLAttribute* a = d->FirstAttribute(); a; a = a->Next())
      ps.params.push_back({a->Name(), a->Value(), d->GetLineNum(), 0});
    FlattenChildren(d, "", 0, &ps.params);
    w.plugins.push_back(std::move(ps));
  }
  if (const XMLElement* e = root->FirstChildElement("render")) ReadRender(ck, e, &w);
  return w;
}

}  // namespace

SetOverride ParseSetOverride(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0)
    throw InputError("--set " + arg + ": expected path=value, e.g. physics.duration=60");
  return {arg.substr(0, eq), arg.substr(eq + 1)};
}

WorldSpec LoadWorldString(const std::string& xml, const std::string& path, const std::vector<SetOverride>& overrides) {
  XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS) {
    throw InputError(path, doc.ErrorLineNum(), XmlErrorMessage(doc));
  }
  if (const int line = FindDoubleHyphenInComment(xml))
    throw InputError(path, line,
                     "'--' inside an XML comment, which XML forbids (strict XML parsers refuse the file): "
                     "reword the comment");
  return Parse(doc, path, overrides);
}

WorldSpec LoadWorldFile(const std::string& path, const std::vector<SetOverride>& overrides) {
  std::string xml;
  const std::string problem = ReadInputFile(path, kWorldFile, &xml);
  if (!problem.empty()) throw InputError(path, 0, problem);
  return LoadWorldString(xml, path, overrides);
}

}  // namespace fathom
