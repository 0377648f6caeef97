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
#include <set>
#include <sstream>

#include "sim/error.h"
#include "sweep/run_state.h"
#include "sweep/worker.h"

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// SIGINT/SIGTERM set g_stop; they and SIGCHLD wake the loop through a self-pipe
// (a worker's reply or end wakes it through the worker's pipe), so nothing
// waits for a polling period.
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
  struct sigaction sa {}, sc {}, sp {}, old_int {}, old_term {}, old_chld {}, old_pipe {};
  sa.sa_handler = OnStop;
  sigemptyset(&sa.sa_mask);
  sc.sa_handler = OnChild;
  sigemptyset(&sc.sa_mask);
  sc.sa_flags = SA_NOCLDSTOP;
  sp.sa_handler = SIG_IGN;  // a request to a worker that just died: EPIPE, not death
  sigemptyset(&sp.sa_mask);
  g_stop = 0;
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  sigaction(SIGCHLD, &sc, &old_chld);
  sigaction(SIGPIPE, &sp, &old_pipe);
  const auto restore = [&] {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
    sigaction(SIGCHLD, &old_chld, nullptr);
    sigaction(SIGPIPE, &old_pipe, nullptr);
    close(g_wake[0]), close(g_wake[1]);
    g_wake[0] = g_wake[1] = -1;
  };

  // The job slots: one worker each (sweep/worker.h), started when there is
  // work for it, replaced when it dies.
  struct Slot {
    Worker w;
    const Plan::Row* row = nullptr;  // the run it is on
    Clock::time_point start;
    int timed_out = 0;  // 1: SIGTERM sent for the timeout, 2: SIGKILL too
  };
  std::vector<Slot> slots(static_cast<size_t>(std::max(1, std::min<int>(opt.jobs, static_cast<int>(todo.size())))));
  const auto busy = [&] {
    int n = 0;
    for (const Slot& s : slots) n += s.row != nullptr;
    return n;
  };

  const bool progress = !opt.quiet && isatty(STDERR_FILENO);
  const auto t0 = Clock::now();
  auto last_line = t0 - std::chrono::seconds(1);
  bool forwarded = false;  // the stop passed on to the workers
  int idle_deaths = 0;     // workers that died unasked without a run, since the last run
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
                 done + rep.skipped, rep.selected, rep.failed, busy(), eta.c_str(), g_stop ? "  (stopping)" : "");
    std::fflush(stderr);
  };
  const auto count = [&](const std::string& id, int code, const std::string& message) {
    if (code == 0) {
      ++rep.ok;
      return;
    }
    ++rep.failed;
    if (!opt.quiet) {
      const std::string first = message.substr(0, message.find('\n'));
      std::fprintf(stderr, "%s[sweep] run %s failed (exit %d): %s\n", progress ? "\r\033[K" : "", id.c_str(), code,
                   first.c_str());
    }
  };
  // Stopped with the sweep, not a result: a run killed by the signal, or one
  // that caught it and ended as "interrupted" (fathom run's exit 130 / 143).
  const auto stopped = [](bool signaled, int code) {
    return signaled || code == 128 + SIGINT || code == 128 + SIGTERM;
  };
  const auto close_requests = [](Slot& s) {
    if (s.w.requests >= 0) close(s.w.requests);
    s.w.requests = -1;
  };
  char timeout_note[128];
  std::snprintf(timeout_note, sizeof timeout_note, "fathom sweep: the run timed out: stopped after %g s of wall time (--timeout)",
                opt.timeout);
  // A reply: the run ended in the worker, which goes on.
  const auto on_reply = [&](Slot& s, const WorkerReply& r) {
    if (!s.row || r.row != static_cast<int32_t>(s.row - plan.rows.data()))
      throw std::runtime_error("fathom sweep: a worker replied for a run it was not given");
    const std::string id = s.row->id;
    s.row = nullptr;
    if (s.timed_out && !r.recorded) {  // stopped by our SIGTERM (exit 143)
      count(id, r.exit_code, RecordRun(dir, id, r.exit_code, 0, r.wall_seconds, s.w.pid, timeout_note).message);
    } else if (r.recorded) {
      count(id, r.exit_code, r.exit_code == 0 ? std::string() : ReadStatus(dir, id).message);
    } else if (g_stop && stopped(false, r.exit_code)) {
      DiscardRun(dir, id);
      ++rep.left;
    } else {
      count(id, r.exit_code, RecordRun(dir, id, r.exit_code, 0, r.wall_seconds, s.w.pid).message);
    }
  };
  // A worker ended: the run it was on (if any) ended with it.
  const auto on_death = [&](Slot& s, int wstatus) {
    const int pid = s.w.pid;
    const bool told_to_end = s.w.requests < 0;
    close_requests(s);
    close(s.w.replies);
    s.w = Worker{};
    if (!s.row) {
      if (!told_to_end) ++idle_deaths;
      return;
    }
    idle_deaths = 0;
    const std::string id = s.row->id;
    s.row = nullptr;
    const int code = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    const double wall = std::chrono::duration<double>(Clock::now() - s.start).count();
    if (s.timed_out && !IsFinished(dir, id)) {
      count(id, code, RecordRun(dir, id, code, WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0, wall, pid, timeout_note).message);
    } else if (IsFinished(dir, id)) {  // recorded, then stopped before its reply was read
      const RunStatus st = ReadStatus(dir, id);
      count(id, st.exit_code, st.message);
    } else if (g_stop && stopped(WIFSIGNALED(wstatus), code)) {
      DiscardRun(dir, id);
      ++rep.left;
    } else {
      count(id, code, RecordRun(dir, id, code, WIFSIGNALED(wstatus) ? WTERMSIG(wstatus) : 0, wall, pid).message);
    }
  };
  // Reads a reply if one is there (fixed size: whole or not at all). 1: read, 0: the pipe ended, -1: none yet.
  const auto read_reply = [](const Slot& s, WorkerReply* r) {
    for (;;) {
      const ssize_t n = read(s.w.replies, r, sizeof *r);
      if (n == static_cast<ssize_t>(sizeof *r)) return 1;
      if (n < 0 && errno == EINTR) continue;
      if (n == 0) return 0;
      if (n < 0 && errno == EAGAIN) return -1;
      throw std::runtime_error("fathom sweep: a worker's reply is unreadable");
    }
  };
  const auto reap = [&](Slot& s, int options) {
    int wstatus = 0;
    const pid_t got = waitpid(s.w.pid, &wstatus, options);
    if (got != s.w.pid) return false;
    WorkerReply r;
    if (read_reply(s, &r) == 1) on_reply(s, r);  // its last reply, written before it died
    on_death(s, wstatus);
    show(true);
    return true;
  };
  const auto start_worker = [&](Slot& s) {
    std::vector<int> inherited = {g_wake[0], g_wake[1]};
    for (const Slot& o : slots)
      if (o.w.pid > 0) inherited.insert(inherited.end(), {o.w.requests, o.w.replies});
    s.w = StartWorker(dir, plan, opt.run, opt.run_args, inherited);
  };
  const auto dispatch = [&](Slot& s) {
    const Plan::Row* row = todo.front();
    ClearRun(dir, row->id);
    const std::string log = StatusLogPath(dir, row->id).string();
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw InputError(log + ": cannot create: " + std::strerror(errno));
    close(fd);
    const int32_t index = static_cast<int32_t>(row - plan.rows.data());
    if (write(s.w.requests, &index, sizeof index) != static_cast<ssize_t>(sizeof index)) {
      close_requests(s);  // it died: reaped below, the run goes to another
      return;
    }
    todo.pop_front();
    s.row = row;
    s.start = Clock::now();
    s.timed_out = 0;
  };

  try {
    Clock::time_point kill_after{};
    for (;;) {
      if (g_stop && !forwarded) {
        forwarded = true;
        for (Slot& s : slots) {
          if (s.row) kill(s.w.pid, SIGINT);
          close_requests(s);
        }
        kill_after = Clock::now() + std::chrono::seconds(10);
      }
      if (opt.timeout > 0 && !g_stop) {
        const auto now = Clock::now();
        for (Slot& s : slots) {
          if (!s.row) continue;
          const double age = std::chrono::duration<double>(now - s.start).count();
          if (s.timed_out == 0 && age > opt.timeout) {
            kill(s.w.pid, SIGTERM);
            s.timed_out = 1;
          } else if (s.timed_out == 1 && age > opt.timeout + kTimeoutGrace) {
            kill(s.w.pid, SIGKILL);
            s.timed_out = 2;
          }
        }
      }
      if (forwarded && Clock::now() > kill_after)
        for (const Slot& s : slots)
          if (s.row) kill(s.w.pid, SIGKILL);
      for (Slot& s : slots)
        if (s.w.pid > 0) reap(s, WNOHANG);
      if (idle_deaths > 3 * static_cast<int>(slots.size()))
        throw std::runtime_error("fathom sweep: its worker processes keep ending before they run anything");
      for (Slot& s : slots) {
        if (g_stop || todo.empty()) break;
        if (s.w.pid <= 0) start_worker(s);
        if (!s.row && s.w.requests >= 0) dispatch(s);
      }
      if (todo.empty() || g_stop)
        for (Slot& s : slots)
          if (!s.row) close_requests(s);  // done with it: it ends
      bool alive = false;
      std::vector<pollfd> fds = {{g_wake[0], POLLIN, 0}};
      std::vector<Slot*> of;
      for (Slot& s : slots)
        if (s.w.pid > 0) {
          alive = true;
          fds.push_back({s.w.replies, POLLIN, 0});
          of.push_back(&s);
        }
      if (!alive && (todo.empty() || g_stop)) break;
      show(false);
      // Until a reply, a worker's end, a signal, the next progress update or a run's time limit.
      poll(fds.data(), fds.size(), opt.timeout > 0 ? std::min(250, std::max(10, static_cast<int>(opt.timeout * 250))) : 250);
      for (size_t k = 1; k < fds.size(); ++k) {
        if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
        Slot& s = *of[k - 1];
        WorkerReply r;
        const int got = read_reply(s, &r);
        if (got == 1) {
          on_reply(s, r);
          show(true);
        } else if (got == 0) {
          reap(s, 0);  // its end: it is exiting
        }
      }
      char drain[64];
      while (read(g_wake[0], drain, sizeof drain) > 0) {
      }
    }
  } catch (...) {
    for (Slot& s : slots)
      if (s.w.pid > 0) kill(s.w.pid, SIGKILL);
    for (Slot& s : slots)
      if (s.w.pid > 0) {
        waitpid(s.w.pid, nullptr, 0);
        close(s.w.replies);
        close_requests(s);
      }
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
