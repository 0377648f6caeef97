// Thruster commands -> body wrench, as fathom's thrusters plugin computes it,
// so `fathom identify` can read logs whose input is per-thruster commands
// (thrust in N or propeller RPM) instead of the body wrench tau.
//
// How: the thrusters plugin itself (plugins/thrusters/) is configured on the
// URDF in a private one-vehicle world, exactly as <plugin file="thrusters"/>
// in a user's world would be: it reads the URDF's fathom::Thrusters block (or
// its gz-sim Thruster blocks), the joint poses and axes, the thrust curve
// (forward/reverse coefficients or a table), max_rpm and dead_zone. The
// conversion then feeds the commands to that plugin instance and reads back
// what it applies, so the numbers are the plugin's by construction (no second
// reading of the URDF that could drift from it). The private world steps
// 1e-9 s at a time: the vehicle in it does not move measurably, and nothing in
// the conversion depends on its state.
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
// Errors: FromModel throws fathom::InputError naming the URDF when it has no
// thrusters or the plugin cannot be configured on it; Wrench/Thrusts throw
// InputError for a wrong number of commands or a non-finite one.
// Thread safety: calls are serialised internally (copies share the plugin
// instance). Each conversion is one step of the private world (microseconds):
// convert a log once, not inside a cost function.
#ifndef FATHOM_SYSID_THRUSTER_WRENCH_H_
#define FATHOM_SYSID_THRUSTER_WRENCH_H_

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace fathom::sysid {

enum class ThrusterInput { kThrust, kRpm };  // newtons per thruster, or propeller RPM (signed)

// What the thrusters plugin publishes once configured on a URDF.
struct ThrusterLayout {
  int count = 0;
  // "thruster_geometry": 6 per thruster, position (m) then unit force
  // direction of a positive thrust, body FRD.
  std::vector<double> geometry;
  // "thruster_limits": 2 per thruster, min and max steady thrust (N), the
  // curve at the ends of the rotor range.
  std::vector<double> limits;
};

// The thrusters of `urdf_path` as <plugin file="thrusters" KEY="VALUE" .../>
// with `params` (in that order) reads them, e.g. {{"command", "thrust"}}.
// Relative paths in `params` (a table) resolve against the working directory.
// Throws InputError naming the URDF. Shared with `fathom vehicle`.
ThrusterLayout ReadThrusterLayout(const std::string& urdf_path,
                                  const std::vector<std::pair<std::string, std::string>>& params);

class ThrusterWrench {
 public:
  // Throws fathom::InputError naming the URDF if it has no fathom::Thrusters
  // block (nor gz-sim Thruster blocks) or the plugin cannot be configured.
  static ThrusterWrench FromModel(const std::string& urdf_path);

  int count() const { return n_; }
  // T, body FRD, tau = T f (columns [d_i ; r_i x d_i]).
  const Eigen::Matrix<double, 6, Eigen::Dynamic>& configuration() const { return T_; }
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
  class Evaluator;  // the plugin in its private world (thruster_wrench.cc)
  ThrusterWrench() = default;
  void Evaluate(const std::vector<double>& commands, ThrusterInput input, Eigen::VectorXd* thrust,
                Eigen::Matrix<double, 6, 1>* wrench) const;

  int n_ = 0;
  Eigen::Matrix<double, 6, Eigen::Dynamic> T_;
  std::vector<double> geometry_, limits_;
  std::shared_ptr<Evaluator> thrust_eval_, rpm_eval_;
  std::string rpm_error_;  // why RPM input is unavailable, if it is
};

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_THRUSTER_WRENCH_H_
