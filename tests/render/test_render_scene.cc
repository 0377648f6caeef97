// Tests of the OpenGL side of render/: the OSMesa context without a display,
// frames that are not blank and have the requested size, world points landing
// on the pixels the camera model says (vehicle, path, starboard side), URDF
// primitives and meshes (OBJ, STL, DAE, glTF) in their material colours, mesh
// errors that name the file, the overlay text, and the PNG writer.
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <gtest/gtest.h>
#include <stdlib.h>

#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <cmath>
#include <fstream>
#include <memory>
#include <string>

#include "render/camera.h"
#include "render/gl_context.h"
#include "render/png_io.h"
#include "render/pose.h"
#include "render/scene.h"
#include "render/text_overlay.h"
#include "render/vehicle_mesh.h"
#include "sim/error.h"
#include "sim/vehicle_model.h"
#include "support/world_fixture.h"

namespace fathom::render {
namespace {

constexpr int kW = 320, kH = 240;

// One RGBA frame, rows bottom-up as OpenGL gives them; At() takes top-left pixel coordinates.
struct Frame {
  int w = kW, h = kH;
  std::vector<uint8_t> rgba;
  const uint8_t* At(int x, int y) const { return &rgba[(static_cast<size_t>(h - 1 - y) * w + x) * 4]; }
};

// Red-dominant: the blue-green water never is (its red fades first), a red vehicle seen through it is.
bool Red(const uint8_t* p) { return p[0] > p[1] + 6 && p[0] > p[2] + 3; }

// Whether any pixel within `r` px of (x, y) passes `pred`.
template <class P>
bool Near(const Frame& f, const Eigen::Vector2d& px, int r, P pred) {
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx) {
      const int x = static_cast<int>(px.x()) + dx, y = static_cast<int>(px.y()) + dy;
      if (x >= 0 && y >= 0 && x < f.w && y < f.h && pred(f.At(x, y))) return true;
    }
  return false;
}
int CountRed(const Frame& f) {
  int n = 0;
  for (int y = 0; y < f.h; ++y)
    for (int x = 0; x < f.w; ++x) n += Red(f.At(x, y));
  return n;
}

Shape Box(const Eigen::Vector3d& size, const Eigen::Vector3d& at_flu, const Eigen::Vector4d& rgba) {
  Shape s;
  s.type = Shape::Type::kBox;
  s.box_size = size;
  s.pose.translation() = at_flu;
  s.rgba = rgba;
  return s;
}
const Eigen::Vector4d kRed(0.95, 0.05, 0.05, 1.0);

class RenderScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    unsetenv("DISPLAY");
    unsetenv("WAYLAND_DISPLAY");
    context_ = new GlContext();
  }
  static void TearDownTestSuite() {
    delete context_;
    context_ = nullptr;
  }
  // Draws and reads back; with FATHOM_TEST_FRAMES=DIR set, also writes DIR/<test name>.png to look at.
  static Frame Draw(Scene& scene, const Camera& cam, const FrameContent& content) {
    scene.Draw(cam, content);
    Frame f;
    f.w = scene.width();
    f.h = scene.height();
    f.rgba.resize(static_cast<size_t>(f.w) * f.h * 4);
    scene.ReadPixels(f.rgba.data());
    if (const char* dir = std::getenv("FATHOM_TEST_FRAMES")) {
      const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
      std::string name = std::string(info->test_suite_name()) + "_" + info->name();
      for (char& ch : name)
        if (ch == '/') ch = '_';
      WritePng(std::string(dir) + "/" + name + ".png", f.w, f.h, f.rgba.data(), true);
    }
    return f;
  }
  static Camera Chase(const Eigen::Vector3d& p, double yaw, double radius, double distance = 0.0) {
    CameraSettings s;
    s.distance = distance;
    CameraRig rig(s, 20.0);
    CameraTarget t;
    t.position = p;
    t.yaw = yaw;
    t.radius = radius;
    return rig.Update(t, 0.0, kW, kH);
  }
  static Camera Top(const std::vector<Eigen::Vector3d>& extent) {
    CameraSettings s;
    s.type = CameraType::kTop;
    CameraRig rig(s, 20.0);
    CameraTarget t;
    t.position = extent.front();
    t.radius = 0.3;
    t.extent_points = extent;
    return rig.Update(t, 0.0, kW, kH);
  }
  static SceneSettings Settings() {
    SceneSettings s;
    s.seabed = 12.0;
    s.samples = 1;
    return s;
  }
  static GlContext* context_;
};
GlContext* RenderScene::context_ = nullptr;

TEST_F(RenderScene, ContextIsACoreProfileOfAtLeast33WithoutADisplay) {
  ASSERT_EQ(std::getenv("DISPLAY"), nullptr);
  const std::string v = context_->version();
  EXPECT_NE(v.find("Core Profile"), std::string::npos) << v;
  int major = 0, minor = 0;
  ASSERT_EQ(std::sscanf(v.c_str(), "%d.%d", &major, &minor), 2) << v;
  EXPECT_GE(major * 10 + minor, 33) << v;
  EXPECT_FALSE(context_->renderer().empty());
}

TEST_F(RenderScene, FrameIsNotBlankAndHasTheRequestedSize) {
  VehicleModel m;
  m.visuals.push_back(Box(Eigen::Vector3d(0.6, 0.4, 0.3), Eigen::Vector3d::Zero(), kRed));
  Scene scene(Settings(), {BakeVehicle(m)}, kW, kH, nullptr);
  FrameContent c;
  const double state[12] = {0, 0, 3, 0, 0, 0.3, 0, 0, 0, 0, 0, 0};
  c.vehicles.push_back(BodyPose(state));
  const Frame f = Draw(scene, Chase(Eigen::Vector3d(0, 0, 3), 0.3, 0.4), c);
  // Not blank: many distinct colours and a real spread of brightness (water gradient, seabed, vehicle).
  std::set<uint32_t> colours;
  double sum = 0, sum2 = 0;
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x) {
      const uint8_t* p = f.At(x, y);
      colours.insert(p[0] | p[1] << 8 | p[2] << 16);
      const double l = 0.3 * p[0] + 0.59 * p[1] + 0.11 * p[2];
      sum += l;
      sum2 += l * l;
    }
  const double n = kW * kH, mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  EXPECT_GT(colours.size(), 100u);
  EXPECT_GT(sd, 5.0);
  EXPECT_GT(mean, 20.0);  // under water, not black
  // The PNG on disk has the size asked for.
  const std::string path = testing::TempDir("render_scene") + "/frame.png";
  WritePng(path, f.w, f.h, f.rgba.data(), true);
  int w = 0, h = 0;
  const std::vector<uint8_t> rgb = ReadPngRgb(path, &w, &h);
  EXPECT_EQ(w, kW);
  EXPECT_EQ(h, kH);
  EXPECT_EQ(rgb.size(), static_cast<size_t>(kW) * kH * 3);
}

TEST_F(RenderScene, VehicleOriginLandsOnThePixelTheChaseCameraProjects) {
  VehicleModel m;
  m.visuals.push_back(Box(Eigen::Vector3d(0.5, 0.5, 0.5), Eigen::Vector3d::Zero(), kRed));
  const TriangleMesh mesh = BakeVehicle(m);
  EXPECT_NEAR(mesh.radius, std::sqrt(3 * 0.25 * 0.25), 1e-6);
  Scene scene(Settings(), {mesh}, kW, kH, nullptr);
  const double state[12] = {4, -3, 2, 0.1, -0.05, 2.2, 0, 0, 0, 0, 0, 0};
  FrameContent c;
  c.vehicles.push_back(BodyPose(state));
  // Look at it from a camera that is not centred on it: a fixed one, off to the side.
  CameraSettings s;
  s.type = CameraType::kFixed;
  s.xyz = Eigen::Vector3d(0, 0, 1);
  s.look_at = Eigen::Vector3d(5, -1, 2.5);
  CameraRig rig(s, 20.0);
  const Camera cam = rig.Update(CameraTarget{}, 0.0, kW, kH);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.Project(Eigen::Vector3d(4, -3, 2), &px));
  ASSERT_GT(std::fabs(px.x() - kW / 2), 20.0) << "the point should be off-centre";
  const Frame f = Draw(scene, cam, c);
  EXPECT_TRUE(Red(f.At(static_cast<int>(px.x()), static_cast<int>(px.y()))))
      << "pixel " << px.transpose() << " is " << int(f.At(px.x(), px.y())[0]) << "," << int(f.At(px.x(), px.y())[1])
      << "," << int(f.At(px.x(), px.y())[2]);
  // ... and nowhere far from there: the red blob is around the projected origin.
  const Eigen::Vector2d far(kW - 1 - px.x(), kH - 1 - px.y());
  EXPECT_FALSE(Near(f, far, 3, Red));
  EXPECT_GT(CountRed(f), 50);
}

TEST_F(RenderScene, TopViewShowsStarboardEastAndThePathWhereItProjects) {
  // A red box on the starboard side (URDF FLU y = -1) of a vehicle heading
  // north: NED east of the origin, so right of it in the north-up plan view.
  VehicleModel m;
  m.visuals.push_back(Box(Eigen::Vector3d(0.8, 0.8, 0.3), Eigen::Vector3d(0, -1.5, 0), kRed));
  Scene scene(Settings(), {BakeVehicle(m)}, kW, kH, nullptr);
  const double state[12] = {2, 1, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  FrameContent c;
  c.vehicles.push_back(BodyPose(state));
  c.paths.push_back({Eigen::Vector3d(-8, -8, 3), Eigen::Vector3d(-8, 8, 3)});  // west-east line, south
  const Camera cam = Top({Eigen::Vector3d(2, 1, 3), Eigen::Vector3d(-10, -10, 3), Eigen::Vector3d(10, 10, 3)});
  const Frame f = Draw(scene, cam, c);
  Eigen::Vector2d box, origin, path;
  ASSERT_TRUE(cam.Project(Eigen::Vector3d(2, 2.5, 3), &box));
  ASSERT_TRUE(cam.Project(Eigen::Vector3d(2, 1, 3), &origin));
  EXPECT_GT(box.x(), origin.x() + 5);  // east is right
  EXPECT_TRUE(Red(f.At(box.x(), box.y())));
  EXPECT_FALSE(Red(f.At(origin.x() - (box.x() - origin.x()), origin.y())));  // port side has nothing
  ASSERT_TRUE(cam.Project(Eigen::Vector3d(-8, 3, 3), &path));
  const auto orange = [](const uint8_t* p) { return p[0] > 120 && p[0] > p[2] + 60 && p[1] > p[2] + 20; };
  EXPECT_TRUE(Near(f, path, 1, orange)) << "path colour missing at " << path.transpose();
  Eigen::Vector2d off;
  ASSERT_TRUE(cam.Project(Eigen::Vector3d(-4, 3, 3), &off));  // 4 m north of the path: water and sand only
  EXPECT_FALSE(Near(f, off, 2, orange));
}

TEST_F(RenderScene, ReferencePointIsDrawnWhereItProjects) {
  Scene scene(Settings(), {}, kW, kH, nullptr);
  FrameContent c;
  c.references.push_back(Eigen::Vector3d(3, -2, 4));
  const Camera cam = Top({Eigen::Vector3d(0, 0, 4), Eigen::Vector3d(-6, -6, 4), Eigen::Vector3d(6, 6, 4)});
  const Frame f = Draw(scene, cam, c);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.Project(c.references[0], &px));
  const uint8_t* p = f.At(px.x(), px.y());
  EXPECT_TRUE(p[0] > 150 && p[1] > 150 && p[2] < 100) << int(p[0]) << "," << int(p[1]) << "," << int(p[2]);
}

TEST_F(RenderScene, BakingTurnsUrdfFluIntoBodyFrd) {
  VehicleModel m;
  m.visuals.push_back(Box(Eigen::Vector3d(0.2, 0.2, 0.2), Eigen::Vector3d(1, 2, 3), kRed));  // FLU
  const TriangleMesh mesh = BakeVehicle(m);
  ASSERT_EQ(mesh.opaque.size(), 36u);  // 6 faces x 2 triangles
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const MeshVertex& v : mesh.opaque) mean += Eigen::Vector3d(v.pos[0], v.pos[1], v.pos[2]);
  mean /= 36.0;
  EXPECT_LE((mean - Eigen::Vector3d(1, -2, -3)).norm(), 1e-6) << mean.transpose();  // FRD
  EXPECT_EQ(mesh.opaque[0].rgba[0], 242);
  // Alpha < 1 goes to the blended list.
  m.visuals[0].rgba[3] = 0.4;
  const TriangleMesh clear = BakeVehicle(m);
  EXPECT_TRUE(clear.opaque.empty());
  EXPECT_EQ(clear.transparent.size(), 36u);
}

TEST_F(RenderScene, UnusableMeshTrianglesNameTheFile) {
  VehicleModel m;
  Shape s;
  s.type = Shape::Type::kMesh;
  s.mesh_path = "/models/hull.stl";
  s.vertices = {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 0, 0), Eigen::Vector3d(0, 1, 0)};
  s.indices = {0, 1, 7};
  m.visuals.push_back(s);
  try {
    BakeVehicle(m);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/models/hull.stl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("vertex 7 of 3"), std::string::npos) << e.what();
  }
}

// --- Meshes through assimp, as a URDF references them.

const char kCubeObj[] = R"(o cube
v -0.3 -0.3 -0.3
v 0.3 -0.3 -0.3
v 0.3 0.3 -0.3
v -0.3 0.3 -0.3
v -0.3 -0.3 0.3
v 0.3 -0.3 0.3
v 0.3 0.3 0.3
v -0.3 0.3 0.3
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
)";

std::string Urdf(const std::string& geometry) {
  return R"(<?xml version="1.0"?>
<robot name="meshy">
  <material name="red"><color rgba="0.95 0.05 0.05 1"/></material>
  <link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry>)" +
         geometry + R"(</geometry><material name="red"/></visual>
  </link>
</robot>
)";
}

std::string WriteFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// Writes the OBJ cube, converted by assimp's exporter to `format` (an assimp
// format id: "stl", "collada", "gltf2", ...), as <dir>/cube.<ext>.
std::string CubeAs(const std::string& dir, const std::string& format, const std::string& ext) {
  const std::string obj = WriteFile(dir + "/cube_src.obj", kCubeObj);
  if (format == "obj") return obj;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(obj, aiProcess_Triangulate);
  if (!scene) return "";
  Assimp::Exporter exporter;
  const std::string out = dir + "/cube." + ext;
  if (exporter.Export(scene, format, out) != AI_SUCCESS) return "";
  return out;
}

class MeshFormats : public RenderScene, public ::testing::WithParamInterface<std::pair<std::string, std::string>> {};

TEST_P(MeshFormats, MeshIsDrawnInItsMaterialColour) {
  const std::string dir = testing::TempDir("render_mesh");
  const std::string mesh = CubeAs(dir, GetParam().first, GetParam().second);
  ASSERT_FALSE(mesh.empty()) << "assimp could not write " << GetParam().first;
  const std::string urdf = WriteFile(dir + "/meshy.urdf", Urdf("<mesh filename=\"" + mesh + "\"/>"));
  const VehicleModel model = LoadVehicleModel(urdf);
  ASSERT_EQ(model.visuals.size(), 1u);
  const TriangleMesh baked = BakeVehicle(model);
  EXPECT_EQ(baked.opaque.size(), 36u);
  EXPECT_NEAR(baked.radius, std::sqrt(3 * 0.09), 1e-5);
  Scene scene(Settings(), {baked}, kW, kH, nullptr);
  const double state[12] = {0, 0, 2, 0, 0, 0.4, 0, 0, 0, 0, 0, 0};
  FrameContent c;
  c.vehicles.push_back(BodyPose(state));
  const Camera cam = Chase(Eigen::Vector3d(0, 0, 2), 0.4, baked.radius);
  const Frame f = Draw(scene, cam, c);
  Eigen::Vector2d px;
  ASSERT_TRUE(cam.Project(Eigen::Vector3d(0, 0, 2), &px));
  EXPECT_TRUE(Red(f.At(px.x(), px.y())));
  EXPECT_GT(CountRed(f), 500);
}

INSTANTIATE_TEST_SUITE_P(Assimp, MeshFormats,
                         ::testing::Values(std::make_pair("obj", "obj"), std::make_pair("stl", "stl"),
                                           std::make_pair("stlb", "stl"), std::make_pair("collada", "dae"),
                                           std::make_pair("gltf2", "gltf"), std::make_pair("glb2", "glb")),
                         [](const auto& info) { return info.param.first; });

TEST_F(RenderScene, MissingMeshIsAnErrorNamingTheFile) {
  const std::string dir = testing::TempDir("render_mesh");
  const std::string urdf = WriteFile(dir + "/m.urdf", Urdf("<mesh filename=\"hull_missing.stl\"/>"));
  try {
    LoadVehicleModel(urdf);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir + "/hull_missing.stl"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("cannot read the mesh file: No such file or directory"), std::string::npos) << e.what();
  }
}

TEST_F(RenderScene, CorruptMeshIsAnErrorNamingTheFile) {
  const std::string dir = testing::TempDir("render_mesh");
  WriteFile(dir + "/hull.stl", std::string("solid x\n facet normal 0 0 1\n  outer loop\n   vertex 1 2\n") +
                                   std::string(200, '\x07'));
  WriteFile(dir + "/hull.dae", "<COLLADA><library_geometries><geometry>");  // truncated XML
  for (const std::string name : {"hull.stl", "hull.dae"}) {
    const std::string urdf = WriteFile(dir + "/m.urdf", Urdf("<mesh filename=\"" + name + "\"/>"));
    try {
      LoadVehicleModel(urdf);
      FAIL() << "expected an InputError for " << name;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(dir + "/" + name), std::string::npos) << e.what();
    }
  }
}

TEST_F(RenderScene, OverlayDrawsTextInThePanel) {
  const std::string font = DefaultFontPath();
  if (font.empty()) GTEST_SKIP() << "no DejaVu font installed (fonts-dejavu-core)";
  TextOverlay overlay(font, 16.0f);
  EXPECT_GT(overlay.TextWidth("t 12.00 s"), overlay.TextWidth("t 1 s"));
  EXPECT_GT(overlay.line_height(), 14.0f);
  const auto ink = [](const uint8_t* p) { return p[0] > 180 && p[1] > 180 && p[2] > 180; };
  const auto count_ink = [&](const Frame& f) {
    int n = 0;
    for (int y = 0; y < 40; ++y)
      for (int x = 0; x < 120; ++x) n += ink(f.At(x, y));
    return n;
  };
  FrameContent c;
  c.overlay = {"t 12.34 s"};
  Scene with(Settings(), {}, kW, kH, &overlay);
  const Camera cam = Chase(Eigen::Vector3d(0, 0, 3), 0.0, 0.4);
  const int lit = count_ink(Draw(with, cam, c));
  Scene without(Settings(), {}, kW, kH, nullptr);
  EXPECT_EQ(count_ink(Draw(without, cam, c)), 0);
  EXPECT_GT(lit, 20);  // glyph strokes
  EXPECT_THROW(TextOverlay("/nonexistent/font.ttf", 16.0f), InputError);
}

TEST_F(RenderScene, MultisamplingIsUsedWhenAsked) {
  SceneSettings s = Settings();
  s.samples = 4;
  Scene scene(s, {}, kW, kH, nullptr);
  EXPECT_EQ(scene.samples(), std::min(4, std::max(1, context_->max_samples())));
  const Frame f = Draw(scene, Chase(Eigen::Vector3d(0, 0, 3), 0.0, 0.4), FrameContent{});
  EXPECT_GT(f.At(kW / 2, kH / 2)[2], 20);
}

TEST(PngIo, RoundTripAndRowOrder) {
  const int w = 7, h = 5;
  std::vector<uint8_t> rgba(w * h * 4);
  for (int i = 0; i < w * h; ++i)
    for (int k = 0; k < 4; ++k) rgba[4 * i + k] = static_cast<uint8_t>(i * 7 + k * 50);
  const std::string dir = testing::TempDir("render_png");
  for (const bool bottom_up : {false, true}) {
    WritePng(dir + "/p.png", w, h, rgba.data(), bottom_up);
    int rw = 0, rh = 0;
    const std::vector<uint8_t> rgb = ReadPngRgb(dir + "/p.png", &rw, &rh);
    ASSERT_EQ(rw, w);
    ASSERT_EQ(rh, h);
    for (int y = 0; y < h; ++y)
      for (int x = 0; x < w; ++x) {
        const int src = (bottom_up ? h - 1 - y : y) * w + x;
        for (int k = 0; k < 3; ++k) ASSERT_EQ(rgb[(y * w + x) * 3 + k], rgba[src * 4 + k]) << x << "," << y;
      }
  }
  EXPECT_THROW(WritePng("/nonexistent-dir/p.png", w, h, rgba.data(), false), std::runtime_error);
  EXPECT_THROW(ReadPngRgb(dir + "/missing.png", nullptr, nullptr), std::runtime_error);
}

}  // namespace
}  // namespace fathom::render
