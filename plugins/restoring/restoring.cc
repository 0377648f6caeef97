// restoring: the manual is plugins/restoring/restoring_model.h.
#include <fathom/marine/gazebo_block.h>
#include <fathom/math/fossen.h>
#include <fathom/plugin.hpp>

#include "restoring_model.h"

namespace {

using fathom::restoring::BodyShape;


Eigen::Vector3d FluToFrd(const Eigen::Vector3d& v) { return {v.x(), -v.y(), -v.z()}; }

// A mesh's triangles, three vertex indices each, as the host gives them
// (fathom_shape_info::indices); none if the mesh file has none.
std::vector<int> MeshTriangles(const fathom::ShapeInfo& s) { return std::vector<int>(s.indices.begin(), s.indices.end()); }

class Restoring {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    using fathom::Param;
    return {
        Param("volume", "double", "model", "m^3", "displaced volume when fully submerged"),
        Param("displaced_mass", "double", "model", "kg", "mass of water displaced when fully submerged"),
        Param("center_of_buoyancy", "vector", "model", "m", "base_link FLU, like the URDF", 3),
        Param("surface", "double", "0", "m", "NED z of the water surface (water is below, z > surface)"),
        Param("partial", "bool", "true", "", "buoyancy follows the submerged part of the collision shapes"),
    };
  }

  void Configure(const fathom::Params& params, fathom::Host& host) {
    const fathom_vehicle_info* v = host.vehicle();
    if (!v) throw std::runtime_error("restoring is a vehicle plugin: put it inside a <vehicle>");
    const double rho = host.world().water_density, g = host.world().gravity;
    double volume = v->mass / rho;
    Eigen::Vector3d cob_flu = FluToFrd(Eigen::Vector3d(v->cog));  // FRD<->FLU is its own inverse
    const auto gz = fathom::marine::ParseGazeboPlugins(host.ModelBlocks());
    if (const auto* block = fathom::marine::FindGazeboPlugin(gz, fathom::marine::RestoringBlockNames())) {
      for (const auto& e : block->elements) {
        const std::string where = std::string(v->model_path) + ": fathom::Restoring block: <" + e.name + ">";
        if (e.name == "volume" || e.name == "displaced_mass") {
          double x;
          if (!fathom::ParseNumber(e.text, &x) || x < 0)
            throw std::runtime_error(where + ": expected a number >= 0, got '" + e.text + "'");
          volume = e.name == "volume" ? x : x / rho;
        } else if (e.name == "center_of_buoyancy") {
          std::vector<double> c;
          if (!fathom::ParseNumbers(e.text, &c) || c.size() != 3)
            throw std::runtime_error(where + ": expected 3 numbers (base_link FLU, m), got '" + e.text + "'");
          cob_flu = Eigen::Vector3d(c[0], c[1], c[2]);
        } else {
          throw std::runtime_error(where + ": unknown element (expected volume, displaced_mass or center_of_buoyancy)");
        }
      }
    }
    if (params.Has("volume") && params.Has("displaced_mass"))
      throw fathom::ParamError("displaced_mass", params.Line("displaced_mass"), "give volume or displaced_mass, not both");
    if (params.Has("volume")) volume = params.Double("volume", volume);
    if (params.Has("displaced_mass")) volume = params.Double("displaced_mass", 0) / rho;
    params.Check(volume >= 0, params.Has("volume") ? "volume" : "displaced_mass", "a value >= 0");
    if (params.Has("center_of_buoyancy")) {
      const auto c = params.Vector("center_of_buoyancy", {}, 3);
      cob_flu = Eigen::Vector3d(c[0], c[1], c[2]);
    }
    model_.W = v->mass * g;
    model_.B = rho * g * volume;
    model_.r_g = Eigen::Vector3d(v->cog);
    model_.r_b = FluToFrd(cob_flu);
    model_.surface = params.Double("surface", 0.0);
    model_.partial = params.Bool("partial", true);
    for (const fathom::ShapeInfo& s : host.Collisions()) {
      const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(s.R);
      const Eigen::Vector3d t(s.xyz);
      namespace r = fathom::restoring;
      if (s.type == FATHOM_SHAPE_SPHERE) {
        model_.AddShape(r::SphereShape(t, s.size[0]));
      } else if (s.type == FATHOM_SHAPE_BOX) {
        model_.AddShape(r::BoxShape(Eigen::Vector3d(s.size), R, t));
      } else if (s.type == FATHOM_SHAPE_CYLINDER) {
        model_.AddShape(r::CylinderShape(s.size[0], s.size[1], R, t));
      } else {
        std::vector<Eigen::Vector3d> q;
        for (size_t i = 0; i + 2 < s.vertices.size(); i += 3)
          q.emplace_back(s.vertices[i], s.vertices[i + 1], s.vertices[i + 2]);
        const std::vector<int> triangles = MeshTriangles(s);
        BodyShape b;
        const r::MeshFit fit = r::MeshShape(q, triangles, R, t, &b);
        if (fit == r::MeshFit::kNone) {
          host.Warn("a mesh collision shape with " + std::to_string(q.size()) +
                    " vertices gives no closed volume (flat, or no convex hull could be built): it adds no "
                    "buoyancy at the surface");
          continue;
        }
        if (fit == r::MeshFit::kConvexHull)
          host.Warn(std::string("a mesh collision shape counts as the convex hull of its vertices for partial "
                                "submersion (exact for a convex mesh") +
                    (triangles.empty() ? ")" : "; its triangles do not close a surface)"));
        model_.AddShape(std::move(b));
      }
    }
    state_ = host.Signal(FATHOM_SIG_STATE, FATHOM_STATE_SIZE);
    wrench_ = host.Signal(FATHOM_SIG_WRENCH, 6);
    potential_ = host.Signal(FATHOM_SIG_POTENTIAL, 1);
    host.LogColumn("submerged", &fraction_);
  }

  // The wrench is a function of the bus state alone. fraction_ is listed for
  // its log column: with a rate= it holds between updates and is logged then.
  template <class S>
  void State(S& s) {
    s(fraction_);
  }

  void Step(const fathom::StepInfo&) {
    const Eigen::Vector3d p = Position();
    const Attitude a = AttitudeOf();
    const fathom::restoring::SubmergedState sub = AddForce(p, a);
    fraction_ = sub.fraction;
    *potential_ += fathom::restoring::PotentialRow(model_, sub, p, a.row2);  // the host zeroes it each step
  }
  // The same wrench at an RK4 stage's state.
  void Evaluate(const fathom::StageInfo&) const { AddForce(Position(), AttitudeOf()); }

 private:
  // R_NED_FRD = Rzyx(roll, pitch, yaw): its third row (depends on roll and
  // pitch only, the same expressions as Rzyx's), the full matrix only when
  // the submersion needs it.
  struct Attitude {
    double roll, pitch, yaw;
    Eigen::RowVector3d row2;
    Eigen::Matrix3d R() const { return fathom::math::Rzyx(roll, pitch, yaw); }
  };
  Eigen::Vector3d Position() const { return {state_[FATHOM_X], state_[FATHOM_Y], state_[FATHOM_Z]}; }
  Attitude AttitudeOf() const {
    Attitude a{state_[FATHOM_ROLL], state_[FATHOM_PITCH], state_[FATHOM_YAW], {}};
    const double cphi = std::cos(a.roll), sphi = std::sin(a.roll);
    const double cth = std::cos(a.pitch), sth = std::sin(a.pitch);
    a.row2 << -sth, cth * sphi, cth * cphi;
    return a;
  }
  fathom::restoring::SubmergedState AddForce(const Eigen::Vector3d& p, const Attitude& a) const {
    fathom::restoring::SubmergedState sub;
    fathom::restoring::Vector6d tau;
    // Wholly submerged, down = R' e_z is R's third row: exactly (R' e_z adds
    // the other rows times zero) unless an element is zero (then the sign of
    // that zero comes from the other rows).
    if (fathom::restoring::WhollySubmerged(model_, p) && a.row2[0] != 0.0 && a.row2[1] != 0.0 && a.row2[2] != 0.0) {
      sub.center_of_buoyancy = model_.r_b;
      tau = fathom::restoring::RestoringWrenchDown(model_, sub, a.row2.transpose());
    } else {
      const Eigen::Matrix3d R = a.R();
      sub = fathom::restoring::Submersion(model_, p, R);
      tau = fathom::restoring::RestoringWrench(model_, sub, R);
    }
    for (int i = 0; i < 6; ++i) wrench_[i] += tau[i];
    return sub;
  }

  fathom::restoring::RestoringModel model_;
  const double* state_ = nullptr;
  double* wrench_ = nullptr;
  double* potential_ = nullptr;
  double fraction_ = 1.0;
};

}  // namespace

FATHOM_PLUGIN(Restoring, "restoring", FATHOM_KIND_ENVIRONMENT, "1.0.0",
              "weight and buoyancy, with partial submersion of the collision shapes at the surface")
