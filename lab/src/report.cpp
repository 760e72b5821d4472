// report.cpp: the device report, one check per block.
#include "hapto/lab/report.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>

#include "hapto/device/model/identification.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/reference_model.hpp"

namespace hapto::lab {

namespace {

constexpr double kPi = 3.14159265358979323846;

// worst |FK(IK(p)) - p| over the points
double fk_roundtrip_error(const device::DeviceModel& model,
                          const std::vector<Eigen::Vector3d>& pts) {
  double worst = 0.0;
  for (const Eigen::Vector3d& p : pts) {
    const device::IkResult ik = device::inverse_kinematics(model.geometry, p);
    if (ik.status != device::KinStatus::ok) return std::numeric_limits<double>::infinity();
    const device::FkResult fk = device::forward_kinematics(model.geometry, ik.alpha);
    if (fk.status != device::KinStatus::ok) return std::numeric_limits<double>::infinity();
    worst = std::max(worst, (fk.p - p).norm());
  }
  return worst;
}

// worst relative difference between J and central differences of FK
double jacobian_fd_error(const device::DeviceModel& model, const std::vector<Eigen::Vector3d>& pts,
                         double h, double& condition_max) {
  double worst = 0.0;
  condition_max = 0.0;
  for (const Eigen::Vector3d& p : pts) {
    const device::IkResult ik = device::inverse_kinematics(model.geometry, p);
    if (ik.status != device::KinStatus::ok) return std::numeric_limits<double>::infinity();
    const Eigen::Matrix3d J = device::jacobian(model.geometry, ik.alpha, p);
    Eigen::Matrix3d J_fd;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d lo = ik.alpha, hi = ik.alpha;
      lo[k] -= h;
      hi[k] += h;
      J_fd.col(k) = (device::forward_kinematics(model.geometry, hi).p -
                     device::forward_kinematics(model.geometry, lo).p) /
                    (2.0 * h);
    }
    worst = std::max(worst, (J - J_fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff());
    condition_max = std::max(condition_max, device::condition_number(J));
  }
  return worst;
}

// a figure-of-eight in the x-z plane (y = 0, so joints 2 and 3 mirror each other)
Eigen::Vector3d trajectory_point(const device::Workspace& ws, const Eigen::Vector3d& fraction,
                                 double phase) {
  const Eigen::Vector3d amp = fraction.cwiseProduct(ws.half_extent);
  return ws.centre +
         Eigen::Vector3d(amp.x() * std::sin(phase), 0.0, amp.z() * std::sin(2.0 * phase));
}

// static poses for identification: a grid over the workspace, holding torque measured on
// the reference model
std::vector<device::StaticPose> reference_poses(const device::DeviceModel& model, int n) {
  std::vector<device::StaticPose> poses;
  for (const Eigen::Vector3d& p : device::workspace_grid(model.workspace, n)) {
    const device::IkResult ik = device::inverse_kinematics(model.geometry, p);
    if (ik.status != device::KinStatus::ok) continue;
    const device::ReferenceGravity rg = device::reference_gravity(model, ik.alpha);
    if (rg.status != device::KinStatus::ok) continue;
    poses.push_back({ik.alpha, rg.tau});
  }
  return poses;
}

}  // namespace

std::vector<Eigen::Vector3d> table1_points() {
  std::vector<Eigen::Vector3d> pts;
  for (double y : {-0.040, 0.000, 0.040})
    for (double z : {0.010, 0.030, 0.060}) pts.emplace_back(0.020, y, z);
  return pts;
}

Eigen::Vector3d fig10_point() { return {0.095, 0.000, 0.040}; }

DeviceReport make_device_report(const device::DeviceModel& model, const ReportDef& def) {
  DeviceReport rep;
  const device::DeltaGeometry& g = model.geometry;
  const device::LumpedGravity point_mass = device::LumpedGravity::from_point_mass(model);

  // reach: the workspace box, and the paper's sample points with a margin
  const std::vector<Eigen::Vector3d> grid = device::workspace_grid(model.workspace, def.grid_n);
  rep.workspace_reach = device::check_reach(model, grid);
  std::vector<Eigen::Vector3d> paper = table1_points();
  paper.push_back(fig10_point());
  rep.paper_points_reach = device::check_reach(model, paper, def.reach_margin_m);

  // kinematic consistency over the grid
  rep.fk_roundtrip_max_error_m = fk_roundtrip_error(model, grid);
  rep.jacobian_fd_max_rel_error =
      jacobian_fd_error(model, grid, def.fd_step_rad, rep.jacobian_condition_max);

  // identification from static poses of the reference model
  const device::IdentificationResult id =
      device::identify_gravity(model, reference_poses(model, def.identification_grid_n));
  rep.identification = {id.model, id.poses, id.residual_rms_nm};

  // Figs. 6-8: hold each pose against gravity and output the force F: tau = G + J^T F
  const int n = std::max(2, def.trajectory_samples);
  for (int k = 0; k < n; ++k) {
    const double t = def.trajectory_duration_s * k / (n - 1);
    TrajectorySample s;
    s.t = t;
    s.p = trajectory_point(model.workspace, def.trajectory_amplitude,
                           2.0 * kPi * t / def.trajectory_duration_s);
    const device::IkResult ik = device::inverse_kinematics(g, s.p);
    if (ik.status != device::KinStatus::ok) continue;
    s.alpha = ik.alpha;
    const Eigen::Matrix3d J = device::jacobian(g, s.alpha, s.p);
    const Eigen::Vector3d load = J.transpose() * def.output_force_n;
    s.tau_reference = device::reference_gravity(model, s.alpha).tau + load;
    s.tau_point_mass = point_mass.torque(s.alpha, J) + load;
    s.tau_identified = id.model.torque(s.alpha, J) + load;
    rep.trajectory.push_back(s);
  }
  bool opposite = !rep.trajectory.empty();
  for (const TrajectorySample& s : rep.trajectory) {
    rep.actuation_torque_max_nm =
        std::max(rep.actuation_torque_max_nm, s.tau_reference.cwiseAbs().maxCoeff());
    rep.gravity_max_torque_error_nm =
        std::max(rep.gravity_max_torque_error_nm,
                 (s.tau_point_mass - s.tau_reference).cwiseAbs().maxCoeff());
    rep.identified_max_torque_error_nm =
        std::max(rep.identified_max_torque_error_nm,
                 (s.tau_identified - s.tau_reference).cwiseAbs().maxCoeff());
    rep.joints23_max_difference_nm =
        std::max(rep.joints23_max_difference_nm, std::abs(s.tau_reference[1] - s.tau_reference[2]));
    opposite = opposite && (s.tau_reference[0] * s.tau_reference[1] < 0.0);
  }
  rep.joint1_opposite_to_joints23 = opposite;
  if (rep.actuation_torque_max_nm > 0.0) {
    rep.gravity_max_torque_error_pct =
        100.0 * rep.gravity_max_torque_error_nm / rep.actuation_torque_max_nm;
  }

  // capability at the workspace centre with point-mass compensation
  const device::IkResult ikc = device::inverse_kinematics(g, model.workspace.centre);
  if (ikc.status == device::KinStatus::ok) {
    const Eigen::Matrix3d J = device::jacobian(g, ikc.alpha, model.workspace.centre);
    rep.capability_centre =
        device::max_axis_forces(point_mass.torque(ikc.alpha, J), J, model.joint_torque_nominal);
  }

  // Fig. 10: the weight felt at the point before compensation, J^-T G of the real device
  const device::IkResult ik10 = device::inverse_kinematics(g, fig10_point());
  if (ik10.status == device::KinStatus::ok) {
    const Eigen::Matrix3d J = device::jacobian(g, ik10.alpha, fig10_point());
    const Eigen::Vector3d hold =
        J.transpose().inverse() * device::reference_gravity(model, ik10.alpha).tau;
    rep.gravity_load_fig10_n = hold.z();
  }
  return rep;
}

}  // namespace hapto::lab
