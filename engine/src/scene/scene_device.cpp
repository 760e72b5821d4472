// scene_device.cpp: the scene's scripted hand on the simulated device.
#include "hapto/engine/scene/scene_device.hpp"

#include <utility>
#include <vector>

namespace hapto::engine {

device::HandDef scripted_hand(const RunDef& run) {
  device::HandDef hand;
  if (run.hand.empty()) return hand;  // no hand: the device stays free
  hand.active = true;
  hand.stiffness_n_per_m = run.hand_stiffness_n_per_m;
  hand.damping_n_s_per_m = run.hand_damping_n_s_per_m;
  const std::vector<HandWaypoint> w = run.hand;
  hand.target = [w](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    // linear between waypoints; held before the first and after the last
    v.setZero();
    if (t <= w.front().t_s) {
      p = w.front().position_m;
      return;
    }
    for (std::size_t k = 1; k < w.size(); ++k) {
      if (t <= w[k].t_s) {
        const double dt = w[k].t_s - w[k - 1].t_s;
        const double u = (t - w[k - 1].t_s) / dt;
        p = w[k - 1].position_m + u * (w[k].position_m - w[k - 1].position_m);
        v = (w[k].position_m - w[k - 1].position_m) / dt;
        return;
      }
    }
    p = w.back().position_m;
  };
  // the fingers: squeeze linear between waypoints, the gripper open at the start
  hand.gripper_start_rad = run.gripper_start_rad;
  hand.gripper_force_n = [w](double t) {
    if (t <= w.front().t_s) return w.front().gripper_force_n;
    for (std::size_t k = 1; k < w.size(); ++k) {
      if (t <= w[k].t_s) {
        const double u = (t - w[k - 1].t_s) / (w[k].t_s - w[k - 1].t_s);
        return w[k - 1].gripper_force_n + u * (w[k].gripper_force_n - w[k - 1].gripper_force_n);
      }
    }
    return w.back().gripper_force_n;
  };
  return hand;
}

const RunDef& hand_run(const SceneDef& scene, std::size_t hand) {
  return hand == 0 ? scene.run : scene.more_hands.at(hand - 1).run;
}

std::unique_ptr<device::SimDevice> open_scene_sim_device(const SceneModel& scene,
                                                         device::DeviceModel model,
                                                         bool virtual_time, std::size_t hand) {
  const RunDef& run = hand_run(scene.def, hand);
  device::SimDef sd;
  sd.virtual_time = virtual_time;
  if (!run.hand.empty()) sd.start_position = run.hand.front().position_m;
  auto dev = std::make_unique<device::SimDevice>(std::move(model), sd);
  dev->open();
  dev->set_hand(scripted_hand(run));
  return dev;
}

std::unique_ptr<device::IdealDevice> open_scene_ideal_device(const SceneModel& scene,
                                                             device::IdealDeviceDef def,
                                                             std::size_t hand) {
  const RunDef& run = hand_run(scene.def, hand);
  if (!run.hand.empty()) def.start_position = run.hand.front().position_m;
  auto dev = std::make_unique<device::IdealDevice>(def);
  dev->open();
  dev->set_hand(scripted_hand(run));
  return dev;
}

}  // namespace hapto::engine
