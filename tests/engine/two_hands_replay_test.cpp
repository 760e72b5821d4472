// two_hands_replay_test.cpp: a recording of two hands at once, replayed in lockstep.
//
// Setup: scenes/bimanual.yaml (two simulated deltas facing each other squeeze a 60 g box
// and carry it), recorded into one file per hand (rec.haptorec, rec.hand1.haptorec), in
// virtual time and from a real-time run (three threads: two haptic loops and physics).
// Expected properties:
//   - each hand's file holds its own ticks and every physics step with the tick of that
//     hand's impulse sums the step applied;
//   - replay drives both hands and the steps in the recorded interleaving and gives every
//     command of both hands bit for bit (max difference 0), in virtual and in real time;
//   - the replay is not trivially equal: the torques vary, and a change of one joint sample
//     of the second hand, during the squeeze, changes the first hand's commands after it
//     (the hands meet through the box, and the replay carries that);
//   - a sibling file missing, of another run, of another hand, or the second hand's file
//     given as the first is refused naming that file and the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "hapto/core/errors.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/runtime/replay.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "tests/wait_until.hpp"

namespace hapto::engine {
namespace {

namespace fs = std::filesystem;

const std::string kBimanual = std::string(HAPTO_SOURCE_DIR) + "/scenes/bimanual.yaml";

std::string out_path(const std::string& name) {
  const fs::path dir = fs::path(HAPTO_BINARY_DIR) / "test-out" / "two_hands_replay";
  fs::create_directories(dir);
  return (dir / name).string();
}

// the scene on its two simulated deltas for `seconds` of device time, recorded to path
// (virtual time, or both haptic threads and the physics thread on the wall clock)
void record_bimanual(const SceneModel& scene, const std::string& path, double seconds,
                     bool realtime) {
  const device::DeviceModel model = *simulated_device_model(scene.def.device);
  const auto left = open_scene_sim_device(scene, model, !realtime, 0);
  const auto right = open_scene_sim_device(scene, model, !realtime, 1);
  EngineDef def = engine_def_for(scene);
  def.frame_rate_hz = 0.0;
  for (HapticLoopDef* loop : {&def.haptic, &def.more_hands.at(0)}) {
    loop->sched_fifo = false;
    loop->lock_memory = false;
  }
  device::KinematicDevice left_tool(*left, kinematic_def_of(def.haptic));
  device::KinematicDevice right_tool(*right, kinematic_def_of(def.more_hands.at(0)));
  Engine engine(scene, {&left_tool, &right_tool}, def);
  engine.record(path, "bimanual.yaml", std::vector<std::string>{"sim", "sim"});
  if (!realtime) {
    engine.run_for(seconds);
    return;
  }
  engine.start();
  // ready: both hands' clocks past `seconds`, as many ticks counted and 2/3 as many
  // physics steps (a loaded machine misses ticks and drops steps: the clock alone leaves
  // fewer)
  const auto ticks = static_cast<std::uint64_t>(seconds * def.haptic.rate_hz);
  EXPECT_TRUE(hapto_test::wait_until([&] {
    for (std::size_t i = 0; i < 2; ++i)
      if (engine.haptic(i).device_time_now() <= seconds || engine.haptic(i).ticks_now() <= ticks)
        return false;
    return engine.physics_steps_now() > 2 * ticks / 3;
  }));
  engine.stop();
}

double torque_spread(const Recording& rec) {
  double most = 0.0;
  for (const TickRecord& t : rec.ticks) most = std::max(most, t.sent.tau.norm());
  return most;
}

TEST(TwoHandsReplay, BothHandsReplayBitForBitFromVirtualTime) {
  const SceneModel scene = load_scene(kBimanual);
  const std::string path = out_path("virtual.haptorec");
  record_bimanual(scene, path, 2.5, false);  // the squeeze holds from 1.2 s
  EXPECT_EQ(recording_hand_path(path, 1), out_path("virtual.hand1.haptorec"));
  const std::vector<Recording> hands = read_recordings(path);
  ASSERT_EQ(hands.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(hands[i].header.hand, i);
    EXPECT_EQ(hands[i].header.hands, 2u);
    EXPECT_EQ(hands[i].ticks.size(), 2500u);
    EXPECT_EQ(hands[i].steps.size(), 2500u);  // every step, in each hand's file
    EXPECT_GT(torque_spread(hands[i]), 0.01);
  }
  EXPECT_EQ(hands[0].header.run_id, hands[1].header.run_id);
  const ReplayResult r = replay(scene, hands, engine_def_for(scene));
  EXPECT_EQ(r.ticks, 5000u);
  EXPECT_EQ(r.steps, 2500u);
  ASSERT_EQ(r.hands.size(), 2u);
  for (const ReplayHandResult& h : r.hands) {
    EXPECT_EQ(h.ticks, 2500u);
    EXPECT_EQ(h.mismatches, 0u) << "first at tick " << h.first_mismatch;
    EXPECT_EQ(h.max_torque_difference, 0.0);
  }
  RecordProperty("max_torque_difference_nm", std::to_string(r.max_torque_difference));

  // one joint sample of the second hand changed mid-squeeze: its commands differ from
  // there, and the first hand's a little later (through the box)
  std::vector<Recording> changed = hands;
  changed[1].ticks.at(1500).sample.alpha[0] += 1e-4;
  const ReplayResult c = replay(scene, changed, engine_def_for(scene));
  ASSERT_EQ(c.hands.size(), 2u);
  EXPECT_GT(c.hands[1].mismatches, 0u);
  EXPECT_EQ(c.hands[1].first_mismatch, changed[1].ticks[1500].tick);
  EXPECT_GT(c.hands[0].mismatches, 0u) << "the first hand did not feel the second's change";
  EXPECT_GT(c.hands[0].first_mismatch, changed[1].ticks[1500].tick);
  RecordProperty("first_hand_first_mismatch_tick", std::to_string(c.hands[0].first_mismatch));

  // the second hand's stream cut at 1800 ticks (as a kill cuts a file): the steps after
  // its last tick cannot be replayed, so the first hand's ticks that needed them are not
  // compared (rather than compared against stale poses); all that is compared matches
  std::vector<Recording> cut = hands;
  cut[1].ticks.resize(1800);
  cut[1].truncated = true;
  const ReplayResult k = replay(scene, cut, engine_def_for(scene));
  ASSERT_EQ(k.hands.size(), 2u);
  EXPECT_EQ(k.mismatches, 0u) << "first at tick " << k.first_mismatch;
  EXPECT_EQ(k.hands[1].ticks, 1800u);
  EXPECT_EQ(k.hands[1].uncompared, 0u);
  EXPECT_GE(k.hands[0].ticks, 1800u);
  EXPECT_LE(k.hands[0].ticks, 1802u);
  EXPECT_EQ(k.hands[0].ticks + k.hands[0].uncompared, 2500u);
}

TEST(TwoHandsReplay, BothHandsReplayBitForBitFromARealTimeRun) {
  const SceneModel scene = load_scene(kBimanual);
  const std::string path = out_path("realtime.haptorec");
  record_bimanual(scene, path, 1.6, true);  // into the squeeze
  const std::vector<Recording> hands = read_recordings(path);
  ASSERT_EQ(hands.size(), 2u);
  ASSERT_GT(hands[0].ticks.size(), 1500u);
  ASSERT_GT(hands[1].ticks.size(), 1500u);
  ASSERT_GT(hands[0].steps.size(), 1000u);
  const ReplayResult r = replay(scene, hands, engine_def_for(scene));
  ASSERT_EQ(r.hands.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(r.hands[i].ticks, hands[i].ticks.size()) << "hand " << i;
    EXPECT_EQ(r.hands[i].mismatches, 0u)
        << "hand " << i << ": first at tick " << r.hands[i].first_mismatch << ", max difference "
        << r.hands[i].max_torque_difference;
  }
  RecordProperty("ticks", std::to_string(r.ticks));
  RecordProperty("physics_steps", std::to_string(r.steps));
}

// read_recordings(path) refuses, naming `file` and `field`
void expect_refused(const std::string& path, const std::string& file, const std::string& field) {
  try {
    (void)read_recordings(path);
    ADD_FAILURE() << "accepted " << path;
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), file) << e.what();
    EXPECT_EQ(e.field(), field) << e.what();
  }
}

TEST(TwoHandsReplay, ABadSiblingFileIsRefusedNamingItAndTheField) {
  const SceneModel scene = load_scene(kBimanual);
  const std::string a = out_path("a.haptorec"), b = out_path("b.haptorec");
  record_bimanual(scene, a, 0.2, false);
  record_bimanual(scene, b, 0.2, false);
  const std::string a1 = recording_hand_path(a, 1), b1 = recording_hand_path(b, 1);
  ASSERT_EQ(read_recordings(a).size(), 2u);
  // the second hand's file given as the first: the message names the first's
  expect_refused(a1, a1, "hand");
  try {
    (void)read_recordings(a1);
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(a), std::string::npos) << e.what();
  }
  // another run's second hand beside the first
  fs::copy_file(b1, a1, fs::copy_options::overwrite_existing);
  expect_refused(a, a1, "run_id");
  // the first hand's stream where the second's belongs
  fs::copy_file(a, a1, fs::copy_options::overwrite_existing);
  expect_refused(a, a1, "hand");
  // no second file at all
  fs::remove(a1);
  expect_refused(a, a1, "recording");
  // a one-hand engine cannot record several hands' names, nor a two-hand one a single name
  const auto dev = open_scene_sim_device(scene, *simulated_device_model(scene.def.device));
  Engine one(scene, *dev, engine_def_for(scene));
  EXPECT_THROW(one.record(a, "x", std::vector<std::string>{"sim", "sim"}), std::invalid_argument);
}

}  // namespace
}  // namespace hapto::engine
