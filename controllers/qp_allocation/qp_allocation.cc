// qp_allocation — an allocator-kind plugin: the commanded body wrench "tau"
// becomes one thrust per thruster by the constrained QP of thesis eq. 2.45
// (the thesis's "optimised" allocation), solved every step:
//
//   min f'Wf + s'Qs + beta fbar   s.t.  T_S f = tau_S + s,  f_min <= f <= f_max,  |f_i| <= fbar
//
// The limits f_min, f_max are the thrusters plugin's (its thrust curve at
// -/+max_rpm), so the thrusts it commands are always reachable; when tau is
// not, Q decides which wrench rows give way (thesis §5.2.5: Q1 = diag{2000,
// 200, 200, 200, 200, 20} keeps surge and lets yaw go). The math, the solver
// and its manual: <fathom/marine/qp_allocator.h> and box_qp.h;
// docs/controllers/allocation.md explains why the solver is written here and
// how fast it is (bench/bench_allocation.cc).
//
// Each step (at the physics rate, or at rate=): tau_S from "tau", solve
// (warm-started from the previous step's active set), "thruster_cmd" = f (N).
// With finite Q the QP trades a small slack for thrust even when tau is
// feasible: s = -Q^-1 (T W^-1 T' + Q^-1)^-1 tau (alloc_err_<row> shows it);
// raise Q for a closer fit.
//
//   parameter  default                  unit  meaning
//   rows       all                      -     wrench rows allocated, e.g. "X Y N" (as static_allocation);
//                                             dependent rows are allowed (the slack absorbs what T cannot do)
//   W          1                        -     thruster weights w_i > 0 (1 value for all, or n values)
//   Q          200 200 200 200 200 200  -     wrench-row weights q >= 0 on X Y Z K M N (six values;
//                                             rows not allocated are ignored); the thesis stack's default
//   beta       0                        N     weight of the peak thrust fbar = max |f_i| (J is in N^2 with
//                                             W = 1, so beta fbar is too)
//
// Needs <plugin file="thrusters" command="thrust"/> on the same vehicle.
// Bus, log columns and metrics: allocator_io.h (f_i, sat_i, alloc_err_<row>;
// sat_time_i, sat_time_any, max_alloc_err_<row>, a warning when the thrusters fall short), plus
//   log column  qp_iters            active-set iterations of this step's solve
//   metrics     qp_max_iters        the most iterations one solve took
//               qp_failures         solves that hit the iteration cap (their f is feasible, not optimal)
//
// Example (thesis §5.2.5, surge prioritised over yaw):
//   <vehicle name="rov" model="../models/bluerov2_heavy/bluerov2_heavy.urdf" mode="planar">
//     <plugin file="thrusters" command="thrust"/>
//     ...controllers...
//     <plugin file="qp_allocation" rows="X Y N"><Q>2000 200 200 200 200 20</Q></plugin>
//   </vehicle>
#include <fathom/marine/configuration_matrix.h>
#include <fathom/marine/qp_allocator.h>
#include <fathom/plugin.hpp>

#include <algorithm>
#include <string>
#include <vector>

#include "controllers/allocation_common/allocator_io.h"

namespace {

namespace alloc = fathom::allocation;
namespace marine = fathom::marine;
using fathom::Param;
using fathom::ParamError;
using fathom::Params;

class QpAllocation {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    return {
        Param("rows", "string", "all", "",
              "wrench rows allocated: X Y Z K M N (or u v w roll pitch yaw), e.g. \"X Y N\"; all = 6-DOF"),
        Param("W", "vector", "1", "", "thruster weights w_i > 0, W = diag(w): 1 value for all or one per thruster"),
        Param("Q", "vector", "200 200 200 200 200 200", "",
              "wrench-row weights q >= 0 on X Y Z K M N, Q = diag(q) (thesis Q1: 2000 200 200 200 200 20)", 6),
        Param("beta", "double", "0", "N", "weight of the peak thrust max |f_i| in the cost (eq. 2.45)"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    host_ = &host;
    const alloc::ThrusterSetup setup = alloc::ReadThrusters(host, "qp_allocation");
    rows_ = alloc::ReadRows(params);
    const Eigen::MatrixXd T_s = marine::SelectRows(setup.T, rows_);
    const Eigen::VectorXd w = alloc::ReadThrusterWeights(params, "W", setup.n);
    const std::vector<double> q6 = params.Vector("Q", {200, 200, 200, 200, 200, 200}, 6);
    Eigen::VectorXd q(static_cast<Eigen::Index>(rows_.size()));
    for (size_t k = 0; k < rows_.size(); ++k) {
      q[static_cast<Eigen::Index>(k)] = q6[static_cast<size_t>(rows_[k])];
      if (!(q[static_cast<Eigen::Index>(k)] >= 0.0))
        throw ParamError("Q", params.Line("Q"), "Q weights must be >= 0");
    }
    const double beta = params.Double("beta", 0.0);
    if (!(beta >= 0.0)) throw ParamError("beta", params.Line("beta"), "expected beta >= 0, got '" + params.String("beta") + "'");
    const int rank = marine::Rank(T_s);
    if (rank < static_cast<int>(rows_.size()))
      host.Warn(alloc::RankAdvice(setup.T, rows_, rank) + ". qp_allocation still runs: Q decides which of them give way");
    allocator_ = marine::QpAllocator(T_s, w, q, beta, setup.lo, setup.hi);
    cmd_ = setup.cmd;
    n_ = setup.n;
    tau_.Configure(host, setup.tau, rows_, "qp_allocation");
    record_.Configure(host, setup, rows_);
    host.LogColumn("qp_iters", &iters_);
    for (int i = 0; i < n_; ++i) cmd_[i] = 0.0;
  }

  // The QP's warm start, the logged values and the metric sums (thruster_cmd
  // is on the bus).
  template <class S>
  void State(S& s) {
    s(allocator_, tau_, record_, iters_, max_iters_, failures_);
  }

  void Step(const fathom::StepInfo& info) {
    const marine::QpSolution& s = allocator_.Solve(tau_.Read());
    for (int i = 0; i < n_; ++i) cmd_[i] = s.f[i];
    iters_ = s.iterations;
    max_iters_ = std::max(max_iters_, s.iterations);
    if (!s.converged) {
      if (failures_ == 0)
        host_->Warn("the QP hit its iteration cap at t = " + fathom::FormatDouble(info.t) +
                    " s; the thrusts sent are feasible but not optimal (reported once; see metric qp_failures)");
      ++failures_;
    }
    record_.Record(s.f, s.flag, s.s, info.dt);
  }

  void Finish(fathom::Host& host) {
    record_.Report(host);
    host.Metric("qp_max_iters", max_iters_);
    host.Metric("qp_failures", failures_);
  }

 private:
  const fathom::Host* host_ = nullptr;
  std::vector<int> rows_;
  marine::QpAllocator allocator_;
  alloc::TauReader tau_;
  alloc::AllocationRecord record_;
  double* cmd_ = nullptr;
  int n_ = 0;
  double iters_ = 0.0;
  int max_iters_ = 0;
  int failures_ = 0;
};

}  // namespace

FATHOM_PLUGIN(QpAllocation, "qp_allocation", FATHOM_KIND_ALLOCATOR, "1.0.0",
              "tau -> thrust per thruster: the constrained QP of thesis eq. 2.45 (W, Q, beta, thrust limits)")
