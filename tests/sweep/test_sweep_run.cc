// fathom sweep end to end through the CLI: plan, run -j 2 with runs that fail,
// each run byte-identical to `fathom run`, resuming, --only, SIGINT, the
// progress line on a terminal, collect's tables and plots, the Slurm script.
#include <gtest/gtest.h>
#include <pty.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <nlohmann/json.hpp>
#include <thread>

#include "support/world_fixture.h"
#include "sweep/csv_table.h"
#include "sweep/local_runner.h"
#include "sweep/stats.h"

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;
using fathom::testing::ReadFile;

const std::string kWorld = std::string(FATHOM_SOURCE_DIR) + "/tests/data/sweep_tiny.world";

const char* kSweep = R"(<sweep name="tiny" world="@WORLD@">
  <parameter path="water.density" values="1000 1025"/>
  <parameter path="vehicle[rov].plugin[scripted_wrench].constant.wrench">
    <value>20 0 0 0 0 5</value>
    <value>1e15 0 0 0 0 0</value>
  </parameter>
  <replicates count="2" first_seed="3"/>
  <metric name="x" path="vehicles.rov.final_state.x"/>
  <metric name="u" path="vehicles.rov.final_state.u"/>
</sweep>
)";

struct Result {
  int code;
  std::string err, out;
};

Result Fathom(const std::string& args) {
  const std::string dir = fathom::testing::TempDir("fathom_cmd");
  const std::string cmd = std::string(FATHOM_EXE) + " " + args + " >" + dir + "/out 2>" + dir + "/err";
  const int st = std::system(cmd.c_str());
  Result r{WIFEXITED(st) ? WEXITSTATUS(st) : -1, ReadFile(dir + "/err"), ReadFile(dir + "/out")};
  fs::remove_all(dir);
  return r;
}

std::string Replace(std::string s, const std::string& from, const std::string& to) {
  for (size_t p = 0; (p = s.find(from, p)) != std::string::npos; p += to.size()) s.replace(p, from.size(), to);
  return s;
}

// A folder with tiny.sweep (sweep text `sweep`, @WORLD@ the shared test world).
std::string MakeSweepDir(const std::string& sweep = kSweep) {
  const std::string dir = fathom::testing::TempDir("fathom_sweep");
  std::ofstream(dir + "/tiny.sweep") << Replace(sweep, "@WORLD@", kWorld);
  return dir;
}

nlohmann::json Summary(const std::string& path) {
  std::ifstream in(path);
  nlohmann::json j = nlohmann::json::parse(in);
  for (const char* k : {"wall_seconds", "real_time_factor", "steps_per_second"}) j.erase(k);
  return j;
}

TEST(SweepRun, PlanRunResumeCollect) {
  const std::string d = MakeSweepDir();
  const std::string plan = d + "/plan";
  Result r = Fathom("sweep plan " + d + "/tiny.sweep --out " + plan);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "[sweep] tiny: 8 runs (grid) -> " + plan + "/plan.csv\n");
  const std::string csv = ReadFile(plan + "/plan.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "id,seed,water.density,vehicle[rov].plugin[scripted_wrench].constant.wrench");
  // The same plan again: unchanged; another one: refused without --force.
  r = Fathom("sweep plan " + d + "/tiny.sweep --out " + plan);
  EXPECT_EQ(r.code, 0);
  EXPECT_EQ(r.err, "[sweep] tiny: plan unchanged, 8 runs -> " + plan + "/plan.csv\n");
  EXPECT_EQ(ReadFile(plan + "/plan.csv"), csv);

  r = Fathom("sweep run " + plan + " -j 2");
  EXPECT_EQ(r.code, 5) << r.err;  // some runs failed
  EXPECT_NE(r.err.find("[sweep] tiny: 8 runs: 4 ok, 4 failed, 0 already done, in "), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[sweep] run 0002 failed (exit 3): "), std::string::npos) << r.err;
  const sweep::CsvTable t = ReadCsv(plan + "/plan.csv");
  for (const auto& row : t.rows) {
    const std::string id = row[0], run = plan + "/runs/" + id;
    EXPECT_FALSE(fs::exists(run + ".partial")) << id;
    EXPECT_FALSE(fs::exists(plan + "/status/" + id + ".log")) << id;
    std::ifstream sin(plan + "/status/" + id + ".json");
    const nlohmann::json st = nlohmann::json::parse(sin);
    const bool diverges = row[3].rfind("1e15", 0) == 0;
    EXPECT_EQ(st["exit_code"], diverges ? 3 : 0) << id;
    // The run is exactly what fathom run writes.
    const std::string ref = d + "/ref" + id;
    const Result rr = Fathom("run " + kWorld + " --out " + ref + " --quiet --seed " + row[1] +
                             " --set water.density=" + row[2] + " --set 'vehicle[rov].plugin[scripted_wrench].constant.wrench=" +
                             row[3] + "'");
    EXPECT_EQ(rr.code, diverges ? 3 : 0);
    EXPECT_EQ(ReadFile(run + "/rov.csv"), ReadFile(ref + "/rov.csv")) << id;
    EXPECT_FALSE(ReadFile(run + "/rov.csv").empty());
    EXPECT_EQ(Summary(run + "/summary.json"), Summary(ref + "/summary.json")) << id;
    if (diverges) EXPECT_NE(st["message"].get<std::string>().find("diverged"), std::string::npos) << st.dump();
    if (diverges) EXPECT_EQ(st["message"].get<std::string>().find("partial output kept"), std::string::npos);
  }

  // Resume: all finished, nothing redone.
  const auto mtime = fs::last_write_time(plan + "/runs/0000/rov.csv");
  r = Fathom("sweep run " + plan + " -j2");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("8 runs: 0 ok, 0 failed, 8 already done"), std::string::npos) << r.err;
  EXPECT_EQ(fs::last_write_time(plan + "/runs/0000/rov.csv"), mtime);
  // A half-written run is redone, a stale .partial removed.
  const std::string rov0 = ReadFile(plan + "/runs/0000/rov.csv");
  fs::remove(plan + "/runs/0000/summary.json");
  fs::create_directories(plan + "/runs/0001.partial");
  std::ofstream(plan + "/runs/0001.partial/rov.csv") << "t,x\n0,";
  r = Fathom("sweep run " + plan + " --jobs 1");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.err.find("8 runs: 1 ok, 0 failed, 7 already done"), std::string::npos) << r.err;
  EXPECT_EQ(ReadFile(plan + "/runs/0000/rov.csv"), rov0);
  EXPECT_TRUE(fs::exists(plan + "/runs/0000/summary.json"));
  // 0001.partial was not in the redo set (0001 is finished) but is ours: it stays until 0001 is redone.
  fs::remove_all(plan + "/runs/0001.partial");

  // collect
  r = Fathom("sweep collect " + plan);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "[sweep] tiny: 8 runs: 4 ok, 4 failed, 0 not run -> " + plan +
                       "/results.csv, summary.md, 2 plots in plots/\n");
  const sweep::CsvTable res = ReadCsv(plan + "/results.csv");
  EXPECT_EQ(res.header, (std::vector<std::string>{"id", "seed", "water.density",
                                                  "vehicle[rov].plugin[scripted_wrench].constant.wrench", "status",
                                                  "exit_code", "x", "u", "wall_seconds", "message"}));
  ASSERT_EQ(res.rows.size(), 8u);
  std::vector<double> x_all, x_1000;
  for (const auto& row : res.rows) {
    std::ifstream in(plan + "/runs/" + row[0] + "/summary.json");
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(row[4], j["status"].get<std::string>());
    if (row[4] != "ok") {
      EXPECT_EQ(row[4], "diverged");
      EXPECT_EQ(row[5], "3");
      EXPECT_NE(row[9].find("diverged"), std::string::npos);
      continue;
    }
    EXPECT_EQ(row[6], FormatDouble(j["vehicles"]["rov"]["final_state"]["x"].get<double>()));
    x_all.push_back(std::stod(row[6]));
    if (row[2] == "1000") x_1000.push_back(std::stod(row[6]));
    EXPECT_GT(std::stod(row[6]), 0.1);  // 20 N of surge for 1 s moves it forward
  }
  const std::string md = ReadFile(plan + "/summary.md");
  const auto num = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.6g", v);
    return std::string(b);
  };
  const Stats all = Describe(x_all), s1000 = Describe(x_1000);
  EXPECT_NE(md.find("| all | 4 | " + num(all.mean) + " | " + num(all.std) + " | " + num(all.min) + " | " +
                    num(all.max) + " | [" + num(all.ci_lo) + ", " + num(all.ci_hi) + "] |"),
            std::string::npos)
      << md;
  EXPECT_NE(md.find("| 1000 | 2 | " + num(s1000.mean) + " | 0 | "), std::string::npos) << md;
  EXPECT_NE(md.find("| 0002 | diverged | 3 | "), std::string::npos) << md;
  for (const char* png : {"/plots/x-vs-water.density.png", "/plots/u-vs-water.density.png"})
    EXPECT_EQ(ReadFile(plan + png).substr(1, 3), "PNG") << png;
  // Collect twice: the same bytes.
  const std::string res1 = ReadFile(plan + "/results.csv"), png1 = ReadFile(plan + "/plots/x-vs-water.density.png");
  EXPECT_EQ(Fathom("sweep collect " + plan).code, 0);
  EXPECT_EQ(ReadFile(plan + "/results.csv"), res1);
  EXPECT_EQ(ReadFile(plan + "/plots/x-vs-water.density.png"), png1);

  // compare: one metric of collected sweeps side by side (here the same one twice).
  r = Fathom("sweep compare " + plan + " " + plan + " --metric x --out " + d + "/cmp --title T");
  ASSERT_EQ(r.code, 0) << r.err;
  std::vector<double> sorted = x_all;
  std::sort(sorted.begin(), sorted.end());
  const auto g4 = [](double v) {
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v);
    return std::string(b);
  };
  // p50 and p95 by nearest rank of 4 values: ranks 2 and 4.
  const std::string row = "| tiny | 8 | 4 | 4 | " + g4(all.mean) + " | " + g4(all.std) + " | " + g4(sorted[0]) + " | " +
                          g4(sorted[1]) + " | " + g4(sorted[3]) + " | " + g4(sorted[3]) + " | [" + g4(all.ci_lo) + ", " +
                          g4(all.ci_hi) + "] |\n";
  const std::string cmp = ReadFile(d + "/cmp.md");
  EXPECT_EQ(cmp.substr(0, 4), "# T\n");
  EXPECT_NE(cmp.find(row + row), std::string::npos) << cmp << "\nexpected " << row;
  EXPECT_EQ(ReadFile(d + "/cmp.png").substr(1, 3), "PNG");
  r = Fathom("sweep compare " + plan + " --metric xx --out " + d + "/cmp");
  EXPECT_EQ(r.err, "fathom: error: " + plan + "/results.csv: no column 'xx' (did you mean 'x'?)\n");

  // A different plan into the same folder is refused (its runs would be lost).
  std::ofstream(d + "/tiny.sweep") << Replace(Replace(kSweep, "1000 1025", "1000 1030"), "@WORLD@", kWorld);
  r = Fathom("sweep plan " + d + "/tiny.sweep --out " + plan);
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "fathom: error: " + plan + " holds another plan: pass --force to replace it and its runs, or --out elsewhere\n");
  fs::remove_all(d);
}

TEST(SweepRun, OnlyAndErrors) {
  const std::string d = MakeSweepDir();
  const std::string plan = d + "/plan";
  ASSERT_EQ(Fathom("sweep plan " + d + "/tiny.sweep --out " + plan).code, 0);
  Result r = Fathom("sweep run " + plan + " --only 1,4-5 --quiet");
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "");
  std::vector<std::string> have;
  for (const auto& e : fs::directory_iterator(plan + "/runs")) have.push_back(e.path().filename().string());
  std::sort(have.begin(), have.end());
  EXPECT_EQ(have, (std::vector<std::string>{"0001", "0004", "0005"}));
  r = Fathom("sweep run " + plan + " --only 9");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "fathom: error: the plan has no run '0009' (ids 0000 to 0007)\n");
  r = Fathom("sweep run " + plan + " --only 3-1");
  EXPECT_EQ(r.err, "fathom: error: option --only: the range 3-1 runs backwards\n");
  r = Fathom("sweep run " + plan + " -j 0");
  EXPECT_EQ(r.err, "fathom: error: option --jobs: expected a number in [1, 4096], got '0'\n");
  r = Fathom("sweep run " + d + "/nothing");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.err, "fathom: error: " + d + "/nothing/plan.json: cannot read the plan: is " + d +
                       "/nothing a plan folder (made by fathom sweep plan)?\n");
  r = Fathom("sweep plam x");
  EXPECT_EQ(r.err, "fathom: error: fathom sweep: unknown command 'plam' (did you mean 'plan'?) (fathom sweep --help)\n");
  // collect with a metric path that is in no summary.json
  std::ofstream(d + "/bad.sweep") << Replace(Replace(kSweep, "final_state.u", "final_state.uu"), "@WORLD@", kWorld);
  ASSERT_EQ(Fathom("sweep plan " + d + "/bad.sweep --out " + d + "/bad").code, 0);
  ASSERT_EQ(Fathom("sweep run " + d + "/bad --only 0 --quiet").code, 0);
  r = Fathom("sweep collect " + d + "/bad");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(d + "/bad.sweep: <metric name=\"u\" path=\"vehicles.rov.final_state.uu\">: in run 0000's "
                           "summary.json: no key 'uu' in vehicles.rov.final_state (keys: x, y, z, roll, pitch, yaw, "
                           "u, v, w, p, q, r) (did you mean 'u'?)"),
            std::string::npos)
      << r.err;
  // Planting into a folder that is not a plan is refused, even with --force.
  fs::create_directories(d + "/other");
  std::ofstream(d + "/other/keep.txt") << "mine";
  r = Fathom("sweep plan " + d + "/tiny.sweep --out " + d + "/other --force");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--force: refusing to replace " + d + "/other: fathom did not make it"), std::string::npos)
      << r.err;
  EXPECT_EQ(ReadFile(d + "/other/keep.txt"), "mine");
  EXPECT_EQ(ReadFile(d + "/other/keep.txt"), "mine");
  fs::remove_all(d);
}

// SIGINT to the sweep alone (as `kill` sends it), and to its whole process
// group (as Ctrl-C on a terminal does: the workers get it too).
TEST(SweepRun, SigintStopsCleanlyAndResumes) {
  for (const bool group : {false, true}) {
    SCOPED_TRACE(group ? "SIGINT to the process group" : "SIGINT to the sweep");
    const std::string d = MakeSweepDir(R"(<sweep name="tiny" world="@WORLD@">
  <parameter path="physics.duration" values="0.2 60 60"/>
</sweep>
)");
    const std::string plan = d + "/plan";
    ASSERT_EQ(Fathom("sweep plan " + d + "/tiny.sweep --out " + plan).code, 0);
    const std::string err = d + "/err";
    const pid_t pid = fork();
    if (pid == 0) {
      if (group) setpgid(0, 0);
      freopen(err.c_str(), "w", stderr);
      execl(FATHOM_EXE, FATHOM_EXE, "sweep", "run", plan.c_str(), "-j", "1", static_cast<char*>(nullptr));
      _exit(127);
    }
    if (group) setpgid(pid, pid);  // whichever of the two runs first
    // Wait for the first run to finish and the second to start, then interrupt.
    const auto t0 = std::chrono::steady_clock::now();
    while (!(fs::exists(plan + "/status/0000.json") && fs::exists(plan + "/runs/0001.partial/summary.json") == false &&
             fs::exists(plan + "/runs/0001.partial")) &&
           std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ASSERT_TRUE(fs::exists(plan + "/runs/0001.partial"));
    kill(group ? -pid : pid, SIGINT);
    int st = 0;
    waitpid(pid, &st, 0);
    ASSERT_TRUE(WIFEXITED(st));
    EXPECT_EQ(WEXITSTATUS(st), 130);
    EXPECT_NE(ReadFile(err).find("[sweep] interrupted: 1 of 3 runs finished and kept, 2 to do: `fathom sweep run " +
                                 plan + "` resumes"),
              std::string::npos)
        << ReadFile(err);
    EXPECT_TRUE(fs::exists(plan + "/runs/0000/summary.json"));
    EXPECT_FALSE(fs::exists(plan + "/runs/0001.partial"));
    EXPECT_FALSE(fs::exists(plan + "/runs/0001"));
    EXPECT_FALSE(fs::exists(plan + "/status/0001.json"));
    EXPECT_FALSE(fs::exists(plan + "/status/0001.log"));
    // No worker is left behind (none holds the folder open or runs on).
    if (group) EXPECT_EQ(kill(-pid, 0), -1);
    const Result r = Fathom("sweep run " + plan + " -j 2");
    EXPECT_EQ(r.code, 0) << r.err;
    EXPECT_NE(r.err.find("3 runs: 2 ok, 0 failed, 1 already done"), std::string::npos) << r.err;
    fs::remove_all(d);
  }
}

nlohmann::json Status(const std::string& plan, const std::string& id) {
  std::ifstream in(plan + "/status/" + id + ".json");
  return nlohmann::json::parse(in);
}

// One worker runs every run of -j 1, one after another in one process: each
// run's log is byte for byte what `fathom run` writes in a process of its own
// (a closed-loop world with seeded sensor noise, guidance, two controllers, a
// QP allocator and metrics: state left over from the run before would show).
TEST(SweepRun, OneWorkerRunsManyRunsExactlyAsFathomRun) {
  const std::string world = std::string(FATHOM_SOURCE_DIR) + "/worlds/thesis/e10_lawnmower_tank.world";
  const std::string d = MakeSweepDir(R"(<sweep name="many" world=")" + world + R"(">
  <set path="physics.duration" value="3"/>
  <parameter path="vehicle[rov].plugin[smc_improved].model_error" values="1 1.2"/>
  <replicates count="3" first_seed="5"/>
</sweep>
)");
  const std::string plan = d + "/plan";
  ASSERT_EQ(Fathom("sweep plan " + d + "/tiny.sweep --out " + plan).code, 0);
  const Result r = Fathom("sweep run " + plan + " -j 1 --quiet");
  ASSERT_EQ(r.code, 0) << r.err;
  const CsvTable t = ReadCsv(plan + "/plan.csv");
  ASSERT_EQ(t.rows.size(), 6u);
  std::set<int> workers;
  for (const auto& row : t.rows) {
    const std::string id = row[0], ref = d + "/ref" + id;
    workers.insert(Status(plan, id)["worker_pid"].get<int>());
    const Result rr = Fathom("run " + world + " --out " + ref + " --quiet --seed " + row[1] +
                             " --set physics.duration=3 --set 'vehicle[rov].plugin[smc_improved].model_error=" + row[2] + "'");
    ASSERT_EQ(rr.code, 0) << rr.err;
    const std::string log = ReadFile(plan + "/runs/" + id + "/rov.csv");
    EXPECT_GT(std::count(log.begin(), log.end(), '\n'), 60) << id;  // 3 s at 20 Hz and the header
    EXPECT_EQ(log, ReadFile(ref + "/rov.csv")) << id;
    EXPECT_EQ(Summary(plan + "/runs/" + id + "/summary.json"), Summary(ref + "/summary.json")) << id;
  }
  // The replicates differ (the noise is seeded per run), so equal logs are not trivially equal.
  EXPECT_NE(ReadFile(plan + "/runs/0000/rov.csv"), ReadFile(plan + "/runs/0001/rov.csv"));
  ASSERT_EQ(workers.size(), 1u);
  EXPECT_GT(*workers.begin(), 0);
  fs::remove_all(d);
}

// Plans, in `d`/plan, a sweep over the shared test world with the misbehaving
// test plugin (tests/sim/plugins/misbehave.cc) added as "mb" with
// `attributes`: its mode over `modes`, each at t = 0.5 s and at t = 2 s (after
// the end, 1 s: those runs end well). Returns the plan folder.
std::string PlanMisbehaving(const std::string& d, const std::string& attributes, const std::string& modes) {
  std::string world = Replace(ReadFile(kWorld), "../../models/", std::string(FATHOM_SOURCE_DIR) + "/models/");
  const std::string mb = std::string(FATHOM_TEST_PLUGIN_DIR) + "/fathom_test_misbehave.so";
  world = Replace(world, "<plugin file=\"restoring\"/>",
                  "<plugin file=\"restoring\"/>\n    <plugin file=\"" + mb + "\" name=\"mb\" " + attributes + "/>");
  std::ofstream(d + "/mb.world") << world;
  std::ofstream(d + "/mb.sweep") << R"(<sweep name="mb" world=")" + d + R"(/mb.world">
  <parameter path="vehicle[rov].plugin[mb].mode" values=")" + modes + R"("/>
  <parameter path="vehicle[rov].plugin[mb].at" values="0.5 2"/>
</sweep>
)";
  EXPECT_EQ(Fathom("sweep plan " + d + "/mb.sweep --out " + d + "/plan").code, 0);
  return d + "/plan";
}

// A run that crashes, aborts, calls exit() or hangs past --plugin-timeout ends
// only its worker: it is recorded as failed with its exit code and message,
// a new worker takes the slot, and the runs after it are exactly fathom run's.
TEST(SweepRun, CrashingRunsEndOnlyTheirWorker) {
  const std::string d = fathom::testing::TempDir("fathom_sweep");
  const std::string plan = PlanMisbehaving(d, "mode=\"segfault\" at=\"0.5\"", "segfault abort hang exit");
  const Result r = Fathom("sweep run " + plan + " -j 1 --plugin-timeout 0.3");
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("[sweep] mb: 8 runs: 4 ok, 4 failed, 0 already done, in "), std::string::npos) << r.err;
  const CsvTable t = ReadCsv(plan + "/plan.csv");
  ASSERT_EQ(t.rows.size(), 8u);
  const std::string kMb = "plugin 'mb' (test_misbehave) of vehicle 'rov' ";
  const std::map<std::string, std::pair<std::string, std::string>> expect = {
      {"segfault", {"crashed", kMb + "crashed in step at t=0.5 s: SIGSEGV"}},
      {"abort", {"crashed", kMb + "crashed in step at t=0.5 s: SIGABRT"}},
      {"hang", {"plugin_timeout", kMb + "did not return from step within 0.3 s of wall time"}},
      {"exit", {"plugin_exit", kMb + "called exit() in step at t=0.5 s"}}};
  std::vector<int> pid;
  for (const auto& row : t.rows) {
    const std::string id = row[0], run = plan + "/runs/" + id;
    SCOPED_TRACE(id + " " + row[2] + " at " + row[3]);
    const nlohmann::json st = Status(plan, id);
    pid.push_back(st["worker_pid"].get<int>());
    EXPECT_FALSE(fs::exists(run + ".partial"));
    EXPECT_FALSE(fs::exists(plan + "/status/" + id + ".log"));
    std::ifstream in(run + "/summary.json");
    const nlohmann::json sum = nlohmann::json::parse(in);
    if (row[3] == "0.5") {
      EXPECT_EQ(st["exit_code"], 4);
      EXPECT_EQ(st["signal"], 0);
      EXPECT_EQ(sum["status"], expect.at(row[2]).first);
      EXPECT_NE(st["message"].get<std::string>().find(expect.at(row[2]).second), std::string::npos) << st.dump();
      EXPECT_NE(r.err.find("[sweep] run " + id + " failed (exit 4): fathom: " + expect.at(row[2]).second),
                std::string::npos)
          << r.err;
      continue;
    }
    EXPECT_EQ(st["exit_code"], 0);
    EXPECT_EQ(sum["status"], "ok");
    const std::string ref = d + "/ref" + id;
    const Result rr = Fathom("run " + d + "/mb.world --out " + ref + " --quiet --set 'vehicle[rov].plugin[mb].mode=" +
                             row[2] + "' --set 'vehicle[rov].plugin[mb].at=2'");
    ASSERT_EQ(rr.code, 0) << rr.err;
    EXPECT_EQ(ReadFile(run + "/rov.csv"), ReadFile(ref + "/rov.csv"));
    EXPECT_EQ(Summary(run + "/summary.json"), Summary(ref + "/summary.json"));
  }
  // Worker 1 ran 0000 and died; worker 2 ran 0001 and 0002 and died; ...
  for (size_t k = 0; k + 1 < pid.size(); ++k) {
    EXPECT_GT(pid[k], 0);
    if (k % 2 == 0) EXPECT_NE(pid[k], pid[k + 1]) << k;  // after a crash: a new worker
    else EXPECT_EQ(pid[k], pid[k + 1]) << k;              // after a good run: the same one
  }
  // Two slots at once, crashes in both: the same results, and a crash in one
  // slot leaves the other's run alone.
  const std::string plan2 = d + "/plan2";
  ASSERT_EQ(Fathom("sweep plan " + d + "/mb.sweep --out " + plan2).code, 0);
  const Result r2 = Fathom("sweep run " + plan2 + " -j 2 --plugin-timeout 0.3 --quiet");
  EXPECT_EQ(r2.code, 5) << r2.err;
  std::set<int> workers;
  for (const auto& row : t.rows) {
    const std::string id = row[0];
    const nlohmann::json a = Status(plan, id), b = Status(plan2, id);
    workers.insert(b["worker_pid"].get<int>());
    EXPECT_EQ(b["exit_code"], a["exit_code"]) << id;
    EXPECT_EQ(b["message"], a["message"]) << id;
    EXPECT_EQ(ReadFile(plan2 + "/runs/" + id + "/rov.csv"), ReadFile(plan + "/runs/" + id + "/rov.csv")) << id;
    EXPECT_EQ(Summary(plan2 + "/runs/" + id + "/summary.json"), Summary(plan + "/runs/" + id + "/summary.json")) << id;
  }
  EXPECT_GE(workers.size(), 5u);  // every crash took its worker with it
  fs::remove_all(d);
}

// --timeout: a run past it gets SIGTERM and stops at the end of its step (its
// worker goes on); one that does not stop (a plugin that never returns) gets
// SIGKILL kTimeoutGrace s later (its worker ends). Both are recorded as failed,
// the message saying so first.
TEST(SweepRun, RunsPastTheTimeoutAreStopped) {
  const std::string d = fathom::testing::TempDir("fathom_sweep");
  const std::string plan = PlanMisbehaving(d, "mode=\"sleep\" seconds=\"3\" at=\"0.5\"", "sleep hang");
  EXPECT_EQ(Fathom("sweep run " + plan + " --timeout x").err,
            "fathom: error: option --timeout: expected a number in [0, 1e+09], got 'x'\n");
  const auto t0 = std::chrono::steady_clock::now();
  const Result r = Fathom("sweep run " + plan + " -j 1 --timeout 1");
  const double took = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_EQ(r.code, 5) << r.err;
  EXPECT_NE(r.err.find("[sweep] mb: 4 runs: 2 ok, 2 failed, 0 already done"), std::string::npos) << r.err;
  const std::string note = "fathom sweep: the run timed out: stopped after 1 s of wall time (--timeout)";
  // 0000: the plugin sleeps 3 s; SIGTERM at 1 s ends the sleep and the run stops after that step.
  nlohmann::json st = Status(plan, "0000");
  EXPECT_EQ(st["exit_code"], 128 + SIGTERM);
  EXPECT_EQ(st["signal"], 0);
  const std::string m0 = st["message"];
  EXPECT_EQ(m0.substr(0, m0.find('\n')), note) << m0;
  EXPECT_NE(m0.find("interrupted by SIGTERM at t=0.5"), std::string::npos) << m0;
  EXPECT_NE(r.err.find("[sweep] run 0000 failed (exit 143): " + note), std::string::npos) << r.err;
  std::ifstream in(plan + "/runs/0000/summary.json");
  EXPECT_EQ(nlohmann::json::parse(in)["status"], "interrupted");
  // The timeout's clock starts when the sweep hands the run to its worker, the
  // run's wall_seconds a little later, when the worker starts it (0.993 s was
  // seen on a loaded machine): stopped near 1 s, not after the plugin's 3 s.
  EXPECT_GE(st["wall_seconds"].get<double>(), 0.8);
  EXPECT_LT(st["wall_seconds"].get<double>(), 2.9);
  // 0001 ran in the same worker, 0002 (hang) took it down with SIGKILL, 0003 in a new one.
  EXPECT_EQ(Status(plan, "0001")["exit_code"], 0);
  EXPECT_EQ(Status(plan, "0001")["worker_pid"], st["worker_pid"]);
  st = Status(plan, "0002");
  EXPECT_EQ(st["exit_code"], 128 + SIGKILL);
  EXPECT_EQ(st["signal"], SIGKILL);
  EXPECT_EQ(st["message"], note + "\nkilled by signal " + strsignal(SIGKILL));
  EXPECT_GE(st["wall_seconds"].get<double>(), 1.0 + kTimeoutGrace);
  EXPECT_FALSE(fs::exists(plan + "/runs/0002/summary.json"));  // killed: no summary, so the next sweep run redoes it
  EXPECT_EQ(Status(plan, "0003")["exit_code"], 0);
  EXPECT_NE(Status(plan, "0003")["worker_pid"], st["worker_pid"]);
  EXPECT_LT(took, 30.0);  // a bound on a hang, not a speed assertion
  const Result again = Fathom("sweep run " + plan + " -j 1 --timeout 1 --quiet");
  EXPECT_EQ(again.code, 5);
  EXPECT_EQ(Status(plan, "0002")["exit_code"], 128 + SIGKILL);  // redone, killed again
  fs::remove_all(d);
}

TEST(SweepRun, ProgressLineOnATerminal) {
  const std::string d = MakeSweepDir();
  const std::string plan = d + "/plan";
  ASSERT_EQ(Fathom("sweep plan " + d + "/tiny.sweep --out " + plan).code, 0);
  int master = -1;
  const pid_t pid = forkpty(&master, nullptr, nullptr, nullptr);
  if (pid == 0) {
    execl(FATHOM_EXE, FATHOM_EXE, "sweep", "run", plan.c_str(), "-j2", static_cast<char*>(nullptr));
    _exit(127);
  }
  std::string screen;
  char buf[4096];
  for (ssize_t n; (n = read(master, buf, sizeof buf)) > 0;) screen.append(buf, n);
  int st = 0;
  waitpid(pid, &st, 0);
  close(master);
  EXPECT_EQ(WEXITSTATUS(st), 5);
  EXPECT_NE(screen.find("\r\033[K[sweep] tiny  "), std::string::npos) << screen;
  EXPECT_NE(screen.find("/8 done  "), std::string::npos) << screen;
  EXPECT_NE(screen.find(" running  ETA "), std::string::npos) << screen;
  EXPECT_NE(screen.find("8/8 done  4 failed"), std::string::npos) << screen;
  fs::remove_all(d);
}

// The study's sweep files plan against the thesis worlds, with the same draws
// for both controllers and the PID's feed-forward scaled by the error.
TEST(SweepRun, RobustnessStudyPlans) {
  const std::string d = fathom::testing::TempDir("fathom_study");
  const std::string src = FATHOM_SOURCE_DIR;
  for (const char* s : {"smc_u1p0", "pid_u1p0", "smc_u0p3", "pid_u0p3"}) {
    const Result r = Fathom("sweep plan " + src + "/worlds/robustness/" + s + ".sweep --out " + d + "/" + s);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  const CsvTable smc = ReadCsv(d + "/smc_u1p0/plan.csv"), pid = ReadCsv(d + "/pid_u0p3/plan.csv");
  ASSERT_EQ(smc.rows.size(), 50u);
  ASSERT_EQ(pid.rows.size(), 50u);
  EXPECT_EQ(pid.header, (std::vector<std::string>{"id", "seed", "model_error", "vehicle[rov].plugin[pid].surge.kff",
                                                  "vehicle[rov].plugin[pid].sway.kff"}));
  double lo = 2, hi = 0;
  for (size_t i = 0; i < 50; ++i) {
    EXPECT_EQ(smc.rows[i][2], pid.rows[i][2]);
    const double e = std::stod(pid.rows[i][2]);
    EXPECT_EQ(pid.rows[i][3], FormatDouble(e * 52));
    EXPECT_EQ(pid.rows[i][4], pid.rows[i][3]);
    lo = std::min(lo, e), hi = std::max(hi, e);
  }
  EXPECT_GE(lo, 0.75);
  EXPECT_LT(lo, 0.76);  // one draw in each of 50 strata of width 0.01
  EXPECT_LE(hi, 1.25);
  EXPECT_GT(hi, 1.24);
  fs::remove_all(d);
}

TEST(SweepRun, SlurmScript) {
  const std::string d = MakeSweepDir();
  const std::string plan = d + "/plan";
  ASSERT_EQ(Fathom("sweep plan " + d + "/tiny.sweep --out " + plan).code, 0);
  ASSERT_EQ(Fathom("sweep run " + plan + " --only 2 --quiet").code, 5);
  Result r = Fathom("sweep slurm " + plan + " --chunk 3 --max-parallel 2 --partition debug --time 0:10:00");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.err, "[sweep] tiny: 7 runs in 3 array tasks -> " + plan + "/slurm/sweep.sbatch\n");
  EXPECT_EQ(r.out, "");
  const std::string script = ReadFile(plan + "/slurm/sweep.sbatch");
  EXPECT_EQ(script,
            "#!/bin/bash\n"
            "# fathom sweep tiny: 7 runs in 3 array tasks of up to 3 (written by `fathom sweep slurm`)\n"
            "#SBATCH --job-name=fathom-tiny\n"
            "#SBATCH --array=0-2%2\n"
            "#SBATCH --ntasks=1\n"
            "#SBATCH --cpus-per-task=1\n"
            "#SBATCH --output=" + plan + "/slurm/%A_%a.out\n"
            "#SBATCH --partition=debug\n"
            "#SBATCH --time=0:10:00\n"
            "set -euo pipefail\n"
            "chunks=(\n  0000-0001,0003\n  0004-0006\n  0007\n)\n"
            "exec '" + std::string(fs::canonical(FATHOM_EXE)) + "' sweep run '" + plan +
                "' --only \"${chunks[$SLURM_ARRAY_TASK_ID]}\" --jobs 1 --quiet\n");
  // An array task's chunk, as the script runs it (SLURM_ARRAY_TASK_ID=0).
  r = Fathom("sweep run " + plan + " --only 0000-0001,0003 --quiet");
  EXPECT_EQ(r.code, 5) << r.err;  // 0003 diverges
  EXPECT_EQ(r.err, "");
  EXPECT_TRUE(fs::exists(plan + "/runs/0003/summary.json"));
  r = Fathom("sweep slurm " + plan + " --submit --time 'a b'");
  EXPECT_EQ(r.code, 2);
  fs::remove_all(d);
}

}  // namespace
}  // namespace fathom::sweep
