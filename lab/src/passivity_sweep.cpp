// passivity_sweep.cpp: K-B and K-delay stability maps on worker threads.
#include "hapto/lab/passivity_sweep.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "hapto/core/parallel_for.hpp"
#include "hapto/lab/passivity_exact.hpp"

namespace hapto::lab::passivity {

namespace {

// rows are renders differing in one parameter; fills every field but y and y_label
void fill_map(const AxisPlantDef& plant, const std::vector<RenderDef>& rows,
              const ContactRunDef& run, const MapDef& map, StabilityMap& out) {
  const auto t0 = std::chrono::steady_clock::now();
  const int ny = static_cast<int>(rows.size()), nk = map.k_count;
  out.exact.assign(static_cast<std::size_t>(ny), 0.0);
  out.colgate.assign(out.exact.size(), 0.0);
  out.gil.assign(out.exact.size(), 0.0);
  out.exact_passive.assign(out.exact.size(), 0.0);
  out.boundary.assign(out.exact.size(), 0.0);
  double k_max = map.k_max_n_per_m;
  for (int j = 0; j < ny; ++j) {
    const std::size_t u = static_cast<std::size_t>(j);
    out.exact[u] = exact_k_crit(plant, rows[u]);
    out.exact_passive[u] = exact_k_passive(plant, rows[u]);
    const TheoryBounds tb = theory_bounds(plant, rows[u]);
    out.colgate[u] = tb.colgate_n_per_m;
    out.gil[u] = tb.gil_n_per_m;
    if (map.k_max_n_per_m <= 0.0) k_max = std::max(k_max, 1.3 * out.exact[u]);
  }
  if (!(k_max > 0.0))
    k_max = 1.3 * std::max(1.0, theory_bounds(plant, rows[0]).two_b_over_t_n_per_m);
  out.k.resize(static_cast<std::size_t>(nk));
  for (int i = 0; i < nk; ++i) out.k[static_cast<std::size_t>(i)] = k_max * (i + 0.5) / nk;
  out.growth.assign(static_cast<std::size_t>(nk * ny), 0.0);
  out.stable.assign(out.growth.size(), 0);
  std::vector<int> runs(static_cast<std::size_t>(ny + nk * ny), 0);
  // the row boundaries first (the longest jobs), then the cells
  parallel_for(ny + nk * ny, map.threads, [&](int job) {
    const std::size_t uj = static_cast<std::size_t>(job);
    if (job < ny) {
      const Boundary b = find_k_stable(plant, rows[uj], run, map.search);
      out.boundary[uj] = b.k_n_per_m;
      runs[uj] = b.runs;
      return;
    }
    const int cell = job - ny, row = cell / nk, col = cell % nk;
    RenderDef r = rows[static_cast<std::size_t>(row)];
    r.stiffness_n_per_m = out.k[static_cast<std::size_t>(col)];
    const ContactRun c = run_contact(plant, r, run);
    out.growth[static_cast<std::size_t>(cell)] = c.growth_per_s;
    out.stable[static_cast<std::size_t>(cell)] = c.stable ? 1 : 0;
    runs[uj] = 1;
  });
  out.runs = 0;
  for (const int r : runs) out.runs += r;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void check(const MapDef& m) {
  if (m.k_count < 2 || m.k_count > 400 || m.b_count < 2 || m.b_count > 400)
    throw std::invalid_argument("MapDef.k_count and b_count must be within 2 .. 400");
  if (m.max_delay < 0 || m.max_delay > 100)
    throw std::invalid_argument("MapDef.max_delay must be within 0 .. 100");
  if (m.threads < 1 || m.threads > 64)
    throw std::invalid_argument("MapDef.threads must be 1 .. 64");
  if (!(m.k_max_n_per_m >= 0.0)) throw std::invalid_argument("MapDef.k_max_n_per_m must be >= 0");
}

}  // namespace

StabilityMap sweep_k_b(const AxisPlantDef& plant, const RenderDef& render, const ContactRunDef& run,
                       const MapDef& map) {
  check(map);
  StabilityMap out;
  out.y_label = "wall damping B [N s/m]";
  const double lo = map.b_min_n_s_per_m;
  const double hi = map.b_max_n_s_per_m >= lo ? map.b_max_n_s_per_m : 2.0 * plant.damping_n_s_per_m;
  std::vector<RenderDef> rows;
  for (int j = 0; j < map.b_count; ++j) {
    RenderDef r = render;
    r.damping_n_s_per_m = lo + (hi - lo) * j / (map.b_count - 1);
    out.y.push_back(r.damping_n_s_per_m);
    rows.push_back(r);
  }
  fill_map(plant, rows, run, map, out);
  return out;
}

StabilityMap sweep_k_delay(const AxisPlantDef& plant, const RenderDef& render,
                           const ContactRunDef& run, const MapDef& map) {
  check(map);
  StabilityMap out;
  out.y_label = "delay d [samples]";
  std::vector<RenderDef> rows;
  for (int d = 0; d <= map.max_delay; ++d) {
    RenderDef r = render;
    r.delay_samples = d;
    out.y.push_back(d);
    rows.push_back(r);
  }
  fill_map(plant, rows, run, map, out);
  return out;
}

}  // namespace hapto::lab::passivity
