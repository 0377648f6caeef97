#include "sweep/compare.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>

#include <fathom/text.h>

#include "render/plot.h"
#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sweep/csv_table.h"
#include "sweep/plan.h"
#include "sweep/stats.h"

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;

std::string Num(double v) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", v);
  return buf;
}

}  // namespace

double Percentile(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return std::nan("");
  const size_t rank = static_cast<size_t>(std::ceil(p * sorted.size()));
  return sorted[std::min(sorted.size(), std::max<size_t>(1, rank)) - 1];
}

void Compare(const std::vector<std::string>& dirs, const std::string& metric, const std::string& out,
             const std::string& title) {
  static const uint32_t kColours[] = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd, 0x8c564b, 0xe377c2, 0x7f7f7f};
  std::string md = "# " + (title.empty() ? metric : title) + "\n\n`" + metric +
                   "` over each sweep's ok runs; 95 % CI: the interval of the mean (Student's t); "
                   "p50, p95: nearest-rank percentiles.\n\n"
                   "| sweep | runs | ok | failed | mean | std | min | p50 | p95 | max | 95 % CI of the mean |\n"
                   "|---|---|---|---|---|---|---|---|---|---|---|\n";
  render::PlotPanel panel;
  panel.title = "distribution of " + metric;
  panel.x_label = metric;
  panel.y_label = "fraction of runs <= x";
  for (size_t k = 0; k < dirs.size(); ++k) {
    const Plan plan = ReadPlan(dirs[k]);
    const std::string path = (fs::path(dirs[k]) / "results.csv").string();
    if (!fs::is_regular_file(path))
      throw InputError(path + ": not found: run `fathom sweep collect " + dirs[k] + "` first");
    const CsvTable t = ReadCsv(path);
    const int col = t.Column(metric), status = t.Column("status");
    if (col < 0) {
      std::vector<std::string> names;
      for (const Metric& m : plan.metrics) names.push_back(m.name);
      throw InputError(path + ": no column '" + metric + "'" + DidYouMean(metric, names));
    }
    std::vector<double> v;
    int ok = 0, failed = 0;
    for (const auto& row : t.rows) {
      if (row[status] == "not_run") continue;
      if (row[status] != "ok") {
        ++failed;
        continue;
      }
      ++ok;
      double x = 0;
      if (ParseNumber(row[col], &x)) v.push_back(x);
    }
    std::sort(v.begin(), v.end());
    const Stats s = Describe(v);
    md += "| " + plan.name + " | " + std::to_string(t.rows.size()) + " | " + std::to_string(ok) + " | " +
          std::to_string(failed) + " | " + Num(s.mean) + " | " + Num(s.std) + " | " + Num(s.min) + " | " +
          Num(Percentile(v, 0.5)) + " | " + Num(Percentile(v, 0.95)) + " | " + Num(s.max) + " | " +
          (s.n >= 2 ? "[" + Num(s.ci_lo) + ", " + Num(s.ci_hi) + "]" : "–") + " |\n";
    render::PlotSeries cdf;
    cdf.label = plan.name + " (" + std::to_string(v.size()) + ")";
    cdf.rgb = kColours[k % 8];
    cdf.dashed = (k / 8) % 2 == 1;
    cdf.width_px = 2;
    for (size_t i = 0; i < v.size(); ++i) {
      cdf.x.push_back(v[i]), cdf.y.push_back(static_cast<double>(i) / v.size());
      cdf.x.push_back(v[i]), cdf.y.push_back(static_cast<double>(i + 1) / v.size());
    }
    panel.series.push_back(cdf);
  }
  render::PlotFigure fig;
  fig.title = title.empty() ? metric : title;
  fig.panels.push_back(panel);
  fig.width = 1000;
  fig.panel_height = 560;
  render::WritePlotPng(out + ".png", fig);
  WriteFileAtomically(out + ".md", md);
}

}  // namespace fathom::sweep
