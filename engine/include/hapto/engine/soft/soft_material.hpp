// soft_material.hpp: an elastic solid's material, as Box2D's defs: a plain struct with
// defaults, checked once when a body is made.
//
// Damping is Rayleigh's, C = alpha M + beta K (docs/soft.md): alpha damps the slow modes
// (the motion of the whole), beta the fast ones (a mode of angular frequency w gets the
// damping ratio alpha / (2 w) + beta w / 2). Two coefficients, not one ratio, because the
// implicit step takes C as it is, with no frequency to pick.
#pragma once

#include <string>

namespace hapto::engine {

struct SoftMaterialDef {
  double youngs_modulus_pa = 10e3;    // E > 0: soft tissue is 1 kPa (brain) to 1 MPa (cartilage)
  double poisson_ratio = 0.45;        // nu in (-1, 0.5): tissue is nearly incompressible
  double density_kg_m3 = 1000.0;      // rho > 0: water
  double rayleigh_alpha_per_s = 0.0;  // mass-proportional damping >= 0 [1/s]
  double rayleigh_beta_s = 0.01;      // stiffness-proportional damping >= 0 [s]

  // Lame's parameters
  double lame_mu() const { return youngs_modulus_pa / (2.0 * (1.0 + poisson_ratio)); }
  double lame_lambda() const {
    return youngs_modulus_pa * poisson_ratio /
           ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  }
};

// throws hapto::InputError naming the field (as "<where>.<field>") when a value is out of
// range or not finite; `where` is the file or object it came from ("" = "soft material")
void check_soft_material(const SoftMaterialDef& material, const std::string& where = "");

}  // namespace hapto::engine
