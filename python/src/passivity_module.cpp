// passivity_module.cpp: hapto.passivity.boundary(), one configuration of the 1-DOF
// virtual-wall bench with the keys of `hapto passivity --json` (cli/passivity/one_dof.cpp):
// the largest stable and passive K beside the bounds and the exact boundary, computed by
// the same lab::passivity::run_one_dof.
#include <algorithm>
#include <cmath>

#include "bindings.hpp"
#include "hapto/lab/passivity_one_dof.hpp"
#include "hapto/lab/passivity_sweep.hpp"
#include "interruptible.hpp"

namespace hapto::python {

namespace {

namespace pv = lab::passivity;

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

// the flags of `hapto passivity` as keyword arguments, with the CLI's ranges and defaults;
// where names the function in every message
Setup make_setup(const char* where, py::handle mass, py::handle damping, py::handle period,
                 py::handle wall_damping, py::handle delay, py::handle coulomb, py::handle quantum,
                 py::handle mode, py::handle pc, py::handle lag, py::handle estimator,
                 py::handle duration, py::handle push, py::handle hand, py::handle hand_target,
                 py::handle pc_max_damping, py::handle pc_observer) {
  Setup s;
  s.plant.mass_kg = number_arg(mass, where, "mass", 1e-6, 1e4);
  s.plant.damping_n_s_per_m = number_arg(damping, where, "damping", 0.0, 1e6);
  s.plant.coulomb_n = number_arg(coulomb, where, "coulomb", 0.0, 1e4);
  s.plant.quantum_m = number_arg(quantum, where, "quantum", 0.0, 1.0);
  s.plant.current_lag_s = number_arg(lag, where, "lag", 0.0, 1.0);
  if (!hand.is_none()) {
    const Poses h = as_poses(hand, "hand (mass, stiffness, damping)");
    if (!h.single) throw py::value_error(std::string(where) + ": hand: expected 3 numbers");
    for (int k = 0; k < 3; ++k) {
      if (!(h.data()[k] >= 0.0 && h.data()[k] <= 1e6))
        throw py::value_error(std::string(where) + ": hand: expected 0 <= each <= 1e6");
    }
    s.plant.hand.active = true;
    s.plant.hand.mass_kg = h.data()[0];
    s.plant.hand.stiffness_n_per_m = h.data()[1];
    s.plant.hand.damping_n_s_per_m = h.data()[2];
    s.plant.hand.target_m = number_arg(hand_target, where, "hand_target", -10.0, 10.0);
  }
  s.render.period_s = number_arg(period, where, "period", 1e-6, 1.0);
  s.render.damping_n_s_per_m = number_arg(wall_damping, where, "wall_damping", -1e6, 1e6);
  s.render.delay_samples = static_cast<int>(integer_arg(delay, where, "delay", 0, 1000));
  const std::string m = text_arg(mode, where, "mode");
  if (m != "bilateral" && m != "wall") {
    throw py::value_error(std::string(where) + ": mode: expected bilateral or wall, got '" + m +
                          "'");
  }
  s.render.mode = m == "wall" ? pv::ContactMode::wall : pv::ContactMode::bilateral;
  // std::invalid_argument (a ValueError) naming the estimator
  s.render.estimator = pv::parse_estimator(text_arg(estimator, where, "estimator"),
                                           std::string(where) + ": estimator");
  if (!py::isinstance<py::bool_>(pc)) {
    throw py::type_error(std::string(where) + ": pc: expected True or False");
  }
  s.render.pc.enabled = py::cast<bool>(pc);
  const std::string obs = text_arg(pc_observer, where, "pc_observer");
  if (obs != "zoh" && obs != "classic") {
    throw py::value_error(std::string(where) + ": pc_observer: expected zoh or classic, got '" +
                          obs + "'");
  }
  s.render.pc.observer = obs == "zoh" ? engine::PassivityObserver::zero_order_hold
                                      : engine::PassivityObserver::classic;
  const double m_total = pv::linear_part(s.plant).mass_kg;
  s.render.pc.max_damping_n_s_per_m =
      pc_max_damping.is_none() ? 0.5 * m_total / s.render.period_s
                               : number_arg(pc_max_damping, where, "pc_max_damping", 0.0, 1e12);
  s.run.duration_s = number_arg(duration, where, "duration", 1e-3, 86400.0);
  s.run.push_n = number_arg(push, where, "push", 0.0, 1e4);
  return s;
}

py::dict boundary(py::handle mass, py::handle damping, py::handle period, py::handle wall_damping,
                  py::handle delay, py::handle coulomb, py::handle quantum, py::handle mode,
                  py::handle pc, py::handle lag, py::handle estimator, py::handle duration,
                  py::handle push, py::handle hand, py::handle hand_target,
                  py::handle pc_max_damping, py::handle pc_observer) {
  const Setup s = make_setup("passivity.boundary", mass, damping, period, wall_damping, delay,
                             coulomb, quantum, mode, pc, lag, estimator, duration, push, hand,
                             hand_target, pc_max_damping, pc_observer);
  // std::invalid_argument (a ValueError) naming a field it refuses; Ctrl-C stops it
  const pv::OneDofResult r =
      interruptible([s] { return pv::run_one_dof(s.plant, s.render, s.run); });
  return to_dict(s, r);
}

// hapto.passivity.sweep: `hapto passivity sweep`'s map (cli/passivity/sweep.cpp) as arrays:
// the setup's keyword arguments are boundary()'s, with its defaults
py::dict sweep(py::handle map_name, py::handle k_count, py::handle b_count, py::handle b_min,
               py::handle b_max, py::handle max_delay, py::handle k_max, py::handle threads,
               const py::kwargs& kw) {
  constexpr const char* where = "passivity.sweep";
  // boundary()'s arguments and defaults, by name
  py::dict a;
  a["period"] = 1e-3;
  a["wall_damping"] = 0.0;
  a["delay"] = 0;
  a["coulomb"] = 0.0;
  a["quantum"] = 0.0;
  a["mode"] = "bilateral";
  a["pc"] = false;
  a["lag"] = 0.0;
  a["estimator"] = "backward";
  a["duration"] = 20.0;
  a["push"] = 1.0;
  a["hand"] = py::none();
  a["hand_target"] = 0.0;
  a["pc_max_damping"] = py::none();
  a["pc_observer"] = "zoh";
  for (const auto& [k, v] : kw) {
    const std::string key = py::cast<std::string>(k);
    if (key != "mass" && key != "damping" && !a.contains(k))
      throw py::type_error(std::string(where) + ": unexpected keyword argument '" + key + "'");
    a[k] = v;
  }
  for (const char* need : {"mass", "damping"})
    if (!kw.contains(need))
      throw py::type_error(std::string(where) + ": missing keyword argument '" + need + "'");
  const Setup s = make_setup(where, a["mass"], a["damping"], a["period"], a["wall_damping"],
                             a["delay"], a["coulomb"], a["quantum"], a["mode"], a["pc"], a["lag"],
                             a["estimator"], a["duration"], a["push"], a["hand"], a["hand_target"],
                             a["pc_max_damping"], a["pc_observer"]);
  const std::string which = text_arg(map_name, where, "map");
  if (which != "k_delay" && which != "k_b")
    throw py::value_error(std::string(where) + ": map: expected k_delay or k_b, got '" + which +
                          "'");
  pv::MapDef map;  // the CLI's ranges and defaults
  map.k_count = static_cast<int>(integer_arg(k_count, where, "k_count", 1, 10000));
  map.b_count = static_cast<int>(integer_arg(b_count, where, "b_count", 1, 10000));
  map.b_min_n_s_per_m = number_arg(b_min, where, "b_min", 0.0, 1e6);
  map.b_max_n_s_per_m = b_max.is_none() ? 2.0 * s.plant.damping_n_s_per_m
                                        : number_arg(b_max, where, "b_max", 0.0, 1e6);
  map.max_delay = static_cast<int>(integer_arg(max_delay, where, "max_delay", 0, 1000));
  map.k_max_n_per_m = number_arg(k_max, where, "k_max", 0.0, 1e12);
  map.threads = static_cast<int>(integer_arg(threads, where, "threads", 1, 256));
  const bool kd = which == "k_delay";
  const pv::StabilityMap m = interruptible([s, map, kd] {
    return kd ? pv::sweep_k_delay(s.plant, s.render, s.run, map)
              : pv::sweep_k_b(s.plant, s.render, s.run, map);
  });
  const auto vec = [](const std::vector<double>& v) {
    py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
  };
  const py::ssize_t rows = static_cast<py::ssize_t>(m.y.size());
  const py::ssize_t cols = static_cast<py::ssize_t>(m.k.size());
  py::array_t<double> growth({rows, cols});
  py::array_t<bool> stable({rows, cols});
  for (std::size_t c = 0; c < m.growth.size(); ++c) {
    growth.mutable_data()[c] = m.growth[c];
    stable.mutable_data()[c] = m.stable[c] != 0;
  }
  py::dict d;
  d["map"] = which;
  d["row_label"] = m.y_label;
  using Column = std::vector<double> pv::StabilityMap::*;
  for (const auto& [key, column] :
       {std::pair<const char*, Column>{"row_values", &pv::StabilityMap::y},
        {"k_n_per_m", &pv::StabilityMap::k},
        {"growth_per_s", nullptr},
        {"k_stable_max_n_per_m", &pv::StabilityMap::boundary},
        {"exact_linear_k_crit_n_per_m", &pv::StabilityMap::exact},
        {"exact_linear_k_passive_n_per_m", &pv::StabilityMap::exact_passive},
        {"colgate_bound_n_per_m", &pv::StabilityMap::colgate},
        {"gil_bound_n_per_m", &pv::StabilityMap::gil}}) {
    if (column) {
      d[key] = vec(m.*column);
    } else {
      d["growth_per_s"] = growth;
      d["stable"] = stable;
    }
  }
  d["runs"] = m.runs;
  d["seconds"] = m.seconds;
  return d;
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
  m.def("sweep", &sweep, py::kw_only(), py::arg("map") = "k_delay", py::arg("k_count") = 20,
        py::arg("b_count") = 20, py::arg("b_min") = 0.0, py::arg("b_max") = py::none(),
        py::arg("max_delay") = 5, py::arg("k_max") = 0.0, py::arg("threads") = 2,
        "the K-delay (map='k_delay') or K-B (map='k_b') stability map of `hapto passivity "
        "sweep`: growth_per_s and stable of shape (rows, K cells) over the axes row_values "
        "and k_n_per_m, each row's measured and exact boundaries and bounds; the setup is "
        "boundary()'s keyword arguments (mass= and damping= required)");
}

}  // namespace hapto::python
