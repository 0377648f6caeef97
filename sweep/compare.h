// `fathom sweep compare DIR... --metric NAME --out PREFIX`: one metric across
// several collected sweeps (e.g. one per controller), as a table and a figure:
//   PREFIX.md   per sweep: runs, ok, failed, n, mean, std, min, median, 95th
//               percentile, max and the 95 % interval of the mean (sweep/stats.h)
//               of the metric over its ok runs
//   PREFIX.png  the empirical distribution function of the metric, one line
//               per sweep (fathom's plot code, render/plot.h)
// Percentiles: the value at rank ceil(p n) of the n sorted values (nearest rank).
// Reads each DIR's results.csv (run `fathom sweep collect` first); labels are
// the sweeps' names. Throws InputError when a folder has no results.csv or it
// lacks the metric's column.
#ifndef FATHOM_SWEEP_COMPARE_H_
#define FATHOM_SWEEP_COMPARE_H_

#include <string>
#include <vector>

namespace fathom::sweep {

void Compare(const std::vector<std::string>& dirs, const std::string& metric, const std::string& out_prefix,
             const std::string& title);

// Nearest-rank percentile of sorted finite values, p in (0, 1]; NaN when empty.
double Percentile(const std::vector<double>& sorted, double p);

}  // namespace fathom::sweep

#endif  // FATHOM_SWEEP_COMPARE_H_
