// Mesh collision shapes as closed polyhedra, for exact submerged volumes.
// Pure Eigen.
//
// ConvexHull(points): the convex hull of a point set as a triangulated
// Polyhedron (outward faces). Incremental, with conflict lists: each point
// outside the current hull is kept on the face it is farthest above; the
// farthest point of a face is added by removing the faces it sees (found from
// that face through their neighbours) and joining it to the horizon. Points
// within a tolerance of the hull (1e-11 of its size: coplanar or duplicated
// vertices, as meshes have) are inside. Returns false for fewer than four
// points not in one plane (a flat mesh has no volume).
//
// ClosedTriangleMesh(vertices, triangles): the mesh itself when it is closed
// (vertices at the same position welded; every edge used once in each
// direction), oriented outward (volume > 0); false otherwise. For a mesh that
// is not convex this is the exact shape; the convex hull is exact only for a
// convex mesh.
#ifndef FATHOM_PLUGINS_RESTORING_MESH_VOLUME_H_
#define FATHOM_PLUGINS_RESTORING_MESH_VOLUME_H_

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <unordered_map>
#include <vector>

#include "submerged_volume.h"

namespace fathom::restoring {

namespace detail {

inline uint64_t EdgeKey(int a, int b) { return (static_cast<uint64_t>(a) << 32) | static_cast<uint32_t>(b); }

struct HullFace {
  std::array<int, 3> v;
  Eigen::Vector3d n = Eigen::Vector3d::Zero();  // unit outward normal (zero if degenerate)
  double d = 0.0;                               // n . x = d on the face
  std::vector<int> outside;                     // points above this face
  bool alive = true;
  double Distance(const Eigen::Vector3d& p) const { return n.dot(p) - d; }
};

inline HullFace MakeFace(const std::vector<Eigen::Vector3d>& P, int a, int b, int c) {
  HullFace f;
  f.v = {a, b, c};
  const Eigen::Vector3d n = (P[b] - P[a]).cross(P[c] - P[a]);
  const double len = n.norm();
  if (len > 0.0) {
    f.n = n / len;
    f.d = f.n.dot((P[a] + P[b] + P[c]) / 3.0);
  }
  return f;
}

}  // namespace detail

inline bool ConvexHull(const std::vector<Eigen::Vector3d>& P, Polyhedron* out) {
  using detail::EdgeKey;
  using detail::HullFace;
  const int n = static_cast<int>(P.size());
  if (n < 4) return false;
  Eigen::Vector3d lo = P[0], hi = P[0];
  for (const Eigen::Vector3d& p : P) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const double size = (hi - lo).norm();
  if (!(size > 0.0) || !std::isfinite(size)) return false;
  const double eps = 1e-11 * size;
  // Initial tetrahedron: the two farthest of the axis extremes, the point
  // farthest from their line, the point farthest from their plane.
  std::array<int, 6> ext{};
  for (int k = 0; k < 3; ++k)
    for (int i = 0; i < n; ++i) {
      if (P[i][k] < P[ext[2 * k]][k]) ext[2 * k] = i;
      if (P[i][k] > P[ext[2 * k + 1]][k]) ext[2 * k + 1] = i;
    }
  int i0 = ext[0], i1 = ext[1];
  for (int a = 0; a < 6; ++a)
    for (int b = a + 1; b < 6; ++b)
      if ((P[ext[a]] - P[ext[b]]).squaredNorm() > (P[i0] - P[i1]).squaredNorm()) i0 = ext[a], i1 = ext[b];
  const Eigen::Vector3d e01 = (P[i1] - P[i0]).normalized();
  int i2 = -1;
  double best = eps;
  for (int i = 0; i < n; ++i) {
    const double dist = (P[i] - P[i0]).cross(e01).norm();
    if (dist > best) best = dist, i2 = i;
  }
  if (i2 < 0) return false;
  const Eigen::Vector3d n012 = (P[i1] - P[i0]).cross(P[i2] - P[i0]).normalized();
  int i3 = -1;
  best = eps;
  for (int i = 0; i < n; ++i) {
    const double dist = std::abs(n012.dot(P[i] - P[i0]));
    if (dist > best) best = dist, i3 = i;
  }
  if (i3 < 0) return false;
  if (n012.dot(P[i3] - P[i0]) > 0) std::swap(i1, i2);  // i3 below face (i0, i1, i2)
  std::vector<HullFace> faces = {detail::MakeFace(P, i0, i1, i2), detail::MakeFace(P, i0, i3, i1),
                                 detail::MakeFace(P, i1, i3, i2), detail::MakeFace(P, i2, i3, i0)};
  std::unordered_map<uint64_t, int> edge;  // directed edge -> face that has it
  const auto link = [&](int f) {
    for (int k = 0; k < 3; ++k) {
      const auto [it, fresh] = edge.emplace(EdgeKey(faces[f].v[k], faces[f].v[(k + 1) % 3]), f);
      if (!fresh) return false;
      (void)it;
    }
    return true;
  };
  for (int f = 0; f < 4; ++f)
    if (!link(f)) return false;
  const auto assign = [&](int p, const std::vector<int>& candidates) {
    int where = -1;
    double far = eps;
    for (int f : candidates) {
      const double dist = faces[f].Distance(P[p]);
      if (dist > far) far = dist, where = f;
    }
    if (where >= 0) faces[where].outside.push_back(p);
  };
  const std::vector<int> first = {0, 1, 2, 3};
  for (int i = 0; i < n; ++i)
    if (i != i0 && i != i1 && i != i2 && i != i3) assign(i, first);
  std::vector<int> pending = first, visible, stack, fresh, orphans;
  std::vector<std::pair<int, int>> horizon;
  std::vector<uint64_t> tag;  // 2 k + 1: seen by the k-th apex, 2 k + 2: not
  uint64_t round = 0;
  while (!pending.empty()) {
    const int f0 = pending.back();
    pending.pop_back();
    if (!faces[f0].alive || faces[f0].outside.empty()) continue;
    int apex = faces[f0].outside[0];
    for (int p : faces[f0].outside)
      if (faces[f0].Distance(P[p]) > faces[f0].Distance(P[apex])) apex = p;
    // Faces the apex sees, connected to f0.
    visible.clear();
    horizon.clear();
    tag.resize(faces.size(), 0);
    const uint64_t sees = 2 * round + 1, hidden = 2 * round + 2;
    ++round;
    stack = {f0};
    tag[f0] = sees;
    while (!stack.empty()) {
      const int f = stack.back();
      stack.pop_back();
      visible.push_back(f);
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f].v[k], b = faces[f].v[(k + 1) % 3];
        const auto it = edge.find(EdgeKey(b, a));
        if (it == edge.end()) return false;
        const int g = it->second;
        if (tag[g] == sees || tag[g] == hidden) continue;
        if (faces[g].Distance(P[apex]) > eps) {
          tag[g] = sees;
          stack.push_back(g);
        } else {
          tag[g] = hidden;  // (a, b) is on the horizon
        }
      }
    }
    for (int f : visible)
      for (int k = 0; k < 3; ++k) {
        const int a = faces[f].v[k], b = faces[f].v[(k + 1) % 3];
        if (tag[edge.at(EdgeKey(b, a))] != sees) horizon.emplace_back(a, b);
      }
    orphans.clear();
    for (int f : visible) {
      faces[f].alive = false;
      for (int k = 0; k < 3; ++k) edge.erase(EdgeKey(faces[f].v[k], faces[f].v[(k + 1) % 3]));
      for (int p : faces[f].outside)
        if (p != apex) orphans.push_back(p);
      faces[f].outside.clear();
      faces[f].outside.shrink_to_fit();
    }
    fresh.clear();
    for (const auto& [a, b] : horizon) {
      faces.push_back(detail::MakeFace(P, a, b, apex));
      fresh.push_back(static_cast<int>(faces.size()) - 1);
      if (!link(fresh.back())) return false;  // the horizon was not one loop
    }
    for (int p : orphans) assign(p, fresh);
    pending.insert(pending.end(), fresh.begin(), fresh.end());
  }
  // Compact: the hull's own vertices, its live faces.
  out->vertices.clear();
  out->faces.clear();
  std::vector<int> index(n, -1);
  for (const HullFace& f : faces) {
    if (!f.alive) continue;
    std::vector<int> tri;
    for (int v : f.v) {
      if (index[v] < 0) {
        index[v] = static_cast<int>(out->vertices.size());
        out->vertices.push_back(P[v]);
      }
      tri.push_back(index[v]);
    }
    out->faces.push_back(std::move(tri));
  }
  // Closed: every live directed edge has its reverse.
  for (const auto& [key, f] : edge)
    if (!edge.count(EdgeKey(static_cast<int>(key & 0xffffffffu), static_cast<int>(key >> 32)))) return false;
  return FullVolume(*out).volume > 0.0;
}

inline bool ClosedTriangleMesh(const std::vector<Eigen::Vector3d>& V, const std::vector<int>& tris, Polyhedron* out) {
  if (tris.size() < 12 || tris.size() % 3 != 0) return false;
  // Weld vertices at the same position (meshes repeat them per face normal).
  std::map<std::array<double, 3>, int> at;
  std::vector<int> weld(V.size());
  Polyhedron p;
  for (size_t i = 0; i < V.size(); ++i) {
    const auto [it, fresh] = at.emplace(std::array<double, 3>{V[i].x(), V[i].y(), V[i].z()},
                                        static_cast<int>(p.vertices.size()));
    if (fresh) p.vertices.push_back(V[i]);
    weld[i] = it->second;
  }
  std::map<std::pair<int, int>, int> uses;
  for (size_t t = 0; t < tris.size(); t += 3) {
    std::vector<int> f;
    for (int k = 0; k < 3; ++k) {
      const int i = tris[t + k];
      if (i < 0 || static_cast<size_t>(i) >= V.size()) return false;
      f.push_back(weld[i]);
    }
    if (f[0] == f[1] || f[1] == f[2] || f[2] == f[0]) continue;  // degenerate: no area
    for (int k = 0; k < 3; ++k) ++uses[{f[k], f[(k + 1) % 3]}];
    p.faces.push_back(std::move(f));
  }
  for (const auto& [e, count] : uses) {
    const auto back = uses.find({e.second, e.first});
    if (count != 1 || back == uses.end() || back->second != 1) return false;
  }
  const VolumeCentroid vc = FullVolume(p);
  if (!(vc.volume > 0.0)) {  // inward faces: turn them
    for (std::vector<int>& f : p.faces) std::reverse(f.begin(), f.end());
    if (!(FullVolume(p).volume > 0.0)) return false;
  }
  *out = std::move(p);
  return true;
}

}  // namespace fathom::restoring

#endif  // FATHOM_PLUGINS_RESTORING_MESH_VOLUME_H_
