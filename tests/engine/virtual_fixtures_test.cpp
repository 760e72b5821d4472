// virtual_fixtures_test.cpp: guidance fixtures and forbidden regions.
//
// Setup: guides (a line, a polyline, a plane) at seeded random poses; tools at seeded
// random points and velocities; and the real haptic loop on a prescribed path
// (path_device.hpp), the fade-in off.
// Expected properties:
//   - the nearest point on each guide is nearer than every point of a dense sampling of it
//     (the polyline's corners included);
//   - the spring is -grad of its potential (the integral of its magnitude profile, written
//     out): its force is the central finite difference of that energy; with a range the
//     profile is continuous and zero beyond the range;
//   - the damping acts across the guide only: motion along a line, or within a plane, feels
//     no force when on the guide; across, exactly -B v;
//   - in the loop, the passivity observer (zero cap) sees a fixture's energy never fall
//     below zero, and the force is clipped at max_force_n;
//   - a forbidden region keeps the proxy out while the hand passes through it, and it is
//     neither one of the scene's objects (drawn) nor a body; scene keys are refused with
//     file, line and field.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/haptics/passivity_control.hpp"
#include "hapto/engine/haptics/virtual_fixtures.hpp"
#include "hapto/engine/scene/scene_model.hpp"
#include "path_device.hpp"

namespace hapto::engine {
namespace {

using hapto_test::kTick;
using hapto_test::run_path;

Eigen::Vector3d random_unit(std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
}

Eigen::Vector3d random_point(std::mt19937& rng, double half) {
  std::uniform_real_distribution<double> u(-half, half);
  return Eigen::Vector3d(u(rng), u(rng), u(rng));
}

std::vector<GuidanceDef> random_guides(std::mt19937& rng) {
  GuidanceDef line;
  line.shape = GuideShape::line;
  line.points_W = {random_point(rng, 0.02)};
  line.direction_W = random_unit(rng);
  GuidanceDef poly;
  poly.shape = GuideShape::polyline;
  poly.points_W = {random_point(rng, 0.03), random_point(rng, 0.03), random_point(rng, 0.03),
                   random_point(rng, 0.03)};
  GuidanceDef plane;
  plane.shape = GuideShape::plane;
  plane.points_W = {random_point(rng, 0.02)};
  plane.direction_W = random_unit(rng);
  std::vector<GuidanceDef> guides{line, poly, plane};
  for (GuidanceDef& g : guides) {
    g.stiffness_n_per_m = 400.0;
    g.damping_n_s_per_m = 3.0;
  }
  return guides;
}

// the distance from p to a dense sampling of the guide (lines and planes: a patch around p's
// nearest point is enough; the polyline: every segment, 2000 samples each)
double sampled_distance(const GuidanceDef& g, const Eigen::Vector3d& p) {
  double best = 1e9;
  if (g.shape == GuideShape::polyline) {
    for (std::size_t i = 0; i + 1 < g.points_W.size(); ++i)
      for (int k = 0; k <= 2000; ++k) {
        const Eigen::Vector3d q =
            g.points_W[i] + (k / 2000.0) * (g.points_W[i + 1] - g.points_W[i]);
        best = std::min(best, (p - q).norm());
      }
  } else {
    const Eigen::Vector3d& o = g.points_W.front();
    const Eigen::Vector3d& a = g.direction_W;
    for (int k = -2000; k <= 2000; ++k) {  // along the line, or along the normal's foot
      const Eigen::Vector3d q = g.shape == GuideShape::line
                                    ? Eigen::Vector3d(o + (k * 1e-4) * a)
                                    : Eigen::Vector3d(p - (p - o).dot(a) * a);
      best = std::min(best, (p - q).norm());
    }
  }
  return best;
}

TEST(VirtualFixtures, TheNearestPointIsNearerThanEverySampledPointOfTheGuide) {
  std::mt19937 rng(191);
  for (int trial = 0; trial < 20; ++trial) {
    for (const GuidanceDef& g : random_guides(rng)) {
      const Eigen::Vector3d p = random_point(rng, 0.05);
      const GuideNearest n = nearest_on_guide(g, p);
      EXPECT_LE((p - n.point_W).norm(), sampled_distance(g, p) + 1e-9);
      EXPECT_NEAR(n.axis_W.norm(), 1.0, 1e-12);
    }
  }
}

TEST(VirtualFixtures, TheSpringIsMinusTheGradientOfItsEnergyAndItsRangeProfileIsContinuous) {
  std::mt19937 rng(192);
  for (const double range : {0.0, 0.02}) {
    for (int trial = 0; trial < 20; ++trial) {
      for (GuidanceDef g : random_guides(rng)) {
        g.damping_n_s_per_m = 0.0;
        g.range_m = range;
        // the energy, the profile's integral written out: K d^2 / 2 up to r / 2, then
        // K r^2 / 8 + K (r (d - r/2) - (d^2 - r^2/4) / 2) up to r, K r^2 / 4 beyond
        const auto energy = [&g](const Eigen::Vector3d& p) {
          const double d = (p - nearest_on_guide(g, p).point_W).norm();
          const double k = g.stiffness_n_per_m, r = g.range_m;
          if (r <= 0.0 || d <= r / 2) return 0.5 * k * d * d;
          if (d >= r) return k * r * r / 4;
          return k * r * r / 8 + k * (r * (d - r / 2) - (d * d - r * r / 4) / 2);
        };
        const Eigen::Vector3d p = random_point(rng, 0.03);
        const Eigen::Vector3d f = guidance_force(g, p, Eigen::Vector3d::Zero());
        Eigen::Vector3d fd;
        const double h = 1e-7;
        for (int i = 0; i < 3; ++i) {
          Eigen::Vector3d dp = Eigen::Vector3d::Zero();
          dp[i] = h;
          fd[i] = -(energy(p + dp) - energy(p - dp)) / (2 * h);
        }
        EXPECT_LT((f - fd).norm(), 1e-4 * (1.0 + f.norm()))
            << "range " << range << " shape " << int(g.shape) << " f " << f.transpose() << " fd "
            << fd.transpose();
      }
    }
  }
  // the range profile: K d up to range / 2, back to 0 at the range, 0 beyond
  GuidanceDef g;
  g.stiffness_n_per_m = 100.0;
  g.range_m = 0.02;
  EXPECT_DOUBLE_EQ(guidance_spring_n(g, 0.005), 0.5);
  EXPECT_DOUBLE_EQ(guidance_spring_n(g, 0.01), 1.0);
  EXPECT_NEAR(guidance_spring_n(g, 0.015), 0.5, 1e-12);
  EXPECT_NEAR(guidance_spring_n(g, 0.02 - 1e-12), 0.0, 1e-9);
  EXPECT_EQ(guidance_spring_n(g, 0.03), 0.0);
}

TEST(VirtualFixtures, DampingActsAcrossTheGuideOnly) {
  std::mt19937 rng(193);
  for (int trial = 0; trial < 20; ++trial) {
    for (GuidanceDef g : random_guides(rng)) {
      g.stiffness_n_per_m = 0.0;
      const Eigen::Vector3d p = random_point(rng, 0.03);
      const GuideNearest n = nearest_on_guide(g, p);
      // across: off the line (normal to its direction), or along the plane's normal
      Eigen::Vector3d across = random_unit(rng);
      Eigen::Vector3d along = random_unit(rng);
      if (g.shape == GuideShape::plane) {
        across = n.axis_W;
        along -= along.dot(n.axis_W) * n.axis_W;
      } else {
        across -= across.dot(n.axis_W) * n.axis_W;
        along = n.axis_W;
      }
      EXPECT_LT(guidance_force(g, n.point_W, 0.2 * along).norm(), 1e-12);
      EXPECT_LT((guidance_force(g, n.point_W, 0.2 * across) + 3.0 * 0.2 * across).norm(), 1e-12);
    }
  }
}

TEST(VirtualFixtures, InTheLoopAGuideIsPassiveAndClippedAtItsMaximum) {
  HapticWorldDef def;
  GuidanceDef g;
  g.shape = GuideShape::line;
  g.points_W = {Eigen::Vector3d::Zero()};
  g.direction_W = Eigen::Vector3d::UnitZ();
  g.stiffness_n_per_m = 500.0;
  g.damping_n_s_per_m = 2.0;
  g.max_force_n = 4.0;
  def.guidance.push_back(g);
  const HapticWorld world{HapticWorldDef(def)};
  // circles about the axis at 1 Hz, widening from 0 to 2 cm: 10 N unclipped at the end
  const auto path = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double w = 2.0 * 3.14159265358979323846, r = 0.01 * t, dr = 0.01;
    p = Eigen::Vector3d(r * std::cos(w * t), r * std::sin(w * t), 0.05 * t);
    v = Eigen::Vector3d(dr * std::cos(w * t) - r * w * std::sin(w * t),
                        dr * std::sin(w * t) + r * w * std::cos(w * t), 0.05);
  };
  PassivityController observer;
  observer.def.enabled = true;
  observer.def.max_damping_n_s_per_m = 0.0;  // it observes, never corrects
  double least = 0.0, most = 0.0;
  run_path(world, path, 2000,
           [&](const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& f,
               const HapticState&) {
             (void)observer.step(f, v, kTick);
             least = std::min(least, observer.energy_j);
             most = std::max(most, f.norm());
             if (f.norm() < 4.0 - 1e-9) {  // unclipped: -K d - B v_across exactly
               const Eigen::Vector3d d(p.x(), p.y(), 0.0), va(v.x(), v.y(), 0.0);
               EXPECT_LT((f + 500.0 * d + 2.0 * va).norm(), 1e-9);
             }
           });
  EXPECT_GE(least, -1e-12);
  EXPECT_NEAR(most, 4.0, 1e-9);
}

constexpr const char* kForbiddenScene = R"(name: keep_out
objects:
  - name: floor
    primitive: plane
fixtures:
  - name: no_go
    forbidden: { primitive: box, half_extent_m: [0.01, 0.01, 0.01], pose: { position_m: [0, 0, 0.03] } }
  - name: rail
    guidance: { polyline: { points_m: [0, 0, 0.05, 0.02, 0, 0.05, 0.02, 0.02, 0.05] } }
    stiffness_n_per_m: 200
)";

TEST(VirtualFixtures, AForbiddenRegionKeepsTheProxyOutAndIsNeitherDrawnNorABody) {
  const SceneModel m = compile_scene(parse_scene_text(kForbiddenScene, "keep_out.yaml"));
  ASSERT_EQ(m.objects.size(), 1u);  // the floor only: what is drawn and simulated
  const HapticWorld world(m.haptic_model);
  ASSERT_EQ(world.object_count(), 2);  // the floor and the region
  ASSERT_EQ(world.guidance().size(), 1u);
  EXPECT_EQ(world.guidance()[0].points_W.size(), 3u);
  // through the box along x at its centre's height, from outside to outside
  const auto path = [](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = Eigen::Vector3d(-0.03 + 0.06 * t, 0.002, 0.03);
    v = Eigen::Vector3d(0.06, 0.0, 0.0);
  };
  HapticLoopDef def = hapto_test::loop_def();
  hapto_test::PathDevice dev(path);
  HapticLoop loop(dev, world, def);
  int inside = 0, pushed = 0;
  for (int k = 0; k < 1000; ++k) {
    loop.tick();
    const Eigen::Vector3d p_proxy = loop.state().proxy_W - Eigen::Vector3d(0, 0, 0.03);
    // the proxy never deeper than the solver's tolerance inside the box
    EXPECT_GE((p_proxy.cwiseAbs() - Eigen::Vector3d::Constant(0.01)).maxCoeff(), -1e-6) << k;
    Eigen::Vector3d p, v;
    path(k * kTick, p, v);
    if (((p - Eigen::Vector3d(0, 0, 0.03)).cwiseAbs().array() < 0.01).all()) {
      ++inside;
      if (dev.force().x() < -0.5) ++pushed;  // pushed back out against the motion
    }
    dev.advance(kTick);
  }
  EXPECT_GT(inside, 300);
  EXPECT_GT(pushed, 100);
}

void expect_refused(const std::string& fixture, const std::string& field, int line) {
  const std::string text = "name: t\nfixtures:\n" + fixture;
  try {
    (void)parse_scene_text(text, "f.yaml");
    ADD_FAILURE() << "accepted:\n" << text;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("f.yaml:" + std::to_string(line) + ":"), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(VirtualFixtures, BadFixtureKeysAreRefusedWithFileLineAndField) {
  expect_refused(
      "  - name: a\n    guidance: { line: { point_m: [0, 0, 0], direction: [0, 0, 0] } }\n"
      "    stiffness_n_per_m: 1\n",
      "fixtures[0].guidance.line.direction", 4);
  expect_refused(
      "  - name: a\n    guidance: { polyline: { points_m: [0, 0, 0] } }\n"
      "    stiffness_n_per_m: 1\n",
      "fixtures[0].guidance.polyline.points_m", 4);
  expect_refused(
      "  - name: a\n    guidance: { line: { point_m: [0, 0, 0], direction: [0, 0, 1] } }\n",
      "stiffness_n_per_m", 3);
  expect_refused("  - name: a\n    stiffness_n_per_m: 1\n", "fixtures[0]", 3);
  expect_refused(
      "  - name: a\n    guidance: { line: { point_m: [0, 0, 0], direction: [0, 0, 1] } }\n"
      "    stiffness_n_per_m: -5\n",
      "fixtures[0].stiffness_n_per_m", 5);
  expect_refused("  - name: a\n    forbidden: { primitive: box, colour: [1, 0, 0] }\n",
                 "fixtures[0].forbidden", 4);
}

}  // namespace
}  // namespace hapto::engine
