// gravity.cpp: the point-mass model of eqs. (8)-(13).
#include "hapto/device/model/gravity.hpp"

namespace hapto::device {

LumpedGravity LumpedGravity::from_point_mass(const DeviceModel& model) {
  const PointMassParams& pm = model.point_mass;
  LumpedGravity out;
  out.gravity = model.gravity;
  out.m_e = pm.m_e;
  for (int i = 0; i < 3; ++i) {
    const double cos_phi = std::cos(kChainPhi[static_cast<std::size_t>(i)]);
    // -T_d of eq. (12): capstan centroid at r, a quarter turn behind the arm
    out.c[i] = pm.m_d * pm.r * cos_phi;
    // -T_p of eq. (13): rods' proximal share at the elbow, radius R
    out.s[i] = -pm.m_p * model.geometry.R * cos_phi;
  }
  return out;
}

Eigen::Matrix3d point_mass_inertia(const DeviceModel& model, const Eigen::Matrix3d& J) {
  return model.point_mass.joint_inertia * Eigen::Matrix3d::Identity() +
         model.point_mass.m_e * J.transpose() * J;
}

Eigen::Matrix3d point_mass_coriolis(const DeviceModel& model, const Eigen::Matrix3d& J,
                                    const Eigen::Matrix3d& J_dot) {
  return model.point_mass.m_e * J.transpose() * J_dot;
}

}  // namespace hapto::device
