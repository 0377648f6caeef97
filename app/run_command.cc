// fathom run WORLD [--out DIR] [--duration S] [--seed N] [--set path=value ...] [--quiet] [--force]
//                  [--plugin-timeout S]
#include <iostream>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/run_common.h"
#include "sim/plugin_loader.h"
#include "sim/run_length.h"
#include "sim/simulation.h"

namespace fathom {

int RunCommand(const std::vector<std::string>& argv) {
  std::vector<OptionSpec> options = RunOptionSpecs();
  options.push_back({"help", false, false, "this help"});
  const ParsedArgs a = ParseArgs(argv, options);
  if (a.Has("help")) {
    std::cout << "usage: fathom run WORLD [options]\n\nRuns WORLD headless, as fast as possible.\n\n"
              << OptionsHelp(options);
    return kExitOk;
  }
  const RunSetup setup = PrepareRun(a, "run");
  PluginLoader loader;
  Simulation sim(setup.spec, &loader);
  CheckRunLength(sim, setup.allow_long);
  const std::unique_ptr<RunDirectory> dir = MakeRunDirectory(sim, setup);
  OpenRunLogs(sim, *dir);
  return ExecuteRun(sim, setup, *dir);
}

}  // namespace fathom
