// Which section of a composite path is "current", without chattering.
//
// The thesis's future work (§7.1) and its Figs. 5.17 and 5.19: the Farol
// stack's path-section logic switched back and forth between two sections
// near the star's corners, and the cross-track error chattered. Two trackers
// here, each with hysteresis, each moving at most to a neighbouring section
// at a time (so crossing legs of the star are never confused):
//
// 1. GammaSwitcher, on the virtual target's parameter gamma (aguiar, romulo):
//      forward  i -> i+1   when gamma >= g_{i+1}          (the joint, exactly)
//      back     i -> i-1   when gamma <  g_i - h
//    While g_i - h <= gamma < g_i after a forward switch, the reference stays
//    on section i, evaluated before its start (the line extended backwards,
//    the circle continued): the reference and its tangent stay smooth and
//    p'(gamma) does not flip between the two legs of a corner. gamma has to
//    come back by more than the band h before the old section is used again,
//    so an oscillation of gamma of amplitude below h/2 switches at most once.
//
// 2. PointTracker, on the vehicle's position (cross-track error, along-track
//    progress, the LOS projection). With d_j the distance from the vehicle to
//    the nearest point of the bounded section j (Closest, path.h) and s_i its
//    tracked, unclamped parameter on the current section i (Project with the
//    last value as hint, so it follows the vehicle round a circle, lap after
//    lap; kept within half a turn of an arc's ends):
//      forward  i -> i+1   when s_i >= L_i (past the end of i: then the
//                          nearest point of i is the joint and d_{i+1} <= d_i)
//                          or, in the second half of i (s_i > L_i/2), when
//                          d_{i+1} < d_i (nearer the next one, e.g. after
//                          cutting a corner inside)
//      back     i -> i-1   in the first half of i (s_i < L_i/2), when
//                          d_{i-1} < d_i - h (clearly nearer the previous one)
//    Like the gamma rule: eager forward, reluctant back. The two conditions
//    of one joint exclude each other, and d_i - d_{i+1} is 2-Lipschitz in the
//    position, so a vehicle wobbling by less than h/2 about any point
//    switches at most once. In the region outside a corner (beyond the end of
//    i and before the start of i+1) both distances are the distance to the
//    corner: no switch back. While a switch back is pending the cte is
//    measured to a section at most h farther than the nearest one. The
//    half-section conditions keep a vehicle that is still far from the path
//    (the initial approach) from being counted as progress along sections it
//    has not reached.
//    Reported: cte and the nearest point from d_i's point (the true nearest
//    point of the current section: on a full circle always the radial one);
//    along-track progress g_i + clamp(s_i, 0, L_i); the end is reached when
//    s_i >= L_i on the last section.
//
// h: `switch_hysteresis` (m, default 0.5). h = 0 is allowed (no hysteresis,
// for comparisons); h < 0 is an error.
#ifndef FATHOM_CONTROLLERS_PATH_COMMON_SECTION_SWITCHER_H_
#define FATHOM_CONTROLLERS_PATH_COMMON_SECTION_SWITCHER_H_

#include <stdexcept>

#include "path.h"

namespace fathom::path {

constexpr double kDefaultHysteresis = 0.5;

class GammaSwitcher {
 public:
  explicit GammaSwitcher(double hysteresis = kDefaultHysteresis) : h_(hysteresis) {
    if (!(hysteresis >= 0)) throw std::invalid_argument("switch hysteresis must be >= 0 m");
  }
  void Reset(int index = 0) {
    index_ = index;
    switches_ = 0;
  }
  // Running state: the section and the switch count (h_ is configuration).
  template <class S>
  void State(S& s) {
    s(index_, switches_);
  }
  int index() const { return index_; }
  int switches() const { return switches_; }
  double hysteresis() const { return h_; }

  // The current section for gamma; then evaluate it at gamma - path.start(i).
  int Update(const Path& path, double gamma) {
    const int n = path.size();
    while (index_ + 1 < n && gamma >= path.start(index_ + 1)) {
      ++index_;
      ++switches_;
    }
    while (index_ > 0 && gamma < path.start(index_) - h_) {
      --index_;
      ++switches_;
    }
    return index_;
  }

 private:
  double h_;
  int index_ = 0;
  int switches_ = 0;
};

// The vehicle against the path: current section, nearest point, cte, progress.
struct Projection {
  int section = 0;
  Nearest nearest;         // true nearest point of the current (bounded) section: cte
  double s_track = 0.0;    // tracked, unclamped parameter on the current section
  double s = 0.0;          // clamp(s_track, 0, L)
  double along = 0.0;      // g_i + s: along-track progress, m
  bool held = false;       // s_track outside [0, L] (before the start / past the end)
  bool past_end = false;   // last section and s_track >= L: the end is reached
  Vec2 tangent = Vec2::Zero();  // at s
  double curvature = 0.0;
};

class PointTracker {
 public:
  explicit PointTracker(double hysteresis = kDefaultHysteresis) : h_(hysteresis) {
    if (!(hysteresis >= 0)) throw std::invalid_argument("switch hysteresis must be >= 0 m");
  }
  void Reset(int index = 0) {
    index_ = index;
    hint_ = 0.0;
    switches_ = 0;
  }
  // Running state: the section, the tracked parameter and the switch count.
  template <class S>
  void State(S& s) {
    s(index_, hint_, switches_);
  }
  int index() const { return index_; }
  int switches() const { return switches_; }
  double hysteresis() const { return h_; }

  Projection Update(const Path& path, const Vec2& p) {
    const int n = path.size();
    double s = Track(path.section(index_), p, hint_);
    double d = path.section(index_).Closest(p).distance();
    int moved = 0;  // one direction per update
    for (int guard = 0; guard < n; ++guard) {
      const double L = path.section(index_).length();
      if (moved >= 0 && index_ + 1 < n) {
        const Section& next = path.section(index_ + 1);
        const Nearest cand = next.Closest(p);
        const bool past = s >= L;
        if (past || (s > 0.5 * L && cand.distance() < d)) {
          ++index_;
          ++switches_;
          moved = 1;
          // The new section's parameter continues from its start.
          s = Track(next, p, past ? 0.0 : cand.s_ext);
          d = cand.distance();
          continue;
        }
      }
      if (moved <= 0 && index_ > 0) {
        const Section& prev = path.section(index_ - 1);
        const Nearest cand = prev.Closest(p);
        if (s < 0.5 * L && cand.distance() < d - h_) {
          --index_;
          ++switches_;
          moved = -1;
          s = Track(prev, p, cand.s_ext);
          d = cand.distance();
          continue;
        }
      }
      break;
    }
    hint_ = s;
    const Section& sec = path.section(index_);
    Projection r;
    r.section = index_;
    r.nearest = sec.Closest(p);
    r.s_track = s;
    r.s = std::clamp(s, 0.0, sec.length());
    r.along = path.start(index_) + r.s;
    r.held = r.s != s;
    r.past_end = index_ + 1 == n && s >= sec.length();
    r.tangent = sec.Tangent(r.s);
    r.curvature = sec.curvature();
    return r;
  }

 private:
  // The section's parameter of p continued from `hint`, but never more than
  // half a turn before an arc's start or after its end (a vehicle passing
  // near the centre of a circle must not wind the parameter up).
  static double Track(const Section& sec, const Vec2& p, double hint) {
    const double s = sec.Project(p, hint);
    if (!sec.is_arc()) return s;
    const double half = kPi * sec.radius();
    if (s < -half || s > sec.length() + half) return sec.Closest(p).s_ext;
    return s;
  }

  double h_;
  int index_ = 0;
  double hint_ = 0.0;
  int switches_ = 0;
};

}  // namespace fathom::path

#endif  // FATHOM_CONTROLLERS_PATH_COMMON_SECTION_SWITCHER_H_
