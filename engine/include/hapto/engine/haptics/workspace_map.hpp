// workspace_map.hpp: how the device's frame D sits in the world W.
#pragma once

#include <Eigen/Core>

namespace hapto::engine {

// device frame D -> world frame W: p_W = offset + rotation * (scale * p_D)
struct WorkspaceMap {
  double scale = 1.0;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  // [m]

  Eigen::Vector3d to_world(const Eigen::Vector3d& p_D) const {
    return offset + rotation * (scale * p_D);
  }
  // the inverse: where the device must be for the tool to be at p_W
  Eigen::Vector3d to_device(const Eigen::Vector3d& p_W) const {
    return rotation.transpose() * (p_W - offset) / scale;
  }
  // a world velocity [m/s] as the device's
  Eigen::Vector3d velocity_to_device(const Eigen::Vector3d& v_W) const {
    return rotation.transpose() * v_W / scale;
  }
};

}  // namespace hapto::engine
