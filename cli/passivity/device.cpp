// device.cpp: `hapto passivity --device NAME`: the largest stable K through the haptic
// loop on the ideal device (against the exact boundary of its sampled 1-DOF plant) or on
// the simulated delta (against the 1-DOF prediction from each axis' effective dynamics).
#include <cstdio>
#include <sstream>

#include "cli/passivity/passivity_modes.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/lab/passivity_device.hpp"
#include "hapto/lab/passivity_ideal.hpp"

namespace hapto::cli::passivity {

device::DeviceModel device_model(const std::string& name) {
  const device::DeviceSpec spec = device::parse_device_spec(name, "--device");
  if (spec.kind != device::DeviceKind::sim) {
    throw UsageError(
        "--device: the bench needs a simulated device (sim, sim:MODEL.yaml or ideal), got '" +
        name + "'");
  }
  return device::device_model_of(spec);
}

namespace {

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

}  // namespace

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

}  // namespace hapto::cli::passivity
