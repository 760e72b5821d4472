// tet_mesh_test.cpp: bad volume meshes and bad materials are refused, naming what is wrong.
//
// Expected properties:
//   - a valid mesh is kept as given (nodes, elements, volume = the sum of its tets');
//   - an index out of range, a repeated node, a non-finite node, an unreferenced node, an
//     inverted or a zero-volume element, a folded quadratic element are each refused with
//     hapto::InputError whose field names the element or node, and whose line is the
//     element's or node's line when the source gave lines;
//   - to_quadratic() adds one node per edge, shared, and keeps the volume;
//   - a material out of range (E <= 0, nu <= -1 or >= 0.5, rho <= 0, negative damping, NaN)
//     is refused naming its field.
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/soft_material.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"
#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine {
namespace {

std::vector<Eigen::Vector3d> two_tet_nodes() {
  return {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
}
// two right-handed tets sharing the face (1, 2, 3)
std::vector<std::uint32_t> two_tets() { return {0, 1, 2, 3, 1, 4, 2, 3}; }

TetMeshSource from_file() { return {"organ.node", {7, 8}, {2, 3, 4, 5, 6}}; }

// the error a mesh gives, or "" when it is accepted
InputError refusal(std::vector<Eigen::Vector3d> nodes, std::vector<std::uint32_t> conn,
                   int per = TetMesh::kLinear, const TetMeshSource& source = from_file()) {
  try {
    TetMesh mesh(std::move(nodes), std::move(conn), per, source);
  } catch (const InputError& e) {
    return e;
  }
  ADD_FAILURE() << "the mesh was accepted";
  return InputError("", 0, 0, "", "");
}

TEST(TetMesh, KeepsAValidMeshAndItsVolume) {
  const TetMesh mesh(two_tet_nodes(), two_tets(), TetMesh::kLinear);
  ASSERT_EQ(mesh.element_count(), 2u);
  EXPECT_EQ(mesh.node_count(), 5u);
  double sum = 0.0;
  for (std::size_t e = 0; e < 2; ++e) {
    const auto el = mesh.element(e);
    const auto& x = mesh.nodes();
    sum += (x[el[1]] - x[el[0]]).cross(x[el[2]] - x[el[0]]).dot(x[el[3]] - x[el[0]]) / 6.0;
  }
  EXPECT_GT(mesh.volume(0), 0.0);
  EXPECT_DOUBLE_EQ(mesh.total_volume(), sum);
}

TEST(TetMesh, RefusesAnIndexOutOfRangeNamingTheElementAndLine) {
  auto conn = two_tets();
  conn[5] = 9;
  const InputError e = refusal(two_tet_nodes(), conn);
  EXPECT_EQ(e.file(), "organ.node");
  EXPECT_EQ(e.field(), "element 1");
  EXPECT_EQ(e.line(), 8);
  EXPECT_NE(std::string(e.what()).find("out of range"), std::string::npos) << e.what();
}

TEST(TetMesh, RefusesANodeTwiceInOneElement) {
  auto conn = two_tets();
  conn[2] = 1;
  const InputError e = refusal(two_tet_nodes(), conn);
  EXPECT_EQ(e.field(), "element 0");
  EXPECT_NE(std::string(e.what()).find("twice"), std::string::npos) << e.what();
}

TEST(TetMesh, RefusesANonFiniteNodeNamingItsLine) {
  auto nodes = two_tet_nodes();
  nodes[3].y() = std::numeric_limits<double>::quiet_NaN();
  const InputError e = refusal(nodes, two_tets());
  EXPECT_EQ(e.field(), "node 3");
  EXPECT_EQ(e.line(), 5);
  EXPECT_NE(std::string(e.what()).find("non-finite"), std::string::npos);
}

TEST(TetMesh, RefusesAnUnreferencedNode) {
  auto nodes = two_tet_nodes();
  nodes.emplace_back(5.0, 5.0, 5.0);
  TetMeshSource source = from_file();
  source.node_lines.push_back(12);
  const InputError e = refusal(nodes, two_tets(), TetMesh::kLinear, source);
  EXPECT_EQ(e.field(), "node 5");
  EXPECT_EQ(e.line(), 12);
  EXPECT_NE(std::string(e.what()).find("unreferenced"), std::string::npos);
}

TEST(TetMesh, RefusesAnInvertedElement) {
  auto conn = two_tets();
  std::swap(conn[5], conn[6]);  // element 1 left-handed
  const InputError e = refusal(two_tet_nodes(), conn);
  EXPECT_EQ(e.field(), "element 1");
  EXPECT_EQ(e.line(), 8);
  EXPECT_NE(std::string(e.what()).find("inverted"), std::string::npos) << e.what();
}

TEST(TetMesh, RefusesAZeroVolumeElement) {
  auto nodes = two_tet_nodes();
  nodes[4] = nodes[1] + 0.3 * (nodes[2] - nodes[1]) + 0.7 * (nodes[3] - nodes[1]);  // on 1-2-3
  const InputError e = refusal(nodes, two_tets());
  EXPECT_EQ(e.field(), "element 1");
  EXPECT_NE(std::string(e.what()).find("zero volume"), std::string::npos) << e.what();
}

TEST(TetMesh, WithoutASourceItSaysTetMeshAndNoLine) {
  auto conn = two_tets();
  std::swap(conn[1], conn[2]);
  const InputError e = refusal(two_tet_nodes(), conn, TetMesh::kLinear, {});
  EXPECT_EQ(e.file(), "tet mesh");
  EXPECT_EQ(e.line(), 0);
  EXPECT_EQ(e.field(), "element 0");
}

TEST(TetMesh, RefusesAWrongNodeCount) {
  const InputError e = refusal(two_tet_nodes(), two_tets(), 5);
  EXPECT_EQ(e.field(), "nodes_per_element");
  const InputError f = refusal(two_tet_nodes(), {0, 1, 2}, TetMesh::kLinear);
  EXPECT_EQ(f.field(), "elements");
}

TEST(TetMesh, QuadraticSharesItsEdgeNodesAndKeepsTheVolume) {
  const TetMesh linear = make_box_tets({0, 0, 0}, {0.02, 0.01, 0.01}, 0.005);
  const TetMesh quad = linear.to_quadratic();
  std::set<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (std::size_t e = 0; e < linear.element_count(); ++e)
    for (const auto& edge : kTet10Edges) {
      const auto el = linear.element(e);
      edges.insert(std::minmax(el[edge[0]], el[edge[1]]));
    }
  EXPECT_EQ(quad.node_count(), linear.node_count() + edges.size());
  EXPECT_NEAR(quad.total_volume(), 0.02 * 0.01 * 0.01, 1e-15);
  EXPECT_NEAR(linear.total_volume(), 0.02 * 0.01 * 0.01, 1e-15);
  // each mid-edge node at its edge's middle
  for (std::size_t e = 0; e < quad.element_count(); ++e) {
    const auto el = quad.element(e);
    for (int k = 0; k < 6; ++k)
      EXPECT_LT((quad.nodes()[el[4 + k]] -
                 0.5 * (quad.nodes()[el[kTet10Edges[k][0]]] + quad.nodes()[el[kTet10Edges[k][1]]]))
                    .norm(),
                1e-15);
  }
}

TEST(TetMesh, RefusesAFoldedQuadraticElement) {
  const TetMesh quad = TetMesh(two_tet_nodes(), two_tets(), TetMesh::kLinear).to_quadratic();
  auto nodes = quad.nodes();
  // move element 0's (0, 1) mid-edge node far across the element
  const std::uint32_t mid = quad.element(0)[4];
  nodes[mid] = Eigen::Vector3d(0.5, 2.0, 2.0);
  const InputError e = refusal(nodes, quad.connectivity(), TetMesh::kQuadratic, {});
  EXPECT_EQ(e.field(), "element 0");
  EXPECT_NE(std::string(e.what()).find("Jacobian"), std::string::npos) << e.what();
}

std::string material_error(SoftMaterialDef m) {
  try {
    check_soft_material(m, "liver");
  } catch (const InputError& e) {
    EXPECT_EQ(e.file(), "liver");
    return e.field();
  }
  return "";
}

TEST(SoftMaterial, DefaultsPassAndEachBadFieldIsNamed) {
  EXPECT_EQ(material_error({}), "");
  SoftMaterialDef m;
  m.youngs_modulus_pa = 0.0;
  EXPECT_EQ(material_error(m), "youngs_modulus_pa");
  m = {};
  m.youngs_modulus_pa = std::numeric_limits<double>::infinity();
  EXPECT_EQ(material_error(m), "youngs_modulus_pa");
  m = {};
  m.poisson_ratio = 0.5;
  EXPECT_EQ(material_error(m), "poisson_ratio");
  m.poisson_ratio = -1.0;
  EXPECT_EQ(material_error(m), "poisson_ratio");
  m.poisson_ratio = 0.499;
  EXPECT_EQ(material_error(m), "");
  m = {};
  m.density_kg_m3 = -1.0;
  EXPECT_EQ(material_error(m), "density_kg_m3");
  m = {};
  m.rayleigh_alpha_per_s = -0.1;
  EXPECT_EQ(material_error(m), "rayleigh_alpha_per_s");
  m = {};
  m.rayleigh_beta_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(material_error(m), "rayleigh_beta_s");
}

TEST(SoftMaterial, LameParametersFromEAndNu) {
  SoftMaterialDef m;
  m.youngs_modulus_pa = 1e5;
  m.poisson_ratio = 0.25;
  EXPECT_DOUBLE_EQ(m.lame_mu(), 1e5 / 2.5);
  EXPECT_DOUBLE_EQ(m.lame_lambda(), 1e5 * 0.25 / (1.25 * 0.5));
  // E = mu (3 lambda + 2 mu) / (lambda + mu)
  EXPECT_NEAR(
      m.lame_mu() * (3 * m.lame_lambda() + 2 * m.lame_mu()) / (m.lame_lambda() + m.lame_mu()), 1e5,
      1e-9);
}

}  // namespace
}  // namespace hapto::engine
