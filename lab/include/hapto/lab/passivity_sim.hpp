// passivity_sim.hpp: the 1-DOF bench in virtual time, contact runs: the plant against the
// wall, for stability (imposed motions, for passivity, are in passivity_motion.hpp).
//
// Each tick k: sample x(kT) -> encoder -> velocity estimate -> the engine's wall force
// (contact_force on a world with one WallDef) -> passivity controller (if on) -> d samples
// of delay -> held for T while the plant moves exactly (zoh_discretise; substeps with
// Coulomb friction, which sticks when the net force is within f_c).
#pragma once

#include <vector>

#include "hapto/lab/passivity_model.hpp"

namespace hapto::lab::passivity {

struct ContactRunDef {
  double duration_s = 20.0;               // virtual time
  double perturbation_m = 1e-3;           // bilateral: start this far from equilibrium, at rest
  double perturbation_rel = 0.2;          // wall: start deeper than equilibrium by this fraction
                                          // (-1: at the surface)
  double initial_velocity_m_per_s = 0.0;  // e.g. an impact: < 0 moves into the wall
  double push_n = 1.0;                    // wall: a constant force pressing the plant in [N]
  int substeps = 0;          // plant steps per period; 0: 1, or 20 with Coulomb friction
  double stop_growth = 1e3;  // stop once the oscillation has grown this much
  bool record = false;       // keep the time histories
};

enum class Regime { decay, growth, limit_cycle, stick };
const char* to_string(Regime r);

struct ContactRun {
  double growth_per_s = 0.0;  // envelope growth rate: slope of ln(peak |v|), later 3/4 of the run
  int peaks = 0;              // velocity peaks the fit used
  bool stable = false;        // growth <= 0, not diverged, and (wall) contact never lost
  Regime regime = Regime::decay;  // how the run ended
  bool contact_lost = false;      // wall: the plant left the wall at some tick
  bool diverged = false;          // stopped early: grew by stop_growth
  bool finite = true;             // no NaN/Inf anywhere
  double equilibrium_m = 0.0;     // linear rest position in contact
  double duration_s = 0.0;        // virtual time actually run
  double first_peak_m_per_s = 0.0, last_peak_m_per_s = 0.0;
  // energy into the wall, starting from the K x0^2 / 2 its spring holds at the start:
  // min over time of the exact ZOH work -sum F dx, and of the passivity observer's
  double true_energy_min_j = 0.0;
  double observed_energy_min_j = 0.0;
  // time histories (record): sample times, plant position and velocity, applied force,
  // energy into the wall (exact ZOH), observed energy
  std::vector<double> t, x, v, f, energy, observed;
};

ContactRun run_contact(const AxisPlantDef& plant, const RenderDef& render,
                       const ContactRunDef& run);

// the oscillation's envelope from a sampled signal: at every extremum, half the swing
// from the previous (opposite) extremum, so a slow drift under the oscillation cancels
struct EnvelopeTracker {
  std::vector<double> t, a;  // time between the two extrema [s], half swing
  void add(double time, double value);

 private:
  double v1_ = 0.0, v2_ = 0.0, t1_ = 0.0, last_ = 0.0, last_t_ = 0.0;
  int n_ = 0, last_kind_ = 0;  // +1 max, -1 min
};

// the envelope growth rate [1/s]: least-squares slope of ln(peak) over the peaks above
// floor in the later 3/4 of a run of length t_end (all of them when fewer than 3 are
// there); -inf when fewer than 2 peaks are above the floor. used: peaks fitted.
double envelope_growth(const std::vector<double>& peak_t, const std::vector<double>& peak_a,
                       double t_end, double floor, int& used);

}  // namespace hapto::lab::passivity
