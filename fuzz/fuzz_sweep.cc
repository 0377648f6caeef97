// libFuzzer target: the sweep file reader and the plan. The input is a sweep
// file's text, read as if it were <source>/worlds/robustness/fuzz.sweep (so
// the shipped sweeps' relative world paths resolve); the plan is made (the
// design's points, replicates, ids, overrides) and written as plan.csv text,
// and read back. `fathom sweep plan` then checks the plan against the world
// (sweep/plan.h CheckPlan); that check loads and compiles worlds, which
// fuzz_world covers, so it is left out here to keep executions fast. Bad
// input must end in InputError; anything else is a finding.
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "sweep/csv_table.h"
#include "sweep/plan.h"
#include "sweep/sweep_spec.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  fathom::fuzz::Guard([&] {
    const fathom::sweep::SweepSpec spec =
        fathom::sweep::LoadSweepString(xml, fathom::fuzz::SourcePath("worlds/robustness/fuzz.sweep"));
    // Big plans are fine but slow to fuzz (MakePlan refuses over 10^6, tested).
    if (fathom::sweep::PlannedRuns(spec) > 2000) return;
    const fathom::sweep::Plan plan = fathom::sweep::MakePlan(spec, 1);
    // plan.csv reads back to the same fields (ids, seeds, every value).
    const fathom::sweep::CsvTable table = fathom::sweep::ParseCsv(fathom::sweep::PlanCsv(plan), "plan.csv");
    bool same = table.rows.size() == plan.rows.size() && table.header.size() == plan.columns.size() + 2;
    for (size_t i = 0; same && i < plan.rows.size(); ++i) {
      const fathom::sweep::Plan::Row& row = plan.rows[i];
      same = table.rows[i].size() == row.values.size() + 2 && table.rows[i][0] == row.id &&
             table.rows[i][1] == std::to_string(row.seed);
      for (size_t c = 0; same && c < row.values.size(); ++c) same = table.rows[i][c + 2] == row.values[c];
      plan.OverridesOf(row);
    }
    if (!same) {
      std::fprintf(stderr, "fuzz: plan.csv does not read back to the plan\n");
      std::abort();
    }
  });
  return 0;
}
