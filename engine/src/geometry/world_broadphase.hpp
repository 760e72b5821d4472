// world_broadphase.hpp: FCL's dynamic AABB tree over a haptic world's static objects.
//
// Built once with the world; shared (read only) by every copy of it. A query names the
// objects whose world bounding boxes overlap a box, into a fixed array: no allocation.
// Planes are unbounded and moving bodies change their boxes, so the world tests those
// itself, every time.
#pragma once

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace hapto::engine {

struct BroadphaseObject {
  int index = -1;                                          // object index in the world
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();  // box frame in the world
  Eigen::Vector3d half_extent = Eigen::Vector3d::Zero();   // of the bounding box [m]
};

class WorldBroadphase {
 public:
  explicit WorldBroadphase(const std::vector<BroadphaseObject>& objects);
  ~WorldBroadphase();

  // objects whose boxes overlap [lo, hi], at most `capacity` of them; false when there
  // were more (the caller then tests every object). Each thread's first call allocates
  // its query box (FCL's collide takes a mutable object); later calls allocate nothing.
  bool overlapping(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int* out, int capacity,
                   int& count) const noexcept;
  int size() const noexcept { return size_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int size_ = 0;
};

}  // namespace hapto::engine
