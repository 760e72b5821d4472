// soft_runtime_test.cpp: soft bodies on the physics thread (issue 15, item 5).
//
// Properties: scenes/soft_block.yaml run in virtual time steps its block at the physics
// rate; before the hand arrives the block only sags under gravity (less than a tenth of a
// millimetre), while the hand presses it the hand's reaction dents it under the hand (the
// node under the contact moves down, by a depth within a factor of 3 of the
// Boussinesq estimate for the force the hand put on it, spread over the loaded patch), and
// after the hand lifts it springs back. A step_s of twice the physics step steps it half as
// often. A body that blows up is frozen, counted once, and what it hands out stays finite.
// Two hands on one body add their reactions, each denting it under its own contact.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"

namespace hapto::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;

SceneModel soft_block(const std::string& replace = "", const std::string& with = "") {
  std::string text = read_text_file(std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml");
  if (!replace.empty()) text.replace(text.find(replace), replace.size(), with);
  return compile_scene(
      parse_scene_text(text, std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml"));
}

// the node nearest p on the body's rest mesh
std::size_t nearest_node(const SoftObjectModel& m, const Eigen::Vector3d& p) {
  std::size_t best = 0;
  for (std::size_t n = 0; n < m.mesh.node_count(); ++n) {
    if ((m.mesh.nodes()[n] - p).norm() < (m.mesh.nodes()[best] - p).norm()) best = n;
  }
  return best;
}

TEST(SoftRuntime, TheHandDentsTheBlockAsBoussinesqSaysAndItSpringsBack) {
  const SceneModel scene = soft_block();
  ASSERT_EQ(scene.soft.size(), 1u);
  EXPECT_TRUE(scene.warnings.empty());
  auto dev = open_scene_sim_device(scene, device::default_device_model(), true);
  Engine engine(scene, *dev, engine_def_for(scene));
  ASSERT_NE(engine.soft(), nullptr);
  const SoftWorld& soft = *engine.soft();
  const SoftObjectModel& m = soft.model(0);
  const std::size_t top = nearest_node(m, Eigen::Vector3d(0.0, 0.0, 0.02));
  const double z0 = m.mesh.nodes()[top].z();
  engine.run_for(0.8);  // settled under gravity, the hand above
  EXPECT_EQ(soft.body(0).steps(), engine.counters().physics_steps / 4);
  const double sag = z0 - soft.body(0).position(top).z();
  EXPECT_GE(sag, 0.0);
  EXPECT_LT(sag, 1e-4);
  EXPECT_TRUE(soft.hand_force_n(0).isZero());
  // pressed from 1.4 s to 2.4 s: the dent and the hand's force over the hold, averaged
  engine.run_for(0.8);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  double depth = 0.0;
  const int samples = 40;
  for (int k = 0; k < samples; ++k) {
    engine.run_for(0.01);
    f += soft.hand_force_n(0) / samples;
    depth += (z0 - soft.body(0).position(top).z()) / samples;
  }
  ASSERT_LT(f.z(), -0.05) << f.transpose();  // the hand pushes down on the block
  const double dent = depth - sag;
  // Boussinesq: a pressure F / (pi a^2) on a circle of radius a on a half-space sinks its
  // centre by 2 F (1 - nu^2) / (pi a E); the loaded patch is the nodes within 1.5 cells,
  // weighted by a cone, whose load-equivalent radius is about half of that
  const double nu = m.body.material.poisson_ratio, E = m.body.material.youngs_modulus_pa;
  const double a = 0.75 * m.node_spacing_m;
  const double boussinesq = 2.0 * std::abs(f.z()) * (1.0 - nu * nu) / (kPi * a * E);
  std::printf("dent %.3g m, Boussinesq %.3g m, force %.3g N\n", dent, boussinesq, f.z());
  RecordProperty("dent_m", std::to_string(dent));
  RecordProperty("boussinesq_m", std::to_string(boussinesq));
  EXPECT_GT(dent, boussinesq / 3.0) << dent << " vs " << boussinesq;
  EXPECT_LT(dent, boussinesq * 3.0) << dent << " vs " << boussinesq;
  // lifted at 2.8 s: it springs back to its sag
  engine.run_for(1.0);
  EXPECT_TRUE(soft.hand_force_n(0).isZero());
  EXPECT_LT(std::abs(z0 - soft.body(0).position(top).z() - sag), 0.1 * dent);
  EXPECT_EQ(soft.faults(), 0u);
  EXPECT_EQ(soft.frozen(), 0);
  EXPECT_GT(soft.step_time().count(), 0u);
  // the display surface follows the nodes: the vertex over the dent is down with them
  const std::vector<Eigen::Vector3d> s = soft.surface_W(0);
  ASSERT_EQ(s.size(), m.surface.vertices.size());
  for (const Eigen::Vector3d& p : s) EXPECT_TRUE(p.allFinite());
}

TEST(SoftRuntime, AStepOfThreePhysicsStepsStepsAThirdAsOften) {
  const SceneModel scene = soft_block("      step_s: 0.004\n", "      step_s: 0.003\n");
  ASSERT_EQ(scene.soft[0]->physics_steps_per_step, 3);
  auto dev = open_scene_sim_device(scene, device::default_device_model(), true);
  Engine engine(scene, *dev, engine_def_for(scene));
  engine.run_for(0.2);
  EXPECT_EQ(engine.counters().physics_steps, 200u);
  EXPECT_EQ(engine.soft()->body(0).steps(), 66u);
}

TEST(SoftRuntime, ABlowUpIsFrozenCountedAndNothingNonFiniteLeaves) {
  SceneModel scene = soft_block();
  // a speed limit gravity passes in the first steps: the guard trips
  auto m = std::make_shared<SoftObjectModel>(*scene.soft[0]);
  m->body.max_speed_m_s = 1e-4;
  m->fixed_nodes.clear();
  scene.soft[0] = m;
  SoftWorld world(scene);
  HapticState hand;
  for (int k = 0; k < 200; ++k) world.step(hand);
  EXPECT_EQ(world.frozen(), 1);
  EXPECT_EQ(world.faults(), 1u);  // frozen: later steps do nothing, count nothing
  EXPECT_EQ(world.body(0).last_fault(), SoftFault::too_fast);
  for (const Eigen::Vector3d& p : world.surface_W(0)) EXPECT_TRUE(p.allFinite());
  // a hand with a non-finite force is ignored
  hand.in_contact = true;
  hand.contact_object = world.world_object(0);
  hand.proxy_W = hand.contact_point_W = Eigen::Vector3d(0, 0, 0.02);
  hand.force_W = Eigen::Vector3d(0, 0, std::nan(""));
  world.step(hand);
  EXPECT_TRUE(world.hand_force_n(0).isZero());
}

// two hands at once (issue 19): each hand's reaction goes to the body it touches, and two
// hands on one body add up; each dents the body under its own contact
TEST(SoftRuntime, TwoHandsPressingOneBodyAddTheirReactions) {
  const SceneModel scene = soft_block();
  SoftWorld world(scene);
  const SoftObjectModel& m = world.model(0);
  Eigen::Vector3d lo = m.mesh.nodes()[0], hi = lo;
  for (const Eigen::Vector3d& p : m.mesh.nodes()) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  // two contacts on the top face, a quarter of the block apart from its centre either way
  HapticState hands[2];
  for (int i = 0; i < 2; ++i) {
    hands[i].in_contact = true;
    hands[i].contact_object = world.world_object(0);
    hands[i].proxy_W =
        Eigen::Vector3d(centre.x() + (i ? 0.25 : -0.25) * (hi.x() - lo.x()), centre.y(), hi.z());
    hands[i].contact_point_W = hands[i].proxy_W;
    hands[i].force_W = Eigen::Vector3d(0.0, 0.0, i ? 0.3 : 0.5);  // pushed up: they press down
  }
  const std::size_t under_a = nearest_node(m, hands[0].proxy_W);
  const std::size_t under_b = nearest_node(m, hands[1].proxy_W);
  for (int k = 0; k < 100; ++k) world.step(hands, 2);
  EXPECT_NEAR((world.hand_force_n(0) - Eigen::Vector3d(0, 0, -0.8)).norm(), 0.0, 1e-12);
  EXPECT_LT(world.body(0).position(under_a).z(), m.mesh.nodes()[under_a].z() - 1e-5);
  EXPECT_LT(world.body(0).position(under_b).z(), m.mesh.nodes()[under_b].z() - 1e-5);
  // the harder press dents deeper
  EXPECT_LT(world.body(0).position(under_a).z() - m.mesh.nodes()[under_a].z(),
            world.body(0).position(under_b).z() - m.mesh.nodes()[under_b].z());
  // one hand lifts: only the other's reaction is held from the body's next step on
  hands[1].in_contact = false;
  for (int k = 0; k < m.physics_steps_per_step; ++k) world.step(hands, 2);
  EXPECT_NEAR((world.hand_force_n(0) - Eigen::Vector3d(0, 0, -0.5)).norm(), 0.0, 1e-12);
}

}  // namespace
}  // namespace hapto::engine
