// Physics step cost: fathom worlds against a bare Bullet step measured in the
// same run (the machines are shared and noisy; ratios travel, seconds do not).
//   build/bin/bench_step --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
// Counters: steps_per_s, and x_bare_bullet = (fathom ns/step) / (bare Bullet ns/step).
#include <benchmark/benchmark.h>
#include <btBulletDynamicsCommon.h>

#include <chrono>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

namespace {

// One box body in an empty double-precision world, a force applied every step:
// the least a rigid-body step can cost.
struct BareBullet {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  btBoxShape shape{btVector3(0.23, 0.29, 0.13)};
  std::unique_ptr<btRigidBody> body;
  BareBullet() {
    world.setGravity(btVector3(0, 0, 0));
    btRigidBody::btRigidBodyConstructionInfo info(11.5, nullptr, &shape, btVector3(0.21, 0.245, 0.245));
    body = std::make_unique<btRigidBody>(info);
    body->setActivationState(DISABLE_DEACTIVATION);
    world.addRigidBody(body.get());
  }
  ~BareBullet() { world.removeRigidBody(body.get()); }
  void Step() {
    body->applyCentralForce(btVector3(1, 0, 0));
    body->applyTorque(btVector3(0, 0, 0.01));
    world.stepSimulation(0.001, 0);
  }
};

double BareBulletNsPerStep() {
  static const double ns = [] {
    BareBullet b;
    for (int i = 0; i < 20000; ++i) b.Step();
    const auto t0 = std::chrono::steady_clock::now();
    const int n = 200000;
    for (int i = 0; i < n; ++i) b.Step();
    return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / n;
  }();
  return ns;
}

void BM_BareBulletStep(benchmark::State& state) {
  BareBullet b;
  for (auto _ : state) b.Step();
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareBulletStep);

std::string ReadWorld(const std::string& rel) {
  std::ifstream in(std::string(FATHOM_SOURCE_DIR) + "/" + rel);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Steps a world (duration set very long so it never ends inside the timing loop).
void StepWorld(benchmark::State& state, const std::string& world_file, const std::string& xml_override = "",
               const std::string& integrator = "rk4") {
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  const std::string path = std::string(FATHOM_SOURCE_DIR) + "/" + world_file;
  const std::vector<fathom::SetOverride> sets = {{"physics.duration", "1e6"}, {"physics.integrator", integrator}};
  fathom::WorldSpec spec = xml_override.empty() ? fathom::LoadWorldFile(path, sets)
                                                : fathom::LoadWorldString(xml_override, path, {{"physics.integrator", integrator}});
  fathom::Simulation sim(spec, &loader);
  for (int i = 0; i < 2000; ++i) sim.Step();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) sim.Step();
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / state.iterations();
  state.counters["steps_per_s"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["x_bare_bullet"] = ns / BareBulletNsPerStep();
}

// The default world: BlueROV2 Heavy, scripted wrench, hydrodynamics, restoring.
void BM_DefaultWorldStep(benchmark::State& state) { StepWorld(state, "worlds/default.world"); }
BENCHMARK(BM_DefaultWorldStep);
// The same with integrator="euler" (Bullet's step): RK4's cost is the ratio of the two.
void BM_DefaultWorldStepEuler(benchmark::State& state) { StepWorld(state, "worlds/default.world", "", "euler"); }
BENCHMARK(BM_DefaultWorldStepEuler);
// The thesis lawnmower mission (guidance, improved SMC, QP allocation, eight
// thrusters, sensor noise, metrics), both integrators.
void BM_LawnmowerStep(benchmark::State& state) { StepWorld(state, "worlds/thesis/e6_lawnmower_u0p3_smc.world"); }
BENCHMARK(BM_LawnmowerStep);
void BM_LawnmowerStepEuler(benchmark::State& state) {
  StepWorld(state, "worlds/thesis/e6_lawnmower_u0p3_smc.world", "", "euler");
}
BENCHMARK(BM_LawnmowerStepEuler);

// The same vehicle with no environment plugins: the host's own cost (state
// conversion, 6x6 solve, phases, bus).
void BM_RigidBodyOnlyStep(benchmark::State& state) {
  const std::string xml = R"(<world name="rb"><physics step="0.001" duration="1e6"/>
    <vehicle name="rov" model="../models/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="scripted_wrench"><constant wrench="1 0 0 0 0 0.01"/></plugin>
    </vehicle></world>)";
  StepWorld(state, "worlds/default.world", xml);
}
BENCHMARK(BM_RigidBodyOnlyStep);

// Reset, clone and save/restore of the closed-loop world's running state
// (what a vector environment or a sweep does between episodes), each with its
// ratio to one bare Bullet step.
fathom::Simulation ClosedLoop(fathom::PluginLoader* loader) {
  return fathom::Simulation(
      fathom::LoadWorldFile(std::string(FATHOM_SOURCE_DIR) + "/worlds/bluerov_closed_loop.world", {}), loader);
}
void Report(benchmark::State& state, std::chrono::steady_clock::time_point t0) {
  const double ns =
      std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / state.iterations();
  state.counters["x_bare_bullet"] = ns / BareBulletNsPerStep();
}
void BM_ClosedLoopReset(benchmark::State& state) {
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  fathom::Simulation sim = ClosedLoop(&loader);
  uint64_t seed = 1;
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) sim.Reset(++seed);
  Report(state, t0);
}
BENCHMARK(BM_ClosedLoopReset);
void BM_ClosedLoopClone(benchmark::State& state) {
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  fathom::Simulation sim = ClosedLoop(&loader);
  for (int i = 0; i < 2000; ++i) sim.Step();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) benchmark::DoNotOptimize(sim.Clone());
  Report(state, t0);
}
BENCHMARK(BM_ClosedLoopClone);
void BM_ClosedLoopSaveRestore(benchmark::State& state) {
  fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
  fathom::Simulation sim = ClosedLoop(&loader);
  for (int i = 0; i < 2000; ++i) sim.Step();
  const auto t0 = std::chrono::steady_clock::now();
  for (auto _ : state) sim.RestoreState(sim.SaveState());
  state.counters["state_bytes"] = static_cast<double>(sim.SaveState().size());
  Report(state, t0);
}
BENCHMARK(BM_ClosedLoopSaveRestore);

}  // namespace

BENCHMARK_MAIN();
