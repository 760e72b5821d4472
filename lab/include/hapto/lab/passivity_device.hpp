// passivity_device.hpp: the largest stable wall on the simulated delta, per axis, against
// the 1-DOF prediction.
//
//   SimDevice (virtual time) <-> HapticLoop (scene-free) with a world holding one wall
//   through the workspace centre, normal +x, +y or +z; a soft massless hand spring presses
//   the handle into it (the preload), and the run starts deeper than equilibrium.
//
// The prediction: the device seen along the axis u at the centre as a 1-DOF plant,
//   m_eff = 1 / (u^T J M^-1 J^T u)  (reference mass matrix, rotors reflected to the joints),
//   b_eff = 1 / (u^T J B^-1 J^T u)  (B = joint viscous friction),
// with the hand spring, through exact_k_crit; once without and once with the current-loop
// lag. What the 1-DOF model leaves out (Coulomb friction, the cable and its backlash,
// encoder counts, coupling to the other axes) is what the comparison measures.
#pragma once

#include <vector>

#include <Eigen/Core>

#include <functional>

#include "hapto/device/model/model.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/lab/passivity_search.hpp"

namespace hapto::lab::passivity {

struct DeviceAxisDef {
  int axis = 0;                           // wall normal along x (0), y (1) or z (2) of frame D
  double rate_hz = 1000.0;                // haptic loop rate
  double wall_damping_n_s_per_m = 0.0;    // B
  double preload_n = 1.0;                 // the hand spring's push into the wall; small, since
                                          // the preload's geometric stiffness is held by the ZOH
  double hand_stiffness_n_per_m = 200.0;  // stiff enough to hold the handle against the
                                          // gravity-compensation residual sideways
  double perturbation_rel = 0.5;          // start deeper than equilibrium by this fraction
  double duration_s = 10.0;               // virtual time per run
  device::SimDef sim;                     // the plant: the full simulated device by default
  engine::PassivityControlDef passivity;  // the haptic loop's passivity control (off)
};

struct EffectiveDynamics {
  double mass_kg = 0.0;            // links and rotors
  double links_mass_kg = 0.0;      // links only
  double damping_n_s_per_m = 0.0;  // joint viscous friction at the handle
  double coulomb_n = 0.0;          // joint Coulomb friction at the handle: f_c |J^-1 u|_1
  double quantum_m = 0.0;          // handle travel per encoder count: q / |J^-1 u|_inf
};
EffectiveDynamics effective_dynamics(const device::DeviceModel& model,
                                     const device::PlantDef& plant, const Eigen::Vector3d& p,
                                     const Eigen::Vector3d& u);

// the 1-DOF plant the device looks like along def.axis at the workspace centre: linear
// (m_eff, b_eff, the hand spring, and optionally the current lag), or with the effective
// Coulomb friction and encoder step too (nonlinear)
AxisPlantDef device_plant_1dof(const device::DeviceModel& model, const DeviceAxisDef& def,
                               bool with_lag, bool nonlinear = false);
// the same disturbance on the 1-DOF bench: a one-sided wall pressed by the hand spring
ContactRunDef device_run_1dof(const DeviceAxisDef& def);
RenderDef device_render_1dof(const DeviceAxisDef& def);

struct DeviceRun {
  double k_n_per_m = 0.0;
  double growth_per_s = 0.0;  // velocity-peak envelope along the axis
  int peaks = 0;
  bool stable = false;  // no growth, never left the wall, no watchdog event
  bool contact_lost = false;
  bool diverged = false;
  double min_observed_energy_j = 0.0;  // the passivity observer's lowest (PC on)
  engine::LoopCounters counters;
};
DeviceRun run_device_axis(const device::DeviceModel& model, const DeviceAxisDef& def, double K);

// the bench's parts: a massless, undamped hand spring pulling toward target; one wall
// through point along normal (stiffness K, damping B); the loop of a run that starts in
// contact, on virtual time
device::HandDef pressing_hand(const Eigen::Vector3d& target, double stiffness_n_per_m);
engine::HapticWorld one_wall(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double K,
                             double B);
engine::HapticLoopDef bench_loop_def(double rate_hz, const engine::PassivityControlDef& passivity);

// one contact run of `loop` (already in contact along n through c, at period T): tick and
// advance until duration_s, a divergence (non-finite, 1000 v_ref, a watchdog event) or lost
// contact, tracking the envelope of the true velocity along the axis (peaks below floor
// are noise)
DeviceRun watch_contact_run(engine::HapticLoop& loop,
                            const std::function<double()>& velocity_along_axis,
                            const Eigen::Vector3d& c, const Eigen::Vector3d& n, double T,
                            double duration_s, double v_ref, double floor, double K);

struct DeviceAxisResult {
  int axis = 0;
  EffectiveDynamics eff;
  double predicted_n_per_m = 0.0;      // exact 1-DOF boundary, no lag
  double predicted_lag_n_per_m = 0.0;  // with the current-loop lag
  // the 1-DOF bench (find_k_stable) with the lag, Coulomb friction and encoder step the
  // simulated plant has, under the same preload and disturbance
  double predicted_nonlinear_n_per_m = 0.0;
  double colgate_n_per_m = 0.0;  // 2 b_eff / T (B = 0)
  double gil_n_per_m = 0.0;
  double k_stable_max_n_per_m = 0.0;  // measured on the device
  int runs = 0;
  std::vector<DeviceRun> trials;  // every run of the search, in order
};

// bisection on K (rel_tol of the bracket), starting at the lagged prediction
DeviceAxisResult find_device_k_stable(const device::DeviceModel& model, const DeviceAxisDef& def,
                                      double rel_tol = 0.02);

// the axes in parallel (one thread each, up to threads)
std::vector<DeviceAxisResult> find_device_k_stable_axes(const device::DeviceModel& model,
                                                        const DeviceAxisDef& def,
                                                        const std::vector<int>& axes,
                                                        int threads = 2, double rel_tol = 0.02);

}  // namespace hapto::lab::passivity
