// The Bullet world of one running state (sim/simulation.h): double precision,
// no gravity (weight and buoyancy are the restoring plugin's), Bullet's
// default collision configuration with small pools, the dynamic AABB tree
// broad phase and the sequential-impulse solver. `fathom bench` steps this
// same world with one body as its baseline (app/bench_command.cc).
#ifndef FATHOM_SIM_PHYSICS_WORLD_H_
#define FATHOM_SIM_PHYSICS_WORLD_H_

#include <btBulletDynamicsCommon.h>

namespace fathom {

class PhysicsWorld {
 public:
  PhysicsWorld() : config_(SmallPools()), dispatcher_(&config_), world_(&dispatcher_, &broadphase_, &solver_, &config_) {
    world_.setGravity(btVector3(0, 0, 0));
  }
  PhysicsWorld(const PhysicsWorld&) = delete;
  PhysicsWorld& operator=(const PhysicsWorld&) = delete;
  btDiscreteDynamicsWorld* world() { return &world_; }
  // Broad phase at the bodies' current poses: afterwards every pair of bodies
  // whose bounding boxes overlap is in the pair cache.
  const btBroadphasePairArray& OverlappingPairs() {
    world_.updateAabbs();
    broadphase_.calculateOverlappingPairs(&dispatcher_);
    return broadphase_.getOverlappingPairCache()->getOverlappingPairArray();
  }

 private:
  // Collision pools sized for a few vehicles (Bullet allocates beyond them on
  // demand): Bullet's defaults (4096 manifolds and algorithms) cost ~15 ms of
  // allocation and zeroing, paid at every reset, clone and restore, which
  // rebuild the world.
  static btDefaultCollisionConstructionInfo SmallPools() {
    btDefaultCollisionConstructionInfo info;
    info.m_defaultMaxPersistentManifoldPoolSize = 64;
    info.m_defaultMaxCollisionAlgorithmPoolSize = 64;
    return info;
  }
  btDefaultCollisionConfiguration config_;
  btCollisionDispatcher dispatcher_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver solver_;
  btDiscreteDynamicsWorld world_;
};

}  // namespace fathom

#endif  // FATHOM_SIM_PHYSICS_WORLD_H_
