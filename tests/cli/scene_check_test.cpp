// scene_check_test.cpp: `hapto scene check` finds what `hapto run` refuses; scene budgets;
// the warnings the docs promise, printed by both.
//
// Each scene is written into a scratch folder and given to the real hapto binary: a scene
// that `run` cannot run is refused by `scene check` too, with exit 3 and the same
// FILE:LINE:COLUMN: FIELD message, and `run` refuses it with that message and exit 3.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "run_hapto.hpp"
#include "tests/scratch_dir.hpp"

namespace {

namespace fs = std::filesystem;
using hapto_test::Result;
using hapto_test::run;

fs::path scratch() {
  static const hapto_test::ScratchDir dir("scene_check");
  return dir.path;
}

fs::path write_scene(const std::string& name, const std::string& yaml) {
  const fs::path p = scratch() / (name + ".yaml");
  std::ofstream(p) << yaml;
  return p;
}

using hapto_test::read_whole_file;

// both commands refuse the scene with exit 3 and "FILE:<located>" followed by `what`
void expect_refused(const std::string& name, const std::string& yaml, const std::string& located,
                    const std::string& what) {
  const fs::path p = write_scene(name, yaml);
  const std::string where = p.string() + ":" + located;
  const Result check = run("scene check " + p.string());
  EXPECT_EQ(check.status, 3) << check.out;
  EXPECT_NE(check.out.find(where), std::string::npos) << "no '" << where << "' in\n" << check.out;
  EXPECT_NE(check.out.find(what), std::string::npos) << "no '" << what << "' in\n" << check.out;
  const Result r = run("run " + p.string() + " --out " + (scratch() / (name + "_out")).string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(where), std::string::npos) << "no '" << where << "' in\n" << r.out;
}

constexpr const char* kShortRun = "run:\n  duration_s: 0.05\n";

TEST(SceneCheck, RefusesACameraWhoseUpIsZeroOrAlongTheView) {
  expect_refused("up_zero",
                 std::string(kShortRun) +
                     "cameras:\n  - eye_m: [0.3, 0.0, 0.2]\n    target_m: [0, 0, 0]\n"
                     "    up: [0, 0, 0]\n",
                 "6:9: cameras[0].up: ", "zero");
  expect_refused("up_parallel",
                 std::string(kShortRun) +
                     "cameras:\n  - eye_m: [0.0, 0.0, 0.3]\n    target_m: [0, 0, 0]\n"
                     "    up: [0, 0, 1]\n",
                 "6:9: cameras[0].up: ", "parallel");
}

TEST(SceneCheck, RefusesADisplayMeshOutsideTheAssetRoot) {
  expect_refused(
      "display_outside",
      std::string(kShortRun) +
          "objects:\n  - name: organ\n    generated: { shape: icosphere, subdivisions: 1 }\n"
          "    display:\n      mesh: ../../../etc/hostname\n",
      "7:13: objects[0].display.mesh: ", "leaves the asset root");
}

TEST(SceneCheck, RefusesADynamicPlane) {
  expect_refused("dynamic_plane",
                 std::string(kShortRun) +
                     "objects:\n  - name: floor\n    primitive: plane\n    body: { mass_kg: 1 }\n",
                 "6:11: objects[0].body: ", "plane");
}

TEST(SceneCheck, RefusesAFlatMeshAsABody) {
  std::ofstream(scratch() / "sheet.obj")
      << "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
  expect_refused("flat_body",
                 std::string(kShortRun) +
                     "objects:\n  - name: sheet\n    mesh: sheet.obj\n    scale: 0.01\n"
                     "    body: { mass_kg: 0.1 }\n",
                 "7:11: objects[0].body: ", "no volume");
}

TEST(SceneCheck, RefusesAHandStartTheDeviceCannotReach) {
  expect_refused("unreachable_hand",
                 "run:\n  duration_s: 0.05\n  hand:\n    trajectory:\n      - t_s: 0\n"
                 "        position_m: [0.5, 0.0, 0.0]\n",
                 "6:21: run.hand.trajectory[0].position_m: ", "cannot reach");
}

//   waypoint 0 at the organ of the default scene, waypoint 1 half a metre out
// Expected: a warning at the unreachable waypoint, from scene check and from the run
// (which goes on: the scripted hand only pulls the handle against its limits).
TEST(SceneCheck, WarnsOfAWaypointTheDeviceCannotReach) {
  const fs::path p = write_scene("far_waypoint",
                                 "run:\n  duration_s: 0.05\n  hand:\n    trajectory:\n"
                                 "      - { t_s: 0, position_m: [0.045, 0.0, 0.005] }\n"
                                 "      - t_s: 1\n        position_m: [0.5, 0.0, 0.0]\n");
  const std::string expected = p.string() +
                               ":7:21: run.hand.trajectory[1].position_m: the device cannot reach "
                               "this waypoint (unreachable)";
  const Result check = run("scene check " + p.string());
  EXPECT_EQ(check.status, 0) << check.out;
  EXPECT_NE(check.out.find("warning: " + expected), std::string::npos) << check.out;
  const Result r =
      run("run " + p.string() + " --no-frames --out " + (scratch() / "far_out").string());
  EXPECT_EQ(r.status, 0) << r.out;
  EXPECT_NE(r.out.find("warning: " + expected), std::string::npos) << r.out;
}

TEST(SceneCheck, RefusesAZeroDuration) {
  expect_refused("zero_duration", "run:\n  duration_s: 0\n",
                 "2:15: run.duration_s: ", "run.duration_s");
}

TEST(SceneCheck, RefusesATextureOnAGeneratedMesh) {
  fs::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/checker.png",
                scratch() / "checker.png", fs::copy_options::overwrite_existing);
  expect_refused("texture_generated",
                 std::string(kShortRun) +
                     "objects:\n  - name: a\n    generated: { shape: icosphere, subdivisions: 1 }\n"
                     "    display:\n      texture: checker.png\n",
                 "7:16: objects[0].display.texture: ", "mesh file");
}

TEST(SceneCheck, RefusesATextureOnAMeshWithoutUvs) {
  for (const char* f : {"checker.png", "open_box.obj"}) {
    fs::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/" + f, scratch() / f,
                  fs::copy_options::overwrite_existing);
  }
  expect_refused("texture_no_uvs",
                 std::string(kShortRun) +
                     "objects:\n  - name: box\n    mesh: open_box.obj\n"
                     "    display:\n      texture: checker.png\n",
                 "7:16: objects[0].display.texture: ", "no texture coordinates");
}

TEST(SceneCheck, RefusesADirectionalLightWithoutADirection) {
  expect_refused(
      "light_zero",
      std::string(kShortRun) + "lights:\n  - type: directional\n    direction: [0, 0, 0]\n",
      "5:16: lights[0].direction: ", "zero");
}

TEST(SceneCheck, RefusesAnUnknownDevice) {
  expect_refused("unknown_device", std::string(kShortRun) + "device:\n  name: simm\n",
                 "4:9: device.name: ", "unknown device");
  expect_refused("serial_without_path", std::string(kShortRun) + "device:\n  name: 'serial:'\n",
                 "4:9: device.name: ", "serial needs a path");
}

// capture runs the simulated device only: a scene for a serial link is refused at its
// device.name, exit 3 (it was exit 4, unlocated)
TEST(SceneCheck, CaptureNamesTheDeviceItCannotRun) {
  const fs::path p = write_scene("capture_serial", "device:\n  name: serial:/dev/ttyACM0\n");
  const Result r = run("capture " + p.string() + " --frames 1 --out " +
                       (scratch() / "capture_serial_out").string());
  EXPECT_EQ(r.status, 3) << r.out;
  EXPECT_NE(r.out.find(p.string() + ":2:9: device.name: a headless run needs the simulated device"),
            std::string::npos)
      << r.out;
}

//   o0: organ, subdivisions 9 (5,242,880 triangles)  o1: the same again
// Expected: beyond the scene's triangle budget at o1, named with its field, refused by
// both commands before anything is built (the red team's 4.7 GB scene was "valid").
TEST(SceneCheck, RefusesAScenePastItsTriangleBudget) {
  expect_refused("over_budget",
                 std::string(kShortRun) +
                     "objects:\n  - name: o0\n    generated: { subdivisions: 9 }\n"
                     "  - name: o1\n    generated:\n      subdivisions: 9\n",
                 "8:21: objects[1].generated.subdivisions: ", "budget");
}

//   40 dynamic spheres (32 are felt), a generated body asking for shape static_mesh, a
//   static open box (open edges)
// Expected: each documented warning, located, in scene check's text and JSON and on
// hapto run's stderr and in its summary.json.
TEST(SceneCheck, EveryDocumentedWarningIsPrinted) {
  fs::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/open_box.obj",
                scratch() / "open_box.obj", fs::copy_options::overwrite_existing);
  std::string yaml = std::string(kShortRun) +
                     "objects:\n"
                     "  - name: shell\n    mesh: open_box.obj\n    scale: 0.01\n"
                     "    pose: { position_m: [0, 0, -0.2] }\n"
                     "  - name: lump\n    generated: { shape: icosphere, subdivisions: 1 }\n"
                     "    pose: { position_m: [0.2, 0, 0] }\n"
                     "    body: { mass_kg: 0.1, shape: static_mesh }\n";
  for (int k = 0; k < 39; ++k) {
    yaml += "  - { name: ball" + std::to_string(k) +
            ", primitive: sphere, radius_m: 0.005, pose: { position_m: [" +
            std::to_string(-0.2 + 0.011 * k) + ", 0.2, 0] }, body: { mass_kg: 0.01 } }\n";
  }
  const fs::path p = write_scene("warnings", yaml);
  const std::vector<std::string> expected = {
      p.string() + ":5:11: objects[0].mesh: shell: ",
      "open edges",
      p.string() + ":11:34: objects[1].body.shape: lump: ",
      "using its convex hull",
      p.string() + ":43:",
      "objects[33].body: 40 dynamic bodies: the first 32 are felt"};
  const auto expect_all = [&](const std::string& out, const char* what) {
    for (const std::string& e : expected) {
      EXPECT_NE(out.find(e), std::string::npos) << what << ": no '" << e << "' in\n" << out;
    }
  };
  const Result text = run("scene check " + p.string());
  EXPECT_EQ(text.status, 0) << text.out;
  expect_all(text.out, "scene check");
  const Result json = run("scene check --json " + p.string());
  EXPECT_EQ(json.status, 0) << json.out;
  expect_all(json.out.substr(json.out.find("\"warnings\"")), "scene check --json");
  const fs::path out = scratch() / "warnings_out";
  const Result r = run("run " + p.string() + " --no-frames --out " + out.string());
  EXPECT_EQ(r.status, 0) << r.out;
  expect_all(r.out, "run");
  const std::string summary = read_whole_file(out / "summary.json");
  ASSERT_NE(summary.find("\"warnings\": ["), std::string::npos) << summary;
  expect_all(summary.substr(summary.find("\"warnings\": [")), "summary.json");
}

}  // namespace
