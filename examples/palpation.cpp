// palpation.cpp: feel a tumour in soft tissue.
//
// The palpation scene's liver lobe is soft (E = 5 kPa, a co-rotational FEM stepped on the
// physics side) with a tumour ten times stiffer 1 cm under its surface. A scripted hand
// on the simulated delta presses a fingertip (a 6 mm sphere proxy) 5 mm into the lobe
// twice, through the real haptic loop in virtual time: over the tumour, then as far to
// the side. Each press is held until the tissue settles; the program prints the force on
// the hand at each and checks that the tumour pushes back harder.
//
//   palpation [SCENE]   (default: HAPTO_SCENE_DIR/palpation.yaml)
//
// `hapto palpate SCENE --object liver` scans the whole lobe this way (docs/soft.md).
#include <algorithm>
#include <cstdio>
#include <memory>
#include <stdexcept>
#include <string>

#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/haptics/haptic_world.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/soft_object_def.hpp"

using namespace hapto;

namespace {

// the hand's target: above `a` until t0, down to `b` over 0.3 s, held
struct Press {
  Eigen::Vector3d above_W, pressed_W;
  double t0 = 0.0;
  Eigen::Vector3d at(double t) const {
    const double s = std::clamp((t - t0) / 0.3, 0.0, 1.0);
    return above_W + (pressed_W - above_W) * (s * s * (3.0 - 2.0 * s));
  }
};

// the normal force on the hand after pressing `depth` into the top at (x, y) and holding
double press_at(const engine::SceneModel& scene, double x, double y, double depth) {
  const engine::WorkspaceMap ws = scene.def.workspace;
  // the lobe's top there (its rest surface, straight down), and the fingertip's radius
  const engine::WorldHit hit = engine::HapticWorld(scene.haptic_model)
                                   .cast(Eigen::Vector3d(x, y, 0.1), Eigen::Vector3d(x, y, -0.1));
  if (!hit.hit) throw std::runtime_error("nothing under the hand");
  const double top = hit.point.z(), r = 0.006;
  auto press = std::make_shared<Press>();
  press->above_W = Eigen::Vector3d(x, y, top + r + 0.01);
  press->pressed_W = Eigen::Vector3d(x, y, top + r - depth);
  press->t0 = 0.6;  // the tissue settles under gravity first
  device::SimDef sd;
  sd.virtual_time = true;
  sd.start_position = ws.to_device(press->above_W);
  device::SimDevice joints(device::default_device_model(), sd);
  joints.open();
  device::HandDef hand;  // a firm grip that holds the depth against the tissue
  hand.active = true;
  hand.stiffness_n_per_m = 10000.0;
  hand.damping_n_s_per_m = 300.0;
  hand.wrist = [](double) { return Eigen::Vector3d::Zero().eval(); };
  hand.target = [press, ws](double t, Eigen::Vector3d& p_D, Eigen::Vector3d& v_D) {
    p_D = ws.to_device(press->at(t));
    v_D = ws.velocity_to_device((press->at(t + 1e-4) - press->at(t)) / 1e-4);
  };
  joints.set_hand(hand);

  engine::EngineDef def = engine::engine_def_for(scene);
  def.frame_rate_hz = 0.0;
  def.haptic.proxy.radius = r;
  device::KinematicDevice dev(joints, engine::kinematic_def_of(def.haptic));
  engine::Engine eng(scene, dev, def);
  eng.run_for(1.3);  // settle, press, hold
  double force = 0.0;
  for (int k = 0; k < 100; ++k) {  // the mean over the hold's last 0.1 s
    eng.run_for(1e-3);
    force += eng.haptic().state().force_W.z() / 100.0;
  }
  return force;
}

}  // namespace

int main(int argc, char** argv) {
  const std::string path = argc > 1 ? argv[1] : HAPTO_SCENE_DIR "/palpation.yaml";
  try {
    const engine::SceneModel scene = engine::load_scene(path);
    const engine::SoftInclusionDef& tumour = scene.def.objects[0].soft->inclusions.at(0);
    const Eigen::Vector3d c = tumour.centre_m;
    const double over = press_at(scene, c.x(), c.y(), 0.005);
    const double beside = press_at(scene, c.x() - 0.025, c.y(), 0.005);
    std::printf(
        "5 mm into the liver: %.3f N over the tumour (E %.0f kPa, at [%.0f, %.0f, %.0f] mm), "
        "%.3f N 25 mm beside it: %.0f %% harder\n",
        over, 1e-3 * tumour.youngs_modulus_pa, 1e3 * c.x(), 1e3 * c.y(), 1e3 * c.z(), beside,
        100.0 * (over / beside - 1.0));
    return over > 1.1 * beside ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "palpation: %s\n", e.what());
    return 2;
  }
}
