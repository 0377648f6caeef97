// Vehicles that overlap where they start. Bullet's contact solver pushes
// interpenetrating bodies apart with whatever impulse it takes, so two
// vehicles placed at the same pose fly apart at metres per second in the
// first steps: with contacts on (<physics contacts>, the default) such a world
// is refused at load, naming both vehicles and the depth of the overlap.
#ifndef FATHOM_SIM_START_OVERLAP_H_
#define FATHOM_SIM_START_OVERLAP_H_

namespace fathom {

class Model;

// Interpenetration deeper than this (m) at the start poses is an overlap;
// touching (distance 0) is not.
constexpr double kStartOverlapTolerance = 1e-3;

// Throws InputError (the world file, the second vehicle's line) when two
// vehicles' collision shapes interpenetrate by more than the tolerance at their
// start poses, as Bullet's narrow phase sees them (with Bullet's collision
// margin, 0.04 m outside a mesh's convex hull; boxes, cylinders and spheres
// are exact). Vehicles without collision shapes take no part.
void CheckStartOverlaps(const Model& model);

}  // namespace fathom

#endif  // FATHOM_SIM_START_OVERLAP_H_
