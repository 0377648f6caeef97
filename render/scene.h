// The underwater scene drawn for one camera and one instant: water (fog,
// colour attenuation, light falling off with depth), the seabed, the surface
// seen from below, the vehicles' visual geometry, the mission path, each
// vehicle's trail and reference point, and the text overlay. Drawing only reads
// what it is handed (FrameContent): it never touches the simulation.
#ifndef FATHOM_RENDER_SCENE_H_
#define FATHOM_RENDER_SCENE_H_

#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/gl_program.h"
#include "render/text_overlay.h"
#include "render/vehicle_mesh.h"

namespace fathom::render {

struct SceneSettings {
  double seabed = 10.0;      // depth of the seabed, m (NED z)
  double visibility = 20.0;  // m: distance at which the water hides ~95 % of an object's contrast
  int samples = 4;           // multisample anti-aliasing (1 = off); clamped to what the driver offers
};

// Colours of what the scene draws besides the vehicles (sRGB, 0-1).
struct SceneColors {
  static Eigen::Vector4f Path() { return {1.0f, 0.62f, 0.12f, 0.95f}; }
  static Eigen::Vector4f Trail() { return {0.35f, 1.0f, 0.92f, 0.9f}; }
  static Eigen::Vector4f Reference() { return {1.0f, 0.95f, 0.2f, 1.0f}; }
};

struct FrameContent {
  double t = 0.0;                                      // s: animates ripples and caustics
  std::vector<Eigen::Isometry3d> vehicles;             // body FRD -> NED, one per mesh
  std::vector<std::vector<Eigen::Vector3d>> paths;     // mission path polylines, NED
  std::vector<std::vector<Eigen::Vector3d>> trails;    // where each vehicle has been, oldest first, NED
  std::vector<Eigen::Vector3d> references;             // current reference points on the paths, NED
  std::vector<std::string> overlay;                    // text lines, top-left
};

class Scene {
 public:
  // Needs a current GlContext. `overlay` may be null (no text).
  Scene(const SceneSettings& settings, std::vector<TriangleMesh> vehicles, int width, int height,
        TextOverlay* overlay);
  ~Scene();
  Scene(const Scene&) = delete;
  Scene& operator=(const Scene&) = delete;

  void Draw(const Camera& camera, const FrameContent& frame);
  // The last frame drawn: width x height RGBA, rows bottom-up (OpenGL order).
  void ReadPixels(uint8_t* rgba);
  int width() const { return width_; }
  int height() const { return height_; }
  int samples() const { return samples_; }
  const TriangleMesh& vehicle_mesh(int i) const { return meshes_[i]; }

 private:
  struct Framebuffer;
  void DrawVehicles(const Camera& camera, const FrameContent& frame, bool transparent);
  void DrawLines(const Camera& camera, const FrameContent& frame);
  void SetWater(GlProgram& p, const Camera& camera, double t);

  SceneSettings settings_;
  int width_, height_, samples_ = 1;
  TextOverlay* overlay_;
  std::vector<TriangleMesh> meshes_;
  std::unique_ptr<Framebuffer> fb_;
  GlProgram mesh_prog_, seabed_prog_, surface_prog_, surface_above_prog_, background_prog_, line_prog_;
  std::vector<std::unique_ptr<GlVertexArray>> opaque_, transparent_;
  GlVertexArray plane_, background_, lines_, marker_;
  GLuint sand_ = 0;
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_SCENE_H_
