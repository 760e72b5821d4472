// device_faults_test.cpp: what `hapto run` and `hapto device fk` say about a faulty device.
//
// Expected properties:
// - a run on a device that never answers (a pty with no firmware behind it) is no good
//   run: exit 1, the fault share on stderr and in the summary, a rate of 0 Hz (no device
//   time was served), not thousands;
// - every fault counter of the loop is in the summary JSON and in the text summary;
// - FK of joint angles beyond the model's limits is out_of_limits, not a pose;
// - a hand that starts inside an object is not trapped in it, and the run says so.
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

using hapto_test::json_number;
using hapto_test::run;

std::string scratch(const std::string& name) {
  return hapto_test::fresh_scratch_dir("device_faults_" + name).string();
}

TEST(RunHealth, ADeviceThatNeverAnswersIsNoGoodRun) {
  // opening /dev/ptmx makes a new pty whose other end nobody holds
  const std::string out = scratch("ptmx");
  const hapto_test::Result r =
      run("run " HAPTO_SOURCE_DIR
          "/scenes/wall.yaml --device serial:/dev/ptmx --duration 0.5 --no-frames --out " +
          out + "/run --json");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("warning: the device faulted on"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"device_failed\": true"), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "haptic_rate_hz"), 0.0) << r.out;
  EXPECT_GT(json_number(r.out, "device_faults"), 0.5 * json_number(r.out, "ticks")) << r.out;
}

TEST(RunHealth, EveryFaultCounterIsInTheSummary) {
  const std::string out = scratch("counters");
  const hapto_test::Result j = run("run --duration 0.3 --no-frames --json --out " + out + "/j");
  ASSERT_EQ(j.status, 0) << j.out;
  for (const char* key :
       {"missed_deadlines", "device_faults", "kinematic_faults", "joint_limit_faults", "non_finite",
        "runaway", "budget_overruns", "watchdog_events"}) {
    EXPECT_EQ(json_number(j.out, key), 0.0) << key << "\n" << j.out;
  }
  EXPECT_NE(j.out.find("\"device_failed\": false"), std::string::npos) << j.out;
  EXPECT_NEAR(json_number(j.out, "haptic_rate_hz"), 1000.0, 1.0) << j.out;
  const hapto_test::Result t = run("run --duration 0.3 --no-frames --out " + out + "/t");
  ASSERT_EQ(t.status, 0) << t.out;
  for (const char* words :
       {"0 device", "0 kinematic", "0 joint limit", "0 non-finite", "0 runaway"})
    EXPECT_NE(t.out.find(words), std::string::npos) << words << "\n" << t.out;
}

TEST(Cli, FkRefusesAnglesBeyondTheJointLimits) {
  const hapto_test::Result r = run("device fk --alpha 100,100,100 --json");
  EXPECT_EQ(r.status, 1) << r.out;
  EXPECT_NE(r.out.find("\"status\": \"out_of_limits\""), std::string::npos) << r.out;
  const hapto_test::Result w = run("device fk --alpha 0.1,0.1,0.1 --wrist 0,0,9 --json");
  EXPECT_EQ(w.status, 1) << w.out;
  EXPECT_NE(w.out.find("\"status\": \"out_of_limits\""), std::string::npos) << w.out;
  const hapto_test::Result ok = run("device fk --alpha 0.1,0.1,0.1 --json");
  EXPECT_EQ(ok.status, 0) << ok.out;
}

TEST(RunHealth, AHandStartingInsideAnObjectIsNotTrappedAndTheRunSaysSo) {
  // the device's start point maps to the centre of a 3 cm ball; the hand lifts out
  const std::string dir = scratch("inside");
  const std::string scene = dir + "/inside.yaml";
  std::ofstream(scene) << R"(name: inside
objects:
  - name: ball
    primitive: sphere
    radius_m: 0.03
    pose: { position_m: [0.0, 0.0, 0.0] }
    haptic: { stiffness_n_per_m: 500 }
device:
  name: sim
  workspace: { scale: 1.0, offset_m: [-0.045, 0.0, -0.005] }
run:
  duration_s: 2.5
  hand:
    trajectory:
      - { t_s: 0.0, position_m: [0.045, 0.0, 0.005] }
      - { t_s: 0.3, position_m: [0.045, 0.0, 0.005] }
      - { t_s: 1.5, position_m: [0.045, 0.0, 0.050] }
      - { t_s: 2.5, position_m: [0.045, 0.0, 0.050] }
)";
  const hapto_test::Result r = run("run " + scene + " --no-frames --json --out " + dir + "/run");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning: the hand started inside 'ball'"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("\"warnings\": [\"the hand started inside 'ball'"), std::string::npos)
      << r.out;
  EXPECT_LT(json_number(r.out, "max_force_n"), 0.05) << r.out;
}

}  // namespace
