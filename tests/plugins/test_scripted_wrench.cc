// Tests of plugins/scripted_wrench: the pure schedule math (schedule.h) and,
// through the world fixture, the plugin in a world: a BlueROV2 Heavy with only
// scripted_wrench (no hydrodynamics, no restoring), so the motion is rigid-body
// only: u(t) = X t / m with m = 11.5 kg exactly.
#include "plugins/scripted_wrench/schedule.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "sim/error.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using scripted::PrbsSequence;
using scripted::Schedule;
using scripted::Segment;
using scripted::Vec6;

constexpr double kPi = 3.14159265358979323846;
constexpr double kMass = 11.5;  // BlueROV2 Heavy, kg

// Evaluates each argument once.
#define EXPECT_CONTAINS(haystack, needle)                                                 \
  do {                                                                                    \
    const std::string h_ = (haystack), n_ = (needle);                                     \
    EXPECT_NE(h_.find(n_), std::string::npos) << "'" << h_ << "' lacks '" << n_ << "'"; \
  } while (0)

// --- PRBS.

TEST(ScriptedSchedule, PrbsIsMaximumLengthForEveryOrder) {
  for (int n = 2; n <= 20; ++n) {
    const std::vector<int8_t> bits = PrbsSequence(n, 1);
    const size_t N = (size_t{1} << n) - 1;
    ASSERT_EQ(bits.size(), N) << "order " << n;
    // The n-bit windows of the cyclic sequence are the LFSR states. All N of
    // them distinct (and so every nonzero state once) means the period is
    // exactly 2^n - 1: no shorter period, maximum length.
    std::vector<char> seen(size_t{1} << n, 0);
    uint32_t w = 0;
    for (int k = 0; k < n - 1; ++k) w = (w << 1) | (bits[k] > 0);
    size_t distinct = 0;
    bool zero_window = false;
    for (size_t i = 0; i < N; ++i) {
      w = ((w << 1) | (bits[(i + n - 1) % N] > 0)) & static_cast<uint32_t>(N);
      zero_window |= (w == 0);
      if (!seen[w]) {
        seen[w] = 1;
        ++distinct;
      }
    }
    EXPECT_EQ(distinct, N) << "order " << n;
    EXPECT_FALSE(zero_window) << "order " << n;
    // Balanced: 2^(n-1) ones and 2^(n-1) - 1 minus-ones.
    size_t plus = 0, minus = 0;
    for (int8_t b : bits) {
      plus += b == 1;
      minus += b == -1;
    }
    EXPECT_EQ(plus, size_t{1} << (n - 1)) << "order " << n;
    EXPECT_EQ(minus, (size_t{1} << (n - 1)) - 1) << "order " << n;
  }
}

TEST(ScriptedSchedule, PrbsSeedsAreShiftsOfOneSequence) {
  const std::vector<int8_t> a = PrbsSequence(7, 1), b = PrbsSequence(7, 0x55);
  ASSERT_EQ(a.size(), 127u);
  EXPECT_NE(a, b);
  bool found = false;
  for (size_t s = 0; s < a.size() && !found; ++s) {
    bool same = true;
    for (size_t i = 0; i < a.size() && same; ++i) same = a[(i + s) % a.size()] == b[i];
    found = same;
  }
  EXPECT_TRUE(found);
  // Only the low `order` bits count, and a zero state is replaced by 1.
  EXPECT_EQ(PrbsSequence(7, 0), PrbsSequence(7, 1));
  EXPECT_EQ(PrbsSequence(7, 128 + 1), PrbsSequence(7, 1));
  EXPECT_THROW(PrbsSequence(1, 1), std::invalid_argument);
  EXPECT_THROW(PrbsSequence(21, 1), std::invalid_argument);
}

TEST(ScriptedSchedule, PrbsHoldsEachBitForAPeriodAndRepeats) {
  Segment s;
  s.kind = Segment::Kind::kPrbs;
  s.from = 2.0;
  s.amplitude = {0, 3, 0, 0, 0, -1};
  s.period = 0.5;
  s.bits = PrbsSequence(5, 9);
  Schedule sch;
  sch.Add(s);
  const size_t N = 31;
  for (size_t i = 0; i < 3 * N; ++i) {
    const double t = 2.0 + 0.5 * static_cast<double>(i) + 0.25;
    const Vec6 w = sch.Evaluate(t);
    EXPECT_EQ(w[1], 3.0 * s.bits[i % N]) << i;
    EXPECT_EQ(w[5], -1.0 * s.bits[i % N]) << i;
    EXPECT_EQ(w[0], 0.0);
  }
  EXPECT_EQ(sch.Evaluate(1.999)[1], 0.0);  // before from
}

// --- Chirp: instantaneous frequency from finite differences of the phase.
// Where the phase is a multiple of 2 pi, d/dt sin(phi) = phi', so a central
// difference of the shape there is 2 pi f_inst.

double FrequencyAt(const Segment& s, double tau) {
  const double h = 1e-6;
  return (scripted::Shape(s, tau + h) - scripted::Shape(s, tau - h)) / (2 * h) / (2 * kPi);
}

TEST(ScriptedSchedule, LinearChirpStartsAtF0AndEndsAtF1) {
  Segment s;
  s.kind = Segment::Kind::kChirp;
  s.from = 3.0;
  s.to = 8.0;  // T = 5
  s.f0 = 1.0;
  s.f1 = 3.0;
  // phi(T) = 2 pi T (f0 + f1) / 2 = 2 pi 10.
  EXPECT_NEAR(scripted::Shape(s, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(scripted::Shape(s, 5.0), 0.0, 1e-12);
  EXPECT_NEAR(FrequencyAt(s, 0.0), 1.0, 1e-7);
  EXPECT_NEAR(FrequencyAt(s, 5.0), 3.0, 1e-7);
  // Down-sweeps too.
  std::swap(s.f0, s.f1);
  EXPECT_NEAR(FrequencyAt(s, 0.0), 3.0, 1e-7);
  EXPECT_NEAR(FrequencyAt(s, 5.0), 1.0, 1e-7);
}

TEST(ScriptedSchedule, LogChirpStartsAtF0AndEndsAtF1) {
  Segment s;
  s.kind = Segment::Kind::kChirp;
  s.log_sweep = true;
  s.f0 = 0.5;
  s.f1 = 0.5 * std::exp(1.0);  // k = e, ln k = 1
  const double T = 10.0 / (std::exp(1.0) - 1.0);  // phi(T) = 2 pi f0 T (k - 1) / ln k = 2 pi 5
  s.from = 1.0;
  s.to = 1.0 + T;
  EXPECT_NEAR(scripted::Shape(s, T), 0.0, 1e-12);
  EXPECT_NEAR(FrequencyAt(s, 0.0), s.f0, 1e-7);
  EXPECT_NEAR(FrequencyAt(s, T), s.f1, 1e-7);
  // Exponential: halfway in time the frequency is the geometric mean. The
  // phase there is not a multiple of 2 pi, so compare |d sin/dt| with its
  // envelope 2 pi f |cos(phi)| computed from sin(phi).
  const double mid = T / 2, sn = scripted::Shape(s, mid);
  const double slope = FrequencyAt(s, mid);
  EXPECT_NEAR(std::fabs(slope), std::sqrt(s.f0 * s.f1) * std::sqrt(1 - sn * sn), 1e-6);
}

// --- Windows, superposition, tables, multisine.

TEST(ScriptedSchedule, SineAndConstantWindowsAreHalfOpen) {
  Segment c;
  c.kind = Segment::Kind::kConstant;
  c.from = 0.0;
  c.to = 2.0;
  c.amplitude = {0, 0, 5, 0, 0, 0};
  Segment s;
  s.kind = Segment::Kind::kSine;
  s.from = 1.0;
  s.to = 3.0;
  s.amplitude = {2, 0, 0, 0, 0, 0};
  s.offset = {0, 0, 0, 0, 0, 10};
  s.frequency = 0.5;
  s.phase = 0.25;
  Schedule sch;
  sch.Add(c);
  sch.Add(s);
  // Constant: [0, 2).
  EXPECT_EQ(sch.Evaluate(0.0)[2], 5.0);
  EXPECT_EQ(sch.Evaluate(std::nextafter(2.0, 0.0))[2], 5.0);
  EXPECT_EQ(sch.Evaluate(2.0)[2], 0.0);
  EXPECT_EQ(sch.Evaluate(std::nextafter(0.0, -1.0))[2], 0.0);
  // Sine: [1, 3), value offset + A sin(2 pi f (t - from) + phase).
  EXPECT_EQ(sch.Evaluate(std::nextafter(1.0, 0.0))[0], 0.0);
  EXPECT_EQ(sch.Evaluate(std::nextafter(1.0, 0.0))[5], 0.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(1.0)[0], 2 * std::sin(0.25));
  EXPECT_EQ(sch.Evaluate(1.0)[5], 10.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(1.5)[0], 2 * std::sin(2 * kPi * 0.5 * 0.5 + 0.25));
  EXPECT_EQ(sch.Evaluate(std::nextafter(3.0, 0.0))[5], 10.0);
  EXPECT_EQ(sch.Evaluate(3.0)[0], 0.0);
  EXPECT_EQ(sch.Evaluate(3.0)[5], 0.0);
  // Default to: forever.
  Segment forever;
  forever.amplitude = {1, 0, 0, 0, 0, 0};
  Schedule f;
  f.Add(forever);
  EXPECT_EQ(f.Evaluate(1e9)[0], 1.0);
}

TEST(ScriptedSchedule, SegmentsSuperpose) {
  std::vector<Segment> segs(3);
  segs[0].kind = Segment::Kind::kConstant;
  segs[0].to = 4.0;
  segs[0].amplitude = {1, 2, 3, 4, 5, 6};
  segs[1].kind = Segment::Kind::kSine;
  segs[1].from = 1.0;
  segs[1].amplitude = {0.5, 0, 0, 0, 0, -0.5};
  segs[1].frequency = 0.3;
  segs[2].kind = Segment::Kind::kConstant;
  segs[2].from = 2.0;
  segs[2].to = 3.0;
  segs[2].amplitude = {-1, 0, 0, 0, 0, 0};
  Schedule all;
  std::vector<Schedule> one(3);
  for (int i = 0; i < 3; ++i) {
    all.Add(segs[i]);
    one[i].Add(segs[i]);
  }
  EXPECT_EQ(all.size(), 3u);
  int overlaps = 0;
  for (double t = 0.0; t < 6.0; t += 0.0625) {
    const Vec6 w = all.Evaluate(t);
    int active = 0;
    for (int k = 0; k < 6; ++k) {
      double sum = 0.0;
      for (int i = 0; i < 3; ++i) sum += one[i].Evaluate(t)[k];
      EXPECT_DOUBLE_EQ(w[k], sum) << "t=" << t << " k=" << k;
    }
    for (int i = 0; i < 3; ++i) active += (t >= segs[i].from && t < segs[i].to);
    overlaps += active == 3;
  }
  EXPECT_GT(overlaps, 0);  // the three really overlap somewhere
  // At t = 2.5 all three: X = 1 + 0.5 sin(2 pi 0.3 1.5) - 1.
  EXPECT_DOUBLE_EQ(all.Evaluate(2.5)[0], 1 + 0.5 * std::sin(2 * kPi * 0.3 * 1.5) - 1);
}

Segment Table(bool hold) {
  Segment s;
  s.kind = Segment::Kind::kTable;
  s.from = 10.0;  // the csv offset
  s.hold = hold;
  s.times = {0.0, 1.0, 3.0};
  s.rows = {{0, 0, 0, 0, 0, 0}, {10, -1, 0, 0, 0, 2}, {30, -3, 0, 0, 0, 2}};
  return s;
}

TEST(ScriptedSchedule, TableLinearInterpolation) {
  Schedule sch;
  sch.Add(Table(false));
  EXPECT_EQ(sch.Evaluate(10.0)[0], 0.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(10.5)[0], 5.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(10.5)[1], -0.5);
  EXPECT_DOUBLE_EQ(sch.Evaluate(11.0)[0], 10.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(12.0)[0], 20.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(12.0)[1], -2.0);
  EXPECT_DOUBLE_EQ(sch.Evaluate(12.5)[5], 2.0);
  EXPECT_EQ(sch.Evaluate(13.0)[0], 30.0);  // the last row is inside the span
}

TEST(ScriptedSchedule, TableHoldInterpolation) {
  Schedule sch;
  sch.Add(Table(true));
  EXPECT_EQ(sch.Evaluate(10.0)[0], 0.0);
  EXPECT_EQ(sch.Evaluate(10.999)[0], 0.0);
  EXPECT_EQ(sch.Evaluate(11.0)[0], 10.0);
  EXPECT_EQ(sch.Evaluate(12.999)[0], 10.0);
  EXPECT_EQ(sch.Evaluate(13.0)[0], 30.0);
}

TEST(ScriptedSchedule, TableIsEmptyOutsideItsSpan) {
  for (bool hold : {false, true}) {
    Schedule sch;
    sch.Add(Table(hold));
    for (double t : {0.0, 9.0, std::nextafter(10.0, 0.0), std::nextafter(13.0, 20.0), 14.0, 1e6}) {
      const Vec6 w = sch.Evaluate(t);
      for (int k = 0; k < 6; ++k) EXPECT_EQ(w[k], 0.0) << "t=" << t << " hold=" << hold;
    }
    EXPECT_EQ(sch.Evaluate(11.5)[5], 2.0);  // inside: not empty
  }
  // A single-row table is active at that one instant only.
  Segment one;
  one.kind = Segment::Kind::kTable;
  one.times = {2.0};
  one.rows = {{7, 0, 0, 0, 0, 0}};
  Schedule s1;
  s1.Add(one);
  EXPECT_EQ(s1.Evaluate(2.0)[0], 7.0);
  EXPECT_EQ(s1.Evaluate(2.5)[0], 0.0);
}

TEST(ScriptedSchedule, SchroederPhases) {
  Segment s;
  s.kind = Segment::Kind::kMultisine;
  s.freqs = {0.1, 0.2, 0.3, 0.4};
  scripted::SchroederPhases(&s);
  // phi_k = -pi k (k - 1) / K, k = 1..K.
  ASSERT_EQ(s.phases.size(), 4u);
  EXPECT_EQ(s.phases[0], 0.0);
  EXPECT_DOUBLE_EQ(s.phases[1], -kPi / 2);
  EXPECT_DOUBLE_EQ(s.phases[2], -3 * kPi / 2);
  EXPECT_DOUBLE_EQ(s.phases[3], -3 * kPi);
  // Shape at tau = 0: sum cos(phi_k) = 1 + 0 + 0 - 1.
  EXPECT_NEAR(scripted::Shape(s, 0.0), 0.0, 1e-15);
  EXPECT_NEAR(scripted::Shape(s, 1.25), std::cos(2 * kPi * 0.1 * 1.25) + std::cos(2 * kPi * 0.2 * 1.25 - kPi / 2) +
                                             std::cos(2 * kPi * 0.3 * 1.25 - 3 * kPi / 2) +
                                             std::cos(2 * kPi * 0.4 * 1.25 - 3 * kPi),
              1e-14);
}

TEST(ScriptedSchedule, SchroederPhasesLowerTheCrestFactor) {
  // K = 10 harmonics of 0.1 Hz: zero phases peak at K (crest sqrt(2K) = 4.47);
  // Schroeder phases stay well below.
  Segment s;
  s.kind = Segment::Kind::kMultisine;
  for (int k = 1; k <= 10; ++k) s.freqs.push_back(0.1 * k);
  scripted::SchroederPhases(&s);
  Segment zero = s;
  zero.phases.assign(10, 0.0);
  double peak = 0.0, peak_zero = 0.0, sq = 0.0;
  const int n = 100000;
  for (int i = 0; i < n; ++i) {
    const double tau = 10.0 * i / n;  // one period
    const double v = scripted::Shape(s, tau);
    peak = std::max(peak, std::fabs(v));
    peak_zero = std::max(peak_zero, std::fabs(scripted::Shape(zero, tau)));
    sq += v * v;
  }
  const double rms = std::sqrt(sq / n);
  EXPECT_NEAR(rms, std::sqrt(5.0), 1e-9);  // sqrt(K / 2), whatever the phases
  EXPECT_NEAR(peak_zero, 10.0, 1e-12);
  EXPECT_LT(peak / rms, 2.0);
  std::printf("multisine crest factor: Schroeder %.3f, zero phases %.3f\n", peak / rms, peak_zero / rms);
}

// --- The plugin in a world.

// Line 5 of the world is the plugin body.
std::string World(const std::string& body, const std::string& plugin_attrs = "", double duration = 2.0) {
  char d[32];
  std::snprintf(d, sizeof d, "%g", duration);
  return std::string(R"(<world name="sw" seed="3">
  <physics step="0.001" duration=")") + d + R"("/>
  <vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
    <plugin file="scripted_wrench")" + plugin_attrs + R"(>
      )" + body + R"(
    </plugin>
  </vehicle>
</world>)";
}

std::string BuildError(const std::string& xml) {
  try {
    testing::BuildWorld(xml);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for:\n" << xml;
  return "";
}

TEST(ScriptedWrenchPlugin, ConstantSurgeIsPureRigidBody) {
  const double X = 23.0;
  const testing::WorldRun run = testing::RunWorld(World(R"(<constant wrench="23 0 0 0 0 0"/>)"), 50);
  ASSERT_EQ(run.samples.size(), 1u);
  ASSERT_GT(run.samples[0].size(), 30u);
  double worst = 0.0;
  for (const testing::Sample& s : run.samples[0]) {
    const double u = X * s.t / kMass;  // 2 t
    EXPECT_NEAR(s.state[FATHOM_U], u, 1e-9 * std::max(u, 1e-3)) << "t=" << s.t;
    if (u > 0) worst = std::max(worst, std::fabs(s.state[FATHOM_U] - u) / u);
    // Nothing else moves, to rounding (Bullet's ENU/principal-axes round trip
    // leaves ~1e-16 in yaw).
    for (int k : {FATHOM_V, FATHOM_W, FATHOM_P, FATHOM_Q, FATHOM_R, FATHOM_ROLL, FATHOM_PITCH, FATHOM_YAW})
      EXPECT_LE(std::fabs(s.state[k]), 1e-15) << "state " << k << " t=" << s.t;
  }
  std::printf("u(t) = X t / m: worst relative error %.3g over %zu samples\n", worst, run.samples[0].size());
  EXPECT_NEAR(run.final(0)[FATHOM_U], 4.0, 4e-9);  // 23 * 2 / 11.5
  EXPECT_GT(run.final(0)[FATHOM_X], 3.9);          // ~ X t^2 / (2 m) = 4 m north
  EXPECT_LT(run.final(0)[FATHOM_X], 4.1);
}

TEST(ScriptedWrenchPlugin, DofsUPassesOnlyX) {
  const std::string body = R"(<constant wrench="10 20 30 4 5 6"/>)";
  // Without dofs= the plugin owns every DOF: everything moves.
  const testing::WorldRun all = testing::RunWorld(World(body), 100);
  EXPECT_GT(std::fabs(all.final(0)[FATHOM_V]), 1.0);
  EXPECT_GT(std::fabs(all.final(0)[FATHOM_R]), 1.0);
  // With dofs="u" only X reaches tau.
  testing::Built b = testing::BuildWorld(World(body, R"( dofs="u")"));
  while (b.sim->Step()) {
  }
  const double* tau = b.sim->signal(0, FATHOM_SIG_TAU);
  ASSERT_NE(tau, nullptr);
  EXPECT_EQ(tau[0], 10.0);
  for (int k = 1; k < 6; ++k) EXPECT_EQ(tau[k], 0.0) << k;
  const double* x = b.sim->state(0);
  EXPECT_NEAR(x[FATHOM_U], 10.0 * 2.0 / kMass, 1e-9 * 10.0 * 2.0 / kMass);
  for (int k : {FATHOM_V, FATHOM_W, FATHOM_P, FATHOM_Q, FATHOM_R}) EXPECT_LE(std::fabs(x[k]), 1e-15) << k;
}

TEST(ScriptedWrenchPlugin, StepAndSineInAWorld) {
  // A step of 11.5 N at t = 1 s: u = (t - 1) m/s after it. A sine in sway of
  // zero mean over whole periods leaves v = 0 at t = 2.
  const testing::WorldRun run = testing::RunWorld(
      World(R"(<step at="1" wrench="11.5 0 0 0 0 0"/><sine amplitude="0 3 0 0 0 0" frequency="1"/>)"), 100);
  for (const testing::Sample& s : run.samples[0]) {
    const double u = s.t <= 1.0 ? 0.0 : s.t - 1.0;
    EXPECT_NEAR(s.state[FATHOM_U], u, 1e-9) << "t=" << s.t;
  }
  EXPECT_NEAR(run.final(0)[FATHOM_U], 1.0, 1e-9);
  // v(t) = 3 / (2 pi m) (1 - cos(2 pi t)), sampled by rectangles of dt = 1 ms:
  // zero at whole periods to the integration error.
  EXPECT_NEAR(run.final(0)[FATHOM_V], 0.0, 1e-6);
  EXPECT_GT(std::fabs(run.samples[0][5].state[FATHOM_V]), 0.05);  // t = 0.5: 3 / (pi m) = 0.083
}

TEST(ScriptedWrenchPlugin, CsvTableRelativeToTheWorldFile) {
  const std::string path = testing::WriteWorld(World(R"(<csv file="push.csv" interpolate="hold"/>)"));
  std::ofstream(std::filesystem::path(path).parent_path() / "push.csv")
      << "t,X,Y,Z,K,M,N\n0,23,0,0,0,0,0\n1,0,0,0,0,0,0\n";
  PluginLoader loader(testing::TestSearchPath());
  Simulation sim(LoadWorldFile(path), &loader);
  while (sim.Step()) {
  }
  // 23 N for 1 s (hold), then nothing: u = 2 m/s.
  EXPECT_NEAR(sim.state(0)[FATHOM_U], 2.0, 2e-9);
}

TEST(ScriptedWrenchPlugin, MissingWrench) {
  const std::string msg = BuildError(World(R"(<constant from="0" to="1"/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
  EXPECT_CONTAINS(msg, "parameter 'constant.wrench'");
  EXPECT_CONTAINS(msg, "missing required 'wrench'");
}

TEST(ScriptedWrenchPlugin, EmptySegmentIsNotSilentlyIgnored) {
  // <constant/> has no attributes at all; it must not vanish from the schedule.
  const std::string msg = BuildError(World(R"(<constant/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
}

TEST(ScriptedWrenchPlugin, BadVectorSize) {
  const std::string msg = BuildError(World(R"(<constant wrench="1 2 3"/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
  EXPECT_CONTAINS(msg, "'constant.wrench'");
  EXPECT_CONTAINS(msg, "expected 6 numbers separated by spaces, got '1 2 3'");
}

TEST(ScriptedWrenchPlugin, ToNotAfterFrom) {
  std::string msg = BuildError(World(R"(<sine from="5" to="5" amplitude="1 0 0 0 0 0" frequency="1"/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
  EXPECT_CONTAINS(msg, "parameter 'sine.to'");
  EXPECT_CONTAINS(msg, "expected a time after from=5, got '5'");
  msg = BuildError(World(R"(<constant from="3" to="1.5" wrench="1 0 0 0 0 0"/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
  EXPECT_CONTAINS(msg, "parameter 'constant.to'");
  EXPECT_CONTAINS(msg, "expected a time after from=3, got '1.5'");
}

TEST(ScriptedWrenchPlugin, UnknownParameterWithDidYouMean) {
  const std::string msg = BuildError(World(R"(<constant wrnch="1 0 0 0 0 0"/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
  EXPECT_CONTAINS(msg, "plugin 'scripted_wrench' of vehicle 'rov': unknown parameter 'constant.wrnch' "
                       "(did you mean 'constant.wrench'?)");
  // An unknown segment kind is an unknown parameter too.
  EXPECT_CONTAINS(BuildError(World(R"(<constnt wrench="1 0 0 0 0 0"/>)")),
                  "unknown parameter 'constnt.wrench' (did you mean 'constant.wrench'?)");
}

TEST(ScriptedWrenchPlugin, CsvBadRowNamesTheCsvFileAndLine) {
  const std::string dir = testing::TempDir();
  const std::string csv = dir + "/wrench.csv";
  std::ofstream(csv) << "t,X,Y,Z,K,M,N\n0,1,0,0,0,0,0\n1,abc,0,0,0,0,0\n";
  std::string msg = BuildError(World(R"(<csv file=")" + csv + R"("/>)"));
  EXPECT_CONTAINS(msg, "world.world:5: ");
  EXPECT_CONTAINS(msg, "parameter 'csv.file'");
  EXPECT_CONTAINS(msg, csv + ":3: 'abc' is not a number");
  // Wrong column count, wrong header, times not increasing, missing file.
  std::ofstream(csv) << "t,X,Y,Z,K,M,N\n0,1,0,0,0,0,0\n\n1,1,0,0\n";
  EXPECT_CONTAINS(BuildError(World(R"(<csv file=")" + csv + R"("/>)")), csv + ":4: expected 7 values, got 4");
  std::ofstream(csv) << "time,X,Y,Z,K,M,N\n0,1,0,0,0,0,0\n";
  EXPECT_CONTAINS(BuildError(World(R"(<csv file=")" + csv + R"("/>)")),
                  csv + ":1: expected the header row t,X,Y,Z,K,M,N");
  std::ofstream(csv) << "t,X,Y,Z,K,M,N\n0,1,0,0,0,0,0\n0,1,0,0,0,0,0\n";
  EXPECT_CONTAINS(BuildError(World(R"(<csv file=")" + csv + R"("/>)")), csv + ":3: times must increase");
  EXPECT_CONTAINS(BuildError(World(R"(<csv file=")" + dir + R"(/none.csv"/>)")),
                  dir + "/none.csv: cannot read the wrench file");
}

TEST(ScriptedWrenchPlugin, OtherParameterErrors) {
  EXPECT_CONTAINS(BuildError(World(R"(<sine amplitude="1 0 0 0 0 0" frequency="0"/>)")),
                  "expected a frequency > 0 Hz, got '0'");
  EXPECT_CONTAINS(BuildError(World(R"(<chirp amplitude="1 0 0 0 0 0" f0="1" f1="2"/>)")),
                  "expected a finite end time");
  EXPECT_CONTAINS(BuildError(World(R"(<prbs amplitude="1 0 0 0 0 0" period="0.1" order="21"/>)")),
                  "expected an integer from 2 to 20, got '21'");
  EXPECT_CONTAINS(BuildError(World(R"(<chirp to="5" amplitude="1 0 0 0 0 0" f0="1" f1="2" sweep="exp"/>)")),
                  "expected linear or log, got 'exp'");
}

}  // namespace
}  // namespace fathom
