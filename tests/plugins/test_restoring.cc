// Restoring forces: submerged volumes and centroids of every shape against
// hand calculations and independent quadrature, the fully submerged wrench
// against Fossen's g(eta), and floating and surfacing vehicles over their
// whole trajectories (energy, rates, MEDUSA's roll and pitch periods against
// the linear hydrostatics).
#include <gtest/gtest.h>

#include <fathom/math/fossen.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "plugins/restoring/restoring_model.h"
#include "support/world_fixture.h"

namespace fathom {
namespace {

using restoring::BodyShape;
using restoring::MakeBox;
using restoring::SubmergedPart;
using restoring::SubmergedSphere;
using restoring::Transformed;

Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> a(-M_PI, M_PI), b(-1.2, 1.2);
  return math::Rzyx(a(rng), b(rng), a(rng));
}

// Midpoint quadrature over the shape's own frame: independent of the clipping.
template <class Inside>
restoring::VolumeCentroid Quadrature(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int n,
                                     const Eigen::Matrix3d& R, const Eigen::Vector3d& t, double z_s,
                                     Inside inside) {
  const Eigen::Vector3d h = (hi - lo) / n;
  const double dv = h.prod();
  restoring::VolumeCentroid out;
  Eigen::Vector3d m = Eigen::Vector3d::Zero();
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d q = lo + Eigen::Vector3d((i + 0.5) * h.x(), (j + 0.5) * h.y(), (k + 0.5) * h.z());
        if (!inside(q)) continue;
        const Eigen::Vector3d w = R * q + t;
        if (w.z() < z_s) continue;
        out.volume += dv;
        m += dv * w;
      }
  if (out.volume > 0) out.centroid = m / out.volume;
  return out;
}

TEST(SubmergedVolume, BoxFullyAndHalfSubmergedIsExact) {
  const Eigen::Vector3d size(1, 2, 3);
  const auto box = MakeBox(size);
  const auto full = SubmergedPart(Transformed(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 2, 10)), 0.0);
  EXPECT_NEAR(full.volume, 6.0, 1e-12);
  EXPECT_NEAR((full.centroid - Eigen::Vector3d(1, 2, 10)).norm(), 0.0, 1e-12);
  const auto half = SubmergedPart(Transformed(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, 0)), 0.0);
  EXPECT_NEAR(half.volume, 3.0, 1e-12);
  EXPECT_NEAR(half.centroid.z(), 0.75, 1e-12);  // centroid of the lower half (NED: below is +z)
  const auto dry = SubmergedPart(Transformed(box, Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -2)), 0.0);
  EXPECT_EQ(dry.volume, 0.0);
}

TEST(SubmergedVolume, TiltedBoxMatchesQuadrature) {
  std::mt19937_64 rng(5);
  const Eigen::Vector3d size(0.457, 0.575, 0.254);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d t(0.3, -0.2, std::uniform_real_distribution<double>(-0.2, 0.2)(rng));
    const auto exact = SubmergedPart(Transformed(MakeBox(size), R, t), 0.0);
    const auto quad = Quadrature(-0.5 * size, 0.5 * size, 120, R, t, 0.0, [](const Eigen::Vector3d&) { return true; });
    EXPECT_NEAR(exact.volume, quad.volume, 2e-3 * size.prod()) << trial;
    if (quad.volume > 0.05 * size.prod())
      EXPECT_NEAR((exact.centroid - quad.centroid).norm(), 0.0, 3e-3) << trial;
  }
}

TEST(SubmergedVolume, SphereCapMatchesQuadrature) {
  const double r = 0.3;
  for (double zc : {-0.4, -0.2, 0.0, 0.1, 0.25, 0.5}) {
    const auto cap = SubmergedSphere(Eigen::Vector3d(1, 1, zc), r, 0.0);
    const auto quad = Quadrature(Eigen::Vector3d::Constant(-r), Eigen::Vector3d::Constant(r), 120,
                                 Eigen::Matrix3d::Identity(), Eigen::Vector3d(1, 1, zc), 0.0,
                                 [r](const Eigen::Vector3d& q) { return q.norm() <= r; });
    EXPECT_NEAR(cap.volume, quad.volume, 2e-3 * (4.0 / 3.0) * M_PI * r * r * r) << zc;
    if (quad.volume > 1e-3) EXPECT_NEAR(cap.centroid.z(), quad.centroid.z(), 3e-3) << zc;
  }
  EXPECT_NEAR(SubmergedSphere(Eigen::Vector3d(0, 0, 1), r, 0.0).volume, 4.0 / 3.0 * M_PI * r * r * r, 1e-15);
}

// ---- Hand calculations -------------------------------------------------------
// Every shape against closed forms worked out independently of the plugin's
// geometry, at several drafts and attitudes: volume to 1e-9 relative, centroid
// to 1e-9 of the shape's size (its circumradius).

constexpr double kRel = 1e-9;

void ExpectMatches(const restoring::VolumeCentroid& got, const restoring::VolumeCentroid& want, double size,
                   const std::string& what) {
  EXPECT_NEAR(got.volume, want.volume, kRel * std::max(want.volume, 1e-300)) << what;
  EXPECT_LT((got.centroid - want.centroid).norm(), kRel * size) << what << "\n got " << got.centroid.transpose()
                                                                  << "\nwant " << want.centroid.transpose();
}

// A box of extents `a` (its frame, centred) posed by R, c, cut by the plane
// z = z_s, z down, water z >= z_s: the closed form of
// int_box [m.x <= D] (1, x) dx over the box [0, a1] x [0, a2] x [0, a3]
// (inclusion-exclusion over the 8 corners of the antiderivatives of
// (D - m.x)_+^k / k!, all m_i > 0 after reflecting axes):
//   V   = sum_v (-1)^|v| phi3(m.v) / (m1 m2 m3)
//   M_1 = sum_v (-1)^|v| phi4(m.v) / (m1^2 m2 m3) - a1 sum_{v1 = 1} (-1)^(v2+v3) phi3(m.v) / (m1 m2 m3)
// Needs |m_i| not small (each is a divisor): attitudes are chosen so.
restoring::VolumeCentroid BoxClosedForm(const Eigen::Vector3d& a, const Eigen::Matrix3d& R, const Eigen::Vector3d& c,
                                        double z_s) {
  // Corner-based coordinates y = x_box + a/2: point = c + R (y - a/2).
  // Wet: (c + R (y - a/2)).z >= z_s  <=>  m.y <= D with m = -R.row(2), D = c.z - z_s - R.row(2) a/2.
  Eigen::Vector3d m = -R.row(2).transpose();
  double D = c.z() - z_s - R.row(2).dot(0.5 * a);
  Eigen::Vector3d flip = Eigen::Vector3d::Ones();  // y_i = a_i - y'_i where flipped
  for (int i = 0; i < 3; ++i)
    if (m[i] < 0) {
      D -= m[i] * a[i];
      m[i] = -m[i];
      flip[i] = -1;
    }
  const auto phi = [&](double s, int k) {
    const double x = std::max(0.0, D - s);
    return std::pow(x, k) / (k == 3 ? 6.0 : 24.0);
  };
  double V = 0;
  Eigen::Vector3d M = Eigen::Vector3d::Zero();
  const double mp = m.prod();
  for (int v = 0; v < 8; ++v) {
    const Eigen::Vector3d b(v & 1, (v >> 1) & 1, (v >> 2) & 1);
    const double sign = (b.sum() == 1 || b.sum() == 3) ? -1 : 1;
    const double s = m.dot(b.cwiseProduct(a));
    V += sign * phi(s, 3) / mp;
    for (int i = 0; i < 3; ++i) {
      M[i] += sign * phi(s, 4) / (mp * m[i]);
      if (b[i] == 1) M[i] -= a[i] * (-sign) * phi(s, 3) / mp;  // (-1)^(others) = -(-1)^|v| when b_i = 1
    }
  }
  restoring::VolumeCentroid out;
  out.volume = V;
  if (V <= 0) return out;
  Eigen::Vector3d y = M / V;  // centroid, reflected corner coordinates
  for (int i = 0; i < 3; ++i)
    if (flip[i] < 0) y[i] = a[i] - y[i];
  out.centroid = c + R * (y - 0.5 * a);
  return out;
}

// The same box as the plugin sees it, in the frame of the plane.
restoring::VolumeCentroid PluginBox(const Eigen::Vector3d& a, const Eigen::Matrix3d& R, const Eigen::Vector3d& c,
                                    double z_s) {
  return SubmergedPart(Transformed(MakeBox(a), R, c), z_s);
}

TEST(HandCalculation, LevelBoxAtEveryDraft) {
  const Eigen::Vector3d a(0.457, 0.575, 0.254), c(0.3, -0.2, 0.0);
  for (double yaw : {0.0, 0.4, -2.0}) {
    const Eigen::Matrix3d R = math::Rzyx(0, 0, yaw);  // yaw keeps it level
    for (double f : {0.01, 0.1, 0.25, 0.5, 0.77, 0.999}) {
      // Draft f * height: the centre is f h - h/2 above... the plane z_s is above the bottom by f h.
      const double z_s = c.z() + 0.5 * a.z() - f * a.z();
      restoring::VolumeCentroid want;
      want.volume = a.x() * a.y() * f * a.z();
      want.centroid = c + Eigen::Vector3d(0, 0, 0.5 * a.z() - 0.5 * f * a.z());
      ExpectMatches(PluginBox(a, R, c, z_s), want, 0.5 * a.norm(), "yaw " + std::to_string(yaw) + " f " + std::to_string(f));
    }
  }
}

TEST(HandCalculation, BoxCornerTetrahedronAndItsComplement) {
  // The plane cuts off one corner only: the wet part is the tetrahedron of
  // the deepest corner P and the three points P + t_i e_i (e_i the edges from
  // P, t_i where the plane crosses them): V = t1 t2 t3 / 6, centroid
  // P + (t1 e1 + t2 e2 + t3 e3) / 4. Cut just below the shallowest corner:
  // the complement.
  std::mt19937_64 rng(3);
  const Eigen::Vector3d a(0.4, 0.7, 0.3), c(-0.1, 0.2, 1.5);
  int tried = 0;
  for (int trial = 0; trial < 200 && tried < 12; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    // Deepest corner and its three edges.
    Eigen::Vector3d P = c;
    Eigen::Matrix3d E;
    for (int i = 0; i < 3; ++i) {
      const double s = R(2, i) >= 0 ? 1 : -1;  // towards +z along axis i
      P += s * 0.5 * a[i] * R.col(i);
      E.col(i) = -s * a[i] * R.col(i);  // edge from P, full length
    }
    // Above P by 0.6 of the nearest neighbour's height: below the other three corners.
    const double depth = 0.6 * std::min({-E(2, 0), -E(2, 1), -E(2, 2)});
    if (depth <= 1e-3) continue;
    ++tried;
    const double z_s = P.z() - depth;
    restoring::VolumeCentroid want;
    Eigen::Vector3d t;
    for (int i = 0; i < 3; ++i) t[i] = depth / -E(2, i);  // fraction of edge i below the plane
    want.volume = t.prod() * a.prod() / 6.0;  // |det(t1 E1, t2 E2, t3 E3)| / 6
    want.centroid = P + (t[0] * E.col(0) + t[1] * E.col(1) + t[2] * E.col(2)) / 4.0;
    ExpectMatches(PluginBox(a, R, c, z_s), want, 0.5 * a.norm(), "corner " + std::to_string(trial));
    ExpectMatches(PluginBox(a, R, c, z_s), BoxClosedForm(a, R, c, z_s), 0.5 * a.norm(), "closed form");
    // Complement: mirror the plane through the centre, the wet part is all but the mirrored corner.
    const double z_m = 2 * c.z() - z_s;
    const Eigen::Vector3d Q = 2 * c - P;  // shallowest corner
    const Eigen::Vector3d cq = Q - (want.centroid - P);
    restoring::VolumeCentroid rest;
    rest.volume = a.prod() - want.volume;
    rest.centroid = (a.prod() * c - want.volume * cq) / rest.volume;
    ExpectMatches(PluginBox(a, R, c, z_m), rest, 0.5 * a.norm(), "complement " + std::to_string(trial));
  }
  EXPECT_GE(tried, 10);
}

TEST(HandCalculation, TiltedBoxClosedFormAtManyDraftsAndAttitudes) {
  std::mt19937_64 rng(17);
  const Eigen::Vector3d a(0.457, 0.575, 0.254), c(2.0, -1.0, 3.0);
  int tried = 0;
  for (int trial = 0; trial < 400 && tried < 60; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    if (R.row(2).cwiseAbs().minCoeff() < 0.25) continue;  // the closed form divides by these
    ++tried;
    const double reach = 0.5 * R.row(2).cwiseAbs().dot(a);
    for (double f : {-0.95, -0.6, -0.2, 0.0, 0.3, 0.7, 0.97}) {
      const double z_s = c.z() + f * reach;
      ExpectMatches(PluginBox(a, R, c, z_s), BoxClosedForm(a, R, c, z_s), 0.5 * a.norm(),
                    "trial " + std::to_string(trial) + " f " + std::to_string(f));
    }
  }
  EXPECT_GE(tried, 50);
}

// Sphere: slices of area pi (r^2 - u^2), u down from the centre, wet for u >= u0.
TEST(HandCalculation, SphereCapsAtEveryDraft) {
  const double r = 0.3;
  const Eigen::Vector3d body(0.1, -0.2, 0.15);  // centre in body FRD
  std::mt19937_64 rng(8);
  for (int k = 0; k < 5; ++k) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    const Eigen::Vector3d p(3, 4, 7);
    const Eigen::Vector3d c = p + R * body;
    for (double u0 : {-0.999 * r, -0.5 * r, -0.1 * r, 0.0, 0.3 * r, 0.8 * r, 0.99 * r}) {
      const auto prim = [&](double u, int k) { return k == 0 ? r * r * u - u * u * u / 3 : r * r * u * u / 2 - u * u * u * u / 4; };
      restoring::VolumeCentroid want;
      want.volume = M_PI * (prim(r, 0) - prim(u0, 0));
      want.centroid = c + Eigen::Vector3d(0, 0, M_PI * (prim(r, 1) - prim(u0, 1)) / want.volume);
      const double z_s = c.z() + u0;
      ExpectMatches(SubmergedSphere(c, r, z_s), want, r, "u0 " + std::to_string(u0));
      // Through the plugin's body-relative path.
      const auto shape = restoring::SphereShape(body, r);
      auto got = restoring::SubmergedShape(shape, restoring::FullShapeVolume(shape), R, z_s - p.z());
      got.centroid = p + R * got.centroid;
      ExpectMatches(got, want, r, "body u0 " + std::to_string(u0));
    }
  }
}

// Cylinder (radius r, length L, centre c, unit axis a), water z >= z_s.
struct Cyl {
  double r, L;
  Eigen::Vector3d c, a;
  restoring::VolumeCentroid Plugin(double z_s) const { return restoring::SubmergedCylinder(c, a, r, L, z_s); }
  double Size() const { return std::hypot(r, 0.5 * L); }
};

TEST(HandCalculation, VerticalCylinderAtEveryDraft) {
  // Wet length l of the axis: V = pi r^2 l, centroid on the axis at the middle of the wet part.
  const Cyl cy{0.07, 1.0, Eigen::Vector3d(0.2, 0.1, 2.0), Eigen::Vector3d(0, 0, 1)};
  for (double sign : {1.0, -1.0})
    for (double l : {0.001, 0.2, 0.5, 0.9, 0.9999}) {
      Cyl c = cy;
      c.a *= sign;
      const double z_s = c.c.z() + 0.5 * c.L - l;
      restoring::VolumeCentroid want{M_PI * c.r * c.r * l, c.c + Eigen::Vector3d(0, 0, 0.5 * c.L - 0.5 * l)};
      ExpectMatches(c.Plugin(z_s), want, c.Size(), "l " + std::to_string(l));
    }
}

TEST(HandCalculation, HorizontalCylinderAtEveryDraft) {
  // The surface at depth s below the axis (s < 0: above it): the wet part is the circular
  // segment beyond the chord at distance s from the centre,
  //   A = r^2 acos(s / r) - s sqrt(r^2 - s^2),  centroid (2/3) (r^2 - s^2)^(3/2) / A below the axis.
  for (double yaw : {0.0, 0.7, M_PI / 2}) {
    const Eigen::Vector3d a(std::cos(yaw), std::sin(yaw), 0);
    const Cyl cy{0.07, 1.0, Eigen::Vector3d(5, -3, 0.0), a};
    for (double s0 : {-0.999, -0.6, -0.2, 0.0, 0.25, 0.4557, 0.9, 0.999}) {
      const double s = s0 * cy.r, r = cy.r;
      const double A = r * r * std::acos(s / r) - s * std::sqrt(r * r - s * s);
      const double ybar = 2.0 / 3.0 * std::pow(r * r - s * s, 1.5) / A;
      restoring::VolumeCentroid want{A * cy.L, cy.c + Eigen::Vector3d(0, 0, ybar)};
      ExpectMatches(cy.Plugin(cy.c.z() + s), want, cy.Size(), "yaw " + std::to_string(yaw) + " s0 " + std::to_string(s0));
    }
  }
}

// The plane crosses the wall only (both end caps whole, one wet, one dry).
// With t along the axis (pointing down, a_z > 0), s across it in the
// vertical plane of the axis (w, downward), sigma = sqrt(1 - a_z^2) and the
// axis crossing the plane at t*: the wet part of the strip at s is
// t in [t* - s sigma / a_z, L/2], so with int w = pi r^2, int s w = 0,
// int s^2 w = pi r^4 / 4 (w(s) = 2 sqrt(r^2 - s^2)):
//   V = pi r^2 (L/2 - t*),  M_s = (sigma / a_z) pi r^4 / 4,
//   M_t = (1/2) [pi r^2 (L^2/4 - t*^2) - (sigma / a_z)^2 pi r^4 / 4].
TEST(HandCalculation, ObliqueCylinderCutThroughTheWall) {
  const double r = 0.07, L = 1.0;
  for (double tilt : {0.15, 0.3, 0.8, 1.2, 1.5}) {  // axis angle from the horizontal
    for (double yaw : {0.0, 2.1}) {
      const Eigen::Vector3d a(std::cos(tilt) * std::cos(yaw), std::cos(tilt) * std::sin(yaw), std::sin(tilt));
      const double az = a.z(), sigma = std::cos(tilt);
      const double tmax = 0.5 * L - r * sigma / az;  // |t*| below this keeps both caps whole
      if (tmax <= 0) continue;
      for (double f : {-0.9, -0.3, 0.0, 0.5, 0.95}) {
        const double ts = f * tmax;
        const Cyl cy{r, L, Eigen::Vector3d(1, 2, 3), a};
        const double z_s = cy.c.z() + ts * az;  // the axis point at t* is on the plane
        const double V = M_PI * r * r * (0.5 * L - ts);
        const double Ms = sigma / az * M_PI * std::pow(r, 4) / 4;
        const double Mt = 0.5 * (M_PI * r * r * (0.25 * L * L - ts * ts) - std::pow(sigma / az, 2) * M_PI * std::pow(r, 4) / 4);
        const Eigen::Vector3d w = (Eigen::Vector3d::UnitZ() - az * a).normalized();
        restoring::VolumeCentroid want{V, cy.c + (Mt * a + Ms * w) / V};
        ExpectMatches(cy.Plugin(z_s), want, cy.Size(), "tilt " + std::to_string(tilt) + " f " + std::to_string(f));
        // The same cylinder with its axis given the other way round.
        Cyl flipped = cy;
        flipped.a = -a;
        ExpectMatches(flipped.Plugin(z_s), want, cy.Size(), "flipped");
      }
    }
  }
}

// The plane through a diameter of the wet end cap, rising to height H along
// the wall (the ungula, a cylindrical wedge): V = (2/3) r^2 H, centroid 3 pi r / 16
// from the diameter towards the wet side across the cap and 3 pi H / 32 from the cap along the axis.
TEST(HandCalculation, CylinderWedgeThroughAnEndCap) {
  const double r = 0.07, L = 1.0;
  std::mt19937_64 rng(21);
  for (double H : {0.01, 0.07, 0.3, 0.99}) {
    for (int k = 0; k < 3; ++k) {
      // Cylinder frame (x, y, t): the wedge is x >= 0, L/2 - (H/r) x <= t <= L/2; the water is
      // above the plane (H/r) x + t = L/2 on the side of the cap t = L/2: its normal, pointing
      // into the water, is n = (H/r, 0, 1) / |.|. Pose the cylinder so n is NED down, any yaw.
      const Eigen::Vector3d n = Eigen::Vector3d(H / r, 0, 1).normalized();
      const Eigen::Vector3d ex = Eigen::Vector3d::UnitX(), ez = Eigen::Vector3d::UnitZ();
      // R_cyl->NED maps n to ez; build it from an orthonormal frame around n, then a random yaw.
      const Eigen::Vector3d u = (ex - ex.dot(n) * n).normalized(), v = n.cross(u);
      Eigen::Matrix3d to_nu;  // rows: cylinder vectors -> (u, v, n) components
      to_nu.row(0) = u.transpose();
      to_nu.row(1) = v.transpose();
      to_nu.row(2) = n.transpose();
      const double yaw = std::uniform_real_distribution<double>(-M_PI, M_PI)(rng);
      const Eigen::Matrix3d R = math::Rzyx(0, 0, yaw) * to_nu;
      ASSERT_LT((R.transpose() * ez - n).norm(), 1e-15);
      const Eigen::Vector3d c(0.5, -1.5, 4.0);
      // The plane passes through the cap centre (0, 0, L/2): z_s is its depth.
      const double z_s = (c + R * Eigen::Vector3d(0, 0, 0.5 * L)).z();
      restoring::VolumeCentroid want{2.0 / 3.0 * r * r * H,
                                     c + R * Eigen::Vector3d(3 * M_PI * r / 16, 0, 0.5 * L - 3 * M_PI * H / 32)};
      const Cyl cy{r, L, c, R.col(2)};
      ExpectMatches(cy.Plugin(z_s), want, cy.Size(), "H " + std::to_string(H));
      // Its complement: the rest of the cylinder, with the water on the other side
      // of the mirrored plane (point symmetry of the cylinder about its centre).
      const double z_m = 2 * c.z() - z_s;
      restoring::VolumeCentroid rest;
      const double Vc = M_PI * r * r * L;
      rest.volume = Vc - want.volume;
      rest.centroid = (Vc * c - want.volume * (2 * c - want.centroid)) / rest.volume;
      ExpectMatches(cy.Plugin(z_m), rest, cy.Size(), "complement H " + std::to_string(H));
    }
  }
}

// Any attitude and draft, end caps crossed or not: slices perpendicular to
// the axis are discs cut by a chord at s0(t) = -(delta + a_z t) / sigma, each
// a circular segment (area and centroid in closed form), integrated over t
// by tanh-sinh quadrature split where the chord leaves the disc. Independent
// of the plugin's strips-along-the-axis parametrisation.
restoring::VolumeCentroid CylinderBySlices(const Cyl& cy, double z_s) {
  const double r = cy.r, h = 0.5 * cy.L;
  Eigen::Vector3d a = cy.a.z() < 0 ? Eigen::Vector3d(-cy.a) : cy.a;
  const double az = a.z(), sigma = std::sqrt(a.x() * a.x() + a.y() * a.y()), delta = cy.c.z() - z_s;
  const Eigen::Vector3d w = (Eigen::Vector3d::UnitZ() - az * a) / sigma;
  const auto s0 = [&](double t) { return -(delta + az * t) / sigma; };
  const auto seg = [&](double t, int k) {  // k = 0: area, 1: first moment along w
    const double s = std::clamp(s0(t), -r, r);
    if (k == 0) return r * r * std::acos(s / r) - s * std::sqrt(r * r - s * s);
    return 2.0 / 3.0 * std::pow(r * r - s * s, 1.5);
  };
  // Breakpoints where s0 = +-r, inside [-h, h].
  std::vector<double> br = {-h, h};
  for (double sr : {-r, r}) {
    const double t = (-sigma * sr - delta) / az;
    if (t > -h && t < h) br.push_back(t);
  }
  std::sort(br.begin(), br.end());
  double V = 0, Mt = 0, Ms = 0;
  for (size_t i = 0; i + 1 < br.size(); ++i) {
    const double lo = br[i], hi = br[i + 1], half = 0.5 * (hi - lo);
    const double step = 1.0 / 64;
    for (int j = -256; j <= 256; ++j) {
      const double u = j * step, q = M_PI / 2 * std::sinh(u);
      const double om = 2.0 / (std::exp(2 * std::abs(q)) + 1);  // 1 - |x|
      const double wgt = step * M_PI / 2 * std::cosh(u) / std::pow(std::cosh(q), 2) * half;
      const double t = q >= 0 ? hi - half * om : lo + half * om;
      const double A = seg(t, 0);
      V += wgt * A;
      Mt += wgt * A * t;
      Ms += wgt * seg(t, 1);
    }
  }
  restoring::VolumeCentroid out;
  out.volume = V;
  if (V > 0) out.centroid = cy.c + (Mt * a + Ms * w) / V;
  return out;
}

TEST(HandCalculation, CylinderAtAnyAttitudeMatchesSlicesAcrossTheAxis) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (int trial = 0; trial < 40; ++trial) {
    Eigen::Vector3d a(uni(rng), uni(rng), uni(rng));
    a.normalize();
    if (std::abs(a.z()) < 0.02 || std::abs(a.z()) > 0.999) continue;  // the slices divide by both
    const Cyl cy{0.07 + 0.1 * std::abs(uni(rng)), 0.2 + std::abs(uni(rng)), Eigen::Vector3d(uni(rng), uni(rng), 10), a};
    const double reach = 0.5 * cy.L * std::abs(a.z()) + cy.r * std::hypot(a.x(), a.y());
    for (double f : {-0.97, -0.7, -0.3, 0.0, 0.2, 0.6, 0.93}) {
      const double z_s = cy.c.z() + f * reach;
      ExpectMatches(cy.Plugin(z_s), CylinderBySlices(cy, z_s), cy.Size(),
                    "trial " + std::to_string(trial) + " f " + std::to_string(f));
    }
  }
}

TEST(HandCalculation, NearlyHorizontalAndNearlyVerticalCylindersLoseNothing) {
  // MEDUSA's hulls are rpy = (0, 1.5707963, 0): 2.7e-8 rad from horizontal.
  const double r = 0.07, L = 1.0;
  for (double eps : {1e-15, 1e-12, 2.7e-8, 1e-5, 1e-3}) {
    const Cyl cy{r, L, Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d(std::cos(eps), 0, std::sin(eps))};
    for (double s : {-0.069, -0.03, 0.0, 0.0319, 0.06, 0.0699})
      ExpectMatches(cy.Plugin(cy.c.z() - s), CylinderBySlices(cy, cy.c.z() - s), cy.Size(),
                    "tilt " + std::to_string(eps) + " s " + std::to_string(s));
  }
  // Nearly vertical: the vertical sub-cylinder, moved by the tilt (r eps at most).
  for (double eps : {1e-15, 1e-12, 1e-8}) {
    const Cyl cy{r, L, Eigen::Vector3d(0, 0, 0.25), Eigen::Vector3d(std::sin(eps), 0, std::cos(eps))};
    for (double l : {0.1, 0.5, 0.9}) {
      const auto got = cy.Plugin(cy.c.z() + 0.5 * L - l);
      EXPECT_NEAR(got.volume, M_PI * r * r * l, 1e-9 * M_PI * r * r * l + M_PI * r * r * 2 * r * eps);
      EXPECT_NEAR(got.centroid.z() - cy.c.z(), 0.5 * L - 0.5 * l, 1e-9 * cy.Size() + r * eps);
    }
  }
}

// Meshes: the host gives vertices (here as assimp gives a box: 24, each
// corner once per face) and the plugin uses their convex hull.
std::vector<Eigen::Vector3d> BoxMeshVertices(const Eigen::Vector3d& a) {
  std::vector<Eigen::Vector3d> v;
  for (int face = 0; face < 6; ++face)
    for (int k = 0; k < 4; ++k) {
      Eigen::Vector3d q;
      const int axis = face / 2;
      q[axis] = (face % 2 ? 0.5 : -0.5) * a[axis];
      q[(axis + 1) % 3] = (k & 1 ? 0.5 : -0.5) * a[(axis + 1) % 3];
      q[(axis + 2) % 3] = (k & 2 ? 0.5 : -0.5) * a[(axis + 2) % 3];
      v.push_back(q);
    }
  return v;
}

TEST(HandCalculation, BoxGivenAsAMesh) {
  const Eigen::Vector3d a(0.457, 0.575, 0.254);
  std::mt19937_64 rng(4);
  const Eigen::Matrix3d Rs = RandomRotation(rng);  // shape frame -> body
  const Eigen::Vector3d ts(0.05, -0.02, 0.1);
  restoring::BodyShape mesh;
  ASSERT_EQ(restoring::MeshShape(BoxMeshVertices(a), {}, Rs, ts, &mesh), restoring::MeshFit::kConvexHull);
  EXPECT_EQ(mesh.poly.vertices.size(), 8u);
  const auto full = restoring::FullShapeVolume(mesh);
  EXPECT_NEAR(full.volume, a.prod(), kRel * a.prod());
  EXPECT_LT((full.centroid - ts).norm(), kRel * a.norm());
  int tried = 0;
  for (int trial = 0; trial < 300 && tried < 20; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);  // body -> NED
    const Eigen::Matrix3d Rb = R * Rs;              // box frame -> NED
    if (Rb.row(2).cwiseAbs().minCoeff() < 0.25) continue;
    ++tried;
    const Eigen::Vector3d p(10, -20, 5);
    const double reach = 0.5 * Rb.row(2).cwiseAbs().dot(a);
    for (double f : {-0.9, -0.4, 0.0, 0.5, 0.9}) {
      const Eigen::Vector3d c = p + R * ts;
      const double z_s = c.z() + f * reach;
      auto got = restoring::SubmergedShape(mesh, full, R, z_s - p.z());
      got.centroid = p + R * got.centroid;
      ExpectMatches(got, BoxClosedForm(a, Rb, c, z_s), 0.5 * a.norm(), "mesh box f " + std::to_string(f));
    }
  }
  EXPECT_GE(tried, 15);
}

TEST(HandCalculation, TetrahedronGivenAsAMesh) {
  // Cut off one vertex P: the wet part is the tetrahedron of P and the points
  // P + t_i (Q_i - P) where the plane crosses its edges, V = t1 t2 t3 V_full,
  // centroid the mean of those four points. And the complement.
  const std::vector<Eigen::Vector3d> tet = {{0.3, 0.0, -0.1}, {-0.2, 0.25, 0.05}, {-0.1, -0.3, 0.1}, {0.05, 0.02, 0.4}};
  const double Vfull = std::abs((tet[1] - tet[0]).dot((tet[2] - tet[0]).cross(tet[3] - tet[0]))) / 6;
  const Eigen::Vector3d cfull = (tet[0] + tet[1] + tet[2] + tet[3]) / 4;
  restoring::BodyShape mesh;
  ASSERT_EQ(restoring::MeshShape(tet, {}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &mesh),
            restoring::MeshFit::kConvexHull);
  const auto full = restoring::FullShapeVolume(mesh);
  EXPECT_NEAR(full.volume, Vfull, kRel * Vfull);
  std::mt19937_64 rng(6);
  for (int trial = 0; trial < 12; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    std::vector<Eigen::Vector3d> w;
    for (const auto& q : tet) w.push_back(R * q);
    std::vector<int> order = {0, 1, 2, 3};
    std::sort(order.begin(), order.end(), [&](int i, int j) { return w[i].z() > w[j].z(); });  // deepest first
    const Eigen::Vector3d P = w[order[0]];
    for (double g : {0.2, 0.7, 0.99}) {
      const double z_s = P.z() - g * (P.z() - w[order[1]].z());  // between the deepest and the next
      Eigen::Vector3d sum = P;
      double prod = 1;
      for (int k = 1; k < 4; ++k) {
        const Eigen::Vector3d Q = w[order[k]];
        const double t = (P.z() - z_s) / (P.z() - Q.z());
        prod *= t;
        sum += P + t * (Q - P);
      }
      restoring::VolumeCentroid want{prod * Vfull, sum / 4};
      auto got = restoring::SubmergedShape(mesh, full, R, z_s);
      got.centroid = R * got.centroid;
      ExpectMatches(got, want, 0.4, "tet " + std::to_string(trial) + " g " + std::to_string(g));
      // The shallowest vertex S cut off instead: the dry part is that small
      // tetrahedron, the wet part the rest.
      const Eigen::Vector3d S = w[order[3]];
      const double z_d = S.z() + g * (w[order[2]].z() - S.z());
      Eigen::Vector3d dsum = S;
      double dprod = 1;
      for (int k = 0; k < 3; ++k) {
        const Eigen::Vector3d Q = w[order[k]];
        const double t = (z_d - S.z()) / (Q.z() - S.z());
        dprod *= t;
        dsum += S + t * (Q - S);
      }
      restoring::VolumeCentroid rest{Vfull * (1 - dprod), Eigen::Vector3d::Zero()};
      rest.centroid = (Vfull * R * cfull - dprod * Vfull * dsum / 4) / rest.volume;
      auto other = restoring::SubmergedShape(mesh, full, R, z_d);
      other.centroid = R * other.centroid;
      ExpectMatches(other, rest, 0.4, "tet complement " + std::to_string(trial));
    }
  }
}

TEST(HandCalculation, ClosedConcaveMeshIsExactAndItsHullIsTheHull) {
  // An L-shaped prism, the union of the boxes [0,2]x[0,1]x[0,1] and [0,1]x[1,2]x[0,1],
  // as 20 outward triangles. Level at draft d: V = 3 d, centroid the union's.
  const std::vector<Eigen::Vector2d> outline = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};  // counter-clockwise
  std::vector<Eigen::Vector3d> V;
  for (int z = 0; z < 2; ++z)
    for (const auto& q : outline) V.emplace_back(q.x(), q.y(), z);
  const int n = 6;
  std::vector<int> tris;
  // End faces: a fan from (0, 0), which sees every vertex of the L.
  const std::vector<std::array<int, 3>> cap = {{0, 1, 2}, {0, 2, 3}, {0, 3, 4}, {0, 4, 5}};
  for (const auto& t : cap) tris.insert(tris.end(), {t[0], t[2], t[1]});          // z = 0, normal -z
  for (const auto& t : cap) tris.insert(tris.end(), {n + t[0], n + t[1], n + t[2]});  // z = 1, normal +z
  for (int i = 0; i < n; ++i) {
    const int j = (i + 1) % n;
    tris.insert(tris.end(), {i, j, n + j, i, n + j, n + i});
  }
  restoring::BodyShape mesh, hull;
  ASSERT_EQ(restoring::MeshShape(V, tris, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &mesh),
            restoring::MeshFit::kClosedMesh);
  ASSERT_EQ(restoring::MeshShape(V, {}, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), &hull),
            restoring::MeshFit::kConvexHull);
  const auto full = restoring::FullShapeVolume(mesh);
  EXPECT_NEAR(full.volume, 3.0, 3 * kRel);
  EXPECT_LT((full.centroid - Eigen::Vector3d(5.0 / 6, 5.0 / 6, 0.5)).norm(), kRel);
  EXPECT_NEAR(restoring::FullShapeVolume(hull).volume, 3.5, 3.5 * kRel);  // the hull fills the notch
  for (double d : {0.1, 0.5, 0.93}) {
    restoring::VolumeCentroid want{3 * d, Eigen::Vector3d(5.0 / 6, 5.0 / 6, 1 - 0.5 * d)};
    ExpectMatches(restoring::SubmergedShape(mesh, full, Eigen::Matrix3d::Identity(), 1 - d), want, 1.5,
                  "L draft " + std::to_string(d));
  }
  // Tilted: the L is the union of two boxes, and each box's closed form adds.
  std::mt19937_64 rng(12);
  int tried = 0;
  for (int trial = 0; trial < 300 && tried < 10; ++trial) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    if (R.row(2).cwiseAbs().minCoeff() < 0.25) continue;
    ++tried;
    for (double z_s : {-0.5, 0.3, 0.9, 1.6}) {
      const auto b1 = BoxClosedForm(Eigen::Vector3d(2, 1, 1), R, R * Eigen::Vector3d(1, 0.5, 0.5), z_s);
      const auto b2 = BoxClosedForm(Eigen::Vector3d(1, 1, 1), R, R * Eigen::Vector3d(0.5, 1.5, 0.5), z_s);
      restoring::VolumeCentroid want{b1.volume + b2.volume, Eigen::Vector3d::Zero()};
      if (want.volume <= 0) continue;
      want.centroid = (b1.volume * b1.centroid + b2.volume * b2.centroid) / want.volume;
      auto got = restoring::SubmergedShape(mesh, full, R, z_s);
      got.centroid = R * got.centroid;
      ExpectMatches(got, want, 1.5, "L tilted");
    }
  }
}

TEST(ConvexHull, ContainsEveryPointAndIsClosedAndConvex) {
  std::mt19937_64 rng(30);
  std::normal_distribution<double> g(0, 1);
  std::vector<std::vector<Eigen::Vector3d>> clouds;
  {  // points in a ball and on its surface
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i < 2000; ++i) {
      Eigen::Vector3d q(g(rng), g(rng), g(rng));
      p.push_back(i % 2 ? Eigen::Vector3d(q.normalized() * 0.3) : Eigen::Vector3d(0.1 * q));
    }
    clouds.push_back(p);
  }
  {  // a UV sphere mesh, seam and pole vertices repeated, in float precision
    std::vector<Eigen::Vector3d> p;
    for (int i = 0; i <= 16; ++i)
      for (int j = 0; j <= 32; ++j) {
        const double th = M_PI * i / 16, ph = 2 * M_PI * j / 32;
        p.emplace_back(float(0.2 * std::sin(th) * std::cos(ph)), float(0.2 * std::sin(th) * std::sin(ph)),
                       float(0.2 * std::cos(th)));
      }
    clouds.push_back(p);
  }
  {  // a 32-sided cylinder mesh with many coplanar points (cap rings and centres)
    std::vector<Eigen::Vector3d> p;
    for (int z = 0; z < 2; ++z) {
      p.emplace_back(0, 0, z);
      for (int i = 0; i < 32; ++i)
        for (int k = 1; k <= 3; ++k) p.emplace_back(k / 3.0 * std::cos(2 * M_PI * i / 32), k / 3.0 * std::sin(2 * M_PI * i / 32), z);
    }
    clouds.push_back(p);
  }
  for (size_t k = 0; k < clouds.size(); ++k) {
    restoring::Polyhedron h;
    ASSERT_TRUE(restoring::ConvexHull(clouds[k], &h)) << k;
    // Closed: every edge once each way; V - E + F = 2.
    std::map<std::pair<int, int>, int> e;
    for (const auto& f : h.faces)
      for (size_t i = 0; i < f.size(); ++i) ++e[{f[i], f[(i + 1) % f.size()]}];
    for (const auto& [key, count] : e) {
      EXPECT_EQ(count, 1);
      EXPECT_EQ(e.count({key.second, key.first}), 1u);
    }
    EXPECT_EQ(static_cast<int>(h.vertices.size()) - static_cast<int>(e.size() / 2) + static_cast<int>(h.faces.size()), 2);
    // Every input point on or inside every face's plane.
    double worst = -1;
    for (const auto& f : h.faces) {
      const Eigen::Vector3d n = (h.vertices[f[1]] - h.vertices[f[0]]).cross(h.vertices[f[2]] - h.vertices[f[0]]);
      if (n.norm() < 1e-14) continue;
      for (const auto& q : clouds[k]) worst = std::max(worst, n.normalized().dot(q - h.vertices[f[0]]));
    }
    EXPECT_LT(worst, 1e-9) << k;
  }
  // The 32-gon cylinder: the hull is the prism, volume (n/2) sin(2 pi / n) r^2 L.
  restoring::Polyhedron h;
  ASSERT_TRUE(restoring::ConvexHull(clouds[2], &h));
  EXPECT_NEAR(restoring::FullVolume(h).volume, 16 * std::sin(2 * M_PI / 32), 1e-12);
  EXPECT_EQ(h.vertices.size(), 64u);
  // Flat or too few points: no hull.
  EXPECT_FALSE(restoring::ConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.2, 0}}, &h));
  EXPECT_FALSE(restoring::ConvexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, &h));
}

TEST(HandCalculation, FullySubmergedIsExactAndTheSurfaceFarAwayCostsNothing) {
  // Every shape type; the vehicle 10 km deep or 10 km up: exactly the full values.
  restoring::RestoringModel m;
  m.W = 100;
  m.B = 110;
  m.r_b = Eigen::Vector3d(0.01, -0.02, -0.03);
  const Eigen::Matrix3d Ry = math::Rzyx(0.2, 1.5707963, 0.1);
  m.AddShape(restoring::BoxShape(Eigen::Vector3d(0.2, 0.05, 0.26), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -0.05)));
  m.AddShape(restoring::CylinderShape(0.07, 1.0, Ry, Eigen::Vector3d(0, 0, -0.25)));
  m.AddShape(restoring::SphereShape(Eigen::Vector3d(0.3, 0.1, 0.1), 0.05));
  restoring::BodyShape mesh;
  ASSERT_EQ(restoring::MeshShape(BoxMeshVertices(Eigen::Vector3d(0.1, 0.1, 0.1)), {}, Ry, Eigen::Vector3d(-0.4, 0, 0.1), &mesh),
            restoring::MeshFit::kConvexHull);
  m.AddShape(mesh);
  const double Vfull = 0.2 * 0.05 * 0.26 + M_PI * 0.07 * 0.07 + 4.0 / 3 * M_PI * std::pow(0.05, 3) + 1e-3;
  EXPECT_NEAR(m.geo_volume, Vfull, 1e-15);
  const Eigen::Vector3d cfull = (0.0026 * Eigen::Vector3d(0, 0, -0.05) + M_PI * 0.0049 * Eigen::Vector3d(0, 0, -0.25) +
                                 4.0 / 3 * M_PI * std::pow(0.05, 3) * Eigen::Vector3d(0.3, 0.1, 0.1) +
                                 1e-3 * Eigen::Vector3d(-0.4, 0, 0.1)) / Vfull;
  EXPECT_LT((m.geo_centroid - cfull).norm(), 1e-15);
  std::mt19937_64 rng(2);
  for (int k = 0; k < 20; ++k) {
    const Eigen::Matrix3d R = RandomRotation(rng);
    for (double z : {0.6, 10.0, 1e4, 1e8}) {
      const auto s = restoring::Submersion(m, Eigen::Vector3d(1e5, -1e5, z), R);
      EXPECT_EQ(s.fraction, 1.0);
      EXPECT_EQ(s.center_of_buoyancy, m.r_b);
      const auto dry = restoring::Submersion(m, Eigen::Vector3d(0, 0, -z), R);
      EXPECT_EQ(dry.fraction, 0.0);
    }
  }
  // Just below the surface: every shape's full value is used as it is.
  for (size_t i = 0; i < m.shapes.size(); ++i) {
    const auto vc = restoring::SubmergedShape(m.shapes[i], m.full[i], Eigen::Matrix3d::Identity(), -0.6);
    EXPECT_EQ(vc.volume, m.full[i].volume);
    EXPECT_EQ(vc.centroid, m.full[i].centroid);
  }
  // Partly wet far from the origin of the world: the same as near it, to round-off of the position.
  const Eigen::Matrix3d R = math::Rzyx(0.3, 0.1, 0.7);
  const auto near = restoring::Submersion(m, Eigen::Vector3d(0, 0, 0.05), R);
  for (double far : {1e3, 1e6}) {
    restoring::RestoringModel mf = m;
    mf.surface = far;
    const auto s = restoring::Submersion(mf, Eigen::Vector3d(far, -far, far + 0.05), R);
    EXPECT_NEAR(s.fraction, near.fraction, 1e-14 * far);
    EXPECT_LT((s.center_of_buoyancy - near.center_of_buoyancy).norm(), 1e-14 * far);
  }
}

TEST(RestoringModel, FullySubmergedEqualsFossenRestoring) {
  restoring::RestoringModel m;
  m.W = 112.8;
  m.B = 114.0;
  m.r_g = Eigen::Vector3d(0.01, -0.02, 0.03);
  m.r_b = Eigen::Vector3d(-0.01, 0.0, -0.02);
  BodyShape box;
  box.poly = MakeBox(Eigen::Vector3d(0.4, 0.5, 0.25));
  m.AddShape(box);
  std::mt19937_64 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector3d rpy(std::uniform_real_distribution<double>(-M_PI, M_PI)(rng),
                              std::uniform_real_distribution<double>(-1.4, 1.4)(rng),
                              std::uniform_real_distribution<double>(-M_PI, M_PI)(rng));
    const Eigen::Matrix3d R = math::Rzyx(rpy[0], rpy[1], rpy[2]);
    const Eigen::Vector3d p(0, 0, 10);  // deep: fully submerged
    const auto sub = restoring::Submersion(m, p, R);
    EXPECT_EQ(sub.fraction, 1.0);
    const auto tau = restoring::RestoringWrench(m, sub, R);
    const auto g = math::Restoring(m.W, m.B, m.r_g, m.r_b, rpy[0], rpy[1]);
    EXPECT_LT((tau + g).norm(), 1e-12 * g.norm()) << trial;
  }
}

TEST(RestoringModel, CentreOfBuoyancyMovesWithTheSubmergedPart) {
  restoring::RestoringModel m;
  m.W = m.B = 100;
  BodyShape box;
  box.poly = MakeBox(Eigen::Vector3d(1, 1, 1));
  m.AddShape(box);
  // Half submerged, level: the submerged half's centroid is 0.25 below the centre.
  const auto s = restoring::Submersion(m, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Identity());
  EXPECT_NEAR(s.fraction, 0.5, 1e-12);
  EXPECT_NEAR(s.center_of_buoyancy.z(), 0.25, 1e-12);
  const auto tau = restoring::RestoringWrench(m, s, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(tau[2], 100 - 50, 1e-12);  // net weight 50 N down: it sinks towards its waterline
}

// ---- Floating and surfacing vehicles -------------------------------------------

// MEDUSA (models/medusa/medusa.urdf) by hand: two hulls (cylinders r = 0.07,
// L = 1, axes 0.25 m above and 0.15 m below the CoG, FLU), the central frame
// (box 0.20 x 0.05 x 0.26 centred 0.05 m above the CoG), m = 30 kg, URDF volume
// 0.033388 m^3 (so the buoyancy is rho g k V_sub with k = 0.033388 / V_geo),
// Ixx = 1.35, Iyy = 5.05, K_pdot = -1.3, M_qdot = -2.57, K_p = -2.3, M_q = -0.35.
struct MedusaByHand {
  static constexpr double m = 30, rho = 1000, g = 9.81, r = 0.07, L = 1.0;
  double V_geo, k, V_sub, s, z0, b, I_T, I_L, z_B, GM_T, GM_L, C44, C55, I44, I55, d44, d55;
  MedusaByHand() {
    const double V_cyl = M_PI * r * r * L, V_box = 0.2 * 0.05 * 0.26;
    V_geo = 2 * V_cyl + V_box;
    k = 0.033388 / V_geo;
    V_sub = m / (rho * k);  // floating: rho g k V_sub = m g
    // The lower hull and the frame are under water; the upper hull's wet
    // section is the segment below a waterline s above its axis.
    const double A_u = (V_sub - V_cyl - V_box) / L;
    const auto wet = [](double s) { return r * r * std::acos(-s / r) + s * std::sqrt(r * r - s * s); };
    double lo = -r, hi = r;
    for (int i = 0; i < 200; ++i) (wet(0.5 * (lo + hi)) < A_u ? lo : hi) = 0.5 * (lo + hi);
    s = 0.5 * (lo + hi);
    z0 = 0.25 + s;  // NED depth of the origin (CoG)
    // Waterplane: the upper hull's section, a rectangle L x b.
    b = 2 * std::sqrt(r * r - s * s);
    I_T = L * b * b * b / 12;
    I_L = b * L * L * L / 12;
    // Centre of buoyancy above the CoG (KB - KG): the segment's centroid is
    // (2/3) (r^2 - s^2)^(3/2) / A_u below the upper axis.
    const double z_u = 0.25 - 2.0 / 3.0 * std::pow(r * r - s * s, 1.5) / A_u;
    z_B = (V_cyl * -0.15 + V_box * 0.05 + A_u * L * z_u) / V_sub;
    GM_T = I_T / V_sub + z_B;  // BM + (z_B - z_G), z_G = 0
    GM_L = I_L / V_sub + z_B;
    C44 = m * g * GM_T;
    C55 = m * g * GM_L;
    I44 = 1.35 + 1.3;
    I55 = 5.05 + 2.57;
    d44 = 2.3;
    d55 = 0.35;
  }
  // Damped natural period of  I x'' + d x' + C x = 0.
  static double Period(double C, double I, double d) { return 2 * M_PI / std::sqrt(C / I - std::pow(d / (2 * I), 2)); }
};

// The vehicle's restoring model as the plugin builds it from the URDF (FLU ->
// FRD), for its potential energy; M the diagonal of M_RB + M_A.
struct EnergyModel {
  restoring::RestoringModel m;
  math::Vector6d M;
  // Kinetic energy 1/2 nu' (M_RB + M_A) nu plus the potential of weight and
  // buoyancy, -W z_G + rho g k int_wet (z - z_s) dV = -W z + B phi (z_cob - z_s)
  // (the restoring force is minus its gradient; CoG at the origin).
  double operator()(const std::array<double, 12>& x) const {
    const Eigen::Vector3d p(x[FATHOM_X], x[FATHOM_Y], x[FATHOM_Z]);
    const Eigen::Matrix3d R = math::Rzyx(x[FATHOM_ROLL], x[FATHOM_PITCH], x[FATHOM_YAW]);
    const auto sub = restoring::Submersion(m, p, R);
    double ke = 0;
    for (int i = 0; i < 6; ++i) ke += 0.5 * M[i] * x[FATHOM_U + i] * x[FATHOM_U + i];
    return ke - m.W * p.z() + m.B * sub.fraction * (p.z() + (R * sub.center_of_buoyancy).z() - m.surface);
  }
};

Eigen::Matrix3d FluToFrd(const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d F = Eigen::Vector3d(1, -1, -1).asDiagonal();
  return F * R * F;
}

EnergyModel MedusaEnergy() {
  EnergyModel e;
  e.m.W = 30 * 9.81;
  e.m.B = 1000 * 9.81 * 0.033388;
  e.m.r_b = Eigen::Vector3d(0, 0, -0.05);
  const Eigen::Matrix3d hull = FluToFrd(math::Rzyx(0, 1.5707963, 0));
  e.m.AddShape(restoring::CylinderShape(0.07, 1.0, hull, Eigen::Vector3d(0, 0, -0.25)));
  e.m.AddShape(restoring::CylinderShape(0.07, 1.0, hull, Eigen::Vector3d(0, 0, 0.15)));
  e.m.AddShape(restoring::BoxShape(Eigen::Vector3d(0.2, 0.05, 0.26), Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, -0.05)));
  e.M << 30 + 25.0, 30 + 2.325, 30 + 30.8, 1.35 + 1.3, 5.05 + 2.57, 4.14 + 8.69;
  return e;
}

// Every step's state, and what the whole trajectory did.
struct Trajectory {
  std::vector<double> t;
  std::vector<std::array<double, 12>> x;
  std::array<double, 12> final;
  double Max(int i) const {
    double v = 0;
    for (const auto& s : x) v = std::max(v, std::abs(s[i]));
    return v;
  }
  // Largest rise of E over any earlier value (0 if it never rises).
  double MaxEnergyRise(const EnergyModel& e, double* e0 = nullptr, double* lowest = nullptr) const {
    double low = INFINITY, rise = 0;
    for (const auto& s : x) {
      const double E = e(s);
      rise = std::max(rise, E - low);
      low = std::min(low, E);
    }
    if (e0) *e0 = e(x.front());
    if (lowest) *lowest = low;
    return rise;
  }
};

Trajectory Record(const std::string& world) {
  Trajectory tr;
  const auto run = testing::RunWorld(world, 1 << 30, [&](const Simulation& sim) {
    // After Step the state is the one read at the start of that step.
    std::array<double, 12> s;
    for (int k = 0; k < 12; ++k) s[k] = sim.state(0)[k];
    tr.t.push_back(sim.time() - sim.spec().step);
    tr.x.push_back(s);
  });
  tr.final = run.final(0);
  return tr;
}

std::string FloatingMedusa(const std::string& xyz, const std::string& rpy, double duration) {
  return R"(<world name="float"><physics step="0.001" duration=")" + std::to_string(duration) + R"("/>
    <vehicle name="medusa" model="@MODELS@/medusa/medusa.urdf">
      <pose xyz=")" + xyz + R"(" rpy=")" + rpy + R"("/>
      <plugin file="hydrodynamics"/>
      <plugin file="restoring"/>
    </vehicle></world>)";
}

// Energy bounds: E never rises, so at every instant the kinetic energy is at
// most E(0) - U_min (U_min: the lowest potential there is, e.g. floating level
// at the waterline), and each rate at most sqrt(2 (E(0) - U_min) / M_ii).
void ExpectBoundedByTheInitialEnergy(const Trajectory& tr, const EnergyModel& e, double U_min, const std::string& what) {
  double E0, lowest;
  const double rise = tr.MaxEnergyRise(e, &E0, &lowest);
  const double budget = E0 - U_min;
  EXPECT_GT(budget, 0) << what;
  EXPECT_GE(lowest, U_min - 1e-9 * std::abs(U_min)) << what;
  // Not rising beyond round-off of E (with damping on): a few ulps of the
  // potential terms W z, B z, summed over the step.
  EXPECT_LT(rise, 1e-12 * (e.m.W + e.m.B)) << what << ": E rose by " << rise << " J";
  for (int i = 0; i < 6; ++i) {
    const double bound = std::sqrt(2 * budget / e.M[i]);
    EXPECT_LE(tr.Max(FATHOM_U + i), bound) << what << ": rate " << i;
  }
}

// The potential floating level and at rest at depth z.
double RestingEnergy(const EnergyModel& e, double z) {
  std::array<double, 12> rest{};
  rest[FATHOM_Z] = z;
  return e(rest);
}

TEST(Restoring, MedusaFloatsAtItsWaterlineAndRollsBackUpright) {
  // Released at the surface (origin at z = 0, 0.28 m above its waterline),
  // rolled 0.3 rad, pitched 0.1 rad.
  const MedusaByHand hand;
  const EnergyModel e = MedusaEnergy();
  const Trajectory tr = Record(FloatingMedusa("0 0 0", "0.3 0.1 0.7", 300));
  ExpectBoundedByTheInitialEnergy(tr, e, RestingEnergy(e, hand.z0), "medusa from the surface");
  // Physically: the drop of 0.28 m and the heel hold a few joules; the
  // issue's |p| = 232 rad/s and a roll to -2.7 rad were far beyond them.
  EXPECT_LT(tr.Max(FATHOM_P), 1.0);
  EXPECT_LT(tr.Max(FATHOM_Q), 1.0);
  EXPECT_LT(tr.Max(FATHOM_ROLL), 0.6);  // heels further as it drops in, never near capsizing
  EXPECT_LT(tr.Max(FATHOM_PITCH), 0.2);
  const auto& s = tr.final;
  EXPECT_NEAR(s[FATHOM_ROLL], 0.0, 1e-3);
  EXPECT_NEAR(s[FATHOM_PITCH], 0.0, 1e-3);
  EXPECT_NEAR(s[FATHOM_W], 0.0, 1e-4);
  EXPECT_NEAR(s[FATHOM_P], 0.0, 1e-4);
  EXPECT_NEAR(s[FATHOM_R], 0.0, 1e-4);
  // The waterline by hand: V_sub = m / (rho k), the upper hull's wet segment.
  EXPECT_NEAR(s[FATHOM_Z], hand.z0, 1e-4);
  EXPECT_NEAR(hand.z0, 0.2819, 1e-4);
}

TEST(Restoring, MedusaSurfacesFromDepthAndSettlesAtItsWaterline) {
  // 3.4 kg positively buoyant: released 3 m down, heeled, it rises, breaks
  // the surface and settles level.
  const MedusaByHand hand;
  const EnergyModel e = MedusaEnergy();
  const Trajectory tr = Record(FloatingMedusa("0 0 3", "0.2 -0.1 0.3", 200));
  ExpectBoundedByTheInitialEnergy(tr, e, RestingEnergy(e, hand.z0), "medusa surfacing");
  EXPECT_LT(tr.Max(FATHOM_P), 1.0);
  EXPECT_LT(tr.Max(FATHOM_Q), 1.0);
  EXPECT_LT(tr.Max(FATHOM_ROLL), 0.3);
  EXPECT_LT(tr.Max(FATHOM_PITCH), 0.2);
  double highest = INFINITY;
  for (const auto& s : tr.x) highest = std::min(highest, s[FATHOM_Z]);
  EXPECT_LT(highest, hand.z0);  // it breaks the surface beyond its waterline
  EXPECT_GT(highest, 0.0);      // with its CoG still in the water
  EXPECT_NEAR(tr.final[FATHOM_Z], hand.z0, 1e-3);
  EXPECT_NEAR(tr.final[FATHOM_ROLL], 0.0, 1e-3);
  EXPECT_NEAR(tr.final[FATHOM_PITCH], 0.0, 1e-3);
}

// Period from the zero crossings of x(t) (linear interpolation), over all
// the crossings after the first: 2 (t_last - t_first) / (crossings - 1).
double PeriodFromZeroCrossings(const Trajectory& tr, int i, int* crossings) {
  std::vector<double> tc;
  for (size_t k = 1; k < tr.x.size(); ++k) {
    const double a = tr.x[k - 1][i], b = tr.x[k][i];
    if ((a < 0) != (b < 0) && a != b) tc.push_back(tr.t[k - 1] + (tr.t[k] - tr.t[k - 1]) * a / (a - b));
  }
  *crossings = static_cast<int>(tc.size());
  return tc.size() < 3 ? NAN : 2 * (tc.back() - tc.front()) / (tc.size() - 1);
}

TEST(Restoring, MedusaRollAndPitchPeriodsMatchTheLinearHydrostatics) {
  // At its waterline, heeled 0.02 rad (then trimmed 0.02 rad), with the
  // model's damping: the prediction is the damped period of
  // (I + added) x'' + d x' + C x = 0, C = m g GM from the waterplane.
  const MedusaByHand h;
  const std::string z0 = "0 0 " + std::to_string(h.z0);
  int n_roll = 0, n_pitch = 0;
  const Trajectory roll = Record(FloatingMedusa(z0, "0.02 0 0", 16));
  const Trajectory pitch = Record(FloatingMedusa(z0, "0 0.02 0", 10));
  const double T_roll = PeriodFromZeroCrossings(roll, FATHOM_ROLL, &n_roll);
  const double T_pitch = PeriodFromZeroCrossings(pitch, FATHOM_PITCH, &n_pitch);
  const double P_roll = MedusaByHand::Period(h.C44, h.I44, h.d44), P_pitch = MedusaByHand::Period(h.C55, h.I55, h.d55);
  EXPECT_GE(n_roll, 8);   // four periods and more
  EXPECT_GE(n_pitch, 10);
  std::printf("[medusa] roll period %.4f s (predicted %.4f s), pitch %.4f s (predicted %.4f s)\n", T_roll, P_roll, T_pitch, P_pitch);
  EXPECT_NEAR(T_roll / P_roll, 1.0, 0.02) << "roll: simulated " << T_roll << " s, predicted " << P_roll << " s";
  EXPECT_NEAR(T_pitch / P_pitch, 1.0, 0.02) << "pitch: simulated " << T_pitch << " s, predicted " << P_pitch << " s";
  // The hand calculation's inputs, as the issue quotes them.
  EXPECT_NEAR(h.z0, 0.2819, 1e-4);
  EXPECT_NEAR(h.C44, 8.07, 0.01);   // N m / rad (the old far-plane geometry gave 94,430)
  EXPECT_NEAR(P_roll, 3.72, 0.01);  // s, damped (undamped 3.60 s)
  // And the plugin's own stiffness about the waterline equals the hand value.
  const EnergyModel e = MedusaEnergy();
  const auto moment = [&](double roll, double pitch, int i) {
    const Eigen::Matrix3d R = math::Rzyx(roll, pitch, 0);
    return restoring::RestoringWrench(e.m, restoring::Submersion(e.m, Eigen::Vector3d(0, 0, h.z0), R), R)[i];
  };
  const double dx = 1e-5;
  EXPECT_NEAR(-(moment(dx, 0, 3) - moment(-dx, 0, 3)) / (2 * dx), h.C44, 1e-6 * h.C44);
  EXPECT_NEAR(-(moment(0, dx, 4) - moment(0, -dx, 4)) / (2 * dx), h.C55, 1e-6 * h.C55);
}

TEST(Restoring, GzSimStyleBlueRovNeitherDivergesNorLosesItsCentreOfBuoyancy) {
  // tests/data/bluerov2_gz_sim.urdf: a collision box 0.457 x 0.338 x 0.25 m,
  // gz blocks only, so neutrally buoyant (V = m / rho) with the centre of
  // buoyancy at the CoG. The far-plane geometry overestimated the box's volume
  // by 4e-7: fully submerged the fraction was just below 1, and the centre of
  // buoyancy 96 m below the vehicle; heeled, it diverged at once.
  const auto world = [](const std::string& xyz, const std::string& rpy, double duration) {
    return R"(<world name="gz"><physics step="0.001" duration=")" + std::to_string(duration) + R"("/>
      <vehicle name="rov" model="@DIR@/bluerov2_gz_sim.urdf"><pose xyz=")" + xyz + R"(" rpy=")" + rpy + R"("/>
      <plugin file="hydrodynamics"/><plugin file="restoring"/></vehicle></world>)";
  };
  EnergyModel e;
  e.m.W = e.m.B = 11.5 * 9.81;
  e.m.AddShape(restoring::BoxShape(Eigen::Vector3d(0.457, 0.338, 0.25), Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero()));
  e.M << 11.5 + 27.08, 11.5 + 25.95, 11.5 + 29.9081, 0.21 + 1, 0.245 + 1, 0.245 + 1;
  // Under water, heeled: neutral with B at G, nothing moves.
  const Trajectory deep = Record(world("0 0 2", "0.1 -0.05 0.3", 10));
  for (int i = 6; i < 12; ++i) EXPECT_LT(deep.Max(i), 1e-9) << i;
  EXPECT_NEAR(deep.final[FATHOM_ROLL], 0.1, 1e-9);
  // At the surface, heeled: partly dry, so lighter than its weight, it rights
  // itself a little and sinks until wholly submerged, where it is neutral.
  const Trajectory surf = Record(world("0 0 0", "0.3 0.2 0", 60));
  double worst = 0;
  for (const auto& s : surf.x) {
    const auto sub = restoring::Submersion(e.m, Eigen::Vector3d(s[FATHOM_X], s[FATHOM_Y], s[FATHOM_Z]),
                                           math::Rzyx(s[FATHOM_ROLL], s[FATHOM_PITCH], s[FATHOM_YAW]));
    const Eigen::Vector3d c = sub.center_of_buoyancy.cwiseAbs().cwiseQuotient(Eigen::Vector3d(0.2285, 0.169, 0.125));
    worst = std::max(worst, c.maxCoeff());
  }
  EXPECT_LT(worst, 1.0);  // the centre of buoyancy stays inside the box
  // Its lowest potential: anywhere wholly submerged (W = B, B at G), 0.
  ExpectBoundedByTheInitialEnergy(surf, e, RestingEnergy(e, 10.0), "gz-style BlueROV2 at the surface");
  EXPECT_EQ(RestingEnergy(e, 10.0), 0.0);
  const auto& f = surf.final;
  EXPECT_EQ(restoring::Submersion(e.m, Eigen::Vector3d(f[FATHOM_X], f[FATHOM_Y], f[FATHOM_Z]),
                                  math::Rzyx(f[FATHOM_ROLL], f[FATHOM_PITCH], f[FATHOM_YAW]))
                .fraction,
            1.0);
  // Still coasting down, against quadratic then linear drag (time constant
  // (m - Z_wdot) / -Z_w = 37 s), its attitude held.
  for (int i = 6; i < 9; ++i) EXPECT_LT(std::abs(f[i]), 1e-2) << i;
  for (int i = 9; i < 12; ++i) EXPECT_LT(std::abs(f[i]), 1e-3) << i;
}

TEST(Restoring, NeutralBlueRovHoldsDepthAndAHeavyOneSinksAtTerminalSpeed) {
  const auto world = [](const std::string& attrs) {
    return "<world name=\"n\"><physics step=\"0.001\" duration=\"40\"/>"
           "<vehicle name=\"rov\" model=\"@MODELS@/bluerov2_heavy/bluerov2_heavy.urdf\"><pose xyz=\"0 0 5\"/>"
           "<plugin file=\"hydrodynamics\"/><plugin file=\"restoring\" " +
           attrs + "/></vehicle></world>";
  };
  auto neutral = testing::RunWorld(world(""), 1000);
  // W = 11.5 g and B = 1000 g 0.0115 differ only by round-off.
  EXPECT_NEAR(neutral.final(0)[FATHOM_Z], 5.0, 1e-10);
  EXPECT_NEAR(neutral.final(0)[FATHOM_W], 0.0, 1e-12);
  // 2 N net weight: terminal heave speed is the root of 2 + Zw w + Zww w|w| = 0.
  const double net = 2.0, volume = (11.5 * 9.81 - net) / (1000 * 9.81);
  auto heavy = testing::RunWorld(world("volume=\"" + std::to_string(volume) + "\""), 1000);
  const double Zw = -1.113, Zww = -50.278;
  const double w = (Zw + std::sqrt(Zw * Zw - 4 * Zww * net)) / (-2 * Zww);
  // std::to_string rounds the volume to 6 decimals: 5e-7 m^3 is 5e-3 N of buoyancy.
  EXPECT_NEAR(heavy.final(0)[FATHOM_W], w, 2e-3 * w);
  EXPECT_GT(heavy.final(0)[FATHOM_Z], 5.0);  // down is +z in NED: it sank
}

}  // namespace
}  // namespace fathom
