// pointer_device_test.cpp: the pointer device: the tool follows the target at a bounded
// speed, stays in its box, pushes nothing but reports the force, and the target is set from
// another thread without the reader ever seeing a torn value.
//
// Expected properties: after enough time the tool is at the target; per tick it moves at
// most max_speed * dt, with the velocity it reports equal to that step over dt; targets
// outside the box end on the box's face; non-finite targets are ignored; the commanded force
// is kept (last_force) and write_zero clears it; a bad def names its field; under a writer
// thread setting (a, a, a) points the reader only ever sees points with equal components.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <thread>

#include "hapto/device/device_spec.hpp"
#include "hapto/device/sim/pointer_device.hpp"

namespace hapto::device {
namespace {

PointerDeviceDef virtual_def() {
  PointerDeviceDef def;
  def.virtual_time = true;
  def.workspace = {Eigen::Vector3d(0.05, 0.0, 0.0), Eigen::Vector3d(0.04, 0.03, 0.02)};
  def.start_position = {0.05, 0.0, 0.0};
  def.max_speed_m_per_s = 0.5;
  return def;
}

ToolSample tick(PointerDevice& d) {
  d.advance(1e-3);
  ToolSample s;
  EXPECT_TRUE(d.read(s));
  return s;
}

TEST(PointerDevice, TheToolFollowsTheTargetAtNoMoreThanItsSpeed) {
  PointerDevice d(virtual_def());
  d.open();
  const Eigen::Vector3d start = d.position();
  const Eigen::Vector3d goal(0.07, 0.02, -0.01);
  d.set_target(goal);
  Eigen::Vector3d last = start;
  int ticks = 0;
  while ((last - goal).norm() > 1e-12 && ticks < 10000) {
    const ToolSample s = tick(d);
    const double step = (s.p_DT - last).norm();
    EXPECT_LE(step, 0.5 * 1e-3 + 1e-12) << "tick " << ticks;
    EXPECT_NEAR((s.v_DT * 1e-3 - (s.p_DT - last)).norm(), 0.0, 1e-12);
    EXPECT_EQ(s.status, kStatusOk);
    last = s.p_DT;
    ++ticks;
  }
  EXPECT_LT((last - goal).norm(), 1e-12);
  // the straight line at full speed: distance / speed, to a tick
  EXPECT_NEAR(ticks, (goal - start).norm() / 0.5 / 1e-3, 1.0);
  // at rest on the target, no velocity
  const ToolSample still = tick(d);
  EXPECT_EQ(still.v_DT.norm(), 0.0);
  EXPECT_LT((d.position() - goal).norm(), 1e-12);
}

TEST(PointerDevice, TargetsOutsideTheBoxEndOnItsFaceAndNonFiniteOnesAreIgnored) {
  PointerDevice d(virtual_def());
  d.open();
  d.set_target({1.0, -1.0, 0.005});
  EXPECT_DOUBLE_EQ(d.target().x(), 0.09);
  EXPECT_DOUBLE_EQ(d.target().y(), -0.03);
  EXPECT_DOUBLE_EQ(d.target().z(), 0.005);
  const Eigen::Vector3d before = d.target();
  d.set_target({std::numeric_limits<double>::quiet_NaN(), 0.0, 0.0});
  d.set_target({0.0, std::numeric_limits<double>::infinity(), 0.0});
  EXPECT_EQ(d.target(), before);
  for (int k = 0; k < 1000; ++k) tick(d);
  const Eigen::Vector3d p = d.position();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LE(std::abs(p[i] - 0.05 * (i == 0)), virtual_def().workspace.half_extent[i] + 1e-12);
  }
  // a start outside the box starts on it
  PointerDeviceDef def = virtual_def();
  def.start_position = {0.0, 0.0, 1.0};
  EXPECT_DOUBLE_EQ(PointerDevice(def).position().z(), 0.02);
}

TEST(PointerDevice, TheForceIsReportedNotPushed) {
  PointerDevice d(virtual_def());
  EXPECT_EQ(d.capabilities().name, "pointer");
  EXPECT_EQ(d.capabilities().dof_in, 3);
  EXPECT_EQ(d.capabilities().dof_out, 0);
  ToolSample s;
  EXPECT_FALSE(d.read(s));  // not open
  d.open();
  ToolCommand c;
  c.f_D = {1.5, -2.0, 0.25};
  EXPECT_TRUE(d.write(c));
  EXPECT_EQ(d.last_force(), c.f_D);
  // the force moves nothing: the tool stays where the pointer holds it
  const Eigen::Vector3d p = d.position();
  for (int k = 0; k < 100; ++k) tick(d);
  EXPECT_EQ(d.position(), p);
  EXPECT_TRUE(d.write_zero());
  EXPECT_EQ(d.last_force(), Eigen::Vector3d::Zero());
  c.f_D.x() = std::numeric_limits<double>::quiet_NaN();
  d.write(c);
  EXPECT_EQ(d.last_force(), Eigen::Vector3d::Zero());
}

TEST(PointerDevice, OnTheWallClockTimeAdvancesByItself) {
  PointerDeviceDef def = virtual_def();
  def.virtual_time = false;
  PointerDevice d(def);
  EXPECT_FALSE(d.advance(1e-3));
  d.open();
  d.set_target({0.06, 0.0, 0.0});
  ToolSample a, b;
  ASSERT_TRUE(d.read(a));
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  ASSERT_TRUE(d.read(b));
  EXPECT_GT(b.t, a.t + 0.02);
  EXPECT_GT(b.p_DT.x(), a.p_DT.x());  // it moved toward the target
  EXPECT_LE(b.p_DT.x() - a.p_DT.x(), 0.5 * (b.t - a.t) + 1e-12);
}

TEST(PointerDevice, ATargetSetFromAnotherThreadIsNeverSeenTorn) {
  PointerDeviceDef def = virtual_def();
  def.workspace = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0)};
  def.max_speed_m_per_s = 1e9;  // the tool jumps to each target it reads
  def.start_position = Eigen::Vector3d::Zero();
  PointerDevice d(def);
  d.open();
  std::atomic<bool> done{false};
  std::thread writer([&] {
    for (int k = 0; !done.load(); k = (k + 1) % 1000)
      d.set_target(Eigen::Vector3d::Constant(k * 1e-3));
  });
  // read until the writer's targets have been seen 200 times, however late the writer
  // thread starts on a loaded machine (the bound only guards against a hang)
  int torn = 0, moved = 0;
  Eigen::Vector3d last = d.position();
  for (long k = 0; moved <= 200 && k < 2'000'000'000L; ++k) {
    const ToolSample s = tick(d);
    if (s.p_DT.x() != s.p_DT.y() || s.p_DT.y() != s.p_DT.z()) ++torn;
    if (s.p_DT != last) ++moved;
    last = s.p_DT;
  }
  done = true;
  writer.join();
  EXPECT_EQ(torn, 0);
  EXPECT_GT(moved, 100);  // the reader did see the writer's targets
}

TEST(PointerDevice, ABadDefNamesItsField) {
  const auto refusal = [](PointerDeviceDef def) {
    try {
      PointerDevice d(def);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  PointerDeviceDef def;
  def.max_speed_m_per_s = 0.0;
  EXPECT_NE(refusal(def).find("PointerDeviceDef.max_speed_m_per_s"), std::string::npos);
  def = {};
  def.workspace.half_extent.y() = -1.0;
  EXPECT_NE(refusal(def).find("PointerDeviceDef.workspace.half_extent"), std::string::npos);
  def = {};
  def.rate_hz = 50.0;
  EXPECT_NE(refusal(def).find("PointerDeviceDef.rate_hz"), std::string::npos);
}

TEST(PointerDevice, ItsNameMakesIt) {
  auto d = make_haptic_device(parse_device_spec("pointer"));
  ASSERT_NE(d, nullptr);
  EXPECT_EQ(d->capabilities().name, "pointer");
}

}  // namespace
}  // namespace hapto::device
