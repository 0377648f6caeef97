// What the path-following laws (Aguiar eq. 2.2, Romulo eq. 2.3) take: the
// measured planar vehicle and the path at the virtual target. NED, SI, rad.
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_GUIDANCE_STATE_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_GUIDANCE_STATE_H_

#include "path.h"

namespace fathom::path {

// Measured vehicle: NED position, yaw, body (u, v), yaw rate r.
struct PlanarVehicle {
  Vec2 p = Vec2::Zero();
  double yaw = 0.0;
  Vec2 nu = Vec2::Zero();  // (u, v)
  double r = 0.0;
};

// The path at the virtual target: p_d, p_d', p_d''; v_d, v_d_dot; gamma_dot.
struct TargetPoint {
  Vec2 pd = Vec2::Zero(), pd1 = Vec2(1.0, 0.0), pd2 = Vec2::Zero();
  double vd = 0.0, vd_dot = 0.0, gamma_dot = 0.0;
};

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_GUIDANCE_STATE_H_
