// soft_material.cpp: the material's ranges.
#include "hapto/engine/soft/soft_material.hpp"

#include <cmath>
#include <sstream>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

void check_soft_material(const SoftMaterialDef& m, const std::string& where) {
  const std::string file = where.empty() ? "soft material" : where;
  auto refuse = [&](const char* field, double value, const char* range) {
    std::ostringstream os;
    os << value << " is out of range (" << range << ")";
    throw InputError(file, 0, 0, field, os.str());
  };
  auto finite = [&](const char* field, double value) {
    if (!std::isfinite(value)) throw InputError(file, 0, 0, field, "not a finite number");
  };
  finite("youngs_modulus_pa", m.youngs_modulus_pa);
  finite("poisson_ratio", m.poisson_ratio);
  finite("density_kg_m3", m.density_kg_m3);
  finite("rayleigh_alpha_per_s", m.rayleigh_alpha_per_s);
  finite("rayleigh_beta_s", m.rayleigh_beta_s);
  if (!(m.youngs_modulus_pa > 0.0)) refuse("youngs_modulus_pa", m.youngs_modulus_pa, "E > 0 Pa");
  if (!(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    refuse("poisson_ratio", m.poisson_ratio,
           "-1 < nu < 0.5; 0.5 is incompressible, which a displacement element cannot take");
  if (!(m.density_kg_m3 > 0.0)) refuse("density_kg_m3", m.density_kg_m3, "rho > 0 kg/m^3");
  if (!(m.rayleigh_alpha_per_s >= 0.0))
    refuse("rayleigh_alpha_per_s", m.rayleigh_alpha_per_s, "alpha >= 0 1/s");
  if (!(m.rayleigh_beta_s >= 0.0)) refuse("rayleigh_beta_s", m.rayleigh_beta_s, "beta >= 0 s");
}

}  // namespace hapto::engine
