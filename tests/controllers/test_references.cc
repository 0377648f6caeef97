// references: schedule values and derivatives, and the plugin on the bus.
#include <gtest/gtest.h>

#include <cmath>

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
