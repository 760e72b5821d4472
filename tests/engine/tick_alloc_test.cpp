// tick_alloc_test.cpp: the haptic tick allocates nothing.
//
// This test binary replaces malloc and its kin (glibc lets a program define them; the
// originals stay reachable as __libc_*) to count allocations: operator new, Eigen's
// dynamic matrices and C code all end there. After a warm-up the counter must not move
// over thousands of ticks in contact with a mesh.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <memory>

#include <gtest/gtest.h>

#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/haptics/proxy.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/soft_world.hpp"
#include "path_device.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

// the sanitizers own malloc (a second definition crashes at start-up): there the counter
// is not installed and the tests are skipped (scripts/sanitize.sh does not run them)
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kCounting = false;
#else
constexpr bool kCounting = true;
extern "C" {
void* __libc_malloc(std::size_t n);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t n);
void* __libc_memalign(std::size_t alignment, std::size_t n);

void* malloc(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}
void* aligned_alloc(std::size_t alignment, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_memalign(alignment, n);
}
int posix_memalign(void** out, std::size_t alignment, std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  *out = __libc_memalign(alignment, n);
  return *out != nullptr ? 0 : 12;  // ENOMEM
}
}
#endif

#define REQUIRE_COUNTER() \
  if (!kCounting) GTEST_SKIP() << "allocations are not counted under a sanitizer"

namespace hapto::engine {
namespace {

// opens the simulated device with a hand pressing 1 cm below the centre c, swaying
// `sway` along x (sin t)
void press_hand(device::SimDevice& dev, const Eigen::Vector3d& c, double sway) {
  dev.open();
  device::HandDef hand;
  hand.active = true;
  hand.target = [c, sway](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = c + Eigen::Vector3d(sway * std::sin(t), 0.0, -0.01);
    v = Eigen::Vector3d(sway * std::cos(t), 0.0, 0.0);
  };
  dev.set_hand(hand);
}

// the counter sees what the tests below must not do: an Eigen dynamic matrix allocates
// through malloc, not operator new
TEST(HapticTick, TheCounterSeesEigenAndOperatorNew) {
  REQUIRE_COUNTER();
  const long before = g_allocations.load();
  {
    Eigen::MatrixXd m = Eigen::MatrixXd::Identity(3, 3);
    auto v = std::make_unique<int>(1);
    EXPECT_EQ(m.trace() + *v, 4.0);
  }
  EXPECT_GE(g_allocations.load() - before, 2);
}

//   +--------+
//   |    o <-+-- proxy pushed into the inner corner, then slid along the edges
//   |        |   (inside of a closed box: one, two and three planes at once)
//   +--------+
// Properties: the proxy steps allocate nothing while one to three planes are active.
TEST(HapticTick, ProxyAllocatesNothingWithOneToThreePlanes) {
  REQUIRE_COUNTER();
  const double h = 0.02;
  HapticWorldDef def;
  Material mat;
  mat.static_friction = 0.3;
  mat.dynamic_friction = 0.2;
  def.meshes.push_back(
      {std::make_shared<const MeshBvh>(make_box({h, h, h})), Eigen::Isometry3d::Identity(), mat});
  const HapticWorld world(std::move(def));
  ProxyState s;
  int most_planes = 0;
  auto step = [&](int k) {
    // out through a face, an edge and a corner in turn, circling
    const double a = 0.01 * k;
    const Eigen::Vector3d goal(h + 0.003 * std::cos(a), h + 0.003 * std::sin(1.3 * a),
                               (k / 300) % 2 ? h + 0.002 : 0.0);
    proxy_step(world, ProxyDef{}, goal, s);
    most_planes = std::max(most_planes, s.plane_count);
  };
  for (int k = 0; k < 300; ++k) step(k);  // warm-up
  const long before = g_allocations.load();
  for (int k = 300; k < 3300; ++k) step(k);
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(most_planes, 3);
}

TEST(HapticTick, AllocatesNothingInContact) {
  REQUIRE_COUNTER();
  const device::DeviceModel m = device::default_device_model();
  device::SimDevice dev(m);
  const Eigen::Vector3d c = m.workspace.centre;
  press_hand(dev, c, 0.01);  // swaying 1 cm along x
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

// every effect on: a mesh the hand presses and sways on (vibration, stick-slip, and a
// magnet and viscosity it comes near and into), and a primitive with a magnet and
// viscosity beside it: the effects' queries (closest points, the inside test) and their
// state allocate nothing
TEST(HapticTick, AllocatesNothingWithEveryEffectAndAGuide) {
  REQUIRE_COUNTER();
  const device::DeviceModel m = device::default_device_model();
  device::SimDevice dev(m);
  const Eigen::Vector3d c = m.workspace.centre;
  press_hand(dev, c, 0.02);
  HapticWorldDef def;
  Material mat;
  mat.effects.magnet = {0.01, 1.0};
  mat.effects.viscosity.damping_n_s_per_m = 2.0;
  mat.effects.vibration = {120.0, 0.3};
  mat.effects.stick_slip = {400.0, 0.5};
  HeightMap bumps;  // a 4 x 4 checker of heights
  bumps.width = bumps.height = 4;
  for (int i = 0; i < 16; ++i) bumps.h.push_back(((i + i / 4) % 2) ? 1.0f : 0.0f);
  mat.effects.texture.height_map = std::make_shared<const HeightMap>(bumps);
  mat.effects.texture.depth_m = 0.0005;
  def.meshes.push_back(
      {std::make_shared<const MeshBvh>(make_icosphere(0.05, 4, c + Eigen::Vector3d(0, 0, -0.054))),
       Eigen::Isometry3d::Identity(), mat});
  PrimitiveDef ball;
  ball.kind = ShapeKind::sphere;
  ball.radius = 0.01;
  ball.X_WS.translation() = c + Eigen::Vector3d(0.015, 0.0, 0.01);
  ball.material.effects.magnet = {0.02, 1.0};
  ball.material.effects.viscosity.damping_n_s_per_m = 1.0;
  def.primitives.push_back(ball);
  GuidanceDef rail;  // and a guidance fixture: a polyline past the hand
  rail.shape = GuideShape::polyline;
  rail.points_W = {c + Eigen::Vector3d(-0.02, 0.0, 0.0), c, c + Eigen::Vector3d(0.0, 0.02, 0.01)};
  rail.stiffness_n_per_m = 200.0;
  rail.damping_n_s_per_m = 1.0;
  rail.range_m = 0.03;
  def.guidance.push_back(rail);
  const HapticWorld world(std::move(def));
  auto loop = std::make_unique<HapticLoop>(dev, world);
  for (int k = 0; k < 500; ++k) {  // warm-up
    loop->tick();
    dev.advance(1e-3);
  }
  const long before = g_allocations.load();
  int contact = 0;
  for (int k = 0; k < 3000; ++k) {
    loop->tick();
    dev.advance(1e-3);
    contact += loop->state().in_contact ? 1 : 0;
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_GT(contact, 1000);
}

// the proxy placed again (reset_proxy) while the hand is inside the mesh: the inside test,
// the object turned off, and turned on again once the hand lifts out, allocate nothing
TEST(HapticTick, AllocatesNothingFromInsideAMeshToOutside) {
  REQUIRE_COUNTER();
  const device::DeviceModel m = device::default_device_model();
  device::SimDevice dev(m);
  const Eigen::Vector3d c = m.workspace.centre;
  dev.open();
  device::HandDef hand;
  hand.active = true;
  hand.target = [c](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = c + Eigen::Vector3d(0.0, 0.0, -0.01 + 0.03 * std::clamp(t - 1.0, 0.0, 1.0));
    v.setZero();
  };
  dev.set_hand(hand);
  HapticWorldDef def;
  def.meshes.push_back(
      {std::make_shared<const MeshBvh>(make_icosphere(0.05, 5, c + Eigen::Vector3d(0, 0, -0.05))),
       Eigen::Isometry3d::Identity(), Material{}});
  const HapticWorld world(std::move(def));
  auto loop = std::make_unique<HapticLoop>(dev, world);
  for (int k = 0; k < 500; ++k) {  // warm-up, pressing 1 cm in
    loop->tick();
    dev.advance(1e-3);
  }
  ASSERT_TRUE(loop->state().in_contact);
  loop->reset_proxy();  // placed again, inside
  const long before = g_allocations.load();
  for (int k = 0; k < 2000; ++k) {  // out by t = 2 s, and on
    loop->tick();
    dev.advance(1e-3);
  }
  const long after = g_allocations.load();
  EXPECT_EQ(loop->counters().started_inside, 1u);
  EXPECT_TRUE(loop->world().enabled(0));  // the hand is out: felt again
  EXPECT_EQ(after - before, 0);
}

TEST(HapticTick, AllocatesNothingWithMovingBodiesAndARecorder) {
  REQUIRE_COUNTER();
  // a dynamic box under the pressing hand, its pose changing every tick; every tick
  // recorded
  const device::DeviceModel m = device::default_device_model();
  device::SimDevice dev(m);
  const Eigen::Vector3d c = m.workspace.centre;
  press_hand(dev, c, 0.0);  // still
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
    loop->exchange().body_poses.write(poses);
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

TEST(HapticTick, AllocatesNothingOnADentingSoftBody) {
  REQUIRE_COUNTER();
  // scenes/soft_block.yaml pressed 3 mm in and slid: a new deformed surface every 4 ticks
  // (taken in place, the proxy carried on it) and the local model softening the force.
  // The soft steps are the physics thread's (they may allocate): only the ticks count
  const SceneModel scene = load_scene(std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml");
  SoftWorld soft(scene);
  HapticExchange exchange;
  soft.add_channels(exchange);
  const Eigen::Vector3d offset = scene.def.workspace.offset;
  hapto_test::PathDevice dev([offset](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double x = 0.004 * std::sin(2.0 * t);
    p = Eigen::Vector3d(x, 0.0, std::max(0.017, 0.025 - 0.01 * t)) - offset;
    v = Eigen::Vector3d(0.008 * std::cos(2.0 * t), 0.0, t < 0.8 ? -0.01 : 0.0);
  });
  HapticLoopDef ld = hapto_test::loop_def();
  ld.workspace = scene.def.workspace;
  auto loop = std::make_unique<HapticLoop>(dev, HapticWorld(scene.haptic_model), ld, &exchange);
  long ticking = 0;
  auto tick = [&](int k, bool count) {
    const long before = g_allocations.load();
    loop->tick();
    if (count) ticking += g_allocations.load() - before;
    dev.advance(1e-3);
    if (k % scene.soft[0]->physics_steps_per_step != 0) return;
    const HapticState s = loop->state();
    for (int i = 0; i < scene.soft[0]->physics_steps_per_step; ++i) soft.step(s);
    soft.publish(exchange, 0);
  };
  for (int k = 0; k < 1000; ++k) tick(k, false);  // warm-up: down into the block
  for (int k = 1000; k < 3000; ++k) tick(k, true);
  EXPECT_TRUE(loop->state().in_contact);
  EXPECT_GT(loop->state().soft_step, 400u);
  EXPECT_EQ(ticking, 0);
}

}  // namespace
}  // namespace hapto::engine
