// fathom vehicle MODEL [--rows ROWS] [--thrusters KEY=VALUE ...]
//
// The thrusters are read by the marine layer's thruster reader, the one the
// thrusters plugin uses, as <plugin file="thrusters" command="thrust"/> reads
// them (sysid::ReadThrusters, which `fathom identify` shares), so what is
// printed is what an allocator receives: positions and force directions (body
// FRD), thrust limits (the curve at -/+max_rpm), and T = [d_i ; r_i x d_i]
// (<fathom/marine/configuration_matrix.h>).
#include "app/vehicle_command.h"

#include <fathom/marine/configuration_matrix.h>
#include <fathom/marine/pseudo_inverse.h>
#include <fathom/marine/thruster_model.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "app/args.h"
#include "app/exit_codes.h"
#include "sim/error.h"
#include "sim/vehicle_model.h"
#include "sysid/thruster_wrench.h"

namespace fathom {
namespace {

namespace fs = std::filesystem;

std::string Format(const char* fmt, double v) {
  if (std::fabs(v) < 5e-13) v = 0.0;  // no "-0.0000"
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string Pad(std::string s, size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

const char* kUsage =
    "usage: fathom vehicle MODEL [--rows ROWS] [--thrusters KEY=VALUE ...]\n\n"
    "Prints the thrusters of the URDF MODEL as the simulation reads them (the thrusters plugin,\n"
    "configured as <plugin file=\"thrusters\" command=\"thrust\"/>): position and force direction\n"
    "(body FRD), thrust limits (the thrust curve at -/+max_rpm), and the configuration matrix T\n"
    "(tau = T f; rows X Y Z in N, K M N in N m, per N of thrust) that static_allocation and\n"
    "qp_allocation use.\n\n";

}  // namespace

int VehicleCommand(const std::vector<std::string>& argv) {
  const std::vector<OptionSpec> options = {
      {"rows", true, false, "also the block of T for an allocator's rows=\"ROWS\", e.g. \"X Y N\""},
      {"thrusters", true, true, "a thrusters-plugin parameter KEY=VALUE, as on <plugin file=\"thrusters\" KEY=\"VALUE\"/>"},
      {"help", false, false, "this help"}};
  const ParsedArgs a = ParseArgs(argv, options);
  if (a.Has("help")) {
    std::cout << kUsage << OptionsHelp(options);
    return kExitOk;
  }
  if (a.positionals.size() != 1)
    throw InputError(std::string(a.positionals.empty() ? "missing" : "more than one") +
                     " MODEL: usage: fathom vehicle MODEL [--rows ROWS] [--thrusters KEY=VALUE ...]");
  if (a.positionals[0].empty()) throw InputError("fathom vehicle: the MODEL path is empty: expected a URDF model file");
  std::error_code ec;
  const fs::path abs = fs::absolute(a.positionals[0], ec);
  const std::string model_path = (ec ? fs::path(a.positionals[0]) : abs).lexically_normal().string();
  // The plugin as an allocator's thrusters plugin: commands in newtons.
  std::vector<std::pair<std::string, std::string>> params = {{"command", "thrust"}};
  if (a.Has("thrusters"))
    for (const std::string& kv : a.values.at("thrusters")) {
      const size_t eq = kv.find('=');
      if (eq == std::string::npos || eq == 0)
        throw InputError("--thrusters: expected KEY=VALUE (e.g. max_rpm=3000), got '" + kv + "'");
      const std::string key = kv.substr(0, eq);
      if (key == "command")
        throw InputError("--thrusters command=...: allocators need command=\"thrust\"; the limits are printed in N");
      if (key.find_first_not_of("abcdefghijklmnopqrstuvwxyz_") != std::string::npos)
        throw InputError("--thrusters: '" + key + "' is not a thrusters-plugin parameter name");
      params.emplace_back(key, kv.substr(eq + 1));
    }
  std::vector<int> rows;
  if (a.Has("rows")) {
    try {
      rows = marine::ParseRows(a.Get("rows"));
    } catch (const std::invalid_argument& e) {
      throw InputError(std::string("--rows: ") + e.what());
    }
  }

  const VehicleModel model = LoadVehicleModel(model_path);
  const marine::ThrusterConfig th = sysid::ReadThrusters(model, params);
  const int n = static_cast<int>(th.thrusters.size());
  const marine::Matrix6Xd T = marine::MakeConfigurationMatrix(th.thrusters);
  const auto lo = [&](int i) { return th.thrusters[static_cast<size_t>(i)].min_thrust(); };
  const auto hi = [&](int i) { return th.thrusters[static_cast<size_t>(i)].max_thrust(); };

  std::ostringstream out;
  out << "vehicle " << model.name << "  (" << model_path << ")\n";
  out << "  mass " << Format("%.6g", model.mass) << " kg\n\n";
  out << n << " thrusters (body FRD at the body origin; a positive thrust pushes along d):\n";
  out << "   #  " << Pad("joint", 18) << "     x [m]     y [m]     z [m]       d_x       d_y       d_z"
      << "    min [N]    max [N]\n";
  for (int i = 0; i < n; ++i) {
    const marine::Thruster& t = th.thrusters[static_cast<size_t>(i)];
    out << Format("%4.0f", i + 1.0) << "  " << Pad(th.joints[static_cast<size_t>(i)], 18);
    for (int k = 0; k < 3; ++k) out << Format("%10.4f", t.position[k]);
    for (int k = 0; k < 3; ++k) out << Format("%10.4f", t.direction[k]);
    out << Format("%11.3f", lo(i)) << Format("%11.3f", hi(i)) << "\n";
  }

  const auto print_matrix = [&](const Eigen::MatrixXd& M, const std::vector<int>& row_ids) {
    std::string head = "      ";
    for (int i = 0; i < n; ++i) head += Pad("", i + 1 >= 10 ? 7 : 8) + "T" + std::to_string(i + 1);
    out << head << "\n";
    for (Eigen::Index r = 0; r < M.rows(); ++r) {
      out << "   " << marine::RowNames()[static_cast<size_t>(row_ids[static_cast<size_t>(r)])] << "  ";
      for (int i = 0; i < n; ++i) out << Format("%10.4f", M(r, i));
      out << "\n";
    }
  };
  const std::vector<int> all = {0, 1, 2, 3, 4, 5};
  out << "\nconfiguration matrix T (tau = T f; rows X Y Z in N, K M N in N m, per N of thrust):\n";
  print_matrix(T, all);
  const auto rank_line = [&](const std::vector<int>& r) {
    const Eigen::MatrixXd Ts = marine::SelectRows(T, r);
    const int rank = marine::Rank(Ts);
    out << "  rank " << rank;
    if (rank == static_cast<int>(r.size())) {
      out << ": " << marine::RowsText(r) << " can be set independently\n";
    } else {
      out << " < " << r.size() << ": " << marine::RowsText(r)
          << " cannot be set independently (static_allocation refuses these rows; use rows=\""
          << marine::RowsText(marine::IndependentRows(T, r)) << "\")\n";
      return;
    }
    // How far the pseudo-inverse (W = I) with the scale policy reaches along each row alone.
    const Eigen::MatrixXd P = marine::WeightedPseudoInverse(Ts, Eigen::VectorXd::Ones(n));
    out << "  largest wrench along one row alone, static allocation (W = I, saturation=\"scale\"):\n   ";
    for (size_t k = 0; k < r.size(); ++k) {
      const Eigen::VectorXd f = P.col(static_cast<Eigen::Index>(k));
      double reach_pos = INFINITY, reach_neg = INFINITY;
      for (int i = 0; i < n; ++i) {
        if (f[i] > 0) reach_pos = std::min(reach_pos, hi(i) / f[i]), reach_neg = std::min(reach_neg, lo(i) / -f[i]);
        if (f[i] < 0) reach_pos = std::min(reach_pos, lo(i) / f[i]), reach_neg = std::min(reach_neg, hi(i) / -f[i]);
      }
      const std::string unit = r[k] < 3 ? " N" : " N m";
      out << " " << marine::RowNames()[static_cast<size_t>(r[k])] << " +" << Format("%.4g", reach_pos) << "/-"
          << Format("%.4g", reach_neg) << unit << (k + 1 < r.size() ? "," : "\n");
    }
  };
  rank_line(all);
  if (!rows.empty() && rows != all) {
    out << "\nrows " << marine::RowsText(rows) << " (--rows), the block an allocator with rows=\""
        << marine::RowsText(rows) << "\" uses:\n";
    print_matrix(marine::SelectRows(T, rows), rows);
    rank_line(rows);
  }
  std::cout << out.str();
  return kExitOk;
}

}  // namespace fathom
