// The vector environment's C++ core (python/src/vector_env.h) without Python:
// BlueROV2 Heavy with hydrodynamics, restoring and eight thrusters with rotor
// dynamics (worlds/python/rov_thrusters.world), thrust actions at 10 Hz, N
// envs on 1 or 2 threads, at the world's 20 ms RK4 step (within 0.1 % of the
// reference with thruster dynamics: test_integrator). Counters: vehicle_steps/s (physics steps x envs per
// wall second) and rtf (simulated vehicle-seconds per wall second).
//   build/bin/bench_vector_env [--benchmark_min_time=2]
//   FATHOM_BENCH_STEP=0.005 build/bin/bench_vector_env   (another physics step)
// The Python side, Python's share of a step and the plugin profile:
// bench/bench_vector_env.py.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <random>
#include <string>

#include "python/src/vector_env.h"

namespace {

void BM_VectorEnv(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const int threads = static_cast<int>(state.range(1));
  fathom::Overrides o{{"physics.duration", "100000"}};  // no env reaches the world's end during a measurement
  if (const char* step = std::getenv("FATHOM_BENCH_STEP")) o.push_back({"physics.step", step});
  fathom::VectorEnvCore env(std::string(FATHOM_SOURCE_DIR) + "/worlds/python/rov_thrusters.world", o, n, "",
                            "thrust", {true, true, true, true, true, true}, 10.0, threads, false);
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> u(-20.0, 20.0);
  for (int i = 0; i < n * env.action_dim(); ++i) env.actions()[i] = u(rng);
  env.Step();
  for (auto _ : state) env.Step();
  const double steps = static_cast<double>(state.iterations()) * static_cast<double>(env.period()) * n;
  state.counters["vehicle_steps/s"] = benchmark::Counter(steps, benchmark::Counter::kIsRate);
  state.counters["rtf"] = benchmark::Counter(steps * env.dt(), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_VectorEnv)
    ->ArgsProduct({{1, 64, 256, 1024}, {1, 2}})
    ->ArgNames({"N", "threads"})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
