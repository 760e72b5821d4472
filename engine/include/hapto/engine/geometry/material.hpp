// material.hpp: what a surface feels like.
#pragma once

#include "hapto/engine/geometry/effects_def.hpp"

namespace hapto::engine {

struct Material {
  double stiffness_n_per_m = 1000.0;  // K
  double damping_n_s_per_m = 0.0;     // B, along the contact normal only
  double static_friction = 0.0;       // mu_s: stick while |F_t| <= mu_s |F_n|
  double dynamic_friction = 0.0;      // mu_d: slide with |F_t| = mu_d |F_n|
  bool force_shading = false;         // force along interpolated vertex normals
  bool two_sided = true;              // meshes: false = only front faces are felt (point proxy)
  bool surface = true;                // false: no surface is felt, only the effects act (a fluid)
  EffectsDef effects;                 // magnet, viscosity, vibration, stick-slip (all off)
};

}  // namespace hapto::engine
