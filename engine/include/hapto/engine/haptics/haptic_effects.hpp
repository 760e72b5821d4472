// haptic_effects.hpp: the forces of an object's effects (effects_def.hpp), each a pure
// function of what the tick knows, except stick-slip's anchor (StickSlipState, one per
// object, kept by the loop). All noexcept and allocation-free: they run in the tick.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/engine/geometry/effects_def.hpp"

namespace hapto::engine {

// the magnet's pull at distance_m from the surface [N] (effects_def.hpp's profile)
double magnet_pull_n(const MagnetDef& magnet, double distance_m) noexcept;

// -B v_rel: always against the motion (its power F . v is never positive)
Eigen::Vector3d viscous_force(const ViscosityDef& viscosity, const Eigen::Vector3d& v_rel) noexcept;

// A sin(2 pi f t) n
Eigen::Vector3d vibration_force(const VibrationDef& vibration, double t_s,
                                const Eigen::Vector3d& normal) noexcept;

// in contact with an object of stiffness K at pose X_WO, the proxy on its surface at p_W
// with normal n, the hand penetration_m in: the relief's K z n - K d grad_t z, z clamped
// at -d so that the total normal force never pulls (effects_def.hpp, TextureDef)
Eigen::Vector3d texture_force(const TextureDef& texture, double stiffness_n_per_m,
                              const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_W,
                              const Eigen::Vector3d& normal, double penetration_m) noexcept;

struct StickSlipState {
  bool stuck = false;  // an anchor is held (false out of contact)
  Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();
};

// in contact at p_W with surface normal n: the tangential spring to the anchor, which
// slips to p_W when its force would exceed max_force_n; out of contact, call release()
Eigen::Vector3d stick_slip_force(const StickSlipDef& def, StickSlipState& state,
                                 const Eigen::Vector3d& p_W,
                                 const Eigen::Vector3d& normal) noexcept;
inline void release(StickSlipState& state) noexcept { state.stuck = false; }

}  // namespace hapto::engine
