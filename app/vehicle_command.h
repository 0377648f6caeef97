// fathom vehicle MODEL — what the simulation will make of a vehicle's
// thrusters: their poses (body FRD) and thrust limits as the thrusters plugin
// reads them from the URDF, and the configuration matrix T (tau = T f) the
// allocators use, for a user to check a model before running it.
#ifndef FATHOM_APP_VEHICLE_COMMAND_H_
#define FATHOM_APP_VEHICLE_COMMAND_H_

#include <string>
#include <vector>

namespace fathom {

// Returns the exit code; throws InputError on bad input (a missing or broken
// model, a model without thrusters, a bad option).
int VehicleCommand(const std::vector<std::string>& args);

}  // namespace fathom

#endif  // FATHOM_APP_VEHICLE_COMMAND_H_
