// passivity_module.cpp: hapto.passivity.boundary(), one configuration of the 1-DOF
// virtual-wall bench with the keys of `hapto passivity --json` (cli/passivity/one_dof.cpp):
// the largest stable and passive K beside the bounds and the exact boundary, computed by
// the same lab::passivity::run_one_dof.
#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "hapto/lab/passivity_one_dof.hpp"

namespace hapto::python {

namespace {

namespace pv = lab::passivity;
constexpr const char* kWhere = "passivity.boundary";

struct Setup {
  pv::AxisPlantDef plant;
  pv::RenderDef render;
  pv::ContactRunDef run;
};

py::dict pc_run(const pv::ContactRun& r, bool with_observer) {
  py::dict d;
  d["regime"] = pv::to_string(r.regime);
  d["growth_per_s"] = r.growth_per_s;
  d["contact_lost"] = r.contact_lost;
  d["amplitude_first_second_m"] = pv::amplitude_first_second_m(r);
  d["amplitude_last_tenth_m"] = pv::amplitude_last_tenth_m(r);
  d["true_energy_min_j"] = r.true_energy_min_j;
  if (with_observer) d["observed_energy_min_j"] = r.observed_energy_min_j;
  return d;
}

py::dict to_dict(const Setup& s, const pv::OneDofResult& r) {
  py::dict j;
  j["k_stable_max_n_per_m"] = r.stable.k_n_per_m;
  j["k_stable_capped"] = r.stable.capped;
  j["k_passive_max_n_per_m"] = r.passive.k_n_per_m;
  j["k_passive_capped"] = r.passive.capped;
  j["colgate_bound_n_per_m"] = r.bounds.colgate_n_per_m;
  j["gil_bound_n_per_m"] = r.bounds.gil_n_per_m;
  if (std::isfinite(r.bounds.abbott_okamura_n_per_m)) {
    j["abbott_okamura_bound_n_per_m"] = r.bounds.abbott_okamura_n_per_m;
    j["two_fc_over_delta_n_per_m"] = r.bounds.two_fc_over_delta_n_per_m;
  }
  j["two_b_over_t_n_per_m"] = r.bounds.two_b_over_t_n_per_m;
  j["exact_linear_k_crit_n_per_m"] = r.exact_k_crit_n_per_m;
  j["exact_linear_k_passive_n_per_m"] = r.exact_k_passive_n_per_m;
  j["k_stable_vs_exact"] = r.k_stable_vs_exact;
  j["growth_at_0_9_k_stable_per_s"] = r.below.growth_per_s;
  j["growth_at_1_1_k_stable_per_s"] = r.above.growth_per_s;
  j["regime_at_0_9_k_stable"] = pv::to_string(r.below.regime);
  j["regime_at_1_1_k_stable"] = pv::to_string(r.above.regime);
  j["stable_runs"] = r.stable.runs;
  j["passive_runs"] = r.passive.runs;
  const pv::AxisPlantDef& p = s.plant;
  py::dict plant;
  plant["mass_kg"] = p.mass_kg;
  plant["damping_n_s_per_m"] = p.damping_n_s_per_m;
  plant["coulomb_n"] = p.coulomb_n;
  plant["quantum_m"] = p.quantum_m;
  plant["current_lag_s"] = p.current_lag_s;
  if (p.hand.active) {
    py::dict h;
    h["mass_kg"] = p.hand.mass_kg;
    h["stiffness_n_per_m"] = p.hand.stiffness_n_per_m;
    h["damping_n_s_per_m"] = p.hand.damping_n_s_per_m;
    h["target_m"] = p.hand.target_m;
    plant["hand"] = h;
  }
  j["plant"] = plant;
  const pv::RenderDef& rd = s.render;
  py::dict render;
  render["period_s"] = rd.period_s;
  render["wall_damping_n_s_per_m"] = rd.damping_n_s_per_m;
  render["delay_samples"] = rd.delay_samples;
  render["mode"] = pv::to_string(rd.mode);
  render["estimator"] = pv::to_string(rd.estimator.kind);
  if (rd.estimator.kind == pv::EstimatorKind::low_pass)
    render["cutoff_hz"] = rd.estimator.cutoff_hz;
  if (rd.estimator.kind == pv::EstimatorKind::window_difference)
    render["window"] = rd.estimator.window;
  render["pc"] = rd.pc.enabled;
  if (rd.pc.enabled) {
    render["pc_observer"] = engine::to_string(rd.pc.observer);
    render["pc_max_damping_n_s_per_m"] = rd.pc.max_damping_n_s_per_m;
  }
  j["render"] = render;
  py::dict run;
  run["duration_s"] = s.run.duration_s;
  run["perturbation_m"] = s.run.perturbation_m;
  run["perturbation_rel"] = s.run.perturbation_rel;
  run["push_n"] = s.run.push_n;
  j["run"] = run;
  if (r.pc_demo) {
    py::dict pc;
    pc["k_n_per_m"] = r.pc_k_n_per_m;
    pc["impact_speed_m_per_s"] = pv::kPcDemoImpactSpeed;
    pc["without_pc"] = pc_run(r.pc_off, false);
    pc["with_pc"] = pc_run(r.pc_on, true);
    j["pc_demo"] = pc;
  }
  return j;
}

// the flags of `hapto passivity` as keyword arguments, with the CLI's ranges and defaults
py::dict boundary(py::handle mass, py::handle damping, py::handle period, py::handle wall_damping,
                  py::handle delay, py::handle coulomb, py::handle quantum, py::handle mode,
                  py::handle pc, py::handle lag, py::handle estimator, py::handle duration,
                  py::handle push, py::handle hand, py::handle hand_target,
                  py::handle pc_max_damping, py::handle pc_observer) {
  Setup s;
  s.plant.mass_kg = number_arg(mass, kWhere, "mass", 1e-6, 1e4);
  s.plant.damping_n_s_per_m = number_arg(damping, kWhere, "damping", 0.0, 1e6);
  s.plant.coulomb_n = number_arg(coulomb, kWhere, "coulomb", 0.0, 1e4);
  s.plant.quantum_m = number_arg(quantum, kWhere, "quantum", 0.0, 1.0);
  s.plant.current_lag_s = number_arg(lag, kWhere, "lag", 0.0, 1.0);
  if (!hand.is_none()) {
    const Poses h = as_poses(hand, "hand (mass, stiffness, damping)");
    if (!h.single) throw py::value_error(std::string(kWhere) + ": hand: expected 3 numbers");
    for (int k = 0; k < 3; ++k) {
      if (!(h.data()[k] >= 0.0 && h.data()[k] <= 1e6))
        throw py::value_error(std::string(kWhere) + ": hand: expected 0 <= each <= 1e6");
    }
    s.plant.hand.active = true;
    s.plant.hand.mass_kg = h.data()[0];
    s.plant.hand.stiffness_n_per_m = h.data()[1];
    s.plant.hand.damping_n_s_per_m = h.data()[2];
    s.plant.hand.target_m = number_arg(hand_target, kWhere, "hand_target", -10.0, 10.0);
  }
  s.render.period_s = number_arg(period, kWhere, "period", 1e-6, 1.0);
  s.render.damping_n_s_per_m = number_arg(wall_damping, kWhere, "wall_damping", -1e6, 1e6);
  s.render.delay_samples = static_cast<int>(integer_arg(delay, kWhere, "delay", 0, 1000));
  const std::string m = text_arg(mode, kWhere, "mode");
  if (m != "bilateral" && m != "wall") {
    throw py::value_error(std::string(kWhere) + ": mode: expected bilateral or wall, got '" + m +
                          "'");
  }
  s.render.mode = m == "wall" ? pv::ContactMode::wall : pv::ContactMode::bilateral;
  // std::invalid_argument (a ValueError) naming the estimator
  s.render.estimator = pv::parse_estimator(text_arg(estimator, kWhere, "estimator"),
                                           std::string(kWhere) + ": estimator");
  if (!py::isinstance<py::bool_>(pc)) {
    throw py::type_error(std::string(kWhere) + ": pc: expected True or False");
  }
  s.render.pc.enabled = py::cast<bool>(pc);
  const std::string obs = text_arg(pc_observer, kWhere, "pc_observer");
  if (obs != "zoh" && obs != "classic") {
    throw py::value_error(std::string(kWhere) + ": pc_observer: expected zoh or classic, got '" +
                          obs + "'");
  }
  s.render.pc.observer = obs == "zoh" ? engine::PassivityObserver::zero_order_hold
                                      : engine::PassivityObserver::classic;
  const double m_total = pv::linear_part(s.plant).mass_kg;
  s.render.pc.max_damping_n_s_per_m =
      pc_max_damping.is_none() ? 0.5 * m_total / s.render.period_s
                               : number_arg(pc_max_damping, kWhere, "pc_max_damping", 0.0, 1e12);
  s.run.duration_s = number_arg(duration, kWhere, "duration", 1e-3, 86400.0);
  s.run.push_n = number_arg(push, kWhere, "push", 0.0, 1e4);
  pv::OneDofResult r;
  {
    py::gil_scoped_release nogil;
    // std::invalid_argument (a ValueError) naming a field it refuses
    r = pv::run_one_dof(s.plant, s.render, s.run);
  }
  return to_dict(s, r);
}

}  // namespace

void init_passivity(py::module_& m) {
  m.def("boundary", &boundary, py::kw_only(), py::arg("mass"), py::arg("damping"),
        py::arg("period") = 1e-3, py::arg("wall_damping") = 0.0, py::arg("delay") = 0,
        py::arg("coulomb") = 0.0, py::arg("quantum") = 0.0, py::arg("mode") = "bilateral",
        py::arg("pc") = false, py::arg("lag") = 0.0, py::arg("estimator") = "backward",
        py::arg("duration") = 20.0, py::arg("push") = 1.0, py::arg("hand") = py::none(),
        py::arg("hand_target") = 0.0, py::arg("pc_max_damping") = py::none(),
        py::arg("pc_observer") = "zoh",
        "the largest stable and passive wall K of a 1-DOF plant [kg, N s/m, s, N, m], beside "
        "the bounds and the exact boundary: the keys of `hapto passivity --json`");
}

}  // namespace hapto::python
