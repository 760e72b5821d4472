// sim_device.cpp: the simulated interface around the plant: clock, encoders, names.
#include "hapto/device/sim/sim_device.hpp"

#include <cmath>
#include <ctime>
#include <stdexcept>

#include "hapto/core/clock.hpp"
#include "hapto/device/model/kinematics.hpp"

namespace hapto::device {

namespace {

constexpr double kTwoPi = 6.283185307179586;
constexpr int kWristCountsPerRev = 4096;  // wrist encoders sit on the joints

}  // namespace

double quantize_angle(double angle, int counts_per_rev, double ratio) noexcept {
  const double per_count = kTwoPi / (static_cast<double>(counts_per_rev) * ratio);
  return std::round(angle / per_count) * per_count;
}

SimDevice::SimDevice(DeviceModel model, SimDef def)
    : Device(std::move(model)), def_(std::move(def)), plant_(this->model(), def_.plant) {
  if (!(def_.internal_rate_hz >= 10000.0)) {
    throw std::invalid_argument("SimDef.internal_rate_hz must be at least 10 kHz");
  }
  if (!(def_.max_catch_up_s >= 1.0 / def_.internal_rate_hz)) {
    throw std::invalid_argument("SimDef.max_catch_up_s must be at least one internal step");
  }
  const Eigen::Vector3d start =
      def_.start_position.isZero() ? this->model().workspace.centre : def_.start_position;
  if (!place_at(start)) throw std::invalid_argument("SimDef.start_position is unreachable");
}

void SimDevice::open() {
  open_ = true;
  wall_start_s_ = def_.wall_clock() - plant_.time();
}

void SimDevice::close() noexcept { open_ = false; }

bool SimDevice::place_at(const Eigen::Vector3d& p) {
  const IkResult ik = inverse_kinematics(model().geometry, p, &model().limits);
  if (ik.status != KinStatus::ok) return false;
  plant_.reset(ik.alpha);
  last_read_t_ = -1.0;
  return true;
}

void SimDevice::clamp_to_sensor(const Eigen::Vector3d& p, const SensorDef& sensor) {
  SensorDef s = sensor;
  s.active = true;
  s.anchor = p;
  plant_.set_sensor(s);
}

bool SimDevice::advance(double dt) noexcept {
  if (!def_.virtual_time) return false;
  if (!(dt > 0.0)) return true;
  // whole internal steps of at most 1/internal_rate
  const long steps = std::max(1L, std::lround(std::ceil(dt * def_.internal_rate_hz - 1e-9)));
  const double h = dt / static_cast<double>(steps);
  const JointCommand& cmd = last_sent();
  for (long k = 0; k < steps; ++k) plant_.step(h, cmd.tau, cmd.gripper_tau);
  return true;
}

bool SimDevice::read(JointSample& s) noexcept {
  if (!open_) {
    s.status = kStatusLinkFault;
    return false;
  }

  // real time: catch the plant up with the monotonic clock
  if (!def_.virtual_time) {
    // the clock starts at the first read, not at open(): set-up time is not simulated
    if (!clock_started_) {
      wall_start_s_ = def_.wall_clock() - plant_.time();
      clock_started_ = true;
    }
    const double h = 1.0 / def_.internal_rate_hz;
    const double now = def_.wall_clock() - wall_start_s_;
    const double behind = now - def_.max_catch_up_s - plant_.time();
    if (behind > 0.0) {
      plant_.skip_to(plant_.time() + behind);
      skipped_s_ += behind;
    }
    const JointCommand& cmd = last_sent();
    int guard = 0;
    while (plant_.time() + h <= now && guard++ < 100000) plant_.step(h, cmd.tau, cmd.gripper_tau);
  }
  const DriveTrain& d = model().drive;
  s.t = plant_.time();
  s.sequence = ++sequence_;
  s.status = plant_.sensor_active() ? kStatusClamped : kStatusOk;
  // encoders: the delta encoders sit on the motors (behind the cable when there is one)
  const Eigen::Vector3d alpha_true =
      plant_.def().cable ? Eigen::Vector3d(plant_.state().segment<3>(9)) : plant_.alpha();
  Eigen::Vector3d alpha = alpha_true;
  Eigen::Vector3d wrist = plant_.wrist();
  double gripper = plant_.gripper();
  if (def_.quantize_encoders) {
    for (int i = 0; i < 3; ++i) {
      alpha[i] = quantize_angle(alpha_true[i], d.encoder_counts_per_rev, d.capstan_ratio);
      wrist[i] = quantize_angle(wrist[i], kWristCountsPerRev, 1.0);
    }
    gripper = quantize_angle(gripper, d.gripper_encoder_counts_per_rev, d.gripper_ratio);
  }
  // velocities: differences of what the encoders saw since the last read
  const double dt = s.t - last_read_t_;
  if (def_.quantize_encoders && last_read_t_ >= 0.0 && dt > 0.0) {
    s.alpha_dot = (alpha - last_alpha_q_) / dt;
  } else {
    s.alpha_dot = plant_.alpha_dot();
  }
  last_alpha_q_ = alpha;
  last_read_t_ = s.t;
  s.alpha = alpha;
  s.wrist = wrist;
  s.wrist_dot.setZero();
  s.gripper = gripper;
  s.gripper_dot = plant_.gripper_dot();
  return true;
}

bool SimDevice::send(const JointCommand& /*command*/) noexcept {
  // the guarded command is kept by Device::write (last_sent); advance() applies it
  return open_;
}

}  // namespace hapto::device
