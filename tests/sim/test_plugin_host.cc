// The plugin host: loading, refusal of mismatched libraries, parameter
// validation, DOF ownership, rates, host API, isolation of two worlds.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim/error.h"
#include "sim/plugin_loader.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using testing::BuildWorld;

std::string TestPlugin(const std::string& name) { return std::string(FATHOM_TEST_PLUGIN_DIR) + "/fathom_" + name + ".so"; }

using testing::Catch;

// A BlueROV2 Heavy at 2 m depth with the given plugin elements, no hydrodynamics.
std::string World(const std::string& plugins, const std::string& physics = "step=\"0.001\" duration=\"1\"") {
  return "<world name=\"host\" seed=\"7\">\n<physics " + physics +
         "/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n<pose xyz=\"0 0 2\"/>\n" +
         plugins + "\n</vehicle>\n</world>\n";
}

TEST(PluginLoader, LoadsBuiltInPluginWithDescriptor) {
  PluginLoader loader(testing::TestSearchPath());
  const auto lib = loader.Load(loader.Resolve("scripted_wrench", "/"));
  EXPECT_STREQ(lib->desc->name, "scripted_wrench");
  EXPECT_EQ(lib->desc->kind, FATHOM_KIND_CONTROLLER);
  EXPECT_EQ(lib->desc->abi_version, FATHOM_ABI_VERSION);
  EXPECT_EQ(FATHOM_ABI_VERSION, 3u);
  EXPECT_GT(lib->desc->num_params, 10);
  // Every version-2 entry point is there.
  EXPECT_TRUE(lib->desc->reset && lib->desc->state_size && lib->desc->save_state && lib->desc->load_state);
  // Cached: loading again gives the same library.
  EXPECT_EQ(lib, loader.Load(loader.Resolve("scripted_wrench", "/")));
}

TEST(PluginLoader, RefusesAVersion1PluginSayingWhatToChange) {
  PluginLoader loader(std::vector<std::string>{});
  const std::string path = TestPlugin("test_abi_v1");
  const std::string msg = Catch([&] { loader.Load(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("ABI version 1,"), std::string::npos) << msg;
  EXPECT_NE(msg.find("void State(S& s)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Reset(uint64_t seed)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("state_size, save_state and load_state"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesAVersion2PluginSayingARebuildIsEnough) {
  PluginLoader loader(std::vector<std::string>{});
  const std::string path = TestPlugin("test_abi_v2");
  const std::string msg = Catch([&] { loader.Load(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("ABI version 2,"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stage evaluation"), std::string::npos) << msg;
  EXPECT_NE(msg.find("needs no source change"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesAbiVersionMismatchNamingTheFile) {
  PluginLoader loader(std::vector<std::string>{});
  const std::string path = TestPlugin("test_abi_mismatch");
  const std::string msg = Catch([&] { loader.Load(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("ABI version 42"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rebuild"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesDescriptorSizeMismatch) {
  PluginLoader loader(std::vector<std::string>{});
  const std::string path = TestPlugin("test_size_mismatch");
  const std::string msg = Catch([&] { loader.Load(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("bytes"), std::string::npos) << msg;
}

TEST(PluginLoader, RefusesLibraryWithoutEntrySymbol) {
  PluginLoader loader(std::vector<std::string>{});
  const std::string path = TestPlugin("test_no_entry");
  const std::string msg = Catch([&] { loader.Load(path); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("fathom_plugin_entry"), std::string::npos) << msg;
}

TEST(PluginLoader, UnknownPluginListsTheSearchPath) {
  PluginLoader loader({"/nonexistent/a", "/nonexistent/b"});
  const std::string msg = Catch([&] { loader.Resolve("no_such_plugin", "/"); });
  EXPECT_NE(msg.find("no plugin 'no_such_plugin'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/nonexistent/a"), std::string::npos) << msg;
  EXPECT_NE(msg.find("FATHOM_PLUGIN_PATH"), std::string::npos) << msg;
}

TEST(PluginLoader, MismatchedPluginInWorldGivesFileAndLine) {
  const std::string msg =
      Catch([&] { BuildWorld(World("<plugin file=\"" + TestPlugin("test_abi_mismatch") + "\"/>")); });
  EXPECT_NE(msg.find("world.world:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("ABI version"), std::string::npos) << msg;
}

TEST(PluginHost, TwoOwnersOfOneDofIsALoadError) {
  const std::string msg = Catch([&] {
    BuildWorld(World("<plugin file=\"scripted_wrench\"><constant wrench=\"1 0 0 0 0 0\"/></plugin>\n"
                     "<plugin file=\"test_constant_ctrl\" Z=\"1\"/>"));
  });
  EXPECT_NE(msg.find("both own DOF Z"), std::string::npos) << msg;
  EXPECT_NE(msg.find("world.world:6:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("(line 5)"), std::string::npos) << msg;
}

// A fuzz finding (fuzz_world, fuzz_plugin_params): one controller naming a
// DOF twice read the owner table as if another plugin owned it, indexing the
// vehicle's plugin list one past its end (a crash, or a use after free). It is
// a load error naming the DOF, for the first plugin and after others alike.
TEST(PluginHost, ADofNamedTwiceByOneControllerIsALoadError) {
  for (const std::string dofs : {"u u", "all yaw", "z roll z"}) {
    for (const std::string before : {std::string(), std::string("<plugin file=\"state_sensor\"/>\n")}) {
      const std::string msg = Catch([&] {
        BuildWorld(World(before + "<plugin file=\"scripted_wrench\" dofs=\"" + dofs + "\"/>"));
      });
      EXPECT_NE(msg.find("twice"), std::string::npos) << dofs << ": " << msg;
      EXPECT_NE(msg.find(before.empty() ? "world.world:5:" : "world.world:6:"), std::string::npos) << msg;
    }
  }
}

// A controller whose output is nonzero on a DOF it does not own (dofs="z"
// but it computes surge and yaw) is warned about once, naming the world file
// and line, the plugin, the DOFs and values, and the dofs="..." that fixes it;
// the vehicle still gets only the owned DOF.
TEST(PluginHost, OutputOnADofNotOwnedWarnsOnceWithTheFix) {
  auto b = BuildWorld(World("<plugin file=\"test_constant_ctrl\" dofs=\"z\" X=\"30\" Z=\"2\" N=\"-1.5\"/>"));
  ::testing::internal::CaptureStderr();
  for (int k = 0; k < 50; ++k) b.sim->Step();
  const std::string err = ::testing::internal::GetCapturedStderr();
  const std::string expected =
      "fathom: warning: " + b.sim->spec().path + ":5: plugin 'test_constant_ctrl' of vehicle 'rov' computes surge force X (u) = "
      "30, yaw moment N (yaw) = -1.5 at t=0 s, but it owns only dofs=\"z\", so this never reaches the vehicle. To "
      "apply it, give the controller those DOFs: dofs=\"z u yaw\" (each DOF has one controller; take them from "
      "another one if it owns them)\n";
  EXPECT_EQ(err, expected);
  const double* tau = b.sim->signal(0, "tau");
  EXPECT_EQ(tau[0], 0.0);
  EXPECT_EQ(tau[2], 2.0);
  EXPECT_EQ(tau[5], 0.0);
  // A controller that writes only what it owns says nothing.
  auto quiet = BuildWorld(World("<plugin file=\"test_constant_ctrl\" dofs=\"z yaw\" Z=\"2\" N=\"-1.5\"/>"));
  ::testing::internal::CaptureStderr();
  for (int k = 0; k < 50; ++k) quiet.sim->Step();
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
}

TEST(PluginHost, ControllersShareAVehicleByDof) {
  auto b = BuildWorld(World(
      "<plugin file=\"scripted_wrench\" dofs=\"u v yaw\"><constant wrench=\"1 2 3 4 5 6\"/></plugin>\n"
      "<plugin file=\"test_constant_ctrl\" X=\"100\" Z=\"-7\" K=\"0.5\"/>\n"
      "<plugin file=\"test_constant_ctrl\" name=\"pitcher\" dofs=\"pitch\" M=\"0.25\"/>"));
  b.sim->Step();
  const double* tau = b.sim->signal(0, "tau");
  ASSERT_NE(tau, nullptr);
  EXPECT_EQ(tau[0], 1.0);   // scripted owns u
  EXPECT_EQ(tau[1], 2.0);   // and v
  EXPECT_EQ(tau[2], -7.0);  // constant_ctrl owns z by default; its X=100 is ignored
  EXPECT_EQ(tau[3], 0.0);   // roll: nobody
  EXPECT_EQ(tau[4], 0.25);  // pitcher
  EXPECT_EQ(tau[5], 6.0);
}

TEST(PluginHost, UnknownParameterSuggestsTheNearMiss) {
  const std::string msg = Catch([&] { BuildWorld(World("<plugin file=\"test_constant_ctrl\" Zz=\"1\"/>")); });
  EXPECT_NE(msg.find("world.world:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown parameter 'Zz'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'Z'"), std::string::npos) << msg;
}

TEST(PluginHost, WrongParameterTypeNamesKeyAndLine) {
  const std::string msg =
      Catch([&] { BuildWorld(World("<plugin file=\"test_probe\"\n wrench=\"1 2 3\"/>")); });
  EXPECT_NE(msg.find("world.world:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'wrench'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 6 numbers"), std::string::npos) << msg;
}

TEST(PluginHost, ConfigureRejectionNamesPluginAndLine) {
  const std::string msg = Catch([&] { BuildWorld(World("<plugin file=\"test_probe\" reject=\"true\"/>")); });
  EXPECT_NE(msg.find("world.world:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("plugin 'test_probe'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("rejected on purpose"), std::string::npos) << msg;
}

TEST(PluginHost, DofsOnANonControllerIsAnError) {
  const std::string msg = Catch([&] { BuildWorld(World("<plugin file=\"test_probe\" dofs=\"u\"/>")); });
  EXPECT_NE(msg.find("dofs= is for controllers"), std::string::npos) << msg;
}

TEST(PluginHost, UnknownDofNameSuggests) {
  const std::string msg =
      Catch([&] { BuildWorld(World("<plugin file=\"test_constant_ctrl\" dofs=\"yew\"/>")); });
  EXPECT_NE(msg.find("unknown DOF 'yew'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'yaw'"), std::string::npos) << msg;
}

TEST(PluginHost, StepFailureStopsTheRunWithTime) {
  auto b = BuildWorld(World("<plugin file=\"test_probe\" fail_at=\"0.25\"/>"));
  const std::string msg = Catch([&] { b.sim->Run(); });
  EXPECT_NE(msg.find("failed at t=0.25"), std::string::npos) << msg;
  EXPECT_NE(msg.find("failing on purpose"), std::string::npos) << msg;
}

TEST(PluginHost, PluginRunsAtItsRateWithZeroOrderHold) {
  // 1 s at 1 kHz physics: a 10 Hz plugin steps at t = 0, 0.1, ..., 1.0 (the
  // phases also run at the final time, for its log row).
  auto b = BuildWorld(World("<plugin file=\"test_probe\" rate=\"10\"/>"));
  b.sim->Run();
  EXPECT_EQ(b.sim->metrics().at("rov").at("test_probe").at("steps"), 11.0);
  auto c = BuildWorld(World("<plugin file=\"test_probe\"/>"));
  c.sim->Run();
  EXPECT_EQ(c.sim->metrics().at("rov").at("test_probe").at("steps"), 1001.0);
}

TEST(PluginHost, ControllerHoldsItsOutputBetweenUpdates) {
  // A 10 Hz sine controller: tau changes only every 100 physics steps.
  auto b = BuildWorld(World(
      "<plugin file=\"scripted_wrench\" rate=\"10\"><sine amplitude=\"1 0 0 0 0 0\" frequency=\"0.3\"/></plugin>"));
  std::vector<double> taus;
  for (int i = 0; i < 250; ++i) {
    b.sim->Step();
    taus.push_back(b.sim->signal(0, "tau")[0]);
  }
  for (int i = 0; i < 100; ++i) EXPECT_EQ(taus[i], taus[0]);
  EXPECT_NE(taus[100], taus[99]);
  EXPECT_DOUBLE_EQ(taus[100], std::sin(2 * M_PI * 0.3 * 0.1));
  for (int i = 101; i < 200; ++i) EXPECT_EQ(taus[i], taus[100]);
}

TEST(PluginHost, LinksAndLogColumnsReachPlugins) {
  auto b = BuildWorld(World("<plugin file=\"test_probe\" link=\"thruster1\"/>"));
  const auto cols = b.sim->log_columns(0);
  ASSERT_GE(cols.size(), 21u);
  EXPECT_EQ(cols[cols.size() - 2], "probe_count");
  EXPECT_EQ(cols.back(), "probe_link_x");
  const std::string msg = Catch([&] { BuildWorld(World("<plugin file=\"test_probe\" link=\"thruster9\"/>")); });
  EXPECT_NE(msg.find("no link 'thruster9'"), std::string::npos) << msg;
}

TEST(PluginHost, APluginReadingTheSeedWithoutResetSeedIsRefused) {
  const std::string msg = Catch([&] { BuildWorld(World("<plugin file=\"" + TestPlugin("test_seed_no_reset") + "\"/>")); });
  EXPECT_NE(msg.find("world.world:5:"), std::string::npos) << msg;
  EXPECT_NE(msg.find("host.seed()"), std::string::npos) << msg;
  EXPECT_NE(msg.find("Reset(uint64_t seed)"), std::string::npos) << msg;
}

TEST(PluginHost, AResetGivesPluginsTheNewSeedsAndTheirConfiguredState) {
  const auto metrics_of = [](Simulation& sim) { return sim.metrics().at("rov").at("test_probe"); };
  auto seven = BuildWorld(World("<plugin file=\"test_probe\"/>"), {{"seed", "7"}});
  seven.sim->Run();
  auto b = BuildWorld(World("<plugin file=\"test_probe\"/>"), {{"seed", "3"}});
  for (int i = 0; i < 400; ++i) b.sim->Step();
  b.sim->Reset(7);
  b.sim->Run();
  // seed_mod follows the new per-instance seed; the step count starts again from 0.
  EXPECT_EQ(metrics_of(*b.sim), metrics_of(*seven.sim));
  EXPECT_EQ(metrics_of(*b.sim).at("steps"), 1001.0);
}

TEST(PluginHost, SeedsAreStablePerInstanceAndDifferBetweenInstances) {
  const auto seed_of = [](const std::string& plugins, const std::string& who, uint64_t world_seed) {
    auto b = BuildWorld(World(plugins), {{"seed", std::to_string(world_seed)}});
    b.sim->Run();
    return b.sim->metrics().at("rov").at(who).at("seed_mod");
  };
  const std::string two =
      "<plugin file=\"test_probe\" name=\"a\"/><plugin file=\"test_probe\" name=\"b\" column=\"b_count\"/>";
  EXPECT_EQ(seed_of(two, "a", 7), seed_of(two, "a", 7));
  EXPECT_NE(seed_of(two, "a", 7), seed_of(two, "b", 7));
  EXPECT_NE(seed_of(two, "a", 7), seed_of(two, "a", 8));
  // Adding another plugin does not change an instance's stream.
  EXPECT_EQ(seed_of("<plugin file=\"test_probe\" name=\"a\"/>", "a", 7), seed_of(two, "a", 7));
}

TEST(PluginHost, TwoPluginsCannotTakeTheSameLogColumn) {
  const std::string msg = Catch([&] {
    BuildWorld(World("<plugin file=\"test_probe\" name=\"a\"/><plugin file=\"test_probe\" name=\"b\"/>"));
  });
  EXPECT_NE(msg.find("plugin 'b'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("log column 'probe_count' is already taken"), std::string::npos) << msg;
}

TEST(PluginHost, ControllersAndThrustersWithoutAnAllocatorIsAnError) {
  // tau would never reach the thrusters: refuse instead of running open loop.
  const std::string msg = Catch([&] {
    BuildWorld(World("<plugin file=\"test_constant_ctrl\" Z=\"1\"/><plugin file=\"thrusters\"/>"));
  });
  EXPECT_NE(msg.find("no allocator"), std::string::npos) << msg;
  EXPECT_NE(msg.find("world.world:3:"), std::string::npos) << msg;
}

TEST(PluginHost, PluginsLearnTheirPeriodAtConfigure) {
  auto b = BuildWorld(World("<plugin file=\"test_probe\" rate=\"50\" name=\"slow\"/>"
                            "<plugin file=\"test_probe\" name=\"fast\" column=\"fast_count\"/>"));
  b.sim->Run();
  EXPECT_EQ(b.sim->metrics().at("rov").at("slow").at("period"), 0.02);
  EXPECT_EQ(b.sim->metrics().at("rov").at("fast").at("period"), 0.001);
}

TEST(PluginHost, TwoWorldsInOneProcessDoNotInterfere) {
  const std::string w =
      World("<plugin file=\"scripted_wrench\"><sine amplitude=\"3 1 0 0 0 0.2\" frequency=\"0.5\"/></plugin>");
  auto a = BuildWorld(w);
  auto b = BuildWorld(w);
  auto c = BuildWorld(w);
  // Interleave a and b; c runs alone. All three must agree bit for bit.
  for (int i = 0; i < 1000; ++i) {
    a.sim->Step();
    b.sim->Step();
  }
  for (int i = 0; i < 1000; ++i) c.sim->Step();
  for (int k = 0; k < 12; ++k) {
    EXPECT_EQ(a.sim->state(0)[k], c.sim->state(0)[k]) << k;
    EXPECT_EQ(b.sim->state(0)[k], c.sim->state(0)[k]) << k;
  }
}

TEST(PluginHost, AddedMassFromAPluginEntersTheSolve) {
  // Pure surge force X on m = 11.5 kg plus 8.5 kg isotropic added mass: u = X t / 20.
  auto b = BuildWorld(World("<plugin file=\"test_probe\" wrench=\"10 0 0 0 0 0\" added_mass=\"8.5\"/>"));
  b.sim->Run();
  EXPECT_NEAR(b.sim->state(0)[FATHOM_U], 10.0 * 1.0 / 20.0, 1e-12);
  EXPECT_NEAR(b.sim->state(0)[FATHOM_X], 0.5 * 10.0 / 20.0 * 1.0, 0.5 * 10.0 / 20.0 * 1e-3 * 1.001);
}

}  // namespace
}  // namespace fathom
