#include "app/run_common.h"

#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include <fathom/marine/names.h>
#include <fathom/text.h>

#include "app/exit_codes.h"
#include "app/run_guard.h"
#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sim/world_loader.h"

#ifndef FATHOM_VERSION
#define FATHOM_VERSION "0.0.0"
#endif

namespace fathom {
namespace {

namespace fs = std::filesystem;

// The energy ledger (sim/energy_ledger.h), J.
nlohmann::ordered_json EnergyJson(const EnergyLedger& e, const std::string& vehicle, double step) {
  const auto num = [](double x) { return std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr); };
  double actuators = 0, disturbances = 0, damping = 0, conservative = 0;
  nlohmann::ordered_json work = nlohmann::ordered_json::object();
  for (size_t k = 0; k < e.sources().size(); ++k) {
    const EnergyLedger::Source& s = e.sources()[k];
    const double w = e.work(k);
    if (k == 0 || w != 0.0) work[s.name] = num(w);
    switch (s.role) {
      case EnergyLedger::Role::kActuators: actuators += w; break;
      case EnergyLedger::Role::kDamping: damping += w; break;
      case EnergyLedger::Role::kConservative: conservative += w; break;
      case EnergyLedger::Role::kDisturbance: disturbances += w; break;
    }
  }
  nlohmann::ordered_json j;
  j["kinetic_change"] = num(e.kinetic_change());
  j["potential_change"] = num(e.potential_change());
  j["actuator_work"] = num(actuators);
  j["disturbance_work"] = num(disturbances);
  j["hydrodynamic_dissipation"] = num(-damping);
  j["restoring_work"] = num(conservative);
  j["work"] = work;
  j["mismatch"] = num(e.mismatch());
  j["relative_mismatch"] = num(e.relative_mismatch());
  j["scale"] = num(e.scale());
  j["tolerance"] = EnergyLedger::kTolerance;
  j["balanced"] = e.ok();
  j["contact_steps"] = e.contact_steps();
  const std::string warning = e.Warning(vehicle, step);
  if (!warning.empty()) j["warning"] = warning;
  return j;
}

void WriteSummary(const std::string& dir, const Simulation& sim, const RunStats& stats, const std::string& status,
                  const std::string& message) {
  nlohmann::ordered_json j;
  const WorldSpec& w = sim.spec();
  j["fathom_version"] = FATHOM_VERSION;
  j["status"] = status;
  if (!message.empty()) j["message"] = message;
  j["world_file"] = w.path;
  j["world"] = w.name;
  j["seed"] = w.seed;
  j["physics_step"] = w.step;
  j["integrator"] = w.integrator == WorldSpec::Integrator::kRk4 ? "rk4" : "euler";
  j["simulated_seconds"] = GridTime(stats.steps, w.step);  // on the step grid: 71.35, not 71.35000000000001
  j["wall_seconds"] = stats.wall_time;
  j["physics_steps"] = stats.steps;
  j["real_time_factor"] = stats.wall_time > 0 ? stats.sim_time / stats.wall_time : 0.0;
  j["steps_per_second"] = stats.wall_time > 0 ? static_cast<double>(stats.steps) / stats.wall_time : 0.0;
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::object();
  for (int i = 0; i < sim.num_vehicles(); ++i) {
    nlohmann::ordered_json v;
    v["log"] = sim.vehicle_name(i) + ".csv";
    nlohmann::ordered_json fin;
    for (int k = 0; k < 12; ++k) {
      const double x = sim.state(i)[k];
      fin[marine::kStateNames[k]] = std::isfinite(x) ? nlohmann::ordered_json(x) : nlohmann::ordered_json(nullptr);
    }
    v["final_state"] = fin;
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    auto it = sim.metrics().find(sim.vehicle_name(i));
    if (it != sim.metrics().end())
      for (const auto& [plugin, values] : it->second)
        for (const auto& [name, value] : values)
          metrics[plugin][name] = std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
    v["metrics"] = metrics;
    v["energy"] = EnergyJson(sim.energy(i), sim.vehicle_name(i), w.step);
    vehicles[sim.vehicle_name(i)] = v;
  }
  j["vehicles"] = vehicles;
  auto wit = sim.metrics().find("world");
  if (wit != sim.metrics().end()) j["world_metrics"] = wit->second;
  // A crash never leaves half a summary.
  WriteFileAtomically(fs::path(dir) / "summary.json", j.dump(2) + "\n");
}

}  // namespace

const std::vector<OptionSpec>& RunOptionSpecs() {
  static const std::vector<OptionSpec> kOptions = {
      {"out", true, false, "run directory (default runs/<world-name>/)"},
      {"duration", true, false, "simulated seconds, overrides <physics duration>"},
      {"seed", true, false, "world seed, overrides <world seed>"},
      {"set", true, true, "override a world-file value: path=value (repeatable)"},
      {"quiet", false, false, "no progress line"},
      {"force", false, false, "replace an earlier run directory of fathom's (only one it made, only its files)"},
      {"allow-long", false, false, "run a world of more than 1e9 physics steps (refused without it)"},
      {"plugin-timeout", true, false, "stop when one plugin callback runs longer than this, s of wall time "
                                      "(default 10, 0 = no limit)"},
  };
  return kOptions;
}

RunSetup PrepareRun(const ParsedArgs& a, const std::string& command) {
  if (a.positionals.size() != 1)
    throw InputError(a.positionals.empty() ? "fathom " + command + ": missing the world file (usage: fathom " +
                                                 command + " WORLD [options])"
                                           : "fathom " + command + ": expected one world file, got " +
                                                 std::to_string(a.positionals.size()) + " arguments");
  std::vector<SetOverride> sets;
  if (a.Has("set"))
    for (const std::string& s : a.values.at("set")) sets.push_back(ParseSetOverride(s));
  RunSetup r;
  r.spec = LoadWorldFile(a.positionals[0], sets);
  if (a.Has("duration")) r.spec.duration = ParsePositiveSeconds("duration", a.Get("duration"));
  if (a.Has("seed")) r.spec.seed = ParseSeed(a.Get("seed"));
  r.dir = a.Has("out") ? fs::path(a.Get("out")) : fs::path("runs") / r.spec.name;
  if (r.dir.empty()) throw InputError("option --out: the path is empty: expected a run directory");
  {
    // A symbolic-link loop or an unreadable parent: say so here, not as a filesystem exception later.
    std::error_code ec;
    (void)fs::status(r.dir, ec);
    if (ec && ec != std::errc::no_such_file_or_directory)
      throw InputError("option --out " + r.dir.string() + ": cannot use it: " + ec.message());
  }
  r.force = a.Has("force");
  r.quiet = a.Has("quiet");
  r.allow_long = a.Has("allow-long");
  if (a.Has("plugin-timeout")) r.plugin_timeout = ParseOptionNumber("plugin-timeout", a.Get("plugin-timeout"), 0.0, 1e9);
  return r;
}

std::unique_ptr<RunDirectory> MakeRunDirectory(const Simulation& sim, const RunSetup& setup) {
  std::vector<fs::path> inputs = {sim.spec().path};
  for (const VehicleEntry& v : sim.model().vehicles()) inputs.emplace_back(v.spec.model);
  return std::make_unique<RunDirectory>(setup.dir, setup.force, "run", inputs);
}

void OpenRunLogs(Simulation& sim, RunDirectory& dir) {
  for (int i = 0; i < sim.num_vehicles(); ++i) dir.Register(sim.vehicle_name(i) + ".csv");
  dir.Register("summary.json");
  sim.OpenLogs(dir.path().string());
}

int ExecuteRun(Simulation& sim, const RunSetup& setup, RunDirectory& dir, const std::function<void()>& after_step,
               const std::function<void()>& before_summary) {
  const WorldSpec& spec = sim.spec();
  const bool progress = !setup.quiet && isatty(STDERR_FILENO);
  const auto t0 = std::chrono::steady_clock::now();
  auto last = t0;
  const auto report = [&](double t) {
    const auto now = std::chrono::steady_clock::now();
    if (now - last < std::chrono::milliseconds(200)) return;
    last = now;
    const double wall = std::chrono::duration<double>(now - t0).count();
    std::fprintf(stderr, "\r[fathom] %s  t = %.1f / %.1f s  (%3.0f%%)  %.0fx real time ", spec.name.c_str(), t,
                 spec.duration, 100.0 * t / spec.duration, wall > 0 ? t / wall : 0.0);
    std::fflush(stderr);
  };
  const std::string previous =
      dir.replacing() ? " (the previous run in " + dir.target().string() + " is unchanged)" : std::string();
  RunStats stats;
  int code = kExitOk;
  std::string status = "ok", message;
  const auto fail = [&](const std::string& s, const std::string& m, int c) {
    if (code != kExitOk) return;  // the first failure is the one reported
    status = s;
    message = m;
    code = c;
  };
  {
    RunGuard guard(sim, dir.path(), previous, setup.plugin_timeout);
    try {
      stats = sim.Run(progress ? std::function<void(double)>(report) : std::function<void(double)>(), after_step,
                      RunGuard::stop_flag());
    } catch (const DivergedError& e) {
      fail("diverged", e.what(), kExitDiverged);
    } catch (const PluginRuntimeError& e) {
      fail("plugin_failed", e.what(), kExitPluginFailed);
    } catch (const OutputError& e) {
      fail("write_failed", e.what(), kExitWriteFailed);
    }
    if (code != kExitOk) {
      stats.steps = std::min(sim.step_count(), sim.total_steps());
      stats.sim_time = static_cast<double>(stats.steps) * spec.step;
      stats.wall_time = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
    if (stats.stopped_by != 0) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "interrupted by %s at t=%.9g s of %.9g s",
                    stats.stopped_by == SIGINT ? "SIGINT" : stats.stopped_by == SIGTERM ? "SIGTERM" : "a signal",
                    stats.sim_time, spec.duration);
      fail("interrupted", buf, 128 + stats.stopped_by);
    }
    if (progress) std::fprintf(stderr, "\r\033[K");
    try {
      if (before_summary) before_summary();
    } catch (const OutputError& e) {
      fail("write_failed", e.what(), kExitWriteFailed);
    }
    try {
      sim.FlushLogs();
    } catch (const OutputError& e) {
      fail("write_failed", e.what(), kExitWriteFailed);
    }
    try {
      WriteSummary(dir.path().string(), sim, stats, status, message);
    } catch (const OutputError& e) {
      if (code == kExitOk) message = e.what();
      std::cerr << "fathom: " << e.what() << "\n";
      if (code == kExitOk) code = kExitWriteFailed;
    }
  }
  if (code != kExitOk) {
    if (status != "ok" || code != kExitWriteFailed)
      std::cerr << "fathom: " << (code == kExitDiverged ? "the simulation diverged: " : "") << message << "\n";
    std::cerr << "fathom: partial output kept in " << dir.path().string() << previous << "\n";
    return code;
  }
  try {
    const std::string warning = dir.Commit();
    if (!warning.empty()) std::cerr << "fathom: warning: " << warning << "\n";
  } catch (const OutputError& e) {
    std::cerr << "fathom: " << e.what() << "\nfathom: the new run is in " << dir.path().string() << "\n";
    return kExitWriteFailed;
  }
  if (!setup.quiet)
    std::fprintf(stderr, "[fathom] %s: %.3g s simulated in %.3g s (%.0fx real time, %.0f steps/s) -> %s\n",
                 spec.name.c_str(), stats.sim_time, stats.wall_time,
                 stats.wall_time > 0 ? stats.sim_time / stats.wall_time : 0.0,
                 stats.wall_time > 0 ? stats.steps / stats.wall_time : 0.0, dir.target().string().c_str());
  return kExitOk;
}

}  // namespace fathom
