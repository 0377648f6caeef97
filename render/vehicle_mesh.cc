#include "render/vehicle_mesh.h"

#include <algorithm>
#include <cmath>

#include "sim/error.h"
#include "sim/frames.h"

namespace fathom::render {

namespace {
constexpr double kPi = 3.14159265358979323846;

MeshVertex Vertex(const Eigen::Vector3d& p, const Eigen::Vector3d& n, const Eigen::Vector4d& c) {
  MeshVertex v;
  for (int i = 0; i < 3; ++i) {
    v.pos[i] = static_cast<float>(p[i]);
    v.normal[i] = static_cast<float>(n[i]);
  }
  for (int i = 0; i < 4; ++i) v.rgba[i] = static_cast<uint8_t>(std::lround(255.0 * std::clamp(c[i], 0.0, 1.0)));
  return v;
}

// A triangle with one normal for all three corners (flat shading).
void FlatTriangle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                  const Eigen::Vector4d& rgba, std::vector<MeshVertex>* out) {
  Eigen::Vector3d n = (b - a).cross(c - a);
  const double len = n.norm();
  if (!(len > 0)) return;  // degenerate: nothing to see
  n /= len;
  out->push_back(Vertex(a, n, rgba));
  out->push_back(Vertex(b, n, rgba));
  out->push_back(Vertex(c, n, rgba));
}

void Quad(const Eigen::Isometry3d& T, const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
          const Eigen::Vector3d& d, const Eigen::Vector4d& rgba, std::vector<MeshVertex>* out) {
  FlatTriangle(T * a, T * b, T * c, rgba, out);
  FlatTriangle(T * a, T * c, T * d, rgba, out);
}

void Box(const Eigen::Vector3d& size, const Eigen::Isometry3d& T, const Eigen::Vector4d& rgba,
         std::vector<MeshVertex>* out) {
  const Eigen::Vector3d h = 0.5 * size;
  // The eight corners, bit i of k set = +h[i].
  Eigen::Vector3d c[8];
  for (int k = 0; k < 8; ++k)
    c[k] = Eigen::Vector3d(k & 1 ? h.x() : -h.x(), k & 2 ? h.y() : -h.y(), k & 4 ? h.z() : -h.z());
  Quad(T, c[1], c[3], c[7], c[5], rgba, out);  // +x
  Quad(T, c[0], c[4], c[6], c[2], rgba, out);  // -x
  Quad(T, c[2], c[6], c[7], c[3], rgba, out);  // +y
  Quad(T, c[0], c[1], c[5], c[4], rgba, out);  // -y
  Quad(T, c[4], c[5], c[7], c[6], rgba, out);  // +z
  Quad(T, c[0], c[2], c[3], c[1], rgba, out);  // -z
}

void Cylinder(double r, double len, const Eigen::Isometry3d& T, const Eigen::Vector4d& rgba,
              std::vector<MeshVertex>* out) {
  const int n = 28;
  const double h = 0.5 * len;
  const Eigen::Matrix3d R = T.linear();
  for (int i = 0; i < n; ++i) {
    const double a0 = 2 * kPi * i / n, a1 = 2 * kPi * (i + 1) / n;
    const Eigen::Vector3d d0(std::cos(a0), std::sin(a0), 0), d1(std::cos(a1), std::sin(a1), 0);
    const Eigen::Vector3d p00 = T * Eigen::Vector3d(r * d0 + Eigen::Vector3d(0, 0, -h));
    const Eigen::Vector3d p10 = T * Eigen::Vector3d(r * d1 + Eigen::Vector3d(0, 0, -h));
    const Eigen::Vector3d p01 = T * Eigen::Vector3d(r * d0 + Eigen::Vector3d(0, 0, h));
    const Eigen::Vector3d p11 = T * Eigen::Vector3d(r * d1 + Eigen::Vector3d(0, 0, h));
    const Eigen::Vector3d n0 = R * d0, n1 = R * d1;
    // Side, smooth normals.
    out->push_back(Vertex(p00, n0, rgba));
    out->push_back(Vertex(p10, n1, rgba));
    out->push_back(Vertex(p11, n1, rgba));
    out->push_back(Vertex(p00, n0, rgba));
    out->push_back(Vertex(p11, n1, rgba));
    out->push_back(Vertex(p01, n0, rgba));
    // Caps.
    FlatTriangle(T * Eigen::Vector3d(0, 0, h), p01, p11, rgba, out);
    FlatTriangle(T * Eigen::Vector3d(0, 0, -h), p10, p00, rgba, out);
  }
}

}  // namespace

void AppendSphere(double r, const Eigen::Isometry3d& T, const Eigen::Vector4d& rgba, int slices, int stacks,
                  std::vector<MeshVertex>* out) {
  const auto at = [&](int i, int j) {
    const double th = kPi * j / stacks, ph = 2 * kPi * i / slices;
    return Eigen::Vector3d(std::sin(th) * std::cos(ph), std::sin(th) * std::sin(ph), std::cos(th));
  };
  const Eigen::Matrix3d R = T.linear();
  for (int j = 0; j < stacks; ++j)
    for (int i = 0; i < slices; ++i) {
      const Eigen::Vector3d a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      const auto put = [&](const Eigen::Vector3d& u) { out->push_back(Vertex(T * Eigen::Vector3d(r * u), R * u, rgba)); };
      if (j > 0) {
        put(a), put(d), put(b);
      }
      if (j < stacks - 1) {
        put(b), put(d), put(c);
      }
    }
}

void AppendShape(const Shape& s, const Eigen::Isometry3d& T, const Eigen::Vector4d& rgba,
                 std::vector<MeshVertex>* out) {
  switch (s.type) {
    case Shape::Type::kBox:
      Box(s.box_size, T, rgba, out);
      break;
    case Shape::Type::kCylinder:
      Cylinder(s.radius, s.length, T, rgba, out);
      break;
    case Shape::Type::kSphere:
      AppendSphere(s.radius, T, rgba, 24, 14, out);
      break;
    case Shape::Type::kMesh: {
      const size_t n = s.vertices.size();
      if (s.indices.size() % 3 != 0)
        throw InputError(s.mesh_path, 0, "mesh has " + std::to_string(s.indices.size()) +
                                             " triangle indices, not a multiple of 3");
      for (const Eigen::Vector3d& v : s.vertices)
        if (!v.allFinite()) throw InputError(s.mesh_path, 0, "mesh has a vertex that is not a finite number");
      for (size_t k = 0; k < s.indices.size(); k += 3) {
        const unsigned a = s.indices[k], b = s.indices[k + 1], c = s.indices[k + 2];
        if (a >= n || b >= n || c >= n)
          throw InputError(s.mesh_path, 0, "mesh triangle " + std::to_string(k / 3) + " indexes vertex " +
                                               std::to_string(std::max({a, b, c})) + " of " + std::to_string(n));
        FlatTriangle(T * s.vertices[a], T * s.vertices[b], T * s.vertices[c], rgba, out);
      }
      break;
    }
  }
}

TriangleMesh BakeVehicle(const VehicleModel& model) {
  TriangleMesh mesh;
  const std::vector<Shape>& shapes = model.visuals.empty() ? model.collisions : model.visuals;
  // base_link FLU -> body FRD, once, here.
  Eigen::Isometry3d frd_from_flu = Eigen::Isometry3d::Identity();
  frd_from_flu.linear() = frames::FrdFromFlu();
  for (const Shape& s : shapes) {
    std::vector<MeshVertex>* out = s.rgba[3] < 0.999 ? &mesh.transparent : &mesh.opaque;
    AppendShape(s, frd_from_flu * s.pose, s.rgba, out);
  }
  if (mesh.opaque.empty() && mesh.transparent.empty())  // nothing to draw: a grey marker ball
    AppendSphere(0.25, Eigen::Isometry3d::Identity(), Eigen::Vector4d(0.7, 0.7, 0.7, 1), 24, 14, &mesh.opaque);
  for (const auto* list : {&mesh.opaque, &mesh.transparent})
    for (const MeshVertex& v : *list)
      mesh.radius = std::max(mesh.radius, Eigen::Vector3d(v.pos[0], v.pos[1], v.pos[2]).norm());
  return mesh;
}

}  // namespace fathom::render
