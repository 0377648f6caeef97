#include "sysid/log_data.h"

#include <algorithm>
#include <cerrno>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <optional>
#include <stdexcept>

#include <fathom/input_file.h>
#include <fathom/marine/names.h>
#include <fathom/text.h>

#include "sim/error.h"
#include "sysid/structure.h"
#include "sysid/thruster_wrench.h"

namespace fathom::sysid {
namespace {

// The body wrench's log columns: tau_X .. tau_N.
const std::array<std::string, 6>& TauNames() {
  static const std::array<std::string, 6> kNames = [] {
    std::array<std::string, 6> n;
    for (size_t k = 0; k < 6; ++k) n[k] = std::string("tau_") + marine::kWrenchNames[k];
    return n;
  }();
  return kNames;
}

// A missing value in a log cell: nan, inf or infinity, any case, optional
// sign (what loggers write for a dropped sample). Such rows are skipped and
// counted; anything else must be a number (<fathom/text.h>).
bool IsMissingValue(std::string s) {
  if (!s.empty() && (s[0] == '+' || s[0] == '-')) s.erase(0, 1);
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s == "nan" || s == "inf" || s == "infinity";
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t' || s[b] == '"' || s[b] == '\r')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t' || s[e - 1] == '"' || s[e - 1] == '\r')) --e;
  return s.substr(b, e - b);
}

std::vector<std::string> Split(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t c = line.find(',', start);
    out.push_back(Trim(line.substr(start, c == std::string::npos ? std::string::npos : c - start)));
    if (c == std::string::npos) break;
    start = c + 1;
  }
  return out;
}

bool IsThrusterName(const std::string& name, const char* prefix) {
  const std::string p = prefix;
  if (name.compare(0, p.size(), p) != 0 || name.size() == p.size()) return false;
  return std::all_of(name.begin() + p.size(), name.end(), [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

void ParseColumnMapping(const std::string& arg, std::map<std::string, std::string>* map) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == arg.size())
    throw std::invalid_argument("--map: expected NAME=COLUMN (e.g. u=dvl_vx), got '" + arg + "'");
  const std::string name = arg.substr(0, eq);
  std::vector<std::string> known = {"t"};
  for (const char* n : kStateNames) known.push_back(n);
  for (const std::string& n : TauNames()) known.push_back(n);
  known.push_back("yaw");
  if (std::find(known.begin(), known.end(), name) == known.end() && !IsThrusterName(name, "thrust_") &&
      !IsThrusterName(name, "rpm_"))
    throw std::invalid_argument("--map: '" + name + "' is not a quantity identify reads" + DidYouMean(name, known) +
                                "; it reads t, u v w p q r, roll pitch yaw, tau_X..tau_N, thrust_<i>, rpm_<i>");
  (*map)[name] = arg.substr(eq + 1);
}

LogData LoadLog(const std::string& path, const LogOptions& options, const std::array<bool, 8>& needed_state,
                const std::array<bool, 6>& needed_tau) {
  std::string text;
  const std::string problem = ReadInputFile(path, kLogFile, &text);
  if (!problem.empty()) throw InputError(path, 0, problem);
  return LoadLogText(text, path, options, needed_state, needed_tau);
}

LogData LoadLogText(const std::string& text, const std::string& path, const LogOptions& options,
                    const std::array<bool, 8>& needed_state, const std::array<bool, 6>& needed_tau) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || Trim(line).empty()) throw InputError(path, 1, "empty log: expected a CSV header row");
  const std::vector<std::string> header = Split(line);
  std::map<std::string, int> index;
  for (size_t i = 0; i < header.size(); ++i) index.emplace(header[i], static_cast<int>(i));

  LogData d;
  d.path = path;
  // The log's column for a fathom name: the user's --map, else the name itself.
  auto mapped = [&](const std::string& name) {
    auto m = options.map.find(name);
    return m != options.map.end() ? m->second : name;
  };
  auto has = [&](const std::string& name) { return index.count(mapped(name)) > 0; };
  auto column = [&](const std::string& name) -> std::optional<int> {
    const std::string col = mapped(name);
    auto it = index.find(col);
    if (it == index.end()) {
      if (options.map.count(name))
        throw InputError(path, 1, "--map " + name + "=" + col + ": the log has no column '" + col + "'" +
                                      DidYouMean(col, header));
      return std::nullopt;
    }
    d.columns[name] = col;
    return it->second;
  };
  auto require = [&](const std::string& name, const std::string& why) {
    std::optional<int> c = column(name);
    if (!c) {
      std::string have;
      for (size_t i = 0; i < header.size() && i < 40; ++i) have += (i ? " " : "") + header[i];
      // One-letter names are all "close" to each other: no suggestion for them.
      throw InputError(path, 1, "no column '" + name + "' (" + why + ")" +
                                    (name.size() > 2 ? DidYouMean(name, header) : std::string()) +
                                    "; the log has: " + have + (header.size() > 40 ? " ..." : "") +
                                    ". Name yours with --map " + name + "=COLUMN");
    }
    return *c;
  };

  const int t_col = require("t", "time, s");
  std::array<int, 8> state_col;
  for (int i = 0; i < 8; ++i) {
    const std::string n = kStateNames[i];
    std::optional<int> c;
    // A sensor's measured channel when the log has it and the user did not map this one.
    if (!options.true_state && !options.map.count(n) && index.count(n + "_meas")) {
      c = index.at(n + "_meas");
      d.columns[n] = n + "_meas";
    } else if (needed_state[i]) {
      c = require(n, i < 6 ? "a fitted velocity" : "attitude, integrated by this structure");
    } else {
      c = column(n);
    }
    state_col[i] = c ? *c : -1;
  }
  d.attitude_logged = state_col[6] >= 0 && state_col[7] >= 0;
  // Heading, for a current (optional: without it the current's direction is
  // relative to the heading integrated from the rates).
  int yaw_col = -1;
  if (options.read_yaw) {
    if (!options.true_state && !options.map.count("yaw") && index.count("yaw_meas")) {
      yaw_col = index.at("yaw_meas");
      d.columns["yaw"] = "yaw_meas";
    } else if (std::optional<int> c = column("yaw")) {
      yaw_col = *c;
    }
  }

  // Input: body wrench or per-thruster thrust/RPM.
  LogInput input = options.input;
  bool has_tau = true;
  for (size_t i = 0; i < 6; ++i) has_tau &= !needed_tau[i] || has(TauNames()[i]);
  const bool have_model = !options.model_urdf.empty();
  if (input == LogInput::kAuto) {
    if (has("thrust_1") && have_model) input = LogInput::kThrust;
    else if (!has_tau && has("rpm_1") && have_model) input = LogInput::kRpm;
    else input = LogInput::kTau;
  }
  std::array<int, 6> tau_col{-1, -1, -1, -1, -1, -1};
  std::vector<int> thr_col;
  std::optional<ThrusterWrench> thrusters;
  if (input == LogInput::kTau) {
    for (size_t i = 0; i < 6; ++i) {
      const std::string& name = TauNames()[i];
      const std::optional<int> c = needed_tau[i]
                                       ? std::optional<int>(require(name, "body wrench, N / N m; or use --input thrust|rpm"))
                                       : column(name);
      tau_col[i] = c ? *c : -1;
    }
    d.input = "tau";
  } else {
    thrusters = ThrusterWrench::FromModel(options.model_urdf);
    const char* prefix = input == LogInput::kThrust ? "thrust_" : "rpm_";
    for (int i = 0; i < thrusters->count(); ++i)
      thr_col.push_back(require(prefix + std::to_string(i + 1),
                                input == LogInput::kThrust ? "thrust of thruster " + std::to_string(i + 1) + ", N"
                                                           : "RPM of thruster " + std::to_string(i + 1)));
    d.input = std::string(input == LogInput::kThrust ? "thrust" : "rpm") + " (" +
              std::to_string(thrusters->count()) + " thrusters, " + options.model_urdf + ")";
  }

  std::vector<int> used = {t_col};
  for (int i = 0; i < 8; ++i)
    if (state_col[i] >= 0) used.push_back(state_col[i]);
  for (int c : tau_col)
    if (c >= 0) used.push_back(c);
  if (yaw_col >= 0) used.push_back(yaw_col);
  used.insert(used.end(), thr_col.begin(), thr_col.end());

  std::vector<double> v(header.size());
  std::vector<double> cmd(thr_col.size());
  int line_no = 1;
  std::string next;
  // Reads ahead to the next non-empty line, so that the last data row is known
  // as such even when blank lines follow it (a truncated last row is skipped).
  int next_no = line_no;
  auto read_next = [&]() {
    while (std::getline(in, next)) {
      ++next_no;
      if (!Trim(next).empty()) return true;
    }
    return false;
  };
  bool have_next = read_next();
  while (have_next) {
    line = next;
    line_no = next_no;
    have_next = read_next();
    ++d.rows;
    const std::vector<std::string> f = Split(line);
    if (f.size() != header.size()) {
      if (!have_next) {
        ++d.skipped_truncated;
        continue;
      }
      throw InputError(path, line_no, std::to_string(f.size()) + " fields, the header has " +
                                          std::to_string(header.size()));
    }
    bool finite = true;
    for (int c : used) {
      const std::string& s = f[c];
      if (s.empty() || IsMissingValue(s)) {
        v[c] = NAN;
      } else if (!ParseNumber(s, &v[c])) {
        throw InputError(path, line_no, "column '" + header[c] + "': '" + s + "' is not a number");
      }
      if (!std::isfinite(v[c])) finite = false;
    }
    if (!finite) {
      ++d.skipped_nan;
      continue;
    }
    if (!d.t.empty() && !(v[t_col] > d.t.back())) {
      ++d.skipped_time;
      continue;
    }
    std::array<double, 8> x{};
    for (int i = 0; i < 8; ++i) x[i] = state_col[i] >= 0 ? v[state_col[i]] : 0.0;
    std::array<double, 6> tau{};
    if (thrusters) {
      for (size_t k = 0; k < thr_col.size(); ++k) cmd[k] = v[thr_col[k]];
      const Eigen::Matrix<double, 6, 1> w =
          thrusters->Wrench(cmd, input == LogInput::kThrust ? ThrusterInput::kThrust : ThrusterInput::kRpm);
      for (int i = 0; i < 6; ++i) tau[i] = w[i];
    } else {
      for (int i = 0; i < 6; ++i) tau[i] = tau_col[i] >= 0 ? v[tau_col[i]] : 0.0;
    }
    d.t.push_back(v[t_col]);
    if (yaw_col >= 0) d.yaw.push_back(v[yaw_col]);
    d.x.push_back(x);
    d.tau.push_back(tau);
  }

  // Segments: a step longer than 5x the median is a gap.
  if (d.t.size() >= 2) {
    std::vector<double> dt(d.t.size() - 1);
    for (size_t i = 0; i + 1 < d.t.size(); ++i) dt[i] = d.t[i + 1] - d.t[i];
    std::vector<double> sorted = dt;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    d.median_dt = sorted[sorted.size() / 2];
    d.segment_begin.push_back(0);
    for (size_t i = 0; i < dt.size(); ++i)
      if (dt[i] > 5.0 * d.median_dt) {
        d.segment_begin.push_back(i + 1);
        ++d.gaps;
      }
  } else if (!d.t.empty()) {
    d.segment_begin.push_back(0);
  }
  return d;
}

}  // namespace fathom::sysid
