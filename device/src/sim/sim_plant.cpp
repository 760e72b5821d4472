// sim_plant.cpp: Lagrangian dynamics of the reference model, integrated by RK4.
//
// State layout (kStates = 17):
//   0-2  alpha        delta joint angles [rad]
//   3-5  alpha_dot    [rad/s]
//   6-8  tau_motor    actual motor torque after the current loop, joint side [N m]
//   9-11 motor angle  joint side (motor angle / ratio), with the cable on [rad]
//  12-14 motor rate   [rad/s]
//  15   gripper, 16 gripper rate
#include "hapto/device/sim/sim_plant.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

#include "hapto/device/model/reference_dynamics.hpp"
#include "hapto/device/model/reference_model.hpp"

namespace hapto::device {

namespace {

constexpr double kFdStep = 1e-7;  // [rad] for the mass-matrix derivative

// the transmission's dead band: zero inside +-half, linear outside
double dead_band(double x, double half) {
  if (x > half) return x - half;
  if (x < -half) return x + half;
  return 0.0;
}

double rotor_inertia_at_joint(const DeviceModel& m) {
  return m.drive.rotor_inertia * m.drive.capstan_ratio * m.drive.capstan_ratio;
}

}  // namespace

SimPlant::SimPlant(const DeviceModel& model, PlantDef def) : model_(model), def_(std::move(def)) {}

void SimPlant::reset(const Eigen::Vector3d& alpha) {
  x_.setZero();
  x_.segment<3>(0) = alpha;
  x_.segment<3>(9) = alpha;
  w_motor_ = w_hand_ = w_friction_ = 0.0;
  hand_anchor_ = position();
}

void SimPlant::set_hand(const HandDef& hand) {
  hand_ = hand;
  hand_anchor_ = position();
  if (hand.active && hand.gripper_start_rad >= 0.0) {
    x_[15] =
        std::clamp(hand.gripper_start_rad, model_.limits.gripper_min, model_.limits.gripper_max);
    x_[16] = 0.0;
  }
}

Eigen::Vector3d SimPlant::position() const {
  return forward_kinematics(model_.geometry, alpha()).p;
}

Eigen::Vector3d SimPlant::wrist() const {
  return (hand_.active && hand_.wrist) ? hand_.wrist(t_) : Eigen::Vector3d::Zero().eval();
}

Eigen::Vector3d SimPlant::sensor_force() const {
  if (!sensor_.active) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d p = position();
  const Eigen::Matrix3d J = jacobian(model_.geometry, alpha(), p);
  // the sensor pushes back on the device; the device pushes the sensor the other way
  return sensor_.stiffness_n_per_m * (p - sensor_.anchor) +
         sensor_.damping_n_s_per_m * (J * alpha_dot());
}

bool SimPlant::mass_matrix(const Eigen::Vector3d& alpha, Eigen::Matrix3d& M) const noexcept {
  ReferenceDynamics d;
  if (!reference_dynamics(model_, alpha, d)) return false;
  M = d.M;
  if (hand_.active) M += hand_.mass_kg * d.J.transpose() * d.J;
  if (!def_.cable) M.diagonal().array() += rotor_inertia_at_joint(model_);
  return true;
}

double SimPlant::kinetic_energy() const {
  Eigen::Matrix3d M;
  if (!mass_matrix(alpha(), M)) return 0.0;
  double T = 0.5 * alpha_dot().dot(M * alpha_dot());
  if (def_.cable) T += 0.5 * rotor_inertia_at_joint(model_) * x_.segment<3>(12).squaredNorm();
  return T + 0.5 * def_.gripper_inertia_kg_m2 * gripper_dot() * gripper_dot();
}

double SimPlant::potential_energy() const {
  double V = reference_gravity(model_, alpha()).potential;
  if (def_.cable) {
    const double half = 0.5 * def_.backlash_rad;
    for (int i = 0; i < 3; ++i) {
      const double s = dead_band(x_[9 + i] - x_[i], half);
      V += 0.5 * def_.cable_stiffness_nm_per_rad * s * s;
    }
  }
  if (sensor_.active)
    V += 0.5 * sensor_.stiffness_n_per_m * (position() - sensor_.anchor).squaredNorm();
  return V;
}

void SimPlant::derivative(double t, const State& x, const Eigen::Vector3d& tau_cmd, double g_cmd,
                          State& dx, Eigen::Vector3d& works) const noexcept {
  dx.setZero();
  works.setZero();
  const Eigen::Vector3d a = x.segment<3>(0);
  const Eigen::Vector3d ad = x.segment<3>(3);
  const Eigen::Vector3d tau_m = x.segment<3>(6);

  // mass matrix, gravity and kinematics of the reference model at alpha
  ReferenceDynamics d;
  if (!reference_dynamics(model_, a, d)) return;  // out of reach: freeze
  Eigen::Matrix3d M = d.M;
  if (hand_.active) M += hand_.mass_kg * d.J.transpose() * d.J;
  if (!def_.cable) M.diagonal().array() += rotor_inertia_at_joint(model_);

  // velocity-product terms: M_dot a' - 1/2 d(a'^T M a')/da, with dM/da_k by differences
  Eigen::Vector3d coriolis = Eigen::Vector3d::Zero();
  Eigen::Matrix3d M_dot = Eigen::Matrix3d::Zero();
  for (int k = 0; k < 3; ++k) {
    // forward differences: the error, O(step), is far below the integration error
    Eigen::Vector3d hi = a;
    hi[k] += kFdStep;
    Eigen::Matrix3d M_hi;
    if (!mass_matrix(hi, M_hi)) return;
    const Eigen::Matrix3d dM = (M_hi - M) / kFdStep;
    M_dot += dM * ad[k];
    coriolis[k] -= 0.5 * ad.dot(dM * ad);
  }
  coriolis += M_dot * ad;

  // current loop: first-order lag towards the saturated command
  const double limit = def_.limit_to_peak ? model_.joint_torque_peak : 1e300;
  const Eigen::Vector3d target = tau_cmd.cwiseMax(-limit).cwiseMin(limit);
  if (def_.current_lag_s > 0.0) dx.segment<3>(6) = (target - tau_m) / def_.current_lag_s;
  const Eigen::Vector3d tau_motor = def_.current_lag_s > 0.0 ? tau_m : target;

  // transmission: rigid, or a cable spring with backlash between motor and joint
  Eigen::Vector3d tau_joint = tau_motor;
  if (def_.cable) {
    const double half = 0.5 * def_.backlash_rad;
    for (int i = 0; i < 3; ++i) {
      const double stretch = dead_band(x[9 + i] - a[i], half);
      const double rate = stretch != 0.0 ? x[12 + i] - ad[i] : 0.0;
      tau_joint[i] =
          def_.cable_stiffness_nm_per_rad * stretch + def_.cable_damping_nm_s_per_rad * rate;
    }
    const double Jm = rotor_inertia_at_joint(model_);
    dx.segment<3>(9) = x.segment<3>(12);
    dx.segment<3>(12) = (tau_motor - tau_joint) / Jm;
    works[0] = tau_motor.dot(x.segment<3>(12));
    const Eigen::Vector3d cable_rate = x.segment<3>(12) - ad;
    for (int i = 0; i < 3; ++i) {
      const double stretch = dead_band(x[9 + i] - a[i], half);
      if (stretch != 0.0)
        works[2] += def_.cable_damping_nm_s_per_rad * cable_rate[i] * cable_rate[i];
    }
  } else {
    works[0] = tau_motor.dot(ad);
    dx.segment<3>(9) = ad;  // motor follows the joint
    dx.segment<3>(12).setZero();
  }

  // joint friction: viscous and a smoothed Coulomb law
  Eigen::Vector3d friction;
  for (int i = 0; i < 3; ++i) {
    friction[i] = def_.viscous_nm_s_per_rad * ad[i] +
                  def_.coulomb_nm * std::tanh(ad[i] / def_.coulomb_smoothing_rad_s);
  }
  works[2] += friction.dot(ad);

  // the hand and the sensor act at the handle
  const Eigen::Vector3d p_dot = d.J * ad;
  Eigen::Vector3d f_ext = Eigen::Vector3d::Zero();
  if (hand_.active) {
    Eigen::Vector3d target_p = hand_anchor_, target_v = Eigen::Vector3d::Zero();
    if (hand_.target) hand_.target(t, target_p, target_v);
    const Eigen::Vector3d f_hand =
        hand_.stiffness_n_per_m * (target_p - d.p) + hand_.damping_n_s_per_m * (target_v - p_dot);
    works[1] = f_hand.dot(p_dot);
    f_ext += f_hand;
  }
  if (sensor_.active) {
    f_ext -= sensor_.stiffness_n_per_m * (d.p - sensor_.anchor) + sensor_.damping_n_s_per_m * p_dot;
    works[2] += sensor_.damping_n_s_per_m * p_dot.squaredNorm();
  }

  // M a'' = tau - friction - coriolis - G + J^T F
  const Eigen::Vector3d rhs = tau_joint - friction - coriolis - d.G + d.J.transpose() * f_ext;
  dx.segment<3>(0) = ad;
  dx.segment<3>(3) = M.ldlt().solve(rhs);

  // gripper: a sector on its motor, torque-driven, squeezed (closed) by the fingers
  const double squeeze = hand_.active && hand_.gripper_force_n
                             ? hand_.gripper_force_n(t) * hand_.gripper_lever_m
                             : 0.0;
  dx[15] = x[16];
  dx[16] =
      (g_cmd - squeeze - def_.gripper_viscous_nm_s_per_rad * x[16]) / def_.gripper_inertia_kg_m2;
}

void SimPlant::step(double h, const Eigen::Vector3d& tau_cmd, double gripper_tau_cmd) noexcept {
  // classic RK4; the work integrals ride along with the same weights
  const double g_lim = model_.gripper_torque_peak;
  const double g_cmd = std::clamp(gripper_tau_cmd, -g_lim, g_lim);
  State k1, k2, k3, k4;
  Eigen::Vector3d w1, w2, w3, w4;
  derivative(t_, x_, tau_cmd, g_cmd, k1, w1);
  derivative(t_ + 0.5 * h, x_ + 0.5 * h * k1, tau_cmd, g_cmd, k2, w2);
  derivative(t_ + 0.5 * h, x_ + 0.5 * h * k2, tau_cmd, g_cmd, k3, w3);
  derivative(t_ + h, x_ + h * k3, tau_cmd, g_cmd, k4, w4);
  x_ += (h / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  const Eigen::Vector3d w = (h / 6.0) * (w1 + 2.0 * w2 + 2.0 * w3 + w4);
  w_motor_ += w[0];
  w_hand_ += w[1];
  w_friction_ += w[2];
  t_ += h;
  if (def_.current_lag_s <= 0.0) {
    const double limit = def_.limit_to_peak ? model_.joint_torque_peak : 1e300;
    x_.segment<3>(6) = tau_cmd.cwiseMax(-limit).cwiseMin(limit);
  }
  // the gripper stays inside its mechanical stops
  const JointLimits& lim = model_.limits;
  if (x_[15] < lim.gripper_min || x_[15] > lim.gripper_max) {
    x_[15] = std::clamp(x_[15], lim.gripper_min, lim.gripper_max);
    x_[16] = 0.0;
  }
}

}  // namespace hapto::device
