// Shared by the allocation tests: a BlueROV2 Heavy with thrusters commanded in
// newtons, a constant scripted wrench and the allocator under test.
#ifndef FATHOM_TESTS_CONTROLLERS_ALLOCATION_WORLD_H_
#define FATHOM_TESTS_CONTROLLERS_ALLOCATION_WORLD_H_

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <string>

#include "sim/simulation.h"

namespace fathom::testing {

inline std::string AllocationWorld(const std::string& wrench, const std::string& allocator,
                                   const std::string& thrusters_extra, double duration,
                                   const std::string& vehicle_extra) {
  return R"(<world name="allocation"><physics step="0.001" duration=")" + std::to_string(duration) + R"("/>
    <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf" )" + vehicle_extra + R"(>
      <pose xyz="0 0 5" rpy="0 0 0"/>
      <plugin file="thrusters" command="thrust" )" + thrusters_extra + R"(/>
      <plugin file="scripted_wrench"><constant wrench=")" + wrench + R"("/></plugin>
      )" + allocator + R"(
    </vehicle></world>)";
}

// Bus signal `name` (n elements) of vehicle 0; NaNs and a failure if absent.
inline Eigen::VectorXd BusVector(const Simulation& sim, const std::string& name, int n) {
  const double* p = sim.signal(0, name);
  EXPECT_NE(p, nullptr) << name;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = p ? p[i] : NAN;
  return v;
}

}  // namespace fathom::testing

#endif  // FATHOM_TESTS_CONTROLLERS_ALLOCATION_WORLD_H_
