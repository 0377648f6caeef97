// One job slot of `fathom sweep run` (sweep/local_runner.h): a long-lived
// worker process, forked from the sweep, that runs the runs it is sent one
// after another, each by calling `run` (the CLI passes the function behind
// `fathom run`) with the arguments
//   WORLD --out DIR/runs/<id>.partial --seed S --quiet --set path=value ... [--plugin-timeout T]
// A worker keeps what the sweep had loaded before the fork (the executable and
// its libraries, the plugins' libraries) and what its own first run warmed up
// (lazily bound symbols, allocator arenas, page tables), so a run pays neither
// an exec nor a fork; every run compiles its world afresh (sim/model.h) and
// starts from its own seed, so it writes exactly what `fathom run` writes.
// Plugins keep no global state (docs/plugin-guide.md), so runs of one worker
// do not interfere; tests/sweep/test_sweep_run.cc checks it byte for byte.
//
// Per run the worker points its stdout and stderr at status/<id>.log, runs,
// and records the run itself (RecordRun, sweep/run_state.h) with SIGINT and
// SIGTERM held back, then replies on its pipe. A run that ends the process (a
// crash, abort(), exit() in a plugin, a plugin timeout: app/run_guard.h ends
// it with _exit and the run's exit code) ends only its worker: the sweep sees
// the pipe close, records the run from the worker's exit status and log, and
// starts a new worker for the slot. A run stopped by SIGINT/SIGTERM (exit
// 130/143) is not recorded by the worker: the sweep decides (stopping: the
// run is discarded; otherwise: recorded as failed).
//
// The protocol, one pipe each way, fixed-size messages (atomic on a pipe):
// the sweep writes a plan row index (int32); the worker answers with a
// WorkerReply. End of the request pipe: the worker exits 0.
#ifndef FATHOM_SWEEP_WORKER_H_
#define FATHOM_SWEEP_WORKER_H_

#include <sys/types.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "sweep/plan.h"

namespace fathom::sweep {

// One run, in the worker: `fathom run`'s arguments -> its exit code.
using RunFunction = std::function<int(const std::vector<std::string>&)>;

struct WorkerReply {
  int32_t row = -1;        // index into the plan's rows
  int32_t exit_code = 0;   // the run's
  int32_t recorded = 0;    // 1: the worker recorded it; 0: left to the sweep
  int32_t unused = 0;
  double wall_seconds = 0.0;
};

struct Worker {
  pid_t pid = -1;
  int requests = -1;  // the sweep's end: write row indices
  int replies = -1;   // the sweep's end: read WorkerReply
};

// `fathom run`'s arguments for a row of the plan, `extra` last (e.g. --plugin-timeout 2).
std::vector<std::string> RunArguments(const std::string& dir, const Plan& plan, const Plan::Row& row,
                                      const std::vector<std::string>& extra);

// Forks a worker. `close_in_worker`: descriptors of the sweep's that the
// worker must not hold (the other workers' pipes, so that their ends close
// when the sweep closes them). Throws std::runtime_error.
Worker StartWorker(const std::string& dir, const Plan& plan, const RunFunction& run,
                   const std::vector<std::string>& extra, const std::vector<int>& close_in_worker);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_WORKER_H_
