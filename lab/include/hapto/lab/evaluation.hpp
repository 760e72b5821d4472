// evaluation.hpp: the paper's evaluation experiments (section V) against any device.
//
// Each experiment drives the device with the impedance controller of Fig. 5,
// tau = G(alpha) + J^T F, at the device's rate, with the end effector clamped to a 3-axis
// force sensor as in Fig. 9. On the simulated device the clamp and the sensor are the
// plant's fixture; a real device needs a ForceSensor implementation for its sensor.
#pragma once

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/device/device.hpp"
#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/identification.hpp"

namespace hapto::lab {

// the Fig. 9 set-up: clamp the end effector at a point and read the force it exerts
class ForceSensor {
 public:
  virtual ~ForceSensor() = default;
  // bring the end effector to p (frame D) and clamp it there; false if it cannot
  virtual bool clamp(const Eigen::Vector3d& p) = 0;
  virtual void release() = 0;
  // force the end effector exerts on the sensor, frame D [N]
  virtual Eigen::Vector3d force() = 0;
};

// the simulated device's fixture as a ForceSensor; nullptr for other devices
std::unique_ptr<ForceSensor> builtin_force_sensor(device::Device& device);

// the controller of Fig. 5 on one device: one call per period
class ImpedanceController {
 public:
  ImpedanceController(device::Device& device, device::LumpedGravity gravity);
  // read, forward kinematics, tau = [G] + J^T F, write; then the period passes (virtual
  // time: the device advances; real time: an absolute-deadline sleep). false on a fault,
  // after commanding zero torque.
  bool tick(const Eigen::Vector3d& force_n, bool compensate_gravity);
  double period_s() const { return period_; }
  const Eigen::Vector3d& last_torque() const { return last_tau_; }
  const device::JointSample& last_sample() const { return sample_; }
  const device::LumpedGravity& gravity() const { return gravity_; }

 private:
  device::Device& device_;
  device::LumpedGravity gravity_;
  double period_;
  device::JointSample sample_;
  Eigen::Vector3d last_tau_ = Eigen::Vector3d::Zero();
  bool real_time_started_ = false;
  double next_deadline_s_ = 0.0;
};

struct EvalDef {
  double settle_s = 1.0;              // before compensation (Fig. 10 shows ~1 s)
  double compensated_s = 2.0;         // after compensation is enabled
  double average_last_s = 1.0;        // residual statistics over the end of that phase
  double ramp_n_per_s = 1.0;          // 0.001 N per millisecond (section V-B)
  double sensor_rate_hz = 12.5;       // force sensor sampling (section V-B)
  double tracking_amplitude_n = 5.0;  // section V-C
  double tracking_period_s = 20.0;    // one triangle 0 -> +A -> -A -> 0
  int identification_grid_n = 3;      // poses for identifying gravity on the device
  double identification_settle_s = 0.6;
  int threads = 2;  // independent runs in parallel (simulated devices)
};

// the shorter phases and faster ramps of a smoke run (`hapto experiment ... --quick`,
// hapto.eval.*(quick=True))
EvalDef quick_eval_def();

// --- gravity compensation (Figs. 10-11) ---
struct GravityPoint {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  Eigen::Vector3d before_n = Eigen::Vector3d::Zero();  // sensor force, uncompensated
  double residual_mean_n = 0.0, residual_std_n = 0.0;  // |F| with the nominal model
  double residual_identified_mean_n = 0.0, residual_identified_std_n = 0.0;
};
struct GravityResult {
  std::vector<GravityPoint> points;  // Table I order
  double mean_residual_n = 0.0;      // over the nine points, nominal model
  double mean_residual_identified_n = 0.0;
  double fig10_load_n = 0.0;                  // -z force before compensation at Fig. 10's point
  std::vector<double> fig10_t_s, fig10_fz_n;  // the Fig. 10 curve (compensation at settle_s)
  device::LumpedGravity identified;
  int identification_poses = 0;
};

// --- static response (Figs. 12-14) ---
struct StaticAxis {
  std::string axis;                                   // "x", "y", "z"
  std::vector<double> t_s, command_n, measured_n;     // sampled at sensor_rate_hz
  double max_positive_n = 0.0, max_negative_n = 0.0;  // measured at nominal current
};
struct StaticResult {
  std::array<StaticAxis, 3> axes;
  std::array<double, 6> max_continuous_force_n{};  // +x -x +y -y +z -z magnitudes
};

// --- force tracking (Figs. 15-17) ---
struct TrackingAxis {
  std::string axis;
  std::vector<double> t_s, command_n, measured_n;
  double rms_error_n = 0.0, max_error_n = 0.0;
};
struct TrackingResult {
  std::array<TrackingAxis, 3> axes;
};

// a device factory, so that independent runs can use fresh devices in parallel
using DeviceFactory = std::function<std::unique_ptr<device::Device>()>;

GravityResult run_gravity_experiment(const DeviceFactory& make, const EvalDef& def = {});
StaticResult run_static_experiment(const DeviceFactory& make, const EvalDef& def = {});
TrackingResult run_tracking_experiment(const DeviceFactory& make, const EvalDef& def = {});

// identify the lumped gravity parameters on the device itself: clamp at a grid of poses,
// zero torque, and read the holding torque off the sensor (G = -J^T F)
device::IdentificationResult identify_on_device(device::Device& device, ForceSensor& sensor,
                                                const EvalDef& def = {});

}  // namespace hapto::lab
