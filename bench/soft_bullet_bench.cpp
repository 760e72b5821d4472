// soft_bullet_bench.cpp: hapto's soft step side by side with Bullet 3.24's soft bodies, on
// the same tet mesh in the same run (issue 15, item 8).
//
// Three engines on one TetMesh (the same nodes, the same 4-node tets, the same lumped masses
// rho V / 4 per corner, the same fixed nodes, the same loads, the same 1 ms step):
//   hapto      SoftBody: co-rotated linear FEM, linearised backward Euler, block-Jacobi PCG
//              to 1e-6 (the default), Rayleigh damping alpha M + beta K;
//   deformable Bullet's btDeformableMultiBodyDynamicsWorld with btDeformableLinearElasticity-
//              Force (also co-rotated linear elasticity, from the same mu and lambda, the same
//              Rayleigh alpha and beta), implicit (backward Euler, one Newton iteration, its
//              CG as shipped, with the projection: 3.24's default Lagrange-multiplier solve
//              does not move the nodes in implicit mode): Bullet's best-suited solver for a
//              linear-elastic tet body;
//   links      the classic btSoftBody in a btSoftRigidDynamicsWorld: one link per tet edge,
//              solved by Bullet's position-based iterations. A link has no physical stiffness,
//              only kLST in [0, 1] and the iteration count, so both are calibrated on the
//              beam's cross-section: a bar of the same cells and material pulled along its
//              axis must stretch F L / (E A) (calibrate_links below).
//
// BM_SideBySideStep: the block of soft_bench.cpp (5 mm Kuhn cells, base fixed, gravity, a
// hand pressing its top at 5 Hz, E = 10 kPa, nu = 0.45), one step per iteration, for each
// engine, for hapto on the same cells as 10-node tets, and for Bullet's CG stopped at about
// hapto's tolerance; counters per element, products with the step matrix per step, and the
// hand's depth after 100 steps (the same instant for all).
// Run both under the build lock (BENCHMARKS.md, "Side by side with Bullet's soft bodies").
// BM_Beam: a cantilever (L/H = 10, E = 100 kPa, nu = 0.3, tip load F along -z spread over the
// end face as consistent nodal loads) against Euler-Bernoulli F L^3 / (3 E I): hapto's static
// solve_cantilever (tet4, tet10), and each engine stepped to rest (3 s at 1 ms, alpha = 20/s,
// near critical for the first bending mode), the links also tuned to the bending answer
// itself (to show what that costs them in tension). "tip" is the load's work-conjugate
// average of -u_z for all of them, as in solve_cantilever. One iteration each; deterministic.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <memory>
#include <set>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>
#include <BulletCollision/CollisionDispatch/btCollisionDispatcher.h>
#include <BulletDynamics/ConstraintSolver/btSequentialImpulseConstraintSolver.h>
#include <BulletSoftBody/btDeformableBodySolver.h>
#include <BulletSoftBody/btDeformableGravityForce.h>
#include <BulletSoftBody/btDeformableLinearElasticityForce.h>
#include <BulletSoftBody/btDeformableMultiBodyConstraintSolver.h>
#include <BulletSoftBody/btDeformableMultiBodyDynamicsWorld.h>
#include <BulletSoftBody/btSoftBody.h>
#include <BulletSoftBody/btSoftBodyRigidBodyCollisionConfiguration.h>
#include <BulletSoftBody/btSoftRigidDynamicsWorld.h>

#include "hapto/engine/soft/soft_body.hpp"
#include "hapto/engine/soft/soft_validation.hpp"
#include "hapto/engine/soft/tet_lattice.hpp"

namespace {

using hapto::engine::SoftBody;
using hapto::engine::SoftBodyDef;
using hapto::engine::TetMesh;

constexpr double kStep = 1e-3;  // the physics step of soft_bench.cpp and of the scenes
constexpr double kDensity = 1000.0;

// ---------------------------------------------------------------- the engines, one interface

struct Material {
  double youngs_pa, poisson, alpha_per_s, beta_s;
};

class Engine {
 public:
  virtual ~Engine() = default;
  Engine() = default;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;
  virtual void fix(const std::vector<bool>& fixed) = 0;  // before the first step
  virtual void set_load(std::size_t node, const Eigen::Vector3d& f) = 0;
  virtual void step() = 0;
  virtual Eigen::Vector3d position(std::size_t node) const = 0;
  virtual double max_speed() const = 0;
  virtual bool healthy() const { return true; }
};

std::vector<double> lumped_masses(const TetMesh& mesh) {  // rho V / 4 per corner (tet4)
  std::vector<double> m(mesh.node_count(), 0.0);
  for (std::size_t e = 0; e < mesh.element_count(); ++e)
    for (int a = 0; a < 4; ++a)
      m[mesh.element(e)[static_cast<std::size_t>(a)]] += 0.25 * kDensity * mesh.volume(e);
  return m;
}

class HaptoEngine final : public Engine {
 public:
  HaptoEngine(const TetMesh& mesh, const Material& m, const Eigen::Vector3d& gravity,
              hapto::engine::SoftSolver solver = hapto::engine::SoftSolver::pcg) {
    SoftBodyDef def;
    def.solver = solver;
    def.material.youngs_modulus_pa = m.youngs_pa;
    def.material.poisson_ratio = m.poisson;
    def.material.density_kg_m3 = kDensity;
    def.material.rayleigh_alpha_per_s = m.alpha_per_s;
    def.material.rayleigh_beta_s = m.beta_s;
    def.gravity_m_s2 = gravity;
    body_ = std::make_unique<SoftBody>(mesh, def);
  }
  void fix(const std::vector<bool>& fixed) override {
    std::vector<std::uint32_t> nodes;
    for (std::size_t i = 0; i < fixed.size(); ++i)
      if (fixed[i]) nodes.push_back(static_cast<std::uint32_t>(i));
    body_->fix_nodes(nodes);
  }
  void set_load(std::size_t node, const Eigen::Vector3d& f) override {
    body_->set_external_force(node, f);
  }
  void step() override { body_->step(kStep); }
  Eigen::Vector3d position(std::size_t node) const override { return body_->position(node); }
  double max_speed() const override {
    double v = 0.0;
    for (std::size_t i = 0; i < body_->mesh().node_count(); ++i)
      v = std::max(v, body_->velocities().segment<3>(3 * static_cast<Eigen::Index>(i)).norm());
    return v;
  }
  bool healthy() const override { return !body_->frozen(); }
  const SoftBody& body() const { return *body_; }

 private:
  std::unique_ptr<SoftBody> body_;
};

btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

// constant nodal forces in the deformable world (btSoftBody::addForce is not read by the
// deformable solver); it also counts the solver's products with the system matrix, since
// each one asks every force for its elastic differential once
class NodalLoadForce final : public btDeformableLagrangianForce {
 public:
  std::vector<btVector3> load;
  long products = 0;
  void addScaledForces(btScalar scale, TVStack& force) override { add(scale, force); }
  void addScaledExplicitForce(btScalar scale, TVStack& force) override { add(scale, force); }
  void addScaledDampingForce(btScalar, TVStack&) override {}
  void addScaledElasticForceDifferential(btScalar, const TVStack&, TVStack&) override {
    ++products;
  }
  void addScaledDampingForceDifferential(btScalar, const TVStack&, TVStack&) override {}
  void buildDampingForceDifferentialDiagonal(btScalar, TVStack&) override {}
  // the world merges forces of one type: this one must not meet a mouse-picking force
  btDeformableLagrangianForceType getForceType() override { return BT_MOUSE_PICKING_FORCE; }

 private:
  void add(btScalar scale, TVStack& force) {
    for (int i = 0; i < m_softBodies.size(); ++i) {
      btSoftBody* psb = m_softBodies[i];
      for (int j = 0; j < psb->m_nodes.size(); ++j) {
        const btSoftBody::Node& n = psb->m_nodes[j];
        if (n.m_im > 0) force[n.index] += scale * load[static_cast<std::size_t>(j)];
      }
    }
  }
};

// Bullet's deformable solver with its settings readable (as shipped: one Newton iteration,
// CG to r.z < eps min(1, b.z) or its iteration limit)
class DeformableSolver final : public btDeformableBodySolver {
 public:
  int newton_iterations() const { return m_maxNewtonIterations; }
  int krylov_max_iterations() const { return m_cg.m_maxIterations; }
  void set_cg_tolerance(double tolerance) { m_cg.setTolerance(tolerance); }
};

class BulletDeformableEngine final : public Engine {
 public:
  BulletDeformableEngine(const TetMesh& mesh, const Material& m, const Eigen::Vector3d& gravity)
      : mesh_(mesh), masses_(lumped_masses(mesh)) {
    dispatcher_ = std::make_unique<btCollisionDispatcher>(&config_);
    solver_ = std::make_unique<DeformableSolver>();
    constraints_ = std::make_unique<btDeformableMultiBodyConstraintSolver>();
    constraints_->setDeformableSolver(solver_.get());
    world_ = std::make_unique<btDeformableMultiBodyDynamicsWorld>(
        dispatcher_.get(), &broadphase_, constraints_.get(), &config_, solver_.get());
    world_->setGravity(bt(gravity));
    world_->getWorldInfo().m_gravity = bt(gravity);
    world_->getWorldInfo().m_sparsesdf.Initialize();
    // implicit, and the contact projection's CG: Bullet 3.24's implicit step with the
    // default Lagrange-multiplier solve (conjugate residuals) leaves every node where it is
    world_->setImplicit(true);
    world_->setUseProjection(true);
    solver_->setImplicit(true);
    solver_->m_useProjection = true;
    gravity_ = bt(gravity);
    mu_ = m.youngs_pa / (2.0 * (1.0 + m.poisson));
    lambda_ = m.youngs_pa * m.poisson / ((1.0 + m.poisson) * (1.0 - 2.0 * m.poisson));
    material_ = m;
    load_.load.assign(mesh.node_count(), btVector3(0, 0, 0));
  }
  ~BulletDeformableEngine() override {
    if (body_) world_->removeSoftBody(body_.get());
    body_.reset();  // before the world that holds its world info
    world_.reset();
  }
  void fix(const std::vector<bool>& fixed) override {
    std::vector<btVector3> x;
    x.reserve(mesh_.node_count());
    for (const auto& p : mesh_.nodes()) x.push_back(bt(p));
    std::vector<btScalar> mass = masses_;
    for (std::size_t i = 0; i < fixed.size(); ++i)
      if (fixed[i]) mass[i] = 0.0;
    body_ = std::make_unique<btSoftBody>(&world_->getWorldInfo(), static_cast<int>(x.size()),
                                         x.data(), mass.data());
    for (std::size_t e = 0; e < mesh_.element_count(); ++e) {
      const auto el = mesh_.element(e);
      body_->appendTetra(static_cast<int>(el[0]), static_cast<int>(el[1]), static_cast<int>(el[2]),
                         static_cast<int>(el[3]));
    }
    body_->initializeDmInverse();
    body_->m_tetraScratches.resize(body_->m_tetras.size());
    body_->m_tetraScratchesTn.resize(body_->m_tetras.size());
    body_->m_cfg.collisions = 0;
    body_->m_cfg.drag = 0;
    body_->m_sleepingThreshold = 0;
    body_->setActivationState(DISABLE_DEACTIVATION);
    world_->addSoftBody(body_.get());
    elastic_ = std::make_unique<btDeformableLinearElasticityForce>(
        mu_, lambda_, material_.alpha_per_s, material_.beta_s);
    world_->addForce(body_.get(), elastic_.get());
    if (gravity_.length2() > 0.0) {
      gravity_force_ = std::make_unique<btDeformableGravityForce>(gravity_);
      world_->addForce(body_.get(), gravity_force_.get());
    }
    world_->addForce(body_.get(), &load_);
  }
  void set_load(std::size_t node, const Eigen::Vector3d& f) override { load_.load[node] = bt(f); }
  void step() override { world_->stepSimulation(kStep, 0); }
  Eigen::Vector3d position(std::size_t node) const override {
    const btVector3& x = body_->m_nodes[static_cast<int>(node)].m_x;
    return {x.x(), x.y(), x.z()};
  }
  double max_speed() const override {
    double v = 0.0;
    for (int i = 0; i < body_->m_nodes.size(); ++i) v = std::max(v, body_->m_nodes[i].m_v.length());
    return v;
  }
  bool healthy() const override {
    for (int i = 0; i < body_->m_nodes.size(); ++i)
      if (!std::isfinite(body_->m_nodes[i].m_x.length2())) return false;
    return true;
  }
  long products() const { return load_.products; }
  void set_cg_tolerance(double tolerance) { solver_->set_cg_tolerance(tolerance); }
  const DeformableSolver& solver() const { return *solver_; }

 private:
  TetMesh mesh_;
  std::vector<double> masses_;
  Material material_{};
  double mu_ = 0.0, lambda_ = 0.0;
  btVector3 gravity_{0, 0, 0};
  btSoftBodyRigidBodyCollisionConfiguration config_;
  btDbvtBroadphase broadphase_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<DeformableSolver> solver_;
  std::unique_ptr<btDeformableMultiBodyConstraintSolver> constraints_;
  std::unique_ptr<btDeformableMultiBodyDynamicsWorld> world_;
  std::unique_ptr<btSoftBody> body_;
  std::unique_ptr<btDeformableLinearElasticityForce> elastic_;
  std::unique_ptr<btDeformableGravityForce> gravity_force_;
  NodalLoadForce load_;
};

struct LinkTuning {
  double klst = 1.0;    // btSoftBody::Material::m_kLST
  int iterations = 1;   // btSoftBody::Config::piterations
  double achieved = 0;  // the calibrated test's ratio to its target (1 when met)
  double other = 0;     // the other test's ratio (axial stretch, or bending tip, to its target)
};

class BulletLinksEngine final : public Engine {
 public:
  BulletLinksEngine(const TetMesh& mesh, const Material& m, const Eigen::Vector3d& gravity,
                    const LinkTuning& tuning)
      : mesh_(mesh), masses_(lumped_masses(mesh)), tuning_(tuning) {
    dispatcher_ = std::make_unique<btCollisionDispatcher>(&config_);
    world_ = std::make_unique<btSoftRigidDynamicsWorld>(dispatcher_.get(), &broadphase_,
                                                        &constraints_, &config_);
    world_->setGravity(bt(gravity));
    world_->getWorldInfo().m_gravity = bt(gravity);
    world_->getWorldInfo().m_sparsesdf.Initialize();
    // the classic body's only damping: v <- (1 - kDP) v each step, alpha = kDP / dt
    damping_ = std::min(1.0, m.alpha_per_s * kStep);
    load_.assign(mesh.node_count(), Eigen::Vector3d::Zero());
  }
  ~BulletLinksEngine() override {
    if (body_) world_->removeSoftBody(body_.get());
    body_.reset();
    world_.reset();
  }
  void fix(const std::vector<bool>& fixed) override {
    std::vector<btVector3> x;
    x.reserve(mesh_.node_count());
    for (const auto& p : mesh_.nodes()) x.push_back(bt(p));
    std::vector<btScalar> mass = masses_;
    for (std::size_t i = 0; i < fixed.size(); ++i)
      if (fixed[i]) mass[i] = 0.0;
    body_ = std::make_unique<btSoftBody>(&world_->getWorldInfo(), static_cast<int>(x.size()),
                                         x.data(), mass.data());
    body_->m_materials[0]->m_kLST = tuning_.klst;
    std::set<std::pair<std::uint32_t, std::uint32_t>> edges;  // each tet edge once
    for (std::size_t e = 0; e < mesh_.element_count(); ++e) {
      const auto el = mesh_.element(e);
      for (std::size_t a = 0; a < 4; ++a)
        for (std::size_t b = a + 1; b < 4; ++b)
          edges.emplace(std::min(el[a], el[b]), std::max(el[a], el[b]));
    }
    for (const auto& [a, b] : edges) body_->appendLink(static_cast<int>(a), static_cast<int>(b));
    body_->m_cfg.piterations = tuning_.iterations;
    body_->m_cfg.kDP = damping_;
    body_->m_cfg.collisions = 0;
    body_->setActivationState(DISABLE_DEACTIVATION);
    world_->addSoftBody(body_.get());
    links_ = edges.size();
  }
  void set_load(std::size_t node, const Eigen::Vector3d& f) override { load_[node] = f; }
  void step() override {
    for (std::size_t i = 0; i < load_.size(); ++i)  // the classic body clears its forces each step
      if (load_[i].squaredNorm() > 0.0) body_->addForce(bt(load_[i]), static_cast<int>(i));
    world_->stepSimulation(kStep, 0);
  }
  Eigen::Vector3d position(std::size_t node) const override {
    const btVector3& x = body_->m_nodes[static_cast<int>(node)].m_x;
    return {x.x(), x.y(), x.z()};
  }
  double max_speed() const override {
    double v = 0.0;
    for (int i = 0; i < body_->m_nodes.size(); ++i) v = std::max(v, body_->m_nodes[i].m_v.length());
    return v;
  }
  bool healthy() const override {
    for (int i = 0; i < body_->m_nodes.size(); ++i)
      if (!std::isfinite(body_->m_nodes[i].m_x.length2())) return false;
    return true;
  }
  std::size_t links() const { return links_; }

 private:
  TetMesh mesh_;
  std::vector<double> masses_;
  LinkTuning tuning_;
  double damping_ = 0.0;
  std::vector<Eigen::Vector3d> load_;
  std::size_t links_ = 0;
  btSoftBodyRigidBodyCollisionConfiguration config_;
  btDbvtBroadphase broadphase_;
  btSequentialImpulseConstraintSolver constraints_;
  std::unique_ptr<btCollisionDispatcher> dispatcher_;
  std::unique_ptr<btSoftRigidDynamicsWorld> world_;
  std::unique_ptr<btSoftBody> body_;
};

// ---------------------------------------------------------------- the cantilever

struct Beam {
  double length = 0.1, width = 0.01, height = 0.01;
  double youngs = 100e3, poisson = 0.3;
  double load = 2.5e-4;  // [N]: Euler-Bernoulli 1 mm, 1 % of L (small strain, as the theory)
  double euler_bernoulli() const {
    const double inertia = width * height * height * height / 12.0;
    return load * length * length * length / (3.0 * youngs * inertia);
  }
};

TetMesh beam_mesh(const Beam& beam, int cells_per_height, int nodes_per_element) {
  return hapto::engine::make_box_tets({0.0, -0.5 * beam.width, -0.5 * beam.height},
                                      {beam.length, 0.5 * beam.width, 0.5 * beam.height},
                                      beam.height / cells_per_height, nodes_per_element);
}

// the consistent nodal loads of a uniform traction on the faces at x = x_face (as
// solve_cantilever: a corner a third of each face's load for 4-node tets; for 10-node tets the
// corners nothing and the mid-edge nodes a third)
std::vector<Eigen::Vector3d> end_face_load(const TetMesh& mesh, const Eigen::Vector3d& total,
                                           double x_face, double face_area) {
  constexpr int kFaces[4][3] = {{1, 2, 3}, {0, 2, 3}, {0, 1, 3}, {0, 1, 2}};
  std::vector<Eigen::Vector3d> f(mesh.node_count(), Eigen::Vector3d::Zero());
  const auto& x = mesh.nodes();
  const double tol = 1e-9 * std::max(1.0, std::abs(x_face));
  const auto on = [&](std::uint32_t n) { return std::abs(x[n].x() - x_face) <= tol; };
  const auto mid = [](int i, int j) {
    for (int k = 0; k < 6; ++k)
      if ((hapto::engine::kTet10Edges[static_cast<std::size_t>(k)][0] == i &&
           hapto::engine::kTet10Edges[static_cast<std::size_t>(k)][1] == j) ||
          (hapto::engine::kTet10Edges[static_cast<std::size_t>(k)][0] == j &&
           hapto::engine::kTet10Edges[static_cast<std::size_t>(k)][1] == i))
        return 4 + k;
    return -1;
  };
  for (std::size_t e = 0; e < mesh.element_count(); ++e) {
    const auto el = mesh.element(e);
    for (const auto& face : kFaces) {
      const std::uint32_t a = el[static_cast<std::size_t>(face[0])],
                          b = el[static_cast<std::size_t>(face[1])],
                          c = el[static_cast<std::size_t>(face[2])];
      if (!on(a) || !on(b) || !on(c)) continue;
      const double area = 0.5 * (x[b] - x[a]).cross(x[c] - x[a]).norm();
      const Eigen::Vector3d share = total * (area / face_area) / 3.0;
      if (!mesh.quadratic()) {
        for (std::uint32_t n : {a, b, c}) f[n] += share;
      } else {
        for (int k = 0; k < 3; ++k)
          f[el[static_cast<std::size_t>(mid(face[k], face[(k + 1) % 3]))]] += share;
      }
    }
  }
  return f;
}

struct Settled {
  double displacement = 0.0;  // the load's work-conjugate average of u along the load
  double speed = 0.0;         // the fastest node at the end
  int steps = 0;
  bool healthy = true;
};

// clamp x = 0, load the end face with `total`, step to rest; seconds of simulated time
Settled settle(Engine& engine, const TetMesh& mesh, const Beam& beam, const Eigen::Vector3d& total,
               double seconds) {
  std::vector<bool> fixed(mesh.node_count());
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    fixed[i] = std::abs(mesh.nodes()[i].x()) <= 1e-9 * beam.length;
  engine.fix(fixed);
  const auto f = end_face_load(mesh, total, beam.length, beam.width * beam.height);
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    if (f[i].squaredNorm() > 0.0) engine.set_load(i, f[i]);
  Settled s;
  s.steps = static_cast<int>(std::lround(seconds / kStep));
  for (int k = 0; k < s.steps && engine.healthy(); ++k) engine.step();
  s.healthy = engine.healthy();
  double work = 0.0;
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    work += f[i].dot(engine.position(i) - mesh.nodes()[i]);
  s.displacement = work / total.norm();
  s.speed = engine.max_speed();
  return s;
}

// the ratio of the settled links to the target: a bar of the beam's cells and material
// pulled along its axis against F L / (E A) (axial), or the cantilever against
// Euler-Bernoulli (bending)
double link_ratio(const Beam& beam, const TetMesh& mesh, const Material& m, double klst,
                  int iterations, bool bending) {
  Material settled = m;
  // the axial mode (~1.6 kHz at 100 kPa) settles well within 1 s at 50/s; bending as BM_Beam
  settled.alpha_per_s = bending ? 20.0 : 50.0;
  BulletLinksEngine links(mesh, settled, Eigen::Vector3d::Zero(), {klst, iterations, 0.0, 0.0});
  if (bending)
    return settle(links, mesh, beam, Eigen::Vector3d(0, 0, -beam.load), 3.0).displacement /
           beam.euler_bernoulli();
  const double pull = 1e-3 * m.youngs_pa * beam.width * beam.height;  // strain 1e-3
  const double target = pull * beam.length / (m.youngs_pa * beam.width * beam.height);
  return settle(links, mesh, beam, Eigen::Vector3d(pull, 0, 0), 1.0).displacement / target;
}

// kLST and the iteration count for which the links meet one target (axial: the bar stretches
// F L / (E A); bending: the cantilever's tip meets Euler-Bernoulli): the fewest iterations
// (1, 2, 4, ...) at which kLST = 1 is stiff enough, then kLST by bisection on its logarithm.
// `other` is the other test's ratio at that tuning.
LinkTuning calibrate_links(const Beam& beam, int cells_per_height, const Material& m,
                           bool bending = false) {
  static std::map<std::tuple<int, double, bool>, LinkTuning> cache;
  const auto key = std::make_tuple(cells_per_height, m.youngs_pa, bending);
  if (const auto it = cache.find(key); it != cache.end()) return it->second;
  const TetMesh mesh = beam_mesh(beam, cells_per_height, TetMesh::kLinear);
  const auto ratio = [&](double klst, int iterations) {
    return link_ratio(beam, mesh, m, klst, iterations, bending);
  };
  LinkTuning t;
  for (t.iterations = 1; t.iterations < 256 && ratio(1.0, t.iterations) > 1.0; t.iterations *= 2) {
  }
  double lo = std::log(1e-4), hi = 0.0;  // ratio(lo) > 1 >= ratio(hi)
  for (int k = 0; k < 24; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ratio(std::exp(mid), t.iterations) > 1.0 ? lo : hi) = mid;
  }
  t.klst = std::exp(hi);
  t.achieved = ratio(t.klst, t.iterations);
  t.other = link_ratio(beam, mesh, m, t.klst, t.iterations, !bending);
  cache[key] = t;
  return t;
}

// ---------------------------------------------------------------- the block, one step

constexpr int kCells[2][3] = {{12, 4, 4}, {20, 9, 9}};  // as soft_bench.cpp: ~1k and ~10k tets
constexpr double kSpacing = 0.005;

std::vector<double> lines(int cells) {
  std::vector<double> v(static_cast<std::size_t>(cells) + 1);
  for (int i = 0; i <= cells; ++i) v[static_cast<std::size_t>(i)] = i * kSpacing;
  return v;
}

// hapto on the mesh; hapto on the same cells as 10-node tets (its accurate element); Bullet's
// deformable world as shipped (CG to r.z < eps min(1, b.z)), and with the CG stopped at
// r.z < 1e-12 b.z (about hapto's |r| <= 1e-6 |b|); Bullet's links
enum Kind : int { kHapto = 0, kHaptoTet10 = 1, kDeformable = 2, kDeformableTol = 3, kLinks = 4 };

void BM_SideBySideStep(benchmark::State& state) {
  const int* cells = kCells[state.range(0)];
  const auto kind = static_cast<Kind>(state.range(1));
  const TetMesh tet4 =
      hapto::engine::make_grid_tets(lines(cells[0]), lines(cells[1]), lines(cells[2]));
  const TetMesh mesh = kind == kHaptoTet10 ? tet4.to_quadratic() : tet4;
  const Material material{10e3, 0.45, 1.0, 0.01};  // soft_bench's tissue: alpha 1/s, beta 0.01 s
  const Eigen::Vector3d gravity(0, 0, -9.81);
  std::unique_ptr<Engine> engine;
  LinkTuning tuning;
  if (kind == kHapto || kind == kHaptoTet10)
    engine = std::make_unique<HaptoEngine>(mesh, material, gravity);
  if (kind == kDeformable || kind == kDeformableTol) {
    auto bullet = std::make_unique<BulletDeformableEngine>(mesh, material, gravity);
    if (kind == kDeformableTol) bullet->set_cg_tolerance(1e-12);
    engine = std::move(bullet);
  }
  if (kind == kLinks) {
    // calibrated on a 5 mm-cell bar of the block's material (the beam's cross-section, 2 cells)
    Beam bar;
    bar.youngs = material.youngs_pa;
    tuning = calibrate_links(bar, 2, material);
    engine = std::make_unique<BulletLinksEngine>(mesh, material, gravity, tuning);
  }
  std::vector<bool> fixed(mesh.node_count());
  for (std::size_t i = 0; i < mesh.node_count(); ++i) fixed[i] = mesh.nodes()[i].z() <= 1e-9;
  engine->fix(fixed);
  const double top = cells[2] * kSpacing;
  const Eigen::Vector3d centre(0.5 * cells[0] * kSpacing, 0.5 * cells[1] * kSpacing, top);
  std::vector<std::size_t> pressed;
  for (std::size_t i = 0; i < mesh.node_count(); ++i)
    if ((mesh.nodes()[i] - centre).norm() < 2.5 * kSpacing) pressed.push_back(i);
  long step = 0;
  const auto press = [&] {
    const double t = static_cast<double>(step++) * kStep;
    const double f = -0.2 * (1.0 + std::sin(2.0 * 3.14159265358979 * 5.0 * t));
    for (std::size_t i : pressed)
      engine->set_load(i, Eigen::Vector3d(0, 0, f / static_cast<double>(pressed.size())));
  };
  // 100 steps from rest before the timing (half a press): every engine is then at the same
  // instant, and the hand's depth there compares them (press_mm)
  for (int k = 0; k < 100; ++k) {
    press();
    engine->step();
  }
  double press_depth = 0.0;
  for (std::size_t i : pressed) press_depth += mesh.nodes()[i].z() - engine->position(i).z();
  press_depth /= static_cast<double>(pressed.size());
  auto* deformable = dynamic_cast<BulletDeformableEngine*>(engine.get());
  auto* hapto = dynamic_cast<HaptoEngine*>(engine.get());
  const long products0 = deformable ? deformable->products() : 0;
  double iterations = 0.0;
  for (auto _ : state) {
    press();
    engine->step();
    if (hapto) iterations += hapto->body().last_pcg_iterations();
  }
  if (!engine->healthy()) state.SkipWithError("the body froze or went non-finite");
  const auto n = static_cast<double>(state.iterations());
  const auto elements = static_cast<double>(mesh.element_count());
  state.counters["elements"] = elements;
  state.counters["nodes"] = static_cast<double>(mesh.node_count());
  // time per element and step: seconds, printed with an SI prefix (u = microseconds)
  state.counters["per_element"] = benchmark::Counter(
      elements, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  // products with the step's matrix per step: hapto's PCG iterations, Bullet's CG products
  if (hapto) state.counters["products"] = iterations / n;
  if (deformable) {
    state.counters["products"] = static_cast<double>(deformable->products() - products0) / n;
    state.counters["newton"] = deformable->solver().newton_iterations();
    state.counters["cg_max"] = deformable->solver().krylov_max_iterations();
  }
  if (kind == kLinks) {
    state.counters["kLST"] = tuning.klst;
    state.counters["piterations"] = tuning.iterations;
    state.counters["links"] =
        static_cast<double>(dynamic_cast<BulletLinksEngine&>(*engine).links());
  }
  state.counters["press_mm"] = 1e3 * press_depth;  // the hand's depth after 0.1 s
}
BENCHMARK(BM_SideBySideStep)
    ->ArgsProduct({{0, 1}, {kHapto, kHaptoTet10, kDeformable, kDeformableTol, kLinks}})
    ->ArgNames({"size", "engine"})
    ->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- the beam's deflection

// kLinksSettled: links tuned to the axial stiffness; kLinksBendingTuned: tuned to the answer
// itself (what links can do at best in bending, and what that costs them axially)
enum BeamModel : int {
  kStatic = 0,
  kHaptoSettled = 1,
  kDeformableSettled = 2,
  kLinksSettled = 3,
  kLinksBendingTuned = 4
};

void BM_Beam(benchmark::State& state) {
  const auto model = static_cast<BeamModel>(state.range(0));
  const int nodes_per_element = static_cast<int>(state.range(1));
  const int cells_per_height = static_cast<int>(state.range(2));
  const Beam beam;
  const Material material{beam.youngs, beam.poisson, 20.0, 0.01};  // alpha ~ 2 omega_1
  const Eigen::Vector3d total(0, 0, -beam.load);
  double tip = 0.0, speed = 0.0;
  std::size_t elements = 0, nodes = 0;
  LinkTuning tuning;
  for (auto _ : state) {
    if (model == kStatic) {
      hapto::engine::BeamDef def;
      def.length_m = beam.length;
      def.width_m = beam.width;
      def.height_m = beam.height;
      def.youngs_modulus_pa = beam.youngs;
      def.poisson_ratio = beam.poisson;
      def.load_n = beam.load;
      def.resolution_m = beam.height / cells_per_height;
      def.nodes_per_element = nodes_per_element;
      const auto r = hapto::engine::solve_cantilever(def);
      tip = r.tip_deflection_m;
      elements = r.elements;
      nodes = r.nodes;
      continue;
    }
    const TetMesh mesh = beam_mesh(beam, cells_per_height, nodes_per_element);
    elements = mesh.element_count();
    nodes = mesh.node_count();
    std::unique_ptr<Engine> engine;
    // the factorization: the same step as the PCG's, and the same rest state, in less time
    if (model == kHaptoSettled)
      engine = std::make_unique<HaptoEngine>(mesh, material, Eigen::Vector3d::Zero(),
                                             hapto::engine::SoftSolver::direct);
    if (model == kDeformableSettled)
      engine = std::make_unique<BulletDeformableEngine>(mesh, material, Eigen::Vector3d::Zero());
    if (model == kLinksSettled || model == kLinksBendingTuned) {
      tuning = calibrate_links(beam, cells_per_height, material, model == kLinksBendingTuned);
      engine = std::make_unique<BulletLinksEngine>(mesh, material, Eigen::Vector3d::Zero(), tuning);
    }
    const Settled s = settle(*engine, mesh, beam, total, 3.0);
    if (!s.healthy) state.SkipWithError("the beam froze or went non-finite");
    tip = s.displacement;
    speed = s.speed;
  }
  const double eb = beam.euler_bernoulli();
  state.counters["elements"] = static_cast<double>(elements);
  state.counters["nodes"] = static_cast<double>(nodes);
  state.counters["tip_mm"] = 1e3 * tip;
  state.counters["eb_mm"] = 1e3 * eb;
  state.counters["error_pct"] = 100.0 * (tip - eb) / eb;
  if (model != kStatic) state.counters["end_speed_mm_s"] = 1e3 * speed;
  if (model == kLinksSettled || model == kLinksBendingTuned) {
    state.counters["kLST"] = tuning.klst;
    state.counters["piterations"] = tuning.iterations;
    // the bar's stretch over F L / (E A) at this tuning (1: the axial stiffness is E's)
    state.counters["axial_ratio"] = model == kLinksSettled ? tuning.achieved : tuning.other;
  }
}
// (model, nodes per element, cells per H); Bullet's solvers take 4-node tets only
BENCHMARK(BM_Beam)
    ->Args({kStatic, 4, 2})
    ->Args({kStatic, 4, 4})
    ->Args({kStatic, 10, 2})
    ->Args({kHaptoSettled, 4, 2})
    ->Args({kHaptoSettled, 4, 4})
    ->Args({kHaptoSettled, 10, 2})
    ->Args({kDeformableSettled, 4, 2})
    ->Args({kDeformableSettled, 4, 4})
    ->Args({kLinksSettled, 4, 2})
    ->Args({kLinksSettled, 4, 4})
    ->Args({kLinksBendingTuned, 4, 2})
    ->Args({kLinksBendingTuned, 4, 4})
    ->ArgNames({"model", "npe", "cells_per_H"})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
