// palpation.cpp: press into the organ mesh and report the force-depth curve.
//
// The palpation scene's dense organ (327,680 triangles) is pressed straight down at its
// top by a slow hand. Each millisecond the program reads the contact depth (how far the
// device is below the proxy, along the contact normal) and the force on the hand; it
// writes the curve as CSV and checks that the tissue feels like its law: F = K d + B v
// (K and B as in the scene; v the pressing speed along the normal), within 2%.
//
//   palpation [SCENE] [CSV]   (default: HAPTO_SCENE_DIR/palpation.yaml, force_depth.csv)
#include <cmath>
#include <cstdio>
#include <string>

#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/runtime/engine.hpp"

int main(int argc, char** argv) {
  using namespace hapto;
  const std::string path = argc > 1 ? argv[1] : HAPTO_SCENE_DIR "/palpation.yaml";
  const std::string csv = argc > 2 ? argv[2] : "force_depth.csv";
  try {
    const engine::SceneModel scene = engine::load_scene(path);
    // a hand that presses 3 cm down over 3 s from the workspace centre, then holds
    device::SimDevice dev(device::default_device_model());
    dev.open();
    device::HandDef hand;
    hand.active = true;
    const Eigen::Vector3d c = dev.model().workspace.centre;
    hand.target = [c](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
      const double s = std::min(t, 3.0);
      p = c + Eigen::Vector3d(0, 0, -0.01 * s);
      v = Eigen::Vector3d(0, 0, t < 3.0 ? -0.01 : 0.0);
    };
    dev.set_hand(hand);
    engine::Engine eng(scene, dev, engine::engine_def_for(scene));
    const double K = scene.def.objects[0].material.stiffness_n_per_m;
    const double B = scene.def.objects[0].material.damping_n_s_per_m;

    // the curve: depth along the contact normal against the normal force
    std::FILE* out = std::fopen(csv.c_str(), "w");
    if (!out) throw std::runtime_error(csv + ": cannot write");
    std::fprintf(out, "t_s,depth_m,force_n\n");
    double worst = 0.0, max_depth = 0.0;
    int points = 0;
    for (int k = 0; k < 3500; ++k) {
      eng.run_for(1e-3);
      const engine::HapticState& s = eng.haptic().state();
      if (!s.in_contact || s.t < 0.6) continue;  // (forces fade in over the first 0.5 s)
      const Eigen::Vector3d d = s.proxy_W - s.tool_W;
      const double depth = d.norm();
      const double force = s.force_W.norm();
      std::fprintf(out, "%.4f,%.6f,%.5f\n", s.t, depth, force);
      ++points;
      max_depth = std::max(max_depth, depth);
      // the tissue's law, where the depth is well above the proxy's tolerance
      const double law = K * depth - B * s.tool_v_W.dot(d / depth);
      if (depth > 1e-3) worst = std::max(worst, std::abs(force - law) / law);
    }
    std::fclose(out);
    std::printf(
        "%d points to %s; depth up to %.1f mm; force within %.2f%% of K d + B v (K = %.0f "
        "N/m, B = %.1f N s/m)\n",
        points, csv.c_str(), 1e3 * max_depth, 100.0 * worst, K, B);
    return points > 1000 && max_depth > 0.008 && worst < 0.02 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "palpation: %s\n", e.what());
    return 2;
  }
}
