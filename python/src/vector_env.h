// The C++ core of fathom.VectorEnv (no Python in here: python/src/module.cc
// binds it, bench/bench_vector_env.cc measures it). N running states of one
// compiled world (sim/model.h), stepped in parallel on a small persistent
// thread pool; the actions and observations are flat buffers this object
// owns, which Python sees as numpy views.
#ifndef FATHOM_PYTHON_VECTOR_ENV_H_
#define FATHOM_PYTHON_VECTOR_ENV_H_

#include <array>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "sim/model.h"
#include "sim/simulation.h"
#include "sim/world_spec.h"

namespace fathom {

using Overrides = std::vector<std::pair<std::string, std::string>>;

// The process's plugin loader behind a mutex (compiles may run on worker threads).
std::shared_ptr<const Model> CompileShared(const WorldSpec& spec);
WorldSpec LoadWorld(const std::string& path, const Overrides& overrides);

// Runs fn(chunk) for chunk = 0..size()-1: chunk 0 on the calling thread, the
// others on persistent workers; returns when every chunk is done.
class Pool {
 public:
  explicit Pool(int threads);
  ~Pool();
  int size() const { return static_cast<int>(workers_.size()) + 1; }
  void Run(const std::function<void(int)>& fn);

 private:
  void Work(int t);
  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable cv_, done_;
  const std::function<void(int)>* fn_ = nullptr;
  int pending_ = 0;
  uint64_t generation_ = 0;
  bool stop_ = false;
};

// N envs; every env's vehicle `vehicle` ("" = the first) is driven by the
// actions: "wrench" (6 per env, applied to the DOFs in `owned`), "thrust" (one
// per thruster) or "none"; each action is held `period` physics steps
// (control_rate: actions per second; 0 = every step). Observations: the true
// state now, or the last measured state when `measured`.
class VectorEnvCore {
 public:
  VectorEnvCore(const std::string& path, const Overrides& overrides, int num_envs, const std::string& vehicle,
                const std::string& action, const std::array<bool, 6>& owned, double control_rate, int threads,
                bool measured);

  // Resets the envs `which` to `seeds`; an env given a non-empty override
  // list (per_env[k]) gets its own model compiled with the base overrides and
  // those, one without returns to the shared model. Throws InputError naming the env.
  void Reset(const std::vector<int>& which, const std::vector<uint64_t>& seeds, const std::vector<Overrides>& per_env);
  // One control step of every env. An env that diverges or whose plugin fails
  // stops there: failed(i) = 1, its message in error(i); 2 when the world's
  // duration ran out.
  void Step();

  int num_envs() const { return n_; }
  int action_dim() const { return action_dim_; }
  int threads() const { return pool_->size(); }
  uint64_t period() const { return period_; }
  double dt() const { return dt_; }
  Simulation& sim(int i) { return *sims_.at(static_cast<size_t>(i)); }
  double* obs() { return obs_.data(); }          // (N, 12)
  double* actions() { return actions_.data(); }  // (N, max(action_dim, 1))
  double* times() { return time_.data(); }       // (N)
  unsigned char* failed() { return failed_.data(); }
  const std::string& error(int i) const { return errors_.at(static_cast<size_t>(i)); }

 private:
  void StepOne(int i);
  void Observe(int i);

  std::string path_;
  Overrides overrides_;
  int n_;
  bool measured_;
  std::shared_ptr<const Model> base_;
  std::vector<std::shared_ptr<const Model>> models_;
  std::vector<std::unique_ptr<Simulation>> sims_;
  int vehicle_ = 0;
  std::array<bool, 6> owned_{};
  int action_dim_ = 6;
  bool thrust_ = false;
  uint64_t period_ = 1;
  double dt_ = 0.001;
  std::unique_ptr<Pool> pool_;
  std::vector<double> obs_, actions_, time_;
  std::vector<unsigned char> failed_;
  std::vector<std::string> errors_;
};

}  // namespace fathom

#endif  // FATHOM_PYTHON_VECTOR_ENV_H_
