#include "sim/rigid_body.h"

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>

#include <array>

#include "sim/frames.h"

namespace fathom {
namespace {

btVector3 Bt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d Eg(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }
btMatrix3x3 Bt(const Eigen::Matrix3d& m) {
  return btMatrix3x3(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2));
}
Eigen::Matrix3d Eg(const btMatrix3x3& m) {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = m[i][j];
  return r;
}
btTransform Bt(const Eigen::Isometry3d& T) { return btTransform(Bt(Eigen::Matrix3d(T.linear())), Bt(Eigen::Vector3d(T.translation()))); }
Eigen::Isometry3d Eg(const btTransform& T) {
  Eigen::Isometry3d r = Eigen::Isometry3d::Identity();
  r.linear() = Eg(T.getBasis());
  r.translation() = Eg(T.getOrigin());
  return r;
}

std::unique_ptr<btCollisionShape> MakeShape(const Shape& s) {
  switch (s.type) {
    case Shape::Type::kBox: return std::make_unique<btBoxShape>(Bt(Eigen::Vector3d(0.5 * s.box_size)));
    case Shape::Type::kCylinder:
      return std::make_unique<btCylinderShapeZ>(btVector3(s.radius, s.radius, 0.5 * s.length));
    case Shape::Type::kSphere: return std::make_unique<btSphereShape>(s.radius);
    case Shape::Type::kMesh: {
      auto hull = std::make_unique<btConvexHullShape>();
      for (const Eigen::Vector3d& v : s.vertices) hull->addPoint(Bt(v), false);
      hull->recalcLocalAabb();
      hull->optimizeConvexHull();
      return hull;
    }
  }
  return nullptr;
}

}  // namespace

RigidBody::RigidBody(const VehicleModel& model, btDiscreteDynamicsWorld* world, const Eigen::Vector3d& p_ned,
                     const Eigen::Vector3d& rpy, const Eigen::Vector3d& v_frd, const Eigen::Vector3d& w_frd)
    : world_(world), mass_(model.mass) {
  // Principal axes of the inertia about the CoM (right-handed).
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(model.inertia_com);
  Eigen::Matrix3d R_base_p = es.eigenvectors();
  if (R_base_p.determinant() < 0) R_base_p.col(2) *= -1.0;
  Eigen::Isometry3d T_base_com = Eigen::Isometry3d::Identity();
  T_base_com.linear() = R_base_p;
  T_base_com.translation() = model.com;
  T_com_base_ = T_base_com.inverse();
  T_base_com_ = T_com_base_.inverse();

  const Eigen::Matrix3d& F = frames::FrdFromFlu();
  r_g_frd_ = F * model.com;
  inertia_cog_frd_ = F * model.inertia_com * F;

  compound_ = std::make_unique<btCompoundShape>();
  for (const Shape& s : model.collisions) {
    children_.push_back(MakeShape(s));
    compound_->addChildShape(Bt(T_com_base_ * s.pose), children_.back().get());
  }
  bool no_contact = false;
  if (model.collisions.empty()) {
    children_.push_back(std::make_unique<btSphereShape>(0.01));
    compound_->addChildShape(btTransform::getIdentity(), children_.back().get());
    no_contact = true;
  }

  btRigidBody::btRigidBodyConstructionInfo info(mass_, nullptr, compound_.get(), Bt(Eigen::Vector3d(es.eigenvalues())));
  info.m_linearDamping = 0.0;
  info.m_angularDamping = 0.0;
  info.m_friction = 0.5;
  body_ = std::make_unique<btRigidBody>(info);

  const Eigen::Matrix3d R_enu_flu = frames::EnuFluFromNedFrd(frames::RotationFromRpy(rpy.x(), rpy.y(), rpy.z()));
  Eigen::Isometry3d T_w_base = Eigen::Isometry3d::Identity();
  T_w_base.linear() = R_enu_flu;
  T_w_base.translation() = frames::NedToEnu(p_ned);
  const Eigen::Isometry3d T_w_com = T_w_base * T_base_com;
  body_->setWorldTransform(Bt(T_w_com));
  // Bullet sweeps a body's bounding box from its interpolation transform
  // (continuous collision): start it here, not at the origin.
  body_->setInterpolationWorldTransform(Bt(T_w_com));

  // Velocities: body FRD at the origin -> world ENU at the CoM.
  const Eigen::Matrix3d R_ned_frd = frames::NedFrdFromEnuFlu(R_enu_flu);
  const Eigen::Vector3d w_enu = frames::NedToEnu(R_ned_frd * w_frd);
  const Eigen::Vector3d v_enu = frames::NedToEnu(R_ned_frd * (v_frd + w_frd.cross(r_g_frd_)));
  body_->setLinearVelocity(Bt(v_enu));
  body_->setAngularVelocity(Bt(w_enu));

  body_->setActivationState(DISABLE_DEACTIVATION);
  if (no_contact) body_->setCollisionFlags(body_->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
  world_->addRigidBody(body_.get());
  // After addRigidBody, which would copy the world's gravity: no world gravity
  // and no Bullet gyroscopic term (flags replaced, gyroscopic bits cleared).
  body_->setFlags(BT_DISABLE_WORLD_GRAVITY);
  body_->setGravity(btVector3(0, 0, 0));
}

void RigidBody::DisableContacts() {
  body_->setCollisionFlags(body_->getCollisionFlags() | btCollisionObject::CF_NO_CONTACT_RESPONSE);
}

void RigidBody::MakePlanar() {
  Sync();
  // Bullet's factors are world-frame: no vertical motion, rotation about the vertical only.
  body_->setLinearFactor(btVector3(1, 1, 0));
  body_->setAngularFactor(btVector3(0, 0, 1));
  planar_ = true;
  planar_height_ = (Eg(body_->getWorldTransform()) * T_com_base_).translation().z();
}

void RigidBody::ProjectPlanar() {
  if (!planar_) return;
  Sync();
  const Eigen::Isometry3d T_w_base = Eg(body_->getWorldTransform()) * T_com_base_;
  const Eigen::Matrix3d R = T_w_base.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));  // heading of base x in the ENU plane
  Eigen::Isometry3d level = Eigen::Isometry3d::Identity();
  level.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  level.translation() = Eigen::Vector3d(T_w_base.translation().x(), T_w_base.translation().y(), planar_height_);
  body_->setWorldTransform(Bt(level * T_com_base_.inverse()));
  body_->updateInertiaTensor();
  const btVector3 v = body_->getLinearVelocity(), w = body_->getAngularVelocity();
  body_->setLinearVelocity(btVector3(v.x(), v.y(), 0));
  body_->setAngularVelocity(btVector3(0, 0, w.z()));
}

RigidBody::~RigidBody() { world_->removeRigidBody(body_.get()); }

namespace {
using Numbers = std::array<double, 3>;
Numbers Put(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btVector3 Get(const Numbers& n) { return btVector3(n[0], n[1], n[2]); }
struct TransformNumbers {
  Numbers rows[3], origin;
};
TransformNumbers Put(const btTransform& T) {
  return {{Put(T.getBasis()[0]), Put(T.getBasis()[1]), Put(T.getBasis()[2])}, Put(T.getOrigin())};
}
btTransform Get(const TransformNumbers& n) {
  btMatrix3x3 R;
  for (int i = 0; i < 3; ++i) R[i] = Get(n.rows[i]);
  return btTransform(R, Get(n.origin));
}
}  // namespace

void RigidBody::SaveState(StateWriter& out) const {
  Sync();
  out(Put(body_->getWorldTransform()), Put(body_->getInterpolationWorldTransform()), Put(body_->getLinearVelocity()),
      Put(body_->getAngularVelocity()), Put(body_->getInterpolationLinearVelocity()),
      Put(body_->getInterpolationAngularVelocity()));
}

bool RigidBody::LoadState(StateReader& in) {
  TransformNumbers T, T_interp;
  Numbers v, w, v_interp, w_interp;
  in(T, T_interp, v, w, v_interp, w_interp);
  if (!in.ok()) return false;
  pending_ = false;  // everything WritePose would have set is set here
  // setCenterOfMassTransform also refreshes the world inertia Bullet integrates with.
  body_->setCenterOfMassTransform(Get(T));
  body_->setInterpolationWorldTransform(Get(T_interp));
  body_->setLinearVelocity(Get(v));
  body_->setAngularVelocity(Get(w));
  body_->setInterpolationLinearVelocity(Get(v_interp));
  body_->setInterpolationAngularVelocity(Get(w_interp));
  body_->clearForces();
  return true;
}

Eigen::Matrix3d RigidBody::AttitudeNed() const {
  const Eigen::Isometry3d T_w_base = Eg(ComTransform()) * T_com_base_;
  return frames::NedFrdFromEnuFlu(T_w_base.linear());
}

void RigidBody::ReadPose(Eigen::Vector3d* p_ned, Eigen::Matrix3d* R_ned_frd, Vector6d* nu) const {
  const Eigen::Isometry3d T_w_com = Eg(ComTransform());
  const Eigen::Isometry3d T_w_base = T_w_com * T_com_base_;
  *R_ned_frd = frames::NedFrdFromEnuFlu(T_w_base.linear());
  *p_ned = frames::EnuToNed(T_w_base.translation());
  const Eigen::Vector3d w_enu = Eg(AngularVelocity());
  const Eigen::Vector3d v_com_enu = Eg(LinearVelocity());
  const Eigen::Vector3d w_frd = R_ned_frd->transpose() * frames::EnuToNed(w_enu);
  nu->head<3>() = R_ned_frd->transpose() * frames::EnuToNed(v_com_enu) - w_frd.cross(r_g_frd_);
  nu->tail<3>() = w_frd;
}

void RigidBody::WritePose(const Eigen::Vector3d& p_ned, const Eigen::Matrix3d& R_ned_frd, const Vector6d& nu) {
  Eigen::Isometry3d T_w_base = Eigen::Isometry3d::Identity();
  T_w_base.linear() = frames::EnuFluFromNedFrd(R_ned_frd);
  T_w_base.translation() = frames::NedToEnu(p_ned);
  pending_T_ = Bt(Eigen::Isometry3d(T_w_base * T_base_com_));
  const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();
  pending_v_ = Bt(frames::NedToEnu(R_ned_frd * (v + w.cross(r_g_frd_))));
  pending_w_ = Bt(frames::NedToEnu(R_ned_frd * w));
  pending_ = true;
}

void RigidBody::Sync() const {
  if (!pending_) return;
  pending_ = false;
  // setCenterOfMassTransform also refreshes the world inertia.
  body_->setCenterOfMassTransform(pending_T_);
  body_->setLinearVelocity(pending_v_);
  body_->setAngularVelocity(pending_w_);
  body_->setInterpolationLinearVelocity(body_->getLinearVelocity());
  body_->setInterpolationAngularVelocity(body_->getAngularVelocity());
}

void RigidBody::ReadState(double s[12]) const {
  Eigen::Vector3d p_ned;
  Eigen::Matrix3d R_ned_frd;
  Vector6d nu;
  ReadState(s, &p_ned, &R_ned_frd, &nu);
}

void RigidBody::ReadState(double s[12], Eigen::Vector3d* p_ned, Eigen::Matrix3d* R_ned_frd, Vector6d* nu) const {
  ReadPose(p_ned, R_ned_frd, nu);
  const Eigen::Vector3d rpy = frames::RpyFromRotation(*R_ned_frd);
  for (int i = 0; i < 3; ++i) {
    s[i] = (*p_ned)[i];
    s[3 + i] = rpy[i];
    s[6 + i] = (*nu)[i];
    s[9 + i] = (*nu)[3 + i];
  }
}

void RigidBody::ApplyAcceleration(const Vector6d& nu_dot, const Vector6d& nu) {
  Sync();
  const Eigen::Vector3d v = nu.head<3>(), w = nu.tail<3>();
  const Eigen::Vector3d vd = nu_dot.head<3>(), wd = nu_dot.tail<3>();
  // Inertial acceleration of the CoM, in body axes.
  const Eigen::Vector3d a_g = vd + w.cross(v) + wd.cross(r_g_frd_) + w.cross(w.cross(r_g_frd_));
  const Eigen::Matrix3d R_ned_frd = AttitudeNed();
  const Eigen::Vector3d a_enu = frames::NedToEnu(R_ned_frd * a_g);
  const Eigen::Vector3d alpha_enu = frames::NedToEnu(R_ned_frd * wd);
  // The same world inertia Bullet will use to turn torque into angular velocity.
  const Eigen::Matrix3d I_w = Eg(body_->getInvInertiaTensorWorld()).inverse();
  body_->applyCentralForce(Bt(Eigen::Vector3d(mass_ * a_enu)));
  body_->applyTorque(Bt(Eigen::Vector3d(I_w * alpha_enu)));
}

}  // namespace fathom
