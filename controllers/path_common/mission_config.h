// A mission from the world file: a path plus a speed profile (adapter code:
// reads fathom::Params; the geometry is in path.h and generators.h).
//
//   <plugin file="aguiar" rate="10">
//     <path depth="2">                          <!-- depth: optional, m (NED z) -->
//       <lawnmower legs="4" length="20" spacing="5" turn_radius="2.5" start="0 0" heading="0" side="starboard"/>
//     </path>
//     <speed u="0.3"/>                          <!-- m/s; sections="0.3 0.2 ..." per section -->
//   </plugin>
//
// Path elements (children of <path>; several are joined in document order and
// must meet end to start; angles in rad, NED, from north clockwise):
//   element      attribute     default     meaning
//   <lawnmower>  legs          4           number of straight legs (>= 1)
//                length        20 m        leg length
//                spacing       5 m         distance between legs
//                turn_radius   spacing/2   radius of the turns (<= spacing/2)
//                start         "0 0"       x y of the first leg's start, m
//                heading       0           direction of the first leg
//                side          starboard   the legs advance to starboard | port
//   <star>       center        "0 0"       x y, m
//                radius        10 m        circumradius of the five corners
//                heading       0           angle of corner 1 seen from the centre
//                direction     cw          cw | ccw
//   <circle>     center        "0 0"       x y, m
//                radius        (required)  m
//                start_angle   0           angle of the start point seen from the centre
//                direction     cw          cw | ccw
//                laps          1           one section per lap
//   <waypoints>  points        (required)  "x0 y0  x1 y1  ..." (at least two points)
//                turn_radius   0           > 0: corners rounded by tangent arcs
//   <line>       start         previous end (required for the first element)
//                end           (required)
//   <arc>        center        (required)  x y
//                radius        (required)
//                start_angle   (required)  angle of the arc's start seen from the centre
//                sweep         (required)  rad, > 0 clockwise, < 0 counter-clockwise
// Speed profile: <speed u="0.3"/> (m/s, > 0) the speed along the path
// (v_d of eq. 2.2 / 2.3, the surge reference of LOS); sections="..." one
// speed per path section instead (the section count of each element is in
// docs/controllers/guidance.md).
// Plugin attributes shared by the three guidance plugins:
//   switch_hysteresis   0.5 m   section switching band (section_switcher.h)
//   approach_tolerance  0.1 m   end of the initial approach (mission_metrics.h)
//   path_spacing        0.2 m   spacing of the "path_xy" polyline for the renderer
// Bounds: the path starts within 1000 km of the origin and is at most 1000 km
// long; path_spacing gives the polyline at most 10^6 points.
//
// Repeated elements inside <path> reach the plugin with the same key; an
// element ends where the next one starts on another line or repeats an
// attribute. Write one path element per line.
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_MISSION_CONFIG_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_MISSION_CONFIG_H_

#include <fathom/plugin.hpp>

#include <cmath>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "generators.h"
#include "mission_metrics.h"
#include "path.h"
#include "section_switcher.h"

namespace fathom::path {

// A path starts within this distance of the origin and is at most this long (m).
constexpr double kMaxPathExtent = 1e6;
// The most points of the "path_xy" polyline (path length / path_spacing).
constexpr double kMaxPathPoints = 1e6;

struct Mission {
  Path path;
  std::vector<double> speed;  // per section, m/s
  double depth = std::numeric_limits<double>::quiet_NaN();  // NaN: the vehicle's own
  bool has_circle = false;    // the path has a <circle> element
  Vec2 circle_center = Vec2::Zero();  // the first <circle>'s centre
  double hysteresis = kDefaultHysteresis;
  double approach_tolerance = kDefaultApproachTolerance;
  double spacing = 0.2;
  double SpeedAt(int section) const { return speed.at(section); }
};

inline std::vector<ParamSpec> MissionParamSpecs() {
  std::vector<ParamSpec> p;
  const auto add = [&](const std::string& k, const char* type, const char* def, const char* unit, const char* help,
                       int size = 0) { p.push_back(Param(k, type, def, unit, help, size)); };
  add("path.depth", "double", "-", "m", "depth of the path (NED z) for path_ref; default: the vehicle's depth");
  add("path.lawnmower.legs", "int", "4", "", "number of straight legs");
  add("path.lawnmower.length", "double", "20", "m", "leg length");
  add("path.lawnmower.spacing", "double", "5", "m", "distance between legs");
  add("path.lawnmower.turn_radius", "double", "spacing/2", "m", "turn radius (<= spacing/2)");
  add("path.lawnmower.start", "vector", "0 0", "m", "x y of the first leg's start (NED)", 2);
  add("path.lawnmower.heading", "double", "0", "rad", "direction of the first leg, from north clockwise");
  add("path.lawnmower.side", "string", "starboard", "", "the legs advance to starboard or port of the first");
  add("path.star.center", "vector", "0 0", "m", "x y of the centre", 2);
  add("path.star.radius", "double", "10", "m", "circumradius of the five corners");
  add("path.star.heading", "double", "0", "rad", "angle of corner 1 seen from the centre");
  add("path.star.direction", "string", "cw", "", "cw or ccw");
  add("path.circle.center", "vector", "0 0", "m", "x y of the centre", 2);
  add("path.circle.radius", "double", "", "m", "radius (required)");
  add("path.circle.start_angle", "double", "0", "rad", "angle of the start point seen from the centre");
  add("path.circle.direction", "string", "cw", "", "cw or ccw");
  add("path.circle.laps", "int", "1", "", "number of laps (one section each)");
  add("path.waypoints.points", "vector", "", "m", "x0 y0 x1 y1 ... (required)");
  add("path.waypoints.turn_radius", "double", "0", "m", "> 0: corners rounded by arcs of this radius");
  add("path.line.start", "vector", "previous end", "m", "x y of the start", 2);
  add("path.line.end", "vector", "", "m", "x y of the end (required)", 2);
  add("path.arc.center", "vector", "", "m", "x y of the centre (required)", 2);
  add("path.arc.radius", "double", "", "m", "radius (required)");
  add("path.arc.start_angle", "double", "", "rad", "angle of the start seen from the centre (required)");
  add("path.arc.sweep", "double", "", "rad", "swept angle, > 0 clockwise (required)");
  add("speed.u", "double", "", "m/s", "speed along the path (required unless sections is given)");
  add("speed.sections", "vector", "", "m/s", "one speed per path section instead of u");
  add("switch_hysteresis", "double", "0.5", "m", "section switching hysteresis (no chattering at corners)");
  add("approach_tolerance", "double", "0.1", "m", "|cte| that ends the initial approach (metrics)");
  add("path_spacing", "double", "0.2", "m", "point spacing of the path_xy polyline");
  return p;
}

namespace detail {

struct Element {
  std::string name;
  int line = 0;
  Params params;  // keys without the "path.<name>." prefix
};

// Splits the path.* entries into elements (see the header comment).
inline std::vector<Element> PathElements(const Params& params) {
  std::vector<Element> out;
  std::vector<Params::Entry> cur;
  std::set<std::string> seen;
  std::string name;
  int line = -1;
  const auto flush = [&] {
    if (cur.empty()) return;
    std::vector<fathom_param> raw;
    for (const Params::Entry& e : cur) raw.push_back({e.key.c_str(), e.value.c_str(), e.line, e.index});
    out.push_back({name, line, Params(raw.data(), static_cast<int>(raw.size()), line)});
    cur.clear();
    seen.clear();
  };
  for (const Params::Entry& e : params.entries()) {
    if (e.key.rfind("path.", 0) != 0 || e.key == "path.depth") continue;
    const std::string rest = e.key.substr(5);
    const size_t dot = rest.find('.');
    const std::string el = rest.substr(0, dot), attr = dot == std::string::npos ? "" : rest.substr(dot + 1);
    if (el != name || e.line != line || seen.count(attr)) {
      flush();
      name = el;
      line = e.line;
    }
    seen.insert(attr);
    Params::Entry sub = e;
    sub.key = attr;
    cur.push_back(sub);
  }
  flush();
  return out;
}

inline Vec2 Point(const Element& el, const std::string& key, const Vec2& def, bool required = false) {
  const std::string full = "path." + el.name + "." + key;
  if (!el.params.Has(key)) {
    if (required) throw ParamError(full, el.line, "<" + el.name + "> needs " + key + "=\"x y\"");
    return def;
  }
  try {
    const std::vector<double> v = el.params.Vector(key, {}, 2);
    return Vec2(v[0], v[1]);
  } catch (const ParamError& e) {
    throw ParamError(full, e.line(), e.what());
  }
}
inline double Number(const Element& el, const std::string& key, double def, bool required = false) {
  const std::string full = "path." + el.name + "." + key;
  if (!el.params.Has(key)) {
    if (required) throw ParamError(full, el.line, "<" + el.name + "> needs " + key + "=\"...\"");
    return def;
  }
  try {
    return el.params.Double(key, def);
  } catch (const ParamError& e) {
    throw ParamError(full, e.line(), e.what());
  }
}
inline int Integer(const Element& el, const std::string& key, int def) {
  try {
    return el.params.Int(key, def);
  } catch (const ParamError& e) {
    throw ParamError("path." + el.name + "." + key, e.line(), e.what());
  }
}
inline int Direction(const Element& el, const std::string& key, const char* plus, const char* minus) {
  const std::string v = el.params.String(key, plus);
  if (v == plus) return +1;
  if (v == minus) return -1;
  throw ParamError("path." + el.name + "." + key, el.params.Line(key),
                   std::string("expected ") + plus + " or " + minus + ", got '" + v + "'");
}

}  // namespace detail

// Reads <path>, <speed> and the shared attributes; throws ParamError.
inline Mission ReadMission(const Params& params) {
  using detail::Element;
  Mission m;
  const std::vector<Element> elements = detail::PathElements(params);
  if (elements.empty())
    throw ParamError("path", params.line(),
                     "no path: add <path> with one of <lawnmower/>, <star/>, <circle/>, <waypoints/>, <line/>, <arc/>");
  for (const Element& el : elements) {
    const std::string prefix = "path." + el.name + ".";
    Path piece;
    try {
      if (el.name == "lawnmower") {
        LawnmowerSpec s;
        s.legs = detail::Integer(el, "legs", 4);
        s.length = detail::Number(el, "length", 20.0);
        s.spacing = detail::Number(el, "spacing", 5.0);
        s.turn_radius = detail::Number(el, "turn_radius", 0.5 * s.spacing);
        s.start = detail::Point(el, "start", Vec2::Zero());
        s.heading = detail::Number(el, "heading", 0.0);
        s.side = detail::Direction(el, "side", "starboard", "port");
        piece = Lawnmower(s);
      } else if (el.name == "star") {
        piece = Star(detail::Point(el, "center", Vec2::Zero()), detail::Number(el, "radius", 10.0),
                     detail::Number(el, "heading", 0.0), detail::Direction(el, "direction", "cw", "ccw"));
      } else if (el.name == "circle") {
        const Vec2 c = detail::Point(el, "center", Vec2::Zero());
        piece = Circle(c, detail::Number(el, "radius", 0.0, true), detail::Number(el, "start_angle", 0.0),
                       detail::Direction(el, "direction", "cw", "ccw"), detail::Integer(el, "laps", 1));
        if (!m.has_circle) {
          m.has_circle = true;
          m.circle_center = c;
        }
      } else if (el.name == "waypoints") {
        if (!el.params.Has("points")) throw ParamError(prefix + "points", el.line, "<waypoints> needs points=\"x0 y0 x1 y1 ...\"");
        std::vector<double> v;
        try {
          v = el.params.Vector("points", {});
        } catch (const ParamError& e) {
          throw ParamError(prefix + "points", e.line(), e.what());
        }
        if (v.size() % 2 != 0)
          throw ParamError(prefix + "points", el.params.Line("points"),
                           "expected x y pairs, got " + std::to_string(v.size()) + " numbers");
        std::vector<Vec2> pts;
        for (size_t i = 0; i + 1 < v.size(); i += 2) pts.emplace_back(v[i], v[i + 1]);
        piece = Waypoints(pts, detail::Number(el, "turn_radius", 0.0));
      } else if (el.name == "line") {
        const bool first = m.path.empty();
        const Vec2 a = detail::Point(el, "start", first ? Vec2::Zero() : m.path.section(m.path.size() - 1).End(), first);
        piece.Append(Section::Line(a, detail::Point(el, "end", Vec2::Zero(), true)));
      } else if (el.name == "arc") {
        piece.Append(Section::Arc(detail::Point(el, "center", Vec2::Zero(), true), detail::Number(el, "radius", 0, true),
                                  detail::Number(el, "start_angle", 0, true), detail::Number(el, "sweep", 0, true)));
      } else {
        throw ParamError("path." + el.name, el.line,
                         "unknown path element <" + el.name + ">" +
                             DidYouMean(el.name, {"lawnmower", "star", "circle", "waypoints", "line", "arc"}));
      }
    } catch (const GeneratorError& e) {
      throw ParamError(prefix + e.attribute(), el.params.Line(e.attribute()), "<" + el.name + ">: " + e.what());
    } catch (const std::invalid_argument& e) {
      throw ParamError("path." + el.name, el.line, "<" + el.name + ">: " + e.what());
    }
    try {
      m.path.Append(piece);
    } catch (const std::invalid_argument& e) {
      throw ParamError("path." + el.name, el.line, "<" + el.name + ">: " + e.what());
    }
    // Bounded: the path starts within kMaxPathExtent of the origin and is at
    // most that long, so every point of it is finite and the polyline below
    // has a countable number of points (a fuzzed circle of radius 1e78 m
    // overflowed its point count).
    const Vec2 start = m.path.section(0).start();
    if (!(m.path.length() <= kMaxPathExtent) || !(start.norm() <= kMaxPathExtent))
      throw ParamError("path." + el.name, el.line,
                       "<" + el.name + ">: the path must start within 1000 km of the origin and be at most 1000 km "
                       "long (here it starts " + FormatDouble(start.norm()) + " m away and is " +
                       FormatDouble(m.path.length()) + " m long)");
  }
  if (params.Has("path.depth")) m.depth = params.Double("path.depth", 0.0);

  const int n = m.path.size();
  if (params.Has("speed.sections")) {
    if (params.Has("speed.u"))
      throw ParamError("speed.sections", params.Line("speed.sections"), "give <speed u=...> or sections=..., not both");
    m.speed = params.Vector("speed.sections", {});
    if (static_cast<int>(m.speed.size()) != n)
      throw ParamError("speed.sections", params.Line("speed.sections"),
                       "expected one speed per path section: the path has " + std::to_string(n) + ", got " +
                           std::to_string(m.speed.size()));
    for (double v : m.speed)
      if (!(v > 0)) throw ParamError("speed.sections", params.Line("speed.sections"), "expected speeds > 0 m/s");
  } else {
    if (!params.Has("speed.u"))
      throw ParamError("speed", params.line(), "no speed profile: add <speed u=\"0.3\"/> (m/s along the path)");
    const double u = params.Double("speed.u", 0.0);
    params.Check(u > 0, "speed.u", "a speed > 0 m/s");
    m.speed.assign(n, u);
  }
  m.hysteresis = params.Double("switch_hysteresis", kDefaultHysteresis);
  params.Check(m.hysteresis >= 0, "switch_hysteresis", "a distance >= 0 m");
  m.approach_tolerance = params.Double("approach_tolerance", kDefaultApproachTolerance);
  params.Check(m.approach_tolerance > 0, "approach_tolerance", "a distance > 0 m");
  m.spacing = params.Double("path_spacing", 0.2);
  params.Check(m.spacing > 0, "path_spacing", "a spacing > 0 m");
  params.Check(m.path.length() / m.spacing <= kMaxPathPoints, "path_spacing",
               "a spacing that gives at most 10^6 points of the path_xy polyline (the path is " +
                   FormatDouble(m.path.length()) + " m long)");
  return m;
}

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_MISSION_CONFIG_H_
