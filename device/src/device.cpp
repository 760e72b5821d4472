// device.cpp: the host-side command guard, capabilities, and device names.
#include "hapto/device/device.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/capability.hpp"
#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/sim/sim_plant.hpp"

namespace hapto::device {

Device::Device(DeviceModel model)
    : model_(std::move(model)), caps_(capabilities_of(model_, model_.name)) {}

std::uint32_t sanitize_command(const JointCommand& in, double joint_limit_nm,
                               double gripper_limit_nm, JointCommand& out) noexcept {
  // anything not finite: the whole command becomes zero torque
  if (!in.tau.allFinite() || !std::isfinite(in.gripper_tau)) {
    out = JointCommand{};
    return kStatusBadCommand;
  }
  std::uint32_t status = kStatusOk;
  out.tau = in.tau.cwiseMax(-joint_limit_nm).cwiseMin(joint_limit_nm);
  out.gripper_tau = std::clamp(in.gripper_tau, -gripper_limit_nm, gripper_limit_nm);
  if (out.tau != in.tau || out.gripper_tau != in.gripper_tau) status |= kStatusSaturated;
  return status;
}

bool Device::write(const JointCommand& command) noexcept {
  JointCommand safe;
  const std::uint32_t st =
      sanitize_command(command, model_.joint_torque_peak, model_.gripper_torque_peak, safe);
  ++counters_.commands;
  if (st & kStatusSaturated) ++counters_.saturated;
  if (st & kStatusBadCommand) ++counters_.non_finite;
  last_sent_ = safe;
  return send(safe);
}

DeviceCapabilities capabilities_of(const DeviceModel& model, const std::string& name) {
  DeviceCapabilities c;
  c.name = name;
  c.workspace = model.workspace;
  c.joint_torque_nominal_nm = model.joint_torque_nominal;
  c.joint_torque_peak_nm = model.joint_torque_peak;
  c.gripper_torque_nominal_nm = model.gripper_torque_nominal;
  c.gripper_torque_peak_nm = model.gripper_torque_peak;
  const IkResult ik = inverse_kinematics(model.geometry, model.workspace.centre);
  if (ik.status != KinStatus::ok) return c;
  const Eigen::Matrix3d J = jacobian(model.geometry, ik.alpha, model.workspace.centre);
  // continuous force: the weakest of the six axis directions with compensation on
  const AxisForces f = max_axis_forces(LumpedGravity::from_point_mass(model).torque(ik.alpha, J), J,
                                       model.joint_torque_nominal);
  c.max_force_n = *std::min_element(f.n.begin(), f.n.end());
  // stiffness: the Colgate-Schenkel bound K < 2 b / T on the least damped direction,
  // with b the joint viscous friction seen at the handle (J^-T B J^-1), no virtual damping
  const PlantDef plant;
  const Eigen::Matrix3d J_inv = J.inverse();
  const Eigen::Matrix3d B = plant.viscous_nm_s_per_rad * J_inv.transpose() * J_inv;
  const double b_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(B).eigenvalues().minCoeff();
  c.max_stiffness_n_per_m = 2.0 * b_min * c.rate_hz;
  return c;
}

std::unique_ptr<Device> open_device(const std::string& name) {
  std::unique_ptr<Device> dev = make_device(parse_device_spec(name, name));
  dev->open();
  return dev;
}

}  // namespace hapto::device
