// The plan: rows in the documented order, the design's numbers against
// independent computations, plan.csv round trips, and the check against the world.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <set>

#include "support/expect_error.h"
#include "support/world_fixture.h"
#include "sweep/csv_table.h"
#include "sweep/design.h"
#include "sweep/plan.h"

namespace fathom::sweep {
namespace {

using fathom::testing::InputErrorOf;
using fathom::testing::ReadFile;

const std::string kWorld = std::string(FATHOM_SOURCE_DIR) + "/worlds/default.world";

SweepSpec Spec(const std::string& body) {
  return LoadSweepString("<sweep name=\"s\" world=\"" + kWorld + "\">\n" + body + "</sweep>\n", "/tmp/s.sweep");
}

// A plan is bounded before it is built: 10^6 runs at most (a fuzzed sweep of
// 10^7 grid points times 10^6 replicates used to exhaust memory). The limit
// itself is accepted, one more is refused with the file and line.
TEST(SweepPlan, MoreThanAMillionRunsIsRefusedBeforeAnythingIsBuilt) {
  const std::string grid = InputErrorOf([&] {
    MakePlan(Spec("<parameter path=\"water.density\" linear=\"1000 1030\" count=\"1000000\"/>\n"
                  "<parameter path=\"log.rate\" linear=\"1 20\" count=\"1000000\"/>\n"
                  "<replicates count=\"1000000\"/>\n"),
             1);
  });
  EXPECT_NE(grid.find("/tmp/s.sweep:2: the sweep has more than 10^6 runs"), std::string::npos) << grid;
  const std::string random = InputErrorOf([&] {
    MakePlan(Spec("<design type=\"random\" samples=\"1001\" seed=\"1\"/>\n"
                  "<parameter path=\"water.density\" uniform=\"1000 1030\"/>\n<replicates count=\"1000\"/>\n"),
             1);
  });
  EXPECT_NE(random.find("/tmp/s.sweep:2: the sweep has more than 10^6 runs"), std::string::npos) << random;
  EXPECT_EQ(MakePlan(Spec("<parameter path=\"water.density\" linear=\"1000 1030\" count=\"1000\"/>\n"
                          "<replicates count=\"1000\"/>\n"),
                     1)
                .rows.size(),
            1000000u);
}

TEST(SweepPlan, GridOrderIdsAndSeeds) {
  const SweepSpec s = Spec(
      "<parameter path=\"water.density\" values=\"1000 1025\"/>\n"
      "<parameter name=\"k\" linear=\"0 1\" count=\"3\"><target path=\"vehicle.pose.xyz\"/>"
      "<target path=\"log.rate\" scale=\"20\"/></parameter>\n"
      "<set path=\"physics.duration\" value=\"2\"/>\n"
      "<replicates count=\"2\" first_seed=\"5\"/>\n");
  const Plan p = MakePlan(s, 99);
  ASSERT_EQ(p.rows.size(), 12u);
  // columns: the parameters, then the override columns not equal to one
  ASSERT_EQ(p.columns.size(), 5u);
  EXPECT_EQ(p.columns[0].name, "water.density");
  EXPECT_EQ(p.columns[1].name, "k");
  EXPECT_EQ(p.columns[2].name, "physics.duration");
  EXPECT_EQ(p.columns[3].name, "vehicle.pose.xyz");
  EXPECT_EQ(p.columns[4].name, "log.rate");
  EXPECT_FALSE(p.columns[2].parameter);
  const std::vector<std::string> k = {"0", "0.5", "1"};
  for (size_t i = 0; i < 12; ++i) {
    const Plan::Row& r = p.rows[i];
    char id[8];
    std::snprintf(id, sizeof id, "%04zu", i);
    EXPECT_EQ(r.id, id);
    EXPECT_EQ(r.seed, 5 + i % 2);
    EXPECT_EQ(r.values[0], i < 6 ? "1000" : "1025");
    EXPECT_EQ(r.values[1], k[(i / 2) % 3]);
    EXPECT_EQ(r.values[2], "2");
    EXPECT_EQ(r.values[3], k[(i / 2) % 3]);
    EXPECT_EQ(r.values[4], FormatDouble(std::stod(k[(i / 2) % 3]) * 20));
  }
  const auto o = p.OverridesOf(p.rows[3]);
  ASSERT_EQ(o.size(), 4u);
  EXPECT_EQ(o[0].path, "physics.duration");
  EXPECT_EQ(o[1].path, "water.density");
  EXPECT_EQ(o[1].value, "1000");
  EXPECT_EQ(o[2].path, "vehicle.pose.xyz");
  EXPECT_EQ(o[3].path, "log.rate");
  EXPECT_EQ(o[3].value, "10");
  // Without replicates: the world's seed.
  const Plan q = MakePlan(Spec("<parameter path=\"water.density\" values=\"1000 1025\"/>\n"), 99);
  EXPECT_EQ(q.rows.size(), 2u);
  EXPECT_EQ(q.rows[1].seed, 99u);
}

TEST(SweepPlan, RangesHitTheirEnds) {
  Parameter p;
  p.kind = Parameter::Kind::kLog, p.a = 0.01, p.b = 100, p.count = 5;
  const auto v = RangeValues(p);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_EQ(v[0], 0.01);
  EXPECT_EQ(v[4], 100.0);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(v[i], std::pow(10.0, -2 + i), 1e-12 * std::pow(10.0, -2 + i));
  p.kind = Parameter::Kind::kLinear, p.a = 0.3, p.b = 0.9, p.count = 4;
  const auto l = RangeValues(p);
  EXPECT_EQ(l[3], 0.9);
  EXPECT_NEAR(l[1], 0.5, 1e-15);
  p.count = 1;
  EXPECT_EQ(RangeValues(p), (std::vector<double>{0.3}));
}

TEST(SweepPlan, RandomDrawsAreTheDocumentedStream) {
  const auto u = UnitDraws(SweepSpec::Design::kRandom, 3, 2, 42);
  std::mt19937_64 g(42);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j) EXPECT_EQ(u[i][j], (static_cast<double>(g() >> 11) + 0.5) / 9007199254740992.0);
  const SweepSpec s = Spec("<design type=\"random\" samples=\"200\" seed=\"3\"/>\n"
                           "<parameter path=\"water.density\" uniform=\"990 1030\"/>\n"
                           "<parameter path=\"physics.gravity\" log_uniform=\"1 100\"/>\n"
                           "<parameter path=\"vehicle.pose.xyz\" values=\"a b c\"/>\n");
  const Plan a = MakePlan(s, 1), b = MakePlan(s, 1);
  EXPECT_EQ(PlanCsv(a), PlanCsv(b));
  std::map<std::string, int> picks;
  for (const Plan::Row& r : a.rows) {
    const double d = std::stod(r.values[0]), gr = std::stod(r.values[1]);
    EXPECT_GT(d, 990);
    EXPECT_LT(d, 1030);
    EXPECT_GT(gr, 1);
    EXPECT_LT(gr, 100);
    ++picks[r.values[2]];
  }
  EXPECT_EQ(picks.size(), 3u);
  // Row 0 by hand: the first three draws of the stream.
  std::mt19937_64 h(3);
  const double u0 = (static_cast<double>(h() >> 11) + 0.5) / 9007199254740992.0;
  const double u1 = (static_cast<double>(h() >> 11) + 0.5) / 9007199254740992.0;
  EXPECT_EQ(a.rows[0].values[0], FormatDouble(990 + u0 * 40));
  EXPECT_EQ(a.rows[0].values[1], FormatDouble(std::exp(u1 * std::log(100.0))));
}

TEST(SweepPlan, LatinHypercubeHasOneDrawPerStratum) {
  const int n = 50;
  const auto u = UnitDraws(SweepSpec::Design::kLatinHypercube, n, 3, 11);
  for (int j = 0; j < 3; ++j) {
    std::set<int> strata;
    for (int i = 0; i < n; ++i) strata.insert(static_cast<int>(std::floor(u[i][j] * n)));
    EXPECT_EQ(strata.size(), static_cast<size_t>(n)) << "column " << j;
  }
  // The normal quantile: mean + std * 1.959963984540054 at u = 0.975.
  Parameter p;
  p.kind = Parameter::Kind::kNormal, p.a = 1.0, p.b = 0.1;
  EXPECT_NEAR(Quantile(p, 0.975), 1.0 + 0.1959963984540054, 1e-14);
  EXPECT_NEAR(Quantile(p, 0.5), 1.0, 1e-15);
}

TEST(SweepPlan, PlanFolderRoundTrip) {
  const SweepSpec s = Spec("<design type=\"lhs\" samples=\"7\" seed=\"3\"/>\n"
                           "<parameter name=\"e\" uniform=\"0.75 1.25\"><target path=\"water.density\" scale=\"1000\"/></parameter>\n"
                           "<parameter path=\"vehicle.pose.xyz\"><value>0 0 2</value><value>0, \"0\" 5</value></parameter>\n"
                           "<metric name=\"x\" path=\"vehicles.rov.final_state.x\"/>\n");
  const Plan p = MakePlan(s, 1);
  const std::string dir = fathom::testing::TempDir("fathom_plan");
  WritePlan(dir, p);
  const std::string csv = ReadFile(dir + "/plan.csv");
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "id,seed,e,vehicle.pose.xyz,water.density");
  const Plan q = ReadPlan(dir);
  EXPECT_EQ(PlanCsv(q), csv);
  ASSERT_EQ(q.rows.size(), 7u);
  EXPECT_EQ(q.design, "lhs");
  EXPECT_EQ(q.metrics.size(), 1u);
  for (size_t i = 0; i < 7; ++i) {
    EXPECT_EQ(q.OverridesOf(q.rows[i])[0].value, p.OverridesOf(p.rows[i])[0].value);
    EXPECT_EQ(q.rows[i].values[2], FormatDouble(std::stod(q.rows[i].values[0]) * 1000));
  }
  bool quoted = false;
  for (const Plan::Row& r : q.rows) quoted |= r.values[1] == "0, \"0\" 5";
  EXPECT_TRUE(quoted);
  std::filesystem::remove(dir + "/plan.csv");
  EXPECT_NE(InputErrorOf([&] { ReadPlan(dir); }).find("plan.csv: cannot read the file"), std::string::npos);
  std::filesystem::remove_all(dir);
  EXPECT_NE(InputErrorOf([&] { ReadPlan(dir); }).find("is " + dir + " a plan folder"), std::string::npos);
}

std::string CheckError(const std::string& body) {
  const SweepSpec s = Spec(body);
  const Plan p = MakePlan(s, 1);
  return InputErrorOf([&] { CheckPlan(s, p); });
}

TEST(SweepPlan, EveryPathIsCheckedAgainstTheWorld) {
  EXPECT_EQ(CheckError("<parameter path=\"vehicle[rvo].pose.xyz\" values=\"1\"/>\n"),
            "/tmp/s.sweep:2: --set vehicle[rvo].pose.xyz=1: --set vehicle[rvo].pose.xyz: no <vehicle> named 'rvo' "
            "(did you mean 'rov'?)");
  EXPECT_EQ(CheckError("<parameter path=\"water.density\" values=\"1000\"/>\n<set path=\"physics.stepp\" value=\"0.01\"/>\n"),
            "/tmp/s.sweep:3: --set physics.stepp=0.01: " + kWorld +
                ":6: <physics>: unknown attribute 'stepp' (did you mean 'step'?)");
  const std::string plugin = CheckError("<parameter path=\"vehicle.plugin[hydrodynamics].nonsense\" values=\"1\"/>\n");
  EXPECT_EQ(plugin.find("/tmp/s.sweep:2: --set vehicle.plugin[hydrodynamics].nonsense=1: " + kWorld + ":"), 0u) << plugin;
  EXPECT_NE(plugin.find("unknown parameter 'nonsense'"), std::string::npos) << plugin;
  // A value out of range in one run, named with its run and overrides.
  EXPECT_EQ(CheckError("<parameter path=\"physics.step\" values=\"0.001 0.5\"/>\n"),
            "/tmp/s.sweep:1: run 0001 (--set 'physics.step=0.5'): " + kWorld +
                ":6: <physics step>: expected a value > 0 and <= 0.1, got 0.5");
  // And a good plan passes.
  const SweepSpec s = Spec("<parameter path=\"water.density\" values=\"1000 1025\"/>\n"
                           "<parameter path=\"vehicle[rov].plugin[hydrodynamics].rate\" values=\"100 1000\"/>\n");
  EXPECT_NO_THROW(CheckPlan(s, MakePlan(s, 1)));
}

}  // namespace
}  // namespace fathom::sweep
