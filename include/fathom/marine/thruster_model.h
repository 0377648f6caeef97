// The thruster model (marine-model layer): per-thruster commands -> rotor
// speeds -> thrusts -> the body wrench they put on the vehicle. The thrusters
// plugin steps it (plugins/thrusters/thrusters.cc), `fathom identify` and
// `fathom vehicle` evaluate it; thruster_config.h reads it from a URDF.
// Frames: body FRD at the body origin; SI.
//
// Chain, per thruster i, each actuate step at time t with step dt:
//   c_i(t)    command (the plugin: bus "thruster_cmd", written by an allocator)
//   delay     c_i is used as it was at t - delay (zero-order hold between the
//             allocator's samples; before any sample: 0). A delay that is not a
//             whole number of steps acts as the next whole number of steps.
//   set-point n_c = the command in rotor units (RPM):
//               command="rpm"      n_c = c
//               command="percent"  n_c = c/100 * max_rpm (c < 0: c/100 * |min_rpm|)
//               command="thrust"   n_c = F^-1(c), the static curve inverted (the
//                                  smallest |n| when the curve is flat), so an
//                                  allocator can work in newtons
//               command="pwm"      n_c = table pwm -> rpm (tables with a pwm column)
//             then saturated to [min_rpm, max_rpm] and zeroed inside the dead zone
//             |n_c| < dead_zone.
//   rotor     n(t), RPM, starting at rest (n = 0):
//               zero_order   n = n_c
//               first_order  tau dn/dt = n_c - n, advanced with the exact
//                            zero-order-hold discretisation
//                              n(t + dt) = n_c + (n(t) - n_c) exp(-dt/tau)
//                            (no discretisation error: n reaches 63.2 % of a step
//                            at t = tau for any dt)
//               yoerger      dn/dt = alpha (n_c|n_c| - n|n|)
//                            Yoerger, Cooke & Slotine (1990), "The influence of
//                            thruster dynamics on underwater vehicle behavior and
//                            their incorporation into control system design",
//                            IEEE J. Oceanic Eng. 15(3); Fossen (2011) sec. 9.4.
//                            Their rotor is dn/dt = beta u - alpha n|n| for a motor
//                            drive u; UUV Simulator's ThrusterDynamicsYoerger
//                            integrates exactly that with explicit Euler. Here the
//                            drive is the one that holds the set-point in steady
//                            state, u = (alpha/beta) n_c|n_c|, so the command keeps
//                            its meaning (steady n = n_c) and beta drops out. The
//                            response is slow near zero and fast at high speed
//                            (linearised time constant 1/(2 alpha |n|)). It is
//                            advanced with the exact solution for a held n_c
//                            (tanh / coth / tan branches), again free of
//                            discretisation error.
//             Stepped alone (Step), the force acting during [t, t + dt] is the
//             one at n(t): the rotor state is sampled at the start of the step,
//             then advanced. A 4th-order integrator also asks for the force at
//             its stages inside the step (WrenchAt): there the rotors follow the
//             exact solution above from n(t), so the force is that of n(t + s).
//   thrust    f_i = F(n):
//               quadratic   F = forward_coefficient n^2   (n >= 0)
//                           F = reverse_coefficient n^2   (n < 0; the coefficient
//                                                          is negative, as in the URDF)
//               table       piecewise linear in the table's rpm column, thrust
//                           non-decreasing in rpm (a flat dead band is fine)
//   wrench    tau = sum_i f_i [d_i ; r_i x d_i] = T f (X Y Z K M N at the body
//             origin; the plugin adds it to bus "wrench"), with r_i the thruster
//             position and d_i the unit direction of the force of a positive
//             thrust, body FRD.
//             T (6 x n) is the thruster configuration matrix.
//
// Table file (ParseThrustTable, MakeTableModel): a header row naming the
// columns, then one row per point, comma separated, '#' starts a comment line. Columns (case-insensitive): rpm, pwm (us),
// thrust (N) or thrust_kgf (kgf, x 9.80665); others (current, power ...) are
// ignored. rpm is signed (negative in reverse), rows in increasing rpm (or pwm).
// With rpm and pwm (Blue Robotics' T200 data has both) the rotor is in RPM and
// command="pwm" maps pulse width to RPM through the table. With pwm but no rpm,
// the rotor variable is the pulse width offset pwm - pwm_neutral in us (logged as
// rpm_i; dead_zone then is in us too) and its range is the table's. A table's
// thrust at rest (rotor 0) must be 0.
#ifndef FATHOM_MARINE_THRUSTER_MODEL_H_
#define FATHOM_MARINE_THRUSTER_MODEL_H_

#include <fathom/text.h>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <deque>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace fathom::marine {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using ConfigurationMatrix = Eigen::Matrix<double, 6, Eigen::Dynamic>;

constexpr double kStandardGravity = 9.80665;  // m/s^2, kgf -> N
constexpr double kRpmPerRadPerSecond = 60.0 / (2.0 * M_PI);

// Piecewise-linear y(x), x strictly increasing, held constant outside [x0, xn].
inline double Interpolate(const std::vector<double>& x, const std::vector<double>& y, double v) {
  if (v <= x.front()) return y.front();
  if (v >= x.back()) return y.back();
  const size_t i = static_cast<size_t>(std::upper_bound(x.begin(), x.end(), v) - x.begin());  // x[i-1] <= v < x[i]
  const double a = (v - x[i - 1]) / (x[i] - x[i - 1]);
  return y[i - 1] + a * (y[i] - y[i - 1]);
}

// The static thrust curve F(n), n in rotor units (RPM), F in N.
class ThrustCurve {
 public:
  ThrustCurve() = default;

  static ThrustCurve Quadratic(double forward, double reverse) {
    if (!(forward > 0.0) || !std::isfinite(forward))
      throw std::invalid_argument("forward_coefficient must be > 0 (F = forward_coefficient RPM^2 for RPM >= 0)");
    if (!(reverse < 0.0) || !std::isfinite(reverse))
      throw std::invalid_argument(
          "reverse_coefficient must be < 0 (F = reverse_coefficient RPM^2 for RPM < 0, e.g. -2.4304e-6)");
    ThrustCurve c;
    c.table_ = false;
    c.forward_ = forward;
    c.reverse_ = reverse;
    return c;
  }

  // Rotor values strictly increasing, thrust non-decreasing, at least 2 points.
  static ThrustCurve Table(std::vector<double> rotor, std::vector<double> thrust) {
    if (rotor.size() != thrust.size() || rotor.size() < 2)
      throw std::invalid_argument("a thrust table needs at least 2 points");
    for (size_t i = 0; i < rotor.size(); ++i) {
      if (!std::isfinite(rotor[i]) || !std::isfinite(thrust[i]))
        throw std::invalid_argument("a thrust table holds a non-finite number");
      if (i > 0 && !(rotor[i] > rotor[i - 1]))
        throw std::invalid_argument("table rotor values must increase strictly");
      if (i > 0 && thrust[i] < thrust[i - 1])
        throw std::invalid_argument("table thrust must not decrease as the rotor speed increases");
    }
    ThrustCurve c;
    c.table_ = true;
    c.x_ = std::move(rotor);
    c.f_ = std::move(thrust);
    return c;
  }

  bool is_table() const { return table_; }
  double forward() const { return forward_; }
  double reverse() const { return reverse_; }
  // Rotor range a table covers (infinite for the quadratic curve).
  double rotor_min() const { return table_ ? x_.front() : -std::numeric_limits<double>::infinity(); }
  double rotor_max() const { return table_ ? x_.back() : std::numeric_limits<double>::infinity(); }

  double Thrust(double n) const {
    if (table_) return Interpolate(x_, f_, n);
    return (n >= 0.0 ? forward_ : reverse_) * n * n;
  }

  // The rotor value with steady thrust f; among several (a flat dead band) the
  // one nearest zero; beyond the reachable thrust the nearest end. The result is
  // clamped to [lo, hi].
  double Rotor(double f, double lo, double hi) const {
    double n = 0.0;
    if (!table_) {
      n = f >= 0.0 ? std::sqrt(f / forward_) : -std::sqrt(f / reverse_);
    } else {
      const size_t m = x_.size();
      // x_lo = inf{x : F(x) >= f}, x_hi = sup{x : F(x) <= f}; F is non-decreasing.
      double x_lo = x_.back();
      if (f <= f_.front()) {
        x_lo = x_.front();
      } else {
        for (size_t i = 1; i < m; ++i)
          if (f_[i] >= f) {  // f_[i-1] < f <= f_[i]
            x_lo = x_[i - 1] + (f - f_[i - 1]) / (f_[i] - f_[i - 1]) * (x_[i] - x_[i - 1]);
            break;
          }
      }
      double x_hi = x_.front();
      if (f >= f_.back()) {
        x_hi = x_.back();
      } else {
        for (size_t j = m - 1; j-- > 0;)
          if (f_[j] <= f) {  // f_[j] <= f < f_[j+1]
            x_hi = x_[j] + (f - f_[j]) / (f_[j + 1] - f_[j]) * (x_[j + 1] - x_[j]);
            break;
          }
      }
      n = std::clamp(0.0, std::min(x_lo, x_hi), std::max(x_lo, x_hi));
    }
    return std::clamp(n, lo, hi);
  }

 private:
  bool table_ = false;
  double forward_ = 0.0, reverse_ = 0.0;
  std::vector<double> x_, f_;
};

enum class Dynamics { kZeroOrder, kFirstOrder, kYoerger };
enum class Command { kRpm, kPercent, kThrust, kPwm };

// tau dn/dt = s - n over dt with s held: exact.
inline double FirstOrderStep(double n, double s, double tau, double dt) {
  return s + (n - s) * std::exp(-dt / tau);
}

// dn/dt = alpha (s|s| - n|n|) over dt with s held: the exact solution.
inline double YoergerStep(double n, double s, double alpha, double dt) {
  // Symmetric under (n, s) -> (-n, -s): solve for s >= 0.
  if (s < 0.0) return -YoergerStep(-n, -s, alpha, dt);
  const double a = s;  // sqrt(s|s|)
  double t = dt;
  if (n < 0.0) {
    // dn/dt = alpha (a^2 + n^2) > 0: n rises towards 0.
    if (a == 0.0) return n / (1.0 - alpha * n * t);  // never crosses 0
    const double u0 = std::atan(n / a);                // in (-pi/2, 0)
    const double t0 = -u0 / (alpha * a);               // time to reach 0
    if (t < t0) return a * std::tan(alpha * a * t + u0);
    t -= t0;
    n = 0.0;
  }
  if (a == 0.0) return n / (1.0 + alpha * n * t);  // n >= 0, dn/dt = -alpha n^2
  if (n == a) return a;
  if (n < a) return a * std::tanh(alpha * a * t + std::atanh(n / a));
  // n > a: n = a coth(u), u0 = acoth(n/a).
  const double u = alpha * a * t + 0.5 * std::log((n + a) / (n - a));
  return a / std::tanh(u);
}

// Transport delay with zero-order hold: Value(t) is the last sample pushed at a
// time <= t - delay, or zeros before the first one.
class TransportDelay {
 public:
  TransportDelay() = default;
  TransportDelay(double delay, int size) : delay_(delay), size_(size) {}

  void Reset() { samples_.clear(); }
  // Running state: the command samples still waiting out the delay.
  template <class S>
  void State(S& s) {
    s(samples_);
  }
  // The `size` values acting at t (valid until the next call). `tol` absorbs
  // rounding of the sample times (a small fraction of a step). Without a
  // delay it is `value` itself: no copy, no allocation.
  const double* Apply(double t, const double* value, double tol) {
    if (delay_ <= 0.0) return value;
    samples_.emplace_back(t, std::vector<double>(value, value + size_));
    const double when = t - delay_ + tol;
    // Drop samples superseded by a later one that is already due.
    while (samples_.size() > 1 && samples_[1].first <= when) samples_.pop_front();
    if (samples_.front().first <= when) return samples_.front().second.data();
    zeros_.assign(static_cast<size_t>(size_), 0.0);
    return zeros_.data();
  }

 private:
  double delay_ = 0.0;
  int size_ = 0;
  std::vector<double> zeros_;  // before the first sample is due
  std::deque<std::pair<double, std::vector<double>>> samples_;
};

// One thruster: pose, curve, limits, dynamics. Rotor units are RPM (or, for a
// pwm-only table, us of pulse width offset from neutral).
struct Thruster {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();   // body FRD, m
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX(); // body FRD, unit: force of a positive thrust
  ThrustCurve curve;
  double rotor_min = 0.0, rotor_max = 0.0;  // saturation of the set-point
  double dead_zone = 0.0;
  Dynamics dynamics = Dynamics::kZeroOrder;
  double time_constant = 0.0;  // s, first order
  double alpha = 0.0;          // 1/(RPM s), Yoerger
  std::vector<double> pwm, pwm_rotor;  // command="pwm": pulse width (us) -> rotor

  // The set-point for command c: converted, saturated, dead zone applied.
  double SetPoint(Command mode, double c) const {
    double s = 0.0;
    switch (mode) {
      case Command::kRpm: s = c; break;
      case Command::kPercent: s = c >= 0.0 ? c / 100.0 * rotor_max : c / 100.0 * -rotor_min; break;
      case Command::kThrust: s = curve.Rotor(c, rotor_min, rotor_max); break;
      case Command::kPwm: s = Interpolate(pwm, pwm_rotor, c); break;
    }
    s = std::clamp(s, rotor_min, rotor_max);
    if (std::fabs(s) < dead_zone) s = 0.0;
    return s;
  }
  double Advance(double n, double s, double dt) const {
    switch (dynamics) {
      case Dynamics::kZeroOrder: return s;
      case Dynamics::kFirstOrder: return FirstOrderStep(n, s, time_constant, dt);
      case Dynamics::kYoerger: return YoergerStep(n, s, alpha, dt);
    }
    return s;
  }
  // Steady thrust (N) for command c: the rotor settled at its set-point (any
  // dynamics settle there; no delay).
  double SteadyThrust(Command mode, double c) const { return curve.Thrust(SetPoint(mode, c)); }
  // Steady thrust range (N) over the saturation range.
  double min_thrust() const { return curve.Thrust(rotor_min); }
  double max_thrust() const { return curve.Thrust(rotor_max); }
};

// Column i is [d_i ; r_i x d_i] (X Y Z K M N per unit thrust).
inline ConfigurationMatrix MakeConfigurationMatrix(const std::vector<Thruster>& thrusters) {
  ConfigurationMatrix T(6, static_cast<Eigen::Index>(thrusters.size()));
  for (size_t i = 0; i < thrusters.size(); ++i) {
    const Eigen::Vector3d& r = thrusters[i].position;
    const Eigen::Vector3d& d = thrusters[i].direction;
    T.col(static_cast<Eigen::Index>(i)) << d, r.cross(d);
  }
  return T;
}

// tau = T f.
inline Vector6d BodyWrench(const ConfigurationMatrix& T, const Eigen::VectorXd& thrust) {
  if (thrust.size() != T.cols()) throw std::invalid_argument("thrust vector size differs from the thruster count");
  return T * thrust;
}

// All thrusters of one vehicle.
class ThrusterBank {
 public:
  ThrusterBank() = default;
  ThrusterBank(std::vector<Thruster> thrusters, Command command, double delay)
      : thrusters_(std::move(thrusters)),
        command_(command),
        delay_(delay, static_cast<int>(thrusters_.size())),
        T_(MakeConfigurationMatrix(thrusters_)) {
    Reset();
  }

  int size() const { return static_cast<int>(thrusters_.size()); }
  const std::vector<Thruster>& thrusters() const { return thrusters_; }
  const ConfigurationMatrix& configuration() const { return T_; }
  Command command() const { return command_; }

  // Back to rest: rotors stopped, no command history.
  void Reset() {
    const size_t n = thrusters_.size();
    state_.assign(n, 0.0);
    rpm_.assign(n, 0.0);
    set_point_.assign(n, 0.0);
    thrust_ = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(n));
    delay_.Reset();
    memo_ = false;
  }
  // Running state: the rotor speeds n(t + dt) and the delayed commands. rpm(),
  // thrust() and the set-points are rewritten by every Step before they are
  // read (WrenchAt reads them within the step).
  template <class S>
  void State(S& s) {
    s(state_, delay_);
    memo_ = false;
  }

  // One step at time t of length dt with commands cmd[0..n-1]; returns the body
  // wrench acting during [t, t + dt]. Throws std::domain_error on a non-finite command.
  Vector6d Step(double t, double dt, const double* cmd) {
    for (int i = 0; i < size(); ++i)
      if (!std::isfinite(cmd[i]))
        throw std::domain_error("thruster_cmd[" + std::to_string(i) + "] (thruster " + std::to_string(i + 1) +
                                ") is not a finite number");
    const double* c = delay_.Apply(t, cmd, 1e-6 * dt);
    memo_ = false;
    // First-order rotors with one time constant share one exp(-dt / tau)
    // (the value FirstOrderStep computes).
    double tau = 0.0, decay = 0.0;
    for (size_t i = 0; i < thrusters_.size(); ++i) {
      const Thruster& th = thrusters_[i];
      const double s = th.SetPoint(command_, c[i]);
      if (th.dynamics == Dynamics::kZeroOrder) state_[i] = s;
      rpm_[i] = state_[i];  // n(t) acts during [t, t + dt]
      set_point_[i] = s;
      thrust_[static_cast<Eigen::Index>(i)] = th.curve.Thrust(rpm_[i]);
      if (th.dynamics == Dynamics::kFirstOrder) {
        if (th.time_constant != tau || decay == 0.0) {
          tau = th.time_constant;
          decay = std::exp(-dt / tau);
        }
        state_[i] = s + (state_[i] - s) * decay;  // FirstOrderStep: n(t + dt)
      } else {
        state_[i] = th.Advance(state_[i], s, dt);  // n(t + dt)
      }
    }
    return BodyWrench(T_, thrust_);
  }

  // The body wrench at time t0 + elapsed inside the step the last Step began at
  // t0, 0 <= elapsed <= dt: the rotors follow their exact solution for the
  // held set-points from n(t0), n(t0 + elapsed) = Advance(n(t0), n_c, elapsed),
  // so a 4th-order integrator that evaluates the force at its stages sees the
  // rotor dynamics instead of n(t0) held over the step. Changes nothing and
  // allocates nothing (safe in a const stage evaluation).
  Vector6d WrenchAt(double elapsed) const {
    // RK4's two mid-point stages ask for the same time: the second gets the first's wrench.
    if (memo_ && elapsed == memo_elapsed_) return memo_w_;
    Vector6d w = Vector6d::Zero();
    // First-order rotors with one time constant (the usual bank) share one
    // exp(-elapsed / tau).
    double tau = 0.0, decay = 0.0;
    for (size_t i = 0; i < thrusters_.size(); ++i) {
      const Thruster& th = thrusters_[i];
      double n = rpm_[i];
      if (th.dynamics == Dynamics::kFirstOrder) {
        if (th.time_constant != tau) {
          tau = th.time_constant;
          decay = std::exp(-elapsed / tau);
        }
        n = set_point_[i] + (rpm_[i] - set_point_[i]) * decay;  // FirstOrderStep
      } else if (th.dynamics == Dynamics::kYoerger) {
        n = th.Advance(rpm_[i], set_point_[i], elapsed);
      }
      w += th.curve.Thrust(n) * T_.col(static_cast<Eigen::Index>(i));
    }
    memo_ = true;
    memo_elapsed_ = elapsed;
    memo_w_ = w;
    return w;
  }

  const std::vector<double>& rpm() const { return rpm_; }
  const Eigen::VectorXd& thrust() const { return thrust_; }

  // Steady state, no history: the thrust (N) of each thruster for commands
  // cmd[0..n-1] (Thruster::SteadyThrust); T times it is the body wrench. What
  // Step gives with zero-order rotors and no delay. Does not touch the bank's
  // state (safe to call concurrently). The commands must be finite.
  Eigen::VectorXd SteadyThrusts(const double* cmd) const {
    Eigen::VectorXd f(size());
    for (int i = 0; i < size(); ++i) f[i] = thrusters_[static_cast<size_t>(i)].SteadyThrust(command_, cmd[i]);
    return f;
  }

 private:
  std::vector<Thruster> thrusters_;
  Command command_ = Command::kRpm;
  TransportDelay delay_;
  ConfigurationMatrix T_;
  std::vector<double> state_, rpm_, set_point_;
  Eigen::VectorXd thrust_;
  // The last WrenchAt since Step (a cache of a pure function of the bank's
  // state and `elapsed`, not state: Step, Reset and State drop it).
  mutable bool memo_ = false;
  mutable double memo_elapsed_ = 0.0;
  mutable Vector6d memo_w_ = Vector6d::Zero();
};

// ---- Thrust tables (CSV text -> curve). Pure: the adapter reads the file.

struct ThrustTable {
  std::vector<double> rpm, pwm, thrust;  // thrust in N; empty column = absent
};

inline std::string Trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

// Throws std::invalid_argument naming the line.
inline ThrustTable ParseThrustTable(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  int line_no = 0;
  std::vector<std::string> header;
  int i_rpm = -1, i_pwm = -1, i_thrust = -1;
  double thrust_scale = 1.0;
  ThrustTable t;
  const auto split = [](const std::string& l) {
    std::vector<std::string> out;
    std::string cell;
    std::istringstream ls(l);
    while (std::getline(ls, cell, ',')) out.push_back(Trim(cell));
    if (!l.empty() && l.back() == ',') out.emplace_back();
    return out;
  };
  while (std::getline(in, line)) {
    ++line_no;
    const std::string tl = Trim(line);
    if (tl.empty() || tl[0] == '#') continue;
    const std::vector<std::string> cells = split(tl);
    if (header.empty()) {
      header = cells;
      for (size_t k = 0; k < cells.size(); ++k) {
        std::string name = cells[k];
        for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
        int* slot = nullptr;
        if (name == "rpm") slot = &i_rpm;
        if (name == "pwm") slot = &i_pwm;
        if (name == "thrust" || name == "thrust_kgf") {
          slot = &i_thrust;
          if (i_thrust < 0) thrust_scale = name == "thrust_kgf" ? kStandardGravity : 1.0;
        }
        if (!slot) continue;
        if (*slot >= 0)
          throw std::invalid_argument("line " + std::to_string(line_no) + ": column '" + cells[k] +
                                      "' appears twice (thrust and thrust_kgf count as one)");
        *slot = static_cast<int>(k);
      }
      if (i_thrust < 0)
        throw std::invalid_argument("line " + std::to_string(line_no) +
                                    ": the header needs a 'thrust' (N) or 'thrust_kgf' column");
      if (i_rpm < 0 && i_pwm < 0)
        throw std::invalid_argument("line " + std::to_string(line_no) + ": the header needs an 'rpm' or 'pwm' column");
      continue;
    }
    if (cells.size() != header.size())
      throw std::invalid_argument("line " + std::to_string(line_no) + ": " + std::to_string(cells.size()) +
                                  " cells, the header has " + std::to_string(header.size()));
    const auto number = [&](int k) {
      const std::string& cell = cells[static_cast<size_t>(k)];
      double v = 0.0;
      if (!ParseNumber(cell, &v))
        throw std::invalid_argument("line " + std::to_string(line_no) + ": column '" + header[static_cast<size_t>(k)] +
                                    "': expected a number, got '" + cell + "'");
      return v;
    };
    if (i_rpm >= 0) t.rpm.push_back(number(i_rpm));
    if (i_pwm >= 0) t.pwm.push_back(number(i_pwm));
    t.thrust.push_back(number(i_thrust) * thrust_scale);
  }
  if (header.empty()) throw std::invalid_argument("the table is empty: expected a header row and data rows");
  if (t.thrust.size() < 2) throw std::invalid_argument("the table needs at least 2 data rows");
  return t;
}

// A table turned into what a Thruster needs.
struct TableModel {
  ThrustCurve curve;
  std::vector<double> pwm, pwm_rotor;  // empty without a pwm column
  bool rotor_is_rpm = true;            // false: pwm-only, rotor = pwm - pwm_neutral (us)
};

// Throws std::invalid_argument.
inline TableModel MakeTableModel(const ThrustTable& t, double pwm_neutral) {
  TableModel m;
  const size_t rows = t.thrust.size();
  if (!t.pwm.empty())
    for (size_t i = 1; i < rows; ++i)
      if (!(t.pwm[i] > t.pwm[i - 1]))
        throw std::invalid_argument("pwm must increase strictly from row to row (row " + std::to_string(i + 1) + ")");
  std::vector<double> x, f;
  if (!t.rpm.empty()) {
    // Rows sharing an rpm (a dead band in pwm) must share the thrust; they collapse to one point.
    for (size_t i = 0; i < rows; ++i) {
      if (i > 0 && t.rpm[i] < t.rpm[i - 1])
        throw std::invalid_argument("rpm must not decrease from row to row (row " + std::to_string(i + 1) +
                                    "); rpm is signed, negative in reverse");
      if (!x.empty() && t.rpm[i] == x.back()) {
        if (t.thrust[i] != f.back())
          throw std::invalid_argument("two rows at rpm " + std::to_string(t.rpm[i]) + " give different thrust");
        continue;
      }
      x.push_back(t.rpm[i]);
      f.push_back(t.thrust[i]);
    }
    if (!t.pwm.empty()) {
      m.pwm = t.pwm;
      m.pwm_rotor = t.rpm;
    }
  } else {
    m.rotor_is_rpm = false;
    for (size_t i = 0; i < rows; ++i) x.push_back(t.pwm[i] - pwm_neutral);
    f = t.thrust;
    m.pwm = t.pwm;
    m.pwm_rotor = x;
  }
  m.curve = ThrustCurve::Table(x, f);
  const std::string unit = m.rotor_is_rpm ? "rpm" : "pwm - pwm_neutral";
  if (!(m.curve.rotor_min() <= 0.0 && m.curve.rotor_max() >= 0.0))
    throw std::invalid_argument("the table's " + unit + " range [" + std::to_string(m.curve.rotor_min()) + ", " +
                                std::to_string(m.curve.rotor_max()) + "] must contain the rest value 0");
  double scale = 0.0;
  for (double v : f) scale = std::max(scale, std::fabs(v));
  const double f0 = m.curve.Thrust(0.0);
  if (std::fabs(f0) > 1e-9 * scale)
    throw std::invalid_argument("the table gives " + std::to_string(f0) + " N at rest (" + unit +
                                " = 0): a stopped thruster must give 0");
  return m;
}

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_THRUSTER_MODEL_H_
