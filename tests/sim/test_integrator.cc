// The integrators against an independent reference (issue 12 part 2).
//
// The reference (tests/support/reference_6dof.h) integrates the documented model
// (Fossen 2011; M_RB about the origin with the CoG offset, Kirchhoff C_RB and
// C_A, gz-sim damping, fully submerged restoring, a constant NED current with
// the M_A nu_c_dot term) with GSL's rk8pd at rtol = atol = 1e-12, reading the
// vehicle from its URDF itself: no fathom code. fathom runs the same case from a
// world file, <physics integrator="euler|rk4">.
//
// Error metric of a run against the reference, over the whole trajectory
// sampled every 20 ms (a multiple of every step tested) from t = 0 to the end:
//   e = max(e_pos, e_att, e_lin, e_ang),
//   e_pos = max_t |p - p_ref| / S_pos,       S_pos = max_i range_t(p_ref,i)   (x y z)
//   e_att = max_t angle(R_ref^T R) / S_att,  S_att = max_t angle(R_ref(0)^T R_ref(t))
//   e_lin = max_t |v - v_ref| / S_lin,       S_lin = max_i range_t(v_ref,i)   (u v w)
//   e_ang = max_t |w - w_ref| / S_ang,       S_ang = max_i range_t(w_ref,i)   (p q r)
// (|.| the Euclidean norm, range = max - min over the run, angle(.) the rotation
// angle, R from fathom's roll, pitch, yaw). "0.1 %" is e <= 1e-3. fathom's
// trajectory is its CSV log (written round-trip exact); StateAfterStepIsTheLoggedState
// checks that Simulation::state() between steps says the same.
//
// Targets (issue 12), each a test below:
//   Rk4Within0p1PercentAt10ms   e <= 1e-3 at a 10 ms step, cases bluerov2, coupled, current
//   Rk4ConvergesAtOrderFour     log2(e(h) / e(h/2)) >= 3.5 for h = 20, 10, 5 ms, on the
//                               smooth variants of the three cases (below)
//   Rk4ConservesTumblingEnergy  max_t |T(t) / T(0) - 1| < 1e-6 over 60 s at 10 ms,
//                               T = 1/2 nu^T (M_RB + M_A) nu, case tumbling
// Issue12Table prints every number (errors at 1, 5, 10, 20 ms for RK4 and Euler,
// the orders, the drift, the cost per step) in one table.
//
// Cases:
//   bluerov2   open-loop BlueROV2 Heavy, hydrodynamics + restoring, constant and sine
//              body wrenches (disturbance plugins, smooth in time)
//   coupled    tests/data/coupled_added_mass.urdf: sway/heave added mass 7x / 6.5x
//              the mass, pitch 6x Iyy, heave-pitch, sway-yaw, surge-heave couplings,
//              CoG offset; hydrodynamics + restoring, constant and sine wrenches
//   current    the BlueROV2 Heavy turning (surge force + yaw moment) in a constant
//              NED current with a vertical component
//   tumbling   the coupled vehicle, scale_damping="0", no restoring, no forcing,
//              spinning about non-principal axes
// Why the order is measured without quadratic damping: gz-sim's nu_j |nu_k| is
// not smooth where a velocity crosses zero (its second derivative jumps), which
// every case's velocities do several times. There a 4th-order method's error
// loses an order, and on these cases, whose RK4 errors are tiny (1e-9 .. 1e-7 at
// 10 ms), those few steps dominate: textbook RK4 on the reference's own ODE
// measures 1.8 to 3.8 (IntegratorReference.TextbookRk4MeetsTheTargets prints it). So
// each case's "smooth" variant sets every quadratic coefficient of the model to
// zero (hydrodynamics world-file overrides, e.g. xUabsU="0", the reference
// likewise) and keeps everything else: added mass, C_A, linear damping,
// restoring, the current and its M_A nu_c_dot term, the forcing at stage times.
// Textbook RK4 measures 4.00 on them. The table also gives the orders with
// quadratic damping, for information.
//
// EulerConvergesToTheReferenceAtOrderOne validates the reference against
// fathom's other integrator: Euler's error falls at order 1.00 towards it.
#include <gtest/gtest.h>

#include <fathom/signals.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <tuple>
#include <string>
#include <vector>

#include "sim/error.h"
#include "support/log_table.h"
#include "support/reference_6dof.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

namespace ref = fathom_reference;
using ref::Vec3;
using ref::Vec6;

constexpr double kSamplePeriod = 0.02;  // s, the comparison grid
constexpr double kTarget = 1e-3;        // 0.1 % at 10 ms
constexpr double kOrder = 3.5;
constexpr double kDrift = 1e-6;

Vec6 V6(double a, double b, double c, double d, double e, double f) {
  Vec6 v;
  v << a, b, c, d, e, f;
  return v;
}

ref::BodyWrench Constant(const Vec6& w) {
  ref::BodyWrench b;
  b.wrench = w;
  return b;
}
ref::BodyWrench Sine(const Vec6& amplitude, double frequency, double phase, const Vec6& offset = Vec6::Zero()) {
  ref::BodyWrench b;
  b.sine = true;
  b.amplitude = amplitude;
  b.frequency = frequency;
  b.phase = phase;
  b.offset = offset;
  return b;
}

// Eight thrusters driven in RPM, a new command every kPeriod (the Python
// benchmark's 10 Hz actions), with first-order rotors tau dn/dt = n_c - n and
// the thrust curve F = k_f n^2 (n >= 0), k_r n^2 (n < 0): the BlueROV2 Heavy's
// T200 numbers, given to fathom as the thrusters plugin's parameters. The
// reference's force is the exact rotor solution on each command period,
// n(t) = n_c + (n(t_k) - n_c) exp(-(t - t_k)/tau), through T: sum_i F(n_i) [d_i; r_i x d_i]
// with the thruster joints read from the URDF by the reference itself.
struct ThrusterDrive {
  static constexpr int kCount = 8;
  static constexpr double kPeriod = 0.1, kTau = 0.2, kForward = 2.8126e-6, kReverse = -2.4304e-6;
  std::vector<ref::ThrusterJoint> joints;
  std::vector<std::array<double, kCount>> n_at;  // rotor speeds at t_k = k kPeriod

  // The command of thruster i in period k (RPM): smooth in k, one sign per
  // thruster (no zero crossing, where F is only C1), below max_rpm (3200).
  static double Command(int i, long k) {
    const double sign = (i % 3 == 0) ? -1.0 : 1.0;
    return sign * (1200.0 + 900.0 * std::sin(0.7 * static_cast<double>(k) + 1.3 * i));
  }
  static long Period(double t) { return static_cast<long>(std::floor(t / kPeriod + 1e-9)); }

  ThrusterDrive(const std::string& urdf, double duration) {
    for (int i = 0; i < kCount; ++i)
      joints.push_back(ref::ReadThrusterJoint(urdf, "thruster" + std::to_string(i + 1) + "_joint"));
    std::array<double, kCount> n{};
    const long periods = Period(duration) + 1;
    for (long k = 0; k <= periods; ++k) {
      n_at.push_back(n);
      for (int i = 0; i < kCount; ++i) {
        const double c = Command(i, k);
        n[i] = c + (n[i] - c) * std::exp(-kPeriod / kTau);
      }
    }
  }
  Vec6 Wrench(double t) const {
    const long k = Period(t);
    const double s = t - static_cast<double>(k) * kPeriod;
    Vec6 w = Vec6::Zero();
    for (int i = 0; i < kCount; ++i) {
      const double c = Command(i, k);
      const double n = c + (n_at[static_cast<size_t>(k)][i] - c) * std::exp(-s / kTau);
      const double f = (n >= 0 ? kForward : kReverse) * n * n;
      w.head<3>() += f * joints[i].direction;
      w.tail<3>() += f * joints[i].position.cross(joints[i].direction);
    }
    return w;
  }
};

struct Case {
  std::string name;
  std::string urdf;
  Vec3 xyz = Vec3::Zero(), rpy = Vec3::Zero(), uvw = Vec3::Zero(), pqr = Vec3::Zero();
  double duration = 10.0;
  ref::Options options;
  bool log_every_step = false;  // fathom's log at every step (else every kSamplePeriod)
  std::shared_ptr<const ThrusterDrive> thrusters;  // the vehicle's thrusters plugin, driven in RPM
};

std::string BlueRov() { return testing::ModelPath("bluerov2_heavy"); }
std::string Coupled() { return testing::SourceDir() + "/tests/data/coupled_added_mass.urdf"; }

Case BlueRov2Case() {
  Case c;
  c.name = "bluerov2";
  c.urdf = BlueRov();
  c.xyz = Vec3(0, 0, 20);
  c.rpy = Vec3(0.05, -0.03, 0.2);
  c.uvw = Vec3(0.2, 0, 0);
  c.duration = 20;
  c.options.forcing = {Constant(V6(6, 2, -1.5, 0.1, -0.15, 0.4)),
                       Sine(V6(5, 4, 6, 0.3, 0.4, 0.5), 0.3, 0.4),
                       Sine(V6(0, 3, 0, 0, 0, -0.3), 0.11, 1.2, V6(0, 0, 0, 0.02, 0, 0))};
  return c;
}

Case CoupledCase() {
  Case c;
  c.name = "coupled";
  c.urdf = Coupled();
  c.xyz = Vec3(0, 0, 20);
  c.rpy = Vec3(0.1, 0.05, 0);
  c.uvw = Vec3(0.3, 0.05, -0.05);
  c.pqr = Vec3(0.05, -0.05, 0.1);
  c.duration = 20;
  c.options.forcing = {Constant(V6(8, 0, 0, 0, 0, 0.3)), Sine(V6(0, 10, 12, 0.3, 1.0, 0.4), 0.2, 0.0)};
  return c;
}

Case CurrentCase() {
  Case c;
  c.name = "current";
  c.urdf = BlueRov();
  c.xyz = Vec3(0, 0, 20);
  c.duration = 30;
  c.options.current_ned = Vec3(0.3, -0.2, 0.05);
  c.options.forcing = {Constant(V6(15, 0, 0, 0, 0, 0.4))};
  return c;
}

Case ThrustersCase() {
  Case c;
  c.name = "thrusters";
  c.urdf = BlueRov();
  c.xyz = Vec3(0, 0, 20);
  c.rpy = Vec3(0.05, -0.03, 0.2);
  c.duration = 10;
  auto drive = std::make_shared<const ThrusterDrive>(c.urdf, c.duration);
  ref::BodyWrench f;
  f.fn = [drive](double t) { return drive->Wrench(t); };
  c.options.forcing = {f};
  c.thrusters = drive;
  return c;
}

Case TumblingCase() {
  Case c;
  c.name = "tumbling";
  c.urdf = Coupled();
  c.xyz = Vec3(0, 0, 20);
  c.uvw = Vec3(0.2, -0.1, 0.15);
  c.pqr = Vec3(0.6, -0.5, 0.8);
  c.duration = 60;
  c.options.scale_damping = 0.0;
  c.options.restoring = false;
  c.log_every_step = true;
  return c;
}

// The case without its quadratic damping (every <iJabsK> of the model set to 0).
Case Smooth(Case c) {
  c.name += "-smooth";
  for (const auto& [name, value] : ref::ReadUrdf(c.urdf).hydro)
    if (name.find("abs") != std::string::npos) c.options.hydro_overrides[name] = 0.0;
  return c;
}

std::vector<Case> TrajectoryCases() { return {BlueRov2Case(), CoupledCase(), CurrentCase(), ThrustersCase()}; }
std::vector<Case> SmoothCases() {
  std::vector<Case> out;
  for (const Case& c : TrajectoryCases()) out.push_back(Smooth(c));
  return out;
}

// ------------------------------------------------------------------ world files

std::string Num(double x) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", x);
  return b;
}
template <class V>
std::string Nums(const V& v) {
  std::string s;
  for (int i = 0; i < v.size(); ++i) s += (i ? " " : "") + Num(v[i]);
  return s;
}

// The case as a world file, logging at `log_rate` Hz. `integrator` "" leaves the attribute out.
std::string WorldXml(const Case& c, double step, double log_rate, const std::string& integrator) {
  std::ostringstream w;
  const ref::Options& o = c.options;
  w << "<world name=\"integrator_" << c.name << "\" seed=\"1\">\n"
    << "<physics step=\"" << Num(step) << "\" duration=\"" << Num(c.duration) << "\" gravity=\"" << Num(o.gravity)
    << "\"" << (integrator.empty() ? "" : " integrator=\"" + integrator + "\"") << "/>\n"
    << "<water density=\"" << Num(o.water_density) << "\"/>\n"
    << "<log rate=\"" << Num(log_rate) << "\"/>\n"
    << "<vehicle name=\"v\" model=\"" << c.urdf << "\">\n"
    << "<pose xyz=\"" << Nums(c.xyz) << "\" rpy=\"" << Nums(c.rpy) << "\"/>\n"
    << "<velocity uvw=\"" << Nums(c.uvw) << "\" pqr=\"" << Nums(c.pqr) << "\"/>\n";
  if (o.hydrodynamics) {
    w << "<plugin file=\"hydrodynamics\" scale_damping=\"" << Num(o.scale_damping) << "\" relative_added_mass=\""
      << (o.relative_added_mass ? "true" : "false") << "\"";
    for (const auto& [name, value] : o.hydro_overrides) w << " " << name << "=\"" << Num(value) << "\"";
    w << "/>\n";
  }
  if (o.restoring) w << "<plugin file=\"restoring\"/>\n";
  if (c.thrusters)
    w << "<plugin file=\"thrusters\" command=\"rpm\" dynamics=\"first_order\" time_constant=\""
      << Num(ThrusterDrive::kTau) << "\" forward_coefficient=\"" << Num(ThrusterDrive::kForward)
      << "\" reverse_coefficient=\"" << Num(ThrusterDrive::kReverse) << "\" max_rpm=\"3200\"/>\n";
  w << "</vehicle>\n";
  if (o.current_ned != Vec3::Zero()) w << "<plugin file=\"current\" velocity=\"" << Nums(o.current_ned) << "\"/>\n";
  for (const ref::BodyWrench& f : o.forcing) {
    if (f.sine)
      w << "<disturbance vehicle=\"v\" frame=\"body\" amplitude=\"" << Nums(f.amplitude) << "\" frequency=\""
        << Num(f.frequency) << "\" phase=\"" << Num(f.phase) << "\" offset=\"" << Nums(f.offset) << "\"/>\n";
    else
      w << "<disturbance vehicle=\"v\" frame=\"body\" wrench=\"" << Nums(f.wrench) << "\"/>\n";
  }
  w << "</world>\n";
  return w.str();
}

// ------------------------------------------------------------------ the metric

using Row = std::array<double, 12>;  // x y z roll pitch yaw u v w p q r

struct Errors {
  double pos = 0, att = 0, lin = 0, ang = 0;
  double max() const { return std::max(std::max(pos, att), std::max(lin, ang)); }
};

struct Scales {
  double pos = 0, att = 0, lin = 0, ang = 0;
};

Scales ScalesOf(const std::vector<ref::State>& r) {
  Scales s;
  Vec6 lo = Vec6::Constant(INFINITY), hi = Vec6::Constant(-INFINITY);
  Vec3 plo = Vec3::Constant(INFINITY), phi = Vec3::Constant(-INFINITY);
  const ref::Mat3 R0 = r.front().R();
  for (const ref::State& x : r) {
    lo = lo.cwiseMin(x.nu);
    hi = hi.cwiseMax(x.nu);
    plo = plo.cwiseMin(x.p);
    phi = phi.cwiseMax(x.p);
    s.att = std::max(s.att, ref::AngleBetween(R0, x.R()));
  }
  const Vec6 range = hi - lo;
  s.pos = (phi - plo).maxCoeff();
  s.lin = range.head<3>().maxCoeff();
  s.ang = range.tail<3>().maxCoeff();
  return s;
}

Row RowOf(const ref::State& x) {
  Row r;
  const Vec3 rpy = x.rpy();
  for (int i = 0; i < 3; ++i) {
    r[i] = x.p[i];
    r[3 + i] = rpy[i];
  }
  for (int i = 0; i < 6; ++i) r[6 + i] = x.nu[i];
  return r;
}
std::vector<Row> Rows(const std::vector<ref::State>& states) {
  std::vector<Row> out;
  for (const ref::State& s : states) out.push_back(RowOf(s));
  return out;
}

Errors Compare(const std::vector<ref::State>& r, const std::vector<Row>& run) {
  if (r.size() != run.size())
    throw std::logic_error("trajectories of different lengths: " + std::to_string(r.size()) + " vs " +
                           std::to_string(run.size()));
  const Scales s = ScalesOf(r);
  Errors e;
  for (size_t k = 0; k < r.size(); ++k) {
    const Row& x = run[k];
    const Vec3 p(x[0], x[1], x[2]);
    const ref::Mat3 R = ref::FromRpy(x[3], x[4], x[5]);
    Vec6 nu;
    for (int i = 0; i < 6; ++i) nu[i] = x[6 + i];
    e.pos = std::max(e.pos, (p - r[k].p).norm() / s.pos);
    e.att = std::max(e.att, ref::AngleBetween(r[k].R(), R) / s.att);
    e.lin = std::max(e.lin, (nu - r[k].nu).head<3>().norm() / s.lin);
    e.ang = std::max(e.ang, (nu - r[k].nu).tail<3>().norm() / s.ang);
  }
  return e;
}

// Pairwise orders log2(e(h) / e(h/2)) of errors at halving steps.
std::vector<double> Orders(const std::vector<double>& e) {
  std::vector<double> o;
  for (size_t i = 0; i + 1 < e.size(); ++i) o.push_back(std::log2(e[i] / e[i + 1]));
  return o;
}

// max_t |T(t) / T(0) - 1|.
double Drift(const std::vector<double>& energy) {
  double d = 0;
  for (double T : energy) d = std::max(d, std::abs(T / energy.front() - 1.0));
  return d;
}

// ------------------------------------------------------------------ references

ref::State Initial(const Case& c) { return ref::InitialState(c.xyz, c.rpy, c.uvw, c.pqr); }
ref::Model ModelOf(const Case& c) { return ref::LoadModel(c.urdf, c.options); }

std::vector<double> SampleTimes(const Case& c) {
  std::vector<double> t;
  const long n = std::lround(c.duration / kSamplePeriod);
  for (long k = 0; k <= n; ++k) t.push_back(static_cast<double>(k) * kSamplePeriod);
  return t;
}

// One reference per case and tolerance (computed once per test process).
const std::vector<ref::State>& Reference(const Case& c, double rtol = 1e-12) {
  static std::map<std::pair<std::string, double>, std::vector<ref::State>> cache;
  const auto key = std::make_pair(c.name, rtol);
  auto it = cache.find(key);
  if (it == cache.end())
    it = cache.emplace(key, ref::Integrate(ModelOf(c), Initial(c), SampleTimes(c), rtol, rtol)).first;
  return it->second;
}

// Textbook RK4 on the reference ODE, sampled like a fathom run.
std::vector<Row> TextbookRk4(const Case& c, double h) {
  return Rows(ref::FixedStepRk4(ModelOf(c), Initial(c), h, std::lround(c.duration / h),
                                std::lround(kSamplePeriod / h)));
}

// ------------------------------------------------------------------ fathom runs

enum class Method { kEuler, kRk4 };
const char* Name(Method m) { return m == Method::kEuler ? "euler" : "rk4"; }

struct FathomRun {
  std::vector<Row> samples;      // the logged state at t = k kSamplePeriod
  std::vector<Row> after_step;   // state(0) right after the Step that logged each sample
  std::vector<double> energy;    // 1/2 nu^T (M_RB + M_A) nu (the reference's M) of every logged row
  double seconds = 0.0;          // wall time of the steps
  long steps = 0;
};

// The trajectory is fathom's CSV log (the state at t, recorded before the step
// from t; every state column written round-trip exact), one row per sample
// period, or every step (Case::log_every_step, for the energy).
FathomRun RunFathomUncached(const Case& c, double step, Method m) {
  FathomRun run;
  const long every = std::lround(kSamplePeriod / step);
  if (every < 1 || std::abs(static_cast<double>(every) * step - kSamplePeriod) > 1e-12)
    throw std::logic_error("the step must divide the sample period");
  const long log_every = c.log_every_step ? 1 : every;
  testing::Built b =
      testing::BuildWorld(WorldXml(c, step, std::round(1.0 / (static_cast<double>(log_every) * step)), Name(m)));
  const std::string dir = testing::TempDir("fathom_integrator");
  b.sim->OpenLogs(dir);
  const auto t0 = std::chrono::steady_clock::now();
  double cmd[ThrusterDrive::kCount];
  for (long k = 0;; ++k) {
    if (c.thrusters) {
      const long period = ThrusterDrive::Period(b.sim->time());
      for (int i = 0; i < ThrusterDrive::kCount; ++i) cmd[i] = ThrusterDrive::Command(i, period);
      if (!b.sim->SetExternalThrust(0, cmd, ThrusterDrive::kCount))
        throw std::logic_error("the vehicle has no 8 thruster commands");
    }
    const bool more = b.sim->Step();
    if (k % every == 0) {
      Row r;
      for (int i = 0; i < 12; ++i) r[i] = b.sim->state(0)[i];
      run.after_step.push_back(r);
    }
    if (!more) break;
    ++run.steps;
  }
  run.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  b.sim->FlushLogs();
  const testing::LogTable log = testing::ReadLogCsv(dir + "/v.csv");
  b.sim.reset();
  std::filesystem::remove_all(dir);
  static const char* const kNames[12] = {"x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"};
  int col[12];
  for (int i = 0; i < 12; ++i) {
    col[i] = log.Index(kNames[i]);
    if (col[i] < 0) throw std::runtime_error(std::string("the log has no column ") + kNames[i]);
  }
  const ref::Model model = ModelOf(c);
  for (size_t k = 0; k < log.rows.size(); ++k) {
    Row r;
    for (int i = 0; i < 12; ++i) r[i] = log.rows[k][col[i]];
    Vec6 nu;
    for (int i = 0; i < 6; ++i) nu[i] = r[6 + i];
    run.energy.push_back(model.KineticEnergy(nu));
    if (static_cast<long>(k) % (every / log_every) == 0) run.samples.push_back(r);
  }
  return run;
}

// Each run once per test process.
const FathomRun& RunFathom(const Case& c, double step, Method m) {
  static std::map<std::tuple<std::string, long, int>, FathomRun> cache;
  const auto key = std::make_tuple(c.name, std::lround(step * 1e7), static_cast<int>(m));
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, RunFathomUncached(c, step, m)).first;
  return it->second;
}

double Error(const Case& c, double step, Method m) { return Compare(Reference(c), RunFathom(c, step, m).samples).max(); }

std::string Sci(double x, int digits = 2) {
  std::ostringstream s;
  s << std::scientific << std::setprecision(digits) << x;
  return s.str();
}
std::string Fix(double x, int digits = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

const std::vector<double> kOrderSteps = {0.02, 0.01, 0.005, 0.0025};
const std::vector<double> kTableSteps = {0.001, 0.005, 0.01, 0.02};

// ================================================================== the reference

TEST(IntegratorReference, ReadsTheModelsAsTheirUrdfsSay) {
  // BlueROV2 Heavy: 11.5 kg, CoG at the origin, diagonal coefficients (its URDF's
  // base_link <inertial> and Hydrodynamics / fathom::Restoring blocks).
  const ref::UrdfVehicle b = ref::ReadUrdf(BlueRov());
  EXPECT_EQ(b.mass, 11.5);
  EXPECT_EQ(b.com_flu, Vec3::Zero());
  EXPECT_EQ(b.inertia_com_flu.diagonal(), Vec3(0.21, 0.245, 0.245));
  const ref::Model mb = ref::BuildModel(b, {});
  EXPECT_EQ(mb.M_A.diagonal(), V6(27.08, 25.95, 29.9081, 1.0, 1.0, 1.0));
  EXPECT_EQ(mb.D_lin.diagonal(), V6(-1.17, -1.17, -1.113, -0.5, -0.5, -0.5));
  EXPECT_EQ(mb.D_quad(2, 6 * 2 + 2), -50.278);
  EXPECT_NEAR(mb.B - mb.W, 0.0, 1e-12);
  EXPECT_TRUE(mb.r_b.isApprox(Vec3(0, 0, -0.02)));  // 2 cm above the CoG: FLU +z is FRD -z

  // The coupled vehicle: what the test case claims about it.
  const ref::Model mc = ref::LoadModel(Coupled(), {});
  EXPECT_EQ(mc.mass, 10.0);
  EXPECT_TRUE(mc.r_g.isApprox(Vec3(0.04, -0.015, 0.03)));  // FLU (0.04, 0.015, -0.03)
  EXPECT_TRUE(mc.M_A.isApprox(mc.M_A.transpose()));
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<ref::Mat6>(mc.M_A).eigenvalues().minCoeff(), 0.0);
  EXPECT_GE(mc.M_A(1, 1) / mc.mass, 6.0);
  EXPECT_LE(mc.M_A(1, 1) / mc.mass, 8.0);
  EXPECT_GE(mc.M_A(2, 2) / mc.mass, 6.0);
  EXPECT_LE(mc.M_A(2, 2) / mc.mass, 8.0);
  EXPECT_NEAR(mc.M_A(4, 4) / mc.I_g(1, 1), 6.0, 1e-12);
  EXPECT_EQ(mc.M_A(2, 4), 2.5);   // zDotQ: z and q both flip, FLU -> FRD
  EXPECT_EQ(mc.M_A(1, 5), 3.0);   // yDotR: likewise
  EXPECT_EQ(mc.M_A(0, 2), -1.0);  // xDotW: only w flips
  EXPECT_EQ(mc.D_quad(1, 6 * 1 + 5), -2.0);  // yVabsR: y and v flip, |r| does not
  EXPECT_EQ(mc.D_lin(4, 2), -1.0);            // mW
  // M_RB about the origin: the parallel-axis and first-moment terms.
  EXPECT_NEAR(mc.M_RB(4, 4), 0.5 + 10.0 * (0.04 * 0.04 + 0.03 * 0.03), 1e-12);
  EXPECT_NEAR(mc.M_RB(0, 4), 10.0 * 0.03, 1e-12);  // -m S(r_g): (0, 4) = m z_g
  EXPECT_NEAR(mc.B - mc.W, 1000 * 9.81 * 0.0101 - 10 * 9.81, 1e-9);
  // The smooth variant: no quadratic term left, the rest untouched.
  const ref::Model ms = ModelOf(Smooth(CoupledCase()));
  EXPECT_EQ(ms.D_quad, ref::Mat6x36::Zero());
  EXPECT_EQ(ms.D_lin, mc.D_lin);
  EXPECT_EQ(ms.M_A, mc.M_A);
}

TEST(IntegratorReference, ToleranceIsFarBelowTheTarget) {
  // rk8pd at rtol 1e-10 against 1e-12: the reference's own error is negligible
  // next to 1e-3 and next to the RK4 errors the order is measured from.
  std::vector<Case> cases = TrajectoryCases();
  for (const Case& c : SmoothCases()) cases.push_back(c);
  for (const Case& c : cases) {
    const Errors e = Compare(Reference(c), Rows(Reference(c, 1e-10)));
    std::cout << c.name << ": reference rtol 1e-10 vs 1e-12: " << Sci(e.max()) << "\n";
    EXPECT_LT(e.max(), 1e-8) << c.name;
    // Fully submerged throughout (the reference has no surface; fathom's is z = 0).
    for (const ref::State& s : Reference(c)) ASSERT_GT(s.p.z(), 2.0) << c.name << " at t = " << s.t;
    // Every part of the state moves, so that no scale of the metric is degenerate.
    const Scales sc = ScalesOf(Reference(c));
    EXPECT_GT(sc.pos, 0.5) << c.name;
    EXPECT_GT(sc.att, 0.2) << c.name;
    EXPECT_GT(sc.lin, 0.05) << c.name;
    EXPECT_GT(sc.ang, 0.05) << c.name;
  }
  // The tumbling vehicle: the ODE conserves T exactly; the reference to 1e-10.
  const Case t = TumblingCase();
  const ref::Model m = ModelOf(t);
  std::vector<double> energy;
  for (const ref::State& s : Reference(t)) energy.push_back(m.KineticEnergy(s.nu));
  std::cout << "tumbling: reference energy drift " << Sci(Drift(energy)) << " over " << t.duration << " s\n";
  EXPECT_LT(Drift(energy), 1e-10);
}

TEST(IntegratorReference, TextbookRk4MeetsTheTargets) {
  // Classical RK4 on the reference's ODE, the forcing at stage times: what a
  // correct 4th-order integrator achieves on these cases, so a target missed by
  // fathom is fathom's. It also shows why the order is measured on the smooth
  // variants: with quadratic damping it is not 4 even here.
  for (const Case& c : TrajectoryCases()) {
    std::vector<double> kinked, smooth;
    for (double h : kOrderSteps) {
      kinked.push_back(Compare(Reference(c), TextbookRk4(c, h)).max());
      smooth.push_back(Compare(Reference(Smooth(c)), TextbookRk4(Smooth(c), h)).max());
    }
    const std::vector<double> ok = Orders(kinked), os = Orders(smooth);
    std::cout << c.name << ": textbook RK4 at 20, 10, 5, 2.5 ms: " << Sci(kinked[0]) << " " << Sci(kinked[1]) << " "
              << Sci(kinked[2]) << " " << Sci(kinked[3]) << ", orders " << Fix(ok[0]) << " " << Fix(ok[1]) << " "
              << Fix(ok[2]) << "; smooth: " << Sci(smooth[0]) << " " << Sci(smooth[1]) << " " << Sci(smooth[2])
              << " " << Sci(smooth[3]) << ", orders " << Fix(os[0]) << " " << Fix(os[1]) << " " << Fix(os[2])
              << "\n";
    EXPECT_LT(kinked[1], kTarget) << c.name;
    for (size_t i = 0; i < os.size(); ++i) EXPECT_GE(os[i], kOrder) << c.name << "-smooth, pair " << i;
  }
  const Case t = TumblingCase();
  const ref::Model m = ModelOf(t);
  std::vector<double> energy;
  for (const ref::State& s : ref::FixedStepRk4(m, Initial(t), 0.01, std::lround(t.duration / 0.01), 1))
    energy.push_back(m.KineticEnergy(s.nu));
  std::cout << "tumbling: textbook RK4 energy drift at 10 ms " << Sci(Drift(energy)) << "\n";
  EXPECT_LT(Drift(energy), kDrift);
}

// ================================================================== fathom

TEST(Integrator, EulerConvergesToTheReferenceAtOrderOne) {
  // Validates the reference against fathom's semi-implicit Euler: its error
  // falls 10x per 10x smaller step, to ~1e-4 at 0.1 ms (a term of the model that
  // disagreed would show as an error floor instead).
  for (const Case& c : TrajectoryCases()) {
    const Errors e1 = Compare(Reference(c), RunFathom(c, 0.001, Method::kEuler).samples);
    const Errors e01 = Compare(Reference(c), RunFathom(c, 0.0001, Method::kEuler).samples);
    const double order = std::log10(e1.max() / e01.max());
    std::cout << c.name << ": Euler at 1 ms " << Sci(e1.max()) << " (pos " << Sci(e1.pos) << " att " << Sci(e1.att)
              << " lin " << Sci(e1.lin) << " ang " << Sci(e1.ang) << "), at 0.1 ms " << Sci(e01.max()) << ", order "
              << Fix(order, 3) << "\n";
    EXPECT_LT(e01.max(), 5e-4) << c.name;
    EXPECT_NEAR(order, 1.0, 0.05) << c.name;
  }
}

TEST(Integrator, Rk4Within0p1PercentAt10ms) {
  for (const Case& c : TrajectoryCases()) {
    const double e = Error(c, 0.01, Method::kRk4);
    std::cout << c.name << ": RK4 at 10 ms " << Sci(e) << "\n";
    EXPECT_LE(e, kTarget) << c.name;
  }
}

TEST(Integrator, ThrustersWithin0p1PercentAtThePythonBenchmarkStep) {
  // The Python module's throughput is quoted at the step of its benchmark
  // world (docs/python.md, "Speed"): that step must keep a vehicle with
  // thruster dynamics within the target.
  const double step = LoadWorldFile(testing::SourceDir() + "/worlds/python/rov_thrusters.world").step;
  ASSERT_GE(step, 0.01);
  const double e = Error(ThrustersCase(), step, Method::kRk4);
  std::cout << "thrusters: RK4 at the benchmark's " << step * 1e3 << " ms " << Sci(e) << "\n";
  EXPECT_LE(e, kTarget);
}

TEST(Integrator, Rk4ConvergesAtOrderFour) {
  for (const Case& c : SmoothCases()) {
    std::vector<double> e;
    for (double h : kOrderSteps) e.push_back(Error(c, h, Method::kRk4));
    const std::vector<double> o = Orders(e);
    std::cout << c.name << ": RK4 at 20, 10, 5, 2.5 ms " << Sci(e[0]) << " " << Sci(e[1]) << " " << Sci(e[2]) << " "
              << Sci(e[3]) << ", orders " << Fix(o[0]) << " " << Fix(o[1]) << " " << Fix(o[2]) << "\n";
    for (size_t i = 0; i < o.size(); ++i)
      EXPECT_GE(o[i], kOrder) << c.name << ": halving " << kOrderSteps[i] * 1e3 << " ms";
  }
}

TEST(Integrator, Rk4ConservesTumblingEnergy) {
  const FathomRun& r = RunFathom(TumblingCase(), 0.01, Method::kRk4);
  ASSERT_EQ(r.energy.size(), 6001u);
  std::cout << "tumbling: RK4 energy drift over 60 s at 10 ms " << Sci(Drift(r.energy)) << "\n";
  EXPECT_LT(Drift(r.energy), kDrift);
}

TEST(Integrator, MassScaleScalesMassAndInertia) {
  // <vehicle mass_scale="s">: a free body (no hydrodynamics, no restoring) at
  // rest under a constant body force X, or a constant moment N, accelerates
  // exactly as u(t) = X t / (s m), r(t) = N t / (s I_zz), with m and I_zz the
  // URDF's (read by the reference; the BlueROV2 Heavy's CoG is its origin).
  const ref::UrdfVehicle u = ref::ReadUrdf(BlueRov());
  const double m = u.mass, Izz = u.inertia_com_flu(2, 2);
  for (double scale : {1.0, 1.7}) {
    for (int dof : {0, 5}) {
      const double F = dof == 0 ? 12.0 : 0.8;
      std::ostringstream w;
      w << "<world name=\"mass_scale\"><physics step=\"0.01\" duration=\"2\"/><log rate=\"100\"/>"
        << "<vehicle name=\"v\" model=\"" << BlueRov() << "\" mass_scale=\"" << Num(scale) << "\">"
        << "<pose xyz=\"0 0 5\"/></vehicle>"
        << "<disturbance vehicle=\"v\" frame=\"body\" wrench=\"" << (dof == 0 ? Num(F) : "0") << " 0 0 0 0 "
        << (dof == 5 ? Num(F) : "0") << "\"/></world>";
      testing::Built b = testing::BuildWorld(w.str());
      double worst = 0;
      int steps = 0;
      while (b.sim->Step()) {
        const double t = b.sim->time() - 0.01;  // state(0) is the state at the start of the step just taken
        const double expected = dof == 0 ? F * t / (scale * m) : F * t / (scale * Izz);
        const double got = b.sim->state(0)[dof == 0 ? 6 : 11];
        worst = std::max(worst, std::abs(got - expected));
        ++steps;
      }
      const double final = dof == 0 ? F * 2.0 / (scale * m) : F * 2.0 / (scale * Izz);
      EXPECT_EQ(steps, 200);
      EXPECT_LT(worst, 1e-12 * final) << "scale " << scale << ", dof " << dof;
    }
  }
  EXPECT_THROW(testing::BuildWorld("<world name=\"bad\"><physics step=\"0.01\" duration=\"1\"/><vehicle name=\"v\" model=\"" +
                                   BlueRov() + "\" mass_scale=\"0\"/></world>"),
               InputError);
}

TEST(Integrator, StateAfterStepIsTheLoggedState) {
  // Simulation::state(i) between steps is the true state at the start of the
  // step just taken (sim/simulation.h; tests/support/world_fixture.h's RunWorld,
  // render's after_step and the Python module read it there), the one the log
  // row holds, bit for bit, whatever the integrator. Checked with world-level
  // environment plugins (disturbance, current), which the RK4 stages evaluate too.
  for (const Case& c : {BlueRov2Case(), CurrentCase()})
    for (Method m : {Method::kEuler, Method::kRk4}) {
      const FathomRun& r = RunFathom(c, 0.01, m);
      ASSERT_EQ(r.samples.size(), r.after_step.size());
      static const char* const kNames[12] = {"x", "y", "z", "roll", "pitch", "yaw", "u", "v", "w", "p", "q", "r"};
      int bad = 0;
      for (size_t k = 0; k < r.samples.size() && bad < 3; ++k)
        for (int i = 0; i < 12; ++i)
          if (r.samples[k][i] != r.after_step[k][i] && bad++ < 3)
            ADD_FAILURE() << c.name << ", " << Name(m) << ": after the step from t = " << k * kSamplePeriod
                          << " s, state(0)[" << kNames[i] << "] = " << r.after_step[k][i] << ", the log row has "
                          << r.samples[k][i];
    }
}

TEST(Integrator, Issue12Table) {
  // Every number the lead quotes, in one table; asserts nothing the tests above do not.
  std::ostringstream t;
  const auto cell = [](const std::string& s) {
    std::ostringstream c;
    c << std::setw(10) << s;
    return c.str();
  };
  t << "\nissue 12 part 2: fathom against the reference (GSL rk8pd, rtol 1e-12); error = max relative\n"
    << "trajectory error (tests/sim/test_integrator.cc header), target <= 1e-3 at 10 ms\n\n"
    << std::left << std::setw(18) << "case" << std::setw(7) << "method" << std::right << cell("1 ms")
    << cell("5 ms") << cell("10 ms") << cell("20 ms") << "   orders 20/10 10/5 5/2.5   us/step\n";
  const auto row = [&](const Case& c, Method m, const std::vector<double>& steps, bool orders) {
    t << std::left << std::setw(18) << c.name << std::setw(7) << Name(m) << std::right;
    for (double h : steps) t << cell(Sci(Error(c, h, m)));
    t << "   ";
    if (orders) {
      std::vector<double> e;
      for (double h : kOrderSteps) e.push_back(Error(c, h, m));
      for (double o : Orders(e)) t << std::setw(6) << Fix(o) << " ";
    } else {
      t << std::setw(21) << "";
    }
    const FathomRun& fine = RunFathom(c, steps.front(), m);
    t << std::setw(9) << Fix(1e6 * fine.seconds / static_cast<double>(fine.steps)) << "\n";
  };
  for (const Case& c : TrajectoryCases()) {
    row(c, Method::kRk4, kTableSteps, true);
    row(c, Method::kEuler, kTableSteps, true);
  }
  t << "smooth variants (no quadratic damping), where the order is asserted:\n";
  t << std::left << std::setw(18) << "" << std::setw(7) << "" << std::right << cell("2.5 ms") << cell("5 ms")
    << cell("10 ms") << cell("20 ms") << "\n";
  for (const Case& c : SmoothCases()) row(c, Method::kRk4, {0.0025, 0.005, 0.01, 0.02}, true);
  const Case tc = TumblingCase();
  t << "tumbling: max |T(t)/T(0) - 1| over " << tc.duration << " s at 10 ms: rk4 "
    << Sci(Drift(RunFathom(tc, 0.01, Method::kRk4).energy)) << ", euler "
    << Sci(Drift(RunFathom(tc, 0.01, Method::kEuler).energy)) << " (target < 1e-6)\n";
  t << "(us/step: wall time of the finest run in the row, on a shared machine)\n";
  std::cout << t.str() << std::endl;
}

}  // namespace
}  // namespace fathom
