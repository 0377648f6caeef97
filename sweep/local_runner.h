// Runs a plan's runs on this machine (`fathom sweep run`), at most `jobs` at a
// time, each in its own child process: a fork of this one that calls `run`
// (the CLI passes the function behind `fathom run`) with the arguments
//   WORLD --out DIR/runs/<id>.partial --seed S --quiet --set path=value ...
// so a run is exactly what `fathom run` writes, a run that crashes takes
// nothing else with it, and no run pays an exec of the executable. This
// process must be single-threaded (it forks). Layout and the finished rule:
// sweep/run_state.h.
//
// - Finished runs are skipped; anything else of a selected run (a .partial
//   folder, a run folder without a complete summary) is removed and redone.
// - A run that fails (exit 2, 3, 4, 1, or killed by a signal) is recorded in
//   status/<id>.json with its exit code and stderr, and the sweep goes on.
// - SIGINT or SIGTERM: no new run starts; the running ones get SIGINT, their
//   partial output is removed, everything finished is kept, and the next
//   `fathom sweep run` resumes.
// - On a terminal (and not quiet) a progress line on stderr: done/total,
//   failed, running, ETA.
#ifndef FATHOM_SWEEP_LOCAL_RUNNER_H_
#define FATHOM_SWEEP_LOCAL_RUNNER_H_

#include <functional>
#include <string>
#include <vector>

#include "sweep/plan.h"

namespace fathom::sweep {

struct RunOptions {
  int jobs = 1;
  std::vector<std::string> only;  // run ids; empty = every run of the plan
  bool quiet = false;
  // One run, in the child: `fathom run`'s arguments -> its exit code (exceptions: 1).
  std::function<int(const std::vector<std::string>&)> run;
};

struct RunReport {
  int selected = 0;  // runs of the selection
  int skipped = 0;   // finished before this call
  int ok = 0;        // finished now with exit 0
  int failed = 0;    // finished now with another exit code or a signal
  int left = 0;      // not run (interrupted)
  bool interrupted = false;
  double wall_seconds = 0.0;
};

RunReport RunLocally(const std::string& dir, const Plan& plan, const RunOptions& options);

// "3,7,10-12" as ids of the plan (its id width: "0003"). Throws InputError on
// malformed text or an id the plan lacks.
std::vector<std::string> ParseIdList(const std::string& text, const Plan& plan);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_LOCAL_RUNNER_H_
