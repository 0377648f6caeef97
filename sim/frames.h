// The one place where the physics convention (Bullet/URDF: world ENU, body FLU)
// meets the marine convention everything else uses (world NED, body FRD).
// Both changes of axes are proper rotations (det +1), so vectors and angular
// velocities (pseudovectors) transform the same way.
#ifndef FATHOM_SIM_FRAMES_H_
#define FATHOM_SIM_FRAMES_H_

#include <Eigen/Dense>

namespace fathom::frames {

// p_NED = kNedFromEnu * p_ENU (and back: the matrix is its own inverse).
inline const Eigen::Matrix3d& NedFromEnu() {
  static const Eigen::Matrix3d m = (Eigen::Matrix3d() << 0, 1, 0, 1, 0, 0, 0, 0, -1).finished();
  return m;
}
// v_FRD = FrdFromFlu * v_FLU (its own inverse too).
inline const Eigen::Matrix3d& FrdFromFlu() {
  static const Eigen::Matrix3d m = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return m;
}

inline Eigen::Vector3d EnuToNed(const Eigen::Vector3d& v_enu) { return NedFromEnu() * v_enu; }
inline Eigen::Vector3d NedToEnu(const Eigen::Vector3d& v_ned) { return NedFromEnu() * v_ned; }
inline Eigen::Vector3d FluToFrd(const Eigen::Vector3d& v_flu) { return FrdFromFlu() * v_flu; }
inline Eigen::Vector3d FrdToFlu(const Eigen::Vector3d& v_frd) { return FrdFromFlu() * v_frd; }

// Body attitude: R_NED_FRD (FRD body -> NED world) from R_ENU_FLU and back.
inline Eigen::Matrix3d NedFrdFromEnuFlu(const Eigen::Matrix3d& R_enu_flu) {
  return NedFromEnu() * R_enu_flu * FrdFromFlu();
}
inline Eigen::Matrix3d EnuFluFromNedFrd(const Eigen::Matrix3d& R_ned_frd) {
  return NedFromEnu() * R_ned_frd * FrdFromFlu();
}

// ZYX Euler angles (roll phi, pitch theta, yaw psi), R = Rz(psi) Ry(theta) Rx(phi).
Eigen::Matrix3d RotationFromRpy(double roll, double pitch, double yaw);
// Inverse of RotationFromRpy; yaw and roll in (-pi, pi], pitch in [-pi/2, pi/2].
Eigen::Vector3d RpyFromRotation(const Eigen::Matrix3d& R);
// The rotation of a unit quaternion given as (w, x, y, z) (normalised here).
inline Eigen::Matrix3d RotationFromQuaternion(const Eigen::Vector4d& wxyz) {
  return Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
}

// Wrap an angle to (-pi, pi].
double WrapAngle(double a);

}  // namespace fathom::frames

#endif  // FATHOM_SIM_FRAMES_H_
