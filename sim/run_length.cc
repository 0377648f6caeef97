#include "sim/run_length.h"

#include <chrono>
#include <cstdio>

#include "sim/error.h"
#include "sim/simulation.h"

namespace fathom {

std::string ReadableSeconds(double s) {
  struct Unit {
    const char* name;
    double seconds;
  };
  static const Unit kUnits[] = {{"years", 365.25 * 86400}, {"days", 86400}, {"hours", 3600}, {"minutes", 60},
                                {"seconds", 1}};
  char buf[64];
  for (const Unit& u : kUnits)
    if (s >= 2 * u.seconds || u.seconds == 1) {
      std::snprintf(buf, sizeof buf, "%.2g %s", s / u.seconds, u.name);
      return buf;
    }
  return buf;
}

void CheckRunLength(Simulation& sim, bool allow_long) {
  const uint64_t total = sim.total_steps();
  if (allow_long || total <= kMaxSteps) return;
  // Time the first steps (a world's first steps cost what its others do: the
  // same phases every step).
  constexpr int kMaxTimed = 20000;
  constexpr double kBudget = 0.25;  // s of wall time
  const auto t0 = std::chrono::steady_clock::now();
  int timed = 0;
  double wall = 0.0;
  try {
    while (timed < kMaxTimed && wall < kBudget) {
      sim.Step();
      ++timed;
      wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    }
  } catch (const std::exception&) {
    // A world that fails in its first steps: the estimate uses the steps it took.
  }
  const WorldSpec& w = sim.spec();
  char msg[512];
  if (timed > 0) {
    const double per_step = wall / timed;
    std::snprintf(msg, sizeof msg,
                  "<physics>: %.3g physics steps (duration %.6g s / step %.6g s) is more than the %.3g a run may take "
                  "without --allow-long: at %.3g us per step (the first %d steps, timed) it would take about %s",
                  static_cast<double>(total), w.duration, w.step, static_cast<double>(kMaxSteps), 1e6 * per_step,
                  timed, ReadableSeconds(per_step * static_cast<double>(total)).c_str());
  } else {
    std::snprintf(msg, sizeof msg,
                  "<physics>: %.3g physics steps (duration %.6g s / step %.6g s) is more than the %.3g a run may take "
                  "without --allow-long (its first step failed, so it was not timed)",
                  static_cast<double>(total), w.duration, w.step, static_cast<double>(kMaxSteps));
  }
  throw InputError(w.path, w.physics_line, std::string(msg) + "; pass --allow-long to run it anyway, or lengthen "
                                                              "the step or shorten the duration");
}

}  // namespace fathom
