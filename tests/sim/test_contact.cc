// Contacts under the RK4 integrator: a vehicle whose bounding box overlaps
// another body's takes that step with Bullet's contact solver (semi-implicit
// Euler), so vehicles collide instead of passing through each other, and go
// back to RK4 when clear (docs/physics.md, "Contacts").
#include <gtest/gtest.h>

#include <fathom/signals.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "sim/simulation.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using testing::BuildWorld;

// Two BlueROV2 Heavy (collision box 0.457 m long), no forces, heading at each
// other along north at `speed` each; origins `gap` apart.
std::string HeadOn(double speed, double gap, const std::string& integrator) {
  const std::string v = std::to_string(speed);
  return "<world name=\"contact\"><physics step=\"0.001\" duration=\"6\" integrator=\"" + integrator +
         "\"/>\n"
         "<vehicle name=\"a\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
         "  <pose xyz=\"0 0 5\" rpy=\"0 0 0\"/><velocity uvw=\"" + v + " 0 0\"/></vehicle>\n"
         "<vehicle name=\"b\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
         "  <pose xyz=\"" + std::to_string(gap) + " 0 5\" rpy=\"0 0 3.141592653589793\"/><velocity uvw=\"" + v +
         " 0 0\"/></vehicle>\n</world>\n";
}

struct Collision {
  double min_gap = 1e9;      // smallest distance between the origins, m
  double max_momentum = 0;   // largest |m (v_a + v_b)| along north, kg m/s
  double final_closing = 0;  // closing speed at the end, m/s
  uint64_t contact_a = 0, contact_b = 0;
  double first_contact = -1, last_contact = -1;  // s: steps vehicle a took with the contact solver
};

Collision Collide(const std::string& integrator, double speed, double gap) {
  auto b = BuildWorld(HeadOn(speed, gap, integrator));
  Simulation& sim = *b.sim;
  Collision c;
  const auto north = [&](int i) {  // NED north velocity of vehicle i (level, yaw 0 or pi)
    const double* s = sim.state(i);
    return std::cos(s[FATHOM_YAW]) * s[FATHOM_U] - std::sin(s[FATHOM_YAW]) * s[FATHOM_V];
  };
  uint64_t counted = 0;
  while (sim.Step()) {
    if (sim.energy(0).contact_steps() > counted) {
      counted = sim.energy(0).contact_steps();
      if (c.first_contact < 0) c.first_contact = sim.time();
      c.last_contact = sim.time();
    }
    c.min_gap = std::min(c.min_gap, sim.state(1)[FATHOM_X] - sim.state(0)[FATHOM_X]);
    c.max_momentum = std::max(c.max_momentum, std::fabs(11.5 * (north(0) + north(1))));
  }
  c.final_closing = north(0) - north(1);
  c.contact_a = sim.energy(0).contact_steps();
  c.contact_b = sim.energy(1).contact_steps();
  return c;
}

TEST(Contact, Rk4VehiclesCollideInsteadOfPassingThrough) {
  // 0.5 m/s each, 2 m apart: the boxes (0.457 m long) meet after about 1.54 s.
  const Collision rk4 = Collide("rk4", 0.5, 2.0);
  EXPECT_GT(rk4.min_gap, 0.457 - 0.02) << "the boxes interpenetrate by more than 2 cm";
  EXPECT_GT(rk4.contact_a, 0u);
  EXPECT_EQ(rk4.contact_a, rk4.contact_b);
  // No longer approaching after the collision, and the contact impulses are
  // equal and opposite: total momentum stays zero.
  EXPECT_LT(rk4.final_closing, 1e-6);
  EXPECT_LT(rk4.max_momentum, 1e-9);
  // The boxes touch after (2 - 0.457) m / 1 m/s = 1.543 s; their bounding
  // boxes (with Bullet's margins) a little earlier. The contact steps are one
  // stretch around the touch: RK4 before, and again once they are apart.
  std::printf("[contact] contact steps %llu, from t=%.3f s to t=%.3f s, min gap %.4f m, final closing %.2e m/s\n",
              static_cast<unsigned long long>(rk4.contact_a), rk4.first_contact, rk4.last_contact, rk4.min_gap,
              rk4.final_closing);
  EXPECT_GT(rk4.first_contact, 1.543 - 0.15);
  EXPECT_LT(rk4.first_contact, 1.543);
  EXPECT_NEAR(static_cast<double>(rk4.contact_a), 1000.0 * (rk4.last_contact - rk4.first_contact) + 1.0, 1.5);
  EXPECT_LT(rk4.last_contact, 6.0 - 1.0);
  // Euler throughout behaves the same way (it is the contact step).
  const Collision euler = Collide("euler", 0.5, 2.0);
  EXPECT_GT(euler.min_gap, 0.457 - 0.02);
  EXPECT_LT(euler.final_closing, 1e-6);
  EXPECT_EQ(euler.contact_a, 0u);  // contact_steps counts Euler steps taken for a contact in an RK4 world
}

TEST(Contact, VehiclesFarApartNeverTakeAContactStep) {
  // Moving apart from 3 m: their boxes never come near.
  const Collision c = Collide("rk4", -0.2, 3.0);
  EXPECT_EQ(c.contact_a, 0u);
  EXPECT_EQ(c.contact_b, 0u);
  EXPECT_GT(c.min_gap, 2.99);
}

}  // namespace
}  // namespace fathom
