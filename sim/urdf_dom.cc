#include "sim/urdf_dom.h"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <map>
#include <mutex>
#include <vector>

#include "sim/error.h"

namespace fathom {
namespace {

// urdfdom's error messages while one parse runs (console_bridge's handler is
// process-wide: one parse at a time, under ParseMutex).
class Capture : public console_bridge::OutputHandler {
 public:
  Capture() { console_bridge::useOutputHandler(this); }
  ~Capture() override { console_bridge::restorePreviousOutputHandler(); }
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_ERROR) errors.push_back(text);
  }
  std::vector<std::string> errors;
};

std::mutex& ParseMutex() {
  static std::mutex m;
  return m;
}

std::string Join(const std::vector<std::string>& v, size_t from, size_t to) {
  std::string s;
  for (size_t i = from; i < to && i < v.size(); ++i) s += (s.empty() ? "" : "; ") + v[i];
  return s;
}

// urdfdom's "Could not parse <kind> element for Link [<link>]".
bool DroppedElement(const std::string& m, std::string* kind, std::string* link) {
  const std::string head = "Could not parse ", mid = " element for Link [";
  if (m.rfind(head, 0) != 0) return false;
  const size_t k = m.find(mid);
  if (k == std::string::npos || m.empty() || m.back() != ']') return false;
  *kind = m.substr(head.size(), k - head.size());
  *link = m.substr(k + mid.size(), m.size() - k - mid.size() - 1);
  return true;
}

// Whether urdfdom reads `element` (a <collision> or <visual>) in a link of
// its own, without an error; what it said goes to *why.
bool ReadsAlone(const tinyxml2::XMLElement* element, Capture* capture, std::string* why) {
  tinyxml2::XMLPrinter printer(nullptr, true);
  element->Accept(&printer);
  const std::string probe =
      std::string("<robot name=\"probe\"><link name=\"probe\">") + printer.CStr() + "</link></robot>";
  const size_t before = capture->errors.size();
  const urdf::ModelInterfaceSharedPtr m = urdf::parseURDF(probe);
  std::vector<std::string> said;
  std::string kind, link;
  for (size_t i = before; i < capture->errors.size(); ++i)
    if (!DroppedElement(capture->errors[i], &kind, &link)) said.push_back(capture->errors[i]);
  capture->errors.resize(before);
  *why = Join(said, 0, said.size());
  if (!m || !m->getRoot()) return false;
  const bool visual = std::string(element->Name()) == "visual";
  return said.empty() && (visual ? !m->getRoot()->visual_array.empty() : !m->getRoot()->collision_array.empty());
}

const tinyxml2::XMLElement* FindLink(const tinyxml2::XMLDocument& doc, const std::string& name) {
  for (const tinyxml2::XMLElement* e = doc.RootElement()->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link"))
    if (e->Attribute("name") && name == e->Attribute("name")) return e;
  return nullptr;
}

const char* const kRule = "; fathom needs every <collision>, <visual> and <inertial> of a link it simulates";

// The error for urdfdom's dropped <kind> of `link`, at the element's line
// (the first such element urdfdom cannot read alone).
[[noreturn]] void ThrowDropped(const tinyxml2::XMLDocument& doc, const std::string& path, const std::string& kind,
                               const std::string& link, std::string why, Capture* capture) {
  const tinyxml2::XMLElement* e = FindLink(doc, link);
  int line = e ? e->GetLineNum() : 0;
  if (e && kind == "inertial" && e->FirstChildElement("inertial")) line = e->FirstChildElement("inertial")->GetLineNum();
  if (e && (kind == "visual" || kind == "collision"))
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(kind.c_str()); c; c = c->NextSiblingElement(kind.c_str())) {
      std::string said;
      if (!ReadsAlone(c, capture, &said)) {
        line = c->GetLineNum();
        if (!said.empty()) why = said;
        break;
      }
    }
  throw InputError(path, line, "<" + kind + "> of link '" + link + "' could not be read" +
                                   (why.empty() ? std::string() : " (urdfdom: " + why + ")") + kRule);
}

// urdfdom links the tree with shared_ptrs both ways (link <-> joint); a file
// whose joints close a loop is refused, but the half-built loop stays behind
// (a leak per parse, found by fuzz_urdf), and the message has no line. So the
// joints are checked first, from the file's own elements: a joint whose
// child is its parent, a link that is the child of two joints, and a loop of
// joints are errors at the joint's line. Joints without both links named are
// left to urdfdom, which reports them.
void CheckJointTree(const tinyxml2::XMLDocument& doc, const std::string& path) {
  struct Edge {
    std::string parent, joint;
    int line = 0;
  };
  std::map<std::string, Edge> parent_of;  // child link -> its joint
  const auto link_of = [](const tinyxml2::XMLElement* j, const char* which) -> const char* {
    const tinyxml2::XMLElement* e = j->FirstChildElement(which);
    return e ? e->Attribute("link") : nullptr;
  };
  for (const tinyxml2::XMLElement* j = doc.RootElement()->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* parent = link_of(j, "parent");
    const char* child = link_of(j, "child");
    if (!parent || !child) continue;
    const std::string name = j->Attribute("name") ? j->Attribute("name") : "";
    if (std::string(parent) == child)
      throw InputError(path, j->GetLineNum(), "joint '" + name + "': its parent and child are the same link '" +
                                                  child + "'; the joints of a URDF form a tree");
    const auto it = parent_of.find(child);
    if (it != parent_of.end())
      throw InputError(path, j->GetLineNum(), "joint '" + name + "': link '" + child +
                                                  "' is already the child of joint '" + it->second.joint + "' (line " +
                                                  std::to_string(it->second.line) + "); a link has one parent joint");
    parent_of[child] = {parent, name, j->GetLineNum()};
  }
  // Each link has one parent now: a loop is a walk up that comes back.
  for (const auto& [child, edge] : parent_of) {
    std::string at = edge.parent;
    for (size_t steps = 0; steps <= parent_of.size(); ++steps) {
      if (at == child)
        throw InputError(path, edge.line, "joint '" + edge.joint + "': the joints form a loop through link '" + child +
                                              "'; the joints of a URDF form a tree");
      const auto up = parent_of.find(at);
      if (up == parent_of.end()) break;
      at = up->second.parent;
    }
  }
}

}  // namespace

urdf::ModelInterfaceSharedPtr ParseUrdf(const std::string& xml, const tinyxml2::XMLDocument& doc,
                                        const std::string& path) {
  std::lock_guard<std::mutex> lock(ParseMutex());
  Capture capture;
  struct RestoreLevel {
    console_bridge::LogLevel level = console_bridge::getLogLevel();
    ~RestoreLevel() { console_bridge::setLogLevel(level); }
  } restore;
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_ERROR);

  CheckJointTree(doc, path);
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(xml);
  const std::vector<std::string> errors = capture.errors;
  // A dropped element: urdfdom 3 says so and goes on (a <visual> it cannot
  // read even takes the link's later <collision> elements with it; an
  // <inertial> it cannot read stays, half read).
  for (size_t i = 0; i < errors.size(); ++i) {
    std::string kind, link;
    if (DroppedElement(errors[i], &kind, &link)) ThrowDropped(doc, path, kind, link, Join(errors, 0, i), &capture);
  }
  if (!model || !errors.empty())
    throw InputError(path, 0, "not a valid URDF model" +
                                  (errors.empty() ? std::string() : " (urdfdom: " + Join(errors, 0, errors.size()) + ")"));
  // And what urdfdom kept against what the file has, in case it drops one silently.
  for (const tinyxml2::XMLElement* e = doc.RootElement()->FirstChildElement("link"); e;
       e = e->NextSiblingElement("link")) {
    const char* name = e->Attribute("name");
    const urdf::LinkConstSharedPtr link = name ? model->getLink(name) : nullptr;
    if (!link) continue;
    if (e->FirstChildElement("inertial") && !link->inertial) ThrowDropped(doc, path, "inertial", name, "", &capture);
    int n_visual = 0, n_collision = 0;
    for (const tinyxml2::XMLElement* c = e->FirstChildElement("visual"); c; c = c->NextSiblingElement("visual")) ++n_visual;
    for (const tinyxml2::XMLElement* c = e->FirstChildElement("collision"); c; c = c->NextSiblingElement("collision"))
      ++n_collision;
    if (static_cast<size_t>(n_visual) != link->visual_array.size()) ThrowDropped(doc, path, "visual", name, "", &capture);
    if (static_cast<size_t>(n_collision) != link->collision_array.size())
      ThrowDropped(doc, path, "collision", name, "", &capture);
  }
  return model;
}

}  // namespace fathom
