// guard_test.cpp: the guard stage of the haptic tick, one rule per test.
//
//   tool held at depth d below a plane of stiffness K (so the wall asks F = K d, up)
//   ====================  z = 0
//          x              z = -d
//
// The device is a Cartesian one that reports the sample the test sets and keeps what it
// is sent. Expected properties, each rule alone: the force fades in linearly over
// force_ramp_s after start and again after force was off longer than fade_in_after_off_s
// (one late frame does not restart it); it is clipped to max_force_n before the fade; a
// handle faster than max_speed_m_per_s, or a watchdog trip, holds it off for
// watchdog_hold_s; a fault bit or a failed read, each counted by kind, and a non-finite
// pose send zero force and no weight; a stop fades force and weight out over
// force_ramp_down_s, then zero; an overrun compute budget trips the watchdog on real time
// only.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "hapto/engine/haptics/haptic_loop.hpp"

namespace hapto::engine {
namespace {

class GivenTool final : public device::HapticDevice {
 public:
  explicit GivenTool(bool virtual_time) : virtual_time_(virtual_time) {}
  void open() override {}
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(device::ToolSample& s) noexcept override {
    sample.t = t;
    ++sample.sequence;
    s = sample;
    return read_ok;
  }
  bool write(const device::ToolCommand& c) noexcept override {
    sent = c;
    zeroed = false;
    return true;
  }
  bool write_zero() noexcept override {
    sent = device::ToolCommand{};
    zeroed = true;
    return true;
  }
  bool advance(double dt) noexcept override {
    if (virtual_time_) t += dt;
    return virtual_time_;
  }
  const device::HapticCapabilities& capabilities() const noexcept override { return caps; }

  device::ToolSample sample;
  device::ToolCommand sent;
  device::HapticCapabilities caps;
  double t = 0.0;
  bool read_ok = true, zeroed = false;

 private:
  bool virtual_time_;
};

constexpr double kK = 1000.0, kDepth = 0.004;  // the wall asks 4 N

HapticWorld plane_at_zero() {
  HapticWorldDef def;
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.material.stiffness_n_per_m = kK;
  def.primitives.push_back(plane);
  return HapticWorld(std::move(def));
}

HapticLoopDef guard_def() {
  HapticLoopDef def;
  def.compute_budget_s = 1e9;
  def.force_ramp_s = 0.1;
  return def;
}

// a loop on a tool at depth below the plane (placed above first, so the proxy rests on it)
struct Rig {
  explicit Rig(HapticLoopDef def = guard_def(), bool virtual_time = true)
      : dev(virtual_time), world(plane_at_zero()), loop(dev, world, def) {
    dev.sample.p_DT = {0.0, 0.0, 0.001};
    tick();
    dev.sample.p_DT = {0.0, 0.0, -kDepth};
  }
  void tick() {
    loop.tick();
    dev.advance(1e-3);
  }
  void ticks(int n) {
    for (int k = 0; k < n; ++k) tick();
  }
  double force() const { return dev.sent.f_D.z(); }

  GivenTool dev;
  HapticWorld world;
  HapticLoop loop;
};

TEST(Guard, TheForceFadesInLinearlyAfterStart) {
  Rig r;
  std::vector<double> f, t;
  for (int k = 0; k < 150; ++k) {
    r.tick();
    f.push_back(r.force());
    t.push_back(r.dev.t - 1e-3);  // the tick's sample time (the fade began at t = 0)
  }
  const double full = f.back();
  EXPECT_NEAR(full, kK * kDepth, 1e-3 * kK * kDepth);  // (the proxy's tolerance above)
  for (std::size_t k = 0; k < f.size(); ++k) {
    ASSERT_NEAR(f[k], full * std::min(1.0, t[k] / 0.1), 1e-12) << "t " << t[k];
  }
}

TEST(Guard, ItFadesInAgainOnlyAfterForceWasOffLongerThanALateFrame) {
  Rig r;
  r.ticks(200);
  ASSERT_NEAR(r.force(), 4.0, 4e-3);
  const double full = r.force();
  // one failed read (1 ms off): the force comes back whole
  r.dev.read_ok = false;
  r.tick();
  EXPECT_TRUE(r.dev.zeroed);
  r.dev.read_ok = true;
  r.tick();
  EXPECT_EQ(r.force(), full);
  // 30 ms off (> fade_in_after_off_s): it fades in again from zero
  r.dev.read_ok = false;
  r.ticks(30);
  r.dev.read_ok = true;
  r.tick();
  EXPECT_EQ(r.force(), 0.0);
  r.ticks(50);
  EXPECT_NEAR(r.force(), full * 0.5, 1e-12);  // 50 ms into the 0.1 s fade
  EXPECT_EQ(r.loop.counters().device_faults, 31u);
}

TEST(Guard, TheClipComesBeforeTheFade) {
  HapticLoopDef def = guard_def();
  def.max_force_n = 1.5;
  Rig r(def);
  r.ticks(50);  // halfway through the fade: the tick at t = 0.05 s
  EXPECT_NEAR(r.force(), 1.5 * 0.5, 1e-12);
  r.ticks(100);
  EXPECT_NEAR(r.force(), 1.5, 1e-12);
  EXPECT_NEAR(r.loop.state().force_scale, 1.5 / 4.0, 1e-3);
}

TEST(Guard, ARunawayHandleHoldsTheForceOffForTheHold) {
  Rig r;
  r.ticks(200);
  r.dev.sample.v_DT = {0.0, 0.0, 5.0};  // faster than max_speed_m_per_s = 3
  r.tick();
  r.dev.sample.v_DT.setZero();
  EXPECT_TRUE(r.dev.zeroed);
  EXPECT_EQ(r.loop.counters().runaway, 1u);
  EXPECT_EQ(r.loop.counters().watchdog_events, 1u);
  r.ticks(190);  // still within watchdog_hold_s = 0.2 s
  EXPECT_TRUE(r.dev.zeroed);
  r.ticks(20);  // out of the hold: fading in again
  EXPECT_FALSE(r.dev.zeroed);
  EXPECT_LT(r.force(), 4.0);
}

TEST(Guard, AWatchdogTripHoldsTheForceOff) {
  Rig r;
  r.ticks(200);
  r.loop.trip_watchdog();
  r.tick();
  EXPECT_TRUE(r.dev.zeroed);
  EXPECT_EQ(r.loop.counters().watchdog_events, 1u);
  r.ticks(250);
  EXPECT_FALSE(r.dev.zeroed);
}

TEST(Guard, EachFaultKindGivesZeroForceAndNoWeightAndIsCounted) {
  Rig r;
  r.ticks(200);
  const auto faulted_with = [&](std::uint32_t bits) {
    r.dev.sample.status = bits;
    r.tick();
    r.dev.sample.status = device::kStatusOk;
    return r.dev.zeroed && r.loop.last_command().weight_hold == 0.0 &&
           r.loop.state().force_W.isZero(0.0) && !r.loop.state().force_enabled;
  };
  EXPECT_TRUE(faulted_with(device::kStatusLinkFault));
  EXPECT_TRUE(faulted_with(device::kStatusWatchdog));
  EXPECT_TRUE(faulted_with(device::kStatusJointLimit));
  EXPECT_TRUE(faulted_with(device::kStatusKinematics));
  const LoopCounters& c = r.loop.counters();
  EXPECT_EQ(c.device_faults, 2u);
  EXPECT_EQ(c.joint_limit_faults, 1u);
  EXPECT_EQ(c.kinematic_faults, 1u);
  r.tick();
  EXPECT_FALSE(r.dev.zeroed);  // a sample without fault bits is served again
}

TEST(Guard, ANonFinitePoseIsZeroForceAndCounted) {
  Rig r;
  r.ticks(200);
  r.dev.sample.p_DT.x() = std::numeric_limits<double>::quiet_NaN();
  r.tick();
  EXPECT_TRUE(r.dev.zeroed);
  EXPECT_EQ(r.loop.counters().non_finite, 1u);
}

TEST(Guard, AStopFadesForceAndWeightOutThenSendsZero) {
  HapticLoopDef def = guard_def();
  def.force_ramp_down_s = 0.05;
  Rig r(def);
  r.ticks(200);
  r.loop.request_ramp_down();
  r.tick();  // the stop's first tick: factor 1
  double last_force = r.force(), last_weight = r.loop.last_command().weight_hold;
  for (int k = 0; k < 48; ++k) {
    r.tick();
    ASSERT_FALSE(r.dev.zeroed) << k;
    EXPECT_LT(r.force(), last_force);
    EXPECT_LT(r.loop.last_command().weight_hold, last_weight);
    last_force = r.force();
    last_weight = r.loop.last_command().weight_hold;
  }
  r.ticks(3);
  EXPECT_TRUE(r.dev.zeroed);
  EXPECT_TRUE(r.loop.ramped_down());
}

TEST(Guard, AnOverrunComputeBudgetTripsTheWatchdogOnRealTimeOnly) {
  HapticLoopDef def = guard_def();
  def.compute_budget_s = 1e-3;
  Rig virtual_rig(def, /*virtual_time=*/true);
  virtual_rig.loop.inject_compute_delay(0.01);
  virtual_rig.ticks(5);
  EXPECT_EQ(virtual_rig.loop.counters().budget_overruns, 0u);
  Rig real_rig(def, /*virtual_time=*/false);
  real_rig.loop.inject_compute_delay(0.01);
  real_rig.tick();
  EXPECT_GE(real_rig.loop.counters().budget_overruns, 1u);
  EXPECT_GE(real_rig.loop.counters().watchdog_events, 1u);
  real_rig.loop.inject_compute_delay(0.0);
  real_rig.tick();
  EXPECT_TRUE(real_rig.dev.zeroed);  // held off after the overrun
}

}  // namespace
}  // namespace hapto::engine
