// model.hpp: the immutable description of a 7-DOF modified-delta haptic interface.
//
// A DeviceModel is what a device *is*: geometry, masses, drive train and limits. It is
// loaded once (model_io.hpp) and then only read. SI units throughout; angles in rad.
// Frame D (device base): origin at the centre of the triangle of the three actuated
// joints, x along the delta axis (towards the handle), z up, gravity along -z.
#pragma once

#include <array>
#include <string>

#include <Eigen/Core>

namespace hapto::device {

// chain i is chain 1 rotated by phi_i = 0, 120, 240 deg about x, eq. (1)
inline constexpr std::array<double, 3> kChainPhi{0.0, 2.0943951023931953, 4.1887902047863905};

// the delta mechanism of eq. (2)
struct DeltaGeometry {
  double a = 0.0;  // base radius: axis -> actuated joint [m]
  double b = 0.0;  // platform radius: P -> distal joint of the parallelogram [m]
  double R = 0.0;  // capstan radius: actuated joint -> elbow [m]
  double l = 0.0;  // parallelogram (rod) length [m]
};

// the point-mass gravity model of eqs. (10)-(13): what the controller compensates
struct PointMassParams {
  double m_e = 0.0;            // end effector incl. wrist, handle and the rods' distal share [kg]
  double m_d = 0.0;            // semi-circular capstan, per chain [kg]
  double m_p = 0.0;            // parallel rods' share lumped at the elbow, per chain [kg]
  double r = 0.0;              // capstan centroid distance from its joint [m]
  double joint_inertia = 0.0;  // I of eq. (8), per joint, incl. reflected rotor [kg m^2]
};

// one rigid link of the reference model (stands in for the paper's Adams prototype)
struct LinkBody {
  double mass = 0.0;                                  // [kg]
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // in the link frame [m]
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the com, link axes [kg m^2]
};

// the distributed-mass reference model: every link a rigid body; see reference_model.hpp
// for the link frames in which each com is expressed
struct ReferenceBodies {
  LinkBody capstan;               // per chain, frame: capstan (rotates with alpha_i)
  LinkBody proximal_link;         // per chain, parallelogram bar at the elbow, frame: capstan
  LinkBody rod;                   // each of the two rods per chain, frame: rod (x along the rod)
  LinkBody distal_link;           // per chain, parallelogram bar at the platform, frame: base
  double rod_spacing = 0.0;       // distance between the two rods of a parallelogram [m]
  LinkBody platform;              // moving platform, frame: base (it only translates)
  std::array<LinkBody, 3> wrist;  // wrist links after theta_x, theta_y, theta_z
  LinkBody handle;                // handle with gripper, frame: last wrist link
  std::array<double, 3> chain_mass_scale{1.0, 1.0, 1.0};  // per-chain manufacturing spread
};

struct DriveTrain {
  double capstan_ratio = 1.0;      // motor turns per joint turn
  double torque_constant = 0.0;    // motor k_t [N m / A]
  double current_nominal = 0.0;    // continuous current [A]
  double current_peak = 0.0;       // peak current [A]
  double rotor_inertia = 0.0;      // motor rotor [kg m^2]
  int encoder_counts_per_rev = 0;  // quadrature counts per motor revolution
  // gripper
  double gripper_ratio = 1.0;              // motor turns per gripper-sector turn
  double gripper_torque_constant = 0.0;    // [N m / A]
  double gripper_current_nominal = 0.0;    // [A]
  double gripper_current_peak = 0.0;       // [A]
  int gripper_encoder_counts_per_rev = 0;  // per motor revolution
};

struct JointLimits {
  double alpha_min = 0.0, alpha_max = 0.0;              // actuated delta joints [rad]
  Eigen::Vector3d wrist_min = Eigen::Vector3d::Zero();  // theta_x, theta_y, theta_z [rad]
  Eigen::Vector3d wrist_max = Eigen::Vector3d::Zero();
  double gripper_min = 0.0, gripper_max = 0.0;  // gripper angle [rad]
};

// the box in which the device promises reach, dexterity and force (centre = benchmark pose)
struct Workspace {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();       // [m]
  Eigen::Vector3d half_extent = Eigen::Vector3d::Zero();  // [m]
};

struct DeviceModel {
  std::string name;
  std::string source;     // file it was loaded from, for messages
  double gravity = 9.81;  // [m/s^2], acting along -z of frame D
  DeltaGeometry geometry;
  PointMassParams point_mass;
  ReferenceBodies reference;
  DriveTrain drive;
  JointLimits limits;
  Workspace workspace;

  // derived, filled by finalize(): continuous and peak joint torques [N m]
  double joint_torque_nominal = 0.0;
  double joint_torque_peak = 0.0;
  double gripper_torque_nominal = 0.0;
  double gripper_torque_peak = 0.0;
};

// fills the derived fields from the primary ones
void finalize(DeviceModel& model);

}  // namespace hapto::device
