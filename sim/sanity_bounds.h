// Sanity bounds on a vehicle's state (NED position, body velocities): a
// running state beyond them has diverged (exit 3, sim/simulation.cc); a world
// whose initial pose or velocity is beyond them is refused at load (exit 2,
// sim/world_loader.cc), so the two never disagree.
#ifndef FATHOM_SIM_SANITY_BOUNDS_H_
#define FATHOM_SIM_SANITY_BOUNDS_H_

namespace fathom {

constexpr double kMaxPosition = 1e6;         // m, each of x, y, z
constexpr double kMaxLinearVelocity = 1e3;   // m/s, each of u, v, w
constexpr double kMaxAngularVelocity = 1e3;  // rad/s, each of p, q, r

}  // namespace fathom

#endif  // FATHOM_SIM_SANITY_BOUNDS_H_
