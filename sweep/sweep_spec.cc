#include "sweep/sweep_spec.h"

#include <tinyxml2.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <system_error>

#include <fathom/text.h>

#include "sim/error.h"
#include "sim/xml_error.h"

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;
using tinyxml2::XMLAttribute;
using tinyxml2::XMLElement;

const std::vector<std::string> kRangeAttrs = {"values", "linear", "log", "uniform", "normal", "log_uniform"};

class Reader {
 public:
  explicit Reader(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void Fail(const XMLElement* e, const std::string& msg) const {
    throw InputError(file_, e ? e->GetLineNum() : 0, msg);
  }
  std::string Tag(const XMLElement* e) const { return "<" + std::string(e->Name()) + ">"; }

  void Attributes(const XMLElement* e, const std::vector<std::string>& allowed) const {
    for (const XMLAttribute* a = e->FirstAttribute(); a; a = a->Next()) {
      bool ok = false;
      for (const std::string& n : allowed) ok |= n == a->Name();
      if (!ok) Fail(e, Tag(e) + ": unknown attribute '" + a->Name() + "'" + DidYouMean(a->Name(), allowed));
    }
  }
  std::string Required(const XMLElement* e, const char* attr) const {
    const char* v = e->Attribute(attr);
    if (!v || !*v) Fail(e, Tag(e) + ": missing required attribute '" + attr + "'");
    return v;
  }
  void NoChildren(const XMLElement* e) const {
    if (const XMLElement* c = e->FirstChildElement())
      Fail(c, "unknown element <" + std::string(c->Name()) + "> in " + Tag(e) + ": " + Tag(e) + " has no children");
    NoText(e);
  }
  void NoText(const XMLElement* e) const {
    if (const char* t = e->GetText())
      if (std::string(t).find_first_not_of(" \t\r\n") != std::string::npos)
        Fail(e, Tag(e) + " takes no text, got '" + std::string(t) + "'");
  }
  // Exactly `n` numbers in attribute `attr`.
  std::vector<double> Numbers(const XMLElement* e, const char* attr, size_t n, const std::string& what) const {
    std::vector<double> xs;
    const std::string v = e->Attribute(attr);
    if (!ParseNumbers(v, &xs) || xs.size() != n)
      Fail(e, Tag(e) + " " + attr + ": expected " + what + ", got '" + v + "'");
    return xs;
  }
  uint64_t Seed(const XMLElement* e, const char* attr) const {
    const std::string s = Required(e, attr);
    if (s.find_first_not_of("0123456789") != std::string::npos || s.size() > 19)
      Fail(e, Tag(e) + " " + attr + ": expected a non-negative integer, got '" + s + "'");
    return std::strtoull(s.c_str(), nullptr, 10);
  }
  int Count(const XMLElement* e, const char* attr, int lo, int hi) const {
    const std::string s = Required(e, attr);
    long n = 0;
    if (!ParseInteger(s, &n) || n < lo || n > hi)
      Fail(e, Tag(e) + " " + attr + ": expected a whole number from " + std::to_string(lo) + " to " +
                  std::to_string(hi) + ", got '" + s + "'");
    return static_cast<int>(n);
  }
  std::string Path(const XMLElement* e) const {
    const std::string p = Required(e, "path");
    if (p.find_first_of(" \t\r\n=") != std::string::npos)
      Fail(e, Tag(e) + " path: expected a --set path such as physics.duration (no blanks or '='), got '" + p + "'");
    if (p == "seed" || p == "world.seed")
      Fail(e, Tag(e) + " path: the seed is not a parameter: use <replicates count=\"N\" first_seed=\"S\"/>");
    return p;
  }

 private:
  std::string file_;
};

std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

Parameter ReadParameter(const Reader& r, const XMLElement* e) {
  Parameter p;
  p.line = e->GetLineNum();
  r.Attributes(e, {"name", "path", "scale", "values", "linear", "log", "uniform", "normal", "log_uniform", "count"});
  std::vector<std::string> given;
  for (const std::string& a : kRangeAttrs)
    if (e->Attribute(a.c_str())) given.push_back(a);
  const bool value_children = e->FirstChildElement("value") != nullptr;
  if (value_children) given.push_back("<value>");
  if (given.empty())
    r.Fail(e, "<parameter>: give its values: values=\"a b c\", <value> children, linear=\"lo hi\" count=\"n\", "
              "log=\"lo hi\" count=\"n\", uniform=\"lo hi\", normal=\"mean std\" or log_uniform=\"lo hi\"");
  if (given.size() > 1) r.Fail(e, "<parameter>: " + given[0] + " and " + given[1] + " given: choose one");
  const std::string kind = given[0];
  if (kind == "<value>" || kind == "values") {
    p.kind = Parameter::Kind::kValues;
    if (kind == "values") {
      std::istringstream in(e->Attribute("values"));
      std::string tok;
      while (in >> tok) p.values.push_back(tok);
    }
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      const std::string n = c->Name();
      if (n != "value" && n != "target")
        r.Fail(c, "unknown element <" + n + "> in <parameter>" + DidYouMean(n, {"value", "target"}));
      if (n != "value") continue;
      r.Attributes(c, {});
      if (c->FirstChildElement()) r.Fail(c, "<value> takes text only");
      p.values.push_back(Trim(c->GetText() ? c->GetText() : ""));
    }
    if (p.values.empty()) r.Fail(e, "<parameter>: an empty list of values");
    for (const std::string& v : p.values) {
      double x = 0;
      p.numeric &= ParseNumber(v, &x);
    }
    if (e->Attribute("count")) r.Fail(e, "<parameter>: count= goes with linear= or log=, not with a list of values");
  } else if (kind == "linear" || kind == "log") {
    p.kind = kind == "linear" ? Parameter::Kind::kLinear : Parameter::Kind::kLog;
    const auto xs = r.Numbers(e, kind.c_str(), 2, "2 numbers, lo and hi");
    p.a = xs[0], p.b = xs[1];
    if (!e->Attribute("count")) r.Fail(e, "<parameter " + kind + ">: missing count=\"n\" (how many values)");
    p.count = r.Count(e, "count", 1, 1000000);
    if (p.count > 1 && p.a == p.b) r.Fail(e, "<parameter " + kind + ">: lo and hi are equal: use values=\"...\"");
    if (kind == "log" && (p.a <= 0 || p.b <= 0))
      r.Fail(e, "<parameter log>: lo and hi must both be > 0, got '" + std::string(e->Attribute("log")) + "'");
  } else {
    p.kind = kind == "uniform" ? Parameter::Kind::kUniform
             : kind == "normal" ? Parameter::Kind::kNormal
                                : Parameter::Kind::kLogUniform;
    const auto xs = r.Numbers(e, kind.c_str(), 2, kind == "normal" ? "2 numbers, mean and std" : "2 numbers, lo and hi");
    p.a = xs[0], p.b = xs[1];
    if (kind == "normal" && !(p.b > 0))
      r.Fail(e, "<parameter normal>: the standard deviation must be > 0, got " + std::string(e->Attribute("normal")));
    if (kind != "normal" && !(p.a < p.b))
      r.Fail(e, "<parameter " + kind + ">: expected lo < hi, got '" + std::string(e->Attribute(kind.c_str())) + "'");
    if (kind == "log_uniform" && p.a <= 0)
      r.Fail(e, "<parameter log_uniform>: lo must be > 0, got '" + std::string(e->Attribute("log_uniform")) + "'");
    if (e->Attribute("count"))
      r.Fail(e, "<parameter " + kind + ">: count= goes with linear= or log=; a random design's size is "
                "<design samples=\"n\">");
  }
  if (!value_children) {
    for (const XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
      if (std::string(c->Name()) != "target")
        r.Fail(c, "unknown element <" + std::string(c->Name()) + "> in <parameter>" +
                      DidYouMean(c->Name(), {"value", "target"}));
    r.NoText(e);
  }
  // Targets: path= (one), or <target> children (several).
  const auto scale_of = [&](const XMLElement* x, Target* t) {
    if (!x->Attribute("scale")) return;
    t->scale = r.Numbers(x, "scale", 1, "a number")[0];
    t->scaled = true;
    if (!p.numeric) r.Fail(x, r.Tag(x) + " scale: the values of this parameter are not all numbers");
  };
  if (e->Attribute("path")) {
    if (e->FirstChildElement("target")) r.Fail(e, "<parameter>: path= and <target> children given: choose one");
    Target t;
    t.path = r.Path(e);
    t.line = p.line;
    scale_of(e, &t);
    p.targets.push_back(t);
  } else {
    if (e->Attribute("scale")) r.Fail(e, "<parameter>: scale= goes with path= (or on each <target>)");
    for (const XMLElement* c = e->FirstChildElement("target"); c; c = c->NextSiblingElement("target")) {
      r.Attributes(c, {"path", "scale"});
      r.NoChildren(c);
      Target t;
      t.path = r.Path(c);
      t.line = c->GetLineNum();
      scale_of(c, &t);
      p.targets.push_back(t);
    }
    if (p.targets.empty())
      r.Fail(e, "<parameter>: missing path=\"...\" (a --set path) or <target path=\"...\"/> children");
  }
  if (const char* n = e->Attribute("name")) {
    p.name = n;
    if (p.name.empty() || p.name.find_first_of(" \t\r\n,\"") != std::string::npos)
      r.Fail(e, "<parameter name>: expected a name without blanks, commas or quotes, got '" + p.name + "'");
  } else if (p.targets.size() == 1) {
    p.name = p.targets[0].path;
  } else {
    r.Fail(e, "<parameter>: several targets: give the parameter a name=\"...\"");
  }
  return p;
}

SweepSpec Parse(tinyxml2::XMLDocument& doc, const std::string& path) {
  const Reader r(path);
  const XMLElement* root = doc.RootElement();
  if (!root) throw InputError(path, 0, "empty file: expected a <sweep> element");
  if (std::string(root->Name()) != "sweep")
    r.Fail(root, "expected the root element <sweep>, got <" + std::string(root->Name()) + ">" +
                     DidYouMean(root->Name(), {"sweep"}));
  if (const XMLElement* extra = root->NextSiblingElement())
    r.Fail(extra, "<" + std::string(extra->Name()) + "> after </sweep>: a sweep file has one <sweep> element");
  SweepSpec s;
  s.file = path;
  r.Attributes(root, {"name", "world"});
  s.name = r.Required(root, "name");
  if (s.name.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_-") != std::string::npos)
    r.Fail(root, "<sweep name>: expected a name of letters, digits, '_' or '-', got '" + s.name + "'");
  fs::path world = r.Required(root, "world");
  std::error_code ec;
  if (world.is_relative()) world = fs::absolute(path, ec).parent_path() / world;
  s.world = world.lexically_normal().string();
  s.world_line = root->GetLineNum();
  // The non-throwing overload: a name too long for the filesystem (a fuzz
  // finding) is this error with the system's reason, not an internal error.
  if (!fs::is_regular_file(s.world, ec))
    r.Fail(root, "<sweep world>: world file not found: " + s.world + " (paths are relative to the sweep file" +
                     (ec && ec != std::errc::no_such_file_or_directory ? "; " + ec.message() : std::string()) + ")");
  r.NoText(root);

  const std::vector<std::string> children = {"design", "set", "parameter", "replicates", "metric"};
  bool design = false, replicates = false;
  std::set<std::string> names, set_paths, metric_names;
  for (const XMLElement* e = root->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const std::string n = e->Name();
    if (n == "design") {
      if (design) r.Fail(e, "<design> may appear only once in <sweep>");
      design = true;
      s.design_line = e->GetLineNum();
      r.Attributes(e, {"type", "samples", "seed"});
      r.NoChildren(e);
      const std::string type = r.Required(e, "type");
      if (type == "grid") {
        s.design = SweepSpec::Design::kGrid;
        if (e->Attribute("samples") || e->Attribute("seed"))
          r.Fail(e, "<design type=\"grid\">: samples= and seed= are for random and lhs designs");
      } else if (type == "random" || type == "lhs") {
        s.design = type == "random" ? SweepSpec::Design::kRandom : SweepSpec::Design::kLatinHypercube;
        s.samples = r.Count(e, "samples", 1, 10000000);
        s.design_seed = r.Seed(e, "seed");
      } else {
        r.Fail(e, "<design type>: expected 'grid', 'random' or 'lhs' (Latin hypercube), got '" + type + "'" +
                      DidYouMean(type, {"grid", "random", "lhs"}));
      }
    } else if (n == "set") {
      r.Attributes(e, {"path", "value"});
      r.NoChildren(e);
      FixedSet f{r.Path(e), "", e->GetLineNum()};
      if (!e->Attribute("value")) r.Fail(e, "<set>: missing required attribute 'value'");
      f.value = e->Attribute("value");
      if (!set_paths.insert(f.path).second) r.Fail(e, "<set>: the path " + f.path + " is set twice");
      s.sets.push_back(f);
    } else if (n == "parameter") {
      s.parameters.push_back(ReadParameter(r, e));
      const Parameter& p = s.parameters.back();
      if (!names.insert(p.name).second) r.Fail(e, "<parameter>: a parameter named '" + p.name + "' exists already");
    } else if (n == "replicates") {
      if (replicates) r.Fail(e, "<replicates> may appear only once in <sweep>");
      replicates = true;
      r.Attributes(e, {"count", "first_seed"});
      r.NoChildren(e);
      s.replicates = r.Count(e, "count", 1, 1000000);
      s.first_seed = e->Attribute("first_seed") ? r.Seed(e, "first_seed") : 1;
      s.seeds_given = true;
    } else if (n == "metric") {
      r.Attributes(e, {"name", "path"});
      r.NoChildren(e);
      Metric m{"", r.Required(e, "path"), e->GetLineNum()};
      if (m.path.find("..") != std::string::npos || m.path.front() == '.' || m.path.back() == '.')
        r.Fail(e, "<metric path>: expected keys of summary.json joined by '.', e.g. "
                  "vehicles.rov.metrics.metrics.rms_error_u, got '" + m.path + "'");
      m.name = e->Attribute("name") ? e->Attribute("name") : m.path;
      if (m.name.empty() || m.name.find_first_of(" \t\r\n,\"") != std::string::npos)
        r.Fail(e, "<metric name>: expected a name without blanks, commas or quotes, got '" + m.name + "'");
      if (!metric_names.insert(m.name).second) r.Fail(e, "<metric>: a metric named '" + m.name + "' exists already");
      s.metrics.push_back(m);
    } else {
      r.Fail(e, "unknown element <" + n + "> in <sweep>" + DidYouMean(n, children));
    }
  }
  // Paths set twice, and lists against the design.
  std::set<std::string> all = set_paths;
  for (const Parameter& p : s.parameters) {
    for (const Target& t : p.targets) {
      if (!all.insert(t.path).second)
        throw InputError(path, t.line, "the path " + t.path + " is set twice (by two parameters or a <set>)");
    }
    if (names.count(p.name) && set_paths.count(p.name) && p.name != p.targets[0].path)
      throw InputError(path, p.line, "<parameter name>: '" + p.name + "' is also a <set> path: choose another name");
    const std::string where = "<parameter> " + p.name + ": ";
    if (s.design == SweepSpec::Design::kGrid && p.random())
      throw InputError(path, p.line, where + "random draws need <design type=\"random\" samples=\"n\" seed=\"s\"/> "
                                             "or type=\"lhs\"; a grid takes values=, linear= or log=");
    if (s.design != SweepSpec::Design::kGrid &&
        (p.kind == Parameter::Kind::kLinear || p.kind == Parameter::Kind::kLog))
      throw InputError(path, p.line, where + "linear= and log= ranges are for grid designs; in a " +
                                             DesignName(s.design) + " design use uniform=\"lo hi\" or log_uniform=\"lo hi\"");
  }
  for (const Parameter& p : s.parameters)
    for (const Metric& m : s.metrics)
      if (m.name == p.name) throw InputError(path, m.line, "<metric>: '" + m.name + "' is also a parameter's name");
  if (s.parameters.empty() && !replicates)
    r.Fail(root, "<sweep>: nothing to vary: add a <parameter> or <replicates count=\"n\"/>");
  return s;
}

}  // namespace

const char* DesignName(SweepSpec::Design d) {
  switch (d) {
    case SweepSpec::Design::kGrid: return "grid";
    case SweepSpec::Design::kRandom: return "random";
    case SweepSpec::Design::kLatinHypercube: return "lhs";
  }
  return "?";
}

SweepSpec LoadSweepString(const std::string& xml, const std::string& path) {
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(path, doc.ErrorLineNum(), XmlErrorMessage(doc));
  return Parse(doc, path);
}

SweepSpec LoadSweepFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, 0, "cannot read the sweep file");
  std::stringstream ss;
  ss << in.rdbuf();
  return LoadSweepString(ss.str(), path);
}

}  // namespace fathom::sweep
