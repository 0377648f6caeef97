#include "sweep/local_runner.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <thread>

#include "sim/error.h"
#include "sweep/run_state.h"

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// SIGINT/SIGTERM set g_stop; they and SIGCHLD wake the loop through a self-pipe,
// so a finished run is reaped at once (no polling delay per run).
volatile sig_atomic_t g_stop = 0;
int g_wake[2] = {-1, -1};
void Wake() {
  const int saved = errno;
  if (g_wake[1] >= 0) (void)!write(g_wake[1], "x", 1);
  errno = saved;
}
void OnStop(int) {
  g_stop = 1;
  Wake();
}
void OnChild(int) { Wake(); }

struct Running {
  std::string id;
  Clock::time_point start;
};

std::string ReadText(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The run's stderr as its message: trimmed, without the line that names the
// .partial folder (the run is in runs/<id>/ by the time anyone reads it).
std::string Message(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (line.find("partial output kept in") != std::string::npos) continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    out += (out.empty() ? "" : "\n") + line;
  }
  if (out.size() > 4000) out = out.substr(0, 4000) + " ...";
  return out;
}

void RemoveOurs(const fs::path& p) {
  std::error_code ec;
  fs::remove_all(p, ec);
  if (ec) throw InputError(p.string() + ": cannot remove: " + ec.message());
}

// A child process for one run: a fork of this process (the executable and its
// libraries are loaded already, so a run does not pay an exec and dynamic
// linking), with the signal handlers back to their defaults, stdin from
// /dev/null, stdout and stderr into status/<id>.log, calling `run` with the
// arguments of `fathom run`.
pid_t Spawn(const std::string& dir, const Plan& plan, const Plan::Row& row,
            const std::function<int(const std::vector<std::string>&)>& run) {
  std::vector<std::string> args = {plan.world, "--out", PartialDir(dir, row.id).string(), "--seed",
                                   std::to_string(row.seed), "--quiet"};
  for (const SetOverride& o : plan.OverridesOf(row)) {
    args.push_back("--set");
    args.push_back(o.path + "=" + o.value);
  }
  const std::string log = StatusLogPath(dir, row.id).string();
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw InputError(log + ": cannot create: " + std::strerror(errno));
  std::fflush(nullptr);
  std::cout.flush();
  const pid_t pid = fork();
  if (pid < 0) {
    close(fd);
    throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
  }
  if (pid > 0) {
    close(fd);
    return pid;
  }
  // The child.
  signal(SIGINT, SIG_DFL);
  signal(SIGTERM, SIG_DFL);
  signal(SIGCHLD, SIG_DFL);
  const int null = open("/dev/null", O_RDONLY);
  if (null >= 0) dup2(null, 0);
  dup2(fd, 1);
  dup2(fd, 2);
  int code = 1;
  try {
    code = run(args);
  } catch (...) {
    code = 1;
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  _exit(code);
}

std::string Duration(double s) {
  char buf[32];
  if (s >= 3600)
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else if (s >= 60)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  return buf;
}

}  // namespace

std::vector<std::string> ParseIdList(const std::string& text, const Plan& plan) {
  const size_t width = plan.rows.empty() ? 4 : plan.rows.front().id.size();
  const auto id_of = [&](const std::string& s) {
    if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9)
      throw InputError("option --only: expected run ids such as 3,7,10-12, got '" + text + "'");
    const std::string n = std::to_string(std::stoul(s));
    return std::string(width - std::min(width, n.size()), '0') + n;
  };
  std::vector<std::string> ids;
  std::set<std::string> seen;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    const size_t dash = part.find('-');
    std::vector<std::string> here;
    if (dash == std::string::npos) {
      here.push_back(id_of(part));
    } else {
      const unsigned long a = std::stoul(id_of(part.substr(0, dash))), b = std::stoul(id_of(part.substr(dash + 1)));
      if (b < a) throw InputError("option --only: the range " + part + " runs backwards");
      for (unsigned long k = a; k <= b; ++k) here.push_back(id_of(std::to_string(k)));
    }
    for (const std::string& id : here) {
      plan.Find(id);
      if (seen.insert(id).second) ids.push_back(id);
    }
  }
  if (ids.empty()) throw InputError("option --only: expected run ids such as 3,7,10-12, got '" + text + "'");
  return ids;
}

RunReport RunLocally(const std::string& dir, const Plan& plan, const RunOptions& opt) {
  RunReport rep;
  std::deque<const Plan::Row*> todo;
  std::vector<const Plan::Row*> selected;
  if (opt.only.empty())
    for (const Plan::Row& r : plan.rows) selected.push_back(&r);
  else
    for (const std::string& id : opt.only) selected.push_back(&plan.Find(id));
  rep.selected = static_cast<int>(selected.size());
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "runs", ec);
  fs::create_directories(fs::path(dir) / "status", ec);
  if (ec) throw InputError(dir + ": cannot create runs/ and status/: " + ec.message());
  for (const Plan::Row* r : selected) {
    if (IsFinished(dir, r->id)) {
      ++rep.skipped;
      continue;
    }
    todo.push_back(r);
  }

  if (pipe2(g_wake, O_CLOEXEC | O_NONBLOCK) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  struct sigaction sa {}, sc {}, old_int {}, old_term {}, old_chld {};
  sa.sa_handler = OnStop;
  sigemptyset(&sa.sa_mask);
  sc.sa_handler = OnChild;
  sigemptyset(&sc.sa_mask);
  sc.sa_flags = SA_NOCLDSTOP;
  g_stop = 0;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGCHLD, &sc, &old_chld);
  const auto restore = [&] {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    sigaction(SIGCHLD, &old_chld, nullptr);
    close(g_wake[0]), close(g_wake[1]);
    g_wake[0] = g_wake[1] = -1;
  };

  const bool progress = !opt.quiet && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_line = t0 - std::chrono::seconds(1);
  std::map<pid_t, Running> running;
  bool forwarded = false;  // SIGINT sent to the running runs
  const int total_todo = static_cast<int>(todo.size());
  const auto show = [&](bool force) {
    if (!progress) return;
    const auto now = Clock::now();
    if (!force && now - last_line < std::chrono::milliseconds(250)) return;
    last_line = now;
    const int done = rep.ok + rep.failed;
    const double elapsed = std::chrono::duration<double>(now - t0).count();
    std::string eta = "-";
    if (done > 0) eta = Duration(elapsed / done * (total_todo - done));
    std::fprintf(stderr, "\r\033[K[sweep] %s  %d/%d done  %d failed  %d running  ETA %s%s", plan.name.c_str(),
                 done + rep.skipped, rep.selected, rep.failed, static_cast<int>(running.size()), eta.c_str(),
                 g_stop ? "  (stopping)" : "");
    std::fflush(stderr);
  };
  const auto finish = [&](pid_t pid, int wstatus) {
    const Running r = running.at(pid);
    running.erase(pid);
    const double wall = std::chrono::duration<double>(Clock::now() - r.start).count();
    // Stopped with the sweep, not a result: killed by the signal, or a run
    // that caught it and ended as "interrupted" (exit 128 + SIGINT or SIGTERM,
    // fathom run's own handling).
    const bool interrupted = WIFSIGNALED(wstatus) ||
                             (WIFEXITED(wstatus) && (WEXITSTATUS(wstatus) == 128 + SIGINT ||
                                                     WEXITSTATUS(wstatus) == 128 + SIGTERM));
    if (g_stop && interrupted) {
      RemoveOurs(PartialDir(dir, r.id));
      fs::remove(StatusLogPath(dir, r.id), ec);
      ++rep.left;
      return;
    }
    RunStatus s;
    s.present = true;
    s.wall_seconds = wall;
    if (WIFEXITED(wstatus)) {
      s.exit_code = WEXITSTATUS(wstatus);
    } else if (WIFSIGNALED(wstatus)) {
      s.signal = WTERMSIG(wstatus);
      s.exit_code = 128 + s.signal;
    }
    s.message = Message(ReadText(StatusLogPath(dir, r.id)));
    if (s.signal && s.message.empty()) s.message = std::string("killed by signal ") + strsignal(s.signal);
    const fs::path final_dir = RunDir(dir, r.id), partial = PartialDir(dir, r.id);
    RemoveOurs(final_dir);
    if (fs::exists(partial)) {
      fs::rename(partial, final_dir, ec);
      if (ec) throw InputError(partial.string() + ": cannot rename to " + final_dir.string() + ": " + ec.message());
    }
    WriteStatus(dir, r.id, s);
    fs::remove(StatusLogPath(dir, r.id), ec);
    if (s.exit_code == 0) {
      ++rep.ok;
    } else {
      ++rep.failed;
      if (!opt.quiet) {
        const std::string first = s.message.substr(0, s.message.find('\n'));
        std::fprintf(stderr, "%s[sweep] run %s failed (exit %d): %s\n", progress ? "\r\033[K" : "", r.id.c_str(),
                     s.exit_code, first.c_str());
      }
    }
  };

  try {
    const auto stop_at = [&] { return Clock::now(); };
    Clock::time_point kill_after{};
    while (!todo.empty() || !running.empty()) {
      if (g_stop && !forwarded) {
        forwarded = true;
        for (const auto& [pid, r] : running) kill(pid, SIGINT);
        kill_after = stop_at() + std::chrono::seconds(10);
      }
      if (forwarded && stop_at() > kill_after)
        for (const auto& [pid, r] : running) kill(pid, SIGKILL);
      while (!g_stop && !todo.empty() && static_cast<int>(running.size()) < opt.jobs) {
        const Plan::Row* row = todo.front();
        todo.pop_front();
        RemoveOurs(PartialDir(dir, row->id));
        RemoveOurs(RunDir(dir, row->id));
        fs::remove(StatusPath(dir, row->id), ec);
        const pid_t pid = Spawn(dir, plan, *row, opt.run);
        running[pid] = {row->id, Clock::now()};
      }
      if (g_stop && running.empty()) break;
      int wstatus = 0;
      const pid_t pid = waitpid(-1, &wstatus, WNOHANG);
      if (pid > 0 && running.count(pid)) {
        finish(pid, wstatus);
        show(true);
        continue;
      }
      show(false);
      pollfd pfd{g_wake[0], POLLIN, 0};
      poll(&pfd, 1, 250);  // until a run ends, a signal, or the next progress update
      char drain[64];
      while (read(g_wake[0], drain, sizeof drain) > 0) {
      }
    }
  } catch (...) {
    for (const auto& [pid, r] : running) kill(pid, SIGKILL);
    for (const auto& [pid, r] : running) waitpid(pid, nullptr, 0);
    restore();
    throw;
  }
  rep.left += static_cast<int>(todo.size());
  rep.interrupted = g_stop != 0;
  rep.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  if (progress) std::fprintf(stderr, "\r\033[K");
  restore();
  g_stop = 0;
  return rep;
}

}  // namespace fathom::sweep
