// What `fathom identify` estimates: the model structures, the parameter vector
// and the prior (the vehicle's URDF) it starts from and writes back to.
//
// Structures (docs/sysid.md):
//   decoupled  per DOF:  (m_ii - Xudot) u_dot = k X + Xu u + Xuu u|u| - g_u(eta)
//              (no Coriolis coupling; any subset of u v w p q r);
//   coupled3   thesis eq. 3.16, surge, sway and yaw with the Coriolis coupling
//              of M_RB and M_A (w = p = q = 0, level):  the 3x3 block of
//              (M_RB + M_A) nu_dot + C_RB nu + C_A nu + D nu = k tau;
//   fossen6    the full 6-DOF model of include/fathom/math/fossen.h with
//              restoring g(eta) (roll and pitch integrated with the velocities).
// All use the diagonal added mass and diagonal linear and quadratic damping
// (SNAME names, Fossen's negative signs), the rigid body of the URDF (fixed:
// m and Xudot only ever appear together as m - Xudot in these equations), and
// optionally a thrust gain k (tau_applied = k tau_logged), the buoyancy B and
// the centre of buoyancy r_b (fossen6 only: the other structures' equations are
// homogeneous in inertia, damping and k, so k needs the restoring terms to fix
// the force scale; W = m g stays fixed).
//
// The full parameter vector theta (kNumTheta entries, SI):
//   0-5   Xudot Yvdot Zwdot Kpdot Mqdot Nrdot   kg, kg m^2         (<= 0)
//   6-11  Xu Yv Zw Kp Mq Nr                     kg/s, kg m^2/s     (<= 0)
//   12-17 Xuu Yvv Zww Kpp Mqq Nrr               kg/m, kg m^2       (<= 0)
//   18    thrust_gain                           -                  (default 1)
//   19    B                                     N
//   20-22 x_b y_b z_b                           m, body FRD about the origin
//   23-25 current_N current_E current_D         m/s, a constant current in NED
//                                               (--current; default 0)
#ifndef FATHOM_SYSID_STRUCTURE_H_
#define FATHOM_SYSID_STRUCTURE_H_

#include <array>
#include <string>
#include <vector>

#include <fathom/math/fossen.h>

namespace fathom::sysid {

enum class Structure { kDecoupled, kCoupled3, kFossen6 };

constexpr int kNumTheta = 26;
constexpr int kThrustGain = 18;
constexpr int kBuoyancy = 19;
constexpr int kCobX = 20;
constexpr int kCurrentN = 23;
using Theta = std::array<double, kNumTheta>;

struct ParamInfo {
  const char* name;  // SNAME (Xudot) or fathom's (thrust_gain, B, x_b)
  const char* gz;    // gz-sim Hydrodynamics element (xDotU), "" if none
  const char* unit;
};
const std::array<ParamInfo, kNumTheta>& Parameters();
// Index into theta of the added-mass (0), linear (1) or quadratic (2) term of DOF d.
constexpr int HydroIndex(int kind, int dof) { return 6 * kind + dof; }

// The state entries identify integrates and fits, and their units:
// u v w p q r (the six DOFs, indices 0-5), roll pitch.
extern const char* const kStateNames[8];
extern const char* const kStateUnits[8];

Structure ParseStructure(const std::string& s);  // throws std::invalid_argument
const char* StructureName(Structure s);

// The rigid body and restoring constants (fixed), body FRD about the URDF origin.
struct RigidBody {
  math::Matrix6d M_RB = math::Matrix6d::Identity();
  math::Matrix6d M_RB_sym = math::Matrix6d::Identity();  // 0.5 (M_RB + M_RB'), for C_RB
  bool diagonal = true;                                  // M_RB diagonal (CoG at the origin)
  double W = 0.0;                                  // m g, N
  Eigen::Vector3d r_g = Eigen::Vector3d::Zero();   // CoG, m
};

// The model file as identify reads it: rigid body, and the prior theta (the
// URDF's gz-sim Hydrodynamics and fathom::Restoring blocks; absent entries 0,
// thrust gain 1, B = W when there is no restoring block).
struct ModelPrior {
  std::string urdf;
  RigidBody rb;
  Theta theta{};
  bool has_hydro_block = false;
  bool has_restoring_block = false;
};
// Throws fathom::InputError naming the file.
ModelPrior LoadModelPrior(const std::string& urdf, double gravity, double water_density);

// Which velocities are fitted and which theta entries are free.
struct ProblemSpec {
  Structure structure = Structure::kCoupled3;
  std::array<bool, 6> dofs{};      // fitted velocity channels
  bool integrate_attitude = false; // roll and pitch are states of the simulated windows
  std::array<bool, kNumTheta> free{};
};
struct EstimateOptions {
  bool thrust_gain = false;
  bool buoyancy = false;  // fossen6 only
  bool cob = false;       // fossen6 only
  bool current = false;   // a constant current: N, E (and D with fossen6)
};
// dofs: "" = the structure's default (decoupled: u v r... see .cc), else a
// comma list of u v w p q r or "all". Throws std::invalid_argument with what is
// allowed when the combination does not exist.
ProblemSpec MakeProblemSpec(Structure s, const std::string& dofs, const EstimateOptions& estimate);

}  // namespace fathom::sysid

#endif  // FATHOM_SYSID_STRUCTURE_H_
