// Paths for the guidance plugins (los, aguiar, romulo): sections of constant
// curvature (straight lines and circular arcs) joined end to start into a
// composite path, all parameterised by arc length.
//
// Frames and units: world NED (x north, y east), metres, radians. A heading h
// is measured from north, clockwise (toward east), like the yaw angle:
//
//   tangent   t(h) = ( cos h, sin h)          unit, the direction of travel
//   starboard n(h) = (-sin h, cos h)          unit, t turned +90 deg (to the right)
//
// Section (local parameter s, m; the section is the part 0 <= s <= L):
//
//   heading    h(s)  = h0 + kappa s
//   line       p(s)  = p0 + s t(h0)                              (kappa = 0)
//   arc        p(s)  = c - n(h(s)) / kappa,  c = p0 + n(h0) / kappa  (centre)
//   tangent    p'(s) = t(h(s))                                   (|p'| = 1)
//   curvature  p''(s) = kappa n(h(s)); kappa > 0 turns to starboard
//              (clockwise seen from above, heading increasing), radius 1/|kappa|
//
// The formulas hold for any s, so a section can be evaluated beyond its ends
// (the line extended, the circle continued); the section switching of
// section_switcher.h uses that inside its hysteresis band.
//
// Composite path: sections i = 0..n-1, section i covering the global
// parameter gamma in [g_i, g_i + L_i], g_0 = 0, g_{i+1} = g_i + L_i; gamma is
// the arc length from the start, so the "speed of gamma" of eq. 2.2 / 2.3 is a
// speed in m/s and |p'(gamma)| = 1 (the Farol stack divides by this norm; here
// it is 1). Consecutive sections must join (end of i = start of i+1); the
// tangent may jump (a corner) and so may the curvature.
//
// Nearest point and cross-track error of a point p against a section:
//   Project(p, hint)  the local parameter s_ext of the point of the section's
//                     line or circle (extended) nearest to p. A circle has one
//                     such point but many parameters (every turn); the one
//                     nearest `hint` is returned, so a tracker that passes its
//                     last value follows the vehicle continuously round
//                     several laps.
//   Nearest(p, hint)  s = clamp(s_ext, 0, L), q = p(s), and the signed
//                     cross-track error  cte = sign((p - q) . n(h(s))) |p - q|
//                     (positive: p is to starboard of the path direction;
//                     a sign of 0 counts as +). Inside the section this is the
//                     perpendicular distance; beyond an end it is the distance
//                     to that end point.
//   Closest(p)        the same for the true nearest point of the bounded
//                     section (arcs: the branch nearest the arc's middle), for
//                     distance comparisons between sections.
//
// Pure math (Eigen only); tested in tests/controllers/test_path.cc.
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_PATH_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_PATH_H_

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

namespace fathom::path {

using Vec2 = Eigen::Vector2d;
constexpr double kPi = 3.14159265358979323846;

// (-pi, pi].
inline double WrapAngle(double a) {
  a = std::remainder(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}
inline Vec2 TangentOf(double h) { return Vec2(std::cos(h), std::sin(h)); }
inline Vec2 StarboardOf(double h) { return Vec2(-std::sin(h), std::cos(h)); }
// Heading of a direction vector (rad, from north, clockwise).
inline double HeadingOf(const Vec2& d) { return std::atan2(d.y(), d.x()); }

inline std::string FormatPoint(const Vec2& p) {
  char b[64];
  std::snprintf(b, sizeof b, "(%.6g, %.6g)", p.x(), p.y());
  return b;
}

// The nearest point of a section (see the header comment).
struct Nearest {
  double s_ext = 0.0;  // unclamped local parameter, m
  double s = 0.0;      // clamped to [0, L]
  Vec2 point = Vec2::Zero();
  double cte = 0.0;    // signed, m, + to starboard
  double distance() const { return std::fabs(cte); }
};

class Section {
 public:
  Section() = default;
  // General constant-curvature piece: start point, start heading (rad),
  // length L > 0 (m), curvature kappa (1/m, 0 = line, > 0 starboard turn).
  Section(const Vec2& start, double heading, double length, double curvature)
      : p0_(start), h0_(heading), length_(length), kappa_(curvature) {
    if (!(length > 0.0) || !std::isfinite(length)) throw std::invalid_argument("a path section needs a length > 0");
    if (!std::isfinite(curvature) || !std::isfinite(heading) || !start.allFinite())
      throw std::invalid_argument("a path section needs finite numbers");
  }
  static Section Line(const Vec2& a, const Vec2& b) {
    const Vec2 d = b - a;
    if (!(d.norm() > 0.0))
      throw std::invalid_argument("a line needs two different points, got " + FormatPoint(a) + " twice");
    return Section(a, HeadingOf(d), d.norm(), 0.0);
  }
  // Arc of a circle (centre, radius > 0) from the point at angle `start_angle`
  // seen from the centre (rad, from north, clockwise), sweeping `sweep` rad:
  // > 0 clockwise (heading increasing), < 0 counter-clockwise.
  static Section Arc(const Vec2& center, double radius, double start_angle, double sweep) {
    if (!(radius > 0.0)) throw std::invalid_argument("an arc needs a radius > 0");
    if (!(std::fabs(sweep) > 0.0)) throw std::invalid_argument("an arc needs a sweep != 0");
    const double dir = sweep > 0 ? 1.0 : -1.0;
    return Section(center + radius * TangentOf(start_angle), start_angle + dir * kPi / 2.0, radius * std::fabs(sweep),
                   dir / radius);
  }

  bool is_arc() const { return kappa_ != 0.0; }
  const Vec2& start() const { return p0_; }
  double start_heading() const { return h0_; }
  double length() const { return length_; }
  double curvature() const { return kappa_; }
  double radius() const { return is_arc() ? 1.0 / std::fabs(kappa_) : INFINITY; }
  Vec2 center() const { return p0_ + StarboardOf(h0_) / kappa_; }  // arcs only

  double Heading(double s) const { return h0_ + kappa_ * s; }
  Vec2 Position(double s) const {
    if (!is_arc()) return p0_ + s * TangentOf(h0_);
    return center() - StarboardOf(Heading(s)) / kappa_;
  }
  Vec2 Tangent(double s) const { return TangentOf(Heading(s)); }                    // p'(s)
  Vec2 SecondDerivative(double s) const { return kappa_ * StarboardOf(Heading(s)); }  // p''(s)
  Vec2 End() const { return Position(length_); }
  double end_heading() const { return Heading(length_); }

  double Project(const Vec2& p, double hint) const {
    if (!is_arc()) return TangentOf(h0_).dot(p - p0_);
    // The point of the circle nearest p is c + R d/|d| (d = p - c): there
    // -n(h)/kappa points along d, i.e. n(h) = -sign(kappa) d/|d|.
    const Vec2 d = p - center();
    const Vec2 n = (kappa_ > 0 ? -1.0 : 1.0) * d;
    const double h = std::atan2(-n.x(), n.y());  // n = (-sin h, cos h)
    return hint + WrapAngle(h - Heading(hint)) / kappa_;
  }
  Nearest NearestTo(const Vec2& p, double hint) const {
    Nearest r;
    r.s_ext = Project(p, hint);
    r.s = std::clamp(r.s_ext, 0.0, length_);
    r.point = Position(r.s);
    const Vec2 d = p - r.point;
    const double side = d.dot(StarboardOf(Heading(r.s)));
    r.cte = side >= 0.0 ? d.norm() : -d.norm();
    return r;
  }
  // The true nearest point of the bounded section.
  Nearest Closest(const Vec2& p) const { return NearestTo(p, 0.5 * length_); }

 private:
  Vec2 p0_ = Vec2::Zero();
  double h0_ = 0.0;
  double length_ = 1.0;
  double kappa_ = 0.0;
};

class Path {
 public:
  // Joint tolerance: an end and the next start may differ by this much (m).
  static constexpr double kJoinTolerance = 1e-6;

  void Append(const Section& s) {
    if (!sections_.empty()) {
      const Vec2 end = sections_.back().End();
      if ((end - s.start()).norm() > kJoinTolerance * std::max(1.0, end.norm()))
        throw std::invalid_argument("path sections must join: one ends at " + FormatPoint(end) +
                                    " and the next starts at " + FormatPoint(s.start()) +
                                    " (add a <line> between them)");
    }
    starts_.push_back(length_);
    sections_.push_back(s);
    length_ += s.length();
  }
  void Append(const Path& other) {
    for (const Section& s : other.sections_) Append(s);
  }

  bool empty() const { return sections_.empty(); }
  int size() const { return static_cast<int>(sections_.size()); }
  const Section& section(int i) const { return sections_.at(i); }
  const std::vector<Section>& sections() const { return sections_; }
  double start(int i) const { return starts_.at(i); }  // g_i
  double end(int i) const { return starts_.at(i) + sections_.at(i).length(); }
  double length() const { return length_; }

  // The section holding gamma: the last i with g_i <= gamma (so a joint
  // belongs to the section that starts there), clamped to [0, n-1].
  int SectionAt(double gamma) const {
    const auto it = std::upper_bound(starts_.begin(), starts_.end(), gamma);
    const int i = static_cast<int>(it - starts_.begin()) - 1;
    return std::clamp(i, 0, size() - 1);
  }
  Vec2 Position(double gamma) const {
    const int i = SectionAt(gamma);
    return sections_[i].Position(gamma - starts_[i]);
  }
  Vec2 Tangent(double gamma) const {
    const int i = SectionAt(gamma);
    return sections_[i].Tangent(gamma - starts_[i]);
  }
  double Curvature(double gamma) const { return sections_[SectionAt(gamma)].curvature(); }

  // A polyline through the whole path: every section's end points and
  // ceil(L / spacing) - 1 points between them, the joints once.
  std::vector<Vec2> Sample(double spacing) const {
    std::vector<Vec2> out;
    if (sections_.empty()) return out;
    out.push_back(sections_.front().start());
    for (const Section& s : sections_) {
      const int n = std::max(1, static_cast<int>(std::ceil(s.length() / spacing - 1e-9)));
      for (int k = 1; k <= n; ++k) out.push_back(s.Position(s.length() * k / n));
    }
    return out;
  }

 private:
  std::vector<Section> sections_;
  std::vector<double> starts_;
  double length_ = 0.0;
};

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_PATH_H_
