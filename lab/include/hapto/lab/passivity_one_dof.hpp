// passivity_one_dof.hpp: one configuration of the 1-DOF virtual-wall bench: the largest
// stable and passive K beside the bounds and the exact boundary, the growth either side of
// the measured boundary, and with the passivity controller on the demo of a one-sided wall
// at three times the Colgate bound. One implementation for `hapto passivity --mass M
// --damping b` (cli/passivity/one_dof.cpp) and hapto.passivity.boundary()
// (python/src/passivity_module.cpp), each of which only writes the result out.
#pragma once

#include <string>

#include "hapto/lab/passivity_model.hpp"
#include "hapto/lab/passivity_search.hpp"
#include "hapto/lab/passivity_sim.hpp"

namespace hapto::lab::passivity {

// the PC demo: the plant hits the wall at this speed [m/s]
constexpr double kPcDemoImpactSpeed = 0.02;

struct OneDofResult {
  TheoryBounds bounds;
  double exact_k_crit_n_per_m = 0.0;     // the exact linear boundary
  double exact_k_passive_n_per_m = 0.0;  // the Colgate-Schenkel condition
  Boundary stable, passive;              // measured
  double k_stable_vs_exact = 0.0;        // stable / exact - 1 (0 without an exact boundary)
  ContactRun below, above;               // at 0.9 and 1.1 times the measured stable K
  // the PC demo (render.pc.enabled only): a one-sided wall at k_n_per_m hit at
  // kPcDemoImpactSpeed, without and with the controller (both recorded)
  bool pc_demo = false;
  double pc_k_n_per_m = 0.0;
  ContactRun pc_off, pc_on;
};

// run.record decides whether below and above keep their samples; std::invalid_argument
// naming a field the bench refuses
OneDofResult run_one_dof(const AxisPlantDef& plant, const RenderDef& render,
                         const ContactRunDef& run);

// the largest |x - x_eq| in the run's first second, and in its last tenth [m]
double amplitude_first_second_m(const ContactRun& r);
double amplitude_last_tenth_m(const ContactRun& r);

// a velocity estimator by name: backward, lowpass:HZ (HZ in [1e-3, 1e6]) or window:N (N in
// [1, 100000]); std::invalid_argument starting with field ("--estimator: expected backward,
// lowpass:HZ or window:N, got 'x'", "--estimator lowpass:HZ: expected a number in ...")
EstimatorDef parse_estimator(const std::string& name, const std::string& field);

}  // namespace hapto::lab::passivity
