// Bad input files and values (issues 17 and 19): special files and oversized
// files as inputs (<fathom/input_file.h>), urdfdom's dropped elements, empty
// paths and symbolic-link loops, vehicles overlapping at their start poses and
// <physics contacts>, initial velocities beyond the sanity bound, numbers that
// strtod reads but fathom does not (hexadecimal floats, inf, nan), '--' in XML
// comments, and the step-count bound. The same cases through the CLI, with
// exit codes: tests/integration/bad_inputs_test.sh.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <fathom/input_file.h>
#include <fathom/signals.h>
#include <fathom/text.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "sim/model.h"
#include "sim/run_length.h"
#include "sim/simulation.h"
#include "sim/vehicle_model.h"
#include "sim/world_loader.h"
#include "sim/xml_comments.h"
#include "support/expect_error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;
using testing::InputErrorOf;

std::string Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

class InputFiles : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = testing::TempDir("fathom_input"); }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Fifo(const std::string& name) {
    const std::string p = dir_ + "/" + name;
    EXPECT_EQ(mkfifo(p.c_str(), 0600), 0);
    return p;
  }
  std::string Loop(const std::string& name) {
    const std::string p = dir_ + "/" + name;
    fs::create_symlink(p, p);  // a link to itself: ELOOP
    return p;
  }
  // A sparse file of `bytes` (no disk space used).
  std::string Sparse(const std::string& name, uint64_t bytes, const std::string& head = "") {
    const std::string p = Write(dir_ + "/" + name, head);
    fs::resize_file(p, bytes);
    return p;
  }
  std::string dir_;
};

// Seconds `f` takes (a FIFO must not block: the test would hang otherwise).
double Seconds(const std::function<void()>& f) {
  const auto t0 = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

// --- The reader.

TEST_F(InputFiles, ReaderRefusesEveryKindOfSpecialFile) {
  std::string bytes;
  const std::string rule = "; a world file must be a regular file of at most 16 MiB";
  EXPECT_EQ(ReadInputFile(Fifo("w.fifo"), kWorldFile, &bytes), "is a FIFO (named pipe)" + rule);
  EXPECT_EQ(ReadInputFile("/dev/zero", kWorldFile, &bytes), "is a character device" + rule);
  EXPECT_EQ(ReadInputFile(dir_, kWorldFile, &bytes), "is a directory" + rule);
  EXPECT_EQ(ReadInputFile("", kWorldFile, &bytes), "the path is empty: expected a world file");
  EXPECT_EQ(ReadInputFile(Loop("loop.world"), kWorldFile, &bytes),
            "cannot read the world file: Too many levels of symbolic links");
  EXPECT_EQ(ReadInputFile(dir_ + "/none.world", kWorldFile, &bytes),
            "cannot read the world file: No such file or directory");
  EXPECT_EQ(CheckInputFile(Fifo("m.fifo"), kMeshFile),
            "is a FIFO (named pipe); a mesh file must be a regular file of at most 256 MiB");
}

TEST_F(InputFiles, ReaderBoundsTheSize) {
  std::string bytes;
  // One byte over the bound is refused without reading it; exactly the bound is read.
  const std::string big = Sparse("big.world", kMaxXmlFileBytes + 1);
  EXPECT_EQ(ReadInputFile(big, kWorldFile, &bytes), "is 16 MiB; a world file must be a regular file of at most 16 MiB");
  const std::string ok = Sparse("ok.world", kMaxXmlFileBytes, "<world/>");
  EXPECT_EQ(ReadInputFile(ok, kWorldFile, &bytes), "");
  EXPECT_EQ(bytes.size(), kMaxXmlFileBytes);
  EXPECT_EQ(bytes.substr(0, 8), "<world/>");
  const std::string huge = Sparse("huge.csv", 300 * kMiB);
  EXPECT_EQ(ReadInputFile(huge, kLogFile, &bytes), "is 300 MiB; a log must be a regular file of at most 256 MiB");
}

TEST_F(InputFiles, ReaderReadsRegularFilesAndLinksToThem) {
  std::string bytes;
  const std::string p = Write(dir_ + "/a.txt", std::string("a\0b\n", 4));
  fs::create_symlink(p, dir_ + "/link.txt");
  EXPECT_EQ(ReadInputFile(dir_ + "/link.txt", kLogFile, &bytes), "");
  EXPECT_EQ(bytes, std::string("a\0b\n", 4));
}

// --- Loaders: the world, its models, meshes, CSV schedules.

TEST_F(InputFiles, WorldFileThatIsAFifoOrDevZeroIsRefusedAtOnce) {
  const std::string fifo = Fifo("w.world");
  std::string msg;
  EXPECT_LT(Seconds([&] { msg = InputErrorOf([&] { LoadWorldFile(fifo); }); }), 5.0);
  EXPECT_EQ(msg, fifo + ": is a FIFO (named pipe); a world file must be a regular file of at most 16 MiB");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldFile("/dev/zero"); }),
            "/dev/zero: is a character device; a world file must be a regular file of at most 16 MiB");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldFile(""); }), "the path is empty: expected a world file");
  const std::string loop = Loop("l.world");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldFile(loop); }),
            loop + ": cannot read the world file: Too many levels of symbolic links");
}

TEST_F(InputFiles, VehicleModelThatIsAFifoALoopOrEmptyIsAWorldError) {
  const std::string fifo = Fifo("m.urdf");
  const std::string world = Write(dir_ + "/w.world",
                                  "<world name=\"w\">\n<vehicle name=\"a\" model=\"m.urdf\"/>\n</world>\n");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldFile(world); }),
            world + ":2: <vehicle model>: " + fifo +
                ": is a FIFO (named pipe); a model file must be a regular file of at most 16 MiB (paths are "
                "relative to the world file)");
  const std::string loop = Loop("loop.urdf");
  Write(world, "<world name=\"w\">\n<vehicle name=\"a\" model=\"loop.urdf\"/>\n</world>\n");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldFile(world); }),
            world + ":2: <vehicle model>: " + loop +
                ": cannot read the model file: Too many levels of symbolic links (paths are relative to the world "
                "file)");
  Write(world, "<world name=\"w\">\n<vehicle name=\"a\" model=\"\"/>\n</world>\n");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldFile(world); }),
            world + ":2: <vehicle model>: the path is empty: expected a URDF model file");
  // The model loader itself, called directly.
  EXPECT_EQ(InputErrorOf([&] { LoadVehicleModel(fifo); }),
            fifo + ": is a FIFO (named pipe); a model file must be a regular file of at most 16 MiB");
  EXPECT_EQ(InputErrorOf([&] { LoadVehicleModel(""); }), "the path is empty: expected a model file");
}

std::string BoxUrdf(const std::string& collision) {
  return "<robot name=\"r\">\n"
         "  <link name=\"base_link\">\n"
         "    <inertial><mass value=\"10\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial>\n"
         "    <collision><geometry><box size=\"1 1 1\"/></geometry></collision>\n" +
         collision +
         "  </link>\n"
         "</robot>\n";
}

TEST_F(InputFiles, MeshThatIsAFifoIsRefusedBeforeAssimpOpensIt) {
  const std::string fifo = Fifo("hull.stl");
  const std::string urdf =
      Write(dir_ + "/r.urdf", BoxUrdf("    <visual><geometry><mesh filename=\"hull.stl\"/></geometry></visual>\n"));
  std::string msg;
  EXPECT_LT(Seconds([&] { msg = InputErrorOf([&] { LoadVehicleModel(urdf); }); }), 5.0);
  EXPECT_EQ(msg, urdf + ":5: mesh " + fifo +
                     ": is a FIFO (named pipe); a mesh file must be a regular file of at most 256 MiB");
  const std::string big = Sparse("big.stl", kMaxDataFileBytes + 1);
  Write(urdf, BoxUrdf("    <visual><geometry><mesh filename=\"big.stl\"/></geometry></visual>\n"));
  EXPECT_EQ(InputErrorOf([&] { LoadVehicleModel(urdf); }),
            urdf + ":5: mesh " + big + ": is 256 MiB; a mesh file must be a regular file of at most 256 MiB");
}

// --- urdfdom's dropped elements (issue 17).

TEST_F(InputFiles, CollisionUrdfdomCannotReadIsAnErrorWithItsLine) {
  // <capsule> is not a URDF geometry: urdfdom 3 drops the element and goes on.
  const std::string urdf = Write(
      dir_ + "/c.urdf",
      BoxUrdf("    <collision>\n      <geometry><capsule radius=\"0.1\" length=\"0.5\"/></geometry>\n    </collision>\n"));
  EXPECT_EQ(InputErrorOf([&] { LoadVehicleModel(urdf); }),
            urdf + ":5: <collision> of link 'base_link' could not be read (urdfdom: Unknown geometry type "
                   "'capsule'); fathom needs every <collision>, <visual> and <inertial> of a link it simulates");
}

TEST_F(InputFiles, VisualWithAMalformedOriginIsAnErrorWithItsLine) {
  const std::string urdf = Write(dir_ + "/v.urdf", BoxUrdf("    <visual>\n      <origin xyz=\"0 0\"/>\n"
                                                            "      <geometry><sphere radius=\"0.1\"/></geometry>\n"
                                                            "    </visual>\n"));
  const std::string msg = InputErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg, urdf + ":5: <visual> of link 'base_link' could not be read (urdfdom: ");
  EXPECT_CONTAINS(msg, "fathom needs every <collision>, <visual> and <inertial>");
}

TEST_F(InputFiles, ShippedModelsLoseNoElement) {
  for (const char* m : {"bluerov2_heavy", "medusa"}) {
    const VehicleModel vm = LoadVehicleModel(testing::ModelPath(m));
    EXPECT_FALSE(vm.collisions.empty()) << m;
    EXPECT_FALSE(vm.visuals.empty()) << m;
  }
}

// --- Numbers.

TEST(Numbers, HexadecimalInfinityAndNanAreNotNumbers) {
  double x = 7.0;
  for (const char* s : {"0x1p-10", "0X1P-10", "0x10", "-0x1", "inf", "INF", "-Inf", "infinity", "InFiNiTy", "nan",
                        "NaN", "NAN", "-nan", "nan(1)", "1e999", "-1e999", "1e", "1e+", ".", "+", "-", "1.5.2", "1,5",
                        "1 2", "", " ", "e5", "1d0", "1f"}) {
    EXPECT_FALSE(ParseNumber(s, &x)) << "'" << s << "'";
    EXPECT_EQ(x, 7.0) << s;
  }
  EXPECT_FALSE(ParseNumber(std::string("1\0" "5", 3), &x));  // an embedded NUL is not the end
  for (const auto& [s, v] : std::vector<std::pair<const char*, double>>{
           {"1", 1.0}, {"-2.5e3", -2500.0}, {" 3 ", 3.0}, {"+.5", 0.5}, {"5.", 5.0}, {"1E-3", 1e-3},
           {"\t-0\n", -0.0}, {"1e308", 1e308}, {"4.9e-324", 4.9e-324}}) {
    ASSERT_TRUE(ParseNumber(s, &x)) << s;
    EXPECT_EQ(x, v) << s;
  }
  std::vector<double> xs;
  EXPECT_FALSE(ParseNumbers("0 0x1 0", &xs));
  EXPECT_FALSE(ParseNumbers("0 nan 0", &xs));
}

TEST(Numbers, WorldAndPluginParametersRefuseHexadecimalFloats) {
  const std::string model = testing::ModelPath("bluerov2_heavy");
  const std::string base = "<world name=\"w\">\n<physics step=\"0x1p-10\" duration=\"1\"/>\n</world>\n";
  EXPECT_EQ(InputErrorOf([&] { LoadWorldString(base, "/w.world"); }),
            "/w.world:2: <physics step>: expected a number, got '0x1p-10'");
  EXPECT_EQ(InputErrorOf([&] {
              LoadWorldString("<world name=\"w\">\n<physics duration=\"INF\"/>\n</world>\n", "/w.world");
            }),
            "/w.world:2: <physics duration>: expected a number, got 'INF'");
  // A plugin parameter (checked against its declared type by the host).
  const std::string world = "<world name=\"w\"><physics duration=\"1\"/>\n<vehicle name=\"a\" model=\"" + model +
                            "\">\n<plugin file=\"scripted_wrench\"><constant wrench=\"0 0 0 0 0 0x1p3\"/></plugin>\n"
                            "</vehicle></world>\n";
  const std::string msg = testing::Catch([&] { testing::BuildWorld(world); });
  EXPECT_CONTAINS(msg, ":3: ");
  EXPECT_CONTAINS(msg, "0x1p3");
  EXPECT_CONTAINS(msg, "expected");
}

// --- '--' in XML comments.

TEST(XmlComments, DoubleHyphenInsideACommentIsFoundWithItsLine) {
  EXPECT_EQ(FindDoubleHyphenInComment("<a>\n<!-- ok - fine -->\n</a>"), 0);
  EXPECT_EQ(FindDoubleHyphenInComment("<a>\n<!-- run with\n --out x -->\n</a>"), 3);
  EXPECT_EQ(FindDoubleHyphenInComment("<a><!-- ends badly --->\n</a>"), 1);
  EXPECT_EQ(FindDoubleHyphenInComment("<a><![CDATA[ <!-- -- --> ]]></a>"), 0);
  EXPECT_EQ(FindDoubleHyphenInComment("<?pi <!-- -- ?><a/>"), 0);
  EXPECT_EQ(FindDoubleHyphenInComment("<a>--</a><!---->"), 0);  // an empty comment; text may hold "--"
  EXPECT_EQ(FindDoubleHyphenInComment("<!-- unterminated --"), 0);  // the XML parser reports it
}

TEST(XmlComments, WorldLoaderRefusesIt) {
  EXPECT_EQ(InputErrorOf([&] {
              LoadWorldString("<?xml version=\"1.0\"?>\n<!-- fathom run\n   w.world --out x -->\n<world name=\"w\"/>\n",
                              "/w.world");
            }),
            "/w.world:3: '--' inside an XML comment, which XML forbids (strict XML parsers refuse the file): reword "
            "the comment");
}

TEST(XmlComments, EveryShippedWorldLoads) {
  int n = 0;
  PluginLoader loader(testing::TestSearchPath());
  for (const auto& e : fs::recursive_directory_iterator(testing::SourceDir() + "/worlds")) {
    if (e.path().extension() != ".world") continue;
    ++n;
    // The python plugin is built with the Python module, outside this search
    // path: those worlds are parsed here, compiled by python/tests.
    const bool python = e.path().parent_path().filename() == "python";
    const std::string msg = testing::Catch([&] {
      const WorldSpec w = LoadWorldFile(e.path().string());
      if (!python) Model::Compile(w, &loader);
    });
    EXPECT_EQ(msg, "") << e.path();
  }
  EXPECT_GE(n, 40);
  // The example plugin's world names a plugin built out of tree: parsed only.
  EXPECT_EQ(testing::Catch([&] { LoadWorldFile(testing::SourceDir() + "/examples/depth_pd/depth_pd.world"); }), "");
}

TEST(XmlComments, EveryShippedModelLoads) {
  for (const char* m : {"models/bluerov2_heavy/bluerov2_heavy.urdf", "models/medusa/medusa.urdf",
                        "tests/data/bluerov2_gz_sim.urdf", "tests/data/coupled_added_mass.urdf"})
    EXPECT_EQ(testing::Catch([&] { LoadVehicleModel(testing::SourceDir() + "/" + m); }), "") << m;
}

// --- Initial state beyond the sanity bounds.

TEST(SanityBounds, InitialVelocityOrPositionBeyondTheBoundIsAWorldError) {
  const auto world = [](const std::string& vehicle_children) {
    return "<world name=\"w\">\n<vehicle name=\"a\" model=\"" + testing::ModelPath("bluerov2_heavy") + "\">\n" +
           vehicle_children + "</vehicle>\n</world>\n";
  };
  EXPECT_EQ(InputErrorOf([&] { LoadWorldString(world("<velocity uvw=\"0 2000 0\"/>\n"), "/w.world"); }),
            "/w.world:3: <velocity uvw>: |v| = 2000 m/s is beyond the sanity bound 1000 m/s of a running vehicle");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldString(world("<velocity pqr=\"0 0 -1001\"/>\n"), "/w.world"); }),
            "/w.world:3: <velocity pqr>: |r| = 1001 rad/s is beyond the sanity bound 1000 rad/s of a running vehicle");
  EXPECT_EQ(InputErrorOf([&] { LoadWorldString(world("<pose xyz=\"0 0 2e6\"/>\n"), "/w.world"); }),
            "/w.world:3: <pose xyz>: |z| = 2e+06 m is beyond the sanity bound 1e+06 m of a running vehicle");
  // At the bound it loads.
  EXPECT_EQ(LoadWorldString(world("<velocity uvw=\"1000 0 0\" pqr=\"0 0 1000\"/>\n"), "/w.world").vehicles[0].uvw[0],
            1000.0);
}

// --- Vehicles overlapping at the start; <physics contacts> (issue 17).

std::string TwoRovs(const std::string& physics, const std::string& pose_b, const std::string& vel_a = "0 0 0",
                    const std::string& vel_b = "0 0 0") {
  return "<world name=\"pair\"><physics step=\"0.001\" duration=\"2\"" + physics + "/>\n"
         "<vehicle name=\"a\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
         "  <pose xyz=\"0 0 5\"/><velocity uvw=\"" + vel_a + "\"/></vehicle>\n"
         "<vehicle name=\"b\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
         "  <pose xyz=\"" + pose_b + "\"/><velocity uvw=\"" + vel_b + "\"/></vehicle>\n</world>\n";
}

TEST(StartOverlap, TwoVehiclesAtTheSamePoseAreAnError) {
  const std::string msg = testing::Catch([&] { testing::BuildWorld(TwoRovs("", "0 0 5")); });
  EXPECT_CONTAINS(msg, "/world.world:4: vehicles 'a' (line 2) and 'b' overlap at their start poses: their collision "
                       "shapes interpenetrate by ");
  EXPECT_CONTAINS(msg, "Move one, or switch contacts between vehicles off with <physics contacts=\"false\"/>");
  // Overlapping by 10 cm along x (the BlueROV2 Heavy's collision box is 0.457 m long).
  const std::string msg2 = testing::Catch([&] { testing::BuildWorld(TwoRovs("", "0.357 0 5")); });
  EXPECT_CONTAINS(msg2, "interpenetrate by 0.1 m");
  // Side by side and clear (1 cm apart): no error.
  EXPECT_EQ(testing::Catch([&] { testing::BuildWorld(TwoRovs("", "0.467 0 5")); }), "");
}

TEST(StartOverlap, ContactsOffLetVehiclesPassThroughEachOther) {
  // At the same pose and crossing at 0.5 m/s each, with no forces at all: with
  // contacts off nothing pushes them, so x = x0 + u t exactly (to round-off).
  auto b = testing::BuildWorld(TwoRovs(" contacts=\"false\"", "0 0 5", "0.5 0 0", "-0.5 0 0"));
  Simulation& sim = *b.sim;
  double worst = 0.0;
  while (sim.Step()) {
    const double t = sim.time() - sim.spec().step;  // the state was read at the step's start
    worst = std::max(worst, std::fabs(sim.state(0)[FATHOM_X] - 0.5 * t));
    worst = std::max(worst, std::fabs(sim.state(1)[FATHOM_X] + 0.5 * t));
    worst = std::max(worst, std::fabs(sim.state(0)[FATHOM_Z] - 5.0) + std::fabs(sim.state(1)[FATHOM_Z] - 5.0));
  }
  EXPECT_LT(worst, 1e-9);
  EXPECT_EQ(sim.energy(0).contact_steps(), 0u);
  EXPECT_EQ(sim.energy(1).contact_steps(), 0u);
}

TEST(StartOverlap, ContactsAreInTheFingerprintAndCheckedAsAWord) {
  PluginLoader loader(testing::TestSearchPath());
  const std::string on = testing::WriteWorld(TwoRovs("", "3 0 5"));
  const std::string off = testing::WriteWorld(TwoRovs(" contacts=\"false\"", "3 0 5"));
  // Same path, so that only the attribute differs.
  fs::copy_file(off, on + ".off");
  const auto m_on = Model::Compile(LoadWorldFile(on), &loader);
  fs::rename(on + ".off", on);
  const auto m_off = Model::Compile(LoadWorldFile(on), &loader);
  EXPECT_NE(m_on->fingerprint(), m_off->fingerprint());
  EXPECT_EQ(InputErrorOf([&] { LoadWorldString(TwoRovs(" contacts=\"no\"", "3 0 5"), "/w.world"); }),
            "/w.world:1: <physics contacts>: expected 'true' (vehicles collide, the default) or 'false' (they pass "
            "through each other), got 'no'");
}

// --- The step-count bound.

TEST(RunLength, MoreStepsThanTheBoundIsRefusedWithAnEstimate) {
  auto b = testing::BuildWorld("<world name=\"long\">\n<physics step=\"1e-9\" duration=\"1e6\"/>\n"
                               "<vehicle name=\"a\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"/>\n"
                               "</world>\n");
  const std::string msg = InputErrorOf([&] { CheckRunLength(*b.sim, false); });
  EXPECT_CONTAINS(msg, "/world.world:2: <physics>: 1e+15 physics steps (duration 1e+06 s / step 1e-09 s) is more than "
                       "the 1e+09 a run may take without --allow-long: at ");
  EXPECT_CONTAINS(msg, " us per step (the first ");
  EXPECT_CONTAINS(msg, " steps, timed) it would take about ");
  EXPECT_CONTAINS(msg, " years; pass --allow-long to run it anyway");
  EXPECT_NO_THROW(CheckRunLength(*b.sim, true));
}

TEST(RunLength, AtTheBoundItRuns) {
  // 1e9 steps exactly: allowed without --allow-long (not run here).
  auto b = testing::BuildWorld("<world name=\"edge\">\n<physics step=\"1e-5\" duration=\"1e4\"/>\n"
                               "<vehicle name=\"a\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"/>\n"
                               "</world>\n");
  EXPECT_EQ(b.sim->total_steps(), kMaxSteps);
  EXPECT_NO_THROW(CheckRunLength(*b.sim, false));
  EXPECT_EQ(b.sim->step_count(), 0u);  // nothing was timed
}

TEST(RunLength, BeyondTwoToThe53StepsIsRefusedAlways) {
  PluginLoader loader(testing::TestSearchPath());
  WorldSpec w = LoadWorldString("<world name=\"w\">\n<physics step=\"1e-12\" duration=\"1e7\"/>\n</world>\n", "/w.world");
  EXPECT_EQ(InputErrorOf([&] { Model::Compile(w, &loader); }),
            "/w.world:2: <physics>: 1e+19 physics steps (duration 1e+07 s / step 1e-12 s) is more than any run can "
            "take (2^53 = 9.0072e+15, where the step count stops being exact; at a nominal 4 us per vehicle step it "
            "would take about 1.3e+06 years): lengthen the step or shorten the duration");
}

TEST(RunLength, ReadableSeconds) {
  EXPECT_EQ(ReadableSeconds(30), "30 seconds");
  EXPECT_EQ(ReadableSeconds(150), "2.5 minutes");
  EXPECT_EQ(ReadableSeconds(3 * 3600), "3 hours");
  EXPECT_EQ(ReadableSeconds(5 * 86400), "5 days");
  EXPECT_EQ(ReadableSeconds(3.15576e10), "1e+03 years");
}

}  // namespace
}  // namespace fathom
