// passivity_device.cpp: walls on the simulated delta, and the 1-DOF prediction.
#include "hapto/lab/passivity_device.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <string>

#include <Eigen/LU>

#include "hapto/core/parallel_for.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/reference_dynamics.hpp"
#include "hapto/lab/passivity_exact.hpp"
#include "hapto/lab/passivity_sweep.hpp"

namespace hapto::lab::passivity {

namespace {

constexpr double kTwoPi = 6.283185307179586;

void check(const DeviceAxisDef& d) {
  if (d.axis < 0 || d.axis > 2) throw std::invalid_argument("DeviceAxisDef.axis must be 0, 1 or 2");
  if (!(d.rate_hz >= 500.0 && d.rate_hz <= 4000.0))
    throw std::invalid_argument("DeviceAxisDef.rate_hz must be within 500 .. 4000 Hz");
  if (!std::isfinite(d.wall_damping_n_s_per_m))
    throw std::invalid_argument("DeviceAxisDef.wall_damping_n_s_per_m must be finite");
  if (!(d.preload_n > 0.0) || !(d.preload_n <= 15.0))
    throw std::invalid_argument("DeviceAxisDef.preload_n must be within (0, 15] N");
  if (!(d.hand_stiffness_n_per_m > 0.0) || !std::isfinite(d.hand_stiffness_n_per_m))
    throw std::invalid_argument("DeviceAxisDef.hand_stiffness_n_per_m must be positive");
  if (!(d.perturbation_rel > 0.0) || !(d.perturbation_rel < 1.0))
    throw std::invalid_argument("DeviceAxisDef.perturbation_rel must be within (0, 1)");
  if (!(d.duration_s > 0.0) || !(d.duration_s <= 600.0))
    throw std::invalid_argument("DeviceAxisDef.duration_s must be within (0, 600] s");
}

Eigen::Vector3d centre_alpha(const device::DeviceModel& model) {
  const device::IkResult ik = device::inverse_kinematics(model.geometry, model.workspace.centre);
  if (ik.status != device::KinStatus::ok)
    throw std::invalid_argument("the workspace centre of '" + model.name + "' is unreachable");
  return ik.alpha;
}

}  // namespace

EffectiveDynamics effective_dynamics(const device::DeviceModel& model,
                                     const device::PlantDef& plant, const Eigen::Vector3d& p,
                                     const Eigen::Vector3d& u) {
  const device::IkResult ik = device::inverse_kinematics(model.geometry, p);
  device::ReferenceDynamics d;
  if (ik.status != device::KinStatus::ok || !device::reference_dynamics(model, ik.alpha, d))
    throw std::invalid_argument("effective_dynamics: the point is unreachable");
  const Eigen::Vector3d n = u.normalized();
  const double rotor =
      model.drive.rotor_inertia * model.drive.capstan_ratio * model.drive.capstan_ratio;
  Eigen::Matrix3d M = d.M;
  EffectiveDynamics e;
  e.links_mass_kg = 1.0 / n.dot(d.J * M.inverse() * d.J.transpose() * n);
  M.diagonal().array() += rotor;
  e.mass_kg = 1.0 / n.dot(d.J * M.inverse() * d.J.transpose() * n);
  e.damping_n_s_per_m = plant.viscous_nm_s_per_rad / n.dot(d.J * d.J.transpose() * n);
  // a handle speed v along u turns the joints at J^-1 u v
  const Eigen::Vector3d rates = d.J.inverse() * n;
  e.coulomb_n = plant.coulomb_nm * rates.lpNorm<1>();
  const double count = kTwoPi / (static_cast<double>(model.drive.encoder_counts_per_rev) *
                                 model.drive.capstan_ratio);
  e.quantum_m = count / rates.lpNorm<Eigen::Infinity>();
  return e;
}

AxisPlantDef device_plant_1dof(const device::DeviceModel& model, const DeviceAxisDef& def,
                               bool with_lag, bool nonlinear) {
  check(def);
  const EffectiveDynamics e = effective_dynamics(model, def.sim.plant, model.workspace.centre,
                                                 Eigen::Vector3d::Unit(def.axis));
  AxisPlantDef p;
  p.mass_kg = e.mass_kg;
  p.damping_n_s_per_m = e.damping_n_s_per_m;
  p.current_lag_s = with_lag ? def.sim.plant.current_lag_s : 0.0;
  p.hand.active = true;  // the pressing spring, massless and undamped
  p.hand.mass_kg = 0.0;
  p.hand.damping_n_s_per_m = 0.0;
  p.hand.stiffness_n_per_m = def.hand_stiffness_n_per_m;
  p.hand.target_m = -def.preload_n / def.hand_stiffness_n_per_m;  // inside the wall
  if (nonlinear) {
    p.coulomb_n = e.coulomb_n;
    p.quantum_m = def.sim.quantize_encoders ? e.quantum_m : 0.0;
  }
  return p;
}

ContactRunDef device_run_1dof(const DeviceAxisDef& def) {
  ContactRunDef run;
  run.duration_s = def.duration_s;
  run.perturbation_rel = def.perturbation_rel;
  run.push_n = 0.0;  // the hand spring presses
  return run;
}

RenderDef device_render_1dof(const DeviceAxisDef& def) {
  RenderDef r;
  r.period_s = 1.0 / def.rate_hz;
  r.damping_n_s_per_m = def.wall_damping_n_s_per_m;
  return r;
}

device::HandDef pressing_hand(const Eigen::Vector3d& target, double stiffness_n_per_m) {
  device::HandDef hand;
  hand.active = true;
  hand.mass_kg = 0.0;
  hand.damping_n_s_per_m = 0.0;
  hand.stiffness_n_per_m = stiffness_n_per_m;
  hand.target = [target](double, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = target;
    v.setZero();
  };
  return hand;
}

engine::HapticWorld one_wall(const Eigen::Vector3d& point, const Eigen::Vector3d& normal, double K,
                             double B) {
  engine::HapticWorldDef wd;
  engine::WallDef wall;
  wall.point = point;
  wall.normal = normal;
  wall.material.stiffness_n_per_m = K;
  wall.material.damping_n_s_per_m = B;
  wd.walls.push_back(wall);
  return engine::HapticWorld(std::move(wd));
}

engine::HapticLoopDef bench_loop_def(double rate_hz, const engine::PassivityControlDef& passivity) {
  engine::HapticLoopDef ld;
  ld.rate_hz = rate_hz;
  ld.force_ramp_s = 0.0;       // the run starts in contact
  ld.compute_budget_s = 10.0;  // virtual time: the host's stalls are not the device's
  ld.sched_fifo = false;
  ld.lock_memory = false;
  ld.passivity = passivity;
  return ld;
}

DeviceRun watch_contact_run(engine::HapticLoop& loop,
                            const std::function<double()>& velocity_along_axis,
                            const Eigen::Vector3d& c, const Eigen::Vector3d& n, double T,
                            double duration_s, double v_ref, double floor, double K) {
  DeviceRun out;
  out.k_n_per_m = K;
  EnvelopeTracker env;
  const long steps = std::lround(duration_s / T);
  long k = 0;
  for (; k < steps; ++k) {
    loop.tick();
    const double vn = velocity_along_axis();
    const double av = std::abs(vn);
    env.add(static_cast<double>(k) * T, vn);
    out.min_observed_energy_j =
        std::min(out.min_observed_energy_j, loop.state().passivity_energy_j);
    if ((loop.state().tool_W - c).dot(n) >= 0.0) out.contact_lost = true;
    if (!std::isfinite(vn) || av > 1e3 * v_ref || loop.counters().watchdog_events > 0) {
      out.diverged = true;
      break;
    }
    if (out.contact_lost) break;
    loop.device().advance(T);
  }
  out.growth_per_s = envelope_growth(env.t, env.a, static_cast<double>(k) * T, floor, out.peaks);
  if ((out.diverged || out.contact_lost) && !(out.growth_per_s > 0.0))
    out.growth_per_s = std::numeric_limits<double>::infinity();
  out.counters = loop.counters();
  out.stable = !out.diverged && !out.contact_lost && !(out.growth_per_s > 0.0);
  return out;
}

DeviceRun run_device_axis(const device::DeviceModel& model, const DeviceAxisDef& def, double K) {
  check(def);
  if (!(K > 0.0) || !std::isfinite(K))
    throw std::invalid_argument("run_device_axis: K must be positive");
  const Eigen::Vector3d c = model.workspace.centre, n = Eigen::Vector3d::Unit(def.axis);
  const double kp = def.hand_stiffness_n_per_m, depth_eq = def.preload_n / (K + kp);
  const double T = 1.0 / def.rate_hz;

  device::SimDef sd = def.sim;
  sd.virtual_time = true;
  sd.start_position = c - n * depth_eq * (1.0 + def.perturbation_rel);
  device::SimDevice dev(model, sd);
  dev.open();
  dev.set_hand(pressing_hand(c - n * (def.preload_n / kp), kp));
  const engine::HapticWorld world = one_wall(c, n, K, def.wall_damping_n_s_per_m);
  engine::HapticLoop loop(dev, world, bench_loop_def(def.rate_hz, def.passivity));

  // the oscillation's scale, and what the encoders can resolve along the axis
  const EffectiveDynamics e = effective_dynamics(model, def.sim.plant, c, n);
  const double omega = std::sqrt((K + kp) / e.mass_kg);
  const double v_ref = depth_eq * def.perturbation_rel * omega;
  const Eigen::Vector3d alpha_c = centre_alpha(model);
  const Eigen::Matrix3d J_c = device::jacobian(model.geometry, alpha_c, c);
  const double count = kTwoPi / (static_cast<double>(model.drive.encoder_counts_per_rev) *
                                 model.drive.capstan_ratio);
  const double quantum =
      sd.quantize_encoders ? count * J_c.row(def.axis).cwiseAbs().maxCoeff() : 0.0;
  const double floor = std::max(3.0 * quantum * omega, 1e-8 * v_ref);

  const auto velocity_along_axis = [&] {
    // the plant's true velocity along the axis
    const device::SimPlant& pl = dev.plant();
    return (device::jacobian(model.geometry, pl.alpha(), pl.position()) * pl.alpha_dot()).dot(n);
  };
  return watch_contact_run(loop, velocity_along_axis, c, n, T, def.duration_s, v_ref, floor, K);
}

namespace {

// the 1-DOF bench with the plant's nonlinear parts, the same preload and disturbance
void pv_nonlinear(const device::DeviceModel& model, const DeviceAxisDef& def,
                  const RenderDef& render, DeviceAxisResult& r) {
  RenderDef wall = render;
  wall.mode = ContactMode::wall;
  SearchDef s;
  s.rel_tol = 0.01;
  s.k_max_n_per_m = 1e6;
  const bool lag = def.sim.plant.current_lag_s > 0.0;
  r.predicted_nonlinear_n_per_m =
      find_k_stable(device_plant_1dof(model, def, lag, true), wall, device_run_1dof(def), s)
          .k_n_per_m;
}

}  // namespace

DeviceAxisResult find_device_k_stable(const device::DeviceModel& model, const DeviceAxisDef& def,
                                      double rel_tol) {
  check(def);
  DeviceAxisResult r;
  r.axis = def.axis;
  r.eff = effective_dynamics(model, def.sim.plant, model.workspace.centre,
                             Eigen::Vector3d::Unit(def.axis));
  const RenderDef render = device_render_1dof(def);
  r.predicted_n_per_m = exact_k_crit(device_plant_1dof(model, def, false), render);
  r.predicted_lag_n_per_m = exact_k_crit(device_plant_1dof(model, def, true), render);
  pv_nonlinear(model, def, render, r);
  const TheoryBounds tb = theory_bounds(device_plant_1dof(model, def, false), render);
  r.colgate_n_per_m = tb.colgate_n_per_m;
  r.gil_n_per_m = tb.gil_n_per_m;
  SearchDef s;
  s.rel_tol = rel_tol;
  s.k_max_n_per_m = 1e6;
  const Boundary b = bisect_k(r.predicted_lag_n_per_m, s, [&](double K) {
    r.trials.push_back(run_device_axis(model, def, K));
    return r.trials.back().stable;
  });
  r.k_stable_max_n_per_m = b.k_n_per_m;
  r.runs = b.runs;
  return r;
}

std::vector<DeviceAxisResult> find_device_k_stable_axes(const device::DeviceModel& model,
                                                        const DeviceAxisDef& def,
                                                        const std::vector<int>& axes, int threads,
                                                        double rel_tol) {
  std::vector<DeviceAxisResult> out(axes.size());
  parallel_for(static_cast<int>(axes.size()), threads, [&](int i) {
    DeviceAxisDef d = def;
    d.axis = axes[static_cast<std::size_t>(i)];
    out[static_cast<std::size_t>(i)] = find_device_k_stable(model, d, rel_tol);
  });
  return out;
}

}  // namespace hapto::lab::passivity
