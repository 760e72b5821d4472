// workspace_map_test.cpp: the device-to-world map and its inverse.
//
// Expected properties (seeded maps: scales 0.2..5, random rotations, offsets within 1 m):
//   - to_device(to_world(p_D)) = p_D and to_world(to_device(p_W)) = p_W to 1e-12 m;
//   - to_world is offset + R (s p_D): the origin goes to the offset, a unit step along D's
//     x to s times R's first column;
//   - a velocity maps as the difference of two points does (no offset).
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "hapto/engine/haptics/workspace_map.hpp"

namespace hapto::engine {
namespace {

WorkspaceMap random_map(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  WorkspaceMap m;
  m.scale = std::exp(std::log(5.0) * u(rng));
  m.rotation = Eigen::AngleAxisd(3.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
                   .toRotationMatrix();
  m.offset = Eigen::Vector3d(u(rng), u(rng), u(rng));
  return m;
}

TEST(WorkspaceMap, ToDeviceIsTheInverseOfToWorld) {
  std::mt19937 rng(24);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  for (int trial = 0; trial < 50; ++trial) {
    const WorkspaceMap m = random_map(rng);
    const Eigen::Vector3d p_D(u(rng), u(rng), u(rng)), p_W(u(rng), u(rng), u(rng));
    EXPECT_LT((m.to_device(m.to_world(p_D)) - p_D).norm(), 1e-12) << trial;
    EXPECT_LT((m.to_world(m.to_device(p_W)) - p_W).norm(), 1e-12) << trial;
    EXPECT_LT((m.to_world(Eigen::Vector3d::Zero()) - m.offset).norm(), 1e-15) << trial;
    EXPECT_LT(
        (m.to_world(Eigen::Vector3d::UnitX()) - m.offset - m.scale * m.rotation.col(0)).norm(),
        1e-12)
        << trial;
    const Eigen::Vector3d v_W(u(rng), u(rng), u(rng));
    EXPECT_LT((m.velocity_to_device(v_W) - (m.to_device(p_W + v_W) - m.to_device(p_W))).norm(),
              1e-12)
        << trial;
  }
}

}  // namespace
}  // namespace hapto::engine
