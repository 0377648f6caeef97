// What `fathom run` and `fathom render` share: the run options, loading the
// world with its command-line overrides, the run directory, the step loop with
// its progress line and error handling, and summary.json.
#ifndef FATHOM_APP_RUN_COMMON_H_
#define FATHOM_APP_RUN_COMMON_H_

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "app/args.h"
#include "sim/simulation.h"
#include "sim/world_spec.h"

namespace fathom {

// --out --duration --seed --set --quiet --force --allow-long (without --help).
const std::vector<OptionSpec>& RunOptionSpecs();

struct RunSetup {
  WorldSpec spec;             // --set, --duration and --seed applied
  std::filesystem::path dir;  // --out, default runs/<world-name>
  bool force = false;
  bool quiet = false;
  bool allow_long = false;  // more than kMaxSteps physics steps (sim/run_length.h)
};

// Reads the one positional world file and the run options of `a`. `command`
// names the subcommand in messages ("run", "render"). Throws InputError.
RunSetup PrepareRun(const ParsedArgs& a, const std::string& command);

// Creates the run directory; with `force`, replaces an earlier run there (one
// holding a summary.json), never any other folder. Throws InputError.
// `marker` is the file that identifies such a directory (fathom run writes
// summary.json, fathom identify identified.json).
void PrepareRunDirectory(const std::filesystem::path& dir, bool force, const std::string& marker = "summary.json");

// Runs `sim` to its end with the progress line (unless quiet or stderr is not a
// terminal), calling `after_step` after every physics step when given, then
// writes summary.json and prints the closing line. Returns the exit code
// (exit_codes.h): divergence and plugin failures become 3 and 4 with partial
// output kept.
int ExecuteRun(Simulation& sim, const RunSetup& setup, const std::function<void()>& after_step = {});

}  // namespace fathom

#endif  // FATHOM_APP_RUN_COMMON_H_
