// ideal_device_loop_test.cpp: the engine on a Cartesian device with no kinematics.
//
//        hand spring k_h pulls the mass toward a point 1 cm below the plane
//              |
//   ===========o==========  plane, K = 1000 N/m
//              x            rest: K d = k_h (0.01 - d)
//
// Expected properties: the loop needs no joints: on the ideal device the mass comes to
// rest where the wall's force balances the hand's, d = k_h 0.01 / (K + k_h), and the force
// sent is K d; a fault (a closed device) sends zero force; a run on it records Cartesian
// ticks that replay bit for bit through the same engine, while the force varies.
#include <gtest/gtest.h>

#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/runtime/replay.hpp"
#include "hapto/engine/scene/scene_device.hpp"

namespace hapto::engine {
namespace {

HapticWorld plane_at_zero(double K) {
  HapticWorldDef def;
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.material.stiffness_n_per_m = K;
  def.primitives.push_back(plane);
  return HapticWorld(std::move(def));
}

TEST(IdealDeviceLoop, TheMassRestsWhereTheWallBalancesTheHand) {
  device::IdealDeviceDef dd;
  dd.mass_kg = 0.1;
  dd.damping_n_s_per_m = 5.0;
  dd.start_position = {0.0, 0.0, 0.005};
  device::IdealDevice dev(dd);
  dev.open();
  device::HandDef hand;
  hand.active = true;
  hand.stiffness_n_per_m = 300.0;
  hand.damping_n_s_per_m = 2.0;
  hand.target = [](double, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = Eigen::Vector3d(0.0, 0.0, -0.01);
    v.setZero();
  };
  dev.set_hand(hand);
  const double K = 1000.0;
  const HapticWorld world = plane_at_zero(K);
  HapticLoopDef def;
  def.compute_budget_s = 1e9;
  HapticLoop loop(dev, world, def);
  for (int k = 0; k < 4000; ++k) {
    loop.tick();
    dev.advance(1e-3);
  }
  const double d = 300.0 * 0.01 / (K + 300.0);
  EXPECT_NEAR(dev.position().z(), -d, 1e-6);
  EXPECT_NEAR(loop.state().force_W.z(), K * d, 1e-3);
  EXPECT_NEAR(dev.applied_force().z(), K * d, 1e-3);
  EXPECT_TRUE(loop.state().in_contact);
  EXPECT_NEAR(loop.state().proxy_W.z(), 0.0, 1e-6);
  EXPECT_TRUE(loop.state().tau.isZero(0.0));  // no joints
  EXPECT_EQ(loop.device().joints(), nullptr);
  // a closed device: zero force, counted
  dev.close();
  loop.tick();
  EXPECT_TRUE(dev.applied_force().isZero(0.0));
  EXPECT_EQ(loop.counters().device_faults, 1u);
}

TEST(IdealDeviceLoop, ARunRecordsCartesianTicksThatReplayBitForBit) {
  const std::string path = std::string(HAPTO_BINARY_DIR) + "/ideal_device.haptorec";
  const std::string text =
      "name: t\nobjects:\n"
      "  - name: ball\n    primitive: sphere\n    radius_m: 0.01\n"
      "    pose: { position_m: [0.07, 0.0, 0.005] }\n"
      "    haptic: { stiffness_n_per_m: 800 }\n"
      "    body: { dynamic: true, mass_kg: 0.1, shape: sphere }\n"
      "physics: { gravity_m_s2: [0, 0, 0], step_s: 0.0025 }\n"
      "run:\n  hand:\n    trajectory:\n"
      "      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }\n"
      "      - { t_s: 0.8, position_m: [0.085, 0.0, 0.005] }\n";
  const SceneModel scene = compile_scene(parse_scene_text(text, "test.yaml"));
  {
    auto dev = open_scene_ideal_device(scene);
    Engine engine(scene, *dev, engine_def_for(scene));
    engine.record(path, "test.yaml", "ideal");
    engine.run_for(1.0);
  }
  const Recording rec = read_recording(path);
  ASSERT_EQ(rec.ticks.size(), 1000u);
  EXPECT_TRUE(rec.ticks.front().cartesian);
  EXPECT_GT(rec.steps.size(), 300u);
  const ReplayResult r = replay(scene, rec, engine_def_for(scene));
  EXPECT_EQ(r.ticks, 1000u);
  EXPECT_EQ(r.mismatches, 0u) << "first at tick " << r.first_mismatch << ", max difference "
                              << r.max_force_difference;
  // not trivially equal: the hand pushed the ball
  double most = 0.0;
  for (const TickRecord& t : rec.ticks) most = std::max(most, t.tool_sent.f_D.norm());
  EXPECT_GT(most, 0.1);
}

}  // namespace
}  // namespace hapto::engine
