// Path generators: lawnmower, star, circle, waypoint list (NED, m, rad; see
// path.h for headings and curvature signs). Each returns a composite Path;
// bad geometry throws std::invalid_argument naming the attribute.
//
// Lawnmower (thesis §5.2.4, Fig. 5.12): `legs` parallel straight legs of
// `length`, `spacing` apart, the first from `start` along `heading`, each
// next one back the other way. Legs are joined by turns of `turn_radius` R:
//   R = spacing/2: one half circle;
//   R < spacing/2: a quarter circle, a straight piece of spacing - 2R, a
//                  quarter circle (a "U" with a flat bottom);
//   R > spacing/2: an error (the turn would not fit).
// `side` +1: the legs advance to starboard of the first leg (first turn to
// starboard); -1: to port. Sections: legs + turns (1 or 3 per turn).
// Length: legs*length + (legs-1)*(pi R + spacing - 2R).
//
// Star (§5.2.4, Fig. 5.16): the five-pointed star {5/2} through the corners of
// a regular pentagon of circumradius `radius` about `center`, corner 1 at
// angle `heading` seen from the centre, visiting every second corner:
// corner m at angle heading + m * dir * 144 deg, m = 0..5 (back to corner 1).
// Five straight legs of 2 R sin(72 deg); the heading turns by dir * 144 deg at
// corners 2 to 5 (an interior angle of 36 deg). dir = +1 clockwise, -1 not.
//
// Circle (§5.2.4, Fig. 5.21): centre, radius, the start point at angle
// `start_angle` from the centre, travelled clockwise (dir +1: heading
// increasing) or counter-clockwise, `laps` times: one arc section of 2 pi R per
// lap, so a lap boundary is a section boundary.
//
// Waypoints: straight lines through the points in order; with turn_radius R > 0
// every interior corner is rounded by a tangent arc of radius R (the corner is
// cut by R tan(|turn|/2) on both legs; an error if that is more than what is
// left of a leg).
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_GENERATORS_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_GENERATORS_H_

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "path.h"

namespace fathom::path {

// An error about one generator attribute.
class GeneratorError : public std::invalid_argument {
 public:
  GeneratorError(std::string attribute, const std::string& message)
      : std::invalid_argument(message), attribute_(std::move(attribute)) {}
  const std::string& attribute() const { return attribute_; }

 private:
  std::string attribute_;
};

struct LawnmowerSpec {
  int legs = 4;
  double length = 20.0;
  double spacing = 5.0;
  double turn_radius = 2.5;
  Vec2 start = Vec2::Zero();
  double heading = 0.0;
  int side = +1;
};

inline Path Lawnmower(const LawnmowerSpec& s) {
  if (s.legs < 1) throw GeneratorError("legs", "expected at least 1 leg");
  if (!(s.length > 0)) throw GeneratorError("length", "expected a leg length > 0 m");
  if (!(s.spacing > 0)) throw GeneratorError("spacing", "expected a spacing > 0 m");
  if (!(s.turn_radius > 0)) throw GeneratorError("turn_radius", "expected a turn radius > 0 m");
  const double half = 0.5 * s.spacing;
  if (s.turn_radius > half * (1 + 1e-12))
    throw GeneratorError("turn_radius", "a turn radius above spacing/2 = " + std::to_string(half) +
                                            " m does not fit between the legs");
  if (s.side != 1 && s.side != -1) throw GeneratorError("side", "expected +1 (starboard) or -1 (port)");
  Path path;
  Vec2 p = s.start;
  double h = s.heading;
  const double R = std::fabs(s.turn_radius - half) <= 1e-12 * half ? half : s.turn_radius;
  for (int k = 0; k < s.legs; ++k) {
    Section leg(p, h, s.length, 0.0);
    path.Append(leg);
    p = leg.End();
    if (k + 1 == s.legs) break;
    const double dir = (k % 2 == 0 ? 1.0 : -1.0) * s.side;
    if (R == half) {
      Section turn(p, h, kPi * R, dir / R);
      path.Append(turn);
      p = turn.End();
    } else {
      Section a(p, h, 0.5 * kPi * R, dir / R);
      path.Append(a);
      Section flat(a.End(), a.end_heading(), s.spacing - 2 * R, 0.0);
      path.Append(flat);
      Section b(flat.End(), flat.end_heading(), 0.5 * kPi * R, dir / R);
      path.Append(b);
      p = b.End();
    }
    h += kPi;
  }
  return path;
}

// The star's corner m (0..5; 5 = 0 again).
inline Vec2 StarCorner(const Vec2& center, double radius, double heading, int dir, int m) {
  return center + radius * TangentOf(heading + m * dir * 4.0 * kPi / 5.0);
}

inline Path Star(const Vec2& center, double radius, double heading = 0.0, int dir = +1) {
  if (!(radius > 0)) throw GeneratorError("radius", "expected a radius > 0 m");
  if (dir != 1 && dir != -1) throw GeneratorError("direction", "expected cw or ccw");
  Path path;
  for (int m = 0; m < 5; ++m)
    path.Append(Section::Line(StarCorner(center, radius, heading, dir, m),
                              m == 4 ? path.section(0).start() : StarCorner(center, radius, heading, dir, m + 1)));
  return path;
}

inline Path Circle(const Vec2& center, double radius, double start_angle = 0.0, int dir = +1, int laps = 1) {
  if (!(radius > 0)) throw GeneratorError("radius", "expected a radius > 0 m");
  if (dir != 1 && dir != -1) throw GeneratorError("direction", "expected cw or ccw");
  if (laps < 1) throw GeneratorError("laps", "expected at least 1 lap");
  Path path;
  const Section lap = Section::Arc(center, radius, start_angle, dir * 2.0 * kPi);
  for (int k = 0; k < laps; ++k) {
    // Each lap starts exactly where the first did (no round-off drift).
    path.Append(Section(lap.start(), lap.start_heading(), lap.length(), lap.curvature()));
  }
  return path;
}

inline Path Waypoints(const std::vector<Vec2>& points, double turn_radius = 0.0) {
  if (points.size() < 2) throw GeneratorError("points", "expected at least two points (x y pairs)");
  if (!(turn_radius >= 0)) throw GeneratorError("turn_radius", "expected a turn radius >= 0 m");
  for (size_t i = 1; i < points.size(); ++i)
    if (!((points[i] - points[i - 1]).norm() > 0))
      throw GeneratorError("points", "point " + std::to_string(i + 1) + " repeats point " + std::to_string(i) +
                                         " " + FormatPoint(points[i]));
  Path path;
  Vec2 p = points[0];
  for (size_t i = 1; i < points.size(); ++i) {
    const Vec2 a = points[i] - points[i - 1];
    if (turn_radius == 0.0 || i + 1 == points.size()) {
      if ((points[i] - p).norm() <= 1e-9) break;  // the last arc ended on the last point
      path.Append(Section::Line(p, points[i]));
      p = points[i];
      continue;
    }
    const Vec2 b = points[i + 1] - points[i];
    const double turn = WrapAngle(HeadingOf(b) - HeadingOf(a));
    if (std::fabs(turn) < 1e-12) {  // collinear: no arc
      if ((points[i] - p).norm() > 1e-9) path.Append(Section::Line(p, points[i]));
      p = points[i];
      continue;
    }
    if (std::fabs(turn) > kPi - 1e-9)
      throw GeneratorError("points", "point " + std::to_string(i + 1) + " reverses the path: no arc can round it");
    const double cut = turn_radius * std::tan(0.5 * std::fabs(turn));
    if (cut > (points[i] - p).norm() + 1e-9 || cut > b.norm() + 1e-9)
      throw GeneratorError("turn_radius", "turn radius " + std::to_string(turn_radius) + " m does not fit at point " +
                                              std::to_string(i + 1) + " " + FormatPoint(points[i]) + " (it cuts " +
                                              std::to_string(cut) + " m off each leg)");
    const Vec2 entry = points[i] - cut * a.normalized();
    if ((entry - p).norm() > 1e-9) path.Append(Section::Line(p, entry));
    const Section arc(entry, HeadingOf(a), turn_radius * std::fabs(turn), (turn > 0 ? 1.0 : -1.0) / turn_radius);
    path.Append(arc);
    p = arc.End();
  }
  return path;
}

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_GENERATORS_H_
