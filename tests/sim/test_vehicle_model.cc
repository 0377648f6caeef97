// Tests of sim/vehicle_model.h: URDFs written into a temporary folder (mass
// merging, inertia, link frames, shapes, meshes, errors) and the two shipped
// vehicle models. Everything is in base_link FLU, as the loader reports it.
#include "sim/vehicle_model.h"

#include <cmath>
#include <fstream>
#include <set>
#include <string>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>

#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr char kHalfPi[] = "1.5707963267948966";

std::string Write(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

// The message of the InputError `f` throws ("" and a failure if none).
template <class F>
std::string ErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

// Evaluates each argument once.
#define EXPECT_CONTAINS(haystack, needle)                                                 \
  do {                                                                                    \
    const std::string h_ = (haystack), n_ = (needle);                                     \
    EXPECT_NE(h_.find(n_), std::string::npos) << "'" << h_ << "' lacks '" << n_ << "'"; \
  } while (0)

void ExpectMatrixNear(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b, double tol) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << "got\n" << a << "\nexpected\n" << b;
}
void ExpectVectorNear(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << "got " << a.transpose() << ", expected " << b.transpose();
}

const char kBaseInertial[] = R"(
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>)";

// --- Mass merging.

TEST(VehicleModel, FixedJointMergesMassComAndParallelAxisInertia) {
  // base_link: 2 kg at the origin, diag(0.1, 0.2, 0.3).
  // child: 1 kg; the fixed joint puts its frame at (1, 0, 0) turned +90 deg about
  // z, and its <inertial> sits at (0.5, 0, 0) in the child frame, i.e. at
  // (1, 0.5, 0) in base_link; its diag(0.01, 0.02, 0.03) becomes
  // diag(0.02, 0.01, 0.03) in base_link axes.
  // Combined: m = 3, CoM = (1, 0.5, 0) / 3 = (1/3, 1/6, 0). With the reduced
  // mass mu = 2 * 1 / 3 = 2/3 and r = (1, 0.5, 0), the parallel-axis part is
  // mu (|r|^2 I - r r^T): Ixx += 2/3 * 0.25 = 1/6, Iyy += 2/3 * 1 = 2/3,
  // Izz += 2/3 * 1.25 = 5/6, Ixy += -2/3 * 0.5 = -1/3.
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "two.urdf", std::string(R"(<robot name="two">
  <link name="base_link">
    <inertial><origin xyz="0 0 0" rpy="0 0 0"/><mass value="2"/>
      <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.2" iyz="0" izz="0.3"/></inertial>
  </link>
  <link name="block">
    <inertial><origin xyz="0.5 0 0" rpy="0 0 0"/><mass value="1"/>
      <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial>
  </link>
  <joint name="block_joint" type="fixed">
    <parent link="base_link"/><child link="block"/>
    <origin xyz="1 0 0" rpy="0 0 )") + kHalfPi + R"("/>
  </joint>
</robot>)");
  const VehicleModel vm = LoadVehicleModel(urdf);
  EXPECT_EQ(vm.name, "two");
  EXPECT_EQ(vm.base_link, "base_link");
  EXPECT_EQ(vm.path, urdf);
  EXPECT_DOUBLE_EQ(vm.mass, 3.0);
  ExpectVectorNear(vm.com, Eigen::Vector3d(1.0 / 3, 1.0 / 6, 0.0), 1e-15);
  Eigen::Matrix3d expected;
  expected << 0.1 + 0.02 + 1.0 / 6, -1.0 / 3, 0,  //
      -1.0 / 3, 0.2 + 0.01 + 2.0 / 3, 0,          //
      0, 0, 0.3 + 0.03 + 5.0 / 6;
  ExpectMatrixNear(vm.inertia_com, expected, 1e-14);
  // The fixed link's frame and its joint.
  ASSERT_TRUE(vm.links.count("block"));
  const LinkFrame& f = vm.links.at("block");
  ExpectVectorNear(f.pose.translation(), Eigen::Vector3d(1, 0, 0), 1e-15);
  ExpectMatrixNear(f.pose.linear(), Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-15);
  EXPECT_EQ(f.axis, Eigen::Vector3d::Zero());  // fixed: no axis
  EXPECT_EQ(f.parent_joint, "block_joint");
  EXPECT_EQ(vm.joint_child.at("block_joint"), "block");
  EXPECT_EQ(vm.links.at("base_link").parent_joint, "");
  EXPECT_TRUE(vm.links.at("base_link").pose.isApprox(Eigen::Isometry3d::Identity(), 0.0));
}

TEST(VehicleModel, ChainOfFixedJointsComposesPoses) {
  // base -> a at (1, 0, 0) -> b at (0, 2, 0): b's 1 kg sits at (1, 2, 0).
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "chain.urdf", R"(<robot name="chain">
  <link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <link name="a"/>
  <link name="b">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>
  </link>
  <joint name="ja" type="fixed"><parent link="base_link"/><child link="a"/><origin xyz="1 0 0"/></joint>
  <joint name="jb" type="fixed"><parent link="a"/><child link="b"/><origin xyz="0 2 0"/></joint>
</robot>)");
  const VehicleModel vm = LoadVehicleModel(urdf);
  EXPECT_EQ(vm.mass, 2.0);
  ExpectVectorNear(vm.links.at("b").pose.translation(), Eigen::Vector3d(1, 2, 0), 0.0);
  ExpectVectorNear(vm.com, Eigen::Vector3d(0.5, 1.0, 0), 1e-15);
  // Both own diag(1, 1, 1); mu = 1/2, r = (1, 2, 0): Ixx += 2, Iyy += 0.5,
  // Izz += 2.5, Ixy += -1.
  Eigen::Matrix3d expected;
  expected << 4, -1, 0, -1, 2.5, 0, 0, 0, 4.5;
  ExpectMatrixNear(vm.inertia_com, expected, 1e-14);
}

TEST(VehicleModel, RotatedInertialOrigin) {
  // A single link whose principal axes are turned: I_base = R I R^T, CoM at the
  // <inertial> origin.
  const std::string dir = testing::TempDir();
  const auto load = [&](const std::string& rpy) {
    return LoadVehicleModel(Write(dir, "rot.urdf", R"(<robot name="rot"><link name="base_link">
    <inertial><origin xyz="0.1 -0.2 0.3" rpy=")" + rpy + R"("/><mass value="5"/>
      <inertia ixx="1" ixy="0" ixz="0" iyy="2" iyz="0" izz="3"/></inertial>
  </link></robot>)"));
  };
  // +90 deg about z swaps x and y.
  VehicleModel vm = load(std::string("0 0 ") + kHalfPi);
  EXPECT_EQ(vm.mass, 5.0);
  ExpectVectorNear(vm.com, Eigen::Vector3d(0.1, -0.2, 0.3), 1e-16);
  ExpectMatrixNear(vm.inertia_com, Eigen::Vector3d(2, 1, 3).asDiagonal().toDenseMatrix(), 1e-15);
  // +90 deg about x swaps y and z.
  vm = load(std::string(kHalfPi) + " 0 0");
  ExpectMatrixNear(vm.inertia_com, Eigen::Vector3d(1, 3, 2).asDiagonal().toDenseMatrix(), 1e-15);
  // A general rotation: URDF rpy is fixed-axis X-Y-Z, R = Rz(y) Ry(p) Rx(r).
  vm = load("0.3 -0.4 0.5");
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                             Eigen::AngleAxisd(-0.4, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()))
                                .toRotationMatrix();
  const Eigen::Matrix3d expected = R * Eigen::Vector3d(1, 2, 3).asDiagonal() * R.transpose();
  ExpectMatrixNear(vm.inertia_com, expected, 1e-14);
  EXPECT_GT(std::fabs(expected(0, 1)), 0.1);  // the case has real products of inertia
  // Rotation preserves the trace and the eigenvalues.
  EXPECT_NEAR(vm.inertia_com.trace(), 6.0, 1e-14);
}

TEST(VehicleModel, ProductsOfInertiaAreSymmetric) {
  const std::string dir = testing::TempDir();
  const VehicleModel vm = LoadVehicleModel(Write(dir, "p.urdf", R"(<robot name="p"><link name="base_link">
    <inertial><origin xyz="0 0 0"/><mass value="1"/>
      <inertia ixx="2" ixy="0.1" ixz="-0.2" iyy="3" iyz="0.3" izz="4"/></inertial>
  </link></robot>)"));
  Eigen::Matrix3d expected;
  expected << 2, 0.1, -0.2, 0.1, 3, 0.3, -0.2, 0.3, 4;
  EXPECT_EQ(vm.inertia_com, expected);
}

// --- Link frames of moving joints (thrusters).

TEST(VehicleModel, ContinuousThrusterLinksKeepPoseAndAxis) {
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "thr.urdf", std::string(R"(<robot name="thr">
  <link name="base_link">)") + kBaseInertial + R"(</link>
  <link name="t1"/>
  <joint name="t1_joint" type="continuous">
    <parent link="base_link"/><child link="t1"/>
    <origin xyz="0.1355 -0.1 -0.0725" rpy="0 0 0"/>
    <axis xyz="0.70710678 0.70710678 0"/>
  </joint>
  <link name="t2"/>
  <joint name="t2_joint" type="continuous">
    <parent link="base_link"/><child link="t2"/>
    <origin xyz="0 0.2 0" rpy="0 0 )" + kHalfPi + R"("/>
    <axis xyz="1 0 0"/>
  </joint>
  <link name="mount"/>
  <joint name="mount_joint" type="fixed">
    <parent link="base_link"/><child link="mount"/><origin xyz="-0.5 0 0" rpy="0 0 0"/>
  </joint>
  <link name="t3"/>
  <joint name="t3_joint" type="revolute">
    <parent link="mount"/><child link="t3"/>
    <origin xyz="0 0 0.1" rpy="0 0 0"/><axis xyz="0 0 2"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
</robot>)");
  const VehicleModel vm = LoadVehicleModel(urdf);
  // Massless links add nothing.
  EXPECT_EQ(vm.mass, 1.0);
  EXPECT_EQ(vm.com, Eigen::Vector3d::Zero());
  ASSERT_EQ(vm.links.size(), 5u);

  const LinkFrame& t1 = vm.links.at("t1");
  EXPECT_EQ(t1.parent_joint, "t1_joint");
  ExpectVectorNear(t1.pose.translation(), Eigen::Vector3d(0.1355, -0.1, -0.0725), 0.0);
  ExpectVectorNear(t1.axis, Eigen::Vector3d(1, 1, 0).normalized(), 1e-15);
  EXPECT_NEAR(t1.axis.norm(), 1.0, 1e-15);

  // The axis is given in the joint frame, so the joint's rotation turns it:
  // x turned +90 deg about z is +y of base_link.
  const LinkFrame& t2 = vm.links.at("t2");
  ExpectVectorNear(t2.pose.translation(), Eigen::Vector3d(0, 0.2, 0), 0.0);
  ExpectVectorNear(t2.axis, Eigen::Vector3d(0, 1, 0), 1e-15);

  // Below a fixed link, poses compose; the axis is normalised.
  const LinkFrame& t3 = vm.links.at("t3");
  ExpectVectorNear(t3.pose.translation(), Eigen::Vector3d(-0.5, 0, 0.1), 1e-16);
  ExpectVectorNear(t3.axis, Eigen::Vector3d(0, 0, 1), 0.0);
  EXPECT_EQ(vm.joint_child.size(), 4u);
  EXPECT_EQ(vm.joint_child.at("t3_joint"), "t3");
  EXPECT_EQ(vm.links.at("mount").axis, Eigen::Vector3d::Zero());
}

// --- Shapes.

TEST(VehicleModel, BoxCylinderSphereCollisionsAndVisuals) {
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "shapes.urdf", std::string(R"(<robot name="shapes">
  <material name="red"><color rgba="1 0 0 0.5"/></material>
  <link name="base_link">)") + kBaseInertial + R"(
    <collision><origin xyz="0.1 0 0" rpy="0 0 0"/><geometry><box size="0.4 0.5 0.6"/></geometry></collision>
    <collision><origin xyz="0 0 0.2" rpy="0 )" + kHalfPi + R"( 0"/>
      <geometry><cylinder radius="0.05" length="0.3"/></geometry></collision>
    <visual><geometry><sphere radius="0.25"/></geometry><material name="red"/></visual>
  </link>
  <link name="pod">
    <collision><origin xyz="0 0 0.01"/><geometry><sphere radius="0.07"/></geometry></collision>
  </link>
  <joint name="pod_joint" type="fixed">
    <parent link="base_link"/><child link="pod"/><origin xyz="0 -0.3 0" rpy="0 0 0"/>
  </joint>
</robot>)");
  const VehicleModel vm = LoadVehicleModel(urdf);
  ASSERT_EQ(vm.collisions.size(), 3u);
  const Shape& box = vm.collisions[0];
  EXPECT_EQ(box.type, Shape::Type::kBox);
  EXPECT_EQ(box.box_size, Eigen::Vector3d(0.4, 0.5, 0.6));
  ExpectVectorNear(box.pose.translation(), Eigen::Vector3d(0.1, 0, 0), 0.0);
  EXPECT_EQ(box.link, "base_link");

  const Shape& cyl = vm.collisions[1];
  EXPECT_EQ(cyl.type, Shape::Type::kCylinder);
  EXPECT_EQ(cyl.radius, 0.05);
  EXPECT_EQ(cyl.length, 0.3);
  ExpectVectorNear(cyl.pose.translation(), Eigen::Vector3d(0, 0, 0.2), 0.0);
  // Pitched +90 deg: the cylinder's z axis lies along base_link -x.
  ExpectVectorNear(cyl.pose.linear() * Eigen::Vector3d::UnitZ(), Eigen::Vector3d(1, 0, 0), 1e-15);

  const Shape& sph = vm.collisions[2];
  EXPECT_EQ(sph.type, Shape::Type::kSphere);
  EXPECT_EQ(sph.radius, 0.07);
  EXPECT_EQ(sph.link, "pod");
  // The child link's pose and the collision origin compose.
  ExpectVectorNear(sph.pose.translation(), Eigen::Vector3d(0, -0.3, 0.01), 1e-17);

  ASSERT_EQ(vm.visuals.size(), 1u);
  EXPECT_EQ(vm.visuals[0].type, Shape::Type::kSphere);
  EXPECT_EQ(vm.visuals[0].radius, 0.25);
  EXPECT_EQ(vm.visuals[0].rgba, Eigen::Vector4d(1, 0, 0, 0.5));
}

// A unit cube centred at the origin, 8 vertices and 12 triangles.
const char kCubeObj[] = R"(# cube
v -0.5 -0.5 -0.5
v  0.5 -0.5 -0.5
v  0.5  0.5 -0.5
v -0.5  0.5 -0.5
v -0.5 -0.5  0.5
v  0.5 -0.5  0.5
v  0.5  0.5  0.5
v -0.5  0.5  0.5
f 1 3 2
f 1 4 3
f 5 6 7
f 5 7 8
f 1 2 6
f 1 6 5
f 2 3 7
f 2 7 6
f 3 4 8
f 3 8 7
f 4 1 5
f 4 5 8
)";

std::string MeshUrdf(const std::string& filename, const std::string& scale = "1 1 1") {
  return std::string(R"(<robot name="m"><link name="base_link">)") + kBaseInertial +
         R"(<collision><origin xyz="0 0 0.5"/><geometry><mesh filename=")" + filename + R"(" scale=")" + scale +
         R"("/></geometry></collision></link></robot>)";
}
// The line of MeshUrdf's <mesh> element.
int MeshLine() {
  const std::string u = MeshUrdf("x");
  return 1 + static_cast<int>(std::count(u.begin(), u.begin() + static_cast<long>(u.find("<mesh")), '\n'));
}

TEST(VehicleModel, MeshCollisionLoadsItsVertices) {
  const std::string dir = testing::TempDir();
  Write(dir, "cube.obj", kCubeObj);
  const VehicleModel vm = LoadVehicleModel(Write(dir, "mesh.urdf", MeshUrdf("cube.obj", "2 1 0.5")));
  ASSERT_EQ(vm.collisions.size(), 1u);
  const Shape& s = vm.collisions[0];
  EXPECT_EQ(s.type, Shape::Type::kMesh);
  EXPECT_EQ(s.mesh_path, dir + "/cube.obj");  // relative to the URDF
  EXPECT_EQ(s.scale, Eigen::Vector3d(2, 1, 0.5));
  ExpectVectorNear(s.pose.translation(), Eigen::Vector3d(0, 0, 0.5), 0.0);
  // Every vertex is a scaled corner, and every corner is there.
  std::set<std::array<double, 3>> corners;
  for (const Eigen::Vector3d& v : s.vertices) {
    EXPECT_EQ(std::fabs(v.x()), 1.0) << v.transpose();
    EXPECT_EQ(std::fabs(v.y()), 0.5) << v.transpose();
    EXPECT_EQ(std::fabs(v.z()), 0.25) << v.transpose();
    corners.insert({v.x(), v.y(), v.z()});
  }
  EXPECT_EQ(corners.size(), 8u);
  EXPECT_EQ(s.indices.size(), 36u);  // 12 triangles
  for (unsigned i : s.indices) EXPECT_LT(i, s.vertices.size());
}

TEST(VehicleModel, AsciiStlMeshLoads) {
  const std::string dir = testing::TempDir();
  // One triangle in a folder next to the URDF.
  std::filesystem::create_directories(dir + "/meshes");
  Write(dir, "meshes/tri.stl", R"(solid tri
facet normal 0 0 1
  outer loop
    vertex 0 0 0
    vertex 1 0 0
    vertex 0 1 0
  endloop
endfacet
endsolid tri
)");
  const VehicleModel vm = LoadVehicleModel(Write(dir, "stl.urdf", MeshUrdf("meshes/tri.stl")));
  ASSERT_EQ(vm.collisions.size(), 1u);
  const Shape& s = vm.collisions[0];
  EXPECT_EQ(s.mesh_path, dir + "/meshes/tri.stl");
  ASSERT_EQ(s.vertices.size(), 3u);
  EXPECT_EQ(s.indices.size(), 3u);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : s.vertices) sum += v;
  EXPECT_EQ(sum, Eigen::Vector3d(1, 1, 0));
}

TEST(VehicleModel, MissingMeshNamesTheFile) {
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "nomesh.urdf", MeshUrdf("meshes/hull.stl"));
  const std::string msg = ErrorOf([&] { LoadVehicleModel(urdf); });
  // The line of the <mesh> element, the mesh's path and why.
  EXPECT_EQ(msg, urdf + ":" + std::to_string(MeshLine()) + ": mesh " + dir +
                     "/meshes/hull.stl: cannot read the mesh file: No such file or directory");
}

TEST(VehicleModel, CorruptMeshIsAnError) {
  const std::string dir = testing::TempDir();
  // 84 bytes of binary-STL header claiming 1000 triangles, with no triangle data.
  std::string bin(80, 'x');
  const uint32_t n = 1000;
  bin.append(reinterpret_cast<const char*>(&n), 4);
  Write(dir, "bad.stl", bin);
  const std::string urdf = Write(dir, "bad.urdf", MeshUrdf("bad.stl"));
  const std::string msg = ErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg, urdf + ":" + std::to_string(MeshLine()) + ": ");
  EXPECT_CONTAINS(msg, "cannot read mesh " + dir + "/bad.stl");
  // And an OBJ of garbage text.
  Write(dir, "bad.obj", "this is not a mesh\n\x01\x02\x03\n");
  const std::string urdf2 = Write(dir, "bad2.urdf", MeshUrdf("bad.obj"));
  const std::string msg2 = ErrorOf([&] { LoadVehicleModel(urdf2); });
  EXPECT_CONTAINS(msg2, urdf2 + ":" + std::to_string(MeshLine()) + ": ");
  EXPECT_CONTAINS(msg2, dir + "/bad.obj");
}

// --- Errors.

TEST(VehicleModel, MalformedXmlGivesTheLine) {
  const std::string dir = testing::TempDir();
  // An unquoted attribute value on line 3.
  const std::string urdf = Write(dir, "broken.urdf", R"(<robot name="b">
  <link name="base_link">
    <inertial><mass value=1/></inertial>
  </link>
</robot>)");
  const std::string msg = ErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg, urdf + ":3: malformed XML");
  EXPECT_CONTAINS(msg, "mass");
  // A mismatched end tag is reported at the line of the element it fails to close.
  const std::string urdf2 = Write(dir, "broken2.urdf", R"(<robot name="b">
  <link name="base_link">
    <inertial><mass value="1"/></inertial>
  </lnk>
</robot>)");
  const std::string msg2 = ErrorOf([&] { LoadVehicleModel(urdf2); });
  EXPECT_CONTAINS(msg2, urdf2 + ":2: malformed XML");
  EXPECT_CONTAINS(msg2, "link");
}

TEST(VehicleModel, MissingFileAndWrongRoot) {
  const std::string dir = testing::TempDir();
  const std::string msg = ErrorOf([&] { LoadVehicleModel(dir + "/nothing.urdf"); });
  EXPECT_CONTAINS(msg, dir + "/nothing.urdf: cannot read the model file");
  const std::string urdf = Write(dir, "sdf.urdf", "<?xml version=\"1.0\"?>\n<sdf version=\"1.9\"/>\n");
  const std::string msg2 = ErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg2, urdf + ":2: expected a URDF <robot> root element");
}

TEST(VehicleModel, InvalidUrdfIsAnError) {
  // Well-formed XML, but a joint names a link that does not exist.
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "bad_joint.urdf", std::string(R"(<robot name="r">
  <link name="base_link">)") + kBaseInertial + R"(</link>
  <joint name="j" type="fixed"><parent link="base_link"/><child link="ghost"/></joint>
</robot>)");
  const std::string msg = ErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg, urdf + ": not a valid URDF model");
}

// Joints that do not form a tree are errors at the joint's line, found by
// fathom before urdfdom, which refuses a loop without a line and leaks the
// half-built loop (fuzz_urdf): its child is its parent, a link with two
// parent joints, and a loop through three links.
TEST(VehicleModel, JointsThatAreNoTreeAreErrorsAtTheJointsLine) {
  const std::string dir = testing::TempDir();
  const std::string head = std::string("<robot name=\"r\">\n  <link name=\"base_link\">") + kBaseInertial +
                           "</link>\n  <link name=\"a\"/>\n  <link name=\"b\"/>\n";
  const auto joint = [](const std::string& name, const std::string& parent, const std::string& child) {
    return "  <joint name=\"" + name + "\" type=\"fixed\"><parent link=\"" + parent + "\"/><child link=\"" + child +
           "\"/></joint>\n";
  };
  const std::string self = Write(dir, "self.urdf", head + joint("j", "base_link", "base_link") + "</robot>\n");
  EXPECT_CONTAINS(ErrorOf([&] { LoadVehicleModel(self); }),
                  self + ":7: joint 'j': its parent and child are the same link 'base_link'");
  const std::string two =
      Write(dir, "two.urdf", head + joint("j1", "base_link", "a") + joint("j2", "b", "a") + "</robot>\n");
  EXPECT_CONTAINS(ErrorOf([&] { LoadVehicleModel(two); }),
                  two + ":8: joint 'j2': link 'a' is already the child of joint 'j1' (line 7)");
  const std::string loop = Write(dir, "loop.urdf",
                                 head + joint("j1", "base_link", "a") + joint("j2", "a", "b") +
                                     joint("j3", "b", "base_link") + "</robot>\n");
  const std::string msg = ErrorOf([&] { LoadVehicleModel(loop); });
  EXPECT_CONTAINS(msg, loop + ":");
  EXPECT_CONTAINS(msg, "the joints form a loop through link");
}

TEST(VehicleModel, NoMassIsAnError) {
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "massless.urdf", R"(<robot name="r">
  <link name="base_link"><collision><geometry><box size="1 1 1"/></geometry></collision></link>
  <link name="t1"/>
  <joint name="t1_joint" type="continuous"><parent link="base_link"/><child link="t1"/><axis xyz="1 0 0"/></joint>
</robot>)");
  const std::string msg = ErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg, urdf + ": the model has no mass");
}

TEST(VehicleModel, DegenerateInertiaIsAnError) {
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "flat.urdf", R"(<robot name="r"><link name="base_link">
    <inertial><mass value="1"/><inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
  </link></robot>)");
  const std::string msg = ErrorOf([&] { LoadVehicleModel(urdf); });
  EXPECT_CONTAINS(msg, "not positive definite");
}

TEST(VehicleModel, GazeboBlocksAreKeptRaw) {
  const std::string dir = testing::TempDir();
  const std::string urdf = Write(dir, "gz.urdf", std::string(R"(<robot name="gz">
  <link name="base_link">)") + kBaseInertial + R"(</link>
  <gazebo>
    <plugin filename="gz-sim-hydrodynamics-system" name="gz::sim::systems::Hydrodynamics">
      <xDotU>-27.08</xDotU>
      <xUabsU>-46.27</xUabsU>
    </plugin>
  </gazebo>
  <gazebo reference="base_link"><material>Gazebo/Blue</material></gazebo>
</robot>)");
  const VehicleModel vm = LoadVehicleModel(urdf);
  ASSERT_EQ(vm.gazebo_blocks.size(), 2u);
  // Raw XML, in document order, re-parseable, with every element and value.
  const std::string& b0 = vm.gazebo_blocks[0];
  EXPECT_EQ(b0.rfind("<gazebo>", 0), 0u) << b0;
  EXPECT_CONTAINS(b0, "<plugin filename=\"gz-sim-hydrodynamics-system\" name=\"gz::sim::systems::Hydrodynamics\">");
  EXPECT_CONTAINS(b0, "<xDotU>-27.08</xDotU>");
  EXPECT_CONTAINS(b0, "<xUabsU>-46.27</xUabsU>");
  EXPECT_CONTAINS(b0, "</gazebo>");
  EXPECT_EQ(vm.gazebo_blocks[1].rfind("<gazebo reference=\"base_link\">", 0), 0u) << vm.gazebo_blocks[1];
  EXPECT_CONTAINS(vm.gazebo_blocks[1], "<material>Gazebo/Blue</material>");
}

// --- The shipped models.

TEST(VehicleModel, BlueRov2Heavy) {
  const VehicleModel vm = LoadVehicleModel(testing::ModelPath("bluerov2_heavy"));
  EXPECT_EQ(vm.name, "bluerov2_heavy");
  EXPECT_EQ(vm.mass, 11.5);  // exactly: the thruster links are massless
  EXPECT_EQ(vm.com, Eigen::Vector3d::Zero());
  EXPECT_EQ(vm.inertia_com, Eigen::Vector3d(0.21, 0.245, 0.245).asDiagonal().toDenseMatrix());
  // 8 thrusters: continuous joints thrusterN_joint -> thrusterN, unit axes.
  struct Thruster {
    Eigen::Vector3d xyz, axis;  // FLU
  };
  const double c = 0.70710678;
  const Thruster expected[8] = {
      {{0.1355, -0.1, -0.0725}, {c, c, 0}},  {{0.1355, 0.1, -0.0725}, {c, -c, 0}},
      {{-0.1475, -0.1, -0.0725}, {-c, c, 0}}, {{-0.1475, 0.1, -0.0725}, {-c, -c, 0}},
      {{0.12, -0.22, -0.005}, {0, 0, 1}},     {{0.12, 0.22, -0.005}, {0, 0, 1}},
      {{-0.12, -0.22, -0.005}, {0, 0, 1}},    {{-0.12, 0.22, -0.005}, {0, 0, 1}}};
  int thrusters = 0;
  for (int i = 0; i < 8; ++i) {
    const std::string link = "thruster" + std::to_string(i + 1);
    ASSERT_TRUE(vm.links.count(link)) << link;
    const LinkFrame& f = vm.links.at(link);
    EXPECT_EQ(f.parent_joint, link + "_joint");
    EXPECT_EQ(vm.joint_child.at(link + "_joint"), link);
    ExpectVectorNear(f.pose.translation(), expected[i].xyz, 0.0);
    ExpectVectorNear(f.axis, expected[i].axis.normalized(), 1e-15);
    thrusters += f.axis.norm() > 0.5;
  }
  EXPECT_EQ(thrusters, 8);
  EXPECT_EQ(vm.links.size(), 9u);
  ASSERT_EQ(vm.collisions.size(), 1u);
  EXPECT_EQ(vm.collisions[0].type, Shape::Type::kBox);
  EXPECT_EQ(vm.collisions[0].box_size, Eigen::Vector3d(0.457, 0.575, 0.254));
  // Hydrodynamics, restoring, thrusters, and 8 gz-sim thruster systems.
  ASSERT_EQ(vm.gazebo_blocks.size(), 11u);
  EXPECT_CONTAINS(vm.gazebo_blocks[0], "<xDotU>-27.08</xDotU>");
  EXPECT_CONTAINS(vm.gazebo_blocks[1], "<volume>0.0115</volume>");
  EXPECT_CONTAINS(vm.gazebo_blocks[2], "<time_constant>0.2</time_constant>");
}

TEST(VehicleModel, Medusa) {
  const VehicleModel vm = LoadVehicleModel(testing::ModelPath("medusa"));
  EXPECT_EQ(vm.name, "medusa");
  EXPECT_EQ(vm.mass, 30.0);
  EXPECT_EQ(vm.com, Eigen::Vector3d::Zero());
  EXPECT_EQ(vm.inertia_com(2, 2), 4.14);
  EXPECT_EQ(vm.inertia_com(0, 0), 1.35);
  EXPECT_EQ(vm.inertia_com(1, 1), 5.05);
  EXPECT_EQ(vm.inertia_com(0, 1), 0.0);
  int thrusters = 0;
  for (const auto& [name, f] : vm.links) thrusters += name.rfind("thruster", 0) == 0 && f.axis.norm() > 0.5;
  EXPECT_EQ(thrusters, 6);  // 4 horizontal, 2 vertical
  ExpectVectorNear(vm.links.at("thruster1").pose.translation(), Eigen::Vector3d(0, 0.2, 0), 0.0);
  ExpectVectorNear(vm.links.at("thruster5").axis, Eigen::Vector3d(0, 0, 1), 0.0);
  EXPECT_FALSE(vm.gazebo_blocks.empty());
}

}  // namespace
}  // namespace fathom
