// Reading the URDF's <gazebo><plugin ...> blocks, where ecosystem models keep
// hydrodynamic, restoring and thruster parameters (gz-sim conventions). Shared
// by the built-in plugins (header-only; they link tinyxml2).
#ifndef FATHOM_PLUGINS_COMMON_GAZEBO_BLOCK_H_
#define FATHOM_PLUGINS_COMMON_GAZEBO_BLOCK_H_

#include <tinyxml2.h>

#include <map>
#include <string>
#include <vector>

namespace fathom::plugins {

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

}  // namespace fathom::plugins

#endif  // FATHOM_PLUGINS_COMMON_GAZEBO_BLOCK_H_
