// physics_world.cpp: the scene in Bullet (double precision), fixed steps, impulses in.
#include "hapto/engine/runtime/physics_world.hpp"

#include <btBulletDynamicsCommon.h>

#include <algorithm>
#include <stdexcept>

#include "hapto/engine/geometry/mass_properties.hpp"

namespace hapto::engine {

namespace {

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }

btTransform bt(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d& R = X.linear();
  const btMatrix3x3 B(R(0, 0), R(0, 1), R(0, 2), R(1, 0), R(1, 1), R(1, 2), R(2, 0), R(2, 1),
                      R(2, 2));
  return btTransform(B, bt(Eigen::Vector3d(X.translation())));
}

Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& B = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = B[r][c];
  X.translation() = eig(T.getOrigin());
  return X;
}

// margins follow the object's size (Bullet's 4 cm default is for metre-sized things)
double margin_for(double smallest_dimension) {
  return std::clamp(0.05 * smallest_dimension, 1e-5, 0.04);
}

// the connected parts of a mesh (by shared vertices), as vertex index lists
std::vector<std::vector<std::uint32_t>> connected_parts(const TriangleMesh& mesh) {
  std::vector<std::uint32_t> parent(mesh.vertices.size());
  for (std::uint32_t i = 0; i < parent.size(); ++i) parent[i] = i;
  auto find = [&](std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : mesh.triangles) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  std::vector<int> part_of(mesh.vertices.size(), -1);
  std::vector<std::vector<std::uint32_t>> parts;
  for (std::uint32_t v = 0; v < parent.size(); ++v) {
    const std::uint32_t r = find(v);
    if (part_of[r] < 0) {
      part_of[r] = static_cast<int>(parts.size());
      parts.emplace_back();
    }
    parts[static_cast<std::size_t>(part_of[r])].push_back(v);
  }
  return parts;
}

}  // namespace

struct PhysicsWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btSequentialImpulseConstraintSolver solver;
  btDiscreteDynamicsWorld world{&dispatcher, &broadphase, &solver, &config};
  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btTriangleMesh>> triangle_meshes;
  std::vector<std::unique_ptr<btDefaultMotionState>> motion_states;
  std::vector<std::unique_ptr<btRigidBody>> statics;
  std::vector<std::unique_ptr<btRigidBody>> dynamic;  // per body
  std::vector<Eigen::Vector3d> applied_linear, applied_angular;

  ~Impl() {
    for (auto& b : dynamic) world.removeRigidBody(b.get());
    for (auto& b : statics) world.removeRigidBody(b.get());
  }

  btCollisionShape* keep(btCollisionShape* s) {
    shapes.emplace_back(s);
    return s;
  }

  btRigidBody* add_body(btCollisionShape* shape, const Eigen::Isometry3d& X_WB, double mass,
                        const Eigen::Vector3d& inertia, const PhysicsDef& def) {
    motion_states.emplace_back(std::make_unique<btDefaultMotionState>(bt(X_WB)));
    btRigidBody::btRigidBodyConstructionInfo ci(mass, motion_states.back().get(), shape,
                                                bt(inertia));
    ci.m_friction = def.friction;
    ci.m_restitution = def.restitution;
    ci.m_linearDamping = def.linear_damping;
    ci.m_angularDamping = def.angular_damping;
    auto body = std::make_unique<btRigidBody>(ci);
    btRigidBody* raw = body.get();
    world.addRigidBody(raw);
    if (mass > 0.0) {
      // the hand may push a resting body at any tick: bodies never fall asleep
      raw->setActivationState(DISABLE_DEACTIVATION);
      dynamic.push_back(std::move(body));
    } else {
      statics.push_back(std::move(body));
    }
    return raw;
  }
};

PhysicsWorld::PhysicsWorld(const SceneModel& scene, PhysicsDef def)
    : impl_(std::make_unique<Impl>()), def_(def) {
  if (!(def_.step_s > 0.0 && def_.step_s <= 0.1)) {
    throw std::invalid_argument("PhysicsDef.step_s must be within (0, 0.1] s");
  }
  Impl& I = *impl_;
  I.world.setGravity(bt(def_.gravity));
  I.world.getSolverInfo().m_numIterations = def_.solver_iterations;
  const SceneDef& sd = scene.def;
  for (std::size_t i = 0; i < sd.objects.size(); ++i) {
    const ObjectDef& obj = sd.objects[i];
    const SceneObjectInfo& info = scene.objects[i];
    const bool dynamic = obj.body.dynamic;
    // the object's geometry in its own frame, and its mass properties
    TriangleMesh mesh;
    MassProperties mp;
    if (obj.source != ObjectDef::Source::primitive) {
      if (info.world_index >= 0) {
        mesh = scene.haptic_model->mesh(info.world_index).bvh->mesh();
      } else {
        mesh = object_mesh(sd, obj, nullptr);
      }
      if (dynamic) mp = mesh_mass_properties(mesh, obj.body.mass_kg, obj.body.density_kg_m3);
    } else if (dynamic) {
      mp = primitive_mass_properties(obj.primitive, obj.body.mass_kg, obj.body.density_kg_m3);
    }
    const Eigen::Isometry3d X_BO = mp.X_OB.inverse();
    // the collision shape, in the body frame (dynamic) or the object frame (static)
    btCollisionShape* shape = nullptr;
    std::string shape_name;
    if (obj.source == ObjectDef::Source::primitive) {
      const PrimitiveDef& p = obj.primitive;
      switch (p.kind) {
        case ShapeKind::sphere:
          shape = I.keep(new btSphereShape(p.radius));
          shape_name = "sphere";
          break;
        case ShapeKind::box:
          shape = I.keep(new btBoxShape(bt(p.half_extent)));
          shape->setMargin(margin_for(2.0 * p.half_extent.minCoeff()));
          shape_name = "box";
          break;
        case ShapeKind::capsule:
          shape = I.keep(new btCapsuleShapeZ(p.radius, 2.0 * p.half_length));
          shape_name = "capsule";
          break;
        case ShapeKind::plane:
          shape = I.keep(new btStaticPlaneShape(btVector3(0, 0, 1), 0));
          shape_name = "plane";
          break;
      }
    } else if (!dynamic) {
      // a static triangle mesh
      auto tm = std::make_unique<btTriangleMesh>(true, false);
      for (const auto& t : mesh.triangles) {
        tm->addTriangle(bt(Eigen::Vector3d(mesh.vertices[t[0]].cast<double>())),
                        bt(Eigen::Vector3d(mesh.vertices[t[1]].cast<double>())),
                        bt(Eigen::Vector3d(mesh.vertices[t[2]].cast<double>())), false);
      }
      shape = I.keep(new btBvhTriangleMeshShape(tm.get(), true));
      shape->setMargin(margin_for(0.01 * mesh.scale()));
      I.triangle_meshes.push_back(std::move(tm));
      shape_name = "static_mesh";
    } else {
      // dynamic meshes: one convex hull, or a compound of the hulls of its connected parts
      // (compile_scene warns about any other shape asked for)
      const std::string wanted = dynamic_mesh_shape(obj.body);
      auto hull_of = [&](const std::vector<std::uint32_t>& ids) {
        auto* hull = new btConvexHullShape();
        for (std::uint32_t v : ids) {
          hull->addPoint(bt(Eigen::Vector3d(X_BO * mesh.vertices[v].cast<double>())), false);
        }
        hull->recalcLocalAabb();
        hull->optimizeConvexHull();
        hull->setMargin(margin_for(0.02 * mesh.scale()));
        return hull;
      };
      if (wanted == "compound") {
        auto* compound = new btCompoundShape();
        I.keep(compound);
        for (const auto& part : connected_parts(mesh)) {
          if (part.size() < 4) continue;
          compound->addChildShape(btTransform::getIdentity(), I.keep(hull_of(part)));
        }
        shape = compound;
      } else {
        std::vector<std::uint32_t> all(mesh.vertices.size());
        for (std::uint32_t v = 0; v < all.size(); ++v) all[v] = v;
        shape = I.keep(hull_of(all));
      }
      shape_name = wanted;
    }
    if (!dynamic) {
      I.add_body(shape, obj.X_WO, 0.0, Eigen::Vector3d::Zero(), def_);
      continue;
    }
    // a dynamic body: frame at the centre of mass, on the principal axes
    PhysicsBodyInfo b;
    b.name = obj.name;
    b.scene_object = static_cast<int>(i);
    b.world_object = info.world_index;
    b.shape = shape_name;
    b.mass_kg = mp.mass_kg;
    b.inertia_B = mp.inertia_B;
    b.X_BO = X_BO;
    I.add_body(shape, obj.X_WO * mp.X_OB, mp.mass_kg, mp.inertia_B, def_);
    bodies_.push_back(b);
  }
  // walls: static planes
  for (const WallDef& w : sd.walls) {
    const Eigen::Vector3d n = w.normal.normalized();
    btCollisionShape* plane = I.keep(new btStaticPlaneShape(bt(n), n.dot(w.point)));
    I.add_body(plane, Eigen::Isometry3d::Identity(), 0.0, Eigen::Vector3d::Zero(), def_);
  }
  I.applied_linear.assign(bodies_.size(), Eigen::Vector3d::Zero());
  I.applied_angular.assign(bodies_.size(), Eigen::Vector3d::Zero());
}

PhysicsWorld::~PhysicsWorld() = default;

std::vector<HapticBodyLink> PhysicsWorld::haptic_links() const {
  std::vector<HapticBodyLink> links;
  for (std::size_t b = 0; b < bodies_.size() && b < static_cast<std::size_t>(kMaxHapticBodies);
       ++b) {
    links.push_back(
        {bodies_[b].world_object, bodies_[b].X_BO, bodies_[b].mass_kg, bodies_[b].inertia_B});
  }
  return links;
}

void PhysicsWorld::step(const BodyImpulses* impulses) noexcept {
  Impl& I = *impl_;
  // what the hand gave each body since the last step
  if (impulses) {
    const int n = std::min<int>(impulses->count, static_cast<int>(I.dynamic.size()));
    for (int b = 0; b < n; ++b) {
      const auto i = static_cast<std::size_t>(b);
      const Eigen::Vector3d dP = impulses->linear[i] - I.applied_linear[i];
      const Eigen::Vector3d dL = impulses->angular[i] - I.applied_angular[i];
      I.applied_linear[i] = impulses->linear[i];
      I.applied_angular[i] = impulses->angular[i];
      if (dP.allFinite() && dL.allFinite()) {
        I.dynamic[i]->applyCentralImpulse(bt(dP));
        I.dynamic[i]->applyTorqueImpulse(bt(dL));
      }
    }
  }
  // one fixed step (maxSubSteps = 0: exactly step_s, no interpolation)
  I.world.stepSimulation(def_.step_s, 0);
  t_ += def_.step_s;
  ++steps_;
}

BodyPose PhysicsWorld::pose(int body) const noexcept {
  const btRigidBody& b = *impl_->dynamic[static_cast<std::size_t>(body)];
  BodyPose p;
  p.X_WB = eig(b.getWorldTransform());
  p.v_WB = eig(b.getLinearVelocity());
  p.w_WB = eig(b.getAngularVelocity());
  return p;
}

void PhysicsWorld::write_poses(BodyPoses& out) const noexcept {
  out.step = steps_;
  out.t = t_;
  out.count = std::min<int>(static_cast<int>(bodies_.size()), kMaxHapticBodies);
  for (int b = 0; b < out.count; ++b) out.body[static_cast<std::size_t>(b)] = pose(b);
}

double PhysicsWorld::energy(int body) const noexcept {
  const BodyPose p = pose(body);
  const PhysicsBodyInfo& info = bodies_[static_cast<std::size_t>(body)];
  const Eigen::Vector3d w_B = p.X_WB.linear().transpose() * p.w_WB;
  const double kinetic =
      0.5 * info.mass_kg * p.v_WB.squaredNorm() + 0.5 * w_B.dot(info.inertia_B.cwiseProduct(w_B));
  const double potential = -info.mass_kg * def_.gravity.dot(p.X_WB.translation());
  return kinetic + potential;
}

void PhysicsWorld::set_velocity(int body, const Eigen::Vector3d& v_W,
                                const Eigen::Vector3d& w_W) noexcept {
  btRigidBody& b = *impl_->dynamic[static_cast<std::size_t>(body)];
  b.setLinearVelocity(bt(v_W));
  b.setAngularVelocity(bt(w_W));
}

}  // namespace hapto::engine
