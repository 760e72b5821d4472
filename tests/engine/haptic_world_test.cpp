// haptic_world_test.cpp: the immutable model and each thread's world state over it.
//
//   one model: an icosphere mesh at x = -5 cm, a sphere at x = +5 cm, a floor plane;
//   two HapticWorlds over it (the haptic thread's and another's)
//
// Expected properties: the worlds share the model (one set of BVHs, never copied);
// moving or turning off an object in one world changes nothing in the other nor in the
// model's start poses; a moved object is met where it was moved to, exactly as in a
// model built with it there; a loop given an exchange talks through it, and the engine's
// two threads share nothing else.
#include <gtest/gtest.h>

#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"

namespace hapto::engine {
namespace {

HapticWorldDef two_objects(double sphere_x) {
  HapticWorldDef def;
  MeshObjectDef mesh;
  mesh.bvh = std::make_shared<const MeshBvh>(make_icosphere(0.01, 3));
  mesh.X_WM.translation() = Eigen::Vector3d(-0.05, 0.0, 0.0);
  def.meshes.push_back(mesh);
  PrimitiveDef sphere;
  sphere.kind = ShapeKind::sphere;
  sphere.radius = 0.01;
  sphere.X_WS.translation() = Eigen::Vector3d(sphere_x, 0.0, 0.0);
  def.primitives.push_back(sphere);
  PrimitiveDef floor;
  floor.kind = ShapeKind::plane;
  floor.X_WS.translation() = Eigen::Vector3d(0.0, 0.0, -0.03);
  def.primitives.push_back(floor);
  return def;
}

// straight down onto an object's top from 5 cm above it
WorldHit down_onto(const HapticWorld& w, double x) {
  return w.cast(Eigen::Vector3d(x, 0.0, 0.05), Eigen::Vector3d(x, 0.0, -0.05));
}

TEST(HapticWorld, WorldsOverOneModelShareItAndKeepTheirOwnState) {
  const auto model = std::make_shared<const HapticModel>(two_objects(0.05));
  HapticWorld haptic(model), other(model);
  EXPECT_EQ(&haptic.model(), &other.model());
  EXPECT_EQ(haptic.model().mesh(0).bvh.get(), other.model().mesh(0).bvh.get());

  // the haptic thread's world moves the sphere 3 cm up and turns the mesh off
  Eigen::Isometry3d X_up = Eigen::Isometry3d::Identity();
  X_up.translation() = Eigen::Vector3d(0.05, 0.0, 0.03);
  haptic.set_pose(1, X_up);
  haptic.set_enabled(0, false);

  // there: the sphere's top is 4 cm up, the mesh is not met (the floor is)
  EXPECT_NEAR(down_onto(haptic, 0.05).point.z(), 0.04, 1e-9);
  EXPECT_EQ(down_onto(haptic, -0.05).object, 2);
  // in the other world and in the model, nothing moved
  EXPECT_NEAR(down_onto(other, 0.05).point.z(), 0.01, 1e-9);
  EXPECT_EQ(down_onto(other, -0.05).object, 0);
  EXPECT_TRUE(other.enabled(0));
  EXPECT_NEAR(model->start_pose(1).translation().z(), 0.0, 0.0);
  EXPECT_NEAR(other.pose(1).translation().z(), 0.0, 0.0);
}

TEST(HapticWorld, ACopySharesTheModelAndCopiesTheState) {
  HapticWorld a(two_objects(0.05));
  a.set_enabled(0, false);
  HapticWorld b = a;
  EXPECT_EQ(&a.model(), &b.model());
  EXPECT_FALSE(b.enabled(0));  // the state came along
  b.set_enabled(0, true);
  EXPECT_FALSE(a.enabled(0));  // and is b's own
}

TEST(HapticWorld, AMovedObjectIsMetAsIfItHadBeenBuiltThere) {
  HapticWorld moved(two_objects(0.05));
  const HapticWorld built_there(two_objects(0.02));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.02, 0.0, 0.0);
  moved.set_pose(1, X);
  for (double x = -0.01; x <= 0.05; x += 0.0025) {
    const WorldHit h1 = down_onto(moved, x), h2 = down_onto(built_there, x);
    ASSERT_EQ(h1.hit, h2.hit) << x;
    EXPECT_EQ(h1.object, h2.object) << x;
    EXPECT_EQ(h1.t, h2.t) << x;
    const WorldClosest c1 = moved.closest(Eigen::Vector3d(x, 0.0, 0.015), 0.02);
    const WorldClosest c2 = built_there.closest(Eigen::Vector3d(x, 0.0, 0.015), 0.02);
    ASSERT_EQ(c1.found, c2.found) << x;
    EXPECT_EQ(c1.distance, c2.distance) << x;
  }
  EXPECT_TRUE(moved.contains(1, Eigen::Vector3d(0.02, 0.0, 0.005)));
  EXPECT_FALSE(moved.contains(1, Eigen::Vector3d(0.05, 0.0, 0.0)));  // where it started
}

// Properties: a state's revision is its own: two worlds over one model differ, a copy has
// its original's until either changes, and every change of a pose, a surface, a flag
// gives a new one (turning on an object already on does not)
TEST(HapticWorld, EveryChangeOfStateGivesANewRevision) {
  const auto model = std::make_shared<const HapticModel>(two_objects(0.05));
  HapticWorld a(model), b(model);
  EXPECT_NE(a.revision(), b.revision());
  HapticWorld c = a;
  EXPECT_EQ(c.revision(), a.revision());
  std::uint64_t seen = a.revision();
  const auto changed = [&]() {
    const bool is_new =
        a.revision() != seen && a.revision() != b.revision() && a.revision() != c.revision();
    seen = a.revision();
    return is_new;
  };
  a.set_enabled(0, true);  // (already on)
  EXPECT_FALSE(changed());
  a.set_enabled(0, false);
  EXPECT_TRUE(changed());
  a.set_movable(1);
  EXPECT_TRUE(changed());
  a.set_pose(1, a.pose(1));  // (the same pose: its surface may be another's, so new too)
  EXPECT_TRUE(changed());
  const MeshBvh surface(make_icosphere(0.01, 2));
  a.set_deformed(0, &surface);
  EXPECT_TRUE(changed());
  a.set_deformed(0, &surface);  // (held again: it may have been refitted)
  EXPECT_TRUE(changed());
  c.set_enabled(0, false);
  EXPECT_NE(c.revision(), a.revision());
}

TEST(HapticWorld, AWorldNeedsAModel) {
  EXPECT_THROW(HapticWorld(std::shared_ptr<const HapticModel>()), std::invalid_argument);
}

TEST(HapticExchange, ALoopGivenAnExchangeTalksThroughIt) {
  device::IdealDevice dev;
  dev.open();
  HapticExchange exchange;
  HapticLoopDef def;
  def.compute_budget_s = 1e9;
  HapticLoop loop(dev, HapticWorld(two_objects(0.05)), def, &exchange);
  EXPECT_EQ(&loop.exchange(), &exchange);
  HapticState s;
  EXPECT_FALSE(exchange.state.read(s));  // nothing published before the first tick
  loop.tick();
  dev.advance(1e-3);
  loop.tick();
  ASSERT_TRUE(exchange.state.read(s));
  EXPECT_EQ(s.tick, 2u);
  // a loop made on its own has its own exchange
  HapticLoop alone(dev, HapticWorld(two_objects(0.05)), def);
  EXPECT_NE(&alone.exchange(), &exchange);
}

}  // namespace
}  // namespace hapto::engine
