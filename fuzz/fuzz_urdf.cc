// libFuzzer target: the URDF reader and the <gazebo> block reader. The input
// is a URDF's text, read as if it were <source>/models/fuzz/fuzz.urdf:
// tinyxml2, urdfdom (sim/urdf_dom.h), the merged rigid body, then the
// <gazebo> plugin blocks (marine/gazebo_block.h) and the thruster
// configuration read from them (marine/thruster_config.h, as the thrusters
// plugin and `fathom vehicle` read it).
#include <cstdint>
#include <string>

#include <fathom/marine/gazebo_block.h>

#include "fuzz_common.h"
#include "sim/vehicle_model.h"
#include "sysid/thruster_wrench.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  fathom::fuzz::Guard([&] {
    const fathom::VehicleModel model =
        fathom::LoadVehicleModelString(xml, fathom::fuzz::SourcePath("models/fuzz/fuzz.urdf"));
    (void)fathom::marine::ParseGazeboPlugins(model.gazebo_blocks);
    (void)fathom::sysid::ReadThrusters(model, {{"command", "thrust"}});
  });
  return 0;
}
