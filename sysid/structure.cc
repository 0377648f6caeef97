#include "sysid/structure.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <fathom/marine/gazebo_block.h>
#include <fathom/marine/names.h>

#include "sim/error.h"
#include "sim/vehicle_model.h"

namespace fathom::sysid {

// State-layout entries u v w p q r roll pitch, named by <fathom/marine/names.h>.
const char* const kStateNames[8] = {marine::kStateNames[FATHOM_U],    marine::kStateNames[FATHOM_V],
                                    marine::kStateNames[FATHOM_W],    marine::kStateNames[FATHOM_P],
                                    marine::kStateNames[FATHOM_Q],    marine::kStateNames[FATHOM_R],
                                    marine::kStateNames[FATHOM_ROLL], marine::kStateNames[FATHOM_PITCH]};
const char* const kStateUnits[8] = {"m/s", "m/s", "m/s", "rad/s", "rad/s", "rad/s", "rad", "rad"};

const std::array<ParamInfo, kNumTheta>& Parameters() {
  static const std::array<ParamInfo, kNumTheta> kParams = {{
      {"Xudot", "xDotU", "kg"}, {"Yvdot", "yDotV", "kg"}, {"Zwdot", "zDotW", "kg"},
      {"Kpdot", "kDotP", "kg m^2"}, {"Mqdot", "mDotQ", "kg m^2"}, {"Nrdot", "nDotR", "kg m^2"},
      {"Xu", "xU", "kg/s"}, {"Yv", "yV", "kg/s"}, {"Zw", "zW", "kg/s"},
      {"Kp", "kP", "kg m^2/s"}, {"Mq", "mQ", "kg m^2/s"}, {"Nr", "nR", "kg m^2/s"},
      {"Xuu", "xUabsU", "kg/m"}, {"Yvv", "yVabsV", "kg/m"}, {"Zww", "zWabsW", "kg/m"},
      {"Kpp", "kPabsP", "kg m^2"}, {"Mqq", "mQabsQ", "kg m^2"}, {"Nrr", "nRabsR", "kg m^2"},
      {"thrust_gain", "", "-"}, {"B", "", "N"},
      {"x_b", "", "m"}, {"y_b", "", "m"}, {"z_b", "", "m"},
      {"current_N", "", "m/s"}, {"current_E", "", "m/s"}, {"current_D", "", "m/s"},
  }};
  return kParams;
}

Structure ParseStructure(const std::string& s) {
  if (s == "decoupled") return Structure::kDecoupled;
  if (s == "coupled3") return Structure::kCoupled3;
  if (s == "fossen6") return Structure::kFossen6;
  throw std::invalid_argument("--structure: expected decoupled, coupled3 or fossen6, got '" + s + "'");
}

const char* StructureName(Structure s) {
  switch (s) {
    case Structure::kDecoupled: return "decoupled";
    case Structure::kCoupled3: return "coupled3";
    case Structure::kFossen6: return "fossen6";
  }
  return "?";
}

namespace {

// FLU (URDF) -> FRD (fathom): y and z flip.
Eigen::Vector3d FluToFrd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

// The whole text (surrounding blanks allowed) must be one number.
bool ParseDouble(const char* text, double* out) {
  if (!text) return false;
  std::istringstream in(text);
  in >> *out;
  if (in.fail()) return false;
  in >> std::ws;
  return in.eof();
}

}  // namespace

ModelPrior LoadModelPrior(const std::string& urdf, double gravity, double water_density) {
  const VehicleModel vm = LoadVehicleModel(urdf);
  ModelPrior prior;
  prior.urdf = urdf;
  const Eigen::Matrix3d flip = Eigen::Vector3d(1, -1, -1).asDiagonal();
  prior.rb.r_g = FluToFrd(vm.com);
  prior.rb.M_RB = math::RigidBodyMass(vm.mass, prior.rb.r_g, flip * vm.inertia_com * flip);
  prior.rb.M_RB_sym = 0.5 * (prior.rb.M_RB + prior.rb.M_RB.transpose());
  prior.rb.diagonal = (prior.rb.M_RB - math::Matrix6d(prior.rb.M_RB.diagonal().asDiagonal())).cwiseAbs().maxCoeff() == 0.0;
  prior.rb.W = vm.mass * gravity;
  prior.theta.fill(0.0);
  prior.theta[kThrustGain] = 1.0;
  prior.theta[kBuoyancy] = prior.rb.W;
  for (int i = 0; i < 3; ++i) prior.theta[kCobX + i] = prior.rb.r_g[i];

  // The same blocks the hydrodynamics and restoring plugins read, through
  // their parser; only the values identify needs (the plugins validate the rest).
  namespace gzb = fathom::marine;
  const std::vector<gzb::GazeboPlugin> blocks = gzb::ParseGazeboPlugins(vm.gazebo_blocks);
  auto number = [&](const gzb::BlockElement& e, const std::string& block) {
    double v = 0.0;
    if (!ParseDouble(e.text.c_str(), &v))
      throw InputError(urdf, 0, block + " block: <" + e.name + "> is not a number");
    return v;
  };
  if (const gzb::GazeboPlugin* p = gzb::FindGazeboPlugin(blocks, gzb::HydrodynamicsBlockNames())) {
    prior.has_hydro_block = true;
    for (int i = 0; i < 18; ++i)  // diagonal terms: FLU and FRD values agree
      if (const gzb::BlockElement* e = p->Find(Parameters()[i].gz)) prior.theta[i] = number(*e, "hydrodynamics");
  }
  if (const gzb::GazeboPlugin* p = gzb::FindGazeboPlugin(blocks, gzb::RestoringBlockNames())) {
    prior.has_restoring_block = true;
    if (const gzb::BlockElement* e = p->Find("volume"))
      prior.theta[kBuoyancy] = water_density * gravity * number(*e, "fathom::Restoring");
    if (const gzb::BlockElement* e = p->Find("displaced_mass"))
      prior.theta[kBuoyancy] = gravity * number(*e, "fathom::Restoring");
    if (const gzb::BlockElement* e = p->Find("center_of_buoyancy")) {
      std::istringstream in(e->text);
      Eigen::Vector3d c;
      if (!(in >> c.x() >> c.y() >> c.z()))
        throw InputError(urdf, 0, "fathom::Restoring block: <center_of_buoyancy> needs three numbers");
      const Eigen::Vector3d rb = FluToFrd(c);
      for (int i = 0; i < 3; ++i) prior.theta[kCobX + i] = rb[i];
    }
  }
  return prior;
}

ProblemSpec MakeProblemSpec(Structure s, const std::string& dofs, const EstimateOptions& estimate) {
  ProblemSpec spec;
  spec.structure = s;
  std::array<bool, 6> d{};
  if (dofs.empty() || dofs == "all") {
    if (s == Structure::kCoupled3 || (s == Structure::kDecoupled && dofs.empty()))
      d = {true, true, false, false, false, true};
    else
      d.fill(true);
  } else {
    std::stringstream in(dofs);
    std::string tok;
    while (std::getline(in, tok, ',')) {
      int k = -1;
      for (int i = 0; i < 6; ++i)
        if (tok == kStateNames[i]) k = i;
      if (k < 0) throw std::invalid_argument("--dofs: '" + tok + "' is not one of u v w p q r (or 'all')");
      d[k] = true;
    }
  }
  if (s == Structure::kCoupled3 && d != std::array<bool, 6>{true, true, false, false, false, true})
    throw std::invalid_argument("--dofs: the coupled3 structure (thesis eq. 3.16) is u,v,r");
  if (s == Structure::kFossen6 && d != std::array<bool, 6>{true, true, true, true, true, true})
    throw std::invalid_argument("--dofs: the fossen6 structure fits all six DOFs (--dofs all)");
  if (s != Structure::kFossen6 && (estimate.buoyancy || estimate.cob))
    throw std::invalid_argument("--estimate buoyancy/cob: only with --structure fossen6 (the restoring terms)");
  // The equations of decoupled and coupled3 are homogeneous in (M_RB + M_A,
  // D, k): scaling all by c changes no motion, so k is not identifiable
  // there. Only the restoring terms of fossen6 (with W fixed) set the scale,
  // and not when B and r_b are free as well.
  if (estimate.thrust_gain && s != Structure::kFossen6)
    throw std::invalid_argument(
        "--estimate thrust_gain: not identifiable with the " + std::string(StructureName(s)) +
        " structure (its equations are homogeneous in the inertia, the damping and the gain); it needs "
        "--structure fossen6, whose restoring forces fix the scale");
  if (estimate.thrust_gain && estimate.buoyancy && estimate.cob)
    throw std::invalid_argument(
        "--estimate thrust_gain,buoyancy,cob: not identifiable together (with B and r_b free nothing fixes the "
        "force scale); estimate the gain with at most one of buoyancy and cob");
  spec.dofs = d;
  spec.integrate_attitude = s == Structure::kFossen6 || (s == Structure::kDecoupled && (d[3] || d[4]));
  spec.free.fill(false);
  for (int i = 0; i < 6; ++i)
    if (d[i])
      for (int kind = 0; kind < 3; ++kind) spec.free[HydroIndex(kind, i)] = true;
  spec.free[kThrustGain] = estimate.thrust_gain;
  spec.free[kBuoyancy] = estimate.buoyancy;
  for (int i = 0; i < 3; ++i) spec.free[kCobX + i] = estimate.cob;
  // Horizontal current for every structure; the vertical one only where heave
  // is modelled with the attitude (fossen6: w and the restoring terms).
  spec.free[kCurrentN] = spec.free[kCurrentN + 1] = estimate.current;
  spec.free[kCurrentN + 2] = estimate.current && s == Structure::kFossen6;
  return spec;
}

}  // namespace fathom::sysid
