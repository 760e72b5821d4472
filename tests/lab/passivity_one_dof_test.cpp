// passivity_one_dof_test.cpp: one configuration of the 1-DOF bench (lab/passivity_one_dof.hpp),
// what `hapto passivity --mass M --damping b` and hapto.passivity.boundary() both report.
//
// Properties: the measured stable K is the exact boundary within 2 % and k_stable_vs_exact
// says by how much; the run at 0.9 K is stable and the one at 1.1 K is not; samples are kept
// only when asked; the PC demo runs only with the controller on, at 3x the Colgate bound,
// bounces without the controller and not with it, its amplitudes read from its samples;
// every estimator name parses to its kind and value, bad ones throw naming the field.
#include <cmath>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "hapto/lab/passivity_one_dof.hpp"

namespace hapto::lab::passivity {
namespace {

AxisPlantDef plant(double m, double b) {
  AxisPlantDef p;
  p.mass_kg = m;
  p.damping_n_s_per_m = b;
  return p;
}

TEST(PassivityOneDof, BoundaryBesideTheExactOneAndTheRunsEitherSide) {
  const AxisPlantDef p = plant(0.1, 1.0);
  RenderDef r;
  r.period_s = 1e-3;
  ContactRunDef run;
  const OneDofResult res = run_one_dof(p, r, run);
  ASSERT_GT(res.exact_k_crit_n_per_m, 0.0);
  EXPECT_NEAR(res.stable.k_n_per_m / res.exact_k_crit_n_per_m, 1.0, 0.02);
  EXPECT_DOUBLE_EQ(res.k_stable_vs_exact, res.stable.k_n_per_m / res.exact_k_crit_n_per_m - 1.0);
  EXPECT_GT(res.passive.k_n_per_m, 0.0);
  EXPECT_GT(res.bounds.colgate_n_per_m, 0.0);
  EXPECT_TRUE(res.below.stable);
  EXPECT_FALSE(res.above.stable);
  EXPECT_TRUE(res.below.t.empty());  // not recorded unless asked
  EXPECT_FALSE(res.pc_demo);
  EXPECT_TRUE(res.pc_on.t.empty());

  run.record = true;
  const OneDofResult rec = run_one_dof(p, r, run);
  EXPECT_FALSE(rec.below.t.empty());
  EXPECT_EQ(rec.stable.k_n_per_m, res.stable.k_n_per_m);  // recording changes no figure
}

TEST(PassivityOneDof, ThePcDemoHoldsAWallThatBouncesWithoutIt) {
  const AxisPlantDef p = plant(0.1, 1.0);
  RenderDef r;
  r.period_s = 1e-3;
  r.pc.enabled = true;
  r.pc.max_damping_n_s_per_m = 0.5 * p.mass_kg / r.period_s;
  ContactRunDef run;
  run.duration_s = 5.0;
  const OneDofResult res = run_one_dof(p, r, run);
  ASSERT_TRUE(res.pc_demo);
  EXPECT_NEAR(res.pc_k_n_per_m, 3.0 * res.bounds.colgate_n_per_m, 1e-9 * res.pc_k_n_per_m);
  ASSERT_FALSE(res.pc_off.t.empty());
  ASSERT_FALSE(res.pc_on.t.empty());
  EXPECT_LT(amplitude_last_tenth_m(res.pc_on), amplitude_last_tenth_m(res.pc_off));
  // the amplitudes are read from the samples in their windows
  double first = 0.0, last = 0.0;
  for (std::size_t i = 0; i < res.pc_off.t.size(); ++i) {
    const double a = std::abs(res.pc_off.x[i] - res.pc_off.equilibrium_m);
    if (res.pc_off.t[i] < 1.0) first = std::max(first, a);
    if (res.pc_off.t[i] >= 0.9 * res.pc_off.duration_s) last = std::max(last, a);
  }
  EXPECT_EQ(amplitude_first_second_m(res.pc_off), first);
  EXPECT_EQ(amplitude_last_tenth_m(res.pc_off), last);
  EXPECT_GT(first, 0.0);
}

TEST(PassivityOneDof, EstimatorNames) {
  EXPECT_EQ(parse_estimator("backward", "f").kind, EstimatorKind::backward_difference);
  const EstimatorDef lp = parse_estimator("lowpass:50", "f");
  EXPECT_EQ(lp.kind, EstimatorKind::low_pass);
  EXPECT_EQ(lp.cutoff_hz, 50.0);
  const EstimatorDef w = parse_estimator("window:4", "f");
  EXPECT_EQ(w.kind, EstimatorKind::window_difference);
  EXPECT_EQ(w.window, 4);
  const auto message = [](const std::string& name) {
    try {
      parse_estimator(name, "--estimator");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("foo"), "--estimator: expected backward, lowpass:HZ or window:N, got 'foo'");
  EXPECT_EQ(message("lowpass:x"),
            "--estimator lowpass:HZ: expected a number in [0.001, 1e+06], got 'x'");
  EXPECT_EQ(message("lowpass: 50").find("--estimator lowpass:HZ:"), 0u);
  EXPECT_EQ(message("lowpass:2e6").find("--estimator lowpass:HZ:"), 0u);
  EXPECT_EQ(message("window:0"),
            "--estimator window:N: expected a whole number in [1, 100000], got '0'");
  EXPECT_EQ(message("window:4294967298").find("--estimator window:N:"), 0u);
  EXPECT_EQ(message("window:3.5").find("--estimator window:N:"), 0u);
}

}  // namespace
}  // namespace hapto::lab::passivity
