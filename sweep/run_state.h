// Where a plan folder keeps each run, and whether a run is finished
// (docs/sweeps.md, "The plan folder"):
//   runs/<id>/          the run, exactly as `fathom run` writes it
//   runs/<id>.partial/  a run being written (renamed to runs/<id>/ when its
//                       process has ended, so runs/<id>/ is never half a run)
//   status/<id>.json    how the run ended: exit code, signal, wall seconds,
//                       its stderr as the message, the worker's pid; written
//                       atomically after the rename
//   status/<id>.log     its stderr while it runs
// A run is finished when status/<id>.json exists and runs/<id>/summary.json
// does (a complete summary: fathom run writes it atomically, also for a run
// that diverged or whose plugin failed). Anything else is redone.
#ifndef FATHOM_SWEEP_RUN_STATE_H_
#define FATHOM_SWEEP_RUN_STATE_H_

#include <filesystem>
#include <string>

namespace fathom::sweep {

struct RunStatus {
  bool present = false;  // status/<id>.json exists and reads
  int exit_code = 0;     // the process's exit code, 128 + signal when killed
  int signal = 0;        // the signal that ended it, 0 if it exited
  double wall_seconds = 0.0;
  std::string message;   // its stderr, trimmed
  int worker_pid = 0;    // the worker process that ran it (sweep/worker.h), 0 if not known
};

std::filesystem::path RunDir(const std::string& dir, const std::string& id);
std::filesystem::path PartialDir(const std::string& dir, const std::string& id);
std::filesystem::path StatusPath(const std::string& dir, const std::string& id);
std::filesystem::path StatusLogPath(const std::string& dir, const std::string& id);

RunStatus ReadStatus(const std::string& dir, const std::string& id);
void WriteStatus(const std::string& dir, const std::string& id, const RunStatus& s);
bool IsFinished(const std::string& dir, const std::string& id);

// How a run ended, recorded: its stderr (status/<id>.log, trimmed, without the
// line naming the .partial folder) as the message, runs/<id>.partial renamed
// to runs/<id>/ (replacing what was there), status/<id>.json written, the log
// removed. `signal` 0 for a run that exited with `exit_code`. Called by the
// worker that ran it, or by the sweep when the worker died (sweep/worker.h).
// Throws InputError / OutputError when a rename or write fails.
// `note`, when given, is the message's first line (e.g. that the sweep stopped the run).
RunStatus RecordRun(const std::string& dir, const std::string& id, int exit_code, int signal, double wall_seconds,
                    int worker_pid, const std::string& note = "");

// Removes what a run that was stopped with the sweep left: runs/<id>.partial
// and status/<id>.log (fathom wrote both). Throws InputError.
void DiscardRun(const std::string& dir, const std::string& id);

// Removes everything of a run that is about to be (re)done: runs/<id>.partial,
// runs/<id>/ and status/<id>.json. Throws InputError.
void ClearRun(const std::string& dir, const std::string& id);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_RUN_STATE_H_
