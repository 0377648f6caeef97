// The thesis's standard configuration in closed loop on the full 6-DOF
// physics: improved SMC on u, v, yaw, PID on z, roll, pitch, QP allocation
// over eight thrusters with rotor dynamics, sensor noise (worlds/bluerov_closed_loop.world).
#include <gtest/gtest.h>

#include <cmath>

#include "support/world_fixture.h"

namespace fathom {
namespace {

TEST(ClosedLoop, BlueRovHoldsSurgeYawAndDepthReferences) {
  PluginLoader loader(testing::TestSearchPath());
  Simulation sim(LoadWorldFile(testing::SourceDir() + "/worlds/bluerov_closed_loop.world"), &loader);
  double worst_u = 0, worst_yaw_a = 0, worst_yaw_b = 0, worst_z = 0, worst_u2 = 0;
  while (sim.Step()) {
    const double t = sim.time() - sim.spec().step;
    const double* s = sim.state(0);
    if (t >= 15 && t < 30) {
      worst_u = std::max(worst_u, std::fabs(s[FATHOM_U] - 0.3));
      worst_yaw_a = std::max(worst_yaw_a, std::fabs(s[FATHOM_YAW]));
    }
    if (t >= 45 && t < 60) worst_yaw_b = std::max(worst_yaw_b, std::fabs(s[FATHOM_YAW] - M_PI / 2));
    if (t >= 75) worst_u2 = std::max(worst_u2, std::fabs(s[FATHOM_U] - 0.2));
    if (t >= 10) worst_z = std::max(worst_z, std::fabs(s[FATHOM_Z] - 2.0));
  }
  std::printf("[closed loop] worst |u - u_ref| %.4f m/s (15-30 s), %.4f (75-90 s); |yaw - yaw_ref| %.4f rad "
              "(15-30 s), %.4f rad (45-60 s); |z - z_ref| %.4f m (10-90 s)\n",
              worst_u, worst_u2, worst_yaw_a, worst_yaw_b, worst_z);
  EXPECT_LT(worst_u, 0.02);
  EXPECT_LT(worst_u2, 0.02);
  EXPECT_LT(worst_yaw_a, 0.02);
  EXPECT_LT(worst_yaw_b, 0.02);
  EXPECT_LT(worst_z, 0.02);
}

}  // namespace
}  // namespace fathom
