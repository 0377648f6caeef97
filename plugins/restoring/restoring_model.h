// restoring — weight and buoyancy, with partial submersion at the surface.
//
// Force on the body (body FRD at the origin), for any attitude R = R_NED_FRD:
//   f_W = R' [0 0 W],  f_B = -R' [0 0 B],   W = m g,  B = rho g V phi
//   tau = [ f_W + f_B ;  r_g x f_W + r_b' x f_B ]
// which is -g(eta) of Fossen (2011) eq. 4.6 when fully submerged (phi = 1).
// Partial submersion: phi = V_sub / V_geo is the submerged fraction of the
// collision shapes below the surface z = z_s (NED, water below), and the
// centre of buoyancy moves with the submerged part's centroid:
//   r_b' = r_b + (c_sub - c_geo)    (c_geo: centroid of all shapes, body FRD)
// so a surface vehicle floats at its waterline and rolls back upright.
// Shapes must not overlap (their volumes add).
// Every shape is exact (volume and centroid to round-off, at any attitude and
// draft), computed relative to the body, never against a distant plane:
//   box       the clipped polyhedron (submerged_volume.h)
//   sphere    the spherical cap
//   cylinder  the true cylinder, end caps included (cylinder_volume.h)
//   mesh      a closed triangle mesh (the host passes the file's triangles,
//             ShapeInfo::indices) as it is, concave or not; otherwise the
//             convex hull of its vertices (mesh_volume.h): exact for a convex
//             mesh, the hull of a concave one (as Bullet's collision shape is).
// A shape wholly below the surface contributes its full volume and centroid,
// computed once: fully submerged, phi = 1 and r_b' = r_b exactly, wherever the
// vehicle is. Only the surface's height relative to the vehicle, z_s - z,
// enters the geometry.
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
#include <algorithm>
#include <cmath>
#include <vector>

#include "cylinder_volume.h"
#include "mesh_volume.h"
#include "submerged_volume.h"

namespace fathom::restoring {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct BodyShape {
  enum class Type { kPolyhedron, kSphere, kCylinder } type = Type::kPolyhedron;
  Polyhedron poly;                                  // box, mesh: body FRD
  Eigen::Vector3d center = Eigen::Vector3d::Zero(); // sphere, cylinder: body FRD
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();  // cylinder: unit, body FRD
  double radius = 0.0;                              // sphere, cylinder
  double length = 0.0;                              // cylinder
};

inline BodyShape BoxShape(const Eigen::Vector3d& size, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  BodyShape b;
  b.poly = Transformed(MakeBox(size), R, t);
  return b;
}

// Axis along the shape frame's z (R's third column), centred at t.
inline BodyShape CylinderShape(double radius, double length, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  BodyShape b;
  b.type = BodyShape::Type::kCylinder;
  b.center = t;
  b.axis = R.col(2).normalized();
  b.radius = radius;
  b.length = length;
  return b;
}

inline BodyShape SphereShape(const Eigen::Vector3d& center, double radius) {
  BodyShape b;
  b.type = BodyShape::Type::kSphere;
  b.center = center;
  b.radius = radius;
  return b;
}

// A mesh (vertices in its shape frame, posed by R, t): the mesh itself when
// `triangles` (three vertex indices each) make a closed surface, else the
// convex hull of its vertices. kNone: no volume (flat, or < 4 vertices).
enum class MeshFit { kClosedMesh, kConvexHull, kNone };
inline MeshFit MeshShape(const std::vector<Eigen::Vector3d>& vertices, const std::vector<int>& triangles,
                         const Eigen::Matrix3d& R, const Eigen::Vector3d& t, BodyShape* out) {
  std::vector<Eigen::Vector3d> body;
  for (const Eigen::Vector3d& v : vertices) body.push_back(R * v + t);
  BodyShape b;
  MeshFit fit = MeshFit::kNone;
  if (!triangles.empty() && ClosedTriangleMesh(body, triangles, &b.poly))
    fit = MeshFit::kClosedMesh;
  else if (ConvexHull(body, &b.poly))
    fit = MeshFit::kConvexHull;
  if (fit != MeshFit::kNone) *out = std::move(b);
  return fit;
}

// The whole shape, body FRD.
inline VolumeCentroid FullShapeVolume(const BodyShape& b) {
  VolumeCentroid vc;
  switch (b.type) {
    case BodyShape::Type::kPolyhedron: return FullVolume(b.poly);
    case BodyShape::Type::kSphere: vc.volume = 4.0 / 3.0 * M_PI * b.radius * b.radius * b.radius; break;
    case BodyShape::Type::kCylinder: vc.volume = M_PI * b.radius * b.radius * b.length; break;
  }
  vc.centroid = b.center;
  return vc;
}

// The part of shape b in the water when the body has attitude R and the
// surface is at height zeta = z_s - p_z relative to the body origin (NED
// axes): everything is relative to the body, the vehicle's position enters
// only through zeta. `full` is FullShapeVolume(b), returned as it is when the
// whole shape is below the surface. Centroid in body FRD.
inline VolumeCentroid SubmergedShape(const BodyShape& b, const VolumeCentroid& full, const Eigen::Matrix3d& R,
                                     double zeta) {
  VolumeCentroid vc;
  switch (b.type) {
    case BodyShape::Type::kSphere: {
      const Eigen::Vector3d c = R * b.center;
      if (c.z() - b.radius >= zeta) return full;
      if (c.z() + b.radius <= zeta) return {};
      vc = SubmergedSphere(c, b.radius, zeta);
      break;
    }
    case BodyShape::Type::kCylinder: {
      const Eigen::Vector3d c = R * b.center, a = R * b.axis;
      const double reach = 0.5 * b.length * std::abs(a.z()) + b.radius * std::hypot(a.x(), a.y());
      if (c.z() - reach >= zeta) return full;
      if (c.z() + reach <= zeta) return {};
      vc = SubmergedCylinder(c, a, b.radius, b.length, zeta);
      break;
    }
    case BodyShape::Type::kPolyhedron: {
      const Eigen::RowVector3d down = R.row(2);
      double lo = INFINITY, hi = -INFINITY;
      for (const Eigen::Vector3d& v : b.poly.vertices) {
        const double z = down * v;
        lo = std::min(lo, z);
        hi = std::max(hi, z);
      }
      if (lo >= zeta) return full;
      if (hi <= zeta) return {};
      std::vector<Eigen::Vector3d> moved;
      moved.reserve(b.poly.vertices.size());
      for (const Eigen::Vector3d& v : b.poly.vertices) moved.push_back(R * v);
      vc = SubmergedPart(moved, b.poly.faces, zeta);
      break;
    }
  }
  vc.centroid = R.transpose() * vc.centroid;
  return vc;
}

struct RestoringModel {
  double W = 0.0;                                   // N
  double B = 0.0;                                   // N, fully submerged
  Eigen::Vector3d r_g = Eigen::Vector3d::Zero();    // body FRD
  Eigen::Vector3d r_b = Eigen::Vector3d::Zero();    // body FRD
  bool partial = true;
  double surface = 0.0;                             // NED z
  std::vector<BodyShape> shapes;
  std::vector<VolumeCentroid> full;                 // each shape whole, body FRD
  double geo_volume = 0.0;                          // all shapes, m^3
  Eigen::Vector3d geo_centroid = Eigen::Vector3d::Zero();  // body FRD
  double reach = 0.0;  // m: every point of every shape is within this distance of the origin

  void AddShape(BodyShape s) {
    full.push_back(FullShapeVolume(s));
    if (s.type == BodyShape::Type::kPolyhedron)
      for (const Eigen::Vector3d& v : s.poly.vertices) reach = std::max(reach, v.norm());
    else if (s.type == BodyShape::Type::kSphere)
      reach = std::max(reach, s.center.norm() + s.radius);
    else
      reach = std::max(reach, s.center.norm() + std::hypot(s.radius, 0.5 * s.length));
    shapes.push_back(std::move(s));
    // Summed as Submersion sums them: wholly submerged, v == geo_volume exactly.
    double v = 0.0;
    Eigen::Vector3d m = Eigen::Vector3d::Zero();
    for (const VolumeCentroid& vc : full) {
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

// Whether Submersion is (1, r_b) at position p whatever the attitude: no
// partial submersion, or deeper than the shapes' reach (wholly submerged at
// any attitude, exactly what the shape-by-shape sum would find).
inline bool WhollySubmerged(const RestoringModel& m, const Eigen::Vector3d& p) {
  if (!m.partial || m.shapes.empty() || m.geo_volume <= 0.0) return true;
  return m.surface - p.z() < -m.reach * (1 + 1e-12);
}

// Submerged fraction and centre of buoyancy at pose (p_NED, R_NED_FRD).
inline SubmergedState Submersion(const RestoringModel& m, const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  SubmergedState s;
  s.center_of_buoyancy = m.r_b;
  if (WhollySubmerged(m, p)) return s;
  const double zeta = m.surface - p.z();
  double v = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < m.shapes.size(); ++i) {
    const VolumeCentroid vc = SubmergedShape(m.shapes[i], m.full[i], R, zeta);
    v += vc.volume;
    moment += vc.volume * vc.centroid;
  }
  if (v >= m.geo_volume) return s;  // wholly submerged: exactly (1, r_b)
  s.fraction = v / m.geo_volume;
  if (v > 0.0) s.center_of_buoyancy = m.r_b + (moment / v - m.geo_centroid);
  return s;
}

// The restoring wrench on the body (body FRD at the origin), given the
// submersion and `down`, the NED vertical in body axes (R' e_z).
inline Vector6d RestoringWrenchDown(const RestoringModel& m, const SubmergedState& s, const Eigen::Vector3d& down) {
  const Eigen::Vector3d f_w = m.W * down;
  const Eigen::Vector3d f_b = -m.B * s.fraction * down;
  Vector6d tau;
  tau << f_w + f_b, m.r_g.cross(f_w) + s.center_of_buoyancy.cross(f_b);
  return tau;
}
// The same at attitude R.
inline Vector6d RestoringWrench(const RestoringModel& m, const SubmergedState& s, const Eigen::Matrix3d& R) {
  return RestoringWrenchDown(m, s, R.transpose() * Eigen::Vector3d::UnitZ());
}

// The potential energy (J) that weight and buoyancy derive from, at pose
// (p_NED, R_NED_FRD) with submersion s: U = -W z_G + B phi (z_B - z_s), z_G and
// z_B the NED depths of the centre of gravity and of buoyancy r_b'. Its
// gradient is -tau of RestoringWrench exactly when fully submerged and, at the
// surface, when r_b is the centroid of the shapes (then r_b' is the submerged
// part's centroid and B phi (z_B - z_s) = rho g times the integral of
// (z - z_s) over the submerged volume); the energy ledger (sim/energy_ledger.h)
// counts its change in place of this plugin's work.
// `row2` is R's third row (the body axes' NED depth components).
inline double PotentialRow(const RestoringModel& m, const SubmergedState& s, const Eigen::Vector3d& p,
                           const Eigen::RowVector3d& row2) {
  const double z_g = p.z() + row2.dot(m.r_g);
  const double z_b = p.z() + row2.dot(s.center_of_buoyancy);
  return -m.W * z_g + m.B * s.fraction * (z_b - m.surface);
}
inline double Potential(const RestoringModel& m, const SubmergedState& s, const Eigen::Vector3d& p,
                        const Eigen::Matrix3d& R) {
  return PotentialRow(m, s, p, R.row(2));
}

}  // namespace fathom::restoring

#endif  // FATHOM_PLUGINS_RESTORING_RESTORING_MODEL_H_
