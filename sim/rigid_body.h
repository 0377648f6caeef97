// The Bullet adapter for one vehicle: a btRigidBody in the principal frame at
// the centre of mass (Bullet's requirement), and the conversions between it
// and the marine state at the body origin (NED/FRD) that plugins see.
//
// The vehicle's acceleration is not left to Bullet: the host solves the full
// 6x6 system (M_RB + M_A) nu_dot = tau - C_RB(nu) nu for nu_dot (body FRD, at
// the origin) and ApplyAcceleration turns it into the centre-of-mass force
// F = m a_G and torque T = I_W alpha that make Bullet's semi-implicit Euler step
// realise exactly that nu_dot. Bullet's gyroscopic term is switched off because
// C_RB already holds omega x I omega; counting it twice or not at all is a
// few-percent error. Bullet's world gravity is off for vehicles too: weight and
// buoyancy are the restoring plugin's job.
//
// Contacts: Bullet's constraint solver sees only the rigid-body mass and
// inertia, so a contact impulse accelerates the vehicle as if M_A were absent
// for that step; the added-mass forces resume on the next step.
#ifndef FATHOM_SIM_RIGID_BODY_H_
#define FATHOM_SIM_RIGID_BODY_H_

#include <btBulletDynamicsCommon.h>
#include <fathom/state.h>

#include <Eigen/Dense>
#include <memory>
#include <vector>

#include "sim/vehicle_model.h"

namespace fathom {

using Vector6d = Eigen::Matrix<double, 6, 1>;

class RigidBody {
 public:
  // Initial pose: position NED (m), ZYX Euler angles (rad); velocity body FRD.
  RigidBody(const VehicleModel& model, btDiscreteDynamicsWorld* world, const Eigen::Vector3d& p_ned,
            const Eigen::Vector3d& rpy, const Eigen::Vector3d& v_frd, const Eigen::Vector3d& w_frd);
  ~RigidBody();
  RigidBody(const RigidBody&) = delete;
  RigidBody& operator=(const RigidBody&) = delete;

  // x y z roll pitch yaw u v w p q r of the body origin (NED / FRD).
  void ReadState(double state[12]) const;
  // The same, and the pose it comes from (what ReadPose gives).
  void ReadState(double state[12], Eigen::Vector3d* p_ned, Eigen::Matrix3d* R_ned_frd, Vector6d* nu) const;
  // R_NED_FRD of the current pose.
  Eigen::Matrix3d AttitudeNed() const;
  // The body origin's pose and velocity: position NED, attitude R_NED_FRD,
  // nu = [v; omega] body FRD (what ReadState gives, before the Euler angles).
  void ReadPose(Eigen::Vector3d* p_ned, Eigen::Matrix3d* R_ned_frd, Vector6d* nu) const;
  // Puts the body at that pose and velocity (fathom's own integrator, RK4:
  // Bullet then holds the state for collision detection and the next step).
  // Lazily: the Bullet transform and velocities are computed here, and given
  // to Bullet by Sync, which everything that reads Bullet's copy calls first
  // (ReadPose reads them as they are). A free-floating vehicle integrated by
  // RK4 alone never needs them in Bullet: no Bullet step, no broad phase.
  void WritePose(const Eigen::Vector3d& p_ned, const Eigen::Matrix3d& R_ned_frd, const Vector6d& nu);
  // Puts a pose WritePose left pending into Bullet (the calls WritePose made
  // before it was lazy, in the same order: the same Bullet state).
  void Sync() const;
  // Make the coming Bullet step realise nu_dot (body FRD at the origin), given
  // the current nu.
  void ApplyAcceleration(const Vector6d& nu_dot, const Vector6d& nu);

  // No contact response with other bodies (<physics contacts="false">):
  // Bullet still detects overlaps, its solver ignores them.
  void DisableContacts();

  // Constrain to surge, sway and yaw (world horizontal plane) for the planar mode.
  void MakePlanar();
  // Planar mode, after each Bullet step: puts the base frame back on its plane
  // (height and level attitude of MakePlanar's time) and removes the
  // out-of-plane velocities. Bullet's linear and angular factors alone are not
  // enough: with a yawed, anisotropic inertia its world inverse inertia couples
  // a yaw torque into roll and pitch rates once the body is tilted by round-off,
  // and that tilt grows exponentially (1e-13 rad to 0.3 rad in 170 s for MEDUSA).
  void ProjectPlanar();

  // The body's dynamic state in Bullet (centre-of-mass transform, velocities
  // and the interpolation copies Bullet keeps): exactly what a later step
  // reads. LoadState returns false on a truncated buffer.
  void SaveState(StateWriter& out) const;
  bool LoadState(StateReader& in);

  double mass() const { return mass_; }
  const Eigen::Vector3d& cog_frd() const { return r_g_frd_; }
  const Eigen::Matrix3d& inertia_cog_frd() const { return inertia_cog_frd_; }
  btRigidBody* body() {
    Sync();
    return body_.get();
  }

 private:
  btDiscreteDynamicsWorld* world_;
  std::vector<std::unique_ptr<btCollisionShape>> children_;
  std::unique_ptr<btCompoundShape> compound_;
  std::unique_ptr<btRigidBody> body_;
  // The centre-of-mass transform and velocities (ENU) of the body: Bullet's,
  // or WritePose's while they are pending.
  const btTransform& ComTransform() const { return pending_ ? pending_T_ : body_->getWorldTransform(); }
  const btVector3& LinearVelocity() const { return pending_ ? pending_v_ : body_->getLinearVelocity(); }
  const btVector3& AngularVelocity() const { return pending_ ? pending_w_ : body_->getAngularVelocity(); }

  Eigen::Isometry3d T_com_base_;  // base_link pose in the principal CoM frame
  Eigen::Isometry3d T_base_com_;  // T_com_base_.inverse(), formed once
  mutable bool pending_ = false;  // WritePose's pose is not in Bullet yet
  btTransform pending_T_;
  btVector3 pending_v_, pending_w_;
  bool planar_ = false;
  double planar_height_ = 0.0;    // base_link z (ENU) held by the planar mode
  double mass_;
  Eigen::Vector3d r_g_frd_;
  Eigen::Matrix3d inertia_cog_frd_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_RIGID_BODY_H_
