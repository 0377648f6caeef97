// fathom identify on logs fathom did not make (issue 15): an RK4 of the
// Fossen models written from the equations (tests/support/foreign_log.h),
// continuously varying multisine and chirp forces sampled at 50 Hz, noise
// seeds. Asserts what the issue asks of the estimate and of its report:
//   - the input reconstruction is chosen from the data (bandlimited for a
//     sampled continuous force, hold for a force held at the log rate);
//   - accuracy, and 95 % intervals that hold the truth for >= 90 % of the
//     well-excited parameters over seeds, coupled3 and fossen6, clean and noisy;
//   - whiteness per channel and the widened covariance when it fails;
//   - verdicts: adequate, parameters at a bound, a current named, no NaN;
//   - a diverged fit exits non-zero and writes nothing (the CLI).
// Logs are 60-90 s here (the coverage study over 180 s logs and more seeds is
// bench/identify_coverage.cc; its numbers are in docs/sysid.md).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <sstream>

#include "support/foreign_log.h"
#include "support/world_fixture.h"
#include "sysid/error_model.h"
#include "sysid/identify.h"
#include "sysid/input_reconstruction.h"
#include "sysid/log_data.h"
#include "sysid/structure.h"

namespace fathom::sysid {
namespace {

namespace fs = std::filesystem;
using fathom::testing::ReadFile;
using fathom::testing::TempDir;

const std::string kModel = fathom::testing::ModelPath("bluerov2_heavy");

struct Fit {
  LogData log;
  IdentifyResult r;
  std::string csv;
};

std::string WriteLog(const foreign_log::Options& o, const foreign_log::Truth& truth = {}) {
  static const std::string dir = TempDir("sysid_foreign");
  const std::string csv = dir + "/log_" + std::to_string(std::rand()) + ".csv";
  foreign_log::WriteCsv(csv, foreign_log::Generate(o, truth));
  return csv;
}

Fit IdentifyForeign(const foreign_log::Options& o, Structure s, IdentifyOptions opt = {},
                    const foreign_log::Truth& truth = {}) {
  Fit f;
  f.csv = WriteLog(o, truth);
  const ModelPrior prior = LoadModelPrior(kModel, 9.81, 1000.0);
  opt.structure = s;
  EstimateOptions est = opt.estimate;
  est.current = opt.current == "fit";
  const ProblemSpec spec = MakeProblemSpec(s, opt.dofs, est);
  std::array<bool, 8> need{};
  for (int i = 0; i < 6; ++i) need[i] = spec.dofs[i];
  need[6] = need[7] = spec.integrate_attitude;
  LogOptions lo;
  lo.model_urdf = kModel;
  lo.read_yaw = !opt.current.empty();
  f.log = LoadLog(f.csv, lo, need, spec.dofs);
  f.r = Identify(f.log, prior, opt);
  return f;
}

foreign_log::Options Planar(unsigned seed, double noise, double duration = 90.0) {
  foreign_log::Options o;
  o.model = foreign_log::Model::kPlanar3;
  o.excitation = foreign_log::Excitation::kPlanar;
  o.duration = duration;
  o.seed = seed;
  o.sigma_lin = noise, o.sigma_ang = noise / 2, o.sigma_att = noise / 5;
  return o;
}

foreign_log::Options Heave(unsigned seed, double noise, double duration = 60.0) {
  foreign_log::Options o = Planar(seed, noise, duration);
  o.model = foreign_log::Model::kFossen6;
  o.excitation = foreign_log::Excitation::kHeave;
  return o;
}

bool NoNan(const IdentifyResult& r) {
  for (const ParamResult& p : r.params)
    if (!std::isfinite(p.value)) return false;
  for (const ChannelFit& f : r.channels)
    if (!std::isfinite(f.rmse_fit) || !std::isfinite(f.model_error) || !std::isfinite(f.whiteness.p)) return false;
  return true;
}

// --- the two foreign integrators agree with each other ------------------------

TEST(ForeignLog, Planar3AndFossen6IntegratorsAgreeOnPlanarMotion) {
  // The same planar forces through the component-wise 3-DOF equations and the
  // vector-form 6-DOF equations (no heave/roll/pitch forcing, neutral): the
  // trajectories must coincide; and they move (speeds of 0.2-0.7 m/s).
  foreign_log::Options o = Planar(3, 0.0, 40.0);
  const auto a = foreign_log::Generate(o);
  o.model = foreign_log::Model::kFossen6;
  const auto b = foreign_log::Generate(o);
  ASSERT_EQ(a.size(), b.size());
  double worst = 0.0, peak_u = 0.0, peak_r = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    for (int i = 0; i < 6; ++i) worst = std::max(worst, std::fabs(a[k].nu[i] - b[k].nu[i]));
    worst = std::max(worst, std::fabs(a[k].att[2] - b[k].att[2]));
    EXPECT_EQ(b[k].nu[2], 0.0);
    EXPECT_EQ(b[k].att[0], 0.0);
    peak_u = std::max(peak_u, std::fabs(a[k].nu[0]));
    peak_r = std::max(peak_r, std::fabs(a[k].nu[5]));
  }
  EXPECT_LT(worst, 1e-10);
  EXPECT_GT(peak_u, 0.2);
  EXPECT_LT(peak_u, 1.0);
  EXPECT_GT(peak_r, 0.2);
}

TEST(ForeignLog, SurgeDecayMatchesTheAnalyticSolution) {
  // No force, u0 > 0, pure surge: (m - Xudot) u' = Xu u + Xuu u^2 has
  // u(t) = a u0 / ((a + b u0) e^{a t / M} - b u0), a = -Xu, b = -Xuu.
  const foreign_log::Truth T;
  double x[9] = {0.8, 0, 0, 0, 0, 0, 0, 0, 0}, k1[9], k2[9], k3[9], k4[9], y[9];
  const double tau[6] = {0, 0, 0, 0, 0, 0}, h = 0.001;
  for (int s = 0; s < 5000; ++s) {
    foreign_log::Planar3Derivative(T, x, tau, k1);
    for (int i = 0; i < 9; ++i) y[i] = x[i] + 0.5 * h * k1[i];
    foreign_log::Planar3Derivative(T, y, tau, k2);
    for (int i = 0; i < 9; ++i) y[i] = x[i] + 0.5 * h * k2[i];
    foreign_log::Planar3Derivative(T, y, tau, k3);
    for (int i = 0; i < 9; ++i) y[i] = x[i] + h * k3[i];
    foreign_log::Planar3Derivative(T, y, tau, k4);
    for (int i = 0; i < 9; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  const double M = T.m - T.added[0], a = -T.lin[0], b = -T.quad[0], u0 = 0.8, t = 5.0;
  const double u = a * u0 / ((a + b * u0) * std::exp(a * t / M) - b * u0);
  EXPECT_NEAR(x[0], u, 1e-12);
  EXPECT_LT(x[0], 0.3);  // it decayed
}

// --- input reconstruction ---------------------------------------------------

LogData SineLog(double f_hz, double rate, size_t n) {
  LogData L;
  for (size_t k = 0; k < n; ++k) {
    L.t.push_back(k / rate);
    L.x.push_back({});
    std::array<double, 6> tau{};
    tau[0] = std::sin(2 * M_PI * f_hz * k / rate);
    tau[1] = 3.0;
    L.tau.push_back(tau);
  }
  L.segment_begin = {0};
  L.median_dt = 1.0 / rate;
  return L;
}

TEST(InputReconstruction, TablesAtTheStageTimes) {
  const LogData L = SineLog(1.0, 50.0, 200);
  const InputTable hold(L, InputReconstruction::kHold, 0.01), lin(L, InputReconstruction::kLinear, 0.01),
      band(L, InputReconstruction::kBandLimited, 0.01);
  ASSERT_EQ(band.Substeps(10), 2);  // 20 ms / 10 ms
  double e_lin = 0, e_band = 0;
  for (size_t k = 20; k < 180; ++k) {
    for (int j = 0; j <= 4; ++j) {
      const double t = (k + j / 4.0) / 50.0, truth = std::sin(2 * M_PI * t);
      EXPECT_EQ(hold.At(k, j)[0], L.tau[k][0]);
      EXPECT_NEAR(lin.At(k, j)[0], L.tau[k][0] + j / 4.0 * (L.tau[k + 1][0] - L.tau[k][0]), 1e-15);
      EXPECT_NEAR(band.At(k, j)[1], 3.0, 1e-12);  // a constant stays constant
      e_lin = std::max(e_lin, std::fabs(lin.At(k, j)[0] - truth));
      e_band = std::max(e_band, std::fabs(band.At(k, j)[0] - truth));
    }
    EXPECT_EQ(band.At(k, 0)[0], L.tau[k][0]);  // through the samples
    EXPECT_EQ(band.At(k, 4)[0], L.tau[k + 1][0]);
  }
  // Linear: (pi f dt)^2 / 2 = 2.0e-3 at mid-interval; the windowed sinc is far closer.
  EXPECT_NEAR(e_lin, 1.97e-3, 0.1e-3);
  EXPECT_LT(e_band, 2e-5);
  EXPECT_EQ(std::string(ReconstructionName(ParseReconstruction("zoh"))), "hold");
  EXPECT_THROW(ParseReconstruction("cubic"), std::invalid_argument);
}

// --- whiteness and the covariance ---------------------------------------------

TEST(ErrorModel, LjungBoxSeparatesWhiteFromCorrelated) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01;
  std::vector<Eigen::VectorXd> white(10, Eigen::VectorXd(500)), ar(10, Eigen::VectorXd(500));
  for (int w = 0; w < 10; ++w) {
    double e = 0;
    for (int k = 0; k < 500; ++k) {
      white[w][k] = n01(rng);
      e = 0.5 * e + n01(rng);
      ar[w][k] = e;
    }
  }
  const Whiteness a = LjungBox(white, 1)[0], b = LjungBox(ar, 1)[0];
  EXPECT_TRUE(a.white) << a.q << " " << a.p;
  EXPECT_NEAR(a.rho1, 0.0, 0.05);
  EXPECT_EQ(a.lags, 20);
  EXPECT_FALSE(b.white);
  EXPECT_NEAR(b.rho1, 0.5, 0.05);
  EXPECT_LT(b.p, 1e-10);
  // Q by hand for one short series: 1, -1, 1, -1 ... (rho_1 ~ -1).
  Eigen::VectorXd alt(40);
  for (int k = 0; k < 40; ++k) alt[k] = k % 2 ? -1.0 : 1.0;
  const Whiteness c = LjungBox({alt}, 1, 1)[0];
  EXPECT_NEAR(c.rho1, -39.0 / 40.0, 1e-12);
  EXPECT_NEAR(c.q, 40.0 * 42.0 * c.rho1 * c.rho1 / 39.0, 1e-9);
}

TEST(ErrorModel, SandwichWidensForCorrelatedResidualsOnly) {
  // y = theta x + e over 20 windows: with AR(0.9) errors the classic standard
  // error is far too small and the window sandwich sees it; with white errors
  // the two agree.
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n01;
  for (const double phi : {0.0, 0.9}) {
    std::vector<WindowJacobian> wj(20);
    for (auto& w : wj) {
      w.A.resize(200, 1);
      w.r.resize(200);
      double e = 0;
      for (int k = 0; k < 200; ++k) {
        w.A(k, 0) = 1.0;  // a mean: the worst case for correlated errors
        e = phi * e + n01(rng);
        w.r[k] = e;
      }
    }
    Eigen::VectorXd sum = Eigen::VectorXd::Zero(1);
    for (const auto& w : wj) sum[0] += w.r.sum();
    for (auto& w : wj) w.r.array() -= sum[0] / 4000.0;  // residuals at the estimate
    const ThetaCovariance c = EstimateCovariance(wj, {true}, phi == 0.0);
    ASSERT_TRUE(c.ok);
    const double inflation = std::sqrt(c.robust(0, 0) / c.classic(0, 0));
    if (phi == 0.0) {
      EXPECT_NEAR(inflation, 1.0, 0.35);
      EXPECT_FALSE(c.widened);
      EXPECT_DOUBLE_EQ(c.used(0, 0), std::max(c.classic(0, 0), c.robust(0, 0)));
      EXPECT_EQ(c.quantile, 1.96);
    } else {
      // Long-run variance of AR(0.9): (1 + phi) / (1 - phi) = 19 -> about 4.4x.
      EXPECT_GT(inflation, 3.0);
      EXPECT_TRUE(c.widened);
      EXPECT_NEAR(c.quantile, 2.093, 1e-3);  // t(19)
      EXPECT_GE(c.used(0, 0), c.classic(0, 0));
    }
  }
}

TEST(ErrorModel, StepErrorIsTheHalfStepShiftOfTheEstimateTimes16Over15) {
  // Two parameters (a slope and a sinusoid) and a free offset per window (its
  // state). delta = 0.003 * slope + 0.5: the halved step would move the first
  // parameter by -0.003 and the offset by -0.5 (the window state, projected
  // out), the second not at all; RK4's Richardson factor 16/15.
  std::mt19937_64 rng(4);
  std::normal_distribution<double> n01;
  std::vector<WindowJacobian> wj(12);
  for (size_t w = 0; w < wj.size(); ++w) {
    WindowJacobian& j = wj[w];
    j.A.resize(100, 2);
    j.B = Eigen::MatrixXd::Ones(100, 1);
    j.r.resize(100);
    j.numerical.resize(100);
    for (int k = 0; k < 100; ++k) {
      j.A(k, 0) = k / 100.0;
      j.A(k, 1) = std::sin(0.3 * k + static_cast<double>(w));
      j.r[k] = 1e-3 * n01(rng);
      j.numerical[k] = 0.003 * j.A(k, 0) + 0.5;
    }
  }
  const ThetaCovariance c = EstimateCovariance(wj, {true, true}, true);
  ASSERT_TRUE(c.ok);
  EXPECT_NEAR(c.numerical[0], 16.0 / 15.0 * 0.003, 1e-12);
  EXPECT_NEAR(c.numerical[1], 0.0, 1e-12);
  for (int i = 0; i < 2; ++i)
    EXPECT_NEAR(c.used(i, i), std::max(c.classic(i, i), c.robust(i, i)) + c.numerical[i] * c.numerical[i], 1e-15);
  // Without delta: not estimated (NaN), nothing added.
  for (auto& j : wj) j.numerical.resize(0);
  const ThetaCovariance d = EstimateCovariance(wj, {true, true}, true);
  EXPECT_TRUE(std::isnan(d.numerical[0]));
  EXPECT_DOUBLE_EQ(d.used(0, 0), std::max(d.classic(0, 0), d.robust(0, 0)));
}

// --- identification of foreign logs -----------------------------------------

struct Coverage {
  int covered = 0, counted = 0;
};

void Score(const Fit& f, double tol_clean, bool clean, Coverage* cov, const std::string& what) {
  const foreign_log::Truth T;
  EXPECT_TRUE(NoNan(f.r)) << what;
  // A sampled continuous force: bandlimited (clean: by far; with noise linear
  // may come as close), never hold.
  if (clean) EXPECT_EQ(f.r.reconstruction, "bandlimited") << what;
  else EXPECT_NE(f.r.reconstruction, "hold") << what;
  EXPECT_FALSE(f.r.reconstruction_forced);
  for (const ParamResult& p : f.r.params) {
    if (!p.free) continue;
    const double truth = T.Theta(p.index), err = std::fabs(p.value - truth) / std::fabs(truth);
    if (clean) EXPECT_LT(err, tol_clean) << what << " " << p.name << " = " << p.value << ", truth " << truth;
    else if (p.well_determined) EXPECT_LT(err, 0.1) << what << " " << p.name;
    if (!p.identifiable || p.pinned) continue;
    ++cov->counted;
    cov->covered += p.lo <= truth && truth <= p.hi;
  }
}

TEST(IdentifyForeign, Coupled3CleanAndNoisyCoverage) {
  Coverage clean, noisy;
  for (unsigned seed : {1u, 2u, 3u}) {
    const Fit c = IdentifyForeign(Planar(seed, 0.0), Structure::kCoupled3);
    Score(c, 1e-3, true, &clean, "coupled3 clean seed " + std::to_string(seed));
    EXPECT_TRUE(c.r.adequate) << c.r.verdict;
    const Fit n = IdentifyForeign(Planar(seed, 0.01), Structure::kCoupled3);
    Score(n, 0, false, &noisy, "coupled3 noisy seed " + std::to_string(seed));
    EXPECT_TRUE(n.r.adequate) << n.r.verdict;
    for (const ChannelFit& ch : n.r.channels) EXPECT_NEAR(ch.noise, ch.entry < 3 ? 0.01 : 0.005, 0.0015) << ch.name;
  }
  std::cout << "[coverage] coupled3 clean " << clean.covered << "/" << clean.counted << ", noisy " << noisy.covered
            << "/" << noisy.counted << "\n";
  EXPECT_EQ(clean.counted, 27);
  EXPECT_GE(clean.covered, 0.9 * clean.counted);
  EXPECT_GE(noisy.counted, 24);
  EXPECT_GE(noisy.covered, 0.9 * noisy.counted);
}

TEST(IdentifyForeign, Fossen6HeaveCleanAndNoisyCoverage) {
  Coverage clean, noisy;
  for (unsigned seed : {1u, 2u}) {
    const Fit c = IdentifyForeign(Heave(seed, 0.0), Structure::kFossen6);
    Score(c, 2e-3, true, &clean, "fossen6 clean seed " + std::to_string(seed));
    const Fit n = IdentifyForeign(Heave(seed, 0.01), Structure::kFossen6);
    Score(n, 0, false, &noisy, "fossen6 noisy seed " + std::to_string(seed));
    EXPECT_EQ(c.r.params.size(), 18u);
  }
  std::cout << "[coverage] fossen6 clean " << clean.covered << "/" << clean.counted << ", noisy " << noisy.covered
            << "/" << noisy.counted << "\n";
  EXPECT_GE(clean.counted, 30);
  // Clean: what is left of the error is the simulation's own RK4 step error
  // (a bias no residual-based error model sees); the intervals include its
  // Richardson estimate (sysid/error_model.h). Without it 77 % over 5 seeds
  // of 180 s, with it 100 % (docs/sysid.md).
  EXPECT_GE(clean.covered, 0.9 * clean.counted);
  EXPECT_GE(noisy.counted, 24);
  EXPECT_GE(noisy.covered, 0.9 * noisy.counted);
}

TEST(IdentifyForeign, StepErrorPredictsTheRefitWithHalfTheStep) {
  // The Richardson term is a linearised prediction: the clean fossen6 fit
  // refitted with --max-step halved must move each estimate by what the
  // first fit's numerical error says (b = 16/15 |theta_h - theta_h/2|;
  // measured: equal to 3 digits), and the error against the truth must be
  // that step error (measured within 25 %; what is left is the statistical
  // part, the bandlimited reconstruction and the 10-digit CSV).
  const foreign_log::Truth T;
  const Fit a = IdentifyForeign(Heave(3, 0.0), Structure::kFossen6);
  IdentifyOptions half;
  half.max_step = IdentifyOptions().max_step / 2;
  const Fit b = IdentifyForeign(Heave(3, 0.0), Structure::kFossen6, half);
  ASSERT_EQ(a.r.params.size(), b.r.params.size());
  int checked = 0;
  for (size_t i = 0; i < a.r.params.size(); ++i) {
    const ParamResult& p = a.r.params[i];
    if (!p.free || !p.identifiable || p.pinned) continue;
    ASSERT_TRUE(std::isfinite(p.numerical)) << p.name;
    const double shift = 16.0 / 15.0 * std::fabs(p.value - b.r.params[i].value);
    const double err = std::fabs(p.value - T.Theta(p.index));
    // The statistical part of the standard error (the rest is the step error).
    const double stat = std::sqrt(std::max(0.0, p.std_error * p.std_error - p.numerical * p.numerical));
    EXPECT_GT(p.numerical, 0.0) << p.name;
    EXPECT_NEAR(p.numerical, shift, 0.05 * shift + 1e-3 * stat) << p.name;
    EXPECT_NEAR(err, p.numerical, 0.25 * p.numerical + 0.1 * stat) << p.name;
    // Against the values: step error 1e-8 .. 1e-6 relative at 20 ms.
    EXPECT_LT(p.numerical, 1e-5 * std::fabs(p.value)) << p.name;
    ++checked;
  }
  EXPECT_EQ(checked, 18);
}

TEST(IdentifyForeign, HoldIsChosenForAHeldForceAndForcingIsReported) {
  foreign_log::Options o = Planar(4, 0.0, 60.0);
  o.held = true;
  const Fit f = IdentifyForeign(o, Structure::kCoupled3);
  EXPECT_EQ(f.r.reconstruction, "hold");
  const ReconstructionCheck* hold = nullptr;
  const ReconstructionCheck* band = nullptr;
  for (const ReconstructionCheck& c : f.r.reconstructions) {
    if (c.name == "hold") hold = &c;
    if (c.name == "bandlimited") band = &c;
  }
  ASSERT_TRUE(hold && band);
  EXPECT_TRUE(hold->chosen);
  EXPECT_FALSE(band->chosen);
  // Replayed with the wrong reconstruction the same model is visibly worse.
  EXPECT_GT(band->rmse_holdout[0], 20 * hold->rmse_holdout[0]);
  const foreign_log::Truth T;
  for (const ParamResult& p : f.r.params)
    EXPECT_LT(std::fabs(p.value - T.Theta(p.index)) / std::fabs(T.Theta(p.index)), 1e-4) << p.name;
  // Forcing the wrong one: reported as forced, and it shows as model error.
  IdentifyOptions opt;
  opt.input_model = "linear";
  const Fit g = IdentifyForeign(o, Structure::kCoupled3, opt);
  EXPECT_EQ(g.r.reconstruction, "linear");
  EXPECT_TRUE(g.r.reconstruction_forced);
  EXPECT_GT(g.r.channels[0].model_error, 100 * f.r.channels[0].model_error);
}

TEST(IdentifyForeign, ParameterAtItsBoundHasNoIntervalAndIsNamed) {
  // A (non-physical) positive linear surge damping: the fit pins Xu at 0.
  foreign_log::Truth T;
  T.lin[0] = +2.0;
  const Fit f = IdentifyForeign(Planar(5, 0.0, 60.0), Structure::kCoupled3, {}, T);
  const ParamResult* xu = nullptr;
  for (const ParamResult& p : f.r.params)
    if (p.name == "Xu") xu = &p;
  ASSERT_NE(xu, nullptr);
  EXPECT_EQ(xu->value, 0.0);
  EXPECT_TRUE(xu->pinned);
  EXPECT_FALSE(xu->identifiable);
  EXPECT_FALSE(xu->well_determined);
  EXPECT_TRUE(std::isnan(xu->std_error));
  EXPECT_NE(xu->note.find("at its bound"), std::string::npos) << xu->note;
  EXPECT_EQ(xu->note.find("e+"), std::string::npos) << xu->note;
  bool named = false;
  for (const std::string& w : f.r.warnings) named |= w.find("at a physical bound") != std::string::npos && w.find("Xu") != std::string::npos;
  EXPECT_TRUE(named);
  for (const ParamResult& p : f.r.params)
    if (p.name != "Xu") EXPECT_TRUE(std::isfinite(p.std_error)) << p.name;
}

TEST(IdentifyForeign, CurrentIsDetectedAndFitted) {
  foreign_log::Options o = Planar(6, 0.005, 90.0);
  o.model = foreign_log::Model::kFossen6;
  o.current[0] = 0.12, o.current[1] = -0.06;
  const Fit still = IdentifyForeign(o, Structure::kCoupled3);
  EXPECT_TRUE(still.r.current_suspected);
  EXPECT_NEAR(still.r.current_detected[0], 0.12, 0.04);
  EXPECT_NEAR(still.r.current_detected[1], -0.06, 0.04);
  bool hint = false;
  for (const std::string& w : still.r.warnings) hint |= w.find("--current fit") != std::string::npos;
  EXPECT_TRUE(hint);
  IdentifyOptions opt;
  opt.current = "fit";
  const Fit fit = IdentifyForeign(o, Structure::kCoupled3, opt);
  EXPECT_FALSE(fit.r.current_suspected);
  EXPECT_EQ(fit.r.current, "fitted");
  const foreign_log::Truth T;
  for (const ParamResult& p : fit.r.params) {
    if (p.name == "current_N") EXPECT_NEAR(p.value, 0.12, 0.005);
    else if (p.name == "current_E") EXPECT_NEAR(p.value, -0.06, 0.005);
    else if (p.index < 18 && p.well_determined) EXPECT_LT(std::fabs(p.value - T.Theta(p.index)) / std::fabs(T.Theta(p.index)), 0.05) << p.name;
  }
  EXPECT_TRUE(fit.r.adequate) << fit.r.verdict;
}

TEST(IdentifyForeign, DecoupledFitsEachDofOnItsOwn) {
  // Surge only: the decoupled u fit is exact there.
  foreign_log::Options o = Planar(7, 0.0, 60.0);
  const Fit f = IdentifyForeign(o, Structure::kDecoupled);  // u, v, r, each its own group
  EXPECT_EQ(f.r.channels.size(), 3u);
  EXPECT_TRUE(NoNan(f.r));
  EXPECT_FALSE(f.r.adequate) << f.r.verdict;  // the vehicle is coupled
  EXPECT_NE(f.r.verdict.find("coupled3"), std::string::npos) << f.r.verdict;
}

// --- the CLI: outputs without NaN, a diverged fit ---------------------------

int RunIdentify(const std::string& args, std::string* err = nullptr) {
  const std::string e = TempDir("identify_cli") + "/stderr";
  const int rc = std::system((std::string(FATHOM_EXE) + " identify " + args + " 2> " + e + " > /dev/null").c_str());
  if (err) *err = ReadFile(e);
  return WEXITSTATUS(rc);
}

TEST(IdentifyForeignCli, ReportsHaveNoNanAndNameTheChoices) {
  const std::string csv = WriteLog(Planar(8, 0.01, 60.0));
  const std::string out = TempDir("identify_out") + "/id";
  ASSERT_EQ(RunIdentify(csv + " --model " + kModel + " --out " + out + " --no-plots --quiet"), 0);
  for (const char* f : {"identified.json", "report.md"}) {
    const std::string text = ReadFile(out + "/" + f);
    ASSERT_FALSE(text.empty()) << f;
    for (const char* bad : {" nan", "-nan", "NaN", " inf", "Infinity", "e+30"})
      EXPECT_EQ(text.find(bad), std::string::npos) << f << ": " << bad;
  }
  const std::string md = ReadFile(out + "/report.md");
  EXPECT_NE(md.find("input reconstruction: **bandlimited** (chosen from the data"), std::string::npos);
  EXPECT_NE(md.find("| hold |"), std::string::npos);
  EXPECT_NE(md.find("Ljung-Box"), std::string::npos);
  const std::string js = ReadFile(out + "/identified.json");
  EXPECT_NE(js.find("\"input_reconstruction\""), std::string::npos);
  EXPECT_NE(js.find("\"ljung_box\""), std::string::npos);
  std::string err;
  EXPECT_EQ(RunIdentify(csv + " --model " + kModel + " --out " + out + "2 --input-model cubic", &err), 2);
  EXPECT_NE(err.find("--input-model: expected hold, linear or bandlimited"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(out + "2"));
  EXPECT_EQ(RunIdentify(csv + " --model " + kModel + " --out " + out + "3 --current 0.1", &err), 2);
  EXPECT_NE(err.find("--current: expected fit, none or N,E[,D]"), std::string::npos) << err;
}

TEST(IdentifyForeignCli, DivergedFitExitsNonZeroAndWritesNoModel) {
  // A wrench in the wrong units (1e305 N): the simulation overflows.
  const std::string dir = TempDir("identify_diverged");
  const std::string csv = dir + "/log.csv";
  auto s = foreign_log::Generate(Planar(9, 0.0, 20.0));
  for (auto& x : s) x.tau[0] *= 1e304;
  foreign_log::WriteCsv(csv, s);
  std::string err;
  EXPECT_EQ(RunIdentify(csv + " --model " + kModel + " --out " + dir + "/id --structure decoupled --dofs u", &err), 3);
  EXPECT_NE(err.find("diverge"), std::string::npos) << err;
  EXPECT_NE(err.find("no model written"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir + "/id"));
}

}  // namespace
}  // namespace fathom::sysid
