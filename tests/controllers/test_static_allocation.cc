// Tests of controllers/static_allocation and the configuration matrix: T from
// the URDFs against the thesis (eq. 3.18-3.20) and VEHICLES.md, the weighted
// pseudo-inverse against eq. 2.42-2.43 and its minimum-norm property, the two
// saturation policies, and the plugin in a world with the BlueROV2 Heavy.
#include <fathom/marine/pseudo_inverse.h>

#include <fathom/marine/configuration_matrix.h>
#include <fathom/signals.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "sim/error.h"
#include "allocation_world.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using marine::Matrix6Xd;
using marine::Saturated;
using marine::Saturation;
using marine::StaticAllocator;
using Eigen::MatrixXd;
using Eigen::VectorXd;

const double kC = std::cos(M_PI / 4.0);  // c(45 deg) = s(45 deg)

struct Thrusters {
  Matrix6Xd T;
  VectorXd lo, hi;
};

// T and the limits as the thrusters plugin publishes them from the URDF.
Thrusters FromModel(const std::string& vehicle, int n) {
  testing::Built b = testing::BuildWorld(R"(<world name="geometry"><physics step="0.001" duration="0.001"/>
    <vehicle name="v" model="@MODELS@/)" + vehicle + "/" + vehicle + R"(.urdf">
      <plugin file="thrusters" command="thrust"/>
    </vehicle></world>)");
  const double* geometry = b.sim->signal(0, "thruster_geometry");
  const double* limits = b.sim->signal(0, "thruster_limits");
  Thrusters t;
  t.T = marine::ConfigurationFromGeometry(geometry, n);
  t.lo.resize(n);
  t.hi.resize(n);
  for (int i = 0; i < n; ++i) t.lo[i] = limits[2 * i], t.hi[i] = limits[2 * i + 1];
  return t;
}
const Thrusters& BlueRov() {
  static const Thrusters t = FromModel("bluerov2_heavy", 8);
  return t;
}

VectorXd Vec(std::initializer_list<double> v) {
  VectorXd x(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double d : v) x[i++] = d;
  return x;
}

double Load(const VectorXd& f, const VectorXd& lo, const VectorXd& hi) {
  double use = 0.0;
  for (Eigen::Index i = 0; i < f.size(); ++i) use = std::max(use, f[i] > 0 ? f[i] / hi[i] : f[i] / lo[i]);
  return use;
}

// ---------------------------------------------------------------- T from the URDF

// Eq. 3.19 for a horizontal thruster whose positive thrust points at angle
// alpha (from x towards starboard y) with arms l = (lx, ly): the column
// (cos a, sin a, lx sin a - ly cos a). The thesis prints it for alpha =
// -45, 45, -45, 45 deg (all four pushing forward).
Eigen::Vector3d Eq319Column(double alpha_deg, double lx, double ly) {
  const double a = alpha_deg * M_PI / 180.0;
  return {std::cos(a), std::sin(a), lx * std::sin(a) - ly * std::cos(a)};
}

TEST(ConfigurationMatrix, BlueRov3DofBlockIsEq319WithTheVehiclesMdArms) {
  const Thrusters& b = BlueRov();
  const MatrixXd T3 = marine::SelectRows(b.T, marine::ParseRows("X Y N"));
  ASSERT_EQ(T3.rows(), 3);
  ASSERT_EQ(T3.cols(), 8);
  // VEHICLES.md: T1 (0.1355, 0.1) -> (c, -s); T2 (0.1355, -0.1) -> (c, s);
  // T3 (-0.1475, 0.1) -> (-c, -s); T4 (-0.1475, -0.1) -> (-c, s). The rear pair
  // points aft: alpha = -135 and 135 deg.
  const double alpha[4] = {-45, 45, -135, 135};
  const double lx[4] = {0.1355, 0.1355, -0.1475, -0.1475};
  const double ly[4] = {0.1, -0.1, 0.1, -0.1};
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d expected = Eq319Column(alpha[i], lx[i], ly[i]);
    for (int r = 0; r < 3; ++r) EXPECT_NEAR(T3(r, i), expected[r], 1e-12) << "row " << r << " thruster " << i + 1;
  }
  // T1 and T2 are eq. 3.19's own columns, entry for entry.
  EXPECT_NEAR(T3(2, 0), -kC * 0.1355 - kC * 0.1, 1e-12);     // -s l1x - c l1y
  EXPECT_NEAR(T3(2, 1), kC * 0.1355 - kC * (-0.1), 1e-12);   // s l2x - c l2y
  // VEHICLES.md's yaw row, as printed (4 digits).
  const double yaw_row[4] = {-0.1665, 0.1665, 0.175, -0.175};
  for (int i = 0; i < 4; ++i) EXPECT_NEAR(T3(2, i), yaw_row[i], 5e-5) << "thruster " << i + 1;
  // The vertical thrusters do nothing in X, Y, N.
  EXPECT_EQ(T3.rightCols(4).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ConfigurationMatrix, BlueRov6DofMatchesTheGeometry) {
  const Thrusters& b = BlueRov();
  // Eq. 3.18 rows K, M for the horizontal thrusters (z = 0.0725 m below CO):
  // K = -z d_y, M = z d_x.
  const double z = 0.0725;
  const double kx[4] = {kC, kC, -kC, -kC}, ky[4] = {-kC, kC, -kC, kC};
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(b.T(2, i), 0.0, 1e-15);
    EXPECT_NEAR(b.T(3, i), -z * ky[i], 1e-12);
    EXPECT_NEAR(b.T(4, i), z * kx[i], 1e-12);
  }
  // Vertical T5..T8 at (+-0.12, +-0.22, 0.005), pushing up (-z): Z = -1,
  // K = y F_z = -y, M = -x F_z = x.
  const double x[4] = {0.12, 0.12, -0.12, -0.12}, y[4] = {0.22, -0.22, 0.22, -0.22};
  for (int i = 0; i < 4; ++i) {
    const int c = 4 + i;
    EXPECT_NEAR(b.T(0, c), 0.0, 1e-15);
    EXPECT_NEAR(b.T(1, c), 0.0, 1e-15);
    EXPECT_NEAR(b.T(2, c), -1.0, 1e-15);
    EXPECT_NEAR(b.T(3, c), -y[i], 1e-12);
    EXPECT_NEAR(b.T(4, c), x[i], 1e-12);
    EXPECT_NEAR(b.T(5, c), 0.0, 1e-15);
  }
  EXPECT_EQ(marine::Rank(b.T), 6);
  // Limits: the T200 curve at +-3200 RPM (VEHICLES.md): 28.8 N forward, -24.9 N reverse.
  for (int i = 0; i < 8; ++i) {
    EXPECT_NEAR(b.hi[i], 2.8126e-6 * 3200.0 * 3200.0, 1e-9);
    EXPECT_NEAR(b.lo[i], -2.4304e-6 * 3200.0 * 3200.0, 1e-9);
  }
}

TEST(ConfigurationMatrix, Medusa3DofBlockIsEq319WithEq320Arms) {
  const Thrusters m = FromModel("medusa", 6);
  const MatrixXd T3 = marine::SelectRows(m.T, {0, 1, 5});
  // Eq. 3.19 literally, with eq. 3.20: l_x = 0, l_1y = l_4y = -0.20, l_2y = l_3y = 0.20.
  const double l1y = -0.20, l2y = 0.20, l3y = 0.20, l4y = -0.20, lx = 0.0;
  MatrixXd eq319(3, 4);
  eq319 << kC, kC, kC, kC,  //
      -kC, kC, -kC, kC,     //
      -kC * lx - kC * l1y, kC * lx - kC * l2y, -kC * lx - kC * l3y, kC * lx - kC * l4y;
  EXPECT_LE((T3.leftCols(4) - eq319).cwiseAbs().maxCoeff(), 1e-12) << T3;
  EXPECT_EQ(T3.rightCols(2).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ(marine::Rank(T3), 3);
  // Six rows: the two vertical thrusters cannot set Z, K and M apart (rank 5),
  // and the advice keeps X Y Z K N.
  EXPECT_EQ(marine::Rank(m.T), 5);
  EXPECT_EQ(marine::RowsText(marine::IndependentRows(m.T, marine::ParseRows("all"))), "X Y Z K N");
}

TEST(ConfigurationMatrix, RowsAcceptTheHostsDofWords) {
  EXPECT_EQ(marine::ParseRows("X Y N"), (std::vector<int>{0, 1, 5}));
  EXPECT_EQ(marine::ParseRows("yaw u sway"), (std::vector<int>{0, 1, 5}));
  EXPECT_EQ(marine::ParseRows("all"), (std::vector<int>{0, 1, 2, 3, 4, 5}));
  EXPECT_EQ(marine::ParseRows("depth roll pitch"), (std::vector<int>{2, 3, 4}));
  EXPECT_EQ(marine::ParseRows("X X x"), (std::vector<int>{0}));
  EXPECT_THROW(marine::ParseRows("X Q"), std::invalid_argument);
  EXPECT_THROW(marine::ParseRows("  "), std::invalid_argument);
  const double bad[6] = {0, 0, 0, 0, 0, 0};
  EXPECT_THROW(marine::ConfigurationFromGeometry(bad, 1), std::invalid_argument);
}

// ---------------------------------------------------------------- eq. 2.42-2.43

TEST(PseudoInverse, EqualsEq242AndEq243) {
  const Thrusters& b = BlueRov();
  for (const std::vector<int>& rows : {std::vector<int>{0, 1, 2, 3, 4, 5}, std::vector<int>{0, 1, 5}}) {
    const MatrixXd T = marine::SelectRows(b.T, rows);
    const VectorXd w = Vec({1.0, 2.0, 0.5, 1.5, 3.0, 1.0, 0.7, 1.2});
    const MatrixXd Winv = w.cwiseInverse().asDiagonal();
    const MatrixXd eq242 = Winv * T.transpose() * (T * Winv * T.transpose()).inverse();
    const MatrixXd P = marine::WeightedPseudoInverse(T, w);
    EXPECT_LE((P - eq242).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((T * P - MatrixXd::Identity(T.rows(), T.rows())).cwiseAbs().maxCoeff(), 1e-12);
    // W = I: the Moore-Penrose inverse T'(TT')^-1 (eq. 2.43).
    const MatrixXd P1 = marine::WeightedPseudoInverse(T, VectorXd::Ones(8));
    EXPECT_LE((P1 - T.transpose() * (T * T.transpose()).inverse()).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LE((P1 - T.completeOrthogonalDecomposition().pseudoInverse()).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(PseudoInverse, GivesTheLeastWeightedThrustThatDeliversTau) {
  const Thrusters& b = BlueRov();
  const MatrixXd T = b.T;
  const VectorXd w = Vec({1, 1, 4, 4, 1, 1, 1, 1});  // the rear horizontals cost 4x
  const MatrixXd P = marine::WeightedPseudoInverse(T, w);
  const Eigen::FullPivLU<MatrixXd> lu(T);
  const MatrixXd Z = lu.kernel();  // T Z = 0: 8 - 6 = 2 directions
  ASSERT_EQ(Z.cols(), 2);
  std::mt19937 rng(1);
  std::normal_distribution<double> n01(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    VectorXd tau(6);
    for (int k = 0; k < 6; ++k) tau[k] = n01(rng) * (k < 3 ? 20.0 : 2.0);
    const VectorXd f = P * tau;
    EXPECT_LE((T * f - tau).cwiseAbs().maxCoeff(), 1e-12 * tau.cwiseAbs().maxCoeff());
    const double J = f.dot(w.asDiagonal() * f);
    for (int k = 0; k < 10; ++k) {
      const VectorXd g = f + Z * Eigen::Vector2d(n01(rng), n01(rng));
      EXPECT_GT(g.dot(w.asDiagonal() * g), J);  // any other exact allocation costs more
    }
    // Weighting moves thrust off the expensive thrusters.
    const VectorXd f1 = marine::WeightedPseudoInverse(T, VectorXd::Ones(8)) * tau;
    EXPECT_LE(f.segment(2, 2).dot(f.segment(2, 2)), f1.segment(2, 2).dot(f1.segment(2, 2)) + 1e-12);
  }
}

TEST(PseudoInverse, RefusesDependentRows) {
  const Thrusters m = FromModel("medusa", 6);
  try {
    marine::WeightedPseudoInverse(m.T, VectorXd::Ones(6));
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rank 5 < 6"), std::string::npos) << e.what();
  }
  EXPECT_THROW(marine::WeightedPseudoInverse(m.T.topRows(3), -VectorXd::Ones(6)), std::invalid_argument);
}

// ---------------------------------------------------------------- saturation

TEST(Saturate, ClipAndScaleAtTheLimits) {
  const VectorXd lo = Vec({-2, -2, -1}), hi = Vec({4, 4, 1});
  const VectorXd inside = Vec({3, -1.5, 0.5});
  for (Saturation p : {Saturation::kClip, Saturation::kScale}) {
    const Saturated s = marine::Saturate(inside, lo, hi, p);
    EXPECT_EQ(s.f, inside);
    EXPECT_EQ(s.flag.cwiseAbs().sum(), 0);
    EXPECT_EQ(s.scale, 1.0);
  }
  const VectorXd over = Vec({8, -1, -0.5});  // thruster 1 asks twice its maximum
  const Saturated clip = marine::Saturate(over, lo, hi, Saturation::kClip);
  EXPECT_EQ(clip.f, Vec({4, -1, -0.5}));  // the others unchanged
  EXPECT_EQ(clip.flag, Eigen::Vector3i(1, 0, 0));
  const Saturated scale = marine::Saturate(over, lo, hi, Saturation::kScale);
  EXPECT_EQ(scale.scale, 0.5);
  EXPECT_EQ(scale.f, Vec({4, -0.5, -0.25}));  // all halved: direction kept
  EXPECT_EQ(scale.flag, Eigen::Vector3i(1, 0, 0));
  // The tighter of two violations sets the scale, reverse limits included.
  const VectorXd both = Vec({6, -1, -4});  // 6/4 = 1.5, 4/1 = 4
  const Saturated s2 = marine::Saturate(both, lo, hi, Saturation::kScale);
  EXPECT_DOUBLE_EQ(s2.scale, 0.25);
  EXPECT_EQ(s2.f[2], -1.0);
  EXPECT_EQ(s2.flag, Eigen::Vector3i(0, 0, -1));
  const Saturated c2 = marine::Saturate(both, lo, hi, Saturation::kClip);
  EXPECT_EQ(c2.f, Vec({4, -1, -1}));
  EXPECT_EQ(c2.flag, Eigen::Vector3i(1, 0, -1));
}

TEST(StaticAllocator, BlueRovIdentitiesInsideAndOutsideTheLimits) {
  const Thrusters& b = BlueRov();
  const MatrixXd T = b.T;
  const VectorXd w = VectorXd::Ones(8);
  const StaticAllocator scale(T, w, b.lo, b.hi, Saturation::kScale), clip(T, w, b.lo, b.hi, Saturation::kClip);
  const MatrixXd P = marine::WeightedPseudoInverse(T, w);
  std::mt19937 rng(9);
  std::normal_distribution<double> n01(0.0, 1.0);
  int saturated = 0;
  for (int trial = 0; trial < 60; ++trial) {
    VectorXd tau(6);
    for (int k = 0; k < 6; ++k) tau[k] = n01(rng) * (k < 3 ? 30.0 : 3.0);
    const VectorXd f0 = P * tau;
    const double load = Load(f0, b.lo, b.hi);
    const Saturated a = scale.Allocate(tau), c = clip.Allocate(tau);
    for (const Saturated* s : {&a, &c})
      EXPECT_TRUE(((s->f.array() >= b.lo.array()) && (s->f.array() <= b.hi.array())).all());
    if (load <= 1.0) {
      // Feasible: T f = tau exactly, both policies alike.
      EXPECT_LE((T * a.f - tau).cwiseAbs().maxCoeff(), 1e-12 * tau.cwiseAbs().maxCoeff());
      EXPECT_EQ(a.f, c.f);
      continue;
    }
    ++saturated;
    // Scale: T f = a tau, a = 1/load, the most loaded thruster exactly at its limit.
    EXPECT_NEAR(a.scale, 1.0 / load, 1e-14);
    EXPECT_LE((T * a.f - a.scale * tau).cwiseAbs().maxCoeff(), 1e-12 * tau.cwiseAbs().maxCoeff());
    EXPECT_GE(a.flag.cwiseAbs().sum(), 1);
    // Clip: the thrusters within their limits keep the pseudo-inverse values.
    for (int i = 0; i < 8; ++i) {
      if (f0[i] <= b.hi[i] && f0[i] >= b.lo[i]) {
        EXPECT_EQ(c.f[i], f0[i]);
      } else {
        EXPECT_EQ(c.f[i], f0[i] > 0 ? b.hi[i] : b.lo[i]);
        EXPECT_NE(c.flag[i], 0);
      }
    }
  }
  EXPECT_GT(saturated, 10);
  EXPECT_LT(saturated, 55);
}

// ---------------------------------------------------------------- the plugin in a world

std::string World(const std::string& wrench, const std::string& allocator, const std::string& thrusters_extra = "",
                  double duration = 0.05, const std::string& vehicle_extra = "") {
  return testing::AllocationWorld(wrench, allocator, thrusters_extra, duration, vehicle_extra);
}
using testing::BusVector;

const VectorXd kFeasibleTau = Vec({20, -10, 15, 0.5, -0.8, 1.2});

TEST(StaticAllocationPlugin, TheWrenchReachingTheVehicleIsTau) {
  const Thrusters& b = BlueRov();
  const VectorXd f_expected = marine::WeightedPseudoInverse(b.T, VectorXd::Ones(8)) * kFeasibleTau;
  ASSERT_LT(Load(f_expected, b.lo, b.hi), 0.9);
  testing::Built w = testing::BuildWorld(
      World("20 -10 15 0.5 -0.8 1.2", R"(<plugin file="static_allocation"/>)", R"(dynamics="zero_order")"));
  int steps = 0;
  while (w.sim->Step()) {
    // No environment plugins: "wrench" is exactly what the thrusters put on the body.
    const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
    ASSERT_LE((wrench - kFeasibleTau).cwiseAbs().maxCoeff(), 1e-9) << "t " << w.sim->time();
    ASSERT_LE((BusVector(*w.sim, "thruster_thrust", 8) - f_expected).cwiseAbs().maxCoeff(), 1e-9);
    ++steps;
  }
  EXPECT_EQ(steps, 50);
  const auto& m = w.sim->metrics().at("rov").at("static_allocation");
  EXPECT_EQ(m.at("sat_time_any"), 0.0);
  EXPECT_EQ(m.at("min_alloc_scale"), 1.0);
  for (const char* row : {"X", "Y", "Z", "K", "M", "N"}) EXPECT_LT(m.at(std::string("max_alloc_err_") + row), 1e-12) << row;
  EXPECT_EQ(m.count("max_alloc_err"), 0u);  // no metric mixes N and N m
}

TEST(StaticAllocationPlugin, FirstOrderThrustersSettleOnTau) {
  // The URDF's dynamics: first order on the rotor speed, 0.2 s. Thrust goes
  // with n^2, so at t = 0.2 s it is (1 - e^-1)^2 = 39.96 % of the command.
  testing::Built w = testing::BuildWorld(
      World("20 -10 15 0.5 -0.8 1.2", R"(<plugin file="static_allocation"/>)", "", 4.0));
  VectorXd at_tau_c;
  while (w.sim->Step()) {
    if (std::fabs(w.sim->time() - 0.201) < 1e-9) at_tau_c = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
  }
  ASSERT_EQ(at_tau_c.size(), 6);
  const double share = std::pow(1.0 - std::exp(-1.0), 2.0);
  EXPECT_LE((at_tau_c - share * kFeasibleTau).cwiseAbs().maxCoeff(), 1e-9);
  const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
  EXPECT_LE((wrench - kFeasibleTau).cwiseAbs().maxCoeff(), 1e-6);  // 20 time constants
}

TEST(StaticAllocationPlugin, ScaleKeepsTheWrenchDirectionWhenSaturated) {
  const Thrusters& b = BlueRov();
  const VectorXd tau = Vec({60, 20, 0, 0, 0, 10});
  const VectorXd f0 = marine::WeightedPseudoInverse(b.T, VectorXd::Ones(8)) * tau;
  const double load = Load(f0, b.lo, b.hi);
  ASSERT_GT(load, 1.2);
  testing::Built w = testing::BuildWorld(
      World("60 20 0 0 0 10", R"(<plugin file="static_allocation" saturation="scale"/>)", R"(dynamics="zero_order")"));
  while (w.sim->Step()) {
    const VectorXd f = BusVector(*w.sim, "thruster_thrust", 8);
    ASSERT_TRUE(((f.array() >= b.lo.array() - 1e-9) && (f.array() <= b.hi.array() + 1e-9)).all());
    ASSERT_LE((BusVector(*w.sim, FATHOM_SIG_WRENCH, 6) - tau / load).cwiseAbs().maxCoeff(), 1e-9);
  }
  const auto& m = w.sim->metrics().at("rov").at("static_allocation");
  EXPECT_NEAR(m.at("min_alloc_scale"), 1.0 / load, 1e-12);
  EXPECT_NEAR(m.at("sat_time_any"), 0.05, 1.5e-3);
  int saturated = 0;
  for (int i = 0; i < 8; ++i) {
    const bool at_limit = std::fabs(f0[i] / load - (f0[i] > 0 ? b.hi[i] : b.lo[i])) < 1e-9;
    const double t = m.at("sat_time_" + std::to_string(i + 1));
    if (at_limit) EXPECT_NEAR(t, 0.05, 1.5e-3) << i + 1;
    else EXPECT_EQ(t, 0.0) << i + 1;
    saturated += at_limit;
  }
  EXPECT_GE(saturated, 1);
  EXPECT_NEAR(m.at("max_alloc_err_X"), 60.0 * (1.0 - 1.0 / load), 1e-9);
}

TEST(StaticAllocationPlugin, ClipSaturatesEachThrusterAlone) {
  const Thrusters& b = BlueRov();
  const VectorXd tau = Vec({60, 20, 0, 0, 0, 10});
  const VectorXd f0 = marine::WeightedPseudoInverse(b.T, VectorXd::Ones(8)) * tau;
  const VectorXd f_clip = f0.cwiseMax(b.lo).cwiseMin(b.hi);
  testing::Built w = testing::BuildWorld(
      World("60 20 0 0 0 10", R"(<plugin file="static_allocation" saturation="clip"/>)", R"(dynamics="zero_order")"));
  while (w.sim->Step()) {
    ASSERT_LE((BusVector(*w.sim, "thruster_thrust", 8) - f_clip).cwiseAbs().maxCoeff(), 1e-9);
    ASSERT_LE((BusVector(*w.sim, FATHOM_SIG_WRENCH, 6) - b.T * f_clip).cwiseAbs().maxCoeff(), 1e-9);
  }
  // Clipping turns the wrench: it is no longer parallel to tau.
  const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
  const double cosine = wrench.dot(tau) / (wrench.norm() * tau.norm());
  EXPECT_LT(cosine, 0.999);
}

TEST(StaticAllocationPlugin, Planar3DofAllocatesXYNOnly) {
  const Thrusters& b = BlueRov();
  const VectorXd tau3 = Vec({20, 5, 1});
  const MatrixXd T3 = marine::SelectRows(b.T, {0, 1, 5});
  const VectorXd f = marine::WeightedPseudoInverse(T3, VectorXd::Ones(8)) * tau3;
  testing::Built w = testing::BuildWorld(World("20 5 0 0 0 1", R"(<plugin file="static_allocation" rows="X Y N"/>)",
                                               R"(dynamics="zero_order")", 0.05, R"(mode="planar")"));
  while (w.sim->Step()) {
    const VectorXd thrust = BusVector(*w.sim, "thruster_thrust", 8);
    ASSERT_LE((thrust - f).cwiseAbs().maxCoeff(), 1e-9);
    ASSERT_EQ(thrust.tail(4).cwiseAbs().maxCoeff(), 0.0);
    const VectorXd wrench = BusVector(*w.sim, FATHOM_SIG_WRENCH, 6);
    ASSERT_LE(std::fabs(wrench[0] - 20.0) + std::fabs(wrench[1] - 5.0) + std::fabs(wrench[5] - 1.0), 1e-9);
  }
  const std::vector<std::string> cols = w.sim->log_columns(0);
  for (const char* c : {"f_1", "f_8", "sat_1", "sat_8", "alloc_err_X", "alloc_err_Y", "alloc_err_N", "alloc_scale"})
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << c;
  EXPECT_EQ(std::find(cols.begin(), cols.end(), "alloc_err_K"), cols.end());
}

TEST(StaticAllocationPlugin, WarnsOnceAboutAWrenchRowItDoesNotAllocate) {
  ::testing::internal::CaptureStderr();
  testing::Built w = testing::BuildWorld(
      World("20 0 7 0 0 1", R"(<plugin file="static_allocation" rows="X Y N"/>)", R"(dynamics="zero_order")"));
  while (w.sim->Step()) {
  }
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find(R"(tau_Z = 7 is ignored: static_allocation allocates rows="X Y N" only)"), std::string::npos)
      << err;
  EXPECT_EQ(err.find("is ignored", err.find("is ignored") + 1), std::string::npos) << err;  // once
}

std::string ErrorOf(const std::string& xml) {
  try {
    testing::BuildWorld(xml);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(StaticAllocationPlugin, RefusesWhatCannotWork) {
  // No thrusters plugin.
  std::string e = ErrorOf(R"(<world name="w"><vehicle name="rov" model="@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf">
      <plugin file="scripted_wrench"><constant wrench="1 0 0 0 0 0"/></plugin>
      <plugin file="static_allocation"/></vehicle></world>)");
  EXPECT_NE(e.find(R"(add <plugin file="thrusters" command="thrust"/> to this <vehicle>)"), std::string::npos) << e;
  // Thrusters commanded in percent or RPM.
  for (const std::string unit : {"percent", "rpm"}) {
    std::string world = World("1 0 0 0 0 0", R"(<plugin file="static_allocation"/>)");
    world.replace(world.find(R"(command="thrust")"), 16, "command=\"" + unit + "\"");
    e = ErrorOf(world);
    EXPECT_NE(e.find("takes thruster_cmd as command=\"" + unit + "\""), std::string::npos) << e;
    EXPECT_NE(e.find(R"(set command="thrust" on <plugin file="thrusters" .../>)"), std::string::npos) << e;
  }
  // MEDUSA in six rows: rank 5, with the rows to use instead.
  e = ErrorOf(R"(<world name="w"><vehicle name="m" model="@MODELS@/medusa/medusa.urdf">
      <plugin file="thrusters" command="thrust"/>
      <plugin file="scripted_wrench"><constant wrench="1 0 0 0 0 0"/></plugin>
      <plugin file="static_allocation"/></vehicle></world>)");
  EXPECT_NE(e.find("rank 5"), std::string::npos) << e;
  EXPECT_NE(e.find(R"(rows="X Y Z K N")"), std::string::npos) << e;
  EXPECT_NE(e.find("rows"), std::string::npos) << e;
  // Two allocators.
  e = ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="static_allocation"/><plugin file="qp_allocation"/>)"));
  EXPECT_NE(e.find("already has an allocator"), std::string::npos) << e;
  // Bad parameters.
  e = ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="static_allocation" saturation="wrap"/>)"));
  EXPECT_NE(e.find("expected scale or clip, got 'wrap'"), std::string::npos) << e;
  e = ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="static_allocation" W="1 1 1"/>)"));
  EXPECT_NE(e.find("expected 1 value or 8 (one per thruster), got 3"), std::string::npos) << e;
  e = ErrorOf(World("1 0 0 0 0 0", R"(<plugin file="static_allocation" W="1 1 1 1 0 1 1 1"/>)"));
  EXPECT_NE(e.find("thruster weights must be > 0"), std::string::npos) << e;
}

TEST(StaticAllocationPlugin, WeightsShiftTheLoad) {
  // Pure heave: the four vertical thrusters share it. Z, K and M leave them
  // one free direction (f5 - f6 - f7 + f8), which W uses to unload T5, four
  // times as expensive as the others; T f = tau still holds exactly.
  const Thrusters& b = BlueRov();
  const VectorXd w = Vec({1, 1, 1, 1, 4, 1, 1, 1});
  const VectorXd f = marine::WeightedPseudoInverse(b.T, w) * Vec({0, 0, -20, 0, 0, 0});
  testing::Built sim = testing::BuildWorld(World("0 0 -20 0 0 0", R"(<plugin file="static_allocation" W="1 1 1 1 4 1 1 1"/>)",
                                                 R"(dynamics="zero_order")"));
  while (sim.sim->Step()) {
  }
  const VectorXd thrust = BusVector(*sim.sim, "thruster_thrust", 8);
  EXPECT_LE((thrust - f).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LE((b.T * thrust - Vec({0, 0, -20, 0, 0, 0})).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(thrust[4], 5.0 - 0.5);  // unweighted, each vertical gives 5 N
}

}  // namespace
}  // namespace fathom
