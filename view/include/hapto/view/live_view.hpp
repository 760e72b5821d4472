// live_view.hpp: a window on the real-time engine (`hapto view`): the scene drawn by the
// renderer from the physics/graphics thread's state, mouse orbit/pan/zoom, the pointer
// device on the right button, keys, a HUD.
//
// Threads: the frame sink (frame(), on the physics/graphics thread) only turns the engine's
// state into a render snapshot and leaves it in a latest-value mailbox; the window's own
// thread (the one that made the LiveView: GLFW wants the main thread) draws the newest one,
// polls input and sets the pointer's target, lock-free. The haptic thread sees neither.
// GLFW makes an EGL context on the window (GLFW_EGL_CONTEXT_API) and the renderer adopts
// it: it draws into its off-screen target and one blit puts the frame on the window.
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "hapto/device/sim/pointer_device.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/render/render_model.hpp"

namespace hapto::view {

// no window could be opened: no display, or the GLFW error
class WindowUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// why a window cannot be opened here before trying (neither DISPLAY nor WAYLAND_DISPLAY is
// set), or nullopt
std::optional<std::string> no_display_reason();

// a camera orbiting a target: yaw about world z, pitch above the horizontal, a distance
struct OrbitCamera {
  Eigen::Vector3d target = Eigen::Vector3d::Zero();
  double distance = 0.3, yaw = 0.0, pitch = 0.3;  // [m], [rad], [rad]
  double fov_y_deg = 40.0, near_m = 0.005, far_m = 10.0;

  static OrbitCamera from(const render::CameraDef& cam);
  render::CameraDef camera() const;
  Eigen::Vector3d eye() const;
  void orbit(double dx_px, double dy_px);               // left drag
  void pan(double dx_px, double dy_px, int height_px);  // middle drag
  void zoom(double steps);                              // wheel: > 0 closer
  // the ray from the eye through pixel (x, y) of a width x height view (top left origin)
  Eigen::Vector3d ray(double x_px, double y_px, int width, int height) const;
};

// the point where the ray through a pixel meets the plane through `anchor` that faces the
// camera (the pointer's drag plane)
Eigen::Vector3d on_view_plane(const OrbitCamera& cam, const Eigen::Vector3d& anchor, double x_px,
                              double y_px, int width, int height);

struct LiveViewDef {
  int width = 960, height = 720;  // the window's size [px]
  std::string title = "hapto view";
  std::string screenshot_dir = "hapto-out/view";  // screenshot_NNN.png (+ .json) go here
  int camera = 0;                                 // the scene camera to start from
  double wheel_depth_m = 0.005;                   // the pointer's depth per wheel notch
};

// what the window did, for the run summary
struct LiveViewResult {
  long long frames_drawn = 0;
  double frame_rate_hz = 0.0;  // over the run
  double draw_ms_p50 = 0.0;    // render + present + HUD, per frame
  std::string end;             // "window closed", "quit key", "stopped"
  int screenshots = 0;
  std::string last_screenshot;  // its path
  std::string renderer;         // GL_RENDERER
};

class LiveView {
 public:
  // opens the window (WindowUnavailable with the reason when it cannot) and the renderer
  LiveView(const engine::SceneModel& scene, LiveViewDef def);
  ~LiveView();
  LiveView(const LiveView&) = delete;
  LiveView& operator=(const LiveView&) = delete;

  // the engine's frame sink (physics/graphics thread): never waits
  void frame(const engine::FrameInput& in);

  // the window's loop, on the thread that made it, until the window is closed, the quit
  // key, or stop() returns true. pointer (may be null) is moved with the right button;
  // map is the scene's device frame -> world map.
  LiveViewResult run(engine::Engine& engine, device::PointerDevice* pointer,
                     const std::function<bool()>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace hapto::view
