// passivity_setup.cpp: the flags of `hapto passivity`, the Setup they make, and the output
// helpers the modes share (the plant and render JSON, thinned plot series, summary.json).
#include "cli/passivity/passivity_setup.hpp"

#include <algorithm>
#include <cstdio>
#include <iostream>
#include <stdexcept>

#include "cli/report_files.hpp"
#include "hapto/lab/passivity_one_dof.hpp"

namespace hapto::cli::passivity {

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

const char* const kSummary =
    "Measures, for a 1-DOF plant against the engine's wall (or the simulated delta with\n"
    "--device), the largest stable K (envelope growth of contact runs, bisection) and the\n"
    "largest passive K (energy of imposed motions up to Nyquist), beside the Colgate-Schenkel,\n"
    "Gil and Abbott-Okamura bounds and the exact discrete-time boundary (docs/passivity.md).\n"
    "`hapto passivity sweep` writes the K-B and K-delay stability maps.";

pv::EstimatorDef parse_estimator(const std::string& s) {
  try {
    return pv::parse_estimator(s, "--estimator");
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
}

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

Series thin(const std::string& label, const std::vector<double>& x, const std::vector<double>& y,
            Rgb colour, bool dashed) {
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

bool emit_summary(const Args& a, const Json& j) {
  if (a.has("--out")) {
    const std::filesystem::path d = prepare(a.text("--out"));
    write_file_atomic((d / "summary.json").string(), j.str() + "\n");
  }
  if (!a.has("--json")) return false;
  std::cout << j.str() << "\n";
  return true;
}

}  // namespace hapto::cli::passivity
