// What `fathom run` and `fathom render` share: the run options, loading the
// world with its command-line overrides, the run directory (app/run_directory.h),
// the step loop with its progress line, error handling and abnormal ends
// (app/run_guard.h), and summary.json.
#ifndef FATHOM_APP_RUN_COMMON_H_
#define FATHOM_APP_RUN_COMMON_H_

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "app/args.h"
#include "app/run_directory.h"
#include "sim/simulation.h"
#include "sim/world_spec.h"

namespace fathom {

// --out --duration --seed --set --quiet --force --allow-long --plugin-timeout (without --help).
const std::vector<OptionSpec>& RunOptionSpecs();

struct RunSetup {
  WorldSpec spec;             // --set, --duration and --seed applied
  std::filesystem::path dir;  // --out, default runs/<world-name>
  bool force = false;
  bool quiet = false;
  bool allow_long = false;  // more than kMaxSteps physics steps (sim/run_length.h)
  double plugin_timeout = 10.0;  // s of wall time for one plugin callback, 0 = no limit
};

// Reads the one positional world file and the run options of `a`. `command`
// names the subcommand in messages ("run", "render"). Throws InputError.
RunSetup PrepareRun(const ParsedArgs& a, const std::string& command);

// The run directory of `sim` (kind "run"): --out, replaced only as
// app/run_directory.h allows, never holding the world or a vehicle model.
// Throws InputError / OutputError.
std::unique_ptr<RunDirectory> MakeRunDirectory(const Simulation& sim, const RunSetup& setup);

// Opens the vehicle logs in `dir` (listed in its manifest first).
void OpenRunLogs(Simulation& sim, RunDirectory& dir);

// Runs `sim` to its end with the progress line (unless quiet or stderr is not a
// terminal), calling `after_step` after every physics step when given, under a
// RunGuard (SIGINT/SIGTERM stop at the end of a step; crashes, exit() and hung
// plugins end with a summary). Then `before_summary` (e.g. the last frames),
// the logs are flushed, summary.json is written, and a run that ended well
// replaces the previous one (RunDirectory::Commit). Returns the exit code
// (exit_codes.h): divergence 3, plugin failures 4, a failed write 5, a signal
// 128 + its number, with partial output kept.
int ExecuteRun(Simulation& sim, const RunSetup& setup, RunDirectory& dir, const std::function<void()>& after_step = {},
               const std::function<void()>& before_summary = {});

}  // namespace fathom

#endif  // FATHOM_APP_RUN_COMMON_H_
