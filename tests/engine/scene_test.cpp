// scene_test.cpp: the shipped scenes and the errors for bad ones.
//
// Properties: every scene in scenes/ loads and holds what it says (objects, triangle
// counts, materials, walls, the 0.5 mm peg clearance, the device map, the hand); bad
// files are refused with FILE:LINE:COLUMN, the field and a reason, unknown keys with the
// nearest valid key; assets outside the scene's folder, missing assets and empty meshes
// are refused with the path; nothing half-loaded comes back; `color` is the colour key,
// the old spelling `colour` loads the same colour with a warning at its line, both in one
// map is refused.
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {
namespace {

std::string scene_path(const std::string& name) {
  return std::string(HAPTO_SOURCE_DIR) + "/scenes/" + name + ".yaml";
}

const ObjectDef& object(const SceneDef& s, const std::string& name) {
  for (const ObjectDef& o : s.objects)
    if (o.name == name) return o;
  throw std::runtime_error("no object " + name);
}

TEST(Scenes, DefaultIsASmallMedicalScene) {
  const SceneModel m = load_scene(scene_path("default"));
  ASSERT_EQ(m.objects.size(), 3u);
  EXPECT_EQ(m.objects[0].name, "organ");
  EXPECT_EQ(m.objects[0].triangles, 20480u);
  EXPECT_GT(m.objects[0].bvh_build_ms, 0.0);
  EXPECT_DOUBLE_EQ(object(m.def, "organ").material.stiffness_n_per_m, 300.0);
  EXPECT_TRUE(object(m.def, "organ").material.force_shading);
  EXPECT_TRUE(object(m.def, "instrument").body.dynamic);
  EXPECT_EQ(m.def.walls.size(), 1u);
  EXPECT_EQ(m.haptic_model->object_count(), 3);
  EXPECT_EQ(m.def.run.hand.size(), 5u);
  // the device's workspace centre maps 4.5 cm above the organ's centre
  const Eigen::Vector3d c = m.def.workspace.offset + Eigen::Vector3d(0.045, 0.0, 0.005);
  EXPECT_NEAR(c.z(), 0.045, 1e-12);
  // a segment from above the centre down hits the organ first
  const WorldHit h = HapticWorld(m.haptic_model).cast(c, Eigen::Vector3d(0, 0, -0.1));
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.object, m.objects[0].world_index);
}

TEST(Scenes, DenseOrganHasADenseOrgan) {
  const SceneModel m = load_scene(scene_path("dense_organ"));
  EXPECT_GE(m.objects[0].triangles, 200000u);
  EXPECT_GT(object(m.def, "liver").material.static_friction, 0.0);
  EXPECT_EQ(object(m.def, "liver").display.decimate_to, 20000);
}

TEST(Scenes, PegInHoleHasHalfAMillimetreClearance) {
  const SceneModel m = load_scene(scene_path("peg_in_hole"));
  const ObjectDef& peg = object(m.def, "peg");
  const ObjectDef& west = object(m.def, "plate_west");
  const ObjectDef& east = object(m.def, "plate_east");
  const double hole = (east.X_WO.translation().x() - east.primitive.half_extent.x()) -
                      (west.X_WO.translation().x() + west.primitive.half_extent.x());
  EXPECT_NEAR(hole - 2.0 * peg.primitive.half_extent.x(), 0.0005, 1e-9);
  const ObjectDef& south = object(m.def, "plate_south");
  const ObjectDef& north = object(m.def, "plate_north");
  const double hole_y = (north.X_WO.translation().y() - north.primitive.half_extent.y()) -
                        (south.X_WO.translation().y() + south.primitive.half_extent.y());
  EXPECT_NEAR(hole_y - 2.0 * peg.primitive.half_extent.y(), 0.0005, 1e-9);
  EXPECT_TRUE(peg.body.dynamic);
  // a segment straight down the hole's axis meets nothing of the plate
  EXPECT_FALSE(HapticWorld(m.haptic_model).cast({0.0, 0.0, 0.01}, {0.0, 0.0, -0.01}).hit);
}

TEST(Scenes, WallAndThinShell) {
  const SceneModel w = load_scene(scene_path("wall"));
  ASSERT_EQ(w.def.walls.size(), 2u);
  EXPECT_DOUBLE_EQ(w.def.walls[0].material.stiffness_n_per_m, 2000.0);
  EXPECT_DOUBLE_EQ(w.def.walls[0].material.damping_n_s_per_m, 2.0);
  const SceneModel t = load_scene(scene_path("thin_shell"));
  EXPECT_EQ(t.objects[1].clean.open_edges, 4u);
  ASSERT_EQ(t.warnings.size(), 1u);  // the open shell
  EXPECT_NE(t.warnings[0].find("open edges"), std::string::npos);
}

// a scene written to a temporary folder of this process (ctest runs tests in parallel
// processes: a shared file would be overwritten by another test), with its error
InputError error_of(const std::string& text, const std::string& name = "bad.yaml") {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hapto_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / name).string();
  std::ofstream(path) << text;
  try {
    load_scene(path);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "loaded:\n" << text;
  return InputError("", 0, 0, "", "");
}

TEST(SceneErrors, LocatedWithTheFieldAndTheReason) {
  // unknown key, with the nearest suggested
  InputError e =
      error_of("objects:\n  - name: a\n    primitive: box\n    haptc: {stiffness_n_per_m: 1}\n");
  EXPECT_EQ(e.line(), 4);
  EXPECT_EQ(e.field(), "objects[0].haptc");
  EXPECT_NE(std::string(e.what()).find("did you mean 'haptic'"), std::string::npos) << e.what();
  // negative stiffness, NaN, a wrong type, zero scale
  e = error_of("objects:\n  - name: a\n    primitive: box\n    haptic: {stiffness_n_per_m: -5}\n");
  EXPECT_EQ(e.field(), "objects[0].haptic.stiffness_n_per_m");
  EXPECT_EQ(e.line(), 4);
  e = error_of("walls:\n  - {point_m: [0, 0, .nan], normal: [0, 0, 1], stiffness_n_per_m: 1}\n");
  EXPECT_EQ(e.field(), "walls[0].point_m[2]");
  e = error_of("objects:\n  - name: a\n    primitive: box\n    half_extent_m: big\n");
  EXPECT_NE(std::string(e.what()).find("expected a list of 3 numbers"), std::string::npos);
  e = error_of("objects:\n  - name: a\n    mesh: x.obj\n    scale: 0\n");
  EXPECT_EQ(e.field(), "objects[0].scale");
  // a choice with a typo
  e = error_of("objects:\n  - name: a\n    primitive: sphre\n");
  EXPECT_NE(std::string(e.what()).find("did you mean 'sphere'"), std::string::npos) << e.what();
  // syntax
  e = error_of("objects: [\n");
  EXPECT_NE(std::string(e.what()).find("YAML syntax error"), std::string::npos);
  EXPECT_GT(e.line(), 0);
  // two sources, none, a dynamic body without mass
  e = error_of("objects:\n  - name: a\n    primitive: box\n    mesh: x.obj\n");
  EXPECT_NE(std::string(e.what()).find("exactly one of"), std::string::npos);
  e = error_of("objects:\n  - name: a\n    primitive: box\n    body: {dynamic: true}\n");
  EXPECT_NE(std::string(e.what()).find("needs mass_kg"), std::string::npos);
}

TEST(SceneErrors, AssetsAreCheckedWithTheirPath) {
  // leaving the scene's folder
  InputError e = error_of("objects:\n  - name: a\n    mesh: ../../../etc/hostname\n");
  EXPECT_NE(std::string(e.what()).find("leaves the asset root"), std::string::npos) << e.what();
  EXPECT_EQ(e.line(), 3);
  // missing
  e = error_of("objects:\n  - name: a\n    mesh: nowhere.obj\n");
  EXPECT_NE(std::string(e.what()).find("nowhere.obj"), std::string::npos) << e.what();
  // not a mesh
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hapto_scene_test_" + std::to_string(::getpid()));
  std::ofstream(dir / "junk.obj") << "not a mesh at all\n";
  e = error_of("objects:\n  - name: a\n    mesh: junk.obj\n");
  EXPECT_NE(std::string(e.what()).find("junk.obj"), std::string::npos) << e.what();
  EXPECT_EQ(e.field(), "objects[0].mesh");
}

//   objects[0]: a missing mesh file; objects[1], objects[2]: organs at subdivisions 9
// Expected: the generated meshes' triangles (20·4^9 each) are summed from their
// definitions before any asset is loaded: the budget is what is refused, at objects[2].
// the warnings naming a field
std::vector<std::string> warnings_on(const std::vector<std::string>& warnings,
                                     const std::string& field) {
  std::vector<std::string> found;
  for (const std::string& w : warnings)
    if (w.find(": " + field + ": ") != std::string::npos) found.push_back(w);
  return found;
}

TEST(SceneColor, TheOldSpellingColourGivesTheSameColorAndAWarningAtItsLine) {
  // the fuzz seed is scenes/default.yaml written with `colour` (two header lines more)
  const std::string old_file =
      std::string(HAPTO_SOURCE_DIR) + "/fuzz/corpus/fuzz_scene/default_old_spelling_colour.yaml";
  const SceneModel now = load_scene(scene_path("default"));
  const SceneModel old = load_scene(old_file);
  ASSERT_EQ(old.def.objects.size(), now.def.objects.size());
  for (std::size_t i = 0; i < now.def.objects.size(); ++i) {
    const ObjectDef& o = now.def.objects[i];
    EXPECT_EQ(old.def.objects[i].display.color, o.display.color) << o.name;
    // the file sets every colour: none is the default grey
    EXPECT_NE(o.display.color, DisplayDef{}.color) << o.name;
    const std::string field = "objects[" + std::to_string(i) + "].display.colour";
    EXPECT_TRUE(warnings_on(now.warnings, field).empty()) << field;
    const std::vector<std::string> w = warnings_on(old.warnings, field);
    ASSERT_EQ(w.size(), 1u) << field;
    // FILE:LINE:COLUMN, LINE the one that says colour
    std::ifstream in(old_file);
    std::string line;
    int n = 0, colour_line = 0;
    for (int object = -1; std::getline(in, line);) {
      ++n;
      if (line.find("  - name: ") == 0) ++object;
      if (object == static_cast<int>(i) && line.find("colour:") != std::string::npos &&
          line.find('#') == std::string::npos) {
        colour_line = n;
        break;
      }
    }
    ASSERT_GT(colour_line, 0) << field;
    EXPECT_EQ(w[0].rfind(old_file + ":" + std::to_string(colour_line) + ":", 0), 0u) << w[0];
    EXPECT_NE(w[0].find("write color"), std::string::npos) << w[0];
  }
  EXPECT_EQ(old.warnings.size(), now.warnings.size() + now.def.objects.size());
}

TEST(SceneColor, ALightTakesColorOrTheOldColourAndRefusesBoth) {
  const std::string light = "lights:\n  - type: point\n    position_m: [0, 0, 1]\n";
  const SceneDef now = parse_scene_text(light + "    color: [0.2, 0.4, 0.6]\n", "l.yaml");
  const SceneDef old = parse_scene_text(light + "    colour: [0.2, 0.4, 0.6]\n", "l.yaml");
  ASSERT_EQ(now.lights.size(), 1u);
  ASSERT_EQ(old.lights.size(), 1u);
  EXPECT_EQ(now.lights[0].color, Eigen::Vector3d(0.2, 0.4, 0.6));
  EXPECT_EQ(old.lights[0].color, now.lights[0].color);
  EXPECT_TRUE(now.warnings.empty());
  ASSERT_EQ(old.warnings.size(), 1u);
  EXPECT_EQ(old.warnings[0].rfind("l.yaml:4:", 0), 0u) << old.warnings[0];
  EXPECT_NE(old.warnings[0].find("lights[0].colour"), std::string::npos) << old.warnings[0];
}

TEST(SceneColor, AMapGivingBothSpellingsIsAnErrorAtItsLine) {
  InputError e = error_of(
      "objects:\n  - name: a\n    primitive: box\n"
      "    display:\n      color: [1, 0, 0]\n      colour: [0, 1, 0]\n");
  EXPECT_EQ(e.line(), 6);
  EXPECT_EQ(e.field(), "objects[0].display.colour");
  EXPECT_NE(std::string(e.what()).find("both color and colour"), std::string::npos) << e.what();
  e = error_of("lights:\n  - {colour: [1, 1, 1], color: [1, 1, 1]}\n");
  EXPECT_EQ(e.line(), 2);
  EXPECT_EQ(e.field(), "lights[0].colour");
  // the new spelling is range-checked as the old one was
  e = error_of("objects:\n  - name: a\n    primitive: box\n    display: {color: [2, 0, 0]}\n");
  EXPECT_EQ(e.field(), "objects[0].display.color[0]");
}

TEST(SceneBudget, GeneratedMeshesAreCountedBeforeAnythingIsLoaded) {
  const InputError e = error_of(
      "objects:\n  - name: gone\n    mesh: nowhere.obj\n"
      "  - name: a\n    generated: { subdivisions: 9 }\n"
      "  - name: b\n    generated: { subdivisions: 9 }\n");
  EXPECT_EQ(e.field(), "objects[2].generated.subdivisions") << e.what();
  EXPECT_EQ(e.line(), 7);
  EXPECT_NE(std::string(e.what()).find("b: 5242880 triangles"), std::string::npos) << e.what();
  EXPECT_NE(std::string(e.what()).find(std::to_string(kMaxSceneTriangles)), std::string::npos);
}

//   ten copies of an 81,920-triangle sphere file, then an organ at subdivisions 9
// Expected: each file's triangles are counted as it is imported, on top of the generated
// ones; the file that brings the scene past the budget is named at its `mesh` field.
TEST(SceneBudget, MeshFilesAreCountedAsTheyAreImported) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hapto_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  write_stl_binary((dir / "ball.stl").string(), make_icosphere(0.05, 6));
  std::string yaml = "objects:\n";
  for (int k = 0; k < 10; ++k) yaml += "  - { name: f" + std::to_string(k) + ", mesh: ball.stl }\n";
  yaml += "  - { name: organ, generated: { subdivisions: 9 } }\n";
  const std::size_t room = kMaxSceneTriangles - 20 * (std::size_t{1} << 18);
  const std::size_t first_over = room / 81920;  // the file that no longer fits
  ASSERT_LT(first_over, 10u);
  const InputError e = error_of(yaml);
  EXPECT_EQ(e.field(), "objects[" + std::to_string(first_over) + "].mesh") << e.what();
  EXPECT_NE(std::string(e.what()).find("budget"), std::string::npos) << e.what();
}

//   a binary STL whose header says 7,000,000 triangles (a sparse file of the matching size)
// Expected: refused from its header at its `mesh` field, before its 350 MB are read (the
// message counts the header's triangles; reading would have found them all degenerate).
TEST(SceneBudget, ABinaryStlIsCountedFromItsHeaderBeforeItIsRead) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hapto_scene_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::uint32_t n = 7000000;
  {
    std::ofstream f(dir / "huge.stl", std::ios::binary);
    const std::string header(80, ' ');
    f.write(header.data(), 80);
    f.write(reinterpret_cast<const char*>(&n), 4);  // little-endian, as the format is
  }
  std::filesystem::resize_file(dir / "huge.stl", 84 + 50 * std::uintmax_t{n});
  const InputError e = error_of("objects:\n  - name: huge\n    mesh: huge.stl\n");
  EXPECT_EQ(e.field(), "objects[0].mesh") << e.what();
  EXPECT_NE(std::string(e.what()).find("huge: 7000000 triangles"), std::string::npos) << e.what();
  std::filesystem::remove(dir / "huge.stl");
}

}  // namespace
}  // namespace hapto::engine
