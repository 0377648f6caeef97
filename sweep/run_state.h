// Where a plan folder keeps each run, and whether a run is finished
// (docs/sweeps.md, "The plan folder"):
//   runs/<id>/          the run, exactly as `fathom run` writes it
//   runs/<id>.partial/  a run being written (renamed to runs/<id>/ when its
//                       process has ended, so runs/<id>/ is never half a run)
//   status/<id>.json    how the run's process ended: exit code, signal, wall
//                       seconds, its stderr as the message; written atomically
//                       after the rename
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
};

std::filesystem::path RunDir(const std::string& dir, const std::string& id);
std::filesystem::path PartialDir(const std::string& dir, const std::string& id);
std::filesystem::path StatusPath(const std::string& dir, const std::string& id);
std::filesystem::path StatusLogPath(const std::string& dir, const std::string& id);

RunStatus ReadStatus(const std::string& dir, const std::string& id);
void WriteStatus(const std::string& dir, const std::string& id, const RunStatus& s);
bool IsFinished(const std::string& dir, const std::string& id);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_RUN_STATE_H_
