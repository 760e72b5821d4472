// reference_dynamics.cpp: mass matrix and gravity of the reference model in one pass.
//
// Every link's velocity is linear in the joint rates: for each unit rate e_k we build
// the linear and angular velocity of every link from p_dot = J e_k and the elbow
// velocity, and sum m v.v + w.I w (mass matrix) and m g v.z (gravity, by virtual work).
// reference_model.cpp's automatic differentiation of the potential is the independent
// check of the gravity part (tests/device/sim_plant_test.cpp).
#include "hapto/device/model/reference_dynamics.hpp"

#include <cmath>

#include "hapto/device/model/kinematics.hpp"

namespace hapto::device {

namespace {

Eigen::Matrix3d rot_y(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitY()).toRotationMatrix();
}
Eigen::Matrix3d rot_x(double t) {
  return Eigen::AngleAxisd(t, Eigen::Vector3d::UnitX()).toRotationMatrix();
}

// inertia about a fixed axis through the origin of the body's frame, axis along y
double axial_inertia(const LinkBody& b) {
  return b.inertia(1, 1) + b.mass * (b.com.x() * b.com.x() + b.com.z() * b.com.z());
}

// masses that only translate with the platform
double platform_mass(const ReferenceBodies& rb) {
  double m = rb.platform.mass + rb.handle.mass;
  for (const LinkBody& w : rb.wrist) m += w.mass;
  for (double k : rb.chain_mass_scale) m += k * rb.distal_link.mass;
  return m;
}

}  // namespace

bool reference_dynamics(const DeviceModel& model, const Eigen::Vector3d& alpha,
                        ReferenceDynamics& out) noexcept {
  const DeltaGeometry& g = model.geometry;
  const ReferenceBodies& rb = model.reference;
  const FkResult fk = forward_kinematics(g, alpha);
  if (fk.status != KinStatus::ok) return false;
  const Eigen::Vector3d p = fk.p;
  const Eigen::Matrix3d J = jacobian(g, alpha, p);
  out.p = p;
  out.J = J;

  // platform, wrist, handle and distal bars: m J^T J and m g J^T z
  const double m_plat = platform_mass(rb);
  out.M = m_plat * J.transpose() * J;
  out.G = m_plat * model.gravity * J.row(2).transpose();

  for (int i = 0; i < 3; ++i) {
    const double k = rb.chain_mass_scale[static_cast<std::size_t>(i)];
    const Eigen::Matrix3d& R_DC = chain_rotation(i);
    // capstan and proximal bar rotate about y of C_i through the joint (0, 0, a)
    out.M(i, i) += k * (axial_inertia(rb.capstan) + axial_inertia(rb.proximal_link));
    // gravity of the rotating parts: d/da of z(R_DK com) = z(R_DC (Ry(a+pi/2) com)_xz)
    for (const LinkBody* b : {&rb.capstan, &rb.proximal_link}) {
      const Eigen::Vector3d c = b->com;
      // d/da Ry(a) c = (c_x (-sin a) + c_z cos a, 0, -c_x cos a - c_z sin a)
      const Eigen::Vector3d dc(-c.x() * std::sin(alpha[i]) + c.z() * std::cos(alpha[i]), 0.0,
                               -c.x() * std::cos(alpha[i]) - c.z() * std::sin(alpha[i]));
      out.G[i] += k * b->mass * model.gravity * (R_DC * dc).z();
    }

    // the rods: origin at the elbow +- spacing/2, y axis along the rod
    const Eigen::Vector3d elbow_C(g.R * std::sin(alpha[i]), 0.0, g.a + g.R * std::cos(alpha[i]));
    const Eigen::Vector3d delbow_C(g.R * std::cos(alpha[i]), 0.0, -g.R * std::sin(alpha[i]));
    const Eigen::Vector3d end_C = R_DC.transpose() * p + Eigen::Vector3d(0, 0, g.b);
    const Eigen::Vector3d u = (end_C - elbow_C) / g.l;
    const double gamma = std::acos(std::clamp(u.y(), -1.0, 1.0));
    const double beta = std::atan2(u.x(), u.z());
    const double s_gamma = std::sin(gamma);
    const Eigen::Matrix3d R_CB = rot_y(beta);
    const Eigen::Matrix3d R_DR = R_DC * R_CB * rot_x(gamma);
    const Eigen::Vector3d r_com_D = R_DR * rb.rod.com;  // origin -> com, frame D
    const Eigen::Matrix3d I_D = R_DR * rb.rod.inertia * R_DR.transpose();
    // velocity of the rod's com and its angular velocity per unit rate of joint j
    Eigen::Matrix3d Jv, Jw;
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d v_end_C = R_DC.transpose() * J.col(j);
      const Eigen::Vector3d v_elbow_C = (i == j) ? delbow_C : Eigen::Vector3d::Zero().eval();
      const Eigen::Vector3d u_dot = (v_end_C - v_elbow_C) / g.l;
      // u = (sb sg, cg, cb sg): gamma = acos(u_y), beta = atan2(u_x, u_z)
      const double gamma_dot = -u_dot.y() / s_gamma;
      const double beta_dot = (u_dot.x() * u.z() - u.x() * u_dot.z()) / (s_gamma * s_gamma);
      const Eigen::Vector3d w_C =
          beta_dot * Eigen::Vector3d::UnitY() + R_CB * (gamma_dot * Eigen::Vector3d::UnitX());
      const Eigen::Vector3d w_D = R_DC * w_C;
      Jw.col(j) = w_D;
      Jv.col(j) = R_DC * v_elbow_C + w_D.cross(r_com_D);
    }
    const double m_rods = 2.0 * k * rb.rod.mass;  // both rods move alike
    out.M += m_rods * Jv.transpose() * Jv + 2.0 * k * Jw.transpose() * I_D * Jw;
    out.G += m_rods * model.gravity * Jv.row(2).transpose();
  }
  return true;
}

}  // namespace hapto::device
