// A vehicle's URDF visual geometry as triangles for the renderer: boxes,
// cylinders and spheres tessellated, meshes (read by assimp in
// sim/vehicle_model.cc: STL, DAE, OBJ, glTF, ...) flat-shaded, each shape in
// its material colour, all in the body frame FRD at the body origin.
//
// This file and render/pose.h are the only places where the renderer meets
// the model and state conventions: URDF shapes are base_link FLU (baked here
// into FRD once), the state is NED/FRD (pose.h).
#ifndef FATHOM_RENDER_VEHICLE_MESH_H_
#define FATHOM_RENDER_VEHICLE_MESH_H_

#include <cstdint>
#include <vector>

#include "sim/vehicle_model.h"

namespace fathom::render {

struct MeshVertex {
  float pos[3];     // m
  float normal[3];  // unit
  uint8_t rgba[4];
};

struct TriangleMesh {
  std::vector<MeshVertex> opaque;       // alpha = 1, drawn first
  std::vector<MeshVertex> transparent;  // alpha < 1, blended after everything opaque
  double radius = 0.0;                  // bounding radius about the origin, m
};

// Every visual of the model (its collision shapes if it has no visual), body
// FRD. Throws InputError naming the mesh file when a mesh's triangles index
// vertices it does not have or hold non-finite numbers.
TriangleMesh BakeVehicle(const VehicleModel& model);

// Tessellations in the shape's own frame, URDF conventions (box centred, full
// extents; cylinder along z, centred), transformed by `pose`, appended to `out`.
void AppendShape(const Shape& shape, const Eigen::Isometry3d& pose, const Eigen::Vector4d& rgba,
                 std::vector<MeshVertex>* out);
void AppendSphere(double radius, const Eigen::Isometry3d& pose, const Eigen::Vector4d& rgba, int slices, int stacks,
                  std::vector<MeshVertex>* out);

}  // namespace fathom::render

#endif  // FATHOM_RENDER_VEHICLE_MESH_H_
