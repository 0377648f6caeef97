// End to end through the engine: a small world runs, logs what the README
// promises, is deterministic, and diverging runs are caught.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using testing::BuildWorld;
using testing::ReadFile;

const char* kWorld = R"(<world name="e2e" seed="3">
  <physics step="0.001" duration="5"/>
  <log rate="20"/>
  <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
    <pose xyz="1 2 3" rpy="0 0 0.5"/>
    <plugin file="scripted_wrench" rate="100">
      <constant from="0" to="2" wrench="5 0 0 0 0 0"/>
      <sine from="1" amplitude="0 1 0 0 0 0.05" frequency="0.4"/>
      <prbs from="2" to="4" amplitude="0 0 2 0 0 0" period="0.1" order="7"/>
    </plugin>
  </vehicle>
  <vehicle name="second" model="@MODELS@/medusa/medusa.urdf">
    <pose xyz="-5 0 1"/>
  </vehicle>
</world>)";

std::string RunToDir(const std::string& xml) {
  auto b = BuildWorld(xml);
  const std::string dir = testing::TempDir("fathom_e2e");
  b.sim->OpenLogs(dir);
  b.sim->Run();
  b.sim->FlushLogs();
  return dir;
}

TEST(RunWorld, WritesOneCsvPerVehicleWithTheRequiredColumns) {
  const std::string dir = RunToDir(kWorld);
  const std::string csv = ReadFile(dir + "/rov.csv");
  std::istringstream in(csv);
  std::string header;
  std::getline(in, header);
  EXPECT_EQ(header, "t,x,y,z,roll,pitch,yaw,u,v,w,p,q,r,tau_X,tau_Y,tau_Z,tau_K,tau_M,tau_N");
  int rows = 0;
  std::string line, last;
  while (std::getline(in, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 5 * 20 + 1);  // t = 0, 0.05, ..., 5
  EXPECT_EQ(last.substr(0, 2), "5,");
  // First row: the initial pose, NED.
  std::istringstream first(csv.substr(header.size() + 1));
  std::string row0;
  std::getline(first, row0);
  EXPECT_EQ(row0.substr(0, 14), "0,1,2,3,0,-0,0");  // t x y z roll pitch(-0) yaw...
  EXPECT_FALSE(ReadFile(dir + "/second.csv").empty());
}

TEST(RunWorld, SameWorldAndSeedGiveIdenticalBytes) {
  const std::string a = ReadFile(RunToDir(kWorld) + "/rov.csv");
  const std::string b = ReadFile(RunToDir(kWorld) + "/rov.csv");
  ASSERT_GT(a.size(), 1000u);
  EXPECT_EQ(a, b);
}

TEST(RunWorld, ADifferentSeedChangesThePrbs) {
  auto a = BuildWorld(kWorld);
  auto b = BuildWorld(kWorld, {{"seed", "4"}});
  a.sim->Run();
  b.sim->Run();
  EXPECT_NE(a.sim->state(0)[FATHOM_Z], b.sim->state(0)[FATHOM_Z]);
  EXPECT_EQ(a.sim->state(0)[FATHOM_X], b.sim->state(0)[FATHOM_X]);  // surge is not random
}

TEST(RunWorld, RigidBodyUnderConstantSurgeForce) {
  // No hydrodynamics: u(t) = X t / m exactly for both integrators, and the
  // heading carries it NED. Position: RK4 is exact for constant acceleration,
  // semi-implicit Euler is off by a factor (1 + dt / T).
  for (const char* integrator : {"rk4", "euler"}) {
    auto b = BuildWorld(std::string(R"(<world name="rb"><physics step="0.001" duration="2" integrator=")") +
                        integrator + R"("/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <pose xyz="0 0 0" rpy="0 0 1.5707963267948966"/>
      <plugin file="scripted_wrench"><constant wrench="23 0 0 0 0 0"/></plugin>
    </vehicle></world>)");
    b.sim->Run();
    const double* s = b.sim->state(0);
    EXPECT_NEAR(s[FATHOM_U], 23.0 * 2.0 / 11.5, 1e-12) << integrator;
    EXPECT_NEAR(s[FATHOM_V], 0.0, 1e-12) << integrator;
    EXPECT_NEAR(s[FATHOM_YAW], M_PI / 2, 1e-12) << integrator;
    // Facing east: moving east (y), not north.
    EXPECT_NEAR(s[FATHOM_X], 0.0, 1e-9) << integrator;
    const double bias = std::string(integrator) == "euler" ? 1 + 0.001 / 2.0 : 1.0;
    EXPECT_NEAR(s[FATHOM_Y], 0.5 * 2.0 * 4.0 * bias, 1e-9) << integrator;
  }
}

TEST(RunWorld, RigidBodyYawMomentFollowsIzz) {
  auto b = BuildWorld(R"(<world name="rb"><physics step="0.001" duration="1"/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="scripted_wrench"><constant wrench="0 0 0 0 0 0.49"/></plugin>
    </vehicle></world>)");
  b.sim->Run();
  EXPECT_NEAR(b.sim->state(0)[FATHOM_R], 0.49 / 0.245 * 1.0, 1e-12);
  EXPECT_GT(b.sim->state(0)[FATHOM_YAW], 0.0);  // positive N turns clockwise seen from above: yaw grows
}

TEST(RunWorld, DivergenceNamesVehicleQuantityAndTime) {
  auto b = BuildWorld(R"(<world name="boom"><physics step="0.001" duration="10"/>
    <vehicle name="rocket" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="scripted_wrench"><constant wrench="1e5 0 0 0 0 0"/></plugin>
    </vehicle></world>)");
  try {
    b.sim->Run();
    FAIL() << "expected DivergedError";
  } catch (const DivergedError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("vehicle 'rocket'"), std::string::npos) << m;
    EXPECT_NE(m.find("|u|"), std::string::npos) << m;
    EXPECT_NE(m.find("t=0.116"), std::string::npos) << m;  // 1e3 m/s at 1e5/11.5 m/s^2
  }
}

}  // namespace
}  // namespace fathom
