// golden_test.cpp: one small lit scene against a stored image.
//
//          back wall (y = 0.3)
//     capsule ====           eye (0.15, -0.35, 0.15) looking at (0, 0.03, 0)
//   ( sphere )  [box]        two lights: directional from above, a point light
//   ----------floor (z = -0.05)------
//        cursor o--o proxy, force arrow up, one contact marker
//
// expected: the frame matches tests/render/golden/scene_160x120.png to within 6 levels
// per channel on all but 0.5 % of the pixels (llvmpipe is deterministic for the same
// input; the tolerance absorbs other CPUs' and Mesa versions' rounding). regenerate with
// HAPTO_UPDATE_GOLDEN=1 after a deliberate change, and look at the picture before
// committing it. on a mismatch the frame is saved next to the build for inspection.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "hapto/core/png_file.hpp"
#include "render_test_scenes.hpp"

namespace hapto::render {
namespace {

namespace fs = std::filesystem;

RenderModelDef golden_scene() {
  RenderModelDef def;
  def.background = {0.10f, 0.11f, 0.14f, 1.0f};
  def.ambient = {0.18f, 0.18f, 0.20f, 1.0f};
  def.cameras[0].eye = Eigen::Vector3d(0.15, -0.35, 0.15);
  def.cameras[0].target = Eigen::Vector3d(0.0, 0.03, 0.0);
  def.lights = {LightDef{.direction = Eigen::Vector3d(-0.3, 0.4, -1.0), .intensity = 0.8},
                LightDef{.kind = LightKind::point,
                         .position = Eigen::Vector3d(0.2, -0.2, 0.3),
                         .color = {1.0f, 0.9f, 0.8f, 1.0f},
                         .intensity = 0.12}};
  def.walls = {WallDef{.point = Eigen::Vector3d(0, 0, -0.05),
                       .normal = Eigen::Vector3d::UnitZ(),
                       .color = {0.55f, 0.55f, 0.58f, 1.0f},
                       .half_size = 0.5},
               WallDef{.point = Eigen::Vector3d(0, 0.3, 0),
                       .normal = -Eigen::Vector3d::UnitY(),
                       .color = {0.45f, 0.55f, 0.70f, 1.0f},
                       .half_size = 0.5}};
  PrimitiveDef sphere{
      .shape = PrimitiveShape::sphere, .radius = 0.04, .color = {0.95f, 0.55f, 0.15f, 1.0f}};
  sphere.pose.translation() = Eigen::Vector3d(-0.07, 0.02, -0.01);
  PrimitiveDef capsule{.shape = PrimitiveShape::capsule,
                       .radius = 0.02,
                       .half_length = 0.05,
                       .color = {0.60f, 0.35f, 0.80f, 1.0f}};
  capsule.pose =
      Eigen::Translation3d(0.0, 0.14, 0.0) * Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY());
  def.primitives = {sphere, capsule};

  // a posable flat-shaded box
  MeshDef box;
  box.geometry = make_box(Eigen::Vector3d::Constant(0.03));
  box.color = {0.15f, 0.70f, 0.65f, 1.0f};
  def.meshes.push_back(box);
  ObjectDef object;
  object.pose =
      Eigen::Translation3d(0.07, 0.0, -0.02) * Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ());
  def.objects.push_back(object);
  return def;
}

RenderSnapshot golden_snapshot() {
  RenderSnapshot s;
  s.tool_position = Eigen::Vector3d(0.0, -0.06, 0.06);
  s.proxy_position = Eigen::Vector3d(0.02, -0.05, 0.035);
  s.force = Eigen::Vector3d(0.5, 0.3, 3.0);
  s.contacts = {s.proxy_position};
  return s;
}

TEST(Golden, SmallSceneMatchesTheStoredImage) {
  const fs::path golden = fs::path(HAPTO_SOURCE_DIR) / "tests/render/golden/scene_160x120.png";
  const auto context = testing::make_context();
  const image::Image frame =
      testing::render_frame(*context, RenderModel(golden_scene()), golden_snapshot());

  // regenerate on request
  const char* update = std::getenv("HAPTO_UPDATE_GOLDEN");
  if (update != nullptr && std::string(update) == "1") {
    image::write_png(golden.string(), frame);
    GTEST_SKIP() << "wrote " << golden << " (HAPTO_UPDATE_GOLDEN=1)";
  }
  ASSERT_TRUE(fs::exists(golden)) << golden << " is missing; run with HAPTO_UPDATE_GOLDEN=1";
  const image::Image want = image::read_png(golden.string());
  ASSERT_EQ(want.width, frame.width);
  ASSERT_EQ(want.height, frame.height);

  // count pixels off by more than the tolerance in any channel
  const int tolerance = 6;
  const double max_fraction = 0.005;
  int differing = 0, worst = 0;
  for (std::size_t p = 0; p < frame.rgb.size(); p += 3) {
    int diff = 0;
    for (std::size_t c = 0; c < 3; ++c)
      diff = std::max(diff, std::abs(frame.rgb[p + c] - want.rgb[p + c]));
    worst = std::max(worst, diff);
    if (diff > tolerance) ++differing;
  }
  const double fraction = double(differing) / (frame.width * frame.height);
  if (fraction > max_fraction) {
    const fs::path actual = fs::path(HAPTO_BINARY_DIR) / "render-test-output" / "golden_actual.png";
    fs::create_directories(actual.parent_path());
    image::write_png(actual.string(), frame);
    ADD_FAILURE() << differing << " pixels (" << 100.0 * fraction << " %) differ by more than "
                  << tolerance << " (worst " << worst << "); the frame is in " << actual;
  }
}

}  // namespace
}  // namespace hapto::render
