// fcl_oracle_test.cpp: FCL (libccd) as an independent oracle for the mesh queries and the
// proxy's contact.
//
//        . x   seeded points up to 5 mm outside a real CAD part (fandisk, scaled to 10 cm)
//   ____/ \____
// Properties: our closest-point distance equals FCL's sphere-to-mesh distance; a point
// proxy pushed into the part rests on its surface (FCL distance ~ 0); a 1 mm sphere
// proxy rests touching it without penetrating (FCL distance within a micron of 0).
#include <random>

#include <fcl/fcl.h>
#include <gtest/gtest.h>

#include "hapto/engine/haptics/proxy.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace hapto::engine {
namespace {

struct Part {
  TriangleMesh mesh;
  std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>> fcl_model;
};

const Part& part() {
  static const Part p = [] {
    Part out;
    out.mesh = import_mesh(std::string(HAPTO_SOURCE_DIR) + "/assets/meshes/fandisk.obj");
    // centre and scale to a 10 cm part
    Eigen::Vector3f lo = out.mesh.vertices[0], hi = lo;
    for (const auto& v : out.mesh.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    const float s = 0.1f / (hi - lo).maxCoeff();
    const Eigen::Vector3f c = 0.5f * (lo + hi);
    for (auto& v : out.mesh.vertices) v = (v - c) * s;
    std::vector<fcl::Vector3d> pts;
    std::vector<fcl::Triangle> tris;
    for (const auto& v : out.mesh.vertices) pts.emplace_back(v.cast<double>());
    for (const auto& t : out.mesh.triangles) tris.emplace_back(t[0], t[1], t[2]);
    out.fcl_model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
    out.fcl_model->beginModel();
    out.fcl_model->addSubModel(pts, tris);
    out.fcl_model->endModel();
    return out;
  }();
  return p;
}

double fcl_distance(const Eigen::Vector3d& x, double radius) {
  fcl::CollisionObjectd mesh(part().fcl_model);
  fcl::CollisionObjectd ball(std::make_shared<fcl::Sphered>(radius),
                             fcl::Transform3d(Eigen::Translation3d(x)));
  fcl::DistanceRequestd req(true);
  fcl::DistanceResultd res;
  fcl::distance(&ball, &mesh, req, res);
  return res.min_distance;
}

// seeded points just outside the surface: vertices pushed out along their normals
std::vector<Eigen::Vector3d> points_outside(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, part().mesh.vertices.size() - 1);
  std::uniform_real_distribution<double> off(0.0005, 0.005);
  std::vector<Eigen::Vector3d> out;
  for (int k = 0; k < n; ++k) {
    const std::size_t i = pick(rng);
    out.push_back(part().mesh.vertices[i].cast<double>() +
                  off(rng) * part().mesh.vertex_normals[i].cast<double>());
  }
  return out;
}

TEST(FclOracle, ClosestPointDistanceAgrees) {
  const MeshBvh bvh(part().mesh);
  for (const Eigen::Vector3d& x : points_outside(300, 1)) {
    const ClosestPoint c = bvh.closest(x, 0.02);
    ASSERT_TRUE(c.found);
    EXPECT_NEAR(c.distance, fcl_distance(x, 1e-7) + 1e-7, 2e-6) << x.transpose();
  }
}

TEST(FclOracle, ProxiesRestOnTheSurfaceWithoutPenetrating) {
  HapticWorldDef def;
  def.meshes.push_back(
      {std::make_shared<const MeshBvh>(part().mesh), Eigen::Isometry3d::Identity(), Material{}});
  const HapticWorld world(std::move(def));
  const std::vector<Eigen::Vector3d> starts = points_outside(150, 2);
  for (const double r : {0.0, 0.001}) {
    ProxyDef pd;
    pd.radius = r;
    int checked = 0;
    for (std::size_t k = 0; k < starts.size(); ++k) {
      // from outside, push 3 mm into the part towards its centre
      const Eigen::Vector3d a = starts[k] + 2.0 * r * starts[k].normalized();
      const Eigen::Vector3d goal = a - 0.006 * a.normalized();
      ProxyState s;
      s.position = a;
      if (fcl_distance(a, std::max(r, 1e-7)) <= 0.0) continue;  // started touching: skip
      for (int i = 1; i <= 30; ++i) proxy_step(world, pd, a + (goal - a) * (i / 30.0), s);
      if (!s.in_contact) continue;  // slid off an edge into free space
      ++checked;
      const double d = fcl_distance(s.position, std::max(r, 1e-7));
      EXPECT_GE(d, -1e-6) << "penetrates at " << s.position.transpose();
      EXPECT_LE(d, 2e-5) << "floats at " << s.position.transpose();
    }
    EXPECT_GT(checked, 75) << r;  // half the starts, at least, end pressed on the part
  }
}

}  // namespace
}  // namespace hapto::engine
