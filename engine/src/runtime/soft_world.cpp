// soft_world.cpp: the soft bodies' steps and the hand's reaction on them.
#include "hapto/engine/runtime/soft_world.hpp"

#include <chrono>
#include <cmath>
#include <limits>

namespace hapto::engine {

namespace {

// the contact point is on a body's rest surface when a node is within this many cells
constexpr double kTouchCells = 1.0;
// the hand's force is spread over the free nodes within this many cells of the contact
constexpr double kSpreadCells = 1.5;

}  // namespace

SoftWorld::SoftWorld(const SceneModel& scene) : step_time_(std::make_unique<DurationHistogram>()) {
  for (const auto& m : scene.soft) {
    Body b;
    b.model = m;
    b.body = make_soft_body(*m);
    b.node_f.assign(m->mesh.node_count(), Eigen::Vector3d::Zero());
    bodies_.push_back(std::move(b));
  }
}

SoftWorld::~SoftWorld() = default;

void SoftWorld::clear_hands() noexcept {
  for (Body& b : bodies_) {
    for (std::uint32_t n : b.loaded) {
      b.body->set_external_force(n, Eigen::Vector3d::Zero());
      b.node_f[n].setZero();
    }
    b.loaded.clear();
    b.hand_f.setZero();
  }
}

void SoftWorld::add_hand(const HapticState& hand) noexcept {
  // the body whose rest nodes are nearest the proxy, if one is within a cell
  if (!hand.in_contact || !hand.proxy_W.allFinite() || !hand.force_W.allFinite()) return;
  Body* touched = nullptr;
  double best = std::numeric_limits<double>::infinity();
  for (Body& b : bodies_) {
    for (const Eigen::Vector3d& p : b.model->mesh.nodes()) {
      const double d = (p - hand.proxy_W).norm();
      if (d < best && d <= kTouchCells * b.model->node_spacing_m) {
        best = d;
        touched = &b;
      }
    }
  }
  if (!touched) return;
  // weights falling linearly to zero at the spread radius, over the free nodes
  Body& b = *touched;
  const SoftObjectModel& m = *b.model;
  const double r = kSpreadCells * m.node_spacing_m;
  double sum = 0.0;
  for (std::size_t n = 0; n < m.mesh.node_count(); ++n) {
    const double d = (m.mesh.nodes()[n] - hand.proxy_W).norm();
    if (d < r && !b.body->is_fixed(n)) sum += 1.0 - d / r;
  }
  if (sum <= 0.0) return;
  const Eigen::Vector3d f = -hand.force_W;  // the reaction: what the hand pushes the body with
  b.hand_f += f;
  for (std::size_t n = 0; n < m.mesh.node_count(); ++n) {
    const double d = (m.mesh.nodes()[n] - hand.proxy_W).norm();
    if (d >= r || b.body->is_fixed(n)) continue;
    if (b.node_f[n].isZero(0.0)) b.loaded.push_back(static_cast<std::uint32_t>(n));
    b.node_f[n] += ((1.0 - d / r) / sum) * f;
    b.body->set_external_force(n, b.node_f[n]);
  }
}

void SoftWorld::step(const HapticState& hand) noexcept { step(&hand, 1); }

void SoftWorld::step(const HapticState* hands, std::size_t count) noexcept {
  ++steps_;
  bool applied = false;
  for (Body& b : bodies_) {
    const SoftObjectModel& m = *b.model;
    if (steps_ % static_cast<std::uint64_t>(m.physics_steps_per_step) != 0) continue;
    if (!applied) {  // every hand's reaction, added where two press one body
      clear_hands();
      for (std::size_t i = 0; i < count; ++i) add_hand(hands[i]);
      applied = true;
    }
    if (b.body->frozen()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    b.body->step(m.step_s);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step_time_->record(s);
    step_ms_max_ = std::max(step_ms_max_, 1e3 * s);
  }
}

std::vector<Eigen::Vector3d> SoftWorld::surface_W(std::size_t i) const {
  const Body& b = bodies_[i];
  const SoftObjectModel& m = *b.model;
  const Eigen::VectorXd& x = b.body->positions();
  std::vector<Eigen::Vector3d> nodes(m.mesh.node_count());
  const bool finite = x.allFinite();  // a SoftBody keeps it so; checked all the same
  for (std::size_t n = 0; n < nodes.size(); ++n) {
    nodes[n] = finite ? Eigen::Vector3d(x.segment<3>(3 * static_cast<Eigen::Index>(n)))
                      : m.mesh.nodes()[n];
  }
  return embedded_positions(m.mesh, m.embedding, nodes);
}

double SoftWorld::max_displacement_m(std::size_t i) const noexcept {
  const Body& b = bodies_[i];
  double best = 0.0;
  for (std::size_t n = 0; n < b.model->mesh.node_count(); ++n) {
    best = std::max(best, (b.body->position(n) - b.model->mesh.nodes()[n]).norm());
  }
  return best;
}

std::uint64_t SoftWorld::faults() const noexcept {
  std::uint64_t n = 0;
  for (const Body& b : bodies_) n += b.body->faults();
  return n;
}

int SoftWorld::frozen() const noexcept {
  int n = 0;
  for (const Body& b : bodies_) n += b.body->frozen() ? 1 : 0;
  return n;
}

}  // namespace hapto::engine
