// An out-of-tree fathom controller plugin, the whole file.
// Depth PD: Z = kp (z_ref - z) - kd w   (NED: z down, w down; body FRD).
#include <fathom/controller.h>

struct DepthPd {
  double z_ref = 3.0;  // m, NED (down positive)
  double kp = 20.0;    // N/m
  double kd = 8.0;     // N s/m
  FATHOM_PARAMS(DepthPd, (z_ref, "m", "depth set-point"), (kp, "N/m", "proportional gain"),
                (kd, "N s/m", "damping gain"))

  void Setup(fathom::Host&) {
    if (kp < 0 || kd < 0) throw std::invalid_argument("kp and kd must be >= 0");
  }
  void Compute(const fathom::ControlInput& in, fathom::Wrench& out) {
    out.Z = kp * (z_ref - in.state.z) - kd * in.state.w;
  }
};
FATHOM_CONTROLLER(DepthPd, "depth_pd", "z")
