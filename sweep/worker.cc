#include "sweep/worker.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include "sweep/run_state.h"

namespace fathom::sweep {
namespace {

// Reads or writes exactly n bytes; false at the end of the pipe or on an error.
bool ReadAll(int fd, void* p, size_t n) {
  char* c = static_cast<char*>(p);
  while (n > 0) {
    const ssize_t r = ::read(fd, c, n);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    c += r;
    n -= static_cast<size_t>(r);
  }
  return true;
}
bool WriteAll(int fd, const void* p, size_t n) {
  const char* c = static_cast<const char*>(p);
  while (n > 0) {
    const ssize_t w = ::write(fd, c, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    c += w;
    n -= static_cast<size_t>(w);
  }
  return true;
}

void FlushAll() {
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
}

// The worker's life: runs until the request pipe ends.
[[noreturn]] void Serve(const std::string& dir, const Plan& plan, const RunFunction& run,
                        const std::vector<std::string>& extra, int requests, int replies) {
  for (int sig : {SIGINT, SIGTERM, SIGCHLD, SIGPIPE}) signal(sig, SIG_DFL);
  sigset_t stop_signals;
  sigemptyset(&stop_signals);
  sigaddset(&stop_signals, SIGINT);
  sigaddset(&stop_signals, SIGTERM);
  sigprocmask(SIG_UNBLOCK, &stop_signals, nullptr);
  const int null = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  const int sweep_err = ::fcntl(STDERR_FILENO, F_DUPFD_CLOEXEC, 3);  // between runs, stderr is the sweep's
  if (null < 0 || sweep_err < 0) ::_exit(1);
  ::dup2(null, STDIN_FILENO);
  ::dup2(null, STDOUT_FILENO);
  for (;;) {
    int32_t index = -1;
    if (!ReadAll(requests, &index, sizeof index)) ::_exit(0);  // the sweep is done with this worker
    if (index < 0 || index >= static_cast<int32_t>(plan.rows.size())) ::_exit(1);
    const Plan::Row& row = plan.rows[static_cast<size_t>(index)];
    const std::vector<std::string> args = RunArguments(dir, plan, row, extra);
    // The sweep created the log; the run's stdout and stderr go there.
    const int log = ::open(StatusLogPath(dir, row.id).c_str(), O_WRONLY | O_APPEND | O_CLOEXEC);
    if (log < 0) ::_exit(1);
    FlushAll();
    ::dup2(log, STDOUT_FILENO);
    ::dup2(log, STDERR_FILENO);
    ::close(log);
    const auto t0 = std::chrono::steady_clock::now();
    int code = 1;
    try {
      code = run(args);
    } catch (...) {
      code = 1;
    }
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    FlushAll();
    std::cout.clear();
    std::cerr.clear();
    ::dup2(null, STDOUT_FILENO);
    ::dup2(sweep_err, STDERR_FILENO);
    // Recording and replying are not cut in half by a stop signal: one that
    // arrives now ends the worker after the reply is out.
    sigprocmask(SIG_BLOCK, &stop_signals, nullptr);
    WorkerReply reply;
    reply.row = index;
    reply.exit_code = code;
    reply.wall_seconds = wall;
    if (code != 128 + SIGINT && code != 128 + SIGTERM) try {
        RecordRun(dir, row.id, code, 0, wall, static_cast<int>(::getpid()));
        reply.recorded = 1;
      } catch (const std::exception&) {
        reply.recorded = 0;  // the sweep records it again and reports the failure
      }
    if (!WriteAll(replies, &reply, sizeof reply)) ::_exit(0);
    sigprocmask(SIG_UNBLOCK, &stop_signals, nullptr);
  }
}

}  // namespace

std::vector<std::string> RunArguments(const std::string& dir, const Plan& plan, const Plan::Row& row,
                                      const std::vector<std::string>& extra) {
  std::vector<std::string> args = {plan.world, "--out", PartialDir(dir, row.id).string(), "--seed",
                                   std::to_string(row.seed), "--quiet"};
  for (const SetOverride& o : plan.OverridesOf(row)) {
    args.push_back("--set");
    args.push_back(o.path + "=" + o.value);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  return args;
}

Worker StartWorker(const std::string& dir, const Plan& plan, const RunFunction& run,
                   const std::vector<std::string>& extra, const std::vector<int>& close_in_worker) {
  int req[2], rep[2];
  if (::pipe2(req, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
  if (::pipe2(rep, O_CLOEXEC) != 0) {
    const int err = errno;
    ::close(req[0]), ::close(req[1]);
    throw std::runtime_error(std::string("pipe: ") + std::strerror(err));
  }
  FlushAll();
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int err = errno;
    for (int fd : {req[0], req[1], rep[0], rep[1]}) ::close(fd);
    throw std::runtime_error(std::string("fork: ") + std::strerror(err));
  }
  if (pid == 0) {
    ::close(req[1]);
    ::close(rep[0]);
    for (int fd : close_in_worker) ::close(fd);
    Serve(dir, plan, run, extra, req[0], rep[1]);
  }
  ::close(req[0]);
  ::close(rep[1]);
  ::fcntl(rep[0], F_SETFL, ::fcntl(rep[0], F_GETFL) | O_NONBLOCK);
  return Worker{pid, req[1], rep[0]};
}

}  // namespace fathom::sweep
