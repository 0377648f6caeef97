// Thrust allocation timing on the BlueROV2 Heavy 6-DOF problem (8 thrusters,
// 6 rows): the QP of thesis eq. 2.45 (<fathom/marine/qp_allocator.h>) against
// the static pseudo-inverse baseline.
//
// T and the thrust limits come from models/bluerov2_heavy through the
// thrusters plugin, exactly as an allocator receives them in a run. The
// wrenches are random (fixed seed): half inside the feasible set (the
// pseudo-inverse uses 30-95 % of the tightest limit), half outside (120-400 %,
// several thrusters saturate). Cases:
//   QpCold        every solve starts with all thrusters free (no warm start)
//   QpWarmRandom  warm start from the previous, unrelated wrench
//   QpWarmTrack   a slowly varying wrench (a 1 kHz control loop), warm start
//   QpPeak        beta = 50 (the peak-thrust term), warm start
//   QpHardest     the one wrench of the random set whose cold solve takes the
//                 most active-set iterations, solved cold again and again: the
//                 worst case of the solver itself, free of scheduling noise
// weights: 0 = the thesis stack's defaults (W = I, Q = 200 I), 1 = thesis Q1
// (Q = diag{2000, 200, 200, 200, 200, 20}).
// Each solve is timed alone (steady_clock); counters report the median, p99,
// p99.9 and max per solve in microseconds, the mean and largest number of
// active-set iterations of one solve (summed over its box solves), and
// pinv_ratio = median QP solve / mean static allocation (T_w^+ tau + scale) on
// the same wrenches in the same run. The max includes whatever the OS does to
// the thread; p99.9 is the robust worst case.
#include <benchmark/benchmark.h>
#include <fathom/marine/configuration_matrix.h>
#include <fathom/marine/pseudo_inverse.h>
#include <fathom/marine/qp_allocator.h>

#include <algorithm>
#include <chrono>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

namespace {

namespace alloc = fathom::marine;
using Eigen::MatrixXd;
using Eigen::VectorXd;

struct Problem {
  MatrixXd T;
  VectorXd lo, hi;
  std::vector<VectorXd> random;  // inside and outside the feasible set, alternating
  std::vector<VectorXd> track;   // slowly varying
};

const Problem& BlueRov() {
  static const Problem p = [] {
    Problem p;
    const std::string xml = std::string(R"(<world name="bench"><physics step="0.001" duration="0.001"/>
      <vehicle name="rov" model=")") + FATHOM_SOURCE_DIR + R"(/models/bluerov2_heavy/bluerov2_heavy.urdf">
        <plugin file="thrusters" command="thrust"/></vehicle></world>)";
    fathom::PluginLoader loader({FATHOM_PLUGIN_DIR});
    fathom::Simulation sim(fathom::LoadWorldString(xml, std::string(FATHOM_SOURCE_DIR) + "/bench/bench.world"), &loader);
    const int n = 8;
    p.T = alloc::ConfigurationFromGeometry(sim.signal(0, "thruster_geometry"), n);
    const double* limits = sim.signal(0, "thruster_limits");
    p.lo.resize(n);
    p.hi.resize(n);
    for (int i = 0; i < n; ++i) p.lo[i] = limits[2 * i], p.hi[i] = limits[2 * i + 1];
    const MatrixXd P = alloc::WeightedPseudoInverse(p.T, VectorXd::Ones(n));
    const auto load = [&](const VectorXd& tau) {
      const VectorXd f = P * tau;
      double use = 0.0;
      for (int i = 0; i < n; ++i) use = std::max(use, f[i] > 0 ? f[i] / p.hi[i] : f[i] / p.lo[i]);
      return use;
    };
    std::mt19937 rng(2024);
    std::normal_distribution<double> n01(0.0, 1.0);
    std::uniform_real_distribution<double> inside(0.3, 0.95), outside(1.2, 4.0);
    for (int k = 0; k < 4096; ++k) {
      VectorXd tau(6);
      for (int r = 0; r < 6; ++r) tau[r] = n01(rng) * (r < 3 ? 30.0 : 3.0);
      tau *= (k % 2 == 0 ? inside(rng) : outside(rng)) / load(tau);
      p.random.push_back(tau);
    }
    VectorXd tau = VectorXd::Zero(6);
    for (int k = 0; k < 4096; ++k) {
      // A random walk that crosses in and out of saturation.
      for (int r = 0; r < 6; ++r) tau[r] = 0.999 * tau[r] + n01(rng) * (r < 3 ? 1.5 : 0.15);
      p.track.push_back(tau);
    }
    return p;
  }();
  return p;
}

VectorXd Weights(int which) {
  VectorXd q(6);
  if (which == 0) q.setConstant(200.0);
  else q << 2000, 200, 200, 200, 200, 20;
  return q;
}

// Mean time of the static allocation over the same wrenches (batched: one
// call is too short for the clock).
double StaticMeanMicros(const Problem& p, const std::vector<VectorXd>& taus) {
  const alloc::StaticAllocator s(p.T, VectorXd::Ones(8), p.lo, p.hi, alloc::Saturation::kScale);
  const int reps = 20;
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r)
    for (const VectorXd& tau : taus) {
      alloc::Saturated out = s.Allocate(tau);
      benchmark::DoNotOptimize(out.f.data());
    }
  const double us = std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count();
  return us / (reps * static_cast<double>(taus.size()));
}

enum Case { kCold, kWarmRandom, kWarmTrack, kPeak, kHardest };

// The wrench of the random set whose cold solve takes the most iterations.
VectorXd Hardest(const Problem& p, const VectorXd& q, double beta) {
  alloc::QpAllocator qp(p.T, VectorXd::Ones(8), q, beta, p.lo, p.hi);
  int most = -1;
  VectorXd worst;
  for (const VectorXd& tau : p.random) {
    qp.Reset();
    const int it = qp.Solve(tau).iterations;
    if (it > most) most = it, worst = tau;
  }
  return worst;
}

void Run(benchmark::State& state, Case which) {
  const Problem& p = BlueRov();
  const int weights = static_cast<int>(state.range(0));
  const double beta = which == kPeak ? 50.0 : 0.0;
  alloc::QpAllocator qp(p.T, VectorXd::Ones(8), Weights(weights), beta, p.lo, p.hi);
  const std::vector<VectorXd> hardest = {Hardest(p, Weights(weights), beta)};
  const std::vector<VectorXd>& taus = which == kWarmTrack ? p.track : which == kHardest ? hardest : p.random;
  std::vector<double> times;
  times.reserve(1 << 20);
  long iterations = 0, solves = 0, failures = 0;
  int max_iterations = 0;
  size_t k = 0;
  for (auto _ : state) {
    const VectorXd& tau = taus[k];
    k = (k + 1) % taus.size();
    const auto t0 = std::chrono::steady_clock::now();
    if (which == kCold || which == kHardest) qp.Reset();
    const alloc::QpSolution& s = qp.Solve(tau);
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(s.f.data());
    if (times.size() < times.capacity()) times.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    iterations += s.iterations;
    max_iterations = std::max(max_iterations, s.iterations);
    failures += !s.converged;
    ++solves;
  }
  std::sort(times.begin(), times.end());
  const auto pct = [&](double q) {
    return times.empty() ? 0.0 : times[std::min(times.size() - 1, static_cast<size_t>(q * static_cast<double>(times.size())))];
  };
  state.counters["median_us"] = pct(0.5);
  state.counters["p99_us"] = pct(0.99);
  state.counters["p99.9_us"] = pct(0.999);
  state.counters["max_us"] = times.empty() ? 0.0 : times.back();
  state.counters["iters_mean"] = solves ? static_cast<double>(iterations) / static_cast<double>(solves) : 0.0;
  state.counters["iters_max"] = max_iterations;
  state.counters["failures"] = static_cast<double>(failures);
  const double pinv = StaticMeanMicros(p, taus);
  state.counters["pinv_us"] = pinv;
  state.counters["pinv_ratio"] = pct(0.5) / pinv;
}

void BM_QpCold(benchmark::State& state) { Run(state, kCold); }
void BM_QpWarmRandom(benchmark::State& state) { Run(state, kWarmRandom); }
void BM_QpWarmTrack(benchmark::State& state) { Run(state, kWarmTrack); }
void BM_QpPeak(benchmark::State& state) { Run(state, kPeak); }
void BM_QpHardest(benchmark::State& state) { Run(state, kHardest); }

void BM_StaticPseudoInverse(benchmark::State& state) {
  const Problem& p = BlueRov();
  const alloc::StaticAllocator s(p.T, VectorXd::Ones(8), p.lo, p.hi, alloc::Saturation::kScale);
  size_t k = 0;
  for (auto _ : state) {
    alloc::Saturated out = s.Allocate(p.random[k]);
    k = (k + 1) % p.random.size();
    benchmark::DoNotOptimize(out.f.data());
  }
}

}  // namespace

BENCHMARK(BM_QpCold)->ArgName("weights")->Arg(0)->Arg(1)->MinTime(1.0);
BENCHMARK(BM_QpWarmRandom)->ArgName("weights")->Arg(0)->Arg(1)->MinTime(1.0);
BENCHMARK(BM_QpWarmTrack)->ArgName("weights")->Arg(0)->Arg(1)->MinTime(1.0);
BENCHMARK(BM_QpPeak)->ArgName("weights")->Arg(0)->Arg(1)->MinTime(1.0);
BENCHMARK(BM_QpHardest)->ArgName("weights")->Arg(0)->Arg(1)->MinTime(1.0);
BENCHMARK(BM_StaticPseudoInverse);

BENCHMARK_MAIN();
