// custom_device.cpp: a vendor's device in hapto, the way you wrap its SDK. Every SDK gives
// the tool's position and takes a force: hapto's HapticDevice. This "SDK" moves the handle
// 5 mm into a floor whatever force it is sent; at rest the engine pushes back K * 5 mm.
#include <cmath>
#include <cstdio>

#include "hapto/device/haptic_device.hpp"
#include "hapto/engine/runtime/engine.hpp"

namespace {
using namespace hapto;

class VendorDevice final : public device::HapticDevice {
 public:
  VendorDevice() { caps_.name = "vendor arm"; }  // 3 DOF in, 3 out (the defaults)
  void open() override { open_ = true; }         // your SDK's open
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }
  bool read(device::ToolSample& s) noexcept override {    // your SDK's get-position
    const double into = 0.005 * std::min(1.0, t_ / 0.5);  // 5 mm in over 0.5 s, then held
    s.t = t_;
    s.sequence = ++sequence_;
    s.p_DT = Eigen::Vector3d(0.0, 0.0, -into);
    s.v_DT = Eigen::Vector3d(0.0, 0.0, t_ < 0.5 ? -0.01 : 0.0);
    return open_;
  }
  bool write(const device::ToolCommand& c) noexcept override {  // your SDK's set-force
    force_ = c.f_D;
    return open_;
  }
  bool write_zero() noexcept override { return write(device::ToolCommand{}); }
  bool advance(double dt) noexcept override {  // virtual time (a real device: return false)
    t_ += dt;
    return true;
  }
  const device::HapticCapabilities& capabilities() const noexcept override { return caps_; }
  Eigen::Vector3d force_ = Eigen::Vector3d::Zero();

 private:
  device::HapticCapabilities caps_;
  bool open_ = false;
  double t_ = 0.0;
  std::uint32_t sequence_ = 0;
};

}  // namespace

int main() {
  const engine::SceneModel scene = engine::compile_scene(
      engine::parse_scene_text("name: floor\nwalls:\n  - { point_m: [0, 0, 0], normal: [0, 0, 1], "
                               "stiffness_n_per_m: 800 }\n",
                               "custom_device.yaml"));
  VendorDevice dev;
  dev.open();
  engine::Engine eng(scene, dev, engine::engine_def_for(scene));
  eng.run_for(1.0);
  std::printf("force on the hand %.3f N (expected %.3f N)\n", dev.force_.z(), 800.0 * 0.005);
  return std::abs(dev.force_.z() - 4.0) < 0.04 ? 0 : 1;
}
