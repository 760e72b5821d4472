// capture_soft_test.cpp: `hapto capture` shows the dent the hand makes in a soft body.
//
// scenes/soft_block.yaml is captured as shipped and as a rigid control (the same scene
// without its soft: map). The haptic surface is the rest surface in both, so the hand, the
// proxy and every overlay are the same in both runs, bit for bit: what differs is the
// block's surface. Expected properties: during the press (t = 2.0 s) the soft frames
// differ from the control's around the contact point (many pixels, centred near it),
// before the press (t = 0.6 s) they hardly do (the gravity sag); between the frame before
// and the frame during the press the soft block's dent region changes more than the
// control's; the summary counts one soft body, no fault, a displacement under the hand.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "hapto/core/png_file.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/render/camera.hpp"
#include "hapto/view/scene_render.hpp"
#include "tests/cli/run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

using hapto_test::json_number;
using hapto_test::run;

constexpr int kW = 320, kH = 240;

// the pixels within radius of centre that differ (any channel by more than 12), and their
// centroid
struct Changed {
  int n = 0;
  double x = 0.0, y = 0.0;
};

Changed changed(const std::string& a_file, const std::string& b_file, const Eigen::Vector2d& c,
                double radius) {
  const hapto::image::Image a = hapto::image::read_png(a_file);
  const hapto::image::Image b = hapto::image::read_png(b_file);
  EXPECT_EQ(a.width, kW);
  EXPECT_EQ(b.width, kW);
  Changed out;
  for (int y = 0; y < a.height; ++y) {
    for (int x = 0; x < a.width; ++x) {
      if (std::hypot(x + 0.5 - c.x(), y + 0.5 - c.y()) > radius) continue;
      const hapto::image::Rgb p = a.at(x, y), q = b.at(x, y);
      if (std::abs(p.r - q.r) > 12 || std::abs(p.g - q.g) > 12 || std::abs(p.b - q.b) > 12) {
        ++out.n;
        out.x += x + 0.5;
        out.y += y + 0.5;
      }
    }
  }
  if (out.n > 0) {
    out.x /= out.n;
    out.y /= out.n;
  }
  return out;
}

std::string capture(const std::string& scene, const std::string& out) {
  const hapto_test::Result r =
      run("capture " + scene + " --frames 52 --fps 25 --size 320x240 --json --out " + out);
  EXPECT_EQ(r.status, 0) << r.out;
  return r.out;
}

TEST(CaptureSoft, TheFramesShowTheDentWhereTheHandPresses) {
  const hapto_test::ScratchDir dir("cli_capture_soft");
  const std::string shipped = std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml";
  // the rigid control: the scene without its soft: map
  std::string text = hapto_test::read_whole_file(shipped);
  const std::size_t from = text.find("    soft:\n"), to = text.find("  - name: table");
  ASSERT_NE(from, std::string::npos);
  ASSERT_NE(to, std::string::npos);
  text.erase(from, to - from);
  const std::string rigid = (dir.path / "rigid_block.yaml").string();
  std::ofstream(rigid) << text;

  const std::string soft_out = (dir.path / "soft").string(),
                    rigid_out = (dir.path / "rigid").string();
  const std::string s = capture(shipped, soft_out);
  const std::string r = capture(rigid, rigid_out);
  EXPECT_EQ(json_number(s, "frames_written"), 52.0) << s;
  // the contact point (the middle of the block's top) and the dent's radius in pixels
  const hapto::render::CameraDef cam =
      hapto::view::render_model_for(hapto::engine::load_scene(shipped)).cameras.at(0);
  const auto c = hapto::render::project_to_pixel(cam, kW, kH, Eigen::Vector3d(0, 0, 0.02));
  const auto e = hapto::render::project_to_pixel(cam, kW, kH, Eigen::Vector3d(0.012, 0, 0.02));
  ASSERT_TRUE(c && e);
  const double radius = (*e - *c).norm();
  ASSERT_GT(radius, 10.0);
  const auto frame = [](const std::string& out, int k) {
    char name[32];
    std::snprintf(name, sizeof name, "/frame_%06d.png", k);
    return out + name;
  };
  // frame 15: t = 0.6 s, the hand above; frame 50: t = 2.0 s, the hand pressing
  const Changed before = changed(frame(soft_out, 15), frame(rigid_out, 15), *c, radius);
  const Changed during = changed(frame(soft_out, 50), frame(rigid_out, 50), *c, radius);
  RecordProperty("dent_pixels", during.n);
  EXPECT_GT(during.n, 30) << "pixels the dent changes";
  EXPECT_LT(before.n, during.n / 5) << before.n << " before, " << during.n << " during";
  EXPECT_LT(std::hypot(during.x - c->x(), during.y - c->y()), 0.5 * radius)
      << during.x << "," << during.y << " vs " << c->x() << "," << c->y();
  // before -> during: the soft block changes more there than the rigid one (both show the
  // tool coming down and its force; only the soft one dents, the tool sinking with it)
  const Changed soft_press = changed(frame(soft_out, 15), frame(soft_out, 50), *c, radius);
  const Changed rigid_press = changed(frame(rigid_out, 15), frame(rigid_out, 50), *c, radius);
  EXPECT_GT(soft_press.n, rigid_press.n + during.n / 5)
      << soft_press.n << " soft, " << rigid_press.n << " rigid";
}

TEST(CaptureSoft, TheRunSummaryCountsTheSoftBody) {
  const hapto_test::ScratchDir dir("cli_run_soft");
  const hapto_test::Result r =
      run("run " + std::string(HAPTO_SOURCE_DIR) +
          "/scenes/soft_block.yaml --no-frames --json --out " + (dir.path / "run").string());
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "soft_bodies"), 1.0) << r.out;
  EXPECT_EQ(json_number(r.out, "soft_faults"), 0.0) << r.out;
  EXPECT_EQ(json_number(r.out, "soft_frozen"), 0.0) << r.out;
  // 3.4 s at a 4 ms soft step
  EXPECT_EQ(json_number(r.out, "soft_steps"), 850.0) << r.out;
  EXPECT_GT(json_number(r.out, "soft_step_ms_p50"), 0.0) << r.out;
  EXPECT_GE(json_number(r.out, "soft_step_ms_p99"), json_number(r.out, "soft_step_ms_p50"));
  // lifted at 2.8 s: at the end the block is back near its sag (well under the dent)
  EXPECT_LT(json_number(r.out, "soft_max_displacement_m"), 5e-4) << r.out;
  // every key the summary had is still there
  for (const char* key : {"physics_steps", "dynamic_bodies", "ticks", "max_force_n"})
    EXPECT_NE(r.out.find(std::string("\"") + key + "\""), std::string::npos) << key;
}

}  // namespace
