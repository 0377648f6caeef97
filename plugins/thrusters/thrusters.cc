// thrusters — an actuator-kind plugin: one instance per vehicle turns the
// per-thruster commands on the bus into rotor speeds, thrusts and the body
// wrench they put on the vehicle. Frames: body FRD at the body origin; SI.
//
// The manual: the model and its equations are <fathom/marine/thruster_model.h>,
// where the thrusters and parameters come from (URDF blocks, this plugin's
// parameters as overrides) <fathom/marine/thruster_config.h>. This file is the
// adapter: host callbacks in, bus signals out.
//
// Bus signals (n = number of thrusters):
//   "thruster_cmd"       n   in   commands, units per `command`
//   "wrench"             6   out  adds T f each step (the host zeroes it before the actuate phase)
//   "thruster_geometry"  6n  out  at configure: per thruster x y z dx dy dz (body FRD, m and unit)
//   "thruster_limits"    2n  out  at configure: per thruster min and max steady thrust (N), from the
//                                 curve at min_rpm and max_rpm
//   "thruster_rpm"       n   out  rotor speed acting this step
//   "thruster_thrust"    n   out  thrust acting at the step's start (N)
// With <physics integrator="rk4"> the plugin is also evaluated at the RK4
// stages (Evaluate): it adds the wrench of the rotors at the stage's time,
// n(t0 + s) = the exact rotor solution from n(t0) for the held set-points, so
// the integrator sees the rotor dynamics inside the step.
// Log columns rpm_1..rpm_n (RPM) and thrust_1..thrust_n (N) read the last two
// (the host writes a log row before the actuate phase, so a row shows the
// values that acted during the previous step).
// The plugin must run at the physics rate: a rate= attribute is refused when
// the world is loaded (exit 2), not when it runs.
//
// Example (the BlueROV2 Heavy, allocator working in newtons, 20 ms ESC delay):
//   <vehicle name="rov" model="../models/bluerov2_heavy/bluerov2_heavy.urdf">
//     <plugin file="thrusters" command="thrust" delay="0.02" dead_zone="50"/>
//   </vehicle>
#include <fathom/marine/thruster_config.h>
#include <fathom/marine/thruster_model.h>
#include <fathom/plugin.hpp>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
namespace marine = fathom::marine;
using fathom::ParamError;
using fathom::Params;
using marine::Thruster;

// The host's view of the vehicle as the marine layer's thruster reader takes it.
marine::ThrusterModelView ModelView(const fathom::Host& host, const std::string& urdf_path) {
  marine::ThrusterModelView m;
  m.path = urdf_path;
  for (std::string& b : host.ModelBlocks()) m.blocks.push_back({std::move(b), {}});  // the ABI gives no URDF lines
  m.joint_child = [&host](const std::string& joint) -> std::optional<std::string> {
    const char* child = host.JointChild(joint);
    if (!child) return std::nullopt;
    return std::string(child);
  };
  m.link = [&host](const std::string& link) -> std::optional<marine::LinkPose> {
    fathom::LinkInfo li;
    if (!host.Link(link, &li)) return std::nullopt;
    marine::LinkPose p;
    p.position = Eigen::Vector3d(li.xyz[0], li.xyz[1], li.xyz[2]);
    p.rotation = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(li.R);
    p.axis = Eigen::Vector3d(li.axis[0], li.axis[1], li.axis[2]);
    return p;
  };
  return m;
}

// This plugin's parameters as overrides of the URDF's values.
marine::ThrusterOverrides Overrides(const Params& params, const std::string& world_path) {
  marine::ThrusterOverrides o;
  o.line = params.line();
  o.base_dir = fs::path(world_path).parent_path().string();  // a table= is relative to the world file
  for (const Params::Entry& e : params.entries())
    if (e.key != "thruster" && e.key.rfind("thruster.", 0) != 0) o.values.push_back({e.key, e.value, e.line});
  for (const Params& g : params.Groups("thruster")) o.joints.push_back({"thruster.joint", g.String("joint"), g.line()});
  return o;
}

class Thrusters {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    return {
        Param("thruster.joint", "string", "", "", "thruster joint; a <thruster joint=\"..\"/> list replaces the URDF's"),
        Param("command", "string", "rpm", "", "thruster_cmd units: rpm | percent (of max_rpm) | thrust (N) | pwm (us)"),
        Param("dynamics", "string", "", "",
              "zero_order | first_order | yoerger; default: the URDF's, else first_order if a time_constant is "
              "given, yoerger if alpha is, else zero_order"),
        Param("time_constant", "double", "", "s", "first-order time constant (default: the URDF's)"),
        Param("alpha", "double", "", "1/(RPM s)", "Yoerger: dn/dt = alpha (n_c|n_c| - n|n|) (default: the URDF's)"),
        Param("max_rpm", "double", "", "RPM", "set-point saturation +-max_rpm (default: the URDF's, else a table's range)"),
        Param("forward_coefficient", "double", "", "N/RPM^2", "F = forward_coefficient RPM^2 for RPM >= 0, > 0 (default: the URDF's)"),
        Param("reverse_coefficient", "double", "", "N/RPM^2", "F = reverse_coefficient RPM^2 for RPM < 0, < 0 (default: the URDF's)"),
        Param("table", "string", "", "", "CSV thrust table (columns rpm and/or pwm, thrust or thrust_kgf), relative to the world file; replaces the coefficients"),
        Param("pwm_neutral", "double", "1500", "us", "pwm-only tables: pulse width at rest"),
        Param("dead_zone", "double", "0", "RPM", "set-points with |n_c| < dead_zone give 0"),
        Param("delay", "double", "0", "s", "transport delay of the command"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    const double world_step = host.world().step;
    // The host zeroes "wrench" every step: skipping steps would drop the thrust.
    if (std::fabs(host.period() - world_step) > 1e-9 * world_step)
      throw ParamError("", 0,
                       "thrusters must run at the physics rate (remove rate= from its <plugin>): it would step every " +
                           fathom::FormatDouble(host.period()) + " s, the physics every " +
                           fathom::FormatDouble(world_step) + " s");
    const fathom_vehicle_info* vehicle = host.vehicle();
    if (!vehicle) throw ParamError("", 0, "thrusters is a vehicle plugin: put it inside a <vehicle>");
    const std::string urdf_path = vehicle->model_path ? vehicle->model_path : "";
    marine::ThrusterConfig cfg;
    try {
      cfg = marine::ReadThrusterConfig(ModelView(host, urdf_path), Overrides(params, host.world().world_path));
    } catch (const marine::ThrusterConfigError& e) {
      // A model error names the URDF itself; the host adds this plugin's line.
      throw ParamError(e.key(), e.line(), e.what());
    }
    bank_ = marine::ThrusterBank(std::move(cfg.thrusters), cfg.command, cfg.delay);

    // Bus and log.
    const int n = bank_.size();
    if (host.SignalSize("thruster_cmd") >= 0 && host.SignalSize("thruster_cmd") != n)
      throw ParamError("", 0,
                       "bus signal 'thruster_cmd' already has " + std::to_string(host.SignalSize("thruster_cmd")) +
                           " elements but this vehicle has " + std::to_string(n) + " thrusters");
    cmd_ = host.Signal("thruster_cmd", n);
    // Announce the unit of thruster_cmd (0 rpm, 1 percent, 2 thrust in N, 3 pwm)
    // so an allocator can refuse a mismatch instead of sending newtons as RPM.
    host.Signal("thruster_cmd_unit", 1)[0] = static_cast<double>(cfg.command);
    wrench_ = host.Signal(FATHOM_SIG_WRENCH, 6);
    double* geometry = host.Signal("thruster_geometry", 6 * n);
    double* limits = host.Signal("thruster_limits", 2 * n);
    rpm_ = host.Signal("thruster_rpm", n);
    thrust_ = host.Signal("thruster_thrust", n);
    for (int i = 0; i < n; ++i) {
      const Thruster& th = bank_.thrusters()[static_cast<size_t>(i)];
      for (int k = 0; k < 3; ++k) {
        geometry[6 * i + k] = th.position[k];
        geometry[6 * i + 3 + k] = th.direction[k];
      }
      limits[2 * i] = th.min_thrust();
      limits[2 * i + 1] = th.max_thrust();
    }
    for (int i = 0; i < n; ++i) host.LogColumn("rpm_" + std::to_string(i + 1), rpm_ + i);
    for (int i = 0; i < n; ++i) host.LogColumn("thrust_" + std::to_string(i + 1), thrust_ + i);
  }

  // Rotor speeds and the command delay line (thruster_rpm / thruster_thrust,
  // which the log reads, are on the bus).
  template <class S>
  void State(S& s) {
    s(bank_);
  }

  void Step(const fathom::StepInfo& info) {
    const marine::Vector6d w = bank_.Step(info.t, info.dt, cmd_);
    for (int k = 0; k < 6; ++k) wrench_[k] += w[k];
    for (int i = 0; i < bank_.size(); ++i) {
      rpm_[i] = bank_.rpm()[static_cast<size_t>(i)];
      thrust_[i] = bank_.thrust()[i];
    }
  }

  // An RK4 stage: the wrench of the rotors at the stage's time (only "wrench" changes).
  void Evaluate(const fathom::StageInfo& stage) const {
    const marine::Vector6d w = bank_.WrenchAt(stage.t - stage.t0);
    for (int k = 0; k < 6; ++k) wrench_[k] += w[k];
  }

 private:
  marine::ThrusterBank bank_;
  const double* cmd_ = nullptr;
  double* wrench_ = nullptr;
  double* rpm_ = nullptr;
  double* thrust_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN(Thrusters, "thrusters", FATHOM_KIND_ACTUATOR, "1.0.0",
              "thruster commands -> rotor dynamics, thrust curves -> body wrench (one instance per vehicle)")
