#include "sim/vehicle_model.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fathom/marine/gazebo_block.h>
#include <tinyxml2.h>
#include <urdf_parser/urdf_parser.h>

#include <assimp/Importer.hpp>
#include <filesystem>
#include <functional>
#include <map>

#include <fathom/input_file.h>

#include "sim/error.h"
#include "sim/frames.h"
#include "sim/urdf_dom.h"
#include "sim/xml_error.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

Eigen::Isometry3d ToIso(const urdf::Pose& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return T;
}

std::string ResolveMesh(const std::string& uri, const std::string& urdf_path) {
  const fs::path urdf_dir = fs::path(urdf_path).parent_path();
  if (uri.rfind("file://", 0) == 0) return uri.substr(7);
  if (uri.rfind("package://", 0) == 0) {
    const std::string rest = uri.substr(10);
    const size_t slash = rest.find('/');
    const std::string pkg = rest.substr(0, slash);
    const std::string rel = slash == std::string::npos ? "" : rest.substr(slash + 1);
    // The package is the nearest ancestor folder of that name (ROS layout), or
    // the URDF's own folder when it is the package root.
    for (fs::path d = urdf_dir; !d.empty(); d = d.parent_path()) {
      std::error_code ec;
      if (d.filename() == pkg) return (d / rel).string();
      if (fs::is_directory(d / pkg, ec)) return (d / pkg / rel).string();
      if (d == d.parent_path()) break;
    }
    return (urdf_dir / rel).string();
  }
  fs::path p(uri);
  return (p.is_relative() ? urdf_dir / p : p).lexically_normal().string();
}

void LoadMesh(Shape* s, const std::string& urdf_path, int line) {
  // assimp opens the file itself: only a regular file within the bound reaches it.
  const std::string problem = CheckInputFile(s->mesh_path, kMeshFile);
  if (!problem.empty()) throw InputError(urdf_path, line, "mesh " + s->mesh_path + ": " + problem);
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      s->mesh_path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_PreTransformVertices);
  if (!scene || !scene->mRootNode || scene->mNumMeshes == 0)
    throw InputError(urdf_path, line,
                     "cannot read mesh " + s->mesh_path + ": " +
                         (*importer.GetErrorString() ? std::string(importer.GetErrorString())
                                                     : std::string("no meshes in it (corrupt or unsupported format)")));
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[m];
    const unsigned base = static_cast<unsigned>(s->vertices.size());
    for (unsigned i = 0; i < mesh->mNumVertices; ++i) {
      const aiVector3D& v = mesh->mVertices[i];
      s->vertices.emplace_back(v.x * s->scale.x(), v.y * s->scale.y(), v.z * s->scale.z());
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f)
      if (mesh->mFaces[f].mNumIndices == 3)
        for (unsigned k = 0; k < 3; ++k) s->indices.push_back(base + mesh->mFaces[f].mIndices[k]);
  }
  if (s->vertices.empty()) throw InputError(urdf_path, line, "mesh " + s->mesh_path + " has no vertices");
}

// `mesh_lines`: the URDF lines of the <mesh> elements, by filename (for messages).
Shape MakeShape(const urdf::GeometrySharedPtr& g, const urdf::Pose& origin, const Eigen::Isometry3d& T_base_link,
                const std::string& link, const std::string& urdf_path, const std::map<std::string, int>& mesh_lines) {
  Shape s;
  s.link = link;
  s.pose = T_base_link * ToIso(origin);
  switch (g->type) {
    case urdf::Geometry::BOX: {
      auto* b = static_cast<urdf::Box*>(g.get());
      s.type = Shape::Type::kBox;
      s.box_size = Eigen::Vector3d(b->dim.x, b->dim.y, b->dim.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      auto* c = static_cast<urdf::Cylinder*>(g.get());
      s.type = Shape::Type::kCylinder;
      s.radius = c->radius;
      s.length = c->length;
      break;
    }
    case urdf::Geometry::SPHERE: {
      s.type = Shape::Type::kSphere;
      s.radius = static_cast<urdf::Sphere*>(g.get())->radius;
      break;
    }
    case urdf::Geometry::MESH: {
      auto* m = static_cast<urdf::Mesh*>(g.get());
      s.type = Shape::Type::kMesh;
      s.scale = Eigen::Vector3d(m->scale.x, m->scale.y, m->scale.z);
      s.mesh_path = ResolveMesh(m->filename, urdf_path);
      const auto line = mesh_lines.find(m->filename);
      LoadMesh(&s, urdf_path, line == mesh_lines.end() ? 0 : line->second);
      break;
    }
  }
  return s;
}

}  // namespace

VehicleModel LoadVehicleModel(const std::string& urdf_path) {
  std::string xml;
  const std::string problem = ReadInputFile(urdf_path, kModelFile, &xml);
  if (!problem.empty()) throw InputError(urdf_path, 0, problem);
  return LoadVehicleModelString(xml, urdf_path);
}

VehicleModel LoadVehicleModelString(const std::string& xml, const std::string& urdf_path) {
  VehicleModel vm;
  std::error_code ec;
  const fs::path abs = fs::absolute(urdf_path, ec);
  vm.path = (ec ? fs::path(urdf_path) : abs).lexically_normal().string();

  // tinyxml2 first: line-numbered syntax errors, and the raw <gazebo> blocks.
  tinyxml2::XMLDocument doc;
  if (doc.Parse(xml.c_str(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw InputError(vm.path, doc.ErrorLineNum(), XmlErrorMessage(doc));
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot")
    throw InputError(vm.path, robot ? robot->GetLineNum() : 0, "expected a URDF <robot> root element");
  for (const tinyxml2::XMLElement* g = robot->FirstChildElement("gazebo"); g; g = g->NextSiblingElement("gazebo")) {
    tinyxml2::XMLPrinter printer;
    g->Accept(&printer);
    vm.gazebo_blocks.emplace_back(printer.CStr());
    vm.gazebo_block_lines.push_back(marine::ElementLines(g));
  }

  // urdfdom on the same bytes (it would read the file again itself).
  const urdf::ModelInterfaceSharedPtr model = ParseUrdf(xml, doc, vm.path);
  std::map<std::string, int> mesh_lines;
  const std::function<void(const tinyxml2::XMLElement*)> find_meshes = [&](const tinyxml2::XMLElement* e) {
    for (const tinyxml2::XMLElement* c = e->FirstChildElement(); c; c = c->NextSiblingElement()) {
      if (std::string(c->Name()) == "mesh" && c->Attribute("filename")) mesh_lines.emplace(c->Attribute("filename"), c->GetLineNum());
      find_meshes(c);
    }
  };
  find_meshes(robot);
  vm.name = model->getName();
  urdf::LinkConstSharedPtr root = model->getRoot();
  if (!root) throw InputError(vm.path, 0, "the URDF has no root link");
  vm.base_link = root->name;

  struct Mass {
    double m;
    Eigen::Vector3d c;
    Eigen::Matrix3d I;  // about c, base axes
  };
  std::vector<Mass> masses;
  std::function<void(const urdf::LinkConstSharedPtr&, const Eigen::Isometry3d&, const Eigen::Vector3d&,
                     const std::string&)>
      walk = [&](const urdf::LinkConstSharedPtr& link, const Eigen::Isometry3d& T, const Eigen::Vector3d& axis,
                 const std::string& joint) {
        vm.links[link->name] = LinkFrame{T, axis, joint};
        if (link->inertial && link->inertial->mass > 0.0) {
          const urdf::Inertial& in = *link->inertial;
          Eigen::Matrix3d I;
          I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
          const Eigen::Isometry3d Ti = T * ToIso(in.origin);
          masses.push_back({in.mass, Ti.translation(), Ti.linear() * I * Ti.linear().transpose()});
        }
        for (const urdf::CollisionSharedPtr& c : link->collision_array)
          if (c && c->geometry) vm.collisions.push_back(MakeShape(c->geometry, c->origin, T, link->name, vm.path, mesh_lines));
        for (const urdf::VisualSharedPtr& v : link->visual_array) {
          if (!v || !v->geometry) continue;
          Shape s = MakeShape(v->geometry, v->origin, T, link->name, vm.path, mesh_lines);
          if (v->material) {
            const urdf::Color& col = v->material->color;
            s.rgba = Eigen::Vector4d(col.r, col.g, col.b, col.a);
          }
          vm.visuals.push_back(std::move(s));
        }
        for (const urdf::JointSharedPtr& j : link->child_joints) {
          urdf::LinkConstSharedPtr child = model->getLink(j->child_link_name);
          if (!child) continue;
          const Eigen::Isometry3d Tc = T * ToIso(j->parent_to_joint_origin_transform);
          Eigen::Vector3d a = Eigen::Vector3d::Zero();
          if (j->type != urdf::Joint::FIXED && j->type != urdf::Joint::FLOATING) {
            a = Tc.linear() * Eigen::Vector3d(j->axis.x, j->axis.y, j->axis.z);
            if (a.norm() > 0) a.normalize();
          }
          vm.joint_child[j->name] = j->child_link_name;
          walk(child, Tc, a, j->name);
        }
      };
  walk(root, Eigen::Isometry3d::Identity(), Eigen::Vector3d::Zero(), "");

  for (const Mass& m : masses) vm.mass += m.m;
  if (vm.mass <= 0.0) throw InputError(vm.path, 0, "the model has no mass: give base_link an <inertial>");
  for (const Mass& m : masses) vm.com += m.m * m.c / vm.mass;
  for (const Mass& m : masses) {
    const Eigen::Vector3d d = m.c - vm.com;
    vm.inertia_com += m.I + m.m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(vm.inertia_com);
  if (es.eigenvalues().minCoeff() <= 0.0)
    throw InputError(vm.path, 0, "the combined inertia is not positive definite: check the <inertia> values");
  return vm;
}

std::optional<LinkFrameFrd> LinkInBodyFrd(const VehicleModel& model, const std::string& name) {
  const auto it = model.links.find(name);
  if (it == model.links.end()) return std::nullopt;
  const Eigen::Matrix3d& F = frames::FrdFromFlu();
  LinkFrameFrd f;
  f.xyz = F * it->second.pose.translation();
  f.R = F * it->second.pose.linear();
  f.axis = F * it->second.axis;
  return f;
}

}  // namespace fathom
