// touch_test.cpp: the touch probe and mesh import.
//
// Properties: pressing 2 mm into a geodesic sphere and sliding keeps contact with the
// force within 1 % of K times the distance to the facets; a real CAD mesh imports with
// its triangles intact, welded (no open edges on a closed part); bad files are refused
// with the path in the message.
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/mesh_import.hpp"
#include "hapto/lab/touch_probe.hpp"

namespace hapto::lab {
namespace {

using namespace hapto::engine;

TEST(TouchProbe, GeodesicSphereFeelsLikeASphere) {
  TouchDef def;
  def.ticks = 3000;
  const TouchResult r = run_touch_probe(make_icosphere(0.05, 6), def);
  EXPECT_EQ(r.contact_lost_ticks, 0);
  EXPECT_LE(r.force_rel_error_max, 0.01);
  EXPECT_NEAR(r.force_mean_n, 2.0, 0.05);
  EXPECT_GT(r.tick_us_p50, 0.0);
}

TEST(MeshImport, RealCadMeshLoadsWelded) {
  MeshCleanReport rep;
  const TriangleMesh m =
      import_mesh(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/fandisk.obj", {}, &rep);
  EXPECT_EQ(m.triangles.size(), 12946u);
  EXPECT_EQ(rep.degenerate_dropped + rep.duplicate_dropped, 0u);
  EXPECT_EQ(rep.open_edges, 0u);  // a closed part
  EXPECT_EQ(rep.non_manifold_edges, 0u);
  EXPECT_EQ(m.vertex_normals.size(), m.vertices.size());
}

TEST(MeshImport, WeldsAndDropsDegenerateAndDuplicateTriangles) {
  // two triangles sharing an edge with separate vertices, a repeat, and a sliver of zero area
  TriangleMesh m;
  m.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}};
  m.triangles = {{0, 1, 2}, {3, 5, 4}, {0, 1, 2}, {0, 1, 6}};
  const MeshCleanReport rep = clean_mesh(m);
  EXPECT_EQ(rep.vertices_welded, 2u);
  EXPECT_EQ(rep.duplicate_dropped, 1u);
  EXPECT_EQ(rep.degenerate_dropped, 1u);
  EXPECT_EQ(m.triangles.size(), 2u);
  EXPECT_EQ(rep.open_edges, 4u);  // the square's outline
}

TEST(MeshImport, BadFilesNameThePath) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "hapto_import_test";
  std::filesystem::create_directories(dir);
  const std::string garbage = (dir / "garbage.stl").string();
  std::ofstream(garbage) << "this is not a mesh\x01\x02\x03";
  for (const std::string& p : {std::string("/nonexistent/mesh.obj"), garbage}) {
    try {
      import_mesh(p);
      ADD_FAILURE() << p << " loaded";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace hapto::lab
