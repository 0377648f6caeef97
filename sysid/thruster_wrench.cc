#include "sysid/thruster_wrench.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <stdexcept>

#include "controllers/allocation_common/configuration_matrix.h"
#include "sim/error.h"
#include "sim/xml_escape.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

namespace fathom::sysid {
namespace {

namespace fs = std::filesystem;
using Params = std::vector<std::pair<std::string, std::string>>;


// A physics step so short that the vehicle of the private world does not move
// measurably however long it is stepped, and a duration it never reaches
// (1e16 steps).
constexpr double kStep = 1e-9;
constexpr double kDuration = 1e7;

// The thrusters plugin configured on `urdf_path` in a one-vehicle world, as
// <plugin file="thrusters" KEY="VALUE" .../> with `params`. Errors are
// rewritten to name the URDF and not the synthetic world.
std::unique_ptr<Simulation> ConfigureThrusters(const std::string& urdf_path, const Params& params, double step,
                                               double duration, PluginLoader* loader) {
  std::string attrs;
  for (const auto& [k, v] : params) attrs += " " + k + "=\"" + XmlEscape(v) + "\"";
  char physics[96];
  std::snprintf(physics, sizeof physics, "<physics step=\"%.17g\" duration=\"%.17g\"/>", step, duration);
  const std::string xml = "<world name=\"vehicle\">\n" + std::string(physics) + "\n" +
                          "<vehicle name=\"v\" model=\"" + XmlEscape(urdf_path) + "\">\n"
                          "<plugin file=\"thrusters\"" + attrs + "/>\n</vehicle>\n</world>\n";
  // Relative paths in params (a thrust table) resolve against the working directory.
  const std::string pseudo_path = (fs::current_path() / "fathom-vehicle.world").string();
  try {
    auto sim = std::make_unique<Simulation>(LoadWorldString(xml, pseudo_path), loader);
    int n = 0;
    for (const std::string& c : sim->log_columns(0))
      if (c.rfind("thrust_", 0) == 0) ++n;
    if (n == 0 || !sim->signal(0, "thruster_geometry") || !sim->signal(0, "thruster_limits"))
      throw InputError(urdf_path + ": the thrusters plugin published no thrusters");
    return sim;
  } catch (const InputError& e) {
    std::string msg = e.what();
    // The synthetic world's name means nothing to the user.
    const std::string prefix = pseudo_path + ":";
    for (size_t pos; (pos = msg.find(prefix)) != std::string::npos;) {
      size_t end = msg.find(": ", pos + prefix.size());
      msg.erase(pos, end == std::string::npos ? prefix.size() : end + 2 - pos);
    }
    const std::string label = "plugin 'thrusters' of vehicle 'v'";
    for (size_t pos; (pos = msg.find(label)) != std::string::npos;) msg.replace(pos, label.size(), "the thrusters plugin");
    if (msg.find("no thrusters:") != std::string::npos)
      throw InputError(urdf_path + ": no thrusters: the URDF has no fathom::Thrusters block (<gazebo><plugin "
                       "filename=\"fathom-thrusters\"> listing <thruster joint=\"..\"/>) and no gz-sim Thruster "
                       "blocks (docs/plugins/thrusters.md)");
    throw InputError("reading the thrusters of " + urdf_path + ": " + msg);
  }
}

ThrusterLayout LayoutOf(const Simulation& sim) {
  ThrusterLayout t;
  for (const std::string& c : sim.log_columns(0))
    if (c.rfind("thrust_", 0) == 0) ++t.count;
  const double* g = sim.signal(0, "thruster_geometry");
  const double* l = sim.signal(0, "thruster_limits");
  t.geometry.assign(g, g + 6 * t.count);
  t.limits.assign(l, l + 2 * t.count);
  return t;
}

}  // namespace

ThrusterLayout ReadThrusterLayout(const std::string& urdf_path, const Params& params) {
  PluginLoader loader;
  // One step is all `fathom vehicle` ever configured; nothing is stepped here.
  const std::unique_ptr<Simulation> sim = ConfigureThrusters(urdf_path, params, 0.001, 0.001, &loader);
  return LayoutOf(*sim);
}

// The plugin with zero-order dynamics and no delay in its private world. A
// conversion writes the commands to the bus, runs one step and reads what the
// plugin applied during it.
class ThrusterWrench::Evaluator {
 public:
  Evaluator(const std::string& urdf_path, const char* command) {
    sim_ = ConfigureThrusters(urdf_path, {{"command", command}, {"dynamics", "zero_order"}, {"delay", "0"}}, kStep,
                              kDuration, &loader_);
    layout_ = LayoutOf(*sim_);
    // The bus belongs to the simulation and is writable memory; Simulation
    // exposes it read-only because plugins, not callers, normally write it.
    cmd_ = const_cast<double*>(sim_->signal(0, "thruster_cmd"));
    thrust_ = sim_->signal(0, "thruster_thrust");
    wrench_ = sim_->signal(0, "wrench");
    if (!cmd_ || !thrust_ || !wrench_ || sim_->signal_size(0, "thruster_cmd") != layout_.count)
      throw std::logic_error("thrusters plugin: thruster_cmd, thruster_thrust or wrench missing on the bus");
  }

  const ThrusterLayout& layout() const { return layout_; }

  void Run(const std::vector<double>& commands, Eigen::VectorXd* thrust, Eigen::Matrix<double, 6, 1>* wrench) {
    std::lock_guard<std::mutex> lock(mutex_);
    const int n = layout_.count;
    for (int i = 0; i < n; ++i) cmd_[i] = commands[static_cast<size_t>(i)];
    if (!sim_->Step()) throw std::logic_error("thruster wrench: the private world reached its end");
    if (thrust) {
      thrust->resize(n);
      for (int i = 0; i < n; ++i) (*thrust)[i] = thrust_[i];
    }
    if (wrench)
      for (int k = 0; k < 6; ++k) (*wrench)[k] = wrench_[k];
  }

 private:
  PluginLoader loader_;  // outlives sim_ (declared first): the plugin's code
  std::unique_ptr<Simulation> sim_;
  ThrusterLayout layout_;
  double* cmd_ = nullptr;
  const double* thrust_ = nullptr;
  const double* wrench_ = nullptr;
  std::mutex mutex_;
};

ThrusterWrench ThrusterWrench::FromModel(const std::string& urdf_path) {
  ThrusterWrench w;
  w.thrust_eval_ = std::make_shared<Evaluator>(urdf_path, "thrust");
  // RPM input needs a curve over RPM: a pwm-only table has none, which is no
  // reason to refuse thrust input.
  try {
    w.rpm_eval_ = std::make_shared<Evaluator>(urdf_path, "rpm");
  } catch (const InputError& e) {
    w.rpm_error_ = e.what();
  }
  const ThrusterLayout& layout = w.thrust_eval_->layout();
  w.n_ = layout.count;
  w.geometry_ = layout.geometry;
  w.limits_ = layout.limits;
  w.T_ = allocation::ConfigurationFromGeometry(w.geometry_.data(), w.n_);
  return w;
}

Eigen::Vector3d ThrusterWrench::position(int i) const {
  if (i < 0 || i >= n_) throw std::out_of_range("thruster index " + std::to_string(i));
  return Eigen::Vector3d(geometry_[6 * i], geometry_[6 * i + 1], geometry_[6 * i + 2]);
}

Eigen::Vector3d ThrusterWrench::direction(int i) const {
  if (i < 0 || i >= n_) throw std::out_of_range("thruster index " + std::to_string(i));
  return Eigen::Vector3d(geometry_[6 * i + 3], geometry_[6 * i + 4], geometry_[6 * i + 5]);
}

double ThrusterWrench::min_thrust(int i) const {
  if (i < 0 || i >= n_) throw std::out_of_range("thruster index " + std::to_string(i));
  return limits_[static_cast<size_t>(2 * i)];
}

double ThrusterWrench::max_thrust(int i) const {
  if (i < 0 || i >= n_) throw std::out_of_range("thruster index " + std::to_string(i));
  return limits_[static_cast<size_t>(2 * i + 1)];
}

void ThrusterWrench::Evaluate(const std::vector<double>& commands, ThrusterInput input, Eigen::VectorXd* thrust,
                              Eigen::Matrix<double, 6, 1>* wrench) const {
  const char* unit = input == ThrusterInput::kRpm ? "RPM" : "thrust (N)";
  if (static_cast<int>(commands.size()) != n_)
    throw InputError(std::to_string(commands.size()) + " thruster commands (" + unit + ") for a model with " +
                     std::to_string(n_) + " thrusters");
  for (size_t i = 0; i < commands.size(); ++i)
    if (!std::isfinite(commands[i]))
      throw InputError("the " + std::string(unit) + " command of thruster " + std::to_string(i + 1) +
                       " is not a finite number");
  if (input == ThrusterInput::kRpm && !rpm_eval_)
    throw InputError("thruster commands in RPM cannot be converted: " + rpm_error_);
  (input == ThrusterInput::kRpm ? rpm_eval_ : thrust_eval_)->Run(commands, thrust, wrench);
}

double ThrusterWrench::Thrust(int i, double rpm) const {
  if (i < 0 || i >= n_) throw std::out_of_range("thruster index " + std::to_string(i));
  std::vector<double> c(static_cast<size_t>(n_), 0.0);
  c[static_cast<size_t>(i)] = rpm;
  Eigen::VectorXd f;
  Evaluate(c, ThrusterInput::kRpm, &f, nullptr);
  return f[i];
}

Eigen::VectorXd ThrusterWrench::Thrusts(const std::vector<double>& commands, ThrusterInput input) const {
  Eigen::VectorXd f;
  Evaluate(commands, input, &f, nullptr);
  return f;
}

Eigen::Matrix<double, 6, 1> ThrusterWrench::Wrench(const std::vector<double>& commands, ThrusterInput input) const {
  Eigen::Matrix<double, 6, 1> tau;
  Evaluate(commands, input, nullptr, &tau);
  return tau;
}

}  // namespace fathom::sysid
