// passivity_ideal.cpp: contact runs of the haptic loop on the ideal device.
#include "hapto/lab/passivity_ideal.hpp"

#include <cmath>
#include <stdexcept>

#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/lab/passivity_exact.hpp"
#include "hapto/lab/passivity_search.hpp"

namespace hapto::lab::passivity {

void check(const IdealAxisDef& d) {
  const auto require = [](bool ok, const char* what) {
    if (!ok) throw std::invalid_argument(std::string("IdealAxisDef.") + what);
  };
  require(d.axis >= 0 && d.axis <= 2, "axis must be 0, 1 or 2");
  require(d.rate_hz >= 500.0 && d.rate_hz <= 4000.0, "rate_hz must be within 500 .. 4000");
  require(d.wall_damping_n_s_per_m >= 0.0, "wall_damping_n_s_per_m must be >= 0");
  require(d.preload_n > 0.0, "preload_n must be positive");
  require(d.hand_stiffness_n_per_m > 0.0, "hand_stiffness_n_per_m must be positive");
  require(d.perturbation_rel > 0.0, "perturbation_rel must be positive");
  require(d.duration_s > 0.0, "duration_s must be positive");
  device::check(d.device);
}

AxisPlantDef ideal_plant_1dof(const IdealAxisDef& def) {
  check(def);
  AxisPlantDef p;
  p.mass_kg = def.device.mass_kg;
  p.damping_n_s_per_m = def.device.damping_n_s_per_m;
  p.hand.active = true;  // the pressing spring, massless and undamped
  p.hand.mass_kg = 0.0;
  p.hand.damping_n_s_per_m = 0.0;
  p.hand.stiffness_n_per_m = def.hand_stiffness_n_per_m;
  p.hand.target_m = -def.preload_n / def.hand_stiffness_n_per_m;  // inside the wall
  return p;
}

RenderDef ideal_render_1dof(const IdealAxisDef& def) {
  RenderDef r;
  r.period_s = 1.0 / def.rate_hz;
  r.damping_n_s_per_m = def.wall_damping_n_s_per_m;
  return r;
}

DeviceRun run_ideal_axis(const IdealAxisDef& def, double K) {
  check(def);
  if (!(K > 0.0) || !std::isfinite(K)) {
    throw std::invalid_argument("run_ideal_axis: K must be positive");
  }
  const Eigen::Vector3d c = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Unit(def.axis);
  const double kp = def.hand_stiffness_n_per_m, depth_eq = def.preload_n / (K + kp);
  const double T = 1.0 / def.rate_hz;

  // the device, pressed into the wall by the hand spring, started deeper than rest
  device::IdealDeviceDef dd = def.device;
  dd.virtual_time = true;
  dd.rate_hz = def.rate_hz;
  dd.start_position = c - n * depth_eq * (1.0 + def.perturbation_rel);
  dd.max_force_n = 1e6;  // the bench measures the wall, not the clip
  device::IdealDevice dev(dd);
  dev.open();
  dev.set_hand(pressing_hand(c - n * (def.preload_n / kp), kp));
  const engine::HapticWorld world = one_wall(c, n, K, def.wall_damping_n_s_per_m);
  engine::HapticLoopDef ld = bench_loop_def(def.rate_hz, def.passivity);
  ld.max_force_n = dd.max_force_n;  // the bench measures the wall, not the clip
  engine::HapticLoop loop(dev, world, ld);

  const double omega = std::sqrt((K + kp) / dd.mass_kg);
  const double v_ref = depth_eq * def.perturbation_rel * omega;
  const auto velocity_along_axis = [&] { return dev.velocity().dot(n); };
  return watch_contact_run(loop, velocity_along_axis, c, n, T, def.duration_s, v_ref, 1e-8 * v_ref,
                           K);
}

IdealAxisResult find_ideal_k_stable(const IdealAxisDef& def, double rel_tol) {
  check(def);
  IdealAxisResult r;
  r.axis = def.axis;
  const AxisPlantDef plant = ideal_plant_1dof(def);
  const RenderDef render = ideal_render_1dof(def);
  r.exact_n_per_m = exact_k_crit(plant, render);
  const TheoryBounds tb = theory_bounds(plant, render);
  r.colgate_n_per_m = tb.colgate_n_per_m;
  r.gil_n_per_m = tb.gil_n_per_m;
  SearchDef s;
  s.rel_tol = rel_tol;
  s.k_max_n_per_m = 1e7;
  const Boundary b =
      bisect_k(r.exact_n_per_m, s, [&](double K) { return run_ideal_axis(def, K).stable; });
  r.k_stable_max_n_per_m = b.k_n_per_m;
  r.runs = b.runs;
  return r;
}

}  // namespace hapto::lab::passivity
