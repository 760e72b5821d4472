// scene.cpp: `hapto passivity --scene FILE`: each of the scene's walls on the scene's
// (simulated) device along the wall's normal: is the wall's K below the largest stable K?
#include <cmath>
#include <cstdio>
#include <limits>

#include "cli/passivity/passivity_modes.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/lab/passivity_device.hpp"

namespace hapto::cli::passivity {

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

}  // namespace hapto::cli::passivity
