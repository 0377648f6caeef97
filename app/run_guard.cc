#include "app/run_guard.h"

#include <fcntl.h>
#include <signal.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <nlohmann/json.hpp>

#include "app/exit_codes.h"
#include "sim/csv_log.h"
#include "sim/plugin_call.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

enum class End { kCrash, kExit, kTimeout, kSecondSignal };

// What an abnormal end needs of the run, prepared by RunGuard (normal context)
// and only read by the handlers. `ready` publishes it.
struct RunContext {
  std::atomic<bool> ready{false};
  std::string summary, summary_tmp;  // DIR/summary.json and its temporary
  std::string head;                  // {"fathom_version": ...
  std::string world;                 // , "world_file": ... "integrator": ...
  std::string tail;                  // , "vehicles": {...}}
  std::string kept;                  // "partial output kept in DIR..."
  const Simulation* sim = nullptr;
  double step = 0.0;
  uint64_t total = 0;
  double timeout = 0.0;
  timespec t0{};
};

RunContext g_run;
const PluginCallRecord* g_main_call = nullptr;  // the main thread's (the one that runs the world)
volatile std::sig_atomic_t g_stop = 0;
std::atomic<bool> g_run_active{false};
std::atomic<int> g_ending{0};
alignas(16) char g_alt_stack[128 * 1024];

// A fixed buffer and the few formatting steps the handlers need: no allocation.
struct Text {
  char b[32 * 1024];
  size_t n = 0;
  void Put(const char* s) {
    while (s && *s && n + 1 < sizeof b) b[n++] = *s++;
    b[n] = '\0';
  }
  void Put(const std::string& s) { Put(s.c_str()); }
  void Quoted(const char* s) {
    Put("\"");
    for (; s && *s && n + 8 < sizeof b; ++s) {
      const unsigned char c = static_cast<unsigned char>(*s);
      if (c == '"' || c == '\\') {
        b[n++] = '\\';
        b[n++] = static_cast<char>(c);
      } else if (c < 0x20) {
        static const char kHex[] = "0123456789abcdef";
        const char e[7] = {'\\', 'u', '0', '0', kHex[c >> 4], kHex[c & 15], '\0'};
        Put(e);
        continue;
      } else {
        b[n++] = static_cast<char>(c);
      }
    }
    b[n] = '\0';
    Put("\"");
  }
  void Num(double v) {
    char d[32];
    const auto r = std::to_chars(d, d + sizeof d - 1, v);
    *r.ptr = '\0';
    Put(d);
  }
  void Num(uint64_t v) {
    char d[32];
    const auto r = std::to_chars(d, d + sizeof d - 1, v);
    *r.ptr = '\0';
    Put(d);
  }
};

Text g_message, g_summary;

const char* SignalText(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV (segmentation fault: a bad memory access or a stack overflow)";
    case SIGBUS: return "SIGBUS (bus error)";
    case SIGFPE: return "SIGFPE (arithmetic exception, e.g. an integer division by zero)";
    case SIGILL: return "SIGILL (illegal instruction)";
    case SIGABRT: return "SIGABRT (abort: a failed assertion, std::terminate or abort())";
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "a signal";
  }
}
const char* SignalName(int sig) {
  switch (sig) {
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGABRT: return "SIGABRT";
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    default: return "";
  }
}

void WriteAll(int fd, const char* p, size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return;
    p += w;
    n -= static_cast<size_t>(w);
  }
}

// Ends the process from a signal handler, the exit handler or the watchdog.
[[noreturn]] void AbnormalEnd(End end, int sig) {
  if (g_ending.exchange(1) != 0)
    for (;;) ::pause();  // another thread is ending the run; it calls _exit
  const PluginCallRecord* r = g_main_call;
  const char* callback = r ? r->callback.load(std::memory_order_acquire) : nullptr;
  const char* plugin = r && callback ? r->plugin.load(std::memory_order_relaxed) : nullptr;
  double t = r && callback ? r->t.load(std::memory_order_relaxed) : -1.0;
  const bool in_plugin = callback != nullptr;
  const bool have_run = g_run.ready.load(std::memory_order_acquire);
  uint64_t steps = 0;
  if (have_run) {
    steps = std::min(g_run.sim->step_count(), g_run.total);
    if (t < 0) t = static_cast<double>(steps) * g_run.step;
  }
  const char* status = "crashed";
  int code = in_plugin ? kExitPluginFailed : kExitInternal;
  Text& m = g_message;
  m.n = 0;
  const auto at = [&] {
    if (t >= 0) {
      m.Put(" at t=");
      m.Num(t);
      m.Put(" s");
    }
  };
  switch (end) {
    case End::kCrash:
      if (in_plugin) {
        m.Put(plugin);
        m.Put(" crashed in ");
        m.Put(callback);
        at();
        m.Put(": ");
        m.Put(SignalText(sig));
      } else {
        m.Put("fathom crashed");
        at();
        m.Put(", outside any plugin: ");
        m.Put(SignalText(sig));
        m.Put(" (a bug in fathom: please report it)");
      }
      break;
    case End::kExit:
      status = "plugin_exit";
      code = kExitPluginFailed;
      if (in_plugin) {
        m.Put(plugin);
        m.Put(" called exit() in ");
        m.Put(callback);
        at();
        m.Put(": a plugin must not end the process (docs/plugin-guide.md)");
      } else {
        m.Put("exit() was called during the run");
        at();
        m.Put(", outside any plugin callback (by a plugin's own thread?): a plugin must not end the process");
      }
      break;
    case End::kTimeout: {
      status = "plugin_timeout";
      code = kExitPluginFailed;
      m.Put(plugin);
      m.Put(" did not return from ");
      m.Put(callback);
      m.Put(" within ");
      m.Num(g_run.timeout);
      m.Put(" s of wall time");
      if (t >= 0) {
        m.Put(" (called at t=");
        m.Num(t);
        m.Put(" s)");
      }
      m.Put("; --plugin-timeout sets the limit");
      break;
    }
    case End::kSecondSignal:
      status = "interrupted";
      code = 128 + sig;
      m.Put("interrupted by a second ");
      m.Put(SignalName(sig));
      m.Put(" while stopping");
      at();
      break;
  }
  // The logs are consistent only when the interrupted code is a plugin's.
  if (in_plugin) CsvLog::EmergencyFlushAll();
  if (have_run) {
    timespec now{};
    ::clock_gettime(CLOCK_MONOTONIC, &now);
    const double wall = static_cast<double>(now.tv_sec - g_run.t0.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec - g_run.t0.tv_nsec);
    Text& s = g_summary;
    s.n = 0;
    s.Put(g_run.head);
    s.Put(",\n  \"status\": ");
    s.Quoted(status);
    s.Put(",\n  \"message\": ");
    s.Quoted(m.b);
    if (in_plugin) {
      s.Put(",\n  \"plugin\": ");
      s.Quoted(plugin);
      s.Put(",\n  \"callback\": ");
      s.Quoted(callback);
    }
    if (end == End::kCrash || end == End::kSecondSignal) {
      s.Put(",\n  \"signal\": ");
      s.Quoted(SignalName(sig));
    }
    s.Put(g_run.world);
    s.Put(",\n  \"simulated_seconds\": ");
    s.Num(static_cast<double>(steps) * g_run.step);
    s.Put(",\n  \"wall_seconds\": ");
    s.Num(wall);
    s.Put(",\n  \"physics_steps\": ");
    s.Num(steps);
    s.Put(g_run.tail);
    const int fd = ::open(g_run.summary_tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd >= 0) {
      WriteAll(fd, s.b, s.n);
      if (::close(fd) == 0) ::rename(g_run.summary_tmp.c_str(), g_run.summary.c_str());
    }
  }
  WriteAll(STDERR_FILENO, "\nfathom: ", 9);
  WriteAll(STDERR_FILENO, m.b, m.n);
  WriteAll(STDERR_FILENO, "\n", 1);
  if (have_run) {
    WriteAll(STDERR_FILENO, "fathom: ", 8);
    WriteAll(STDERR_FILENO, g_run.kept.data(), g_run.kept.size());
    WriteAll(STDERR_FILENO, "\n", 1);
  }
  ::_exit(code);
}

void OnCrash(int sig, siginfo_t*, void*) { AbnormalEnd(End::kCrash, sig); }

void OnStop(int sig) {
  if (g_stop != 0) AbnormalEnd(End::kSecondSignal, sig);
  g_stop = sig;
}

void OnExit() {
  const bool in_plugin = g_main_call && g_main_call->callback.load(std::memory_order_acquire) != nullptr;
  if (in_plugin || g_run_active.load()) AbnormalEnd(End::kExit, 0);
}

std::string Json(const nlohmann::ordered_json& j) { return j.dump(); }

}  // namespace

void InstallCrashHandlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  g_main_call = &ThisThreadPluginCall();
  stack_t ss{};
  ss.ss_sp = g_alt_stack;
  ss.ss_size = sizeof g_alt_stack;
  ::sigaltstack(&ss, nullptr);
  struct sigaction sa{};
  sa.sa_sigaction = &OnCrash;
  sa.sa_flags = SA_SIGINFO | SA_ONSTACK | SA_RESETHAND;
  sigemptyset(&sa.sa_mask);
  for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) ::sigaction(sig, &sa, nullptr);
  std::atexit(&OnExit);
  std::at_quick_exit(&OnExit);
}

RunGuard::RunGuard(const Simulation& sim, const fs::path& dir, const std::string& note, double plugin_timeout) {
  InstallCrashHandlers();
  RunContext& c = g_run;
  c.ready.store(false);
  const WorldSpec& w = sim.spec();
  c.summary = (dir / "summary.json").string();
  c.summary_tmp = c.summary + ".tmp";
  c.head = "{\n  \"fathom_version\": " + Json(FATHOM_VERSION);
  c.world = ",\n  \"world_file\": " + Json(w.path) + ",\n  \"world\": " + Json(w.name) + ",\n  \"seed\": " +
            Json(w.seed) + ",\n  \"physics_step\": " + Json(w.step) + ",\n  \"integrator\": " +
            Json(w.integrator == WorldSpec::Integrator::kRk4 ? "rk4" : "euler");
  nlohmann::ordered_json vehicles = nlohmann::ordered_json::object();
  for (int i = 0; i < sim.num_vehicles(); ++i) vehicles[sim.vehicle_name(i)]["log"] = sim.vehicle_name(i) + ".csv";
  c.tail = ",\n  \"vehicles\": " + vehicles.dump() + "\n}\n";
  c.kept = "partial output kept in " + dir.string() + note;
  c.sim = &sim;
  c.step = w.step;
  c.total = sim.total_steps();
  c.timeout = plugin_timeout;
  ::clock_gettime(CLOCK_MONOTONIC, &c.t0);
  c.ready.store(true, std::memory_order_release);
  g_stop = 0;
  struct sigaction sa{};
  sa.sa_handler = &OnStop;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_ONSTACK;
  ::sigaction(SIGINT, &sa, &old_int_);
  ::sigaction(SIGTERM, &sa, &old_term_);
  g_run_active.store(true);
  if (plugin_timeout > 0) watchdog_ = std::thread([this, plugin_timeout] { Watch(plugin_timeout); });
}

RunGuard::~RunGuard() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    done_ = true;
  }
  cv_.notify_all();
  if (watchdog_.joinable()) watchdog_.join();
  g_run_active.store(false);
  ::sigaction(SIGINT, &old_int_, nullptr);
  ::sigaction(SIGTERM, &old_term_, nullptr);
  g_run.ready.store(false, std::memory_order_release);
}

const volatile std::sig_atomic_t* RunGuard::stop_flag() { return &g_stop; }

void RunGuard::Watch(double timeout) {
  // Checks a few times per timeout (at most every 0.2 s): a callback is
  // reported between `timeout` and `timeout` + one period after it began.
  const auto period = std::chrono::duration<double>(std::clamp(timeout / 20.0, 0.01, 0.2));
  const PluginCallRecord& r = *g_main_call;
  uint64_t seen = 0;
  bool watching = false;
  auto since = std::chrono::steady_clock::now();
  std::unique_lock<std::mutex> lock(mu_);
  while (!cv_.wait_for(lock, period, [&] { return done_; })) {
    const bool busy = r.callback.load(std::memory_order_acquire) != nullptr;
    const uint64_t serial = r.serial.load(std::memory_order_relaxed);
    const auto now = std::chrono::steady_clock::now();
    if (!busy) {
      watching = false;
      continue;
    }
    if (!watching || serial != seen) {
      watching = true;
      seen = serial;
      since = now;
      continue;
    }
    if (std::chrono::duration<double>(now - since).count() >= timeout) AbnormalEnd(End::kTimeout, 0);
  }
}

}  // namespace fathom
