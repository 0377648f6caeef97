// libFuzzer target: plugin parameter parsing. The input is one <plugin>
// element (attributes and children: the parameters), put on a BlueROV2 Heavy
// in a fixed world; the host checks the parameters against the plugin's table
// (sim/plugin_host.cc), the plugin's Configure reads them (the SDK's Params,
// <fathom/plugin.hpp>, and each plugin's own schedule, path or table
// parsing), and the world runs 20 steps of 10 ms so what was accepted is used.
#include <cstdint>
#include <string>

#include "fuzz_common.h"
#include "sim/simulation.h"
#include "sim/world_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string plugin(reinterpret_cast<const char*>(data), size);
  const std::string xml =
      "<world name=\"fuzz\"><physics step=\"0.01\" duration=\"0.2\"/>"
      "<vehicle name=\"rov\" model=\"../models/bluerov2_heavy/bluerov2_heavy.urdf\">" +
      plugin + "</vehicle></world>";
  fathom::fuzz::Guard([&] {
    fathom::Simulation sim(fathom::LoadWorldString(xml, fathom::fuzz::SourcePath("worlds/fuzz.world")),
                           &fathom::fuzz::Loader());
    while (sim.Step()) {
    }
  });
  return 0;
}
