// passivity_control.hpp: the time-domain passivity observer and controller (Hannaford &
// Ryu 2002) on one contact port.
//
// The port is the force F the environment puts on the hand and the hand's velocity v
// (v T is the displacement over the last period). The observer tracks the energy that has
// flowed into the rendered environment; E < 0 means the environment has generated energy.
// The controller then adds the variable damping alpha = -E / (T |v|^2) along v,
// F' = F - alpha v, which dissipates that energy at once (E returns to zero).
//
// Two observers:
//   zero_order_hold (default): the force that was held over the last period times the
//     displacement over it (exact for a ZOH output), plus the coming period's -F' v T at
//     the current velocity (so the energy the controller commits to is counted now):
//       P_n = P_{n-1} - F'_{n-1} . v_n T,   E_n = P_n - F'_n . v_n T.
//   classic: the plain sum E_n = E_{n-1} - F_n . v_n T of the paper. It pairs each force
//     with the displacement before it was applied, so it counts the hold's -K T/2 of
//     negative damping as +K T/2 of dissipation (Ryu, Kim & Hannaford 2004): on a sampled
//     wall it reports passivity while the wall generates energy. Kept for comparison.
// Off by default. One controller per contact: it knows nothing about walls, so a mesh
// contact can own one too. step() does not allocate or throw.
#pragma once

#include <limits>

#include <Eigen/Core>

namespace hapto::engine {

enum class PassivityObserver { zero_order_hold, classic };

struct PassivityControlDef {
  bool enabled = false;
  PassivityObserver observer = PassivityObserver::zero_order_hold;
  // cap on alpha [N s/m]; uncapped (the default) the observed energy never goes negative
  double max_damping_n_s_per_m = std::numeric_limits<double>::infinity();
};

struct PassivityController {
  PassivityControlDef def;
  double energy_j = 0.0;           // observed energy into the environment [J]
  double past_energy_j = 0.0;      // zero_order_hold: the part already done [J]
  double damping_n_s_per_m = 0.0;  // alpha added in the last tick
  double dissipated_j = 0.0;       // energy the controller has taken out in total [J]
  Eigen::Vector3d held = Eigen::Vector3d::Zero();  // the last output (held until the next)

  // the corrected force for force F [N] on the hand, hand velocity v [m/s], period T [s]
  Eigen::Vector3d step(const Eigen::Vector3d& F, const Eigen::Vector3d& v, double T) noexcept;
  double step(double F, double v, double T) noexcept;  // one axis
  void reset() noexcept;
};

// throws std::invalid_argument for a negative or NaN cap
void check(const PassivityControlDef& def);

const char* to_string(PassivityObserver o);

}  // namespace hapto::engine
