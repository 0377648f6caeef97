// A URDF vehicle as fathom simulates it: one rigid body (every link merged,
// non-fixed joints taken at position zero), its collision and visual shapes,
// the named link frames plugins look up (thrusters, sensors), and the raw
// <gazebo> blocks where ecosystem models keep hydrodynamic and thruster
// parameters. Poses here are in the URDF convention: base_link frame, FLU.
#ifndef FATHOM_SIM_VEHICLE_MODEL_H_
#define FATHOM_SIM_VEHICLE_MODEL_H_

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace fathom {

struct Shape {
  enum class Type { kBox, kCylinder, kSphere, kMesh };
  Type type = Type::kBox;
  Eigen::Vector3d box_size = Eigen::Vector3d::Zero();  // full extents, m
  double radius = 0.0;                                // cylinder, sphere
  double length = 0.0;                                // cylinder (along its z)
  std::string mesh_path;                              // resolved absolute path
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  std::vector<Eigen::Vector3d> vertices;              // mesh vertices, scaled, shape frame
  std::vector<unsigned> indices;                      // mesh triangles
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // shape -> base_link (FLU)
  std::string link;
  Eigen::Vector4d rgba = Eigen::Vector4d(0.6, 0.6, 0.6, 1.0);  // visuals
};

struct LinkFrame {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();  // link -> base_link (FLU)
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();          // parent joint axis in base_link; 0 if fixed
  std::string parent_joint;
};

struct VehicleModel {
  std::string path;
  std::string name;
  std::string base_link;
  double mass = 0.0;                                        // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();            // base_link FLU, m
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();    // about the CoM, base_link axes
  std::vector<Shape> collisions;
  std::vector<Shape> visuals;
  std::map<std::string, LinkFrame> links;
  std::map<std::string, std::string> joint_child;           // joint name -> child link
  std::vector<std::string> gazebo_blocks;                   // each <gazebo>...</gazebo>, raw XML
  // Per block: the URDF line of each of its elements, depth first in document
  // order (<gazebo> first), for messages (fathom::marine::ModelBlock::lines).
  std::vector<std::vector<int>> gazebo_block_lines;
};

// Throws InputError naming the file (and line for XML errors). The file is
// read as <fathom/input_file.h> says (a regular file of at most 16 MiB, its
// meshes at most 256 MiB each); an element urdfdom cannot read is an error
// (sim/urdf_dom.h).
VehicleModel LoadVehicleModel(const std::string& urdf_path);
// The same from the file's text, as if read from `urdf_path` (meshes are
// resolved relative to it): for tests and the fuzzers.
VehicleModel LoadVehicleModelString(const std::string& xml, const std::string& urdf_path);

// A link frame as the host gives it to plugins (fathom_link_info), body FRD
// at the body origin: the link origin (m), the rotation link -> body FRD (the
// link keeps its URDF axes) and the parent joint's axis (unit; zero if fixed).
struct LinkFrameFrd {
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
};
// Link `name` of `model` in body FRD; nullopt if the model has no such link.
std::optional<LinkFrameFrd> LinkInBodyFrd(const VehicleModel& model, const std::string& name);

}  // namespace fathom

#endif  // FATHOM_SIM_VEHICLE_MODEL_H_
