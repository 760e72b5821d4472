// passivity_search.hpp: the measured boundaries, by bisection on K.
//
// Stable: a contact run (passivity_sim.hpp) whose velocity-peak envelope does not grow
// (and, on a one-sided wall, that never leaves the wall). Passive: every standard imposed
// motion leaves the energy put into the device and the wall non-negative at every sample
// (within 1e-9 of K max|x|^2 / 2). Both searches bracket from a rough theory guess by
// doubling or halving, then bisect; the boundary found is measured, not assumed.
#pragma once

#include <functional>
#include <vector>

#include "hapto/lab/passivity_motion.hpp"
#include "hapto/lab/passivity_sim.hpp"

namespace hapto::lab::passivity {

struct SearchDef {
  double rel_tol = 1e-3;       // bisection stops at this relative bracket width
  double k_max_n_per_m = 1e8;  // the search gives up above this (result capped)
};

struct Boundary {
  double k_n_per_m = 0.0;  // the largest K found stable (passive)
  bool capped = false;     // stable (passive) up to k_max: the true boundary is higher
  int runs = 0;            // contact runs or motion sets simulated
};

Boundary find_k_stable(const AxisPlantDef& plant, const RenderDef& render, const ContactRunDef& run,
                       const SearchDef& search = {});

// passive at render's K under the given motions (precomputed samples)
bool is_passive(const AxisPlantDef& plant, const RenderDef& render,
                const std::vector<std::vector<double>>& motions);

Boundary find_k_passive(const AxisPlantDef& plant, const RenderDef& render,
                        const SearchDef& search = {});

// the search itself: the largest K in (0, k_max] with pred(K) true, assuming pred holds
// below the boundary and fails above it; guess starts the bracket
Boundary bisect_k(double guess, const SearchDef& search, const std::function<bool(double)>& pred);

}  // namespace hapto::lab::passivity
