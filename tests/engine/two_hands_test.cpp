// two_hands_test.cpp: two devices at once (a scene's devices:), in the whole engine.
//
// Setup: a 2 cm dynamic box (0.1 kg) floating at the origin without gravity; two
// simulated deltas, the second's workspace the first's turned 180 degrees about z, each
// held by its own scripted hand running the same script in its device's frame: from 5 mm
// beside the box's faces, pressing 3 mm into them from opposite sides, held, then let go.
// Virtual time, Bullet stepping the box.
// Expected properties:
//   - each device has its own loop and proxy: both are in contact with the box while
//     they press, and each hand feels the box push it back out (away from the centre);
//   - no impulse is lost: the box's momentum at the end equals the sum of what both hands
//     gave it (minus the force on each hand, over each tick) within 1e-9 N s, although
//     each hand alone gave it about 1 N s (had one hand's sums not reached Bullet, the
//     difference would be that hand's whole impulse);
//   - their pushes balance: the box's momentum stays within 1e-9 N s of zero and the box
//     within 0.2 mm of where it was; pressed unevenly (one 1 mm deeper) its momentum is
//     the net impulse, within 1e-9 N s;
//   - a scene listing devices: parses each device's keys and hand, and refuses device and
//     devices together, or run.hand beside devices, naming file, line and field.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {
namespace {

// the hands' script in each device's frame: x_D 0.040 is 5 mm short of the face, 0.048
// 3 mm into it
constexpr const char* kSqueeze = R"(name: squeeze
objects:
  - name: box
    primitive: box
    half_extent_m: [0.01, 0.01, 0.01]
    haptic: { stiffness_n_per_m: 800 }
    body: { dynamic: true, mass_kg: 0.1, shape: box }
devices:
  - name: sim
    workspace: { offset_m: [-0.055, 0.0, -0.005] }
    hand: &squeeze
      stiffness_n_per_m: 400
      damping_n_s_per_m: 40
      trajectory:
        - { t_s: 0.0, position_m: [0.040, 0.0, 0.005] }
        - { t_s: 0.5, position_m: [0.040, 0.0, 0.005] }
        - { t_s: 1.0, position_m: [0.048, 0.0, 0.005] }
        - { t_s: 2.0, position_m: [0.048, 0.0, 0.005] }
        - { t_s: 2.5, position_m: [0.040, 0.0, 0.005] }
  - name: sim
    workspace: { offset_m: [0.055, 0.0, -0.005], rotation_deg: [0, 0, 180] }
    hand: *squeeze
physics: { gravity_m_s2: [0, 0, 0] }
run: { duration_s: 3.0 }
)";

struct Squeeze {
  Eigen::Vector3d impulse_a = Eigen::Vector3d::Zero(), impulse_b = Eigen::Vector3d::Zero();
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();  // the box's, at the end
  double travel_m = 0.0;                               // the farthest the box went
  int both_pressing = 0;                               // ticks both hands pushed back out
  std::uint64_t faults = 0;
};

// the squeeze, the second hand pressing `deeper_m` more than the first
Squeeze squeeze(double deeper_m) {
  SceneDef def = parse_scene_text(kSqueeze, "squeeze.yaml");
  for (HandWaypoint& w : def.more_hands.at(0).run.hand)
    if (w.t_s >= 1.0 && w.t_s <= 2.0) w.position_m.x() += deeper_m;
  const SceneModel scene = compile_scene(def);
  const auto left = open_scene_sim_device(scene, device::default_device_model(), true, 0);
  const auto right = open_scene_sim_device(scene, device::default_device_model(), true, 1);
  EngineDef ed = engine_def_for(scene);
  ed.frame_rate_hz = 0.0;
  // the deltas are joint-level devices: each through its kinematics, as the engine does
  device::KinematicDevice left_tool(*left, kinematic_def_of(ed.haptic));
  device::KinematicDevice right_tool(*right, kinematic_def_of(ed.more_hands.at(0)));
  Engine eng(scene, {&left_tool, &right_tool}, ed);
  EXPECT_EQ(eng.hand_count(), 2u);
  const PhysicsWorld& physics = *eng.physics();
  const Eigen::Vector3d start = physics.pose(0).X_WB.translation();
  Squeeze out;
  for (int k = 0; k < 3000; ++k) {
    eng.run_for(1e-3);
    const HapticState& a = eng.haptic(0).state();
    const HapticState& b = eng.haptic(1).state();
    // what each hand gives the box: minus the force the box puts on it, over the tick
    out.impulse_a -= 1e-3 * a.force_W;
    out.impulse_b -= 1e-3 * b.force_W;
    out.travel_m = std::max(out.travel_m, (physics.pose(0).X_WB.translation() - start).norm());
    // pressed and held: both in contact, each pushed back out, away from the box's centre
    if (k >= 1200 && k < 2000 && a.in_contact && b.in_contact && a.force_W.x() < -0.2 &&
        b.force_W.x() > 0.2)
      ++out.both_pressing;
  }
  out.momentum = physics.bodies()[0].mass_kg * physics.pose(0).v_WB;
  out.faults = eng.haptic(0).counters().device_faults + eng.haptic(1).counters().device_faults;
  return out;
}

TEST(TwoHands, TwoDevicesSqueezeABoxFromOppositeSidesAndItStaysPut) {
  const Squeeze s = squeeze(0.0);
  EXPECT_EQ(s.both_pressing, 800);
  EXPECT_GT(s.impulse_a.norm(), 0.3);
  EXPECT_GT(s.impulse_b.norm(), 0.3);
  char error[32];
  std::snprintf(error, sizeof error, "%.3g", (s.momentum - (s.impulse_a + s.impulse_b)).norm());
  RecordProperty("impulse_each_n_s", std::to_string(s.impulse_a.norm()));
  RecordProperty("momentum_error_n_s", error);
  EXPECT_LT((s.momentum - (s.impulse_a + s.impulse_b)).norm(), 1e-9);
  EXPECT_LT(s.momentum.norm(), 1e-9);
  EXPECT_LT(s.travel_m, 2e-4);
  EXPECT_EQ(s.faults, 0u);
}

TEST(TwoHands, AnUnevenSqueezeMovesTheBoxByExactlyTheSumOfBothHandsImpulses) {
  const Squeeze s = squeeze(0.001);  // the second presses 1 mm deeper
  const Eigen::Vector3d net = s.impulse_a + s.impulse_b;
  char error[32];
  std::snprintf(error, sizeof error, "%.3g", (s.momentum - net).norm());
  RecordProperty("net_impulse_n_s", std::to_string(net.norm()));
  RecordProperty("momentum_error_n_s", error);
  EXPECT_GT(net.norm(), 1e-5);  // not a balance: the box is pushed (four orders above 1e-9)
  EXPECT_LT((s.momentum - net).norm(), 1e-9);
}

void expect_refused(const std::string& text, const std::string& field, int line) {
  try {
    (void)parse_scene_text(text, "d.yaml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("d.yaml:" + std::to_string(line) + ":"), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(TwoHands, DevicesAreParsedEachWithItsHandAndBadOnesRefused) {
  const SceneDef s = parse_scene_text(kSqueeze, "squeeze.yaml");
  EXPECT_EQ(s.device, "sim");
  ASSERT_EQ(s.run.hand.size(), 5u);
  EXPECT_DOUBLE_EQ(s.run.hand_stiffness_n_per_m, 400.0);
  EXPECT_DOUBLE_EQ(s.workspace.offset.x(), -0.055);
  ASSERT_EQ(s.more_hands.size(), 1u);
  EXPECT_EQ(s.more_hands[0].run.hand.size(), 5u);
  EXPECT_DOUBLE_EQ(s.more_hands[0].workspace.offset.x(), 0.055);
  EXPECT_NEAR(s.more_hands[0].workspace.rotation(0, 0), -1.0, 1e-12);
  expect_refused("name: t\ndevice: { name: sim }\ndevices:\n  - { name: sim }\n", "devices", 4);
  expect_refused("name: t\ndevices:\n  - { name: sim }\nrun:\n  hand: { trajectory: [] }\n",
                 "run.hand", 5);
  expect_refused("name: t\ndevices:\n  - { name: sim, hands: 2 }\n", "devices[0]", 3);
  expect_refused("name: t\ndevices: []\n", "devices", 2);
  // the second hand's start out of its device's reach: refused where it was written
  try {
    (void)compile_scene(parse_scene_text(
        "name: t\ndevices:\n  - { name: sim }\n  - name: sim\n    hand:\n      trajectory:\n"
        "        - { t_s: 0, position_m: [0.5, 0, 0] }\n",
        "d.yaml"));
    ADD_FAILURE() << "accepted";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("d.yaml:7:33:"), std::string::npos) << what;
    EXPECT_NE(what.find("devices[1].hand.trajectory[0].position_m"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot reach the hand's start"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace hapto::engine
