// dual_rate_test.cpp: the haptic loop beside Bullet, through the engine.
//
//      hand -> handle ->  (o)  ball, free (no gravity), K = 800 N/m
//   x=0.045            0.07
//
// Expected properties: the momentum a pushed free body gains equals the impulse the hand
// received, within 1%, whatever the physics step (1, 2.5 ms); a body moving into the
// proxy pushes the hand; a grasped body hangs from the coupling without its energy
// growing over 60 s of virtual time; a recording replays bit for bit, from a virtual
// or a real-time two-thread run; a stop request fades the force out over the ramp; a
// stalled physics thread does not stall the haptic thread.
#include <unistd.h>
#include <cmath>

#include <algorithm>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

#include "hapto/core/clock.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/geometry/mass_properties.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/runtime/replay.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "tests/wait_until.hpp"

namespace hapto::engine {
namespace {

// a scene with one dynamic body; the hand's trajectory and gravity as given
SceneModel scene_of(const std::string& body_yaml, const std::string& physics_yaml,
                    const std::string& hand_yaml) {
  const std::string text = "name: t\nobjects:\n" + body_yaml + "physics: " + physics_yaml +
                           "\nrun:\n  hand:\n    trajectory:\n" + hand_yaml;
  return compile_scene(parse_scene_text(text, "test.yaml"));
}

const char* kBall =
    "  - name: ball\n    primitive: sphere\n    radius_m: 0.01\n"
    "    pose: { position_m: [0.07, 0.0, 0.005] }\n"
    "    haptic: { stiffness_n_per_m: 800 }\n"
    "    body: { dynamic: true, mass_kg: 0.1, shape: sphere }\n";
const char* kPush =
    "      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }\n"
    "      - { t_s: 0.8, position_m: [0.085, 0.0, 0.005] }\n";

// the simulated device with the scene's scripted hand, on virtual or real time
std::unique_ptr<device::SimDevice> device_for(const SceneModel& scene, bool virtual_time = true) {
  return open_scene_sim_device(scene, device::default_device_model(), virtual_time);
}

// the scene on its simulated device for `seconds` of virtual time, recorded to path
void record_virtual_time(const SceneModel& scene, const std::string& path, double seconds) {
  auto dev = device_for(scene);
  Engine engine(scene, *dev, engine_def_for(scene));
  engine.record(path, "test.yaml", "sim");
  engine.run_for(seconds);
}

class Push : public ::testing::TestWithParam<double> {};

TEST_P(Push, MomentumGainedEqualsTheImpulseTheHandReceived) {
  const double step = GetParam();
  const SceneModel scene =
      scene_of(kBall, "{ gravity_m_s2: [0, 0, 0], step_s: " + std::to_string(step) + " }", kPush);
  auto dev = device_for(scene);
  EngineDef def = engine_def_for(scene);
  Engine engine(scene, *dev, def);
  ASSERT_EQ(engine.physics()->bodies().size(), 1u);
  // sum the reaction of the force the hand got, tick by tick
  const double T = 1.0 / def.haptic.rate_hz;
  Eigen::Vector3d impulse = Eigen::Vector3d::Zero();
  int contact_ticks = 0;
  for (int k = 0; k < 1200; ++k) {
    engine.run_for(T);
    const HapticState& s = engine.haptic().state();
    impulse -= s.force_W * T;
    contact_ticks += s.in_contact ? 1 : 0;
  }
  engine.run_for(0.01);  // the last impulses reach the body
  const BodyPose p = engine.physics()->pose(0);
  const Eigen::Vector3d momentum = 0.1 * p.v_WB;
  // the hand really pushed it
  EXPECT_GT(contact_ticks, 20);
  EXPECT_GT(impulse.x(), 1e-3);
  EXPECT_GT(p.X_WB.translation().x(), 0.075);
  EXPECT_LT((momentum - impulse).norm(), 0.01 * impulse.norm())
      << "momentum " << momentum.transpose() << " impulse " << impulse.transpose();
}

INSTANTIATE_TEST_SUITE_P(DualRate, Push, ::testing::Values(1e-3, 2.5e-3));

TEST(DualRate, AMovingBodyPushesTheHandBack) {
  // the ball flies at the resting handle; the hand feels it arrive and push
  const SceneModel scene = scene_of(kBall, "{ gravity_m_s2: [0, 0, 0] }",
                                    "      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }\n");
  auto dev = device_for(scene);
  Engine engine(scene, *dev, engine_def_for(scene));
  engine.run_for(0.6);  // forces ramped in
  engine.physics()->set_velocity(0, Eigen::Vector3d(-0.05, 0, 0), Eigen::Vector3d::Zero());
  double min_fx = 0.0;
  for (int k = 0; k < 600; ++k) {
    engine.run_for(1e-3);
    min_fx = std::min(min_fx, engine.haptic().state().force_W.x());
  }
  // the ball (0.07 - 0.01 - 0.045 = 15 mm away at 5 cm/s) arrives after 0.3 s
  EXPECT_LT(min_fx, -0.2);
  // and it was slowed by the hand: it no longer moves at -5 cm/s towards it
  EXPECT_GT(engine.physics()->pose(0).v_WB.x(), -0.045);
}

// a 30 g box held in the gripper; gravity on
const char* kPeg =
    "  - name: peg\n    primitive: box\n    half_extent_m: [0.005, 0.005, 0.02]\n"
    "    pose: { position_m: [0.045, 0.0, 0.005] }\n"
    "    haptic: { stiffness_n_per_m: 1500 }\n"
    "    body: { dynamic: true, mass_kg: 0.03, shape: box }\n";
const char* kHold = "      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005], gripper_force_n: 1.5 }\n";

TEST(DualRate, GraspedBodyEnergyDoesNotGrowOverAMinute) {
  const SceneModel scene = scene_of(kPeg, "{ step_s: 0.001 }", kHold);
  auto dev = device_for(scene);
  Engine engine(scene, *dev, engine_def_for(scene));
  // the gripper closes on the peg within tens of milliseconds
  engine.run_for(0.1);
  ASSERT_EQ(engine.haptic().state().grasped_body, 0)
      << "gripper " << engine.haptic().state().gripper_angle;
  const PhysicsWorld& ph = *engine.physics();
  auto kinetic = [&] {
    const BodyPose p = ph.pose(0);
    return 0.5 * 0.03 * p.v_WB.squaredNorm();
  };
  // settle, then watch the body's energy second by second
  engine.run_for(2.0);
  const double z_settled = ph.pose(0).X_WB.translation().z();
  const double e_settled = ph.energy(0);
  double max_kinetic_late = 0.0, max_drift = 0.0;
  for (int s = 0; s < 58; ++s) {
    for (int k = 0; k < 10; ++k) {
      engine.run_for(0.1);
      if (s >= 48) max_kinetic_late = std::max(max_kinetic_late, kinetic());
    }
    max_drift = std::max(max_drift, std::abs(ph.energy(0) - e_settled));
  }
  EXPECT_EQ(engine.haptic().state().grasped_body, 0);
  // it hangs: sag from the coupling and the hand's grip only, no oscillation left
  EXPECT_NEAR(ph.pose(0).X_WB.translation().z(), z_settled, 1e-3);
  EXPECT_LT(max_kinetic_late, 1e-7) << "J";
  // energy does not grow: it stays within 0.3 mJ of the settled value (m g 1 mm)
  EXPECT_LT(max_drift, 3e-4);
  // the fingers feel the peg: the gripper stopped short of closing fully
  EXPECT_GT(engine.haptic().state().gripper_angle, 0.15);
}

TEST(DualRate, RecordingReplaysBitForBitFromVirtualTime) {
  const std::string path = std::string(HAPTO_BINARY_DIR) + "/dual_rate_virtual.haptorec";
  const SceneModel scene = scene_of(kBall, "{ gravity_m_s2: [0, 0, 0], step_s: 0.0025 }", kPush);
  record_virtual_time(scene, path, 1.0);
  const Recording rec = read_recording(path);
  ASSERT_EQ(rec.ticks.size(), 1000u);
  EXPECT_EQ(rec.steps.size(), 400u);
  EXPECT_FALSE(rec.truncated);
  const ReplayResult r = replay(scene, rec, engine_def_for(scene));
  EXPECT_EQ(r.ticks, 1000u);
  EXPECT_EQ(r.mismatches, 0u) << "first at tick " << r.first_mismatch;
  // and replay is not trivially equal: the recorded torques vary
  double spread = 0.0;
  for (const TickRecord& t : rec.ticks) spread = std::max(spread, t.sent.tau.norm());
  EXPECT_GT(spread, 0.01);
}

TEST(DualRate, RecordingReplaysBitForBitFromARealTimeRun) {
  const std::string path = std::string(HAPTO_BINARY_DIR) + "/dual_rate_realtime.haptorec";
  const SceneModel scene = scene_of(kBall, "{ gravity_m_s2: [0, 0, 0] }", kPush);
  {
    auto dev = device_for(scene, /*virtual_time=*/false);
    EngineDef def = engine_def_for(scene);
    def.haptic.sched_fifo = false;
    def.haptic.lock_memory = false;
    Engine engine(scene, *dev, def);
    engine.record(path, "test.yaml", "sim");
    engine.start();
    // 0.8 s of the device's clock, and the physics steps in it
    EXPECT_TRUE(hapto_test::wait_until([&] {
      return engine.haptic().device_time_now() > 0.8 && engine.physics_steps_now() > 300;
    }));
    engine.stop();
  }
  const Recording rec = read_recording(path);
  ASSERT_GT(rec.ticks.size(), 300u);
  ASSERT_GT(rec.steps.size(), 100u);
  const ReplayResult r = replay(scene, rec, engine_def_for(scene));
  EXPECT_EQ(r.ticks, rec.ticks.size());
  EXPECT_EQ(r.mismatches, 0u) << "first at tick " << r.first_mismatch << ", max difference "
                              << r.max_torque_difference;
}

// a recording ended mid-run (the live view's takes): in place at once, it holds the ticks
// up to the end and replays them bit for bit; the run goes on unrecorded
TEST(DualRate, ARecordingEndedMidRunIsWholeAndReplaysBitForBit) {
  const std::string path = std::string(HAPTO_BINARY_DIR) + "/dual_rate_ended.haptorec";
  std::remove(path.c_str());
  const SceneModel scene = scene_of(kBall, "{ gravity_m_s2: [0, 0, 0] }", kPush);
  auto dev = device_for(scene);
  Engine engine(scene, *dev, engine_def_for(scene));
  engine.record(path, "test.yaml", "sim");
  EXPECT_TRUE(engine.recording_now());
  engine.run_for(0.6);  // the hand pushes the ball from 0.4 s
  engine.end_recording();
  engine.run_for(0.4);
  EXPECT_FALSE(engine.recording_now());
  EXPECT_TRUE(engine.recording_error().empty()) << engine.recording_error();
  ASSERT_TRUE(is_recording_file(path));  // renamed into place while the engine runs on
  const Recording rec = read_recording(path);
  EXPECT_FALSE(rec.truncated);
  // ticks up to the end (the pass that closed it ran one tick after the call), none after
  EXPECT_GE(rec.ticks.size(), 600u);
  EXPECT_LE(rec.ticks.size(), 601u);
  EXPECT_EQ(engine.haptic().counters().ticks, 1000u);
  const ReplayResult r = replay(scene, rec, engine_def_for(scene));
  EXPECT_EQ(r.ticks, rec.ticks.size());
  EXPECT_EQ(r.mismatches, 0u) << "first at tick " << r.first_mismatch;
}

TEST(DualRate, ARecordingCutShortStillReads) {
  const std::string path = std::string(HAPTO_BINARY_DIR) + "/dual_rate_cut.haptorec";
  const SceneModel scene = scene_of(kBall, "{ gravity_m_s2: [0, 0, 0] }", kPush);
  record_virtual_time(scene, path, 0.2);
  // cut the file inside its last record, as a kill would
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  std::fseek(f, 0, SEEK_END);
  const long size = std::ftell(f);
  std::fclose(f);
  ASSERT_EQ(truncate(path.c_str(), size - 7), 0);
  const Recording rec = read_recording(path);
  EXPECT_TRUE(rec.truncated);
  EXPECT_GT(rec.ticks.size(), 150u);
  // not a recording at all: a clear error naming the file
  const std::string bad = std::string(HAPTO_BINARY_DIR) + "/dual_rate_bad.haptorec";
  std::FILE* g = std::fopen(bad.c_str(), "wb");
  std::fputs("hello", g);
  std::fclose(g);
  try {
    read_recording(bad);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos);
  }
}

TEST(DualRate, StopRequestFadesTheForceOutOverTheRamp) {
  // the hand leans 5 mm into a fixed box's face; a stop request mid-contact
  const SceneModel scene = scene_of(
      "  - name: block\n    primitive: box\n"
      "    half_extent_m: [0.01, 0.02, 0.02]\n"
      "    pose: { position_m: [0.07, 0.0, 0.005] }\n"
      "    haptic: { stiffness_n_per_m: 800 }\n",
      "{ gravity_m_s2: [0, 0, 0] }",
      "      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }\n"
      "      - { t_s: 0.4, position_m: [0.065, 0.0, 0.005] }\n");
  auto dev = device_for(scene);
  EngineDef def = engine_def_for(scene);
  Engine engine(scene, *dev, def);
  engine.run_for(1.5);  // settled against the face
  const double f0 = engine.haptic().state().force_W.norm();
  ASSERT_GT(f0, 0.8);
  engine.request_stop();
  std::vector<double> scale, f;
  for (int k = 0; k < 300; ++k) {
    engine.run_for(1e-3);
    scale.push_back(engine.haptic().state().force_scale);
    f.push_back(engine.haptic().state().force_W.norm());
  }
  // the force's scale falls linearly over the 0.2 s ramp, never jumps, then the force is zero
  EXPECT_NEAR(scale[0], 1.0, 0.01);
  EXPECT_NEAR(scale[99], 0.5, 0.01);
  for (std::size_t k = 1; k < scale.size(); ++k) {
    EXPECT_LE(scale[k], scale[k - 1] + 1e-12);
    EXPECT_LE(scale[k - 1] - scale[k], 0.0051);
  }
  EXPECT_EQ(f[205], 0.0);
  EXPECT_TRUE(engine.stopped());
  // gravity compensation fades out with the rest: nothing is pushed after a stop
  EXPECT_EQ(dev->last_sent().tau.norm(), 0.0);
}

TEST(DualRate, StalledPhysicsThreadDoesNotStallTheHapticThread) {
  // the physics thread stands until the stop; the haptic clock must go on meanwhile. No
  // wall-clock margin: the test waits for the stall to begin, then for 0.1 s of haptic
  // time to pass, however slowly a loaded or sanitized machine gets there
  const SceneModel scene = scene_of(kBall, "{ gravity_m_s2: [0, 0, 0] }", kPush);
  auto dev = device_for(scene, false);
  EngineDef def = engine_def_for(scene);
  def.haptic.sched_fifo = false;
  def.haptic.lock_memory = false;
  Engine engine(scene, *dev, def);
  engine.start();
  engine.inject_physics_stall(3600.0);
  ASSERT_TRUE(hapto_test::wait_until([&] { return engine.physics_stalled_now(); }));
  const std::uint64_t steps0 = engine.physics_steps_now();
  const double t0 = engine.haptic().device_time_now();
  const bool haptic_went_on =
      hapto_test::wait_until([&] { return engine.haptic().device_time_now() - t0 > 0.1; });
  const std::uint64_t steps1 = engine.physics_steps_now();
  const bool still_stalled = engine.physics_stalled_now();
  engine.stop();
  EXPECT_TRUE(haptic_went_on);
  EXPECT_TRUE(still_stalled);
  EXPECT_EQ(steps1, steps0);
  // the device's clock follows the wall clock, so >= 0.1 s of 1 ms steps fell due in the
  // stall; the schedule restarted instead of racing through them
  EXPECT_GE(engine.counters().physics_dropped_steps, 90u);
  EXPECT_FALSE(engine.physics_stalled_now());
}

TEST(MassProperties, MeshIntegralsMatchTheAnalyticSolids) {
  // a box mesh: exact; an icosphere: within its faceting (level 4: < 1%)
  const MassProperties box = mesh_mass_properties(
      make_box(Eigen::Vector3d(0.01, 0.02, 0.03), Eigen::Vector3d(0.1, 0, 0)), 0.0, 1000.0);
  PrimitiveDef pb;
  pb.kind = ShapeKind::box;
  pb.half_extent = Eigen::Vector3d(0.01, 0.02, 0.03);
  const MassProperties box_a = primitive_mass_properties(pb, 0.0, 1000.0);
  // (the mesh's vertices are single precision: 1e-6 relative)
  EXPECT_NEAR(box.mass_kg, box_a.mass_kg, 1e-6 * box_a.mass_kg);
  EXPECT_NEAR((box.X_OB.translation() - Eigen::Vector3d(0.1, 0, 0)).norm(), 0.0, 1e-7);
  Eigen::Vector3d sorted_a = box_a.inertia_B;
  std::sort(sorted_a.data(), sorted_a.data() + 3);
  EXPECT_LT((box.inertia_B - sorted_a).norm(), 1e-5 * sorted_a.norm());
  const MassProperties ball = mesh_mass_properties(make_icosphere(0.05, 4), 2.0, 0.0);
  EXPECT_NEAR(ball.mass_kg, 2.0, 1e-12);
  EXPECT_NEAR(ball.inertia_B.x(), 0.4 * 2.0 * 0.05 * 0.05, 0.01 * 0.4 * 2.0 * 0.05 * 0.05);
  EXPECT_LT(ball.X_OB.translation().norm(), 1e-6);
}

}  // namespace
}  // namespace hapto::engine

namespace hapto::engine {
namespace {

TEST(DualRate, SceneSettingsReachTheEngine) {
  // physics step and gravity, the passivity control, the hand's gripper squeeze
  const SceneModel scene = compile_scene(parse_scene_text(
      "name: s\nwalls:\n  - { point_m: [0, 0, 0], normal: [0, 0, 1], stiffness_n_per_m: 900 }\n"
      "device: { name: sim, passivity_control: { max_damping_n_s_per_m: 50 } }\n"
      "physics: { step_s: 0.002, gravity_m_s2: [0, 0, -1.62] }\n"
      "run:\n  hand:\n    trajectory:\n      - { t_s: 0, position_m: [0.045, 0, 0], "
      "gripper_force_n: 2 }\n",
      "s.yaml"));
  const EngineDef def = engine_def_for(scene);
  EXPECT_TRUE(def.haptic.passivity.enabled);
  EXPECT_EQ(def.haptic.passivity.max_damping_n_s_per_m, 50.0);
  EXPECT_EQ(def.physics.step_s, 0.002);
  EXPECT_EQ(def.physics.gravity.z(), -1.62);
  EXPECT_EQ(scene.def.run.hand[0].gripper_force_n, 2.0);
  // out of range: named with file, line and field
  try {
    parse_scene_text("name: s\nphysics: { step_s: 0.5 }\n", "s.yaml");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("s.yaml:2:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("physics.step_s"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapto::engine
