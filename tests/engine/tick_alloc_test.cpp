// tick_alloc_test.cpp: the haptic tick allocates nothing.
//
// This test binary replaces the global operator new to count allocations; after a
// warm-up the counter must not move over thousands of ticks in contact with a mesh.
#include <atomic>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "hapto/device/model_io.hpp"
#include "hapto/device/sim_device.hpp"
#include "hapto/engine/haptic_loop.hpp"
#include "hapto/engine/recording.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace hapto::engine {
namespace {

TEST(HapticTick, AllocatesNothingInContact) {
  const device::DeviceModel m = device::default_device_model();
  device::SimDevice dev(m);
  dev.open();
  device::HandDef hand;
  hand.active = true;
  const Eigen::Vector3d c = m.workspace.centre;
  hand.target = [c](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = c + Eigen::Vector3d(0.01 * std::sin(t), 0.0, -0.01);
    v = Eigen::Vector3d(0.01 * std::cos(t), 0.0, 0.0);
  };
  dev.set_hand(hand);
  HapticWorldDef def;
  Material mat;
  mat.static_friction = 0.3;
  mat.dynamic_friction = 0.2;
  mat.force_shading = true;
  def.meshes.push_back(
      {std::make_shared<const MeshBvh>(make_icosphere(0.05, 5, c + Eigen::Vector3d(0, 0, -0.054))),
       Eigen::Isometry3d::Identity(), mat});
  const HapticWorld world(std::move(def));
  auto loop = std::make_unique<HapticLoop>(dev, world);
  for (int k = 0; k < 500; ++k) {  // warm-up
    loop->tick();
    dev.advance(1e-3);
  }
  const long before = g_allocations.load();
  for (int k = 0; k < 3000; ++k) loop->tick();
  const long after = g_allocations.load();
  EXPECT_TRUE(loop->state().in_contact);
  EXPECT_EQ(after - before, 0);
}

TEST(HapticTick, AllocatesNothingWithMovingBodiesAndARecorder) {
  // a dynamic box under the pressing hand, its pose changing every tick; every tick
  // recorded
  const device::DeviceModel m = device::default_device_model();
  device::SimDevice dev(m);
  dev.open();
  device::HandDef hand;
  hand.active = true;
  const Eigen::Vector3d c = m.workspace.centre;
  hand.target = [c](double, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = c + Eigen::Vector3d(0.0, 0.0, -0.01);
    v.setZero();
  };
  dev.set_hand(hand);
  HapticWorldDef def;
  PrimitiveDef box;
  box.kind = ShapeKind::box;
  box.half_extent = Eigen::Vector3d(0.02, 0.02, 0.01);
  box.X_WS.translation() = c + Eigen::Vector3d(0, 0, -0.015);
  def.primitives.push_back(box);
  const HapticWorld world(std::move(def));
  HapticLoopDef ld;
  ld.bodies.push_back({0, Eigen::Isometry3d::Identity(), 0.1, Eigen::Vector3d::Constant(1e-5)});
  auto loop = std::make_unique<HapticLoop>(dev, world, ld);
  Recorder recorder(std::string(HAPTO_BINARY_DIR) + "/tick_alloc.haptorec", RecordingHeader{});
  loop->set_recorder(&recorder);
  BodyPoses poses;
  poses.count = 1;
  auto tick = [&](int k) {
    poses.step = static_cast<std::uint64_t>(k);
    poses.body[0].X_WB = box.X_WS;
    poses.body[0].X_WB.translation().x() += 0.002 * std::sin(0.01 * k);
    poses.body[0].v_WB = Eigen::Vector3d(0.02 * std::cos(0.01 * k), 0, 0);
    loop->bodies().poses_inbox().write(poses);
    loop->tick();
    dev.advance(1e-3);
  };
  for (int k = 0; k < 800; ++k) tick(k);  // warm-up
  recorder.drain();
  const long before = g_allocations.load();
  for (int k = 800; k < 3800; ++k) tick(k);
  const long after = g_allocations.load();
  EXPECT_TRUE(loop->state().in_contact);
  EXPECT_EQ(after - before, 0);
  // the box was pushed: its impulse sum points down
  EXPECT_LT(loop->bodies().impulses().linear[0].z(), -1e-3);
}

}  // namespace
}  // namespace hapto::engine
