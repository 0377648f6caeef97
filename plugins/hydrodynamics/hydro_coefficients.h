// hydrodynamics — Fossen added mass, added-mass Coriolis and damping.
//
// Equation (thesis eq. 3.10, Fossen 2011 eq. 6.43), body FRD at the origin:
//   (M_RB + M_A) nu_dot + C_RB(nu) nu + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta) = tau,
//   nu_r = nu - nu_c   (nu_c: the "current" bus signal, body FRD)
// This plugin contributes M_A (bus "added_mass", once, at configure) and the
// force  tau_h = -C_A(nu_r) nu_r + D_lin nu_r + D_quad (nu_r (x) |nu_r|)
//               + M_A nu_c_dot                                   (bus "wrench")
// every step. The last term makes the added mass act on the relative
// acceleration, M_A nu_r_dot, as Fossen (2011, section 10.3) has it for a
// current that is constant in NED: then nu_c_dot = [-omega x v_c; 0] in the body.
// It vanishes without current or rotation; relative_added_mass="false" drops it
// to get the literal (M_RB + M_A) nu_dot of thesis eq. 3.10. The host solves the full 6x6 system for nu_dot each
// step, so added mass is stable for any ratio M_A / M_RB, anisotropic and with
// off-diagonal terms (see sim/rigid_body.h for what happens during contacts).
//
// Coefficients: gz-sim's Hydrodynamics names and signs (SNAME, Fossen-negative),
// read from the URDF block <plugin name="gz::sim::systems::Hydrodynamics">, so a
// model written for gz-sim loads unchanged. Like gz-sim they are given in the
// link frame (base_link, FLU); fathom converts them to FRD with
// S = diag(1, -1, -1, 1, -1, -1): M_FRD = S M_FLU S (diagonal terms unchanged).
//   added mass     <xDotU> ... <nDotR>   all 36: "xyzkmn"[i] + "Dot" + "UVWPQR"[j]   kg, kg m, kg m^2
//   linear         <xU> ... <nR>         all 36: "xyzkmn"[i] + "UVWPQR"[j]           kg/s ...
//   quadratic      <xUabsU> ...          all 216: force i, velocity j, |velocity k|   kg/m ...
// M_A(i, j) = -<iDotJ>;  tau_lin,i = sum_j <iJ> nu_j;  tau_quad,i = sum_jk <iJabsK> nu_j |nu_k|.
// Also read: <disable_added_mass>, <disable_coriolis> (true/false), as gz-sim.
// Ignored with a warning: gz-sim's non-abs quadratic terms (<xUV>), which it
// itself discourages; unknown elements are warned about with a suggestion.
//
// World-file parameters (override the model; same names):
//   <plugin file="hydrodynamics" xU="-2.0" added_mass="true" coriolis="true"/>
//   added_mass  bool  true   include M_A (and C_A)
//   coriolis    bool  true   include C_A(nu_r) nu_r
//   scale_damping double 1   multiplies every damping coefficient (sweeps)
//   relative_added_mass bool true  include M_A nu_c_dot (see above)
//   <any coefficient name> double   replaces that coefficient (FLU, as in the URDF)
#ifndef FATHOM_PLUGINS_HYDRODYNAMICS_HYDRO_COEFFICIENTS_H_
#define FATHOM_PLUGINS_HYDRODYNAMICS_HYDRO_COEFFICIENTS_H_

#include <fathom/math/fossen.h>

#include <map>
#include <string>
#include <cmath>
#include <vector>

namespace fathom::hydro {

using math::Matrix6d;
using math::Matrix6x36d;
using math::Vector6d;

inline const char* ForceLetters() { return "xyzkmn"; }
inline const char* VelocityLetters() { return "UVWPQR"; }

inline std::string AddedMassName(int i, int j) {
  return std::string(1, ForceLetters()[i]) + "Dot" + VelocityLetters()[j];
}
inline std::string LinearName(int i, int j) { return std::string(1, ForceLetters()[i]) + VelocityLetters()[j]; }
inline std::string QuadraticName(int i, int j, int k) {
  return LinearName(i, j) + "abs" + VelocityLetters()[k];
}

// Every coefficient name this plugin knows (36 + 36 + 216).
inline std::vector<std::string> AllCoefficientNames() {
  std::vector<std::string> out;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out.push_back(AddedMassName(i, j));
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) out.push_back(LinearName(i, j));
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k) out.push_back(QuadraticName(i, j, k));
  return out;
}

// One nonzero quadratic coefficient: force i gets c nu_r(j) |nu_r(k)|.
struct QuadraticTerm {
  int i, j, k;
  double c;
};

struct Coefficients {
  Matrix6d M_A = Matrix6d::Zero();      // positive-definite added mass, FRD
  Matrix6d D_lin = Matrix6d::Zero();    // Fossen-negative, FRD
  Matrix6x36d D_quad = Matrix6x36d::Zero();
  // D_quad's nonzeros (models give a handful of the 216): what the force sums.
  std::vector<QuadraticTerm> quad;
};

inline std::vector<QuadraticTerm> NonzeroQuadratic(const Matrix6x36d& D) {
  std::vector<QuadraticTerm> t;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j)
      for (int k = 0; k < 6; ++k)
        if (D(i, math::QuadraticIndex(j, k)) != 0.0) t.push_back({i, j, k, D(i, math::QuadraticIndex(j, k))});
  return t;
}

// From gz-sim named coefficients (FLU link frame) to FRD matrices. Names not in
// the map are zero.
inline Coefficients FromNamed(const std::map<std::string, double>& named, double damping_scale = 1.0) {
  const double s[6] = {1, -1, -1, 1, -1, -1};
  const auto get = [&](const std::string& n) {
    auto it = named.find(n);
    return it == named.end() ? 0.0 : it->second;
  };
  Coefficients c;
  for (int i = 0; i < 6; ++i)
    for (int j = 0; j < 6; ++j) {
      c.M_A(i, j) = -get(AddedMassName(i, j)) * s[i] * s[j];
      c.D_lin(i, j) = damping_scale * get(LinearName(i, j)) * s[i] * s[j];
      for (int k = 0; k < 6; ++k)
        c.D_quad(i, math::QuadraticIndex(j, k)) = damping_scale * get(QuadraticName(i, j, k)) * s[i] * s[j];
    }
  c.quad = NonzeroQuadratic(c.D_quad);
  return c;
}

// The hydrodynamic force on the body (everything but M_A nu_dot), body FRD.
// c.quad must hold NonzeroQuadratic(c.D_quad) (FromNamed fills it).
// M_A_sym, when given: (M_A + M_A')/2, formed once by the caller (the same numbers).
inline Vector6d HydrodynamicForce(const Coefficients& c, const Vector6d& nu_r, bool coriolis,
                                  const Matrix6d* M_A_sym = nullptr) {
  Vector6d f = math::LinearDamping(c.D_lin, nu_r);
  for (const QuadraticTerm& q : c.quad) f(q.i) += q.c * nu_r(q.j) * std::abs(nu_r(q.k));
  if (coriolis) f -= M_A_sym ? math::CoriolisForceSym(*M_A_sym, nu_r) : math::CoriolisForce(c.M_A, nu_r);
  return f;
}

// nu_c_dot in the body for a current constant in NED: the body sees it turn.
inline Vector6d CurrentAcceleration(const Vector6d& nu, const Vector6d& nu_c) {
  Vector6d a = Vector6d::Zero();
  a.head<3>() = -nu.tail<3>().cross(nu_c.head<3>());
  return a;
}

}  // namespace fathom::hydro

#endif  // FATHOM_PLUGINS_HYDRODYNAMICS_HYDRO_COEFFICIENTS_H_
