// proxy_test.cpp: the god-object proxy on primitives, meshes and walls.
//
// Each case: a sketch of the set-up and the properties of the expected outcome.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "hapto/engine/haptics/proxy.hpp"

namespace hapto::engine {
namespace {

constexpr double kPi = 3.14159265358979323846;

HapticWorld world_with_mesh(const TriangleMesh& mesh, Material m = {}) {
  HapticWorldDef def;
  def.meshes.push_back({std::make_shared<const MeshBvh>(mesh), Eigen::Isometry3d::Identity(), m});
  return HapticWorld(std::move(def));
}

HapticWorld world_with_primitive(PrimitiveDef p) {
  HapticWorldDef def;
  def.primitives.push_back(p);
  return HapticWorld(std::move(def));
}

// approach from `from` to `to` in n straight steps
void approach(const HapticWorld& w, ProxyState& s, const Eigen::Vector3d& from,
              const Eigen::Vector3d& to, int n = 20) {
  s.position = from;
  for (int k = 1; k <= n; ++k) proxy_step(w, ProxyDef{}, from + (to - from) * (double(k) / n), s);
}

//   proxy o   (stays on the surface)
//   -----+-----  surface, K = 1000 N/m
//        x       device 2 mm below
// Properties: the proxy rests on the surface; |F| = K d within 0.5 %, along the normal.
TEST(Proxy, RestingForceOnPrimitivesIsKd) {
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  PrimitiveDef sphere;
  sphere.kind = ShapeKind::sphere;
  sphere.radius = 0.03;
  sphere.X_WS.translation() = Eigen::Vector3d(0, 0, -0.03);
  PrimitiveDef box;
  box.kind = ShapeKind::box;
  box.half_extent = {0.02, 0.03, 0.01};
  box.X_WS.translation() = Eigen::Vector3d(0, 0, -0.01);
  PrimitiveDef capsule;
  capsule.kind = ShapeKind::capsule;
  capsule.radius = 0.01;
  capsule.half_length = 0.02;
  capsule.X_WS =
      Eigen::Translation3d(0, 0, -0.01) * Eigen::AngleAxisd(kPi / 2, Eigen::Vector3d::UnitX());
  for (const PrimitiveDef& p : {plane, sphere, box, capsule}) {
    const HapticWorld w = world_with_primitive(p);
    ProxyState s;
    approach(w, s, {0.001, 0.0005, 0.01}, {0.001, 0.0005, -0.002});
    ASSERT_TRUE(s.in_contact);
    const ContactForce f = contact_force(w, s, {0.001, 0.0005, -0.002}, Eigen::Vector3d::Zero());
    // expected depth below the surface point straight above
    const Eigen::Vector3d x(0.001, 0.0005, -0.002);
    double depth = 0.002;
    if (p.kind == ShapeKind::sphere) depth = 0.03 - (x - Eigen::Vector3d(0, 0, -0.03)).norm();
    if (p.kind == ShapeKind::capsule) depth = 0.01 - Eigen::Vector2d(x.x(), x.z() + 0.01).norm();
    EXPECT_NEAR(f.force.norm(), 1000.0 * depth, 0.005 * 1000.0 * depth) << static_cast<int>(p.kind);
    EXPECT_GT(f.force.z(), 0.99 * f.force.norm());
    EXPECT_NEAR(f.penetration, depth, 1e-5);  // the proxy rests its tolerance off the surface
  }
}

//        o  proxy riding on the sphere
//      /   \     primitive sphere, radius 3 cm (an exact surface: no facets)
//     |  x  |    device 2 mm inside, sliding along a great circle at 0.1 m/s
// Properties: contact is never lost; |F| = K d within 0.5 % every tick, along the
// sphere's normal (the proxy re-seats on the curved surface as it slides, it does not
// drift off along a tangent plane).
TEST(Proxy, SlidingOnAPrimitiveSphereFollowsItsSurface) {
  PrimitiveDef sphere;
  sphere.kind = ShapeKind::sphere;
  sphere.radius = 0.03;
  const HapticWorld w = world_with_primitive(sphere);
  const double r_in = 0.028;
  ProxyState s;
  approach(w, s, {0.0, 0.0, 0.04}, {0.0, 0.0, r_in});
  int lost = 0;
  double worst = 0.0, worst_angle = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    const double a = 0.1 * 1e-3 * k / r_in;  // 0.1 m/s along the circle
    const Eigen::Vector3d x = r_in * Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));
    proxy_step(w, ProxyDef{}, x, s);
    if (!s.in_contact) {
      ++lost;
      continue;
    }
    const ContactForce f = contact_force(w, s, x, Eigen::Vector3d::Zero());
    worst = std::max(worst, std::abs(f.force.norm() - 1000.0 * 0.002) / (1000.0 * 0.002));
    worst_angle =
        std::max(worst_angle, std::acos(std::min(1.0, f.force.normalized().dot(x.normalized()))));
  }
  EXPECT_EQ(lost, 0);
  EXPECT_LE(worst, 0.005);
  EXPECT_LE(worst_angle, 0.01);
}

//  a 1.3M-triangle sphere of radius 5 cm; the device 2 mm inside, sliding around it
// Properties: contact is never lost; |F| = K (distance to the facets) within 1 %.
TEST(Proxy, SlidingOnAMillionTriangleSphereAtRealScaleKeepsContact) {
  const double R = 0.05, depth = 0.002, K = 1000.0;
  const HapticWorld w = world_with_mesh(make_icosphere(R, 8));
  const MeshBvh& bvh = *w.model().mesh(0).bvh;
  ASSERT_GT(bvh.mesh().triangles.size(), 1000000u);
  ProxyState s;
  approach(w, s, {0.0, 0.0, R + 0.01}, {0.0, 0.0, R - depth});
  int lost = 0;
  double worst = 0.0;
  const int ticks = 3000;
  for (int k = 0; k < ticks; ++k) {
    // a great circle through the poles at 0.2 m/s, tilted so it crosses many facets
    const double a = 0.2 / R * 1e-3 * k;
    const Eigen::Vector3d u = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                              Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));
    const Eigen::Vector3d x = (R - depth) * u;
    proxy_step(w, ProxyDef{}, x, s);
    if (!s.in_contact) {
      ++lost;
      continue;
    }
    const double expect = K * bvh.closest(x, 0.01).distance;
    const double got = contact_force(w, s, x, Eigen::Vector3d::Zero()).force.norm();
    worst = std::max(worst, std::abs(got - expect) / expect);
  }
  EXPECT_EQ(lost, 0);
  EXPECT_LE(worst, 0.01);
}

//   device above ----> jumps 0.5-5 cm to below in one tick
//   ==========  plate: an open shell, or a closed box 1 mm thick
// Properties: the proxy never ends below the plate (2000 seeded cases each).
TEST(Proxy, NoPopThroughThinPlatesAtAnySpeed) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> xy(-0.04, 0.04), above(0.0005, 0.03), below(0.0005, 0.05);
  const HapticWorld shell = world_with_mesh(make_plate(0.05, 0.0, 8));
  const HapticWorld slab = world_with_mesh(make_box({0.05, 0.05, 0.0005}, {0, 0, -0.0005}));
  for (const HapticWorld* w : {&shell, &slab}) {
    int through = 0;
    for (int k = 0; k < 2000; ++k) {
      ProxyState s;
      s.position = Eigen::Vector3d(xy(rng), xy(rng), above(rng));
      const Eigen::Vector3d goal(xy(rng), xy(rng), -below(rng) - 0.001);
      proxy_step(*w, ProxyDef{}, goal, s);
      proxy_step(*w, ProxyDef{}, goal, s);  // and it stays put
      if (s.position.z() < 0.0) ++through;
    }
    EXPECT_EQ(through, 0);
  }
}

//   +--------+
//   |   o <--+-- proxy held in the corner
//   |        | x device pushed out beyond the corner
//   +--------+   (inside of a closed box)
// Properties: the proxy sits at the corner (three planes), the force points back in.
TEST(Proxy, ConcaveCornerOfABoxHoldsTheProxy) {
  const double h = 0.02;
  const HapticWorld w = world_with_mesh(make_box({h, h, h}));
  ProxyState s;
  const Eigen::Vector3d goal(h + 0.003, h + 0.002, h + 0.004);
  approach(w, s, Eigen::Vector3d::Zero(), goal, 10);
  EXPECT_EQ(s.plane_count, 3);
  EXPECT_LE((s.position - Eigen::Vector3d(h, h, h)).norm(), 1e-6);
  const ContactForce f = contact_force(w, s, goal, Eigen::Vector3d::Zero());
  EXPECT_LT(f.force.x(), 0.0);
  EXPECT_LT(f.force.y(), 0.0);
  EXPECT_LT(f.force.z(), 0.0);
}

//    \      /
//     \ o  /    V-groove of two plates at +-45 deg; device pressed below the crease
//      \x /
// Properties: the proxy ends on the crease line; the force points up along the bisector.
TEST(Proxy, VGrooveHoldsTheProxyOnTheCrease) {
  TriangleMesh v;
  const float L = 0.05f;
  v.vertices = {{-L, -L, L}, {0, -L, 0}, {L, -L, L}, {-L, L, L}, {0, L, 0}, {L, L, L}};
  v.triangles = {{0, 1, 4}, {0, 4, 3}, {1, 2, 5}, {1, 5, 4}};
  const HapticWorld w = world_with_mesh(v);
  ProxyState s;
  const Eigen::Vector3d goal(0.001, 0.0, -0.004);
  approach(w, s, {0.001, 0.0, 0.02}, goal);
  EXPECT_EQ(s.plane_count, 2);
  EXPECT_NEAR(s.position.x(), 0.0, 1e-6);
  EXPECT_NEAR(s.position.z(), 0.0, 1e-6);
  const ContactForce f = contact_force(w, s, goal, Eigen::Vector3d::Zero());
  EXPECT_GT(f.force.z(), 0.0);
}

//   ( x  o )   inside of a sphere, the device pushed out through the wall
// Properties: the proxy stays on the inner surface in the device's direction.
TEST(Proxy, ConcaveBowlHoldsTheProxy) {
  const double R = 0.03;
  const HapticWorld w = world_with_mesh(make_icosphere(R, 4));
  ProxyState s;
  const Eigen::Vector3d goal(0.01, -0.02, -0.025);  // |goal| > R
  approach(w, s, Eigen::Vector3d::Zero(), goal, 30);
  ASSERT_TRUE(s.in_contact);
  EXPECT_LE(s.position.norm(), R + 1e-6);
  EXPECT_GT(s.position.norm(), R * 0.99);
  EXPECT_GT(s.position.normalized().dot(goal.normalized()), 0.99);
}

//    proxy o--> device moved sideways by dx at depth d
// Properties: with dx < mu_s d the proxy sticks (|F_t| = K dx <= mu_s |F_n|); beyond it
// slides and |F_t| = mu_d |F_n|.
TEST(Proxy, FrictionConeSticksThenSlips) {
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.material.static_friction = 0.5;
  plane.material.dynamic_friction = 0.3;
  const HapticWorld w = world_with_primitive(plane);
  const double d = 0.002;
  for (const double dx : {0.0005, 0.0009, 0.003}) {
    ProxyState s;
    approach(w, s, {0, 0, 0.01}, {0, 0, -d});
    // move sideways in small steps, as a hand does
    for (int k = 1; k <= 50; ++k) proxy_step(w, ProxyDef{}, {dx * k / 50.0, 0, -d}, s);
    const ContactForce f = contact_force(w, s, {dx, 0, -d}, Eigen::Vector3d::Zero());
    const double ft = std::abs(f.force.x()), fn = f.force.z();
    if (dx < 0.5 * d) {
      EXPECT_TRUE(s.sticking) << dx;
      EXPECT_NEAR(ft, 1000.0 * dx, 1e-3);
    } else {
      EXPECT_TRUE(s.sliding) << dx;
      EXPECT_NEAR(ft / fn, 0.3, 0.02) << dx;
    }
  }
}

//  a coarse sphere (80 facets) slid around at constant depth
// Properties: with force shading the force direction turns smoothly (no jump at edges);
// without it, it jumps by about the angle between facets.
TEST(Proxy, ForceShadingMakesTheNormalContinuous) {
  const double R = 0.05;
  auto max_turn = [&](bool shading) {
    Material m;
    m.force_shading = shading;
    const HapticWorld w = world_with_mesh(make_icosphere(R, 1), m);
    ProxyState s;
    approach(w, s, {0, 0, R + 0.01}, {0, 0, R - 0.004});
    Eigen::Vector3d last = Eigen::Vector3d::Zero();
    double worst = 0.0;
    for (int k = 0; k < 2000; ++k) {
      const double a = 0.6 * k / 2000.0;
      const Eigen::Vector3d x =
          (R - 0.004) * Eigen::Vector3d(std::sin(a), 0.1 * std::sin(a), std::cos(a)).normalized();
      proxy_step(w, ProxyDef{}, x, s);
      const Eigen::Vector3d f = contact_force(w, s, x, Eigen::Vector3d::Zero()).force.normalized();
      if (k > 0) worst = std::max(worst, std::acos(std::clamp(f.dot(last), -1.0, 1.0)));
      last = f;
    }
    return worst;
  };
  const double flat = max_turn(false), shaded = max_turn(true);
  EXPECT_GT(flat, 0.2);     // a facet edge: a jump of over 11 degrees
  EXPECT_LT(shaded, 0.04);  // about 1 degree at a facet change, ten times less
}

//   free side (normal +z)
//   ----------- wall, K = 500 N/m, B = 2 N s/m
//        x  device 4 mm in, moving in at 0.1 m/s
// Properties: F = K d + B v along +z inside, zero outside; damping only along the normal.
TEST(Walls, PenaltyForceWithNormalDamping) {
  HapticWorldDef def;
  WallDef wall;
  wall.material.stiffness_n_per_m = 500.0;
  wall.material.damping_n_s_per_m = 2.0;
  def.walls.push_back(wall);
  const HapticWorld w(std::move(def));
  ProxyState s;
  const ContactForce in = contact_force(w, s, {0.01, 0, -0.004}, {0.3, 0.0, -0.1});
  EXPECT_NEAR(in.force.z(), 500.0 * 0.004 + 2.0 * 0.1, 1e-12);
  EXPECT_NEAR(in.force.x(), 0.0, 1e-12);  // no tangential damping
  const ContactForce out = contact_force(w, s, {0.0, 0.0, 0.001}, {0.0, 0.0, -0.1});
  EXPECT_TRUE(out.force.isZero(0.0));
}

// Properties: the projection is feasible and no feasible sample is nearer the goal
TEST(Constraints, ProjectionIsTheNearestFeasiblePoint) {
  std::mt19937 rng(5);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 300; ++k) {
    ConstraintPlane planes[3];
    const int n = 1 + k % 3;
    for (int i = 0; i < n; ++i) {
      planes[i].normal = Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
      planes[i].point = 0.1 * Eigen::Vector3d(g(rng), g(rng), g(rng));
    }
    const Eigen::Vector3d goal(g(rng), g(rng), g(rng));
    const Eigen::Vector3d x = project_onto_constraints(goal, planes, n);
    for (int i = 0; i < n; ++i) EXPECT_GE(planes[i].normal.dot(x - planes[i].point), -1e-9);
    const double d = (x - goal).norm();
    for (int j = 0; j < 200; ++j) {
      const Eigen::Vector3d y = x + 0.3 * Eigen::Vector3d(g(rng), g(rng), g(rng));
      bool feasible = true;
      for (int i = 0; i < n; ++i)
        feasible = feasible && planes[i].normal.dot(y - planes[i].point) >= 0.0;
      if (feasible) {
        EXPECT_GE((y - goal).norm(), d - 1e-9);
      }
    }
  }
}

}  // namespace
}  // namespace hapto::engine

namespace hapto::engine {
namespace {

//     ( o )   sphere proxy, r = 1 mm, resting on the surface
//   ----+----  plane / mesh
//       x      device (the sphere's centre goal) 2 mm below
// Properties: the centre rests r above the surface; |F| = K (d + r) within 0.5 %.
TEST(SphereProxy, RestsOneRadiusAboveTheSurface) {
  ProxyDef def;
  def.radius = 0.001;
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  const HapticWorld prim = world_with_primitive(plane);
  const HapticWorld mesh = world_with_mesh(make_plate(0.05, 0.0, 4));
  for (const HapticWorld* w : {&prim, &mesh}) {
    ProxyState s;
    s.position = Eigen::Vector3d(0.003, 0.002, 0.02);
    for (int k = 1; k <= 40; ++k) proxy_step(*w, def, {0.003, 0.002, 0.02 - 0.022 * k / 40.0}, s);
    ASSERT_TRUE(s.in_contact);
    EXPECT_NEAR(s.position.z(), 0.001, 1e-5);
    const ContactForce f = contact_force(*w, s, {0.003, 0.002, -0.002}, Eigen::Vector3d::Zero());
    EXPECT_NEAR(f.force.z(), 3.0, 0.005 * 3.0);
  }
}

// a 1.3M-triangle sphere, the 1 mm sphere proxy sliding at 2 mm depth
// Properties: no contact lost; |F| = K (distance to the facets + r) within 1 %.
TEST(SphereProxy, SlidesOnAMillionTrianglesAtRealScale) {
  const double R = 0.05, depth = 0.002, r = 0.001, K = 1000.0;
  const HapticWorld w = world_with_mesh(make_icosphere(R, 8));
  const MeshBvh& bvh = *w.model().mesh(0).bvh;
  ProxyDef def;
  def.radius = r;
  ProxyState s;
  s.position = Eigen::Vector3d(0, 0, R + 0.01);
  for (int k = 1; k <= 40; ++k) proxy_step(w, def, {0, 0, R + 0.01 - (0.01 + depth) * k / 40.0}, s);
  int lost = 0;
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double a = 0.2 / R * 1e-3 * k;
    const Eigen::Vector3d x = (R - depth) * (Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                             Eigen::Vector3d(std::sin(a), 0.0, std::cos(a)));
    proxy_step(w, def, x, s);
    if (!s.in_contact) {
      ++lost;
      continue;
    }
    const double expect = K * (bvh.closest(x, 0.01).distance + r);
    worst = std::max(
        worst,
        std::abs(contact_force(w, s, x, Eigen::Vector3d::Zero()).force.norm() - expect) / expect);
  }
  EXPECT_EQ(lost, 0);
  EXPECT_LE(worst, 0.01);
}

// Properties: a 1 mm sphere proxy never ends with its centre within r below... i.e. it
// never passes a 1 mm plate (1000 seeded jumps of up to 5 cm)
TEST(SphereProxy, NoPopThroughThinPlates) {
  ProxyDef def;
  def.radius = 0.001;
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> xy(-0.03, 0.03), above(0.0012, 0.03), below(0.0005, 0.05);
  const HapticWorld slab = world_with_mesh(make_box({0.05, 0.05, 0.0005}, {0, 0, -0.0005}));
  int through = 0;
  for (int k = 0; k < 1000; ++k) {
    ProxyState s;
    s.position = Eigen::Vector3d(xy(rng), xy(rng), above(rng));
    const Eigen::Vector3d goal(xy(rng), xy(rng), -below(rng) - 0.001);
    proxy_step(slab, def, goal, s);
    proxy_step(slab, def, goal, s);
    if (s.position.z() < 0.001 - 1e-6) ++through;
  }
  EXPECT_EQ(through, 0);
}

// a 5 mm sphere proxy pressed in and out of an 82k-triangle sphere and slid over it on a
// seeded path, once with its kept closest-point query and once with it forgotten before
// every step
// Properties: the two proxies agree at every step (to 1 nm, in contact or not), and the
// kept query answered most steps' first query (the one it is kept for)
TEST(SphereProxy, TheKeptQueryChangesNothing) {
  const double R = 0.05, r = 0.005;
  const HapticWorld w = world_with_mesh(make_icosphere(R, 6));
  ProxyDef def;
  def.radius = r;
  ProxyState kept, fresh;
  kept.position = fresh.position = Eigen::Vector3d(0, 0, R + 0.01);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> depth(-0.008, 0.004);  // (r = 5 mm: out at < -5 mm)
  Eigen::Vector3d u(0, 0, 1);
  double d = 0.0;
  int differ = 0, answered = 0, touching = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 100 == 0) d = depth(rng);  // in and out of contact every 0.1 s
    u = (Eigen::AngleAxisd(2e-3, Eigen::Vector3d(1, 2, 0).normalized()) * u).normalized();
    const Eigen::Vector3d x = (R - d) * u;
    const std::uint64_t before = w.revision();
    const bool was_kept = kept.last_closest.valid && kept.last_closest.p_W == kept.position;
    proxy_step(w, def, x, kept);
    if (was_kept) ++answered;
    fresh.last_closest.valid = false;
    proxy_step(w, def, x, fresh);
    EXPECT_EQ(w.revision(), before);
    if ((kept.position - fresh.position).norm() > 1e-9 || kept.in_contact != fresh.in_contact)
      ++differ;
    touching += kept.in_contact ? 1 : 0;
  }
  EXPECT_EQ(differ, 0);
  EXPECT_GT(answered, 2000);
  EXPECT_GT(touching, 1000);  // (in and out of contact)
  EXPECT_LT(touching, 2900);
  RecordProperty("answered", answered);
  RecordProperty("touching", touching);
}

// a 5 mm sphere proxy resting on a plate, pressed 2 mm in; the plate is turned off (as a
// body taken in the hand is) and the hand holds still
// Properties: the world's revision changes, so the proxy's kept query (the plate, touched)
// does not answer: it goes to the hand, free; on again, the plate is felt again
TEST(SphereProxy, ATurnedOffSurfaceIsNotFeltThroughTheKeptQuery) {
  const double r = 0.005;
  HapticWorld w = world_with_mesh(make_plate(0.05, 0.0, 4));
  ProxyDef def;
  def.radius = r;
  ProxyState s;
  s.position = Eigen::Vector3d(0.001, 0.002, 0.02);
  const Eigen::Vector3d hand(0.001, 0.002, r - 0.002);
  for (int k = 1; k <= 40; ++k)
    proxy_step(w, def, s.position + (hand - s.position) * (k / 40.0), s);
  proxy_step(w, def, hand, s);
  ASSERT_TRUE(s.in_contact);
  ASSERT_TRUE(s.last_closest.valid);
  const std::uint64_t before = w.revision();
  w.set_enabled(0, false);
  EXPECT_NE(w.revision(), before);
  proxy_step(w, def, hand, s);
  EXPECT_FALSE(s.in_contact);
  EXPECT_LT((s.position - hand).norm(), 1e-9);
  // back on, the hand lifted to just above where it was and pressed again
  w.set_enabled(0, true);
  s.position = hand + Eigen::Vector3d(0, 0, 0.005);
  for (int k = 1; k <= 10; ++k)
    proxy_step(w, def, hand + Eigen::Vector3d(0, 0, 0.005 * (1.0 - k / 10.0)), s);
  EXPECT_TRUE(s.in_contact);
  EXPECT_NEAR(s.position.z(), r, 1e-5);
}

}  // namespace
}  // namespace hapto::engine

namespace hapto::engine {
namespace {

//   proxy slides along the top of a closed box and over its edge
//   ______o_____
//   |          |\   device goes on along +x and down around the edge
// Properties: the proxy never sticks at the shared edge: it ends where a frictionless
// proxy must, on the side face nearest the device.
TEST(Proxy, SlidesOverSharedEdgesOfAClosedMesh) {
  const double h = 0.02;
  const HapticWorld w = world_with_mesh(make_box({h, h, h}));
  ProxyState s;
  approach(w, s, {0.0, 0.003, h + 0.01}, {0.0, 0.003, h - 0.002});
  // along the top, then round the edge at x = h and down the side
  for (int k = 1; k <= 400; ++k) {
    const double u = k / 400.0;
    const Eigen::Vector3d x = u < 0.5
                                  ? Eigen::Vector3d(2.0 * u * (h + 0.002), 0.003, h - 0.002)
                                  : Eigen::Vector3d(h - 0.002, 0.003, h - 0.002 - (u - 0.5) * 0.02);
    proxy_step(w, ProxyDef{}, x, s);
  }
  const Eigen::Vector3d x_end(h - 0.002, 0.003, h - 0.012);
  EXPECT_NEAR(s.position.x(), h, 1e-5);  // on the side face
  EXPECT_NEAR(s.position.z(), x_end.z(), 1e-5);
  EXPECT_TRUE(s.in_contact);
}

//   proxy o--->  o   slides off the end of the plate
//   ==========       open square plate at z = 0, half size 5 cm
//        x------>x   device 2 mm below, carried past the plate's edge at x = 5 cm
// Properties: while the device is under the plate the proxy rests on it, in contact;
// once past the edge nothing is below, and the proxy is with the device, out of contact
// and with no force (it does not hover on the plate's plane beyond its end).
TEST(Proxy, SlidesOffTheEndOfAPlateFreely) {
  const HapticWorld w = world_with_mesh(make_plate(0.05, 0.0, 4));
  ProxyState s;
  approach(w, s, {0.03, 0.01, 0.01}, {0.03, 0.01, -0.002});
  ASSERT_TRUE(s.in_contact);
  bool held_on_top = true;
  for (int k = 1; k <= 100; ++k) {
    const Eigen::Vector3d x(0.03 + 0.0004 * k, 0.01, -0.002);  // 0.4 m/s at 1 kHz
    proxy_step(w, ProxyDef{}, x, s);
    if (x.x() < 0.0499) held_on_top = held_on_top && s.in_contact && s.position.z() >= 0.0;
  }
  EXPECT_TRUE(held_on_top);
  const Eigen::Vector3d x_end(0.07, 0.01, -0.002);
  EXPECT_FALSE(s.in_contact);
  EXPECT_LE((s.position - x_end).norm(), 1e-9);
  EXPECT_EQ(contact_force(w, s, x_end, Eigen::Vector3d::Zero()).force.norm(), 0.0);
}

//   device sweeping back and forth through a 1 mm plate at 1 m/s (1 mm per tick)
// Properties: the proxy never ends a tick below the plate's top face.
TEST(Proxy, NoPopThroughAtHandSpeed) {
  const HapticWorld slab = world_with_mesh(make_box({0.05, 0.05, 0.0005}, {0, 0, -0.0005}));
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> phase(0.0, 6.28), amp(0.005, 0.02);
  int below = 0;
  for (int trial = 0; trial < 50; ++trial) {
    ProxyState s;
    s.position = Eigen::Vector3d(0, 0, 0.03);
    const double a = amp(rng), ph = phase(rng);
    for (int k = 0; k < 400; ++k) {
      // 1 m/s peak: z oscillates through the plate, x drifts
      const double t = 1e-3 * k;
      const double w = 1.0 / a;  // peak speed a w = 1 m/s
      const Eigen::Vector3d x(0.01 * std::sin(3 * t + ph), 0.0, a * std::sin(w * t + ph) - 0.5 * a);
      proxy_step(slab, ProxyDef{}, x, s);
      if (s.position.z() < 0.0) ++below;
    }
  }
  EXPECT_EQ(below, 0);
}

}  // namespace
}  // namespace hapto::engine

namespace hapto::engine {
namespace {

//   +--------+  a closed box with front faces only (normals outwards)
//   |   o -->|--> x   from inside, the proxy passes out through a wall
//   x -->|   |        from outside, it is stopped
// Properties: one-sided meshes stop the proxy only on their front side.
TEST(Proxy, OneSidedMeshesAreFeltFromTheFrontOnly) {
  Material m;
  m.two_sided = false;
  const HapticWorld w = world_with_mesh(make_box({0.02, 0.02, 0.02}), m);
  ProxyState inside;
  inside.position = Eigen::Vector3d::Zero();
  proxy_step(w, ProxyDef{}, {0.05, 0.001, 0.002}, inside);
  EXPECT_FALSE(inside.in_contact);
  EXPECT_NEAR(inside.position.x(), 0.05, 1e-9);
  ProxyState outside;
  outside.position = Eigen::Vector3d(0.05, 0.001, 0.002);
  proxy_step(w, ProxyDef{}, Eigen::Vector3d(0.0, 0.001, 0.002), outside);
  EXPECT_TRUE(outside.in_contact);
  EXPECT_NEAR(outside.position.x(), 0.02, 1e-5);
  // the sphere proxy (r = 2 mm) too: out from inside, stopped from outside one radius off
  ProxyDef sphere;
  sphere.radius = 0.002;
  ProxyState s_in;
  s_in.position = Eigen::Vector3d::Zero();
  for (int k = 0; k < 5; ++k) proxy_step(w, sphere, {0.05, 0.001, 0.002}, s_in);
  EXPECT_FALSE(s_in.in_contact);
  EXPECT_NEAR(s_in.position.x(), 0.05, 1e-9);
  ProxyState s_out;
  s_out.position = Eigen::Vector3d(0.05, 0.001, 0.002);
  for (int k = 0; k < 5; ++k) proxy_step(w, sphere, Eigen::Vector3d(0.0, 0.001, 0.002), s_out);
  EXPECT_TRUE(s_out.in_contact);
  EXPECT_NEAR(s_out.position.x(), 0.022, 1e-5);
  // two-sided, the same sphere stays inside
  const HapticWorld both = world_with_mesh(make_box({0.02, 0.02, 0.02}), Material{});
  ProxyState s_both;
  s_both.position = Eigen::Vector3d::Zero();
  for (int k = 0; k < 5; ++k) proxy_step(both, sphere, {0.05, 0.001, 0.002}, s_both);
  EXPECT_LT(s_both.position.x(), 0.02);
}

}  // namespace
}  // namespace hapto::engine
