// eval_rig.cpp: the impedance controller of Fig. 5 and the simulated sensor fixture.
#include <cerrno>
#include <cmath>
#include <ctime>

#include "hapto/core/clock.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/lab/evaluation.hpp"

namespace hapto::lab {

namespace {

// the plant's Fig. 9 fixture: a stiff spring at the clamp point
class SimSensor final : public ForceSensor {
 public:
  explicit SimSensor(device::SimDevice& dev) : dev_(dev) {}
  bool clamp(const Eigen::Vector3d& p) override {
    if (!dev_.place_at(p)) return false;
    dev_.clamp_to_sensor(p);
    return true;
  }
  void release() override { dev_.unclamp(); }
  Eigen::Vector3d force() override { return dev_.sensor_force(); }

 private:
  device::SimDevice& dev_;
};

}  // namespace

EvalDef quick_eval_def() {
  return EvalDef{.settle_s = 0.5,
                 .compensated_s = 1.0,
                 .average_last_s = 0.5,
                 .ramp_n_per_s = 4.0,
                 .tracking_period_s = 6.0,
                 .identification_settle_s = 0.4};
}

std::unique_ptr<ForceSensor> builtin_force_sensor(device::Device& device) {
  if (auto* sim = dynamic_cast<device::SimDevice*>(&device))
    return std::make_unique<SimSensor>(*sim);
  return nullptr;
}

ImpedanceController::ImpedanceController(device::Device& device, device::LumpedGravity gravity)
    : device_(device), gravity_(gravity), period_(1.0 / device.capabilities().rate_hz) {}

bool ImpedanceController::tick(const Eigen::Vector3d& force_n, bool compensate_gravity) {
  // read the joints; a fault means zero torque
  bool ok = device_.read(sample_) &&
            !(sample_.status & (device::kStatusLinkFault | device::kStatusWatchdog));
  // kinematics and the command tau = G + J^T F
  device::JointCommand cmd;
  if (ok) {
    const device::FkResult fk = device::forward_kinematics(device_.model().geometry, sample_.alpha);
    ok = fk.status == device::KinStatus::ok;
    if (ok) {
      const Eigen::Matrix3d J = device::jacobian(device_.model().geometry, sample_.alpha, fk.p);
      cmd.tau = J.transpose() * force_n;
      if (compensate_gravity) cmd.tau += gravity_.torque(sample_.alpha, J);
    }
  }
  if (ok) {
    device_.write(cmd);
  } else {
    device_.write_zero();
  }
  last_tau_ = device_.last_sent().tau;
  // the period passes: the simulated clock, or an absolute deadline
  if (!device_.advance(period_)) {
    if (!real_time_started_) {
      next_deadline_s_ = monotonic_seconds();
      real_time_started_ = true;
    }
    next_deadline_s_ += period_;
    sleep_until_seconds(next_deadline_s_);
  }
  return ok;
}

}  // namespace hapto::lab
