// An out-of-tree fathom controller plugin, the whole file.
// Depth PD: Z = kp (z_ref - z) - kd w   (NED: z down, w down; body FRD).
#include <fathom/controller.h>

#include <cmath>

struct DepthPd {
  double z_ref = 3.0;  // m, NED (down positive)
  double kp = 20.0;    // N/m
  double kd = 8.0;     // N s/m
  FATHOM_PARAMS(DepthPd, (z_ref, "m", "depth set-point"), (kp, "N/m", "proportional gain"),
                (kd, "N s/m", "damping gain"))
  double err = 0.0, sum_sq = 0.0;  // running state (a plain struct is saved whole)
  long n = 0;

  void Setup(fathom::Host& host) {
    if (kp < 0 || kd < 0) throw std::invalid_argument("kp and kd must be >= 0");
    host.LogColumn("err_z", &err);  // a column of <vehicle>.csv
  }
  void Compute(const fathom::ControlInput& in, fathom::Wrench& out) {
    err = z_ref - in.state.z;
    out.Z = kp * err - kd * in.state.w;
    sum_sq += err * err;
    ++n;
  }
  void Finish(fathom::Host& host) {  // summary.json: vehicles.rov.metrics.depth_pd.rms_err_z
    host.Metric("rms_err_z", n > 0 ? std::sqrt(sum_sq / n) : 0.0);
  }
};
FATHOM_CONTROLLER(DepthPd, "depth_pd", "z")
