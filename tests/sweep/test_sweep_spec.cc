// The sweep file: what it accepts, and each refusal with its file:line and wording.
#include <gtest/gtest.h>

#include "support/expect_error.h"
#include "support/world_fixture.h"
#include "sweep/sweep_spec.h"

namespace fathom::sweep {
namespace {

using fathom::testing::InputErrorOf;

const std::string kWorld = std::string(FATHOM_SOURCE_DIR) + "/worlds/default.world";

SweepSpec Load(const std::string& body, const std::string& root_attrs = "") {
  return LoadSweepString("<sweep name=\"s\" world=\"" + kWorld + "\"" + root_attrs + ">\n" + body + "</sweep>\n",
                         "/tmp/s.sweep");
}
std::string Error(const std::string& body) { return InputErrorOf([&] { Load(body); }); }

TEST(SweepSpec, ReadsEveryKindOfParameter) {
  const SweepSpec s = Load(
      "  <design type=\"grid\"/>\n"
      "  <set path=\"physics.duration\" value=\"5\"/>\n"
      "  <parameter path=\"water.density\" values=\"1000 1025\"/>\n"
      "  <parameter path=\"vehicle[rov].pose.xyz\"><value> 0 0 2 </value><value>0 0 5</value></parameter>\n"
      "  <parameter name=\"k\" linear=\"1 2\" count=\"3\">\n"
      "    <target path=\"vehicle.plugin[hydrodynamics].a\" scale=\"52\"/>\n"
      "    <target path=\"vehicle.plugin[hydrodynamics].b\"/>\n"
      "  </parameter>\n"
      "  <parameter path=\"log.rate\" log=\"1 100\" count=\"3\"/>\n"
      "  <replicates count=\"4\" first_seed=\"10\"/>\n"
      "  <metric name=\"x\" path=\"vehicles.rov.final_state.x\"/>\n"
      "  <metric path=\"simulated_seconds\"/>\n");
  EXPECT_EQ(s.name, "s");
  EXPECT_EQ(s.world, kWorld);
  ASSERT_EQ(s.sets.size(), 1u);
  EXPECT_EQ(s.sets[0].path, "physics.duration");
  EXPECT_EQ(s.sets[0].line, 3);
  ASSERT_EQ(s.parameters.size(), 4u);
  EXPECT_EQ(s.parameters[0].name, "water.density");
  EXPECT_EQ(s.parameters[0].values, (std::vector<std::string>{"1000", "1025"}));
  EXPECT_TRUE(s.parameters[0].numeric);
  EXPECT_EQ(s.parameters[1].values, (std::vector<std::string>{"0 0 2", "0 0 5"}));
  EXPECT_FALSE(s.parameters[1].numeric);
  EXPECT_EQ(s.parameters[2].name, "k");
  EXPECT_EQ(s.parameters[2].kind, Parameter::Kind::kLinear);
  EXPECT_EQ(s.parameters[2].count, 3);
  ASSERT_EQ(s.parameters[2].targets.size(), 2u);
  EXPECT_EQ(s.parameters[2].targets[0].scale, 52.0);
  EXPECT_TRUE(s.parameters[2].targets[0].scaled);
  EXPECT_FALSE(s.parameters[2].targets[1].scaled);
  EXPECT_EQ(s.parameters[2].targets[1].line, 8);
  EXPECT_EQ(s.parameters[3].kind, Parameter::Kind::kLog);
  EXPECT_EQ(s.replicates, 4);
  EXPECT_TRUE(s.seeds_given);
  EXPECT_EQ(s.first_seed, 10u);
  ASSERT_EQ(s.metrics.size(), 2u);
  EXPECT_EQ(s.metrics[1].name, "simulated_seconds");
}

TEST(SweepSpec, RandomDesigns) {
  const SweepSpec s = Load(
      "<design type=\"lhs\" samples=\"50\" seed=\"7\"/>\n"
      "<parameter path=\"a.b\" uniform=\"0.75 1.25\"/>\n<parameter path=\"a.c\" normal=\"1 0.1\"/>\n"
      "<parameter path=\"a.d\" log_uniform=\"0.01 1\"/>\n<parameter path=\"a.e\" values=\"x y\"/>\n");
  EXPECT_EQ(s.design, SweepSpec::Design::kLatinHypercube);
  EXPECT_EQ(s.samples, 50);
  EXPECT_EQ(s.design_seed, 7u);
  EXPECT_TRUE(s.parameters[0].random());
  EXPECT_FALSE(s.parameters[3].random());
  EXPECT_EQ(s.replicates, 1);
  EXPECT_FALSE(s.seeds_given);
}

TEST(SweepSpec, Refusals) {
  EXPECT_EQ(Error("<paramter path=\"a.b\" values=\"1\"/>\n"),
            "/tmp/s.sweep:2: unknown element <paramter> in <sweep> (did you mean 'parameter'?)");
  EXPECT_EQ(Error("<parameter path=\"a.b\" valeus=\"1\"/>\n"),
            "/tmp/s.sweep:2: <parameter>: unknown attribute 'valeus' (did you mean 'values'?)");
  EXPECT_EQ(Error("<parameter path=\"a.b\"/>\n").substr(0, 46), "/tmp/s.sweep:2: <parameter>: give its values: ");
  EXPECT_EQ(Error("<parameter path=\"a.b\" values=\"1\" linear=\"1 2\" count=\"2\"/>\n"),
            "/tmp/s.sweep:2: <parameter>: values and linear given: choose one");
  EXPECT_EQ(Error("<parameter path=\"a.b\" linear=\"1 2\"/>\n"),
            "/tmp/s.sweep:2: <parameter linear>: missing count=\"n\" (how many values)");
  EXPECT_EQ(Error("<parameter path=\"a.b\" linear=\"1\" count=\"2\"/>\n"),
            "/tmp/s.sweep:2: <parameter> linear: expected 2 numbers, lo and hi, got '1'");
  EXPECT_EQ(Error("<parameter path=\"a.b\" linear=\"1 2\" count=\"0\"/>\n"),
            "/tmp/s.sweep:2: <parameter> count: expected a whole number from 1 to 1000000, got '0'");
  EXPECT_EQ(Error("<parameter path=\"a.b\" log=\"0 2\" count=\"2\"/>\n"),
            "/tmp/s.sweep:2: <parameter log>: lo and hi must both be > 0, got '0 2'");
  EXPECT_EQ(Error("<parameter path=\"a.b\" uniform=\"0.75 1.25\"/>\n"),
            "/tmp/s.sweep:2: <parameter> a.b: random draws need <design type=\"random\" samples=\"n\" seed=\"s\"/> "
            "or type=\"lhs\"; a grid takes values=, linear= or log=");
  EXPECT_EQ(Error("<design type=\"random\" samples=\"3\" seed=\"1\"/><parameter path=\"a.b\" linear=\"1 2\" count=\"2\"/>\n"),
            "/tmp/s.sweep:2: <parameter> a.b: linear= and log= ranges are for grid designs; in a random design use "
            "uniform=\"lo hi\" or log_uniform=\"lo hi\"");
  EXPECT_EQ(Error("<design type=\"random\" samples=\"3\" seed=\"1\"/><parameter path=\"a.b\" normal=\"1 0\"/>\n"),
            "/tmp/s.sweep:2: <parameter normal>: the standard deviation must be > 0, got 1 0");
  EXPECT_EQ(Error("<design type=\"random\" samples=\"3\" seed=\"1\"/><parameter path=\"a.b\" uniform=\"2 1\"/>\n"),
            "/tmp/s.sweep:2: <parameter uniform>: expected lo < hi, got '2 1'");
  EXPECT_EQ(Error("<design type=\"random\" samples=\"3\"/>\n"),
            "/tmp/s.sweep:2: <design>: missing required attribute 'seed'");
  EXPECT_EQ(Error("<design type=\"grdi\"/>\n"),
            "/tmp/s.sweep:2: <design type>: expected 'grid', 'random' or 'lhs' (Latin hypercube), got 'grdi' "
            "(did you mean 'grid'?)");
  EXPECT_EQ(Error("<parameter path=\"a.b\" values=\"1\"/>\n<parameter path=\"a.b\" values=\"2\"/>\n"),
            "/tmp/s.sweep:3: <parameter>: a parameter named 'a.b' exists already");
  EXPECT_EQ(Error("<set path=\"a.b\" value=\"1\"/>\n<parameter path=\"a.b\" values=\"2\"/>\n"),
            "/tmp/s.sweep:3: the path a.b is set twice (by two parameters or a <set>)");
  EXPECT_EQ(Error("<parameter path=\"seed\" values=\"1 2\"/>\n"),
            "/tmp/s.sweep:2: <parameter> path: the seed is not a parameter: use <replicates count=\"N\" first_seed=\"S\"/>");
  EXPECT_EQ(Error("<parameter path=\"a.b\" values=\"x y\" scale=\"2\"/>\n"),
            "/tmp/s.sweep:2: <parameter> scale: the values of this parameter are not all numbers");
  EXPECT_EQ(Error("<parameter values=\"1 2\"><target path=\"a.b\"/><target path=\"a.c\"/></parameter>\n"),
            "/tmp/s.sweep:2: <parameter>: several targets: give the parameter a name=\"...\"");
  EXPECT_EQ(Error("<parameter path=\"a.b\" values=\"1\"/><metric path=\"a..b\"/>\n").substr(0, 37),
            "/tmp/s.sweep:2: <metric path>: expect");
  EXPECT_EQ(Error("<metric path=\"x\"/>\n"),
            "/tmp/s.sweep:1: <sweep>: nothing to vary: add a <parameter> or <replicates count=\"n\"/>");
  EXPECT_EQ(InputErrorOf([] { LoadSweepString("<sweep name=\"s\" world=\"nope.world\"/>", "/tmp/x/s.sweep"); }),
            "/tmp/x/s.sweep:1: <sweep world>: world file not found: /tmp/x/nope.world (paths are relative to the "
            "sweep file)");
  EXPECT_EQ(InputErrorOf([] { LoadSweepString("<sweep name=\"s\" world=\"a\">\n<design>", "/tmp/s.sweep"); }).substr(0, 30),
            "/tmp/s.sweep:2: malformed XML:");
  EXPECT_EQ(InputErrorOf([] { LoadSweepFile("/nonexistent/s.sweep"); }), "/nonexistent/s.sweep: cannot read the sweep file");
  // A fuzz finding (fuzz_sweep): a world name longer than the filesystem
  // allows threw std::filesystem's error ("internal error" in the CLI).
  const std::string long_name = std::string(300, 'w') + ".world";
  EXPECT_EQ(InputErrorOf([&] { LoadSweepString("<sweep name=\"s\" world=\"" + long_name + "\"/>", "/tmp/s.sweep"); }),
            "/tmp/s.sweep:1: <sweep world>: world file not found: /tmp/" + long_name +
                " (paths are relative to the sweep file; File name too long)");
}

}  // namespace
}  // namespace fathom::sweep
