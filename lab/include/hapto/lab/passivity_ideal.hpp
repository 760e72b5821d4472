// passivity_ideal.hpp: the virtual-wall bench on the ideal Cartesian device, through the
// real haptic loop.
//
// The ideal device (device/sim/ideal_device.hpp) along one axis is exactly the 1-DOF
// plant of the theory: a mass m with viscous damping b, pressed into a one-sided wall by a
// massless hand spring, the wall's force held over each period T. So the largest stable K
// the loop measures on it must meet the exact boundary of the sampled system
// (passivity_exact.hpp): a check of the whole engine path against a closed form, and the
// bench a user runs to see what the mechanism of a real device costs.
#pragma once

#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/lab/passivity_device.hpp"

namespace hapto::lab::passivity {

struct IdealAxisDef {
  int axis = 0;                           // wall normal along x (0), y (1) or z (2)
  double rate_hz = 1000.0;                // haptic loop rate
  double wall_damping_n_s_per_m = 0.0;    // B
  double preload_n = 1.0;                 // the hand spring's push into the wall
  double hand_stiffness_n_per_m = 200.0;  // the pressing spring
  double perturbation_rel = 0.5;          // start deeper than equilibrium by this fraction
  double duration_s = 10.0;               // virtual time per run
  device::IdealDeviceDef device = ideal_bench_device();
  engine::PassivityControlDef passivity;  // the haptic loop's passivity control (off)

  // the bench's device: 0.1 kg and 1 N s/m, like the 1-DOF bench's default plant
  static device::IdealDeviceDef ideal_bench_device() {
    device::IdealDeviceDef d;
    d.mass_kg = 0.1;
    d.damping_n_s_per_m = 1.0;
    return d;
  }
};

// std::invalid_argument naming the field
void check(const IdealAxisDef& def);

// the 1-DOF plant and rendering the ideal device is along the axis
AxisPlantDef ideal_plant_1dof(const IdealAxisDef& def);
RenderDef ideal_render_1dof(const IdealAxisDef& def);

// one contact run at wall stiffness K
DeviceRun run_ideal_axis(const IdealAxisDef& def, double K);

struct IdealAxisResult {
  int axis = 0;
  double exact_n_per_m = 0.0;    // the exact boundary of the sampled 1-DOF system
  double colgate_n_per_m = 0.0;  // 2 b / T (B = 0)
  double gil_n_per_m = 0.0;
  double k_stable_max_n_per_m = 0.0;  // measured through the haptic loop
  int runs = 0;
};

// bisection on K (rel_tol of the bracket), starting at the exact boundary
IdealAxisResult find_ideal_k_stable(const IdealAxisDef& def, double rel_tol = 0.02);

}  // namespace hapto::lab::passivity
