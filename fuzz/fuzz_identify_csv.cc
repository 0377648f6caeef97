// libFuzzer target: the `fathom identify` log reader (sysid/log_data.h). The
// input is a CSV log's text; it is read for the coupled 3-DOF structure
// (u v r and tau_X tau_Y tau_N needed), the input column chosen automatically
// (tau, or thrust_i / rpm_i through the BlueROV2 Heavy's thrusters).
#include <array>
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "sysid/log_data.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  fathom::fuzz::Guard([&] {
    fathom::sysid::LogOptions options;
    options.model_urdf = fathom::fuzz::SourcePath("models/bluerov2_heavy/bluerov2_heavy.urdf");
    const std::array<bool, 8> state = {true, true, false, false, false, true, false, false};
    const std::array<bool, 6> tau = {true, true, false, false, false, true};
    (void)fathom::sysid::LoadLogText(text, "fuzz.csv", options, state, tau);
  });
  return 0;
}
