// capture_physics_test.cpp: `hapto capture` runs the engine `hapto run` runs, physics on.
//
//   frame 0: the peg stands beside the hole      frame 300: the peg is in the hole
//
// Expected properties: capture steps Bullet (as many steps as the scene time it covers),
// the peg travels the ~3 cm of its insertion as in `hapto run`, and the frames show it:
// the peg's orange pixels move between the first frame and the 300th (its centroid by
// more than 10 px at 320 x 240). With a scene of two devices (scenes/bimanual.yaml) both
// run and both are drawn: the summary lists two devices, each of which felt the box, and
// the frames show a tool on each side of the box (the cursors at the start, the force
// arrows while they press), where a run of the first device only leaves one side empty.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "hapto/core/png_file.hpp"
#include "tests/cli/run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

using hapto_test::json_number;
using hapto_test::run;

// the centroid of the peg's orange pixels (x, y) and their count
struct Blob {
  double x = 0.0, y = 0.0;
  int n = 0;
};

Blob orange_blob(const std::string& file) {
  const hapto::image::Image img = hapto::image::read_png(file);
  Blob b;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      const hapto::image::Rgb c = img.at(x, y);
      if (c.r > 120 && c.g > 70 && c.b < 60 && c.r > c.g + 30) {
        b.x += x;
        b.y += y;
        ++b.n;
      }
    }
  }
  if (b.n > 0) {
    b.x /= b.n;
    b.y /= b.n;
  }
  return b;
}

TEST(CapturePhysics, ThePegGoesInTheHoleInTheFramesToo) {
  const hapto_test::ScratchDir dir("cli_capture_peg");
  const std::string out = (dir.path / "frames").string();
  const hapto_test::Result r = run("capture " + std::string(HAPTO_SOURCE_DIR) +
                                   "/scenes/peg_in_hole.yaml --frames 315 --size 320x240 --json "
                                   "--out " +
                                   out);
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(json_number(r.out, "frames_written"), 315.0) << r.out;
  EXPECT_EQ(json_number(r.out, "dynamic_bodies"), 1.0) << r.out;
  // 315 frames at 30 fps: 10.48 s of scene time at the 1 ms physics step
  EXPECT_NEAR(json_number(r.out, "physics_steps"), 10483.0, 2.0) << r.out;
  EXPECT_GT(json_number(r.out, "max_body_travel_m"), 0.02) << r.out;
  const Blob first = orange_blob(out + "/frame_000000.png");
  const Blob later = orange_blob(out + "/frame_000300.png");
  ASSERT_GT(first.n, 100);
  ASSERT_GT(later.n, 100);
  EXPECT_GT(std::hypot(later.x - first.x, later.y - first.y), 10.0)
      << "centroid " << first.x << "," << first.y << " -> " << later.x << "," << later.y;
}

// the overlay's colours, lit, and the box's orange (scenes/bimanual.yaml)
bool box_orange(const hapto::image::Rgb& c) {
  return c.r > 150 && c.g > 0.5 * c.r && c.g < 0.7 * c.r && c.b < 0.4 * c.r;
}
bool cursor_yellow(const hapto::image::Rgb& c) {
  return c.r > 150 && c.g > 0.72 * c.r && c.b < 0.35 * c.r;
}
bool force_red(const hapto::image::Rgb& c) {
  return c.r > 120 && c.g < 0.4 * c.r && c.b < 0.4 * c.r;
}

// how many pixels of a colour lie left and right of the box's centroid
struct Sides {
  int left = 0, right = 0;
  int box = 0;
};

template <typename Colour>
Sides beside_the_box(const std::string& file, Colour colour) {
  const hapto::image::Image img = hapto::image::read_png(file);
  double box_x = 0.0;
  Sides s;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (box_orange(img.at(x, y))) {
        box_x += x;
        ++s.box;
      }
  if (s.box > 0) box_x /= s.box;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (colour(img.at(x, y))) ++(x < box_x ? s.left : s.right);
  return s;
}

TEST(CapturePhysics, BothDevicesOfABimanualSceneRunAndAreDrawn) {
  const hapto_test::ScratchDir dir("cli_capture_bimanual");
  const std::string out = (dir.path / "frames").string();
  const hapto_test::Result r = run("capture " + std::string(HAPTO_SOURCE_DIR) +
                                   "/scenes/bimanual.yaml --frames 50 --size 640x480 --json "
                                   "--out " +
                                   out);
  ASSERT_EQ(r.status, 0) << r.out;
  const nlohmann::json j = nlohmann::json::parse(r.out.substr(0, r.out.find('\n')));
  ASSERT_EQ(j.at("devices").size(), 2u) << r.out;
  for (const auto& d : j.at("devices")) {
    EXPECT_EQ(d.at("name"), "sim");
    EXPECT_EQ(d.at("ticks"), 1650);  // 49.5 frames at 30 fps
    EXPECT_GT(d.at("max_force_n").get<double>(), 0.3) << "a hand did not press the box";
    EXPECT_EQ(d.at("device_faults"), 0);
  }
  // at the start both tools (the yellow cursors) stand apart, one on each side of the
  // box; pressing (1.6 s) each hand's force arrow (red) sticks out of its side
  const Sides apart = beside_the_box(out + "/frame_000000.png", cursor_yellow);
  const Sides pressing = beside_the_box(out + "/frame_000048.png", force_red);
  RecordProperty("cursor_pixels_left_right",
                 std::to_string(apart.left) + " " + std::to_string(apart.right));
  RecordProperty("force_pixels_left_right",
                 std::to_string(pressing.left) + " " + std::to_string(pressing.right));
  ASSERT_GT(apart.box, 1000);
  ASSERT_GT(pressing.box, 1000);
  EXPECT_GT(apart.left, 100) << apart.right;
  EXPECT_GT(apart.right, 100) << apart.left;
  EXPECT_GT(pressing.left, 20) << pressing.right;
  EXPECT_GT(pressing.right, 20) << pressing.left;
}

}  // namespace
