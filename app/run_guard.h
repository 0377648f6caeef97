// How a run of `fathom run` / `fathom render` ends when it does not end by
// itself (docs/architecture.md, "Abnormal ends"):
//
// - SIGINT, SIGTERM: the run stops at the end of the current physics step
//   (stop_flag(), read by Simulation::Run), the caller flushes the logs and
//   writes summary.json with "status": "interrupted"; exit 130 / 143. A second
//   signal while stopping ends at once, the same way as a crash below.
// - A crash (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT; a stack overflow too:
//   the handler runs on its own stack): summary.json with "status": "crashed",
//   the plugin and callback that were running (sim/plugin_call.h) and the
//   signal; exit 4 when a plugin was running, 1 when fathom itself crashed.
// - A plugin that calls exit(): an exit handler writes "status": "plugin_exit"
//   naming it; exit 4 instead of the plugin's code.
// - A plugin callback that runs longer than --plugin-timeout seconds of wall
//   time (default 10, 0 = no limit): a watchdog thread writes "status":
//   "plugin_timeout" naming plugin and callback; exit 4.
//
// The last three end the process from wherever it is (a signal handler, the
// exit handler, the watchdog thread), so they use only async-signal-safe
// calls: the summary is assembled in a static buffer from parts prepared when
// the run started, then written with open/write/rename, and the logs' buffered
// whole rows are written (CsvLog::EmergencyFlushAll) when the crash happened
// inside a plugin, where the logs are not being changed. Their summary is a
// short one: status, message, plugin, callback, signal, world, seed, time
// reached, steps, wall time and the log files; no final state or metrics.
#ifndef FATHOM_APP_RUN_GUARD_H_
#define FATHOM_APP_RUN_GUARD_H_

#include <csignal>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <string>
#include <thread>

#include "sim/simulation.h"

namespace fathom {

// Installs the crash and exit handlers for the whole process (main calls it
// first): a crash or exit() inside a plugin before any run directory exists
// (loading a world) is reported on stderr, naming the plugin, with exit 4.
void InstallCrashHandlers();

class RunGuard {
 public:
  // From here until the destructor the run's abnormal ends write their
  // summary into `dir` (its summary.json; `note` is added to the stderr
  // message, e.g. where the previous run is). `plugin_timeout` in seconds,
  // 0 for none.
  RunGuard(const Simulation& sim, const std::filesystem::path& dir, const std::string& note, double plugin_timeout);
  ~RunGuard();
  RunGuard(const RunGuard&) = delete;
  RunGuard& operator=(const RunGuard&) = delete;

  // Nonzero (the signal number) once SIGINT or SIGTERM arrived.
  static const volatile std::sig_atomic_t* stop_flag();

 private:
  void Watch(double timeout);

  std::thread watchdog_;
  std::mutex mu_;
  std::condition_variable cv_;
  bool done_ = false;
  struct sigaction old_int_ {}, old_term_ {};
};

}  // namespace fathom

#endif  // FATHOM_APP_RUN_GUARD_H_
