// path_device.hpp: a tool moved on a prescribed path through the real haptic loop, for the
// tests of effects and fixtures: each tick's force is a function of where the tool is.
#pragma once

#include <cstdint>
#include <functional>
#include <utility>

#include <Eigen/Core>

#include "hapto/device/haptic_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"

namespace hapto_test {

using namespace hapto::engine;
namespace device = hapto::device;

inline constexpr double kTick = 1e-3;

// a tool that is where path(t) says, with its velocity, each tick; the force sent is kept
class PathDevice final : public device::HapticDevice {
 public:
  using Path = std::function<void(double t, Eigen::Vector3d& p, Eigen::Vector3d& v)>;
  explicit PathDevice(Path path) : path_(std::move(path)) {
    caps_.name = "path";
    caps_.workspace = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(1.0)};
  }
  void open() override {}
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(device::ToolSample& s) noexcept override {
    s = device::ToolSample{};
    s.t = t_;
    s.sequence = ++sequence_;
    path_(t_, s.p_DT, s.v_DT);
    return true;
  }
  bool write(const device::ToolCommand& c) noexcept override {
    force_ = c.f_D;
    return true;
  }
  bool write_zero() noexcept override {
    force_.setZero();
    return true;
  }
  bool advance(double dt) noexcept override {
    t_ += dt;
    return true;
  }
  const device::HapticCapabilities& capabilities() const noexcept override { return caps_; }
  const Eigen::Vector3d& force() const noexcept { return force_; }

 private:
  Path path_;
  device::HapticCapabilities caps_;
  double t_ = 0.0;
  std::uint32_t sequence_ = 0;
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();
};

inline HapticLoopDef loop_def() {
  HapticLoopDef def;
  def.compute_budget_s = 1e9;  // virtual time
  def.force_ramp_s = 0.0;      // the law itself, not its fade-in
  def.max_force_n = 100.0;
  return def;
}

inline HapticWorld world_of(PrimitiveDef p) {
  HapticWorldDef def;
  def.primitives.push_back(p);
  return HapticWorld(std::move(def));
}

// runs the loop for `ticks` on the path; each tick's (position, velocity, force) to `seen`
inline void run_path(const HapticWorld& world, PathDevice::Path path, int ticks,
                     const std::function<void(const Eigen::Vector3d&, const Eigen::Vector3d&,
                                              const Eigen::Vector3d&, const HapticState&)>& seen) {
  PathDevice dev(path);
  HapticLoop loop(dev, world, loop_def());
  for (int k = 0; k < ticks; ++k) {
    Eigen::Vector3d p, v;
    path(k * kTick, p, v);
    loop.tick();
    seen(p, v, dev.force(), loop.state());
    dev.advance(kTick);
  }
}

}  // namespace hapto_test
