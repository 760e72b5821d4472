// ideal_device_test.cpp: the second mechanism through the real hapto program.
//
// Expected properties: `hapto run --device ideal` runs the default scene on the ideal
// Cartesian device (no kinematics) with force on the hand and no fault; its recording
// replays bit for bit; `hapto passivity --device ideal` finds, through the haptic loop, the
// exact boundary of the sampled plant the device is (within the bisection's 2 %), and it
// moves with --damping as 2 b / T does; a device name with an argument it does not take is
// refused naming the flag.
#include <gtest/gtest.h>

#include "tests/cli/run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

using hapto_test::json_number;
using hapto_test::run;

TEST(IdealDeviceCli, RunsTheDefaultSceneWithForceOnTheHand) {
  const hapto_test::ScratchDir dir("cli_ideal_run");
  const std::string rec = (dir.path / "ideal.haptorec").string();
  const hapto_test::Result r = run("run --device ideal --duration 1 --json --no-frames --out " +
                                   (dir.path / "out").string() + " --record " + rec);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("\"device\": \"ideal\""), std::string::npos) << r.out;
  EXPECT_EQ(json_number(r.out, "ticks"), 1000.0);
  EXPECT_GT(json_number(r.out, "max_force_n"), 0.5) << r.out;
  EXPECT_EQ(json_number(r.out, "device_faults"), 0.0);
  EXPECT_EQ(json_number(r.out, "joint_limit_faults"), 0.0);
  const hapto_test::Result rp = run("replay " + rec + " --json");
  EXPECT_EQ(rp.status, 0) << rp.out;
  EXPECT_EQ(json_number(rp.out, "mismatches"), 0.0) << rp.out;
  EXPECT_EQ(json_number(rp.out, "ticks"), 1000.0) << rp.out;
}

TEST(IdealDeviceCli, PassivityFindsTheExactBoundaryThroughTheLoop) {
  const hapto_test::Result r = run("passivity --device ideal --json");
  ASSERT_EQ(r.status, 0) << r.out;
  const double measured = json_number(r.out, "k_stable_max_n_per_m");
  const double exact = json_number(r.out, "exact_linear_k_crit_n_per_m");
  ASSERT_GT(exact, 0.0) << r.out;
  EXPECT_NEAR(measured / exact, 1.0, 0.03) << r.out;
  const hapto_test::Result stiffer = run("passivity --device ideal --damping 2 --json");
  ASSERT_EQ(stiffer.status, 0) << stiffer.out;
  EXPECT_NEAR(json_number(stiffer.out, "k_stable_max_n_per_m") / measured, 2.0, 0.2);
}

TEST(IdealDeviceCli, ADeviceNameWithAnArgumentItDoesNotTakeIsRefused) {
  const hapto_test::Result r = run("run --device ideal:fast --duration 0.1 --no-frames");
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find("--device"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("ideal takes no argument"), std::string::npos) << r.out;
}

}  // namespace
