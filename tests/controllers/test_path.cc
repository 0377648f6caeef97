// path_common: sections, composite paths, generators, nearest point and
// signed cross-track error, section switching with hysteresis, metrics and
// the world-file mission parser. Pure math, no simulation.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "controllers/path_common/generators.h"
#include "controllers/path_common/mission_config.h"
#include "controllers/path_common/mission_metrics.h"
#include "controllers/path_common/path.h"
#include "controllers/path_common/section_switcher.h"
#include "controllers/path_common/virtual_target.h"

namespace fathom::path {
namespace {

constexpr double kDeg = kPi / 180.0;

void ExpectVec(const Vec2& a, const Vec2& b, double tol, const std::string& what = "") {
  EXPECT_NEAR(a.x(), b.x(), tol) << what;
  EXPECT_NEAR(a.y(), b.y(), tol) << what;
}

// ------------------------------------------------------------ sections

TEST(PathSection, LinePositionTangentCurvature) {
  const Section s = Section::Line(Vec2(1, 2), Vec2(4, 6));  // 3-4-5
  EXPECT_DOUBLE_EQ(s.length(), 5.0);
  EXPECT_EQ(s.curvature(), 0.0);
  EXPECT_FALSE(s.is_arc());
  EXPECT_NEAR(s.start_heading(), std::atan2(4.0, 3.0), 1e-15);
  ExpectVec(s.Position(0), Vec2(1, 2), 1e-15);
  ExpectVec(s.Position(2.5), Vec2(2.5, 4), 1e-15);
  ExpectVec(s.End(), Vec2(4, 6), 1e-14);
  ExpectVec(s.Tangent(1.0), Vec2(0.6, 0.8), 1e-15);
  ExpectVec(s.SecondDerivative(1.0), Vec2(0, 0), 0.0);
  // Extended beyond both ends along the same line.
  ExpectVec(s.Position(-5), Vec2(-2, -2), 1e-14);
  ExpectVec(s.Position(10), Vec2(7, 10), 1e-14);
  EXPECT_THROW(Section::Line(Vec2(1, 1), Vec2(1, 1)), std::invalid_argument);
}

TEST(PathSection, ArcPositionTangentCurvatureBothDirections) {
  // Clockwise quarter circle about (1, 2), radius 3, from the point north of
  // the centre: starts at (4, 2) heading east (pi/2), ends at (1, 5) heading
  // south (pi); curvature +1/3 (a starboard turn).
  const Section cw = Section::Arc(Vec2(1, 2), 3.0, 0.0, kPi / 2);
  EXPECT_NEAR(cw.length(), 1.5 * kPi, 1e-15);
  EXPECT_NEAR(cw.curvature(), 1.0 / 3.0, 1e-16);
  EXPECT_NEAR(cw.radius(), 3.0, 1e-15);
  ExpectVec(cw.center(), Vec2(1, 2), 1e-15);
  ExpectVec(cw.start(), Vec2(4, 2), 1e-15);
  EXPECT_NEAR(cw.start_heading(), kPi / 2, 1e-15);
  ExpectVec(cw.End(), Vec2(1, 5), 1e-14);
  ExpectVec(cw.Tangent(cw.length()), Vec2(-1, 0), 1e-15);
  // p'' = kappa n points at the centre, magnitude 1/R.
  ExpectVec(cw.SecondDerivative(0), Vec2(-1.0 / 3.0, 0), 1e-15);
  // Counter-clockwise from the same point: heading west, centre to starboard? no: to port.
  const Section ccw = Section::Arc(Vec2(1, 2), 3.0, 0.0, -kPi / 2);
  EXPECT_NEAR(ccw.curvature(), -1.0 / 3.0, 1e-16);
  EXPECT_NEAR(ccw.start_heading(), -kPi / 2, 1e-15);
  ExpectVec(ccw.End(), Vec2(1, -1), 1e-14);
  ExpectVec(ccw.SecondDerivative(0), Vec2(-1.0 / 3.0, 0), 1e-15);  // also towards the centre
  // p' and p'' are the derivatives of p (central differences), p' is unit,
  // and every point is at distance R from the centre, also beyond the ends.
  for (const Section* s : {&cw, &ccw}) {
    for (double t = -2.0; t <= s->length() + 2.0; t += 0.37) {
      const double h = 1e-5, h2 = 1e-3;
      const Vec2 d1 = (s->Position(t + h) - s->Position(t - h)) / (2 * h);
      const Vec2 d2 = (s->Position(t + h2) - 2 * s->Position(t) + s->Position(t - h2)) / (h2 * h2);
      ExpectVec(s->Tangent(t), d1, 1e-9);
      ExpectVec(s->SecondDerivative(t), d2, 1e-6);
      EXPECT_NEAR(s->Tangent(t).norm(), 1.0, 1e-15);
      EXPECT_NEAR((s->Position(t) - Vec2(1, 2)).norm(), 3.0, 1e-14);
    }
  }
}

// ------------------------------------------------------------ composite

TEST(PathComposite, JointsAndParameterAndContinuity) {
  Path p;
  p.Append(Section::Line(Vec2(0, 0), Vec2(10, 0)));
  p.Append(Section::Arc(Vec2(10, 5), 5.0, -kPi / 2, kPi));  // from (10,0) round to (10,10)
  p.Append(Section::Line(Vec2(10, 10), Vec2(0, 10)));
  EXPECT_EQ(p.size(), 3);
  EXPECT_NEAR(p.length(), 20 + 5 * kPi, 1e-12);
  EXPECT_NEAR(p.start(1), 10, 0);
  EXPECT_NEAR(p.start(2), 10 + 5 * kPi, 1e-12);
  EXPECT_EQ(p.SectionAt(-1), 0);
  EXPECT_EQ(p.SectionAt(9.999), 0);
  EXPECT_EQ(p.SectionAt(10), 1);  // a joint belongs to the section starting there
  EXPECT_EQ(p.SectionAt(1e9), 2);
  ExpectVec(p.Position(10 + 2.5 * kPi), Vec2(15, 5), 1e-12);
  // Position and tangent are continuous across both joints (tangent arcs).
  for (int i = 1; i < p.size(); ++i) {
    const double g = p.start(i);
    ExpectVec(p.Position(g - 1e-9), p.Position(g + 1e-9), 1e-8);
    ExpectVec(p.Tangent(g - 1e-9), p.Tangent(g + 1e-9), 1e-8);
  }
  EXPECT_NEAR(p.Curvature(12), 0.2, 1e-15);
  // A gap is refused with both points in the message.
  try {
    p.Append(Section::Line(Vec2(0, 11), Vec2(0, 20)));
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 10)"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(0, 11)"), std::string::npos) << e.what();
  }
}

TEST(PathComposite, SampleIsAPolylineOfTheWholePathAtTheSpacing) {
  const Path p = Circle(Vec2(0, 0), 5.0);
  const std::vector<Vec2> xy = p.Sample(0.2);
  EXPECT_EQ(xy.size(), 1u + static_cast<size_t>(std::ceil(10 * kPi / 0.2)));
  for (size_t i = 1; i < xy.size(); ++i) {
    EXPECT_LE((xy[i] - xy[i - 1]).norm(), 0.2 + 1e-12);
    EXPECT_NEAR(xy[i].norm(), 5.0, 1e-12);
  }
  ExpectVec(xy.front(), xy.back(), 1e-12);  // a closed circle
  const Path l = Lawnmower({});
  const std::vector<Vec2> s = l.Sample(0.2);
  ExpectVec(s.front(), l.section(0).start(), 0);
  ExpectVec(s.back(), l.section(l.size() - 1).End(), 1e-12);
}

// ------------------------------------------------------------ generators

TEST(PathGenerators, LawnmowerLegsTurnsAndSpacing) {
  LawnmowerSpec spec;  // 4 legs of 20 m, 5 m apart, half circles of 2.5 m
  spec.start = Vec2(1, 2);
  const Path p = Lawnmower(spec);
  ASSERT_EQ(p.size(), 7);  // 4 legs + 3 turns
  EXPECT_NEAR(p.length(), 4 * 20 + 3 * kPi * 2.5, 1e-12);
  for (int k = 0; k < 4; ++k) {
    const Section& leg = p.section(2 * k);
    EXPECT_FALSE(leg.is_arc());
    EXPECT_NEAR(leg.length(), 20.0, 1e-12);
    // Legs alternate north / south and are 5 m apart, advancing east (starboard).
    EXPECT_NEAR(WrapAngle(leg.start_heading() - (k % 2 ? kPi : 0.0)), 0.0, 1e-12) << k;
    EXPECT_NEAR(leg.start().y(), 2 + 5.0 * k, 1e-12) << k;
    EXPECT_NEAR(leg.start().x(), k % 2 ? 21.0 : 1.0, 1e-12) << k;
  }
  for (int k = 0; k < 3; ++k) {
    const Section& turn = p.section(2 * k + 1);
    EXPECT_NEAR(turn.radius(), 2.5, 1e-12);
    EXPECT_NEAR(turn.length(), kPi * 2.5, 1e-12);
    EXPECT_GT(turn.curvature() * (k % 2 ? -1 : 1), 0.0) << "turns alternate starboard, port";
  }
  // The turn radius as a property of the geometry: the midpoint of the first
  // half circle is 2.5 m beyond the end of leg 1.
  ExpectVec(p.section(1).Position(p.section(1).length() / 2), Vec2(21 + 2.5, 4.5), 1e-12);
  // Tangent-continuous everywhere (the turns are tangent to the legs).
  for (int i = 1; i < p.size(); ++i) ExpectVec(p.Tangent(p.start(i) - 1e-9), p.Tangent(p.start(i) + 1e-9), 1e-8);

  // Turns tighter than spacing/2: quarter circle, straight, quarter circle.
  spec.turn_radius = 1.5;
  spec.side = -1;  // advance to port (west)
  const Path q = Lawnmower(spec);
  ASSERT_EQ(q.size(), 4 + 3 * 3);
  EXPECT_NEAR(q.section(1).length(), 0.5 * kPi * 1.5, 1e-12);
  EXPECT_NEAR(q.section(2).length(), 2.0, 1e-12);
  EXPECT_NEAR(q.section(1).curvature(), -1 / 1.5, 1e-12);
  EXPECT_NEAR(q.length(), 80 + 3 * (kPi * 1.5 + 2.0), 1e-12);
  ExpectVec(q.section(4).start(), Vec2(21, -3), 1e-12);
  for (int i = 1; i < q.size(); ++i) ExpectVec(q.Position(q.start(i) - 1e-9), q.Position(q.start(i) + 1e-9), 1e-8);

  spec.turn_radius = 2.6;
  try {
    Lawnmower(spec);
    FAIL();
  } catch (const GeneratorError& e) {
    EXPECT_EQ(e.attribute(), "turn_radius");
  }
}

TEST(PathGenerators, StarHasFiveCornersAndTurnsOf144Degrees) {
  const Vec2 c(3, -2);
  const double R = 10;
  const Path p = Star(c, R, 0.3);
  ASSERT_EQ(p.size(), 5);
  EXPECT_NEAR(p.length(), 5 * 2 * R * std::sin(72 * kDeg), 1e-11);
  for (int m = 0; m < 5; ++m) {
    const Vec2 corner = p.section(m).start();
    EXPECT_NEAR((corner - c).norm(), R, 1e-12);
    // Corner m at 0.3 + m * 144 deg: every second corner of the pentagon.
    EXPECT_NEAR(WrapAngle(HeadingOf(corner - c) - 0.3 - m * 144 * kDeg), 0.0, 1e-12) << m;
    EXPECT_NEAR(p.section(m).length(), 2 * R * std::sin(72 * kDeg), 1e-11);
    ExpectVec(p.section(m).End(), p.section((m + 1) % 5).start(), 1e-12);
  }
  ExpectVec(p.section(4).End(), p.section(0).start(), 1e-12);  // closed
  // The heading jumps by +144 deg at corners 2 to 5 (clockwise), -144 ccw.
  for (int m = 1; m < 5; ++m)
    EXPECT_NEAR(WrapAngle(p.section(m).start_heading() - p.section(m - 1).end_heading()), 144 * kDeg, 1e-12);
  const Path q = Star(c, R, 0.3, -1);
  for (int m = 1; m < 5; ++m)
    EXPECT_NEAR(WrapAngle(q.section(m).start_heading() - q.section(m - 1).end_heading()), -144 * kDeg, 1e-12);
  // The five corners are the same set: the star is the same figure.
  EXPECT_NEAR((q.section(1).start() - p.section(4).start()).norm(), 0.0, 1e-12);
}

TEST(PathGenerators, CircleLapsStartAndDirection) {
  const Path p = Circle(Vec2(2, 1), 5.0, kPi / 2, +1, 2);  // start east of the centre
  ASSERT_EQ(p.size(), 2);
  EXPECT_NEAR(p.length(), 20 * kPi, 1e-12);
  ExpectVec(p.section(0).start(), Vec2(2, 6), 1e-12);
  ExpectVec(p.section(1).start(), p.section(0).start(), 0);  // laps start at the same point
  ExpectVec(p.Tangent(0), Vec2(-1, 0), 1e-15);  // clockwise from the east point: heading south
  ExpectVec(p.Position(2.5 * kPi), Vec2(-3, 1), 1e-12);  // a quarter lap on: south of the centre
  for (double g = 0; g < p.length(); g += 0.31) EXPECT_NEAR((p.Position(g) - Vec2(2, 1)).norm(), 5.0, 1e-12);
  const Path q = Circle(Vec2(2, 1), 5.0, kPi / 2, -1);
  ExpectVec(q.Tangent(0), Vec2(1, 0), 1e-15);
  EXPECT_LT(q.Curvature(1.0), 0.0);
}

TEST(PathGenerators, WaypointsWithAndWithoutRoundedCorners) {
  const std::vector<Vec2> pts = {Vec2(0, 0), Vec2(10, 0), Vec2(10, 10)};
  const Path sharp = Waypoints(pts);
  ASSERT_EQ(sharp.size(), 2);
  EXPECT_NEAR(sharp.length(), 20, 1e-12);
  const Path round = Waypoints(pts, 2.0);
  ASSERT_EQ(round.size(), 3);  // line, quarter arc, line
  EXPECT_NEAR(round.section(0).length(), 8.0, 1e-12);
  EXPECT_NEAR(round.section(1).radius(), 2.0, 1e-12);
  EXPECT_NEAR(round.section(1).length(), kPi, 1e-12);
  ExpectVec(round.section(1).center(), Vec2(8, 2), 1e-12);
  EXPECT_NEAR(round.length(), 16 + kPi, 1e-12);
  for (int i = 1; i < round.size(); ++i)
    ExpectVec(round.Tangent(round.start(i) - 1e-9), round.Tangent(round.start(i) + 1e-9), 1e-8);
  ExpectVec(round.section(2).End(), Vec2(10, 10), 1e-12);
  EXPECT_THROW(Waypoints(pts, 20.0), GeneratorError);
  EXPECT_THROW(Waypoints({Vec2(0, 0)}), GeneratorError);
  EXPECT_THROW(Waypoints({Vec2(0, 0), Vec2(0, 0)}), GeneratorError);
}

// ------------------------------------------------------------ nearest point, cte

TEST(PathNearest, SignedCrossTrackErrorOnALine) {
  const Section s = Section::Line(Vec2(0, 0), Vec2(10, 0));  // heading north
  Nearest n = s.NearestTo(Vec2(3, 2), 0);
  EXPECT_DOUBLE_EQ(n.s, 3.0);
  EXPECT_DOUBLE_EQ(n.cte, 2.0);  // east of a northbound line: starboard, +
  EXPECT_DOUBLE_EQ(s.NearestTo(Vec2(3, -2), 0).cte, -2.0);
  // Before the start: the start point, distance with the side's sign.
  n = s.NearestTo(Vec2(-3, -4), 0);
  EXPECT_EQ(n.s, 0.0);
  EXPECT_DOUBLE_EQ(n.s_ext, -3.0);
  EXPECT_DOUBLE_EQ(n.cte, -5.0);
  EXPECT_DOUBLE_EQ(s.NearestTo(Vec2(-1, 0), 0).cte, 1.0);  // on the extension: sign 0 counts +
  n = s.NearestTo(Vec2(13, 4), 0);
  EXPECT_EQ(n.s, 10.0);
  EXPECT_DOUBLE_EQ(n.cte, 5.0);
  // A line heading west: north of it is starboard.
  EXPECT_DOUBLE_EQ(Section::Line(Vec2(0, 0), Vec2(0, -10)).NearestTo(Vec2(1, -5), 0).cte, 1.0);
}

TEST(PathNearest, SignedCrossTrackErrorOnArcsAndLapContinuity) {
  // Clockwise circle: the centre is to starboard, inside is +.
  const Section cw = Section::Arc(Vec2(0, 0), 5.0, 0.0, 2 * kPi);
  EXPECT_NEAR(cw.NearestTo(Vec2(4, 0), 0).cte, 1.0, 1e-14);
  EXPECT_NEAR(cw.NearestTo(Vec2(7, 0), 0).cte, -2.0, 1e-14);
  const Nearest q = cw.NearestTo(Vec2(0, 6), 0);  // east: a quarter lap on
  EXPECT_NEAR(q.s, 2.5 * kPi, 1e-14);
  ExpectVec(q.point, Vec2(0, 5), 1e-14);
  EXPECT_NEAR(q.cte, -1.0, 1e-14);
  const Section ccw = Section::Arc(Vec2(0, 0), 5.0, 0.0, -2 * kPi);
  EXPECT_NEAR(ccw.NearestTo(Vec2(4, 0), 0).cte, -1.0, 1e-14);  // inside is port now
  EXPECT_NEAR(ccw.NearestTo(Vec2(0, -5), 0).s, 2.5 * kPi, 1e-14);
  // Projecting with the last value as hint follows a point round the circle
  // continuously: after almost a lap the parameter is near 2 pi R, not 0.
  double hint = 0;
  for (double a = 0; a <= 350 * kDeg; a += 10 * kDeg) hint = cw.Project(6 * TangentOf(a), hint);
  EXPECT_NEAR(hint, 5 * 350 * kDeg, 1e-12);
  hint = cw.Project(6 * TangentOf(370 * kDeg), hint);
  EXPECT_NEAR(hint, 5 * 370 * kDeg, 1e-12);
  // Closest: the true nearest point of a bounded arc is an end point when the
  // point is beyond the arc's angles.
  const Section quarter = Section::Arc(Vec2(0, 0), 5.0, 0.0, kPi / 2);  // north to east
  for (double a : {-0.3, -1.6, -2.3}) {  // west of north: the north end is nearer
    EXPECT_EQ(quarter.Closest(6 * TangentOf(a)).s, 0.0) << a;
    EXPECT_NEAR(quarter.Closest(6 * TangentOf(a)).distance(), (6 * TangentOf(a) - Vec2(5, 0)).norm(), 1e-12);
  }
  for (double a : {kPi / 2 + 0.3, kPi / 2 + 1.5, kPi / 2 + 2.3}) {  // south of east: the east end
    EXPECT_EQ(quarter.Closest(6 * TangentOf(a)).s, quarter.length()) << a;
    EXPECT_NEAR(quarter.Closest(6 * TangentOf(a)).distance(), (6 * TangentOf(a) - Vec2(0, 5)).norm(), 1e-12);
  }
  EXPECT_NEAR(quarter.Closest(6 * TangentOf(0.5)).s, 2.5, 1e-12);  // within the arc: radial
}

// ------------------------------------------------------------ switching

// gamma oscillating about a star corner: with hysteresis one switch, without
// (h = 0) one per crossing.
TEST(PathSwitching, GammaHysteresisOnTheStarCorner) {
  const Path star = Star(Vec2(0, 0), 10.0);
  const double b = star.start(1);
  for (double h : {0.5, 0.0}) {
    GammaSwitcher sw(h);
    std::vector<int> seq;
    for (int k = 0; k <= 400; ++k) {
      const double gamma = b - 0.4 + 0.002 * k + 0.2 * std::sin(0.3 * k);  // creeps forward, wobbles +-0.2 m
      seq.push_back(sw.Update(star, gamma));
    }
    int back = 0;
    for (size_t k = 1; k < seq.size(); ++k) back += seq[k] < seq[k - 1];
    std::printf("[ measured ] gamma wobbling +-0.2 m across a star corner, h = %.1f m: %d switches\n", h,
                sw.switches());
    if (h > 0) {
      EXPECT_EQ(sw.switches(), 1) << "h = " << h;
      EXPECT_EQ(back, 0);
    } else {
      EXPECT_GE(sw.switches(), 10) << "without hysteresis the wobble chatters (the test can fail)";
      EXPECT_GE(back, 2);
    }
  }
  // Going back by more than the band is a real switch back.
  GammaSwitcher sw(0.5);
  EXPECT_EQ(sw.Update(star, b + 0.1), 1);
  EXPECT_EQ(sw.Update(star, b - 0.49), 1);
  EXPECT_EQ(sw.Update(star, b - 0.51), 0);
  EXPECT_EQ(sw.switches(), 2);
  // Inside the band the reference is the new leg extended before its start.
  GammaSwitcher s2(0.5);
  s2.Update(star, b + 0.1);
  const PathPoint r = ReferenceAt(star, &s2, b - 0.3);
  EXPECT_EQ(r.section, 1);
  EXPECT_NEAR(r.s, -0.3, 1e-12);
  ExpectVec(r.p, star.section(1).start() - 0.3 * star.section(1).Tangent(0), 1e-12);
  ExpectVec(r.d1, star.section(1).Tangent(0), 1e-15);
}

// The vehicle's own tracker near a star corner, for points that wobble in
// several ways; a naive "nearest of the two sections" rule switches on every
// wobble, the tracker once.
TEST(PathSwitching, PointTrackerDoesNotChatterAtStarCorners) {
  const Path star = Star(Vec2(0, 0), 10.0);
  const Vec2 C = star.section(1).start();
  const Vec2 t0 = star.section(0).Tangent(0), t1 = star.section(1).Tangent(0);
  const Vec2 bis = (t1 - t0).normalized();       // into the corner's opening (inside)
  const Vec2 across(-bis.y(), bis.x());          // across the bisector
  struct Wobble {
    const char* name;
    std::function<Vec2(double)> p;
  };
  const std::vector<Wobble> wobbles = {
      // Along the bisector of the corner, crossing nothing but wobbling across it.
      {"across the bisector, inside", [&](double k) { return Vec2(C + 1.0 * bis + 0.2 * std::sin(0.7 * k) * across); }},
      {"across the bisector, outside", [&](double k) { return Vec2(C - 1.0 * bis + 0.2 * std::sin(0.7 * k) * across); }},
      {"small circle about the corner", [&](double k) { return Vec2(C + 0.2 * TangentOf(0.5 * k)); }},
      {"past the corner and back along leg 0",
       [&](double k) { return Vec2(C + 0.2 * std::sin(0.7 * k) * t0 + 0.05 * bis); }},
  };
  for (const Wobble& w : wobbles) {
    PointTracker tr(0.5), bare(0.0);
    // Arrive along leg 0, then wobble.
    for (double s = 0; s < star.section(0).length() - 3; s += 0.5) {
      tr.Update(star, star.section(0).Position(s));
      bare.Update(star, star.section(0).Position(s));
    }
    ASSERT_EQ(tr.index(), 0);
    int naive = 0, naive_prev = -1, back = 0, prev = 0;
    for (int k = 0; k < 300; ++k) {
      const Vec2 p = w.p(k);
      const int i = tr.Update(star, p).section;
      bare.Update(star, p);
      back += i < prev;
      prev = i;
      const int nearest = star.section(1).Closest(p).distance() < star.section(0).Closest(p).distance() ? 1 : 0;
      naive += naive_prev >= 0 && nearest != naive_prev;
      naive_prev = nearest;
    }
    std::printf("[ measured ] %s: tracker %d switch(es), without hysteresis %d, naive nearest-section rule %d\n",
                w.name, tr.switches(), bare.switches(), naive);
    EXPECT_EQ(tr.switches(), 1) << w.name;
    EXPECT_EQ(back, 0) << w.name;
    if (std::string(w.name).find("outside") == std::string::npos) {
      EXPECT_GE(naive, 20) << w.name << ": the naive rule chatters here (the scenario is a hard one)";
      EXPECT_GE(bare.switches(), 20) << w.name << ": and so does the tracker without hysteresis";
    }
  }
}

TEST(PathSwitching, PointTrackerFollowsTheStarAndCutCorners) {
  const Path star = Star(Vec2(0, 0), 10.0);
  // Exactly on the path: four switches, along-track = the arc length.
  PointTracker tr(0.5);
  double last_along = 0;
  for (double g = 0; g <= star.length(); g += 0.05) {
    const Projection p = tr.Update(star, star.Position(g));
    EXPECT_NEAR(p.along, g, 1e-9);
    EXPECT_NEAR(p.nearest.cte, 0.0, 1e-9);
    EXPECT_GE(p.along, last_along - 1e-12);
    last_along = p.along;
  }
  EXPECT_EQ(tr.switches(), 4);
  EXPECT_TRUE(tr.Update(star, star.section(4).End() + 0.1 * star.section(4).Tangent(star.section(4).length())).past_end);
  // Cutting a corner inside (as LOS does): the point never passes the end of
  // leg 0 but gets onto leg 1; the tracker switches once it is clearly nearer.
  PointTracker cut(0.5);
  const Section& l0 = star.section(0);
  const Section& l1 = star.section(1);
  for (double s = 0; s < l0.length() - 2; s += 0.2) cut.Update(star, l0.Position(s));
  const Vec2 a = l0.Position(l0.length() - 2), b = l1.Position(2);
  for (double f = 0; f <= 1; f += 0.01) cut.Update(star, a + f * (b - a));
  for (double s = 2; s < 8; s += 0.2) cut.Update(star, l1.Position(s));
  EXPECT_EQ(cut.index(), 1);
  EXPECT_EQ(cut.switches(), 1);
  EXPECT_NEAR(cut.Update(star, l1.Position(8)).along, star.start(1) + 8, 1e-9);
}

TEST(PathSwitching, PointTrackerLapsAndApproach) {
  // Two laps: one switch, at the lap boundary; progress counts both laps.
  const Path c = Circle(Vec2(0, 0), 5.0, 0, +1, 2);
  PointTracker tr(0.5);
  double along = 0;
  for (double a = 0; a <= 4 * kPi + 1e-9; a += 2 * kDeg) along = tr.Update(c, 5.3 * TangentOf(a)).along;
  EXPECT_EQ(tr.switches(), 1);
  EXPECT_NEAR(along, 20 * kPi, 1e-9);
  EXPECT_TRUE(tr.Update(c, 5.3 * TangentOf(4 * kPi + 0.01)).past_end);
  // Approach from far away: a vehicle that starts nearer leg 2 of a lawnmower
  // than leg 0 is not counted as having progressed there.
  const Path lm = Lawnmower({});
  PointTracker ap(0.5);
  const Projection p = ap.Update(lm, Vec2(-3, 12));  // west of the start, level with leg 2's line
  EXPECT_EQ(p.section, 0);
  EXPECT_EQ(p.along, 0.0);
}

// ------------------------------------------------------------ virtual target

TEST(VirtualTarget, IntegratesAndStaysOnThePath) {
  VirtualTarget vt;
  vt.Step(1.0, 0.1, 10);  // semi-implicit Euler: gamma_dot first
  EXPECT_DOUBLE_EQ(vt.gamma_dot(), 0.1);
  EXPECT_DOUBLE_EQ(vt.gamma(), 0.01);
  vt.Step(-5.0, 0.1, 10);  // would go below 0
  EXPECT_EQ(vt.gamma(), 0.0);
  EXPECT_EQ(vt.gamma_dot(), 0.0);
  for (int k = 0; k < 1000 && !vt.done(); ++k) vt.Step(1.0, 0.1, 10);
  EXPECT_TRUE(vt.done());
  EXPECT_EQ(vt.gamma(), 10.0);
  EXPECT_EQ(vt.gamma_dot(), 0.0);
}

// ------------------------------------------------------------ metrics

TEST(MissionMetrics, ApproachEndsWhenThePathIsReachedOrCrossed) {
  MissionMetrics m(0.1, 10.0);
  m.Add(0.0, -3.0, 0, false);
  m.Add(1.0, -1.0, 1, false);
  EXPECT_FALSE(m.approached());
  EXPECT_TRUE(std::isnan(m.max_abs_cte_after_approach()));
  m.Add(2.0, 0.4, 2, false);  // crossed the path (sign change): approach over
  EXPECT_TRUE(m.approached());
  EXPECT_EQ(m.approach_time(), 2.0);
  m.Add(3.0, -0.2, 3, false);
  m.Add(4.0, 0.0, 10, true);   // done
  m.Add(5.0, 9.0, 12, false);  // after done: not counted (but progress is)
  EXPECT_DOUBLE_EQ(m.max_abs_cte_after_approach(), 0.4);
  EXPECT_DOUBLE_EQ(m.rms_cte_after_approach(), std::sqrt((0.16 + 0.04) / 3));
  EXPECT_DOUBLE_EQ(m.mean_abs_cte(), (3 + 1 + 0.4 + 0.2 + 0) / 5);
  EXPECT_EQ(m.completion_time(), 4.0);
  EXPECT_EQ(m.path_completed(), 1.0);
  // Reaching the tolerance band without crossing also ends the approach.
  MissionMetrics n(0.1, 10.0);
  n.Add(0, 2.0, 0, false);
  n.Add(1, 0.09, 5, false);
  EXPECT_EQ(n.approach_time(), 1.0);
  EXPECT_DOUBLE_EQ(n.max_abs_cte_after_approach(), 0.09);
  EXPECT_DOUBLE_EQ(n.path_completed(), 0.5);
  EXPECT_TRUE(std::isnan(n.completion_time()));
}

// ------------------------------------------------------------ the world-file mission

struct RawParams {
  std::vector<std::string> keys, values;
  std::vector<int> lines;
  void Add(const std::string& k, const std::string& v, int line) {
    keys.push_back(k);
    values.push_back(v);
    lines.push_back(line);
  }
  Params Get() const {
    std::vector<fathom_param> raw;
    for (size_t i = 0; i < keys.size(); ++i) raw.push_back({keys[i].c_str(), values[i].c_str(), lines[i], 0});
    return Params(raw.data(), static_cast<int>(raw.size()), 1);
  }
};

std::string ErrorOf(const RawParams& r, std::string* key = nullptr, int* line = nullptr) {
  try {
    ReadMission(r.Get());
  } catch (const ParamError& e) {
    if (key) *key = e.key();
    if (line) *line = e.line();
    return e.what();
  }
  return "";
}

TEST(MissionConfig, ReadsGeneratorsPrimitivesAndSpeeds) {
  RawParams r;
  r.Add("path.depth", "2", 3);
  r.Add("path.lawnmower.legs", "2", 4);
  r.Add("path.lawnmower.length", "10", 4);
  r.Add("path.lawnmower.spacing", "4", 4);
  r.Add("path.line.end", "-5 4", 5);
  r.Add("path.line.end", "-5 0", 6);  // same key twice: a second <line>
  r.Add("speed.u", "0.3", 7);
  const Mission m = ReadMission(r.Get());
  EXPECT_EQ(m.path.size(), 3 + 2);
  EXPECT_NEAR(m.path.length(), 20 + 2 * kPi + 5 + 4, 1e-12);
  EXPECT_EQ(m.depth, 2.0);
  EXPECT_EQ(m.speed, std::vector<double>(5, 0.3));
  ExpectVec(m.path.section(4).End(), Vec2(-5, 0), 1e-12);

  RawParams c;
  c.Add("path.circle.center", "1 2", 3);
  c.Add("path.circle.radius", "5", 3);
  c.Add("path.circle.laps", "2", 3);
  c.Add("speed.sections", "0.3 1.0", 4);
  const Mission mc = ReadMission(c.Get());
  EXPECT_TRUE(mc.has_circle);
  ExpectVec(mc.circle_center, Vec2(1, 2), 0);
  EXPECT_EQ(mc.speed, (std::vector<double>{0.3, 1.0}));
}

TEST(MissionConfig, ErrorsNameTheKeyAndLine) {
  std::string key;
  int line = 0;
  RawParams none;
  none.Add("speed.u", "0.3", 2);
  EXPECT_NE(ErrorOf(none, &key).find("no path"), std::string::npos);
  RawParams bad;
  bad.Add("path.lawnmower.turn_radius", "4", 5);
  bad.Add("speed.u", "0.3", 6);
  EXPECT_NE(ErrorOf(bad, &key, &line).find("does not fit"), std::string::npos);
  EXPECT_EQ(key, "path.lawnmower.turn_radius");
  EXPECT_EQ(line, 5);
  RawParams gap;
  gap.Add("path.line.start", "0 0", 3);
  gap.Add("path.line.end", "1 0", 3);
  gap.Add("path.circle.radius", "5", 4);
  gap.Add("speed.u", "0.3", 6);
  EXPECT_NE(ErrorOf(gap, &key, &line).find("must join"), std::string::npos);
  EXPECT_EQ(line, 4);
  RawParams nospeed;
  nospeed.Add("path.circle.radius", "5", 4);
  EXPECT_NE(ErrorOf(nospeed, &key).find("<speed u="), std::string::npos);
  RawParams count;
  count.Add("path.circle.radius", "5", 4);
  count.Add("speed.sections", "0.3 0.4", 5);
  EXPECT_NE(ErrorOf(count, &key).find("the path has 1"), std::string::npos);
  EXPECT_EQ(key, "speed.sections");
  RawParams dir;
  dir.Add("path.star.direction", "clockwise", 4);
  dir.Add("speed.u", "1", 5);
  EXPECT_NE(ErrorOf(dir, &key).find("expected cw or ccw"), std::string::npos);
  EXPECT_EQ(key, "path.star.direction");
  RawParams odd;
  odd.Add("path.waypoints.points", "0 0 1", 4);
  odd.Add("speed.u", "1", 5);
  EXPECT_NE(ErrorOf(odd, &key).find("x y pairs"), std::string::npos);
}

// A fuzz finding (fuzz_plugin_params): a circle of radius 6.7e77 m made a path
// whose polyline point count overflowed an int. A path is bounded (1000 km
// from the origin and long) and so is its polyline (10^6 points), at the
// element's line; the bounds themselves are accepted.
TEST(MissionConfig, PathsAndTheirPolylineAreBounded) {
  std::string key;
  int line = 0;
  const auto circle = [](const std::string& center, const std::string& radius, const std::string& spacing) {
    RawParams r;
    r.Add("path.circle.center", center, 3);
    r.Add("path.circle.radius", radius, 3);
    r.Add("speed.u", "0.4", 4);
    if (!spacing.empty()) r.Add("path_spacing", spacing, 2);
    return r;
  };
  const std::string huge = ErrorOf(circle("1 0", "666666666666666666666666666666666666666666666666666666666666666666666666666666", ""), &key, &line);
  EXPECT_NE(huge.find("at most 1000 km long"), std::string::npos) << huge;
  EXPECT_EQ(key, "path.circle");
  EXPECT_EQ(line, 3);
  const std::string far = ErrorOf(circle("1e7 0", "5", ""), &key, &line);
  EXPECT_NE(far.find("within 1000 km of the origin"), std::string::npos) << far;
  // 2 pi r = 1e6 m exactly is allowed; at the default 0.2 m spacing it is 5e6 points.
  const std::string r_max = "159154.94309189533";  // 1e6 / (2 pi), rounded down
  const std::string points = ErrorOf(circle("0 0", r_max, "0.2"), &key, &line);
  EXPECT_NE(points.find("at most 10^6 points"), std::string::npos) << points;
  EXPECT_EQ(key, "path_spacing");
  EXPECT_EQ(line, 2);
  EXPECT_EQ(ErrorOf(circle("0 0", r_max, "1")), "");
  EXPECT_EQ(ErrorOf(circle("0 0", "5", "1e-4")), "");  // 31.4 m / 1e-4 m = 3.1e5 points
  EXPECT_NE(ErrorOf(circle("0 0", "5", "1e-5")).find("at most 10^6 points"), std::string::npos);
}

}  // namespace
}  // namespace fathom::path
