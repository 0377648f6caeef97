// Tests of controllers/qp_allocation: the box-QP solver against exhaustive
// enumeration of active sets, the eq. 2.45 allocator against its KKT
// conditions (checked here, independently of the solver) and against the
// pseudo-inverse when nothing saturates, the Q weighting, and the plugin in a
// world with the BlueROV2 Heavy URDF.
#include <fathom/marine/qp_allocator.h>

#include <fathom/marine/box_qp.h>
#include <fathom/marine/configuration_matrix.h>
#include <fathom/marine/pseudo_inverse.h>
#include <fathom/signals.h>
#include <fathom/state.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "sim/error.h"
#include "allocation_world.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using marine::BoxQp;
using marine::Matrix6Xd;
using marine::QpAllocator;
using marine::QpSolution;
using Eigen::MatrixXd;
using Eigen::VectorXd;
using Eigen::VectorXi;

// ---------------------------------------------------------------- fixtures

struct Thrusters {
  Matrix6Xd T;
  VectorXd lo, hi;
};

// T and the limits as the thrusters plugin publishes them from the URDF.
Thrusters FromModel(const std::string& vehicle) {
  testing::Built b = testing::BuildWorld(R"(<world name="geometry"><physics step="0.001" duration="0.001"/>
    <vehicle name="v" model="@MODELS@/)" + vehicle + "/" + vehicle + R"(.urdf">
      <plugin file="thrusters" command="thrust"/>
    </vehicle></world>)");
  const double* geometry = b.sim->signal(0, "thruster_geometry");
  const double* limits = b.sim->signal(0, "thruster_limits");
  const int n = vehicle == "bluerov2_heavy" ? 8 : 6;
  Thrusters t;
  t.T = marine::ConfigurationFromGeometry(geometry, n);
  t.lo.resize(n);
  t.hi.resize(n);
  for (int i = 0; i < n; ++i) t.lo[i] = limits[2 * i], t.hi[i] = limits[2 * i + 1];
  return t;
}

const Thrusters& BlueRov() {
  static const Thrusters t = FromModel("bluerov2_heavy");
  return t;
}

VectorXd Vec(std::initializer_list<double> v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

// Exhaustive minimum of 1/2 x'Hx + g'x over lo <= x <= hi: every assignment of
// each variable to {lo, free, hi}; the optimum is one of them.
VectorXd EnumerateBoxQp(const MatrixXd& H, const VectorXd& g, const VectorXd& lo, const VectorXd& hi) {
  const int n = static_cast<int>(H.rows());
  int patterns = 1;
  for (int i = 0; i < n; ++i) patterns *= 3;
  double best = INFINITY;
  VectorXd best_x = VectorXd::Zero(n);
  std::vector<int> code(static_cast<size_t>(n));
  for (int p = 0; p < patterns; ++p) {
    int c = p;
    std::vector<int> free_idx;
    VectorXd x = VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) {
      code[static_cast<size_t>(i)] = c % 3;
      c /= 3;
      if (code[static_cast<size_t>(i)] == 0) x[i] = lo[i];
      if (code[static_cast<size_t>(i)] == 2) x[i] = hi[i];
      if (code[static_cast<size_t>(i)] == 1) free_idx.push_back(i);
    }
    const int m = static_cast<int>(free_idx.size());
    if (m > 0) {
      MatrixXd Hff(m, m);
      VectorXd r(m);
      for (int a = 0; a < m; ++a) {
        r[a] = -g[free_idx[a]];
        for (int j = 0; j < n; ++j)
          if (code[static_cast<size_t>(j)] != 1) r[a] -= H(free_idx[a], j) * x[j];
        for (int b = 0; b < m; ++b) Hff(a, b) = H(free_idx[a], free_idx[b]);
      }
      const VectorXd y = Hff.ldlt().solve(r);
      bool feasible = true;
      for (int a = 0; a < m; ++a) {
        if (y[a] < lo[free_idx[a]] || y[a] > hi[free_idx[a]]) feasible = false;
        x[free_idx[a]] = y[a];
      }
      if (!feasible) continue;
    }
    const double cost = 0.5 * x.dot(H * x) + g.dot(x);
    if (cost < best) best = cost, best_x = x;
  }
  return best_x;
}

// The KKT conditions of eq. 2.45 at a solution, from the problem data alone.
struct Kkt {
  double primal = 0.0;   // largest constraint violation
  double dual = 0.0;     // largest negative multiplier
  double comp = 0.0;     // largest multiplier x slack
  double stat_f = 0.0;   // |2Wf + T'nu - lambda_lo + lambda_hi - mu_lo + mu_hi|_inf, nu = 2Qs
  double stat_fbar = 0.0;  // |beta - sum mu|
};
Kkt CheckKkt(const MatrixXd& T, const VectorXd& w, const VectorXd& q, double beta, const VectorXd& lo,
             const VectorXd& hi, const VectorXd& tau, const QpSolution& s) {
  Kkt k;
  const VectorXd& f = s.f;
  k.primal = (T * f - s.s - tau).cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < f.size(); ++i) {
    k.primal = std::max({k.primal, lo[i] - f[i], f[i] - hi[i], std::fabs(f[i]) - s.fbar});
    k.dual = std::max({k.dual, -s.lambda_lo[i], -s.lambda_hi[i], -s.mu_lo[i], -s.mu_hi[i]});
    k.comp = std::max({k.comp, s.lambda_lo[i] * (f[i] - lo[i]), s.lambda_hi[i] * (hi[i] - f[i]),
                       s.mu_lo[i] * (f[i] + s.fbar), s.mu_hi[i] * (s.fbar - f[i])});
  }
  const VectorXd nu = 2.0 * q.asDiagonal() * s.s;
  const VectorXd r = 2.0 * w.asDiagonal() * f + T.transpose() * nu - s.lambda_lo + s.lambda_hi - s.mu_lo + s.mu_hi;
  k.stat_f = r.cwiseAbs().maxCoeff();
  k.stat_fbar = std::fabs(beta - s.mu_lo.sum() - s.mu_hi.sum());
  return k;
}

// Gradient scale of the problem, for relative tolerances.
double Scale(const MatrixXd& T, const VectorXd& q, const VectorXd& tau, const VectorXd& hi) {
  return 2.0 * (T.transpose() * q.asDiagonal() * tau).cwiseAbs().maxCoeff() +
         2.0 * (T.transpose() * q.asDiagonal() * T).cwiseAbs().maxCoeff() * hi.cwiseAbs().maxCoeff() + 1.0;
}

void ExpectKkt(const MatrixXd& T, const VectorXd& w, const VectorXd& q, double beta, const VectorXd& lo,
               const VectorXd& hi, const VectorXd& tau, const QpSolution& s, const std::string& what) {
  const Kkt k = CheckKkt(T, w, q, beta, lo, hi, tau, s);
  const double scale = Scale(T, q, tau, hi) + beta;
  EXPECT_LE(k.primal, 1e-12 * (hi.cwiseAbs().maxCoeff() + tau.cwiseAbs().maxCoeff())) << what;
  EXPECT_LE(k.dual, 1e-12 * scale) << what;
  EXPECT_LE(k.comp, 1e-10 * scale * hi.cwiseAbs().maxCoeff()) << what;
  EXPECT_LE(k.stat_f, 1e-10 * scale) << what;
  EXPECT_LE(k.stat_fbar, 1e-10 * scale) << what;
  EXPECT_TRUE(s.converged) << what;
}

// The largest f_i / limit_i (its own sign's limit): > 1 means saturated.
double Load(const VectorXd& f, const VectorXd& lo, const VectorXd& hi) {
  double use = 0.0;
  for (Eigen::Index i = 0; i < f.size(); ++i) use = std::max(use, f[i] > 0 ? f[i] / hi[i] : f[i] / lo[i]);
  return use;
}

// A random wrench whose pseudo-inverse allocation uses at most `fill` of the
// tightest limit (feasible, nothing saturates for fill < 1), or at least
// `fill` > 1 of it (saturates).
VectorXd RandomTau(std::mt19937* rng, const MatrixXd& T, const VectorXd& lo, const VectorXd& hi, double fill) {
  std::normal_distribution<double> n01(0.0, 1.0);
  VectorXd tau(T.rows());
  for (Eigen::Index k = 0; k < tau.size(); ++k) tau[k] = n01(*rng) * (k < 3 ? 30.0 : 3.0);
  const VectorXd f = marine::WeightedPseudoInverse(T, VectorXd::Ones(T.cols())) * tau;
  return tau * (fill / Load(f, lo, hi));
}

// ---------------------------------------------------------------- box QP

TEST(BoxQp, MatchesExhaustiveEnumerationColdAndWarm) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  int constrained = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6 + trial % 3;
    MatrixXd A(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) A(i, j) = n01(rng);
    const MatrixXd H = A * A.transpose() + 0.1 * MatrixXd::Identity(n, n);
    BoxQp qp(H);
    VectorXi status = VectorXi::Zero(n);
    VectorXd x = VectorXd::Zero(n);
    for (int solve = 0; solve < 3; ++solve) {  // the second and third start warm
      VectorXd g(n), lo(n), hi(n);
      for (int i = 0; i < n; ++i) {
        g[i] = 5.0 * n01(rng);
        lo[i] = -0.2 - u01(rng);
        hi[i] = 0.2 + u01(rng);
      }
      const VectorXd ref = EnumerateBoxQp(H, g, lo, hi);
      const int iters = qp.Solve(g, lo, hi, &status, &x);
      ASSERT_GT(iters, 0);
      EXPECT_LE((x - ref).cwiseAbs().maxCoeff(), 1e-9) << "trial " << trial << " solve " << solve;
      // Multiplier signs from the returned working set.
      const VectorXd grad = H * x + g;
      for (int i = 0; i < n; ++i) {
        if (status[i] == 0) {
          EXPECT_NEAR(grad[i], 0.0, 1e-9);
        }
        if (status[i] < 0) {
          EXPECT_GE(grad[i], -1e-9);
          EXPECT_EQ(x[i], lo[i]);
        }
        if (status[i] > 0) {
          EXPECT_LE(grad[i], 1e-9);
          EXPECT_EQ(x[i], hi[i]);
        }
      }
      constrained += (status.array() != 0).count() > 0;
    }
  }
  EXPECT_GT(constrained, 60);  // most cases really have active bounds
}

TEST(BoxQp, RejectsAnIndefiniteHessian) {
  MatrixXd H = MatrixXd::Identity(3, 3);
  H(2, 2) = -1.0;
  EXPECT_THROW(BoxQp{H}, std::invalid_argument);
}

// ---------------------------------------------------------------- eq. 2.45, beta = 0

TEST(QpAllocator, BlueRov6DofSatisfiesKktAndMatchesEnumeration) {
  const Thrusters& b = BlueRov();
  const MatrixXd T = b.T;
  const VectorXd w = VectorXd::Ones(8), q = Vec({2000, 200, 200, 200, 200, 20});
  QpAllocator qp(T, w, q, 0.0, b.lo, b.hi);
  std::mt19937 rng(11);
  int saturated = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const double fill = trial % 3 == 0 ? 0.5 : trial % 3 == 1 ? 1.5 : 4.0;
    const VectorXd tau = RandomTau(&rng, T, b.lo, b.hi, fill);
    const QpSolution& s = qp.Solve(tau);
    ExpectKkt(T, w, q, 0.0, b.lo, b.hi, tau, s, "trial " + std::to_string(trial));
    // The same optimum by brute force over the reduced problem.
    const MatrixXd H = 2.0 * (MatrixXd(w.asDiagonal()) + T.transpose() * q.asDiagonal() * T);
    const VectorXd g = -2.0 * T.transpose() * q.asDiagonal() * tau;
    const VectorXd ref = EnumerateBoxQp(H, g, b.lo, b.hi);
    EXPECT_LE((s.f - ref).cwiseAbs().maxCoeff(), 1e-8) << "trial " << trial;
    // Limits hold exactly, and the slack is what the thrusts leave undone.
    EXPECT_TRUE(((s.f.array() >= b.lo.array()) && (s.f.array() <= b.hi.array())).all());
    EXPECT_LE((T * s.f - tau - s.s).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_NEAR(s.fbar, s.f.cwiseAbs().maxCoeff(), 0.0);
    const double J = s.f.dot(s.f) + s.s.dot(q.asDiagonal() * s.s);
    EXPECT_NEAR(s.cost, J, 1e-12 * J);
    saturated += (s.flag.array() != 0).count() > 0;
    for (int i = 0; i < 8; ++i) {
      if (s.flag[i] > 0) {
        EXPECT_EQ(s.f[i], b.hi[i]);
      }
      if (s.flag[i] < 0) {
        EXPECT_EQ(s.f[i], b.lo[i]);
      }
    }
  }
  EXPECT_GE(saturated, 19);  // the fill 1.5 and 4 cases saturate
}

TEST(QpAllocator, UnsaturatedEqualsTheClosedFormAndTendsToThePseudoInverse) {
  const Thrusters& b = BlueRov();
  const MatrixXd T = b.T;
  const VectorXd w = Vec({1, 2, 1, 2, 1, 1, 3, 1});
  const MatrixXd Winv = w.cwiseInverse().asDiagonal();
  const MatrixXd pinv = marine::WeightedPseudoInverse(T, w);
  std::mt19937 rng(3);
  const VectorXd tau = RandomTau(&rng, T, b.lo, b.hi, 0.3);
  double previous = INFINITY;
  for (const double qv : {1e2, 1e4, 1e6, 1e8}) {
    const VectorXd q = VectorXd::Constant(6, qv);
    QpAllocator qp(T, w, q, 0.0, b.lo, b.hi);
    const QpSolution& s = qp.Solve(tau);
    ASSERT_TRUE((s.flag.array() == 0).all()) << "q " << qv;
    // f = W^-1 T'(T W^-1 T' + Q^-1)^-1 tau (push-through identity).
    const MatrixXd M = T * Winv * T.transpose() + MatrixXd(q.cwiseInverse().asDiagonal());
    const VectorXd closed = Winv * T.transpose() * M.ldlt().solve(tau);
    // H = 2(W + T'QT) has condition number ~ q: so has the agreement.
    const double tol = 1e-9 * std::max(1.0, qv / 1e6);
    EXPECT_LE((s.f - closed).cwiseAbs().maxCoeff(), tol * closed.cwiseAbs().maxCoeff()) << "q " << qv;
    // s = -Q^-1 (T W^-1 T' + Q^-1)^-1 tau
    const VectorXd slack = -(q.cwiseInverse().asDiagonal() * M.ldlt().solve(tau));
    EXPECT_LE((s.s - slack).cwiseAbs().maxCoeff(), tol * tau.cwiseAbs().maxCoeff()) << "q " << qv;
    // The distance to the pseudo-inverse falls like 1/q.
    const double d = (s.f - pinv * tau).cwiseAbs().maxCoeff();
    if (std::isfinite(previous)) {
      EXPECT_LT(d, previous * 0.02) << "q " << qv;
      EXPECT_GT(d, previous * 0.005) << "q " << qv;
    }
    previous = d;
    if (qv == 1e8) {
      EXPECT_LE(d, 1e-5 * (pinv * tau).cwiseAbs().maxCoeff());
    }
  }
}

// ---------------------------------------------------------------- eq. 2.45, beta > 0

// Reference optimum for beta > 0: golden section on the convex V(t) + beta t,
// V by enumeration.
double ReferenceCostWithPeak(const MatrixXd& T, const VectorXd& w, const VectorXd& q, double beta,
                             const VectorXd& lo, const VectorXd& hi, const VectorXd& tau, double* t_best) {
  const MatrixXd H = 2.0 * (MatrixXd(w.asDiagonal()) + T.transpose() * q.asDiagonal() * T);
  const VectorXd g = -2.0 * T.transpose() * q.asDiagonal() * tau;
  const auto phi = [&](double t) {
    const VectorXd l = lo.cwiseMax(-t), u = hi.cwiseMin(t);
    const VectorXd x = EnumerateBoxQp(H, g, l, u);
    return 0.5 * x.dot(H * x) + g.dot(x) + tau.dot(q.asDiagonal() * tau) + beta * t;
  };
  double a = 0.0, c = std::max(hi.maxCoeff(), -lo.minCoeff());
  const double r = 0.5 * (std::sqrt(5.0) - 1.0);
  double x1 = c - r * (c - a), x2 = a + r * (c - a), f1 = phi(x1), f2 = phi(x2);
  for (int k = 0; k < 60; ++k) {
    if (f1 < f2) c = x2, x2 = x1, f2 = f1, x1 = c - r * (c - a), f1 = phi(x1);
    else a = x1, x1 = x2, f1 = f2, x2 = a + r * (c - a), f2 = phi(x2);
  }
  *t_best = 0.5 * (a + c);
  return std::min({phi(*t_best), phi(0.0), phi(std::max(hi.maxCoeff(), -lo.minCoeff()))});
}

TEST(QpAllocator, PeakTermSatisfiesKktAndMatchesAGoldenSectionReference) {
  const Thrusters& b = BlueRov();
  const MatrixXd T = b.T;
  const VectorXd w = VectorXd::Ones(8), q = VectorXd::Constant(6, 200.0);
  std::mt19937 rng(5);
  int kinks = 0, interior = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const double fill = trial % 2 == 0 ? 0.6 : 2.0;
    const double beta = trial % 3 == 0 ? 50.0 : trial % 3 == 1 ? 500.0 : 5000.0;
    const VectorXd tau = RandomTau(&rng, T, b.lo, b.hi, fill);
    QpAllocator qp(T, w, q, beta, b.lo, b.hi);
    const QpSolution& s = qp.Solve(tau);
    const std::string what = "trial " + std::to_string(trial) + " beta " + std::to_string(beta);
    ExpectKkt(T, w, q, beta, b.lo, b.hi, tau, s, what);
    EXPECT_NEAR(s.fbar, s.f.cwiseAbs().maxCoeff(), 1e-12 * s.fbar) << what;
    double t_ref = 0.0;
    const double ref = ReferenceCostWithPeak(T, w, q, beta, b.lo, b.hi, tau, &t_ref);
    EXPECT_LE(s.cost, ref * (1.0 + 1e-10)) << what;  // never worse than the reference
    EXPECT_GE(s.cost, ref * (1.0 - 1e-8)) << what;   // and the same optimum
    EXPECT_NEAR(s.fbar, t_ref, 1e-5 * (1.0 + t_ref)) << what;
    bool at_limit = false;
    for (int i = 0; i < 8; ++i) at_limit |= s.fbar == b.hi[i] || s.fbar == -b.lo[i];
    (at_limit ? kinks : interior) += 1;
  }
  EXPECT_GE(interior, 3);
  EXPECT_GE(kinks, 1);  // an optimal peak that sits exactly on a thrust limit was exercised
}

TEST(QpAllocator, LargeBetaSwitchesEveryThrusterOff) {
  const Thrusters& b = BlueRov();
  const VectorXd w = VectorXd::Ones(8), q = VectorXd::Constant(6, 200.0);
  const VectorXd tau = Vec({10, 0, 0, 0, 0, 0});
  // At f = 0 the gradient is -2 T'Q tau; its l1 norm is the beta above which
  // thrusting does not pay: 2 * 200 * 10 * 4 * 0.7071 = 11313.7.
  const double threshold = (2.0 * b.T.transpose() * q.asDiagonal() * tau).cwiseAbs().sum();
  EXPECT_NEAR(threshold, 11313.708, 1e-3);
  QpAllocator off(b.T, w, q, threshold * 1.001, b.lo, b.hi);
  const QpSolution& s = off.Solve(tau);
  EXPECT_EQ(s.f.cwiseAbs().maxCoeff(), 0.0);
  ExpectKkt(b.T, w, q, threshold * 1.001, b.lo, b.hi, tau, s, "beta above the threshold");
  QpAllocator on(b.T, w, q, threshold * 0.98, b.lo, b.hi);
  const QpSolution& s2 = on.Solve(tau);
  EXPECT_GT(s2.f.cwiseAbs().maxCoeff(), 0.0);
  ExpectKkt(b.T, w, q, threshold * 0.98, b.lo, b.hi, tau, s2, "beta below the threshold");
}

TEST(QpAllocator, PeakTermLowersThePeakAndSpreadsTheLoad) {
  const Thrusters& b = BlueRov();
  const VectorXd w = VectorXd::Ones(8), q = VectorXd::Constant(6, 200.0);
  const VectorXd tau = Vec({30, 0, 0, 0, 0, 2});  // surge plus yaw: the four horizontals share unevenly
  QpAllocator plain(b.T, w, q, 0.0, b.lo, b.hi), peak(b.T, w, q, 100.0, b.lo, b.hi);
  const QpSolution a = plain.Solve(tau);
  const QpSolution c = peak.Solve(tau);
  EXPECT_LT(c.fbar, a.fbar - 0.5);
  EXPECT_GT(c.f.head(4).cwiseAbs().minCoeff(), a.f.head(4).cwiseAbs().minCoeff());
}

// ---------------------------------------------------------------- Q weighting

TEST(QpAllocator, QWeightingMovesTheErrorToTheCheaperRow) {
  const Thrusters& b = BlueRov();
  const MatrixXd T = marine::SelectRows(b.T, {0, 1, 5});  // thesis 3-DOF: X Y N
  const VectorXd lo = b.lo, hi = b.hi;
  const VectorXd w = VectorXd::Ones(8);
  // Thesis §5.2.5: surge and a strong yaw moment together exceed the
  // thrusters (each alone is within reach: 75.9 N of pure surge, 18.3 N m of
  // pure yaw).
  const VectorXd tau = Vec({60, 0, 10});
  const VectorXd f_pinv = marine::WeightedPseudoInverse(T, w) * tau;
  ASSERT_GT(Load(f_pinv, lo, hi), 1.4);  // well outside the feasible set
  const VectorXd q1 = Vec({2000, 200, 20});  // Q1 on X Y N
  const VectorXd q1_swapped = Vec({20, 200, 2000});
  QpAllocator surge_first(T, w, q1, 0.0, lo, hi), yaw_first(T, w, q1_swapped, 0.0, lo, hi);
  const QpSolution a = surge_first.Solve(tau);
  const QpSolution c = yaw_first.Solve(tau);
  const double ax = std::fabs(a.s[0]) / tau[0], an = std::fabs(a.s[2]) / tau[2];
  const double cx = std::fabs(c.s[0]) / tau[0], cn = std::fabs(c.s[2]) / tau[2];
  // Q1: surge kept to 0.04 %, yaw gives way (61 %); swapped: surge gives way
  // (36 %), yaw kept to 9 %.
  EXPECT_LT(ax, 0.001);
  EXPECT_GT(an, 0.5);
  EXPECT_GT(cx, 0.3);
  EXPECT_LT(cn, 0.15);
  EXPECT_LT(ax, cx / 100.0);
  EXPECT_LT(cn, an / 4.0);
  // Sway (q = 200 in both, tau_Y = 0) stays small: under 1 % of |tau|.
  EXPECT_LT(std::fabs(a.s[1]), 0.01 * tau.norm());
  EXPECT_LT(std::fabs(c.s[1]), 0.01 * tau.norm());
  // Both saturate and both respect every limit.
  for (const QpSolution* s : {&a, &c}) {
    EXPECT_GT((s->flag.array() != 0).count(), 0);
    EXPECT_TRUE(((s->f.array() >= lo.array()) && (s->f.array() <= hi.array())).all());
    ExpectKkt(T, w, s == &a ? q1 : q1_swapped, 0.0, lo, hi, tau, *s, "Q weighting");
  }
}

TEST(QpAllocator, SoftEqualityLeavesAFeasibleYawMomentShortWithQ1) {
  // Nothing saturates here, yet with Q1's q_N = 20 the QP delivers only 70 %
  // of the yaw moment: s = -Q^-1 (T T' + Q^-1)^-1 tau, so for pure yaw
  // s_N / tau_N ~ -(1/q_N) / ((T T')_NN + 1/q_N) (T T' is nearly diagonal),
  // with (T T')_NN = 2 (0.1665^2 + 0.1750^2) = 0.1167 N m^2/N^2 for the
  // BlueROV. With the stack's q = 200 the shortfall is 4.1 %.
  // (docs/controllers/allocation.md)
  const Thrusters& b = BlueRov();
  const MatrixXd T = marine::SelectRows(b.T, {0, 1, 5});
  const double tnn = T.row(2).squaredNorm();
  EXPECT_NEAR(tnn, 0.11666, 1e-4);
  for (const double qn : {20.0, 200.0}) {
    QpAllocator qp(T, VectorXd::Ones(8), Vec({2000, 200, qn}), 0.0, b.lo, b.hi);
    const VectorXd tau = Vec({0, 0, 2.0});  // pure yaw, 12 % of the pure-yaw reach
    const QpSolution& s = qp.Solve(tau);
    ASSERT_TRUE((s.flag.array() == 0).all());
    const VectorXd qinv = Vec({1.0 / 2000, 1.0 / 200, 1.0 / qn});
    const VectorXd exact = -(qinv.asDiagonal() * (T * T.transpose() + MatrixXd(qinv.asDiagonal())).ldlt().solve(tau));
    EXPECT_NEAR(s.s[2], exact[2], 1e-12) << "q_N " << qn;
    EXPECT_NEAR(s.s[2] / tau[2], -(1.0 / qn) / (tnn + 1.0 / qn), 2e-4) << "q_N " << qn;
    EXPECT_NEAR(s.s[2] / tau[2], qn == 20.0 ? -0.300 : -0.041, 0.001);
  }
}

TEST(QpAllocator, WarmStartGivesTheSameAnswerAsColdStart) {
  const Thrusters& b = BlueRov();
  const VectorXd w = VectorXd::Ones(8), q = Vec({2000, 200, 200, 200, 200, 20});
  QpAllocator warm(b.T, w, q, 0.0, b.lo, b.hi), cold(b.T, w, q, 0.0, b.lo, b.hi);
  std::mt19937 rng(17);
  int total_warm = 0, total_cold = 0;
  VectorXd tau = RandomTau(&rng, b.T, b.lo, b.hi, 1.2);
  for (int k = 0; k < 200; ++k) {
    // A slowly varying command, as a controller gives between steps.
    std::normal_distribution<double> n01(0.0, 1.0);
    for (Eigen::Index r = 0; r < 6; ++r) tau[r] += n01(rng) * (r < 3 ? 0.5 : 0.05);
    cold.Reset();
    const QpSolution& c = cold.Solve(tau);
    const QpSolution& a = warm.Solve(tau);
    ASSERT_LE((a.f - c.f).cwiseAbs().maxCoeff(), 1e-10) << "step " << k;
    total_warm += a.iterations;
    total_cold += c.iterations;
  }
  EXPECT_LT(total_warm, total_cold);
  EXPECT_LT(static_cast<double>(total_warm) / 200.0, 1.6);
}

TEST(QpAllocator, AHeldTauGivesWhatTheRepeatComputesToTheBit) {
  // A controller at 10 Hz holds tau for the allocator's 100 calls in between:
  // from the third call on, the allocator returns its last repeat's solution
  // (a cache, not state). `fresh` has it dropped before every call (State, as
  // a save does), so it runs the repeat path each time: every field must be
  // the same bits.
  const Thrusters& b = BlueRov();
  const VectorXd w = VectorXd::Ones(8), q = Vec({2000, 200, 200, 200, 200, 20});
  QpAllocator held(b.T, w, q, 0.0, b.lo, b.hi), fresh(b.T, w, q, 0.0, b.lo, b.hi);
  std::mt19937 rng(5);
  VectorXd tau = RandomTau(&rng, b.T, b.lo, b.hi, 1.5);  // saturates some thrusters
  const auto same = [](const VectorXd& a, const VectorXd& c) {
    return a.size() == c.size() && std::memcmp(a.data(), c.data(), sizeof(double) * a.size()) == 0;
  };
  for (int k = 0; k < 60; ++k) {
    if (k % 6 == 0) tau = RandomTau(&rng, b.T, b.lo, b.hi, 1.5);
    std::vector<unsigned char> bytes;
    fathom::StateWriter out(&bytes);
    fresh.State(out);
    const QpSolution& a = held.Solve(tau);
    const QpSolution& c = fresh.Solve(tau);
    ASSERT_TRUE(same(a.f, c.f) && same(a.s, c.s) && same(a.lambda_lo, c.lambda_lo) && same(a.lambda_hi, c.lambda_hi) &&
                same(a.mu_lo, c.mu_lo) && same(a.mu_hi, c.mu_hi))
        << "call " << k;
    ASSERT_TRUE((a.flag.array() == c.flag.array()).all()) << k;
    ASSERT_EQ(std::memcmp(&a.cost, &c.cost, sizeof a.cost), 0) << k;
    ASSERT_EQ(std::memcmp(&a.fbar, &c.fbar, sizeof a.fbar), 0) << k;
    ASSERT_EQ(a.iterations, c.iterations) << k;
    ASSERT_EQ(a.converged, c.converged) << k;
    if (k % 6 >= 1) EXPECT_EQ(a.iterations, 1) << "a repeat takes one iteration, call " << k;
  }
}

TEST(QpAllocator, RefusesBadWeightsAndLimits) {
  const Thrusters& b = BlueRov();
  const VectorXd w = VectorXd::Ones(8), q = VectorXd::Ones(6);
  EXPECT_THROW(QpAllocator(b.T, -w, q, 0.0, b.lo, b.hi), std::invalid_argument);
  EXPECT_THROW(QpAllocator(b.T, w, -q, 0.0, b.lo, b.hi), std::invalid_argument);
  EXPECT_THROW(QpAllocator(b.T, w, q, -1.0, b.lo, b.hi), std::invalid_argument);
  EXPECT_THROW(QpAllocator(b.T, w, q, 0.0, b.hi, b.hi), std::invalid_argument);  // min > 0
}

// ---------------------------------------------------------------- the plugin in a world

std::string World(const std::string& wrench, const std::string& allocator, const std::string& thrusters_extra = "",
                  double duration = 1.0, const std::string& vehicle_extra = "") {
  return testing::AllocationWorld(wrench, allocator, thrusters_extra, duration, vehicle_extra);
}
using testing::BusVector;

TEST(QpAllocationPlugin, FeasibleWrenchArrivesAsTheQpPredicts) {
  const Thrusters& b = BlueRov();
  const VectorXd tau = Vec({20, -10, 15, 0.5, -0.8, 1.2});
  const VectorXd q = Vec({2000, 200, 200, 200, 200, 20});
  const MatrixXd M = b.T * b.T.transpose() + MatrixXd(q.cwiseInverse().asDiagonal());
  const VectorXd f_expected = b.T.transpose() * M.ldlt().solve(tau);
  ASSERT_TRUE(((f_expected.array() > b.lo.array()) && (f_expected.array() < b.hi.array())).all());
  testing::Built w = testing::BuildWorld(World("20 -10 15 0.5 -0.8 1.2",
                                               R"(<plugin file="qp_allocation"><Q>2000 200 200 200 200 20</Q></plugin>)",
                                               R"(dynamics="zero_order")", 0.05));
  int steps = 0;
  while (w.sim->Step()) {
    const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
    const VectorXd f = BusVector(*w.sim, "thruster_thrust", 8);
    ASSERT_LE((f - f_expected).cwiseAbs().maxCoeff(), 1e-9) << "t " << w.sim->time();
    ASSERT_LE((wrench - b.T * f_expected).cwiseAbs().maxCoeff(), 1e-9);
    // Finite Q leaves the slack of the closed form: 1/20 of a N m in yaw here.
    ++steps;
  }
  EXPECT_EQ(steps, 50);
  const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
  EXPECT_LE((wrench - tau).head(3).cwiseAbs().maxCoeff(), 0.05);
  const auto& m = w.sim->metrics().at("rov").at("qp_allocation");
  EXPECT_EQ(m.at("sat_time_any"), 0.0);
  EXPECT_EQ(m.at("qp_failures"), 0.0);
  EXPECT_NEAR(m.at("max_alloc_err_N"), std::fabs((b.T * f_expected - tau)[5]), 1e-9);
}

TEST(QpAllocationPlugin, InfeasibleWrenchSaturatesWithinLimitsAndQ1KeepsSurge) {
  const Thrusters& b = BlueRov();
  // Thesis §5.2.5 on the planar vehicle: full surge plus a large yaw moment.
  testing::Built w = testing::BuildWorld(
      World("60 0 0 0 0 10", R"(<plugin file="qp_allocation" rows="X Y N"><Q>2000 200 200 200 200 20</Q></plugin>)",
            R"(dynamics="zero_order")", 0.2, R"(mode="planar")"));
  while (w.sim->Step()) {
    const VectorXd f = BusVector(*w.sim, "thruster_thrust", 8);
    ASSERT_TRUE(((f.array() >= b.lo.array() - 1e-9) && (f.array() <= b.hi.array() + 1e-9)).all());
    ASSERT_EQ(f.tail(4).cwiseAbs().maxCoeff(), 0.0);  // the vertical thrusters have no X Y N effect
  }
  const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
  EXPECT_NEAR(wrench[0], 60.0, 0.001 * 60.0);  // surge kept
  EXPECT_LT(wrench[5], 0.5 * 10.0);             // yaw gives way
  const auto& m = w.sim->metrics().at("rov").at("qp_allocation");
  EXPECT_NEAR(m.at("sat_time_any"), 0.2, 1.5e-3);
  double sat_sum = 0.0;
  for (int i = 1; i <= 8; ++i) sat_sum += m.at("sat_time_" + std::to_string(i));
  EXPECT_GE(sat_sum, 0.2 - 1.5e-3);
  EXPECT_GT(m.at("max_alloc_err_N"), 5.0);
  EXPECT_LT(m.at("max_alloc_err_X"), 0.06);
  const std::vector<std::string> cols = w.sim->log_columns(0);
  for (const char* c : {"f_1", "f_8", "sat_1", "sat_8", "alloc_err_X", "alloc_err_Y", "alloc_err_N", "qp_iters"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
  EXPECT_EQ(std::find(cols.begin(), cols.end(), "alloc_err_Z"), cols.end());
}

std::string ErrorOf(const std::string& xml) {
  try {
    testing::BuildWorld(xml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(QpAllocationPlugin, RefusesAThrustersPluginThatDoesNotTakeNewtons) {
  std::string world = World("1 0 0 0 0 0", R"(<plugin file="qp_allocation"/>)");
  world.replace(world.find(R"(command="thrust")"), 16, R"(command="rpm")");
  const std::string e = ErrorOf(world);
  EXPECT_NE(e.find(R"(command="rpm")"), std::string::npos) << e;
  EXPECT_NE(e.find(R"(set command="thrust")"), std::string::npos) << e;
}

TEST(QpAllocationPlugin, RefusesAVehicleWithoutThrusters) {
  const std::string e = ErrorOf(R"(<world name="w"><vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="scripted_wrench"><constant wrench="1 0 0 0 0 0"/></plugin>
      <plugin file="qp_allocation"/></vehicle></world>)");
  EXPECT_NE(e.find(R"(<plugin file="thrusters" command="thrust"/>)"), std::string::npos) << e;
}

TEST(QpAllocationPlugin, RefusesBadParameters) {
  EXPECT_NE(ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="qp_allocation" beta="-1"/>)")).find("beta"), std::string::npos);
  EXPECT_NE(ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="qp_allocation"><Q>1 2 3</Q></plugin>)")).find("6"),
            std::string::npos);
  EXPECT_NE(ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="qp_allocation" W="1 2"/>)")).find("one per thruster"),
            std::string::npos);
  EXPECT_NE(ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="qp_allocation" rows="X Y Q"/>)")).find("unknown row 'Q'"),
            std::string::npos);
}

}  // namespace
}  // namespace fathom
