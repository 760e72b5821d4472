// report.hpp: the figures of `hapto device report`: reach, kinematic consistency, the
// gravity-model comparison of section IV (Figs. 6-8), identification and capability.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "hapto/device/model/capability.hpp"
#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/model.hpp"
#include "hapto/device/model/workspace.hpp"

namespace hapto::lab {

// one sample of the Figs. 6-8 trajectory; torques hold the pose against gravity while the
// end effector outputs a constant force (tau = G + J^T F)
struct TrajectorySample {
  double t = 0.0;                                            // [s]
  Eigen::Vector3d p = Eigen::Vector3d::Zero();               // [m]
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();           // [rad]
  Eigen::Vector3d tau_reference = Eigen::Vector3d::Zero();   // Fig. 6 (Adams) [N m]
  Eigen::Vector3d tau_point_mass = Eigen::Vector3d::Zero();  // Fig. 7 (MATLAB) [N m]
  Eigen::Vector3d tau_identified = Eigen::Vector3d::Zero();  // identified model [N m]
};

struct IdentificationSummary {
  device::LumpedGravity fitted;
  int poses = 0;
  double residual_rms_nm = 0.0;
};

struct ReportDef {
  int grid_n = 10;            // FK/IK and Jacobian checks on grid_n^3 points
  double fd_step_rad = 1e-6;  // central-difference step
  int trajectory_samples = 201;
  // a figure-of-eight in the x-z plane around the centre, amplitudes as fractions of the
  // workspace half extents (y = 0 keeps joints 2 and 3 mirror images)
  Eigen::Vector3d trajectory_amplitude{0.3, 0.0, 0.25};
  double trajectory_duration_s = 10.0;
  Eigen::Vector3d output_force_n{0.0, 0.0, 5.0};  // output at the end effector, section IV
  int identification_grid_n = 3;                  // static poses: identification_grid_n^3 (>= 20)
  double reach_margin_m = 0.005;  // Table I and Fig. 10 points must reach this far around
};

struct DeviceReport {
  device::ReachReport workspace_reach;     // the workspace box (grid)
  device::ReachReport paper_points_reach;  // Table I and Fig. 10 points with the margin
  double fk_roundtrip_max_error_m = 0.0;
  double jacobian_fd_max_rel_error = 0.0;
  double jacobian_condition_max = 0.0;
  double gravity_max_torque_error_nm = 0.0;   // point-mass vs reference on the trajectory
  double gravity_max_torque_error_pct = 0.0;  // of the largest actuation torque
  double actuation_torque_max_nm = 0.0;
  double identified_max_torque_error_nm = 0.0;
  IdentificationSummary identification;
  device::AxisForces capability_centre;  // with point-mass gravity compensation
  double gravity_load_fig10_n = 0.0;     // uncompensated, felt downward at Fig. 10's point
  bool joint1_opposite_to_joints23 = false;
  double joints23_max_difference_nm = 0.0;
  std::vector<TrajectorySample> trajectory;
};

// the points of Table I and Fig. 10 (paper frame, metres)
std::vector<Eigen::Vector3d> table1_points();
Eigen::Vector3d fig10_point();

DeviceReport make_device_report(const device::DeviceModel& model, const ReportDef& def = {});

}  // namespace hapto::lab
