// kinematic_device.cpp: the delta's read (FK, J) and write (J^T F + G) stages.
#include "hapto/device/kinematic_device.hpp"

#include <cmath>
#include <stdexcept>

#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/wrist.hpp"

namespace hapto::device {

namespace {

// the wrist's angular velocity: vee(R_dot R^T), R_dot by a central difference along the
// wrist rates (exact to ~1e-9 relative; three small rotations, no allocation)
Eigen::Vector3d wrist_angular_velocity(const Eigen::Vector3d& theta,
                                       const Eigen::Vector3d& theta_dot) noexcept {
  const double h = 1e-6;
  const Eigen::Matrix3d R_dot =
      (wrist_rotation(theta + h * theta_dot) - wrist_rotation(theta - h * theta_dot)) / (2 * h);
  const Eigen::Matrix3d W = R_dot * wrist_rotation(theta).transpose();
  return 0.5 * Eigen::Vector3d(W(2, 1) - W(1, 2), W(0, 2) - W(2, 0), W(1, 0) - W(0, 1));
}

}  // namespace

HapticCapabilities kinematic_capabilities(const Device& joints) {
  const DeviceCapabilities& c = joints.capabilities();
  HapticCapabilities h;
  h.name = c.name;
  h.dof_in = 6;  // the delta's position and the wrist's orientation
  h.gripper_in = true;
  h.dof_out = 3;  // force; the wrist is passive
  h.gripper_out = true;
  h.workspace = c.workspace;
  h.max_force_n = c.max_force_n;
  h.max_stiffness_n_per_m = c.max_stiffness_n_per_m;
  h.rate_hz = c.rate_hz;
  return h;
}

KinematicDevice::KinematicDevice(Device& joints, KinematicDeviceDef def)
    : joints_(joints),
      def_(def),
      caps_(kinematic_capabilities(joints)),
      gravity_(LumpedGravity::from_point_mass(joints.model())) {
  if (!(def_.max_joint_rate_rad_per_s > 0.0)) {
    throw std::invalid_argument("KinematicDeviceDef.max_joint_rate_rad_per_s must be positive");
  }
  if (!(def_.gripper_lever_m >= 0.0 && std::isfinite(def_.gripper_lever_m))) {
    throw std::invalid_argument("KinematicDeviceDef.gripper_lever_m must be >= 0");
  }
}

KinematicDevice::KinematicDevice(std::unique_ptr<Device> joints, KinematicDeviceDef def)
    : KinematicDevice(*joints, def) {
  owned_ = std::move(joints);
}

bool KinematicDevice::joints_plausible(const JointSample& s) const noexcept {
  // the delta's angles are checked by forward kinematics; the wrist, the gripper and every
  // rate here (written so that NaN fails)
  const JointLimits& lim = joints_.model().limits;
  const double m = kJointLimitMarginRad;
  const bool angles_ok = within_limits(s.wrist, lim.wrist_min, lim.wrist_max) &&
                         s.gripper >= lim.gripper_min - m && s.gripper <= lim.gripper_max + m;
  const double w = def_.max_joint_rate_rad_per_s;
  const bool rates_ok = s.alpha_dot.cwiseAbs().maxCoeff() <= w &&
                        s.wrist_dot.cwiseAbs().maxCoeff() <= w && std::abs(s.gripper_dot) <= w;
  return angles_ok && rates_ok;
}

bool KinematicDevice::read(ToolSample& out) noexcept {
  JointSample& s = telemetry_.sample;
  const bool ok = joints_.read(s);
  out.t = s.t;
  out.sequence = s.sequence;
  out.status = s.status;
  pose_valid_ = false;
  if (!ok || (s.status & (kStatusLinkFault | kStatusWatchdog))) return ok;
  if (!joints_plausible(s)) {
    out.status |= kStatusJointLimit;
    return true;
  }
  // forward kinematics with the joint limits, then the Jacobian at the pose
  const DeviceModel& model = joints_.model();
  const FkResult fk = forward_kinematics(model.geometry, s.alpha, model.limits);
  if (fk.status == KinStatus::out_of_limits) {
    out.status |= kStatusJointLimit;
    return true;
  }
  if (fk.status != KinStatus::ok && fk.status != KinStatus::singular) {
    out.status |= kStatusKinematics;
    return true;
  }
  J_ = device::jacobian(model.geometry, s.alpha, fk.p);
  pose_valid_ = true;
  out.p_DT = fk.p;
  out.v_DT = J_ * s.alpha_dot;
  out.R_DT = wrist_rotation(s.wrist);
  out.w_DT = wrist_angular_velocity(s.wrist, s.wrist_dot);
  out.gripper_rad = s.gripper;
  out.gripper_rate_rad_per_s = s.gripper_dot;
  return true;
}

bool KinematicDevice::write(const ToolCommand& c) noexcept {
  // no pose this tick (a fault the caller did not act on): nothing but zero torque
  if (!pose_valid_) return write_zero();
  // tau = J^T F + G(alpha): the compensation at once, at start and after a fault alike (it
  // carries the device's own weight; fading it in would let a device on a flaky link sag
  // out of its workspace), and faded with weight_hold when a stop asks
  JointCommand cmd;
  cmd.tau = J_.transpose() * c.f_D;
  if (def_.gravity_compensation) {
    cmd.tau += c.weight_hold * gravity_.torque(telemetry_.sample.alpha, J_);
  }
  cmd.gripper_tau = c.gripper_force_n * def_.gripper_lever_m;
  const bool sent = joints_.write(cmd);  // (the joint guard clips and zeroes NaN once more)
  telemetry_.sent = joints_.last_sent();
  return sent;
}

bool KinematicDevice::write_zero() noexcept {
  const bool sent = joints_.write_zero();
  telemetry_.sent = joints_.last_sent();
  return sent;
}

}  // namespace hapto::device
