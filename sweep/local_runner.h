// Runs a plan's runs on this machine (`fathom sweep run`), at most `jobs` at a
// time: one job slot per job, each a long-lived worker process forked from
// this one (sweep/worker.h) that runs its runs one after another with the
// function behind `fathom run`, so a run is exactly what `fathom run` writes
// and pays no exec and no fork. A run that crashes, aborts or times out ends
// only its worker: the run is recorded as failed and a new worker takes the
// slot. This process only hands out runs and counts what comes back; it must
// be single-threaded (it forks). Layout and the finished rule:
// sweep/run_state.h.
//
// - Finished runs are skipped; anything else of a selected run (a .partial
//   folder, a run folder without a complete summary) is removed and redone.
// - A run that fails (exit 2, 3, 4, 1, or killed by a signal) is recorded in
//   status/<id>.json with its exit code and stderr, and the sweep goes on.
// - A run past RunOptions::timeout is stopped (SIGTERM, then SIGKILL) and
//   recorded as failed.
// - SIGINT or SIGTERM: no new run starts; the running ones get SIGINT, their
//   partial output is removed, everything finished is kept, and the next
//   `fathom sweep run` resumes.
// - On a terminal (and not quiet) a progress line on stderr: done/total,
//   failed, running, ETA.
#ifndef FATHOM_SWEEP_LOCAL_RUNNER_H_
#define FATHOM_SWEEP_LOCAL_RUNNER_H_

#include <string>
#include <vector>

#include "sweep/plan.h"
#include "sweep/worker.h"

namespace fathom::sweep {

struct RunOptions {
  int jobs = 1;
  std::vector<std::string> only;  // run ids; empty = every run of the plan
  bool quiet = false;
  // One run, in a worker: `fathom run`'s arguments -> its exit code (exceptions: 1).
  RunFunction run;
  // Arguments added to every run's (`fathom run`'s), e.g. {"--plugin-timeout", "2"}.
  std::vector<std::string> run_args;
  // Wall seconds a run may take, 0 = no limit. Then its worker gets SIGTERM (the
  // run stops at the end of its step, summary "interrupted", and the worker goes
  // on); if the run has not ended kTimeoutGrace seconds later, SIGKILL (the
  // worker ends). Either way the run is recorded as failed, its message first
  // saying it timed out.
  double timeout = 0.0;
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

constexpr double kTimeoutGrace = 2.0;  // s from SIGTERM to SIGKILL for a run past RunOptions::timeout

RunReport RunLocally(const std::string& dir, const Plan& plan, const RunOptions& options);

// "3,7,10-12" as ids of the plan (its id width: "0003"). Throws InputError on
// malformed text or an id the plan lacks.
std::vector<std::string> ParseIdList(const std::string& text, const Plan& plan);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_LOCAL_RUNNER_H_
