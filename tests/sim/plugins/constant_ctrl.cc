// Test controller in the short form: a constant wrench, default DOF z.
#include <fathom/controller.h>

struct ConstantCtrl {
  double X = 0, Y = 0, Z = 0, K = 0, M = 0, N = 0;
  FATHOM_PARAMS(ConstantCtrl, (X, "N", "surge force"), (Y, "N", "sway force"), (Z, "N", "heave force"),
                (K, "N m", "roll moment"), (M, "N m", "pitch moment"), (N, "N m", "yaw moment"))
  void Compute(const fathom::ControlInput&, fathom::Wrench& out) { out = {X, Y, Z, K, M, N}; }
};
FATHOM_CONTROLLER(ConstantCtrl, "test_constant_ctrl", "z")
