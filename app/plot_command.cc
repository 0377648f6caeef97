// fathom plot RUN_DIR [RUN_DIR ...] [--columns a,b,...] [--vehicle NAME] [--out DIR]
// PNG figures of a run (or of several runs overlaid) from its logs: top view
// with the path, states against references, tau, thrusters and saturation,
// cross-track error (render/run_plots.h says what each shows).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <map>
#include <sstream>

#include <fathom/text.h>

#include "app/args.h"
#include "app/commands.h"
#include "app/exit_codes.h"
#include "render/run_plots.h"
#include "sim/error.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> SplitFields(const std::string& line) {
  std::vector<std::string> out;
  std::string f;
  std::istringstream in(line);
  while (std::getline(in, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// A fathom CSV log: a header row, then numbers. A field that is not a number
// (e.g. "nan") is NaN; a truncated last row (a run that was stopped) is
// dropped; any other row of the wrong length is an error naming file and line.
render::LogTable ReadLog(const fs::path& file, const std::string& run) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string() + ": cannot read the log");
  render::LogTable t;
  t.run = run;
  t.path = file.string();
  std::string line;
  if (!std::getline(in, line) || line.empty()) throw InputError(file.string() + ":1: expected a header row");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  t.names = SplitFields(line);
  if (std::find(t.names.begin(), t.names.end(), "t") == t.names.end())
    throw InputError(file.string() + ":1: expected a column 't' (a fathom log), got '" + line + "'");
  t.columns.resize(t.names.size());
  std::vector<std::string> pending;
  int pending_line = 0;
  for (int n = 2; std::getline(in, line); ++n) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (!pending.empty())
      throw InputError(file.string() + ":" + std::to_string(pending_line) + ": expected " +
                       std::to_string(t.names.size()) + " fields, got " + std::to_string(pending.size()));
    std::vector<std::string> f = SplitFields(line);
    if (f.size() != t.names.size()) {
      pending = std::move(f);  // allowed only as the last row
      pending_line = n;
      continue;
    }
    for (size_t i = 0; i < f.size(); ++i) {
      double v = NAN;
      if (!ParseNumber(f[i], &v)) v = NAN;
      t.columns[i].push_back(v);
    }
  }
  if (t.columns[0].empty()) throw InputError(file.string() + ": the log has no data rows");
  return t;
}

// vehicle name -> its log file, from summary.json, else every *.csv of the folder.
std::vector<std::pair<std::string, fs::path>> Logs(const fs::path& dir) {
  std::vector<std::pair<std::string, fs::path>> out;
  const fs::path summary = dir / "summary.json";
  std::error_code ec;
  if (fs::is_regular_file(summary, ec)) {
    std::ifstream in(summary);
    nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
    if (j.is_discarded() || !j.contains("vehicles") || !j["vehicles"].is_object())
      throw InputError(summary.string() + ": not a fathom summary (expected an object with \"vehicles\")");
    for (const auto& [name, v] : j["vehicles"].items())
      out.emplace_back(name, dir / (v.contains("log") && v["log"].is_string() ? v["log"].get<std::string>()
                                                                             : name + ".csv"));
    return out;
  }
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (e.path().extension() == ".csv") out.emplace_back(e.path().stem().string(), e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<std::string> SplitList(const std::string& s) {
  std::vector<std::string> out;
  std::string w;
  for (char c : s + ",") {
    if (c == ',' || c == ' ') {
      if (!w.empty()) out.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  return out;
}

}  // namespace

int PlotCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {
      {"columns", true, false, "plot only these log columns against t, e.g. --columns z,tau_Z,thrust_1"},
      {"vehicle", true, false, "only this vehicle (default: every vehicle of the run)"},
      {"out", true, false, "folder for the PNG files (default RUN_DIR/plots; required with several runs)"},
      {"width", true, false, "figure width in px (default 1200)"},
      {"quiet", false, false, "do not list the files written"},
      {"help", false, false, "this help"},
  };
  const ParsedArgs a = ParseArgs(argv, options);
  if (a.Has("help")) {
    std::cout << "usage: fathom plot RUN_DIR [RUN_DIR ...] [options]\n\n"
                 "PNG figures of a run from its logs (no Python needed): <vehicle>_top.png (top view with the\n"
                 "path), _states.png (states against references), _tau.png, _thrusters.png (thrust, commands,\n"
                 "saturation), _cte.png (cross-track error). Several runs are overlaid, one colour each.\n\n"
              << OptionsHelp(options);
    return kExitOk;
  }
  if (a.positionals.empty()) throw InputError("fathom plot: missing the run directory (usage: fathom plot RUN_DIR)");
  if (a.positionals.size() > 1 && !a.Has("out"))
    throw InputError("fathom plot: with " + std::to_string(a.positionals.size()) +
                     " runs, say where the figures go with --out DIR");
  render::RunPlotOptions po;
  if (a.Has("columns")) {
    po.columns = SplitList(a.Get("columns"));
    if (po.columns.empty()) throw InputError("option --columns: expected column names, e.g. --columns z,tau_Z");
  }
  if (a.Has("width")) {
    const double w = ParseOptionNumber("width", a.Get("width"), 320, 8000);
    po.width = static_cast<int>(std::lround(w));
  }
  // vehicle -> its log in each run, in the order of the first run.
  std::vector<std::string> vehicles;
  std::map<std::string, std::vector<render::LogTable>> tables;
  for (const std::string& d : a.positionals) {
    std::error_code ec;
    if (!fs::is_directory(d, ec))
      throw InputError("fathom plot: " + d + " is not a directory (expected a run directory of fathom run)");
    const auto logs = Logs(d);
    if (logs.empty()) throw InputError("fathom plot: " + d + " holds no summary.json and no .csv log");
    std::string label = fs::path(d).lexically_normal().filename().string();
    if (label.empty() || label == ".") label = fs::path(d).lexically_normal().parent_path().filename().string();
    for (const auto& [name, file] : logs) {
      if (a.Has("vehicle") && name != a.Get("vehicle")) continue;
      if (!tables.count(name)) vehicles.push_back(name);
      tables[name].push_back(ReadLog(file, label));
    }
  }
  if (vehicles.empty()) {
    std::vector<std::string> names;
    for (const auto& [name, file] : Logs(a.positionals[0])) names.push_back(name);
    throw InputError("option --vehicle: no vehicle '" + a.Get("vehicle") + "' in " + a.positionals[0] +
                     DidYouMean(a.Get("vehicle"), names));
  }
  const fs::path out = a.Has("out") ? fs::path(a.Get("out")) : fs::path(a.positionals[0]) / "plots";
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw InputError(out.string() + ": cannot create the folder for the figures: " + ec.message());
  size_t n = 0;
  for (const std::string& v : vehicles)
    for (const std::string& f : render::WriteRunPlots(tables[v], v, out.string(), po)) {
      if (!a.Has("quiet")) std::cerr << "[fathom] plot -> " << f << "\n";
      ++n;
    }
  if (n == 0) std::cerr << "fathom: warning: nothing to plot (the logs have no t/x/y/state columns)\n";
  return kExitOk;
}

}  // namespace fathom
