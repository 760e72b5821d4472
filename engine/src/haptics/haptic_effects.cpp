// haptic_effects.cpp: the effects' force laws.
#include "hapto/engine/haptics/haptic_effects.hpp"

#include <algorithm>
#include <cmath>

namespace hapto::engine {

namespace {
constexpr double kTwoPi = 6.283185307179586;
}  // namespace

double magnet_pull_n(const MagnetDef& magnet, double distance_m) noexcept {
  const double r = magnet.range_m;
  if (!(r > 0.0) || !(distance_m >= 0.0) || distance_m >= r) return 0.0;
  const double half = 0.5 * r;
  const double rise = distance_m <= half ? distance_m / half : (r - distance_m) / half;
  return magnet.max_force_n * rise;
}

Eigen::Vector3d viscous_force(const ViscosityDef& viscosity,
                              const Eigen::Vector3d& v_rel) noexcept {
  return -viscosity.damping_n_s_per_m * v_rel;
}

Eigen::Vector3d vibration_force(const VibrationDef& vibration, double t_s,
                                const Eigen::Vector3d& normal) noexcept {
  return vibration.amplitude_n * std::sin(kTwoPi * vibration.frequency_hz * t_s) * normal;
}

Eigen::Vector3d stick_slip_force(const StickSlipDef& def, StickSlipState& state,
                                 const Eigen::Vector3d& p_W,
                                 const Eigen::Vector3d& normal) noexcept {
  if (!state.stuck) {
    state.stuck = true;
    state.anchor_W = p_W;
  }
  // the spring in the tangent plane
  Eigen::Vector3d d = state.anchor_W - p_W;
  d -= d.dot(normal) * normal;
  const Eigen::Vector3d f = def.stiffness_n_per_m * d;
  if (f.norm() > def.max_force_n) {
    state.anchor_W = p_W;  // slip: the anchor jumps to the proxy, the spring lets go
    return Eigen::Vector3d::Zero();
  }
  return f;
}

Eigen::Vector3d texture_force(const TextureDef& texture, double stiffness_n_per_m,
                              const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& p_W,
                              const Eigen::Vector3d& normal, double penetration_m) noexcept {
  if (!texture.height_map) return Eigen::Vector3d::Zero();
  // the projection plane's axes in the object's frame
  const int a = texture.projection == TextureProjection::yz ? 1 : 0;
  const int b = texture.projection == TextureProjection::xy ? 1 : 2;
  const Eigen::Vector3d p_O = X_WO.inverse() * p_W;
  const double u = p_O[a] / texture.tile_u_m, v = p_O[b] / texture.tile_v_m;
  const HeightMap& map = *texture.height_map;
  const double z = std::max(texture.depth_m * (map.at(u, v) - 0.5), -penetration_m);
  // the relief's slope [m/m] in the object's frame, then the world's, in the tangent plane
  const Eigen::Vector2d dh = map.gradient(u, v);
  Eigen::Vector3d grad_O = Eigen::Vector3d::Zero();
  grad_O[a] = texture.depth_m * dh.x() / texture.tile_u_m;
  grad_O[b] = texture.depth_m * dh.y() / texture.tile_v_m;
  Eigen::Vector3d grad_W = X_WO.linear() * grad_O;
  grad_W -= grad_W.dot(normal) * normal;
  return stiffness_n_per_m * (z * normal - penetration_m * grad_W);
}

}  // namespace hapto::engine
