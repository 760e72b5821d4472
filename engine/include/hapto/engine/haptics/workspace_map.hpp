// workspace_map.hpp: how the device's frame D sits in the world W.
#pragma once

#include <Eigen/Core>

namespace hapto::engine {

// device frame D -> world frame W: p_W = offset + rotation * (scale * p_D)
struct WorkspaceMap {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // [m]
};

}  // namespace hapto::engine
