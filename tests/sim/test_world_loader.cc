// Tests of sim/world_loader.h: every element and attribute of a world file,
// the defaults, paths, one test per error class (each checks the file name,
// the line and what was expected), --set overrides, <disturbance> and plugin
// parameter flattening.
//
// The XML literals start with <world on line 1, so the line numbers in the
// expectations can be counted in the source.
#include "sim/world_loader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <stdlib.h>

#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

// Evaluates each argument once.
#define EXPECT_CONTAINS(haystack, needle)                                                 \
  do {                                                                                    \
    const std::string h_ = (haystack), n_ = (needle);                                     \
    EXPECT_NE(h_.find(n_), std::string::npos) << "'" << h_ << "' lacks '" << n_ << "'"; \
  } while (0)

class WorldLoader : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::TempDir("fathom_world_loader");
    ASSERT_FALSE(dir_.empty());
    fs::create_directories(dir_ + "/models");
    fs::create_directories(dir_ + "/worlds");
    model_ = dir_ + "/models/rov.urdf";
    // The loader only checks that the model file exists; it is parsed later.
    std::ofstream(model_) << "<robot name=\"rov\"/>\n";
    world_ = dir_ + "/worlds/test.world";
  }

  WorldSpec Load(const std::string& xml, const std::vector<SetOverride>& sets = {}) const {
    return LoadWorldString(xml, world_, sets);
  }
  // The InputError message of loading `xml` ("" and a failure if it loads).
  std::string Error(const std::string& xml, const std::vector<SetOverride>& sets = {}) const {
    try {
      Load(xml, sets);
    } catch (const InputError& e) {
      return e.what();
    }
    ADD_FAILURE() << "expected an InputError for:\n" << xml;
    return "";
  }
  // "<world file>:<line>: "
  std::string At(int line) const { return world_ + ":" + std::to_string(line) + ": "; }

  static std::vector<SetOverride> Sets(const std::vector<std::string>& args) {
    std::vector<SetOverride> out;
    for (const std::string& a : args) out.push_back(ParseSetOverride(a));
    return out;
  }

  std::string dir_, model_, world_;
};

const ParamEntry* FindParam(const PluginSpec& p, const std::string& key, int index = 0) {
  for (const ParamEntry& e : p.params)
    if (e.key == key && e.index == index) return &e;
  return nullptr;
}

// A vehicle with a two-constant scripted_wrench and a second vehicle, for --set.
const char kTwoVehicles[] = R"(<world name="w" seed="1">
  <physics step="0.001" duration="10"/>
  <vehicle name="a" model="../models/rov.urdf">
    <pose xyz="0 0 1" rpy="0 0 0"/>
    <plugin file="scripted_wrench">
      <constant from="0" to="5" wrench="1 0 0 0 0 0"/>
      <constant from="5" to="10" wrench="2 0 0 0 0 0"/>
    </plugin>
    <plugin file="qp_allocation" name="alloc"><Q>1 1 1</Q></plugin>
  </vehicle>
  <vehicle name="b" model="../models/rov.urdf">
    <pose xyz="0 0 2" rpy="0 0 0"/>
    <velocity uvw="0 0 0" pqr="0 0 0"/>
  </vehicle>
</world>)";

// --- Good input.

TEST_F(WorldLoader, ParsesEveryElementAndAttribute) {
  const std::string xml = R"(<world name="full" seed="42">
  <physics step="0.002" duration="12.5" gravity="9.8"/>
  <water density="1025"/>
  <log rate="50"/>
  <vehicle name="rov" model="../models/rov.urdf">
    <pose xyz="1 -2 3.5" rpy="0.1 -0.2 0.3"/>
    <velocity uvw="0.5 0 -0.1" pqr="0 0.01 0.02"/>
    <plugin file="scripted_wrench" name="sw" rate="100" dofs="u v  yaw">
      <constant from="0" to="1" wrench="1 2 3 4 5 6"/>
    </plugin>
    <plugin file="./lib/fathom_custom.so"/>
  </vehicle>
  <vehicle name="auv-2_b" model=")" + model_ + R"("/>
  <plugin file="current" rate="10" velocity="0.1 0 0"/>
</world>)";
  const WorldSpec w = Load(xml);
  EXPECT_EQ(w.name, "full");
  EXPECT_EQ(w.seed, 42u);
  EXPECT_EQ(w.path, world_);
  EXPECT_EQ(w.dir, dir_ + "/worlds");
  EXPECT_EQ(w.step, 0.002);
  EXPECT_EQ(w.duration, 12.5);
  EXPECT_EQ(w.gravity, 9.8);
  EXPECT_EQ(w.water_density, 1025.0);
  EXPECT_EQ(w.log_rate, 50.0);

  ASSERT_EQ(w.vehicles.size(), 2u);
  const VehicleSpec& v = w.vehicles[0];
  EXPECT_EQ(v.name, "rov");
  EXPECT_EQ(v.model, model_);  // relative to the world file's folder, normalised
  EXPECT_EQ(v.line, 5);
  EXPECT_EQ(v.xyz, (std::array<double, 3>{1, -2, 3.5}));
  EXPECT_EQ(v.rpy, (std::array<double, 3>{0.1, -0.2, 0.3}));
  EXPECT_EQ(v.uvw, (std::array<double, 3>{0.5, 0, -0.1}));
  EXPECT_EQ(v.pqr, (std::array<double, 3>{0, 0.01, 0.02}));

  ASSERT_EQ(v.plugins.size(), 2u);
  const PluginSpec& sw = v.plugins[0];
  EXPECT_EQ(sw.file, "scripted_wrench");
  EXPECT_EQ(sw.name, "sw");
  EXPECT_EQ(sw.rate, 100.0);
  EXPECT_TRUE(sw.dofs_given);
  EXPECT_EQ(sw.dofs, (std::vector<std::string>{"u", "v", "yaw"}));
  EXPECT_EQ(sw.line, 8);
  // file, name, rate and dofs are the host's; the rest are parameters.
  ASSERT_EQ(sw.params.size(), 3u);
  EXPECT_EQ(sw.params[0].key, "constant.from");
  EXPECT_EQ(sw.params[0].value, "0");
  EXPECT_EQ(sw.params[1].key, "constant.to");
  EXPECT_EQ(sw.params[2].key, "constant.wrench");
  EXPECT_EQ(sw.params[2].value, "1 2 3 4 5 6");
  for (const ParamEntry& e : sw.params) {
    EXPECT_EQ(e.line, 9);
    EXPECT_EQ(e.index, 0);
  }

  // Default instance name: the file's stem without "fathom_".
  const PluginSpec& custom = v.plugins[1];
  EXPECT_EQ(custom.file, "./lib/fathom_custom.so");
  EXPECT_EQ(custom.name, "custom");
  EXPECT_EQ(custom.rate, 0.0);
  EXPECT_FALSE(custom.dofs_given);
  EXPECT_TRUE(custom.dofs.empty());
  EXPECT_TRUE(custom.params.empty());
  EXPECT_EQ(custom.line, 11);

  const VehicleSpec& v2 = w.vehicles[1];
  EXPECT_EQ(v2.name, "auv-2_b");
  EXPECT_EQ(v2.model, model_);  // absolute paths are kept
  EXPECT_EQ(v2.xyz, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(v2.rpy, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(v2.uvw, (std::array<double, 3>{0, 0, 0}));
  EXPECT_EQ(v2.pqr, (std::array<double, 3>{0, 0, 0}));
  EXPECT_TRUE(v2.plugins.empty());
  EXPECT_EQ(v2.line, 13);

  ASSERT_EQ(w.plugins.size(), 1u);
  EXPECT_EQ(w.plugins[0].file, "current");
  EXPECT_EQ(w.plugins[0].name, "current");
  EXPECT_EQ(w.plugins[0].rate, 10.0);
  EXPECT_EQ(w.plugins[0].line, 14);
  ASSERT_EQ(w.plugins[0].params.size(), 1u);
  EXPECT_EQ(w.plugins[0].params[0].key, "velocity");
  EXPECT_EQ(w.plugins[0].params[0].value, "0.1 0 0");
  EXPECT_EQ(w.plugins[0].params[0].line, 14);
}

TEST_F(WorldLoader, Defaults) {
  const WorldSpec w = Load(R"(<world name="w"/>)");
  EXPECT_EQ(w.name, "w");
  EXPECT_EQ(w.seed, 0u);
  EXPECT_EQ(w.step, 0.001);
  EXPECT_EQ(w.duration, 10.0);
  EXPECT_EQ(w.gravity, 9.81);
  EXPECT_EQ(w.water_density, 1000.0);
  EXPECT_EQ(w.log_rate, 20.0);
  EXPECT_TRUE(w.vehicles.empty());
  EXPECT_TRUE(w.plugins.empty());
  // Empty elements keep the defaults too.
  const WorldSpec w2 = Load(R"(<world name="w"><physics/><water/><log/></world>)");
  EXPECT_EQ(w2.step, 0.001);
  EXPECT_EQ(w2.duration, 10.0);
  EXPECT_EQ(w2.water_density, 1000.0);
  EXPECT_EQ(w2.log_rate, 20.0);
}

TEST_F(WorldLoader, VehicleMode) {
  const WorldSpec w = Load(R"(<world name="w">
  <vehicle name="a" model="../models/rov.urdf"/>
  <vehicle name="b" model="../models/rov.urdf" mode="6dof"/>
  <vehicle name="c" model="../models/rov.urdf" mode="planar">
    <pose xyz="1 2 3" rpy="0 0 0.5"/>
    <velocity uvw="0.5 0.1 0" pqr="0 0 0.2"/>
  </vehicle>
</world>)");
  EXPECT_FALSE(w.vehicles[0].planar);  // default: 6 DOF
  EXPECT_FALSE(w.vehicles[1].planar);
  EXPECT_TRUE(w.vehicles[2].planar);
  EXPECT_EQ(w.vehicles[2].rpy, (std::array<double, 3>{0, 0, 0.5}));
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="a" model="../models/rov.urdf" mode="plannar"/>
</world>)"),
                  At(2) + "<vehicle mode>: expected '6dof' or 'planar', got 'plannar' (did you mean 'planar'?)");
  // A planar vehicle starts level, with no heave, roll or pitch rate.
  for (const std::string& child : {std::string(R"(<pose rpy="0.1 0 0"/>)"), std::string(R"(<pose rpy="0 -0.1 0"/>)"),
                                   std::string(R"(<velocity uvw="0 0 0.1"/>)"), std::string(R"(<velocity pqr="0.1 0 0"/>)"),
                                   std::string(R"(<velocity pqr="0 0.1 0"/>)")})
    EXPECT_CONTAINS(Error("<world name=\"w\">\n  <vehicle name=\"a\" model=\"../models/rov.urdf\" mode=\"planar\">\n    " +
                          child + "\n  </vehicle>\n</world>"),
                    At(2) + "vehicle 'a' is planar: it must start level (roll = pitch = 0) with w = p = q = 0");
}

TEST_F(WorldLoader, PathsAreRelativeToTheWorldFile) {
  // A world given by a relative path, loaded from disk.
  fs::create_directories(dir_ + "/worlds/sub");
  const std::string file = dir_ + "/worlds/sub/w.world";
  std::ofstream(file) << R"(<world name="w"><vehicle name="v" model="./../../models/./rov.urdf"/></world>)";
  const fs::path cwd = fs::current_path();
  fs::current_path(dir_ + "/worlds");
  WorldSpec w;
  try {
    w = LoadWorldFile("sub/w.world");
  } catch (...) {
    fs::current_path(cwd);
    throw;
  }
  fs::current_path(cwd);
  EXPECT_EQ(w.path, file);  // absolute and normalised
  EXPECT_EQ(w.dir, dir_ + "/worlds/sub");
  ASSERT_EQ(w.vehicles.size(), 1u);
  EXPECT_EQ(w.vehicles[0].model, model_);
}

TEST_F(WorldLoader, NumbersAcceptScientificAndSurroundingBlanks) {
  const WorldSpec w = Load(R"(<world name="w" seed="18446744073709551">
  <physics step="1e-3" duration=" 2.5 " gravity="0"/>
  <log rate="1000"/>
  <vehicle name="v" model="../models/rov.urdf"><pose xyz=" 1e-1  -2E2 3 " rpy="0 0 0"/></vehicle>
</world>)");
  EXPECT_EQ(w.seed, 18446744073709551u);
  EXPECT_EQ(w.step, 0.001);
  EXPECT_EQ(w.duration, 2.5);
  EXPECT_EQ(w.gravity, 0.0);
  EXPECT_EQ(w.log_rate, 1000.0);  // every step
  EXPECT_EQ(w.vehicles[0].xyz, (std::array<double, 3>{0.1, -200, 3}));
}

TEST_F(WorldLoader, LoadWorldFileReadsTheFile) {
  std::ofstream(world_) << R"(<world name="from_disk"><physics duration="3"/></world>)";
  const WorldSpec w = LoadWorldFile(world_);
  EXPECT_EQ(w.name, "from_disk");
  EXPECT_EQ(w.duration, 3.0);
  try {
    LoadWorldFile(dir_ + "/worlds/none.world");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), dir_ + "/worlds/none.world: cannot read the world file");
  }
}

// --- Errors: one test per class.

TEST_F(WorldLoader, MalformedXmlGivesTheLine) {
  const std::string msg = Error(R"(<world name="w">
  <physics step="0.01"/>
  <log rate=20/>
</world>)");
  EXPECT_CONTAINS(msg, At(3) + "malformed XML");
  EXPECT_CONTAINS(msg, "log");
  // An unclosed element: reported at the line of its opening tag.
  const std::string msg2 = Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <pose xyz="0 0 0"/>
</world>)");
  EXPECT_CONTAINS(msg2, At(2) + "malformed XML");
}

TEST_F(WorldLoader, EmptyFile) {
  EXPECT_CONTAINS(Error(""), world_ + ": ");
  EXPECT_CONTAINS(Error(""), "malformed XML");
  EXPECT_CONTAINS(Error("<!-- nothing here -->\n"), world_ + ": empty file: expected a <world> element");
}

TEST_F(WorldLoader, WrongRootElement) {
  EXPECT_CONTAINS(Error(R"(<wrld name="w"/>)"),
                  At(1) + "expected the root element <world>, got <wrld> (did you mean 'world'?)");
  EXPECT_CONTAINS(Error("<?xml version=\"1.0\"?>\n<robot name=\"r\"/>"),
                  At(2) + "expected the root element <world>, got <robot>");
}

TEST_F(WorldLoader, UnknownElementWithDidYouMean) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <phyics step="0.01"/>
</world>)"),
                  At(2) + "unknown element <phyics> in <world> (did you mean 'physics'?)");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <pos xyz="0 0 0"/>
  </vehicle>
</world>)"),
                  At(3) + "unknown element <pos> in <vehicle> (did you mean 'pose'?)");
  // Far from every name: the choices are listed.
  EXPECT_CONTAINS(Error(R"(<world name="w">

  <terrain/>
</world>)"),
                  At(3) + "unknown element <terrain> in <world> (expected one of 'physics', 'water', 'log', "
                          "'vehicle', 'plugin', 'disturbance' or 'render')");
  // Leaf elements take no children.
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics>
    <step value="0.01"/>
  </physics>
</world>)"),
                  At(3) + "unknown element <step> in <physics>");
}

TEST_F(WorldLoader, UnknownAttributeWithDidYouMean) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics stepp="0.01"/>
</world>)"),
                  At(2) + "<physics>: unknown attribute 'stepp' (did you mean 'step'?)");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <water density="1000" densty="1"/>
</world>)"),
                  At(2) + "<water>: unknown attribute 'densty' (did you mean 'density'?)");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <pose xyz="0 0 0" rpy="0 0 0" ypr="0 0 0"/>
  </vehicle>
</world>)"),
                  At(3) + "<pose>: unknown attribute 'ypr'");
  EXPECT_CONTAINS(Error(R"(<world nme="w"/>)"), At(1) + "<world>: unknown attribute 'nme' (did you mean 'name'?)");
}

TEST_F(WorldLoader, TextWhereNoneBelongs) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics>0.01</physics>
</world>)"),
                  At(2) + "<physics> takes no text, got '0.01'");
}

TEST_F(WorldLoader, MissingRequiredAttribute) {
  EXPECT_CONTAINS(Error(R"(<world seed="1"/>)"), At(1) + "<world>: missing required attribute 'name'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v"/>
</world>)"),
                  At(2) + "<vehicle>: missing required attribute 'model'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle model="../models/rov.urdf"/>
</world>)"),
                  At(2) + "<vehicle>: missing required attribute 'name'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">

    <plugin name="ctrl" rate="10"/>
  </vehicle>
</world>)"),
                  At(4) + "<plugin>: missing required attribute 'file'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <plugin file=""/>
</world>)"),
                  At(2) + "<plugin>: missing required attribute 'file'");
  // An empty name is no name.
  EXPECT_CONTAINS(Error(R"(<world name=""/>)"), At(1) + "<world name>: expected a name of letters, digits");
}

TEST_F(WorldLoader, WrongTypeNumber) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics step="fast"/>
</world>)"),
                  At(2) + "<physics step>: expected a number, got 'fast'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics duration="10s"/>
</world>)"),
                  At(2) + "<physics duration>: expected a number, got '10s'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <water density="inf"/>
</world>)"),
                  At(2) + "<water density>: expected a number, got 'inf'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <water density=""/>
</world>)"),
                  At(2) + "<water density>: expected a number, got ''");
  EXPECT_CONTAINS(Error(R"(<world name="w" seed="-1"/>)"),
                  At(1) + "<world seed>: expected a non-negative integer, got '-1'");
  EXPECT_CONTAINS(Error(R"(<world name="w" seed="1.5"/>)"),
                  At(1) + "<world seed>: expected a non-negative integer, got '1.5'");
  EXPECT_CONTAINS(Error(R"(<world name="my world"/>)"),
                  At(1) + "<world name>: expected a name of letters, digits, '_' or '-', got 'my world'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <plugin file="p" rate="ten"/>
  </vehicle>
</world>)"),
                  At(3) + "<plugin rate>: expected a number, got 'ten'");
}

TEST_F(WorldLoader, WrongTypeVector3) {
  const auto pose = [&](const std::string& attrs) {
    return Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <pose )" + attrs + R"(/>
  </vehicle>
</world>)");
  };
  EXPECT_CONTAINS(pose(R"(xyz="1 2")"), At(3) + "<pose xyz>: expected 3 numbers separated by spaces, got '1 2'");
  EXPECT_CONTAINS(pose(R"(xyz="1 2 3 4")"), At(3) + "<pose xyz>: expected 3 numbers separated by spaces, got '1 2 3 4'");
  EXPECT_CONTAINS(pose(R"(rpy="1,2,3")"), At(3) + "<pose rpy>: expected 3 numbers separated by spaces, got '1,2,3'");
  EXPECT_CONTAINS(pose(R"(rpy="0 nan 0")"), At(3) + "<pose rpy>: expected 3 numbers");
  EXPECT_CONTAINS(pose(R"(xyz="")"), At(3) + "<pose xyz>: expected 3 numbers");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <velocity uvw="1 0 0" pqr="0 0 x"/>
  </vehicle>
</world>)"),
                  At(3) + "<velocity pqr>: expected 3 numbers separated by spaces, got '0 0 x'");
}

TEST_F(WorldLoader, OutOfRange) {
  const auto physics = [&](const std::string& attrs) {
    return Error("<world name=\"w\">\n  <physics " + attrs + "/>\n</world>");
  };
  EXPECT_CONTAINS(physics(R"(step="-0.001")"), At(2) + "<physics step>: expected a value > 0 and <= 0.1, got -0.001");
  EXPECT_CONTAINS(physics(R"(step="0")"), At(2) + "<physics step>: expected a value > 0 and <= 0.1, got 0");
  EXPECT_CONTAINS(physics(R"(step="0.2")"), At(2) + "<physics step>: expected a value > 0 and <= 0.1, got 0.2");
  EXPECT_CONTAINS(physics(R"(duration="0")"), At(2) + "<physics duration>: expected a value > 0 and <= 1e+07, got 0");
  EXPECT_CONTAINS(physics(R"(duration="-5")"), At(2) + "<physics duration>: expected a value > 0");
  EXPECT_CONTAINS(physics(R"(gravity="-9.81")"), At(2) + "<physics gravity>: expected a value >= 0 and <= 100, got -9.81");
  EXPECT_CONTAINS(Error("<world name=\"w\">\n  <water density=\"0\"/>\n</world>"),
                  At(2) + "<water density>: expected a value > 0 and <= 100000, got 0");
  EXPECT_CONTAINS(Error("<world name=\"w\">\n  <log rate=\"0\"/>\n</world>"),
                  At(2) + "<log rate>: expected a value > 0 and <= 1e+06, got 0");
  // A plugin rate, when given, is > 0 (leave it out to run every step).
  EXPECT_CONTAINS(Error("<world name=\"w\">\n  <plugin file=\"p\" rate=\"0\"/>\n</world>"),
                  At(2) + "<plugin rate>: expected a value > 0 and <= 1e+06, got 0");
  // Boundaries that are allowed.
  EXPECT_EQ(Load(R"(<world name="w"><physics step="0.1" duration="1e7" gravity="100"/></world>)").step, 0.1);
}

TEST_F(WorldLoader, RateMustDivideThePhysicsRate) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics step="0.001"/>
  <log rate="30"/>
</world>)"),
                  At(3) + "<log rate>: 30 Hz must divide the physics rate 1000 Hz (physics step 0.001 s) into a "
                          "whole number of steps");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics step="0.002"/>
  <vehicle name="v" model="../models/rov.urdf">
    <plugin file="p" rate="300"/>
  </vehicle>
</world>)"),
                  At(4) + "<plugin rate>: 300 Hz must divide the physics rate 500 Hz");
  // Faster than physics.
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <plugin file="p" rate="2000"/>
</world>)"),
                  At(2) + "<plugin rate>: 2000 Hz must divide the physics rate 1000 Hz");
  // Whole divisions are fine, down to slow rates.
  const WorldSpec w = Load(R"(<world name="w">
  <physics step="0.004"/>
  <log rate="250"/>
  <plugin file="p" rate="0.5"/>
  <plugin file="q" rate="2.5"/>
</world>)");
  EXPECT_EQ(w.log_rate, 250.0);
  EXPECT_EQ(w.plugins[0].rate, 0.5);
  EXPECT_EQ(w.plugins[1].rate, 2.5);
}

TEST_F(WorldLoader, DuplicateSingletonElement) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <physics step="0.01"/>
  <physics duration="5"/>
</world>)"),
                  At(3) + "<physics> may appear only once in <world>");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <log/>
  <water/>
  <log/>
</world>)"),
                  At(4) + "<log> may appear only once in <world>");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="v" model="../models/rov.urdf">
    <pose xyz="0 0 0"/>
    <pose xyz="0 0 1"/>
  </vehicle>
</world>)"),
                  At(4) + "<pose> may appear only once in <vehicle>");
}

TEST_F(WorldLoader, DuplicateVehicleName) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="rov" model="../models/rov.urdf"/>
  <vehicle name="auv" model="../models/rov.urdf"/>
  <vehicle name="rov" model="../models/rov.urdf"/>
</world>)"),
                  At(4) + "a vehicle named 'rov' exists already");
}

TEST_F(WorldLoader, DuplicatePluginInstanceName) {
  // Two instances of one file need a name= each (or one of them).
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="rov" model="../models/rov.urdf">
    <plugin file="pid" dofs="z"/>
    <plugin file="pid" dofs="yaw"/>
  </vehicle>
</world>)"),
                  At(4) + "vehicle 'rov' has two plugins named 'pid': give one a name=\"...\"");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="rov" model="../models/rov.urdf">
    <plugin file="pid" name="c"/>
    <plugin file="smc" name="c"/>
  </vehicle>
</world>)"),
                  At(4) + "vehicle 'rov' has two plugins named 'c'");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <plugin file="current"/>
  <plugin file="./fathom_current.so"/>
</world>)"),
                  At(3) + "the world has two plugins named 'current': give one a name=\"...\"");
  // One name in two vehicles, or in a vehicle and the world, is fine.
  const WorldSpec w = Load(R"(<world name="w">
  <vehicle name="a" model="../models/rov.urdf"><plugin file="pid"/></vehicle>
  <vehicle name="b" model="../models/rov.urdf"><plugin file="pid"/></vehicle>
  <plugin file="pid"/>
  <plugin file="pid" name="pid2"/>
</world>)");
  EXPECT_EQ(w.vehicles[1].plugins[0].name, "pid");
  EXPECT_EQ(w.plugins[1].name, "pid2");
}

TEST_F(WorldLoader, MissingModelFile) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="rov" model="../models/nope.urdf"/>
</world>)"),
                  At(2) + "<vehicle model>: " + dir_ +
                      "/models/nope.urdf: cannot read the model file: No such file or directory (paths are relative "
                      "to the world file)");
  // A folder is not a model file.
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="rov" model="../models"/>
</world>)"),
                  At(2) + "<vehicle model>: " + dir_ +
                      "/models: is a directory; a model file must be a regular file of at most 16 MiB");
}

TEST_F(WorldLoader, PluginAttributesOfTheHost) {
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <vehicle name="rov" model="../models/rov.urdf">
    <plugin file="p" dofs="  "/>
  </vehicle>
</world>)"),
                  At(3) + "<plugin dofs>: expected DOF names such as 'u v yaw' or 'all', got ''");
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <plugin file="p" name="my plugin"/>
</world>)"),
                  At(2) + "<plugin name>: expected a name of letters, digits, '_' or '-', got 'my plugin'");
}

// --- --set overrides.

// --set on a world without an optional element: it does not create it
// (docs/world-format.md) and says how to add it, instead of "expected one of
// 'physics', 'vehicle' or 'vehicle'"; a wrong name lists each element once.
TEST_F(WorldLoader, SetOnAnAbsentOptionalElementSaysHowToAddIt) {
  const std::string xml = "<world name=\"w\">\n<physics duration=\"1\"/>\n<vehicle name=\"a\" model=\"../models/rov.urdf\"/>\n"
                          "<vehicle name=\"b\" model=\"../models/rov.urdf\"/>\n</world>\n";
  EXPECT_CONTAINS(Error(xml, Sets({"log.rate=50"})),
             "--set log.rate: the world has no <log> element, and --set changes only what the file has: add "
             "<log rate=\"...\"/> to <world> in the world file");
  EXPECT_EQ(Error(xml, Sets({"log.rate=50"})).find("'vehicle' or 'vehicle'"), std::string::npos);
  const std::string e = Error(xml, Sets({"vehicel[a].pose.xyz=0 0 1"}));
  EXPECT_CONTAINS(e, "--set vehicel[a].pose.xyz: no <vehicel> in <world> (did you mean 'vehicle'?)");
  const std::string f = Error(xml, Sets({"zzzzzz.rate=1"}));
  EXPECT_CONTAINS(f, "(expected one of 'physics' or 'vehicle')");
}

// model="NAME" (no folder, no extension) or model://NAME is looked up on
// $FATHOM_MODEL_PATH (then fathom's own models): NAME/NAME.urdf,
// NAME/model.urdf or NAME.urdf; an unknown name says where it looked.
TEST_F(WorldLoader, ModelByNameOnTheModelPath) {
  fs::create_directories(dir_ + "/lib/sub");
  std::ofstream(dir_ + "/lib/sub/model.urdf") << "<robot name=\"sub\"/>\n";
  setenv("FATHOM_MODEL_PATH", (dir_ + "/nothing:" + dir_ + "/models:" + dir_ + "/lib").c_str(), 1);
  const auto world = [](const std::string& model) {
    return "<world name=\"w\">\n<vehicle name=\"v\" model=\"" + model + "\"/>\n</world>\n";
  };
  EXPECT_EQ(Load(world("rov")).vehicles.at(0).model, dir_ + "/models/rov.urdf");
  EXPECT_EQ(Load(world("model://sub")).vehicles.at(0).model, dir_ + "/lib/sub/model.urdf");
  const std::string e = Error(world("bluerov3"));
  EXPECT_CONTAINS(e, At(2) + "<vehicle model>: no model named 'bluerov3' on the model path");
  EXPECT_CONTAINS(e, "\n  " + dir_ + "/models\n  " + dir_ + "/lib");
  EXPECT_CONTAINS(e, "../models/bluerov3/bluerov3.urdf");
  unsetenv("FATHOM_MODEL_PATH");
}

TEST_F(WorldLoader, SetAttribute) {
  const WorldSpec w = Load(kTwoVehicles, Sets({"physics.duration=60", "world.seed=7", "physics.gravity=0"}));
  EXPECT_EQ(w.duration, 60.0);
  EXPECT_EQ(w.seed, 7u);
  EXPECT_EQ(w.gravity, 0.0);  // an attribute the file did not have
  // Without the "world." prefix, and later overrides win.
  const WorldSpec w2 = Load(kTwoVehicles, Sets({"seed=9", "name=renamed", "physics.step=0.002", "physics.step=0.005"}));
  EXPECT_EQ(w2.seed, 9u);
  EXPECT_EQ(w2.name, "renamed");
  EXPECT_EQ(w2.step, 0.005);
}

TEST_F(WorldLoader, SetSelectorByName) {
  const WorldSpec w = Load(kTwoVehicles, Sets({"vehicle[b].pose.xyz=0 0 5", "vehicle[a].pose.rpy=0 0 1"}));
  EXPECT_EQ(w.vehicles[1].xyz, (std::array<double, 3>{0, 0, 5}));
  EXPECT_EQ(w.vehicles[0].xyz, (std::array<double, 3>{0, 0, 1}));
  EXPECT_EQ(w.vehicles[0].rpy, (std::array<double, 3>{0, 0, 1}));
  // Plugins are selected by name= ...
  const WorldSpec w2 = Load(kTwoVehicles, Sets({"vehicle[a].plugin[alloc].gain=3"}));
  const ParamEntry* gain = FindParam(w2.vehicles[0].plugins[1], "gain");
  ASSERT_NE(gain, nullptr);
  EXPECT_EQ(gain->value, "3");
}

TEST_F(WorldLoader, SetSelectorByIndex) {
  const WorldSpec w = Load(kTwoVehicles, Sets({"vehicle[1].velocity.uvw=1 0 0", "vehicle[0].plugin[1].gain=4"}));
  EXPECT_EQ(w.vehicles[1].uvw, (std::array<double, 3>{1, 0, 0}));
  EXPECT_EQ(w.vehicles[0].uvw, (std::array<double, 3>{0, 0, 0}));
  ASSERT_NE(FindParam(w.vehicles[0].plugins[1], "gain"), nullptr);
  EXPECT_EQ(FindParam(w.vehicles[0].plugins[1], "gain")->value, "4");
}

TEST_F(WorldLoader, SetSelectorByFile) {
  // ... or, when they have no name=, by file=; then an index among same-named
  // children picks the second <constant>.
  const WorldSpec w =
      Load(kTwoVehicles, Sets({"vehicle[a].plugin[scripted_wrench].constant[1].wrench=0 0 0 0 0 1"}));
  const PluginSpec& sw = w.vehicles[0].plugins[0];
  ASSERT_NE(FindParam(sw, "constant.wrench", 0), nullptr);
  ASSERT_NE(FindParam(sw, "constant.wrench", 1), nullptr);
  EXPECT_EQ(FindParam(sw, "constant.wrench", 0)->value, "1 0 0 0 0 0");
  EXPECT_EQ(FindParam(sw, "constant.wrench", 1)->value, "0 0 0 0 0 1");
  EXPECT_EQ(FindParam(sw, "constant.wrench", 1)->line, 7);  // the element's line is kept
  // A plugin that has a name= is not selected by its file.
  const std::string msg = Error(kTwoVehicles, Sets({"vehicle[a].plugin[qp_allocation].gain=1"}));
  EXPECT_CONTAINS(msg, "--set vehicle[a].plugin[qp_allocation].gain: no <plugin> named 'qp_allocation'");
}

TEST_F(WorldLoader, SetElementText) {
  const WorldSpec w = Load(kTwoVehicles, Sets({"vehicle[a].plugin[alloc].Q=2 3 4"}));
  const PluginSpec& alloc = w.vehicles[0].plugins[1];
  ASSERT_EQ(alloc.params.size(), 1u);
  EXPECT_EQ(alloc.params[0].key, "Q");
  EXPECT_EQ(alloc.params[0].value, "2 3 4");
  EXPECT_EQ(alloc.params[0].line, 9);
}

TEST_F(WorldLoader, SetValuesAreValidatedLikeTheFile) {
  // The error points at the element the value went into.
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics.step=-1"})),
                  At(2) + "<physics step>: expected a value > 0 and <= 0.1, got -1");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics.stepp=0.01"})),
                  At(2) + "<physics>: unknown attribute 'stepp' (did you mean 'step'?)");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[b].pose.xyz=1 2"})),
                  At(12) + "<pose xyz>: expected 3 numbers separated by spaces, got '1 2'");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics.duration="})),
                  At(2) + "<physics duration>: expected a number, got ''");
}

TEST_F(WorldLoader, SetNoSuchElementWithDidYouMean) {
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"phyics.duration=1"})),
                  "--set phyics.duration: no <phyics> in <world> (did you mean 'physics'?)");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[b].pse.xyz=0 0 0"})),
                  "--set vehicle[b].pse.xyz: no <pse> in <vehicle> (did you mean 'pose'?)");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[rvo].pose.xyz=0 0 0"})),
                  "--set vehicle[rvo].pose.xyz: no <vehicle> named 'rvo'");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[aa].pose.xyz=0 0 0"})),
                  "--set vehicle[aa].pose.xyz: no <vehicle> named 'aa' (did you mean 'a'?)");
  // --set changes what is there; it does not create elements.
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"log.rate=10"})), "--set log.rate: the world has no <log> element");
}

TEST_F(WorldLoader, SetAmbiguousElement) {
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle.pose.xyz=0 0 0"})),
                  "--set vehicle.pose.xyz: 2 <vehicle> elements in <world>: select one, e.g. vehicle[0] or vehicle[a]");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[a].plugin[scripted_wrench].constant.wrench=0 0 0 0 0 0"})),
                  "2 <constant> elements in <plugin>: select one, e.g. constant[0] or constant[1]");
}

TEST_F(WorldLoader, SetIndexOutOfRange) {
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[2].pose.xyz=0 0 0"})),
                  "--set vehicle[2].pose.xyz: index 2 out of range: 2 <vehicle> element(s)");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics[1].step=0.01"})),
                  "--set physics[1].step: index 1 out of range: 1 <physics> element(s)");
}

TEST_F(WorldLoader, SetHugeIndexIsAnInputError) {
  // An index too large for an integer is out of range like any other, not a
  // std::out_of_range escaping from std::stoul.
  EXPECT_THROW(Load(kTwoVehicles, Sets({"vehicle[99999999999999999999999].pose.xyz=0 0 0"})), InputError);
}

TEST_F(WorldLoader, SetMalformedPath) {
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[0.pose.xyz=0 0 0"})), "--set vehicle[0.pose.xyz: missing ']'");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics..duration=1"})), "--set physics..duration: empty path segment");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics.=1"})), "--set physics.: empty path segment");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"[0].x=1"})), "--set [0].x: empty path segment");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"vehicle[0]pose.xyz=0 0 0"})),
                  "--set vehicle[0]pose.xyz: expected '.' after ']'");
  EXPECT_CONTAINS(Error(kTwoVehicles, Sets({"physics.duration[0]=1"})),
                  "--set physics.duration[0]: the last segment must name an attribute");
}

TEST_F(WorldLoader, SetMissingEquals) {
  for (const std::string& arg : {std::string("physics.duration"), std::string("=5")}) {
    try {
      ParseSetOverride(arg);
      ADD_FAILURE() << "expected an InputError for '" << arg << "'";
    } catch (const InputError& e) {
      EXPECT_CONTAINS(e.what(), "--set " + arg + ": expected path=value, e.g. physics.duration=60");
    }
  }
  // The first '=' splits; the value may contain more.
  const SetOverride o = ParseSetOverride("vehicle.plugin.expr=a=b");
  EXPECT_EQ(o.path, "vehicle.plugin.expr");
  EXPECT_EQ(o.value, "a=b");
  EXPECT_EQ(ParseSetOverride("physics.duration=").value, "");
}

// --- <disturbance>.

TEST_F(WorldLoader, DisturbanceBecomesAWorldPlugin) {
  const WorldSpec w = Load(R"(<world name="w">
  <vehicle name="rov" model="../models/rov.urdf"/>
  <disturbance vehicle="rov" frame="body" from="20" to="40" wrench="0 0 0 0 0 1"/>
  <plugin file="current"/>
  <disturbance vehicle="rov" wrench="1 0 0 0 0 0">
    <gust period="5"/>
  </disturbance>
</world>)");
  // <plugin>s first, then the <disturbance>s in document order.
  ASSERT_EQ(w.plugins.size(), 3u);
  EXPECT_EQ(w.plugins[0].name, "current");
  const PluginSpec& d0 = w.plugins[1];
  EXPECT_EQ(d0.file, "disturbance");
  EXPECT_EQ(d0.name, "disturbance_0");
  EXPECT_EQ(d0.line, 3);
  EXPECT_EQ(d0.rate, 0.0);
  EXPECT_FALSE(d0.dofs_given);
  const std::vector<std::pair<std::string, std::string>> expected = {
      {"vehicle", "rov"}, {"frame", "body"}, {"from", "20"}, {"to", "40"}, {"wrench", "0 0 0 0 0 1"}};
  ASSERT_EQ(d0.params.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(d0.params[i].key, expected[i].first);
    EXPECT_EQ(d0.params[i].value, expected[i].second);
    EXPECT_EQ(d0.params[i].line, 3);
    EXPECT_EQ(d0.params[i].index, 0);
  }
  const PluginSpec& d1 = w.plugins[2];
  EXPECT_EQ(d1.name, "disturbance_1");
  EXPECT_EQ(d1.line, 5);
  ASSERT_EQ(d1.params.size(), 3u);
  EXPECT_EQ(d1.params[2].key, "gust.period");
  EXPECT_EQ(d1.params[2].value, "5");
  EXPECT_EQ(d1.params[2].line, 6);
  EXPECT_TRUE(w.vehicles[0].plugins.empty());
}

TEST_F(WorldLoader, DisturbanceRejectsPluginAttributes) {
  for (const std::string attr : {"file=\"x\"", "rate=\"10\"", "dofs=\"u\""})
    EXPECT_CONTAINS(Error("<world name=\"w\">\n\n  <disturbance " + attr + " wrench=\"0 0 0 0 0 1\"/>\n</world>"),
                    At(3) + "<disturbance>: 'file', 'rate' and 'dofs' belong to <plugin>, not here");
  EXPECT_CONTAINS(Error("<world name=\"w\">\n  <disturbance name=\"gust\"/>\n</world>"),
                  At(2) + "<disturbance>: unknown attribute 'name'");
}

TEST_F(WorldLoader, DisturbanceNamesDoNotCollideWithPlugins) {
  // A <plugin name="disturbance_0"> and the first <disturbance> must not end up
  // as two world plugins of one name (they would share a seed and metrics).
  const std::string xml = R"(<world name="w">
  <plugin file="disturbance" name="disturbance_0" wrench="1 0 0 0 0 0"/>
  <disturbance wrench="0 1 0 0 0 0"/>
</world>)";
  try {
    const WorldSpec w = Load(xml);
    ASSERT_EQ(w.plugins.size(), 2u);
    EXPECT_NE(w.plugins[0].name, w.plugins[1].name);
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "disturbance_0");
  }
}

// --- Plugin parameter flattening.

TEST_F(WorldLoader, PluginParameterFlattening) {
  const WorldSpec w = Load(R"(<world name="w">
  <vehicle name="rov" model="../models/rov.urdf">
    <plugin file="p" name="n" rate="10" dofs="u" gain="2" mode="fast">
      <noise u="0.1" yaw="0.2"/>
      <Q>1 2 3</Q>
      <thruster joint="j1"/>
      <thruster joint="j2">
        <pos xyz="1 2 3"/>
      </thruster>
      <path><lawnmower legs="4"/></path>
      <gain2 k="1">5</gain2>
    </plugin>
  </vehicle>
</world>)");
  const PluginSpec& p = w.vehicles[0].plugins[0];
  struct E {
    std::string key, value;
    int line, index;
  };
  const std::vector<E> expected = {
      {"gain", "2", 3, 0},             // attributes of <plugin> (file name rate dofs are the host's)
      {"mode", "fast", 3, 0},          //
      {"noise.u", "0.1", 4, 0},        // child attributes: "child.attr", the child's line
      {"noise.yaw", "0.2", 4, 0},      //
      {"Q", "1 2 3", 5, 0},            // child text: the child's name
      {"thruster.joint", "j1", 6, 0},  // repeated children: index 0, 1, ... among same-named siblings
      {"thruster.joint", "j2", 7, 1},  //
      {"thruster.pos.xyz", "1 2 3", 8, 1},      // nested: the path, the top-level child's index
      {"path.lawnmower.legs", "4", 10, 0},      //
      {"gain2.k", "1", 11, 0},                  // attributes before text
      {"gain2", "5", 11, 0}};
  ASSERT_EQ(p.params.size(), expected.size());
  for (size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(p.params[i].key, expected[i].key) << i;
    EXPECT_EQ(p.params[i].value, expected[i].value) << i;
    EXPECT_EQ(p.params[i].line, expected[i].line) << i;
    EXPECT_EQ(p.params[i].index, expected[i].index) << i;
  }
  EXPECT_EQ(p.line, 3);
}

TEST_F(WorldLoader, NestedRepeatedChildrenShareTheTopLevelIndex) {
  // Only top-level children are numbered: two <wp> inside one <path> both get
  // the <path>'s index, and only their order (and line) tells them apart.
  const WorldSpec w = Load(R"(<world name="w">
  <plugin file="p">
    <path>
      <wp x="1"/>
      <wp x="2"/>
    </path>
  </plugin>
</world>)");
  const PluginSpec& p = w.plugins[0];
  ASSERT_EQ(p.params.size(), 2u);
  EXPECT_EQ(p.params[0].key, "path.wp.x");
  EXPECT_EQ(p.params[1].key, "path.wp.x");
  EXPECT_EQ(p.params[0].index, 0);
  EXPECT_EQ(p.params[1].index, 0);
  EXPECT_EQ(p.params[0].line, 4);
  EXPECT_EQ(p.params[1].line, 5);
}

// --- Input that must not be silently ignored.

TEST_F(WorldLoader, TextInsideAPluginIsNotIgnored) {
  // <plugin> text has no key to go to: it must be an error, not dropped.
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <plugin file="p">gain=2</plugin>
</world>)"),
                  At(2));
}

TEST_F(WorldLoader, ChildNamedLikeAHostAttributeIsNotDropped) {
  // <rate>5</rate> flattens to the key "rate"; it must reach the plugin (or be
  // refused), not vanish with the host's own attributes.
  const std::string xml = R"(<world name="w">
  <plugin file="p"><rate>5</rate><name>x</name></plugin>
</world>)";
  try {
    const WorldSpec w = Load(xml);
    EXPECT_NE(FindParam(w.plugins[0], "rate"), nullptr) << "<rate>5</rate> was silently dropped";
    EXPECT_NE(FindParam(w.plugins[0], "name"), nullptr) << "<name>x</name> was silently dropped";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), At(2));
  }
}

TEST_F(WorldLoader, SecondRootElementIsAnError) {
  // Everything after the first <world> would be ignored.
  EXPECT_CONTAINS(Error(R"(<world name="a"/>
<world name="b"><physics duration="5"/></world>)"),
                  At(2));
}

TEST_F(WorldLoader, DefaultLogRateMustDivideAnExplicitStep) {
  // With step 0.03 s, the default 20 Hz log is 1.67 steps: refused for
  // <log rate="20">, so it must not pass silently when <log> is left out
  // (the run would log every 2 steps, at 16.7 Hz).
  EXPECT_CONTAINS(Error(R"(<world name="w">
  <log rate="20"/>
  <physics step="0.03"/>
</world>)"),
                  At(2) + "<log rate>: 20 Hz must divide the physics rate");
  const std::string xml = R"(<world name="w">
  <physics step="0.03"/>
</world>)";
  try {
    const WorldSpec w = Load(xml);
    const double steps = 1.0 / (w.log_rate * w.step);
    EXPECT_NEAR(steps, std::round(steps), 1e-9) << "log rate " << w.log_rate << " Hz with step " << w.step << " s";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), world_);
  }
}

}  // namespace
}  // namespace fathom
