// one_dof.cpp: `hapto passivity --mass M --damping b`: one configuration of the 1-DOF
// bench (the largest stable and passive K beside the bounds and the exact boundary), and
// with --pc the demo of a one-sided wall at three times the Colgate bound.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "cli/passivity/passivity_modes.hpp"
#include "cli/report_files.hpp"
#include "hapto/lab/passivity_one_dof.hpp"

namespace hapto::cli::passivity {

namespace {

void pc_json(Json& j, const char* key, const pv::ContactRun& r, bool with_observer) {
  j.begin_object(key);
  j.value("regime", pv::to_string(r.regime)).value("growth_per_s", r.growth_per_s);
  j.value("contact_lost", r.contact_lost);
  j.value("amplitude_first_second_m", pv::amplitude_first_second_m(r));
  j.value("amplitude_last_tenth_m", pv::amplitude_last_tenth_m(r));
  j.value("true_energy_min_j", r.true_energy_min_j);
  if (with_observer) j.value("observed_energy_min_j", r.observed_energy_min_j);
  j.end_object();
}

void pc_files(const std::filesystem::path& d, const pv::OneDofResult& res) {
  const auto dev = [](const pv::ContactRun& r) {
    std::vector<double> y(r.x.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = 1e3 * (r.x[i] - r.equilibrium_m);
    return y;
  };
  plot::PlotDef p;
  p.title = "one-sided wall at 3x the Colgate bound, K = " + fmt("%.0f", res.pc_k_n_per_m) + " N/m";
  p.x_label = "t [s]";
  p.y_label = "x - x_eq [mm]";
  p.series.push_back(thin("without PC", res.pc_off.t, dev(res.pc_off), kRed));
  p.series.push_back(thin("with PC", res.pc_on.t, dev(res.pc_on), kBlue));
  plot::write_line_plot_png((d / "pc_demo.png").string(), p);
  plot::PlotDef e;
  e.title = "energy into the wall with PC (exact ZOH work, and the observer's)";
  e.x_label = "t [s]";
  e.y_label = "E [J]";
  e.series.push_back(thin("true", res.pc_on.t, res.pc_on.energy, kBlack));
  e.series.push_back(thin("observed", res.pc_on.t, res.pc_on.observed, kBlue, true));
  plot::write_line_plot_png((d / "pc_energy.png").string(), e);
}

}  // namespace

// ---- one configuration of the 1-DOF bench

int run_one_dof(const Args& a, const Setup& s) {
  // the growth either side of the boundary is recorded for --out's plot
  pv::ContactRunDef rec = s.run;
  rec.record = a.has("--out");
  const pv::OneDofResult res = pv::run_one_dof(s.plant, s.render, rec);
  const pv::TheoryBounds& tb = res.bounds;
  const double exact = res.exact_k_crit_n_per_m;
  const double exact_passive = res.exact_k_passive_n_per_m;
  const pv::Boundary& stable = res.stable;
  const pv::Boundary& passive = res.passive;
  const pv::ContactRun& below = res.below;
  const pv::ContactRun& above = res.above;

  Json j;
  j.begin_object();
  j.value("k_stable_max_n_per_m", stable.k_n_per_m).value("k_stable_capped", stable.capped);
  j.value("k_passive_max_n_per_m", passive.k_n_per_m).value("k_passive_capped", passive.capped);
  j.value("colgate_bound_n_per_m", tb.colgate_n_per_m);
  j.value("gil_bound_n_per_m", tb.gil_n_per_m);
  if (std::isfinite(tb.abbott_okamura_n_per_m)) {
    j.value("abbott_okamura_bound_n_per_m", tb.abbott_okamura_n_per_m);
    j.value("two_fc_over_delta_n_per_m", tb.two_fc_over_delta_n_per_m);
  }
  j.value("two_b_over_t_n_per_m", tb.two_b_over_t_n_per_m);
  j.value("exact_linear_k_crit_n_per_m", exact);
  j.value("exact_linear_k_passive_n_per_m", exact_passive);
  j.value("k_stable_vs_exact", res.k_stable_vs_exact);
  j.value("growth_at_0_9_k_stable_per_s", below.growth_per_s);
  j.value("growth_at_1_1_k_stable_per_s", above.growth_per_s);
  j.value("regime_at_0_9_k_stable", pv::to_string(below.regime));
  j.value("regime_at_1_1_k_stable", pv::to_string(above.regime));
  j.value("stable_runs", stable.runs).value("passive_runs", passive.runs);
  plant_json(j, s.plant);
  render_json(j, s.render);
  j.begin_object("run");
  j.value("duration_s", s.run.duration_s).value("perturbation_m", s.run.perturbation_m);
  j.value("perturbation_rel", s.run.perturbation_rel).value("push_n", s.run.push_n);
  j.end_object();
  if (res.pc_demo) {
    j.begin_object("pc_demo");
    j.value("k_n_per_m", res.pc_k_n_per_m).value("impact_speed_m_per_s", pv::kPcDemoImpactSpeed);
    pc_json(j, "without_pc", res.pc_off, false);
    pc_json(j, "with_pc", res.pc_on, true);
    j.end_object();
  }
  j.end_object();

  if (a.has("--out")) {
    const std::filesystem::path d = prepare(a.text("--out"));
    write_file_atomic((d / "summary.json").string(), j.str() + "\n");
    plot::PlotDef p;
    p.title = "contact runs either side of the measured boundary " + fmt("%.1f", stable.k_n_per_m) +
              " N/m";
    p.x_label = "t [s]";
    p.y_label = "v [m/s]";
    p.series.push_back(thin("0.9 K_stable", below.t, below.v, kBlue));
    p.series.push_back(thin("1.1 K_stable", above.t, above.v, kRed));
    plot::write_line_plot_png((d / "contact_runs.png").string(), p);
    if (res.pc_demo) pc_files(d, res);
  }
  if (a.has("--json")) {
    std::cout << j.str() << "\n";
    return 0;
  }
  std::printf("largest stable K   %10.2f N/m%s (exact linear boundary %.2f N/m, %+.3f %%)\n",
              stable.k_n_per_m, stable.capped ? " (capped)" : "", exact,
              100.0 * res.k_stable_vs_exact);
  std::printf("largest passive K  %10.2f N/m%s (Colgate-Schenkel condition %.2f N/m)\n",
              passive.k_n_per_m, passive.capped ? " (capped)" : "", exact_passive);
  std::printf("Colgate bound 2(b-|B|)/T %.2f, Gil (b+B)/(T/2+dT) %.2f N/m", tb.colgate_n_per_m,
              tb.gil_n_per_m);
  if (std::isfinite(tb.abbott_okamura_n_per_m))
    std::printf(", Abbott-Okamura min(2b/T, 2f_c/delta) %.2f N/m", tb.abbott_okamura_n_per_m);
  std::printf("\ngrowth at 0.9 / 1.1 x the boundary: %.4f / %.4f 1/s (%s / %s)\n",
              below.growth_per_s, above.growth_per_s, pv::to_string(below.regime),
              pv::to_string(above.regime));
  if (res.pc_demo) {
    std::printf(
        "PC demo, wall at %.0f N/m hit at %.2f m/s: without PC %s (energy min %.3g J), with "
        "PC %s (observed min %.3g J, true min %.3g J)\n",
        res.pc_k_n_per_m, pv::kPcDemoImpactSpeed, pv::to_string(res.pc_off.regime),
        res.pc_off.true_energy_min_j, pv::to_string(res.pc_on.regime),
        res.pc_on.observed_energy_min_j, res.pc_on.true_energy_min_j);
  }
  return 0;
}

}  // namespace hapto::cli::passivity
