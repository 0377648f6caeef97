// What both allocator plugins (static_allocation, qp_allocation) share with
// the host: reading the thrusters plugin's geometry and limits off the bus,
// the parameters common to both, and the log columns and metrics.
//
// Bus, at configure (written by the thrusters plugin, which the host
// configures before every other plugin of the vehicle):
//   "thruster_geometry"  6n  per thruster x y z dx dy dz, body FRD (m, unit)
//   "thruster_limits"    2n  per thruster min, max steady thrust (N)
//   "thruster_cmd_unit"   1  unit of "thruster_cmd": must be 2 (thrust in N)
// Each step: reads "tau" (6), writes "thruster_cmd" (n, N).
// "allocator" (1) counts the allocators of the vehicle: a second one is refused,
// since two of them would overwrite each other's thruster commands.
//
// Log columns (n thrusters, S the allocated rows):
//   f_1 .. f_n                commanded thrust (N)
//   sat_1 .. sat_n            +1 at its maximum, -1 at its minimum, 0 inside
//   alloc_err_X .. (rows S)   T_S f - tau_S (N, N m): the wrench not delivered
// Metrics (summary.json):
//   sat_time_1 .. sat_time_n  time the thruster was commanded at a limit (s;
//                             saturated updates x the update period, on the step grid)
//   sat_time_any              time at least one was (s)
//   max_alloc_err_X .. (S)    max |T_S f - tau_S| per row: X Y Z in N, K M N in N m
//                             (one per DOF: forces and moments are not compared)
// Warning (Finish): when a row's max_alloc_err exceeds 5 % of what the
// thrusters can produce on that row alone, one line per allocator naming each
// such DOF with its unit, the largest wrench commanded there and the range the
// thrusters give (sum over thrusters of T_ri times min or max thrust): the
// controller asks for more than the vehicle can do (lower its gains or its
// max_output).
#ifndef FATHOM_CONTROLLERS_ALLOCATION_COMMON_ALLOCATOR_IO_H_
#define FATHOM_CONTROLLERS_ALLOCATION_COMMON_ALLOCATOR_IO_H_

#include <fathom/marine/configuration_matrix.h>
#include <fathom/plugin.hpp>
#include <fathom/signals.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace fathom::allocation {

constexpr int kThrustUnit = 2;  // "thruster_cmd_unit": 0 rpm, 1 percent, 2 thrust (N), 3 pwm

struct ThrusterSetup {
  int n = 0;
  marine::Matrix6Xd T;     // configuration matrix, all six rows
  Eigen::VectorXd lo, hi;  // thrust limits (N)
  double* cmd = nullptr;   // "thruster_cmd"
  const double* tau = nullptr;
};

// Throws ParamError naming the fix when the thrusters plugin is missing or
// does not take thrust in N.
inline ThrusterSetup ReadThrusters(const Host& host, const std::string& plugin) {
  if (!host.vehicle()) throw ParamError("", 0, plugin + " is a vehicle plugin: put it inside a <vehicle>");
  const std::string add = "add <plugin file=\"thrusters\" command=\"thrust\"/> to this <vehicle>";
  const int geometry_size = host.SignalSize("thruster_geometry");
  if (geometry_size < 0)
    throw ParamError("", 0,
                     plugin + " needs the thrusters plugin: it allocates over the thruster poses and thrust limits "
                              "that plugin reads from the URDF. " + add);
  if (geometry_size == 0 || geometry_size % 6 != 0)
    throw ParamError("", 0, "bus signal 'thruster_geometry' has " + std::to_string(geometry_size) +
                                " numbers, expected 6 per thruster");
  ThrusterSetup s;
  s.n = geometry_size / 6;
  if (host.SignalSize("thruster_cmd_unit") != 1)
    throw ParamError("", 0, "the thrusters plugin does not announce the unit of thruster_cmd; " + add);
  const double unit = host.Signal("thruster_cmd_unit", 1)[0];
  if (unit != kThrustUnit) {
    const char* names[] = {"rpm", "percent", "thrust", "pwm"};
    const int u = static_cast<int>(unit);
    const std::string now = u >= 0 && u <= 3 ? std::string("command=\"") + names[u] + "\"" : "an unknown unit";
    throw ParamError("", 0,
                     "the thrusters plugin takes thruster_cmd as " + now + ", but " + plugin +
                         " writes thrust in N: set command=\"thrust\" on <plugin file=\"thrusters\" .../>");
  }
  if (host.SignalSize("thruster_limits") != 2 * s.n)
    throw ParamError("", 0, "bus signal 'thruster_limits' has " + std::to_string(host.SignalSize("thruster_limits")) +
                                " numbers, expected " + std::to_string(2 * s.n));
  const double* geometry = host.Signal("thruster_geometry", 6 * s.n);
  const double* limits = host.Signal("thruster_limits", 2 * s.n);
  try {
    s.T = marine::ConfigurationFromGeometry(geometry, s.n);
  } catch (const std::invalid_argument& e) {
    throw ParamError("", 0, std::string("thruster_geometry: ") + e.what());
  }
  s.lo.resize(s.n);
  s.hi.resize(s.n);
  for (int i = 0; i < s.n; ++i) {
    s.lo[i] = limits[2 * i];
    s.hi[i] = limits[2 * i + 1];
    if (!(s.lo[i] <= 0.0 && 0.0 <= s.hi[i] && s.lo[i] < s.hi[i]))
      throw ParamError("", 0,
                       "thruster " + std::to_string(i + 1) + " has thrust limits [" + FormatDouble(s.lo[i]) + ", " +
                           FormatDouble(s.hi[i]) + "] N: an allocator needs min <= 0 <= max and min < max");
  }
  double* count = host.Signal("allocator", 1);
  if (count[0] > 0.0)
    throw ParamError("", 0, "this vehicle already has an allocator; one allocator per vehicle writes thruster_cmd");
  count[0] += 1.0;
  s.cmd = host.Signal("thruster_cmd", s.n);
  s.tau = host.Signal(FATHOM_SIG_TAU, 6);
  return s;
}

inline std::vector<int> ReadRows(const Params& params) {
  try {
    return marine::ParseRows(params.String("rows", "all"));
  } catch (const std::invalid_argument& e) {
    throw ParamError("rows", params.Line("rows"), e.what());
  }
}

// `key` holds one value (for every thruster) or n values, each > 0.
inline Eigen::VectorXd ReadThrusterWeights(const Params& params, const std::string& key, int n) {
  const std::vector<double> v = params.Vector(key, {1.0});
  if (v.size() != 1 && static_cast<int>(v.size()) != n)
    throw ParamError(key, params.Line(key),
                     "expected 1 value or " + std::to_string(n) + " (one per thruster), got " + std::to_string(v.size()));
  Eigen::VectorXd w(n);
  for (int i = 0; i < n; ++i) w[i] = v.size() == 1 ? v[0] : v[static_cast<size_t>(i)];
  for (int i = 0; i < n; ++i)
    if (!(w[i] > 0.0)) throw ParamError(key, params.Line(key), "thruster weights must be > 0");
  return w;
}

// The allocated rows must be independent for the pseudo-inverse; the error
// suggests a subset that is.
inline std::string RankAdvice(const marine::Matrix6Xd& T, const std::vector<int>& rows, int rank) {
  return "rows " + marine::RowsText(rows) + " of the configuration matrix T have rank " + std::to_string(rank) +
         ": the thrusters cannot set these wrench components independently (`fathom vehicle MODEL` prints T). "
         "Allocate independent rows, e.g. rows=\"" + marine::RowsText(marine::IndependentRows(T, rows)) + "\"";
}

// Log columns and metrics shared by the allocators.
class AllocationRecord {
 public:
  void Configure(const Host& host, const ThrusterSetup& setup, const std::vector<int>& rows) {
    const int n = setup.n;
    rows_ = rows;
    tau_ = setup.tau;
    f_.assign(static_cast<size_t>(n), 0.0);
    sat_.assign(static_cast<size_t>(n), 0.0);
    err_.assign(rows.size(), 0.0);
    cap_lo_.assign(rows.size(), 0.0);
    cap_hi_.assign(rows.size(), 0.0);
    for (size_t k = 0; k < rows.size(); ++k)
      for (int i = 0; i < n; ++i) {
        const double a = setup.T(rows[k], i) * setup.lo[i], b = setup.T(rows[k], i) * setup.hi[i];
        cap_lo_[k] += std::min(a, b);
        cap_hi_[k] += std::max(a, b);
      }
    for (int i = 0; i < n; ++i) host.LogColumn("f_" + std::to_string(i + 1), &f_[static_cast<size_t>(i)]);
    for (int i = 0; i < n; ++i) host.LogColumn("sat_" + std::to_string(i + 1), &sat_[static_cast<size_t>(i)]);
    for (size_t k = 0; k < rows.size(); ++k)
      host.LogColumn(std::string("alloc_err_") + marine::RowNames()[static_cast<size_t>(rows[k])], &err_[k]);
    Reset();
  }
  void Reset() {
    std::fill(f_.begin(), f_.end(), 0.0);
    std::fill(sat_.begin(), sat_.end(), 0.0);
    std::fill(err_.begin(), err_.end(), 0.0);
    sat_steps_.assign(f_.size(), 0);
    max_err_.assign(err_.size(), 0.0);
    max_tau_.assign(err_.size(), 0.0);
    sat_any_ = 0;
  }
  // Running state: the logged values (held between updates) and the metric sums.
  template <class S>
  void State(S& s) {
    s(f_, sat_, err_, sat_steps_, max_err_, max_tau_, sat_any_, dt_);
  }
  void Record(const Eigen::VectorXd& f, const Eigen::VectorXi& flag, const Eigen::VectorXd& err, double dt) {
    bool any = false;
    for (size_t i = 0; i < f_.size(); ++i) {
      const Eigen::Index k = static_cast<Eigen::Index>(i);
      f_[i] = f[k];
      sat_[i] = flag[k];
      if (flag[k] != 0) ++sat_steps_[i], any = true;
    }
    if (any) ++sat_any_;
    dt_ = dt;
    for (size_t r = 0; r < err_.size(); ++r) {
      err_[r] = err[static_cast<Eigen::Index>(r)];
      max_err_[r] = std::max(max_err_[r], std::fabs(err_[r]));
      if (tau_) max_tau_[r] = std::max(max_tau_[r], std::fabs(tau_[rows_[r]]));
    }
  }
  void Report(const Host& host) const {
    for (size_t i = 0; i < sat_steps_.size(); ++i)
      host.Metric("sat_time_" + std::to_string(i + 1), GridTime(sat_steps_[i], dt_));
    host.Metric("sat_time_any", GridTime(sat_any_, dt_));
    std::string short_of;
    for (size_t r = 0; r < max_err_.size(); ++r) {
      const size_t row = static_cast<size_t>(rows_[r]);
      host.Metric(std::string("max_alloc_err_") + marine::RowNames()[row], max_err_[r]);
      const double span = cap_hi_[r] - cap_lo_[r];
      if (!(max_err_[r] > 0.05 * span)) continue;
      const std::string unit = row < 3 ? " N" : " N m";
      short_of += std::string(short_of.empty() ? "" : "; ") + marine::RowNames()[row] + " up to " +
                  Fixed(max_err_[r]) + unit + " short (commanded up to " + Fixed(max_tau_[r]) + unit +
                  ", the thrusters give " + Fixed(cap_lo_[r]) + " to " + Fixed(cap_hi_[r]) + unit +
                  " on this DOF alone)";
    }
    if (!short_of.empty())
      host.Warn("the thrusters could not deliver the commanded wrench: " + short_of +
                ". The controller asks for more than the vehicle can do: lower its gains or its max_output "
                "(alloc_err_<DOF> in the log shows when)");
  }

 private:
  static std::string Fixed(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", v);
    return buf;
  }
  std::vector<int> rows_;
  const double* tau_ = nullptr;
  std::vector<double> f_, sat_, err_;  // logged: addresses fixed at configure
  std::vector<double> cap_lo_, cap_hi_;  // per row: what the thrusters can produce on it alone (N, N m)
  std::vector<uint64_t> sat_steps_;
  std::vector<double> max_err_, max_tau_;
  uint64_t sat_any_ = 0;
  double dt_ = 0.0;
};

// Reads tau_S off the bus; throws on a non-finite component and warns once
// when a wrench component outside the allocated rows is nonzero.
class TauReader {
 public:
  void Configure(const Host& host, const double* tau, const std::vector<int>& rows, const std::string& plugin) {
    host_ = &host;
    tau_ = tau;
    rows_ = rows;
    plugin_ = plugin;
    tau_s_.setZero(static_cast<Eigen::Index>(rows.size()));
    warned_ = false;
  }
  void Reset() { warned_ = false; }
  // Running state: whether the warning was given (tau_s_ is rewritten by every Read).
  template <class S>
  void State(S& s) {
    s(warned_);
  }
  const Eigen::VectorXd& Read() {
    for (int k = 0; k < 6; ++k)
      if (!std::isfinite(tau_[k]))
        throw std::runtime_error(std::string("tau_") + marine::RowNames()[static_cast<size_t>(k)] + " is not a finite number");
    for (size_t r = 0; r < rows_.size(); ++r) tau_s_[static_cast<Eigen::Index>(r)] = tau_[rows_[r]];
    if (!warned_ && rows_.size() < 6) {
      for (int k = 0; k < 6; ++k) {
        if (tau_[k] == 0.0 || std::find(rows_.begin(), rows_.end(), k) != rows_.end()) continue;
        host_->Warn(std::string("tau_") + marine::RowNames()[static_cast<size_t>(k)] + " = " + FormatDouble(tau_[k]) +
                    " is ignored: " + plugin_ + " allocates rows=\"" + marine::RowsText(rows_) + "\" only");
        warned_ = true;
        break;
      }
    }
    return tau_s_;
  }

 private:
  const Host* host_ = nullptr;
  const double* tau_ = nullptr;
  std::vector<int> rows_;
  std::string plugin_;
  Eigen::VectorXd tau_s_;
  bool warned_ = false;
};

}  // namespace fathom::allocation

#endif  // FATHOM_CONTROLLERS_ALLOCATION_COMMON_ALLOCATOR_IO_H_
