// live_view_test.cpp: `hapto view` in a real window: Xvfb for the display, xdotool for the
// hand, the view's own screenshot key for the pixels.
//
// Expected properties: with no display the view says why and exits 2; in Xvfb, the pointer
// dragged onto the organ with the right button and pushed in with the wheel touches it (the
// screenshot's state is in contact, the force is the organ's spring on the proxy-tool gap);
// the screenshot shows the proxy and the force arrow (the pixels that hiding each changes in
// an off-screen render of the same state are there in the window); the window's pixels
// match the off-screen renderer's frame of that state outside the HUD; closing the window
// (WM_DELETE_WINDOW, as a window manager sends it) ends the run with exit 0 and a summary
// that shows contact.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/render/camera.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/frame_capture.hpp"
#include "hapto/render/png_file.hpp"
#include "hapto/render/renderer.hpp"
#include "hapto/view/scene_render.hpp"
#include "tests/view/x11_client.hpp"

namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
const std::string kHapto = std::string(HAPTO_BINARY_DIR) + "/bin/hapto";

std::string shell(const std::string& cmd, int* status = nullptr) {
  std::string out;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return out;
  char buf[4096];
  while (std::size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int st = pclose(p);
  if (status) *status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return out;
}

// polls `ready` every few ms until it holds or `seconds` pass
template <typename F>
bool wait_for(F ready, double seconds) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (Clock::now() < until) {
    if (ready()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return ready();
}

pid_t spawn(const std::vector<std::string>& argv, const std::string& out_file) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(out_file.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, 1);
      dup2(fd, 2);
    }
    std::vector<char*> a;
    for (const std::string& s : argv) a.push_back(const_cast<char*>(s.c_str()));
    a.push_back(nullptr);
    execvp(a[0], a.data());
    _exit(127);
  }
  return pid;
}

// Xvfb on the first free display number, ready when XOpenDisplay answers
class Xvfb {
 public:
  Xvfb() {
    for (int n = 90; n < 200; ++n) {
      if (fs::exists("/tmp/.X" + std::to_string(n) + "-lock") ||
          fs::exists("/tmp/.X11-unix/X" + std::to_string(n))) {
        continue;
      }
      name_ = ":" + std::to_string(n);
      pid_ = spawn({"Xvfb", name_, "-screen", "0", "1280x1024x24", "-nolisten", "tcp"},
                   fs::temp_directory_path() / ("xvfb" + std::to_string(n) + ".log"));
      // it answers, or it ended (its display taken: the next number)
      bool ended = false;
      const bool up = wait_for(
                          [&] {
                            ended = waitpid(pid_, nullptr, WNOHANG) == pid_;
                            return ended || hapto::test::x_display_answers(name_);
                          },
                          60.0) &&
                      !ended;
      if (up) return;
      if (ended) pid_ = -1;
      stop();
    }
  }
  ~Xvfb() { stop(); }
  bool ok() const { return pid_ > 0; }
  const std::string& name() const { return name_; }

 private:
  void stop() {
    if (pid_ > 0) {
      kill(pid_, SIGTERM);
      waitpid(pid_, nullptr, 0);
    }
    pid_ = -1;
  }
  std::string name_;
  pid_t pid_ = -1;
};

Eigen::Vector3d vec(const nlohmann::json& j) {
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

TEST(View, WithoutADisplayItSaysWhyAndExits2) {
  int status = 0;
  const std::string out =
      shell("env -u DISPLAY -u WAYLAND_DISPLAY " + kHapto + " view 2>&1", &status);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find("no display"), std::string::npos) << out;
  EXPECT_NE(out.find("DISPLAY"), std::string::npos) << out;
  EXPECT_NE(out.find("WAYLAND_DISPLAY"), std::string::npos) << out;
}

TEST(View, ThePointerTouchesTheOrganInARealWindow) {
  Xvfb x;
  ASSERT_TRUE(x.ok()) << "Xvfb did not start";
  const std::string env = "DISPLAY=" + x.name() + " ";
  const fs::path dir = fs::path(HAPTO_BINARY_DIR) / "test-out" / "view_window";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string scene_file = std::string(HAPTO_SOURCE_DIR) + "/scenes/default.yaml";
  setenv("DISPLAY", x.name().c_str(), 1);
  const std::string log = (dir / "hapto.log").string();
  const pid_t hapto = spawn({kHapto, "view", scene_file, "--device", "pointer", "--size", "640x480",
                             "--out", (dir / "out").string(), "--json"},
                            log);
  // its window
  const std::string wid_text =
      shell(env + "timeout 30 xdotool search --sync --name 'hapto view' 2>&1");
  const unsigned long wid = std::strtoul(wid_text.c_str(), nullptr, 10);
  ASSERT_NE(wid, 0u) << wid_text;

  // the organ's top under the pointer, seen from the scene's camera (the view starts there)
  const hapto::engine::SceneModel scene = hapto::engine::load_scene(scene_file);
  const hapto::render::RenderModelDef def = hapto::view::render_model_for(scene);
  const auto px = hapto::render::project_to_pixel(def.cameras.at(0), 640, 480, {0.0, 0.0, 0.02});
  ASSERT_TRUE(px.has_value());
  const std::string w = std::to_string(wid);
  shell(env + "xdotool mousemove --window " + w + " " + std::to_string(int(px->x())) + " " +
        std::to_string(int(px->y())) + " mousedown 3 sleep 0.3 click --repeat 5 --delay 80 5");

  // screenshots until one shows contact (the tool takes a moment to get there)
  nlohmann::json state;
  fs::path png;
  for (int k = 0; k < 20; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "screenshot_%03d", k);
    const fs::path json_file = dir / "out" / (std::string(name) + ".json");
    shell(env + "xdotool key s");
    // the picture, then its state: both written whole, so the state's file is the signal
    ASSERT_TRUE(wait_for([&] { return fs::exists(json_file); }, 60.0)) << "no " << json_file;
    state = nlohmann::json::parse(std::ifstream(json_file));
    png = dir / "out" / (std::string(name) + ".png");
    if (state["in_contact"].get<bool>() && vec(state["force"]).norm() > 0.5) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  shell(env + "xdotool mouseup 3");
  ASSERT_TRUE(state["in_contact"].get<bool>()) << state.dump();
  const Eigen::Vector3d tool = vec(state["tool"]), proxy = vec(state["proxy"]),
                        force = vec(state["force"]);
  // the proxy on the surface above the tool, pulling the hand out with the organ's spring
  EXPECT_GT(proxy.z(), tool.z());
  EXPECT_NEAR(force.norm(), 300.0 * (proxy - tool).norm(), 0.35 * force.norm());

  // the off-screen renderer's frame of the same state, and with the proxy or the force hidden
  hapto::render::EglContext context;
  hapto::render::RenderModel model(def);
  hapto::render::Renderer renderer(context, model, {.width = 640, .height = 480});
  hapto::render::RenderSnapshot snap;
  for (const auto& m : state["object_poses"]) {
    Eigen::Matrix4d M;
    for (int k = 0; k < 16; ++k) M(k / 4, k % 4) = m[static_cast<std::size_t>(k)].get<double>();
    snap.object_poses.emplace_back(M);
  }
  snap.tool_position = tool;
  snap.proxy_position = proxy;
  snap.force = force;
  for (const auto& c : state["contacts"]) snap.contacts.push_back(vec(c));
  hapto::render::CameraDef cam;
  cam.eye = vec(state["camera"]["eye"]);
  cam.target = vec(state["camera"]["target"]);
  cam.up = vec(state["camera"]["up"]);
  cam.fov_y_deg = state["camera"]["fov_y_deg"].get<double>();
  cam.near_plane = state["camera"]["near"].get<double>();
  cam.far_plane = state["camera"]["far"].get<double>();
  snap.view_camera = cam;
  const auto draw = [&](const hapto::render::RenderSnapshot& s) {
    renderer.render(s);
    return hapto::render::read_frame(context, renderer.target());
  };
  const hapto::image::Image offscreen = draw(snap);
  auto no_proxy = snap;
  no_proxy.show_proxy = false;
  auto no_force = snap;
  no_force.show_force = false;
  const hapto::image::Image without_proxy = draw(no_proxy), without_force = draw(no_force);
  const hapto::image::Image window = hapto::image::read_png(png.string());
  ASSERT_EQ(window.width, 640);
  ASSERT_EQ(window.height, 480);
  const auto& hud = state["hud"];
  const auto in_hud = [&](int i, int j) {
    return !hud.is_null() && i >= hud[0].get<int>() && i < hud[0].get<int>() + hud[2].get<int>() &&
           j >= hud[1].get<int>() && j < hud[1].get<int>() + hud[3].get<int>();
  };
  const auto diff = [](hapto::image::Rgb a, hapto::image::Rgb b) {
    return std::max({std::abs(a.r - b.r), std::abs(a.g - b.g), std::abs(a.b - b.b)});
  };
  int compared = 0, off = 0, proxy_px = 0, proxy_shown = 0, force_px = 0, force_shown = 0;
  for (int j = 0; j < 480; ++j) {
    for (int i = 0; i < 640; ++i) {
      if (in_hud(i, j)) continue;
      ++compared;
      const auto wv = window.at(i, j), ov = offscreen.at(i, j);
      if (diff(wv, ov) > 8) ++off;
      if (diff(ov, without_proxy.at(i, j)) > 30) {
        ++proxy_px;
        if (diff(wv, ov) <= 8) ++proxy_shown;
      }
      if (diff(ov, without_force.at(i, j)) > 30) {
        ++force_px;
        if (diff(wv, ov) <= 8) ++force_shown;
      }
    }
  }
  EXPECT_GT(compared, 200000);
  EXPECT_LE(off, compared / 1000) << off << " of " << compared << " pixels differ by more than 8";
  EXPECT_GT(proxy_px, 10);
  EXPECT_GE(proxy_shown, proxy_px * 9 / 10);
  EXPECT_GT(force_px, 30);
  EXPECT_GE(force_shown, force_px * 9 / 10);
  // the HUD is drawn where the state says
  if (!hud.is_null()) {
    EXPECT_GT(diff(window.at(hud[0].get<int>() + 2, hud[1].get<int>() + 2),
                   offscreen.at(hud[0].get<int>() + 2, hud[1].get<int>() + 2)),
              8);
  }

  // closing the window ends the run: exit 0, the summary with contact
  ASSERT_TRUE(hapto::test::x_close_window(x.name(), wid));
  int status = -1;
  ASSERT_TRUE(wait_for([&] { return waitpid(hapto, &status, WNOHANG) == hapto; }, 60.0))
      << "hapto view did not end after its window was closed";
  std::ifstream logf(log);
  const std::string text((std::istreambuf_iterator<char>(logf)), std::istreambuf_iterator<char>());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << text;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "out" / "summary.json"));
  EXPECT_EQ(summary["ended_by"], "window closed");
  EXPECT_TRUE(summary["contact"].get<bool>()) << summary.dump();
  EXPECT_GT(summary["max_force_n"].get<double>(), 0.5);
  EXPECT_EQ(summary["device"], "pointer");
  EXPECT_GT(summary["ticks"].get<long long>(), 500);
  EXPECT_TRUE(
      summary.contains("watchdog_events"));  // counted (a loaded machine may miss deadlines)
  EXPECT_NE(text.find("\"contact\""), std::string::npos) << text;  // the --json summary
}

}  // namespace
