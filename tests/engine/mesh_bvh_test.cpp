// mesh_bvh_test.cpp: Embree-backed segment casts and closest points, and the generated
// meshes.
//
//        a (above)
//        |
//   =====x===== plate / sphere surface
//        |
//        b (below)
//
// Properties: a segment through a surface reports the crossing at the right t with the
// face normal; a segment that stops short reports nothing; closest points agree with
// the analytic distance; icospheres are closed with outward normals and their vertices on
// the sphere.
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "hapto/engine/geometry/mesh_bvh.hpp"

namespace hapto::engine {
namespace {

TEST(Icosphere, IsClosedWithOutwardNormalsAndVerticesOnTheSphere) {
  const TriangleMesh m = make_icosphere(0.05, 3);
  EXPECT_EQ(m.triangles.size(), 20u * 64u);
  for (const Eigen::Vector3f& v : m.vertices) EXPECT_NEAR(v.norm(), 0.05, 1e-7);
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const Eigen::Vector3d c = (m.vertices[m.triangles[t][0]] + m.vertices[m.triangles[t][1]] +
                               m.vertices[m.triangles[t][2]])
                                  .cast<double>() /
                              3.0;
    EXPECT_GT(m.face_normal(t).dot(c), 0.0);
  }
  // Euler: V - E + F = 2 for a closed sphere, E = 3F/2
  EXPECT_EQ(static_cast<long>(m.vertices.size()) - 3 * static_cast<long>(m.triangles.size()) / 2 +
                static_cast<long>(m.triangles.size()),
            2);
}

TEST(Box, NormalsPointOutwards) {
  const TriangleMesh m = make_box({0.01, 0.02, 0.03});
  for (std::uint32_t t = 0; t < m.triangles.size(); ++t) {
    const Eigen::Vector3d c = (m.vertices[m.triangles[t][0]] + m.vertices[m.triangles[t][1]] +
                               m.vertices[m.triangles[t][2]])
                                  .cast<double>() /
                              3.0;
    EXPECT_GT(m.face_normal(t).dot(c), 0.0) << t;
  }
}

TEST(MeshBvh, SegmentCastFindsTheCrossing) {
  const MeshBvh bvh(make_plate(0.1, 0.0, 4));
  const RayHit h = bvh.cast({0.01, 0.02, 0.03}, {0.01, 0.02, -0.01});
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t, 0.75, 1e-6);
  EXPECT_NEAR(std::abs(h.normal.z()), 1.0, 1e-12);
  EXPECT_FALSE(bvh.cast({0.01, 0.02, 0.03}, {0.01, 0.02, 0.001}).hit);  // stops short
  EXPECT_FALSE(bvh.cast({0.3, 0.0, 0.03}, {0.3, 0.0, -0.03}).hit);      // beside the plate
  EXPECT_GT(bvh.build_ms(), 0.0);
}

TEST(MeshBvh, ClosestPointMatchesTheSphere) {
  const MeshBvh bvh(make_icosphere(0.05, 5));
  std::mt19937 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Eigen::Vector3d dir = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
    const Eigen::Vector3d p = 0.051 * dir;  // 1 mm outside
    const ClosestPoint c = bvh.closest(p, 0.01);
    ASSERT_TRUE(c.found);
    // the facets sag below the sphere by at most r (1 - cos(edge/2r)) ~ 10 um here
    EXPECT_NEAR(c.distance, 0.001, 2e-5);
  }
  EXPECT_FALSE(bvh.closest(Eigen::Vector3d(0.2, 0, 0), 0.01).found);
}

TEST(MeshBvh, EmptyMeshIsRefused) { EXPECT_THROW(MeshBvh(TriangleMesh{}), std::runtime_error); }

// every BVH alive shares one Embree device; each build's memory is its own (two BVHs of the
// same mesh report the same bytes, a larger mesh more), and a BVH works on after the one
// that created the device is gone
TEST(MeshBvh, EveryBvhSharesOneEmbreeDeviceAndCountsItsOwnMemory) {
  const TriangleMesh small = make_icosphere(0.05, 2), large = make_icosphere(0.05, 5);
  auto first = std::make_unique<MeshBvh>(small);
  const MeshBvh same(small), bigger(large);
  EXPECT_EQ(first->device(), same.device());
  EXPECT_EQ(first->device(), bigger.device());
  EXPECT_GT(first->memory_bytes(), 0u);
  EXPECT_EQ(first->memory_bytes(), same.memory_bytes());
  EXPECT_GT(bigger.memory_bytes(), 10 * same.memory_bytes());
  first.reset();
  const RayHit h = same.cast({0.0, 0.0, 0.1}, {0.0, 0.0, 0.0});
  ASSERT_TRUE(h.hit);
  EXPECT_NEAR(h.t * 0.1, 0.1 - 0.05, 2e-3);  // the icosphere's facets lie within 2 mm
}

}  // namespace
}  // namespace hapto::engine
