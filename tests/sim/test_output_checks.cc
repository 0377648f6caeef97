// Every plugin output is checked when it is written: a NaN or infinite value
// stops the run with PluginRuntimeError (exit code 4) naming the plugin, the
// signal, the component and the time, instead of being blamed on the state
// later or logged as "nan" with status ok.
#include <gtest/gtest.h>

#include <string>

#include "sim/error.h"
#include "sim/simulation.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

std::string World(const std::string& plugins, const std::string& integrator = "rk4") {
  return "<world name=\"nan\"><physics step=\"0.001\" duration=\"2\" integrator=\"" + integrator +
         "\"/>\n<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\">\n"
         "<pose xyz=\"0 0 5\" rpy=\"0 0 0\"/>\n<plugin file=\"hydrodynamics\"/>\n<plugin file=\"restoring\"/>\n" +
         plugins + "\n</vehicle>\n</world>\n";
}

// Runs to the end; returns the PluginRuntimeError's message ("" if none).
std::string RunUntilError(const std::string& xml, double* t_stop) {
  auto b = testing::BuildWorld(xml);
  try {
    while (b.sim->Step()) {
    }
  } catch (const PluginRuntimeError& e) {
    *t_stop = b.sim->time();
    return e.what();
  }
  *t_stop = b.sim->time();
  return "";
}

TEST(OutputChecks, NanFromAControllerNamesTheControllerAndTheComponent) {
  for (const char* integrator : {"rk4", "euler"}) {
    double t = 0;
    const std::string msg = RunUntilError(World("<plugin file=\"test_nan_ctrl\" at=\"0.5\"/>", integrator), &t);
    EXPECT_NE(msg.find("test_nan_ctrl"), std::string::npos) << msg;
    EXPECT_NE(msg.find("NaN"), std::string::npos) << msg;
    EXPECT_NE(msg.find("Z"), std::string::npos) << msg;
    EXPECT_NE(msg.find("t=0.5 s"), std::string::npos) << msg;
    EXPECT_EQ(msg.find("state"), std::string::npos) << "not blamed on the state: " << msg;
    EXPECT_NEAR(t, 0.5, 1e-9) << integrator;  // stopped at the step it happened
  }
}

TEST(OutputChecks, InfinityFromAnEnvironmentPluginIsCaughtAtItsStep) {
  // Euler: only steps evaluate the environment. (With RK4 the last stage of
  // the step from 1.199 s, at t = 1.2 s, would see it first.)
  double t = 0;
  const std::string msg = RunUntilError(World("<plugin file=\"test_nan_env\" at=\"1.2\"/>", "euler"), &t);
  EXPECT_NE(msg.find("test_nan_env"), std::string::npos) << msg;
  EXPECT_NE(msg.find("infinite"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wrench N"), std::string::npos) << msg;
  EXPECT_NEAR(t, 1.2, 1e-9);
}

TEST(OutputChecks, AtAnRk4StageToo) {
  // at = 1.2005 falls between steps: only the stages at t + h/2 and t + h of
  // the step from 1.200 s see it, and they name it as a stage evaluation.
  double t = 0;
  const std::string msg = RunUntilError(World("<plugin file=\"test_nan_env\" at=\"1.2005\"/>"), &t);
  EXPECT_NE(msg.find("test_nan_env"), std::string::npos) << msg;
  EXPECT_NE(msg.find("stage"), std::string::npos) << msg;
  EXPECT_NEAR(t, 1.2, 1e-9);
}

TEST(OutputChecks, NanAtTheLastStepIsCaughtToo) {
  // The last step runs every phase (and logs) without integrating: a NaN
  // there must not end the run as a success.
  double t = 0;
  const std::string msg = RunUntilError(World("<plugin file=\"test_nan_ctrl\" at=\"2.0\"/>"), &t);
  EXPECT_NE(msg.find("test_nan_ctrl"), std::string::npos) << msg;
  EXPECT_NE(msg.find("t=2 s"), std::string::npos) << msg;
}

TEST(OutputChecks, FinitePluginsRunToTheEnd) {
  double t = 0;
  EXPECT_EQ(RunUntilError(World("<plugin file=\"test_nan_ctrl\" at=\"10\"/>"), &t), "");
  EXPECT_NEAR(t, 2.001, 1e-9);
}

}  // namespace
}  // namespace fathom
