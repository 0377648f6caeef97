// Submerged volume and centre of buoyancy of collision shapes cut by the water
// surface (the plane z = z_s in a frame whose z points down; water is z > z_s).
// Pure Eigen.
//
// Polyhedra (boxes, and meshes: their convex hull, or a closed triangle mesh)
// are exact: volume and first moment by the divergence theorem, summing the
// signed tetrahedra (O, a, b, c) = a'(b x c)/6 of each fan-triangulated face
// relative to a reference point O near the body:
//   - wholly below the plane: the whole polyhedron, O = mean of its vertices;
//   - cut by the plane: each face clipped to z >= z_s (Sutherland-Hodgman),
//     O on the plane at the mean of the cut points, so the cap face (which lies
//     in the plane) adds nothing and need not be built. This holds for any
//     closed surface, convex or not.
// Spheres are exact caps. Cylinders: cylinder_volume.h.
#ifndef FATHOM_PLUGINS_RESTORING_SUBMERGED_VOLUME_H_
#define FATHOM_PLUGINS_RESTORING_SUBMERGED_VOLUME_H_

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <vector>

namespace fathom::restoring {

// A closed polyhedron: vertices and planar faces (vertex indices,
// counter-clockwise seen from outside). Convex, or a closed triangle mesh.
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

inline Polyhedron Transformed(const Polyhedron& p, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Polyhedron q = p;
  for (Eigen::Vector3d& v : q.vertices) v = R * v + t;
  return q;
}

// Volume and centroid of the closed surface made of `polygons` (each planar,
// counter-clockwise seen from outside, given as [begin, end) ranges of `pts`),
// by the divergence theorem relative to `o`.
inline VolumeCentroid SurfaceVolume(const std::vector<Eigen::Vector3d>& pts, const std::vector<size_t>& starts,
                                    const Eigen::Vector3d& o) {
  double vol = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (size_t f = 0; f + 1 < starts.size(); ++f) {
    const size_t b = starts[f], e = starts[f + 1];
    if (e - b < 3) continue;
    const Eigen::Vector3d p0 = pts[b] - o;
    for (size_t i = b + 1; i + 1 < e; ++i) {
      const Eigen::Vector3d p1 = pts[i] - o, p2 = pts[i + 1] - o;
      const double v = p0.dot(p1.cross(p2)) / 6.0;
      vol += v;
      moment += v * (p0 + p1 + p2) / 4.0;
    }
  }
  VolumeCentroid out;
  if (vol > 0.0) {
    out.volume = vol;
    out.centroid = o + moment / vol;
  }
  return out;
}

// The whole polyhedron, relative to the mean of its vertices.
inline VolumeCentroid FullVolume(const Polyhedron& p) {
  std::vector<Eigen::Vector3d> pts;
  std::vector<size_t> starts{0};
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : p.vertices) o += v;
  if (!p.vertices.empty()) o /= static_cast<double>(p.vertices.size());
  for (const std::vector<int>& f : p.faces) {
    for (int i : f) pts.push_back(p.vertices[i]);
    starts.push_back(pts.size());
  }
  return SurfaceVolume(pts, starts, o);
}

// The part of `p` (in a frame with z down) with z >= z_s. Wholly below: the
// full volume; wholly above: zero; cut: the clipped faces relative to the mean
// of the cut points, which lies on the plane (so the cap adds nothing) and
// within the body.
// `vertices` are the polyhedron's, moved (faces index them).
inline VolumeCentroid SubmergedPart(const std::vector<Eigen::Vector3d>& vertices,
                                    const std::vector<std::vector<int>>& faces, double z_s) {
  double lo = INFINITY, hi = -INFINITY;
  for (const Eigen::Vector3d& v : vertices) {
    lo = std::min(lo, v.z());
    hi = std::max(hi, v.z());
  }
  if (vertices.empty() || hi <= z_s) return {};
  if (lo >= z_s) {
    Polyhedron whole{vertices, faces};
    return FullVolume(whole);
  }
  std::vector<Eigen::Vector3d> pts;
  std::vector<size_t> starts{0};
  Eigen::Vector3d o = Eigen::Vector3d::Zero();
  int cuts = 0;
  for (const std::vector<int>& f : faces) {
    // Sutherland-Hodgman against z >= z_s (keeps orientation).
    const size_t n = f.size();
    for (size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& a = vertices[f[i]];
      const Eigen::Vector3d& b = vertices[f[(i + 1) % n]];
      const bool ain = a.z() >= z_s, bin = b.z() >= z_s;
      if (ain) pts.push_back(a);
      if (ain != bin) {
        const double s = (z_s - a.z()) / (b.z() - a.z());
        Eigen::Vector3d c = a + s * (b - a);
        c.z() = z_s;
        pts.push_back(c);
        o += c;
        ++cuts;
      }
    }
    starts.push_back(pts.size());
  }
  if (cuts == 0) return {};  // only touching the plane
  o /= cuts;
  o.z() = z_s;
  return SurfaceVolume(pts, starts, o);
}

inline VolumeCentroid SubmergedPart(const Polyhedron& p, double z_s) { return SubmergedPart(p.vertices, p.faces, z_s); }

// The part of a sphere (centre c, z down) with z >= z_s: a spherical cap.
inline VolumeCentroid SubmergedSphere(const Eigen::Vector3d& c, double r, double z_s) {
  VolumeCentroid out;
  const double h = std::min(2.0 * r, std::max(0.0, (c.z() - z_s) + r));  // cap height below the surface
  if (h <= 0.0) return out;
  out.volume = M_PI * h * h * (3.0 * r - h) / 3.0;
  const double d = 3.0 * (2.0 * r - h) * (2.0 * r - h) / (4.0 * (3.0 * r - h));  // centre to cap centroid
  out.centroid = c + Eigen::Vector3d(0, 0, d);
  return out;
}

}  // namespace fathom::restoring

#endif  // FATHOM_PLUGINS_RESTORING_SUBMERGED_VOLUME_H_
