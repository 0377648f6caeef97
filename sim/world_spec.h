// A world file, parsed and validated (docs/world-format.md). Marine convention.
#ifndef FATHOM_SIM_WORLD_SPEC_H_
#define FATHOM_SIM_WORLD_SPEC_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace fathom {

struct ParamEntry {
  std::string key, value;
  int line = 0;
  int index = 0;
};

struct PluginSpec {
  std::string file;      // as written: a plugin name or a path to a .so
  std::string name;      // instance name (default: file), unique per vehicle / world
  double rate = 0.0;     // Hz; 0 = every physics step
  bool dofs_given = false;
  std::vector<std::string> dofs;  // as written, e.g. {"u", "v", "yaw"}
  std::vector<ParamEntry> params;
  int line = 0;
};

struct VehicleSpec {
  std::string name;
  std::string model;  // absolute path of the URDF
  std::array<double, 3> xyz{};  // NED, m
  std::array<double, 3> rpy{};  // rad
  std::array<double, 3> uvw{};  // FRD, m/s
  std::array<double, 3> pqr{};  // FRD, rad/s
  // Planar 3-DOF mode (thesis section 3.4): surge, sway and yaw only, at constant
  // depth, level; heave, roll and pitch accelerations are held at zero.
  bool planar = false;
  // <vehicle mass_scale>: the URDF's mass and its inertia about the CoG times
  // this factor (the CoG stays), for payload studies and domain randomization.
  double mass_scale = 1.0;
  std::vector<PluginSpec> plugins;
  int line = 0;
};

// <render>: how `fathom render` shows the world (docs/rendering.md). Not used
// by the simulation itself.
struct RenderCameraSpec {
  std::string name;
  std::string type;      // "chase", "top", "orbit" or "fixed"
  std::string vehicle;   // the vehicle followed; "" = the first
  std::array<double, 3> xyz{};      // fixed: eye, NED m
  std::array<double, 3> look_at{};  // fixed: target, NED m
  double fov = 60.0;     // vertical field of view, degrees
  double distance = 0.0; // chase, orbit: m from the vehicle; 0 = from the vehicle's size
  int line = 0;
};

struct RenderSpec {
  double seabed = -1.0;       // depth of the seabed, m (NED z); < 0 = not given
  double visibility = 20.0;   // m
  std::vector<RenderCameraSpec> cameras;
  int line = 0;               // 0 = no <render> element
};

struct WorldSpec {
  std::string name;
  std::string path;   // absolute path of the world file
  std::string dir;    // its folder
  uint64_t seed = 0;
  double step = 0.001;     // s
  double duration = 10.0;  // s
  // <physics integrator>: how free-floating vehicles are stepped.
  //   kRk4:   fathom's classical RK4 on position, unit quaternion and body
  //           velocities, the environment evaluated at every stage (default);
  //   kEuler: Bullet's semi-implicit Euler (first order).
  // A vehicle in contact is stepped with kEuler either way (sim/simulation.h).
  enum class Integrator { kRk4, kEuler };
  Integrator integrator = Integrator::kRk4;
  double gravity = 9.81;   // m/s^2, NED +z
  // <physics contacts>: whether vehicles collide with each other (Bullet's
  // contact solver, docs/physics.md "Contacts"). false: they pass through.
  bool contacts = true;
  int physics_line = 0;    // line of <physics>; 0 when the world has none
  double water_density = 1000.0;  // kg/m^3
  double log_rate = 20.0;  // Hz
  std::vector<VehicleSpec> vehicles;
  std::vector<PluginSpec> plugins;  // world-level
  RenderSpec render;
};

}  // namespace fathom

#endif  // FATHOM_SIM_WORLD_SPEC_H_
