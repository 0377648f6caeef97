// The thruster configuration matrix T of thesis eq. 2.33-2.34, built from the
// thruster poses the thrusters plugin reads from the URDF (never typed by
// hand), and the choice of which of its rows an allocator uses.
//
// Frames and units: body FRD at the body origin, SI. Thruster i sits at r_i
// (m) and a positive thrust f_i (N) pushes the vehicle along the unit vector
// d_i. Its wrench is (eq. 2.33)
//
//   tau_i = f_i [ d_i ; r_i x d_i ],   tau = T f = sum_i tau_i   (eq. 2.34)
//
// so column i of T (6 x n, rows X Y Z in N and K M N in N m, per N of thrust)
// is [d_i ; r_i x d_i]; the yaw row is N_i = x_i d_y,i - y_i d_x,i. For four
// horizontal thrusters at +-45 deg its X Y N rows are thesis eq. 3.19 and all
// six rows eq. 3.18, with the moment arms l_i = r_i.
//
// Input: the bus signal "thruster_geometry" (6n doubles: x y z dx dy dz per
// thruster, body FRD), which the thrusters plugin publishes at configure.
//
// Rows: an allocator solves for the wrench components it is given, a subset S
// of X Y Z K M N (e.g. X Y N for the thesis's planar 3-DOF vehicle). It uses
// T_S, the rows of T in S; the wrench then produced in the other rows is
// whatever T f gives there. Words accepted for each row (the same words the
// host accepts in a controller's dofs="..."):
//
//   row  words                          row  words
//   X    X x u surge                    K    K roll p
//   Y    Y y v sway                     M    M pitch q
//   Z    Z z w heave depth              N    N yaw r heading
//   all six: "all"
#ifndef FATHOM_MARINE_CONFIGURATION_MATRIX_H_
#define FATHOM_MARINE_CONFIGURATION_MATRIX_H_

#include <Eigen/Dense>
#include <fathom/marine/names.h>

#include <algorithm>
#include <array>
#include <map>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace fathom::marine {

using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

// Row names, X Y Z K M N (the wrench names of <fathom/marine/names.h>).
inline const std::array<const char*, 6>& RowNames() { return kWrenchNames; }

// T from "thruster_geometry" (6n doubles). Directions are normalised; a zero
// direction throws std::invalid_argument.
inline Matrix6Xd ConfigurationFromGeometry(const double* geometry, int n) {
  Matrix6Xd T(6, n);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d r(geometry[6 * i], geometry[6 * i + 1], geometry[6 * i + 2]);
    Eigen::Vector3d d(geometry[6 * i + 3], geometry[6 * i + 4], geometry[6 * i + 5]);
    if (!(d.norm() > 0.0))
      throw std::invalid_argument("thruster " + std::to_string(i + 1) + " has no force direction");
    d.normalize();
    T.col(i) << d, r.cross(d);
  }
  return T;
}

// The rows named in `text` ("X Y N", "u v yaw", "all"), in X..N order, without
// repeats. Throws std::invalid_argument naming the unknown word.
inline std::vector<int> ParseRows(const std::string& text) {
  static const std::map<std::string, int> kWords = {
      {"X", 0}, {"x", 0}, {"u", 0}, {"surge", 0},   {"Y", 1},     {"y", 1},     {"v", 1},
      {"sway", 1}, {"Z", 2}, {"z", 2}, {"w", 2},    {"heave", 2}, {"depth", 2}, {"K", 3},
      {"roll", 3}, {"p", 3}, {"M", 4}, {"pitch", 4}, {"q", 4},    {"N", 5},     {"yaw", 5},
      {"r", 5},    {"heading", 5}};
  std::array<bool, 6> on{};
  std::istringstream in(text);
  std::string word;
  int count = 0;
  while (in >> word) {
    ++count;
    if (word == "all") {
      on.fill(true);
      continue;
    }
    const auto it = kWords.find(word);
    if (it == kWords.end())
      throw std::invalid_argument("unknown row '" + word +
                                  "': expected X Y Z K M N (or u v w roll pitch yaw, surge sway heave, all)");
    on[static_cast<size_t>(it->second)] = true;
  }
  if (count == 0) throw std::invalid_argument("no rows given: expected e.g. \"X Y N\" or \"all\"");
  std::vector<int> rows;
  for (int k = 0; k < 6; ++k)
    if (on[static_cast<size_t>(k)]) rows.push_back(k);
  return rows;
}

// "X Y N" for rows {0, 1, 5}.
inline std::string RowsText(const std::vector<int>& rows) {
  std::string s;
  for (int k : rows) s += (s.empty() ? "" : " ") + std::string(RowNames()[static_cast<size_t>(k)]);
  return s;
}

// T_S: the rows of T in `rows`, in that order.
inline Eigen::MatrixXd SelectRows(const Matrix6Xd& T, const std::vector<int>& rows) {
  Eigen::MatrixXd S(static_cast<Eigen::Index>(rows.size()), T.cols());
  for (size_t k = 0; k < rows.size(); ++k) S.row(static_cast<Eigen::Index>(k)) = T.row(rows[k]);
  return S;
}

// Numerical rank (singular values above 1e-9 of the largest).
inline int Rank(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  const Eigen::VectorXd& s = svd.singularValues();
  if (s.size() == 0 || !(s[0] > 0.0)) return 0;
  int r = 0;
  for (Eigen::Index i = 0; i < s.size(); ++i)
    if (s[i] > 1e-9 * s[0]) ++r;
  return r;
}

// A largest subset of `rows` (kept in order, greedily from the first) whose
// rows of T are independent: the suggestion when T_S is rank deficient.
inline std::vector<int> IndependentRows(const Matrix6Xd& T, const std::vector<int>& rows) {
  std::vector<int> kept;
  for (int k : rows) {
    std::vector<int> trial = kept;
    trial.push_back(k);
    if (Rank(SelectRows(T, trial)) == static_cast<int>(trial.size())) kept = trial;
  }
  return kept;
}

}  // namespace fathom::marine

#endif  // FATHOM_MARINE_CONFIGURATION_MATRIX_H_
