// assembly.cpp: pick the peg with the gripper and insert it in the hole (0.5 mm clearance).
//
// The scene's scripted hand reaches over the peg, squeezes the gripper (the engine grasps
// the peg through a virtual coupling), lifts it, carries it over the hole, lowers it
// through the plate and lets go. The program checks what a person would: the peg was
// grasped, it ends standing in the hole on the base, and its energy does not grow while
// it is carried or after it is released.
//
//   assembly [SCENE]   (default: peg_in_hole.yaml in HAPTO_SCENE_DIR: the sources' scenes/,
//                       or share/hapto/scenes of the installed hapto built against)
#include <cmath>
#include <cstdio>
#include <string>

#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"

int main(int argc, char** argv) {
  using namespace hapto;
  const std::string path = argc > 1 ? argv[1] : HAPTO_SCENE_DIR "/peg_in_hole.yaml";
  try {
    const engine::SceneModel scene = engine::load_scene(path);
    // the simulated device, held by the scene's scripted hand, in virtual time
    const auto dev = engine::open_scene_sim_device(scene, device::default_device_model());
    engine::EngineDef def = engine::engine_def_for(scene);
    def.frame_rate_hz = 0.0;
    engine::Engine eng(scene, *dev, def);
    const engine::PhysicsWorld& physics = *eng.physics();

    // run, watching the grasp and the peg's kinetic energy
    bool grasped = false;
    double max_kinetic_carried = 0.0, max_kinetic_end = 0.0;
    const double T = 1.0 / def.haptic.rate_hz;
    const long ticks = std::lround(scene.def.run.duration_s / T);
    for (long k = 0; k < ticks; ++k) {
      eng.run_for(T);
      const double t = (k + 1) * T;
      const engine::BodyPose peg = physics.pose(0);
      const double kinetic = 0.5 * physics.bodies()[0].mass_kg * peg.v_WB.squaredNorm();
      if (eng.haptic().state().grasped_body == 0) {
        grasped = true;
        max_kinetic_carried = std::max(max_kinetic_carried, kinetic);
      }
      if (t > scene.def.run.duration_s - 0.5) max_kinetic_end = std::max(max_kinetic_end, kinetic);
      if (k % 500 == 0) {
        std::printf("t %4.2f s  tool %+.4f %+.4f %+.4f  peg %+.4f %+.4f %+.4f tilt %.5f %s\n", t,
                    eng.haptic().state().tool_W.x(), eng.haptic().state().tool_W.y(),
                    eng.haptic().state().tool_W.z(), peg.X_WB.translation().x(),
                    peg.X_WB.translation().y(), peg.X_WB.translation().z(), peg.X_WB.linear()(0, 2),
                    eng.haptic().state().grasped_body == 0 ? "grasped" : "");
      }
    }
    // the peg ends in the hole: centred within the clearance, its foot on the base
    const Eigen::Vector3d p = physics.pose(0).X_WB.translation();
    const double upright = physics.pose(0).X_WB.linear()(2, 2);
    const bool in_hole = std::abs(p.x()) < 0.5e-3 && std::abs(p.y()) < 0.5e-3 &&
                         std::abs(p.z() - 0.0) < 1.5e-3 && upright > 0.999;
    // carried at hand speed (< 0.1 m/s: 1.5e-4 J); at rest at the end
    const bool calm = max_kinetic_carried < 1.5e-4 && max_kinetic_end < 1e-7;
    std::printf(
        "grasped %s; peg at %+.5f %+.5f %+.5f (upright %.5f): %s; max kinetic energy "
        "carried %.2e J, last 0.5 s %.2e J\n",
        grasped ? "yes" : "no", p.x(), p.y(), p.z(), upright,
        in_hole ? "in the hole" : "NOT in the hole", max_kinetic_carried, max_kinetic_end);
    return grasped && in_hole && calm ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "assembly: %s\n", e.what());
    return 2;
  }
}
