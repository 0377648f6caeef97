// restoring — weight and buoyancy, with partial submersion at the surface.
//
// Force on the body (body FRD at the origin), for any attitude R = R_NED_FRD:
//   f_W = R' [0 0 W],  f_B = -R' [0 0 B],   W = m g,  B = rho g V phi
//   tau = [ f_W + f_B ;  r_g x f_W + r_b' x f_B ]
// which is -g(eta) of Fossen (2011) eq. 4.6 when fully submerged (phi = 1).
// Partial submersion: phi = V_sub / V_geo is the submerged fraction of the
// collision shapes (boxes exact, cylinders as 32-sided prisms, spheres exact;
// meshes by their bounding box) below the surface z = z_s (NED, water below),
// and the centre of buoyancy moves with the submerged part's centroid:
//   r_b' = r_b + (c_sub - c_geo)    (c_geo: centroid of all shapes, body FRD)
// so a surface vehicle floats at its waterline and rolls back upright.
// Shapes must not overlap (their volumes add).
//
// Parameters come from the URDF block
//   <gazebo><plugin filename="fathom-restoring" name="fathom::Restoring">
//     <volume>0.0115</volume>                 m^3 displaced when fully submerged
//     <!-- or <displaced_mass>11.5</displaced_mass>, kg of water (volume = it / rho) -->
//     <center_of_buoyancy>0 0 0.02</center_of_buoyancy>   base_link FLU, m
//   </plugin></gazebo>
// default: neutrally buoyant (V = m / rho) with the centre of buoyancy at the
// CoG. World-file parameters override (FLU like the URDF, or say so):
//   <plugin file="restoring" volume="0.0116" surface="0" partial="true"/>
//   volume              double  model  m^3
//   displaced_mass      double  model  kg
//   center_of_buoyancy  vector3 model  m, base_link FLU
//   surface             double  0      m, NED z of the water surface
//   partial             bool    true   follow the submerged part of the shapes
// Gravity g and density rho come from the world (<physics gravity>, <water density>).
#ifndef FATHOM_PLUGINS_RESTORING_RESTORING_MODEL_H_
#define FATHOM_PLUGINS_RESTORING_RESTORING_MODEL_H_

#include <Eigen/Dense>
#include <vector>

#include "submerged_volume.h"

namespace fathom::restoring {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct BodyShape {
  enum class Type { kPolyhedron, kSphere } type = Type::kPolyhedron;
  Polyhedron poly;                                  // body FRD
  Eigen::Vector3d center = Eigen::Vector3d::Zero(); // sphere, body FRD
  double radius = 0.0;
};

struct RestoringModel {
  double W = 0.0;                                   // N
  double B = 0.0;                                   // N, fully submerged
  Eigen::Vector3d r_g = Eigen::Vector3d::Zero();    // body FRD
  Eigen::Vector3d r_b = Eigen::Vector3d::Zero();    // body FRD
  bool partial = true;
  double surface = 0.0;                             // NED z
  std::vector<BodyShape> shapes;
  double geo_volume = 0.0;                          // all shapes, m^3
  Eigen::Vector3d geo_centroid = Eigen::Vector3d::Zero();  // body FRD

  void AddShape(BodyShape s) {
    shapes.push_back(std::move(s));
    // Full volume and centroid, from the same routines as the partial case.
    double v = 0.0;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const BodyShape& b : shapes) {
      const VolumeCentroid vc = b.type == BodyShape::Type::kSphere ? SubmergedSphere(b.center, b.radius, -1e9)
                                                                   : SubmergedPart(b.poly, -1e9);
      v += vc.volume;
      m += vc.volume * vc.centroid;
    }
    geo_volume = v;
    geo_centroid = v > 0 ? Eigen::Vector3d(m / v) : Eigen::Vector3d::Zero();
  }
};

struct SubmergedState {
  double fraction = 1.0;
  Eigen::Vector3d center_of_buoyancy = Eigen::Vector3d::Zero();  // body FRD
};

// Submerged fraction and centre of buoyancy at pose (p_NED, R_NED_FRD).
inline SubmergedState Submersion(const RestoringModel& m, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  SubmergedState s;
  s.center_of_buoyancy = m.r_b;
  if (!m.partial || m.shapes.empty() || m.geo_volume <= 0.0) return s;
  double v = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const BodyShape& b : m.shapes) {
    const VolumeCentroid vc = b.type == BodyShape::Type::kSphere
                                  ? SubmergedSphere(R * b.center + p, b.radius, m.surface)
                                  : SubmergedPart(Transformed(b.poly, R, p), m.surface);
    v += vc.volume;
    moment += vc.volume * vc.centroid;
  }
  s.fraction = std::min(1.0, v / m.geo_volume);
  if (v > 0.0) {
    const Eigen::Vector3d c_sub_body = R.transpose() * (moment / v - p);
    s.center_of_buoyancy = m.r_b + (c_sub_body - m.geo_centroid);
  }
  if (s.fraction > 1.0 - 1e-12) s.center_of_buoyancy = m.r_b;  // exact when fully submerged
  return s;
}

// The restoring wrench on the body (body FRD at the origin), given the
// submersion at attitude R.
inline Vector6d RestoringWrench(const RestoringModel& m, const SubmergedState& s, const Eigen::Matrix3d& R) {
  const Eigen::Vector3d down = R.transpose() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d f_w = m.W * down;
  const Eigen::Vector3d f_b = -m.B * s.fraction * down;
  Vector6d tau;
  tau << f_w + f_b, m.r_g.cross(f_w) + s.center_of_buoyancy.cross(f_b);
  return tau;
}

}  // namespace fathom::restoring

#endif  // FATHOM_PLUGINS_RESTORING_RESTORING_MODEL_H_
