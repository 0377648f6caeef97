// The vehicle's pose for drawing: the one place the renderer reads the NED/FRD
// state. The render world is the NED frame itself (render/camera.h).
#ifndef FATHOM_RENDER_POSE_H_
#define FATHOM_RENDER_POSE_H_

#include <fathom/signals.h>

#include <Eigen/Geometry>

#include "sim/frames.h"

namespace fathom::render {

// body FRD -> world NED, from a state-layout array (x y z roll pitch yaw ...).
inline Eigen::Isometry3d BodyPose(const double* state) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = frames::RotationFromRpy(state[FATHOM_ROLL], state[FATHOM_PITCH], state[FATHOM_YAW]);
  T.translation() = Eigen::Vector3d(state[FATHOM_X], state[FATHOM_Y], state[FATHOM_Z]);
  return T;
}

}  // namespace fathom::render

#endif  // FATHOM_RENDER_POSE_H_
