// A sweep's plan: one row per run (id, seed, the value of every parameter and
// every override), made from a sweep file, checked against its world, and kept
// in a plan folder as plan.csv and plan.json (docs/sweeps.md, "The plan folder").
// Everything that runs the plan (sweep run, Slurm array tasks, Python's
// fathom.sweep.run) and collects it reads only this folder.
//
// Rows: the design's points in order (a grid: the product of the parameters'
// values, the first parameter slowest; random and lhs: sample 0, 1, ...), each
// repeated over the replicates (seed first_seed + k for replicate k, innermost),
// or once with the world's own seed without <replicates>. Ids are 0, 1, ...
// written with at least 4 digits (0000, 0001, ...), all of one width.
// Numbers are written in the shortest form that reads back to the same double.
#ifndef FATHOM_SWEEP_PLAN_H_
#define FATHOM_SWEEP_PLAN_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sim/world_loader.h"
#include "sweep/sweep_spec.h"

namespace fathom::sweep {

struct Plan {
  struct Column {
    std::string name;        // parameter name, or an override's path
    bool parameter = false;  // a parameter's value (true), or only an override's text
    bool numeric = false;    // parameters: every value is a number
    bool random = false;     // parameters: drawn from a distribution (continuous)
  };
  struct Override {
    std::string path;
    int column = 0;  // index into columns
  };
  struct Row {
    std::string id;
    uint64_t seed = 0;
    std::vector<std::string> values;  // one per column
  };
  std::string name, world, design, sweep_file;
  std::vector<Column> columns;  // parameters first, then override columns
  std::vector<Override> overrides;
  std::vector<Metric> metrics;
  std::vector<Row> rows;

  std::vector<SetOverride> OverridesOf(const Row& row) const;
  // The row with this id; throws InputError when there is none.
  const Row& Find(const std::string& id) const;
};

// The most runs a plan holds; a bigger sweep is refused by MakePlan.
constexpr size_t kMaxPlanRuns = 1000000;
// How many runs `spec` plans (design points times replicates), computed
// without building them; saturates at kMaxPlanRuns + 1. `line`, if given, is
// set to the sweep file's line to blame when it is over the limit.
size_t PlannedRuns(const SweepSpec& spec, int* line = nullptr);

// The plan of `spec`; `world_seed` is the seed of runs without <replicates>.
// Throws InputError for more than kMaxPlanRuns runs.
Plan MakePlan(const SweepSpec& spec, uint64_t world_seed);

// Loads the world and checks the plan against it before anything runs: every
// override path selects an existing element and names an attribute, text or
// plugin parameter that the world accepts (the world with that override alone
// loads and compiles, its plugins made); every row's world loads with all its
// overrides; and the rows holding each numeric parameter's lowest and highest
// value compile. A failure throws InputError with the sweep file's line of the
// parameter, the run, and the world's own message.
void CheckPlan(const SweepSpec& spec, const Plan& plan);

// plan.csv and plan.json in `dir` (which must exist), written atomically.
void WritePlan(const std::string& dir, const Plan& plan);
// Throws InputError naming the file on a missing or malformed plan.
Plan ReadPlan(const std::string& dir);
std::string PlanCsv(const Plan& plan);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_PLAN_H_
