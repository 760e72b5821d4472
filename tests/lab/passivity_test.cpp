// passivity_test.cpp: the passivity bench (engine/passivity_*.hpp).
//
//   [ m ]--b, f_c--> x --encoder--> velocity estimate --> contact_force (one WallDef)
//     ^                                                        |
//     +---------- ZOH, d samples late, optional PO/PC <--------+
//
// Properties: the measured largest stable K equals the exact discrete-time boundary within
// 2 %; the energy of a slow imposed motion changes sign at the Colgate bound, and the
// measured passive K follows the Colgate-Schenkel and Abbott-Okamura conditions; the
// passivity controller stabilises a one-sided wall at 3x the Colgate bound that bounces
// without it; Coulomb friction and quantization end in the regimes theory expects; the
// simulated delta's boundary per axis agrees with the 1-DOF prediction; bad input throws.
#include <chrono>
#include <cmath>
#include <random>
#include <stdexcept>

#include <gtest/gtest.h>

#include "hapto/core/parallel_for.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/lab/passivity_device.hpp"
#include "hapto/lab/passivity_exact.hpp"
#include "hapto/lab/passivity_search.hpp"
#include "hapto/lab/passivity_sweep.hpp"

namespace hapto::lab::passivity {
namespace {

using namespace hapto::engine;

AxisPlantDef plant(double m, double b) {
  AxisPlantDef p;
  p.mass_kg = m;
  p.damping_n_s_per_m = b;
  return p;
}

RenderDef render(double T, double B = 0.0, int d = 0) {
  RenderDef r;
  r.period_s = T;
  r.damping_n_s_per_m = B;
  r.delay_samples = d;
  return r;
}

// Set-up: the exact characteristic polynomial of m x'' + b x' = F under
// F_k = -K x_{k-1} - B (x_{k-1} - x_{k-2}) / T (d = 1), built from the ZOH state space
// (Faddeev-LeVerrier), against the textbook closed form
// (z - 1)(z - a) z^2 + (n1 z + n0)((K + B/T) z - B/T), a = exp(-bT/m). Expected: the same
// four poles (1e-9).
TEST(PassivityExact, PolesMatchTheClosedFormZohPlant) {
  const double m = 0.2, b = 1.5, T = 1e-3, K = 1500.0, B = 0.5;
  const AxisPlantDef p = plant(m, b);
  RenderDef r = render(T, B, 1);
  r.stiffness_n_per_m = K;
  const double pT = b / m * T, a = std::exp(-pT);
  const double n1 = (pT - 1.0 + a) / (m * (b / m) * (b / m));
  const double n0 = (1.0 - a - a * pT) / (m * (b / m) * (b / m));
  const double c1 = K + B / T, c0 = B / T;
  const auto expect = polynomial_roots({1.0, -(1.0 + a), a + n1 * c1, n0 * c1 - n1 * c0, -n0 * c0});
  const auto got = closed_loop_poles(p, r);
  ASSERT_EQ(got.size(), expect.size());
  double worst = 0.0;
  for (const auto& z : expect) {
    double best = 1e9;
    for (const auto& w : got) best = std::min(best, std::abs(z - w));
    worst = std::max(worst, best);
  }
  EXPECT_LT(worst, 1e-9);
}

// Set-up: bilateral (always-in-contact) wall through the engine's wall code, linear plant,
// contact runs of 20 s and bisection to 0.1 %, on configurations varying m, b, T, B, d,
// the estimator and a hand. Expected: measured boundary within 2 % of exact_k_crit (the
// root-locus crossing of the exact discrete loop); near it the growth changes sign.
TEST(PassivityBoundary, MeasuredStableKMatchesTheExactBoundaryWithin2Percent) {
  struct Case {
    double m, b, T, B;
    int d;
    EstimatorKind e;
    bool hand;
  };
  const Case cases[] = {
      {0.1, 1.0, 1e-3, 0.0, 0, EstimatorKind::backward_difference, false},
      {1.0, 1.0, 1e-3, 0.0, 0, EstimatorKind::backward_difference, false},
      {0.05, 0.5, 5e-4, 0.3, 0, EstimatorKind::backward_difference, false},
      {0.2, 2.0, 1e-3, 1.0, 2, EstimatorKind::backward_difference, false},
      {0.1, 1.0, 2e-3, -0.3, 1, EstimatorKind::backward_difference, false},
      {0.1, 1.0, 1e-3, 20.0, 0, EstimatorKind::backward_difference, false},
      {0.1, 1.0, 1e-3, 2.0, 0, EstimatorKind::low_pass, false},
      {0.1, 1.0, 1e-3, 2.0, 0, EstimatorKind::window_difference, false},
      {0.1, 1.0, 1e-3, 0.0, 0, EstimatorKind::backward_difference, true},
  };
  for (const Case& c : cases) {
    AxisPlantDef p = plant(c.m, c.b);
    p.hand.active = c.hand;
    RenderDef r = render(c.T, c.B, c.d);
    r.estimator.kind = c.e;
    const double exact = exact_k_crit(p, r);
    const Boundary meas = find_k_stable(p, r, ContactRunDef{});
    SCOPED_TRACE("m " + std::to_string(c.m) + " b " + std::to_string(c.b) + " T " +
                 std::to_string(c.T) + " B " + std::to_string(c.B) + " d " + std::to_string(c.d));
    EXPECT_GT(exact, 0.0);
    EXPECT_NEAR(meas.k_n_per_m / exact, 1.0, 0.02);
    r.stiffness_n_per_m = 0.95 * exact;
    EXPECT_TRUE(run_contact(p, r, ContactRunDef{}).stable);
    r.stiffness_n_per_m = 1.05 * exact;
    EXPECT_FALSE(run_contact(p, r, ContactRunDef{}).stable);
  }
  // the small-T approximation is close where it should be (m/b >> T, d = 0)
  const AxisPlantDef p = plant(1.0, 1.0);
  const RenderDef r = render(1e-3);
  EXPECT_NEAR(exact_k_crit(p, r) / theory_bounds(p, r).gil_n_per_m, 1.0, 0.01);
}

// Set-up: a 1 Hz sine of 5 cm imposed on a bilateral wall, B = 0, b = 1 N s/m, T = 1 ms;
// energy = device damping + wall work, exact for the ZOH. Expected: after whole cycles the
// energy is positive just below 2b/T and negative just above (the sign flips at the
// Colgate bound); the measured passive K is the bound (B = 0) and 2(b - B)/T (B > 0: the
// worst motion is at Nyquist), and matches the Colgate-Schenkel condition with a delay.
TEST(PassivityEnergy, SlowMotionEnergyFlipsSignAtTheColgateBound) {
  const AxisPlantDef p = plant(0.1, 1.0);
  RenderDef r = render(1e-3);
  const double bound = theory_bounds(p, r).colgate_n_per_m;
  ASSERT_DOUBLE_EQ(bound, 2000.0);
  MotionDef slow;
  slow.kind = MotionKind::slow_sine;
  slow.duration_s = 5.0;  // five whole cycles: x ends at 0
  const std::vector<double> x = motion_samples(slow, r.mode, r.period_s, 0.0);
  r.stiffness_n_per_m = 0.98 * bound;
  const EnergyRun below = run_imposed_motion(p, r, x);
  r.stiffness_n_per_m = 1.02 * bound;
  const EnergyRun above = run_imposed_motion(p, r, x);
  EXPECT_GT(below.energy_final_j, 0.0);
  EXPECT_GE(below.energy_min_j, 0.0);
  EXPECT_LT(above.energy_final_j, 0.0);

  EXPECT_NEAR(find_k_passive(p, render(1e-3)).k_n_per_m / bound, 1.0, 1e-3);
  const RenderDef damped = render(1e-3, 0.3);
  EXPECT_NEAR(find_k_passive(p, damped).k_n_per_m / theory_bounds(p, damped).colgate_n_per_m, 1.0,
              1e-3);
  const AxisPlantDef q = plant(0.2, 2.0);
  const RenderDef delayed = render(1e-3, 1.0, 2);
  EXPECT_NEAR(find_k_passive(q, delayed).k_n_per_m / exact_k_passive(q, delayed), 1.0, 0.03);
}

// Set-up: quantized encoders with Coulomb friction, imposed motions including dithers
// across one encoder boundary. Expected: the measured passive K is Abbott & Okamura's
// min(2b/T, 2 f_c/delta), lifted by the dither's own viscous loss (0.02 b/T), within 1 %.
TEST(PassivityEnergy, QuantizedWallFollowsAbbottOkamura) {
  const RenderDef r = render(1e-3);
  for (const auto& [delta, fc] :
       {std::pair{1e-5, 0.005}, std::pair{1e-4, 0.02}, std::pair{1e-5, 0.02}}) {
    AxisPlantDef p = plant(0.1, 1.0);
    p.quantum_m = delta;
    p.coulomb_n = fc;
    const TheoryBounds tb = theory_bounds(p, r);
    const double expect =
        std::min(tb.two_b_over_t_n_per_m,
                 tb.two_fc_over_delta_n_per_m + 0.02 * p.damping_n_s_per_m / r.period_s);
    EXPECT_NEAR(find_k_passive(p, r).k_n_per_m / expect, 1.0, 0.01) << delta << " " << fc;
  }
}

// Set-up: the controller alone, fed seeded random forces and velocities, uncapped; and
// off. Expected: uncapped, the observed energy never goes below zero (both observers); off,
// the force passes unchanged.
TEST(PassivityControl, UncappedObserverEnergyNeverGoesNegative) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  for (const PassivityObserver o :
       {PassivityObserver::zero_order_hold, PassivityObserver::classic}) {
    PassivityController pc{{true, o}};
    for (int k = 0; k < 20000; ++k) {
      const Eigen::Vector3d F(n(rng), n(rng), n(rng)), v(n(rng), n(rng), n(rng));
      pc.step(F, v, 1e-3);
      ASSERT_GE(pc.energy_j, 0.0);
    }
    EXPECT_GT(pc.dissipated_j, 0.0);
  }
  PassivityController off;
  EXPECT_EQ(off.step(Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-1, 0, 0), 1e-3),
            Eigen::Vector3d(1, 2, 3));
  EXPECT_THROW(check(PassivityControlDef{true, PassivityObserver::classic, -1.0}),
               std::invalid_argument);
}

// Set-up: m = 0.1 kg, b = 1 N s/m, T = 1 ms; a one-sided wall at 3x the Colgate bound
// (6000 N/m) hit at 2 cm/s and pressed by 1 N; 10 s. Expected: without the controller the
// contact bounces (it leaves the wall, does not decay, and the wall's exact energy falls
// far below zero); with the ZOH observer and the damper capped at 0.5 m/T the contact
// stays closed and decays, and the observed and true energies stay above -5 % of the
// wall's stored energy at rest (the deficit a capped damper carries for a tick). The
// classic observer, blind to the hold, reports passivity while the wall still bounces.
TEST(PassivityControl, ControllerStabilisesAWallAtThreeTimesTheColgateBound) {
  const AxisPlantDef p = plant(0.1, 1.0);
  RenderDef r = render(1e-3);
  r.mode = ContactMode::wall;
  r.stiffness_n_per_m = 3.0 * theory_bounds(p, r).colgate_n_per_m;
  r.pc.max_damping_n_s_per_m = 0.5 * p.mass_kg / r.period_s;
  ContactRunDef run;
  run.duration_s = 10.0;
  run.perturbation_rel = -1.0;  // at the surface
  run.initial_velocity_m_per_s = -0.02;
  run.record = true;
  const auto amplitude = [](const ContactRun& c, double t0, double t1) {
    double a = 0.0;
    for (std::size_t i = 0; i < c.t.size(); ++i)
      if (c.t[i] >= t0 && c.t[i] < t1) a = std::max(a, std::abs(c.x[i] - c.equilibrium_m));
    return a;
  };
  const ContactRun off = run_contact(p, r, run);
  const double stored = 0.5 * r.stiffness_n_per_m * off.equilibrium_m * off.equilibrium_m;
  EXPECT_TRUE(off.contact_lost);
  EXPECT_NE(off.regime, Regime::decay);
  EXPECT_GT(amplitude(off, 9.0, 10.0), amplitude(off, 0.0, 1.0));
  EXPECT_LT(off.true_energy_min_j, -100.0 * stored);

  r.pc.enabled = true;
  const ContactRun on = run_contact(p, r, run);
  EXPECT_FALSE(on.contact_lost);
  EXPECT_EQ(on.regime, Regime::decay);
  EXPECT_LT(amplitude(on, 9.0, 10.0), 0.05 * amplitude(on, 0.0, 1.0));
  EXPECT_GT(on.observed_energy_min_j, -0.05 * stored);
  EXPECT_GT(on.true_energy_min_j, -0.05 * stored);

  r.pc.observer = PassivityObserver::classic;
  const ContactRun classic = run_contact(p, r, run);
  EXPECT_GE(classic.observed_energy_min_j, 0.0);
  EXPECT_LT(classic.true_energy_min_j, -100.0 * stored);
  EXPECT_TRUE(classic.contact_lost);
}

// Set-up: m = 0.1 kg, b = 1 N s/m, T = 1 ms, one-sided wall pressed by 1 N; K relative to
// the exact linear boundary kc. Expected (and no NaN): Coulomb friction (0.02 N) holds a
// small oscillation even above kc (stick); a coarse encoder (0.1 mm) leaves a limit cycle
// when K > 2 f_c/delta (the quantized force levels straddle the push by more than f_c) and
// sticks when K < 2 f_c/delta; without friction a fine encoder keeps a small limit cycle;
// above kc without friction the wall bounces (limit cycle after contact loss).
TEST(PassivityRegimes, CoulombAndQuantizationEndInTheExpectedRegimes) {
  const AxisPlantDef base = plant(0.1, 1.0);
  RenderDef r = render(1e-3);
  const double kc = exact_k_crit(base, r);
  r.mode = ContactMode::wall;
  struct Case {
    double fc, delta, k_rel;
    Regime expect;
  };
  const Case cases[] = {
      {0.02, 0.0, 0.5, Regime::stick},        {0.02, 0.0, 1.1, Regime::stick},
      {0.02, 1e-4, 0.9, Regime::limit_cycle},  // K = 1800 > 2 f_c/delta = 400
      {0.2, 1e-4, 0.9, Regime::stick},         // K = 1800 < 2 f_c/delta = 4000
      {0.0, 1e-5, 0.5, Regime::limit_cycle},  {0.0, 0.0, 1.5, Regime::limit_cycle},
  };
  for (const Case& c : cases) {
    AxisPlantDef p = base;
    p.coulomb_n = c.fc;
    p.quantum_m = c.delta;
    r.stiffness_n_per_m = c.k_rel * kc;
    const ContactRun run = run_contact(p, r, ContactRunDef{});
    SCOPED_TRACE("f_c " + std::to_string(c.fc) + " delta " + std::to_string(c.delta) + " K/kc " +
                 std::to_string(c.k_rel));
    EXPECT_TRUE(run.finite);
    EXPECT_EQ(run.regime, c.expect) << to_string(run.regime);
  }
}

// Set-up: a 4 x 3 K-B map and a K-delay map (d = 0 .. 2) on two threads. Expected: every
// row's measured boundary within 2 % of the exact one, and the cells stable below it and
// unstable above it.
TEST(PassivitySweep, MapsOnTwoThreadsAgreeWithTheExactRows) {
  const AxisPlantDef p = plant(0.1, 1.0);
  MapDef map;
  map.k_count = 4;
  map.b_count = 3;
  map.max_delay = 2;
  ContactRunDef run;
  run.duration_s = 10.0;
  for (const StabilityMap& m :
       {sweep_k_b(p, render(1e-3), run, map), sweep_k_delay(p, render(1e-3), run, map)}) {
    ASSERT_EQ(m.growth.size(), m.k.size() * m.y.size());
    for (std::size_t j = 0; j < m.y.size(); ++j) {
      EXPECT_NEAR(m.boundary[j] / m.exact[j], 1.0, 0.02);
      for (std::size_t i = 0; i < m.k.size(); ++i) {
        if (std::abs(m.k[i] / m.exact[j] - 1.0) < 0.02) continue;
        EXPECT_EQ(m.stable[j * m.k.size() + i] != 0, m.k[i] < m.exact[j]);
      }
    }
  }
}

// Set-up: the simulated delta (virtual time, HapticLoop, a wall through the workspace
// centre normal to x, y, z, pressed by a 1 N hand spring), 6 s runs at 0.95 and 1.05 times
// the 1-DOF prediction (exact boundary of m_eff, b_eff, the hand spring): with an ideal
// plant (no Coulomb friction, cable, current lag or encoder counts), and with everything
// but Coulomb friction against the prediction that includes the current lag. Expected:
// stable below, unstable above, on every axis. Tolerance 5 %: what the 1-DOF model leaves
// out moves the boundary by at most 3.3 % here (measured by bisection to 2 %: the preload's
// geometric stiffness held by the ZOH +1.1 % on x and z, the cable and backlash +1..2 %,
// encoder counts +0..1 %), and axis coupling is nil at the centre (the exact 3-DOF
// linearisation gives the 1-DOF figure). Coulomb friction is left out of this check: it
// makes the boundary depend on the disturbance (docs/passivity.md).
TEST(PassivityDevice, DeltaAxesAgreeWithTheOneDofPrediction) {
  const device::DeviceModel model = device::default_device_model();
  struct Job {
    int axis;
    bool ideal;
    double factor;
    bool stable = false;
    double predicted = 0.0;
  };
  std::vector<Job> jobs;
  for (int axis = 0; axis < 3; ++axis)
    for (const bool ideal : {true, false})
      for (const double f : {0.95, 1.05}) jobs.push_back({axis, ideal, f});
  parallel_for(static_cast<int>(jobs.size()), 2, [&](int i) {
    Job& j = jobs[static_cast<std::size_t>(i)];
    DeviceAxisDef def;
    def.axis = j.axis;
    def.duration_s = 6.0;
    def.sim.plant.coulomb_nm = 0.0;
    if (j.ideal) {
      def.sim.plant.cable = false;
      def.sim.plant.current_lag_s = 0.0;
      def.sim.quantize_encoders = false;
    }
    j.predicted = exact_k_crit(device_plant_1dof(model, def, !j.ideal), device_render_1dof(def));
    j.stable = run_device_axis(model, def, j.factor * j.predicted).stable;
  });
  for (const Job& j : jobs) {
    EXPECT_EQ(j.stable, j.factor < 1.0)
        << "axis " << j.axis << (j.ideal ? " ideal" : " lag+cable+encoders") << " at " << j.factor
        << " x " << j.predicted << " N/m";
  }
  // the lag costs what the lagged prediction says: about 28 % at 0.2 ms and 1 kHz
  DeviceAxisDef def;
  EXPECT_NEAR(exact_k_crit(device_plant_1dof(model, def, true), device_render_1dof(def)) /
                  exact_k_crit(device_plant_1dof(model, def, false), device_render_1dof(def)),
              0.714, 0.01);
}

// Set-up: the simulated delta (no Coulomb friction, which would hide the growth; lag,
// cable and encoders as built) pressed into a one-sided wall along z at three times its
// largest stable K, through the engine's HapticLoop, with and without the loop's
// passivity control. Expected: without, the contact oscillation grows; with, the observed
// energy never goes below zero and the oscillation decays (stable, in contact).
TEST(PassivityDevice, LoopPassivityControlHoldsTheDeltaOnAWallAtThreeTimesItsBoundary) {
  const device::DeviceModel model = device::default_device_model();
  DeviceAxisDef def;
  def.axis = 2;
  def.duration_s = 4.0;
  def.sim.plant.coulomb_nm = 0.0;
  def.sim.quantize_encoders = false;
  const double k_crit = exact_k_crit(device_plant_1dof(model, def, true), device_render_1dof(def));
  const DeviceRun without = run_device_axis(model, def, 3.0 * k_crit);
  def.passivity.enabled = true;
  const DeviceRun with = run_device_axis(model, def, 3.0 * k_crit);
  EXPECT_FALSE(without.stable);
  EXPECT_GT(without.growth_per_s, 0.0);
  EXPECT_TRUE(with.stable) << "growth " << with.growth_per_s << "/s, lost " << with.contact_lost;
  EXPECT_LT(with.growth_per_s, 0.0);
  EXPECT_GE(with.min_observed_energy_j, -1e-12);
  EXPECT_EQ(with.counters.non_finite, 0u);
}

// Set-up: bad definitions. Expected: std::invalid_argument naming the field.
TEST(PassivityInputs, BadDefinitionsThrowWithTheFieldNamed) {
  const auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  AxisPlantDef p = plant(-1.0, 1.0);
  EXPECT_NE(message([&] { check(p); }).find("AxisPlantDef.mass_kg"), std::string::npos);
  RenderDef r = render(0.0);
  EXPECT_NE(message([&] { check(r); }).find("RenderDef.period_s"), std::string::npos);
  r = render(1e-3);
  r.estimator.kind = EstimatorKind::window_difference;
  r.estimator.window = 0;
  EXPECT_NE(message([&] { check(r); }).find("EstimatorDef.window"), std::string::npos);
  r = render(1e-3);
  r.mode = ContactMode::wall;
  ContactRunDef run;
  run.push_n = 0.0;  // nothing presses the plant into the wall
  EXPECT_NE(message([&] { run_contact(plant(0.1, 1.0), r, run); }).find("wall mode"),
            std::string::npos);
  DeviceAxisDef d;
  d.axis = 3;
  EXPECT_NE(message([&] {
              run_device_axis(device::default_device_model(), d, 1000.0);
            }).find("DeviceAxisDef.axis"),
            std::string::npos);
}

}  // namespace
}  // namespace hapto::lab::passivity
