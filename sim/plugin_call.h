// Which plugin callback the host is running on this thread, kept up to date
// around every call into a plugin (sim/plugin_host.cc) so that whatever ends
// a run abnormally can name it: the crash handler, the exit handler and the
// plugin watchdog of the CLI (app/run_guard.h). Entering and leaving a call is
// a handful of relaxed atomic stores to a thread-local record: no allocation,
// no lock, no system call, so a step costs what it did.
#ifndef FATHOM_SIM_PLUGIN_CALL_H_
#define FATHOM_SIM_PLUGIN_CALL_H_

#include <atomic>
#include <cstdint>

namespace fathom {

struct PluginCallRecord {
  std::atomic<const char*> plugin{nullptr};    // the instance's label, e.g. "plugin 'pid' of vehicle 'rov'"
  std::atomic<const char*> callback{nullptr};  // "step", "evaluate", ...; nullptr: no plugin code is running
  std::atomic<double> t{-1.0};                 // simulated time of the call, s (-1: none)
  std::atomic<uint64_t> serial{0};             // +1 at every call: the watchdog tells calls apart by it
};

// This thread's record (another thread may read it through the pointer).
inline PluginCallRecord& ThisThreadPluginCall() {
  static thread_local PluginCallRecord record;
  return record;
}

// Marks a call into a plugin for its lifetime; restores the enclosing one.
class PluginCallScope {
 public:
  PluginCallScope(const char* plugin, const char* callback, double t) : r_(ThisThreadPluginCall()) {
    prev_plugin_ = r_.plugin.load(std::memory_order_relaxed);
    prev_callback_ = r_.callback.load(std::memory_order_relaxed);
    prev_t_ = r_.t.load(std::memory_order_relaxed);
    r_.plugin.store(plugin, std::memory_order_relaxed);
    r_.t.store(t, std::memory_order_relaxed);
    r_.serial.store(r_.serial.load(std::memory_order_relaxed) + 1, std::memory_order_relaxed);  // one writer
    r_.callback.store(callback, std::memory_order_release);
  }
  ~PluginCallScope() {
    r_.callback.store(prev_callback_, std::memory_order_release);
    r_.plugin.store(prev_plugin_, std::memory_order_relaxed);
    r_.t.store(prev_t_, std::memory_order_relaxed);
  }
  PluginCallScope(const PluginCallScope&) = delete;
  PluginCallScope& operator=(const PluginCallScope&) = delete;

 private:
  PluginCallRecord& r_;
  const char* prev_plugin_;
  const char* prev_callback_;
  double prev_t_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_PLUGIN_CALL_H_
