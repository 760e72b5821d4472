// passivity_one_dof.cpp: one configuration of the 1-DOF bench, and the estimator by name.
#include "hapto/lab/passivity_one_dof.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <stdexcept>

#include "hapto/lab/passivity_exact.hpp"

namespace hapto::lab::passivity {

OneDofResult run_one_dof(const AxisPlantDef& plant, const RenderDef& render,
                         const ContactRunDef& run) {
  OneDofResult r;
  r.bounds = theory_bounds(plant, render);
  const TheoryBounds& tb = r.bounds;
  r.exact_k_crit_n_per_m = exact_k_crit(plant, render);
  r.exact_k_passive_n_per_m = exact_k_passive(plant, render);
  const double exact = r.exact_k_crit_n_per_m;
  SearchDef search;
  // with the controller on, walls may be stable and passive far beyond the bounds
  search.k_max_n_per_m = 100.0 * std::max({tb.two_b_over_t_n_per_m, exact, 1.0});
  r.stable = find_k_stable(plant, render, run, search);
  r.passive = find_k_passive(plant, render, search);
  r.k_stable_vs_exact = exact > 0.0 ? r.stable.k_n_per_m / exact - 1.0 : 0.0;
  // the growth either side of the measured boundary
  RenderDef either = render;
  either.stiffness_n_per_m = 0.9 * r.stable.k_n_per_m;
  r.below = run_contact(plant, either, run);
  either.stiffness_n_per_m = 1.1 * r.stable.k_n_per_m;
  r.above = run_contact(plant, either, run);
  if (render.pc.enabled) {  // the demo: a one-sided wall at 3x the Colgate bound
    r.pc_demo = true;
    r.pc_k_n_per_m =
        3.0 * (tb.colgate_n_per_m > 0.0 ? tb.colgate_n_per_m : tb.two_b_over_t_n_per_m);
    RenderDef wall = render;
    wall.mode = ContactMode::wall;
    wall.stiffness_n_per_m = r.pc_k_n_per_m;
    ContactRunDef hit = run;
    hit.perturbation_rel = -1.0;  // at the surface
    hit.initial_velocity_m_per_s = -kPcDemoImpactSpeed;
    hit.record = true;
    wall.pc.enabled = false;
    r.pc_off = run_contact(plant, wall, hit);
    wall.pc.enabled = true;
    r.pc_on = run_contact(plant, wall, hit);
  }
  return r;
}

double amplitude_first_second_m(const ContactRun& r) {
  double a = 0.0;
  for (std::size_t i = 0; i < r.t.size() && r.t[i] < 1.0; ++i)
    a = std::max(a, std::abs(r.x[i] - r.equilibrium_m));
  return a;
}

double amplitude_last_tenth_m(const ContactRun& r) {
  double a = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= 0.9 * r.duration_s) a = std::max(a, std::abs(r.x[i] - r.equilibrium_m));
  return a;
}

EstimatorDef parse_estimator(const std::string& name, const std::string& field) {
  EstimatorDef e;
  if (name == "backward") return e;
  if (name.rfind("lowpass:", 0) == 0) {
    const std::string text = name.substr(8);
    const char* end = text.data() + text.size();
    double v = 0.0;
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || !std::isfinite(v) || v < 1e-3 || v > 1e6) {
      throw std::invalid_argument(
          field + " lowpass:HZ: expected a number in [0.001, 1e+06], got '" + text + "'");
    }
    e.kind = EstimatorKind::low_pass;
    e.cutoff_hz = v;
    return e;
  }
  if (name.rfind("window:", 0) == 0) {
    const std::string text = name.substr(7);
    const char* end = text.data() + text.size();
    long long v = 0;
    const auto [ptr, ec] = std::from_chars(text.data(), end, v);
    if (ec != std::errc() || ptr != end || v < 1 || v > 100000) {
      throw std::invalid_argument(
          field + " window:N: expected a whole number in [1, 100000], got '" + text + "'");
    }
    e.kind = EstimatorKind::window_difference;
    e.window = static_cast<int>(v);
    return e;
  }
  throw std::invalid_argument(field + ": expected backward, lowpass:HZ or window:N, got '" + name +
                              "'");
}

}  // namespace hapto::lab::passivity
