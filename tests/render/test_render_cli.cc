// `fathom render` end to end, as a user runs it: frames at duration x fps of
// the requested size, the same CSV as `fathom run` (rendering never changes
// the simulation), no display needed, --video with and without ffmpeg, and
// bad input (a missing mesh, bad options) as exit code 2 with a clear message.
#include <gtest/gtest.h>
#include <stdlib.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "render/png_io.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Result {
  int code;
  std::string out, err;
};

// Runs the fathom binary with `args` (shell words) and `env` prefixed, DISPLAY unset.
Result Fathom(const std::string& args, const std::string& env = "") {
  const std::string dir = testing::TempDir("render_cli_io");
  const std::string cmd = "env -u DISPLAY -u WAYLAND_DISPLAY " + env + " " + FATHOM_EXE + " " + args + " >" + dir +
                          "/out 2>" + dir + "/err";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, Slurp(dir + "/out"), Slurp(dir + "/err")};
}

size_t CountFrames(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.path().extension() == ".png";
  return n;
}

const std::string kWorld = testing::SourceDir() + "/worlds/default.world";

TEST(RenderCli, WritesDurationTimesFpsFramesOfTheRequestedSize) {
  const std::string out = testing::TempDir("render_cli") + "/run";
  const Result r = Fathom("render " + kWorld + " --out " + out + " --duration 1.5 --fps 8 --size 240x136 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.out, "");  // stdout stays clean
  EXPECT_EQ(r.err, "");  // --quiet
  EXPECT_EQ(CountFrames(out + "/frames"), 12u);
  EXPECT_TRUE(fs::exists(out + "/frames/frame_00011.png"));
  int w = 0, h = 0;
  render::ReadPngRgb(out + "/frames/frame_00000.png", &w, &h);
  EXPECT_EQ(w, 240);
  EXPECT_EQ(h, 136);
  EXPECT_TRUE(fs::exists(out + "/summary.json"));
  EXPECT_NE(Slurp(out + "/summary.json").find("\"physics_steps\": 1500"), std::string::npos);
}

TEST(RenderCli, TheCsvIsTheSameWithAndWithoutRendering) {
  const std::string dir = testing::TempDir("render_cli");
  ASSERT_EQ(Fathom("run " + kWorld + " --out " + dir + "/run --duration 2 --seed 7 --quiet").code, 0);
  const Result r = Fathom("render " + kWorld + " --out " + dir + "/render --duration 2 --seed 7 --quiet "
                          "--fps 5 --size 160x90 --camera top");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string a = Slurp(dir + "/run/rov.csv"), b = Slurp(dir + "/render/rov.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b) << "rov.csv differs between fathom run and fathom render";
}

TEST(RenderCli, ReportsTheFrameRateAndBreakdown) {
  const std::string out = testing::TempDir("render_cli") + "/run";
  const Result r = Fathom("render " + kWorld + " --out " + out + " --duration 0.5 --fps 10 --size 160x90");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("5 frames (1 camera, 160x90"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("draw"), std::string::npos);
  EXPECT_NE(r.err.find("read-back"), std::string::npos);
  EXPECT_NE(r.err.find("PNG encode"), std::string::npos);
}

TEST(RenderCli, VideoWithoutFfmpegSaysSoAndKeepsTheFrames) {
  const std::string out = testing::TempDir("render_cli") + "/run";
  const Result r = Fathom("render " + kWorld + " --out " + out + " --duration 0.5 --fps 4 --size 64x48 --video " +
                              out + ".mp4",
                          "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("ffmpeg is not installed"), std::string::npos) << r.err;
  EXPECT_EQ(CountFrames(out + "/frames"), 2u);
  EXPECT_FALSE(fs::exists(out + ".mp4"));
}

TEST(RenderCli, VideoWithFfmpegAssemblesTheFrames) {
  // A stand-in ffmpeg that records its arguments and writes the output file.
  const std::string bin = testing::TempDir("render_cli_bin");
  {
    std::ofstream s(bin + "/ffmpeg");
    s << "#!/bin/sh\necho \"$@\" > " << bin << "/args\nfor last; do :; done\necho mp4 > \"$last\"\n";
  }
  fs::permissions(bin + "/ffmpeg", fs::perms::owner_all);
  const std::string out = testing::TempDir("render_cli") + "/run";
  const Result r = Fathom("render " + kWorld + " --out " + out + " --duration 0.5 --fps 6 --size 64x48 --video " +
                              out + "/mission.mp4",
                          "PATH=" + bin + ":/usr/bin:/bin");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string args = Slurp(bin + "/args");
  EXPECT_NE(args.find("-framerate 6 "), std::string::npos) << args;
  EXPECT_NE(args.find("-i " + out + "/frames/frame_%05d.png"), std::string::npos) << args;
  EXPECT_NE(args.find("-pix_fmt yuv420p"), std::string::npos) << args;
  EXPECT_TRUE(fs::exists(out + "/mission.mp4"));
  EXPECT_NE(r.err.find("video -> " + out + "/mission.mp4"), std::string::npos) << r.err;
}

// The real ffmpeg (scripts/setup.sh installs it): with no --video option the
// run directory gets <world>.mp4, H.264, one video frame per PNG frame
// (duration x fps), the frame size, and a duration of frames / fps.
TEST(RenderCli, RealFfmpegWritesWorldMp4BesideTheFrames) {
  const std::string out = testing::TempDir("render_cli_mp4") + "/run";
  const Result r = Fathom("render " + kWorld + " --out " + out + " --duration 2 --fps 12 --size 320x180");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string mp4 = out + "/default.mp4";
  ASSERT_TRUE(fs::exists(mp4)) << r.err;
  EXPECT_FALSE(fs::exists(mp4 + ".part"));
  EXPECT_NE(r.err.find("video -> " + mp4), std::string::npos) << r.err;
  EXPECT_EQ(CountFrames(out + "/frames"), 24u);
  const std::string probe_out = testing::TempDir("render_cli_mp4") + "/probe";
  const std::string cmd = "ffprobe -v error -select_streams v:0 -count_frames -show_entries "
                          "stream=codec_name,width,height,nb_read_frames,avg_frame_rate:format=duration "
                          "-of default=noprint_wrappers=1 " + mp4 + " >" + probe_out;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << "ffprobe failed on " << mp4;
  const std::string p = Slurp(probe_out);
  EXPECT_NE(p.find("codec_name=h264\n"), std::string::npos) << p;
  EXPECT_NE(p.find("width=320\n"), std::string::npos) << p;
  EXPECT_NE(p.find("height=180\n"), std::string::npos) << p;
  EXPECT_NE(p.find("avg_frame_rate=12/1\n"), std::string::npos) << p;
  EXPECT_NE(p.find("nb_read_frames=24\n"), std::string::npos) << p;  // 2 s x 12 fps
  const size_t d = p.find("duration=");
  ASSERT_NE(d, std::string::npos) << p;
  EXPECT_NEAR(std::stod(p.substr(d + 9)), 2.0, 1e-3) << p;
  EXPECT_GT(fs::file_size(mp4), 1000u);
}

// Without ffmpeg on PATH the default video is skipped with a clear note,
// exit 0, the frames kept; --no-video asks for none and says nothing.
TEST(RenderCli, DefaultVideoWithoutFfmpegSaysSoAndNoVideoIsSilent) {
  const std::string out = testing::TempDir("render_cli_mp4") + "/run";
  Result r = Fathom("render " + kWorld + " --out " + out + " --duration 0.5 --fps 4 --size 64x48", "PATH=/nonexistent");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("fathom: no video: ffmpeg is not installed (Debian: apt-get install ffmpeg); the frames are in " +
                       out + "/frames"),
            std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
  EXPECT_EQ(CountFrames(out + "/frames"), 2u);
  EXPECT_FALSE(fs::exists(out + "/default.mp4"));
  r = Fathom("render " + kWorld + " --out " + out + " --force --duration 0.5 --fps 4 --size 64x48 --no-video");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err.find("video"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out + "/default.mp4"));
  r = Fathom("render " + kWorld + " --out " + out + "2 --no-video --video x.mp4");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--video and --no-video exclude each other"), std::string::npos) << r.err;
}

// summary.json prints the simulated time on the step grid (7135 steps of
// 0.01 s: 71.35), while the CSV keeps the exact double of the log's t.
TEST(RenderCli, SummaryTimesAreOnTheStepGridTheCsvKeepsExactDoubles) {
  const std::string out = testing::TempDir("run_grid") + "/run";
  const Result r = Fathom("run " + kWorld + " --out " + out + " --duration 71.35 --set physics.step=0.01 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const std::string summary = Slurp(out + "/summary.json");
  EXPECT_NE(summary.find("\"simulated_seconds\": 71.35,"), std::string::npos) << summary;
  const std::string csv = Slurp(out + "/rov.csv");
  const size_t last = csv.rfind('\n', csv.size() - 2);
  ASSERT_NE(last, std::string::npos);
  const std::string t_last = csv.substr(last + 1, csv.find(',', last) - last - 1);
  EXPECT_EQ(std::stod(t_last), 7135 * 0.01) << t_last;  // the exact product, bit for bit
}

// MEDUSA floating at its waterline, seen by the chase camera: the camera is in
// the air, the top of the picture is sky (bright, blue above red), the water
// below the horizon is darker; the same vehicle at 3 m depth is seen from
// under water, with no sky.
TEST(RenderCli, ASurfaceVehicleIsSeenFromAboveTheWater) {
  const std::string dir = testing::TempDir("render_surface");
  const auto world = [&](double z) {
    const std::string f = dir + "/float" + std::to_string(static_cast<int>(z * 10)) + ".world";
    std::ofstream(f) << "<world name=\"float\"><physics step=\"0.001\" duration=\"1\"/>"
                     << "<vehicle name=\"medusa\" model=\"" << testing::SourceDir()
                     << "/models/medusa/medusa.urdf\"><pose xyz=\"0 0 " << z << "\"/>"
                     << "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\"/></vehicle></world>";
    return f;
  };
  const auto mean_row = [](const std::vector<uint8_t>& rgb, int w, int row, double out[3]) {
    out[0] = out[1] = out[2] = 0;
    for (int x = 0; x < w; ++x)
      for (int k = 0; k < 3; ++k) out[k] += rgb[(static_cast<size_t>(row) * w + x) * 3 + k] / static_cast<double>(w);
  };
  for (const double z : {0.1, 3.0}) {
    const std::string out = dir + "/run" + std::to_string(static_cast<int>(z * 10));
    const Result r = Fathom("render " + world(z) + " --out " + out + " --fps 2 --size 320x180 --no-video --quiet");
    ASSERT_EQ(r.code, 0) << r.err;
    int w = 0, h = 0;
    const std::vector<uint8_t> rgb = render::ReadPngRgb(out + "/frames/frame_00001.png", &w, &h);
    double top[3], bottom[3];
    mean_row(rgb, w, 2, top);
    mean_row(rgb, w, h - 3, bottom);
    if (z < 1) {
      EXPECT_GT(top[0], 150) << "sky red";  // a pale sky: bright in every channel
      EXPECT_GT(top[2], 200) << "sky blue";
      EXPECT_GT(top[2], top[0]) << "blue above red";
      EXPECT_LT(bottom[0], 0.5 * top[0]) << "the water is darker than the sky";
    } else {
      EXPECT_LT(top[0], 100) << "under water: no sky";
    }
  }
}

TEST(RenderCli, MissingMeshIsExitCode2NamingTheFile) {
  const std::string dir = testing::TempDir("render_cli_mesh");
  std::ofstream(dir + "/v.urdf") << R"(<robot name="v"><link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><mesh filename="meshes/hull.stl"/></geometry></visual></link></robot>)";
  std::ofstream(dir + "/w.world") << R"(<world name="w"><physics duration="1"/>
    <vehicle name="v" model="v.urdf"/></world>)";
  const Result r = Fathom("render " + dir + "/w.world --out " + dir + "/run");
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(dir + "/meshes/hull.stl"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir + "/run"));
}

TEST(RenderCli, BadOptionsAreExitCode2) {
  const std::string out = testing::TempDir("render_cli") + "/run";
  Result r = Fathom("render " + kWorld + " --out " + out + " --size 640x");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--size"), std::string::npos) << r.err;
  r = Fathom("render " + kWorld + " --out " + out + " --camera chace");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean 'chase'"), std::string::npos) << r.err;
  r = Fathom("render " + kWorld + " --out " + out + " --duration 2 --to 3");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("past the end of the run"), std::string::npos) << r.err;
  r = Fathom("render " + kWorld + " --out " + out + " --fps 0");
  EXPECT_EQ(r.code, 2);
  r = Fathom("render " + kWorld + " --out " + out + " --fpss 10");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("did you mean '--fps'"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(out));
}

TEST(RenderCli, HelpListsTheRunOptionsToo) {
  const Result r = Fathom("render --help");
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--out", "--duration", "--seed", "--set", "--quiet", "--force", "--fps", "--size", "--camera",
                        "--from", "--to", "--video", "--no-video"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
}

}  // namespace
}  // namespace fathom
