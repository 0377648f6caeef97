// hydrodynamics: the manual is plugins/hydrodynamics/hydro_coefficients.h.
#include <fathom/marine/gazebo_block.h>
#include <fathom/plugin.hpp>

#include <Eigen/Eigenvalues>
#include <set>

#include "hydro_coefficients.h"

namespace {

using fathom::ParamError;
using fathom::hydro::Coefficients;

// Elements of gz-sim's block that are not coefficients and need no action here.
const std::set<std::string> kBlockOther = {"link_name", "water_density", "default_current", "namespace",
                                           "disable_added_mass", "disable_coriolis", "topic"};

class Hydrodynamics {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    std::vector<fathom::ParamSpec> p = {
        Param("added_mass", "bool", "true", "", "include the added mass M_A and its Coriolis term"),
        Param("coriolis", "bool", "true", "", "include the added-mass Coriolis term C_A(nu_r) nu_r"),
        Param("scale_damping", "double", "1", "", "factor on every damping coefficient"),
        Param("relative_added_mass", "bool", "true", "",
              "M_A acts on the relative acceleration (adds M_A nu_c_dot; Fossen 2011 10.3)"),
    };
    for (const std::string& n : fathom::hydro::AllCoefficientNames())
      p.push_back(Param(n, "double", "model", "SNAME", "replaces the model's coefficient (base_link FLU, Fossen sign)"));
    return p;
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    const fathom_vehicle_info* v = host.vehicle();
    if (!v) throw std::runtime_error("hydrodynamics is a vehicle plugin: put it inside a <vehicle>");
    const auto gz = fathom::marine::ParseGazeboPlugins(host.ModelBlocks());
    const fathom::marine::GazeboPlugin* block =
        fathom::marine::FindGazeboPlugin(gz, fathom::marine::HydrodynamicsBlockNames());
    std::map<std::string, double> named;
    bool use_added_mass = true, use_coriolis = true;
    if (!block) {
      host.Warn(std::string("the model ") + v->model_path +
                " has no gz::sim::systems::Hydrodynamics block: all coefficients are zero unless given here");
    } else {
      const std::vector<std::string> names = fathom::hydro::AllCoefficientNames();
      const std::set<std::string> known(names.begin(), names.end());
      for (const auto& e : block->elements) {
        const std::string where = std::string(v->model_path) + ": Hydrodynamics block: <" + e.name + ">";
        if (known.count(e.name)) {
          double x;
          if (!fathom::ParseNumber(e.text, &x))
            throw std::runtime_error(where + ": expected a number, got '" + e.text + "'");
          named[e.name] = x;
        } else if (e.name == "disable_added_mass") {
          use_added_mass = e.text.find("true") == std::string::npos && e.text.find('1') == std::string::npos;
        } else if (e.name == "disable_coriolis") {
          use_coriolis = e.text.find("true") == std::string::npos && e.text.find('1') == std::string::npos;
        } else if (!kBlockOther.count(e.name)) {
          host.Warn(where + " is not used by fathom" +
                    (e.name.size() == 3 || e.name.size() == 4 ? " (non-abs quadratic terms are not modelled)" : ""));
        }
      }
    }
    for (const auto& e : params.entries())
      if (e.key != "added_mass" && e.key != "coriolis" && e.key != "scale_damping" && e.key != "relative_added_mass")
        named[e.key] = params.Double(e.key, 0.0);
    use_added_mass = params.Bool("added_mass", use_added_mass);
    use_coriolis = params.Bool("coriolis", use_coriolis) && use_added_mass;
    const double scale = params.Double("scale_damping", 1.0);
    params.Check(scale >= 0.0, "scale_damping", "a factor >= 0");

    coeffs_ = fathom::hydro::FromNamed(named, scale);
    if (!use_added_mass) coeffs_.M_A.setZero();
    M_A_sym_ = 0.5 * (coeffs_.M_A + coeffs_.M_A.transpose());
    coriolis_ = use_coriolis;
    relative_ = params.Bool("relative_added_mass", true) && use_added_mass;
    // M_RB + M_A must stay positive definite; M_A itself usually is.
    const Eigen::Map<const Eigen::Matrix<double, 6, 6, Eigen::RowMajor>> M_RB(v->mrb);
    const fathom::math::Matrix6d M = M_RB + coeffs_.M_A;
    Eigen::SelfAdjointEigenSolver<fathom::math::Matrix6d> es(0.5 * (M + M.transpose()));
    if (es.eigenvalues().minCoeff() <= 0.0)
      throw std::runtime_error(std::string("M_RB + M_A of ") + v->model_path +
                               " is not positive definite: check the sign of the added-mass coefficients "
                               "(Fossen-negative, e.g. <xDotU>-27</xDotU>)");
    double* added = host.Signal(FATHOM_SIG_ADDED_MASS, 36);
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) added[6 * i + j] += coeffs_.M_A(i, j);
    state_ = host.Signal(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    current_ = host.Signal(FATHOM_SIG_CURRENT, 6);
    wrench_ = host.Signal(FATHOM_SIG_WRENCH, 6);
  }

  // The force is a function of the bus state alone: no running state.
  template <class S>
  void State(S&) {}

  void Step(const fathom::StepInfo&) { AddForce(); }
  // The same force at an RK4 stage's state.
  void Evaluate(const fathom::StageInfo&) const { AddForce(); }

 private:
  void AddForce() const {
    fathom::math::Vector6d nu, nu_c;
    for (int i = 0; i < 6; ++i) {
      nu[i] = state_[FATHOM_U + i];
      nu_c[i] = current_[i];
    }
    fathom::math::Vector6d f = fathom::hydro::HydrodynamicForce(coeffs_, nu - nu_c, coriolis_, &M_A_sym_);
    if (relative_) f += coeffs_.M_A * fathom::hydro::CurrentAcceleration(nu, nu_c);
    for (int i = 0; i < 6; ++i) wrench_[i] += f[i];
  }

  Coefficients coeffs_;
  fathom::math::Matrix6d M_A_sym_ = fathom::math::Matrix6d::Zero();  // (M_A + M_A')/2 for C_A(nu_r) nu_r
  bool coriolis_ = true;
  bool relative_ = true;
  const double* state_ = nullptr;
  const double* current_ = nullptr;
  double* wrench_ = nullptr;
};

}  // namespace

FATHOM_PLUGIN(Hydrodynamics, "hydrodynamics", FATHOM_KIND_ENVIRONMENT, "1.0.0",
              "Fossen added mass, added-mass Coriolis, linear and quadratic damping (gz-sim coefficient names)")
