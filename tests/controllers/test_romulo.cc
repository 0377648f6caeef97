// romulo: eq. 2.3 at hand-computed states, the speed clamp, the reference
// derivatives, the facing yaw and its rate, the Lyapunov property for any
// heading; then closed loops on a planar BlueROV2 with the pid inner loop:
// the circle inspection mission of §5.2.4 (facing the centre) against a
// predicted steady state at 0.3 and 1.0 m/s, and a line from an offset start.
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

#include "controllers/path_common/generators.h"
#include "controllers/romulo/romulo_law.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using path::Vec2;
using romulo::Gains;
using romulo::Law;
using romulo::Output;
constexpr double kPi = path::kPi;

romulo::Vehicle HandVehicle() { return {Vec2(1, 2), kPi / 6, Vec2(0.2, 0.05), 0.1}; }
romulo::Target HandTarget() {
  romulo::Target t;
  t.pd = Vec2(0, 1);
  t.pd1 = Vec2(std::cos(0.3), std::sin(0.3));
  t.pd2 = 0.2 * Vec2(-std::sin(0.3), std::cos(0.3));
  t.vd = 0.3;
  t.gamma_dot = 0.25;
  return t;
}

TEST(RomuloLaw, Eq23ByHand) {
  // e = R^T (1, 1) = (c + s, c - s); R^T p_d' = (cos(30 deg - 0.3), sin(0.3 - 30 deg));
  // u_d = 0.3 (R^T p_d')_x - 0.5 e_x, v_d = 0.3 (R^T p_d')_y - 0.5 e_y;
  // gamma_ddot = -0.2 (0.25 - 0.3) + e . R^T p_d'.
  const Output o = Law(Gains{}, HandVehicle(), HandTarget());
  EXPECT_NEAR(o.e.x(), 1.3660254037844386, 1e-15);
  EXPECT_NEAR(o.e.y(), 0.36602540378443876, 1e-15);
  EXPECT_NEAR(o.u, -0.3904809702695151, 1e-12);
  EXPECT_NEAR(o.v, -0.24953477337095606, 1e-12);
  EXPECT_NEAR(o.gamma_ddot, 1.2608566957869454, 1e-12);
  const double c = std::cos(kPi / 6), s = std::sin(kPi / 6);
  EXPECT_NEAR(o.u, 0.3 * std::cos(kPi / 6 - 0.3) - 0.5 * (c + s), 1e-15);
  EXPECT_NEAR(o.v, 0.3 * std::sin(0.3 - kPi / 6) - 0.5 * (c - s), 1e-15);
  // Anisotropic gains act per body axis.
  Gains g;
  g.kp = Vec2(0.5, 2.0);
  const Output o2 = Law(g, HandVehicle(), HandTarget());
  EXPECT_NEAR(o2.u, o.u, 1e-15);
  EXPECT_NEAR(o2.v, 0.3 * std::sin(0.3 - kPi / 6) - 2.0 * (c - s), 1e-15);
}

TEST(RomuloLaw, SignsAndTheSpeedClamp) {
  // Heading north on a northbound line, 2 m to starboard of the target: sway
  // to port at K_p * 2; level with the target and on the line: u_d = v_d.
  romulo::Target t;
  t.vd = 0.3;
  t.gamma_dot = 0.3;
  Output o = Law(Gains{}, {Vec2(0, 2), 0, Vec2(0.3, 0), 0}, t);
  EXPECT_NEAR(o.v, -1.0, 1e-15);
  EXPECT_NEAR(o.u, 0.3, 1e-15);
  // Facing east (yaw 90 deg) the same world error (2 m east of the target) is
  // 2 m ahead in body axes: surge back at K_p * 2; the path's direction
  // (north) is to port: sway at -v_d.
  o = Law(Gains{}, {Vec2(0, 2), kPi / 2, Vec2::Zero(), 0}, t);
  EXPECT_NEAR(o.u, -1.0, 1e-15);
  EXPECT_NEAR(o.v, -0.3, 1e-15);
  // The stack's clamp: |u_d|, |v_d| <= max_speed, derivatives 0 where clamped.
  Gains g;
  g.max_speed = 0.5;
  o = Law(g, {Vec2(0, 2), kPi / 2, Vec2::Zero(), 0}, t);
  EXPECT_EQ(o.u, -0.5);
  EXPECT_NEAR(o.v, -0.3, 1e-15);
  EXPECT_EQ(o.u_dot, 0.0);
}

TEST(RomuloLaw, ReferenceDerivativesAreTheTimeDerivatives) {
  const romulo::Vehicle x0 = HandVehicle();
  const romulo::Target t0 = HandTarget();
  const path::Section arc(t0.pd, 0.3, 50.0, 0.2);
  const auto at = [&](double t) {
    romulo::Vehicle x = x0;
    x.yaw = x0.yaw + x0.r * t;
    const auto prim = [&](double psi) -> Vec2 {
      return Vec2(std::sin(psi) * x0.nu.x() + std::cos(psi) * x0.nu.y(),
                  -std::cos(psi) * x0.nu.x() + std::sin(psi) * x0.nu.y()) / x0.r;
    };
    x.p = x0.p + prim(x.yaw) - prim(x0.yaw);
    romulo::Target tt = t0;
    tt.pd = arc.Position(t0.gamma_dot * t);
    tt.pd1 = arc.Tangent(t0.gamma_dot * t);
    tt.pd2 = arc.SecondDerivative(t0.gamma_dot * t);
    return Law(Gains{}, x, tt);
  };
  const double h = 1e-5;
  const Output o = at(0);
  EXPECT_NEAR(o.u_dot, (at(h).u - at(-h).u) / (2 * h), 1e-9);
  EXPECT_NEAR(o.v_dot, (at(h).v - at(-h).v) / (2 * h), 1e-9);
  EXPECT_GT(std::fabs(o.u_dot) + std::fabs(o.v_dot), 1e-3);
}

TEST(RomuloLaw, FacingYawAndItsRate) {
  // From (1, 2) the origin is at atan2(-2, -1); moving at (0.3, 0.1):
  // d = (-1, -2), d_dot = (-0.3, -0.1), rate = (-1 * -0.1 - -2 * -0.3) / 5 = -0.1.
  EXPECT_DOUBLE_EQ(romulo::FaceYaw(Vec2(1, 2), Vec2(0, 0)), std::atan2(-2.0, -1.0));
  EXPECT_NEAR(romulo::FaceYawRate(Vec2(1, 2), Vec2(0, 0), Vec2(0.3, 0.1)), -0.1, 1e-15);
  const double h = 1e-6;
  const Vec2 p(3, -1), c(0.5, 0.2), pd(-0.2, 0.4);
  const double fd = (romulo::FaceYaw(p + h * pd, c) - romulo::FaceYaw(p - h * pd, c)) / (2 * h);
  EXPECT_NEAR(romulo::FaceYawRate(p, c, pd), fd, 1e-9);
  // Moving round the point on a circle of radius 5 at 0.3 m/s clockwise: 0.06 rad/s.
  EXPECT_NEAR(romulo::FaceYawRate(Vec2(5, 0), Vec2(0, 0), Vec2(0, 0.3)), 0.06, 1e-15);
}

// Kinematic closed loop (u, v) = (u_d, v_d) with the heading doing anything
// (here spinning at 0.3 rad/s): V = |e|^2/2 + e_gamma^2/2 decreases, with
// V_dot = -e'K e - k_gamma e_gamma^2, whatever the heading.
TEST(RomuloLaw, LyapunovFunctionDecreasesForAnyHeading) {
  const path::Section circle = path::Section::Arc(Vec2(0, 0), 5.0, 0.0, 200.0);
  const Gains g;
  const double vd = 0.3, spin = 0.3;
  using State = Eigen::Matrix<double, 5, 1>;  // x y psi gamma gamma_dot
  const auto eval = [&](const State& s, Output* out) {
    romulo::Target t;
    t.pd = circle.Position(s[3]);
    t.pd1 = circle.Tangent(s[3]);
    t.pd2 = circle.SecondDerivative(s[3]);
    t.vd = vd;
    t.gamma_dot = s[4];
    const Output o = Law(g, {Vec2(s[0], s[1]), s[2], Vec2::Zero(), spin}, t);
    if (out) *out = o;
    const double c = std::cos(s[2]), sn = std::sin(s[2]);
    State d;
    d << c * o.u - sn * o.v, sn * o.u + c * o.v, spin, s[4], o.gamma_ddot;
    return d;
  };
  const auto V = [&](const State& s) {
    Output o;
    eval(s, &o);
    return 0.5 * o.e.squaredNorm() + 0.5 * (s[4] - vd) * (s[4] - vd);
  };
  State s;
  s << 0.0, 0.0, 0.0, 0.0, 0.0;  // at the centre
  const double dt = 0.01;
  double v_prev = V(s), v0 = v_prev;
  for (int k = 0; k < 8000; ++k) {
    if (k % 500 == 0) {
      const double h = 1e-6;
      const State d = eval(s, nullptr);
      Output o;
      eval(s, &o);
      const double pred = -0.5 * o.e.squaredNorm() - 0.2 * (s[4] - vd) * (s[4] - vd);
      ASSERT_NEAR((V(s + h * d) - V(s - h * d)) / (2 * h), pred, 1e-6 * std::max(1.0, std::fabs(pred)));
    }
    const State k1 = eval(s, nullptr), k2 = eval(s + 0.5 * dt * k1, nullptr), k3 = eval(s + 0.5 * dt * k2, nullptr),
                k4 = eval(s + dt * k3, nullptr);
    s += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
    const double v = V(s);
    ASSERT_LE(v, v_prev + 1e-12) << "t = " << (k + 1) * dt;
    v_prev = v;
  }
  EXPECT_LT(v_prev, 1e-8 * v0);
  EXPECT_NEAR(Vec2(s[0], s[1]).norm(), 5.0, 1e-4);  // on the circle, on the target
}

// ------------------------------------------------------------ closed loop

struct Trace {
  std::vector<double> t, cte, ref_yaw;
  std::vector<std::array<double, 12>> state;
  std::map<std::string, double> metrics;
};

std::string PlanarWorld(const std::string& guidance, const std::string& pose, double duration) {
  char d[32];
  std::snprintf(d, sizeof d, "%g", duration);
  return std::string("<world name=\"romulo\">\n<physics step=\"0.001\" duration=\"") + d +
         "\"/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\" mode=\"planar\">\n"
         "<pose xyz=\"" + pose + "\"/>\n<plugin file=\"hydrodynamics\"/>\n" + guidance +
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
    r.ref_yaw.push_back(b.sim->signal(0, FATHOM_SIG_REF)[FATHOM_YAW]);
  }
  r.metrics = b.sim->metrics().at("rov").at("romulo");
  return r;
}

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

// Steady circular motion facing the centre (the §5.2.4 inspection mission):
// the planar BlueROV2 (eq. 3.16, Table 3.3) at radius rho and angular rate w,
// its heading delta off the centre, the target phi ahead on the path. Four
// equations: gamma_ddot = 0 and the surge, sway and yaw balances with the
// PID forces (kp 10, kff 52 on u and v; kp 1.146 on yaw, whose D term is 0
// at a constant error). Returns (rho, w, delta, phi).
Eigen::Vector4d FacingSteadyState(double R, double U) {
  double U_now = U;
  const double mu = 11.5 + 27.08, mv = 11.5 + 25.95;
  const auto pid = [](double ref, double x) { return 52.0 * std::fabs(ref) * ref + 10.0 * (ref - x); };
  const auto residual = [&](const Eigen::Vector4d& x) {
    const double rho = x[0], w = x[1], delta = x[2], phi = x[3];
    const double psi = kPi + delta;  // at (rho, 0): the centre is due south (pi)
    const double V = w * rho, u = -V * std::sin(delta), v = -V * std::cos(delta);
    romulo::Target t;
    t.pd = R * Vec2(std::cos(phi), std::sin(phi));
    t.pd1 = Vec2(-std::sin(phi), std::cos(phi));
    t.pd2 = -Vec2(std::cos(phi), std::sin(phi)) / R;
    t.vd = U_now;
    t.gamma_dot = w * R;
    const Output o = Law(Gains{}, {Vec2(rho, 0), psi, Vec2(u, v), w}, t);
    Eigen::Vector4d res;
    res << o.gamma_ddot, -mv * v * w + (1.17 + 46.27 * std::fabs(u)) * u - pid(o.u, u),
        mu * u * w + (1.17 + 46.27 * std::fabs(v)) * v - pid(o.v, v),
        -(mu - mv) * u * v + (0.5 + 1.0 * std::fabs(w)) * w - 1.146 * (-delta);
    return res;
  };
  // Continuation in the speed from 0.1 m/s (Newton from a nearby solution).
  Eigen::Vector4d ss(R, 0.1 / R, 0.0, 0.0);
  for (double u = 0.1; u < U + 1e-9; u = std::min(U, u + 0.05)) {
    U_now = u;
    ss = Newton<4>(residual, ss);
    if (u == U) break;
  }
  EXPECT_LT(residual(ss).norm(), 1e-12);
  return ss;
}

class RomuloCircle : public ::testing::TestWithParam<double> {};

TEST_P(RomuloCircle, FacingTheCentreSettlesOnThePredictedSteadyState) {
  const double U = GetParam(), R = 5.0;
  const Eigen::Vector4d ss = FacingSteadyState(R, U);
  const double cte_pred = R - ss[0];  // clockwise: inside is starboard, +
  const double laps = U < 0.5 ? 2 : 4, duration = laps * 2 * kPi * R / U - 5;
  char guidance[256];
  std::snprintf(guidance, sizeof guidance,
                "<plugin file=\"romulo\" rate=\"10\" yaw=\"face\"><path><circle center=\"0 0\" radius=\"5\" "
                "laps=\"%g\"/></path><speed u=\"%g\"/></plugin>",
                laps, U);
  const Trace r = RunPlanar(PlanarWorld(guidance, "0 0 2", duration));  // from the centre
  double lo = 1e9, hi = -1e9, yaw_err = 0;
  for (size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= 0.5 * duration) {
      lo = std::min(lo, r.cte[k]);
      hi = std::max(hi, r.cte[k]);
      yaw_err = std::max(yaw_err, std::fabs(path::WrapAngle(r.ref_yaw[k] - r.state[k][FATHOM_YAW])));
    }
  std::printf("[ measured ] Romulo circle %.1f m/s facing the centre: cte in [%.5f, %.5f] m, predicted %.5f m; "
              "heading %.4f rad off the centre (predicted %.4f); max |cte| after approach %.4f m, mean %.4f m\n",
              U, lo, hi, cte_pred, yaw_err, std::fabs(ss[2]), r.metrics.at("max_abs_cte_after_approach"),
              r.metrics.at("mean_abs_cte"));
  EXPECT_NEAR(lo, cte_pred, 2e-3);
  EXPECT_NEAR(hi, cte_pred, 2e-3);
  EXPECT_NEAR(yaw_err, std::fabs(ss[2]), 2e-3);
  EXPECT_LT(cte_pred, 0.0) << "outside the circle: the PID needs an error to pull the vehicle round";
  EXPECT_EQ(r.metrics.at("section_switches"), laps - 1);
}
INSTANTIATE_TEST_SUITE_P(Speeds, RomuloCircle, ::testing::Values(0.3, 1.0));

TEST(RomuloWorld, LineWithTangentYawFromAnOffsetStart) {
  // 3 m to port and heading 60 deg off the line: sway and surge close the
  // error at once (K_p = 0.5 1/s: a 2 s time constant with perfect velocity
  // loops), the tangent yaw turns the vehicle onto the line's heading.
  const Trace r = RunPlanar(
      "<world name=\"romulo\">\n<physics step=\"0.001\" duration=\"60\"/>\n"
      "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\" mode=\"planar\">\n"
      "<pose xyz=\"0 -3 2\" rpy=\"0 0 1.0472\"/>\n<plugin file=\"hydrodynamics\"/>\n"
      "<plugin file=\"romulo\" rate=\"10\"><path><line start=\"0 0\" end=\"40 0\"/></path><speed u=\"0.3\"/></plugin>\n"
      "<plugin file=\"pid\" rate=\"10\" dofs=\"u v yaw\">\n"
      "  <surge kp=\"10\" kff=\"52\" max_output=\"81\"/>\n  <sway kp=\"10\" kff=\"52\" max_output=\"81\"/>\n"
      "  <yaw kp=\"1.146\" kd=\"0.859\"/>\n</plugin>\n</vehicle>\n</world>\n");
  double late = 0;
  for (size_t k = 0; k < r.t.size(); ++k)
    if (r.t[k] >= 40) late = std::max(late, std::fabs(r.cte[k]));
  std::printf("[ measured ] Romulo line: approach %.1f s, max |cte| after %.4f m, after 40 s %.2e m\n",
              r.metrics.at("approach_time"), r.metrics.at("max_abs_cte_after_approach"), late);
  EXPECT_LT(r.metrics.at("approach_time"), 15.0);
  EXPECT_LT(late, 2e-3);
  EXPECT_NEAR(r.state.back()[FATHOM_YAW], 0.0, 1e-3);
  EXPECT_NEAR(r.ref_yaw.back(), 0.0, 1e-12);
}

TEST(RomuloConfig, YawModesAndErrors) {
  const auto error = [](const std::string& attrs, const std::string& path = "<circle radius=\"5\"/>") {
    try {
      testing::BuildWorld(PlanarWorld("<plugin file=\"romulo\" " + attrs + "><path>" + path +
                                          "</path><speed u=\"1\"/></plugin>",
                                      "0 0 2", 1));
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_EQ(error("yaw=\"face\""), "");
  EXPECT_NE(error("yaw=\"face\"", "<line end=\"10 0\" start=\"0 0\"/>").find("needs face="), std::string::npos);
  EXPECT_EQ(error("yaw=\"face\" face=\"3 3\"", "<line start=\"0 0\" end=\"10 0\"/>"), "");
  EXPECT_NE(error("face=\"3 3\"").find("is for yaw=\"face\""), std::string::npos);
  EXPECT_NE(error("yaw=\"fase\"").find("did you mean 'face'"), std::string::npos);
  EXPECT_NE(error("max_speed=\"0\"").find("max_speed"), std::string::npos);
  // yaw="none" writes no yaw and logs no g_ref_yaw.
  auto b = testing::BuildWorld(PlanarWorld(
      "<plugin file=\"romulo\" yaw=\"none\"><path><circle radius=\"5\"/></path><speed u=\"1\"/></plugin>", "0 0 2", 1));
  const std::vector<std::string> cols = b.sim->log_columns(0);
  EXPECT_EQ(std::find(cols.begin(), cols.end(), "g_ref_yaw"), cols.end());
  EXPECT_NE(std::find(cols.begin(), cols.end(), "g_ref_v"), cols.end());
}

}  // namespace
}  // namespace fathom
