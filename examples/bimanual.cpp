// bimanual.cpp: two hands at once. Two simulated deltas face each other across a box on a
// table (scenes/bimanual.yaml, devices:); each has its own haptic loop and proxy, and both
// push the same Bullet body. Their scripted hands squeeze the box from opposite sides,
// carry it 2 cm along y together and let go. The program checks what two people would:
// both felt the box while they held it, and it went where they carried it.
//
//   bimanual [SCENE]   (default: bimanual.yaml in HAPTO_SCENE_DIR)
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"

int main(int argc, char** argv) {
  using namespace hapto;
  const std::string path = argc > 1 ? argv[1] : HAPTO_SCENE_DIR "/bimanual.yaml";
  try {
    const engine::SceneModel scene = engine::load_scene(path);
    engine::EngineDef def = engine::engine_def_for(scene);
    def.frame_rate_hz = 0.0;
    // one simulated delta per hand, each held by its own scripted hand, in virtual time
    const std::size_t hands = 1 + scene.def.more_hands.size();
    std::vector<std::unique_ptr<device::SimDevice>> deltas;
    std::vector<std::unique_ptr<device::KinematicDevice>> tools;
    std::vector<device::HapticDevice*> devices;
    for (std::size_t i = 0; i < hands; ++i) {
      deltas.push_back(
          engine::open_scene_sim_device(scene, device::default_device_model(), true, i));
      const engine::HapticLoopDef& loop = i == 0 ? def.haptic : def.more_hands[i - 1];
      tools.push_back(std::make_unique<device::KinematicDevice>(*deltas.back(),
                                                                engine::kinematic_def_of(loop)));
      devices.push_back(tools.back().get());
    }
    engine::Engine eng(scene, devices, def);
    const engine::PhysicsWorld& physics = *eng.physics();
    const Eigen::Vector3d start = physics.pose(0).X_WB.translation();

    // run; count the ticks every hand touched the box while carrying it (1.2 s to 4 s)
    long held = 0, carrying = 0;
    const long ticks = std::lround(scene.def.run.duration_s * def.haptic.rate_hz);
    for (long k = 0; k < ticks; ++k) {
      eng.run_for(1.0 / def.haptic.rate_hz);
      const double t = (k + 1) / def.haptic.rate_hz;
      if (t < 1.2 || t > 4.0) continue;
      ++carrying;
      bool all = true;
      for (std::size_t i = 0; i < hands; ++i) all = all && eng.haptic(i).state().in_contact;
      held += all ? 1 : 0;
    }
    const Eigen::Vector3d end = physics.pose(0).X_WB.translation();
    const double speed = physics.pose(0).v_WB.norm();
    std::printf(
        "%zu hands held the box %.1f %% of the carry; it moved %+.4f %+.4f %+.4f m; "
        "speed at the end %.2e m/s\n",
        hands, 100.0 * held / std::max(carrying, 1L), end.x() - start.x(), end.y() - start.y(),
        end.z() - start.z(), speed);
    for (std::size_t i = 0; i < hands; ++i)
      std::printf("  hand %zu: max force %.3f N, %llu ticks\n", i, eng.haptic(i).max_force_n(),
                  static_cast<unsigned long long>(eng.haptic(i).counters().ticks));
    // carried 2 cm along y (within 5 mm: the hands' grip slips a little), kept in line,
    // at rest at the end
    const bool carried = std::abs(end.y() - start.y() - 0.02) < 0.005 &&
                         std::abs(end.x() - start.x()) < 0.003 && speed < 1e-3;
    return hands == 2 && held > 0.95 * carrying && carried ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bimanual: %s\n", e.what());
    return 2;
  }
}
