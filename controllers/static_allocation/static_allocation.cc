// static_allocation — an allocator-kind plugin: the commanded body wrench
// "tau" becomes one thrust per thruster by the weighted pseudo-inverse of the
// configuration matrix (thesis eq. 2.42-2.44, the thesis's "static"
// allocation), then fitted to the thrust limits. The math and its manual are
// in <fathom/marine/pseudo_inverse.h> (allocation) and
// configuration_matrix.h (T from the URDF); docs/controllers/allocation.md
// compares it with qp_allocation.
//
// Each step (at the physics rate, or at rate=):
//   tau_S   the allocated rows S of "tau" (X Y Z K M N, body FRD)
//   f       = T_w^+ tau_S,  T_w^+ = W^-1 T_S'(T_S W^-1 T_S')^-1   (eq. 2.42)
//   f       <- saturate(f) by `saturation` (scale or clip, see pseudo_inverse.h)
//   "thruster_cmd" = f (N); the thrusters plugin turns it into rotor speed
//                    (the K^-1 of eq. 2.44, with the real thrust curve)
// T is built from the thruster poses the thrusters plugin publishes (read from
// the URDF), the limits from its thrust curve at -/+max_rpm. Inside the limits
// T_S f = tau_S exactly.
//
//   parameter   default  unit  meaning
//   rows        all      -     wrench rows allocated, e.g. "X Y N" for the planar 3-DOF vehicle
//                              (words: X Y Z K M N, u v w roll pitch yaw, surge sway heave, all);
//                              they must be independent rows of T
//   W           1        -     thruster weights w_i > 0 (1 value for all, or n values): W = diag(w)
//   saturation  scale    -     scale: shrink the whole f until no thruster exceeds its limit (keeps
//                              the wrench's direction; the thesis stack's policy) |
//                              clip: clip each thruster alone (thesis §5.2.5's description)
//
// Needs <plugin file="thrusters" command="thrust"/> on the same vehicle
// (refused otherwise, with that fix in the message).
// Bus, log columns and metrics: allocator_io.h (f_i, sat_i, alloc_err_<row>;
// sat_time_i, sat_time_any, max_alloc_err_<row>, a warning when the thrusters fall short), plus
//   log column  alloc_scale    the scale factor a in (0, 1] (1: nothing saturated; clip: always 1)
//   metric      min_alloc_scale the smallest a of the run
//
// Example (the thesis's BlueROV, 3-DOF):
//   <vehicle name="rov" model="../models/bluerov2_heavy/bluerov2_heavy.urdf" mode="planar">
//     <plugin file="thrusters" command="thrust"/>
//     <plugin file="smc_improved" rate="10" dofs="u v yaw"> ... </plugin>
//     <plugin file="static_allocation" rows="X Y N" saturation="scale"/>
//   </vehicle>
#include <fathom/marine/configuration_matrix.h>
#include <fathom/marine/pseudo_inverse.h>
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

class StaticAllocation {
 public:
  static std::vector<fathom::ParamSpec> Parameters() {
    return {
        Param("rows", "string", "all", "",
              "wrench rows allocated: X Y Z K M N (or u v w roll pitch yaw), e.g. \"X Y N\"; all = 6-DOF"),
        Param("W", "vector", "1", "", "thruster weights w_i > 0, W = diag(w): 1 value for all or one per thruster"),
        Param("saturation", "string", "scale", "",
              "scale (shrink all thrusts together: keeps the wrench direction) | clip (each thruster alone)"),
    };
  }

  void Configure(const Params& params, fathom::Host& host) {
    const alloc::ThrusterSetup setup = alloc::ReadThrusters(host, "static_allocation");
    rows_ = alloc::ReadRows(params);
    const Eigen::MatrixXd T_s = marine::SelectRows(setup.T, rows_);
    const int rank = marine::Rank(T_s);
    if (rank < static_cast<int>(rows_.size()))
      throw ParamError("rows", params.Line("rows"), alloc::RankAdvice(setup.T, rows_, rank));
    const Eigen::VectorXd w = alloc::ReadThrusterWeights(params, "W", setup.n);
    const std::string sat = params.String("saturation", "scale");
    marine::Saturation policy = marine::Saturation::kScale;
    if (sat == "clip") policy = marine::Saturation::kClip;
    else if (sat != "scale")
      throw ParamError("saturation", params.Line("saturation"), "expected scale or clip, got '" + sat + "'");
    allocator_ = marine::StaticAllocator(T_s, w, setup.lo, setup.hi, policy);
    cmd_ = setup.cmd;
    n_ = setup.n;
    tau_.Configure(host, setup.tau, rows_, "static_allocation");
    record_.Configure(host, setup, rows_);
    host.LogColumn("alloc_scale", &scale_);
    for (int i = 0; i < n_; ++i) cmd_[i] = 0.0;
  }

  // The logged values and metric sums; the pseudo-inverse is memoryless
  // (err_ is rewritten by every Step; thruster_cmd is on the bus).
  template <class S>
  void State(S& s) {
    s(tau_, record_, scale_, min_scale_);
  }

  void Step(const fathom::StepInfo& info) {
    const Eigen::VectorXd& tau_s = tau_.Read();
    const marine::Saturated r = allocator_.Allocate(tau_s);
    for (int i = 0; i < n_; ++i) cmd_[i] = r.f[i];
    err_.noalias() = allocator_.T() * r.f;
    err_ -= tau_s;
    scale_ = r.scale;
    min_scale_ = std::min(min_scale_, scale_);
    record_.Record(r.f, r.flag, err_, info.dt);
  }

  void Finish(fathom::Host& host) {
    record_.Report(host);
    host.Metric("min_alloc_scale", min_scale_);
  }

 private:
  std::vector<int> rows_;
  marine::StaticAllocator allocator_;
  alloc::TauReader tau_;
  alloc::AllocationRecord record_;
  Eigen::VectorXd err_;
  double* cmd_ = nullptr;
  int n_ = 0;
  double scale_ = 1.0, min_scale_ = 1.0;
};

}  // namespace

FATHOM_PLUGIN(StaticAllocation, "static_allocation", FATHOM_KIND_ALLOCATOR, "1.0.0",
              "tau -> thrust per thruster: weighted pseudo-inverse of T (thesis eq. 2.42), scale or clip at the limits")
