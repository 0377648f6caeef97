// The part of a solid circular cylinder below a horizontal plane, exact (to
// round-off) at any attitude and draft. Pure Eigen.
//
// Frame: any frame whose z axis points down (NED-aligned); the water is
// z >= z_s. The cylinder has centre c, unit axis a, radius r, length L; a
// point of it is x = c + t a + s w + q (a x w), |t| <= L/2, s^2 + q^2 <= r^2,
// with w the unit vector perpendicular to a that points down the most:
//   a = (a_x, a_y, a_z), a_z >= 0 (flip a, the cylinder is symmetric),
//   sigma = hypot(a_x, a_y),  w = (-a_z a_x / sigma, -a_z a_y / sigma, sigma).
// The depth below the plane of x is then d = delta + a_z t + sigma s with
// delta = c_z - z_s: it does not depend on q. So the cylinder is cut into
// strips of constant s (chord width 2 sqrt(r^2 - s^2)) along which the wet
// part is one interval of t:  t in [t0(s), L/2] with t0(s) = -(delta + sigma s) / a_z,
// clamped to the cylinder. Its length l(s) = L/2 - t0(s) is piecewise linear
// in s: 0 for s <= s_A, L for s >= s_B, linear in between, where
//   s_A = -(delta + a_z L/2) / sigma,   s_B = -(delta - a_z L/2) / sigma
// (t0 = L/2 and t0 = -L/2: where the water plane crosses each end cap).
//   V   = int w(s) l(s) ds
//   M_t = int w(s) l(s) (L/2 - l(s)/2) ds     (first moment along a)
//   M_s = int w(s) l(s) s ds                  (first moment along w; along a x w it is 0)
// and the centroid is c + (M_t a + M_s w) / V.
// On [s_B, r] (full length) the integrals are the circular segment's closed
// forms, r^2 (theta - sin theta cos theta) and (2/3) r^3 sin^3 theta with
// s_B = r cos theta. On [s_A, s_B] the substitution s = r cos theta makes the
// integrands trigonometric polynomials of degree <= 4 in theta (l is linear
// in s, and w ds = 2 r^2 sin^2 theta dtheta), entire functions, so 24-point
// Gauss-Legendre over theta is exact to round-off (12 points already are, in
// the tests against hand calculations; 8 are not). No antiderivative
// is differenced: a nearly horizontal axis (s_B - s_A = a_z L / sigma tiny)
// loses nothing, and the vertical axis (sigma = 0) is the plain sub-cylinder.
// Everything is relative to c: only delta = c_z - z_s sees the plane, and a
// cylinder wholly below it returns exactly (pi r^2 L, c).
#ifndef FATHOM_PLUGINS_RESTORING_CYLINDER_VOLUME_H_
#define FATHOM_PLUGINS_RESTORING_CYLINDER_VOLUME_H_

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "submerged_volume.h"

namespace fathom::restoring {

// Gauss-Legendre nodes and weights on [-1, 1] (Newton on P_n, to round-off).
template <int N>
struct GaussLegendre {
  double x[N], w[N];
  GaussLegendre() {
    for (int i = 0; i < (N + 1) / 2; ++i) {
      double z = std::cos(M_PI * (i + 0.75) / (N + 0.5)), dp = 1.0;
      for (int it = 0; it < 100; ++it) {
        double p1 = 1.0, p0 = 0.0;
        for (int j = 1; j <= N; ++j) {
          const double pm = p0;
          p0 = p1;
          p1 = ((2.0 * j - 1.0) * z * p0 - (j - 1.0) * pm) / j;
        }
        dp = N * (z * p1 - p0) / (z * z - 1.0);
        const double step = p1 / dp;
        z -= step;
        if (std::abs(step) < 1e-17) break;
      }
      x[i] = -z;
      x[N - 1 - i] = z;
      w[i] = w[N - 1 - i] = 2.0 / ((1.0 - z * z) * dp * dp);
    }
  }
};

inline const GaussLegendre<24>& CylinderQuadrature() {
  static const GaussLegendre<24> g;
  return g;
}

// theta - sin(theta) cos(theta) = (x - sin x) / 2 with x = 2 theta, without the
// cancellation of small angles (a thin wet or dry sliver).
inline double SegmentAngleTerm(double theta) {
  const double x = 2.0 * theta;
  if (x > 0.5) return 0.5 * (x - std::sin(x));
  // x - sin x = x^3/3! - x^5/5! + ...: terms fall by x^2 / 110 at least.
  double term = x * x * x / 6.0, sum = 0.0;
  for (int k = 1; k < 12; ++k) {
    sum += term;
    term *= -x * x / ((2.0 * k + 2.0) * (2.0 * k + 3.0));
  }
  return 0.5 * sum;
}

inline VolumeCentroid SubmergedCylinder(const Eigen::Vector3d& c, const Eigen::Vector3d& axis, double r, double L,
                                        double z_s) {
  VolumeCentroid out;
  const Eigen::Vector3d a = axis.z() < 0.0 ? Eigen::Vector3d(-axis) : axis;
  const double h = 0.5 * L, az = a.z(), sigma = std::hypot(a.x(), a.y());
  const double delta = c.z() - z_s;
  const double reach = az * h + sigma * r;  // deepest point: delta + reach
  if (delta - reach >= 0.0) {
    out.volume = M_PI * r * r * L;
    out.centroid = c;
    return out;
  }
  if (delta + reach <= 0.0) return out;
  if (sigma == 0.0) {  // axis vertical (a_z = 1): the sub-cylinder t in [-delta, h]
    const double l = std::min(L, h + delta);
    out.volume = M_PI * r * r * l;
    out.centroid = c + (h - 0.5 * l) * a;
    return out;
  }
  const Eigen::Vector3d w(-az * a.x() / sigma, -az * a.y() / sigma, sigma);
  const double sA = std::clamp(-(delta + az * h) / sigma, -r, r);
  const double sB = std::clamp(-(delta - az * h) / sigma, -r, r);
  const auto angle = [r](double s) { return std::atan2(std::sqrt((r - s) * (r + s)), s); };
  double V = 0.0, Mt = 0.0, Ms = 0.0;
  // Full length on [sB, r]: circular segment above the chord s = sB.
  if (sB < r) {
    const double th = angle(sB), st = std::sin(th);
    V += L * r * r * SegmentAngleTerm(th);
    Ms += L * (2.0 / 3.0) * r * r * r * st * st * st;
  }
  // Sloping wet length on [sA, sB].
  if (sA < sB) {
    const double th0 = angle(sB), th1 = angle(sA);  // th0 < th1
    const double mid = 0.5 * (th0 + th1), half = 0.5 * (th1 - th0);
    const auto& g = CylinderQuadrature();
    for (int i = 0; i < 24; ++i) {
      const double th = mid + half * g.x[i], st = std::sin(th);
      const double s = r * std::cos(th);
      const double l = std::clamp(h + (delta + sigma * s) / az, 0.0, L);
      const double dw = g.w[i] * half * 2.0 * r * r * st * st;
      V += dw * l;
      Mt += dw * l * (h - 0.5 * l);
      Ms += dw * l * s;
    }
  }
  if (V <= 0.0) return out;
  out.volume = V;
  out.centroid = c + (Mt * a + Ms * w) / V;
  return out;
}

}  // namespace fathom::restoring

#endif  // FATHOM_PLUGINS_RESTORING_CYLINDER_VOLUME_H_
