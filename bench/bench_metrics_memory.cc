// The metrics plugin's memory over a 24-hour simulated mission: a BlueROV2
// Heavy given a depth step at t = 1 s that it never follows (no thrusters, no
// forces), so the step response stays open for the whole day, the case that
// grew ~31 KB per simulated second before the step analysis streamed.
//   build/bin/bench_metrics_memory
// Counters: the run's saved state (every plugin's running state, bytes) and the
// process's resident memory (VmRSS, kB) after 1 h, 6 h and 24 h of simulated
// time, and their 24 h / 1 h ratios (1.0 = flat). The 1 h figures are the
// baseline, measured in the same run. Physics step 0.1 s (864,000 steps), so
// the day takes seconds; the plugin samples every step either way.
#include <benchmark/benchmark.h>

#include <fstream>
#include <string>

#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

namespace {

double ResidentKb() {
  std::ifstream in("/proc/self/status");
  std::string key;
  double kb = 0;
  while (in >> key) {
    if (key == "VmRSS:") {
      in >> kb;
      break;
    }
    std::getline(in, key);
  }
  return kb;
}

void BM_Metrics24hMission(benchmark::State& state) {
  const std::string xml = std::string(R"(<world name="day" seed="1">
    <physics step="0.1" duration="86400"/>
    <vehicle name="rov" model=")") + FATHOM_SOURCE_DIR + R"(/models/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="references"><step at="0" z="0"/><step at="1" z="5"/></plugin>
      <plugin file="metrics" refs="z yaw u"/>
    </vehicle></world>)";
  for (auto _ : state) {
    fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
    fathom::Simulation sim(fathom::LoadWorldString(xml, "day.world", {}), &loader);
    double state_1h = 0, state_6h = 0, state_24h = 0, rss_1h = 0, rss_6h = 0, rss_24h = 0;
    const uint64_t per_hour = 36000;  // steps of 0.1 s
    // The last checkpoint is the step before the end (the step is still open; the run's end closes it).
    for (uint64_t k = 1; sim.Step(); ++k) {
      if (k == per_hour) state_1h = static_cast<double>(sim.SaveState().size()), rss_1h = ResidentKb();
      if (k == 6 * per_hour) state_6h = static_cast<double>(sim.SaveState().size()), rss_6h = ResidentKb();
      if (k == 24 * per_hour) state_24h = static_cast<double>(sim.SaveState().size()), rss_24h = ResidentKb();
    }
    state.counters["state_B_1h"] = state_1h;
    state.counters["state_B_6h"] = state_6h;
    state.counters["state_B_24h"] = state_24h;
    state.counters["state_24h_over_1h"] = state_24h / state_1h;
    state.counters["rss_kB_1h"] = rss_1h;
    state.counters["rss_kB_6h"] = rss_6h;
    state.counters["rss_kB_24h"] = rss_24h;
    state.counters["rss_24h_over_1h"] = rss_24h / rss_1h;
    state.counters["sim_s"] = sim.time();
  }
}
BENCHMARK(BM_Metrics24hMission)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
