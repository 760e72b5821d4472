// world_broadphase.cpp: the objects as FCL boxes in a DynamicAABBTreeCollisionManager.
#include "world_broadphase.hpp"

#include <cstdint>

#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision_object.h>

namespace hapto::engine {

struct WorldBroadphase::Impl {
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects;
  fcl::DynamicAABBTreeCollisionManagerd manager;
};

WorldBroadphase::WorldBroadphase(const std::vector<BroadphaseObject>& objects)
    : impl_(std::make_unique<Impl>()), size_(static_cast<int>(objects.size())) {
  // each object's bounding box, posed in the world; the tree is built once
  for (const BroadphaseObject& o : objects) {
    const Eigen::Vector3d e = 2.0 * o.half_extent.cwiseMax(1e-9);
    auto obj =
        std::make_unique<fcl::CollisionObjectd>(std::make_shared<fcl::Boxd>(e.x(), e.y(), e.z()));
    obj->setTransform(o.X_WB);
    obj->computeAABB();
    obj->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(o.index)));
    impl_->manager.registerObject(obj.get());
    impl_->objects.push_back(std::move(obj));
  }
  impl_->manager.setup();
}

WorldBroadphase::~WorldBroadphase() = default;

namespace {

struct Found {
  int* out;
  int capacity;
  int count;
  bool overflow;
};

bool collect(fcl::CollisionObjectd* o, fcl::CollisionObjectd*, void* data) {
  auto* f = static_cast<Found*>(data);
  if (f->count == f->capacity) {
    f->overflow = true;
    return true;  // stop: the caller tests everything
  }
  f->out[f->count++] = static_cast<int>(reinterpret_cast<std::intptr_t>(o->getUserData()));
  return false;
}

}  // namespace

bool WorldBroadphase::overlapping(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int* out,
                                  int capacity, int& count) const noexcept {
  // this thread's query box, resized and moved in place
  thread_local std::shared_ptr<fcl::Boxd> box = std::make_shared<fcl::Boxd>(1.0, 1.0, 1.0);
  thread_local fcl::CollisionObjectd query(box);
  box->side = (hi - lo).cwiseMax(1e-12);
  box->computeLocalAABB();
  query.setTranslation(0.5 * (lo + hi));
  query.computeAABB();
  Found f{out, capacity, 0, false};
  impl_->manager.collide(&query, &f, collect);
  count = f.count;
  return !f.overflow;
}

}  // namespace hapto::engine
