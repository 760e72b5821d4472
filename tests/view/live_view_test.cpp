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

#include "hapto/core/png_file.hpp"
#include "hapto/engine/haptics/recording.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/render/camera.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/frame_capture.hpp"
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

// `hapto view scenes/default.yaml --device pointer` in the Xvfb display, writing into
// dir/out, and its window
struct ViewProcess {
  std::string display;  // ":N"
  std::string env;      // "DISPLAY=:N " for the xdotool commands
  fs::path dir;
  std::string log;
  pid_t pid = -1;
  unsigned long wid = 0;
  int screenshots = 0;  // taken so far (the view numbers them)
};
const std::string kDefaultScene = std::string(HAPTO_SOURCE_DIR) + "/scenes/default.yaml";

ViewProcess open_view(const Xvfb& x, const std::string& name) {
  ViewProcess v;
  v.display = x.name();
  v.env = "DISPLAY=" + x.name() + " ";
  v.dir = fs::path(HAPTO_BINARY_DIR) / "test-out" / name;
  fs::remove_all(v.dir);
  fs::create_directories(v.dir);
  setenv("DISPLAY", x.name().c_str(), 1);
  v.log = (v.dir / "hapto.log").string();
  v.pid = spawn({kHapto, "view", kDefaultScene, "--device", "pointer", "--size", "640x480", "--out",
                 (v.dir / "out").string(), "--json"},
                v.log);
  // its window (the bound only catches a view that never opens one)
  const std::string wid_text =
      shell(v.env + "timeout 120 xdotool search --sync --name 'hapto view' 2>&1");
  v.wid = std::strtoul(wid_text.c_str(), nullptr, 10);
  return v;
}

// the right button held on the organ's top, seen from the scene's camera (the view starts
// there), and the wheel pushing the tool in
void drag_pointer_onto_the_organ(const ViewProcess& v) {
  const hapto::engine::SceneModel scene = hapto::engine::load_scene(kDefaultScene);
  const hapto::render::RenderModelDef def = hapto::view::render_model_for(scene);
  const auto px = hapto::render::project_to_pixel(def.cameras.at(0), 640, 480, {0.0, 0.0, 0.02});
  ASSERT_TRUE(px.has_value());
  shell(v.env + "xdotool mousemove --window " + std::to_string(v.wid) + " " +
        std::to_string(int(px->x())) + " " + std::to_string(int(px->y())) +
        " mousedown 3 sleep 0.3 click --repeat 5 --delay 80 5");
}

// screenshots (the S key) until one shows contact with the whole force (faded in), or
// 60 s; the last one's state, and its picture in *png
nlohmann::json screenshot_until_contact(ViewProcess& v, fs::path* png) {
  nlohmann::json state;
  const auto until = Clock::now() + std::chrono::seconds(60);
  while (Clock::now() < until) {
    char name[64];
    std::snprintf(name, sizeof name, "screenshot_%03d", v.screenshots++);
    const fs::path json_file = v.dir / "out" / (std::string(name) + ".json");
    shell(v.env + "xdotool key s");
    // the picture, then its state: both written whole, so the state's file is the signal
    if (!wait_for([&] { return fs::exists(json_file); }, 60.0)) {
      ADD_FAILURE() << "no " << json_file;
      return state;
    }
    state = nlohmann::json::parse(std::ifstream(json_file));
    *png = v.dir / "out" / (std::string(name) + ".png");
    // in contact, pushing, and past the force's fade-in (the engine's start ramp)
    if (state["in_contact"].get<bool>() && vec(state["force"]).norm() > 0.5 &&
        state["force_scale"].get<double>() == 1.0)
      break;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  return state;
}

// closing the window (WM_DELETE_WINDOW): the exit status (-1: it did not end), its log
int close_view(const ViewProcess& v, std::string* log_text) {
  if (!hapto::test::x_close_window(v.display, v.wid)) return -1;
  int status = -1;
  if (!wait_for([&] { return waitpid(v.pid, &status, WNOHANG) == v.pid; }, 60.0)) return -1;
  std::ifstream logf(v.log);
  log_text->assign(std::istreambuf_iterator<char>(logf), std::istreambuf_iterator<char>());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(View, ThePointerTouchesTheOrganInARealWindow) {
  Xvfb x;
  ASSERT_TRUE(x.ok()) << "Xvfb did not start";
  ViewProcess v = open_view(x, "view_window");
  ASSERT_NE(v.wid, 0u) << "no window";
  const fs::path dir = v.dir;
  const std::string env = v.env;
  drag_pointer_onto_the_organ(v);

  // screenshots until one shows contact (the tool takes a moment to get there)
  fs::path png;
  const nlohmann::json state = screenshot_until_contact(v, &png);
  const hapto::render::RenderModelDef def =
      hapto::view::render_model_for(hapto::engine::load_scene(kDefaultScene));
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
  std::string text;
  EXPECT_EQ(close_view(v, &text), 0) << text;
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

// the first file in dir whose name starts with prefix, or an empty path
fs::path file_starting(const fs::path& dir, const std::string& prefix) {
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(dir, ec)) {
    if (e.path().filename().string().rfind(prefix, 0) == 0) return e.path();
  }
  return {};
}

//   T (a take starts: a new engine from the scene's start, recording), the pointer onto
//   the organ, T (the take ends, the run goes on), the window closed
// Expected properties: while the take runs its recording is under a temporary name
// (take_001.haptorec.XXXXXX); ended, it is in place, reads, holds the contact (ticks that
// sent a force) and replays bit for bit (`hapto replay`, exit 0); the run ends with exit 0
// and a summary of its two engines that lists the take.
TEST(View, ATakeIsRecordedFromTheScenesStartAndReplaysBitForBit) {
  Xvfb x;
  ASSERT_TRUE(x.ok()) << "Xvfb did not start";
  ViewProcess v = open_view(x, "view_take");
  ASSERT_NE(v.wid, 0u) << "no window";
  const fs::path out = v.dir / "out";
  shell(v.env + "xdotool key t");
  ASSERT_TRUE(wait_for([&] { return !file_starting(out, "take_001.haptorec.").empty(); }, 60.0))
      << "no take under way in " << out;
  drag_pointer_onto_the_organ(v);
  fs::path png;
  const nlohmann::json state = screenshot_until_contact(v, &png);
  shell(v.env + "xdotool mouseup 3");
  ASSERT_TRUE(state["in_contact"].get<bool>()) << state.dump();
  shell(v.env + "xdotool key t");
  const fs::path take = out / "take_001.haptorec";
  ASSERT_TRUE(wait_for([&] { return fs::exists(take); }, 60.0)) << "the take did not end";

  std::string text;
  EXPECT_EQ(close_view(v, &text), 0) << text;
  const nlohmann::json summary = nlohmann::json::parse(std::ifstream(out / "summary.json"));
  EXPECT_EQ(summary["engines"].get<int>(), 2) << summary.dump();
  ASSERT_EQ(summary["recordings"].size(), 1u) << summary.dump();
  EXPECT_EQ(fs::path(summary["recordings"][0].get<std::string>()), take);

  const hapto::engine::Recording rec = hapto::engine::read_recording(take.string());
  EXPECT_FALSE(rec.truncated);
  ASSERT_GT(rec.ticks.size(), 100u);
  std::size_t pushing = 0;
  for (const hapto::engine::TickRecord& t : rec.ticks) {
    if (t.cartesian && t.tool_sent.f_D.norm() > 0.5) ++pushing;
  }
  EXPECT_GT(pushing, 10u) << "the contact is not in the take";
  int status = -1;
  const std::string replayed = shell(kHapto + " replay " + take.string() + " 2>&1", &status);
  EXPECT_EQ(status, 0) << replayed;
}

// scenes/bimanual.yaml (two devices) in the view, recorded from the start with --record:
// both simulated deltas run on the wall clock, each held by its scripted hand, until the
// second hand's file under way holds the squeeze (1.6 s of its ticks: readiness, not a
// wall-clock margin); the window closed.
// Expected properties: the summary lists both devices, each of which pressed the box;
// both hands' files are listed and in place, and `hapto replay` of the first replays both
// bit for bit (exit 0)
TEST(View, BothDevicesOfABimanualSceneRunAndReplay) {
  Xvfb x;
  ASSERT_TRUE(x.ok()) << "Xvfb did not start";
  ViewProcess v;
  v.display = x.name();
  v.env = "DISPLAY=" + x.name() + " ";
  v.dir = fs::path(HAPTO_BINARY_DIR) / "test-out" / "view_bimanual";
  fs::remove_all(v.dir);
  fs::create_directories(v.dir);
  setenv("DISPLAY", x.name().c_str(), 1);
  v.log = (v.dir / "hapto.log").string();
  const fs::path rec = v.dir / "bi.haptorec";
  const fs::path rec1 = v.dir / "bi.hand1.haptorec";
  v.pid = spawn({kHapto, "view", std::string(HAPTO_SOURCE_DIR) + "/scenes/bimanual.yaml", "--size",
                 "320x240", "--out", (v.dir / "out").string(), "--record", rec.string(), "--json"},
                v.log);
  v.wid = std::strtoul(
      shell(v.env + "timeout 120 xdotool search --sync --name 'hapto view' 2>&1").c_str(), nullptr,
      10);
  ASSERT_NE(v.wid, 0u) << "no window";
  const bool squeezed = wait_for(
      [&] {
        const fs::path tmp = file_starting(v.dir, "bi.hand1.haptorec.");
        try {
          return !tmp.empty() && hapto::engine::read_recording(tmp.string()).ticks.size() >= 1600;
        } catch (const std::exception&) {
          return false;  // its header not written yet
        }
      },
      120.0);
  EXPECT_TRUE(squeezed) << "the second hand's recording did not reach the squeeze";
  std::string text;
  ASSERT_EQ(close_view(v, &text), 0) << text;
  const nlohmann::json summary =
      nlohmann::json::parse(std::ifstream(v.dir / "out" / "summary.json"));
  ASSERT_EQ(summary["devices"].size(), 2u) << summary.dump();
  for (const auto& d : summary["devices"]) {
    EXPECT_EQ(d["name"], "sim");
    EXPECT_GE(d["ticks"].get<double>(), 1600.0) << summary.dump();
    EXPECT_GT(d["max_force_n"].get<double>(), 0.3) << "a hand did not press the box";
  }
  ASSERT_EQ(summary["recordings"].size(), 2u) << summary.dump();
  EXPECT_EQ(fs::path(summary["recordings"][0].get<std::string>()), rec);
  EXPECT_EQ(fs::path(summary["recordings"][1].get<std::string>()), rec1);
  int status = -1;
  const std::string replayed = shell(kHapto + " replay " + rec.string() + " --json 2>&1", &status);
  EXPECT_EQ(status, 0) << replayed;
  EXPECT_NE(replayed.find("\"bit_for_bit\": true"), std::string::npos) << replayed;
}

}  // namespace
