// passivity_control.cpp: the passivity observer and its variable damper.
#include "hapto/engine/haptics/passivity_control.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace hapto::engine {

Eigen::Vector3d PassivityController::step(const Eigen::Vector3d& F, const Eigen::Vector3d& v,
                                          double T) noexcept {
  damping_n_s_per_m = 0.0;
  if (!def.enabled) return F;
  // observer
  if (def.observer == PassivityObserver::zero_order_hold) {
    past_energy_j -= held.dot(v) * T;  // the held force over the period that just ended
    energy_j = past_energy_j - F.dot(v) * T;
  } else {
    energy_j -= F.dot(v) * T;
  }
  Eigen::Vector3d out = F;
  const double v2 = v.squaredNorm();
  if (energy_j < 0.0 && v2 > 0.0 && T > 0.0) {
    // controller: the damping that dissipates the deficit, capped
    const double alpha = std::min(-energy_j / (T * v2), def.max_damping_n_s_per_m);
    damping_n_s_per_m = alpha;
    const double taken = alpha * v2 * T;
    dissipated_j += taken;
    // uncapped, the deficit is gone exactly (no rounding residue below zero)
    energy_j = alpha < def.max_damping_n_s_per_m ? 0.0 : energy_j + taken;
    out = F - alpha * v;
  }
  held = out;
  return out;
}

double PassivityController::step(double F, double v, double T) noexcept {
  return step(Eigen::Vector3d(F, 0.0, 0.0), Eigen::Vector3d(v, 0.0, 0.0), T).x();
}

void PassivityController::reset() noexcept {
  energy_j = past_energy_j = damping_n_s_per_m = dissipated_j = 0.0;
  held.setZero();
}

void check(const PassivityControlDef& def) {
  if (!(def.max_damping_n_s_per_m >= 0.0)) {
    throw std::invalid_argument("PassivityControlDef.max_damping_n_s_per_m must be >= 0, got " +
                                std::to_string(def.max_damping_n_s_per_m));
  }
}

const char* to_string(PassivityObserver o) {
  return o == PassivityObserver::zero_order_hold ? "zero_order_hold" : "classic";
}

}  // namespace hapto::engine
