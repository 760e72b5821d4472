// haptic_loop_test.cpp: the haptic tick on the simulated device.
//
//        hand pulls the handle down 1 cm
//             |
//   - - - - - x - - - -   start (workspace centre)
//   ==========o=========  plane 5 mm below, K = 1000 N/m
//
// Properties: the proxy rests on the plane while the handle sinks in; the force points
// up and balances the hand; forces fade in after start; every fault (compute over
// budget, NaN joint angles, runaway speed, a failed read) gives zero torque and is
// counted; the thread keeps its period in real time.
#include <array>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <thread>

#include <gtest/gtest.h>
#include <Eigen/LU>

#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "tests/wait_until.hpp"

namespace hapto::engine {
namespace {

const device::DeviceModel& delta7() {
  static const device::DeviceModel m = device::default_device_model();
  return m;
}

HapticWorld plane_below(double dz, double K = 1000.0) {
  HapticWorldDef def;
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.X_WS.translation() = delta7().workspace.centre + Eigen::Vector3d(0, 0, -dz);
  plane.material.stiffness_n_per_m = K;
  def.primitives.push_back(plane);
  return HapticWorld(std::move(def));
}

// virtual time: the wall-clock compute budget says nothing about the simulation, and a
// stall of the shared machine must not fail these tests
HapticLoopDef virtual_time_def() {
  HapticLoopDef def;
  def.compute_budget_s = 1e9;
  return def;
}

void hand_down(device::SimDevice& dev, double dz) {
  device::HandDef hand;
  hand.active = true;
  const Eigen::Vector3d c = delta7().workspace.centre;
  hand.target = [c, dz](double, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = c + Eigen::Vector3d(0, 0, -dz);
    v.setZero();
  };
  dev.set_hand(hand);
}

TEST(HapticLoop, PlaneHoldsTheProxyAndPushesBackOnTheHand) {
  device::SimDevice dev(delta7());
  dev.open();
  hand_down(dev, 0.01);
  const HapticWorld world = plane_below(0.005);
  HapticLoop loop(dev, world, virtual_time_def());
  for (int k = 0; k < 2000; ++k) {
    loop.tick();
    dev.advance(1e-3);
  }
  const HapticState& s = loop.state();
  const double plane_z = delta7().workspace.centre.z() - 0.005;
  EXPECT_TRUE(s.in_contact);
  EXPECT_NEAR(s.proxy_W.z(), plane_z, 1e-5);
  EXPECT_LT(s.tool_W.z(), plane_z);
  EXPECT_NEAR(s.force_W.z(), 1000.0 * (plane_z - s.tool_W.z()), 0.05);
  EXPECT_GT(s.force_W.z(), 0.5);
  EXPECT_EQ(loop.counters().watchdog_events, 0u);
  EXPECT_EQ(loop.counters().ticks, 2000u);
}

TEST(HapticLoop, ForcesFadeInAfterStart) {
  device::SimDevice dev(delta7());
  dev.open();
  hand_down(dev, 0.01);
  HapticLoopDef def = virtual_time_def();
  def.force_ramp_s = 1.0;
  const HapticWorld world = plane_below(0.0005);  // touching almost at once
  HapticLoop loop(dev, world, def);
  double f_early = 0.0;
  for (int k = 0; k < 1500; ++k) {
    loop.tick();
    dev.advance(1e-3);
    if (k == 100) f_early = loop.state().force_W.norm();
  }
  EXPECT_LT(f_early, 0.2 * loop.state().force_W.norm());
}

// a wall clock the test steps by hand: the budget and the hold are rules of real time,
// tested without a wall-clock margin (a loaded machine may stall any tick for 50 ms)
double g_stepped_clock_s = 0.0;
double stepped_clock() noexcept { return g_stepped_clock_s; }

TEST(HapticLoop, ComputeOverBudgetTurnsForceOffForTheHoldTime) {
  // the budget is a real-time rule: a real-time simulated device, ticked by hand, both
  // on the stepped clock
  g_stepped_clock_s = 100.0;
  device::SimDef sd;
  sd.virtual_time = false;
  sd.wall_clock = &stepped_clock;
  device::SimDevice dev(delta7(), sd);
  dev.open();
  const HapticWorld world = plane_below(0.005);
  HapticLoopDef def;
  def.compute_budget_s = 0.05;
  def.watchdog_hold_s = 0.2;
  def.wall_clock = &stepped_clock;
  HapticLoop loop(dev, world, def);
  const auto tick_after = [&](double dt) {
    g_stepped_clock_s += dt;
    loop.tick();
  };
  tick_after(1e-3);
  EXPECT_EQ(loop.counters().budget_overruns, 0u);
  loop.inject_compute_delay(0.1);  // a 100 ms stall inside one tick
  tick_after(1e-3);
  loop.inject_compute_delay(0.0);
  tick_after(0.1);  // within the hold: zero torque
  EXPECT_EQ(loop.counters().budget_overruns, 1u);
  EXPECT_EQ(loop.counters().watchdog_events, 1u);
  EXPECT_FALSE(loop.state().force_enabled);
  EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  tick_after(0.15);  // 0.25 s after the stall: beyond the hold
  EXPECT_TRUE(loop.state().force_enabled);
  EXPECT_EQ(loop.counters().watchdog_events, 1u);
  // a tick that computes just inside the budget is no overrun
  loop.inject_compute_delay(0.049);
  tick_after(1e-3);
  EXPECT_EQ(loop.counters().budget_overruns, 1u);
}

// in virtual time the same stall changes nothing: the run stays repeatable
TEST(HapticLoop, VirtualTimeRunsIgnoreWallClockStalls) {
  device::SimDevice dev(delta7());
  dev.open();
  const HapticWorld world = plane_below(0.005);
  HapticLoop loop(dev, world);
  loop.inject_compute_delay(0.1);
  for (int k = 0; k < 10; ++k) {
    loop.tick();
    dev.advance(1e-3);
  }
  EXPECT_EQ(loop.counters().watchdog_events, 0u);
  EXPECT_TRUE(loop.state().force_enabled);
}

// a device whose joints read NaN, or that fails to read
class BrokenDevice final : public device::Device {
 public:
  enum class Mode { nan, fail, fast };
  explicit BrokenDevice(Mode m) : Device(delta7()), mode_(m) {}
  void open() override {}
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(device::JointSample& s) noexcept override {
    s.t += 1e-3;
    s.status = device::kStatusOk;
    s.alpha = device::inverse_kinematics(delta7().geometry, delta7().workspace.centre).alpha;
    if (mode_ == Mode::nan) s.alpha[1] = std::numeric_limits<double>::quiet_NaN();
    if (mode_ == Mode::fast) {
      // joint rates that move the handle at 10 m/s
      const Eigen::Matrix3d J =
          device::jacobian(delta7().geometry, s.alpha, delta7().workspace.centre);
      s.alpha_dot = J.inverse() * Eigen::Vector3d(10.0, 0.0, 0.0);
    }
    return mode_ != Mode::fail;
  }

 protected:
  bool send(const device::JointCommand&) noexcept override { return true; }

 private:
  Mode mode_;
};

TEST(HapticLoop, FaultsGiveZeroTorqueAndAreCounted) {
  const HapticWorld world = plane_below(0.005);
  {
    BrokenDevice dev(BrokenDevice::Mode::nan);
    HapticLoop loop(dev, world, virtual_time_def());
    for (int k = 0; k < 10; ++k) loop.tick();
    EXPECT_EQ(loop.counters().kinematic_faults, 10u);
    EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  }
  {
    BrokenDevice dev(BrokenDevice::Mode::fail);
    HapticLoop loop(dev, world, virtual_time_def());
    for (int k = 0; k < 10; ++k) loop.tick();
    EXPECT_EQ(loop.counters().device_faults, 10u);
    EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  }
  {
    BrokenDevice dev(BrokenDevice::Mode::fast);
    HapticLoop loop(dev, world, virtual_time_def());
    for (int k = 0; k < 10; ++k) loop.tick();
    EXPECT_GE(loop.counters().runaway, 1u);
    EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  }
}

TEST(HapticLoop, ThreadKeepsItsPeriodInRealTime) {
  device::SimDef def;
  def.virtual_time = false;
  device::SimDevice dev(delta7(), def);
  dev.open();
  const HapticWorld world = plane_below(0.005);
  HapticLoop loop(dev, world);
  loop.start();
  EXPECT_TRUE(hapto_test::wait_until([&] { return loop.ticks_now() >= 400; }));
  loop.stop();
  EXPECT_GE(loop.counters().ticks, 400u);
  EXPECT_NEAR(loop.period().quantile(0.5), 1e-3, 0.3e-3);
  EXPECT_FALSE(loop.realtime().memory_lock.empty());
  EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));  // stop leaves zero torque
}

// a histogram of several parts added up is the histogram of all of them: the same count,
// quantiles, mean and max (seeded durations, 0.1 us .. 12 ms: the overflow bin too)
TEST(DurationHistogram, PartsAddedUpEqualTheWhole) {
  std::mt19937 rng(181226);
  std::exponential_distribution<double> duration(1.0 / 80e-6);
  // (400 kB each: on the heap)
  auto parts = std::make_unique<std::array<DurationHistogram, 4>>();
  auto& [whole, a, b, sum] = *parts;
  for (int k = 0; k < 20000; ++k) {
    const double d = k % 997 == 0 ? 12e-3 : duration(rng);
    whole.record(d);
    (k % 3 == 0 ? a : b).record(d);
  }
  sum.add(a);
  sum.add(b);
  EXPECT_EQ(sum.count(), whole.count());
  for (double q : {0.01, 0.5, 0.9, 0.99, 0.999, 1.0}) EXPECT_EQ(sum.quantile(q), whole.quantile(q));
  EXPECT_EQ(sum.max(), whole.max());
  EXPECT_NEAR(sum.mean(), whole.mean(), 1e-12 * whole.mean());
  EXPECT_NE(a.quantile(0.5), 0.0);
}

TEST(TripleBuffer, ReaderSeesOnlyNewerValuesAndTheLast) {
  TripleBuffer<std::uint64_t> box;
  constexpr std::uint64_t kLast = 200000;
  std::thread writer([&] {
    for (std::uint64_t i = 1; i <= kLast; ++i) box.write(i);
  });
  std::uint64_t seen = 0, v = 0;
  bool monotonic = true;
  while (seen < kLast) {
    if (box.read(v)) {
      monotonic = monotonic && v > seen;
      seen = v;
    }
  }
  writer.join();
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(seen, kLast);
}

}  // namespace
}  // namespace hapto::engine

namespace hapto::engine {
namespace {

// Properties: the finger force sent through the inbox becomes the gripper torque through
// the lever, saturated at the gripper's peak; NaN becomes zero torque and is counted
TEST(HapticLoop, GripperTorqueFromTheFingerForce) {
  device::SimDevice dev(delta7());
  dev.open();
  const HapticWorld world = plane_below(0.02);
  HapticLoopDef def = virtual_time_def();
  def.gripper_lever_m = 0.02;
  HapticLoop loop(dev, world, def);
  loop.exchange().input.write(HapticInput{2.0});
  loop.tick();
  EXPECT_NEAR(dev.last_sent().gripper_tau, 0.04, 1e-12);
  loop.exchange().input.write(HapticInput{1000.0});
  loop.tick();
  EXPECT_NEAR(dev.last_sent().gripper_tau, delta7().gripper_torque_peak, 1e-12);
  loop.exchange().input.write(HapticInput{std::numeric_limits<double>::quiet_NaN()});
  loop.tick();
  EXPECT_EQ(dev.last_sent().gripper_tau, 0.0);
  EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  EXPECT_EQ(loop.counters().non_finite, 1u);
}

}  // namespace
}  // namespace hapto::engine

namespace hapto::engine {
namespace {

// a joint-rate limit is the kinematic device's: refused by its HapticLoopDef name on a
// joint-level device, not asked of a Cartesian one
TEST(HapticLoop, TheJointRateLimitIsCheckedWhereJointsAre) {
  HapticLoopDef def;
  def.max_joint_rate_rad_per_s = 0.0;
  device::SimDevice joints(delta7());
  try {
    HapticLoop loop(joints, plane_below(0.005), def);
    ADD_FAILURE() << "a zero joint-rate limit was accepted on the delta";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("HapticLoopDef.max_joint_rate_rad_per_s"),
              std::string::npos)
        << e.what();
  }
  device::IdealDevice cartesian;
  EXPECT_NO_THROW(HapticLoop(cartesian, plane_below(0.005), def));
}

}  // namespace
}  // namespace hapto::engine
