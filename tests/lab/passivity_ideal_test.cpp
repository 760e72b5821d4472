// passivity_ideal_test.cpp: the wall bench on the ideal device, through the haptic loop.
//
//   hand spring k_p ~~~> [m] --b   |  wall K, force held over T
//
// Expected properties: the ideal device is the theory's 1-DOF sampled plant, so the
// largest stable K the real loop finds on it meets the exact boundary of the sampled
// system (within the bisection's 2 % and the device's 10 kHz integration of the hand
// spring); a wall at 0.8 of the boundary is stable, one at 1.25 grows; the boundary scales
// with the device's damping as 2 b / T does near it (doubling b about doubles it).
#include <gtest/gtest.h>

#include "hapto/lab/passivity_ideal.hpp"

namespace hapto::lab::passivity {
namespace {

TEST(PassivityIdeal, TheLoopOnTheIdealDeviceMeetsTheExactBoundary) {
  const IdealAxisDef def;
  const IdealAxisResult r = find_ideal_k_stable(def);
  ASSERT_GT(r.exact_n_per_m, 0.0);
  EXPECT_NEAR(r.k_stable_max_n_per_m / r.exact_n_per_m, 1.0, 0.04)
      << "measured " << r.k_stable_max_n_per_m << " N/m, exact " << r.exact_n_per_m << " N/m";
  EXPECT_TRUE(run_ideal_axis(def, 0.8 * r.exact_n_per_m).stable);
  const DeviceRun above = run_ideal_axis(def, 1.25 * r.exact_n_per_m);
  EXPECT_FALSE(above.stable);
  EXPECT_GT(above.growth_per_s, 0.0);
}

TEST(PassivityIdeal, MoreDampingOnTheDeviceAllowsAStifferWall) {
  IdealAxisDef def;
  def.axis = 2;
  const double k1 = find_ideal_k_stable(def).k_stable_max_n_per_m;
  def.device.damping_n_s_per_m *= 2.0;
  const double k2 = find_ideal_k_stable(def).k_stable_max_n_per_m;
  EXPECT_GT(k2 / k1, 1.7);
  EXPECT_LT(k2 / k1, 2.3);
}

TEST(PassivityIdeal, ABadDefIsRefused) {
  IdealAxisDef def;
  def.axis = 3;
  EXPECT_THROW(run_ideal_axis(def, 1000.0), std::invalid_argument);
  def = IdealAxisDef{};
  EXPECT_THROW(run_ideal_axis(def, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace hapto::lab::passivity
