// passivity_search.cpp: bracketing and bisection for the stable and passive boundaries.
#include "hapto/lab/passivity_search.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hapto::lab::passivity {

Boundary bisect_k(double guess, const SearchDef& search, const std::function<bool(double)>& pred) {
  if (!(search.rel_tol > 0.0) || !(search.rel_tol < 1.0))
    throw std::invalid_argument("SearchDef.rel_tol must be within (0, 1)");
  if (!(search.k_max_n_per_m > 0.0))
    throw std::invalid_argument("SearchDef.k_max_n_per_m must be positive");
  Boundary out;
  const auto test = [&](double k) {
    ++out.runs;
    return pred(k);
  };
  double hi = std::clamp(guess, 1e-6 * search.k_max_n_per_m, search.k_max_n_per_m), lo = 0.0;
  // bracket: double while it holds, or halve until it does
  if (test(hi)) {
    while (true) {
      lo = hi;
      if (hi >= search.k_max_n_per_m) {
        out.k_n_per_m = hi;
        out.capped = true;
        return out;
      }
      hi = std::min(2.0 * hi, search.k_max_n_per_m);
      if (!test(hi)) break;
    }
  } else {
    const double floor = 1e-6 * hi;
    while (true) {
      const double k = 0.5 * hi;
      if (k < floor) return out;  // nothing holds: 0
      if (test(k)) {
        lo = k;
        break;
      }
      hi = k;
    }
  }
  // bisect in log space (lo > 0 here)
  while (hi - lo > search.rel_tol * hi) {
    const double mid = std::sqrt(lo * hi);
    (test(mid) ? lo : hi) = mid;
  }
  out.k_n_per_m = lo;
  return out;
}

Boundary find_k_stable(const AxisPlantDef& plant, const RenderDef& render, const ContactRunDef& run,
                       const SearchDef& search) {
  RenderDef r = render;
  const TheoryBounds tb = theory_bounds(plant, render);
  const double guess =
      tb.gil_n_per_m > 0.0 ? tb.gil_n_per_m : std::max(1.0, tb.two_b_over_t_n_per_m);
  return bisect_k(guess, search, [&](double k) {
    r.stiffness_n_per_m = k;
    return run_contact(plant, r, run).stable;
  });
}

bool is_passive(const AxisPlantDef& plant, const RenderDef& render,
                const std::vector<std::vector<double>>& motions) {
  for (const std::vector<double>& x : motions) {
    const EnergyRun e = run_imposed_motion(plant, render, x);
    if (e.energy_min_j < -1e-9 * e.energy_scale_j - 1e-300) return false;
  }
  return true;
}

Boundary find_k_passive(const AxisPlantDef& plant, const RenderDef& render,
                        const SearchDef& search) {
  std::vector<std::vector<double>> motions;
  for (const MotionDef& m : standard_motions(plant, render))
    motions.push_back(motion_samples(m, render.mode, render.period_s, plant.quantum_m));
  RenderDef r = render;
  const TheoryBounds tb = theory_bounds(plant, render);
  double guess = std::max(tb.colgate_n_per_m, 1.0);
  if (std::isfinite(tb.abbott_okamura_n_per_m)) guess = std::max(1.0, tb.abbott_okamura_n_per_m);
  return bisect_k(guess, search, [&](double k) {
    r.stiffness_n_per_m = k;
    return is_passive(plant, r, motions);
  });
}

}  // namespace hapto::lab::passivity
