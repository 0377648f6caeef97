// Test controller: a constant heave force Z that turns into NaN from t >= at.
#include <fathom/controller.h>

#include <limits>

struct NanCtrl {
  double Z = 1.0, at = 0.5;
  FATHOM_PARAMS(NanCtrl, (Z, "N", "heave force before `at`"), (at, "s", "time from which the output is NaN"))
  void Compute(const fathom::ControlInput& in, fathom::Wrench& out) {
    out = {0, 0, in.t >= at ? std::numeric_limits<double>::quiet_NaN() : Z, 0, 0, 0};
  }
};
FATHOM_CONTROLLER(NanCtrl, "test_nan_ctrl", "z")
