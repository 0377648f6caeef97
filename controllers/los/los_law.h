// los — Line-of-Sight path following (thesis §2.1.2, eq. 2.1): steer toward a
// point of the path a look-ahead distance Delta ahead of the vehicle's
// projection on it, at the speed of the profile.
//
//   psi_los = atan2(y_los - y, x_los - x)                               (2.1)
//
// (the four-quadrant tan^-1 of eq. 2.1), with, in NED (x north, y east):
//   (x, y)          the vehicle's measured position ("state_meas")
//   gamma_p         its along-track progress: the nearest point of the current
//                   section (section_switcher.h PointTracker, hysteresis)
//   (x_los, y_los)  = p(min(gamma_p + Delta, L)): the point Delta further
//                   along the path itself (so it may lie on the next section
//                   and the vehicle starts its turn before a corner; on a
//                   straight line this is the classic look-ahead point on the
//                   line and psi_los = pi_p - atan(cte / Delta))
//   u_d             the speed profile at the vehicle's section (m/s)
// The rate of the line-of-sight angle (a feed-forward for the yaw loop):
//   psi_los_dot = (d_x d_dot_y - d_y d_dot_x) / |d|^2,   d = p_los - p,
//   d_dot = p'(gamma_p + Delta) gamma_p_dot - R(psi) (u, v),
//   gamma_p_dot = t . p_dot / (1 - kappa cte)    (the nearest point's speed on a
//                 section of curvature kappa; 0 while it is held at a section end,
//                 and 0 for the look-ahead point once it is held at the path's end)
// (1 - kappa cte is kept >= 0.1, i.e. near an arc's centre the rate is damped).
//
// References written ("ref" / "ref_dot", state layout; the others are left
// alone, docs/controllers/guidance.md):
//   ref.u = u_d        ref_dot.u = 0
//   ref.yaw = psi_los (wrapped to (-pi, pi])   ref_dot.yaw = psi_los_dot
//   ref.r = psi_los_dot   (feed-forward for a yaw-rate loop; alone it is open
//                          loop in heading: prefer a <yaw> loop)
// Done: once the projection passes the end of the path, ref.u = 0,
// ref.r = ref_dot.yaw = 0 and the yaw reference is held.
//
// A small Delta converges fast and overshoots (the thesis: "a too small
// distance makes the vehicle go past the desired path"); with a perfect
// heading loop on a line, cte_dot = -U sin(atan(cte / Delta)), i.e. a time
// constant Delta / U near the line.
//
// Parameters (besides the mission's, mission_config.h):
//   lookahead   2 m    Delta (> 0)
//
//   <plugin file="los" rate="10">
//     <path><waypoints points="0 0  20 0  20 20"/></path>
//     <speed u="0.3"/>
//   </plugin>
//   <plugin file="pid" rate="10" dofs="u v yaw">
//     <surge kp="10" kff="52" max_output="81"/><sway kp="10" kff="52"/><yaw kp="1.146" kd="0.859"/>
//   </plugin>
//
// Pure math (Eigen only); tested in tests/controllers/test_los.cc.
#ifndef FATHOM_CONTROLLERS_LOS_LOS_LAW_H_
#define FATHOM_CONTROLLERS_LOS_LOS_LAW_H_

#include <algorithm>
#include <cmath>

#include "controllers/path_common/path.h"
#include "controllers/path_common/section_switcher.h"

namespace fathom::los {

using path::Vec2;

// Eq. 2.1.
inline double LosHeading(const Vec2& p, const Vec2& p_los) { return std::atan2(p_los.y() - p.y(), p_los.x() - p.x()); }

// d/dt of eq. 2.1 for the vehicle moving at p_dot and the point at p_los_dot.
inline double LosHeadingRate(const Vec2& p, const Vec2& p_los, const Vec2& p_dot, const Vec2& p_los_dot) {
  const Vec2 d = p_los - p, dd = p_los_dot - p_dot;
  const double n2 = d.squaredNorm();
  return n2 > 0.0 ? (d.x() * dd.y() - d.y() * dd.x()) / n2 : 0.0;
}

// Speed of the nearest point along a section of curvature kappa for a vehicle
// at signed distance cte moving at p_dot.
inline double AlongTrackRate(const Vec2& tangent, double curvature, double cte, const Vec2& p_dot) {
  return tangent.dot(p_dot) / std::max(1.0 - curvature * cte, 0.1);
}

struct Output {
  double gamma_los = 0.0;  // path parameter of the look-ahead point, m
  Vec2 target = Vec2::Zero();
  double yaw = 0.0;         // psi_los, (-pi, pi]
  double yaw_rate = 0.0;    // psi_los_dot
  double along_rate = 0.0;  // gamma_p_dot
};

inline Output Guide(const path::Path& path, const path::Projection& proj, const Vec2& p, const Vec2& p_dot,
                    double lookahead) {
  Output o;
  const double L = path.length();
  o.gamma_los = std::min(proj.along + lookahead, L);
  o.target = path.Position(o.gamma_los);
  o.along_rate = proj.held ? 0.0 : AlongTrackRate(proj.tangent, proj.curvature, proj.nearest.cte, p_dot);
  const Vec2 target_dot = o.gamma_los < L ? Vec2(path.Tangent(o.gamma_los) * o.along_rate) : Vec2(Vec2::Zero());
  o.yaw = path::WrapAngle(LosHeading(p, o.target));
  o.yaw_rate = LosHeadingRate(p, o.target, p_dot, target_dot);
  return o;
}

}  // namespace fathom::los

#endif  // FATHOM_CONTROLLERS_LOS_LOS_LAW_H_
