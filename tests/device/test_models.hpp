// test_models.hpp: the models and points the device tests share.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "hapto/device/model/model_io.hpp"
#include "hapto/device/model/workspace.hpp"

namespace hapto::device::testing {

inline const DeviceModel& delta7() {
  static const DeviceModel model = default_device_model();
  return model;
}

// the 10 x 10 x 10 grid of the workspace box the issue asks for
inline const std::vector<Eigen::Vector3d>& grid10() {
  static const std::vector<Eigen::Vector3d> pts = workspace_grid(delta7().workspace, 10);
  return pts;
}

}  // namespace hapto::device::testing
