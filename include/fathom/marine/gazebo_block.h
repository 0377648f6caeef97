// Reading the URDF's <gazebo><plugin ...> blocks, where ecosystem models keep
// hydrodynamic, restoring and thruster parameters (gz-sim conventions). Part
// of the marine-model layer: shared by the built-in plugins, `fathom identify`
// and third-party plugins.
//
// Needs tinyxml2: header-only, but a target that includes it must link
// tinyxml2 (Debian: libtinyxml2-dev; CMake: pkg_check_modules(TINYXML2
// IMPORTED_TARGET tinyxml2), then PkgConfig::TINYXML2).
//
// Lines: the host hands plugins each <gazebo> block as text (re-printed, so a
// line within it is not a line of the URDF). Whoever parses the URDF itself
// can also give the URDF line of every element of a block (ElementLines);
// ModelBlock carries both, and BlockLines maps an element of the re-parsed
// text back to its URDF line.
#ifndef FATHOM_MARINE_GAZEBO_BLOCK_H_
#define FATHOM_MARINE_GAZEBO_BLOCK_H_

#include <tinyxml2.h>

#include <map>
#include <string>
#include <vector>

namespace fathom::marine {

struct BlockElement {
  std::string name;
  std::string text;
  std::map<std::string, std::string> attributes;
  int line = 0;  // within the raw block text
};

struct GazeboPlugin {
  std::string filename;
  std::string name;
  std::vector<BlockElement> elements;  // direct children of <plugin>, in order

  const BlockElement* Find(const std::string& n) const {
    for (const BlockElement& e : elements)
      if (e.name == n) return &e;
    return nullptr;
  }
};

// Every <plugin> of every <gazebo> block. Malformed blocks are skipped (the
// model loader has already parsed the file, so this does not happen in practice).
inline std::vector<GazeboPlugin> ParseGazeboPlugins(const std::vector<std::string>& blocks) {
  std::vector<GazeboPlugin> out;
  for (const std::string& raw : blocks) {
    tinyxml2::XMLDocument doc;
    if (doc.Parse(raw.c_str(), raw.size()) != tinyxml2::XML_SUCCESS) continue;
    const tinyxml2::XMLElement* g = doc.RootElement();
    for (const tinyxml2::XMLElement* p = g ? g->FirstChildElement("plugin") : nullptr; p;
         p = p->NextSiblingElement("plugin")) {
      GazeboPlugin gp;
      gp.filename = p->Attribute("filename") ? p->Attribute("filename") : "";
      gp.name = p->Attribute("name") ? p->Attribute("name") : "";
      for (const tinyxml2::XMLElement* c = p->FirstChildElement(); c; c = c->NextSiblingElement()) {
        BlockElement e;
        e.name = c->Name();
        e.text = c->GetText() ? c->GetText() : "";
        e.line = c->GetLineNum();
        for (const tinyxml2::XMLAttribute* a = c->FirstAttribute(); a; a = a->Next()) e.attributes[a->Name()] = a->Value();
        gp.elements.push_back(std::move(e));
      }
      out.push_back(std::move(gp));
    }
  }
  return out;
}

// One <gazebo> block: its XML text and, when known, the URDF line of each of
// its elements in document order (<gazebo> itself first, then depth first:
// ElementLines on the parsed file). `lines` empty: no URDF lines (0).
struct ModelBlock {
  std::string xml;
  std::vector<int> lines;
};

// The source line of `root` and of every element under it, depth first in
// document order.
inline std::vector<int> ElementLines(const tinyxml2::XMLElement* root) {
  std::vector<int> out;
  const auto walk = [&out](const tinyxml2::XMLElement* e, const auto& self) -> void {
    out.push_back(e->GetLineNum());
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) self(c, self);
  };
  if (root) walk(root, walk);
  return out;
}

// The URDF lines of the elements of one block parsed from ModelBlock::xml:
// Line(e) is the URDF line of element e, 0 when the block has no lines (or
// they do not match the text).
class BlockLines {
 public:
  BlockLines(const tinyxml2::XMLElement* root, const std::vector<int>& lines) {
    std::vector<const tinyxml2::XMLElement*> order;
    const auto walk = [&order](const tinyxml2::XMLElement* e, const auto& self) -> void {
      order.push_back(e);
      for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) self(c, self);
    };
    if (root) walk(root, walk);
    if (order.size() != lines.size()) return;
    for (size_t i = 0; i < order.size(); ++i) line_[order[i]] = lines[i];
  }
  int Line(const tinyxml2::XMLElement* e) const {
    const auto it = line_.find(e);
    return it == line_.end() ? 0 : it->second;
  }

 private:
  std::map<const tinyxml2::XMLElement*, int> line_;
};

// The first plugin whose name= or filename= equals one of `names`, or nullptr.
inline const GazeboPlugin* FindGazeboPlugin(const std::vector<GazeboPlugin>& plugins,
                                            const std::vector<std::string>& names) {
  for (const GazeboPlugin& p : plugins)
    for (const std::string& n : names)
      if (p.name == n || p.filename == n) return &p;
  return nullptr;
}

// The name= or filename= values of the blocks the built-in plugins read, in
// one place so that everything reading a model (fathom identify too) finds the
// same block the plugin does.
inline const std::vector<std::string>& HydrodynamicsBlockNames() {
  static const std::vector<std::string> kNames = {"gz::sim::systems::Hydrodynamics", "gz-sim-hydrodynamics-system",
                                                  "ignition::gazebo::systems::Hydrodynamics",
                                                  "ignition-gazebo-hydrodynamics-system"};
  return kNames;
}
inline const std::vector<std::string>& RestoringBlockNames() {
  static const std::vector<std::string> kNames = {"fathom::Restoring", "fathom-restoring"};
  return kNames;
}

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_GAZEBO_BLOCK_H_
