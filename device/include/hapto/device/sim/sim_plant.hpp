// sim_plant.hpp: the rigid-body plant behind the simulated device.
//
// State: the three delta joint angles and rates, the actual motor torques (first-order
// current loop), optionally the three motor angles and rates behind a compliant capstan
// cable with backlash, the gripper angle and rate, and the accumulated work of the
// motors and of the hand. The wrist is passive and follows the hand's scripted
// orientation kinematically.
//
// Dynamics (Lagrange): M(a) a'' + M'(a) a' - 1/2 d(a'^T M a')/da + G(a)
//                        = tau_joint - friction(a') + J^T (F_hand + F_sensor)
// with M and G of the reference model plus the hand's mass at the handle.
#pragma once

#include <functional>

#include <Eigen/Core>

#include "hapto/device/model/model.hpp"

namespace hapto::device {

struct PlantDef {
  double viscous_nm_s_per_rad = 0.004;    // joint viscous friction b [N m s/rad]
  double coulomb_nm = 0.003;              // joint Coulomb friction f_c [N m]
  double coulomb_smoothing_rad_s = 1e-3;  // tanh width of the Coulomb law [rad/s]
  double current_lag_s = 2.0e-4;          // current-loop time constant [s]; 0: none
  bool limit_to_peak = true;              // motor torque saturates at the peak current
  // capstan cable between motor and joint (the paper blames its hysteresis on backlash);
  // off: a rigid transmission
  bool cable = true;
  double cable_stiffness_nm_per_rad = 800.0;  // at the joint [N m/rad]
  double cable_damping_nm_s_per_rad = 0.05;   // [N m s/rad]
  double backlash_rad = 3.0e-4;               // total dead band at the joint [rad]
  double gripper_inertia_kg_m2 = 2.0e-5;      // gripper sector with reflected rotor
  double gripper_viscous_nm_s_per_rad = 1e-3;
};

// the operator: a mass-spring-damper pulling the handle towards a scripted target
struct HandDef {
  bool active = false;
  double mass_kg = 0.3;              // moves with the handle
  double stiffness_n_per_m = 300.0;  // grip stiffness
  double damping_n_s_per_m = 8.0;
  // target position and velocity at time t, frame D; empty: hold the grasp point
  std::function<void(double t, Eigen::Vector3d& p, Eigen::Vector3d& v)> target;
  std::function<Eigen::Vector3d(double t)> wrist;   // wrist angles over time (optional)
  std::function<double(double t)> gripper_force_n;  // squeeze, closing > 0 (optional) [N]
  double gripper_lever_m = 0.02;                    // fingers' lever on the gripper [m]
  double gripper_start_rad = -1.0;                  // gripper angle at set_hand (< 0: as is)
};

// Fig. 9: the end effector clamped to a stiff 3-axis force sensor
struct SensorDef {
  bool active = false;
  Eigen::Vector3d anchor = Eigen::Vector3d::Zero();  // clamp point, frame D [m]
  double stiffness_n_per_m = 2.0e4;                  // sensor + supporting bar [N/m]
  double damping_n_s_per_m = 250.0;                  // about 0.5 of critical with the device
};

class SimPlant {
 public:
  static constexpr int kStates = 17;  // see sim_plant.cpp for the layout
  using State = Eigen::Matrix<double, kStates, 1>;

  SimPlant(const DeviceModel& model, PlantDef def);

  // rest at joint angles alpha, motor angles (if any) matching; the clock runs on
  void reset(const Eigen::Vector3d& alpha);
  // one RK4 step of h seconds with motor torque commands tau_cmd [N m, joint side]
  void step(double h, const Eigen::Vector3d& tau_cmd, double gripper_tau_cmd) noexcept;
  // the clock jumps to t (if later), the state held: a gap the host could not integrate
  void skip_to(double t) noexcept { t_ = t > t_ ? t : t_; }

  void set_hand(const HandDef& hand);
  void set_sensor(const SensorDef& sensor) { sensor_ = sensor; }
  bool sensor_active() const noexcept { return sensor_.active; }
  bool hand_active() const noexcept { return hand_.active; }

  double time() const noexcept { return t_; }
  Eigen::Vector3d alpha() const noexcept { return x_.segment<3>(0); }
  Eigen::Vector3d alpha_dot() const noexcept { return x_.segment<3>(3); }
  Eigen::Vector3d motor_torque() const noexcept { return x_.segment<3>(6); }
  double gripper() const noexcept { return x_[15]; }
  double gripper_dot() const noexcept { return x_[16]; }
  Eigen::Vector3d wrist() const;
  Eigen::Vector3d position() const;  // platform centre, frame D [m]
  Eigen::Vector3d sensor_force() const;
  const State& state() const noexcept { return x_; }

  // energy bookkeeping [J]: kinetic, potential (reference gravity), work in by the
  // motors and by the hand (sensor, friction and lag excluded when they are off)
  double kinetic_energy() const;
  double potential_energy() const;
  double motor_work() const noexcept { return w_motor_; }
  double hand_work() const noexcept { return w_hand_; }
  double dissipated() const noexcept { return w_friction_; }

  const DeviceModel& model() const noexcept { return model_; }
  const PlantDef& def() const noexcept { return def_; }

 private:
  // dx/dt at (t, x); works receives the rates of motor work, hand work and dissipation
  void derivative(double t, const State& x, const Eigen::Vector3d& tau_cmd, double g_cmd, State& dx,
                  Eigen::Vector3d& works) const noexcept;
  // joint-space mass matrix with the hand at the handle and the rotors when rigid
  bool mass_matrix(const Eigen::Vector3d& alpha, Eigen::Matrix3d& M) const noexcept;

  DeviceModel model_;
  PlantDef def_;
  HandDef hand_;
  SensorDef sensor_;
  Eigen::Vector3d hand_anchor_ = Eigen::Vector3d::Zero();
  State x_ = State::Zero();
  double t_ = 0.0;
  double w_motor_ = 0.0, w_hand_ = 0.0, w_friction_ = 0.0;
};

}  // namespace hapto::device
