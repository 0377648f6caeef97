// aguiar: eq. 2.2 at hand-computed states (both error shapings, general
// epsilon), its reference derivatives, the Lyapunov property on the kinematic
// model; then closed loops on a planar BlueROV2 with the pid inner loop: a
// line from an offset start, a circle against a predicted steady state, and
// the star path without section chattering.
#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "controllers/aguiar/aguiar_law.h"
#include "controllers/path_common/generators.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using aguiar::Gains;
using aguiar::Law;
using aguiar::Output;
using aguiar::Shaping;
using path::Vec2;
constexpr double kPi = path::kPi;

// The state of the hand computation: vehicle at (1, 2), heading 30 deg,
// (u, v) = (0.2, 0.05), r = 0.1; the target at (0, 1) on an arc of curvature
// 0.2 heading 0.3 rad; v_d = 0.3, gamma_dot = 0.25.
aguiar::Vehicle HandVehicle() { return {Vec2(1, 2), kPi / 6, Vec2(0.2, 0.05), 0.1}; }
aguiar::Target HandTarget() {
  aguiar::Target t;
  t.pd = Vec2(0, 1);
  t.pd1 = Vec2(std::cos(0.3), std::sin(0.3));
  t.pd2 = 0.2 * Vec2(-std::sin(0.3), std::cos(0.3));
  t.vd = 0.3;
  t.gamma_dot = 0.25;
  return t;
}

TEST(AguiarLaw, Eq22ByHandWithTheStacksGains) {
  // epsilon = (-1, 0): Delta = I. With c, s = cos, sin 30 deg:
  //   e = (c + s + 1, c - s)        (R^T (1, 1) - epsilon)
  //   R^T p_d' = (cos(30 deg - 0.3), sin(0.3 - 30 deg))
  //   u_d = 0.3 cos(pi/6 - 0.3) - 0.5 e_x,  r_d = 0.3 sin(0.3 - pi/6) - 0.5 e_y
  //   gamma_ddot = -0.5 (0.25 - 0.3) + e . R^T p_d'
  const Output o = Law(Gains{}, HandVehicle(), HandTarget());
  EXPECT_NEAR(o.e.x(), 2.3660254037844384, 1e-15);
  EXPECT_NEAR(o.e.y(), 0.36602540378443876, 1e-15);
  EXPECT_NEAR(o.u, -0.890480970269515, 1e-12);
  EXPECT_NEAR(o.r, -0.24953477337095606, 1e-12);
  EXPECT_NEAR(o.gamma_ddot, 2.250962467862626, 1e-12);
  // The same from the formulas, term by term.
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  EXPECT_NEAR(o.u, 0.3 * std::cos(kPi / 6 - 0.3) - 0.5 * (c + s + 1), 1e-15);
  EXPECT_NEAR(o.r, 0.3 * std::sin(0.3 - kPi / 6) - 0.5 * (c - s), 1e-15);
}

TEST(AguiarLaw, Eq22ByHandGeneralEpsilonAndTanh) {
  // epsilon = (-0.8, 0.3): Delta = [1 0.3; 0 0.8], Delta_bar = [1 -0.375; 0 1.25].
  Gains g;
  g.epsilon = Vec2(-0.8, 0.3);
  g.shaping = Shaping::kTanh;
  const Output o = Law(g, HandVehicle(), HandTarget());
  EXPECT_NEAR(o.u, -0.15719055024563813, 1e-12);
  EXPECT_NEAR(o.r, -0.12435860690314188, 1e-12);
  EXPECT_NEAR(o.gamma_ddot, 2.1224633849262267, 1e-12);  // the raw error, not tanh, as in the stack
  const Eigen::Matrix2d Db = aguiar::DeltaBar(g.epsilon);
  EXPECT_NEAR(Db(0, 0), 1.0, 1e-15);
  EXPECT_NEAR(Db(0, 1), -0.375, 1e-15);
  EXPECT_NEAR(Db(1, 0), 0.0, 1e-15);
  EXPECT_NEAR(Db(1, 1), 1.25, 1e-15);
  EXPECT_NEAR((Db * aguiar::DeltaMatrix(g.epsilon) - Eigen::Matrix2d::Identity()).norm(), 0.0, 1e-15);
  EXPECT_THROW(aguiar::DeltaBar(Vec2(0, 1)), std::invalid_argument);
}

TEST(AguiarLaw, SignsOnAStraightLine) {
  // Heading north on a northbound line, 2 m to starboard: turn to port
  // (r_d < 0). On the line exactly 1 m behind the target (the controlled
  // point q = p + 1 m is on it): no error, u_d = v_d. Level with the target
  // (q 1 m ahead of it): slow down, and the target speeds up.
  aguiar::Target t;
  t.vd = 0.3;
  t.gamma_dot = 0.3;
  Output o = Law(Gains{}, {Vec2(0, 2), 0, Vec2(0.3, 0), 0}, t);
  EXPECT_LT(o.r, 0.0);
  EXPECT_NEAR(o.r, -0.5 * 2, 1e-15);
  o = Law(Gains{}, {Vec2(-1, 0), 0, Vec2(0.3, 0), 0}, t);  // q = p + (1, 0) is on the target
  EXPECT_NEAR(o.e.norm(), 0.0, 1e-15);
  EXPECT_NEAR(o.u, 0.3, 1e-15);
  EXPECT_NEAR(o.r, 0.0, 1e-15);
  EXPECT_NEAR(o.gamma_ddot, 0.0, 1e-15);
  o = Law(Gains{}, {Vec2(0, 0), 0, Vec2(0.3, 0), 0}, t);
  EXPECT_LT(o.u, 0.3);
  EXPECT_GT(o.gamma_ddot, 0.0);
}

// Kinematic motion with constant (u, v, r) from the hand state, the target
// moving along its arc at gamma_dot: u_d_dot and r_d_dot are the time
// derivatives of u_d and r_d (central differences).
TEST(AguiarLaw, ReferenceDerivativesAreTheTimeDerivatives) {
  const aguiar::Vehicle x0 = HandVehicle();
  const aguiar::Target t0 = HandTarget();
  const path::Section arc(t0.pd, 0.3, 50.0, 0.2);
  for (Shaping sh : {Shaping::kLinear, Shaping::kTanh}) {
    Gains g;
    g.epsilon = Vec2(-0.8, 0.3);
    g.shaping = sh;
    const auto at = [&](double t) {
      aguiar::Vehicle x = x0;
      x.yaw = x0.yaw + x0.r * t;
      const auto prim = [&](double psi) -> Vec2 {  // integral of R(psi) nu dpsi / r
        return Vec2(std::sin(psi) * x0.nu.x() + std::cos(psi) * x0.nu.y(),
                    -std::cos(psi) * x0.nu.x() + std::sin(psi) * x0.nu.y()) / x0.r;
      };
      x.p = x0.p + prim(x.yaw) - prim(x0.yaw);
      aguiar::Target tt = t0;
      const double s = t0.gamma_dot * t;
      tt.pd = arc.Position(s);
      tt.pd1 = arc.Tangent(s);
      tt.pd2 = arc.SecondDerivative(s);
      return Law(g, x, tt);
    };
    const double h = 1e-5;
    const Output o = at(0);
    EXPECT_NEAR(o.u_dot, (at(h).u - at(-h).u) / (2 * h), 1e-9);
    EXPECT_NEAR(o.r_dot, (at(h).r - at(-h).r) / (2 * h), 1e-9);
    EXPECT_GT(std::fabs(o.u_dot) + std::fabs(o.r_dot), 1e-3);  // not trivially zero
  }
}

// The kinematic closed loop of the design (u = u_d, r = r_d, v = 0) on a
// circle: V = |e|^2/2 + e_gamma^2/2 has V_dot = -e'K e - k_gamma e_gamma^2
// (linear shaping), so V decreases monotonically to 0.
TEST(AguiarLaw, LyapunovFunctionDecreasesOnTheKinematicModel) {
  const path::Section circle = path::Section::Arc(Vec2(0, 0), 5.0, 0.0, 200.0);  // many laps, one section
  const Gains g;
  using State = Eigen::Matrix<double, 5, 1>;  // x y psi gamma gamma_dot
  const double vd = 0.3;
  const auto eval = [&](const State& s, Output* out) {
    aguiar::Target t;
    t.pd = circle.Position(s[3]);
    t.pd1 = circle.Tangent(s[3]);
    t.pd2 = circle.SecondDerivative(s[3]);
    t.vd = vd;
    t.gamma_dot = s[4];
    aguiar::Vehicle x{Vec2(s[0], s[1]), s[2], Vec2::Zero(), 0.0};
    Output o = Law(g, x, t);  // u, r do not depend on nu, r
    if (out) *out = o;
    State d;
    d << o.u * std::cos(s[2]), o.u * std::sin(s[2]), o.r, s[4], o.gamma_ddot;
    return d;
  };
  const auto V = [&](const State& s) {
    Output o;
    eval(s, &o);
    return 0.5 * o.e.squaredNorm() + 0.5 * (s[4] - vd) * (s[4] - vd);
  };
  State s;
  s << -3.0, 2.0, 1.0, 0.0, 0.0;  // inside the circle, pointing somewhere else
  const double dt = 0.01;
  double v_prev = V(s), v0 = v_prev;
  for (int k = 0; k < 6000; ++k) {
    if (k % 500 == 0) {  // the identity V_dot = -e'K e - k_gamma e_gamma^2
      const double h = 1e-6;
      const State d = eval(s, nullptr);
      const double vdot = (V(s + h * d) - V(s - h * d)) / (2 * h);
      Output o;
      eval(s, &o);
      const double pred = -0.5 * o.e.squaredNorm() - 0.5 * (s[4] - vd) * (s[4] - vd);
      ASSERT_NEAR(vdot, pred, 1e-6 * std::max(1.0, std::fabs(pred))) << "t = " << k * dt;
    }
    const State k1 = eval(s, nullptr), k2 = eval(s + 0.5 * dt * k1, nullptr), k3 = eval(s + 0.5 * dt * k2, nullptr),
                k4 = eval(s + dt * k3, nullptr);
    s += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double v = V(s);
    ASSERT_LE(v, v_prev + 1e-12) << "t = " << (k + 1) * dt;
    v_prev = v;
  }
  EXPECT_LT(v_prev, 1e-8 * v0);
  // Converged: the vehicle is on the circle, 1 m behind the target, at v_d.
  // The point 1 m ahead along the heading is on the circle and the heading is
  // tangent to the vehicle's own circle: rho^2 + 1 = 25.
  EXPECT_NEAR(Vec2(s[0], s[1]).norm(), std::sqrt(24.0), 1e-4);
  EXPECT_NEAR(s[4], vd, 1e-5);
}

// ------------------------------------------------------------ closed loop

struct Trace {
  std::vector<double> t, cte, gamma;
  std::vector<std::array<double, 12>> state;
  std::map<std::string, double> metrics;
};

std::string PlanarWorld(const std::string& guidance, const std::string& pose, double duration,
                        const std::string& rpy = "0 0 0") {
  char d[32];
  std::snprintf(d, sizeof d, "%g", duration);
  return std::string("<world name=\"aguiar\">\n<physics step=\"0.001\" duration=\"") + d +
         "\"/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\" mode=\"planar\">\n"
         "<pose xyz=\"" + pose + "\" rpy=\"" + rpy + "\"/>\n<plugin file=\"hydrodynamics\"/>\n" + guidance +
         "\n<plugin file=\"pid\" rate=\"10\" dofs=\"u v yaw\">\n"
         "  <surge kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
         "  <sway kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
         "  <yaw kp=\"1.146\" kd=\"0.859\"/>\n"
         "</plugin>\n</vehicle>\n</world>\n";
}

Trace RunPlanar(const std::string& xml) {
  auto b = testing::BuildWorld(xml);
  Trace r;
  uint64_t k = 0;
  bool more = true;
  while (more) {
    more = b.sim->Step();
    if (k++ % 100 != 0) continue;
    std::array<double, 12> s;
    for (int i = 0; i < 12; ++i) s[i] = b.sim->state(0)[i];
    r.state.push_back(s);
    r.t.push_back(b.sim->time() - b.sim->spec().step);
    r.cte.push_back(b.sim->signal(0, "cte")[0]);
    r.gamma.push_back(b.sim->signal(0, "gamma")[0]);
  }
  r.metrics = b.sim->metrics().at("rov").at("aguiar");
  return r;
}

double MaxAbs(const Trace& r, double from, double to = 1e9) {
  double m = 0;
  for (size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= from && r.t[k] <= to) m = std::max(m, std::fabs(r.cte[k]));
  return m;
}

TEST(AguiarWorld, ConvergesToTheLineFromAnOffsetStart) {
  // 3 m to port, at rest. The kinematic loop alone would bring e_y to 0 with
  // the time constant 1/K_p = 2 s; the yaw loop (0.96 rad/s, damping 0.57)
  // cannot follow that, so the vehicle overshoots the line once and then
  // settles. On a straight line nothing holds it off in the end: |cte| -> 0.
  const Trace r = RunPlanar(PlanarWorld(
      "<plugin file=\"aguiar\" rate=\"10\"><path><line start=\"0 0\" end=\"40 0\"/></path><speed u=\"0.3\"/></plugin>",
      "0 -3 2", 90));
  EXPECT_NEAR(r.cte[0], -3.0, 1e-12);
  const double after = MaxAbs(r, 60.0);
  std::printf("[ measured ] Aguiar line: max |cte| after approach %.4f m (approach %.1f s), after 60 s %.2e m\n",
              r.metrics.at("max_abs_cte_after_approach"), r.metrics.at("approach_time"), after);
  EXPECT_LT(r.metrics.at("approach_time"), 15.0);
  EXPECT_LT(r.metrics.at("max_abs_cte_after_approach"), 0.3);
  EXPECT_LT(after, 0.01);
  EXPECT_LT(std::fabs(r.cte.back()), 2e-3);
  // The virtual target runs at v_d once converged, 1 m ahead of the vehicle.
  EXPECT_NEAR(r.gamma.back() - r.state.back()[FATHOM_X], 1.0, 0.02);
}

// Steady circular motion of the planar BlueROV2 (thesis eq. 3.16 with
// Table 3.3) under the PID loops and a guidance law, solved by Newton's
// method: the prediction the closed-loop run must meet.
struct PlanarModel {
  double mu = 11.5 + 27.08, mv = 11.5 + 25.95, Xu = 1.17, Xuu = 46.27, Yv = 1.17, Yvv = 46.27, Nr = 0.5, Nrr = 1.0;
  // Force the thesis-stack PID (kp 10, kff 52) commands for a velocity loop.
  static double PidForce(double ref, double x) { return 52.0 * std::fabs(ref) * ref + 10.0 * (ref - x); }
};

template <int N>
Eigen::Matrix<double, N, 1> Newton(const std::function<Eigen::Matrix<double, N, 1>(const Eigen::Matrix<double, N, 1>&)>& f,
                                   Eigen::Matrix<double, N, 1> x) {
  for (int it = 0; it < 60; ++it) {
    const Eigen::Matrix<double, N, 1> fx = f(x);
    Eigen::Matrix<double, N, N> J;
    for (int j = 0; j < N; ++j) {
      Eigen::Matrix<double, N, 1> dx = Eigen::Matrix<double, N, 1>::Zero();
      dx[j] = 1e-7;
      J.col(j) = (f(x + dx) - fx) / 1e-7;
    }
    x -= J.partialPivLu().solve(fx);
  }
  return x;
}

TEST(AguiarWorld, CircleSettlesOnThePredictedSteadyState) {
  // Clockwise circle of 5 m at 0.3 m/s; the vehicle starts at the centre.
  // Steady state (theta = 0 without loss of generality): the vehicle at
  // radius rho, course tangent, heading beta off the course, angular rate w,
  // the target phi ahead on the path (gamma_dot = w R). Unknowns rho, beta,
  // w, phi; equations: r_d = w (the integrated heading reference turns with
  // the vehicle), gamma_ddot = 0, and the surge and sway force balances with
  // the PID forces (sway reference 0). The yaw balance only sets the heading
  // error of the yaw loop. cte = R - rho (clockwise: inside is starboard, +).
  const double R = 5.0, U = 0.3;
  const PlanarModel m;
  const Gains g;
  using V4 = Eigen::Matrix<double, 4, 1>;
  const auto residual = [&](const V4& x) {
    const double rho = x[0], beta = x[1], w = x[2], phi = x[3];
    const double psi = kPi / 2 + beta;  // at theta = 0 (north of the centre) the course is east
    const double V = w * rho, u = V * std::cos(beta), v = -V * std::sin(beta);
    aguiar::Target t;
    t.pd = R * Vec2(std::cos(phi), std::sin(phi));
    t.pd1 = Vec2(-std::sin(phi), std::cos(phi));
    t.pd2 = -Vec2(std::cos(phi), std::sin(phi)) / R;
    t.vd = U;
    t.gamma_dot = w * R;
    const Output o = Law(g, {Vec2(rho, 0), psi, Vec2(u, v), w}, t);
    V4 res;
    res << o.r - w, o.gamma_ddot, -m.mv * v * w + (m.Xu + m.Xuu * std::fabs(u)) * u - PlanarModel::PidForce(o.u, u),
        m.mu * u * w + (m.Yv + m.Yvv * std::fabs(v)) * v - PlanarModel::PidForce(0.0, v);
    return res;
  };
  V4 x0;
  x0 << 4.9, 0.0, U / R, 0.2;
  const V4 ss = Newton<4>(residual, x0);
  ASSERT_LT(residual(ss).norm(), 1e-12);
  const double cte_pred = R - ss[0];
  const Trace r = RunPlanar(PlanarWorld(
      "<plugin file=\"aguiar\" rate=\"10\"><path><circle center=\"0 0\" radius=\"5\" laps=\"3\"/></path>"
      "<speed u=\"0.3\"/></plugin>",
      "0 0 2", 250));
  // Steady from about 100 s (measured: the transient is over well before).
  double lo = 1e9, hi = -1e9;
  for (size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= 120 && r.t[k] <= 230) {
      lo = std::min(lo, r.cte[k]);
      hi = std::max(hi, r.cte[k]);
    }
  std::printf("[ measured ] Aguiar circle 0.3 m/s: cte in [%.5f, %.5f] m, predicted %.5f m "
              "(rho %.4f, beta %.4f rad, w %.5f rad/s, phi %.4f rad); max after approach %.4f m\n",
              lo, hi, cte_pred, ss[0], ss[1], ss[2], ss[3], r.metrics.at("max_abs_cte_after_approach"));
  // The discrete loops (10 Hz, zero-order hold) and Bullet's integrator are
  // all that separates the run from the continuous steady state.
  EXPECT_NEAR(lo, cte_pred, 1e-3);
  EXPECT_NEAR(hi, cte_pred, 1e-3);
  EXPECT_EQ(r.metrics.at("section_switches"), 2.0);  // three laps
  EXPECT_EQ(r.metrics.at("ref_section_switches"), 2.0);
}

TEST(AguiarWorld, StarPathCompletesWithoutSectionChattering) {
  // Thesis §5.2.4 / Fig. 5.16 at 0.3 m/s (radius 10 m here): five legs, four
  // 144-degree corners; the vehicle starts on corner 1 heading along leg 1.
  // Each tracker switches exactly four times: any back-and-forth at a corner
  // would add two.
  const double heading = std::atan2(10 * std::sin(0.8 * kPi), 10 * std::cos(0.8 * kPi) - 10);
  const Trace r = RunPlanar(PlanarWorld(
      "<plugin file=\"aguiar\" rate=\"10\"><path><star center=\"0 0\" radius=\"10\"/></path><speed u=\"0.3\"/></plugin>",
      "10 0 2", 360, "0 0 " + std::to_string(heading)));
  // gamma does step back a little after a corner (the vehicle, still turning,
  // is behind the target's new leg): by less than the 0.5 m band, so the
  // reference never returns to the old leg.
  double top = 0, back = 0;
  for (double g : r.gamma) {
    top = std::max(top, g);
    back = std::max(back, top - g);
  }
  std::printf("[ measured ] Aguiar star 0.3 m/s: max |cte| after approach %.3f m, rms %.3f m, completed %.3f at "
              "%.1f s; largest step back of gamma %.4f m\n",
              r.metrics.at("max_abs_cte_after_approach"), r.metrics.at("rms_cte_after_approach"),
              r.metrics.at("path_completed"), r.metrics.at("completion_time"), back);
  EXPECT_EQ(r.metrics.at("section_switches"), 4.0);
  EXPECT_EQ(r.metrics.at("ref_section_switches"), 4.0);
  EXPECT_LT(back, 0.5);
  EXPECT_GT(r.metrics.at("path_completed"), 0.95);
  // The corners: the vehicle overshoots each 144-degree turn; bounded by the
  // turning circle of the yaw loop at 0.3 m/s (measured ~0.9 m).
  EXPECT_LT(r.metrics.at("max_abs_cte_after_approach"), 1.2);
  EXPECT_GT(r.metrics.at("max_abs_cte_after_approach"), 0.2);
}

TEST(AguiarConfig, BadValuesNameTheKey) {
  const auto error = [](const std::string& attrs) {
    try {
      testing::BuildWorld(PlanarWorld("<plugin file=\"aguiar\" " + attrs +
                                          "><path><circle radius=\"5\"/></path><speed u=\"1\"/></plugin>",
                                      "0 0 2", 1));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(error("epsilon=\"0 1\"").find("eps1 != 0"), std::string::npos);
  EXPECT_NE(error("kp=\"0.5 -1\"").find("'kp'"), std::string::npos);
  EXPECT_NE(error("error_shaping=\"atan\"").find("linear or tanh"), std::string::npos);
  EXPECT_NE(error("k_gamma=\"0\"").find("k_gamma"), std::string::npos);
  EXPECT_EQ(error("error_shaping=\"tanh\" epsilon=\"-0.5 0.1\""), "");
}

}  // namespace
}  // namespace fathom
