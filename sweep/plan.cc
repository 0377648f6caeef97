#include "sweep/plan.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>

#include <fathom/text.h>

#include "sim/atomic_file.h"
#include "sim/error.h"
#include "sim/plugin_loader.h"
#include "sim/simulation.h"
#include "sweep/csv_table.h"
#include "sweep/design.h"

#ifndef FATHOM_VERSION
#define FATHOM_VERSION "0.0.0"
#endif

namespace fathom::sweep {
namespace {

namespace fs = std::filesystem;

// A point of the design: each parameter's value as text, and as a number (NaN for text).
struct Point {
  std::vector<std::string> text;
  std::vector<double> number;
};

std::vector<Point> DesignPoints(const SweepSpec& s) {
  const size_t d = s.parameters.size();
  std::vector<Point> points;
  if (s.design == SweepSpec::Design::kGrid) {
    std::vector<std::vector<std::string>> text(d);
    std::vector<std::vector<double>> num(d);
    size_t total = 1;
    for (size_t j = 0; j < d; ++j) {
      const Parameter& p = s.parameters[j];
      if (p.kind == Parameter::Kind::kValues) {
        text[j] = p.values;
        for (const std::string& v : p.values) {
          double x = std::nan("");
          ParseNumber(v, &x);
          num[j].push_back(x);
        }
      } else {
        num[j] = RangeValues(p);
        for (double x : num[j]) text[j].push_back(FormatDouble(x));
      }
      total *= text[j].size();  // bounded by MakePlan's PlannedRuns check (10^6 runs)
    }
    points.resize(total);
    for (size_t i = 0; i < total; ++i) {
      size_t rest = i;
      points[i].text.resize(d), points[i].number.resize(d);
      for (size_t j = d; j-- > 0;) {  // the last parameter fastest
        const size_t k = rest % text[j].size();
        rest /= text[j].size();
        points[i].text[j] = text[j][k];
        points[i].number[j] = num[j][k];
      }
    }
    return points;
  }
  const auto u = UnitDraws(s.design, s.samples, static_cast<int>(d), s.design_seed);
  for (int i = 0; i < s.samples; ++i) {
    Point pt;
    for (size_t j = 0; j < d; ++j) {
      const Parameter& p = s.parameters[j];
      if (p.kind == Parameter::Kind::kValues) {
        const size_t k = std::min(p.values.size() - 1, static_cast<size_t>(u[i][j] * p.values.size()));
        double x = std::nan("");
        ParseNumber(p.values[k], &x);
        pt.text.push_back(p.values[k]);
        pt.number.push_back(x);
      } else {
        const double x = Quantile(p, u[i][j]);
        pt.text.push_back(FormatDouble(x));
        pt.number.push_back(x);
      }
    }
    points.push_back(std::move(pt));
  }
  return points;
}

std::string IdOf(size_t i, size_t n) {
  std::string s = std::to_string(i);
  const size_t width = std::max<size_t>(4, std::to_string(n > 0 ? n - 1 : 0).size());
  return std::string(width - std::min(width, s.size()), '0') + s;
}

std::string Quoted(const std::vector<SetOverride>& o) {
  std::string s;
  for (const SetOverride& x : o) s += (s.empty() ? "" : " ") + std::string("--set '") + x.path + "=" + x.value + "'";
  return s;
}

// The sweep file's line that gives this override path.
int LineOf(const SweepSpec& s, const std::string& path) {
  for (const FixedSet& f : s.sets)
    if (f.path == path) return f.line;
  for (const Parameter& p : s.parameters)
    for (const Target& t : p.targets)
      if (t.path == path) return t.line;
  return 0;
}

}  // namespace

std::vector<SetOverride> Plan::OverridesOf(const Row& row) const {
  std::vector<SetOverride> o;
  for (const Override& x : overrides) o.push_back({x.path, row.values[x.column]});
  return o;
}

const Plan::Row& Plan::Find(const std::string& id) const {
  for (const Row& r : rows)
    if (r.id == id) return r;
  throw InputError("the plan has no run '" + id + "' (ids " + (rows.empty() ? "none" : rows.front().id + " to " +
                                                                                            rows.back().id) + ")");
}

size_t PlannedRuns(const SweepSpec& s, int* line) {
  const size_t cap = kMaxPlanRuns + 1;
  size_t runs = static_cast<size_t>(s.replicates);
  if (line) *line = s.design_line;
  if (s.design != SweepSpec::Design::kGrid) {
    const size_t samples = std::max<size_t>(static_cast<size_t>(s.samples), 1);
    return runs <= cap / samples ? runs * samples : cap;
  }
  for (const Parameter& p : s.parameters) {
    const size_t values = p.kind == Parameter::Kind::kValues ? p.values.size() : static_cast<size_t>(p.count);
    runs = values == 0 || runs <= cap / values ? runs * values : cap;
    if (runs >= cap) {
      if (line && *line == 0) *line = p.line;
      return cap;
    }
  }
  return runs;
}

Plan MakePlan(const SweepSpec& s, uint64_t world_seed) {
  Plan plan;
  plan.name = s.name;
  plan.world = s.world;
  plan.design = DesignName(s.design);
  plan.sweep_file = fs::absolute(s.file).lexically_normal().string();
  plan.metrics = s.metrics;
  for (const Parameter& p : s.parameters) plan.columns.push_back({p.name, true, p.numeric, p.random()});
  // Overrides, in the sweep file's order of parameters (fixed sets first).
  const auto column_of = [&](const std::string& name) {
    for (size_t c = 0; c < plan.columns.size(); ++c)
      if (plan.columns[c].name == name) return static_cast<int>(c);
    plan.columns.push_back({name, false, false, false});
    return static_cast<int>(plan.columns.size() - 1);
  };
  for (const FixedSet& f : s.sets) plan.overrides.push_back({f.path, column_of(f.path)});
  for (size_t j = 0; j < s.parameters.size(); ++j)
    for (const Target& t : s.parameters[j].targets) {
      const bool direct = t.path == s.parameters[j].name && !t.scaled;
      plan.overrides.push_back({t.path, direct ? static_cast<int>(j) : column_of(t.path)});
    }
  // The plan's size, bounded before anything is built (a fuzzed sweep asked
  // for 10^7 grid points times 10^6 replicates).
  int line = 0;
  if (PlannedRuns(s, &line) > kMaxPlanRuns)
    throw InputError(s.file, line,
                     "the sweep has more than 10^6 runs (design points times replicates): split it into several "
                     "sweeps, each planned into its own folder");
  const std::vector<Point> points = DesignPoints(s);
  const size_t n = points.size() * static_cast<size_t>(s.replicates);
  size_t i = 0;
  for (const Point& pt : points)
    for (int k = 0; k < s.replicates; ++k) {
      Plan::Row row;
      row.id = IdOf(i++, n);
      row.seed = s.seeds_given ? s.first_seed + static_cast<uint64_t>(k) : world_seed;
      row.values.assign(plan.columns.size(), "");
      for (size_t j = 0; j < s.parameters.size(); ++j) {
        row.values[j] = pt.text[j];
        for (const Target& t : s.parameters[j].targets)
          if (t.path != s.parameters[j].name || t.scaled)
            row.values[column_of(t.path)] = t.scaled ? FormatDouble(pt.number[j] * t.scale) : pt.text[j];
      }
      for (const FixedSet& f : s.sets) row.values[column_of(f.path)] = f.value;
      plan.rows.push_back(std::move(row));
    }
  return plan;
}

void CheckPlan(const SweepSpec& s, const Plan& plan) {
  if (plan.rows.empty()) return;
  PluginLoader loader;
  const auto compile = [&](const std::vector<SetOverride>& o, int line, const std::string& what) {
    try {
      WorldSpec w = LoadWorldFile(s.world, o);
      Simulation sim(w, &loader);
    } catch (const InputError& e) {
      throw InputError(s.file, line, what + ": " + e.what());
    }
  };
  // Each override alone, with the first run's value: does its path exist?
  const std::vector<SetOverride> first = plan.OverridesOf(plan.rows.front());
  for (const SetOverride& o : first) compile({o}, LineOf(s, o.path), "--set " + o.path + "=" + o.value);
  // Every run's world with all its overrides (the XML level: elements, attributes, ranges).
  for (const Plan::Row& row : plan.rows) {
    const std::vector<SetOverride> o = plan.OverridesOf(row);
    try {
      LoadWorldFile(s.world, o);
    } catch (const InputError& e) {
      throw InputError(s.file, s.world_line, "run " + row.id + " (" + Quoted(o) + "): " + e.what());
    }
  }
  // The runs at each numeric parameter's extremes, compiled (plugin parameter ranges).
  std::vector<size_t> rows = {0};
  for (size_t j = 0; j < plan.columns.size(); ++j) {
    if (!plan.columns[j].parameter || !plan.columns[j].numeric) continue;
    size_t lo = 0, hi = 0;
    double vlo = INFINITY, vhi = -INFINITY;
    for (size_t r = 0; r < plan.rows.size(); ++r) {
      double x = 0;
      if (!ParseNumber(plan.rows[r].values[j], &x)) continue;
      if (x < vlo) vlo = x, lo = r;
      if (x > vhi) vhi = x, hi = r;
    }
    rows.push_back(lo), rows.push_back(hi);
  }
  std::sort(rows.begin(), rows.end());
  rows.erase(std::unique(rows.begin(), rows.end()), rows.end());
  for (size_t r : rows) {
    const std::vector<SetOverride> o = plan.OverridesOf(plan.rows[r]);
    compile(o, s.world_line, "run " + plan.rows[r].id + " (" + Quoted(o) + ")");
  }
}

std::string PlanCsv(const Plan& plan) {
  CsvTable t;
  t.header = {"id", "seed"};
  for (const Plan::Column& c : plan.columns) t.header.push_back(c.name);
  for (const Plan::Row& r : plan.rows) {
    std::vector<std::string> f = {r.id, std::to_string(r.seed)};
    f.insert(f.end(), r.values.begin(), r.values.end());
    t.rows.push_back(std::move(f));
  }
  return CsvText(t);
}

void WritePlan(const std::string& dir, const Plan& plan) {
  nlohmann::ordered_json j;
  j["fathom_version"] = FATHOM_VERSION;
  j["name"] = plan.name;
  j["sweep_file"] = plan.sweep_file;
  j["world"] = plan.world;
  j["design"] = plan.design;
  j["runs"] = plan.rows.size();
  nlohmann::ordered_json cols = nlohmann::ordered_json::array();
  for (const Plan::Column& c : plan.columns)
    cols.push_back({{"name", c.name}, {"parameter", c.parameter}, {"numeric", c.numeric}, {"random", c.random}});
  j["columns"] = cols;
  nlohmann::ordered_json ovs = nlohmann::ordered_json::array();
  for (const Plan::Override& o : plan.overrides) ovs.push_back({{"path", o.path}, {"column", plan.columns[o.column].name}});
  j["overrides"] = ovs;
  nlohmann::ordered_json ms = nlohmann::ordered_json::array();
  for (const Metric& m : plan.metrics) ms.push_back({{"name", m.name}, {"path", m.path}});
  j["metrics"] = ms;
  // plan.csv first: a folder with a plan.json always has its plan.csv.
  WriteFileAtomically(fs::path(dir) / "plan.csv", PlanCsv(plan));
  WriteFileAtomically(fs::path(dir) / "plan.json", j.dump(2) + "\n");
}

Plan ReadPlan(const std::string& dir) {
  const std::string json_path = (fs::path(dir) / "plan.json").string();
  const std::string csv_path = (fs::path(dir) / "plan.csv").string();
  std::ifstream in(json_path);
  if (!in)
    throw InputError(json_path, 0, "cannot read the plan: is " + dir + " a plan folder (made by fathom sweep plan)?");
  Plan plan;
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    plan.name = j.at("name");
    plan.sweep_file = j.at("sweep_file");
    plan.world = j.at("world");
    plan.design = j.at("design");
    for (const auto& c : j.at("columns")) plan.columns.push_back({c.at("name"), c.at("parameter"), c.at("numeric"), c.at("random")});
    for (const auto& o : j.at("overrides")) {
      const std::string col = o.at("column");
      int k = -1;
      for (size_t c = 0; c < plan.columns.size(); ++c)
        if (plan.columns[c].name == col) k = static_cast<int>(c);
      if (k < 0) throw InputError(json_path, 0, "override column '" + col + "' is not among the columns");
      plan.overrides.push_back({o.at("path"), k});
    }
    for (const auto& m : j.at("metrics")) plan.metrics.push_back({m.at("name"), m.at("path"), 0});
  } catch (const nlohmann::json::exception& e) {
    throw InputError(json_path, 0, std::string("malformed plan: ") + e.what());
  }
  const CsvTable t = ReadCsv(csv_path);
  if (t.header.size() != plan.columns.size() + 2 || t.header[0] != "id" || t.header[1] != "seed")
    throw InputError(csv_path, 1, "the header does not match plan.json (id, seed, then its columns)");
  for (size_t c = 0; c < plan.columns.size(); ++c)
    if (t.header[c + 2] != plan.columns[c].name)
      throw InputError(csv_path, 1, "column " + std::to_string(c + 3) + " is '" + t.header[c + 2] + "', plan.json says '" +
                                        plan.columns[c].name + "'");
  for (size_t r = 0; r < t.rows.size(); ++r) {
    Plan::Row row;
    row.id = t.rows[r][0];
    const std::string& seed = t.rows[r][1];
    if (row.id.empty() || row.id.find_first_not_of("0123456789") != std::string::npos)
      throw InputError(csv_path, static_cast<int>(r + 2), "expected a numeric run id, got '" + row.id + "'");
    if (seed.empty() || seed.find_first_not_of("0123456789") != std::string::npos || seed.size() > 19)
      throw InputError(csv_path, static_cast<int>(r + 2), "expected a seed (a non-negative integer), got '" + seed + "'");
    row.seed = std::strtoull(seed.c_str(), nullptr, 10);
    row.values.assign(t.rows[r].begin() + 2, t.rows[r].end());
    plan.rows.push_back(std::move(row));
  }
  return plan;
}

}  // namespace fathom::sweep
