// fathom — underwater-vehicle simulator. `fathom help` lists the commands.
#include <iostream>
#include <string>
#include <vector>

#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/run_guard.h"
#include "app/vehicle_command.h"
#include "sim/error.h"
#include <fathom/text.h>

#ifndef FATHOM_VERSION
#define FATHOM_VERSION "0.0.0"
#endif

namespace {

const char* kUsage =
    "usage: fathom COMMAND [args]\n\n"
    "commands:\n"
    "  run WORLD [options]   run a world headless, write logs and summary.json (fathom run --help)\n"
    "  render WORLD [opts]   run it and write PNG frames (and an mp4), no GPU needed (fathom render --help)\n"
    "  plugins [NAME]        list the plugins on the search path with their parameters\n"
    "  identify LOG --model URDF  identify added mass and damping from a log, write the model back (docs/sysid.md)\n"
    "  plot RUN_DIR          PNG figures of a run: top view, states vs references, tau, thrusters, cross-track\n"
    "  sweep plan|run|collect|slurm|compare  grids and Monte Carlo of runs, here or on Slurm (docs/sweeps.md)\n"
    "  vehicle MODEL         print a model's mass, thrusters, configuration matrix T and thrust limits\n"
    "  bench [--json] [--quick]  how fast fathom runs here, as ratios to a bare Bullet step in the same run\n"
    "  version               print the version\n\n"
    "exit codes: 0 ok, 2 bad input, 3 the simulation diverged, 4 a plugin failed, crashed, hung or called exit(),\n"
    "  5 an output could not be written, 130/143 stopped by SIGINT/SIGTERM, 1 internal error (README, Exit codes)\n";

}  // namespace

int main(int argc, char** argv) {
  // A plugin that crashes or calls exit() is named, even while a world loads.
  fathom::InstallCrashHandlers();
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    std::cout << kUsage;
    return args.empty() ? fathom::kExitBadInput : fathom::kExitOk;
  }
  const std::string cmd = args[0];
  args.erase(args.begin());
  try {
    if (cmd == "run") return fathom::RunCommand(args);
    if (cmd == "render") return fathom::RenderCommand(args);
    if (cmd == "vehicle") return fathom::VehicleCommand(args);
    if (cmd == "plugins") return fathom::PluginsCommand(args);
    if (cmd == "identify") return fathom::IdentifyCommand(args);
    if (cmd == "plot") return fathom::PlotCommand(args);
    if (cmd == "sweep") return fathom::SweepCommand(args);
    if (cmd == "bench") return fathom::BenchCommand(args);
    if (cmd == "version" || cmd == "--version") {
      std::cout << "fathom " << FATHOM_VERSION << "\n";
      return fathom::kExitOk;
    }
    std::cerr << "fathom: unknown command '" << cmd << "'"
              << fathom::DidYouMean(cmd, {"run", "render", "identify", "plot", "plugins", "sweep", "vehicle", "bench", "version", "help"}) << "\n"
              << kUsage;
    return fathom::kExitBadInput;
  } catch (const fathom::InputError& e) {
    std::cerr << "fathom: error: " << e.what() << "\n";
    return fathom::kExitBadInput;
  } catch (const fathom::OutputError& e) {
    std::cerr << "fathom: error: " << e.what() << "\n";
    return fathom::kExitWriteFailed;
  } catch (const std::exception& e) {
    std::cerr << "fathom: internal error: " << e.what() << "\n";
    return fathom::kExitInternal;
  } catch (...) {
    std::cerr << "fathom: internal error: an exception that is not a std::exception\n";
    return fathom::kExitInternal;
  }
}
