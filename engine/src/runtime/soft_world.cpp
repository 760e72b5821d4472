// soft_world.cpp: the soft bodies' steps and the hand's reaction on them.
#include "hapto/engine/runtime/soft_world.hpp"

#include <chrono>
#include <cmath>
#include <limits>

#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/geometry/triangle_mesh.hpp"

namespace hapto::engine {

namespace {

// the hand's force is spread over the free nodes within this many cells of the contact
constexpr double kSpreadCells = 1.5;

}  // namespace

SoftWorld::SoftWorld(const SceneModel& scene) : step_time_(std::make_unique<DurationHistogram>()) {
  for (const auto& m : scene.soft) {
    Body b;
    b.model = m;
    b.body = make_soft_body(*m);
    b.world_object = scene.objects[static_cast<std::size_t>(m->scene_object)].world_index;
    b.node_f.assign(m->mesh.node_count(), Eigen::Vector3d::Zero());
    for (Eigen::VectorXd& load : b.loads)
      load = Eigen::VectorXd::Zero(3 * static_cast<Eigen::Index>(m->mesh.node_count()));
    bodies_.push_back(std::move(b));
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    b.surface = surface_W(i);
    b.near = std::make_unique<MeshBvh>(surface_mesh(b), MeshBvhDef{true});
  }
}

TriangleMesh SoftWorld::surface_mesh(const Body& b) {
  TriangleMesh m = b.model->surface;
  for (std::size_t v = 0; v < m.vertices.size(); ++v) m.vertices[v] = b.surface[v].cast<float>();
  if (m.vertex_normals.empty()) compute_vertex_normals(m);
  return m;
}

SoftWorld::~SoftWorld() = default;

void SoftWorld::add_channels(HapticExchange& exchange) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    const Body& b = bodies_[i];
    if (b.world_object < 0) continue;  // not felt
    auto channel = std::make_unique<SoftSurfaceChannel>();
    channel->world_object = b.world_object;
    channel->body = static_cast<int>(i);
    const TriangleMesh rest = surface_mesh(b);
    channel->surfaces.for_each_slot([&](SoftSurfaceSlot& slot) {
      slot.bvh = std::make_unique<MeshBvh>(rest, MeshBvhDef{true});
    });
    channel->surfaces.publish();  // the rest surface, from the first tick
    exchange.soft.push_back(std::move(channel));
  }
}

void SoftWorld::clear_hands() noexcept {
  for (Body& b : bodies_) {
    for (std::uint32_t n : b.loaded) {
      b.body->set_external_force(n, Eigen::Vector3d::Zero());
      b.node_f[n].setZero();
    }
    b.loaded.clear();
    b.hand_f.setZero();
    for (HandLoad& h : b.hands) {
      h.nodes.clear();
      h.weights.clear();
      h.point_nodes.clear();
      h.point_weights.clear();
      h.force_on_hand.setZero();
    }
  }
}

void SoftWorld::add_hand(std::size_t index, const HapticState& hand) noexcept {
  if (!hand.proxy_W.allFinite() || !hand.force_W.allFinite() || index >= kMaxHands) return;
  for (Body& b : bodies_) {
    if (b.world_object < 0 || b.body->frozen()) continue;
    // the contact on the body the hand touches; on one it is near, the point it would
    // touch (a model ready for the first contact, without a load)
    const bool touching = hand.in_contact && hand.contact_object == b.world_object &&
                          hand.contact_point_W.allFinite();
    Eigen::Vector3d p = hand.contact_point_W;
    std::uint32_t triangle = hand.contact_triangle;
    if (!touching) {
      const double reach = hand.proxy_radius_m + 2.0 * b.model->node_spacing_m;
      const ClosestPoint c = b.near->closest(hand.proxy_W, reach);
      if (!c.found) continue;
      p = c.point;
      triangle = c.triangle;
    }
    HandLoad& h = b.hands[index];
    if (!set_patch(b, p, triangle, h)) continue;
    if (!touching) continue;
    h.force_on_hand = hand.force_W;
    const Eigen::Vector3d f = -hand.force_W;  // the reaction: what the hand pushes the body with
    b.hand_f += f;
    for (std::size_t k = 0; k < h.nodes.size(); ++k) {
      const std::uint32_t n = h.nodes[k];
      if (b.node_f[n].isZero(0.0)) b.loaded.push_back(n);
      b.node_f[n] += h.weights[k] * f;
      b.body->set_external_force(n, b.node_f[n]);
    }
  }
}

bool SoftWorld::set_patch(const Body& b, const Eigen::Vector3d& p_W, std::uint32_t triangle,
                          HandLoad& h) noexcept {
  // weights falling linearly to zero at the spread radius, over the free nodes where they
  // are now, and the point's own
  const double r = kSpreadCells * b.model->node_spacing_m;
  double sum = 0.0;
  for (std::size_t n = 0; n < b.model->mesh.node_count(); ++n) {
    const double d = (b.body->position(n) - p_W).norm();
    if (d >= r || b.body->is_fixed(n)) continue;
    h.nodes.push_back(static_cast<std::uint32_t>(n));
    h.weights.push_back(1.0 - d / r);
    sum += 1.0 - d / r;
  }
  if (sum <= 0.0) {
    h.nodes.clear();
    h.weights.clear();
    return false;
  }
  for (double& w : h.weights) w /= sum;
  locate_point(b, p_W, triangle, h);
  return true;
}

void SoftWorld::locate_point(const Body& b, const Eigen::Vector3d& p_W, std::uint32_t triangle,
                             HandLoad& load) noexcept {
  // the contact point's barycentric place on its deformed triangle, then each vertex
  // through its element (its shape functions at the vertex's embedding)
  const SoftObjectModel& m = *b.model;
  if (triangle >= m.surface.triangles.size()) return;
  const auto& tri = m.surface.triangles[triangle];
  const Eigen::Vector3d a = b.surface[tri[0]], p1 = b.surface[tri[1]], c = b.surface[tri[2]];
  Eigen::Vector3d beta;
  if (!closest_barycentric(p_W, a, p1, c, beta)) return;
  const int per = m.mesh.nodes_per_element();
  for (int v = 0; v < 3; ++v) {
    const std::uint32_t vertex = tri[static_cast<std::size_t>(v)];
    double shape[TetMesh::kQuadratic];
    tet_shape(per, m.embedding.barycentric[vertex], shape);
    const auto el = m.mesh.element(m.embedding.element[vertex]);
    for (int k = 0; k < per; ++k) {
      load.point_nodes.push_back(el[static_cast<std::size_t>(k)]);
      load.point_weights.push_back(beta[v] * shape[k]);
    }
  }
}

void SoftWorld::update_contact_models(Body& b) noexcept {
  // C = h^2 m^T A^-1 w: the contact point's (m) response to the load patch (w), from 3
  // solves with the step's matrix (together: one pass over it per iteration for all
  // three), each warm started from the last; symmetrised (the transpose is the patch's
  // response to a load at the point, equal by reciprocity when m = w), which leaves its
  // normal part as it is
  const double h = b.body->last_step_s();
  for (HandLoad& hl : b.hands) {
    hl.model.valid = false;
    hl.model.force_on_hand_n.setZero();
    if (hl.nodes.empty()) continue;
    const Eigen::VectorXd* loads[3];
    Eigen::VectorXd* responses[3];
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd& load = b.loads[static_cast<std::size_t>(k)];
      load.setZero();
      for (std::size_t j = 0; j < hl.nodes.size(); ++j)
        load[3 * static_cast<Eigen::Index>(hl.nodes[j]) + k] = h * h * hl.weights[j];
      loads[k] = &load;
      responses[k] = &hl.response[static_cast<std::size_t>(k)];
    }
    if (!b.body->solve_step_systems(loads, responses, 3)) continue;
    // measured at the contact point (or, without its triangle, over the patch)
    const bool point = !hl.point_nodes.empty();
    const auto& nodes = point ? hl.point_nodes : hl.nodes;
    const auto& weights = point ? hl.point_weights : hl.weights;
    for (int k = 0; k < 3; ++k)
      for (int row = 0; row < 3; ++row) {
        double c = 0.0;
        for (std::size_t j = 0; j < nodes.size(); ++j)
          c += weights[j] * (*responses[k])[3 * static_cast<Eigen::Index>(nodes[j]) + row];
        hl.model.compliance_m_per_n(row, k) = c;
      }
    if (!hl.model.compliance_m_per_n.allFinite()) continue;
    const Eigen::Matrix3d c = hl.model.compliance_m_per_n;
    hl.model.compliance_m_per_n = 0.5 * (c + c.transpose());
    hl.model.force_on_hand_n = hl.force_on_hand;
    hl.model.valid = true;
  }
}

void SoftWorld::step(const HapticState& hand) noexcept { step(&hand, 1); }

void SoftWorld::step(const HapticState* hands, std::size_t count) noexcept {
  ++steps_;
  bool applied = false;
  for (Body& b : bodies_) {
    b.stepped = false;
    const SoftObjectModel& m = *b.model;
    if (steps_ % static_cast<std::uint64_t>(m.physics_steps_per_step) != 0) continue;
    if (!applied) {  // every hand's reaction, added where two press one body
      clear_hands();
      for (std::size_t i = 0; i < count; ++i) add_hand(i, hands[i]);
      applied = true;
    }
    if (b.body->frozen()) continue;
    const auto t0 = std::chrono::steady_clock::now();
    b.body->step(m.step_s);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    step_time_->record(s);
    step_ms_max_ = std::max(step_ms_max_, 1e3 * s);
    update_contact_models(b);
    b.stepped = true;
  }
  for (std::size_t i = 0; i < bodies_.size(); ++i) {
    Body& b = bodies_[i];
    if (!b.stepped) continue;
    b.surface = surface_W(i);
    try {
      b.near->refit(b.surface);  // (false: a surface it already refused stays)
    } catch (...) {
    }
  }
}

void SoftWorld::publish(HapticExchange& exchange, std::size_t hand) noexcept {
  for (const auto& channel : exchange.soft) {
    const Body& b = bodies_[static_cast<std::size_t>(channel->body)];
    if (!b.stepped) continue;
    SoftSurfaceSlot& slot = channel->surfaces.back();
    try {
      if (!slot.bvh || !slot.bvh->refit(b.surface)) continue;
    } catch (...) {
      continue;  // (out of memory: the hand keeps the last surface)
    }
    slot.step = b.body->steps();
    slot.publication = ++channel->publications;
    slot.contact = hand < kMaxHands ? b.hands[hand].model : SoftContactModel{};
    channel->surfaces.publish();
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
