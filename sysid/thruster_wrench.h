// Thruster commands -> body wrench, as fathom's thrusters plugin computes it,
// so `fathom identify` can read logs whose input is per-thruster commands
// (thrust in N or propeller RPM) instead of the body wrench tau.
//
// How: the URDF is loaded (LoadVehicleModel) and its thrusters are read by the
// marine layer's reader (<fathom/marine/thruster_config.h>), the one the
// thrusters plugin itself uses, on the same inputs the plugin host gives the
// plugin: the model's <gazebo> blocks (its fathom::Thrusters block, or its
// gz-sim Thruster blocks) and the joints' child-link poses and axes in body
// FRD (LinkInBodyFrd). So the thrust curve (forward/reverse coefficients or a
// table), max_rpm and dead_zone are read exactly as the plugin reads them, and
// the conversion is the plugin's thruster model (<fathom/marine/
// thruster_model.h>) evaluated in steady state. No world, no simulation.
//
// Frames and units: body FRD, about the body origin (the URDF base_link
// origin). tau = [X Y Z K M N] in N and N m; tau = T f with T the 6 x n
// configuration matrix, column i = [d_i ; r_i x d_i] (r_i position in m, d_i
// unit force direction of a positive thrust); f_i thrust in N. Thrusters are
// numbered in the order of the block's <thruster joint=".."/> list (log
// columns thrust_1..thrust_n, rpm_1..rpm_n of the plugin).
//
// Steady state only: per command the plugin's set-point stage and curve,
//   ThrusterInput::kRpm     n = c (signed RPM)
//   ThrusterInput::kThrust  n = F^-1(c) (the curve inverted)
// then n saturated to the rotor range (+-max_rpm, or a table's range), zeroed
// inside the dead zone, and f = F(n). So a command beyond the limits gives the
// limit thrust, exactly as in a simulation. First-order (or Yoerger) thruster
// dynamics and the transport delay of the model are NOT applied: the log is
// taken to record the thrust or RPM that acted at each sample. Consequence:
// if the log holds the *commands* sent to thrusters that lag them (a time
// constant), the identified model absorbs that lag into its added mass and
// damping; logging the *measured* RPM avoids it.
//
// Errors: FromModel and ReadThrusters throw fathom::InputError naming the
// URDF (file:line where the URDF has the fault) when it cannot be read or has
// no thrusters or a bad thruster block; Wrench/Thrusts throw InputError for a
// wrong number of commands or a non-finite one.
// Thread safety: a ThrusterWrench is immutable after FromModel; its calls are
// pure and may run concurrently.
#ifndef FATHOM_SYSID_THRUSTER_WRENCH_H_
#define FATHOM_SYSID_THRUSTER_WRENCH_H_

#include <fathom/marine/thruster_config.h>
#include <fathom/marine/thruster_model.h>

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "sim/vehicle_model.h"

namespace fathom::sysid {

enum class ThrusterInput { kThrust, kRpm };  // newtons per thruster, or propeller RPM (signed)

// The thrusters of `model` as <plugin file="thrusters" KEY="VALUE" .../> with
// `params` (in that order) reads them, e.g. {{"command", "thrust"}}: the
// marine reader on the model's blocks and its links in body FRD. Relative
// paths in `params` (a table) resolve against the working directory. Throws
// InputError naming the URDF (and line). Shared with `fathom vehicle`.
marine::ThrusterConfig ReadThrusters(const VehicleModel& model,
                                     const std::vector<std::pair<std::string, std::string>>& params);

class ThrusterWrench {
 public:
  // Throws fathom::InputError naming the URDF if it cannot be loaded, has no
  // fathom::Thrusters block (nor gz-sim Thruster blocks) or a bad one.
  static ThrusterWrench FromModel(const std::string& urdf_path);

  int count() const { return thrust_.size(); }
  // T, body FRD, tau = T f (columns [d_i ; r_i x d_i]).
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& configuration() const { return thrust_.configuration(); }
  // Thruster i (0-based): position (m) and unit force direction, body FRD;
  // steady thrust range (N).
  Eigen::Vector3d position(int i) const;
  Eigen::Vector3d direction(int i) const;
  double min_thrust(int i) const;
  double max_thrust(int i) const;

  // The plugin's steady thrust (N) of thruster i at `rpm` (signed), after its
  // saturation and dead zone. Throws std::out_of_range for a bad i, InputError
  // if the model's curve has no RPM axis (a pwm-only table).
  double Thrust(int i, double rpm) const;
  // Steady thrust (N) of each thruster for the n commands.
  Eigen::VectorXd Thrusts(const std::vector<double>& commands, ThrusterInput input) const;
  // tau [X Y Z K M N] (FRD, N and N m about the body origin) from n commands:
  // the wrench the plugin applies, T * Thrusts(commands, input).
  Eigen::Matrix<double, 6, 1> Wrench(const std::vector<double>& commands, ThrusterInput input) const;

 private:
  ThrusterWrench() = default;
  const marine::Thruster& At(int i) const;
  Eigen::VectorXd Evaluate(const std::vector<double>& commands, ThrusterInput input) const;

  // The model's thrusters with command="thrust" and with command="rpm"
  // (zero-order dynamics, no delay; only steady states are evaluated).
  marine::ThrusterBank thrust_, rpm_;
  bool has_rpm_ = false;
  std::string rpm_error_;  // why RPM input is unavailable, if it is
};

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_THRUSTER_WRENCH_H_
