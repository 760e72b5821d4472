// custom_device.cpp: the smallest program that implements the device interface and runs
// the engine with it.
//
// The device is kinematic: a position-controlled arm holds the handle and moves it along
// a straight line 5 mm into a wall, whatever force the engine commands (a stand-in for
// any hardware: replace read() and send() with your driver's I/O). The engine renders
// the wall F = -K d; at rest 5 mm in, the force on the handle is K * 5 mm.
#include <cmath>
#include <cstdio>

#include "hapto/device/device.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/engine.hpp"

namespace {

using namespace hapto;

class KinematicDevice final : public device::Device {
 public:
  KinematicDevice() : Device(device::default_device_model()) {}
  void open() override { open_ = true; }
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }

  // the joint angles of where the arm has put the handle (frame D)
  bool read(device::JointSample& s) noexcept override {
    const Eigen::Vector3d c = model().workspace.centre;
    const double into = 0.005 * std::min(1.0, t_ / 0.5);  // 5 mm in over 0.5 s, then held
    const device::IkResult ik =
        device::inverse_kinematics(model().geometry, c + Eigen::Vector3d(0, 0, -into));
    if (ik.status != device::KinStatus::ok) return false;
    s.t = t_;
    s.sequence = ++sequence_;
    s.alpha_dot =
        t_ > 0.0 ? Eigen::Vector3d((ik.alpha - last_alpha_) / 1e-3) : Eigen::Vector3d::Zero();
    s.alpha = last_alpha_ = ik.alpha;
    return true;
  }
  // virtual time: one haptic period per tick
  bool advance(double dt) noexcept override {
    t_ += dt;
    return true;
  }

 protected:
  // what the engine commands (after the host-side guard); a real driver sends it
  bool send(const device::JointCommand&) noexcept override { return true; }

 private:
  bool open_ = false;
  double t_ = 0.0;
  std::uint32_t sequence_ = 0;
  Eigen::Vector3d last_alpha_ = Eigen::Vector3d::Zero();
};

}  // namespace

int main() {
  // a floor wall through the workspace centre, K = 800 N/m
  const engine::SceneModel scene = engine::compile_scene(engine::parse_scene_text(
      "name: floor\n"
      "walls:\n"
      "  - { point_m: [0.045, 0.0, 0.005], normal: [0, 0, 1], stiffness_n_per_m: 800 }\n",
      "custom_device.yaml"));
  KinematicDevice dev;
  dev.open();
  engine::EngineDef def = engine::engine_def_for(scene);
  def.haptic.gravity_compensation = false;  // the arm carries the handle's weight
  engine::Engine eng(scene, dev, def);
  eng.run_for(1.0);
  // the force on the handle, and the torques the engine sent
  const engine::HapticState& s = eng.haptic().state();
  std::printf(
      "after 1 s: handle %.4f m below the wall, force on the hand %.3f N (expected %.3f N), "
      "tau %.4f %.4f %.4f N m\n",
      0.005, s.force_W.z(), 800.0 * 0.005, s.tau.x(), s.tau.y(), s.tau.z());
  return std::abs(s.force_W.z() - 4.0) < 0.04 ? 0 : 1;
}
