// One model, many states: a reset run, a clone, and a run saved mid-way and
// restored (into itself or into another state of the same model) write the
// same log rows, byte for byte, as a fresh run of the world. Checked on worlds
// that together use every built-in plugin: sensors with noise and dead
// reckoning, guidance, PID and both SMCs, static and QP allocation, thrusters
// with rotor dynamics and delay, hydrodynamics, restoring at the surface,
// Gauss-Markov current, disturbances, scripted PRBS, metrics.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <map>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "sim/error.h"
#include "sim/model.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;
using testing::Catch;
using testing::ReadFile;
using testing::SourceDir;
using testing::TempDir;

// Every vehicle's CSV text, in vehicle order.
using Logs = std::vector<std::string>;

Logs ReadLogs(const Simulation& sim, const std::string& dir) {
  Logs out;
  for (int i = 0; i < sim.num_vehicles(); ++i)
    out.push_back(ReadFile((fs::path(dir) / (sim.vehicle_name(i) + ".csv")).string()));
  return out;
}

// Runs `sim` from where it is to the end with fresh logs in a new folder.
Logs RunLogged(Simulation& sim) {
  const std::string dir = TempDir("fathom_state");
  sim.OpenLogs(dir);
  sim.Run();
  sim.FlushLogs();
  Logs logs = ReadLogs(sim, dir);
  sim.Reset(sim.seed());  // closes the logs before the folder goes
  fs::remove_all(dir);
  return logs;
}

// The header line and the rows from row `first` on (0 = the row at t = 0).
std::string Tail(const std::string& csv, size_t first) {
  size_t pos = csv.find('\n') + 1;
  const std::string header = csv.substr(0, pos);
  for (size_t i = 0; i < first; ++i) pos = csv.find('\n', pos) + 1;
  return header + csv.substr(pos);
}

size_t Rows(const std::string& csv) {
  size_t n = 0;
  for (char c : csv) n += c == '\n';
  return n - 1;
}

// Metrics maps equal value for value, bit for bit (NaN included: a metric
// that is undefined in one run is undefined in the other).
using Metrics = std::map<std::string, std::map<std::string, std::map<std::string, double>>>;
void ExpectSameMetrics(const Metrics& a, const Metrics& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [scope, plugins] : a) {
    ASSERT_TRUE(b.count(scope)) << scope;
    ASSERT_EQ(plugins.size(), b.at(scope).size()) << scope;
    for (const auto& [plugin, values] : plugins) {
      const auto& other = b.at(scope).at(plugin);
      ASSERT_EQ(values.size(), other.size()) << scope << "/" << plugin;
      for (const auto& [name, v] : values) {
        ASSERT_TRUE(other.count(name)) << name;
        const double w = other.at(name);
        EXPECT_EQ(std::memcmp(&v, &w, sizeof v), 0) << scope << "/" << plugin << "/" << name << ": " << v << " vs " << w;
      }
    }
  }
}

struct Case {
  std::string world;      // relative to the source tree, or inline XML
  double duration;        // s
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.world.substr(0, c.world.find('\n')) << ", " << c.duration << " s"; }

class ModelState : public ::testing::TestWithParam<Case> {
 protected:
  void SetUp() override {
    loader_ = std::make_unique<PluginLoader>(testing::TestSearchPath());
    const Case& c = GetParam();
    const std::vector<SetOverride> sets = {{"physics.duration", std::to_string(c.duration)}};
    WorldSpec spec;
    if (c.world.rfind("<world", 0) == 0) {
      const std::string path = testing::WriteWorld(c.world);
      spec = LoadWorldFile(path, sets);
      fs::remove_all(fs::path(path).parent_path());
    } else {
      spec = LoadWorldFile(SourceDir() + "/" + c.world, sets);
    }
    model_ = Model::Compile(spec, loader_.get());
  }
  // A fresh run's logs with world seed `seed`.
  Logs Fresh(uint64_t seed) {
    Simulation sim(model_, seed);
    return RunLogged(sim);
  }
  std::unique_ptr<PluginLoader> loader_;
  std::shared_ptr<const Model> model_;
};

TEST_P(ModelState, ResetThenRerunGivesTheFreshLog) {
  const uint64_t seed = model_->spec().seed;
  const Logs fresh = Fresh(seed);
  ASSERT_FALSE(fresh.empty());
  EXPECT_GT(Rows(fresh[0]), 100u);
  Simulation sim(model_);
  sim.Run();  // an episode to the end, metrics reported
  sim.Reset(seed);
  EXPECT_EQ(sim.step_count(), 0u);
  EXPECT_TRUE(sim.metrics().empty());
  EXPECT_EQ(RunLogged(sim), fresh);
  // Reset half-way through a run too.
  for (int i = 0; i < 1234; ++i) sim.Step();
  sim.Reset(seed);
  EXPECT_EQ(RunLogged(sim), fresh);
}

TEST_P(ModelState, ResetToAnotherSeedGivesThatSeedsFreshRun) {
  const Logs fresh7 = Fresh(7);
  Simulation sim(model_, 3);
  for (int i = 0; i < 2000; ++i) sim.Step();
  sim.Reset(7);
  EXPECT_EQ(sim.seed(), 7u);
  EXPECT_EQ(RunLogged(sim), fresh7);
}

TEST_P(ModelState, CloneThenRunContinuesLikeTheOriginal) {
  const Logs fresh = Fresh(model_->spec().seed);
  Simulation sim(model_);
  const uint64_t mid = model_->total_steps() / 2 + 7;  // not on a log row
  for (uint64_t i = 0; i < mid; ++i) sim.Step();
  std::unique_ptr<Simulation> clone = sim.Clone();
  EXPECT_EQ(clone->step_count(), mid);
  const Logs original_tail = RunLogged(sim);  // the original goes on, unaffected by the clone
  const Logs clone_tail = RunLogged(*clone);
  const size_t first_row = (mid + model_->log_period() - 1) / model_->log_period();
  ASSERT_EQ(clone_tail.size(), fresh.size());
  for (size_t v = 0; v < fresh.size(); ++v) {
    EXPECT_EQ(clone_tail[v], Tail(fresh[v], first_row)) << "vehicle " << v;
    EXPECT_EQ(original_tail[v], Tail(fresh[v], first_row)) << "vehicle " << v;
  }
}

TEST_P(ModelState, SaveMidRunRestoreAndContinueGivesTheFreshTail) {
  const Logs fresh = Fresh(model_->spec().seed);
  Simulation sim(model_);
  const uint64_t mid = model_->total_steps() / 3 + 3;
  for (uint64_t i = 0; i < mid; ++i) sim.Step();
  const std::vector<unsigned char> saved = sim.SaveState();
  const size_t first_row = (mid + model_->log_period() - 1) / model_->log_period();

  // Into another state of the same model (a different seed until restored).
  Simulation other(model_, 99);
  for (int i = 0; i < 500; ++i) other.Step();
  other.RestoreState(saved);
  EXPECT_EQ(other.seed(), model_->spec().seed);
  const Logs other_tail = RunLogged(other);
  // Into itself, after running on past the save (rewind).
  for (int i = 0; i < 3000; ++i) sim.Step();
  sim.RestoreState(saved);
  const Logs self_tail = RunLogged(sim);
  for (size_t v = 0; v < fresh.size(); ++v) {
    EXPECT_EQ(other_tail[v], Tail(fresh[v], first_row)) << "vehicle " << v;
    EXPECT_EQ(self_tail[v], Tail(fresh[v], first_row)) << "vehicle " << v;
  }
  // Saving twice gives the same bytes; so does saving a restored state.
  EXPECT_EQ(sim.SaveState(), sim.SaveState());
  sim.RestoreState(saved);
  EXPECT_EQ(sim.SaveState(), saved);
}

TEST_P(ModelState, MetricsOfAResetOrClonedRunEqualTheFreshRun) {
  Simulation fresh(model_);
  fresh.Run();
  Simulation sim(model_);
  for (int i = 0; i < 777; ++i) sim.Step();
  std::unique_ptr<Simulation> clone = sim.Clone();
  clone->Run();
  sim.Run();
  ExpectSameMetrics(clone->metrics(), fresh.metrics());
  ExpectSameMetrics(sim.metrics(), fresh.metrics());
  sim.Reset();
  sim.Run();
  ExpectSameMetrics(sim.metrics(), fresh.metrics());
}

const char* const kCurrentLosWorld = R"(<world name="current_los" seed="5">
  <physics step="0.002" duration="60"/>
  <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
    <pose xyz="0 -3 0.05" rpy="0.2 0 0.3"/>
    <plugin file="state_sensor" rate="50"><power all="1e-4"/></plugin>
    <plugin file="references" rate="10"><step at="0" u="0.5" v="0" z="1" roll="0" pitch="0"/></plugin>
    <plugin file="los" rate="10" lookahead="3">
      <path depth="1"><line start="0 0" end="60 0"/></path><speed u="0.5"/>
    </plugin>
    <plugin file="smc_simple" rate="10" dofs="u v yaw" vehicle="bluerov2_heavy"/>
    <plugin file="pid" rate="10" dofs="z roll pitch">
      <depth kp="40" ki="4" kd="40" max_integral="5"/><roll kp="5" kd="2"/><pitch kp="5" kd="2"/>
    </plugin>
    <plugin file="static_allocation" saturation="scale"/>
    <plugin file="thrusters" command="thrust" dynamics="first_order" time_constant="0.1" delay="0.05"/>
    <plugin file="hydrodynamics"/>
    <plugin file="restoring"/>
    <plugin file="metrics"/>
  </vehicle>
  <vehicle name="probe" model="@MODELS@/medusa/medusa.urdf">
    <pose xyz="10 10 0.5"/>
    <plugin file="scripted_wrench"><prbs amplitude="5 0 0 0 0 0" period="0.5"/><sine amplitude="0 0 0 0 0 1" frequency="0.2"/></plugin>
    <plugin file="hydrodynamics"/>
    <plugin file="restoring"/>
  </vehicle>
  <plugin file="current" speed="0.2" direction="0.5"><gauss_markov variable="direction" mu="0.1" sigma="0.05"/></plugin>
  <disturbance vehicle="rov" frame="body" from="10" to="20" wrench="0 5 0 0 0 1"/>
</world>)";

INSTANTIATE_TEST_SUITE_P(
    Worlds, ModelState,
    ::testing::Values(Case{"worlds/default.world", 20}, Case{"worlds/bluerov_closed_loop.world", 20},
                      Case{"worlds/thesis/e6_lawnmower_u0p3_smc.world", 30},
                      Case{"worlds/thesis/e8_circle_u0p3_pid.world", 30},
                      Case{"worlds/thesis/e1_medusa_improved.world", 30},
                      Case{"worlds/thesis/e5_disturbance_smc_eps0p9.world", 30},
                      Case{"worlds/thesis/e10_lawnmower_tank.world", 30},
                      Case{"worlds/sysid/bluerov_fossen6.world", 30}, Case{kCurrentLosWorld, 30}),
    [](const ::testing::TestParamInfo<Case>& info) {
      if (info.param.world.rfind("<world", 0) == 0) return std::string("current_los");
      std::string n = fs::path(info.param.world).stem().string();
      for (char& c : n)
        if (!isalnum(static_cast<unsigned char>(c))) c = '_';
      return n;
    });

// Bytes that are not a state of this model are refused, and the state stays.
TEST(ModelStateErrors, RestoreRefusesAnotherWorldTruncatedBytesAndGarbage) {
  PluginLoader loader(testing::TestSearchPath());
  const std::string dir = SourceDir() + "/worlds/";
  Simulation a(LoadWorldFile(dir + "default.world", {{"physics.duration", "5"}}), &loader);
  Simulation b(LoadWorldFile(dir + "bluerov_closed_loop.world", {{"physics.duration", "5"}}), &loader);
  for (int i = 0; i < 100; ++i) a.Step();
  const std::vector<unsigned char> before = a.SaveState();
  const std::vector<unsigned char> other = b.SaveState();

  std::string msg = Catch([&] { a.RestoreState(other); });
  EXPECT_NE(msg.find("another world"), std::string::npos) << msg;
  std::vector<unsigned char> cut(before.begin(), before.begin() + static_cast<long>(before.size() / 2));
  msg = Catch([&] { a.RestoreState(cut); });
  EXPECT_NE(msg.find("saved state"), std::string::npos) << msg;
  msg = Catch([&] { a.RestoreState({1, 2, 3}); });
  EXPECT_NE(msg.find("not a fathom simulation state"), std::string::npos) << msg;
  std::vector<unsigned char> longer = before;
  longer.push_back(0);
  msg = Catch([&] { a.RestoreState(longer); });
  EXPECT_NE(msg.find("saved state"), std::string::npos) << msg;
  EXPECT_EQ(a.SaveState(), before);
  EXPECT_EQ(a.step_count(), 100u);
}

// A model outlives the loader that compiled it: its libraries stay loaded.
TEST(ModelStateErrors, AModelKeepsItsPluginLibrariesLoaded) {
  std::shared_ptr<const Model> model;
  {
    PluginLoader loader(testing::TestSearchPath());
    model = Model::Compile(LoadWorldFile(SourceDir() + "/worlds/default.world", {{"physics.duration", "2"}}), &loader);
  }
  Simulation sim(model);
  sim.Run();
  EXPECT_EQ(sim.step_count(), model->total_steps() + 1);
}

}  // namespace
}  // namespace fathom
