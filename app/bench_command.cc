// fathom bench [--json] [--quick]
//
// How fast this fathom runs on this machine, measured in one process: every
// figure is given with its ratio to a bare Bullet step measured in the same
// run, the least a rigid-body step can cost (sim/physics_world.h, the Bullet
// world every running state steps, with one box body). Ratios travel between
// machines and loads; microseconds do not.
//
// What is measured, in CPU time of the bench's thread (the time it waits
// while other processes run is not the step's), in rounds interleaved with
// the baseline, so that what load remains (caches, memory bandwidth, the
// other hyperthread) hits both; each figure is the fastest round:
//   bullet_step          the baseline: one btDiscreteDynamicsWorld::stepSimulation, one body
//   default_world        worlds/default.world (hydrodynamics, restoring, scripted wrench)
//   closed_loop_world    worlds/bluerov_closed_loop.world (SMC, PID, QP, 8 thrusters, sensor noise)
//   lawnmower            worlds/thesis/e6_lawnmower_u0p3_smc.world at its 1 ms step (RK4), and
//   lawnmower_euler      the same with integrator="euler"
//   lawnmower_rk4_large  the same with RK4 at the largest step whose trajectory stays within
//                        0.1 % of the 1 ms one (position, attitude, velocities, each relative to
//                        its range over the run; checked here over the mission, or its first 60 s
//                        with --quick, on the 20 Hz log grid)
//   vehicles_100         100 BlueROV2 Heavy in one world (the default world's plugins), per
//                        step and per vehicle-step
//   qp_allocation        one warm-started solve of the thesis QP (8 thrusters, Q1) on a slowly
//                        varying wrench, as in a 1 kHz loop
//   log_row              one CSV row of the lawnmower's log (its columns, its values)
//   world_load           loading, compiling and configuring the lawnmower world
// The worlds run with their logs open, in a temporary folder removed at the end
// (it holds only what this command wrote), as `fathom run` runs them.
//
// Output: a table (stdout), or with --json one JSON object (fathom_version,
// machine, mode, rounds, baseline, results[], rk4_step); progress on stderr
// when it is a terminal. Exit 0, 2 on a bad option.
#include <time.h>
#include <unistd.h>

#include <fathom/marine/configuration_matrix.h>
#include <fathom/marine/qp_allocator.h>
#include <fathom/signals.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "sim/csv_log.h"
#include "sim/error.h"
#include "sim/install_paths.h"
#include "sim/physics_world.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

#ifndef FATHOM_VERSION
#define FATHOM_VERSION "0.0.0"
#endif

namespace fathom {
namespace {

namespace fs = std::filesystem;

const char* kBenchUsage =
    "usage: fathom bench [--json] [--quick] [--worlds DIR]\n\n"
    "Measures this fathom on this machine in one run: a bare Bullet step (the baseline), the default\n"
    "world, the closed-loop world, the thesis lawnmower mission (RK4 at 1 ms, Euler at 1 ms, RK4 at\n"
    "the largest step within 0.1 % of the 1 ms trajectory), 100 vehicles in one world, one QP\n"
    "allocation, one log row and a world load, each in microseconds, times real time where it\n"
    "applies, and as a ratio to the baseline measured in the same run. --quick takes a few seconds\n"
    "(fewer, shorter rounds); the default takes about a minute. Progress goes to stderr on a terminal.\n\n";

// The baseline: fathom's Bullet world with one box body (BlueROV2-sized), a
// force and a torque applied every step.
class BareBullet {
 public:
  BareBullet() : shape_(btVector3(0.23, 0.29, 0.13)) {
    btRigidBody::btRigidBodyConstructionInfo info(11.5, nullptr, &shape_, btVector3(0.21, 0.245, 0.245));
    body_ = std::make_unique<btRigidBody>(info);
    body_->setActivationState(DISABLE_DEACTIVATION);
    physics_.world()->addRigidBody(body_.get());
  }
  ~BareBullet() { physics_.world()->removeRigidBody(body_.get()); }
  BareBullet(const BareBullet&) = delete;
  BareBullet& operator=(const BareBullet&) = delete;
  void Step() {
    body_->applyCentralForce(btVector3(1, 0, 0));
    body_->applyTorque(btVector3(0, 0, 0.01));
    physics_.world()->stepSimulation(0.001, 0);
  }

 private:
  PhysicsWorld physics_;
  btBoxShape shape_;
  std::unique_ptr<btRigidBody> body_;
};

// A temporary folder for the worlds' logs: removes, at the end, the files it
// was asked to hold (and the folder, if nothing else is in it).
class ScratchDir {
 public:
  ScratchDir() {
    std::error_code ec;
    std::string tmpl = (fs::temp_directory_path(ec) / "fathom-bench-XXXXXX").string();
    if (ec) tmpl = "/tmp/fathom-bench-XXXXXX";
    std::vector<char> buf(tmpl.begin(), tmpl.end());
    buf.push_back('\0');
    if (!::mkdtemp(buf.data())) throw OutputError(tmpl + ": cannot create a temporary folder for the logs");
    path_ = buf.data();
  }
  ~ScratchDir() {
    std::error_code ec;
    for (const std::string& f : files_) fs::remove(fs::path(path_) / f, ec);
    fs::remove(path_, ec);  // only when empty
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  // A subfolder for one simulation's logs, whose files are `names`.
  std::string Folder(const std::string& sub, const std::vector<std::string>& names) {
    std::error_code ec;
    fs::create_directory(fs::path(path_) / sub, ec);
    if (ec) throw OutputError(path_ + "/" + sub + ": cannot create: " + ec.message());
    for (const std::string& n : names) files_.push_back(sub + "/" + n);
    files_.push_back(sub);  // after its files
    return (fs::path(path_) / sub).string();
  }
  std::string File(const std::string& name) {
    files_.insert(files_.begin(), name);
    return (fs::path(path_) / name).string();
  }

 private:
  std::string path_;
  std::vector<std::string> files_;
};

// CPU time of this thread (s): what the work costs, without the time the
// thread waits while other processes of a shared machine run.
double ThreadSeconds() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Runs `work(n)` (n iterations) in growing batches until `seconds` of this
// thread's CPU time have passed; returns microseconds per iteration.
double Time(const std::function<void(long)>& work, double seconds) {
  long n = 1, done = 0;
  const double t0 = ThreadSeconds();
  double elapsed = 0.0;
  while (true) {
    work(n);
    done += n;
    elapsed = ThreadSeconds() - t0;
    if (elapsed >= seconds) break;
    n *= 2;
  }
  return elapsed * 1e6 / static_cast<double>(done);
}

struct Item {
  std::string name, what, unit;
  double per_call_sim_s = 0.0;  // simulated seconds per call (x real time), 0: not a simulation step
  int per_vehicle = 0;          // > 0: also per vehicle-step
  std::function<void(long)> work;
  std::vector<double> rounds;   // us per call, one per round
};

std::string ReadCpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("model name", 0) == 0) {
      const size_t colon = line.find(':');
      if (colon != std::string::npos) {
        std::string m = line.substr(colon + 1);
        m.erase(0, m.find_first_not_of(" \t"));
        return m;
      }
    }
  return "unknown";
}

std::vector<double> LoadAverage() {
  std::ifstream in("/proc/loadavg");
  std::vector<double> out(3, 0.0);
  in >> out[0] >> out[1] >> out[2];
  return out;
}

// Where the shipped worlds are: <models>/../worlds of fathom's own model folder.
std::string FindWorlds() {
  for (const std::string& dir : ModelSearchPath()) {
    const fs::path w = fs::path(dir).parent_path() / "worlds";
    std::error_code ec;
    if (fs::is_regular_file(w / "thesis" / "e6_lawnmower_u0p3_smc.world", ec)) return w.lexically_normal().string();
  }
  return "";
}

// One state of a world with the given overrides, its logs open in `scratch`.
std::unique_ptr<Simulation> Make(const WorldSpec& spec, PluginLoader* loader, ScratchDir* scratch,
                                 const std::string& sub, std::vector<std::pair<Simulation*, std::string>>* logged) {
  auto sim = std::make_unique<Simulation>(spec, loader);
  std::vector<std::string> files;
  for (int i = 0; i < sim->num_vehicles(); ++i) files.push_back(sim->vehicle_name(i) + ".csv");
  const std::string dir = scratch->Folder(sub, files);
  sim->OpenLogs(dir);
  logged->emplace_back(sim.get(), dir);
  return sim;
}

// The largest error over the run, of position, attitude, linear and angular
// velocity (each relative to its range in the reference), between two
// trajectories sampled on the same grid (rows of 12 states).
double TrajectoryError(const std::vector<std::array<double, 12>>& ref, const std::vector<std::array<double, 12>>& run) {
  const size_t n = std::min(ref.size(), run.size());
  double worst = 0.0;
  const int groups[4][2] = {{0, 3}, {3, 6}, {6, 9}, {9, 12}};
  for (const auto& g : groups) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo, err = 0.0;
    for (size_t r = 0; r < n; ++r)
      for (int k = g[0]; k < g[1]; ++k) {
        lo = std::min(lo, ref[r][k]);
        hi = std::max(hi, ref[r][k]);
        double d = run[r][k] - ref[r][k];
        if (k >= 3 && k < 6) d = std::remainder(d, 2.0 * M_PI);  // angles wrap
        err = std::max(err, std::fabs(d));
      }
    const double range = hi - lo;
    worst = std::max(worst, range > 0.0 ? err / range : err);
  }
  if (ref.size() != run.size()) worst = std::numeric_limits<double>::infinity();
  return worst;
}

// The true state every `every` simulated seconds over `duration`, from t = 0.
std::vector<std::array<double, 12>> Trajectory(const std::string& path, double step, double duration, double every,
                                               PluginLoader* loader) {
  char h[32], d[32];
  std::snprintf(h, sizeof h, "%.17g", step);
  std::snprintf(d, sizeof d, "%.17g", duration);
  Simulation sim(LoadWorldFile(path, {{"physics.step", h}, {"physics.duration", d}}), loader);
  const long stride = std::lround(every / step);
  std::vector<std::array<double, 12>> out;
  // Up to the run's last step, which is not taken: it would finish the run,
  // and the plugins' end-of-run warnings are not the bench's to show.
  while (sim.step_count() < sim.total_steps()) {
    if (sim.step_count() % static_cast<uint64_t>(stride) == 0) {
      std::array<double, 12> s;
      sim.CurrentState(0, s.data());
      out.push_back(s);
    }
    sim.Step();
  }
  return out;
}

// The rows of a CSV log fathom wrote (header skipped).
std::vector<std::vector<double>> ReadRows(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::vector<double>> rows;
  while (std::getline(in, line)) {
    std::vector<double> row;
    const char* p = line.data();
    const char* end = p + line.size();
    while (p < end) {
      double v = 0.0;
      const auto r = std::from_chars(p, end, v);
      if (r.ec != std::errc()) return {};
      row.push_back(v);
      p = r.ptr < end && *r.ptr == ',' ? r.ptr + 1 : r.ptr;
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

class Progress {
 public:
  explicit Progress(int total) : total_(total), tty_(::isatty(STDERR_FILENO) == 1) {}
  void Show(const std::string& what) {
    ++done_;
    if (!tty_) return;
    std::fprintf(stderr, "\r[bench] %3d %% %-60s", 100 * done_ / std::max(total_, 1), what.c_str());
    std::fflush(stderr);
  }
  void End() {
    if (tty_) std::fprintf(stderr, "\r%-80s\r", "");
  }

 private:
  int total_, done_ = -1;
  bool tty_;
};

std::string Short(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2g", v);
  return buf;
}

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

}  // namespace

int BenchCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {
      {"json", false, false, "print one JSON object instead of the table"},
      {"quick", false, false, "a few seconds: fewer and shorter rounds, the RK4 step checked over 60 s"},
      {"worlds", true, false, "the folder of fathom's worlds (default: next to fathom's models)"},
      {"help", false, false, "this text"},
  };
  const ParsedArgs a = ParseArgs(argv, options);
  if (a.Has("help")) {
    std::cout << kBenchUsage << OptionsHelp(options);
    return kExitOk;
  }
  if (!a.positionals.empty())
    throw InputError("fathom bench takes no positional arguments, got '" + a.positionals[0] + "'\n" + kBenchUsage);
  const bool quick = a.Has("quick"), json = a.Has("json");
  const std::string worlds = a.Has("worlds") ? a.Get("worlds") : FindWorlds();
  if (worlds.empty() || !fs::is_regular_file(fs::path(worlds) / "default.world"))
    throw InputError("fathom bench: no worlds folder" + (worlds.empty() ? std::string() : " at '" + worlds + "'") +
                     " (it needs default.world, bluerov_closed_loop.world and thesis/e6_lawnmower_u0p3_smc.world): "
                     "pass --worlds DIR");
  const std::string default_world = (fs::path(worlds) / "default.world").string();
  const std::string closed_loop = (fs::path(worlds) / "bluerov_closed_loop.world").string();
  const std::string lawnmower = (fs::path(worlds) / "thesis" / "e6_lawnmower_u0p3_smc.world").string();
  const int rounds = quick ? 3 : 7;
  const double seconds = quick ? 0.04 : 0.25;  // per item and round
  const double check_duration = quick ? 60.0 : 417.0;

  PluginLoader loader;
  ScratchDir scratch;
  const std::vector<SetOverride> long_run = {{"physics.duration", "1e6"}};

  // The RK4 step for the lawnmower: the largest candidate (each divides the
  // sensor's 50 ms period) within 0.1 % of the 1 ms trajectory.
  const double tolerance = 1e-3;
  const std::vector<double> candidates = {0.05, 0.025, 0.01, 0.005, 0.002};
  Progress progress(static_cast<int>(candidates.size()) + 1 + rounds);
  progress.Show("lawnmower at 1 ms (the reference trajectory)");
  const auto reference = Trajectory(lawnmower, 0.001, check_duration, 0.05, &loader);
  nlohmann::json checked = nlohmann::json::array();
  double rk4_step = 0.001, rk4_error = 0.0;
  for (double h : candidates) {
    progress.Show("lawnmower at " + Fixed(h * 1e3, 0) + " ms: its distance from the 1 ms trajectory");
    double err = std::numeric_limits<double>::infinity();
    try {
      err = TrajectoryError(reference, Trajectory(lawnmower, h, check_duration, 0.05, &loader));
    } catch (const std::exception&) {
      // Diverged or refused (a rate that does not fit the step): not a candidate.
    }
    checked.push_back({{"step", h}, {"error", std::isfinite(err) ? nlohmann::json(err) : nlohmann::json(nullptr)}});
    if (err <= tolerance && h > rk4_step) rk4_step = h, rk4_error = err;
  }
  char rk4_text[32];
  std::snprintf(rk4_text, sizeof rk4_text, "%.17g", rk4_step);

  // The simulations and the other work, built once.
  std::vector<std::pair<Simulation*, std::string>> logged;  // each simulation and its log folder
  auto sim_default = Make(LoadWorldFile(default_world, long_run), &loader, &scratch, "default", &logged);
  auto sim_closed = Make(LoadWorldFile(closed_loop, long_run), &loader, &scratch, "closed_loop", &logged);
  auto sim_lawn = Make(LoadWorldFile(lawnmower, long_run), &loader, &scratch, "lawnmower", &logged);
  auto sim_euler = Make(LoadWorldFile(lawnmower, {{"physics.duration", "1e6"}, {"physics.integrator", "euler"}}),
                        &loader, &scratch, "lawnmower_euler", &logged);
  auto sim_large = Make(LoadWorldFile(lawnmower, {{"physics.duration", "1e6"}, {"physics.step", rk4_text}}), &loader,
                        &scratch, "lawnmower_rk4_large", &logged);
  // 100 vehicles, 3 m apart on a 10 x 10 grid, each as the default world's.
  std::ostringstream fleet;
  const std::string urdf = (fs::path(worlds).parent_path() / "models" / "bluerov2_heavy" / "bluerov2_heavy.urdf").string();
  fleet << "<world name=\"fleet\" seed=\"1\"><physics step=\"0.001\" duration=\"1e6\"/><log rate=\"20\"/>";
  for (int i = 0; i < 100; ++i) {
    fleet << "<vehicle name=\"rov" << i << "\" model=\"" << urdf << "\"><pose xyz=\"" << 3 * (i % 10) << " "
          << 3 * (i / 10) << " 2\" rpy=\"0 0 0\"/><plugin file=\"scripted_wrench\" rate=\"100\">"
          << "<constant from=\"0\" to=\"1e6\" wrench=\"" << 5 + i % 7 << " 0 0 0 0 0.2\"/></plugin>"
          << "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\"/></vehicle>";
  }
  fleet << "</world>";
  auto sim_fleet = Make(LoadWorldString(fleet.str(), (fs::path(worlds) / "fleet.world").string()), &loader,
                        &scratch, "fleet", &logged);
  // Past the start transients (and every plugin's first update).
  for (Simulation* s : {sim_default.get(), sim_closed.get(), sim_lawn.get(), sim_euler.get()})
    for (int i = 0; i < 2000; ++i) s->Step();
  for (int i = 0; i < 50; ++i) sim_large->Step();
  for (int i = 0; i < 200; ++i) sim_fleet->Step();

  // QP allocation on the lawnmower vehicle's thrusters.
  const int nthr = sim_lawn->signal_size(0, "thruster_cmd");
  const Eigen::MatrixXd T = marine::ConfigurationFromGeometry(sim_lawn->signal(0, "thruster_geometry"), nthr);
  Eigen::VectorXd lo(nthr), hi(nthr);
  for (int i = 0; i < nthr; ++i)
    lo[i] = sim_lawn->signal(0, "thruster_limits")[2 * i], hi[i] = sim_lawn->signal(0, "thruster_limits")[2 * i + 1];
  Eigen::VectorXd q(6);
  q << 2000, 200, 200, 200, 200, 20;
  marine::QpAllocator qp(T, Eigen::VectorXd::Ones(nthr), q, 0.0, lo, hi);
  Eigen::VectorXd tau(6);
  long qp_k = 0;
  volatile double qp_sink = 0.0;  // keeps the solves
  // Log rows: the lawnmower's own, 20 s of them (read back from its log), written again in turn.
  for (int i = 0; i < 20000; ++i) sim_lawn->Step();
  sim_lawn->FlushLogs();
  const std::vector<std::vector<double>> rows = ReadRows((fs::path(logged[2].second) / "rov.csv").string());
  CsvLog row_log;
  const std::vector<std::string> columns = sim_lawn->log_columns(0);
  if (rows.empty() || rows[0].size() != columns.size())
    throw std::runtime_error("fathom bench: the lawnmower's log did not read back");
  row_log.Open(scratch.File("log_row.csv"), columns);
  size_t row_k = 0;
  const double h_lawn = 0.001;

  BareBullet bare;
  Item baseline{"bullet_step", "bare Bullet float64 step, one body (fathom's Bullet world)", "us/step", 0.001, 0,
                [&](long n) {
                  for (long i = 0; i < n; ++i) bare.Step();
                }, {}};
  const auto stepper = [](Simulation* s) {
    return [s](long n) {
      for (long i = 0; i < n; ++i) s->Step();
    };
  };
  std::vector<Item> items;
  items.push_back({"default_world", "worlds/default.world (hydrodynamics, restoring, scripted wrench), RK4 1 ms",
                   "us/step", 0.001, 0, stepper(sim_default.get()), {}});
  items.push_back({"closed_loop_world", "worlds/bluerov_closed_loop.world, RK4 1 ms", "us/step", 0.001, 0,
                   stepper(sim_closed.get()), {}});
  items.push_back({"lawnmower", "thesis lawnmower mission (e6_lawnmower_u0p3_smc), RK4 1 ms", "us/step", h_lawn, 0,
                   stepper(sim_lawn.get()), {}});
  items.push_back({"lawnmower_euler", "the lawnmower mission, Euler 1 ms", "us/step", 0.001, 0,
                   stepper(sim_euler.get()), {}});
  items.push_back({"lawnmower_rk4_large", "the lawnmower mission, RK4 at " + Fixed(rk4_step * 1e3, 0) +
                                              " ms (within 0.1 % of 1 ms)",
                   "us/step", rk4_step, 0, stepper(sim_large.get()), {}});
  items.push_back({"vehicles_100", "100 vehicles in one world (default world's plugins), RK4 1 ms", "us/step", 0.001,
                   100, stepper(sim_fleet.get()), {}});
  items.push_back({"qp_allocation", "one QP allocation (8 thrusters, thesis Q1), warm-started, slowly varying tau",
                   "us/call", 0.0, 0,
                   [&](long n) {
                     for (long i = 0; i < n; ++i, ++qp_k) {
                       const double t = 1e-3 * static_cast<double>(qp_k);
                       tau << 20 * std::sin(0.1 * t), 5 * std::cos(0.07 * t), 10, 0.2, -0.1, 8 * std::sin(0.3 * t);
                       qp_sink = qp_sink + qp.Solve(tau).f[0];
                     }
                   }, {}});
  items.push_back({"log_row", "one CSV log row of the lawnmower's " + std::to_string(columns.size()) +
                                 " columns (its own rows of 20 s in turn)",
                   "us/call", 0.0, 0,
                   [&](long n) {
                     for (long i = 0; i < n; ++i, row_k = (row_k + 1) % rows.size())
                       row_log.Row(rows[row_k].data(), rows[row_k].size());
                   }, {}});
  items.push_back({"world_load", "load, compile and configure the lawnmower world", "us/call", 0.0, 0,
                   [&](long n) {
                     for (long i = 0; i < n; ++i) Simulation s(LoadWorldFile(lawnmower, long_run), &loader);
                   }, {}});

  for (int r = 0; r < rounds; ++r) {
    progress.Show("round " + std::to_string(r + 1) + " of " + std::to_string(rounds));
    baseline.rounds.push_back(Time(baseline.work, seconds));
    for (Item& it : items) {
      it.rounds.push_back(Time(it.work, it.name == "world_load" ? 2 * seconds : seconds));
      baseline.rounds.push_back(Time(baseline.work, seconds / 4));
    }
    // The logs start again each round (truncated), so the files stay small.
    for (auto& [sim, dir] : logged) sim->OpenLogs(dir);
  }
  progress.End();
  row_log.Close();

  const double base = *std::min_element(baseline.rounds.begin(), baseline.rounds.end());
  const auto load = LoadAverage();
  const unsigned cores = std::thread::hardware_concurrency();
  nlohmann::json out;
  out["fathom_version"] = FATHOM_VERSION;
  out["machine"] = {{"cpu", ReadCpuModel()}, {"logical_cpus", cores}, {"load_average", load}};
  out["mode"] = quick ? "quick" : "full";
  out["rounds"] = rounds;
  out["baseline"] = {{"name", baseline.name}, {"what", baseline.what}, {"us_per_step", base},
                     {"x_real_time", 0.001 / (base * 1e-6)}};
  out["rk4_step"] = {{"step", rk4_step}, {"error", rk4_error}, {"tolerance", tolerance},
                     {"checked_over_s", check_duration}, {"candidates", checked}};
  nlohmann::json results = nlohmann::json::array();
  for (const Item& it : items) {
    const double us = *std::min_element(it.rounds.begin(), it.rounds.end());
    const double median = [&] {
      std::vector<double> v = it.rounds;
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    }();
    nlohmann::json j = {{"name", it.name}, {"what", it.what}, {"unit", it.unit}, {"us", us}, {"us_median", median},
                        {"ratio", us / base}};
    j["x_real_time"] = it.per_call_sim_s > 0.0 ? nlohmann::json(it.per_call_sim_s / (us * 1e-6)) : nlohmann::json(nullptr);
    if (it.per_vehicle > 0) {
      j["us_per_vehicle_step"] = us / it.per_vehicle;
      j["ratio_per_vehicle_step"] = us / it.per_vehicle / base;
    }
    results.push_back(j);
  }
  out["results"] = results;
  if (json) {
    std::cout << out.dump(2) << "\n";
    return kExitOk;
  }
  std::printf("fathom %s bench (%s, %d rounds)\nmachine: %s, %u logical CPUs, load average %.2f %.2f %.2f\n\n",
              FATHOM_VERSION, quick ? "quick" : "full", rounds, ReadCpuModel().c_str(), cores, load[0], load[1],
              load[2]);
  std::printf("%-20s %12s %12s %14s  %s\n", "benchmark", "us", "x baseline", "x real time", "what");
  std::printf("%-20s %12.3f %12s %14.0f  %s\n", baseline.name.c_str(), base, "1", 0.001 / (base * 1e-6),
              baseline.what.c_str());
  for (const auto& j : results) {
    const std::string rt = j["x_real_time"].is_null() ? "" : Fixed(j["x_real_time"].get<double>(), 0);
    std::printf("%-20s %12.3f %12.2f %14s  %s (%s)\n", j["name"].get<std::string>().c_str(), j["us"].get<double>(),
                j["ratio"].get<double>(), rt.c_str(), j["what"].get<std::string>().c_str(),
                j["unit"].get<std::string>().c_str());
    if (j.contains("us_per_vehicle_step"))
      std::printf("%-20s %12.3f %12.2f %14s  per vehicle-step\n", "", j["us_per_vehicle_step"].get<double>(),
                  j["ratio_per_vehicle_step"].get<double>(), "");
  }
  std::printf("\nRK4 step of lawnmower_rk4_large: %s ms, %.2g of the 1 ms trajectory over %.0f s (limit %.0e); checked:",
              Fixed(rk4_step * 1e3, 0).c_str(), rk4_error, check_duration, tolerance);
  for (const auto& c : checked)
    std::printf(" %s ms %s", Fixed(c["step"].get<double>() * 1e3, 0).c_str(),
                c["error"].is_null() ? "failed" : Short(c["error"].get<double>()).c_str());
  std::printf("\nus: CPU microseconds of the bench thread, the fastest round; x baseline: that over the fastest bare Bullet step of the same run.\n");
  return kExitOk;
}

}  // namespace fathom
