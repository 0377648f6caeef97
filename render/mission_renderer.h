// `fathom render`'s engine: follows a running Simulation and writes the
// frames of one or more cameras at a fixed rate of simulated time.
//
// What it reads from each vehicle's bus (read-only; rendering never changes
// the simulation):
//   "state"      12        the pose drawn (NED/FRD)
//   "path_xy"    2k        mission path, k >= 2 points: x0 y0 x1 y1 ... (NED, m); drawn at the
//                          reference depth ("path_ref" z) or else the vehicle's depth
//   "path_ref"   3         current reference point on the path: x y z (NED, m)
//   "cte"        1         cross-track error (m), shown in the overlay when present
// The trail is the vehicle's own history, sampled every 0.1 s of simulated time.
//
// Frames: frame j shows the state at t_j = from + j / fps (the nearest
// physics step), j = 0 .. N-1, N = floor((to - from) * fps); written as
// <out>/frames/frame_00000.png ..., or <out>/frames/<camera>/frame_00000.png
// when several cameras render.
#ifndef FATHOM_RENDER_MISSION_RENDERER_H_
#define FATHOM_RENDER_MISSION_RENDERER_H_

#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/camera.h"
#include "render/png_io.h"
#include "sim/world_spec.h"

namespace fathom {
class Simulation;
}

namespace fathom::render {

class GlContext;
class Scene;
class TextOverlay;
class FrameWriter;

struct RenderOptions {
  double fps = 30.0;
  int width = 1280, height = 720;
  double from = 0.0;   // s
  double to = -1.0;    // s; < 0 = the world's duration
  std::vector<CameraSettings> cameras;  // ResolveCameras()
  int samples = 1;     // MSAA samples (4 looks better, costs ~60 % more per frame on llvmpipe)
  int encoder_threads = 1;
  size_t queue = 6;    // frames waiting for the encoder at most
  bool overlay = true;
  PngOptions png;
};

struct RenderStats {
  size_t frames = 0;          // written, all cameras
  size_t drawn = 0;           // drawn, all cameras (= frames unless a write failed)
  double draw_s = 0;          // building and drawing the scene (to glFinish)
  double readback_s = 0;      // MSAA resolve + glReadPixels
  double encode_s = 0;        // PNG encode + write, encoder threads (overlaps the rest)
  double blocked_s = 0;       // render thread waiting for room in the encoder queue
  double flush_s = 0;         // waiting for the encoder after the last frame
  double wall_s = 0;          // from the start of the first frame to the last one written, everything
                              // in between included (simulation steps too)
};

// The cameras of a run: `choice` is a --camera value ("" = the world's
// <render> cameras, or one chase camera if it has none): a camera name from
// the world file, or a type (chase, top, orbit; fixed = the world's first fixed
// camera). Throws InputError for an unknown choice or a vehicle name that does not exist.
std::vector<CameraSettings> ResolveCameras(const WorldSpec& spec, const std::string& choice);

// Seabed depth: <render seabed> if given, else 10 m or 5 m below the deepest
// starting vehicle, whichever is deeper.
double SeabedDepth(const WorldSpec& spec);

class MissionRenderer {
 public:
  // Loads the vehicles' visual geometry (InputError naming a missing or corrupt
  // mesh), creates the OSMesa context, the scene and the cameras.
  MissionRenderer(const WorldSpec& spec, const RenderOptions& options);
  ~MissionRenderer();

  // Creates the frame folders under `out_dir`. Call once, before the first step.
  // `on_create`, when given, is told each folder ("frames/", "frames/NAME/")
  // and frame file ("frames/frame_00000.png"), relative to `out_dir`, before
  // it is created: the run directory's manifest (app/run_directory.h).
  void Start(const std::string& out_dir, std::function<void(const std::string&)> on_create = {});
  // Call after each Simulation::Step(): samples the trail and draws the frames
  // whose time has come.
  void AfterStep(const Simulation& sim);
  // Waits for the encoder; rethrows a write failure.
  RenderStats Finish();

  size_t frames_per_camera() const { return frames_; }
  const std::vector<std::string>& frame_dirs() const { return dirs_; }
  const std::vector<CameraSettings>& cameras() const { return options_.cameras; }
  std::string gl_description() const;

 private:
  void RenderFrame(const Simulation& sim, size_t index, double t);

  WorldSpec spec_;
  RenderOptions options_;
  size_t frames_ = 0, next_frame_ = 0;
  uint64_t trail_period_ = 100;
  std::vector<std::string> dirs_;
  std::vector<std::string> rel_dirs_;  // dirs_ relative to out_dir, ending in '/'
  std::function<void(const std::string&)> on_create_;
  std::vector<double> radius_;
  std::vector<std::vector<Eigen::Vector3d>> trails_;
  std::unique_ptr<GlContext> context_;
  std::unique_ptr<TextOverlay> overlay_;
  std::unique_ptr<Scene> scene_;
  std::vector<CameraRig> rigs_;
  std::unique_ptr<FrameWriter> writer_;
  RenderStats stats_;
  std::chrono::steady_clock::time_point first_, last_;
};

}  // namespace fathom::render

#endif  // FATHOM_RENDER_MISSION_RENDERER_H_
