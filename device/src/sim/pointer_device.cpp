// pointer_device.cpp: the pointer's target, its slew-limited follower and its clock.
#include "hapto/device/sim/pointer_device.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "hapto/core/clock.hpp"

namespace hapto::device {

namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("PointerDeviceDef.") + field + " " + what);
}

}  // namespace

void check(const PointerDeviceDef& d) {
  require(d.workspace.centre.allFinite(), "workspace.centre", "must be finite");
  require(d.workspace.half_extent.allFinite() && (d.workspace.half_extent.array() > 0.0).all(),
          "workspace.half_extent", "must be finite and positive");
  require(d.start_position.allFinite(), "start_position", "must be finite");
  require(d.max_speed_m_per_s > 0.0 && std::isfinite(d.max_speed_m_per_s), "max_speed_m_per_s",
          "must be positive");
  require(d.max_force_n > 0.0 && std::isfinite(d.max_force_n), "max_force_n", "must be positive");
  require(d.rate_hz >= 100.0 && d.rate_hz <= 10000.0, "rate_hz", "must be within 100 .. 10000");
}

void PointerDevice::Vec3Atomic::store(const Eigen::Vector3d& v) noexcept {
  x.store(v.x(), std::memory_order_relaxed);
  y.store(v.y(), std::memory_order_relaxed);
  z.store(v.z(), std::memory_order_relaxed);
}

Eigen::Vector3d PointerDevice::Vec3Atomic::load() const noexcept {
  return {x.load(std::memory_order_relaxed), y.load(std::memory_order_relaxed),
          z.load(std::memory_order_relaxed)};
}

PointerDevice::PointerDevice(PointerDeviceDef def) : def_(def) {
  check(def_);
  caps_.name = "pointer";
  caps_.dof_in = 3;
  caps_.dof_out = 0;  // no motor: the force is reported, not pushed
  caps_.workspace = def_.workspace;
  caps_.max_force_n = def_.max_force_n;
  caps_.max_stiffness_n_per_m = 0.0;
  caps_.rate_hz = def_.rate_hz;
  x_ = goal_ = clamp(def_.start_position);
  target_.store(x_);
  position_.store(x_);
}

Eigen::Vector3d PointerDevice::clamp(const Eigen::Vector3d& p) const noexcept {
  const Eigen::Vector3d lo = def_.workspace.centre - def_.workspace.half_extent;
  const Eigen::Vector3d hi = def_.workspace.centre + def_.workspace.half_extent;
  return p.cwiseMax(lo).cwiseMin(hi);
}

void PointerDevice::set_target(const Eigen::Vector3d& p_D) noexcept {
  if (!p_D.allFinite()) return;
  const Eigen::Vector3d p = clamp(p_D);
  while (writing_.test_and_set(std::memory_order_acquire)) {
  }
  seq_.fetch_add(1, std::memory_order_acq_rel);  // odd: being written
  target_.store(p);
  seq_.fetch_add(1, std::memory_order_release);  // even: whole
  writing_.clear(std::memory_order_release);
}

bool PointerDevice::read_target(Eigen::Vector3d& out) const noexcept {
  const std::uint32_t before = seq_.load(std::memory_order_acquire);
  if (before & 1u) return false;
  const Eigen::Vector3d p = target_.load();
  std::atomic_thread_fence(std::memory_order_acquire);
  if (seq_.load(std::memory_order_relaxed) != before) return false;
  out = p;
  return true;
}

Eigen::Vector3d PointerDevice::target() const noexcept {
  Eigen::Vector3d p;
  while (!read_target(p)) {
  }
  return p;
}

Eigen::Vector3d PointerDevice::position() const noexcept { return position_.load(); }
Eigen::Vector3d PointerDevice::last_force() const noexcept { return force_.load(); }

void PointerDevice::open() {
  open_ = true;
  wall_start_s_ = monotonic_seconds() - t_;
  t_moved_ = t_;
}

void PointerDevice::move_to(double t) noexcept {
  const double dt = t - t_moved_;
  if (!(dt > 0.0)) return;
  read_target(goal_);  // a read that overlapped a write keeps the last goal
  const Eigen::Vector3d step = goal_ - x_;
  const double reach = def_.max_speed_m_per_s * dt;
  const double n = step.norm();
  const Eigen::Vector3d moved = n > reach ? Eigen::Vector3d(step * (reach / n)) : step;
  x_ += moved;
  v_ = moved / dt;
  t_moved_ = t;
  position_.store(x_);
}

bool PointerDevice::advance(double dt) noexcept {
  if (!def_.virtual_time) return false;
  t_ += dt;
  return true;
}

bool PointerDevice::read(ToolSample& s) noexcept {
  if (!open_) return false;
  if (!def_.virtual_time) t_ = monotonic_seconds() - wall_start_s_;
  move_to(t_);
  s = ToolSample{};
  s.t = t_;
  s.sequence = ++sequence_;
  s.status = kStatusOk;
  s.p_DT = x_;
  s.v_DT = v_;
  return true;
}

bool PointerDevice::write(const ToolCommand& c) noexcept {
  if (!open_) return false;
  force_.store(c.f_D.allFinite() ? c.f_D : Eigen::Vector3d::Zero());
  return true;
}

bool PointerDevice::write_zero() noexcept {
  force_.store(Eigen::Vector3d::Zero());
  return open_;
}

}  // namespace hapto::device
