// `fathom identify` cost: the coupled 3-DOF fit of a 180 s, 50 Hz log of
// worlds/sysid/bluerov_coupled3.world (the issue: "a few seconds on this
// machine; report the time and Ceres' iteration count"), against one pass of
// the model simulation over the same log measured in the same run (the
// machines are shared and noisy; ratios travel, seconds do not).
//   build/bin/bench_identify
// The log is made once per process by running the fathom binary into a
// temporary folder (removed at exit).
// Counters: oe_iterations, ee_iterations (Ceres iterations of the output-error
// and equation-error stages), windows (multiple-shooting windows), samples (log
// samples used), converged (1/0), x_model_pass = identify time / one model pass.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "support/foreign_log.h"
#include "sysid/fit_problem.h"
#include "sysid/identify.h"
#include "sysid/log_data.h"
#include "sysid/structure.h"

namespace {

namespace fs = std::filesystem;
using namespace fathom::sysid;

const std::string kModel = std::string(FATHOM_SOURCE_DIR) + "/models/bluerov2_heavy/bluerov2_heavy.urdf";

// The run folder of `fathom run worlds/sysid/bluerov_coupled3.world`.
class LogRun {
 public:
  LogRun() {
    std::string templ = (fs::temp_directory_path() / "bench_identify_XXXXXX").string();
    if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
    dir_ = templ;
    const std::string cmd = std::string("'") + FATHOM_EXE + "' run '" + FATHOM_SOURCE_DIR +
                            "/worlds/sysid/bluerov_coupled3.world' --out '" + (dir_ / "run").string() + "' --quiet";
    if (std::system(cmd.c_str()) != 0) throw std::runtime_error("failed: " + cmd);
  }
  ~LogRun() {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string csv() const { return (dir_ / "run" / "rov.csv").string(); }

 private:
  fs::path dir_;
};

struct Data {
  ModelPrior prior;
  LogData log;
};

// The log as `fathom identify --structure coupled3 [--true-state]` reads it.
const Data& Load(bool true_state) {
  static const LogRun run;
  auto load = [&](bool ts) {
    Data d;
    d.prior = LoadModelPrior(kModel, 9.81, 1000.0);
    const ProblemSpec spec = MakeProblemSpec(Structure::kCoupled3, "", {});
    std::array<bool, 8> need_state{};
    for (int i = 0; i < 6; ++i) need_state[i] = spec.dofs[i];
    need_state[6] = need_state[7] = spec.integrate_attitude;
    LogOptions lo;
    lo.true_state = ts;
    lo.model_urdf = kModel;
    d.log = LoadLog(run.csv(), lo, need_state, spec.dofs);
    return d;
  };
  static const Data measured = load(false), truth = load(true);
  return true_state ? truth : measured;
}

// One simulation of the prior model over every 5 s window of the whole log,
// each from the logged state at its start (what the validation step does once,
// and what one output-error residual evaluation does without derivatives).
double ModelPass(const Data& d, const std::vector<Window>& windows, const FitProblem& p) {
  std::vector<std::array<double, 8>> out;
  double sum = 0.0;
  for (const Window& w : windows) {
    SimulateWindow(p, d.prior.theta, w, d.log.x[w.begin], &out);
    sum += out.back()[0];
  }
  return sum;
}

FitProblem MakeFitProblem(const Data& d) {
  FitProblem p;
  p.log = &d.log;
  p.prior = &d.prior;
  p.spec = MakeProblemSpec(Structure::kCoupled3, "", {});
  p.max_step = IdentifyOptions().max_step;
  static const InputTable hold(d.log, InputReconstruction::kHold, p.max_step);
  p.input = &hold;
  for (int i = 0; i < 6; ++i) p.modelled[i] = p.spec.dofs[i];
  p.modelled[6] = p.modelled[7] = p.spec.integrate_attitude;
  for (int i = 0; i < 8; ++i)
    if (p.modelled[i]) p.channels.push_back(i);
  p.fit_end = d.log.t.size();
  return p;
}

double ModelPassSeconds() {
  static const double s = [] {
    const Data& d = Load(false);
    const FitProblem p = MakeFitProblem(d);
    const auto windows = MakeWindows(d.log, 0, d.log.t.size(), IdentifyOptions().oe.window);
    for (int i = 0; i < 3; ++i) benchmark::DoNotOptimize(ModelPass(d, windows, p));
    const int n = 30;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < n; ++i) benchmark::DoNotOptimize(ModelPass(d, windows, p));
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / n;
  }();
  return s;
}

void BM_ModelPass(benchmark::State& state) {
  const Data& d = Load(false);
  const FitProblem p = MakeFitProblem(d);
  const auto windows = MakeWindows(d.log, 0, d.log.t.size(), IdentifyOptions().oe.window);
  for (auto _ : state) benchmark::DoNotOptimize(ModelPass(d, windows, p));
  state.counters["windows"] = static_cast<double>(windows.size());
  state.counters["samples"] = static_cast<double>(d.log.t.size());
}
BENCHMARK(BM_ModelPass)->Unit(benchmark::kMillisecond);

// Identifies d once per benchmark iteration; returns the seconds summed.
double TimeIdentify(benchmark::State& state, const Data& d, const IdentifyOptions& opt, IdentifyResult* r) {
  double seconds = 0.0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    *r = Identify(d.log, d.prior, opt);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    benchmark::DoNotOptimize(r->params.data());
  }
  return seconds;
}

void IdentifyBench(benchmark::State& state, bool true_state, int threads) {
  const Data& d = Load(true_state);
  IdentifyOptions opt;
  opt.structure = Structure::kCoupled3;
  opt.oe.threads = threads;
  const double pass = ModelPassSeconds();
  IdentifyResult r;
  const double seconds = TimeIdentify(state, d, opt, &r);
  state.counters["oe_iterations"] = r.oe_iterations;
  state.counters["ee_iterations"] = r.ee_iterations;
  state.counters["windows"] = r.windows;
  state.counters["samples"] = static_cast<double>(d.log.t.size());
  state.counters["converged"] = r.converged ? 1 : 0;
  state.counters["x_model_pass"] = seconds / static_cast<double>(state.iterations()) / pass;
}

// The case: the sensor's noisy u_meas, v_meas, r_meas, one thread.
void BM_IdentifyCoupled3(benchmark::State& state) { IdentifyBench(state, false, 1); }
BENCHMARK(BM_IdentifyCoupled3)->Unit(benchmark::kSecond)->Iterations(3);

// The noise-free state (--true-state).
void BM_IdentifyCoupled3TrueState(benchmark::State& state) { IdentifyBench(state, true, 1); }
BENCHMARK(BM_IdentifyCoupled3TrueState)->Unit(benchmark::kSecond)->Iterations(3);

// Two Ceres threads (--threads 2; not bit-reproducible).
void BM_IdentifyCoupled3Threads2(benchmark::State& state) { IdentifyBench(state, false, 2); }
BENCHMARK(BM_IdentifyCoupled3Threads2)->Unit(benchmark::kSecond)->Iterations(3);

// Every structure on a foreign 180 s, 50 Hz log (tests/support/foreign_log.h:
// an RK4 of the Fossen models that is not fathom's, multisine and chirp forces
// sampled at 50 Hz, sigma 0.01 m/s): the budget is 5 s each.
// Arg 0: decoupled (u, v, r, each DOF its own fit) on the planar log;
// 1: coupled3 on the planar log; 2: fossen6 on the heave log; 3: coupled3 on
// the clean planar log. x_model_pass: identify time / one model pass (the
// coupled3 model pass above, measured in the same run).
void BM_IdentifyForeign(benchmark::State& state) {
  const int which = static_cast<int>(state.range(0));
  static std::string dir;
  if (dir.empty()) {
    std::string templ = (fs::temp_directory_path() / "bench_identify_foreign_XXXXXX").string();
    if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
    dir = templ;
    std::atexit([] {
      std::error_code ec;
      fs::remove_all(dir, ec);
    });
  }
  foreign_log::Options o;
  o.model = which == 2 ? foreign_log::Model::kFossen6 : foreign_log::Model::kPlanar3;
  o.excitation = which == 2 ? foreign_log::Excitation::kHeave : foreign_log::Excitation::kPlanar;
  o.sigma_lin = which == 3 ? 0.0 : 0.01, o.sigma_ang = o.sigma_lin / 2, o.sigma_att = o.sigma_lin / 5;
  const std::string csv = dir + "/log" + std::to_string(which) + ".csv";
  foreign_log::WriteCsv(csv, foreign_log::Generate(o));
  const Structure s = which == 0 ? Structure::kDecoupled : which == 2 ? Structure::kFossen6 : Structure::kCoupled3;
  Data d;
  d.prior = LoadModelPrior(kModel, 9.81, 1000.0);
  const ProblemSpec spec = MakeProblemSpec(s, "", {});
  std::array<bool, 8> need{};
  for (int i = 0; i < 6; ++i) need[i] = spec.dofs[i];
  need[6] = need[7] = spec.integrate_attitude;
  LogOptions lo;
  lo.model_urdf = kModel;
  d.log = LoadLog(csv, lo, need, spec.dofs);
  IdentifyOptions opt;
  opt.structure = s;
  const double pass = ModelPassSeconds();
  IdentifyResult r;
  const double seconds = TimeIdentify(state, d, opt, &r);
  state.SetLabel(std::string(StructureName(s)) + (which == 3 ? " clean" : " noisy") + ", " + r.reconstruction);
  state.counters["oe_iterations"] = r.oe_iterations;
  state.counters["samples"] = static_cast<double>(d.log.t.size());
  state.counters["adequate"] = r.adequate ? 1 : 0;
  state.counters["x_model_pass"] = seconds / static_cast<double>(state.iterations()) / pass;
}
BENCHMARK(BM_IdentifyForeign)->Arg(0)->Arg(1)->Arg(2)->Arg(3)->Unit(benchmark::kSecond)->Iterations(2)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
