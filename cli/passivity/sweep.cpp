// sweep.cpp: `hapto passivity sweep`: the K-B and K-delay stability maps of the 1-DOF
// bench, with the measured and exact boundaries (PNG maps, CSV and sweep.json with --out).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "cli/passivity/passivity_modes.hpp"
#include "cli/report_files.hpp"
#include "hapto/lab/passivity_sweep.hpp"
#include "hapto/lab/plot_map.hpp"

namespace hapto::cli::passivity {

namespace {

void map_csv(const std::filesystem::path& path, const pv::StabilityMap& m) {
  std::ostringstream os;
  os << "row_value,k_n_per_m,growth_per_s,stable\n";
  for (std::size_t j = 0; j < m.y.size(); ++j)
    for (std::size_t i = 0; i < m.k.size(); ++i) {
      const std::size_t c = j * m.k.size() + i;
      os << m.y[j] << "," << m.k[i] << "," << m.growth[c] << "," << int(m.stable[c]) << "\n";
    }
  write_file_atomic(path.string(), os.str());
}

void map_png(const std::filesystem::path& path, const pv::StabilityMap& m,
             const std::string& title) {
  plot::MapDef def;
  def.title = title;
  def.x_label = "K [N/m]";
  def.y_label = m.y_label;
  def.x = m.k;
  def.y = m.y;
  def.value = m.growth;
  // saturate at the 90th percentile of |growth|, so the boundary's neighbourhood shows
  std::vector<double> mags;
  for (const double g : m.growth)
    if (std::isfinite(g)) mags.push_back(std::abs(g));
  if (!mags.empty()) {
    std::sort(mags.begin(), mags.end());
    def.value_limit = mags[mags.size() * 9 / 10];
  }
  def.overlay.push_back(Series{"measured boundary", m.boundary, m.y, kBlack, false});
  def.overlay.push_back(Series{"exact (linear)", m.exact, m.y, kOrange, true});
  def.overlay.push_back(Series{"passive (Colgate-Schenkel)", m.exact_passive, m.y, kBlue, true});
  def.overlay.push_back(Series{"Colgate 2(b-|B|)/T", m.colgate, m.y, kGreen, true});
  def.overlay.push_back(Series{"Gil (b+B)/(T/2+dT)", m.gil, m.y, kPurple, true});
  plot::write_map_png(path.string(), def);
}

void map_json(Json& j, const char* key, const pv::StabilityMap& m) {
  j.begin_object(key);
  j.value("rows", static_cast<int>(m.y.size())).value("k_cells", static_cast<int>(m.k.size()));
  j.value("runs", m.runs).value("seconds", m.seconds);
  double worst = 0.0;
  for (std::size_t i = 0; i < m.y.size(); ++i)
    if (m.exact[i] > 0.0) worst = std::max(worst, std::abs(m.boundary[i] / m.exact[i] - 1.0));
  j.value("boundary_vs_exact_max", worst);
  j.begin_array("row_values");
  for (const double v : m.y) j.value(nullptr, v);
  j.end_array().begin_array("k_stable_max_n_per_m");
  for (const double v : m.boundary) j.value(nullptr, v);
  j.end_array().begin_array("exact_linear_k_crit_n_per_m");
  for (const double v : m.exact) j.value(nullptr, v);
  j.end_array();
  j.end_object();
}

}  // namespace

int run_sweep(const Args& a, const Setup& s) {
  pv::MapDef map;
  map.k_count = static_cast<int>(a.integer("--k-count", map.k_count, 1, 10000));
  map.b_count = static_cast<int>(a.integer("--b-count", map.b_count, 1, 10000));
  map.b_min_n_s_per_m = a.number("--b-min", 0.0, 0.0, 1e6);
  map.b_max_n_s_per_m = a.number("--b-max", 2.0 * s.plant.damping_n_s_per_m, 0.0, 1e6);
  map.max_delay = static_cast<int>(a.integer("--max-delay", map.max_delay, 0, 1000));
  map.threads = s.threads;
  const pv::StabilityMap kb = pv::sweep_k_b(s.plant, s.render, s.run, map);
  const pv::StabilityMap kd = pv::sweep_k_delay(s.plant, s.render, s.run, map);
  Json j;
  j.begin_object();
  plant_json(j, s.plant);
  render_json(j, s.render);
  map_json(j, "k_b_map", kb);
  map_json(j, "k_delay_map", kd);
  j.end_object();
  if (a.has("--out")) {
    const std::filesystem::path d = prepare(a.text("--out"));
    const std::string what = "m " + fmt("%g", s.plant.mass_kg) + " kg, b " +
                             fmt("%g", s.plant.damping_n_s_per_m) + " N s/m, T " +
                             fmt("%g", s.render.period_s) + " s";
    map_png(d / "k_b_map.png", kb, "K-B stability map (blue decays, red grows), " + what);
    map_png(d / "k_delay_map.png", kd,
            "K-delay stability map, B " + fmt("%g", s.render.damping_n_s_per_m) + ", " + what);
    map_csv(d / "k_b_map.csv", kb);
    map_csv(d / "k_delay_map.csv", kd);
    write_file_atomic((d / "sweep.json").string(), j.str() + "\n");
  }
  if (a.has("--json")) {
    std::cout << j.str() << "\n";
    return 0;
  }
  std::printf(
      "K-B map: %zu x %zu cells, %d runs, %.2f s; K-delay map: %zu x %zu cells, %d runs, "
      "%.2f s\n",
      kb.y.size(), kb.k.size(), kb.runs, kb.seconds, kd.y.size(), kd.k.size(), kd.runs, kd.seconds);
  for (std::size_t i = 0; i < kd.y.size(); ++i)
    std::printf("  d = %.0f: measured %.1f N/m, exact %.1f N/m, Gil %.1f N/m\n", kd.y[i],
                kd.boundary[i], kd.exact[i], kd.gil[i]);
  return 0;
}

}  // namespace hapto::cli::passivity
