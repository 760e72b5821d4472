// the runtime may use every layer below it, and the device and core
#include "hapto/core/clock.hpp"
#include "hapto/device/device.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/scene/scene_model.hpp"
