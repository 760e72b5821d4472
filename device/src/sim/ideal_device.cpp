// ideal_device.cpp: the point mass, its exponential integrator and its clock.
#include "hapto/device/sim/ideal_device.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hapto/core/clock.hpp"

namespace hapto::device {

namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("IdealDeviceDef.") + field + " " + what);
}

}  // namespace

void check(const IdealDeviceDef& d) {
  require(d.mass_kg > 0.0 && std::isfinite(d.mass_kg), "mass_kg", "must be positive");
  require(d.damping_n_s_per_m >= 0.0 && std::isfinite(d.damping_n_s_per_m), "damping_n_s_per_m",
          "must be >= 0");
  require(d.max_force_n > 0.0 && std::isfinite(d.max_force_n), "max_force_n", "must be positive");
  require(d.internal_rate_hz >= 1000.0 && d.internal_rate_hz <= 1e6, "internal_rate_hz",
          "must be within 1 kHz .. 1 MHz");
  require(d.start_position.allFinite(), "start_position", "must be finite");
  require(d.rate_hz >= 100.0 && d.rate_hz <= 10000.0, "rate_hz", "must be within 100 .. 10000");
}

IdealDevice::IdealDevice(IdealDeviceDef def) : def_(def), x_(def.start_position) {
  check(def_);
  caps_.name = "ideal";
  caps_.dof_in = 3;
  caps_.dof_out = 3;
  caps_.workspace = def_.workspace;
  caps_.max_force_n = def_.max_force_n;
  // the Colgate-Schenkel bound K < 2 b / T with the device's own damping (0: none)
  caps_.max_stiffness_n_per_m = 2.0 * def_.damping_n_s_per_m * def_.rate_hz;
  caps_.rate_hz = def_.rate_hz;
}

void IdealDevice::open() {
  open_ = true;
  wall_start_s_ = monotonic_seconds() - t_;
}

Eigen::Vector3d IdealDevice::hand_force() const {
  if (!hand_.active) return Eigen::Vector3d::Zero();
  Eigen::Vector3d x_h = x_, v_h = Eigen::Vector3d::Zero();
  if (hand_.target) hand_.target(t_, x_h, v_h);
  return hand_.stiffness_n_per_m * (x_h - x_) + hand_.damping_n_s_per_m * (v_h - v_);
}

void IdealDevice::integrate_to(double t_end) noexcept {
  const double h_max = 1.0 / def_.internal_rate_hz;
  const double m = def_.mass_kg, b = def_.damping_n_s_per_m;
  while (t_ < t_end) {
    const double h = std::min(h_max, t_end - t_);
    // the forces held over the step; the damping exactly: v' = -b/m v + a
    const Eigen::Vector3d a = (f_ + hand_force()) / m;
    const double k = b / m;
    if (k * h < 1e-12) {
      x_ += h * v_ + 0.5 * h * h * a;
      v_ += h * a;
    } else {
      const double e = std::exp(-k * h);
      const Eigen::Vector3d v_inf = a / k;  // the velocity the damping settles at
      x_ += v_inf * h + (v_ - v_inf) * (1.0 - e) / k;
      v_ = v_inf + (v_ - v_inf) * e;
    }
    t_ += h;
    if (t_end - t_ < 1e-12) t_ = t_end;
  }
}

bool IdealDevice::read(ToolSample& s) noexcept {
  if (!open_) {
    s.status = kStatusLinkFault;
    return false;
  }
  // real time: integrate up to the clock first
  if (!def_.virtual_time) integrate_to(monotonic_seconds() - wall_start_s_);
  s.t = t_;
  s.sequence = ++sequence_;
  s.status = kStatusOk;
  s.p_DT = x_;
  s.v_DT = v_;
  s.R_DT.setIdentity();
  s.w_DT.setZero();
  s.gripper_rad = 0.0;
  s.gripper_rate_rad_per_s = 0.0;
  return true;
}

bool IdealDevice::write(const ToolCommand& c) noexcept {
  if (!c.f_D.allFinite()) {
    ++non_finite_;
    f_.setZero();
    return open_;
  }
  const double n = c.f_D.norm();
  f_ = n > def_.max_force_n ? Eigen::Vector3d(c.f_D * (def_.max_force_n / n)) : c.f_D;
  return open_;
}

bool IdealDevice::write_zero() noexcept {
  f_.setZero();
  return open_;
}

bool IdealDevice::advance(double dt) noexcept {
  if (!def_.virtual_time) return false;
  if (dt > 0.0) integrate_to(t_ + dt);
  return true;
}

}  // namespace hapto::device
