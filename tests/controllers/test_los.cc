// los: eq. 2.1 at hand-computed states, its rate, the look-ahead along the
// path; then closed loops on a planar BlueROV2 with the pid inner loop.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "controllers/los/los_law.h"
#include "controllers/path_common/generators.h"
#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using path::Path;
using path::PointTracker;
using path::Projection;
using path::Vec2;
constexpr double kPi = path::kPi;

// ------------------------------------------------------------ the law

TEST(LosLaw, Eq21IsTheFourQuadrantAngleToThePoint) {
  EXPECT_DOUBLE_EQ(los::LosHeading(Vec2(1, 2), Vec2(4, 6)), std::atan2(4.0, 3.0));
  EXPECT_DOUBLE_EQ(los::LosHeading(Vec2(0, 0), Vec2(0, 5)), kPi / 2);  // due east
  EXPECT_DOUBLE_EQ(los::LosHeading(Vec2(0, 0), Vec2(-1, -1)), -3 * kPi / 4);  // behind, to port
  EXPECT_DOUBLE_EQ(los::LosHeading(Vec2(2, 0), Vec2(-3, 0)), kPi);
}

TEST(LosLaw, StraightLineLookAheadAndRateByHand) {
  // A northbound line; the vehicle 3 m to port (west) of it, level with x = 0.
  Path line;
  line.Append(path::Section::Line(Vec2(-10, 0), Vec2(50, 0)));
  PointTracker tr;
  const Vec2 p(0, -3), p_dot(0.3, 0.1);
  const Projection proj = tr.Update(line, p);
  EXPECT_DOUBLE_EQ(proj.along, 10.0);
  EXPECT_DOUBLE_EQ(proj.nearest.cte, -3.0);
  const los::Output o = los::Guide(line, proj, p, p_dot, 2.0);
  EXPECT_DOUBLE_EQ(o.gamma_los, 12.0);
  EXPECT_NEAR(o.target.x(), 2.0, 1e-15);
  EXPECT_NEAR(o.target.y(), 0.0, 1e-15);
  EXPECT_NEAR(o.yaw, std::atan2(3.0, 2.0), 1e-15);
  // On a line eq. 2.1 is Fossen's pi_p - atan(cte / Delta).
  EXPECT_NEAR(o.yaw, 0.0 - std::atan(-3.0 / 2.0), 1e-15);
  // Rate: the point moves at (0.3, 0) (the projection's speed), the vehicle
  // at (0.3, 0.1): d = (2, 3), d_dot = (0, -0.1),
  // psi_dot = (2 * -0.1 - 3 * 0) / 13.
  EXPECT_NEAR(o.along_rate, 0.3, 1e-15);
  EXPECT_NEAR(o.yaw_rate, -0.2 / 13.0, 1e-15);
}

// The rate is the derivative of the heading along a motion (central
// differences), on an arc where the projection speed has the 1/(1 - kappa cte)
// factor, and across the look-ahead point's move onto the next section.
TEST(LosLaw, RateIsTheTimeDerivativeOnArcsAndAcrossCorners) {
  const Path circle = path::Circle(Vec2(0, 0), 5.0);
  const Path corner = path::Waypoints({Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)});
  struct Case {
    const Path* path;
    Vec2 p0, v;
  };
  const std::vector<Case> cases = {{&circle, Vec2(6 * std::cos(0.2), 6 * std::sin(0.2)), Vec2(-0.1, 0.35)},
                                   {&circle, Vec2(4 * std::cos(1.0), 4 * std::sin(1.0)), Vec2(-0.3, 0.05)},
                                   {&corner, Vec2(8.5, 0.7), Vec2(0.3, -0.05)}};
  for (const Case& c : cases) {
    const auto heading_at = [&](double t) {
      PointTracker tr;
      const Vec2 p = c.p0 + c.v * t;
      return los::Guide(*c.path, tr.Update(*c.path, p), p, c.v, 2.0);
    };
    const double h = 1e-5;
    const los::Output o = heading_at(0);
    const double fd = path::WrapAngle(heading_at(h).yaw - heading_at(-h).yaw) / (2 * h);
    EXPECT_NEAR(o.yaw_rate, fd, 1e-8) << c.p0.transpose();
  }
  // On the circle from outside (cte = -1 m): the projection moves at
  // t.v / (1 - kappa cte) = t.v / 1.2.
  PointTracker tr;
  const Vec2 p = cases[0].p0;
  const Projection proj = tr.Update(circle, p);
  EXPECT_NEAR(proj.nearest.cte, -1.0, 1e-14);
  EXPECT_NEAR(proj.along, 1.0, 1e-14);
  EXPECT_NEAR(los::Guide(circle, proj, p, cases[0].v, 2.0).along_rate, proj.tangent.dot(cases[0].v) / 1.2, 1e-15);
}

TEST(LosLaw, LookAheadFollowsThePathRoundCornersAndStopsAtTheEnd) {
  const Path corner = path::Waypoints({Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)});
  PointTracker tr;
  const Vec2 p(9, 0);
  const los::Output o = los::Guide(corner, tr.Update(corner, p), p, Vec2(0.3, 0), 2.0);
  EXPECT_NEAR(o.target.x(), 10.0, 1e-15);  // one metre into the second leg
  EXPECT_NEAR(o.target.y(), 1.0, 1e-15);
  EXPECT_NEAR(o.yaw, kPi / 4, 1e-15);
  PointTracker t2;
  const Vec2 q(10, 9.5);
  for (double s = 0; s <= 19.5; s += 0.5) t2.Update(corner, corner.Position(s));
  const los::Output e = los::Guide(corner, t2.Update(corner, q), q, Vec2(0, 0.3), 2.0);
  EXPECT_DOUBLE_EQ(e.gamma_los, 20.0);  // held at the end
  EXPECT_NEAR(e.target.y(), 10.0, 1e-14);
  EXPECT_NEAR(e.yaw, kPi / 2, 1e-15);
  EXPECT_NEAR(e.yaw_rate, 0.0, 1e-15);  // the end point does not move; the vehicle heads straight at it
}

// ------------------------------------------------------------ closed loop

struct Trace {
  std::vector<double> t, cte, along;
  std::vector<std::array<double, 12>> state;
  std::map<std::string, double> metrics;
  std::vector<std::string> columns;
  int path_xy_size = 0;
};

// A planar BlueROV2 (thesis eq. 3.16) with hydrodynamics, `guidance` and the
// thesis stack's PID gains (VEHICLES.md) on u, v, yaw at 10 Hz.
std::string PlanarWorld(const std::string& guidance, const std::string& pose, double duration) {
  char d[32];
  std::snprintf(d, sizeof d, "%g", duration);
  return std::string("<world name=\"los\">\n<physics step=\"0.001\" duration=\"") + d +
         "\"/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\" mode=\"planar\">\n"
         "<pose xyz=\"" + pose + "\"/>\n<plugin file=\"hydrodynamics\"/>\n" + guidance +
         "\n<plugin file=\"pid\" rate=\"10\" dofs=\"u v yaw\">\n"
         "  <surge kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
         "  <sway kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
         "  <yaw kp=\"1.146\" kd=\"0.859\"/>\n"
         "</plugin>\n</vehicle>\n</world>\n";
}

Trace RunPlanar(const std::string& xml, const std::string& plugin = "los") {
  auto b = testing::BuildWorld(xml);
  Trace r;
  r.columns = b.sim->log_columns(0);
  r.path_xy_size = b.sim->signal_size(0, "path_xy");
  uint64_t k = 0;
  bool more = true;
  while (more) {
    more = b.sim->Step();
    if (k++ % 100 != 0) continue;  // after each 10 Hz update
    std::array<double, 12> s;
    for (int i = 0; i < 12; ++i) s[i] = b.sim->state(0)[i];
    r.state.push_back(s);
    r.t.push_back(b.sim->time() - b.sim->spec().step);
    r.cte.push_back(b.sim->signal(0, "cte")[0]);
    r.along.push_back(b.sim->signal(0, "gamma")[0]);
  }
  r.metrics = b.sim->metrics().at("rov").at(plugin);
  return r;
}

double MaxAbs(const Trace& r, double from, double to = 1e9) {
  double m = 0;
  for (size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= from && r.t[k] <= to) m = std::max(m, std::fabs(r.cte[k]));
  return m;
}

TEST(LosWorld, ConvergesToTheLineFromAnOffsetStart) {
  // 3 m to port of a northbound line, at rest, heading north. Near the line
  // LOS gives cte_dot = -U sin(atan(cte/Delta)) ~ -(U/Delta) cte: a time
  // constant Delta/U = 6.7 s, slowed a little by the yaw loop (natural
  // frequency sqrt(kp/m_r) = 0.96 rad/s, damping 0.57: a small overshoot).
  // Prediction: it crosses the line once, comes back within 5 % of the
  // offset, and by 60 s (> 6 time constants after the crossing) |cte| < 1 cm;
  // on a straight line without current nothing holds it off: it goes to 0.
  const Trace r = RunPlanar(PlanarWorld(
      "<plugin file=\"los\" rate=\"10\" lookahead=\"2\"><path><line start=\"0 0\" end=\"40 0\"/></path>"
      "<speed u=\"0.3\"/></plugin>",
      "0 -3 2", 90));
  EXPECT_NEAR(r.cte[0], -3.0, 1e-12) << "port of the path: negative";
  size_t cross = 0;
  while (cross < r.cte.size() && r.cte[cross] < 0) ++cross;
  ASSERT_LT(cross, r.cte.size());
  const double t_cross = r.t[cross];
  double overshoot = 0;
  for (size_t k = cross; k < r.cte.size(); ++k) overshoot = std::max(overshoot, r.cte[k]);
  const double late = MaxAbs(r, 60.0);
  std::printf("[ measured ] LOS line: crossing at %.1f s, overshoot %.4f m, max |cte| after 60 s %.2e m, "
              "metrics max %.4f rms %.4f approach %.1f s\n",
              t_cross, overshoot, late, r.metrics.at("max_abs_cte_after_approach"),
              r.metrics.at("rms_cte_after_approach"), r.metrics.at("approach_time"));
  EXPECT_GT(t_cross, 10.0);
  EXPECT_LT(t_cross, 30.0);
  EXPECT_LT(overshoot, 0.15);
  EXPECT_GT(overshoot, 0.0);
  EXPECT_LT(late, 0.01);
  EXPECT_LT(std::fabs(r.cte.back()), 1e-3);
  EXPECT_NEAR(r.state.back()[FATHOM_YAW], 0.0, 1e-3);
  // The metrics agree with the trace: after the approach the worst is the overshoot.
  EXPECT_NEAR(r.metrics.at("max_abs_cte_after_approach"), std::max(overshoot, 0.1), 0.01);
  EXPECT_EQ(r.metrics.at("section_switches"), 0.0);
  EXPECT_NEAR(r.metrics.at("path_completed"), r.along.back() / 40.0, 0.01);
  // Renderer signals: the 40 m line every 0.2 m = 201 points.
  EXPECT_EQ(r.path_xy_size, 2 * 201);
  for (const char* c : {"cte", "gamma", "along_track", "section", "g_ref_u", "g_ref_yaw", "g_ref_r"})
    EXPECT_NE(std::find(r.columns.begin(), r.columns.end(), c), r.columns.end()) << c;
}

TEST(LosWorld, FollowsTheWaypointsRoundTheCornerAndStops) {
  const Trace r = RunPlanar(PlanarWorld(
      "<plugin file=\"los\" rate=\"10\"><path><waypoints points=\"0 0  10 0  10 10\"/></path>"
      "<speed u=\"0.3\"/></plugin>",
      "0 0 2", 100));
  // 20 m at ~0.3 m/s: done in about 70 s; then u_d = 0.
  EXPECT_EQ(r.metrics.at("section_switches"), 1.0);
  EXPECT_EQ(r.metrics.at("path_completed"), 1.0);
  EXPECT_GT(r.metrics.at("completion_time"), 60.0);
  EXPECT_LT(r.metrics.at("completion_time"), 75.0);
  // The corner is cut inside (look-ahead 2 m): the largest error is there.
  // The turn starts when the look-ahead point passes the corner, 2 m before
  // it, and ends 2 m after it; the tangent arc of such a cut (radius 2 m)
  // comes R (1 - cos 45 deg) = 0.59 m off the legs, and the real turn, which
  // starts late (yaw-loop lag), stays inside that.
  std::printf("[ measured ] LOS corner: max |cte| %.3f m\n", r.metrics.at("max_abs_cte_after_approach"));
  EXPECT_LT(r.metrics.at("max_abs_cte_after_approach"), 0.6);
  EXPECT_GT(r.metrics.at("max_abs_cte_after_approach"), 0.05);
  EXPECT_LT(std::fabs(r.state.back()[FATHOM_U]), 0.01) << "stopped at the end";
}

TEST(LosConfig, BadValuesNameTheKey) {
  const auto error = [](const std::string& guidance) {
    try {
      testing::BuildWorld(PlanarWorld(guidance, "0 0 2", 1));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  std::string m = error("<plugin file=\"los\" lookahead=\"0\"><path><circle radius=\"5\"/></path><speed u=\"1\"/></plugin>");
  EXPECT_NE(m.find("lookahead"), std::string::npos) << m;
  m = error("<plugin file=\"los\"><speed u=\"1\"/></plugin>");
  EXPECT_NE(m.find("no path"), std::string::npos) << m;
  m = error("<plugin file=\"los\"><path><circle radius=\"5\"/></path></plugin>");
  EXPECT_NE(m.find("<speed u="), std::string::npos) << m;
  m = error("<plugin file=\"los\"><path><circle radus=\"5\"/></path><speed u=\"1\"/></plugin>");
  EXPECT_NE(m.find("did you mean 'path.circle.radius'"), std::string::npos) << m;
  m = error("<plugin file=\"los\"><path><lawnmower turn_radius=\"9\"/></path><speed u=\"1\"/></plugin>");
  EXPECT_NE(m.find("path.lawnmower.turn_radius"), std::string::npos) << m;
  EXPECT_NE(m.find("world.world:6"), std::string::npos) << m;
}

}  // namespace
}  // namespace fathom
