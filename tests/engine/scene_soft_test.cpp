// scene_soft_test.cpp: soft: in scene files (issue 15, item 4).
//
// Properties: every soft key out of bounds, of the wrong kind or beside a key it excludes is
// refused at its FILE:LINE and field; a dynamic body with soft is refused; what only the
// compile can see (a `touching` naming no static object, a step_s that is not a multiple of
// the physics step, an open surface for the lattice, a bad volume mesh file) is refused at
// the soft field. A box compiles into its grid with exactly the nodes below the plane
// fixed, the inclusion's elements (and only they) carry its material, the surface follows
// the nodes; an organ lattice fixed `touching` a table holds the nodes near the table top
// and none far above it; a VTK volume mesh compiles with the nodes in its fixed box; a
// body nothing holds, or one that physics.enabled: false would never step, warns. An organ
// held by nothing above a static tray gets the tray (and only the static objects) as an
// obstacle, no warning, and in the SoftWorld falls onto it and rests there: no node inside,
// the tray's reaction its weight within 1 %.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/runtime/soft_world.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "hapto/engine/scene/soft_object_def.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {
namespace {

// a scene with one soft box; `soft` is the soft map's body (indented 6), `extra` more objects
std::string scene(const std::string& soft, const std::string& object_extra = "",
                  const std::string& extra = "") {
  return "objects:\n"
         "  - name: block\n"
         "    primitive: box\n"
         "    half_extent_m: [0.02, 0.02, 0.01]\n"
         "    pose: { position_m: [0, 0, 0.01] }\n" +
         object_extra + "    soft:\n" + soft + extra;
}

// the message of the InputError that parsing (and compiling) the text throws, or ""
std::string refusal(const std::string& text, bool compile = false) {
  try {
    SceneDef d = parse_scene_text(text, "soft.yaml");
    if (compile) compile_scene(d);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// the line of `needle` in text, 1-based
int line_of(const std::string& text, const std::string& needle) {
  const std::size_t at = text.find(needle);
  EXPECT_NE(at, std::string::npos) << needle;
  return 1 + static_cast<int>(std::count(text.begin(), text.begin() + long(at), '\n'));
}

// the text is refused at the line holding `needle`, naming `field`
void expect_refused(const std::string& text, const std::string& needle, const std::string& field,
                    bool compile = false) {
  const std::string what = refusal(text, compile);
  ASSERT_FALSE(what.empty()) << text;
  EXPECT_NE(what.find("soft.yaml:" + std::to_string(line_of(text, needle)) + ":"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find(field), std::string::npos) << what;
}

const std::string kOk = "      youngs_modulus_pa: 20000\n      resolution_m: 0.01\n";

TEST(SceneSoft, EveryKeyOutOfBoundsIsRefusedAtItsLine) {
  ASSERT_EQ(refusal(scene(kOk)), "");
  const std::string res = "      resolution_m: 0.01\n";
  const std::string e = "      youngs_modulus_pa: 20000\n";
  struct Case {
    std::string soft, needle, field;
  };
  const std::vector<Case> cases = {
      {"      youngs_modulus_pa: 0\n" + res, "youngs_modulus_pa: 0", "soft.youngs_modulus_pa"},
      {"      youngs_modulus_pa: nan\n" + res, "youngs_modulus_pa: nan", "soft.youngs_modulus_pa"},
      {e + "      poisson_ratio: 0.5\n" + res, "poisson_ratio", "soft.poisson_ratio"},
      {e + "      density_kg_m3: 0\n" + res, "density_kg_m3", "soft.density_kg_m3"},
      {e + "      damping: -1\n" + res, "damping", "soft.damping"},
      {e + "      damping: 0.2\n      rayleigh_beta_s: 0.01\n" + res, "damping", "soft.damping"},
      {e + "      rayleigh_beta_s: 20\n" + res, "rayleigh_beta_s", "soft.rayleigh_beta_s"},
      {e + "      rayleigh_alpha_per_s: -1\n" + res, "rayleigh_alpha_per_s",
       "soft.rayleigh_alpha_per_s"},
      {e + "      resolution_m: 0\n", "resolution_m", "soft.resolution_m"},
      {e + res + "      volume_mesh: a.vtk\n", "youngs_modulus_pa", "soft"},
      {e, "youngs_modulus_pa", "soft"},
      {e + res + "      element: tet5\n", "element", "soft.element"},
      {e + res + "      step_s: 0\n", "step_s", "soft.step_s"},
      {e + res + "      fixed: { below_z_m: 0 }\n", "fixed", "soft.fixed"},
      {e + res + "      fixed:\n        - { below_z_m: 0, touching: table }\n", "below_z_m",
       "soft.fixed[0]"},
      {e + res + "      fixed:\n        - below_z_m: 1000\n", "below_z_m",
       "soft.fixed[0].below_z_m"},
      {e + res + "      fixed:\n        - box: { min_m: [0, 0, 0], max_m: [1, 1, 0] }\n", "- box",
       "soft.fixed[0].box.max_m"},
      {e + res + "      inclusions:\n        - { shape: cube, centre_m: [0, 0, 0] }\n", "cube",
       "soft.inclusions[0].shape"},
      {e + res +
           "      inclusions:\n        - { centre_m: [0, 0, 0], half_extent_m: [1, 1, 1], "
           "youngs_modulus_pa: 1e5 }\n",
       "half_extent_m: [1, 1, 1]", "soft.inclusions[0].half_extent_m"},
      {e + res + "      inclusions:\n        - { centre_m: [0, 0, 0], radius_m: 0.01 }\n",
       "radius_m", "soft.inclusions[0]"},
      {e + res +
           "      inclusions:\n        - { centre_m: [0, 0, 0], radius_m: 0.01, "
           "youngs_modulus_pa: 1e5, poisson_ratio: 0.6 }\n",
       "poisson_ratio: 0.6", "soft.inclusions[0].poisson_ratio"},
      {e + res + "      youngs_modulus: 3\n", "youngs_modulus:", "soft.youngs_modulus"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.soft);
    expect_refused(scene(c.soft), c.needle, "objects[0]." + c.field);
  }
}

TEST(SceneSoft, ASoftObjectCannotBeADynamicBodyOrAPlane) {
  const std::string body = "    body: { dynamic: true, mass_kg: 0.1 }\n";
  // a map's errors are at its first key
  expect_refused(scene(kOk, body), "youngs_modulus_pa", "objects[0].soft");
  EXPECT_NE(refusal(scene(kOk, body)).find("dynamic body"), std::string::npos);
  const std::string plane = "objects:\n  - name: floor\n    primitive: plane\n    soft:\n" + kOk;
  expect_refused(plane, "youngs_modulus_pa", "objects[0].soft");
}

TEST(SceneSoft, WhatOnlyTheCompileSeesIsRefusedAtTheField) {
  const std::string table =
      "  - name: table\n    primitive: box\n    half_extent_m: [0.1, 0.1, 0.01]\n"
      "    pose: { position_m: [0, 0, -0.01] }\n";
  expect_refused(scene(kOk + "      fixed:\n        - touching: tabel\n", "", table), "tabel",
                 "soft.fixed[0].touching", true);
  EXPECT_NE(refusal(scene(kOk + "      fixed:\n        - touching: tabel\n", "", table), true)
                .find("no object is named 'tabel'"),
            std::string::npos);
  expect_refused(scene(kOk + "      fixed:\n        - touching: block\n"), "touching",
                 "soft.fixed[0].touching", true);
  expect_refused(scene(kOk + "      step_s: 0.0015\n"), "step_s", "soft.step_s", true);
  // a missing volume mesh, at the field
  expect_refused(scene("      youngs_modulus_pa: 20000\n      volume_mesh: none.vtk\n"), "none.vtk",
                 "soft.volume_mesh", true);
}

std::filesystem::path temp_dir() {
  const auto d =
      std::filesystem::temp_directory_path() / ("hapto_scene_soft_" + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d;
}

void write(const std::filesystem::path& p, const std::string& text) { std::ofstream(p) << text; }

// a legacy VTK unstructured grid of the mesh's tets
std::string vtk_of(const TetMesh& m, bool invert_first = false) {
  std::string s = "# vtk DataFile Version 3.0\nhapto\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  s += "POINTS " + std::to_string(m.node_count()) + " double\n";
  for (const Eigen::Vector3d& p : m.nodes()) {
    s += std::to_string(p.x()) + " " + std::to_string(p.y()) + " " + std::to_string(p.z()) + "\n";
  }
  s += "CELLS " + std::to_string(m.element_count()) + " " + std::to_string(5 * m.element_count()) +
       "\n";
  for (std::size_t e = 0; e < m.element_count(); ++e) {
    const auto el = m.element(e);
    const bool flip = invert_first && e == 0;
    s += "4 " + std::to_string(el[0]) + " " + std::to_string(flip ? el[2] : el[1]) + " " +
         std::to_string(flip ? el[1] : el[2]) + " " + std::to_string(el[3]) + "\n";
  }
  s += "CELL_TYPES " + std::to_string(m.element_count()) + "\n";
  for (std::size_t e = 0; e < m.element_count(); ++e) s += "10\n";
  return s;
}

TEST(SceneSoft, AnOpenSurfaceOrABadVolumeMeshIsRefusedAtTheField) {
  const auto dir = temp_dir();
  // an open surface: one square (two triangles)
  write(dir / "sheet.obj", "v 0 0 0\nv 0.02 0 0\nv 0.02 0.02 0\nv 0 0.02 0\nf 1 2 3\nf 1 3 4\n");
  const std::string open = "objects:\n  - name: sheet\n    mesh: sheet.obj\n    soft:\n" + kOk;
  try {
    compile_scene(parse_scene_text(open, (dir / "open.yaml").string()));
    ADD_FAILURE() << "an open surface compiled";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("open.yaml:" + std::to_string(line_of(open, "resolution_m")) + ":"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("objects[0].soft.resolution_m"), std::string::npos) << what;
    EXPECT_NE(what.find("closed surface"), std::string::npos) << what;
  }
  // an inverted element in a VTK file: the scene's field, and the file's own line
  const TetMesh box =
      make_box_tets(Eigen::Vector3d(-0.01, -0.01, 0), Eigen::Vector3d(0.01, 0.01, 0.01), 0.01);
  write(dir / "bad.vtk", vtk_of(box, true));
  const std::string bad = scene("      youngs_modulus_pa: 20000\n      volume_mesh: bad.vtk\n");
  try {
    compile_scene(parse_scene_text(bad, (dir / "bad.yaml").string()));
    ADD_FAILURE() << "an inverted element compiled";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:" + std::to_string(line_of(bad, "bad.vtk")) + ":"),
              std::string::npos)
        << what;
    EXPECT_NE(what.find("soft.volume_mesh"), std::string::npos) << what;
    EXPECT_NE(what.find("bad.vtk:"), std::string::npos) << what;  // the file's line too
    EXPECT_NE(what.find("element 0"), std::string::npos) << what;
  }
  std::filesystem::remove_all(dir);
}

TEST(SceneSoft, ABoxCompilesWithItsBaseFixedAndItsInclusion) {
  // 40 x 40 x 20 mm at 5 mm: 9 x 9 x 5 nodes; the base (z = 0) fixed; a stiff sphere inside
  const std::string text = scene(
      "      youngs_modulus_pa: 20000\n      poisson_ratio: 0.4\n      resolution_m: 0.005\n"
      "      damping: 0.2\n"
      "      fixed:\n        - below_z_m: 0.0001\n"
      "      inclusions:\n        - { centre_m: [0.005, 0, 0.01], radius_m: 0.006, "
      "youngs_modulus_pa: 200000, poisson_ratio: 0.3 }\n");
  const SceneModel m = compile_scene(parse_scene_text(text, "soft.yaml"));
  ASSERT_EQ(m.soft.size(), 1u);
  const SoftObjectModel& s = *m.soft[0];
  EXPECT_EQ(s.scene_object, 0);
  EXPECT_EQ(s.mesh.node_count(), 9u * 9u * 5u);
  EXPECT_EQ(s.mesh.element_count(), 8u * 8u * 4u * 6u);
  EXPECT_NEAR(s.mesh.total_volume(), 0.04 * 0.04 * 0.02, 1e-12);
  // exactly the base's nodes, all of them
  EXPECT_EQ(s.fixed_nodes.size(), 81u);
  for (std::size_t n = 0; n < s.mesh.node_count(); ++n) {
    const bool base = s.mesh.nodes()[n].z() < 1e-9;
    EXPECT_EQ(std::binary_search(s.fixed_nodes.begin(), s.fixed_nodes.end(), n), base) << n;
  }
  // damping 0.2 at 10 Hz: beta = 2 zeta / w
  EXPECT_NEAR(s.body.material.rayleigh_beta_s, 2 * 0.2 / (2 * M_PI * 10.0), 1e-12);
  // the inclusion: elements whose centroid is inside have its material, the others not
  ASSERT_EQ(s.body.element_materials.size(), s.mesh.element_count());
  std::size_t inside = 0;
  for (std::size_t e = 0; e < s.mesh.element_count(); ++e) {
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int k = 0; k < 4; ++k) c += 0.25 * s.mesh.nodes()[s.mesh.element(e)[k]];
    const bool in = (c - Eigen::Vector3d(0.005, 0, 0.01)).norm() <= 0.006;
    inside += in ? 1 : 0;
    EXPECT_DOUBLE_EQ(s.body.element_materials[e].youngs_modulus_pa, in ? 2e5 : 2e4) << e;
    EXPECT_DOUBLE_EQ(s.body.element_materials[e].poisson_ratio, in ? 0.3 : 0.4) << e;
  }
  EXPECT_GT(inside, 0u);
  EXPECT_EQ(s.inclusion_elements, inside);
  // the surface is the box's boundary: every vertex on a face of the box, and it follows the
  // nodes (a displaced node moves its vertex)
  ASSERT_FALSE(s.surface.vertices.empty());
  for (const Eigen::Vector3f& v : s.surface.vertices) {
    const Eigen::Vector3d d = v.cast<double>().cwiseAbs() - Eigen::Vector3d(0.02, 0.02, 0.01);
    EXPECT_NEAR(d.maxCoeff(), 0.0, 1e-6);
  }
  std::vector<Eigen::Vector3d> x = s.mesh.nodes();
  for (Eigen::Vector3d& p : x) p.z() *= 0.5;
  const auto moved = embedded_positions(s.mesh, s.embedding, x);
  for (std::size_t v = 0; v < moved.size(); ++v) {
    const Eigen::Vector3d rest = s.X_WO * s.surface.vertices[v].cast<double>();
    EXPECT_NEAR(moved[v].z(), 0.5 * rest.z(), 1e-6);
  }
  // the body is made and holds its base
  EXPECT_EQ(make_soft_body(s)->fixed_count(), 81u);
  EXPECT_TRUE(m.warnings.empty());
}

TEST(SceneSoft, AnOrganLatticeFixedTouchingATable) {
  const std::string text =
      "objects:\n"
      "  - name: organ\n"
      "    generated: { shape: organ, radius_m: 0.03, subdivisions: 3 }\n"
      "    pose: { position_m: [0, 0, 0.018] }\n"
      "    soft:\n"
      "      youngs_modulus_pa: 5000\n"
      "      resolution_m: 0.006\n"
      "      element: tet10\n"
      "      fixed:\n        - touching: tray\n"
      "  - name: tray\n"
      "    primitive: box\n"
      "    half_extent_m: [0.1, 0.1, 0.005]\n"
      "    pose: { position_m: [0, 0, -0.005] }\n";
  const SceneModel m = compile_scene(parse_scene_text(text, "organ.yaml"));
  ASSERT_EQ(m.soft.size(), 1u);
  const SoftObjectModel& s = *m.soft[0];
  EXPECT_EQ(s.mesh.nodes_per_element(), 10);
  ASSERT_FALSE(s.fixed_nodes.empty());
  // the fixed nodes are within a cell of the tray's top (z = 0), and every node that close is
  for (std::size_t n = 0; n < s.mesh.node_count(); ++n) {
    const bool near = s.mesh.nodes()[n].z() < 0.006;
    EXPECT_EQ(std::binary_search(s.fixed_nodes.begin(), s.fixed_nodes.end(), n), near) << n;
  }
  EXPECT_LT(s.fixed_nodes.size(), s.mesh.node_count() / 2);
  // the organ's own surface is embedded: its vertices come back on the rest nodes
  const auto back = embedded_positions(s.mesh, s.embedding, s.mesh.nodes());
  ASSERT_EQ(back.size(), s.surface.vertices.size());
  for (std::size_t v = 0; v < back.size(); ++v) {
    EXPECT_LT((back[v] - s.X_WO * s.surface.vertices[v].cast<double>()).norm(), 1e-6);
  }
}

TEST(SceneSoft, AVolumeMeshCompilesWithItsFixedBoxAndAnUnheldOrUnsteppedBodyWarns) {
  const auto dir = temp_dir();
  const TetMesh box =
      make_box_tets(Eigen::Vector3d(-0.02, -0.02, -0.01), Eigen::Vector3d(0.02, 0.02, 0.01), 0.01);
  write(dir / "block.vtk", vtk_of(box));
  const std::string text = scene(
      "      youngs_modulus_pa: 20000\n      volume_mesh: block.vtk\n      step_s: 0.002\n"
      "      fixed:\n        - box: { min_m: [-1, -1, -1], max_m: [0, 1, 0.0001] }\n");
  const SceneModel m = compile_scene(parse_scene_text(text, (dir / "v.yaml").string()));
  ASSERT_EQ(m.soft.size(), 1u);
  const SoftObjectModel& s = *m.soft[0];
  EXPECT_EQ(s.mesh.node_count(), box.node_count());
  EXPECT_EQ(s.physics_steps_per_step, 2);
  // the file's nodes are in the object's frame: the pose lifts them by 1 cm, so the box
  // (z <= 0.1 mm, x <= 0) holds the base's half: 3 x 5 nodes
  EXPECT_EQ(s.fixed_nodes.size(), 15u);
  for (std::uint32_t n : s.fixed_nodes) {
    EXPECT_LT(s.mesh.nodes()[n].z(), 1e-9);
    EXPECT_LE(s.mesh.nodes()[n].x(), 1e-9);
  }
  // the same without fixed: compiles, with a warning at soft
  const std::string loose = scene("      youngs_modulus_pa: 20000\n      volume_mesh: block.vtk\n");
  const SceneModel l = compile_scene(parse_scene_text(loose, (dir / "v.yaml").string()));
  ASSERT_EQ(l.warnings.size(), 1u);
  EXPECT_NE(
      l.warnings[0].find("v.yaml:" + std::to_string(line_of(loose, "youngs_modulus_pa")) + ":"),
      std::string::npos)
      << l.warnings[0];
  EXPECT_NE(l.warnings[0].find("falls under gravity"), std::string::npos);
  // with the physics thread off it would never step: a warning too
  const SceneModel off = compile_scene(
      parse_scene_text(loose + "physics: { enabled: false }\n", (dir / "v.yaml").string()));
  ASSERT_EQ(off.warnings.size(), 2u);
  EXPECT_NE(off.warnings[0].find("never stepped"), std::string::npos) << off.warnings[0];
  std::filesystem::remove_all(dir);
}

TEST(SceneSoft, AnOrganHeldByNothingRestsOnTheStaticTray) {
  const std::string text =
      "objects:\n"
      "  - name: organ\n"
      "    generated: { shape: organ, radius_m: 0.03, subdivisions: 3 }\n"
      "    pose: { position_m: [0, 0, 0.045] }\n"
      "    soft:\n"
      "      youngs_modulus_pa: 20000\n"
      "      resolution_m: 0.008\n"
      "  - name: tray\n"
      "    primitive: box\n"
      "    half_extent_m: [0.1, 0.1, 0.005]\n"
      "    pose: { position_m: [0, 0, -0.005] }\n"
      "  - name: ball\n"
      "    primitive: sphere\n"
      "    radius_m: 0.01\n"
      "    pose: { position_m: [0.2, 0, 0.2] }\n"
      "    body: { mass_kg: 0.1 }\n";
  const SceneModel m = compile_scene(parse_scene_text(text, "organ.yaml"));
  ASSERT_EQ(m.soft.size(), 1u);
  EXPECT_TRUE(m.warnings.empty()) << m.warnings[0];
  const SoftObjectModel& s = *m.soft[0];
  ASSERT_EQ(s.obstacles.size(), 1u);  // the tray; not the dynamic ball, not itself
  EXPECT_EQ(s.obstacles[0].primitive.kind, ShapeKind::box);
  double lowest = 1.0;
  for (const Eigen::Vector3d& p : s.mesh.nodes()) lowest = std::min(lowest, p.z());
  ASSERT_GT(lowest, 0.0);  // it starts above the tray and falls onto it
  SoftWorld world(m);
  const double weight = world.body(0).mass_kg() * 9.81;
  const HapticState hand;  // not touching
  double min_z = 1.0, worst = 0.0;
  const int steps = static_cast<int>(std::lround(2.5 / m.def.physics.step_s));
  for (int k = 0; k < steps; ++k) {
    world.step(hand);
    const Eigen::VectorXd& x = world.body(0).positions();
    for (Eigen::Index i = 2; i < x.size(); i += 3) min_z = std::min(min_z, x[i]);
    if (k >= steps - static_cast<int>(std::lround(0.5 / m.def.physics.step_s)))
      worst = std::max(worst, std::abs(world.body(0).contact_force_n().z() / weight - 1.0));
  }
  EXPECT_EQ(world.faults(), 0u);
  EXPECT_GE(min_z, -1e-9);
  EXPECT_LE(min_z, 1e-6);  // on the tray
  EXPECT_LE(worst, 0.01);
  RecordProperty("reaction_over_weight_worst_error", std::to_string(worst));
}

}  // namespace
}  // namespace hapto::engine
