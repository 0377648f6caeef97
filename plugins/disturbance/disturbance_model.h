// disturbance — an environment-kind world plugin: an external wrench on one
// vehicle over a time window, e.g. the thesis's 1 N m yaw torque from 20 s to
// 40 s (§5.2.4, Figure 5.11) as one element directly under <world>:
//
//   <disturbance vehicle="rov" frame="body" from="20" to="40" wrench="0 0 0 0 0 1"/>
//
// (the world loader turns each <disturbance> into an instance of this plugin
// whose parameters are its attributes; <plugin file="disturbance" .../> under
// <world>, or inside a <vehicle>, is the same thing).
//
// Output: w(t) is ADDED to "v/wrench" (body FRD, at the body origin: X Y Z in N,
// K M N in N m) every physics step with from <= t < to, so it acts with the
// thrusters and the hydrodynamics but is not commanded: it never appears in
// "tau". The running sum of every disturbance on a vehicle is also kept in the
// bus signal "v/disturbance" (6, body FRD) and logged as dist_X ... dist_N.
//
// Shapes (s = t - from):
//   constant   w = wrench
//   sine       w = offset + amplitude .* sin(2 pi frequency s + phase)   (per component)
// Frames:
//   body   w is body FRD (it turns with the vehicle);
//   world  the force is a fixed NED vector and the moment is about NED axes,
//          both acting at the body origin: w_body = [R^T F; R^T M] with
//          R = Rz(yaw) Ry(pitch) Rx(roll) (body -> NED, Fossen 2011 eq. 2.18),
//          the vehicle's attitude from "v/state" at the start of the step.
// Times: t is the start time of the step; comparisons allow 1e-6 physics
// steps of round-off, so from="20" at a 1 ms step starts exactly at step 20000
// whatever the binary rounding of 20000 * 0.001. The plugin must run every
// physics step ("wrench" is rebuilt each step); a rate= is an error.
//
// Parameters:
//   name        type     default      unit     meaning
//   vehicle     string   (the only)   -        vehicle it acts on; required with several vehicles
//   frame       string   body         -        body | world
//   from        double   0            s        start (inclusive)
//   to          double   inf          s        end (exclusive), > from
//   wrench      vector6  -            N, N m   constant shape
//   amplitude   vector6  -            N, N m   sine shape (instead of wrench)
//   frequency   double   -            Hz       sine frequency, > 0 (required with amplitude)
//   phase       double   0            rad      sine phase at t = from
//   offset      vector6  0 0 0 0 0 0  N, N m   added to the sine
//
// Examples:
//   <disturbance vehicle="rov" from="20" to="40" wrench="0 0 0 0 0 1"/>
//   <disturbance vehicle="rov" frame="world" from="0" wrench="2 0 0 0 0 0"/>   <!-- 2 N toward north -->
//   <disturbance vehicle="auv" amplitude="0 5 0 0 0 0" frequency="0.1" offset="0 1 0 0 0 0"/>
#ifndef FATHOM_PLUGINS_DISTURBANCE_DISTURBANCE_MODEL_H_
#define FATHOM_PLUGINS_DISTURBANCE_DISTURBANCE_MODEL_H_

#include <cmath>
#include <limits>

#include <Eigen/Core>
#include <fathom/math/fossen.h>

namespace fathom::disturbance {

using Vector6d = Eigen::Matrix<double, 6, 1>;

struct Disturbance {
  enum class Shape { kConstant, kSine };
  enum class Frame { kBody, kWorld };
  Shape shape = Shape::kConstant;
  Frame frame = Frame::kBody;
  double from = 0.0;
  double to = std::numeric_limits<double>::infinity();
  Vector6d wrench = Vector6d::Zero();     // constant
  Vector6d amplitude = Vector6d::Zero();  // sine
  Vector6d offset = Vector6d::Zero();
  double frequency = 0.0, phase = 0.0;
};

// from <= t < to, with `tol` seconds of slack for round-off in t.
inline bool Active(const Disturbance& d, double t, double tol) { return t + tol >= d.from && t + tol < d.to; }

// The wrench in the disturbance's own frame at time t (zero outside the
// window). The window is tested at t_window: the start of the physics step
// when t is an intermediate (RK4 stage) time, so the disturbance switches on
// and off at step boundaries and acts over the whole step it is on in.
inline Vector6d Evaluate(const Disturbance& d, double t, double tol, double t_window) {
  if (!Active(d, t_window, tol)) return Vector6d::Zero();
  if (d.shape == Disturbance::Shape::kConstant) return d.wrench;
  const double s = std::sin(2.0 * M_PI * d.frequency * (t - d.from) + d.phase);
  return d.offset + s * d.amplitude;
}
inline Vector6d Evaluate(const Disturbance& d, double t, double tol = 0.0) { return Evaluate(d, t, tol, t); }


// A wrench given in NED axes (force at and moment about the body origin) in body FRD axes.
inline Vector6d BodyFromWorld(const Vector6d& w_ned, double roll, double pitch, double yaw) {
  const Eigen::Matrix3d Rt = math::Rzyx(roll, pitch, yaw).transpose();
  Vector6d w;
  w.head<3>() = Rt * w_ned.head<3>();
  w.tail<3>() = Rt * w_ned.tail<3>();
  return w;
}

// The body-frame wrench on a vehicle with attitude (roll, pitch, yaw) at time t.
inline Vector6d BodyWrench(const Disturbance& d, double t, double roll, double pitch, double yaw, double tol = 0.0,
                           double t_window = -1.0) {
  const Vector6d w = Evaluate(d, t, tol, t_window < 0 ? t : t_window);
  return d.frame == Disturbance::Frame::kWorld ? BodyFromWorld(w, roll, pitch, yaw) : w;
}

}  // namespace fathom::disturbance

#endif  // FATHOM_PLUGINS_DISTURBANCE_DISTURBANCE_MODEL_H_
