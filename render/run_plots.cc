#include "render/run_plots.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include <fathom/text.h>

#include "render/plot.h"
#include "sim/error.h"

namespace fathom::render {

const std::vector<double>* LogTable::Find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return &columns[i];
  return nullptr;
}

namespace {

namespace fs = std::filesystem;
constexpr double kDeg = 180.0 / 3.14159265358979323846;
// matplotlib's "tab10": told apart easily, also in print.
constexpr std::array<uint32_t, 10> kPalette = {0x1f77b4, 0xd62728, 0x2ca02c, 0xff7f0e, 0x9467bd,
                                               0x8c564b, 0xe377c2, 0x7f7f7f, 0xbcbd22, 0x17becf};
constexpr uint32_t kPathGrey = 0x555555;

struct VarInfo {
  const char* name;
  const char* title;
  const char* unit;
  bool angle;
};
constexpr std::array<VarInfo, 12> kVars = {{{"x", "x (North)", "m", false},
                                            {"y", "y (East)", "m", false},
                                            {"z", "z (depth)", "m", false},
                                            {"roll", "roll", "deg", true},
                                            {"pitch", "pitch", "deg", true},
                                            {"yaw", "yaw", "deg", true},
                                            {"u", "u (surge)", "m/s", false},
                                            {"v", "v (sway)", "m/s", false},
                                            {"w", "w (heave)", "m/s", false},
                                            {"p", "p (roll rate)", "deg/s", true},
                                            {"q", "q (pitch rate)", "deg/s", true},
                                            {"r", "r (yaw rate)", "deg/s", true}}};
constexpr std::array<const char*, 6> kTau = {"X", "Y", "Z", "K", "M", "N"};

uint32_t RunColour(size_t k) { return kPalette[k % kPalette.size()]; }

std::vector<double> Scaled(const std::vector<double>& v, double k) {
  std::vector<double> out(v);
  if (k != 1.0)
    for (double& x : out) x *= k;
  return out;
}

bool NonZero(const std::vector<double>* v) {
  if (!v) return false;
  for (double x : *v)
    if (std::isfinite(x) && x != 0.0) return true;
  return false;
}

// A series of column `y` against t, or none if the run lacks either.
bool AddSeries(PlotPanel* panel, const LogTable& run, const std::string& y, double scale, std::string label,
               uint32_t rgb, bool dashed, double width = 1.5) {
  const std::vector<double>* t = run.Find("t");
  const std::vector<double>* v = run.Find(y);
  if (!t || !v) return false;
  PlotSeries s;
  s.label = std::move(label);
  s.x = *t;
  s.y = Scaled(*v, scale);
  if (scale == kDeg)  // a wrap of an angle (+-180 deg) breaks the line instead of crossing the panel
    for (size_t k = 1; k < s.y.size(); ++k)
      if (std::fabs(s.y[k] - s.y[k - 1]) > 180.0) s.x.insert(s.x.begin() + k, NAN), s.y.insert(s.y.begin() + k, NAN), ++k;
  s.rgb = rgb;
  s.dashed = dashed;
  s.width_px = width;
  panel->series.push_back(std::move(s));
  return true;
}

// The reference column of a state variable: the controller's ref_<v>, else the guidance's g_ref_<v>.
std::string RefColumn(const LogTable& run, const std::string& var) {
  for (const std::string& c : {"ref_" + var, "g_ref_" + var})
    if (run.Find(c)) return c;
  return "";
}

class Writer {
 public:
  Writer(const std::vector<LogTable>& runs, const std::string& vehicle, const std::string& dir, int width)
      : runs_(runs), vehicle_(vehicle), dir_(dir), width_(width) {}

  void Write(const std::string& kind, PlotFigure fig) {
    if (fig.panels.empty()) return;
    fig.width = width_;
    const std::string file = (fs::path(dir_) / (vehicle_ + "_" + kind + ".png")).string();
    WritePlotPng(file, fig);
    written_.push_back(file);
  }
  std::string Title(const std::string& what) const {
    std::string t = what + ": " + vehicle_;
    if (runs_.size() == 1) return t + " (" + runs_[0].run + ")";
    t += " (";
    for (size_t k = 0; k < runs_.size(); ++k) t += (k ? ", " : "") + runs_[k].run;
    return t + ")";
  }
  std::string RunTitle(const std::string& what, const LogTable& run) const {
    return what + ": " + vehicle_ + " (" + run.run + ")";
  }
  // The run's name in a legend: "" for a single run (no legend needed), else the run.
  std::string Label(size_t k, const std::string& what) const {
    if (runs_.size() == 1) return what;
    return what.empty() ? runs_[k].run : runs_[k].run + " " + what;
  }
  std::vector<std::string> written_;

 private:
  const std::vector<LogTable>& runs_;
  std::string vehicle_, dir_;
  int width_;
};

void TopView(Writer& w, const std::vector<LogTable>& runs) {
  PlotPanel p;
  p.x_label = "y (East), m";
  p.y_label = "x (North), m";
  p.equal_aspect = true;
  bool any_path = false;
  for (size_t k = 0; k < runs.size(); ++k) {
    const std::vector<double>* x = runs[k].Find("x");
    const std::vector<double>* y = runs[k].Find("y");
    if (!x || !y) continue;
    const std::vector<double>* px = runs[k].Find("path_ref_x");
    const std::vector<double>* py = runs[k].Find("path_ref_y");
    // The paths are drawn grey under the trajectories, one legend entry: the
    // runs of one comparison follow the same path, each trace as far as it got.
    if (px && py) {
      // Dashed, under the trajectories; grey when one run is drawn.
      PlotSeries s;
      s.label = any_path ? "" : "path";
      any_path = true;
      s.x = *py, s.y = *px;
      s.rgb = kPathGrey;
      s.dashed = true;
      s.width_px = 1.2;
      p.series.insert(p.series.begin(), std::move(s));
    }
    PlotSeries s;
    s.label = w.Label(k, "vehicle");
    s.x = *y, s.y = *x;
    s.rgb = RunColour(k);
    s.width_px = 2.0;
    p.series.push_back(s);
    if (x->empty() || y->empty()) continue;
    PlotSeries start;  // an isolated point is drawn as a dot
    start.x = {y->front()};
    start.y = {x->front()};
    start.rgb = RunColour(k);
    start.width_px = 7;
    p.series.push_back(start);
  }
  if (p.series.empty()) return;
  PlotFigure fig;
  fig.title = w.Title("top view");
  fig.panel_height = 760;
  fig.panels.push_back(std::move(p));
  w.Write("top", std::move(fig));
}

void States(Writer& w, const std::vector<LogTable>& runs) {
  std::vector<size_t> vars;
  for (size_t i = 0; i < kVars.size(); ++i)
    for (const LogTable& r : runs)
      if (!RefColumn(r, kVars[i].name).empty()) {
        vars.push_back(i);
        break;
      }
  if (vars.empty()) vars = {2, 5, 6, 7, 11};  // z yaw u v r
  PlotFigure fig;
  fig.title = w.Title("states and references");
  for (size_t i : vars) {
    const VarInfo& v = kVars[i];
    PlotPanel p;
    p.title = v.title;
    p.x_label = "t, s";
    p.y_label = std::string(v.name) + ", " + v.unit;
    const double k = v.angle ? kDeg : 1.0;
    for (size_t r = 0; r < runs.size(); ++r) {
      const std::string ref = RefColumn(runs[r], v.name);
      if (!ref.empty()) AddSeries(&p, runs[r], ref, k, w.Label(r, "reference"), runs.size() == 1 ? 0x222222 : RunColour(r), true, 1.3);
      AddSeries(&p, runs[r], v.name, k, w.Label(r, runs.size() == 1 ? "state" : ""), RunColour(r), false);
    }
    if (!p.series.empty()) fig.panels.push_back(std::move(p));
  }
  w.Write("states", std::move(fig));
}

void Tau(Writer& w, const std::vector<LogTable>& runs) {
  PlotFigure fig;
  fig.title = w.Title("commanded body wrench tau");
  for (size_t c = 0; c < kTau.size(); ++c) {
    const std::string col = std::string("tau_") + kTau[c];
    bool used = false;
    for (const LogTable& r : runs) used = used || NonZero(r.Find(col));
    if (!used) continue;
    PlotPanel p;
    p.title = col;
    p.x_label = "t, s";
    p.y_label = col + (c < 3 ? ", N" : ", N m");
    for (size_t r = 0; r < runs.size(); ++r) AddSeries(&p, runs[r], col, 1.0, w.Label(r, ""), RunColour(r), false);
    fig.panels.push_back(std::move(p));
  }
  w.Write("tau", std::move(fig));
}

// Columns prefix_1, prefix_2, ... of a run, in order.
std::vector<std::string> Numbered(const LogTable& run, const std::string& prefix) {
  std::vector<std::string> out;
  for (int i = 1; run.Find(prefix + std::to_string(i)); ++i) out.push_back(prefix + std::to_string(i));
  return out;
}

void Thrusters(Writer& w, const std::vector<LogTable>& runs) {
  for (size_t r = 0; r < runs.size(); ++r) {
    const LogTable& run = runs[r];
    const std::vector<std::string> thrust = Numbered(run, "thrust_"), cmd = Numbered(run, "f_"),
                                   sat = Numbered(run, "sat_");
    if (thrust.empty() && cmd.empty()) continue;
    PlotFigure fig;
    fig.title = w.RunTitle("thrusters", run);
    const auto panel = [&](const std::vector<std::string>& cols, const std::string& title) {
      PlotPanel p;
      p.title = title;
      p.x_label = "t, s";
      p.y_label = "N";
      for (size_t i = 0; i < cols.size(); ++i)
        AddSeries(&p, run, cols[i], 1.0, std::to_string(i + 1), kPalette[i % kPalette.size()], false, 1.2);
      if (!p.series.empty()) fig.panels.push_back(std::move(p));
    };
    panel(thrust, "thrust delivered (thrust_i)");
    panel(cmd, "thrust commanded by the allocator (f_i)");
    PlotPanel s;
    s.title = "thrusters saturated";
    s.x_label = "t, s";
    s.y_label = "count";
    if (!AddSeries(&s, run, "m_sat_count", 1.0, "", 0xd62728, false) && !sat.empty() && run.Find("t")) {
      PlotSeries sum;
      sum.x = *run.Find("t");
      sum.y.assign(sum.x.size(), 0.0);
      for (const std::string& c : sat) {
        const std::vector<double>& v = *run.Find(c);
        for (size_t k = 0; k < v.size() && k < sum.y.size(); ++k) sum.y[k] += v[k] != 0.0 ? 1.0 : 0.0;
      }
      sum.rgb = 0xd62728;
      s.series.push_back(std::move(sum));
    }
    if (!s.series.empty()) fig.panels.push_back(std::move(s));
    w.Write(runs.size() == 1 ? "thrusters" : run.run + "_thrusters", std::move(fig));
  }
}

void CrossTrack(Writer& w, const std::vector<LogTable>& runs) {
  PlotPanel p;
  p.title = "cross-track error (+ to starboard of the path)";
  p.x_label = "t, s";
  p.y_label = "cte, m";
  for (size_t r = 0; r < runs.size(); ++r) AddSeries(&p, runs[r], "cte", 1.0, w.Label(r, ""), RunColour(r), false);
  if (p.series.empty()) return;
  PlotFigure fig;
  fig.title = w.Title("cross-track error");
  fig.panels.push_back(std::move(p));
  w.Write("cte", std::move(fig));
}

void Columns(Writer& w, const std::vector<LogTable>& runs, const std::vector<std::string>& cols) {
  PlotFigure fig;
  fig.title = w.Title("log columns");
  for (const std::string& c : cols) {
    PlotPanel p;
    p.title = c;
    p.x_label = "t, s";
    p.y_label = c;
    for (size_t r = 0; r < runs.size(); ++r) AddSeries(&p, runs[r], c, 1.0, w.Label(r, ""), RunColour(r), false);
    if (p.series.empty()) {
      std::string have;
      for (const std::string& n : runs[0].names) have += (have.empty() ? "" : " ") + n;
      throw InputError("--columns: no run has a column '" + c + "'" + DidYouMean(c, runs[0].names) + "; " +
                       runs[0].path + " has: " + have);
    }
    fig.panels.push_back(std::move(p));
  }
  w.Write("columns", std::move(fig));
}

}  // namespace

std::vector<std::string> WriteRunPlots(const std::vector<LogTable>& runs, const std::string& vehicle,
                                       const std::string& out_dir, const RunPlotOptions& options) {
  if (runs.empty()) return {};
  Writer w(runs, vehicle, out_dir, options.width);
  if (!options.columns.empty()) {
    Columns(w, runs, options.columns);
    return w.written_;
  }
  TopView(w, runs);
  States(w, runs);
  Tau(w, runs);
  Thrusters(w, runs);
  CrossTrack(w, runs);
  return w.written_;
}

}  // namespace fathom::render
