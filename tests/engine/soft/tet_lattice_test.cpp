// tet_lattice_test.cpp: the box generator, the lattice clipped to a closed surface, and the
// surface embedded in it.
//
// Expected properties:
//   - a box of nx ny nz cells has 6 nx ny nz tets, (nx+1)(ny+1)(nz+1) nodes, its exact
//     volume, and every tet right-handed (the mesh's own checks pass);
//   - the lattice of a sphere holds a volume between the sphere's and that of the sphere
//     grown by one cell diagonal, and shrinks toward the sphere's as the cell shrinks;
//   - every surface vertex is embedded inside its element (barycentric weights >= 0) and
//     the embedding gives the vertex back on the rest nodes; moved rigidly, the nodes carry
//     the surface rigidly (quadratic elements as well);
//   - an open surface, or one wound inconsistently, is refused naming the surface;
//     a bad resolution is refused naming resolution_m.
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {
namespace {

TEST(TetLattice, BoxHasSixTetsPerCellAndItsExactVolume) {
  const TetMesh mesh = make_box_tets({-0.01, 0, 0}, {0.03, 0.01, 0.02}, 0.005);
  EXPECT_EQ(mesh.element_count(), 6u * 8 * 2 * 4);
  EXPECT_EQ(mesh.node_count(), 9u * 3 * 5);
  EXPECT_NEAR(mesh.total_volume(), 0.04 * 0.01 * 0.02, 1e-15);
  for (std::size_t e = 0; e < mesh.element_count(); ++e) EXPECT_GT(mesh.volume(e), 0.0);
}

TEST(TetLattice, GradedLinesGrowByTheRatio) {
  const auto v = graded_lines(0.0, 1.0, 4, 2.0);
  ASSERT_EQ(v.size(), 5u);
  EXPECT_DOUBLE_EQ(v.front(), 0.0);
  EXPECT_DOUBLE_EQ(v.back(), 1.0);
  for (int i = 1; i < 3; ++i) EXPECT_NEAR((v[i + 1] - v[i]) / (v[i] - v[i - 1]), 2.0, 1e-12);
  EXPECT_THROW(make_grid_tets({0.0, 1.0}, {0.0, 0.0}, {0.0, 1.0}), InputError);
}

TEST(TetLattice, SphereVolumeIsBracketedAndConverges) {
  const double radius = 0.05;
  const TriangleMesh sphere = make_icosphere(radius, 4);
  const double exact = 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  double last_error = 1e9;
  for (double h : {0.02, 0.01, 0.005}) {
    TetLatticeDef def;
    def.resolution_m = h;
    const TetLattice lattice = make_tet_lattice(sphere, def);
    const double v = lattice.mesh.total_volume();
    const double grown = radius + std::sqrt(3.0) * h;
    EXPECT_GT(v, 0.9 * exact) << h;  // the icosphere is a little inside the sphere
    EXPECT_LT(v, 4.0 / 3.0 * std::numbers::pi * grown * grown * grown) << h;
    const double error = std::abs(v - exact);
    EXPECT_LT(error, last_error) << h;
    last_error = error;
  }
}

TEST(TetLattice, SurfaceIsEmbeddedAndFollowsARigidMotion) {
  const TriangleMesh sphere = make_icosphere(0.04, 3, {0.01, -0.02, 0.03});
  for (int per : {TetMesh::kLinear, TetMesh::kQuadratic}) {
    TetLatticeDef def;
    def.resolution_m = 0.012;
    def.nodes_per_element = per;
    const TetLattice lattice = make_tet_lattice(sphere, def);
    ASSERT_EQ(lattice.surface.element.size(), sphere.vertices.size());
    for (const auto& l : lattice.surface.barycentric) {
      EXPECT_GE(l.minCoeff(), -1e-9);
      EXPECT_NEAR(l.sum(), 1.0, 1e-12);
    }
    const auto& rest = lattice.mesh.nodes();
    const auto back = embedded_positions(lattice.mesh, lattice.surface, rest);
    for (std::size_t v = 0; v < back.size(); ++v)
      EXPECT_LT((back[v] - sphere.vertices[v].cast<double>()).norm(), 1e-7);
    std::mt19937 rng(15);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    const Eigen::Matrix3d q =
        Eigen::AngleAxisd(2.0, Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized())
            .toRotationMatrix();
    const Eigen::Vector3d t(0.1, 0.2, -0.3);
    std::vector<Eigen::Vector3d> moved;
    for (const auto& p : rest) moved.push_back(q * p + t);
    const auto carried = embedded_positions(lattice.mesh, lattice.surface, moved);
    for (std::size_t v = 0; v < carried.size(); ++v)
      EXPECT_LT((carried[v] - (q * sphere.vertices[v].cast<double>() + t)).norm(), 1e-7);
  }
}

TEST(TetLattice, OpenOrMiswoundSurfaceIsRefused) {
  TriangleMesh open = make_icosphere(0.05, 2);
  open.triangles.pop_back();
  TetLatticeDef def;
  def.source = "liver.obj";
  try {
    make_tet_lattice(open, def);
    FAIL() << "an open surface was accepted";
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "liver.obj");
    EXPECT_EQ(e.field(), "surface");
    EXPECT_NE(std::string(e.what()).find("not a closed surface"), std::string::npos) << e.what();
  }
  TriangleMesh flipped = make_icosphere(0.05, 2);
  std::swap(flipped.triangles[3][1], flipped.triangles[3][2]);
  EXPECT_THROW(make_tet_lattice(flipped, def), InputError);
  EXPECT_THROW(make_tet_lattice(make_plate(0.1, 0.0, 2), def), InputError);
  EXPECT_NO_THROW(check_closed_surface(make_box({0.1, 0.1, 0.1}), "box"));
}

TEST(TetLattice, BadResolutionIsRefused) {
  TetLatticeDef def;
  def.resolution_m = 0.0;
  try {
    make_tet_lattice(make_icosphere(0.05, 2), def);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.field(), "resolution_m");
  }
  def.resolution_m = 1e-6;  // far too many cells
  EXPECT_THROW(make_tet_lattice(make_icosphere(0.05, 2), def), InputError);
  EXPECT_THROW(make_box_tets({0, 0, 0}, {1, 1, 1}, -1.0), InputError);
}

}  // namespace
}  // namespace hapto::engine
