// capture_physics_test.cpp: `hapto capture` runs the engine `hapto run` runs, physics on.
//
//   frame 0: the peg stands beside the hole      frame 300: the peg is in the hole
//
// Expected properties: capture steps Bullet (as many steps as the scene time it covers),
// the peg travels the ~3 cm of its insertion as in `hapto run`, and the frames show it:
// the peg's orange pixels move between the first frame and the 300th (its centroid by
// more than 10 px at 320 x 240).
#include <gtest/gtest.h>

#include <cmath>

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

}  // namespace
