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

// the simulated `model`, opened, started at the hand's first waypoint and held by the
// scene's scripted hand, on virtual time (or the wall clock)
std::unique_ptr<device::SimDevice> open_scene_sim_device(const SceneModel& scene,
                                                         device::DeviceModel model,
                                                         bool virtual_time = true);

// the ideal Cartesian device of `def`, opened, started at the hand's first waypoint and
// held by the scene's scripted hand
std::unique_ptr<device::IdealDevice> open_scene_ideal_device(const SceneModel& scene,
                                                             device::IdealDeviceDef def = {});

}  // namespace hapto::engine
