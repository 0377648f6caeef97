// `fathom sweep collect DIR`: one table of every run, a summary per parameter
// value, and PNG plots (docs/sweeps.md, "Collect").
//
//   results.csv  one row per run of the plan: id, seed, the parameters, status,
//                exit_code, the metrics, wall_seconds, message. status is the
//                run's summary.json status (ok, diverged, plugin_failed), or
//                bad_input (exit 2, no summary), crashed (killed by a signal),
//                failed (another exit without a summary), not_run. A metric
//                that is null or absent in a run is an empty field.
//   summary.md   per metric: the statistics (sweep/stats.h) over all ok runs,
//                then per parameter, per value: n, mean, std, min, max and the
//                95 % interval of the mean over the runs with that value (its
//                replicates, and the other parameters' values). A parameter
//                drawn from a distribution is grouped into up to 5 bins of
//                equal counts. Then the runs that failed.
//   plots/<metric>-vs-<parameter>.png  every ok run's value against each
//                numeric parameter (dots), with the group means and their 95 %
//                intervals for listed or ranged parameters.
//   plots/<metric>-distribution.png    random and lhs designs: the empirical
//                distribution function of the metric.
// Everything but wall_seconds depends only on the runs' files, so a sweep
// run here and the same sweep run on Slurm collect to the same bytes.
// Throws InputError when a metric's path is in no ok run's summary.json,
// naming the keys found where it stops.
#ifndef FATHOM_SWEEP_COLLECT_H_
#define FATHOM_SWEEP_COLLECT_H_

#include <string>
#include <vector>

#include "sweep/plan.h"

namespace fathom::sweep {

struct CollectReport {
  int runs = 0, ok = 0, failed = 0, not_run = 0;
  std::vector<std::string> files;  // written, relative to the plan folder
};

CollectReport Collect(const std::string& dir, const Plan& plan);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_COLLECT_H_
