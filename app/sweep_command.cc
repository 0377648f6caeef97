// fathom sweep plan|run|collect|slurm: families of runs from a sweep file
// (docs/sweeps.md). The engine is in sweep/; this file is the command line.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <thread>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "app/run_directory.h"
#include "app/run_common.h"
#include "sim/error.h"
#include "sim/model.h"
#include "sim/plugin_loader.h"
#include "sim/world_loader.h"
#include "sweep/collect.h"
#include "sweep/compare.h"
#include "sweep/local_runner.h"
#include "sweep/plan.h"
#include "sweep/slurm.h"
#include "sweep/sweep_spec.h"
#include <fathom/text.h>

namespace fathom {
namespace {

namespace fs = std::filesystem;
using namespace fathom::sweep;

constexpr int kExitSomeRunsFailed = 5;  // fathom sweep run: every run ran, some failed (recorded)
constexpr int kExitInterrupted = 130;   // fathom sweep run: SIGINT/SIGTERM, finished runs kept

const char* kSweepUsage =
    "usage: fathom sweep COMMAND ...   (docs/sweeps.md)\n\n"
    "  plan SWEEP [--out DIR] [--force]   check the sweep file against its world, write DIR/plan.csv\n"
    "                                     (default DIR: sweeps/<sweep name>)\n"
    "  run DIR [-j N] [--only IDS] [--quiet] [--plugin-timeout S] [--timeout T]\n"
    "                                     run the plan here, N at a time (default: the number of CPUs);\n"
    "                                     resumable: finished runs are skipped; S: each run's --plugin-timeout;\n"
    "                                     T: a run's wall-time limit (stopped, recorded as failed)\n"
    "  collect DIR                        write DIR/results.csv, DIR/summary.md and DIR/plots/*.png\n"
    "  slurm DIR [--partition P] [--time T] [--max-parallel K] [--chunk C] [--cpus-per-task N] [--submit]\n"
    "                                     write DIR/slurm/sweep.sbatch (a job array); --submit runs sbatch\n"
    "                                     and prints the job id\n"
    "  compare DIR... --metric M --out PREFIX [--title T]\n"
    "                                     one metric across collected sweeps: PREFIX.md and PREFIX.png\n\n"
    "exit codes: 0 ok, 2 bad input, 5 (run) some runs failed (recorded, see collect), 130 (run) interrupted\n";

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string ThisExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw std::runtime_error("cannot find the fathom executable (/proc/self/exe): " + ec.message());
  return p.string();
}

std::string OneDir(const ParsedArgs& a, const std::string& sub, const std::string& what) {
  if (a.positionals.size() != 1)
    throw InputError("fathom sweep " + sub + ": expected one " + what + ", got " + std::to_string(a.positionals.size()) +
                     " arguments (fathom sweep --help)");
  return a.positionals[0];
}

// `fathom run ARGS` in a sweep's worker process, with main()'s error reporting.
int RunInWorker(const std::vector<std::string>& args) {
  try {
    return RunCommand(args);
  } catch (const InputError& e) {
    std::cerr << "fathom: error: " << e.what() << "\n";
    return kExitBadInput;
  } catch (const OutputError& e) {
    std::cerr << "fathom: error: " << e.what() << "\n";
    return kExitWriteFailed;
  } catch (const std::exception& e) {
    std::cerr << "fathom: internal error: " << e.what() << "\n";
    return kExitInternal;
  } catch (...) {
    std::cerr << "fathom: internal error: an exception that is not a std::exception\n";
    return kExitInternal;
  }
}

int PlanCommand(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> options = {{"out", true, false, "plan folder (default sweeps/<sweep name>)"},
                                           {"force", false, false, "replace a different plan there, and its runs"}};
  const ParsedArgs a = ParseArgs(args, options);
  const SweepSpec spec = LoadSweepFile(OneDir(a, "plan", "sweep file"));
  const WorldSpec world = LoadWorldFile(spec.world);
  const Plan plan = MakePlan(spec, world.seed);
  CheckPlan(spec, plan);
  const fs::path dir = a.Has("out") ? fs::path(a.Get("out")) : fs::path("sweeps") / spec.name;
  if (fs::is_regular_file(dir / "plan.csv") && ReadFile(dir / "plan.csv") == PlanCsv(plan) &&
      fs::is_regular_file(dir / "plan.json")) {
    WritePlan(dir.string(), plan);  // the same runs: keep what ran
    std::cerr << "[sweep] " << spec.name << ": plan unchanged, " << plan.rows.size() << " runs -> " << dir.string()
              << "/plan.csv\n";
    return kExitOk;
  }
  if (fs::exists(dir / "plan.json") && !a.Has("force"))
    throw InputError(dir.string() + " holds another plan: pass --force to replace it and its runs, or --out elsewhere");
  // A plan folder is a fathom-made directory (app/run_directory.h): --force
  // replaces only one that `fathom sweep plan` made and that holds nothing it
  // did not list; runs and results written there since then are not listed,
  // so such a folder is refused rather than emptied.
  RunDirectory out(dir, a.Has("force"), "sweep", {fs::path(spec.file), fs::path(spec.world)});
  out.Register("plan.csv");
  out.Register("plan.json");
  WritePlan(out.path().string(), plan);
  const std::string warning = out.Commit();
  if (!warning.empty()) std::cerr << "fathom: warning: " << warning << "\n";
  std::cerr << "[sweep] " << spec.name << ": " << plan.rows.size() << " runs (" << plan.design << ") -> "
            << dir.string() << "/plan.csv\n";
  return kExitOk;
}

int RunPlanCommand(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> options = {{"jobs", true, false, "runs at a time (-j N; default: the CPUs)"},
                                           {"only", true, false, "run only these ids: 3,7,10-12"},
                                           {"quiet", false, false, "no progress line and no closing line"},
                                           {"plugin-timeout", true, false,
                                            "each run's --plugin-timeout (fathom run), s of wall time"},
                                           {"timeout", true, false,
                                            "stop a run after this many s of wall time and record it as failed"}};
  const ParsedArgs a = ParseArgs(args, options);
  const std::string dir = OneDir(a, "run", "plan folder");
  const Plan plan = ReadPlan(dir);
  RunOptions o;
  const unsigned cpus = std::max(1u, std::thread::hardware_concurrency());
  o.jobs = a.Has("jobs") ? static_cast<int>(ParseOptionNumber("jobs", a.Get("jobs"), 1, 4096)) : static_cast<int>(cpus);
  if (a.Has("jobs") && std::to_string(o.jobs) != a.Get("jobs"))
    throw InputError("option --jobs: expected a whole number from 1 to 4096, got '" + a.Get("jobs") + "'");
  if (a.Has("only")) o.only = ParseIdList(a.Get("only"), plan);
  o.quiet = a.Has("quiet");
  o.run = RunInWorker;
  if (a.Has("plugin-timeout")) {
    ParseOptionNumber("plugin-timeout", a.Get("plugin-timeout"), 0.0, 1e9);  // refused here, not in every run
    o.run_args = {"--plugin-timeout", a.Get("plugin-timeout")};
  }
  if (a.Has("timeout")) o.timeout = ParseOptionNumber("timeout", a.Get("timeout"), 0.0, 1e9);
  // The plugins' libraries, loaded once here: every worker forked from this
  // process finds them mapped and relocated already (a bad world is left to
  // its run to report).
  PluginLoader preload;
  std::shared_ptr<const Model> warm;
  if (!plan.rows.empty()) try {
      warm = Model::Compile(LoadWorldFile(plan.world, plan.OverridesOf(plan.rows.front())), &preload);
    } catch (const std::exception&) {
    }
  const RunReport r = RunLocally(dir, plan, o);
  if (r.interrupted) {
    std::cerr << "[sweep] interrupted: " << (r.skipped + r.ok + r.failed) << " of " << r.selected
              << " runs finished and kept, " << r.left << " to do: `fathom sweep run " << dir << "` resumes\n";
    return kExitInterrupted;
  }
  if (!o.quiet) {
    char line[256];
    std::snprintf(line, sizeof line, "[sweep] %s: %d runs: %d ok, %d failed, %d already done, in %.1f s -> %s/runs\n",
                  plan.name.c_str(), r.selected, r.ok, r.failed, r.skipped, r.wall_seconds, dir.c_str());
    std::cerr << line;
  }
  return r.failed > 0 ? kExitSomeRunsFailed : kExitOk;
}

int CollectCommand(const std::vector<std::string>& args) {
  const ParsedArgs a = ParseArgs(args, {});
  const std::string dir = OneDir(a, "collect", "plan folder");
  const Plan plan = ReadPlan(dir);
  const CollectReport r = Collect(dir, plan);
  std::cerr << "[sweep] " << plan.name << ": " << r.runs << " runs: " << r.ok << " ok, " << r.failed << " failed, "
            << r.not_run << " not run -> " << dir << "/results.csv, summary.md"
            << (r.files.size() > 2 ? ", " + std::to_string(r.files.size() - 2) + (r.files.size() == 3 ? " plot" : " plots") +
                                         " in plots/"
                                   : "")
            << "\n";
  return kExitOk;
}

int SlurmCommand(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> options = {
      {"partition", true, false, "Slurm partition (default: the cluster's)"},
      {"time", true, false, "time limit of each array task, Slurm's format (e.g. 1:00:00)"},
      {"max-parallel", true, false, "at most K array tasks at once (--array=...%K)"},
      {"chunk", true, false, "runs per array task (default 1)"},
      {"cpus-per-task", true, false, "CPUs per array task, its runs at a time (default 1)"},
      {"submit", false, false, "submit with sbatch and print the job id"}};
  const ParsedArgs a = ParseArgs(args, options);
  const std::string dir = OneDir(a, "slurm", "plan folder");
  const Plan plan = ReadPlan(dir);
  const auto whole = [&](const std::string& name, int lo) {
    const double v = ParseOptionNumber(name, a.Get(name), lo, 1e6);
    if (v != static_cast<int>(v))
      throw InputError("option --" + name + ": expected a whole number, got '" + a.Get(name) + "'");
    return static_cast<int>(v);
  };
  SlurmOptions o;
  o.partition = a.Get("partition");
  o.time = a.Get("time");
  if (a.Has("max-parallel")) o.max_parallel = whole("max-parallel", 1);
  if (a.Has("chunk")) o.chunk = whole("chunk", 1);
  if (a.Has("cpus-per-task")) o.cpus_per_task = whole("cpus-per-task", 1);
  for (const std::string& v : {o.partition, o.time})
    if (v.find_first_of(" \t\r\n'\"\\$`;") != std::string::npos)
      throw InputError("fathom sweep slurm: '" + v + "': blanks, quotes and shell characters are not allowed");
  o.fathom_exe = ThisExecutable();
  const SlurmScript s = WriteSlurmScript(dir, plan, o);
  if (s.tasks == 0) {
    std::cerr << "[sweep] " << plan.name << ": every run is finished; nothing to submit\n";
    return kExitOk;
  }
  std::cerr << "[sweep] " << plan.name << ": " << s.runs << " runs in " << s.tasks << " array tasks -> " << s.path
            << "\n";
  if (a.Has("submit")) std::cout << SubmitSlurmScript(s.path) << "\n";
  return kExitOk;
}

int CompareCommand(const std::vector<std::string>& args) {
  const std::vector<OptionSpec> options = {{"metric", true, false, "the metric (a results.csv column)"},
                                           {"out", true, false, "PREFIX: writes PREFIX.md and PREFIX.png"},
                                           {"title", true, false, "the table's and the figure's title"}};
  const ParsedArgs a = ParseArgs(args, options);
  if (a.positionals.empty()) throw InputError("fathom sweep compare: expected one or more collected plan folders");
  if (!a.Has("metric") || !a.Has("out")) throw InputError("fathom sweep compare: --metric and --out are required");
  const fs::path parent = fs::path(a.Get("out")).parent_path();
  if (!parent.empty() && !fs::is_directory(parent))
    throw InputError("fathom sweep compare: --out " + a.Get("out") + ": the folder " + parent.string() + " does not exist");
  Compare(a.positionals, a.Get("metric"), a.Get("out"), a.Get("title"));
  std::cerr << "[sweep] " << a.positionals.size() << " sweeps compared -> " << a.Get("out") << ".md, " << a.Get("out")
            << ".png\n";
  return kExitOk;
}

}  // namespace

int SweepCommand(const std::vector<std::string>& argv) {
  if (argv.empty() || argv[0] == "--help" || argv[0] == "-h" || argv[0] == "help") {
    std::cout << kSweepUsage;
    return argv.empty() ? kExitBadInput : kExitOk;
  }
  const std::string sub = argv[0];
  for (const std::string& a : argv)
    if (a == "--help" || a == "-h") {
      std::cout << kSweepUsage;
      return kExitOk;
    }
  std::vector<std::string> args;
  for (size_t i = 1; i < argv.size(); ++i) {  // -j N and -jN are --jobs
    if (argv[i] == "-j") args.push_back("--jobs");
    else if (argv[i].rfind("-j", 0) == 0 && argv[i].size() > 2 && std::isdigit(static_cast<unsigned char>(argv[i][2])))
      args.push_back("--jobs=" + argv[i].substr(2));
    else args.push_back(argv[i]);
  }
  if (sub == "plan") return PlanCommand(args);
  if (sub == "run") return RunPlanCommand(args);
  if (sub == "collect") return CollectCommand(args);
  if (sub == "slurm") return SlurmCommand(args);
  if (sub == "compare") return CompareCommand(args);
  throw InputError("fathom sweep: unknown command '" + sub + "'" +
                   DidYouMean(sub, {"plan", "run", "collect", "slurm", "compare"}) +
                   " (fathom sweep --help)");
}

}  // namespace fathom
