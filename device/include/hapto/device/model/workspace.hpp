// workspace.hpp: sampling and reach checks over the device's workspace box.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

// n x n x n points spanning the box, corners included (n >= 2)
std::vector<Eigen::Vector3d> workspace_grid(const Workspace& ws, int n);

struct ReachReport {
  bool ok = true;
  KinStatus status = KinStatus::ok;  // of the first failing point
  Eigen::Vector3d failing_point = Eigen::Vector3d::Zero();
  double min_joint_margin_rad = 0.0;  // closest approach to a joint limit
  double max_condition = 0.0;         // worst condition number of J
};

// every point, and every point moved by +-margin along each axis, must have an IK
// solution inside the joint limits whose FK returns the point
ReachReport check_reach(const DeviceModel& model, const std::vector<Eigen::Vector3d>& points,
                        double margin_m = 0.0);

}  // namespace hapto::device
