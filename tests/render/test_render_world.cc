// Tests of rendering a running world: the <render> element of the world file
// (validated like every other element), the cameras a run resolves to,
// frames at duration x fps and their times, trail and signals read from the
// bus, and determinism: the same world and seed give the same trajectory with
// and without rendering.
#include <fathom/signals.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "render/mission_renderer.h"
#include "render/png_io.h"
#include "sim/error.h"
#include "sim/world_loader.h"
#include "support/world_fixture.h"

namespace fathom::render {
namespace {

namespace fs = std::filesystem;

std::string World(const std::string& render, const std::string& physics = "<physics step=\"0.001\" duration=\"1\"/>") {
  return R"(<world name="w" seed="3">
  )" + physics + R"(
  <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
    <pose xyz="0 0 2" rpy="0 0 0"/>
    <plugin file="scripted_wrench"><constant wrench="20 0 0 0 0 1"/></plugin>
    <plugin file="hydrodynamics"/>
    <plugin file="restoring"/>
  </vehicle>
  <vehicle name="auv" model="@MODELS@/medusa/medusa.urdf"><pose xyz="3 1 4"/></vehicle>
)" + render + R"(
</world>
)";
}

WorldSpec Load(const std::string& xml) { return LoadWorldFile(testing::WriteWorld(xml)); }

std::string ErrorOf(const std::string& xml) {
  try {
    Load(xml);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

#define EXPECT_CONTAINS(haystack, needle)                                                 \
  do {                                                                                    \
    const std::string h_ = (haystack), n_ = (needle);                                     \
    EXPECT_NE(h_.find(n_), std::string::npos) << "'" << h_ << "' lacks '" << n_ << "'"; \
  } while (0)

// --- The <render> element.

TEST(RenderWorld, ParsesSeabedVisibilityAndCameras) {
  const WorldSpec w = Load(World(R"(<render seabed="15" visibility="12">
    <camera name="plan" type="top"/>
    <camera name="side" type="fixed" xyz="-6 0 1.5" look_at="0 0 2" fov="45"/>
    <camera name="follow" type="chase" vehicle="auv" distance="3"/>
  </render>)"));
  EXPECT_EQ(w.render.seabed, 15.0);
  EXPECT_EQ(w.render.visibility, 12.0);
  ASSERT_EQ(w.render.cameras.size(), 3u);
  EXPECT_EQ(w.render.cameras[1].type, "fixed");
  EXPECT_EQ(w.render.cameras[1].xyz[0], -6.0);
  EXPECT_EQ(w.render.cameras[1].look_at[2], 2.0);
  EXPECT_EQ(w.render.cameras[1].fov, 45.0);
  EXPECT_EQ(w.render.cameras[2].vehicle, "auv");
  EXPECT_EQ(w.render.cameras[2].distance, 3.0);
  EXPECT_EQ(SeabedDepth(w), 15.0);

  const std::vector<CameraSettings> all = ResolveCameras(w, "");
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].type, CameraType::kTop);
  EXPECT_EQ(all[2].vehicle, 1);
  EXPECT_NEAR(all[1].fov, 45.0 * 3.14159265358979323846 / 180.0, 1e-12);
  const std::vector<CameraSettings> one = ResolveCameras(w, "side");
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "side");
  EXPECT_EQ(ResolveCameras(w, "fixed")[0].name, "side");  // a type picks the world's camera of that type
  EXPECT_EQ(ResolveCameras(w, "orbit")[0].type, CameraType::kOrbit);
  EXPECT_CONTAINS([&] {
    try {
      ResolveCameras(w, "sid");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }(), "did you mean 'side'");
}

TEST(RenderWorld, DefaultsWithoutARenderElement) {
  const WorldSpec w = Load(World(""));
  EXPECT_EQ(w.render.line, 0);
  EXPECT_EQ(SeabedDepth(w), 10.0);  // 10 m, or 5 m below the deepest start (4 m here)
  const std::vector<CameraSettings> c = ResolveCameras(w, "");
  ASSERT_EQ(c.size(), 1u);
  EXPECT_EQ(c[0].type, CameraType::kChase);
  EXPECT_THROW(ResolveCameras(w, "fixed"), InputError);  // no fixed camera to take the pose from
  WorldSpec deep = w;
  deep.vehicles[1].xyz[2] = 30;
  EXPECT_EQ(SeabedDepth(deep), 35.0);
}

TEST(RenderWorld, RenderElementIsValidatedWithLinesAndSuggestions) {
  EXPECT_CONTAINS(ErrorOf(World("<render seabd=\"10\"/>")), "unknown attribute 'seabd' (did you mean 'seabed'?)");
  EXPECT_CONTAINS(ErrorOf(World("<render seabed=\"-3\"/>")), "<render seabed>: expected a value > 0");
  EXPECT_CONTAINS(ErrorOf(World("<render><camra name=\"a\" type=\"top\"/></render>")),
                  "unknown element <camra> in <render> (did you mean 'camera'?)");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera name=\"a\" type=\"chace\"/></render>")),
                  "unknown camera type 'chace' (did you mean 'chase'?)");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera type=\"top\"/></render>")), "missing required attribute 'name'");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera name=\"a\" type=\"fixed\" xyz=\"1 2 3\"/></render>")),
                  "needs xyz=");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera name=\"a\" type=\"chase\" xyz=\"1 2 3\"/></render>")),
                  "xyz and look_at are for type=\"fixed\"");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera name=\"a\" type=\"top\" vehicle=\"rob\"/></render>")),
                  "no vehicle named 'rob' (did you mean 'rov'?)");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera name=\"a\" type=\"top\"/><camera name=\"a\" type=\"orbit\"/></render>")),
                  "a camera named 'a' exists already");
  EXPECT_CONTAINS(ErrorOf(World("<render><camera name=\"a\" type=\"orbit\" fov=\"200\"/></render>")),
                  "<camera fov>: expected a value > 0 and <= 170");
  EXPECT_CONTAINS(ErrorOf(World("<render/><render/>")), "<render> may appear only once");
  // The line of the offending element: <render> is line 10 of World(), the camera under it 11.
  EXPECT_CONTAINS(ErrorOf(World("<render>\n<camera name=\"a\" type=\"nope\"/></render>")), "world.world:11:");
  EXPECT_CONTAINS(ErrorOf(World("<render visibility=\"0\">\n</render>")), "world.world:10:");
}

TEST(RenderWorld, SetOverridesReachTheRenderElement) {
  const WorldSpec w = LoadWorldFile(testing::WriteWorld(World("<render seabed=\"10\"/>")), {{"render.seabed", "25"}});
  EXPECT_EQ(w.render.seabed, 25.0);
}

// --- Rendering a run.

struct Rendered {
  std::vector<std::vector<double>> states;  // every step, both vehicles
  std::vector<std::string> files;           // frames/ (all cameras), sorted
  RenderStats stats;
};

std::vector<std::vector<double>> RunOnly(const std::string& xml) {
  auto b = testing::BuildWorld(xml);
  std::vector<std::vector<double>> out;
  for (bool more = true; more;) {
    more = b.sim->Step();
    std::vector<double> row;
    for (int i = 0; i < b.sim->num_vehicles(); ++i) row.insert(row.end(), b.sim->state(i), b.sim->state(i) + 12);
    out.push_back(row);
  }
  return out;
}

Rendered RunAndRender(const std::string& xml, RenderOptions o) {
  auto b = testing::BuildWorld(xml);
  o.width = 160;
  o.height = 96;
  o.samples = 1;
  MissionRenderer r(b.sim->spec(), o);
  const std::string dir = testing::TempDir("render_run");
  r.Start(dir);
  Rendered out;
  for (bool more = true; more;) {
    more = b.sim->Step();
    r.AfterStep(*b.sim);
    std::vector<double> row;
    for (int i = 0; i < b.sim->num_vehicles(); ++i) row.insert(row.end(), b.sim->state(i), b.sim->state(i) + 12);
    out.states.push_back(row);
  }
  out.stats = r.Finish();
  for (const auto& e : fs::recursive_directory_iterator(dir + "/frames"))
    if (e.is_regular_file()) out.files.push_back(fs::relative(e.path(), dir).string());
  std::sort(out.files.begin(), out.files.end());
  return out;
}

TEST(RenderWorld, FrameCountIsDurationTimesFps) {
  RenderOptions o;
  o.fps = 12;
  const Rendered r = RunAndRender(World(""), o);  // 1 s
  ASSERT_EQ(r.files.size(), 12u);
  EXPECT_EQ(r.files.front(), "frames/frame_00000.png");
  EXPECT_EQ(r.files.back(), "frames/frame_00011.png");
  EXPECT_EQ(r.stats.frames, 12u);
  EXPECT_EQ(r.stats.drawn, 12u);

  o.fps = 7.5;  // 7.5 frames in 1 s: the 8th would be at t = 0.9333.. < 1, floor(7.5) = 7 counts whole frame periods
  EXPECT_EQ(RunAndRender(World(""), o).files.size(), 7u);

  o.fps = 10;
  o.from = 0.5;
  o.to = 0.8;
  EXPECT_EQ(RunAndRender(World(""), o).files.size(), 3u);
}

TEST(RenderWorld, SeveralCamerasWriteToTheirOwnFolders) {
  RenderOptions o;
  o.fps = 4;
  const Rendered r = RunAndRender(World(R"(<render><camera name="plan" type="top"/>
      <camera name="near" type="chase" vehicle="auv"/></render>)"), o);
  ASSERT_EQ(r.files.size(), 8u);
  EXPECT_EQ(r.files[0], "frames/near/frame_00000.png");
  EXPECT_EQ(r.files[4], "frames/plan/frame_00000.png");
  EXPECT_EQ(r.files[7], "frames/plan/frame_00003.png");
}

TEST(RenderWorld, RenderingDoesNotChangeTheSimulation) {
  RenderOptions o;
  o.fps = 30;
  o.cameras = ResolveCameras(Load(World("")), "top");
  const std::string xml = World("");
  const std::vector<std::vector<double>> plain = RunOnly(xml);
  const Rendered r = RunAndRender(xml, o);
  ASSERT_EQ(plain.size(), r.states.size());
  ASSERT_EQ(plain.size(), 1001u);
  for (size_t k = 0; k < plain.size(); ++k)
    for (size_t j = 0; j < plain[k].size(); ++j)
      ASSERT_EQ(plain[k][j], r.states[k][j]) << "step " << k << " element " << j;  // bit for bit
  // The vehicle did move: a test of identical standing still would prove nothing.
  EXPECT_GT(plain.back()[FATHOM_X], 0.1);
}

TEST(RenderWorld, MissingMeshFailsBeforeAnyFrameNamingTheFile) {
  const std::string dir = testing::TempDir("render_mesh");
  std::ofstream(dir + "/v.urdf") << R"(<robot name="v"><link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="hull.obj"/></geometry></visual></link></robot>)";
  // The simulation itself loads visuals too, so the world fails to build; the
  // renderer's own loading says the same when handed the spec directly.
  WorldSpec w = Load(World(""));
  w.vehicles[1].model = dir + "/v.urdf";
  try {
    MissionRenderer r(w, RenderOptions{});
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_CONTAINS(e.what(), "vehicle 'auv'");
    EXPECT_CONTAINS(e.what(), dir + "/hull.obj");
  }
}

TEST(RenderWorld, BadOptionsAreInputErrors) {
  const WorldSpec w = Load(World(""));
  RenderOptions o;
  o.from = 2.0;  // past the 1 s run
  EXPECT_THROW(MissionRenderer(w, o), InputError);
  o = RenderOptions{};
  o.width = 8;
  EXPECT_THROW(MissionRenderer(w, o), InputError);
}

}  // namespace
}  // namespace fathom::render
