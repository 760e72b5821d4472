// scene_device.hpp: the simulated devices a scene runs on headless (the delta of a model,
// or the ideal point mass), held by the scene's scripted hand from its first waypoint.
#pragma once

#include <memory>

#include "hapto/device/model/model.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {

// the scene's hand: linear between its waypoints (device frame), held after the last; an
// inactive hand (the device stays free) when the scene has none
device::HandDef scripted_hand(const RunDef& run);

// the scripted hand of the scene's hand `hand` (0: run.hand; i: more_hands[i - 1]);
// std::out_of_range past the scene's hands
const RunDef& hand_run(const SceneDef& scene, std::size_t hand);

// the simulated `model`, opened, started at the hand's first waypoint and held by the
// scene's scripted hand (of its hand `hand`), on virtual time (or the wall clock)
std::unique_ptr<device::SimDevice> open_scene_sim_device(const SceneModel& scene,
                                                         device::DeviceModel model,
                                                         bool virtual_time = true,
                                                         std::size_t hand = 0);

// the ideal Cartesian device of `def`, opened, started at the hand's first waypoint and
// held by the scene's scripted hand (of its hand `hand`)
std::unique_ptr<device::IdealDevice> open_scene_ideal_device(const SceneModel& scene,
                                                             device::IdealDeviceDef def = {},
                                                             std::size_t hand = 0);

}  // namespace hapto::engine
