// references: schedule values and derivatives, and the plugin on the bus.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "controllers/references/reference_schedule.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using references::ReferenceSchedule;

TEST(ReferenceSchedule, StepsHoldUntilTheNextAndKeepUnnamedVariables) {
  ReferenceSchedule s;
  references::Step a, b;
  a.at = 0;
  a.set[FATHOM_U] = a.set[FATHOM_Z] = true;
  a.value[FATHOM_U] = 0.3;
  a.value[FATHOM_Z] = 2.0;
  b.at = 10;
  b.set[FATHOM_U] = true;
  b.value[FATHOM_U] = 0.5;
  s.AddStep(b);  // out of order on purpose
  s.AddStep(a);
  double r[12], rd[12];
  s.Evaluate(9.999, r, rd);
  EXPECT_EQ(r[FATHOM_U], 0.3);
  EXPECT_EQ(r[FATHOM_Z], 2.0);
  s.Evaluate(10.0, r, rd);
  EXPECT_EQ(r[FATHOM_U], 0.5);
  EXPECT_EQ(r[FATHOM_Z], 2.0);
  for (double x : rd) EXPECT_EQ(x, 0.0);
}

TEST(ReferenceSchedule, SineAddsValueAndDerivativeAndYawWraps) {
  ReferenceSchedule s;
  references::Step a;
  a.set[FATHOM_YAW] = true;
  a.value[FATHOM_YAW] = 3.0;
  s.AddStep(a);
  references::Sine sn;
  sn.var = FATHOM_YAW;
  sn.from = 1.0;
  sn.amplitude = 0.5;
  sn.frequency = 0.25;
  s.AddSine(sn);
  double r[12], rd[12];
  s.Evaluate(2.0, r, rd);  // 3 + 0.5 sin(pi/2) = 3.5 -> wrapped to 3.5 - 2 pi
  EXPECT_NEAR(r[FATHOM_YAW], 3.5 - 2 * M_PI, 1e-15);
  EXPECT_NEAR(rd[FATHOM_YAW], 0.5 * 2 * M_PI * 0.25 * std::cos(M_PI / 2), 1e-15);
  s.Evaluate(1.0, r, rd);
  EXPECT_NEAR(rd[FATHOM_YAW], 0.5 * 2 * M_PI * 0.25, 1e-15);
  EXPECT_NEAR(r[FATHOM_YAW], 3.0, 1e-15);
}

// E1's schedule: psi_d = 1.5 cos(0.4 t) (a sine with phase pi/2), NED velocity (0.2, 0.2).
ReferenceSchedule E1Schedule(bool measured) {
  ReferenceSchedule s;
  references::Sine sn;
  sn.var = FATHOM_YAW;
  sn.amplitude = 1.5;
  sn.frequency = 0.4 / (2 * M_PI);
  sn.phase = M_PI / 2;
  s.AddSine(sn);
  references::InertialVelocity iv;
  iv.xdot = 0.2;
  iv.ydot = 0.2;
  iv.from = 1.0;
  iv.to = 50.0;
  iv.measured_heading = measured;
  s.AddInertialVelocity(iv);
  return s;
}

TEST(InertialVelocity, Eq313WithTheReferenceHeadingMatchesHandValues) {
  const ReferenceSchedule s = E1Schedule(false);
  EXPECT_TRUE(s.Named()[FATHOM_U] && s.Named()[FATHOM_V] && s.Named()[FATHOM_YAW]);
  EXPECT_FALSE(s.Named()[FATHOM_W] || s.Named()[FATHOM_X]);
  for (double t : {1.0, 2.5, 7.0, 13.3}) {
    const double psi = 1.5 * std::cos(0.4 * t), r = -0.6 * std::sin(0.4 * t);
    const double u = 0.2 * std::cos(psi) + 0.2 * std::sin(psi), v = -0.2 * std::sin(psi) + 0.2 * std::cos(psi);
    double ref[12], rd[12];
    s.Evaluate(t, ref, rd);
    EXPECT_NEAR(ref[FATHOM_U], u, 1e-12) << t;
    EXPECT_NEAR(ref[FATHOM_V], v, 1e-12) << t;
    EXPECT_NEAR(rd[FATHOM_U], r * v, 1e-12) << t;
    EXPECT_NEAR(rd[FATHOM_V], -r * u, 1e-12) << t;
    // Back to NED (eq. 3.12) with psi: exactly the commanded (0.2, 0.2).
    EXPECT_NEAR(u * std::cos(psi) - v * std::sin(psi), 0.2, 1e-12);
    EXPECT_NEAR(ref[FATHOM_U] * std::cos(psi) - ref[FATHOM_V] * std::sin(psi), 0.2, 1e-12);
    EXPECT_NEAR(ref[FATHOM_U] * std::sin(psi) + ref[FATHOM_V] * std::cos(psi), 0.2, 1e-12);
  }
  // t = 0 is before `from`: u, v are 0 (no step names them); at t = 50 it has ended.
  double ref[12], rd[12];
  s.Evaluate(0.5, ref, rd);
  EXPECT_EQ(ref[FATHOM_U], 0.0);
  EXPECT_EQ(rd[FATHOM_V], 0.0);
  s.Evaluate(50.0, ref, rd);
  EXPECT_EQ(ref[FATHOM_V], 0.0);
  // A concrete number: t = 1, psi = 1.5 cos 0.4 = 1.381594..., u = 0.2 (cos + sin).
  s.Evaluate(1.0, ref, rd);
  EXPECT_NEAR(ref[FATHOM_U], 0.2 * (std::cos(1.5 * std::cos(0.4)) + std::sin(1.5 * std::cos(0.4))), 1e-15);
  EXPECT_NEAR(ref[FATHOM_U], 0.2340464158, 1e-9);  // 0.2 (0.18807798 + 0.98215410)
  EXPECT_NEAR(ref[FATHOM_V], 0.2 * (0.1880779807 - 0.9821540985), 1e-9);
}

TEST(InertialVelocity, DerivativesMatchFiniteDifferences) {
  const ReferenceSchedule s = E1Schedule(false);
  const double h = 1e-5;
  for (double t : {1.5, 4.0, 9.9, 20.0, 33.0}) {
    double rp[12], rm[12], r0[12], d[12];
    s.Evaluate(t + h, rp, d);
    s.Evaluate(t - h, rm, d);
    s.Evaluate(t, r0, d);
    EXPECT_NEAR(d[FATHOM_U], (rp[FATHOM_U] - rm[FATHOM_U]) / (2 * h), 1e-7) << t;
    EXPECT_NEAR(d[FATHOM_V], (rp[FATHOM_V] - rm[FATHOM_V]) / (2 * h), 1e-7) << t;
    EXPECT_GT(std::abs(d[FATHOM_U]) + std::abs(d[FATHOM_V]), 1e-3) << t;  // not trivially 0
  }
}

TEST(InertialVelocity, MeasuredHeadingUsesTheGivenYawAndRate) {
  const ReferenceSchedule s = E1Schedule(true);
  double ref[12], rd[12];
  s.Evaluate(3.0, ref, rd, 0.0, 0.0, /*meas_yaw=*/-0.7, /*meas_r=*/0.3);
  const double u = 0.2 * std::cos(-0.7) + 0.2 * std::sin(-0.7), v = -0.2 * std::sin(-0.7) + 0.2 * std::cos(-0.7);
  EXPECT_NEAR(ref[FATHOM_U], u, 1e-12);
  EXPECT_NEAR(ref[FATHOM_V], v, 1e-12);
  EXPECT_NEAR(rd[FATHOM_U], 0.3 * v, 1e-12);
  EXPECT_NEAR(rd[FATHOM_V], -0.3 * u, 1e-12);
  EXPECT_NEAR(ref[FATHOM_YAW], 1.5 * std::cos(1.2), 1e-12);  // the yaw reference is unchanged
}

TEST(InertialVelocity, UsesTheBusYawWhenNoSegmentNamesIt) {
  ReferenceSchedule s;
  references::InertialVelocity iv;
  iv.xdot = 0.3;
  s.AddInertialVelocity(iv);
  EXPECT_FALSE(s.Named()[FATHOM_YAW]);
  double ref[12], rd[12];
  s.Evaluate(2.0, ref, rd, /*bus_yaw=*/M_PI / 2, /*bus_yaw_dot=*/0.1);
  EXPECT_NEAR(ref[FATHOM_U], 0.0, 1e-15);
  EXPECT_NEAR(ref[FATHOM_V], -0.3, 1e-15);  // heading east, moving north = sliding to port
  EXPECT_NEAR(rd[FATHOM_U], 0.1 * -0.3, 1e-15);
  EXPECT_NEAR(rd[FATHOM_V], 0.0, 1e-15);
}

// Closed loop: planar MEDUSA, improved SMC (Table 5.2), the E1 references.
// After convergence its NED velocity (eq. 3.12 from the true u, v, yaw) is (0.2, 0.2).
TEST(ReferencesPlugin, MedusaTracksTheInertialVelocityReference) {
  for (const char* heading : {"reference", "measured"}) {
    auto b = testing::BuildWorld(std::string(R"(<world name="r"><physics step="0.001" duration="60"/>
      <vehicle name="medusa" model="@MODELS@/medusa/medusa.urdf" mode="planar">
        <pose xyz="0 0 0.5" rpy="0 0 0"/>
        <plugin file="state_sensor" rate="10"><power all="1e-6"/></plugin>
        <plugin file="references" rate="10">
          <step at="0" yaw="0"/>
          <sine var="yaw" amplitude="1.5" frequency="0.063661977236758134" phase="1.5707963267948966"/>
          <inertial_velocity xdot="0.2" ydot="0.2" heading=")") + heading + R"("/>
        </plugin>
        <plugin file="smc_improved" rate="10" dofs="u v yaw" vehicle="medusa">
          <surge lambda="0.5" epsilon="0.02" k_c="15" mu="0.2"/>
          <sway lambda="0.5" epsilon="0.02" k_c="15" mu="0.2"/>
          <yaw lambda="0.5" epsilon="0.3" k_c="15" mu="0.8"/>
        </plugin>
        <plugin file="static_allocation" rows="X Y N"/>
        <plugin file="thrusters" command="thrust"/>
        <plugin file="hydrodynamics"/>
      </vehicle></world>)");
    double max_err = 0.0, sum_x = 0.0, sum_y = 0.0, sum_e2 = 0.0;
    int n = 0;
    for (int i = 0; i < 40000; ++i) {
      b.sim->Step();
      if (i < 15000 || i % 100 != 0) continue;
      const double* x = b.sim->signal(0, "state");
      const double c = std::cos(x[FATHOM_YAW]), s = std::sin(x[FATHOM_YAW]);
      const double xd = x[FATHOM_U] * c - x[FATHOM_V] * s, yd = x[FATHOM_U] * s + x[FATHOM_V] * c;
      max_err = std::max(max_err, std::hypot(xd - 0.2, yd - 0.2));
      sum_e2 += (xd - 0.2) * (xd - 0.2) + (yd - 0.2) * (yd - 0.2);
      sum_x += xd;
      sum_y += yd;
      ++n;
    }
    const double rms = std::sqrt(sum_e2 / n);
    std::printf("heading=%s: NED velocity error over 15-40 s: max %.4f, RMS %.4f m/s, mean (%.4f, %.4f)\n",
                heading, max_err, rms, sum_x / n, sum_y / n);
    // The body-frame approximation u_d = v_d = 0.2 would be off by up to 2 * 0.28 sin(1.5 / 2) = 0.38 m/s.
    EXPECT_LT(max_err, 0.06) << heading;
    EXPECT_LT(rms, 0.025) << heading;
    EXPECT_NEAR(sum_x / n, 0.2, 0.005) << heading;
    EXPECT_NEAR(sum_y / n, 0.2, 0.005) << heading;
    // The yaw swings by +-1.5 rad, so body-frame u_d, v_d really vary: the ref on the bus is eq. 3.13.
    const double* ref = b.sim->signal(0, "ref");
    EXPECT_NEAR(ref[FATHOM_U] * std::cos(ref[FATHOM_YAW]) - ref[FATHOM_V] * std::sin(ref[FATHOM_YAW]), 0.2,
                heading == std::string("reference") ? 1e-12 : 0.05);
  }
}

TEST(ReferencesPlugin, WritesTheBusAndRejectsEmptySteps) {
  auto b = testing::BuildWorld(R"(<world name="r"><physics step="0.001" duration="1"/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="references" rate="10"><step at="0" u="0.3" yaw="-1"/><step at="0.5" u="0.6"/></plugin>
    </vehicle></world>)");
  for (int i = 0; i < 600; ++i) b.sim->Step();
  EXPECT_EQ(b.sim->signal(0, "ref")[FATHOM_U], 0.6);
  EXPECT_EQ(b.sim->signal(0, "ref")[FATHOM_YAW], -1.0);
  // Variables no segment names are left to others: write one, it stays.
  const_cast<double*>(b.sim->signal(0, "ref"))[FATHOM_Z] = 7.0;
  for (int i = 0; i < 200; ++i) b.sim->Step();
  EXPECT_EQ(b.sim->signal(0, "ref")[FATHOM_Z], 7.0);
  try {
    testing::BuildWorld(R"(<world name="r"><physics step="0.001" duration="1"/>
      <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
        <plugin file="references"><step at="3"/></plugin>
      </vehicle></world>)");
    FAIL();
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("sets no reference"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace fathom
