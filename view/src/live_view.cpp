// live_view.cpp: the GLFW window, its input, the adopted EGL context and the HUD.
#include "hapto/view/live_view.hpp"

#include <cairo.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <sstream>
#include <vector>

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include "hapto/core/clock.hpp"
#include "hapto/core/output_files.hpp"
#include "hapto/core/png_file.hpp"
#include "hapto/core/triple_buffer.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/renderer.hpp"
#include "hapto/render/window_output.hpp"
#include "hapto/view/scene_frames.hpp"
#include "hapto/view/scene_render.hpp"

namespace hapto::view {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kHudWidth = 300, kHudHeight = 118, kHudX = 8, kHudY = 8;

// GLFW reports errors through a callback; the last one is kept for the message
std::mutex g_glfw_error_mutex;
std::string g_glfw_error;
extern "C" void on_glfw_error(int code, const char* text) {
  std::lock_guard<std::mutex> lock(g_glfw_error_mutex);
  char hex[16];
  std::snprintf(hex, sizeof hex, "0x%x", static_cast<unsigned>(code));
  g_glfw_error = std::string(text ? text : "unknown") + " (GLFW error " + hex + ")";
}
std::string last_glfw_error() {
  std::lock_guard<std::mutex> lock(g_glfw_error_mutex);
  return g_glfw_error.empty() ? "no reason given" : g_glfw_error;
}

double quantile_of(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(std::min<double>(
      static_cast<double>(v.size() - 1), std::ceil(q * static_cast<double>(v.size())) - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

std::string vec_json(const Eigen::Vector3d& v) {
  char b[128];
  std::snprintf(b, sizeof b, "[%.17g, %.17g, %.17g]", v.x(), v.y(), v.z());
  return b;
}

}  // namespace

std::optional<std::string> no_display_reason() {
  const char* x = std::getenv("DISPLAY");
  const char* w = std::getenv("WAYLAND_DISPLAY");
  if ((x == nullptr || *x == '\0') && (w == nullptr || *w == '\0')) {
    return std::string(
        "no display: neither DISPLAY nor WAYLAND_DISPLAY is set (hapto run and "
        "hapto capture need none)");
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------
// the orbit camera

OrbitCamera OrbitCamera::from(const render::CameraDef& cam) {
  OrbitCamera o;
  o.target = cam.target;
  const Eigen::Vector3d d = cam.eye - cam.target;
  o.distance = std::max(1e-3, d.norm());
  o.yaw = std::atan2(d.y(), d.x());
  o.pitch = std::asin(std::clamp(d.z() / o.distance, -1.0, 1.0));
  o.fov_y_deg = cam.fov_y_deg;
  o.near_m = cam.near_plane;
  o.far_m = cam.far_plane;
  return o;
}

Eigen::Vector3d OrbitCamera::eye() const {
  return target + distance * Eigen::Vector3d(std::cos(pitch) * std::cos(yaw),
                                             std::cos(pitch) * std::sin(yaw), std::sin(pitch));
}

render::CameraDef OrbitCamera::camera() const {
  render::CameraDef c;
  c.name = "view";
  c.eye = eye();
  c.target = target;
  c.up = {0.0, 0.0, 1.0};
  c.fov_y_deg = fov_y_deg;
  c.near_plane = near_m;
  c.far_plane = far_m;
  return c;
}

void OrbitCamera::orbit(double dx, double dy) {
  yaw -= dx * 0.01;
  pitch = std::clamp(pitch + dy * 0.01, -1.5, 1.5);
}

void OrbitCamera::pan(double dx, double dy, int height_px) {
  const Eigen::Vector3d forward = (target - eye()).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double m_per_px =
      2.0 * distance * std::tan(0.5 * fov_y_deg * kPi / 180.0) / std::max(1, height_px);
  target += (-dx * right + dy * up) * m_per_px;
}

void OrbitCamera::zoom(double steps) {
  distance = std::clamp(distance * std::pow(0.9, steps), 0.01, 5.0);
}

Eigen::Vector3d OrbitCamera::ray(double x, double y, int width, int height) const {
  const Eigen::Vector3d forward = (target - eye()).normalized();
  const Eigen::Vector3d right = forward.cross(Eigen::Vector3d::UnitZ()).normalized();
  const Eigen::Vector3d up = right.cross(forward);
  const double t = std::tan(0.5 * fov_y_deg * kPi / 180.0);
  const double aspect = double(width) / height;
  const double nx = (2.0 * x / width - 1.0) * t * aspect, ny = (1.0 - 2.0 * y / height) * t;
  return (forward + nx * right + ny * up).normalized();
}

Eigen::Vector3d on_view_plane(const OrbitCamera& cam, const Eigen::Vector3d& anchor, double x,
                              double y, int width, int height) {
  const Eigen::Vector3d e = cam.eye();
  const Eigen::Vector3d n = (cam.target - e).normalized();
  const Eigen::Vector3d r = cam.ray(x, y, width, height);
  const double along = r.dot(n);
  if (along < 1e-6) return anchor;  // the ray runs along the plane
  return e + r * ((anchor - e).dot(n) / along);
}

// ---------------------------------------------------------------------------------------------
// the window

struct LiveView::Impl {
  struct Frame {
    render::RenderSnapshot snap;
    engine::HapticState haptic;
    bool valid = false;
  };

  const engine::SceneModel& scene;
  LiveViewDef def;
  GLFWwindow* window = nullptr;
  std::unique_ptr<render::EglContext> context;
  std::unique_ptr<render::RenderModel> model;
  std::vector<int> scene_object_of;
  std::unique_ptr<render::Renderer> renderer;
  std::unique_ptr<render::WindowPatch> hud;
  TripleBuffer<Frame> mailbox;  // physics/graphics thread -> window thread
  Frame latest;

  // the window thread's
  OrbitCamera cam, home;
  bool show_proxy = true, show_force = true, show_contacts = true, wireframe = false;
  bool show_hud = true, quit = false, screenshot = false, take = false;
  bool left = false, middle = false, right = false;
  double cx = 0.0, cy = 0.0;
  Eigen::Vector3d anchor_W = Eigen::Vector3d::Zero();
  engine::Engine* engine = nullptr;
  device::PointerDevice* pointer = nullptr;
  int screenshots = 0;
  std::string last_screenshot;

  explicit Impl(const engine::SceneModel& s, LiveViewDef d) : scene(s), def(std::move(d)) {}

  ~Impl() {
    if (window) {
      glfwMakeContextCurrent(window);
      hud.reset();
      renderer.reset();
      context.reset();
      glfwMakeContextCurrent(nullptr);
      glfwDestroyWindow(window);
    }
    glfwTerminate();
  }

  static Impl& of(GLFWwindow* w) { return *static_cast<Impl*>(glfwGetWindowUserPointer(w)); }

  Eigen::Vector3d tool_W() const {
    const engine::WorkspaceMap& m = scene.def.workspace;
    return pointer ? m.to_world(pointer->position()) : Eigen::Vector3d::Zero();
  }

  void aim_pointer() {
    if (!pointer) return;
    int w = 0, h = 0;
    glfwGetWindowSize(window, &w, &h);
    const Eigen::Vector3d p_W = on_view_plane(cam, anchor_W, cx, cy, w, h);
    const engine::WorkspaceMap& m = scene.def.workspace;
    pointer->set_target(m.to_device(p_W));
  }

  void on_key(int key, int action) {
    if (action != GLFW_PRESS) return;
    switch (key) {
      case GLFW_KEY_R:
        cam = home;
        break;
      case GLFW_KEY_P:
        show_proxy = !show_proxy;
        break;
      case GLFW_KEY_F:
        show_force = !show_force;
        break;
      case GLFW_KEY_C:
        show_contacts = !show_contacts;
        break;
      case GLFW_KEY_W:
        wireframe = !wireframe;
        break;
      case GLFW_KEY_H:
        show_hud = !show_hud;
        break;
      case GLFW_KEY_SPACE:
        if (engine) engine->set_physics_paused(!engine->physics_paused());
        break;
      case GLFW_KEY_S:
        screenshot = true;
        break;
      case GLFW_KEY_T:
        take = true;  // run() returns; its caller starts or ends the take
        break;
      case GLFW_KEY_Q:
      case GLFW_KEY_ESCAPE:
        quit = true;
        break;
      default:
        break;
    }
  }

  void on_button(int button, int action) {
    const bool down = action == GLFW_PRESS;
    if (button == GLFW_MOUSE_BUTTON_LEFT) left = down;
    if (button == GLFW_MOUSE_BUTTON_MIDDLE) middle = down;
    if (button == GLFW_MOUSE_BUTTON_RIGHT) {
      right = down;
      // the drag plane goes through the proxy as it is now, facing the camera
      // (before the first frame: the pointer's own tool position)
      if (down) anchor_W = latest.valid ? latest.haptic.proxy_W : tool_W();
      if (down) aim_pointer();
    }
  }

  void on_cursor(double x, double y) {
    const double dx = x - cx, dy = y - cy;
    cx = x;
    cy = y;
    int w = 0, h = 0;
    glfwGetWindowSize(window, &w, &h);
    if (right && pointer) {
      aim_pointer();
    } else if (left) {
      cam.orbit(dx, dy);
    } else if (middle) {
      cam.pan(dx, dy, h);
    }
  }

  void on_scroll(double yoff) {
    if (right && pointer) {
      // the wheel moves the drag plane in depth: down (< 0) pushes away from the eye
      anchor_W += (cam.target - cam.eye()).normalized() * (-yoff * def.wheel_depth_m);
      aim_pointer();
    } else {
      cam.zoom(yoff);
    }
  }

  // the HUD's text into its patch
  void draw_hud_text(const std::vector<std::string>& lines) {
    cairo_surface_t* surface =
        cairo_image_surface_create(CAIRO_FORMAT_ARGB32, kHudWidth, kHudHeight);
    cairo_t* cr = cairo_create(surface);
    cairo_set_source_rgb(cr, 0.08, 0.09, 0.11);
    cairo_paint(cr);
    cairo_select_font_face(cr, "monospace", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr, 12.0);
    cairo_set_source_rgb(cr, 0.92, 0.94, 0.96);
    for (std::size_t i = 0; i < lines.size(); ++i) {
      cairo_move_to(cr, 8.0, 17.0 + 16.0 * static_cast<double>(i));
      cairo_show_text(cr, lines[i].c_str());
    }
    cairo_destroy(cr);
    cairo_surface_flush(surface);
    const unsigned char* data = cairo_image_surface_get_data(surface);
    const int stride = cairo_image_surface_get_stride(surface);
    std::vector<std::uint8_t> rgba(static_cast<std::size_t>(kHudWidth) * kHudHeight * 4);
    for (int y = 0; y < kHudHeight; ++y) {
      for (int x = 0; x < kHudWidth; ++x) {
        // ARGB32 is a native-endian 32-bit word: B, G, R, A in memory here
        const unsigned char* p = data + y * stride + 4 * x;
        std::uint8_t* q = rgba.data() + 4 * (static_cast<std::size_t>(y) * kHudWidth + x);
        q[0] = p[2];
        q[1] = p[1];
        q[2] = p[0];
        q[3] = 255;
      }
    }
    cairo_surface_destroy(surface);
    hud->upload(rgba.data());
  }

  void write_screenshot(const render::RenderSnapshot& snap, int w, int h) {
    std::filesystem::create_directories(def.screenshot_dir);
    char name[64];
    std::snprintf(name, sizeof name, "screenshot_%03d", screenshots);
    const std::filesystem::path base = std::filesystem::path(def.screenshot_dir) / name;
    // (a screenshot that cannot be written is said on stderr; the view goes on)
    try {
      image::write_png(base.string() + ".png", render::read_window(*context, w, h));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hapto view: %s\n", e.what());
      return;
    }
    // the state it shows, so the off-screen renderer can draw the same frame
    std::ostringstream j;
    const render::CameraDef c = *snap.view_camera;
    j << "{\n  \"width\": " << w << ", \"height\": " << h << ",\n";
    j << "  \"camera\": {\"eye\": " << vec_json(c.eye) << ", \"target\": " << vec_json(c.target)
      << ", \"up\": " << vec_json(c.up) << ", \"fov_y_deg\": " << c.fov_y_deg
      << ", \"near\": " << c.near_plane << ", \"far\": " << c.far_plane << "},\n";
    j << "  \"tool\": " << vec_json(snap.tool_position)
      << ",\n  \"proxy\": " << vec_json(snap.proxy_position)
      << ",\n  \"force\": " << vec_json(snap.force) << ",\n  \"contacts\": [";
    for (std::size_t i = 0; i < snap.contacts.size(); ++i)
      j << (i ? ", " : "") << vec_json(snap.contacts[i]);
    j << "],\n  \"object_poses\": [";
    for (std::size_t i = 0; i < snap.object_poses.size(); ++i) {
      const Eigen::Matrix4d m = snap.object_poses[i].matrix();
      j << (i ? ", " : "") << "[";
      for (int k = 0; k < 16; ++k) {
        char b[32];
        std::snprintf(b, sizeof b, "%.17g", m(k / 4, k % 4));
        j << (k ? ", " : "") << b;
      }
      j << "]";
    }
    j << "],\n  \"show_proxy\": " << (snap.show_proxy ? "true" : "false")
      << ", \"show_force\": " << (snap.show_force ? "true" : "false")
      << ", \"show_contacts\": " << (snap.show_contacts ? "true" : "false")
      << ", \"wireframe\": " << (snap.wireframe ? "true" : "false") << ",\n";
    j << "  \"in_contact\": " << (latest.haptic.in_contact ? "true" : "false")
      << ", \"t\": " << latest.haptic.t << ", \"force_scale\": " << latest.haptic.force_scale
      << ",\n";
    j << "  \"hud\": "
      << (show_hud ? "[" + std::to_string(kHudX) + ", " + std::to_string(kHudY) + ", " +
                         std::to_string(kHudWidth) + ", " + std::to_string(kHudHeight) + "]"
                   : std::string("null"))
      << "\n}\n";
    // whole or not at all: a reader that sees the file sees the state it shows
    try {
      write_file_atomic(base.string() + ".json", j.str());
    } catch (const std::exception& e) {
      std::fprintf(stderr, "hapto view: %s\n", e.what());
    }
    last_screenshot = base.string() + ".png";
    ++screenshots;
  }
};

LiveView::LiveView(const engine::SceneModel& scene, LiveViewDef def)
    : impl_(std::make_unique<Impl>(scene, std::move(def))) {
  if (auto why = no_display_reason()) throw WindowUnavailable(*why);
  glfwSetErrorCallback(on_glfw_error);
  if (!glfwInit()) throw WindowUnavailable("no window: glfwInit failed: " + last_glfw_error());
  Impl& m = *impl_;
  glfwWindowHint(GLFW_CONTEXT_CREATION_API, GLFW_EGL_CONTEXT_API);
  glfwWindowHint(GLFW_CLIENT_API, GLFW_OPENGL_API);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
  m.window = glfwCreateWindow(m.def.width, m.def.height, m.def.title.c_str(), nullptr, nullptr);
  if (!m.window) {
    throw WindowUnavailable("no window: glfwCreateWindow failed: " + last_glfw_error());
  }
  glfwMakeContextCurrent(m.window);
  glfwSwapInterval(0);  // paced by the loop, not by the display
  m.context = std::make_unique<render::EglContext>(render::AdoptCurrentContext{});
  m.model = std::make_unique<render::RenderModel>(render_model_for(scene, &m.scene_object_of));
  int fw = 0, fh = 0;
  glfwGetFramebufferSize(m.window, &fw, &fh);
  render::RendererDef rd;
  rd.width = fw;
  rd.height = fh;
  m.renderer = std::make_unique<render::Renderer>(*m.context, *m.model, rd);
  m.hud = std::make_unique<render::WindowPatch>(*m.context, kHudWidth, kHudHeight);
  const int cam = std::clamp(m.def.camera, 0, static_cast<int>(m.model->cameras().size()) - 1);
  m.home = m.cam = OrbitCamera::from(m.model->cameras()[static_cast<std::size_t>(cam)]);

  glfwSetWindowUserPointer(m.window, &m);
  glfwSetKeyCallback(m.window, [](GLFWwindow* w, int key, int, int action, int) {
    Impl::of(w).on_key(key, action);
  });
  glfwSetMouseButtonCallback(m.window, [](GLFWwindow* w, int button, int action, int) {
    Impl::of(w).on_button(button, action);
  });
  glfwSetCursorPosCallback(m.window,
                           [](GLFWwindow* w, double x, double y) { Impl::of(w).on_cursor(x, y); });
  glfwSetScrollCallback(m.window,
                        [](GLFWwindow* w, double, double y) { Impl::of(w).on_scroll(y); });
}

LiveView::~LiveView() = default;

void LiveView::frame(const engine::FrameInput& in) {
  Impl::Frame& f = impl_->mailbox.back();
  f.snap = snapshot_of(in, impl_->scene, impl_->scene_object_of, 0);
  f.haptic = in.haptic;
  f.valid = true;
  impl_->mailbox.publish();
}

LiveViewResult LiveView::run(engine::Engine& engine, device::PointerDevice* pointer,
                             const std::function<bool()>& stop) {
  Impl& m = *impl_;
  m.engine = &engine;
  m.pointer = pointer;
  glfwGetCursorPos(m.window, &m.cx, &m.cy);
  LiveViewResult res;
  res.renderer = m.context->info().gl_renderer;
  std::vector<double> draw_ms;
  const double t0 = monotonic_seconds();
  double next_hud = t0, hud_t = t0, next_draw = t0;
  std::uint64_t hud_tick = 0, hud_steps = 0;
  long long hud_frames = 0;
  double haptic_hz = 0.0, physics_hz = 0.0, fps = 0.0;
  std::vector<double> compute;  // sampled tick compute times since the last HUD update
  const double period = 1.0 / 60.0;
  while (true) {
    glfwWaitEventsTimeout(std::max(0.0, next_draw - monotonic_seconds()));
    if (glfwWindowShouldClose(m.window)) {
      res.end = "window closed";
      break;
    }
    if (m.quit) {
      res.end = "quit key";
      break;
    }
    if (m.take) {
      m.take = false;
      res.end = "take key";
      break;
    }
    if (stop()) {
      res.end = "stopped";
      break;
    }
    const double now = monotonic_seconds();
    if (now < next_draw && !m.screenshot) continue;
    next_draw = std::max(next_draw + period, now);

    const double d0 = monotonic_seconds();
    if (m.mailbox.read(m.latest)) compute.push_back(m.latest.haptic.compute_s);
    render::RenderSnapshot snap = m.latest.snap;
    if (!m.latest.valid) snap.show_cursor = snap.show_proxy = snap.show_force = false;
    snap.view_camera = m.cam.camera();
    snap.show_proxy = snap.show_proxy && m.show_proxy;
    snap.show_force = m.show_force && m.latest.valid;
    snap.show_contacts = m.show_contacts;
    snap.wireframe = m.wireframe;
    m.renderer->render(snap);
    int fw = 0, fh = 0;
    glfwGetFramebufferSize(m.window, &fw, &fh);
    render::present(*m.context, m.renderer->target(), fw, fh);

    if (now >= next_hud) {
      const double dt = now - hud_t;
      if (dt > 0.0 && hud_t > t0 && m.latest.haptic.tick >= hud_tick) {
        haptic_hz = static_cast<double>(m.latest.haptic.tick - hud_tick) / dt;
        physics_hz = static_cast<double>(engine.physics_steps_now() - hud_steps) / dt;
        fps = static_cast<double>(res.frames_drawn - hud_frames) / dt;
      }
      hud_t = now;
      hud_tick = m.latest.haptic.tick;
      hud_steps = engine.physics_steps_now();
      hud_frames = res.frames_drawn;
      char l[6][96];
      std::snprintf(l[0], sizeof l[0], "haptic  %7.0f Hz   tick p99 %6.1f us", haptic_hz,
                    1e6 * quantile_of(compute, 0.99));
      std::snprintf(l[1], sizeof l[1], "force   %7.2f N    %s", m.latest.haptic.force_W.norm(),
                    m.latest.haptic.in_contact ? "contact" : "free");
      std::snprintf(l[2], sizeof l[2], "physics %7.0f Hz   %s", physics_hz,
                    engine.physics_paused() ? "PAUSED" : "");
      std::snprintf(l[3], sizeof l[3], "frames  %7.1f fps", fps);
      std::snprintf(l[4], sizeof l[4], "watchdog %llu   missed %llu",
                    static_cast<unsigned long long>(m.latest.haptic.watchdog_events),
                    static_cast<unsigned long long>(m.latest.haptic.missed_deadlines));
      std::snprintf(l[5], sizeof l[5], "%s",
                    engine.recording_now() ? "REC   (T ends the take)"
                    : pointer              ? "right drag: the tool, wheel: depth"
                                           : "device: the scene's");
      m.draw_hud_text({l[0], l[1], l[2], l[3], l[4], l[5]});
      compute.clear();
      next_hud = now + 0.25;
    }
    if (m.show_hud) m.hud->draw(kHudX, kHudY, fh);
    if (m.screenshot) {
      m.screenshot = false;
      m.write_screenshot(snap, fw, fh);
    }
    glfwSwapBuffers(m.window);
    ++res.frames_drawn;
    draw_ms.push_back(1e3 * (monotonic_seconds() - d0));
  }
  const double ran = monotonic_seconds() - t0;
  res.frame_rate_hz = ran > 0.0 ? static_cast<double>(res.frames_drawn) / ran : 0.0;
  res.draw_ms_p50 = quantile_of(draw_ms, 0.5);
  res.screenshots = m.screenshots;
  res.last_screenshot = m.last_screenshot;
  m.engine = nullptr;
  m.pointer = nullptr;
  return res;
}

}  // namespace hapto::view
