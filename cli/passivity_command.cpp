// passivity_command.cpp: `hapto passivity` and `hapto passivity sweep`.
#include "cli/passivity_command.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/lab/passivity_device.hpp"
#include "hapto/lab/passivity_exact.hpp"
#include "hapto/lab/passivity_ideal.hpp"
#include "hapto/lab/passivity_search.hpp"
#include "hapto/lab/passivity_sweep.hpp"
#include "hapto/lab/plot.hpp"
#include "hapto/lab/plot_map.hpp"

namespace hapto::cli {

namespace plot = hapto::lab::plot;

namespace {

namespace pv = lab::passivity;
using plot::Rgb;
using plot::Series;

constexpr Rgb kBlue{33, 102, 172}, kRed{178, 24, 43}, kBlack{20, 20, 20}, kGreen{27, 120, 55},
    kPurple{118, 42, 131}, kOrange{230, 120, 20};
constexpr double kImpactSpeed = 0.02;  // PC demo: the plant hits the wall at this speed [m/s]

std::vector<FlagSpec> flag_specs() {
  return {
      {"--mass", "M", "plant mass m [kg] (1-DOF; required)"},
      {"--damping", "b", "plant viscous damping b [N s/m] (1-DOF; required)"},
      {"--period", "T", "haptic period [s] (default 0.001)"},
      {"--wall-damping", "B", "wall damping B [N s/m] (default 0)"},
      {"--delay", "D", "samples between reading and applying the force (default 0)"},
      {"--coulomb", "F", "Coulomb friction f_c [N] (default 0)"},
      {"--quantum", "Q", "encoder resolution delta [m] (default 0: exact)"},
      {"--lag", "S", "motor force lag (first order) [s] (default 0)"},
      {"--mode", "bilateral|wall",
       "always-in-contact spring, or one-sided wall (default bilateral)"},
      {"--hand", "M,K,B", "the operator's hand: mass, stiffness, damping to a fixed target"},
      {"--hand-target", "X", "where the hand pulls the handle [m] (default 0)"},
      {"--estimator", "E", "backward (default), lowpass:HZ or window:N"},
      {"--push", "N", "wall mode: constant force pressing the plant in [N] (default 1)"},
      {"--duration", "S", "virtual time per contact run [s] (default 20)"},
      {"--pc", "", "passivity observer/controller on; also runs the 3x-Colgate wall demo"},
      {"--pc-max-damping", "A", "cap on the controller's damping [N s/m] (default 0.5 m/T)"},
      {"--pc-observer", "zoh|classic", "the observer's energy sum (default zoh)"},
      {"--device", "NAME",
       "a simulated device instead: sim or sim:MODEL.yaml (the delta), or ideal (a point mass "
       "of --mass and --damping, default 0.1 kg and 1 N s/m)"},
      {"--scene", "FILE",
       "the scene's walls on its device: is each wall's K below the largest stable K?"},
      {"--axis", "x|y|z|all", "device: the wall normal through the workspace centre (default x)"},
      {"--preload", "N", "device: the hand spring's push into the wall [N] (default 1)"},
      {"--without", "LIST", "device: switch off coulomb,cable,lag,encoders (comma list)"},
      {"--k-count", "N", "sweep: K cells (default 20)"},
      {"--b-count", "N", "sweep: B rows (default 20)"},
      {"--b-min", "B", "sweep: lowest B (default 0)"},
      {"--b-max", "B", "sweep: highest B (default 2 b)"},
      {"--max-delay", "D", "sweep: delay rows 0 .. D (default 5)"},
      {"--threads", "N", "worker threads (default 2)"},
      {"--out", "DIR", "write summary.json, PNG plots (and CSV for sweep) here"},
      kForceFlag,
      {"--json", "", "print one JSON object on stdout"}};
}

const char* kSummary =
    "Measures, for a 1-DOF plant against the engine's wall (or the simulated delta with\n"
    "--device), the largest stable K (envelope growth of contact runs, bisection) and the\n"
    "largest passive K (energy of imposed motions up to Nyquist), beside the Colgate-Schenkel,\n"
    "Gil and Abbott-Okamura bounds and the exact discrete-time boundary (docs/passivity.md).\n"
    "`hapto passivity sweep` writes the K-B and K-delay stability maps.";

pv::EstimatorDef parse_estimator(const std::string& s) {
  const UsageError bad("--estimator: expected backward, lowpass:HZ or window:N, got '" + s + "'");
  pv::EstimatorDef e;
  if (s == "backward") return e;
  if (s.rfind("lowpass:", 0) == 0) {
    e.kind = pv::EstimatorKind::low_pass;
    e.cutoff_hz = parse_number("--estimator lowpass:HZ", s.substr(8), 1e-3, 1e6);
  } else if (s.rfind("window:", 0) == 0) {
    e.kind = pv::EstimatorKind::window_difference;
    e.window = static_cast<int>(parse_integer("--estimator window:N", s.substr(7), 1, 100000));
  } else {
    throw bad;
  }
  return e;
}

// the configuration shared by every mode
struct Setup {
  pv::AxisPlantDef plant;
  pv::RenderDef render;
  pv::ContactRunDef run;
  int threads = 2;
};

Setup parse_setup(const Args& a, bool need_plant) {
  Setup s;
  if (need_plant && (!a.has("--mass") || !a.has("--damping")))
    throw UsageError("passivity: --mass M and --damping b are required (or --device NAME)");
  s.plant.mass_kg = a.number("--mass", 1.0, 1e-6, 1e4);
  s.plant.damping_n_s_per_m = a.number("--damping", 1.0, 0.0, 1e6);
  s.plant.coulomb_n = a.number("--coulomb", 0.0, 0.0, 1e4);
  s.plant.quantum_m = a.number("--quantum", 0.0, 0.0, 1.0);
  s.plant.current_lag_s = a.number("--lag", 0.0, 0.0, 1.0);
  if (a.has("--hand")) {
    const Eigen::Vector3d h = a.vec3("--hand", 0.0, 1e6);
    s.plant.hand.active = true;
    s.plant.hand.mass_kg = h[0];
    s.plant.hand.stiffness_n_per_m = h[1];
    s.plant.hand.damping_n_s_per_m = h[2];
    s.plant.hand.target_m = a.number("--hand-target", 0.0, -10.0, 10.0);
  }
  s.render.period_s = a.number("--period", 1e-3, 1e-6, 1.0);
  s.render.damping_n_s_per_m = a.number("--wall-damping", 0.0, -1e6, 1e6);
  s.render.delay_samples = static_cast<int>(a.integer("--delay", 0, 0, 1000));
  const std::string mode = a.text("--mode", "bilateral");
  if (mode != "bilateral" && mode != "wall")
    throw UsageError("--mode: expected bilateral or wall, got '" + mode + "'");
  s.render.mode = mode == "wall" ? pv::ContactMode::wall : pv::ContactMode::bilateral;
  s.render.estimator = parse_estimator(a.text("--estimator", "backward"));
  s.render.pc.enabled = a.has("--pc");
  const std::string obs = a.text("--pc-observer", "zoh");
  if (obs != "zoh" && obs != "classic")
    throw UsageError("--pc-observer: expected zoh or classic, got '" + obs + "'");
  s.render.pc.observer = obs == "zoh" ? engine::PassivityObserver::zero_order_hold
                                      : engine::PassivityObserver::classic;
  const double m_total = pv::linear_part(s.plant).mass_kg;
  s.render.pc.max_damping_n_s_per_m =
      a.number("--pc-max-damping", 0.5 * m_total / s.render.period_s, 0.0, 1e12);
  s.run.duration_s = a.number("--duration", 20.0, 1e-3, 86400.0);
  s.run.push_n = a.number("--push", 1.0, 0.0, 1e4);
  s.threads = static_cast<int>(a.integer("--threads", 2, 1, 64));
  return s;
}

// ---- output helpers

void plant_json(Json& j, const pv::AxisPlantDef& p) {
  j.begin_object("plant");
  j.value("mass_kg", p.mass_kg).value("damping_n_s_per_m", p.damping_n_s_per_m);
  j.value("coulomb_n", p.coulomb_n).value("quantum_m", p.quantum_m);
  j.value("current_lag_s", p.current_lag_s);
  if (p.hand.active) {
    j.begin_object("hand");
    j.value("mass_kg", p.hand.mass_kg).value("stiffness_n_per_m", p.hand.stiffness_n_per_m);
    j.value("damping_n_s_per_m", p.hand.damping_n_s_per_m).value("target_m", p.hand.target_m);
    j.end_object();
  }
  j.end_object();
}

void render_json(Json& j, const pv::RenderDef& r) {
  j.begin_object("render");
  j.value("period_s", r.period_s).value("wall_damping_n_s_per_m", r.damping_n_s_per_m);
  j.value("delay_samples", r.delay_samples).value("mode", pv::to_string(r.mode));
  j.value("estimator", pv::to_string(r.estimator.kind));
  if (r.estimator.kind == pv::EstimatorKind::low_pass) j.value("cutoff_hz", r.estimator.cutoff_hz);
  if (r.estimator.kind == pv::EstimatorKind::window_difference)
    j.value("window", r.estimator.window);
  j.value("pc", r.pc.enabled);
  if (r.pc.enabled) {
    j.value("pc_observer", engine::to_string(r.pc.observer));
    j.value("pc_max_damping_n_s_per_m", r.pc.max_damping_n_s_per_m);
  }
  j.end_object();
}

// every n-th point, so a plot has at most about 4000
Series thin(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
            Rgb colour, bool dashed = false) {
  Series s{label, {}, {}, colour, dashed};
  const std::size_t step = std::max<std::size_t>(1, x.size() / 4000);
  for (std::size_t i = 0; i < x.size(); i += step) {
    s.x.push_back(x[i]);
    s.y.push_back(y[i]);
  }
  return s;
}

std::filesystem::path prepare(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw UsageError("--out: cannot create '" + dir + "': " + ec.message());
  return std::filesystem::path(dir);
}

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

// ---- the PC demo: a one-sided wall at three times the Colgate bound, hit at 2 cm/s

struct PcDemo {
  double k = 0.0;
  pv::ContactRun off, on;
};

double late_amplitude(const pv::ContactRun& r, double from) {
  double a = 0.0;
  for (std::size_t i = 0; i < r.t.size(); ++i)
    if (r.t[i] >= from * r.duration_s) a = std::max(a, std::abs(r.x[i] - r.equilibrium_m));
  return a;
}

PcDemo pc_demo(const Setup& s, const pv::TheoryBounds& tb) {
  PcDemo d;
  d.k = 3.0 * (tb.colgate_n_per_m > 0.0 ? tb.colgate_n_per_m : tb.two_b_over_t_n_per_m);
  pv::RenderDef r = s.render;
  r.mode = pv::ContactMode::wall;
  r.stiffness_n_per_m = d.k;
  pv::ContactRunDef run = s.run;
  run.perturbation_rel = -1.0;  // at the surface
  run.initial_velocity_m_per_s = -kImpactSpeed;
  run.record = true;
  r.pc.enabled = false;
  d.off = pv::run_contact(s.plant, r, run);
  r.pc.enabled = true;
  d.on = pv::run_contact(s.plant, r, run);
  return d;
}

void pc_json(Json& j, const char* key, const pv::ContactRun& r, bool with_observer) {
  j.begin_object(key);
  j.value("regime", pv::to_string(r.regime)).value("growth_per_s", r.growth_per_s);
  j.value("contact_lost", r.contact_lost);
  j.value("amplitude_first_second_m", [&] {
    double a = 0.0;
    for (std::size_t i = 0; i < r.t.size() && r.t[i] < 1.0; ++i)
      a = std::max(a, std::abs(r.x[i] - r.equilibrium_m));
    return a;
  }());
  j.value("amplitude_last_tenth_m", late_amplitude(r, 0.9));
  j.value("true_energy_min_j", r.true_energy_min_j);
  if (with_observer) j.value("observed_energy_min_j", r.observed_energy_min_j);
  j.end_object();
}

void pc_files(const std::filesystem::path& d, const PcDemo& pc) {
  const auto dev = [](const pv::ContactRun& r) {
    std::vector<double> y(r.x.size());
    for (std::size_t i = 0; i < y.size(); ++i) y[i] = 1e3 * (r.x[i] - r.equilibrium_m);
    return y;
  };
  plot::PlotDef p;
  p.title = "one-sided wall at 3x the Colgate bound, K = " + fmt("%.0f", pc.k) + " N/m";
  p.x_label = "t [s]";
  p.y_label = "x - x_eq [mm]";
  p.series.push_back(thin("without PC", pc.off.t, dev(pc.off), kRed));
  p.series.push_back(thin("with PC", pc.on.t, dev(pc.on), kBlue));
  plot::write_line_plot_png((d / "pc_demo.png").string(), p);
  plot::PlotDef e;
  e.title = "energy into the wall with PC (exact ZOH work, and the observer's)";
  e.x_label = "t [s]";
  e.y_label = "E [J]";
  e.series.push_back(thin("true", pc.on.t, pc.on.energy, kBlack));
  e.series.push_back(thin("observed", pc.on.t, pc.on.observed, kBlue, true));
  plot::write_line_plot_png((d / "pc_energy.png").string(), e);
}

// ---- one configuration of the 1-DOF bench

int run_one_dof(const Args& a, const Setup& s) {
  const pv::TheoryBounds tb = pv::theory_bounds(s.plant, s.render);
  const double exact = pv::exact_k_crit(s.plant, s.render);
  const double exact_passive = pv::exact_k_passive(s.plant, s.render);
  pv::SearchDef search;
  // with the controller on, walls may be stable and passive far beyond the bounds
  search.k_max_n_per_m = 100.0 * std::max({tb.two_b_over_t_n_per_m, exact, 1.0});
  const pv::Boundary stable = pv::find_k_stable(s.plant, s.render, s.run, search);
  const pv::Boundary passive = pv::find_k_passive(s.plant, s.render, search);
  // the growth either side of the measured boundary
  pv::ContactRunDef rec = s.run;
  rec.record = a.has("--out");
  pv::RenderDef r = s.render;
  r.stiffness_n_per_m = 0.9 * stable.k_n_per_m;
  const pv::ContactRun below = pv::run_contact(s.plant, r, rec);
  r.stiffness_n_per_m = 1.1 * stable.k_n_per_m;
  const pv::ContactRun above = pv::run_contact(s.plant, r, rec);
  PcDemo pc;
  if (s.render.pc.enabled) pc = pc_demo(s, tb);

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
  j.value("k_stable_vs_exact", exact > 0.0 ? stable.k_n_per_m / exact - 1.0 : 0.0);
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
  if (s.render.pc.enabled) {
    j.begin_object("pc_demo");
    j.value("k_n_per_m", pc.k).value("impact_speed_m_per_s", kImpactSpeed);
    pc_json(j, "without_pc", pc.off, false);
    pc_json(j, "with_pc", pc.on, true);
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
    if (s.render.pc.enabled) pc_files(d, pc);
  }
  if (a.has("--json")) {
    std::cout << j.str() << "\n";
    return 0;
  }
  std::printf("largest stable K   %10.2f N/m%s (exact linear boundary %.2f N/m, %+.3f %%)\n",
              stable.k_n_per_m, stable.capped ? " (capped)" : "", exact,
              exact > 0.0 ? 100.0 * (stable.k_n_per_m / exact - 1.0) : 0.0);
  std::printf("largest passive K  %10.2f N/m%s (Colgate-Schenkel condition %.2f N/m)\n",
              passive.k_n_per_m, passive.capped ? " (capped)" : "", exact_passive);
  std::printf("Colgate bound 2(b-|B|)/T %.2f, Gil (b+B)/(T/2+dT) %.2f N/m", tb.colgate_n_per_m,
              tb.gil_n_per_m);
  if (std::isfinite(tb.abbott_okamura_n_per_m))
    std::printf(", Abbott-Okamura min(2b/T, 2f_c/delta) %.2f N/m", tb.abbott_okamura_n_per_m);
  std::printf("\ngrowth at 0.9 / 1.1 x the boundary: %.4f / %.4f 1/s (%s / %s)\n",
              below.growth_per_s, above.growth_per_s, pv::to_string(below.regime),
              pv::to_string(above.regime));
  if (s.render.pc.enabled) {
    std::printf(
        "PC demo, wall at %.0f N/m hit at %.2f m/s: without PC %s (energy min %.3g J), with "
        "PC %s (observed min %.3g J, true min %.3g J)\n",
        pc.k, kImpactSpeed, pv::to_string(pc.off.regime), pc.off.true_energy_min_j,
        pv::to_string(pc.on.regime), pc.on.observed_energy_min_j, pc.on.true_energy_min_j);
  }
  return 0;
}

// ---- the simulated delta

device::DeviceModel device_model(const std::string& name) {
  const device::DeviceSpec spec = device::parse_device_spec(name, "--device");
  if (spec.kind != device::DeviceKind::sim) {
    throw UsageError(
        "--device: the bench needs a simulated device (sim, sim:MODEL.yaml or ideal), got '" +
        name + "'");
  }
  return device::device_model_of(spec);
}

// summary.json into --out, and the JSON on stdout with --json (true: it was printed)
bool emit_summary(const Args& a, const Json& j) {
  if (a.has("--out")) {
    const std::filesystem::path d = prepare(a.text("--out"));
    write_file_atomic((d / "summary.json").string(), j.str() + "\n");
  }
  if (!a.has("--json")) return false;
  std::cout << j.str() << "\n";
  return true;
}

std::vector<int> bench_axes(const Args& a) {
  const std::string axis = a.text("--axis", "x");
  if (axis == "all") return {0, 1, 2};
  if (axis == "x" || axis == "y" || axis == "z") return {axis[0] - 'x'};
  throw UsageError("--axis: expected x, y, z or all, got '" + axis + "'");
}

// the bench on the ideal device: the haptic loop against the exact boundary of the
// sampled 1-DOF plant it is
int run_ideal_device(const Args& a, const Setup& s) {
  if (a.has("--without")) throw UsageError("--without: the ideal device has no such parts");
  pv::IdealAxisDef def;
  def.rate_hz = 1.0 / s.render.period_s;
  def.wall_damping_n_s_per_m = s.render.damping_n_s_per_m;
  def.preload_n = a.number("--preload", def.preload_n, 1e-3, 1e3);
  def.duration_s = a.has("--duration") ? s.run.duration_s : def.duration_s;
  if (a.has("--mass")) def.device.mass_kg = s.plant.mass_kg;
  if (a.has("--damping")) def.device.damping_n_s_per_m = s.plant.damping_n_s_per_m;
  const std::vector<int> axes = bench_axes(a);
  std::vector<pv::IdealAxisResult> res(axes.size());
  for (std::size_t i = 0; i < axes.size(); ++i) {
    pv::IdealAxisDef d = def;
    d.axis = axes[i];
    res[i] = pv::find_ideal_k_stable(d);
  }
  std::size_t w = 0;
  for (std::size_t i = 0; i < res.size(); ++i)
    if (res[i].k_stable_max_n_per_m < res[w].k_stable_max_n_per_m) w = i;
  Json j;
  j.begin_object();
  j.value("k_stable_max_n_per_m", res[w].k_stable_max_n_per_m);
  j.value("colgate_bound_n_per_m", res[w].colgate_n_per_m);
  j.value("gil_bound_n_per_m", res[w].gil_n_per_m);
  j.value("exact_linear_k_crit_n_per_m", res[w].exact_n_per_m);
  j.value("measured_vs_exact", res[w].k_stable_max_n_per_m / res[w].exact_n_per_m - 1.0);
  j.value("device", "ideal").value("weakest_axis", std::string(1, char('x' + res[w].axis)));
  j.value("mass_kg", def.device.mass_kg).value("damping_n_s_per_m", def.device.damping_n_s_per_m);
  j.value("preload_n", def.preload_n).value("duration_s", def.duration_s);
  j.begin_array("axes");
  for (const pv::IdealAxisResult& r : res) {
    j.begin_object();
    j.value("axis", std::string(1, char('x' + r.axis)));
    j.value("k_stable_max_n_per_m", r.k_stable_max_n_per_m);
    j.value("exact_linear_k_crit_n_per_m", r.exact_n_per_m);
    j.value("runs", r.runs);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  if (emit_summary(a, j)) return 0;
  for (const pv::IdealAxisResult& r : res) {
    std::printf(
        "ideal device, axis %c: largest stable K through the haptic loop %.0f N/m; exact "
        "boundary of the sampled plant %.0f N/m (%+.1f %%); Colgate 2b/T %.0f N/m\n",
        'x' + r.axis, r.k_stable_max_n_per_m, r.exact_n_per_m,
        100.0 * (r.k_stable_max_n_per_m / r.exact_n_per_m - 1.0), r.colgate_n_per_m);
  }
  return 0;
}

int run_device(const Args& a, const Setup& s) {
  if (device::parse_device_spec(a.text("--device"), "--device").kind == device::DeviceKind::ideal) {
    return run_ideal_device(a, s);
  }
  const device::DeviceModel model = device_model(a.text("--device"));
  const std::vector<int> axes = bench_axes(a);
  pv::DeviceAxisDef def;
  def.rate_hz = 1.0 / s.render.period_s;
  def.wall_damping_n_s_per_m = s.render.damping_n_s_per_m;
  def.preload_n = a.number("--preload", def.preload_n, 1e-3, 1e3);
  def.duration_s = a.has("--duration") ? s.run.duration_s : def.duration_s;
  std::stringstream list(a.text("--without"));
  for (std::string w; std::getline(list, w, ',');) {
    if (w == "coulomb") {
      def.sim.plant.coulomb_nm = 0.0;
    } else if (w == "cable") {
      def.sim.plant.cable = false;
    } else if (w == "lag") {
      def.sim.plant.current_lag_s = 0.0;
    } else if (w == "encoders") {
      def.sim.quantize_encoders = false;
    } else if (!w.empty()) {
      throw UsageError("--without: expected coulomb, cable, lag or encoders, got '" + w + "'");
    }
  }
  const std::vector<pv::DeviceAxisResult> res =
      pv::find_device_k_stable_axes(model, def, axes, s.threads);
  Json j;
  j.begin_object();
  // the headline keys: the weakest axis
  std::size_t w = 0;
  for (std::size_t i = 0; i < res.size(); ++i)
    if (res[i].k_stable_max_n_per_m < res[w].k_stable_max_n_per_m) w = i;
  pv::DeviceAxisDef dw = def;
  dw.axis = res[w].axis;
  const bool lag = def.sim.plant.current_lag_s > 0.0;
  const pv::AxisPlantDef p1 = pv::device_plant_1dof(model, dw, lag);
  const pv::Boundary passive = pv::find_k_passive(p1, pv::device_render_1dof(dw));
  j.value("k_stable_max_n_per_m", res[w].k_stable_max_n_per_m);
  j.value("k_passive_max_n_per_m", passive.k_n_per_m);
  j.value("colgate_bound_n_per_m", res[w].colgate_n_per_m);
  j.value("gil_bound_n_per_m", res[w].gil_n_per_m);
  j.value("exact_linear_k_crit_n_per_m",
          lag ? res[w].predicted_lag_n_per_m : res[w].predicted_n_per_m);
  j.value("device", a.text("--device"))
      .value("weakest_axis", std::string(1, char('x' + res[w].axis)));
  j.value("preload_n", def.preload_n).value("duration_s", def.duration_s);
  j.begin_array("axes");
  for (const pv::DeviceAxisResult& r : res) {
    j.begin_object();
    j.value("axis", std::string(1, char('x' + r.axis)));
    j.value("m_eff_kg", r.eff.mass_kg).value("m_eff_links_only_kg", r.eff.links_mass_kg);
    j.value("b_eff_n_s_per_m", r.eff.damping_n_s_per_m);
    j.value("k_stable_max_n_per_m", r.k_stable_max_n_per_m);
    j.value("predicted_1dof_n_per_m", r.predicted_n_per_m);
    j.value("predicted_1dof_with_lag_n_per_m", r.predicted_lag_n_per_m);
    j.value("predicted_1dof_nonlinear_n_per_m", r.predicted_nonlinear_n_per_m);
    j.value("measured_vs_predicted", r.k_stable_max_n_per_m / r.predicted_n_per_m - 1.0);
    j.value("measured_vs_predicted_with_lag",
            r.k_stable_max_n_per_m / r.predicted_lag_n_per_m - 1.0);
    j.value("colgate_bound_n_per_m", r.colgate_n_per_m).value("gil_bound_n_per_m", r.gil_n_per_m);
    j.value("runs", r.runs);
    j.end_object();
  }
  j.end_array();
  j.end_object();
  if (emit_summary(a, j)) return 0;
  for (const pv::DeviceAxisResult& r : res) {
    std::printf(
        "axis %c: m_eff %.3f kg, b_eff %.3f N s/m; largest stable K on the device %.0f N/m; "
        "1-DOF prediction %.0f N/m (%+.1f %%), with the current lag %.0f N/m (%+.1f %%)\n",
        'x' + r.axis, r.eff.mass_kg, r.eff.damping_n_s_per_m, r.k_stable_max_n_per_m,
        r.predicted_n_per_m, 100.0 * (r.k_stable_max_n_per_m / r.predicted_n_per_m - 1.0),
        r.predicted_lag_n_per_m, 100.0 * (r.k_stable_max_n_per_m / r.predicted_lag_n_per_m - 1.0));
  }
  return 0;
}

// ---- the maps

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

// the scene's walls, each on the scene's (simulated) device along its normal, at the
// scene's haptic rate and the wall's damping: the largest stable K against the wall's K
int run_scene(const Args& a, const Setup& s) {
  const engine::SceneModel scene = engine::load_scene(a.text("--scene"));
  const device::DeviceModel model = device_model(a.text("--device", scene.def.device));
  if (scene.def.walls.empty()) throw UsageError("--scene: the scene has no walls");
  Json j;
  j.begin_object();
  j.value("scene", a.text("--scene")).value("device", a.text("--device", scene.def.device));
  j.begin_array("walls");
  bool all_stable = true;
  double weakest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < scene.def.walls.size(); ++i) {
    const engine::WallDef& w = scene.def.walls[i];
    // the wall's normal in the device frame must be one of its axes
    const Eigen::Vector3d n_D = scene.def.workspace.rotation.transpose() * w.normal.normalized();
    int axis = 0;
    n_D.cwiseAbs().maxCoeff(&axis);
    if (std::abs(std::abs(n_D[axis]) - 1.0) > 1e-6) {
      throw UsageError("--scene: wall " + std::to_string(i) +
                       "'s normal is not along an axis of the device frame");
    }
    pv::DeviceAxisDef def;
    def.axis = axis;
    def.rate_hz = scene.def.run.haptic_rate_hz;
    def.wall_damping_n_s_per_m = w.material.damping_n_s_per_m;
    def.preload_n = a.number("--preload", def.preload_n, 1e-3, 1e3);
    def.duration_s = a.has("--duration") ? s.run.duration_s : def.duration_s;
    const pv::DeviceAxisResult r = pv::find_device_k_stable_axes(model, def, {axis}, s.threads)[0];
    const double K = w.material.stiffness_n_per_m;
    const bool stable = K < r.k_stable_max_n_per_m;
    all_stable = all_stable && stable;
    weakest = std::min(weakest, r.k_stable_max_n_per_m);
    j.begin_object();
    j.value("wall", static_cast<int>(i)).value("axis", std::string(1, char('x' + axis)));
    j.value("stiffness_n_per_m", K).value("damping_n_s_per_m", def.wall_damping_n_s_per_m);
    j.value("k_stable_max_n_per_m", r.k_stable_max_n_per_m);
    j.value("exact_linear_k_crit_n_per_m", r.predicted_lag_n_per_m);
    j.value("colgate_bound_n_per_m", r.colgate_n_per_m);
    j.value("stable", stable);
    j.end_object();
    if (!a.has("--json")) {
      std::printf(
          "wall %zu (normal along device %c, B = %.2f N s/m): K = %.0f N/m, largest stable "
          "K on the device %.0f N/m: %s\n",
          i, 'x' + axis, def.wall_damping_n_s_per_m, K, r.k_stable_max_n_per_m,
          stable ? "stable" : "NOT stable");
    }
  }
  j.end_array();
  j.value("k_stable_max_n_per_m", weakest).value("all_stable", all_stable);
  j.end_object();
  emit_summary(a, j);
  return all_stable ? 0 : 1;
}

}  // namespace

int run_passivity_command(const std::vector<std::string>& argv) {
  const Args a("passivity", argv, flag_specs(), 1);
  if (a.help()) {
    std::cout << a.usage(kSummary);
    return 0;
  }
  const bool sweep = !a.positional().empty() && a.positional()[0] == "sweep";
  if (!a.positional().empty() && !sweep)
    throw UsageError("passivity: unknown subcommand '" + a.positional()[0] + "' (expected sweep)");
  try {
    const bool device = a.has("--device") || a.has("--scene");
    if (device && sweep) throw UsageError("passivity sweep: --device is not supported");
    const Setup s = parse_setup(a, !device);
    // the folder before the runs: new, empty, or --force (its earlier files replaced)
    if (a.has("--out"))
      prepare_out_dir(a, "", {"*.png", "*.svg", "*.csv", "summary.json", "sweep.json"});
    if (a.has("--scene")) return run_scene(a, s);
    if (device) return run_device(a, s);
    return sweep ? run_sweep(a, s) : run_one_dof(a, s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("passivity: ") + e.what());
  }
}

}  // namespace hapto::cli
