// fathom render WORLD [--out DIR] [--fps 30] [--size 1280x720] [--camera chase|top|orbit|fixed|NAME]
//                     [--from T] [--to T] [--video FILE.mp4 | --no-video] [every `fathom run` option]
// Runs the world exactly as `fathom run` does (same logs, same summary.json)
// and writes PNG frames of it, drawn in software through OSMesa, then an H.264
// mp4 of them with ffmpeg when it is installed (DIR/<world>.mp4 by default).
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/run_common.h"
#include "render/mission_renderer.h"
#include "sim/error.h"
#include "sim/plugin_loader.h"
#include "sim/run_length.h"
#include "sim/simulation.h"

extern char** environ;

namespace fathom {
namespace {

namespace fs = std::filesystem;

std::vector<OptionSpec> RenderOptionSpecs() {
  std::vector<OptionSpec> o = RunOptionSpecs();
  const std::vector<OptionSpec> more = {
      {"fps", true, false, "frames per second of simulated time (default 30)"},
      {"size", true, false, "frame size WIDTHxHEIGHT in px (default 1280x720)"},
      {"camera", true, false, "chase, top, orbit, fixed or a camera name from the world's <render> (default: "
                              "the world's cameras, else chase)"},
      {"from", true, false, "first frame at this simulated time, s (default 0)"},
      {"to", true, false, "no frames from this simulated time on, s (default: the end of the run)"},
      {"video", true, false, "assemble the frames into this .mp4 with ffmpeg (default: DIR/<world>.mp4 when ffmpeg "
                             "is installed)"},
      {"no-video", false, false, "write only the PNG frames, no mp4"},
      {"samples", true, false, "anti-aliasing samples per pixel: 1 = off (default, fastest), 4 = smooth edges"},
      {"help", false, false, "this help"},
  };
  o.insert(o.end(), more.begin(), more.end());
  return o;
}

void ParseSize(const std::string& v, int* w, int* h) {
  const size_t x = v.find_first_of("xX");
  const auto whole = [](const std::string& s) {
    return !s.empty() && s.size() <= 5 && s.find_first_not_of("0123456789") == std::string::npos;
  };
  if (x == std::string::npos || !whole(v.substr(0, x)) || !whole(v.substr(x + 1)))
    throw InputError("option --size: expected WIDTHxHEIGHT in pixels, e.g. 1280x720, got '" + v + "'");
  *w = std::stoi(v.substr(0, x));
  *h = std::stoi(v.substr(x + 1));
  if (*w < 16 || *h < 16 || *w > 8192 || *h > 8192)
    throw InputError("option --size: each side must be between 16 and 8192 px, got '" + v + "'");
}

// The full path of `name` on $PATH, "" if it is not there.
std::string FindExecutable(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) continue;
    const fs::path p = fs::path(dir) / name;
    if (access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p)) return p.string();
  }
  return "";
}

// ffmpeg -framerate FPS -i DIR/frame_%05d.png ... FILE; returns ffmpeg's exit
// status. ffmpeg writes FILE.part, renamed to FILE only when it succeeded, so
// a failed or interrupted encode never leaves a truncated FILE (nor replaces
// an older one); the .part file is fathom's own and is removed on failure.
int AssembleVideo(const std::string& ffmpeg, const std::string& frames_dir, double fps, const std::string& file) {
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string part = file + ".part";
  const std::vector<std::string> args = {ffmpeg, "-y", "-loglevel", "error", "-framerate", rate, "-start_number", "0",
                                         "-i", (fs::path(frames_dir) / "frame_%05d.png").string(),
                                         "-c:v", "libx264", "-pix_fmt", "yuv420p", "-crf", "20",
                                         "-movflags", "+faststart", "-f", "mp4", part};
  std::vector<char*> argv;
  for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (posix_spawn(&pid, ffmpeg.c_str(), nullptr, nullptr, argv.data(), environ) != 0) return -1;
  int status = 0;
  const int rc = waitpid(pid, &status, 0) < 0 ? -1 : WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::error_code ec;
  if (rc == 0) fs::rename(part, file, ec);
  if (rc != 0 || ec) fs::remove(part, ec);
  return rc == 0 && ec ? -1 : rc;
}

}  // namespace

int RenderCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = RenderOptionSpecs();
  const ParsedArgs a = ParseArgs(argv, options);
  if (a.Has("help")) {
    std::cout << "usage: fathom render WORLD [options]\n\n"
                 "Runs WORLD exactly as `fathom run` does and writes PNG frames of it to DIR/frames/ (one folder "
                 "per camera\nunder DIR/frames/ when several render), drawn in software: no GPU or display "
                 "needed.\n\n"
              << OptionsHelp(options);
    return kExitOk;
  }
  const RunSetup setup = PrepareRun(a, "render");
  render::RenderOptions ro;
  if (a.Has("fps")) ro.fps = ParseOptionNumber("fps", a.Get("fps"), 0.0, INFINITY, true);
  if (ro.fps > 1000) throw InputError("option --fps: at most 1000 frames per second, got " + a.Get("fps"));
  if (a.Has("size")) ParseSize(a.Get("size"), &ro.width, &ro.height);
  if (a.Has("from")) ro.from = ParseOptionNumber("from", a.Get("from"), 0.0, INFINITY);
  if (a.Has("to")) ro.to = ParseOptionNumber("to", a.Get("to"), 0.0, INFINITY, true);
  if (a.Has("samples")) {
    const double s = ParseOptionNumber("samples", a.Get("samples"), 1.0, INFINITY);
    if (s != std::floor(s) || s > 16) throw InputError("option --samples: expected 1 to 16, got " + a.Get("samples"));
    ro.samples = static_cast<int>(s);
  }
  if (ro.to >= 0 && ro.to > setup.spec.duration + 1e-9)
    throw InputError("option --to: " + a.Get("to") + " s is past the end of the run (" +
                     std::to_string(setup.spec.duration) + " s; see --duration)");
  if (ro.from >= (ro.to >= 0 ? ro.to : setup.spec.duration))
    throw InputError("option --from: " + a.Get("from") + " s leaves no time to render (the run ends at " +
                     std::to_string(ro.to >= 0 ? ro.to : setup.spec.duration) + " s)");
  ro.cameras = render::ResolveCameras(setup.spec, a.Get("camera"));
  // The video: --video FILE, else DIR/<world>.mp4 when ffmpeg is installed;
  // none with --no-video.
  const bool asked = a.Has("video");
  if (asked && a.Has("no-video")) throw InputError("options --video and --no-video exclude each other");
  const std::string video = asked ? a.Get("video") : (setup.dir / (setup.spec.name + ".mp4")).string();
  const bool want_video = !a.Has("no-video");
  std::string ffmpeg;
  if (want_video) {
    if (video.empty()) throw InputError("option --video: expected a file name, e.g. mission.mp4");
    ffmpeg = FindExecutable("ffmpeg");
    if (ffmpeg.empty() && asked)
      std::cerr << "fathom: warning: --video " << video
                << ": ffmpeg is not installed (Debian: apt-get install ffmpeg), so only the PNG frames will be "
                   "written\n";
  }

  PluginLoader loader;
  Simulation sim(setup.spec, &loader);
  CheckRunLength(sim, setup.allow_long);
  render::MissionRenderer renderer(setup.spec, ro);
  const std::unique_ptr<RunDirectory> dir = MakeRunDirectory(sim, setup);
  OpenRunLogs(sim, *dir);
  renderer.Start(dir->path().string(), [&](const std::string& file) { dir->Register(file); });
  render::RenderStats st;
  const fs::path written_in = dir->path();  // the frames move with the directory when it replaces a run
  const int code = ExecuteRun(sim, setup, *dir, [&] { renderer.AfterStep(sim); }, [&] { st = renderer.Finish(); });
  const fs::path frames = dir->path() / "frames";
  const double wall = st.wall_s;
  if (!setup.quiet && st.drawn > 0) {
    const double n = static_cast<double>(st.drawn);
    const double other = std::max(0.0, wall - st.draw_s - st.readback_s - st.blocked_s - st.flush_s);
    std::fprintf(stderr,
                 "[fathom] %zu frames (%zu camera%s, %dx%d, %s) in %.3g s: %.1f frames/s; per frame: draw %.1f ms, "
                 "read-back %.1f ms, PNG encode %.1f ms (encoder thread), waiting for the encoder %.1f ms, "
                 "simulation and the rest %.1f ms -> %s\n",
                 st.frames, renderer.cameras().size(), renderer.cameras().size() == 1 ? "" : "s", ro.width,
                 ro.height, renderer.gl_description().c_str(), wall, n / wall, 1e3 * st.draw_s / n,
                 1e3 * st.readback_s / n, 1e3 * st.encode_s / n, 1e3 * (st.blocked_s + st.flush_s) / n,
                 1e3 * other / n, frames.string().c_str());
  }
  if (want_video && (code == kExitOk || asked)) {
    if (ffmpeg.empty()) {
      if (asked || !setup.quiet)
        std::cerr << "fathom: no video: ffmpeg is not installed (Debian: apt-get install ffmpeg); the frames are in "
                  << frames.string() << "\n";
    } else {
      const auto& cams = renderer.cameras();
      for (size_t c = 0; c < cams.size(); ++c) {
        fs::path file = video;
        if (cams.size() > 1)
          file = file.parent_path() / (file.stem().string() + "_" + cams[c].name + file.extension().string());
        const fs::path frame_dir = dir->path() / fs::path(renderer.frame_dirs()[c]).lexically_relative(written_in);
        const int rc = AssembleVideo(ffmpeg, frame_dir.string(), ro.fps, file.string());
        if (rc != 0) {
          std::cerr << "fathom: ffmpeg failed (exit status " << rc << ") writing " << file.string()
                    << "; the frames are in " << frame_dir.string() << "\n";
          if (code == kExitOk) return kExitInternal;
        } else if (!setup.quiet) {
          std::cerr << "[fathom] video -> " << file.string() << "\n";
        }
      }
    }
  }
  return code;
}

}  // namespace fathom
