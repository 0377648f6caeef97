// Rendering speed end to end: simulate + draw + read back + PNG encode + write,
// the way `fathom render` does it (render/mission_renderer.h), for a BlueROV2
// Heavy lawnmower scene at 1280x720 and 30 frames per second of simulated time.
//   build/bin/bench_render --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
// Counters (per frame unless said otherwise):
//   fps          frames written per wall-clock second, everything included
//   draw_ms      building and drawing the scene, to glFinish (llvmpipe's threads)
//   readback_ms  MSAA resolve (if any) + glReadPixels
//   encode_ms    PNG encode + write on the encoder thread (overlaps the others)
//   wait_ms      render thread waiting for the encoder (queue full, final flush)
//   sim_ms       the rest of the render thread's time: physics steps, trail, overlay text
// The scene: the vehicle runs a scripted lawnmower (surge force, yaw-moment
// pulses for the turns: legs about 10 m, four U-turns in 30 s) through the
// hydrodynamics and restoring plugins; chase camera, trail, overlay. Set
// FATHOM_BENCH_WORLD=path/to.world to time another world instead (e.g. a
// guided lawnmower mission, whose path_xy / path_ref the scene then draws).
// Frames go to a temporary folder under $TMPDIR (default /tmp), removed after.
#include <benchmark/benchmark.h>
#include <stdlib.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "render/frame_writer.h"
#include "render/mission_renderer.h"
#include "render/png_io.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

namespace {

namespace fs = std::filesystem;

const char kLawnmower[] = R"(<world name="lawnmower" seed="1">
  <physics step="0.001" duration="30"/>
  <vehicle name="rov" model="../models/bluerov2_heavy/bluerov2_heavy.urdf">
    <pose xyz="0 0 3" rpy="0 0 0"/>
    <plugin file="scripted_wrench" rate="100">
      <constant from="0" to="30" wrench="25 0 0 0 0 0"/>
      <constant from="5" to="8" wrench="0 0 0 0 0 2.2"/>
      <constant from="11" to="14" wrench="0 0 0 0 0 -2.2"/>
      <constant from="17" to="20" wrench="0 0 0 0 0 2.2"/>
      <constant from="23" to="26" wrench="0 0 0 0 0 -2.2"/>
    </plugin>
    <plugin file="hydrodynamics"/>
    <plugin file="restoring"/>
  </vehicle>
  <render seabed="8"/>
</world>)";

fathom::WorldSpec BenchWorld(double duration) {
  const std::vector<fathom::SetOverride> sets = {{"physics.duration", std::to_string(duration)}};
  if (const char* w = std::getenv("FATHOM_BENCH_WORLD"); w && *w) return fathom::LoadWorldFile(w, sets);
  // Paths in the inline world resolve against worlds/, like a file there.
  return fathom::LoadWorldString(kLawnmower, std::string(FATHOM_SOURCE_DIR) + "/worlds/bench_lawnmower.world", sets);
}

std::string TempDir() {
  std::string tmpl = (fs::temp_directory_path() / "fathom_bench_render_XXXXXX").string();
  return mkdtemp(tmpl.data()) ? tmpl : std::string();
}

// One iteration = a whole 10 s mission (300 frames at 30 fps).
void BM_RenderMission(benchmark::State& state) {
  const int samples = static_cast<int>(state.range(0));
  double frames = 0, wall = 0, draw = 0, readback = 0, encode = 0, wait = 0;
  for (auto _ : state) {
    fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
    const fathom::WorldSpec spec = BenchWorld(10.0);
    fathom::Simulation sim(spec, &loader);
    fathom::render::RenderOptions o;
    o.width = 1280;
    o.height = 720;
    o.fps = 30;
    o.samples = samples;
    fathom::render::MissionRenderer r(spec, o);
    const std::string dir = TempDir();
    r.Start(dir);
    const auto t0 = std::chrono::steady_clock::now();
    for (bool more = true; more;) {
      more = sim.Step();
      r.AfterStep(sim);
    }
    const fathom::render::RenderStats s = r.Finish();
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    frames += static_cast<double>(s.frames);
    draw += s.draw_s;
    readback += s.readback_s;
    encode += s.encode_s;
    wait += s.blocked_s + s.flush_s;
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  const double ms = 1e3 / frames;
  state.counters["fps"] = frames / wall;
  state.counters["draw_ms"] = draw * ms;
  state.counters["readback_ms"] = readback * ms;
  state.counters["encode_ms"] = encode * ms;
  state.counters["wait_ms"] = wait * ms;
  state.counters["sim_ms"] = (wall - draw - readback - wait) * ms;
}
BENCHMARK(BM_RenderMission)->ArgName("samples")->Arg(1)->Arg(4)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

// The PNG encoder alone, single thread, on a rendered 1280x720 frame.
void BM_EncodePng(benchmark::State& state) {
  // Render one frame of the mission to encode.
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  const fathom::WorldSpec spec = BenchWorld(2.0);
  fathom::Simulation sim(spec, &loader);
  fathom::render::RenderOptions o;
  o.fps = 1;
  o.to = 1.0;  // one frame, at t = 0
  fathom::render::MissionRenderer r(spec, o);
  const std::string dir = TempDir();
  r.Start(dir);
  for (bool more = true; more;) {
    more = sim.Step();
    r.AfterStep(sim);
  }
  r.Finish();
  int w = 0, h = 0;
  const std::vector<uint8_t> rgb = fathom::render::ReadPngRgb(dir + "/frames/frame_00000.png", &w, &h);
  std::vector<uint8_t> rgba(static_cast<size_t>(w) * h * 4, 255);
  for (size_t i = 0; i < static_cast<size_t>(w) * h; ++i)
    for (int k = 0; k < 3; ++k) rgba[4 * i + k] = rgb[3 * i + k];
  const std::string out = dir + "/encoded.png";
  for (auto _ : state) fathom::render::WritePng(out, w, h, rgba.data(), true);
  state.counters["bytes"] = static_cast<double>(fs::file_size(out));
  std::error_code ec;
  fs::remove_all(dir, ec);
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
