#include "python/src/vector_env.h"

#include <fathom/signals.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "sim/error.h"
#include "sim/plugin_loader.h"
#include "sim/world_loader.h"

namespace fathom {

namespace {
std::mutex& LoaderMutex() {
  static std::mutex m;
  return m;
}
}  // namespace

std::shared_ptr<const Model> CompileShared(const WorldSpec& spec) {
  std::lock_guard<std::mutex> lock(LoaderMutex());
  static PluginLoader loader;  // caches the dlopened libraries; models keep theirs alive
  return Model::Compile(spec, &loader);
}

WorldSpec LoadWorld(const std::string& path, const Overrides& overrides) {
  std::vector<SetOverride> sets;
  for (const auto& [k, v] : overrides) sets.push_back({k, v});
  return LoadWorldFile(path, sets);
}

Pool::Pool(int threads) {
  for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { Work(t); });
}

Pool::~Pool() {
  {
    std::lock_guard<std::mutex> l(m_);
    stop_ = true;
    ++generation_;
  }
  cv_.notify_all();
  for (auto& w : workers_) w.join();
}

void Pool::Run(const std::function<void(int)>& fn) {
  if (workers_.empty()) {
    fn(0);
    return;
  }
  {
    std::lock_guard<std::mutex> l(m_);
    fn_ = &fn;
    pending_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  cv_.notify_all();
  fn(0);
  std::unique_lock<std::mutex> l(m_);
  done_.wait(l, [this] { return pending_ == 0; });
  fn_ = nullptr;
}

void Pool::Work(int t) {
  uint64_t seen = 0;
  for (;;) {
    const std::function<void(int)>* fn;
    {
      std::unique_lock<std::mutex> l(m_);
      cv_.wait(l, [&] { return generation_ != seen; });
      seen = generation_;
      if (stop_) return;
      fn = fn_;
    }
    (*fn)(t);
    std::lock_guard<std::mutex> l(m_);
    if (--pending_ == 0) done_.notify_one();
  }
}

VectorEnvCore::VectorEnvCore(const std::string& path, const Overrides& overrides, int num_envs,
                             const std::string& vehicle, const std::string& action, const std::array<bool, 6>& owned,
                             double control_rate, int threads, bool measured)
    : path_(path), overrides_(overrides), n_(num_envs), measured_(measured), owned_(owned) {
  if (num_envs < 1) throw InputError("num_envs: expected >= 1, got " + std::to_string(num_envs));
  const WorldSpec spec = LoadWorld(path, overrides);
  base_ = CompileShared(spec);
  dt_ = spec.step;
  sims_.resize(static_cast<size_t>(n_));
  models_.assign(static_cast<size_t>(n_), base_);
  sims_[0] = std::make_unique<Simulation>(base_, spec.seed);
  vehicle_ = -1;
  for (int i = 0; i < sims_[0]->num_vehicles(); ++i)
    if (vehicle.empty() ? i == 0 : sims_[0]->vehicle_name(i) == vehicle) {
      vehicle_ = i;
      break;
    }
  if (vehicle_ < 0) throw InputError(path + ": no vehicle '" + vehicle + "'");
  if (action == "wrench") {
    action_dim_ = 6;
  } else if (action == "thrust") {
    action_dim_ = sims_[0]->signal_size(vehicle_, "thruster_cmd");
    if (action_dim_ <= 0)
      throw InputError(path + ": action \"thrust\" needs thrusters on vehicle '" + sims_[0]->vehicle_name(vehicle_) +
                       "' (<plugin file=\"thrusters\"/>)");
  } else if (action == "none") {
    action_dim_ = 0;
  } else {
    throw InputError("action: expected \"wrench\", \"thrust\" or \"none\", got \"" + action + "\"");
  }
  thrust_ = action == "thrust";
  if (control_rate > 0)
    period_ = std::max<uint64_t>(1, static_cast<uint64_t>(std::llround(1.0 / (control_rate * dt_))));
  for (int i = 1; i < n_; ++i) sims_[static_cast<size_t>(i)] = std::make_unique<Simulation>(base_, spec.seed);
  const int hw = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  pool_ = std::make_unique<Pool>(std::max(1, std::min(threads > 0 ? threads : hw, n_)));
  obs_.assign(static_cast<size_t>(n_) * FATHOM_STATE_SIZE, 0.0);
  actions_.assign(static_cast<size_t>(n_) * static_cast<size_t>(std::max(action_dim_, 1)), 0.0);
  time_.assign(static_cast<size_t>(n_), 0.0);
  failed_.assign(static_cast<size_t>(n_), 0);
  errors_.assign(static_cast<size_t>(n_), std::string());
  for (int i = 0; i < n_; ++i) Observe(i);
}

void VectorEnvCore::Reset(const std::vector<int>& which, const std::vector<uint64_t>& seeds,
                          const std::vector<Overrides>& per_env) {
  if (seeds.size() != which.size() || (!per_env.empty() && per_env.size() != which.size()))
    throw InputError("reset: one seed (and one override list) per env");
  for (int i : which)
    if (i < 0 || i >= n_) throw InputError("reset: env " + std::to_string(i) + " out of range");
  std::vector<std::string> errors(which.size());
  const size_t T = static_cast<size_t>(pool_->size());
  pool_->Run([&](int t) {
    for (size_t k = static_cast<size_t>(t); k < which.size(); k += T) {
      const size_t i = static_cast<size_t>(which[k]);
      try {
        const Overrides* extra = per_env.empty() ? nullptr : &per_env[k];
        if (extra && !extra->empty()) {
          Overrides all = overrides_;
          all.insert(all.end(), extra->begin(), extra->end());
          models_[i] = CompileShared(LoadWorld(path_, all));
          sims_[i] = std::make_unique<Simulation>(models_[i], seeds[k]);
        } else if (models_[i] != base_) {
          models_[i] = base_;
          sims_[i] = std::make_unique<Simulation>(base_, seeds[k]);
        } else {
          sims_[i]->Reset(seeds[k]);
        }
        failed_[i] = 0;
        errors_[i].clear();
        Observe(static_cast<int>(i));
      } catch (const std::exception& e) {
        errors[k] = e.what();
      }
    }
  });
  for (size_t k = 0; k < which.size(); ++k)
    if (!errors[k].empty()) throw InputError("env " + std::to_string(which[k]) + ": " + errors[k]);
}

void VectorEnvCore::Step() {
  const int T = pool_->size();
  pool_->Run([&](int t) {
    const int lo = static_cast<int>(static_cast<int64_t>(n_) * t / T);
    const int hi = static_cast<int>(static_cast<int64_t>(n_) * (t + 1) / T);
    for (int i = lo; i < hi; ++i) StepOne(i);
  });
}

void VectorEnvCore::StepOne(int i) {
  const size_t k = static_cast<size_t>(i);
  if (failed_[k]) return;
  Simulation& s = *sims_[k];
  const double* a = actions_.data() + k * static_cast<size_t>(std::max(action_dim_, 1));
  try {
    if (action_dim_ > 0) {
      if (thrust_) {
        s.SetExternalThrust(vehicle_, a, action_dim_);
      } else {
        bool own[6];
        std::copy(owned_.begin(), owned_.end(), own);
        s.SetExternalWrench(vehicle_, own, a);
      }
    }
    for (uint64_t j = 0; j < period_; ++j)
      if (!s.Step()) {
        failed_[k] = 2;
        errors_[k] = "the world's duration was reached";
        break;
      }
  } catch (const std::exception& e) {
    failed_[k] = 1;
    errors_[k] = e.what();
  }
  Observe(i);
}

void VectorEnvCore::Observe(int i) {
  Simulation& s = *sims_[static_cast<size_t>(i)];
  double* o = obs_.data() + static_cast<size_t>(i) * FATHOM_STATE_SIZE;
  if (measured_)
    std::memcpy(o, s.signal(vehicle_, FATHOM_SIG_STATE_MEAS), sizeof(double) * FATHOM_STATE_SIZE);
  else
    s.CurrentState(vehicle_, o);
  time_[static_cast<size_t>(i)] = s.time();
}

}  // namespace fathom
