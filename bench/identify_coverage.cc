// Accuracy, interval coverage and time of `fathom identify` on foreign logs
// (tests/support/foreign_log.h: an RK4 of the Fossen models that is not
// fathom's, continuously varying forces sampled at 50 Hz). For each seed a log
// is generated, identified (auto input reconstruction, as the CLI does) and
// every free parameter compared with the truth.
//   build/bin/identify_coverage [--structure coupled3|fossen6|decoupled] [--noise SIGMA]
//       [--seeds N] [--first-seed K] [--duration S] [--max-step S] [--table]
// --table prints, per seed, parameter, truth, estimate, error, 95 % interval,
// covered. The summary line counts "well-excited" parameters: estimated,
// identifiable and not at a bound (identify's own flags, truth-blind).
// Progress per seed goes to stderr.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <algorithm>
#include <vector>
#include <filesystem>
#include <string>

#include "support/foreign_log.h"
#include "sysid/identify.h"
#include "sysid/log_data.h"
#include "sysid/structure.h"

using namespace fathom::sysid;
namespace fs = std::filesystem;

int main(int argc, char** argv) {
  std::string structure = "coupled3";
  double noise = 0.0, duration = 180.0;
  int seeds = 5, first = 1;
  bool table = false;
  double max_step = IdentifyOptions().max_step;
  for (int i = 1; i < argc; ++i) {
    const std::string k = argv[i];
    auto next = [&]() { return i + 1 < argc ? std::string(argv[++i]) : std::string(); };
    if (k == "--structure") structure = next();
    else if (k == "--noise") noise = std::atof(next().c_str());
    else if (k == "--seeds") seeds = std::atoi(next().c_str());
    else if (k == "--first-seed") first = std::atoi(next().c_str());
    else if (k == "--duration") duration = std::atof(next().c_str());
    else if (k == "--table") table = true;
    else if (k == "--max-step") max_step = std::atof(next().c_str());
    else {
      std::fprintf(stderr, "identify_coverage: unknown option %s\n", k.c_str());
      return 2;
    }
  }
  const Structure s = ParseStructure(structure);
  const std::string model = std::string(FATHOM_SOURCE_DIR) + "/models/bluerov2_heavy/bluerov2_heavy.urdf";
  const ModelPrior prior = LoadModelPrior(model, 9.81, 1000.0);
  const foreign_log::Truth truth;
  const fs::path dir = fs::temp_directory_path() / ("identify_coverage_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  int covered = 0, counted = 0, total_free = 0, covered_stat = 0;
  std::vector<double> width, width_stat;  // interval width / |truth|, with and without the step error
  double z2 = 0.0, seconds = 0.0, worst_seconds = 0.0;
  for (int seed = first; seed < first + seeds; ++seed) {
    foreign_log::Options o;
    o.model = s == Structure::kFossen6 ? foreign_log::Model::kFossen6 : foreign_log::Model::kPlanar3;
    o.excitation = s == Structure::kFossen6 ? foreign_log::Excitation::kHeave : foreign_log::Excitation::kPlanar;
    o.duration = duration;
    o.seed = static_cast<unsigned>(seed);
    o.sigma_lin = noise, o.sigma_ang = noise / 2, o.sigma_att = noise / 5;
    const std::string csv = (dir / ("log_" + std::to_string(seed) + ".csv")).string();
    foreign_log::WriteCsv(csv, foreign_log::Generate(o));
    const ProblemSpec spec = MakeProblemSpec(s, "", {});
    std::array<bool, 8> need{};
    for (int i = 0; i < 6; ++i) need[i] = spec.dofs[i];
    need[6] = need[7] = spec.integrate_attitude;
    LogOptions lo;
    lo.model_urdf = model;
    const LogData log = LoadLog(csv, lo, need, spec.dofs);
    IdentifyOptions opt;
    opt.structure = s;
    opt.max_step = max_step;
    const auto t0 = std::chrono::steady_clock::now();
    const IdentifyResult r = Identify(log, prior, opt);
    const double sec = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    seconds += sec;
    worst_seconds = std::max(worst_seconds, sec);
    int c_seed = 0, n_seed = 0;
    if (table)
      std::printf("\n### %s, noise %g, seed %d (%s, covariance %s, %.2f s)\n\n"
                  "| parameter | truth | estimate | error | 95 %% interval | covered |\n|---|---|---|---|---|---|\n",
                  structure.c_str(), noise, seed, r.reconstruction.c_str(),
                  r.covariance_widened ? "window HAC" : "classic", sec);
    for (const ParamResult& p : r.params) {
      if (!p.free) continue;
      ++total_free;
      const double t = truth.Theta(p.index);
      const bool well = p.identifiable && !p.pinned && std::isfinite(p.lo);
      const bool in = well && p.lo <= t && t <= p.hi;
      if (well) {
        ++counted, ++n_seed;
        covered += in, c_seed += in;
        // The same interval without the simulation's step error (sysid/error_model.h).
        const double b = std::isfinite(p.numerical) ? p.numerical : 0.0;
        const double se_stat = std::sqrt(std::max(0.0, p.std_error * p.std_error - b * b));
        const double q = (p.hi - p.lo) / (2.0 * p.std_error);
        covered_stat += std::fabs(p.value - t) <= q * se_stat;
        width.push_back((p.hi - p.lo) / std::fabs(t));
        width_stat.push_back(2.0 * q * se_stat / std::fabs(t));
        const double z = (p.value - t) / p.std_error;
        z2 += z * z;
      }
      if (table)
        std::printf("| %s | %.6g | %.6g | %+.3g %% | [%.6g, %.6g] | %s |\n", p.name.c_str(), t, p.value,
                    100.0 * (p.value - t) / std::fabs(t), p.lo, p.hi, !well ? "(not identifiable)" : in ? "yes" : "**no**");
    }
    std::fprintf(stderr, "[coverage] %s noise %g seed %d: %d/%d covered, %.2f s, %s, %s\n", structure.c_str(), noise,
                 seed, c_seed, n_seed, sec, r.reconstruction.c_str(), r.adequate ? "adequate" : "INADEQUATE");
    fs::remove(csv);
  }
  fs::remove_all(dir);
  auto median = [](std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  auto mean = [](const std::vector<double>& v) {
    double s = 0.0;
    for (double x : v) s += x;
    return v.empty() ? 0.0 : s / v.size();
  };
  std::printf("\ninterval width / |truth|: mean %.3g, median %.3g; without the step error (Richardson term): "
              "mean %.3g, median %.3g, %d of %d covered (%.1f %%)\n",
              mean(width), median(width), mean(width_stat), median(width_stat), covered_stat, counted,
              counted ? 100.0 * covered_stat / counted : 0.0);
  std::printf("\n%s noise %g, %d seeds x %.0f s: %d of %d well-excited parameters covered (%.1f %%), RMS z %.2f, "
              "%d free; identify %.2f s mean, %.2f s max\n",
              structure.c_str(), noise, seeds, duration, covered, counted, counted ? 100.0 * covered / counted : 0.0,
              counted ? std::sqrt(z2 / counted) : 0.0, total_free, seconds / seeds, worst_seconds);
  return 0;
}
