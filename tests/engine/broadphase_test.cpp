// broadphase_test.cpp: FCL's dynamic AABB tree culling the objects a query tests.
//
//   a 9 x 9 grid of spheres, boxes and capsules 2 cm apart, two icosphere meshes, a
//   floor plane; random (seeded) segments and points over the grid
//
// Expected properties: with the broadphase every cast and closest-point query returns
// exactly what testing every object returns (same object, same t, same point); after
// objects move (set_pose) it still does; below the threshold there is no broadphase.
#include <random>

#include <gtest/gtest.h>

#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"

namespace hapto::engine {
namespace {

HapticWorldDef grid_world() {
  HapticWorldDef def;
  for (int i = 0; i < 81; ++i) {
    PrimitiveDef p;
    p.kind = i % 3 == 0 ? ShapeKind::sphere : i % 3 == 1 ? ShapeKind::box : ShapeKind::capsule;
    p.X_WS.translation() = Eigen::Vector3d(0.02 * (i % 9) - 0.08, 0.02 * (i / 9) - 0.08, 0.0);
    p.X_WS.linear() = Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d(1, 1, 0).normalized()).matrix();
    p.radius = 0.004;
    p.half_extent = Eigen::Vector3d(0.005, 0.003, 0.004);
    p.half_length = 0.003;
    def.primitives.push_back(p);
  }
  PrimitiveDef floor;
  floor.kind = ShapeKind::plane;
  floor.X_WS.translation() = Eigen::Vector3d(0, 0, -0.02);
  def.primitives.push_back(floor);
  for (int m = 0; m < 2; ++m) {
    MeshObjectDef mesh;
    mesh.bvh = std::make_shared<const MeshBvh>(make_icosphere(0.01, 3));
    mesh.X_WM.translation() = Eigen::Vector3d(0.1 * (m ? 1 : -1), 0.0, 0.01);
    def.meshes.push_back(mesh);
  }
  return def;
}

void expect_same(const HapticWorld& culled, const HapticWorld& all, std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-0.12, 0.12);
  for (int k = 0; k < n; ++k) {
    const Eigen::Vector3d a(u(rng), u(rng), 0.5 * u(rng));
    const Eigen::Vector3d b = a + 0.2 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    const WorldHit h1 = culled.cast(a, b), h2 = all.cast(a, b);
    ASSERT_EQ(h1.hit, h2.hit) << k;
    if (h1.hit) {
      EXPECT_EQ(h1.object, h2.object) << k;
      EXPECT_EQ(h1.t, h2.t) << k;
    }
    const WorldClosest c1 = culled.closest(a, 0.01), c2 = all.closest(a, 0.01);
    ASSERT_EQ(c1.found, c2.found) << k;
    if (c1.found) {
      EXPECT_EQ(c1.object, c2.object) << k;
      EXPECT_EQ(c1.distance, c2.distance) << k;
    }
  }
}

TEST(Broadphase, CullingNeverChangesAnAnswer) {
  HapticWorldDef all_def = grid_world();
  all_def.broadphase_min_objects = 1 << 30;
  HapticWorld culled(grid_world()), all(all_def);
  ASSERT_TRUE(culled.broadphase_active());
  ASSERT_FALSE(all.broadphase_active());
  std::mt19937 rng(7);
  expect_same(culled, all, rng, 3000);
  // objects move: they leave the tree and are tested every time
  for (int o : {2, 10, 40, 83}) {
    Eigen::Isometry3d X = culled.pose(o);
    X.translation() += Eigen::Vector3d(0.013, -0.007, 0.004);
    culled.set_pose(o, X);
    all.set_pose(o, X);
  }
  expect_same(culled, all, rng, 3000);
  // a small world gets none
  HapticWorldDef small;
  small.primitives.resize(3);
  EXPECT_FALSE(HapticWorld(small).broadphase_active());
}

}  // namespace
}  // namespace hapto::engine
