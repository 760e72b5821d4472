// soft_contact_test.cpp: soft bodies resting on static objects (soft_contact.hpp).
//
// Setup: a block of 5 mm cells, nothing fixed, dropped 5 mm onto a static box whose top is
// z = 0 (a box primitive, or the same box as a closed triangle mesh with its BVH), stepped
// at 1 ms under gravity for 3 s.
// Expected properties (E and nu drawn from std::mt19937 seeded 15, E log-uniform in
// 5 kPa..200 kPa, nu in 0.2..0.45):
//   - no node is ever inside the box (z >= -1 nm after every step);
//   - over the last second the block rests: its bottom face's nodes on the box top (within
//     1 um), its fastest node below 0.1 mm/s, no fault;
//   - over the last second the box's total reaction on it is m g (within 1 %, the closed
//     form of a body at rest: its weight goes through the support), upwards (the sideways
//     part below 0.1 % of it);
//   - nu = 0 on the frictionless box: the column's self-weight sag, rho g H^2 / (2 E) at
//     the top (the uniaxial solution, exact for nu = 0), within 3 %;
//   - a node inside the obstacle at rest is left out of it (a body made overlapping a box
//     does not jump out of it).
#include <cmath>
#include <memory>
#include <random>

#include <gtest/gtest.h>

#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/triangle_mesh.hpp"
#include "hapto/engine/soft/soft_body.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace hapto::engine {
namespace {

constexpr double kCell = 0.005, kHeight = 0.02, kGap = 0.005, kStep = 1e-3;

// the static box under the block: top face at z = 0
PrimitiveDef table() {
  PrimitiveDef p;
  p.kind = ShapeKind::box;
  p.half_extent = Eigen::Vector3d(0.05, 0.05, 0.01);
  p.X_WS.translation() = Eigen::Vector3d(0.0, 0.0, -0.01);
  return p;
}

SoftBody dropped_block(double youngs_pa, double nu, double gap_m = kGap) {
  SoftBodyDef def;
  def.material.youngs_modulus_pa = youngs_pa;
  def.material.poisson_ratio = nu;
  def.material.rayleigh_alpha_per_s = 2.0;
  return SoftBody(make_box_tets({-0.015, -0.015, gap_m}, {0.015, 0.015, gap_m + kHeight}, kCell,
                                TetMesh::kLinear),
                  def);
}

struct Rest {
  double min_z_ever = 1.0;          // over every step [m]
  double bottom_gap_max = 0.0;      // the bottom face's nodes' largest height, last 1 s
  double fastest = 0.0;             // last 1 s [m/s]
  double reaction_error_max = 0.0;  // |F_z / (m g) - 1|, last 1 s
  double sideways_max = 0.0;        // |F_xy| / (m g), last 1 s
};

Rest drop(SoftBody& body, double seconds = 3.0) {
  Rest r;
  const double weight = body.mass_kg() * 9.81;
  const int steps = static_cast<int>(std::lround(seconds / kStep));
  for (int k = 0; k < steps; ++k) {
    body.step(kStep);
    const Eigen::VectorXd& x = body.positions();
    for (Eigen::Index i = 2; i < x.size(); i += 3) r.min_z_ever = std::min(r.min_z_ever, x[i]);
    if (k < steps - static_cast<int>(std::lround(1.0 / kStep))) continue;
    const Eigen::Vector3d f = body.contact_force_n();
    r.reaction_error_max = std::max(r.reaction_error_max, std::abs(f.z() / weight - 1.0));
    r.sideways_max = std::max(r.sideways_max, f.head<2>().norm() / weight);
    for (std::size_t n = 0; n < body.mesh().node_count(); ++n) {
      r.fastest = std::max(r.fastest, body.velocities().segment<3>(3 * long(n)).norm());
      if (body.mesh().nodes()[n].z() < kGap + 1e-9)
        r.bottom_gap_max = std::max(r.bottom_gap_max, x[3 * long(n) + 2]);
    }
  }
  return r;
}

void expect_rests(const SoftBody& body, const Rest& r, const std::string& what) {
  SCOPED_TRACE(what);
  EXPECT_EQ(body.faults(), 0u) << to_string(body.last_fault());
  EXPECT_GE(r.min_z_ever, -1e-9);
  EXPECT_LE(r.bottom_gap_max, 1e-6);
  EXPECT_LE(r.fastest, 1e-4);
  EXPECT_LE(r.reaction_error_max, 0.01);
  EXPECT_LE(r.sideways_max, 1e-3);
  EXPECT_GT(body.contact_nodes(), 0u);
}

TEST(SoftContact, ABlockDroppedOnABoxRestsOnItAndItCarriesItsWeight) {
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> log_e(std::log(5e3), std::log(2e5)), nu(0.2, 0.45);
  for (int trial = 0; trial < 3; ++trial) {
    const double e = std::exp(log_e(rng)), v = nu(rng);
    SoftBody body = dropped_block(e, v);
    body.add_obstacle(SoftObstacle::of_primitive(table()));
    const Rest r = drop(body);
    expect_rests(body, r, "E " + std::to_string(e) + " Pa, nu " + std::to_string(v));
    RecordProperty("reaction_error_" + std::to_string(trial), std::to_string(r.reaction_error_max));
  }
}

TEST(SoftContact, ABlockRestsOnAClosedMeshAsOnThePrimitive) {
  const PrimitiveDef box = table();
  auto bvh = std::make_shared<const MeshBvh>(make_box(box.half_extent));
  SoftBody body = dropped_block(2e4, 0.4);
  body.add_obstacle(SoftObstacle::of_mesh(bvh, box.X_WS, kCell));
  const Rest r = drop(body);
  expect_rests(body, r, "mesh box");
}

TEST(SoftContact, SelfWeightSagOnAFrictionlessBaseIsTheColumns) {
  const double e = 2e4, rho = 1000.0;
  SoftBody body = dropped_block(e, 0.0);
  body.add_obstacle(SoftObstacle::of_primitive(table()));
  const Rest r = drop(body);
  expect_rests(body, r, "nu 0");
  // the top face's mean height against H - rho g H^2 / (2 E)
  double top = 0.0;
  int count = 0;
  for (std::size_t n = 0; n < body.mesh().node_count(); ++n) {
    if (body.mesh().nodes()[n].z() < kGap + kHeight - 1e-9) continue;
    top += body.position(n).z();
    ++count;
  }
  const double sag = kHeight - top / count, expected = rho * 9.81 * kHeight * kHeight / (2.0 * e);
  EXPECT_NEAR(sag / expected, 1.0, 0.03) << sag << " m against " << expected << " m";
  RecordProperty("sag_over_closed_form", std::to_string(sag / expected));
}

TEST(SoftContact, ANodeInsideAtRestIsLeftOutOfThatObstacle) {
  // the block's bottom layer starts 2 mm inside the box: those nodes ignore it, the rest
  // rest on it; nothing jumps
  SoftBody body = dropped_block(2e4, 0.3, -0.002);
  body.add_obstacle(SoftObstacle::of_primitive(table()));
  body.step(kStep);
  EXPECT_EQ(body.faults(), 0u);
  EXPECT_LT(body.velocities().cwiseAbs().maxCoeff(), 0.05);
}

}  // namespace
}  // namespace hapto::engine
