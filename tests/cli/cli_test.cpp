// cli_test.cpp: the hapto program as a user runs it.
//
// Properties: every subcommand has --help; --json prints one object with the stable
// keys; fk and ik invert each other through the command line; bad flags and bad model
// files fail with a message naming the flag or the file, line and field; the main job
// writes its plots and CSV.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "run_hapto.hpp"

#include "hapto/core/png_file.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/render/egl_context.hpp"
#include "hapto/render/frame_capture.hpp"
#include "hapto/render/renderer.hpp"
#include "hapto/view/scene_render.hpp"

namespace {

using hapto_test::Result;
using hapto_test::run;

// the numbers of a JSON array value "key": [a, b, c] (flat arrays only)
std::vector<double> json_numbers(const std::string& json, const std::string& key) {
  std::vector<double> v;
  std::size_t at = json.find("\"" + key + "\": [");
  if (at == std::string::npos) return v;
  at = json.find('[', at) + 1;
  const std::size_t end = json.find(']', at);
  std::string body = json.substr(at, end - at);
  std::size_t pos = 0;
  while (pos < body.size()) {
    std::size_t used = 0;
    v.push_back(std::stod(body.substr(pos), &used));
    pos += used;
    pos = body.find_first_not_of(", ", pos);
  }
  return v;
}

TEST(Cli, EverySubcommandHasHelp) {
  for (const char* c : {"--help", "device --help", "device report --help", "device fk --help",
                        "device ik --help", "eval --help", "eval gravity --help", "touch --help",
                        "scene check --help", "capture --help"}) {
    const Result r = run(c);
    EXPECT_EQ(r.status, 0) << c << "\n" << r.out;
    EXPECT_NE(r.out.find("usage: hapto"), std::string::npos) << c;
  }
}

TEST(Cli, ReportJsonHasTheStableKeys) {
  const Result r = run("device report --json");
  ASSERT_EQ(r.status, 0) << r.out;
  EXPECT_EQ(r.out.front(), '{');
  for (const char* key :
       {"fk_roundtrip_max_error_m", "jacobian_fd_max_rel_error", "gravity_max_torque_error_nm",
        "gravity_max_torque_error_pct", "identified_max_torque_error_nm", "capability_centre_n",
        "\"+x\"", "\"-z\"", "gravity_load_fig10_n", "geometry", "a_m", "b_m", "capstan_radius_m",
        "rod_length_m"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
}

TEST(Cli, FkAndIkInvertEachOther) {
  const Result ik = run("device ik --position 0.05,0.01,0.02 --json");
  ASSERT_EQ(ik.status, 0) << ik.out;
  EXPECT_NE(ik.out.find("\"status\": \"ok\""), std::string::npos);
  const std::vector<double> a = json_numbers(ik.out, "alpha_rad");
  ASSERT_EQ(a.size(), 3u) << ik.out;
  char arg[200];
  std::snprintf(arg, sizeof arg, "device fk --alpha %.17g,%.17g,%.17g --wrist 0.1,0.2,0.3 --json",
                a[0], a[1], a[2]);
  const Result fk = run(arg);
  ASSERT_EQ(fk.status, 0) << fk.out;
  const std::vector<double> p = json_numbers(fk.out, "position_m");
  ASSERT_EQ(p.size(), 3u) << fk.out;
  EXPECT_NEAR(p[0], 0.05, 1e-9);
  EXPECT_NEAR(p[1], 0.01, 1e-9);
  EXPECT_NEAR(p[2], 0.02, 1e-9);
  EXPECT_NE(fk.out.find("\"rotation\": [["), std::string::npos);
  EXPECT_NE(fk.out.find("\"jacobian\": [["), std::string::npos);
}

TEST(Cli, UnreachablePositionReportsItsStatus) {
  const Result r = run("device ik --position 1,0,0 --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.out.find("\"status\": \"unreachable\""), std::string::npos) << r.out;
}

TEST(Cli, BadFlagsAreNamed) {
  Result r = run("device report --jsn");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("did you mean '--json'"), std::string::npos) << r.out;
  r = run("device fk --alpha 0.1,zero,0.3");
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.out.find("--alpha"), std::string::npos) << r.out;
  r = run("device fk --alpha 0.1,0.2");
  EXPECT_EQ(r.status, 2);
  r = run("bogus");
  EXPECT_EQ(r.status, 2);
}

TEST(Cli, BadModelFileNamesFileLineAndField) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hapto_cli_test";
  std::filesystem::create_directories(dir);
  std::ifstream in(std::string(HAPTO_SOURCE_DIR) + "/device/models/delta7.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text.replace(text.find("rod_length_m: 0.162"), 19, "rod_length_m: 162");
  const std::string path = (dir / "mm.yaml").string();
  std::ofstream(path) << text;
  const Result r = run("device report --model " + path);
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.out.find(path + ":"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("geometry.rod_length_m"), std::string::npos) << r.out;
}

TEST(Cli, EvaluateWritesTheReportAndTheExperiments) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hapto_main_job";
  std::filesystem::remove_all(dir);
  const Result r = run("evaluate --quick --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f :
       {"device-report/trajectory.csv", "device-report/fig6_reference_torques.png",
        "device-report/fig7_point_mass_torques.png", "device-report/fig8_torque_error.png",
        "eval-gravity/fig10_gravity_response.png", "eval-gravity/fig11_gravity_error.png",
        "eval-static/fig12_static_x.png", "eval-static/fig14_static_z.png",
        "eval-tracking/fig17_tracking_z.png", "eval-tracking/tracking_x.csv", "summary.json"}) {
    EXPECT_GT(std::filesystem::file_size(dir / f), 100u) << f;
  }
  std::ifstream csv(dir / "device-report/trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header.rfind("t_s,x_m,y_m,z_m", 0), 0u);
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 201);
  for (const char* key : {"\"device_report\"", "mean_residual_n", "mean_residual_identified_n",
                          "max_continuous_force_n", "rms_error_n", "max_error_n"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key;
  }
}

TEST(Cli, EvalNamesABadDeviceAndTheExperiment) {
  Result r = run("eval gravity --device bogus");
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.out.find("unknown device 'bogus'"), std::string::npos) << r.out;
  r = run("eval nonsense");
  EXPECT_EQ(r.status, 2);
  r = run("eval static --help");
  EXPECT_EQ(r.status, 0);
  EXPECT_NE(r.out.find("--device"), std::string::npos);
}

TEST(Cli, TouchJsonHasTheStableKeys) {
  const Result r = run("touch --mesh icosphere:5 --sphere-radius 0.05 --ticks 2000 --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"force_mean_n", "force_rel_error_max", "\"contact_lost_ticks\": 0",
                          "tick_us_p50", "tick_us_p99", "tick_us_max", "bvh_build_ms"}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  }
  EXPECT_EQ(run("touch --mesh /nonexistent.obj --sphere-radius 0.05").status, 3);
  EXPECT_EQ(run("touch --mesh icosphere:4 --sphere-radius 0.05 --proxy-radius -0.001").status, 2);
  EXPECT_EQ(
      run("touch --mesh icosphere:5 --sphere-radius 0.05 --proxy-radius 0.001 --ticks 500").status,
      0);
}

TEST(Cli, SceneCheckReportsWhatItWouldLoad) {
  for (const char* name :
       {"default", "palpation", "dense_organ", "peg_in_hole", "wall", "thin_shell"}) {
    const Result r =
        run(std::string("scene check --json ") + HAPTO_SOURCE_DIR + "/scenes/" + name + ".yaml");
    EXPECT_EQ(r.status, 0) << name << "\n" << r.out;
    for (const char* key : {"\"valid\": true", "\"errors\": []", "\"warnings\"", "\"objects\""}) {
      EXPECT_NE(r.out.find(key), std::string::npos) << name << " " << key;
    }
  }
  const std::filesystem::path bad = std::filesystem::temp_directory_path() / "hapto_bad_scene.yaml";
  std::ofstream(bad) << "objects:\n  - name: a\n    primitive: box\n    haptc: {}\n";
  const Result r = run("scene check --json " + bad.string());
  EXPECT_EQ(r.status, 3);
  EXPECT_NE(r.out.find("\"valid\": false"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(bad.string() + ":4:5: objects[0].haptc: unknown key"), std::string::npos)
      << r.out;
}

TEST(Cli, CaptureWritesFramesOfTheScene) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hapto_capture_test";
  std::filesystem::remove_all(dir);
  const Result r =
      run(std::string("capture ") + HAPTO_SOURCE_DIR +
          "/scenes/default.yaml --frames 40 --size 160x120 --json --out " + dir.string());
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"\"frames_written\": 40", "\"fps\"", "\"width\": 160", "\"height\": 120",
                          "\"renderer\"", "\"out_dir\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  }
  // the organ is in the middle of the frame: its red dominates there, the background not
  const hapto::image::Image first = hapto::image::read_png((dir / "frame_000000.png").string());
  ASSERT_EQ(first.width, 160);
  const hapto::image::Rgb centre = first.at(80, 50), corner = first.at(2, 2);
  EXPECT_GT(centre.r, centre.g + 40) << int(centre.r) << " " << int(centre.g);
  EXPECT_LT(std::abs(int(corner.r) - int(corner.g)), 20);
  // the tool moves between the first and the last frame (the scripted hand presses in)
  const hapto::image::Image last = hapto::image::read_png((dir / "frame_000039.png").string());
  EXPECT_NE(first.rgb, last.rgb);
  EXPECT_EQ(run("capture /nonexistent.yaml").status, 3);
  EXPECT_EQ(
      run(std::string("capture ") + HAPTO_SOURCE_DIR + "/scenes/default.yaml --size 10").status, 2);
}

TEST(DisplayMesh, DecimationMeetsTheBudgetAndKeepsTheShape) {
  // a 327,680-triangle organ to 20,000 for display
  hapto::engine::GeneratedMeshDef def;
  def.subdivisions = 7;
  const hapto::engine::TriangleMesh organ = hapto::engine::make_organ(def);
  hapto::render::Geometry g;
  g.positions = organ.vertices;
  for (const auto& t : organ.triangles) g.indices.insert(g.indices.end(), t.begin(), t.end());
  const hapto::render::Geometry d = hapto::view::decimated(g, 20000);
  EXPECT_LE(d.triangle_count(), 30000u);
  EXPECT_GE(d.triangle_count(), 5000u);
  // every kept vertex is an original vertex, and the extremes survive (within 2 %)
  Eigen::Vector3f lo = g.positions[0], hi = lo, dlo = lo, dhi = lo;
  for (const auto& p : g.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  dlo = g.positions[d.indices[0]];
  dhi = dlo;
  for (std::uint32_t i : d.indices) {
    dlo = dlo.cwiseMin(g.positions[i]);
    dhi = dhi.cwiseMax(g.positions[i]);
  }
  EXPECT_LE((dhi - hi).norm() + (dlo - lo).norm(), 0.02f * (hi - lo).norm());
}

TEST(DisplayMesh, ASeparateDisplayMeshIsDrawnAndTheHapticOneFelt) {
  // the fandisk part is felt; the 10-triangle open box is what is drawn
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hapto_display_mesh";
  std::filesystem::create_directories(dir);
  std::filesystem::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/fandisk.obj",
                             dir / "part.obj", std::filesystem::copy_options::overwrite_existing);
  std::filesystem::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/open_box.obj",
                             dir / "shown.obj", std::filesystem::copy_options::overwrite_existing);
  std::ofstream(dir / "scene.yaml")
      << "objects:\n  - name: part\n    mesh: part.obj\n    scale: 0.01\n"
         "    display: { mesh: shown.obj }\n";
  const hapto::engine::SceneModel scene = hapto::engine::load_scene((dir / "scene.yaml").string());
  EXPECT_EQ(scene.objects[0].triangles, 12946u);  // felt
  const hapto::render::RenderModelDef def = hapto::view::render_model_for(scene);
  ASSERT_EQ(def.meshes.size(), 1u);
  EXPECT_EQ(def.meshes[0].geometry.triangle_count(), 10u);  // drawn
}

//   camera -> [ cube 10 cm, checker.png on every face ]
// Expected: the asset's UVs and texture reach the render model (128 x 128), and the
// drawn face shows both checker colours (orange and blue), not one flat colour; a
// display texture on a mesh without UVs is refused naming the field.
TEST(Cli, TexturesFromTheAssetAreDrawn) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hapto_texture";
  std::filesystem::create_directories(dir);
  for (const char* f : {"textured_cube.obj", "textured_cube.mtl", "checker.png", "open_box.obj"}) {
    std::filesystem::copy_file(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/" + f, dir / f,
                               std::filesystem::copy_options::overwrite_existing);
  }
  std::ofstream(dir / "scene.yaml")
      << "objects:\n  - name: cube\n    mesh: textured_cube.obj\n    scale: 0.1\n"
         "    display: { colour: [1, 1, 1] }\n"
         "cameras:\n  - { eye_m: [0.3, 0.0, 0.0], target_m: [0, 0, 0], fov_deg: 30 }\n";
  const hapto::engine::SceneModel scene = hapto::engine::load_scene((dir / "scene.yaml").string());
  const hapto::render::RenderModelDef def = hapto::view::render_model_for(scene);
  ASSERT_EQ(def.meshes.size(), 1u);
  EXPECT_EQ(def.meshes[0].texture.width, 128);
  EXPECT_EQ(def.meshes[0].geometry.uvs.size(), def.meshes[0].geometry.positions.size());
  // draw it: the face towards the camera fills the centre of the image
  hapto::render::EglContext context;
  const hapto::render::RenderModel model(def);
  hapto::render::RendererDef rd;
  rd.width = 96;
  rd.height = 96;
  hapto::render::Renderer renderer(context, model, rd);
  hapto::render::RenderSnapshot snap;
  snap.show_cursor = snap.show_proxy = snap.show_force = snap.show_contacts = false;
  renderer.render(snap);
  const hapto::image::Image img = hapto::render::read_frame(context, renderer.target());
  int orange = 0, blue = 0;
  for (int y = 30; y < 66; ++y) {
    for (int x = 30; x < 66; ++x) {
      const hapto::image::Rgb c = img.at(x, y);
      if (c.r > c.b + 60) ++orange;
      if (c.b > c.r + 40) ++blue;
    }
  }
  EXPECT_GT(orange, 200);
  EXPECT_GT(blue, 200);
  // a texture asked for on a mesh without UVs
  std::ofstream(dir / "bad.yaml")
      << "objects:\n  - name: box\n    mesh: open_box.obj\n    display: { texture: checker.png }\n";
  const hapto::engine::SceneModel bad = hapto::engine::load_scene((dir / "bad.yaml").string());
  try {
    hapto::view::render_model_for(bad);
    FAIL() << "no error";
  } catch (const hapto::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("objects[0].display.texture: box: "), std::string::npos)
        << e.what();
  }
}

TEST(Cli, EvalTrackingJsonHasTheStableKeys) {
  const Result r = run("eval tracking --quick --json");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* key : {"\"rms_error_n\": {\"x\"", "\"max_error_n\": {\"x\""}) {
    EXPECT_NE(r.out.find(key), std::string::npos) << key << "\n" << r.out;
  }
}

}  // namespace
