#include "sim/start_overlap.h"

#include <btBulletDynamicsCommon.h>

#include <cstdio>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include "sim/error.h"
#include "sim/frames.h"
#include "sim/model.h"
#include "sim/rigid_body.h"

namespace fathom {

void CheckStartOverlaps(const Model& model) {
  const std::vector<VehicleEntry>& vehicles = model.vehicles();
  if (vehicles.size() < 2) return;
  // A world of its own, only for the narrow phase at the start poses.
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher(&config);
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world(&dispatcher, &broadphase, &solver, &config);
  std::vector<std::unique_ptr<RigidBody>> bodies;
  std::map<const btCollisionObject*, size_t> index;
  for (const VehicleEntry& v : vehicles) {
    const VehicleSpec& vs = v.spec;
    bodies.push_back(std::make_unique<RigidBody>(v.model, &world, Eigen::Vector3d(vs.xyz.data()),
                                                 Eigen::Vector3d(vs.rpy.data()), Eigen::Vector3d::Zero(),
                                                 Eigen::Vector3d::Zero()));
    index[bodies.back()->body()] = bodies.size() - 1;
  }
  world.performDiscreteCollisionDetection();
  // The deepest point of each pair.
  std::map<std::pair<size_t, size_t>, std::pair<double, btVector3>> deepest;
  for (int m = 0; m < dispatcher.getNumManifolds(); ++m) {
    const btPersistentManifold* pm = dispatcher.getManifoldByIndexInternal(m);
    const btCollisionObject* a = pm->getBody0();
    const btCollisionObject* b = pm->getBody1();
    if (!a->hasContactResponse() || !b->hasContactResponse()) continue;
    size_t ia = index.at(a), ib = index.at(b);
    if (ia > ib) std::swap(ia, ib);
    for (int k = 0; k < pm->getNumContacts(); ++k) {
      const btManifoldPoint& p = pm->getContactPoint(k);
      const double d = p.getDistance();
      auto it = deepest.find({ia, ib});
      if (d < -kStartOverlapTolerance && (it == deepest.end() || d < it->second.first))
        deepest[{ia, ib}] = {d, p.getPositionWorldOnA()};
    }
  }
  if (deepest.empty()) return;
  const auto& [pair, hit] = *deepest.begin();
  const VehicleSpec& a = vehicles[pair.first].spec;
  const VehicleSpec& b = vehicles[pair.second].spec;
  const btVector3& q = hit.second;
  const Eigen::Vector3d p_ned = frames::EnuToNed(Eigen::Vector3d(q.x(), q.y(), q.z()));
  char msg[640];
  std::snprintf(msg, sizeof msg,
                "vehicles '%s' (line %d) and '%s' overlap at their start poses: their collision shapes "
                "interpenetrate by %.3g m (near NED %.3g %.3g %.3g m), and Bullet's contact solver would push them "
                "apart at once. Move one, or switch contacts between vehicles off with <physics contacts=\"false\"/>",
                a.name.c_str(), a.line, b.name.c_str(), -hit.first, p_ned.x(), p_ned.y(), p_ned.z());
  throw InputError(model.spec().path, b.line, msg);
}

}  // namespace fathom
