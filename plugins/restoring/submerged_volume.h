// Submerged volume and centre of buoyancy of collision shapes cut by the water
// surface (the plane z = z_s in NED; water is z > z_s). Pure Eigen.
//
// Boxes are exact. Cylinders are prisms of kPrismSides sides whose radius is
// chosen so the cross-section area equals the circle's (full volume exact,
// partial volume within a fraction of a percent). Spheres are exact caps.
// Volume and centroid of a clipped convex polyhedron come from the divergence
// theorem with the reference point on the cutting plane, so the cap face adds
// nothing and need not be built: each clipped face polygon, fan-triangulated,
// gives tetrahedra (O, a, b, c) of signed volume a'(b x c)/6 relative to O.
#ifndef FATHOM_PLUGINS_RESTORING_SUBMERGED_VOLUME_H_
#define FATHOM_PLUGINS_RESTORING_SUBMERGED_VOLUME_H_

#include <Eigen/Dense>
#include <cmath>
#include <vector>

namespace fathom::restoring {

constexpr int kPrismSides = 32;

// A convex polyhedron: vertices and faces (vertex indices, counter-clockwise
// seen from outside).
struct Polyhedron {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::vector<int>> faces;
};

struct VolumeCentroid {
  double volume = 0.0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
};

inline Polyhedron MakeBox(const Eigen::Vector3d& size) {
  Polyhedron p;
  const Eigen::Vector3d h = 0.5 * size;
  for (int i = 0; i < 8; ++i)
    p.vertices.emplace_back((i & 1) ? h.x() : -h.x(), (i & 2) ? h.y() : -h.y(), (i & 4) ? h.z() : -h.z());
  p.faces = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  return p;
}

// Axis along the shape's z, centred at its origin.
inline Polyhedron MakePrism(double radius, double length, int sides = kPrismSides) {
  Polyhedron p;
  const double n = sides;
  // Same cross-section area as the circle: (n/2) R^2 sin(2 pi / n) = pi r^2.
  const double R = radius * std::sqrt(M_PI / (0.5 * n * std::sin(2.0 * M_PI / n)));
  for (int z = 0; z < 2; ++z)
    for (int i = 0; i < sides; ++i) {
      const double a = 2.0 * M_PI * i / n;
      p.vertices.emplace_back(R * std::cos(a), R * std::sin(a), z ? 0.5 * length : -0.5 * length);
    }
  std::vector<int> bottom, top;
  for (int i = 0; i < sides; ++i) {
    bottom.push_back(sides - 1 - i);
    top.push_back(sides + i);
    const int j = (i + 1) % sides;
    p.faces.push_back({i, j, sides + j, sides + i});
  }
  p.faces.push_back(bottom);
  p.faces.push_back(top);
  return p;
}

inline Polyhedron Transformed(const Polyhedron& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Polyhedron q = p;
  for (Eigen::Vector3d& v : q.vertices) v = R * v + t;
  return q;
}

// The part of `p` (already in NED) with z >= z_s.
inline VolumeCentroid SubmergedPart(const Polyhedron& p, double z_s) {
  VolumeCentroid out;
  // Reference point on the plane, near the body, for good conditioning.
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : p.vertices) o += v;
  o /= static_cast<double>(p.vertices.size());
  o.z() = z_s;
  double vol = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  std::vector<Eigen::Vector3d> poly;
  for (const std::vector<int>& f : p.faces) {
    // Sutherland-Hodgman against z >= z_s (keeps orientation).
    poly.clear();
    const size_t n = f.size();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = p.vertices[f[i]];
      const Eigen::Vector3d& b = p.vertices[f[(i + 1) % n]];
      const bool ain = a.z() >= z_s, bin = b.z() >= z_s;
      if (ain) poly.push_back(a);
      if (ain != bin) {
        const double s = (z_s - a.z()) / (b.z() - a.z());
        Eigen::Vector3d c = a + s * (b - a);
        c.z() = z_s;
        poly.push_back(c);
      }
    }
    for (size_t i = 1; i + 1 < poly.size(); ++i) {
      const Eigen::Vector3d a = poly[0] - o, b = poly[i] - o, c = poly[i + 1] - o;
      const double v = a.dot(b.cross(c)) / 6.0;
      vol += v;
      moment += v * (a + b + c) / 4.0;
    }
  }
  if (vol > 0.0) {
    out.volume = vol;
    out.centroid = o + moment / vol;
  }
  return out;
}

// The part of a sphere (centre c, NED) with z >= z_s: a spherical cap.
inline VolumeCentroid SubmergedSphere(const Eigen::Vector3d& c, double r, double z_s) {
  VolumeCentroid out;
  const double h = std::min(2.0 * r, std::max(0.0, c.z() + r - z_s));  // cap height below the surface
  if (h <= 0.0) return out;
  out.volume = M_PI * h * h * (3.0 * r - h) / 3.0;
  const double d = 3.0 * (2.0 * r - h) * (2.0 * r - h) / (4.0 * (3.0 * r - h));  // centre to cap centroid
  out.centroid = c + Eigen::Vector3d(0, 0, d);
  return out;
}

}  // namespace fathom::restoring

#endif  // FATHOM_PLUGINS_RESTORING_SUBMERGED_VOLUME_H_
