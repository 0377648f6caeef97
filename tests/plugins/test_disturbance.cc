// disturbance: shapes and frames (pure math), and the plugin in a world.
#include <gtest/gtest.h>

#include <fathom/math/fossen.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include "plugins/disturbance/disturbance_model.h"
#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using disturbance::Disturbance;
using disturbance::Vector6d;

using testing::Catch;

Vector6d V6(double a, double b, double c, double d, double e, double f) {
  Vector6d v;
  v << a, b, c, d, e, f;
  return v;
}

// ---------------------------------------------------------------- the model

TEST(DisturbanceModel, ConstantActsInTheHalfOpenWindow) {
  Disturbance d;
  d.from = 20.0;
  d.to = 40.0;
  d.wrench = V6(0, 0, 0, 0, 0, 1);
  EXPECT_EQ(disturbance::Evaluate(d, 19.999), Vector6d::Zero());
  EXPECT_EQ(disturbance::Evaluate(d, 20.0), d.wrench);
  EXPECT_EQ(disturbance::Evaluate(d, 39.999), d.wrench);
  EXPECT_EQ(disturbance::Evaluate(d, 40.0), Vector6d::Zero());
  // Round-off slack: a step time just below 20 s counts as 20 s.
  EXPECT_EQ(disturbance::Evaluate(d, std::nextafter(20.0, 0.0), 1e-9), d.wrench);
  EXPECT_EQ(disturbance::Evaluate(d, std::nextafter(40.0, 0.0), 1e-9), Vector6d::Zero());
}

TEST(DisturbanceModel, SineShape) {
  Disturbance d;
  d.shape = Disturbance::Shape::kSine;
  d.from = 1.0;
  d.to = 5.0;
  d.amplitude = V6(0, 3, 0, 0, 0, 2);
  d.offset = V6(0, 0, 0, 0, 0, 0.1);
  d.frequency = 0.5;
  d.phase = 0.3;
  EXPECT_NEAR(disturbance::Evaluate(d, 1.0)[5], 0.1 + 2 * std::sin(0.3), 1e-15);
  EXPECT_NEAR(disturbance::Evaluate(d, 2.0)[5], 0.1 + 2 * std::sin(M_PI + 0.3), 1e-15);  // half a period later
  EXPECT_NEAR(disturbance::Evaluate(d, 2.5)[1], 3 * std::sin(1.5 * M_PI + 0.3), 1e-15);
  EXPECT_EQ(disturbance::Evaluate(d, 2.5)[0], 0.0);
  EXPECT_EQ(disturbance::Evaluate(d, 5.0), Vector6d::Zero());  // the offset too stops at `to`
}

TEST(DisturbanceModel, WorldFrameRotatesForceAndMomentIntoBody) {
  Disturbance d;
  d.frame = Disturbance::Frame::kWorld;
  d.wrench = V6(10, 0, 0, 0, 0, 1);  // 10 N north, 1 N m about down
  // Facing east: north is port (-y); the NED z moment is the body z moment.
  Vector6d w = disturbance::BodyWrench(d, 0.0, 0, 0, M_PI / 2);
  EXPECT_TRUE(w.isApprox(V6(0, -10, 0, 0, 0, 1), 1e-15)) << w.transpose();
  // Rolled 90 degrees to starboard: body y points down, so the NED z moment is a pitch moment.
  w = disturbance::BodyWrench(d, 0.0, M_PI / 2, 0, 0);
  EXPECT_NEAR(w[3], 0.0, 1e-15);
  EXPECT_NEAR(w[4], 1.0, 1e-15);
  EXPECT_NEAR(w[5], 0.0, 1e-15);
  // General attitude: R^T on both halves, as Fossen's Rzyx.
  const Eigen::Matrix3d Rt = math::Rzyx(0.2, -0.5, 2.4).transpose();
  d.wrench = V6(1, 2, 3, -0.5, 0.25, 4);
  w = disturbance::BodyWrench(d, 0.0, 0.2, -0.5, 2.4);
  EXPECT_TRUE(w.head<3>().isApprox(Rt * d.wrench.head<3>(), 1e-15));
  EXPECT_TRUE(w.tail<3>().isApprox(Rt * d.wrench.tail<3>(), 1e-15));
  // Body frame ignores the attitude.
  d.frame = Disturbance::Frame::kBody;
  EXPECT_EQ(disturbance::BodyWrench(d, 0.0, 0.2, -0.5, 2.4), d.wrench);
}

// ---------------------------------------------------------------- in a world

std::string Rov(const std::string& name = "rov", const std::string& pose = "xyz=\"0 0 2\"") {
  return "<vehicle name=\"" + name + "\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n<pose " + pose +
         "/>\n</vehicle>\n";
}
std::string World(const std::string& body, const std::string& duration) {
  return "<world name=\"dist\" seed=\"1\">\n<physics step=\"0.001\" duration=\"" + duration + "\"/>\n" + body +
         "</world>\n";
}

struct Trace {
  std::vector<std::array<double, 12>> state;  // state read at the start of step k
  std::vector<std::array<double, 6>> wrench, tau, total;  // applied during step k
};
Trace RunTrace(const std::string& xml) {
  Trace tr;
  testing::RunWorld(xml, 1000000, [&](const Simulation& sim) {
    std::array<double, 12> s;
    std::array<double, 6> w, t, d;
    for (int i = 0; i < 12; ++i) s[i] = sim.state(0)[i];
    const double* tot = sim.signal(0, "disturbance");
    for (int i = 0; i < 6; ++i) {
      w[i] = sim.signal(0, FATHOM_SIG_WRENCH)[i];
      t[i] = sim.signal(0, FATHOM_SIG_TAU)[i];
      d[i] = tot ? tot[i] : NAN;
    }
    tr.state.push_back(s);
    tr.wrench.push_back(w);
    tr.tau.push_back(t);
    tr.total.push_back(d);
  });
  return tr;
}

TEST(DisturbancePlugin, ThesisYawTorqueActsExactlyFrom20To40Seconds) {
  // Thesis §5.2.4: 1 N m about z from 20 s to 40 s. No hydrodynamics: pure
  // rigid-body dynamics, r_dot = N / Izz, so r(40 s) = 1 N m * 20 s / 0.245 kg m^2.
  const Trace tr = RunTrace(World(
      Rov() + "<disturbance vehicle=\"rov\" frame=\"body\" from=\"20\" to=\"40\" wrench=\"0 0 0 0 0 1\"/>\n", "50"));
  ASSERT_EQ(tr.state.size(), 50001u);
  const double izz = 0.245, h = 0.001;
  for (size_t k = 0; k < 50000; ++k) {
    const bool on = k >= 20000 && k < 40000;
    ASSERT_EQ(tr.wrench[k][5], on ? 1.0 : 0.0) << "step " << k;
    for (int i = 0; i < 5; ++i) ASSERT_EQ(tr.wrench[k][i], 0.0);
    for (int i = 0; i < 6; ++i) ASSERT_EQ(tr.tau[k][i], 0.0) << "a disturbance is not commanded";
    ASSERT_EQ(tr.total[k][5], tr.wrench[k][5]);
  }
  EXPECT_EQ(tr.state[20000][FATHOM_R], 0.0);                            // nothing before 20 s
  EXPECT_NEAR(tr.state[20001][FATHOM_R] / (h / izz), 1.0, 1e-9);       // the first step at 20 s
  EXPECT_NEAR(tr.state[40000][FATHOM_R] / (20.0 / izz), 1.0, 1e-6);    // 81.63 rad/s at 40 s
  EXPECT_NEAR(tr.state[40001][FATHOM_R], tr.state[40000][FATHOM_R], 1e-9);  // off at 40 s
  EXPECT_NEAR(tr.state[50000][FATHOM_R] / (20.0 / izz), 1.0, 1e-6);
  EXPECT_NEAR(tr.state[30000][FATHOM_R] / (10.0 / izz), 1.0, 1e-6);    // linear in between
  // A pure yaw spin: nothing else moves.
  for (int i : {FATHOM_X, FATHOM_Y, FATHOM_Z, FATHOM_ROLL, FATHOM_PITCH, FATHOM_U, FATHOM_V, FATHOM_W, FATHOM_P,
                FATHOM_Q})
    EXPECT_NEAR(tr.state[50000][i], 0.0 + (i == FATHOM_Z ? 2.0 : 0.0), 1e-9) << i;
}

TEST(DisturbancePlugin, WorldFrameForceOnAYawedVehicleKeepsPointingNorth) {
  // Facing east (yaw 90 deg), 10 N north for 2 s from rest. World frame: the
  // vehicle moves north and the body-frame wrench is -10 N in sway; body
  // frame: the same numbers push it east.
  const std::string pose = "xyz=\"0 0 2\" rpy=\"0 0 1.5707963267948966\"";
  const Trace world =
      RunTrace(World(Rov("rov", pose) + "<disturbance frame=\"world\" to=\"2\" wrench=\"10 0 0 0 0 0\"/>\n", "2"));
  const Trace body =
      RunTrace(World(Rov("rov", pose) + "<disturbance frame=\"body\" to=\"2\" wrench=\"10 0 0 0 0 0\"/>\n", "2"));
  EXPECT_NEAR(world.wrench[100][0], 0.0, 1e-13);  // yaw is pi/2 to round-off
  EXPECT_NEAR(world.wrench[100][1], -10.0, 1e-13);
  EXPECT_EQ(body.wrench[100][0], 10.0);
  EXPECT_EQ(body.wrench[100][1], 0.0);
  // x = F T^2 / (2 m) = 1.739 m, exact with RK4 (semi-implicit Euler would
  // give * (1 + 1/N)).
  const double expected = 10.0 / 11.5 * 4.0 / 2.0;
  const auto& w = world.state.back();
  const auto& b = body.state.back();
  EXPECT_NEAR(w[FATHOM_X], expected, 1e-9);
  EXPECT_NEAR(w[FATHOM_Y], 0.0, 1e-9);
  EXPECT_NEAR(b[FATHOM_X], 0.0, 1e-9);
  EXPECT_NEAR(b[FATHOM_Y], expected, 1e-9);
}

TEST(DisturbancePlugin, WorldFrameFollowsTheAttitudeOfASpinningVehicle) {
  // A fixed NED force on a vehicle yawing at 0.5 rad/s: in body axes it turns
  // the other way, every step.
  const std::string xml = World(
      "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n<pose xyz=\"0 0 2\" "
      "rpy=\"0.1 0.2 0\"/>\n<velocity pqr=\"0 0 0.5\"/>\n</vehicle>\n"
      "<disturbance vehicle=\"rov\" frame=\"world\" wrench=\"0.3 -0.2 0.1 0.01 0.02 -0.03\"/>\n",
      "3");
  const Trace tr = RunTrace(xml);
  const Vector6d w_ned = V6(0.3, -0.2, 0.1, 0.01, 0.02, -0.03);
  for (size_t k = 0; k + 1 < tr.state.size(); ++k) {
    const auto& s = tr.state[k];
    const Eigen::Matrix3d Rt = math::Rzyx(s[3], s[4], s[5]).transpose();
    const Eigen::Vector3d f = Rt * w_ned.head<3>(), m = Rt * w_ned.tail<3>();
    for (int i = 0; i < 3; ++i) {
      ASSERT_NEAR(tr.wrench[k][i], f[i], 1e-15) << k;
      ASSERT_NEAR(tr.wrench[k][3 + i], m[i], 1e-15) << k;
    }
  }
  EXPECT_GT(std::fabs(tr.state.back()[FATHOM_YAW]), 0.5);  // it did turn
}

TEST(DisturbancePlugin, SineShapeEveryStep) {
  const Trace tr = RunTrace(World(Rov() + "<disturbance vehicle=\"rov\" from=\"1\" to=\"3\" amplitude=\"0 0 0 0 0 2\" "
                                          "frequency=\"0.5\" phase=\"0.3\" offset=\"0 0 0 0 0 0.1\"/>\n",
                                  "4"));
  for (size_t k = 0; k < 4000; ++k) {
    const double t = static_cast<double>(k) * 0.001;
    const double expected = (k >= 1000 && k < 3000) ? 0.1 + 2.0 * std::sin(2.0 * M_PI * 0.5 * (t - 1.0) + 0.3) : 0.0;
    ASSERT_NEAR(tr.wrench[k][5], expected, 1e-14) << "step " << k;
  }
  // Rigid body: r(3 s) = sum of N h / Izz.
  double impulse = 0;
  for (size_t k = 1000; k < 3000; ++k) impulse += tr.wrench[k][5] * 0.001;
  EXPECT_NEAR(tr.state[3000][FATHOM_R], impulse / 0.245, 1e-9);
}

TEST(DisturbancePlugin, SeveralDisturbancesAddUp) {
  const Trace tr = RunTrace(World(
      Rov() + "<disturbance vehicle=\"rov\" from=\"0.5\" to=\"1.5\" wrench=\"1 0 0 0 0 0.5\"/>\n"
              "<disturbance vehicle=\"rov\" from=\"1\" wrench=\"2 0 0 0 0 0\"/>\n"
              "<plugin file=\"disturbance\" vehicle=\"rov\" to=\"0.2\" wrench=\"0 0 -3 0 0 0\"/>\n",
      "2"));
  EXPECT_EQ(tr.wrench[100][2], -3.0);
  EXPECT_EQ(tr.wrench[100][0], 0.0);
  EXPECT_EQ(tr.wrench[700][0], 1.0);
  EXPECT_EQ(tr.wrench[1200][0], 3.0);
  EXPECT_EQ(tr.wrench[1200][5], 0.5);
  EXPECT_EQ(tr.wrench[1700][0], 2.0);
  EXPECT_EQ(tr.wrench[1700][5], 0.0);
  for (size_t k : {100, 700, 1200, 1700})
    for (int i = 0; i < 6; ++i) EXPECT_EQ(tr.total[k][i], tr.wrench[k][i]) << k;  // the logged sum
  auto b = testing::BuildWorld(World(Rov() + "<disturbance wrench=\"1 0 0 0 0 0\"/>\n", "1"));
  const auto cols = b.sim->log_columns(0);
  EXPECT_NE(std::find(cols.begin(), cols.end(), "dist_N"), cols.end());
}

TEST(DisturbancePlugin, InsideAVehicle) {
  const Trace tr = RunTrace(World(
      "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n<pose xyz=\"0 0 2\"/>\n"
      "<plugin file=\"disturbance\" from=\"0.1\" wrench=\"0 0 0 0 0 1\"/>\n</vehicle>\n",
      "1"));
  EXPECT_EQ(tr.wrench[50][5], 0.0);
  EXPECT_EQ(tr.wrench[150][5], 1.0);
}

TEST(DisturbancePlugin, ChoosesTheNamedVehicleAmongSeveral) {
  auto b = testing::BuildWorld(World(Rov("alpha") + Rov("beta", "xyz=\"5 0 2\"") +
                                         "<disturbance vehicle=\"beta\" wrench=\"0 0 0 0 0 1\"/>\n",
                                     "1"));
  b.sim->Step();
  EXPECT_EQ(b.sim->signal(0, FATHOM_SIG_WRENCH)[5], 0.0);
  EXPECT_EQ(b.sim->signal(1, FATHOM_SIG_WRENCH)[5], 1.0);
}

TEST(DisturbancePlugin, RejectsBadInputNamingTheKey) {
  const auto err = [](const std::string& body) { return Catch([&] { testing::BuildWorld(World(body, "1")); }); };
  std::string m = err(Rov() + "<disturbance vehicle=\"rvo\" wrench=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("'vehicle'"), std::string::npos) << m;
  EXPECT_NE(m.find("'rvo'"), std::string::npos) << m;
  EXPECT_NE(m.find("did you mean 'rov'"), std::string::npos) << m;
  EXPECT_NE(m.find("world.world:6:"), std::string::npos) << m;  // file:line of the element

  m = err(Rov() + "<disturbance from=\"40\" to=\"20\" wrench=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("'to'"), std::string::npos) << m;
  EXPECT_NE(m.find("after from=40"), std::string::npos) << m;

  m = err(Rov() + "<disturbance from=\"20\" to=\"20\" wrench=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("'to'"), std::string::npos) << m;

  m = err(Rov() + "<disturbance frame=\"ned\" wrench=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("'frame'"), std::string::npos) << m;
  EXPECT_NE(m.find("'body' or 'world'"), std::string::npos) << m;

  m = err(Rov() + "<disturbance frame=\"wrld\" wrench=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("did you mean 'world'"), std::string::npos) << m;

  m = err(Rov() + "<disturbance from=\"1\"/>\n");
  EXPECT_NE(m.find("missing the shape"), std::string::npos) << m;

  m = err(Rov() + "<disturbance wrench=\"0 0 0 0 0 1\" amplitude=\"0 0 0 0 0 1\" frequency=\"1\"/>\n");
  EXPECT_NE(m.find("not both"), std::string::npos) << m;

  m = err(Rov() + "<disturbance amplitude=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("'frequency'"), std::string::npos) << m;

  m = err(Rov() + "<disturbance amplitude=\"0 0 0 0 0 1\" frequency=\"0\"/>\n");
  EXPECT_NE(m.find("'frequency'"), std::string::npos) << m;

  m = err(Rov() + "<disturbance wrench=\"0 0 0 0 0 1\" frequency=\"1\"/>\n");
  EXPECT_NE(m.find("sine"), std::string::npos) << m;

  m = err(Rov() + "<disturbance wrench=\"0 0 0 0 1\"/>\n");  // host: 5 numbers
  EXPECT_NE(m.find("6 numbers"), std::string::npos) << m;

  m = err(Rov("a") + Rov("b", "xyz=\"5 0 2\"") + "<disturbance wrench=\"0 0 0 0 0 1\"/>\n");
  EXPECT_NE(m.find("missing 'vehicle'"), std::string::npos) << m;
  EXPECT_NE(m.find("'a', 'b'"), std::string::npos) << m;

  m = err("<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
          "<plugin file=\"disturbance\" vehicle=\"other\" wrench=\"0 0 0 0 0 1\"/>\n</vehicle>\n");
  EXPECT_NE(m.find("inside vehicle 'rov'"), std::string::npos) << m;
}

TEST(DisturbancePlugin, RefusesARate) {
  auto b = testing::BuildWorld(
      World(Rov() + "<plugin file=\"disturbance\" rate=\"10\" wrench=\"0 0 0 0 0 1\"/>\n", "1"));
  const std::string m = Catch([&] { b.sim->Step(); });
  EXPECT_NE(m.find("every physics step"), std::string::npos) << m;
}

}  // namespace
}  // namespace fathom
