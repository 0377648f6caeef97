// tests/support/foreign_log.h — logs that fathom did not make, for the
// identification tests and the coverage study (bench/identify_coverage.cc).
//
// Independent of fathom: includes nothing of it (no fathom/math/fossen.h, no
// sim/, no sysid/). A small fixed-step RK4 (1 ms) of two models written here
// from the equations, driven by continuously varying forces (multisines with
// random phases and a slow chirp, amplitude-modulated so that low and high
// speeds both occur) evaluated at the RK4 stage times, and sampled at `rate` Hz
// (50 by default): the logged wrench is the instantaneous force at the sample,
// which is NOT what acted between samples (what a real vehicle's log gives).
//
//   Planar3 (thesis eq. 3.16, written out in components; CoG at the origin):
//     (m - Xudot) u_dot = X + (m - Yvdot) v r + Xu u + Xuu u|u|
//     (m - Yvdot) v_dot = Y - (m - Xudot) u r + Yv v + Yvv v|v|
//     (Iz - Nrdot) r_dot = N - (Xudot - Yvdot) u v + Nr r + Nrr r|r|
//     yaw_dot = r
//     (the last row's u v term is the Munk moment, -(Xudot - Yvdot) u v with
//      Fossen's negative derivatives; the rigid-body m u v terms cancel).
//   Fossen6 (Kirchhoff's equations, Fossen 2011 eq. 3.10 with diagonal M_A,
//     M_RB = diag(m, m, m, Ix, Iy, Iz), CoG at the origin, in vector form):
//     M nu_dot = tau - [w x m v ; w x I w] - [w x a1 ; v x a1 + w x a2]
//                + D_lin nu_r + D_quad nu_r|nu_r| + [f_W + f_B ; r_b x f_B]
//     nu_r = nu - [R^T v_c ; 0] (constant NED current v_c, thesis form: M_A
//     multiplies nu_dot), a1 = M_A,lin v_r, a2 = M_A,ang w,
//     f_W = R^T [0 0 W], f_B = -R^T [0 0 B], ZYX Euler angles with
//     roll_dot = p + sin(roll) tan(pitch) q + cos(roll) tan(pitch) r,
//     pitch_dot = cos(roll) q - sin(roll) r,
//     yaw_dot = (sin(roll) q + cos(roll) r) / cos(pitch).
// Body FRD, SI. Noise: white Gaussian on u v w (sigma_lin), p q r (sigma_ang)
// and roll pitch yaw (sigma_att), std::mt19937_64 seeded with `seed`.
// `held`: the force is instead held over each sample interval (what a command
// updated at the log rate does), so that holding it is the exact reconstruction.
// Truth: BlueROV2 Heavy-like (models/bluerov2_heavy/bluerov2_heavy.urdf:
// m 11.5 kg, I diag(0.21, 0.245, 0.245), neutrally buoyant, r_b 0.02 m above
// the CoG), the coefficients of that URDF.
#ifndef FATHOM_TESTS_SUPPORT_FOREIGN_LOG_H_
#define FATHOM_TESTS_SUPPORT_FOREIGN_LOG_H_

#include <array>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace foreign_log {

struct Truth {
  double m = 11.5, I[3] = {0.21, 0.245, 0.245};
  // Fossen signs, order u v w p q r.
  double added[6] = {-27.08, -25.95, -29.9081, -1.0, -1.0, -1.0};
  double lin[6] = {-1.17, -1.17, -1.113, -0.5, -0.5, -0.5};
  double quad[6] = {-46.27, -46.27, -50.278, -1.0, -1.0, -1.0};
  double g = 9.81;
  double W() const { return m * g; }
  double B() const { return W(); }       // neutrally buoyant
  double r_b[3] = {0.0, 0.0, -0.02};     // FRD: 2 cm above the CoG
  // The entry of theta (sysid/structure.h order: Xudot..Nrdot, Xu..Nr, Xuu..Nrr).
  double Theta(int i) const { return i < 6 ? added[i] : i < 12 ? lin[i - 6] : quad[i - 12]; }
};

enum class Model { kPlanar3, kFossen6 };
enum class Excitation { kPlanar, kHeave, kAll };

struct Options {
  Model model = Model::kPlanar3;
  Excitation excitation = Excitation::kPlanar;
  double duration = 180.0;   // s
  double rate = 50.0;        // Hz
  double h = 0.001;          // RK4 step, s
  double sigma_lin = 0.0, sigma_ang = 0.0, sigma_att = 0.0;
  double current[3] = {0, 0, 0};  // NED, m/s (Fossen6 only)
  unsigned seed = 1;              // phases of the forces and the noise
  double force_scale = 1.0;
  bool held = false;              // the force held over each sample interval (a command at the log rate)
};

struct Sample {
  double t;
  double nu[6];   // u v w p q r
  double att[3];  // roll pitch yaw
  double tau[6];  // X Y Z K M N at t
};

// The continuously varying wrench: per DOF a multisine of 8 tones between
// f_lo and f_hi with phases from the seed, plus a chirp, times a slow envelope
// (0.35 .. 1) so that the log holds low and high speeds.
class Forces {
 public:
  Forces(const Options& o) {
    std::mt19937_64 rng(o.seed * 7919u + 17u);
    std::uniform_real_distribution<double> phase(0.0, 2.0 * M_PI);
    // Peak amplitudes (N, N m): u, v ~ 0.4-0.6 m/s, r ~ 0.5-1 rad/s.
    double amp[6] = {0, 0, 0, 0, 0, 0};
    if (o.excitation == Excitation::kPlanar) { amp[0] = 14; amp[1] = 14; amp[5] = 1.2; }
    if (o.excitation == Excitation::kHeave) { amp[0] = 6; amp[1] = 6; amp[2] = 16; amp[5] = 0.8; }
    if (o.excitation == Excitation::kAll) { amp[0] = 12; amp[1] = 12; amp[2] = 14; amp[3] = 0.25; amp[4] = 0.25; amp[5] = 1.0; }
    for (int d = 0; d < 6; ++d) {
      a_[d] = amp[d] * o.force_scale;
      for (int k = 0; k < kTones; ++k) {
        // Log-spaced tones, offset per DOF so the inputs are not coherent.
        f_[d][k] = 0.03 * std::pow(1.55, k) * (1.0 + 0.07 * d);
        ph_[d][k] = phase(rng);
      }
      chirp_ph_[d] = phase(rng);
      env_ph_[d] = phase(rng);
    }
    duration_ = o.duration;
  }
  void At(double t, double* tau) const {
    for (int d = 0; d < 6; ++d) {
      double s = 0.0;
      for (int k = 0; k < kTones; ++k) s += std::sin(2.0 * M_PI * f_[d][k] * t + ph_[d][k]);
      s /= std::sqrt(0.5 * kTones) * 2.0;
      // Chirp from 0.05 to 1.2 Hz over the log.
      const double f0 = 0.05, f1 = 1.2, T = duration_;
      s += 0.35 * std::sin(2.0 * M_PI * (f0 * t + 0.5 * (f1 - f0) * t * t / T) + chirp_ph_[d]);
      const double env = 0.675 + 0.325 * std::sin(2.0 * M_PI * t / 47.0 + env_ph_[d]);
      tau[d] = a_[d] * env * s;
    }
  }

 private:
  static constexpr int kTones = 8;
  double a_[6], f_[6][kTones], ph_[6][kTones], chirp_ph_[6], env_ph_[6], duration_ = 180;
};

// x = [u v w p q r roll pitch yaw]
inline void Planar3Derivative(const Truth& T, const double* x, const double* tau, double* xd) {
  const double u = x[0], v = x[1], r = x[5];
  const double mu = T.m - T.added[0], mv = T.m - T.added[1], mr = T.I[2] - T.added[5];
  for (int i = 0; i < 9; ++i) xd[i] = 0.0;
  xd[0] = (tau[0] + mv * v * r + T.lin[0] * u + T.quad[0] * u * std::fabs(u)) / mu;
  xd[1] = (tau[1] - mu * u * r + T.lin[1] * v + T.quad[1] * v * std::fabs(v)) / mv;
  xd[5] = (tau[5] - (T.added[0] - T.added[1]) * u * v + T.lin[5] * r + T.quad[5] * r * std::fabs(r)) / mr;
  xd[8] = r;
}

inline void Cross(const double* a, const double* b, double* c) {
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

// R^T v for ZYX Euler angles (body <- NED).
inline void NedToBody(double roll, double pitch, double yaw, const double* v, double* out) {
  const double cf = std::cos(roll), sf = std::sin(roll), ct = std::cos(pitch), st = std::sin(pitch);
  const double cp = std::cos(yaw), sp = std::sin(yaw);
  const double R[3][3] = {{cp * ct, -sp * cf + cp * st * sf, sp * sf + cp * cf * st},
                          {sp * ct, cp * cf + sf * st * sp, -cp * sf + st * sp * cf},
                          {-st, ct * sf, ct * cf}};
  for (int i = 0; i < 3; ++i) out[i] = R[0][i] * v[0] + R[1][i] * v[1] + R[2][i] * v[2];
}

inline void Fossen6Derivative(const Truth& T, const double* vc_ned, const double* x, const double* tau, double* xd) {
  const double* v = x;      // u v w
  const double* w = x + 3;  // p q r
  const double roll = x[6], pitch = x[7], yaw = x[8];
  double vc[3];
  NedToBody(roll, pitch, yaw, vc_ned, vc);
  const double vr[3] = {v[0] - vc[0], v[1] - vc[1], v[2] - vc[2]};
  double f[6];
  for (int i = 0; i < 6; ++i) f[i] = tau[i];
  // Rigid body (CoG at the origin): [w x m v ; w x I w].
  double mv[3] = {T.m * v[0], T.m * v[1], T.m * v[2]}, Iw[3] = {T.I[0] * w[0], T.I[1] * w[1], T.I[2] * w[2]};
  double c[3];
  Cross(w, mv, c);
  for (int i = 0; i < 3; ++i) f[i] -= c[i];
  Cross(w, Iw, c);
  for (int i = 0; i < 3; ++i) f[3 + i] -= c[i];
  // Added mass on the relative velocity: a1 = M_A,lin v_r, a2 = M_A,ang w.
  const double a1[3] = {-T.added[0] * vr[0], -T.added[1] * vr[1], -T.added[2] * vr[2]};
  const double a2[3] = {-T.added[3] * w[0], -T.added[4] * w[1], -T.added[5] * w[2]};
  Cross(w, a1, c);
  for (int i = 0; i < 3; ++i) f[i] -= c[i];
  Cross(vr, a1, c);
  for (int i = 0; i < 3; ++i) f[3 + i] -= c[i];
  Cross(w, a2, c);
  for (int i = 0; i < 3; ++i) f[3 + i] -= c[i];
  // Damping on nu_r.
  const double nr[6] = {vr[0], vr[1], vr[2], w[0], w[1], w[2]};
  for (int i = 0; i < 6; ++i) f[i] += T.lin[i] * nr[i] + T.quad[i] * nr[i] * std::fabs(nr[i]);
  // Weight and buoyancy.
  const double down[3] = {0, 0, 1};
  double z[3];
  NedToBody(roll, pitch, yaw, down, z);
  double fB[3] = {-T.B() * z[0], -T.B() * z[1], -T.B() * z[2]};
  for (int i = 0; i < 3; ++i) f[i] += T.W() * z[i] + fB[i];
  Cross(T.r_b, fB, c);
  for (int i = 0; i < 3; ++i) f[3 + i] += c[i];
  const double M[6] = {T.m - T.added[0], T.m - T.added[1], T.m - T.added[2],
                       T.I[0] - T.added[3], T.I[1] - T.added[4], T.I[2] - T.added[5]};
  for (int i = 0; i < 6; ++i) xd[i] = f[i] / M[i];
  const double cf = std::cos(roll), sf = std::sin(roll), ct = std::cos(pitch), tt = std::tan(pitch);
  xd[6] = w[0] + sf * tt * w[1] + cf * tt * w[2];
  xd[7] = cf * w[1] - sf * w[2];
  xd[8] = (sf * w[1] + cf * w[2]) / ct;
}

// The noise-free trajectory and the noisy samples.
inline std::vector<Sample> Generate(const Options& o, const Truth& T = Truth()) {
  const Forces F(o);
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double dt = 1.0 / o.rate;
  const int sub = std::max(1, static_cast<int>(std::lround(dt / o.h)));
  const double h = dt / sub;
  const size_t n = static_cast<size_t>(std::floor(o.duration * o.rate + 1e-9)) + 1;
  std::vector<Sample> out(n);
  double x[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};
  size_t k = 0;
  auto deriv = [&](double t, const double* s, double* d) {
    double tau[6];
    F.At(o.held ? k * dt : t, tau);
    if (o.model == Model::kPlanar3) Planar3Derivative(T, s, tau, d);
    else Fossen6Derivative(T, o.current, s, tau, d);
  };
  double t = 0.0;
  for (k = 0; k < n; ++k) {
    Sample& smp = out[k];
    smp.t = k * dt;
    F.At(smp.t, smp.tau);
    for (int i = 0; i < 6; ++i) smp.nu[i] = x[i] + (i < 3 ? o.sigma_lin : o.sigma_ang) * n01(rng);
    for (int i = 0; i < 3; ++i) smp.att[i] = x[6 + i] + o.sigma_att * n01(rng);
    if (k + 1 == n) break;
    for (int s = 0; s < sub; ++s) {
      t = k * dt + s * h;
      double k1[9], k2[9], k3[9], k4[9], y[9];
      deriv(t, x, k1);
      for (int i = 0; i < 9; ++i) y[i] = x[i] + 0.5 * h * k1[i];
      deriv(t + 0.5 * h, y, k2);
      for (int i = 0; i < 9; ++i) y[i] = x[i] + 0.5 * h * k2[i];
      deriv(t + 0.5 * h, y, k3);
      for (int i = 0; i < 9; ++i) y[i] = x[i] + h * k3[i];
      deriv(t + h, y, k4);
      for (int i = 0; i < 9; ++i) x[i] += h / 6.0 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
    }
    for (double v : x)
      if (!std::isfinite(v)) throw std::runtime_error("foreign_log: the integration diverged");
  }
  return out;
}

// Writes fathom identify's column names: t u v w p q r roll pitch yaw tau_X .. tau_N.
inline void WriteCsv(const std::string& path, const std::vector<Sample>& s) {
  FILE* f = std::fopen(path.c_str(), "w");
  if (!f) throw std::runtime_error("foreign_log: cannot write " + path);
  std::fprintf(f, "t,u,v,w,p,q,r,roll,pitch,yaw,tau_X,tau_Y,tau_Z,tau_K,tau_M,tau_N\n");
  for (const Sample& x : s) {
    std::fprintf(f, "%.6f", x.t);
    for (double v : x.nu) std::fprintf(f, ",%.10g", v);
    for (double v : x.att) std::fprintf(f, ",%.10g", v);
    for (double v : x.tau) std::fprintf(f, ",%.10g", v);
    std::fprintf(f, "\n");
  }
  if (std::fclose(f) != 0) throw std::runtime_error("foreign_log: write failed: " + path);
}

}  // namespace foreign_log

#endif  // FATHOM_TESTS_SUPPORT_FOREIGN_LOG_H_
