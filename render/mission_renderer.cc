#include "render/mission_renderer.h"

#include <fathom/signals.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "render/frame_writer.h"
#include "render/gl.h"
#include "render/gl_context.h"
#include "render/pose.h"
#include "render/scene.h"
#include "render/text_overlay.h"
#include "render/vehicle_mesh.h"
#include "sim/error.h"
#include "sim/simulation.h"
#include <fathom/text.h>
#include "sim/vehicle_model.h"

namespace fathom::render {

namespace {
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr double kPi = 3.14159265358979323846;
constexpr size_t kMaxTrail = 20000;  // points per vehicle; older ones are thinned beyond that

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

CameraSettings FromSpec(const WorldSpec& spec, const RenderCameraSpec& c) {
  CameraSettings s;
  s.name = c.name;
  ParseCameraType(c.type, &s.type);
  for (size_t i = 0; i < spec.vehicles.size(); ++i)
    if (spec.vehicles[i].name == c.vehicle) s.vehicle = static_cast<int>(i);
  s.xyz = Eigen::Vector3d(c.xyz[0], c.xyz[1], c.xyz[2]);
  s.look_at = Eigen::Vector3d(c.look_at[0], c.look_at[1], c.look_at[2]);
  s.fov = c.fov * kPi / 180.0;
  s.distance = c.distance;
  return s;
}

std::string Fixed(double v, int decimals) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}
}  // namespace

std::vector<CameraSettings> ResolveCameras(const WorldSpec& spec, const std::string& choice) {
  std::vector<CameraSettings> out;
  if (choice.empty()) {
    for (const RenderCameraSpec& c : spec.render.cameras) out.push_back(FromSpec(spec, c));
    if (out.empty()) out.push_back(CameraSettings{});
    return out;
  }
  for (const RenderCameraSpec& c : spec.render.cameras)
    if (c.name == choice) return {FromSpec(spec, c)};
  CameraType type;
  if (ParseCameraType(choice, &type)) {
    for (const RenderCameraSpec& c : spec.render.cameras)
      if (c.type == choice) return {FromSpec(spec, c)};
    if (type == CameraType::kFixed)
      throw InputError("--camera fixed: the world has no fixed camera; add one to the world file, e.g. "
                       "<render><camera name=\"cam1\" type=\"fixed\" xyz=\"-5 0 1\" look_at=\"0 0 2\"/></render>");
    CameraSettings s;
    s.name = choice;
    s.type = type;
    return {s};
  }
  std::vector<std::string> words = {"chase", "top", "orbit", "fixed"};
  for (const RenderCameraSpec& c : spec.render.cameras) words.push_back(c.name);
  throw InputError("--camera: unknown camera '" + choice + "'" + DidYouMean(choice, words));
}

double SeabedDepth(const WorldSpec& spec) {
  if (spec.render.seabed >= 0) return spec.render.seabed;
  double deepest = 0;
  for (const VehicleSpec& v : spec.vehicles) deepest = std::max(deepest, v.xyz[2]);
  return std::max(10.0, deepest + 5.0);
}

MissionRenderer::MissionRenderer(const WorldSpec& spec, const RenderOptions& options)
    : spec_(spec), options_(options) {
  if (options_.cameras.empty()) options_.cameras = ResolveCameras(spec, "");
  if (!(options_.fps > 0)) throw InputError("the frame rate must be positive");
  if (options_.width < 16 || options_.height < 16 || options_.width > 8192 || options_.height > 8192)
    throw InputError("the frame size must be between 16x16 and 8192x8192 px");
  const double to = options_.to < 0 ? spec.duration : options_.to;
  if (options_.from < 0 || options_.from >= to || to > spec.duration + 1e-9)
    throw InputError("the rendered interval [" + Fixed(options_.from, 3) + ", " + Fixed(to, 3) +
                     "] s must lie within the run [0, " + Fixed(spec.duration, 3) + "] s and not be empty");
  frames_ = static_cast<size_t>(std::floor((to - options_.from) * options_.fps + 1e-9));
  if (frames_ == 0) frames_ = 1;
  trail_period_ = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(0.1 / spec.step)));

  std::vector<TriangleMesh> meshes;
  for (const VehicleSpec& v : spec.vehicles) {
    VehicleModel model;
    try {
      model = LoadVehicleModel(v.model);
      meshes.push_back(BakeVehicle(model));
    } catch (const InputError& e) {
      throw InputError(spec.path, v.line, "vehicle '" + v.name + "': " + e.what());
    }
    radius_.push_back(meshes.back().radius);
  }
  trails_.resize(spec.vehicles.size());
  for (const CameraSettings& c : options_.cameras)
    if (!spec.vehicles.empty() && c.vehicle >= static_cast<int>(spec.vehicles.size()))
      throw InputError("camera '" + c.name + "' follows vehicle " + std::to_string(c.vehicle) +
                       " but the world has " + std::to_string(spec.vehicles.size()));

  context_ = std::make_unique<GlContext>();
  if (options_.overlay) {
    const std::string font = DefaultFontPath();
    if (font.empty())
      std::cerr << "fathom: warning: no overlay font found (install fonts-dejavu-core or set FATHOM_FONT): "
                   "frames have no text\n";
    else
      overlay_ = std::make_unique<TextOverlay>(font, std::max(11.0f, 20.0f * options_.height / 720.0f));
  }
  SceneSettings ss;
  ss.seabed = SeabedDepth(spec);
  ss.visibility = spec.render.visibility;
  ss.samples = options_.samples;
  scene_ = std::make_unique<Scene>(ss, std::move(meshes), options_.width, options_.height, overlay_.get());
  for (const CameraSettings& c : options_.cameras) rigs_.emplace_back(c, ss.seabed);
  writer_ = std::make_unique<FrameWriter>(options_.encoder_threads, options_.queue, options_.png);
}

MissionRenderer::~MissionRenderer() = default;

std::string MissionRenderer::gl_description() const {
  return "OpenGL " + context_->version() + ", " + context_->renderer() + ", " + std::to_string(scene_->samples()) +
         "x MSAA";
}

void MissionRenderer::Start(const std::string& out_dir, std::function<void(const std::string&)> on_create) {
  dirs_.clear();
  rel_dirs_.clear();
  on_create_ = std::move(on_create);
  const fs::path base = fs::path(out_dir) / "frames";
  if (on_create_) on_create_("frames/");
  for (const CameraSettings& c : options_.cameras) {
    const bool one = options_.cameras.size() == 1;
    const fs::path d = one ? base : base / c.name;
    const std::string rel = one ? "frames/" : "frames/" + c.name + "/";
    if (on_create_ && !one) on_create_(rel);
    std::error_code ec;
    fs::create_directories(d, ec);
    if (ec) throw OutputError(d.string() + ": cannot create the frame folder: " + ec.message());
    dirs_.push_back(d.string());
    rel_dirs_.push_back(rel);
  }
}

void MissionRenderer::AfterStep(const Simulation& sim) {
  // The state now in the bus was read at the start of the step just taken.
  const uint64_t k = sim.step_count() - 1;
  if (k % trail_period_ == 0)
    for (int i = 0; i < sim.num_vehicles(); ++i) {
      std::vector<Eigen::Vector3d>& trail = trails_[i];
      const double* s = sim.state(i);
      trail.emplace_back(s[FATHOM_X], s[FATHOM_Y], s[FATHOM_Z]);
      if (trail.size() > kMaxTrail) {  // keep every other of the older half
        std::vector<Eigen::Vector3d> thin;
        for (size_t j = 0; j < trail.size(); ++j)
          if (j >= trail.size() / 2 || j % 2 == 0) thin.push_back(trail[j]);
        trail.swap(thin);
      }
    }
  while (next_frame_ < frames_) {
    const double t = options_.from + static_cast<double>(next_frame_) / options_.fps;
    const uint64_t due = static_cast<uint64_t>(std::llround(t / spec_.step));
    if (due > k) break;
    RenderFrame(sim, next_frame_, t);
    ++next_frame_;
  }
}

void MissionRenderer::RenderFrame(const Simulation& sim, size_t index, double t) {
  if (dirs_.size() != rigs_.size()) throw std::logic_error("MissionRenderer: Start() was not called");
  auto t0 = Clock::now();
  if (index == 0) first_ = t0;
  FrameContent f;
  f.t = t;
  const int n = sim.num_vehicles();
  std::vector<std::string> lines;
  lines.push_back("t " + Fixed(t, 2) + " s   " + spec_.name);
  for (int i = 0; i < n; ++i) {
    const double* s = sim.state(i);
    f.vehicles.push_back(BodyPose(s));
    double path_z = s[FATHOM_Z];
    const double* ref = sim.signal(i, "path_ref");
    if (ref && sim.signal_size(i, "path_ref") == 3) {
      f.references.emplace_back(ref[0], ref[1], ref[2]);
      path_z = ref[2];
    }
    const int np = sim.signal_size(i, "path_xy");
    const double* xy = sim.signal(i, "path_xy");
    if (xy && np >= 4 && np % 2 == 0) {
      std::vector<Eigen::Vector3d> path;
      for (int j = 0; j + 1 < np; j += 2) path.emplace_back(xy[j], xy[j + 1], path_z);
      f.paths.push_back(std::move(path));
    }
    std::vector<Eigen::Vector3d> trail = trails_[i];
    trail.emplace_back(s[FATHOM_X], s[FATHOM_Y], s[FATHOM_Z]);
    f.trails.push_back(std::move(trail));
    std::string line = sim.vehicle_name(i) + "  u " + Fixed(s[FATHOM_U], 2) + " m/s  yaw " +
                       Fixed(s[FATHOM_YAW] * 180.0 / kPi, 1) + " deg  z " + Fixed(s[FATHOM_Z], 2) + " m";
    const double* cte = sim.signal(i, "cte");
    if (cte && sim.signal_size(i, "cte") >= 1) line += "  cte " + Fixed(cte[0], 2) + " m";
    if (lines.size() < 6) lines.push_back(line);
  }
  for (size_t c = 0; c < rigs_.size(); ++c) {
    t0 = Clock::now();
    CameraTarget target;
    const int v = std::clamp(rigs_[c].settings().vehicle, 0, std::max(0, n - 1));
    if (n > 0) {
      const double* s = sim.state(v);
      target.position = Eigen::Vector3d(s[FATHOM_X], s[FATHOM_Y], s[FATHOM_Z]);
      target.yaw = s[FATHOM_YAW];
      target.radius = std::max(0.1, radius_[v]);
    }
    if (rigs_[c].settings().type == CameraType::kTop) {
      for (const auto& p : f.paths) target.extent_points.insert(target.extent_points.end(), p.begin(), p.end());
      for (const auto& p : f.trails) target.extent_points.insert(target.extent_points.end(), p.begin(), p.end());
      for (const auto& p : f.references) target.extent_points.push_back(p);
      for (const auto& p : f.vehicles) target.extent_points.push_back(p.translation());
    }
    const Camera cam = rigs_[c].Update(target, t, options_.width, options_.height);
    f.overlay = lines;
    if (rigs_.size() > 1) f.overlay[0] += "   [" + rigs_[c].settings().name + "]";
    if (cam.orthographic) f.overlay.push_back("plan view, north up: grid 1 m, bold lines 5 m");
    scene_->Draw(cam, f);
    gl::Finish();
    stats_.draw_s += Since(t0);
    t0 = Clock::now();
    std::vector<uint8_t> buffer = writer_->Buffer(static_cast<size_t>(options_.width) * options_.height * 4);
    scene_->ReadPixels(buffer.data());
    stats_.readback_s += Since(t0);
    ++stats_.drawn;
    char name[32];
    std::snprintf(name, sizeof name, "frame_%05zu.png", index);
    if (on_create_) on_create_(rel_dirs_[c] + name);
    writer_->Submit((fs::path(dirs_[c]) / name).string(), options_.width, options_.height, std::move(buffer));
  }
  last_ = Clock::now();
}

RenderStats MissionRenderer::Finish() {
  const auto t0 = Clock::now();
  writer_->Finish();
  stats_.flush_s = Since(t0);
  if (stats_.drawn > 0) stats_.wall_s = std::chrono::duration<double>(last_ - first_).count() + stats_.flush_s;
  stats_.frames = writer_->written();
  stats_.encode_s = writer_->encode_seconds();
  stats_.blocked_s = writer_->blocked_seconds();
  return stats_;
}

}  // namespace fathom::render
