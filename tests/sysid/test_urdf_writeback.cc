// Tests of sysid/urdf_writeback.h: the BlueROV2 Heavy model with changed and
// added coefficients (read back with tinyxml2 and with fathom's own loader),
// mesh paths from another folder, a URDF without a Hydrodynamics block, unusual
// layouts, and the errors.
#include "support/expect_error.h"
#include "sysid/urdf_writeback.h"

#include <fathom/marine/gazebo_block.h>
#include <gtest/gtest.h>
#include <tinyxml2.h>
#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "sim/error.h"
#include "sim/vehicle_model.h"

namespace fathom::sysid {
namespace {

using fathom::testing::InputErrorOf;
using fathom::testing::OutputErrorOf;

namespace fs = std::filesystem;

const std::string kBlueRov = std::string(FATHOM_SOURCE_DIR) + "/models/bluerov2_heavy/bluerov2_heavy.urdf";
const std::string kComment = "Identified by fathom identify from runs/surge.csv (2024-05-01)";
const std::vector<std::string> kBlockNames = {"gz::sim::systems::Hydrodynamics", "gz-sim-hydrodynamics-system",
                                              "ignition::gazebo::systems::Hydrodynamics",
                                              "ignition-gazebo-hydrodynamics-system", "fathom-hydrodynamics"};

// A folder per test, removed after it unless the test failed.
fs::path CurrentTestDir() {
  return fs::path(::testing::TempDir()) / ("urdf_writeback_" + std::to_string(::getpid()) + "_" +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
}
fs::path TestDir() {
  const fs::path d = CurrentTestDir();
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
class UrdfWriteback : public ::testing::Test {
 protected:
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(CurrentTestDir());
  }
};

std::string Read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path Write(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

std::string Shortest(double v) {
  char buf[64];
  return std::string(buf, std::to_chars(buf, buf + sizeof(buf), v).ptr);
}

// Replaces the one occurrence of `from` (a failure if not exactly one).
void ReplaceOnce(std::string* s, const std::string& from, const std::string& to) {
  const size_t p = s->find(from);
  ASSERT_NE(p, std::string::npos) << "'" << from << "' not found";
  ASSERT_EQ(s->find(from, p + 1), std::string::npos) << "'" << from << "' found twice";
  s->replace(p, from.size(), to);
}



struct Parsed {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* robot = nullptr;
  std::vector<const tinyxml2::XMLElement*> gazebo;
  const tinyxml2::XMLElement* hydro = nullptr;  // the first hydrodynamics <plugin>
};

void Parse(const fs::path& p, Parsed* out) {
  ASSERT_EQ(out->doc.LoadFile(p.c_str()), tinyxml2::XML_SUCCESS) << p << ": " << out->doc.ErrorStr();
  out->robot = out->doc.RootElement();
  ASSERT_NE(out->robot, nullptr);
  for (const auto* g = out->robot->FirstChildElement("gazebo"); g; g = g->NextSiblingElement("gazebo")) {
    out->gazebo.push_back(g);
    for (const auto* pl = g->FirstChildElement("plugin"); pl && !out->hydro; pl = pl->NextSiblingElement("plugin"))
      for (const std::string& n : kBlockNames)
        if ((pl->Attribute("name") && n == pl->Attribute("name")) ||
            (pl->Attribute("filename") && n == pl->Attribute("filename")))
          out->hydro = pl;
  }
}

std::string PrintXml(const tinyxml2::XMLNode* n) {
  tinyxml2::XMLPrinter printer;
  n->Accept(&printer);
  return printer.CStr();
}

std::vector<std::pair<std::string, std::string>> Children(const tinyxml2::XMLElement* e) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto* c = e->FirstChildElement(); c; c = c->NextSiblingElement())
    out.emplace_back(c->Name(), c->GetText() ? c->GetText() : "");
  return out;
}

// The named coefficients fathom's hydrodynamics plugin reads from a model.
std::map<std::string, std::string> PluginView(const VehicleModel& vm) {
  const auto plugins = marine::ParseGazeboPlugins(vm.gazebo_blocks);
  const marine::GazeboPlugin* p = marine::FindGazeboPlugin(plugins, kBlockNames);
  std::map<std::string, std::string> out;
  if (p)
    for (const auto& e : p->elements) out[e.name] = e.text;
  return out;
}

// --- The BlueROV2 Heavy.

const std::map<std::string, double> kBlueRovValues = {
    {"xDotU", -(0.1 + 0.2)},           // -0.30000000000000004: needs all 17 digits
    {"xU", -1.2345678901234567},
    {"nRabsR", -1.0 / 3.0},
    {"zUabsU", -2.5e-7},               // not in the file: appended
};

TEST_F(UrdfWriteback, BlueRovValuesRoundTripExactly) {
  const fs::path dst = TestDir() / "out" / "bluerov2_identified.urdf";
  fs::create_directories(dst.parent_path());
  WriteIdentifiedUrdf(kBlueRov, dst.string(), kBlueRovValues, kComment);

  Parsed in, out;
  ASSERT_NO_FATAL_FAILURE(Parse(kBlueRov, &in));
  ASSERT_NO_FATAL_FAILURE(Parse(dst, &out));
  ASSERT_NE(in.hydro, nullptr);
  ASSERT_NE(out.hydro, nullptr);

  // Same elements in the same order, the new one last; values bit-exact.
  const auto before = Children(in.hydro);
  const auto after = Children(out.hydro);
  ASSERT_EQ(after.size(), before.size() + 1);
  for (size_t i = 0; i < before.size(); ++i) {
    EXPECT_EQ(after[i].first, before[i].first);
    const auto v = kBlueRovValues.find(before[i].first);
    if (v == kBlueRovValues.end()) {
      EXPECT_EQ(after[i].second, before[i].second) << before[i].first << " was not to change";
    } else {
      EXPECT_EQ(std::strtod(after[i].second.c_str(), nullptr), v->second) << before[i].first;
      EXPECT_EQ(after[i].second, Shortest(v->second));
    }
  }
  EXPECT_EQ(after.back().first, "zUabsU");
  EXPECT_EQ(std::strtod(after.back().second.c_str(), nullptr), -2.5e-7);
  EXPECT_EQ(out.hydro->FirstChildElement("xDotU")->GetText(), std::string("-0.30000000000000004"));
  EXPECT_EQ(out.hydro->FirstChildElement("nRabsR")->GetText(), std::string("-0.3333333333333333"));
  EXPECT_EQ(out.hydro->FirstChildElement("xU")->GetText(), std::string("-1.2345678901234567"));

  // One comment, right before the plugin.
  const tinyxml2::XMLNode* prev = out.hydro->PreviousSibling();
  ASSERT_NE(prev, nullptr);
  ASSERT_NE(prev->ToComment(), nullptr);
  EXPECT_EQ(std::string(prev->Value()), " " + kComment + " ");
  EXPECT_EQ(prev->PreviousSibling(), nullptr);

  // The other <gazebo> blocks are unchanged.
  ASSERT_EQ(out.gazebo.size(), in.gazebo.size());
  for (size_t i = 0; i < in.gazebo.size(); ++i)
    if (in.gazebo[i] != in.hydro->Parent()) EXPECT_EQ(PrintXml(out.gazebo[i]), PrintXml(in.gazebo[i])) << "block " << i;

  // The rest of the file is kept byte for byte: the output is the original
  // with exactly these edits.
  std::string expected = Read(kBlueRov);
  ReplaceOnce(&expected, "<xDotU>-27.08</xDotU>", "<xDotU>-0.30000000000000004</xDotU>");
  ReplaceOnce(&expected, "<xU>-1.17</xU>", "<xU>-1.2345678901234567</xU>");
  ReplaceOnce(&expected, "<nRabsR>-1.0</nRabsR>", "<nRabsR>-0.3333333333333333</nRabsR>");
  ReplaceOnce(&expected, "      <nRabsR>-0.3333333333333333</nRabsR>\n    </plugin>\n",
              "      <nRabsR>-0.3333333333333333</nRabsR>\n      <zUabsU>-2.5e-07</zUabsU>\n    </plugin>\n");
  ReplaceOnce(&expected, "    <plugin filename=\"gz-sim-hydrodynamics-system\"",
              "    <!-- " + kComment + " -->\n    <plugin filename=\"gz-sim-hydrodynamics-system\"");
  EXPECT_EQ(Read(dst), expected);
  EXPECT_FALSE(fs::exists(dst.string() + ".tmp"));
}

TEST_F(UrdfWriteback, BlueRovCopyLoadsInFathomFromAnotherFolder) {
  const fs::path dst = TestDir() / "elsewhere" / "deeper" / "bluerov2.urdf";
  fs::create_directories(dst.parent_path());
  WriteIdentifiedUrdf(kBlueRov, dst.string(), kBlueRovValues, kComment);

  const VehicleModel a = LoadVehicleModel(kBlueRov);
  const VehicleModel b = LoadVehicleModel(dst.string());
  EXPECT_EQ(b.name, a.name);
  EXPECT_EQ(b.base_link, a.base_link);
  EXPECT_EQ(b.mass, a.mass);
  EXPECT_EQ(b.visuals.size(), a.visuals.size());
  EXPECT_EQ(b.collisions.size(), a.collisions.size());
  EXPECT_EQ(b.links.size(), a.links.size());
  EXPECT_EQ(b.gazebo_blocks.size(), a.gazebo_blocks.size());

  // What the hydrodynamics plugin will read.
  const auto va = PluginView(a), vb = PluginView(b);
  ASSERT_EQ(vb.size(), va.size() + 1);
  for (const auto& [k, v] : kBlueRovValues) {
    ASSERT_TRUE(vb.count(k)) << k;
    EXPECT_EQ(std::strtod(vb.at(k).c_str(), nullptr), v) << k;
  }
  for (const auto& [k, v] : va)
    if (!kBlueRovValues.count(k)) EXPECT_EQ(vb.at(k), v) << k;
}

// --- Meshes.

const char kTriangleStl[] = R"(solid tri
facet normal 0 0 1
  outer loop
    vertex 0 0 0
    vertex 1 0 0
    vertex 0 1 0
  endloop
endfacet
endsolid tri
)";
const char kQuadStl[] = R"(solid quad
facet normal 0 0 1
  outer loop
    vertex 0 0 0
    vertex 2 0 0
    vertex 2 2 0
  endloop
endfacet
facet normal 0 0 1
  outer loop
    vertex 0 0 0
    vertex 2 2 0
    vertex 0 2 0
  endloop
endfacet
endsolid quad
)";

std::string MeshVisual(const std::string& filename) {
  return "    <visual><geometry><mesh filename=\"" + filename + "\"/></geometry></visual>\n";
}

// A package folder: my_pkg/urdf/vehicle.urdf, my_pkg/meshes/hull.stl,
// my_pkg/urdf/parts/fin.stl; the URDF names them in every supported way.
struct MeshFixture {
  fs::path root, urdf, hull, fin;
  std::vector<std::string> filenames;
};

MeshFixture MakeMeshFixture() {
  MeshFixture f;
  f.root = TestDir();
  f.hull = Write(f.root / "my_pkg" / "meshes" / "hull.stl", kQuadStl);
  f.fin = Write(f.root / "my_pkg" / "urdf" / "parts" / "fin.stl", kTriangleStl);
  f.filenames = {"../meshes/hull.stl",
                 "parts/fin.stl",
                 "./parts/../parts/fin.stl",
                 "package://my_pkg/meshes/hull.stl",
                 "file://" + f.hull.string(),
                 f.fin.string()};
  std::string urdf = "<?xml version=\"1.0\"?>\n<robot name=\"meshy\">\n  <link name=\"base_link\">\n"
                     "    <inertial><mass value=\"2\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/>"
                     "</inertial>\n";
  for (const std::string& fn : f.filenames) urdf += MeshVisual(fn);
  urdf += "    <collision><geometry><mesh filename=\"../meshes/hull.stl\" scale=\"0.5 0.5 0.5\"/></geometry></collision>\n";
  urdf += "  </link>\n</robot>\n";
  f.urdf = Write(f.root / "my_pkg" / "urdf" / "vehicle.urdf", urdf);
  return f;
}

std::vector<std::string> MeshFilenames(const fs::path& urdf) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(urdf.c_str()), tinyxml2::XML_SUCCESS);
  std::vector<std::string> out;
  const auto* link = doc.RootElement()->FirstChildElement("link");
  for (const char* kind : {"visual", "collision"})
    for (const auto* s = link->FirstChildElement(kind); s; s = s->NextSiblingElement(kind))
      out.push_back(s->FirstChildElement("geometry")->FirstChildElement("mesh")->Attribute("filename"));
  return out;
}

TEST_F(UrdfWriteback, RelativeMeshPathsAreRebasedOnTheOutputFolder) {
  const MeshFixture f = MakeMeshFixture();
  const fs::path dst = f.root / "my_pkg" / "identified" / "v2" / "vehicle.urdf";
  fs::create_directories(dst.parent_path());
  WriteIdentifiedUrdf(f.urdf.string(), dst.string(), {{"xU", -3.0}}, kComment);

  const std::vector<std::string> expected = {"../../meshes/hull.stl",
                                             "../../urdf/parts/fin.stl",
                                             "../../urdf/parts/fin.stl",
                                             "package://my_pkg/meshes/hull.stl",  // URIs unchanged
                                             "file://" + f.hull.string(),
                                             f.fin.string(),                      // absolute: unchanged
                                             "../../meshes/hull.stl"};            // the collision
  EXPECT_EQ(MeshFilenames(dst), expected);

  // fathom's loader finds the very same files from the copy.
  const VehicleModel a = LoadVehicleModel(f.urdf.string());
  const VehicleModel b = LoadVehicleModel(dst.string());
  ASSERT_EQ(a.visuals.size(), 6u);
  ASSERT_EQ(b.visuals.size(), a.visuals.size());
  ASSERT_EQ(b.collisions.size(), 1u);
  const std::vector<fs::path> files = {f.hull, f.fin, f.fin, f.hull, f.hull, f.fin};
  for (size_t i = 0; i < b.visuals.size(); ++i) {
    EXPECT_EQ(b.visuals[i].type, Shape::Type::kMesh);
    ASSERT_TRUE(fs::is_regular_file(b.visuals[i].mesh_path)) << b.visuals[i].mesh_path;
    EXPECT_TRUE(fs::equivalent(b.visuals[i].mesh_path, files[i])) << i << ": " << b.visuals[i].mesh_path;
    EXPECT_EQ(b.visuals[i].vertices.size(), a.visuals[i].vertices.size());
    EXPECT_EQ(b.visuals[i].indices.size(), a.visuals[i].indices.size());
  }
  EXPECT_TRUE(fs::equivalent(b.collisions[0].mesh_path, f.hull));
  ASSERT_EQ(b.collisions[0].vertices.size(), a.collisions[0].vertices.size());
  for (size_t i = 0; i < a.collisions[0].vertices.size(); ++i)
    EXPECT_EQ(b.collisions[0].vertices[i], a.collisions[0].vertices[i]);  // scale kept
}

TEST_F(UrdfWriteback, MeshPathsUnchangedInTheSameFolder) {
  const MeshFixture f = MakeMeshFixture();
  const fs::path dst = f.urdf.parent_path() / "vehicle_identified.urdf";
  WriteIdentifiedUrdf(f.urdf.string(), dst.string(), {{"xU", -3.0}}, kComment);
  std::vector<std::string> expected = f.filenames;
  expected.push_back("../meshes/hull.stl");
  EXPECT_EQ(MeshFilenames(dst), expected);
  EXPECT_EQ(LoadVehicleModel(dst.string()).visuals.size(), 6u);
}

// --- A URDF without a Hydrodynamics block.

const char kNoBlock[] = R"(<?xml version="1.0"?>
<robot name="finned">
  <!-- The child link comes first: the root is found from the joints. -->
  <link name="fin">
    <inertial><mass value="0.5"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
  </link>
  <link name="hull">
    <inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.2"/></inertial>
  </link>
  <joint name="fin_joint" type="fixed">
    <parent link="hull"/>
    <child link="fin"/>
    <origin xyz="-0.3 0 0" rpy="0 0 0"/>
  </joint>
  <gazebo>
    <plugin filename="fathom-restoring" name="fathom::Restoring">
      <volume>0.0055</volume>
    </plugin>
  </gazebo>

</robot>
)";

TEST_F(UrdfWriteback, MissingBlockIsCreatedForTheRootLink) {
  const fs::path dir = TestDir();
  const fs::path src = Write(dir / "finned.urdf", kNoBlock);
  const fs::path dst = dir / "finned_identified.urdf";
  WriteIdentifiedUrdf(src.string(), dst.string(), {{"nRabsR", -0.25}, {"xDotU", -10.5}, {"yV", -3.0}}, kComment);

  Parsed out;
  ASSERT_NO_FATAL_FAILURE(Parse(dst, &out));
  ASSERT_EQ(out.gazebo.size(), 2u);
  ASSERT_NE(out.hydro, nullptr);
  EXPECT_EQ(out.hydro->Parent(), out.gazebo[1]);
  EXPECT_STREQ(out.hydro->Attribute("filename"), "gz-sim-hydrodynamics-system");
  EXPECT_STREQ(out.hydro->Attribute("name"), "gz::sim::systems::Hydrodynamics");
  // gz-sim's order: added mass, linear, quadratic.
  const std::vector<std::pair<std::string, std::string>> children = {
      {"link_name", "hull"}, {"xDotU", "-10.5"}, {"yV", "-3"}, {"nRabsR", "-0.25"}};
  EXPECT_EQ(Children(out.hydro), children);
  ASSERT_NE(out.hydro->PreviousSibling(), nullptr);
  ASSERT_NE(out.hydro->PreviousSibling()->ToComment(), nullptr);
  EXPECT_EQ(std::string(out.hydro->PreviousSibling()->Value()), " " + kComment + " ");

  // Appended before </robot>, the file above it unchanged, indented like it.
  const std::string original = kNoBlock;
  const std::string text = Read(dst);
  const size_t end = original.find("</robot>");
  EXPECT_EQ(text.substr(0, end), original.substr(0, end));
  EXPECT_EQ(text.substr(end),
            "  <gazebo>\n"
            "    <!-- " + kComment + " -->\n"
            "    <plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">\n"
            "      <link_name>hull</link_name>\n"
            "      <xDotU>-10.5</xDotU>\n"
            "      <yV>-3</yV>\n"
            "      <nRabsR>-0.25</nRabsR>\n"
            "    </plugin>\n"
            "  </gazebo>\n"
            "</robot>\n");

  const auto view = PluginView(LoadVehicleModel(dst.string()));
  EXPECT_EQ(view.at("link_name"), "hull");
  EXPECT_EQ(view.at("xDotU"), "-10.5");
}

TEST_F(UrdfWriteback, RootLinkMustBeUnambiguousToCreateABlock) {
  const fs::path dir = TestDir();
  std::string two_roots = kNoBlock;
  ReplaceOnce(&two_roots, "<child link=\"fin\"/>", "<child link=\"hull\"/>");
  ReplaceOnce(&two_roots, "<parent link=\"hull\"/>", "<parent link=\"fin\"/>");
  two_roots.insert(two_roots.find("  <joint"), "  <link name=\"spare\"/>\n");
  const fs::path src = Write(dir / "two_roots.urdf", two_roots);
  const std::string msg = InputErrorOf([&] { WriteIdentifiedUrdf(src.string(), (dir / "o.urdf").string(), {{"xU", -1}}, ""); });
  EXPECT_CONTAINS(msg, src.string() + ":10: more than one root link (fin and spare)");
  EXPECT_FALSE(fs::exists(dir / "o.urdf"));
}

// --- Other layouts and plugin names.

TEST_F(UrdfWriteback, OtherPluginNamesAndCompactLayouts) {
  const fs::path dir = TestDir();
  // Ignition's names; everything on one line; a self-closing element.
  const std::string one_line =
      "<robot name=\"r\"><link name=\"b\"/><gazebo><plugin filename=\"ignition-gazebo-hydrodynamics-system\" "
      "name=\"ignition::gazebo::systems::Hydrodynamics\"><xU>-1</xU><yV/></plugin></gazebo></robot>";
  const fs::path src = Write(dir / "one_line.urdf", one_line);
  WriteIdentifiedUrdf(src.string(), (dir / "a.urdf").string(), {{"xU", -2.5}, {"yV", -4.0}, {"zW", 0.125}}, "c");
  EXPECT_EQ(Read(dir / "a.urdf"),
            "<robot name=\"r\"><link name=\"b\"/><gazebo><!-- c --><plugin filename=\"ignition-gazebo-hydrodynamics-system\" "
            "name=\"ignition::gazebo::systems::Hydrodynamics\"><xU>-2.5</xU><yV>-4</yV><zW>0.125</zW></plugin>"
            "</gazebo></robot>");

  // A self-closing plugin matched by its filename (any case), CRLF line ends.
  const std::string crlf =
      "<robot name=\"r\">\r\n  <link name=\"b\"/>\r\n  <gazebo>\r\n    <plugin filename=\"Fathom-Hydrodynamics\"/>\r\n"
      "  </gazebo>\r\n</robot>\r\n";
  const fs::path src2 = Write(dir / "crlf.urdf", crlf);
  WriteIdentifiedUrdf(src2.string(), (dir / "b.urdf").string(), {{"kP", -0.5}}, "c");
  EXPECT_EQ(Read(dir / "b.urdf"),
            "<robot name=\"r\">\r\n  <link name=\"b\"/>\r\n  <gazebo>\r\n    <!-- c -->\r\n"
            "    <plugin filename=\"Fathom-Hydrodynamics\">\r\n      <kP>-0.5</kP>\r\n    </plugin>\r\n"
            "  </gazebo>\r\n</robot>\r\n");
}

TEST_F(UrdfWriteback, CommentCannotBreakTheXml) {
  const fs::path dir = TestDir();
  const fs::path dst = dir / "out.urdf";
  WriteIdentifiedUrdf(kBlueRov, dst.string(), {{"xU", -1.5}}, "fathom identify --log a.csv -->");
  Parsed out;
  ASSERT_NO_FATAL_FAILURE(Parse(dst, &out));
  ASSERT_NE(out.hydro, nullptr);
  ASSERT_NE(out.hydro->PreviousSibling()->ToComment(), nullptr);
  EXPECT_EQ(std::string(out.hydro->PreviousSibling()->Value()), " fathom identify - -log a.csv - -> ");
  EXPECT_STREQ(out.hydro->FirstChildElement("xU")->GetText(), "-1.5");
}

TEST_F(UrdfWriteback, RewritingACopyKeepsItLoadable) {
  const fs::path dir = TestDir();
  const fs::path first = dir / "a" / "first.urdf", second = dir / "b" / "second.urdf";
  fs::create_directories(first.parent_path());
  fs::create_directories(second.parent_path());
  WriteIdentifiedUrdf(kBlueRov, first.string(), kBlueRovValues, "first");
  WriteIdentifiedUrdf(first.string(), second.string(), {{"xU", -9.75}}, "second");
  const auto view = PluginView(LoadVehicleModel(second.string()));
  EXPECT_EQ(view.at("xU"), "-9.75");
  EXPECT_EQ(view.at("zUabsU"), "-2.5e-07");
  EXPECT_EQ(view.at("xDotU"), "-0.30000000000000004");
}

// --- Errors.

TEST_F(UrdfWriteback, RefusesToOverwriteTheSource) {
  const fs::path dir = TestDir();
  const std::string original = Read(kBlueRov);
  const fs::path src = Write(dir / "model" / "bluerov2.urdf", original);
  fs::create_directories(dir / "links");
  fs::create_symlink(src, dir / "links" / "alias.urdf");
  for (const std::string& dst : {src.string(), (dir / "model" / "." / "bluerov2.urdf").string(),
                                 (dir / "links" / ".." / "model" / "bluerov2.urdf").string(),
                                 (dir / "links" / "alias.urdf").string()}) {
    const std::string msg = InputErrorOf([&] { WriteIdentifiedUrdf(src.string(), dst, kBlueRovValues, kComment); });
    EXPECT_CONTAINS(msg, "is the source model itself");
  }
  EXPECT_EQ(Read(src), original);
  EXPECT_FALSE(fs::exists(src.string() + ".tmp"));
}

TEST_F(UrdfWriteback, MalformedXmlNamesFileAndLine) {
  const fs::path dir = TestDir();
  const fs::path src = Write(dir / "bad.urdf",
                             "<?xml version=\"1.0\"?>\n"
                             "<robot name=\"r\">\n"
                             "  <link name=\"base_link\">\n"
                             "    <visual><geometry><box size=\"1 1 1\"/></geometry></visual\n"
                             "  </link>\n"
                             "</robot>\n");
  tinyxml2::XMLDocument doc;  // the line tinyxml2 itself blames
  ASSERT_NE(doc.LoadFile(src.c_str()), tinyxml2::XML_SUCCESS);
  ASSERT_GE(doc.ErrorLineNum(), 4);
  const fs::path dst = dir / "out.urdf";
  const std::string msg = InputErrorOf([&] { WriteIdentifiedUrdf(src.string(), dst.string(), kBlueRovValues, kComment); });
  EXPECT_CONTAINS(msg, src.string() + ":" + std::to_string(doc.ErrorLineNum()) + ": malformed XML");
  EXPECT_FALSE(fs::exists(dst));

  const fs::path sdf = Write(dir / "model.sdf", "<?xml version=\"1.0\"?>\n<sdf version=\"1.9\"><model name=\"m\"/></sdf>\n");
  EXPECT_CONTAINS(InputErrorOf([&] { WriteIdentifiedUrdf(sdf.string(), dst.string(), {}, ""); }),
                  sdf.string() + ":2: expected a URDF <robot> root element");

  EXPECT_CONTAINS(InputErrorOf([&] { WriteIdentifiedUrdf((dir / "missing.urdf").string(), dst.string(), {}, ""); }),
                  (dir / "missing.urdf").string() + ": cannot read the model file");
  EXPECT_CONTAINS(InputErrorOf([&] { WriteIdentifiedUrdf(dir.string(), dst.string(), {}, ""); }),
                  dir.string() + ": is a directory; a model file must be a regular file of at most 16 MiB");
  EXPECT_FALSE(fs::exists(dst));

  // The output folder does not exist.
  EXPECT_CONTAINS(OutputErrorOf([&] { WriteIdentifiedUrdf(kBlueRov, (dir / "no" / "x.urdf").string(), {}, ""); }),
                  (dir / "no" / "x.urdf").string() + ": cannot write");
}

TEST_F(UrdfWriteback, DuplicateCoefficientIsAnError) {
  const fs::path dir = TestDir();
  const fs::path src = Write(dir / "dup.urdf",
                             "<robot name=\"r\">\n"
                             "  <link name=\"b\"/>\n"
                             "  <gazebo>\n"
                             "    <plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">\n"
                             "      <xU>-1</xU>\n"
                             "      <yV>-2</yV>\n"
                             "      <xU>-3</xU>\n"
                             "    </plugin>\n"
                             "  </gazebo>\n"
                             "</robot>\n");
  const fs::path dst = dir / "out.urdf";
  EXPECT_CONTAINS(InputErrorOf([&] { WriteIdentifiedUrdf(src.string(), dst.string(), {{"xU", -5}}, ""); }),
                  src.string() + ":7: the Hydrodynamics block has <xU> twice (also line 5)");
  EXPECT_FALSE(fs::exists(dst));
  // A duplicate that is not written is left to the reader.
  WriteIdentifiedUrdf(src.string(), dst.string(), {{"yV", -5}}, "");
  Parsed out;
  ASSERT_NO_FATAL_FAILURE(Parse(dst, &out));
  const std::vector<std::pair<std::string, std::string>> children = {{"xU", "-1"}, {"yV", "-5"}, {"xU", "-3"}};
  EXPECT_EQ(Children(out.hydro), children);
}

TEST_F(UrdfWriteback, BadValuesAreRejectedBeforeWriting) {
  const fs::path dst = TestDir() / "out.urdf";
  EXPECT_THROW(WriteIdentifiedUrdf(kBlueRov, dst.string(), {{"xU", std::nan("")}}, ""), std::invalid_argument);
  EXPECT_THROW(WriteIdentifiedUrdf(kBlueRov, dst.string(), {{"xU", std::numeric_limits<double>::infinity()}}, ""),
               std::invalid_argument);
  EXPECT_THROW(WriteIdentifiedUrdf(kBlueRov, dst.string(), {{"x U", 1.0}}, ""), std::invalid_argument);
  EXPECT_THROW(WriteIdentifiedUrdf(kBlueRov, dst.string(), {{"", 1.0}}, ""), std::invalid_argument);
  EXPECT_FALSE(fs::exists(dst));
}

}  // namespace
}  // namespace fathom::sysid
