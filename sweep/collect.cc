#include "sweep/collect.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>

#include <fathom/text.h>

#include "render/plot.h"
#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sweep/csv_table.h"
#include "sweep/run_state.h"
#include "sweep/stats.h"

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct RunResult {
  const Plan::Row* row = nullptr;
  std::string status, message;
  int exit_code = 0;
  double wall = std::nan("");
  std::vector<double> metrics;  // NaN when absent or null
};

// The value at a dotted path; `missing` gets a description of where the path stops.
const json* Lookup(const json& root, const std::string& path, std::string* missing) {
  const json* cur = &root;
  std::string done;
  size_t i = 0;
  while (i <= path.size()) {
    const size_t dot = std::min(path.find('.', i), path.size());
    const std::string key = path.substr(i, dot - i);
    if (!cur->is_object() || !cur->contains(key)) {
      std::vector<std::string> keys;
      if (cur->is_object())
        for (auto it = cur->begin(); it != cur->end(); ++it) keys.push_back(it.key());
      std::string list;
      for (const std::string& k : keys) list += (list.empty() ? "" : ", ") + k;
      *missing = "no key '" + key + "' in " + (done.empty() ? "the top level" : done) +
                 (keys.empty() ? " (not an object)" : " (keys: " + list + ")") + DidYouMean(key, keys);
      return nullptr;
    }
    cur = &(*cur)[key];
    done += (done.empty() ? "" : ".") + key;
    i = dot + 1;
  }
  return cur;
}

std::string Num(double v) {
  if (!std::isfinite(v)) return "–";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string FileSafe(const std::string& s) {
  std::string out;
  for (char c : s) out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.') ? c : '_';
  return out;
}

// Groups of run indices (into `ok`) by a parameter's value: distinct values in
// plan order, or up to 5 bins of equal counts for a drawn parameter.
struct Group {
  std::string label;
  double x = std::nan("");  // the value (bins: the bin's mean value)
  std::vector<size_t> runs;
};

std::vector<Group> GroupBy(const std::vector<const RunResult*>& ok, size_t col, bool random) {
  std::vector<Group> groups;
  if (!random) {
    std::map<std::string, size_t> at;
    for (size_t i = 0; i < ok.size(); ++i) {
      const std::string& v = ok[i]->row->values[col];
      auto it = at.find(v);
      if (it == at.end()) {
        it = at.emplace(v, groups.size()).first;
        Group g;
        g.label = v;
        ParseNumber(v, &g.x);
        groups.push_back(g);
      }
      groups[it->second].runs.push_back(i);
    }
    return groups;
  }
  std::vector<std::pair<double, size_t>> xs;
  for (size_t i = 0; i < ok.size(); ++i) {
    double x = std::nan("");
    ParseNumber(ok[i]->row->values[col], &x);
    xs.push_back({x, i});
  }
  std::sort(xs.begin(), xs.end());
  const size_t bins = std::min<size_t>(5, xs.size());
  for (size_t b = 0; b < bins; ++b) {
    const size_t lo = b * xs.size() / bins, hi = (b + 1) * xs.size() / bins;
    Group g;
    double sum = 0;
    for (size_t k = lo; k < hi; ++k) g.runs.push_back(xs[k].second), sum += xs[k].first;
    g.x = sum / (hi - lo);
    g.label = "[" + Num(xs[lo].first) + ", " + Num(xs[hi - 1].first) + "]";
    groups.push_back(g);
  }
  return groups;
}

std::string StatsRow(const std::string& label, const Stats& s) {
  return "| " + label + " | " + std::to_string(s.n) + " | " + Num(s.mean) + " | " + Num(s.std) + " | " + Num(s.min) +
         " | " + Num(s.max) + " | " + (s.n >= 2 ? "[" + Num(s.ci_lo) + ", " + Num(s.ci_hi) + "]" : "–") + " |\n";
}

std::vector<double> MetricOf(const std::vector<const RunResult*>& ok, const std::vector<size_t>& idx, size_t m) {
  std::vector<double> v;
  for (size_t i : idx) v.push_back(ok[i]->metrics[m]);
  return v;
}

// Dots: each point its own piece of a series (a NaN between points breaks the line).
render::PlotSeries Dots(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
                        uint32_t rgb) {
  render::PlotSeries s;
  s.label = label;
  s.rgb = rgb;
  s.width_px = 6;
  for (size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) continue;
    if (!s.x.empty()) s.x.push_back(std::nan("")), s.y.push_back(std::nan(""));
    s.x.push_back(x[i]), s.y.push_back(y[i]);
  }
  return s;
}

}  // namespace

CollectReport Collect(const std::string& dir, const Plan& plan) {
  CollectReport rep;
  std::vector<RunResult> results;
  for (const Plan::Row& row : plan.rows) {
    RunResult r;
    r.row = &row;
    r.metrics.assign(plan.metrics.size(), std::nan(""));
    const RunStatus st = ReadStatus(dir, row.id);
    const fs::path summary = RunDir(dir, row.id) / "summary.json";
    if (!st.present) {
      r.status = "not_run";
    } else {
      r.exit_code = st.exit_code;
      r.wall = st.wall_seconds;
      r.message = st.message;
      if (fs::is_regular_file(summary)) {
        std::ifstream in(summary);
        json j;
        try {
          j = json::parse(in);
        } catch (const json::exception& e) {
          throw InputError(summary.string(), 0, std::string("malformed summary: ") + e.what());
        }
        r.status = j.value("status", "ok");
        if (r.message.empty() && j.contains("message") && j["message"].is_string()) r.message = j["message"];
        if (r.status == "ok") r.message.clear();
        for (size_t m = 0; m < plan.metrics.size(); ++m) {
          std::string missing;
          const json* v = Lookup(j, plan.metrics[m].path, &missing);
          if (v && v->is_number()) r.metrics[m] = v->get<double>();
        }
      } else {
        r.status = st.signal ? "crashed" : st.exit_code == 2 ? "bad_input" : "failed";
      }
    }
    if (r.status == "ok") ++rep.ok;
    else if (r.status == "not_run") ++rep.not_run;
    else ++rep.failed;
    results.push_back(std::move(r));
  }
  rep.runs = static_cast<int>(results.size());
  std::vector<const RunResult*> ok;
  for (const RunResult& r : results)
    if (r.status == "ok") ok.push_back(&r);
  // A metric path in no ok run is an error in the sweep file.
  for (size_t m = 0; m < plan.metrics.size() && !ok.empty(); ++m) {
    bool any = false;
    for (const RunResult* r : ok) any |= !std::isnan(r->metrics[m]);
    if (any) continue;
    std::ifstream in(RunDir(dir, ok.front()->row->id) / "summary.json");
    const json j = json::parse(in);
    std::string missing;
    const json* v = Lookup(j, plan.metrics[m].path, &missing);
    if (v) missing = v->is_null() ? "null in every ok run" : "not a number (" + std::string(v->type_name()) + ")";
    throw InputError(plan.sweep_file, 0, "<metric name=\"" + plan.metrics[m].name + "\" path=\"" +
                                             plan.metrics[m].path + "\">: in run " + ok.front()->row->id +
                                             "'s summary.json: " + missing);
  }

  // results.csv
  std::vector<size_t> params;
  for (size_t c = 0; c < plan.columns.size(); ++c)
    if (plan.columns[c].parameter) params.push_back(c);
  CsvTable t;
  t.header = {"id", "seed"};
  for (size_t c : params) t.header.push_back(plan.columns[c].name);
  t.header.push_back("status");
  t.header.push_back("exit_code");
  for (const Metric& m : plan.metrics) t.header.push_back(m.name);
  t.header.push_back("wall_seconds");
  t.header.push_back("message");
  for (const RunResult& r : results) {
    std::vector<std::string> f = {r.row->id, std::to_string(r.row->seed)};
    for (size_t c : params) f.push_back(r.row->values[c]);
    f.push_back(r.status);
    f.push_back(r.status == "not_run" ? "" : std::to_string(r.exit_code));
    for (double v : r.metrics) f.push_back(std::isnan(v) ? "" : FormatDouble(v));
    f.push_back(std::isnan(r.wall) ? "" : FormatDouble(r.wall));
    f.push_back(r.message);
    t.rows.push_back(std::move(f));
  }
  WriteFileAtomically(fs::path(dir) / "results.csv", CsvText(t));
  rep.files.push_back("results.csv");

  // summary.md
  std::string md = "# Sweep " + plan.name + "\n\n";
  md += "- world: `" + plan.world + "`\n- design: " + plan.design + ", " + std::to_string(rep.runs) + " runs: " +
        std::to_string(rep.ok) + " ok, " + std::to_string(rep.failed) + " failed, " + std::to_string(rep.not_run) +
        " not run\n- statistics over the ok runs; 95 % CI: the interval of the mean (Student's t)\n\n";
  const std::string head = " | n | mean | std | min | max | 95 % CI of the mean |\n";
  const std::string rule = "|---|---|---|---|---|---|---|\n";
  for (size_t m = 0; m < plan.metrics.size(); ++m) {
    const Metric& metric = plan.metrics[m];
    md += "## " + metric.name + "\n\n`" + metric.path + "`\n\n| runs" + head + rule;
    std::vector<size_t> all(ok.size());
    for (size_t i = 0; i < ok.size(); ++i) all[i] = i;
    md += StatsRow("all", Describe(MetricOf(ok, all, m)));
    for (size_t c : params) {
      const bool random = plan.columns[c].random;
      md += "\n### by " + plan.columns[c].name + (random ? " (5 bins of equal counts)" : "") + "\n\n| " +
            plan.columns[c].name + head + rule;
      for (const Group& g : GroupBy(ok, c, random)) md += StatsRow(g.label, Describe(MetricOf(ok, g.runs, m)));
    }
    md += "\n";
  }
  if (rep.failed > 0 || rep.not_run > 0) {
    md += "## Runs that did not finish ok\n\n| id | status | exit code | message |\n|---|---|---|---|\n";
    for (const RunResult& r : results) {
      if (r.status == "ok") continue;
      std::string first = r.message.substr(0, r.message.find('\n'));
      std::replace(first.begin(), first.end(), '|', '/');
      md += "| " + r.row->id + " | " + r.status + " | " + (r.status == "not_run" ? "" : std::to_string(r.exit_code)) +
            " | " + first + " |\n";
    }
  }
  WriteFileAtomically(fs::path(dir) / "summary.md", md);
  rep.files.push_back("summary.md");

  // plots/
  if (ok.empty() || plan.metrics.empty()) return rep;
  std::error_code ec;
  fs::create_directories(fs::path(dir) / "plots", ec);
  if (ec) throw InputError(dir + "/plots: cannot create: " + ec.message());
  for (size_t m = 0; m < plan.metrics.size(); ++m) {
    const std::string mname = plan.metrics[m].name;
    for (size_t c : params) {
      if (!plan.columns[c].numeric) continue;
      std::vector<double> x, y;
      for (const RunResult* r : ok) {
        double v = std::nan("");
        ParseNumber(r->row->values[c], &v);
        x.push_back(v);
        y.push_back(r->metrics[m]);
      }
      render::PlotPanel panel;
      panel.title = mname + " against " + plan.columns[c].name;
      panel.x_label = plan.columns[c].name;
      panel.y_label = mname;
      panel.series.push_back(Dots("runs", x, y, 0x1f77b4));
      if (!plan.columns[c].random) {
        render::PlotSeries mean, lo, hi;
        mean.label = "mean", mean.rgb = 0xd62728, mean.width_px = 2;
        lo.label = "95 % CI of the mean", lo.rgb = hi.rgb = 0xd62728, lo.dashed = hi.dashed = true;
        std::vector<Group> groups = GroupBy(ok, c, false);
        std::sort(groups.begin(), groups.end(), [](const Group& a, const Group& b) { return a.x < b.x; });
        for (const Group& g : groups) {
          const Stats s = Describe(MetricOf(ok, g.runs, m));
          if (s.n == 0) continue;
          mean.x.push_back(g.x), mean.y.push_back(s.mean);
          lo.x.push_back(g.x), lo.y.push_back(s.ci_lo);
          hi.x.push_back(g.x), hi.y.push_back(s.ci_hi);
        }
        panel.series.push_back(mean);
        if (ok.size() > groups.size()) panel.series.push_back(lo), panel.series.push_back(hi);
      }
      render::PlotFigure fig;
      fig.title = "Sweep " + plan.name;
      fig.panels.push_back(panel);
      fig.width = 900;
      fig.panel_height = 520;
      const std::string rel = "plots/" + FileSafe(mname) + "-vs-" + FileSafe(plan.columns[c].name) + ".png";
      render::WritePlotPng((fs::path(dir) / rel).string(), fig);
      rep.files.push_back(rel);
    }
    if (plan.design == "grid") continue;
    std::vector<double> v;
    for (const RunResult* r : ok)
      if (std::isfinite(r->metrics[m])) v.push_back(r->metrics[m]);
    if (v.empty()) continue;
    std::sort(v.begin(), v.end());
    render::PlotSeries cdf;
    cdf.label = "empirical distribution (" + std::to_string(v.size()) + " runs)";
    cdf.width_px = 2;
    for (size_t k = 0; k < v.size(); ++k) {
      cdf.x.push_back(v[k]), cdf.y.push_back(static_cast<double>(k) / v.size());
      cdf.x.push_back(v[k]), cdf.y.push_back(static_cast<double>(k + 1) / v.size());
    }
    render::PlotPanel panel;
    panel.title = "distribution of " + mname;
    panel.x_label = mname;
    panel.y_label = "fraction of runs <= x";
    panel.series.push_back(cdf);
    render::PlotFigure fig;
    fig.title = "Sweep " + plan.name;
    fig.panels.push_back(panel);
    fig.width = 900;
    fig.panel_height = 520;
    const std::string rel = "plots/" + FileSafe(mname) + "-distribution.png";
    render::WritePlotPng((fs::path(dir) / rel).string(), fig);
    rep.files.push_back(rel);
  }
  return rep;
}

}  // namespace fathom::sweep
