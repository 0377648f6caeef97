// tests/support/reference_6dof.h — an independent reference integration of a
// vehicle's 6-DOF motion, for the integrator tests (tests/sim/test_integrator.cc).
//
// Independent of fathom: written from the equations (Fossen 2011), it includes
// nothing of fathom (not fathom/math/fossen.h, not plugins/*, not sim/*), reads
// the vehicle from its URDF itself (tinyxml2) and integrates with GSL's adaptive
// Runge-Kutta-Prince-Dormand 8(9) (gsl_odeiv2_step_rk8pd), rtol = atol = 1e-12 by
// default. What it shares with fathom is only the documented model:
//
// Frames: world NED, body FRD at the body origin CO (= base_link's origin).
// State: p (NED position of CO, m), q (unit quaternion, body FRD -> NED),
// nu = [v; w] = [u v w p q r] (body FRD, at CO).
//   p_dot = R(q) v
//   q_dot = 1/2 q (x) [0; w]
//   (M_RB + M_A) nu_dot = tau(t) + g_f(q) - C_RB(nu) nu - C_A(nu_r) nu_r
//                         + D_lin nu_r + D_quad (nu_r (x) |nu_r|) + M_A nu_c_dot
// with
//   nu_c = [R^T v_c; 0]  (v_c: constant NED current),  nu_r = nu - nu_c,
//   nu_c_dot = [-w x (R^T v_c); 0]   (d/dt R^T = -S(w) R^T: the body sees the
//              current turn; plugins/hydrodynamics/hydro_coefficients.h documents
//              this term, "relative_added_mass", Fossen 2011 section 10.3),
//   M_RB = [m I, -m S(r_g); m S(r_g), I_g - m S(r_g)^2]   (Fossen 2011 eq. 3.44,
//          about CO; r_g the CoG, I_g the inertia about the CoG, both FRD),
//   C(M, nu) nu for a symmetric inertia M (Kirchhoff's equations, Fossen 2011
//          Thm 3.2, the form that does not depend on the parametrisation):
//          a1 = M11 v + M12 w, a2 = M21 v + M22 w,
//          C(M, nu) nu = [w x a1; v x a1 + w x a2]
//          C_RB(nu) nu = C(M_RB, nu) nu, C_A(nu_r) nu_r = C(sym(M_A), nu_r) nu_r,
//   D_lin, D_quad: gz-sim's Fossen-negative coefficients, force_i =
//          sum_j D_lin(i,j) nu_r,j + sum_jk D_quad(i, 6j+k) nu_r,j |nu_r,k|,
//          (<xU>, <xUabsU> = force X, nu_j = u, |nu_k| = |u|),
//   g_f(q) = [f_W + f_B; r_g x f_W + r_b x f_B], f_W = R^T [0 0 W], f_B = -R^T [0 0 B]
//          (-g(eta) of Fossen 2011 eq. 4.6 for a fully submerged vehicle,
//          W = m g, B = rho g V),
//   tau(t) body FRD wrenches, constant or offset + amplitude sin(2 pi f t + phase).
// The URDF is base_link FLU; FRD = S FLU with S = diag(1, -1, -1) on vectors and
// diag(1, -1, -1, 1, -1, -1) on 6-vectors, so M_A,FRD = S6 M_A,FLU S6, D_lin
// likewise, and D_quad(i, 6j+k) picks up s_i s_j (|nu_k| has no sign).
// M_A(i, j) = -<iDotJ>. Mass, CoG and inertia: the sum of every link's
// <inertial> (joints at position zero, link and inertial origins composed, the
// parallel-axis theorem about the combined CoG).
#ifndef FATHOM_TESTS_SUPPORT_REFERENCE_6DOF_H_
#define FATHOM_TESTS_SUPPORT_REFERENCE_6DOF_H_

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <tinyxml2.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdlib>
#include <functional>
#include <map>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

namespace fathom_reference {

using Vec3 = Eigen::Vector3d;
using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat3 = Eigen::Matrix3d;
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Mat6x36 = Eigen::Matrix<double, 6, 36>;

inline Mat3 Skew(const Vec3& a) {
  Mat3 s;
  s << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
  return s;
}
inline Mat3 RotX(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }
inline Mat3 RotY(double a) { return Eigen::AngleAxisd(a, Vec3::UnitY()).toRotationMatrix(); }
inline Mat3 RotZ(double a) { return Eigen::AngleAxisd(a, Vec3::UnitZ()).toRotationMatrix(); }
// ZYX Euler angles: R = Rz(yaw) Ry(pitch) Rx(roll). The marine attitude (body FRD -> NED,
// Fossen 2011 eq. 2.18) and the URDF rpy (fixed axes X, Y, Z) are both this product.
inline Mat3 FromRpy(double roll, double pitch, double yaw) { return RotZ(yaw) * RotY(pitch) * RotX(roll); }
// Inverse of FromRpy: roll, yaw in (-pi, pi], pitch in [-pi/2, pi/2].
inline Vec3 RpyOf(const Mat3& R) {
  return Vec3(std::atan2(R(2, 1), R(2, 2)), std::asin(std::max(-1.0, std::min(1.0, -R(2, 0)))),
              std::atan2(R(1, 0), R(0, 0)));
}
// The angle of the rotation A^T B (rad, in [0, pi]): how far apart two attitudes are.
inline double AngleBetween(const Mat3& A, const Mat3& B) {
  const Eigen::AngleAxisd d(A.transpose() * B);
  return std::abs(d.angle());
}

// ------------------------------------------------------------------ the URDF

const char* const kForceLetters = "xyzkmn";
const char* const kVelocityLetters = "UVWPQR";

// What the reference reads from a URDF (base_link FLU, as written).
struct UrdfVehicle {
  std::string path;
  double mass = 0.0;                    // kg, all links
  Vec3 com_flu = Vec3::Zero();          // m, base_link FLU
  Mat3 inertia_com_flu = Mat3::Zero();  // kg m^2 about the combined CoG, base_link axes
  bool has_hydrodynamics = false;
  std::map<std::string, double> hydro;  // gz-sim coefficient name -> value (FLU, Fossen-negative)
  bool disable_added_mass = false, disable_coriolis = false;
  bool has_volume = false;
  double volume = 0.0;                  // m^3 (or displaced_mass / rho, resolved by BuildModel)
  double displaced_mass = -1.0;         // kg, < 0 if not given
  bool has_cob = false;
  Vec3 cob_flu = Vec3::Zero();
};

namespace detail {

[[noreturn]] inline void Fail(const std::string& path, const tinyxml2::XMLElement* e, const std::string& what) {
  throw std::runtime_error(path + (e ? ":" + std::to_string(e->GetLineNum()) : std::string()) + ": " + what);
}

inline std::vector<double> Numbers(const std::string& path, const tinyxml2::XMLElement* e, const char* text) {
  std::vector<double> out;
  if (!text) return out;
  const char* s = text;
  while (true) {
    while (*s == ' ' || *s == '\t' || *s == '\n' || *s == '\r') ++s;
    if (!*s) break;
    char* end = nullptr;
    const double x = std::strtod(s, &end);
    if (end == s) Fail(path, e, std::string("not a number list: '") + text + "'");
    out.push_back(x);
    s = end;
  }
  return out;
}

inline Vec3 Vector3Attr(const std::string& path, const tinyxml2::XMLElement* e, const char* name) {
  const char* a = e ? e->Attribute(name) : nullptr;
  if (!a) return Vec3::Zero();
  const std::vector<double> v = Numbers(path, e, a);
  if (v.size() != 3) Fail(path, e, std::string("expected 3 numbers in ") + name);
  return Vec3(v[0], v[1], v[2]);
}

inline double NumberAttr(const std::string& path, const tinyxml2::XMLElement* e, const char* name, double def) {
  const char* a = e ? e->Attribute(name) : nullptr;
  if (!a) return def;
  const std::vector<double> v = Numbers(path, e, a);
  if (v.size() != 1) Fail(path, e, std::string("expected one number in ") + name);
  return v[0];
}

// <origin xyz rpy> as (R, t): child frame -> parent frame.
inline void Origin(const std::string& path, const tinyxml2::XMLElement* parent, Mat3* R, Vec3* t) {
  const tinyxml2::XMLElement* o = parent ? parent->FirstChildElement("origin") : nullptr;
  const Vec3 rpy = Vector3Attr(path, o, "rpy");
  *R = FromRpy(rpy.x(), rpy.y(), rpy.z());
  *t = Vector3Attr(path, o, "xyz");
}

inline bool IsTrue(const char* text) {
  const std::string s = text ? text : "";
  return s.find("true") != std::string::npos || s.find('1') != std::string::npos;
}

}  // namespace detail

inline UrdfVehicle ReadUrdf(const std::string& path) {
  using detail::Fail;
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) Fail(path, nullptr, "cannot parse the URDF");
  const tinyxml2::XMLElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Name()) != "robot") Fail(path, robot, "no <robot>");
  UrdfVehicle out;
  out.path = path;

  // The link tree: joint origins (joints at position zero), root = the link no joint has as child.
  std::map<std::string, const tinyxml2::XMLElement*> links;
  for (auto* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) links[l->Attribute("name")] = l;
  struct Joint {
    std::string parent;
    Mat3 R;
    Vec3 t;
  };
  std::map<std::string, Joint> parent_of;  // child link -> joint
  for (auto* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const auto* p = j->FirstChildElement("parent");
    const auto* c = j->FirstChildElement("child");
    if (!p || !c || !p->Attribute("link") || !c->Attribute("link")) Fail(path, j, "joint without parent/child link");
    Joint jt;
    jt.parent = p->Attribute("link");
    detail::Origin(path, j, &jt.R, &jt.t);
    parent_of[c->Attribute("link")] = jt;
  }
  // Pose of every link in base_link (the root).
  std::function<void(const std::string&, Mat3*, Vec3*)> pose = [&](const std::string& name, Mat3* R, Vec3* t) {
    auto it = parent_of.find(name);
    if (it == parent_of.end()) {
      *R = Mat3::Identity();
      *t = Vec3::Zero();
      return;
    }
    Mat3 Rp;
    Vec3 tp;
    pose(it->second.parent, &Rp, &tp);
    *R = Rp * it->second.R;
    *t = Rp * it->second.t + tp;
  };
  struct Mass {
    double m;
    Vec3 c;
    Mat3 I;
  };
  std::vector<Mass> masses;
  for (const auto& [name, l] : links) {
    const auto* in = l->FirstChildElement("inertial");
    if (!in) continue;
    const double m = detail::NumberAttr(path, in->FirstChildElement("mass"), "value", 0.0);
    if (!(m > 0.0)) continue;
    const auto* ie = in->FirstChildElement("inertia");
    if (!ie) Fail(path, in, "inertial without <inertia>");
    const auto n = [&](const char* k) { return detail::NumberAttr(path, ie, k, 0.0); };
    Mat3 I;
    I << n("ixx"), n("ixy"), n("ixz"), n("ixy"), n("iyy"), n("iyz"), n("ixz"), n("iyz"), n("izz");
    Mat3 Rl, Ri;
    Vec3 tl, ti;
    pose(name, &Rl, &tl);
    detail::Origin(path, in, &Ri, &ti);
    const Mat3 R = Rl * Ri;
    masses.push_back({m, Rl * ti + tl, R * I * R.transpose()});
  }
  for (const Mass& m : masses) out.mass += m.m;
  if (!(out.mass > 0.0)) Fail(path, robot, "no link has a mass");
  for (const Mass& m : masses) out.com_flu += m.m / out.mass * m.c;
  for (const Mass& m : masses) {
    const Vec3 d = m.c - out.com_flu;
    out.inertia_com_flu += m.I + m.m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
  }

  // <gazebo><plugin> blocks: gz-sim Hydrodynamics and fathom::Restoring.
  const std::set<std::string> hydro_names = {"gz::sim::systems::Hydrodynamics", "gz-sim-hydrodynamics-system",
                                             "ignition::gazebo::systems::Hydrodynamics",
                                             "ignition-gazebo-hydrodynamics-system"};
  const std::set<std::string> restoring_names = {"fathom::Restoring", "fathom-restoring"};
  std::set<std::string> coefficient_names;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      const std::string base = std::string(1, kForceLetters[i]) + kVelocityLetters[j];
      coefficient_names.insert(std::string(1, kForceLetters[i]) + "Dot" + kVelocityLetters[j]);
      coefficient_names.insert(base);
      for (int k = 0; k < 6; ++k) coefficient_names.insert(base + "abs" + kVelocityLetters[k]);
    }
  for (auto* g = robot->FirstChildElement("gazebo"); g; g = g->NextSiblingElement("gazebo")) {
    for (auto* p = g->FirstChildElement("plugin"); p; p = p->NextSiblingElement("plugin")) {
      const std::string name = p->Attribute("name") ? p->Attribute("name") : "";
      const std::string file = p->Attribute("filename") ? p->Attribute("filename") : "";
      if (hydro_names.count(name) || hydro_names.count(file)) {
        out.has_hydrodynamics = true;
        for (auto* e = p->FirstChildElement(); e; e = e->NextSiblingElement()) {
          const std::string n = e->Name();
          if (coefficient_names.count(n)) {
            const std::vector<double> v = detail::Numbers(path, e, e->GetText());
            if (v.size() != 1) Fail(path, e, "expected one number");
            out.hydro[n] = v[0];
          } else if (n == "disable_added_mass") {
            out.disable_added_mass = detail::IsTrue(e->GetText());
          } else if (n == "disable_coriolis") {
            out.disable_coriolis = detail::IsTrue(e->GetText());
          }
        }
      } else if (restoring_names.count(name) || restoring_names.count(file)) {
        for (auto* e = p->FirstChildElement(); e; e = e->NextSiblingElement()) {
          const std::string n = e->Name();
          const std::vector<double> v = detail::Numbers(path, e, e->GetText());
          if (n == "volume" && v.size() == 1) {
            out.has_volume = true;
            out.volume = v[0];
          } else if (n == "displaced_mass" && v.size() == 1) {
            out.displaced_mass = v[0];
          } else if (n == "center_of_buoyancy" && v.size() == 3) {
            out.has_cob = true;
            out.cob_flu = Vec3(v[0], v[1], v[2]);
          } else {
            Fail(path, e, "unexpected element in the fathom::Restoring block");
          }
        }
      }
    }
  }
  return out;
}

// ------------------------------------------------------------------ the model

// A body-frame (FRD) wrench acting for the whole run (time-window edges would
// make the forcing non-smooth, which no fixed-step method integrates at order 4):
//   constant  w = wrench;   sine  w = offset + amplitude sin(2 pi frequency t + phase).
struct BodyWrench {
  bool sine = false;
  Vec6 wrench = Vec6::Zero();
  Vec6 amplitude = Vec6::Zero();
  Vec6 offset = Vec6::Zero();
  double frequency = 0.0, phase = 0.0;
  std::function<Vec6(double)> fn;  // any other wrench of time (replaces the above)
  Vec6 At(double t) const {
    if (fn) return fn(t);
    return sine ? Vec6(offset + std::sin(2.0 * M_PI * frequency * t + phase) * amplitude) : wrench;
  }
};

// A thruster of the URDF: the origin of its joint (position) and its <axis>
// (the direction of a positive thrust's force), both body FRD. The joint's
// origin must have no rotation (rpy 0 0 0), as the models here have.
struct ThrusterJoint {
  Vec3 position = Vec3::Zero(), direction = Vec3::Zero();
};
inline ThrusterJoint ReadThrusterJoint(const std::string& urdf, const std::string& joint) {
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(urdf.c_str()) != tinyxml2::XML_SUCCESS) throw std::runtime_error(urdf + ": cannot read");
  const Vec3 S(1, -1, -1);  // FLU -> FRD
  for (const tinyxml2::XMLElement* j = doc.RootElement()->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    if (joint != (j->Attribute("name") ? j->Attribute("name") : "")) continue;
    const tinyxml2::XMLElement* o = j->FirstChildElement("origin");
    if (detail::Vector3Attr(urdf, o, "rpy") != Vec3::Zero()) detail::Fail(urdf, o, "a rotated thruster joint");
    ThrusterJoint t;
    t.position = S.cwiseProduct(detail::Vector3Attr(urdf, o, "xyz"));
    t.direction = S.cwiseProduct(detail::Vector3Attr(urdf, j->FirstChildElement("axis"), "xyz")).normalized();
    return t;
  }
  throw std::runtime_error(urdf + ": no joint " + joint);
}

// Which terms the vehicle has, as a world file would say: the hydrodynamics and
// restoring plugins and their parameters, a constant current, disturbances.
struct Options {
  double gravity = 9.81;          // m/s^2
  double water_density = 1000.0;  // kg/m^3
  bool hydrodynamics = true;      // M_A, C_A, damping from the URDF block
  double scale_damping = 1.0;     // the hydrodynamics plugin's scale_damping
  // Coefficients replaced as the hydrodynamics plugin's world-file parameters
  // do (gz-sim names, base_link FLU, before scale_damping), e.g. {"xUabsU", 0}.
  std::map<std::string, double> hydro_overrides;
  bool relative_added_mass = true;
  bool restoring = true;          // weight and buoyancy, fully submerged
  Vec3 current_ned = Vec3::Zero();
  std::vector<BodyWrench> forcing;
};

struct Model {
  double mass = 0.0;
  Vec3 r_g = Vec3::Zero();  // CoG, body FRD
  Mat3 I_g = Mat3::Zero();  // about the CoG, FRD axes
  Mat6 M_RB = Mat6::Zero();
  Mat6 M_A = Mat6::Zero();
  Mat6 D_lin = Mat6::Zero();
  Mat6x36 D_quad = Mat6x36::Zero();
  bool coriolis_A = true;
  bool relative_added_mass = true;
  bool restoring = true;
  double W = 0.0, B = 0.0;
  Vec3 r_b = Vec3::Zero();  // CoB, body FRD
  Vec3 current_ned = Vec3::Zero();
  std::vector<BodyWrench> forcing;
  Mat6 M = Mat6::Zero();    // M_RB + M_A
  Eigen::LDLT<Mat6> M_ldlt;
  // Kinetic energy with added mass, 1/2 nu^T (M_RB + M_A) nu.
  double KineticEnergy(const Vec6& nu) const { return 0.5 * nu.dot(M * nu); }
};

inline Model BuildModel(const UrdfVehicle& u, const Options& o) {
  const Mat3 S = Vec3(1, -1, -1).asDiagonal();
  const double s6[6] = {1, -1, -1, 1, -1, -1};
  Model m;
  m.mass = u.mass;
  m.r_g = S * u.com_flu;
  m.I_g = S * u.inertia_com_flu * S;
  m.M_RB.topLeftCorner<3, 3>() = m.mass * Mat3::Identity();
  m.M_RB.topRightCorner<3, 3>() = -m.mass * Skew(m.r_g);
  m.M_RB.bottomLeftCorner<3, 3>() = m.mass * Skew(m.r_g);
  m.M_RB.bottomRightCorner<3, 3>() = m.I_g - m.mass * Skew(m.r_g) * Skew(m.r_g);
  if (o.hydrodynamics && u.has_hydrodynamics) {
    const auto get = [&](const std::string& n) {
      auto o_it = o.hydro_overrides.find(n);
      if (o_it != o.hydro_overrides.end()) return o_it->second;
      auto it = u.hydro.find(n);
      return it == u.hydro.end() ? 0.0 : it->second;
    };
    for (int i = 0; i < 6; ++i)
      for (int j = 0; j < 6; ++j) {
        const std::string ij = std::string(1, kForceLetters[i]) + kVelocityLetters[j];
        m.M_A(i, j) = -s6[i] * s6[j] * get(std::string(1, kForceLetters[i]) + "Dot" + kVelocityLetters[j]);
        m.D_lin(i, j) = o.scale_damping * s6[i] * s6[j] * get(ij);
        for (int k = 0; k < 6; ++k)
          m.D_quad(i, 6 * j + k) = o.scale_damping * s6[i] * s6[j] * get(ij + "abs" + kVelocityLetters[k]);
      }
    if (u.disable_added_mass) m.M_A.setZero();
    m.coriolis_A = !u.disable_coriolis && !u.disable_added_mass;
    m.relative_added_mass = o.relative_added_mass && !u.disable_added_mass;
  } else {
    m.coriolis_A = false;
    m.relative_added_mass = false;
  }
  m.restoring = o.restoring;
  if (o.restoring) {
    double volume = u.mass / o.water_density;  // default: neutrally buoyant
    if (u.has_volume) volume = u.volume;
    if (u.displaced_mass >= 0.0) volume = u.displaced_mass / o.water_density;
    m.W = u.mass * o.gravity;
    m.B = o.water_density * o.gravity * volume;
    m.r_b = u.has_cob ? Vec3(S * u.cob_flu) : m.r_g;  // default: CoB at the CoG
  }
  m.current_ned = o.current_ned;
  m.forcing = o.forcing;
  m.M = m.M_RB + m.M_A;
  m.M_ldlt.compute(m.M);
  if (m.M_ldlt.info() != Eigen::Success || !m.M_ldlt.isPositive())
    throw std::runtime_error(u.path + ": M_RB + M_A is not positive definite");
  return m;
}

inline Model LoadModel(const std::string& urdf, const Options& o) { return BuildModel(ReadUrdf(urdf), o); }

// ------------------------------------------------------------------ the ODE

struct State {
  double t = 0.0;
  Vec3 p = Vec3::Zero();                              // NED, m
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();  // body FRD -> NED
  Vec6 nu = Vec6::Zero();                             // body FRD
  Mat3 R() const { return q.normalized().toRotationMatrix(); }
  Vec3 rpy() const { return RpyOf(R()); }
};

inline State InitialState(const Vec3& xyz, const Vec3& rpy, const Vec3& uvw, const Vec3& pqr) {
  State s;
  s.p = xyz;
  s.q = Eigen::Quaterniond(FromRpy(rpy.x(), rpy.y(), rpy.z()));
  s.nu << uvw, pqr;
  return s;
}

// Kirchhoff: C(M, nu) nu = [w x a1; v x a1 + w x a2], a = sym(M) nu.
inline Vec6 KirchhoffCoriolis(const Mat6& M, const Vec6& nu) {
  const Vec6 a = 0.5 * (M + M.transpose()) * nu;
  const Vec3 v = nu.head<3>(), w = nu.tail<3>();
  const Vec3 a1 = a.head<3>(), a2 = a.tail<3>();
  Vec6 c;
  c << w.cross(a1), v.cross(a1) + w.cross(a2);
  return c;
}

// Body acceleration nu_dot at time t, attitude R (body -> NED), velocity nu.
inline Vec6 Acceleration(const Model& m, double t, const Mat3& R, const Vec6& nu) {
  const Vec3 w = nu.tail<3>();
  Vec6 nu_c = Vec6::Zero();
  nu_c.head<3>() = R.transpose() * m.current_ned;
  const Vec6 nu_r = nu - nu_c;
  Vec6 rhs = -KirchhoffCoriolis(m.M_RB, nu);
  for (const BodyWrench& f : m.forcing) rhs += f.At(t);
  if (m.restoring) {
    const Vec3 f_W = R.transpose() * Vec3(0, 0, m.W);
    const Vec3 f_B = -(R.transpose() * Vec3(0, 0, m.B));
    rhs.head<3>() += f_W + f_B;
    rhs.tail<3>() += m.r_g.cross(f_W) + m.r_b.cross(f_B);
  }
  if (m.coriolis_A) rhs -= KirchhoffCoriolis(m.M_A, nu_r);
  rhs += m.D_lin * nu_r;
  for (int j = 0; j < 6; ++j)
    for (int k = 0; k < 6; ++k) rhs += m.D_quad.col(6 * j + k) * (nu_r(j) * std::abs(nu_r(k)));
  if (m.relative_added_mass) {
    Vec6 nu_c_dot = Vec6::Zero();
    nu_c_dot.head<3>() = -w.cross(nu_c.head<3>());
    rhs += m.M_A * nu_c_dot;
  }
  return m.M_ldlt.solve(rhs);
}

// y = [p(3) q(w x y z) nu(6)], 13 numbers.
inline void Pack(const State& s, double y[13]) {
  for (int i = 0; i < 3; ++i) y[i] = s.p[i];
  y[3] = s.q.w();
  y[4] = s.q.x();
  y[5] = s.q.y();
  y[6] = s.q.z();
  for (int i = 0; i < 6; ++i) y[7 + i] = s.nu[i];
}
inline State Unpack(double t, const double y[13]) {
  State s;
  s.t = t;
  s.p = Vec3(y[0], y[1], y[2]);
  s.q = Eigen::Quaterniond(y[3], y[4], y[5], y[6]);
  for (int i = 0; i < 6; ++i) s.nu[i] = y[7 + i];
  return s;
}

inline void Derivative(const Model& m, double t, const double y[13], double dy[13]) {
  const State s = Unpack(t, y);
  const Eigen::Quaterniond qn = s.q.normalized();
  const Mat3 R = qn.toRotationMatrix();
  const Vec3 p_dot = R * s.nu.head<3>();
  const Vec3 w = s.nu.tail<3>();
  // q_dot = 1/2 q (x) [0; w], on the quaternion as integrated (its norm stays 1 to the tolerance).
  const Eigen::Quaterniond& q = s.q;
  const double qd_w = -0.5 * (q.x() * w.x() + q.y() * w.y() + q.z() * w.z());
  const double qd_x = 0.5 * (q.w() * w.x() + q.y() * w.z() - q.z() * w.y());
  const double qd_y = 0.5 * (q.w() * w.y() + q.z() * w.x() - q.x() * w.z());
  const double qd_z = 0.5 * (q.w() * w.z() + q.x() * w.y() - q.y() * w.x());
  const Vec6 nu_dot = Acceleration(m, t, R, s.nu);
  for (int i = 0; i < 3; ++i) dy[i] = p_dot[i];
  dy[3] = qd_w;
  dy[4] = qd_x;
  dy[5] = qd_y;
  dy[6] = qd_z;
  for (int i = 0; i < 6; ++i) dy[7 + i] = nu_dot[i];
}

namespace detail {
inline int GslRhs(double t, const double y[], double dydt[], void* params) {
  Derivative(*static_cast<const Model*>(params), t, y, dydt);
  for (int i = 0; i < 13; ++i)
    if (!std::isfinite(dydt[i])) return GSL_EBADFUNC;
  return GSL_SUCCESS;
}
}  // namespace detail

// The reference trajectory at the given times (increasing, from s0.t on), with
// GSL's rk8pd under the driver's standard error control (|err_i| <= atol + rtol |y_i|).
// The quaternion is returned normalised. Throws std::runtime_error if GSL fails.
inline std::vector<State> Integrate(const Model& m, const State& s0, const std::vector<double>& times,
                                    double rtol = 1e-12, double atol = 1e-12) {
  gsl_odeiv2_system sys = {detail::GslRhs, nullptr, 13, const_cast<Model*>(&m)};
  std::unique_ptr<gsl_odeiv2_driver, void (*)(gsl_odeiv2_driver*)> d(
      gsl_odeiv2_driver_alloc_y_new(&sys, gsl_odeiv2_step_rk8pd, 1e-4, atol, rtol), gsl_odeiv2_driver_free);
  if (!d) throw std::runtime_error("gsl_odeiv2_driver_alloc_y_new failed");
  double y[13];
  Pack(s0, y);
  double t = s0.t;
  std::vector<State> out;
  out.reserve(times.size());
  for (double ti : times) {
    if (ti > t) {
      const int status = gsl_odeiv2_driver_apply(d.get(), &t, ti, y);
      if (status != GSL_SUCCESS)
        throw std::runtime_error("gsl_odeiv2_driver_apply failed at t = " + std::to_string(t) + ": " +
                                 gsl_strerror(status));
    }
    State s = Unpack(ti, y);
    s.q.normalize();
    out.push_back(s);
  }
  return out;
}

// Textbook classical RK4 with a fixed step h on the same 13-state ODE (the
// quaternion normalised after each step), sampled every `every` steps. Not a
// reference: it shows what a correct 4th-order method achieves on a case.
inline std::vector<State> FixedStepRk4(const Model& m, const State& s0, double h, long steps, long every) {
  double y[13], k1[13], k2[13], k3[13], k4[13], tmp[13];
  Pack(s0, y);
  std::vector<State> out;
  out.push_back(Unpack(s0.t, y));
  for (long n = 0; n < steps; ++n) {
    const double t = s0.t + static_cast<double>(n) * h;
    Derivative(m, t, y, k1);
    for (int i = 0; i < 13; ++i) tmp[i] = y[i] + 0.5 * h * k1[i];
    Derivative(m, t + 0.5 * h, tmp, k2);
    for (int i = 0; i < 13; ++i) tmp[i] = y[i] + 0.5 * h * k2[i];
    Derivative(m, t + 0.5 * h, tmp, k3);
    for (int i = 0; i < 13; ++i) tmp[i] = y[i] + h * k3[i];
    Derivative(m, t + h, tmp, k4);
    for (int i = 0; i < 13; ++i) y[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    const double n4 = std::sqrt(y[3] * y[3] + y[4] * y[4] + y[5] * y[5] + y[6] * y[6]);
    for (int i = 3; i < 7; ++i) y[i] /= n4;
    if ((n + 1) % every == 0) out.push_back(Unpack(s0.t + static_cast<double>(n + 1) * h, y));
  }
  return out;
}

}  // namespace fathom_reference

#endif  // FATHOM_TESTS_SUPPORT_REFERENCE_6DOF_H_
