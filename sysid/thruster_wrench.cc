#include "sysid/thruster_wrench.h"

#include <cmath>
#include <filesystem>
#include <optional>
#include <stdexcept>

#include "sim/error.h"

namespace fathom::sysid {
namespace {

namespace fs = std::filesystem;
using Params = std::vector<std::pair<std::string, std::string>>;

// The model as the plugin host shows it to the thrusters plugin: its
// <gazebo> blocks (here with their URDF lines) and its links in body FRD.
marine::ThrusterModelView ModelView(const VehicleModel& model) {
  marine::ThrusterModelView v;
  v.path = model.path;
  for (size_t i = 0; i < model.gazebo_blocks.size(); ++i)
    v.blocks.push_back({model.gazebo_blocks[i],
                        i < model.gazebo_block_lines.size() ? model.gazebo_block_lines[i] : std::vector<int>()});
  v.joint_child = [&model](const std::string& joint) -> std::optional<std::string> {
    const auto it = model.joint_child.find(joint);
    if (it == model.joint_child.end()) return std::nullopt;
    return it->second;
  };
  v.link = [&model](const std::string& link) -> std::optional<marine::LinkPose> {
    const std::optional<LinkFrameFrd> f = LinkInBodyFrd(model, link);
    if (!f) return std::nullopt;
    marine::LinkPose p;
    p.position = f->xyz;
    p.rotation = f->R;
    p.axis = f->axis;
    return p;
  };
  return v;
}

}  // namespace

marine::ThrusterConfig ReadThrusters(const VehicleModel& model, const Params& params) {
  marine::ThrusterOverrides o;
  for (const auto& [k, v] : params) o.Set(k, v);
  // Relative paths in params (a thrust table) resolve against the working directory.
  std::error_code ec;
  o.base_dir = fs::current_path(ec).string();  // "" if the working directory is gone: paths stay relative
  try {
    return marine::ReadThrusterConfig(ModelView(model), o);
  } catch (const marine::ThrusterConfigError& e) {
    // A model error names the URDF (file:line) itself.
    if (e.source() == marine::ThrusterConfigError::Source::kModel) throw InputError(e.what());
    throw InputError("reading the thrusters of " + model.path + ": parameter '" + e.key() + "': " + e.what());
  }
}

ThrusterWrench ThrusterWrench::FromModel(const std::string& urdf_path) {
  const VehicleModel model = LoadVehicleModel(urdf_path);
  ThrusterWrench w;
  // The steady state of the plugin's chain: zero-order rotors, no delay.
  const Params steady = {{"dynamics", "zero_order"}, {"delay", "0"}};
  Params thrust = {{"command", "thrust"}}, rpm = {{"command", "rpm"}};
  thrust.insert(thrust.end(), steady.begin(), steady.end());
  rpm.insert(rpm.end(), steady.begin(), steady.end());
  marine::ThrusterConfig t = ReadThrusters(model, thrust);
  w.thrust_ = marine::ThrusterBank(std::move(t.thrusters), t.command, t.delay);
  // RPM input needs a curve over RPM: a pwm-only table has none, which is no
  // reason to refuse thrust input.
  try {
    marine::ThrusterConfig r = ReadThrusters(model, rpm);
    w.rpm_ = marine::ThrusterBank(std::move(r.thrusters), r.command, r.delay);
    w.has_rpm_ = true;
  } catch (const InputError& e) {
    w.rpm_error_ = e.what();
  }
  return w;
}

const marine::Thruster& ThrusterWrench::At(int i) const {
  if (i < 0 || i >= count()) throw std::out_of_range("thruster index " + std::to_string(i));
  return thrust_.thrusters()[static_cast<size_t>(i)];
}

Eigen::Vector3d ThrusterWrench::position(int i) const { return At(i).position; }
Eigen::Vector3d ThrusterWrench::direction(int i) const { return At(i).direction; }
double ThrusterWrench::min_thrust(int i) const { return At(i).min_thrust(); }
double ThrusterWrench::max_thrust(int i) const { return At(i).max_thrust(); }

Eigen::VectorXd ThrusterWrench::Evaluate(const std::vector<double>& commands, ThrusterInput input) const {
  const char* unit = input == ThrusterInput::kRpm ? "RPM" : "thrust (N)";
  const int n = count();
  if (static_cast<int>(commands.size()) != n)
    throw InputError(std::to_string(commands.size()) + " thruster commands (" + unit + ") for a model with " +
                     std::to_string(n) + " thrusters");
  for (size_t i = 0; i < commands.size(); ++i)
    if (!std::isfinite(commands[i]))
      throw InputError("the " + std::string(unit) + " command of thruster " + std::to_string(i + 1) +
                       " is not a finite number");
  if (input == ThrusterInput::kRpm && !has_rpm_)
    throw InputError("thruster commands in RPM cannot be converted: " + rpm_error_);
  return (input == ThrusterInput::kRpm ? rpm_ : thrust_).SteadyThrusts(commands.data());
}

double ThrusterWrench::Thrust(int i, double rpm) const {
  At(i);  // range check
  std::vector<double> c(static_cast<size_t>(count()), 0.0);
  c[static_cast<size_t>(i)] = rpm;
  return Evaluate(c, ThrusterInput::kRpm)[i];
}

Eigen::VectorXd ThrusterWrench::Thrusts(const std::vector<double>& commands, ThrusterInput input) const {
  return Evaluate(commands, input);
}

Eigen::Matrix<double, 6, 1> ThrusterWrench::Wrench(const std::vector<double>& commands, ThrusterInput input) const {
  return marine::BodyWrench(configuration(), Evaluate(commands, input));
}

}  // namespace fathom::sysid
