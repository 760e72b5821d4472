// soft_body.cpp: the implicit step, the fixed nodes, and the blow-up guard.
#include "hapto/engine/soft/soft_body.hpp"

#include <chrono>
#include <cmath>

#include "hapto/core/errors.hpp"

namespace hapto::engine {

namespace {

std::vector<SoftMaterialDef> materials_of(const TetMesh& mesh, const SoftBodyDef& def) {
  if (def.element_materials.empty()) return {def.material};
  if (def.element_materials.size() != mesh.element_count())
    throw InputError(def.name, 0, 0, "element_materials",
                     std::to_string(def.element_materials.size()) + " materials for " +
                         std::to_string(mesh.element_count()) + " elements");
  return def.element_materials;
}

CorotationalFem make_fem(TetMesh mesh, const SoftBodyDef& def) {
  check_soft_material(def.material, def.name);
  std::vector<SoftMaterialDef> materials = materials_of(mesh, def);
  return CorotationalFem(std::move(mesh), materials);
}

double ms_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

const char* to_string(SoftFault fault) noexcept {
  switch (fault) {
    case SoftFault::none:
      return "none";
    case SoftFault::bad_step:
      return "bad step (dt not finite and > 0)";
    case SoftFault::solve_failed:
      return "the implicit solve failed";
    case SoftFault::non_finite:
      return "non-finite state";
    case SoftFault::too_fast:
      return "a node faster than max_speed_m_s";
    case SoftFault::energy:
      return "energy above the limit";
  }
  return "unknown";
}

SoftBody::SoftBody(TetMesh mesh, const SoftBodyDef& def)
    : def_(def), fem_(make_fem(std::move(mesh), def)) {
  if (!def_.gravity_m_s2.allFinite())
    throw InputError(def_.name, 0, 0, "gravity_m_s2", "not finite");
  if (!(def_.max_speed_m_s > 0.0) || !std::isfinite(def_.max_speed_m_s))
    throw InputError(def_.name, 0, 0, "max_speed_m_s", "must be finite and > 0");
  if (!std::isfinite(def_.max_energy_j))
    throw InputError(def_.name, 0, 0, "max_energy_j", "must be finite");
  energy_limit_ = def_.max_energy_j > 0.0
                      ? def_.max_energy_j
                      : 0.5 * mass_kg() * def_.max_speed_m_s * def_.max_speed_m_s;
  const Eigen::Index n = fem_.dofs();
  x_ = fem_.rest();
  v_ = Eigen::VectorXd::Zero(n);
  f_ext_ = Eigen::VectorXd::Zero(n);
  k_ = fem_.pattern();
  a_ = fem_.pattern();
  fixed_.assign(static_cast<std::size_t>(n), false);
  if (!(def_.pcg.tolerance > 0.0) || !std::isfinite(def_.pcg.tolerance))
    throw InputError(def_.name, 0, 0, "pcg.tolerance", "must be finite and > 0");
  if (def_.pcg.max_iterations < 1)
    throw InputError(def_.name, 0, 0, "pcg.max_iterations", "must be at least 1");
  if (!(def_.pcg.coarse_group_cells >= 0.0) || !std::isfinite(def_.pcg.coarse_group_cells))
    throw InputError(def_.name, 0, 0, "pcg.coarse_group_cells", "must be finite and >= 0");
  v_next_ = Eigen::VectorXd::Zero(n);
  v_prev_ = Eigen::VectorXd::Zero(n);
  v_prev2_ = Eigen::VectorXd::Zero(n);
  x0_ = elastic_force_ = delta_ = k_delta_ = Eigen::VectorXd::Zero(n);
  pcg_.prepare(fem_.pattern());
  if (def_.pcg.coarse_group_cells > 0.0) {
    // the cell: the edge of a cube cut into 6 tets of the mean volume (a lattice's spacing)
    double volume = 0.0;
    for (std::size_t e = 0; e < fem_.mesh().element_count(); ++e) volume += fem_.mesh().volume(e);
    const double cell = std::cbrt(6.0 * volume / static_cast<double>(fem_.mesh().element_count()));
    pcg_.set_coarse_groups(fem_.rest(), def_.pcg.coarse_group_cells * cell);
  }
  contacts_.reset(fem_.mesh().node_count());
  constraints_changed();
}

void SoftBody::add_obstacle(const SoftObstacle& obstacle) {
  contacts_.add(obstacle, x_);
  ++obstacles_;
}

void SoftBody::constraints_changed() {
  pcg_.set_constrained(fixed_);
  factor_h_ = 0.0;  // the kept factor was made for other held rows: refreshed next step
  // the factorization's analysis (a fill-reducing ordering) is made when first needed:
  // the direct solver's first step, or a PCG's first fallback
  if (factorization_analysed_) solver_.set_constrained(fem_.pattern(), fixed_);
  for (std::size_t i = 0; i < fixed_.size(); ++i)
    if (fixed_[i]) v_[static_cast<Eigen::Index>(i)] = 0.0;
}

void SoftBody::fix_below_z(double z_m) {
  for (std::size_t i = 0; i < mesh().node_count(); ++i)
    if (x_[3 * static_cast<Eigen::Index>(i) + 2] <= z_m)
      fixed_[3 * i] = fixed_[3 * i + 1] = fixed_[3 * i + 2] = true;
  constraints_changed();
}

void SoftBody::fix_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  for (std::size_t i = 0; i < mesh().node_count(); ++i) {
    const Eigen::Vector3d p = position(i);
    if ((p.array() >= lo.array()).all() && (p.array() <= hi.array()).all())
      fixed_[3 * i] = fixed_[3 * i + 1] = fixed_[3 * i + 2] = true;
  }
  constraints_changed();
}

void SoftBody::fix_nodes(const std::vector<std::uint32_t>& nodes) {
  for (std::uint32_t node : nodes)
    if (node >= mesh().node_count())
      throw InputError(def_.name, 0, 0, "fixed",
                       "node " + std::to_string(node) + " out of range (" +
                           std::to_string(mesh().node_count()) + " nodes)");
  for (std::uint32_t node : nodes)
    fixed_[3 * node] = fixed_[3 * node + 1] = fixed_[3 * node + 2] = true;
  constraints_changed();
}

std::size_t SoftBody::fixed_count() const noexcept {
  std::size_t count = 0;
  for (std::size_t i = 0; i < mesh().node_count(); ++i) count += fixed_[3 * i] ? 1 : 0;
  return count;
}

void SoftBody::set_external_force(std::size_t node, const Eigen::Vector3d& f_n) noexcept {
  if (node < mesh().node_count()) f_ext_.segment<3>(3 * static_cast<Eigen::Index>(node)) = f_n;
}

void SoftBody::clear_external_forces() noexcept { f_ext_.setZero(); }

bool SoftBody::set_state(const Eigen::VectorXd& x, const Eigen::VectorXd& v) noexcept {
  if (x.size() != fem_.dofs() || v.size() != fem_.dofs() || !x.allFinite() || !v.allFinite())
    return false;
  x_ = x;
  v_ = v;
  for (std::size_t i = 0; i < fixed_.size(); ++i)
    if (fixed_[i]) v_[static_cast<Eigen::Index>(i)] = 0.0;
  v_prev_ = v_;  // no trend to extrapolate
  v_prev2_ = v_;
  if (def_.corotational) fem_.update_rotations(x_);
  return true;
}

double SoftBody::kinetic_energy() const noexcept {
  return 0.5 * (fem_.lumped_mass().array() * v_.array().square()).sum();
}

void SoftBody::fault(SoftFault why, const Eigen::VectorXd& x0) noexcept {
  x_ = x0;
  v_.setZero();
  frozen_ = true;
  ++faults_;
  last_fault_ = why;
}

void SoftBody::refresh_preconditioner(double h) noexcept {
  if (def_.pcg.preconditioner != PcgPreconditioner::incomplete_cholesky ||
      mesh().node_count() > static_cast<std::size_t>(def_.pcg.incomplete_cholesky_max_nodes))
    return;  // (no factor: block Jacobi)
  // the factor drifts from A as the rotations turn: refreshed after refresh_steps steps, on
  // another step size or held set (constraints_changed), or when the iterations double
  // (not sooner than 10 steps after the last: a transient does not refactor every step)
  const bool stale = h != factor_h_ ||
                     steps_ - factor_step_ >= static_cast<std::uint64_t>(def_.pcg.refresh_steps) ||
                     (factor_iterations_ >= 0 && steps_ - factor_step_ >= 10 &&
                      last_pcg_iterations_ > 2 * factor_iterations_ + 2);
  if (!stale) return;
  pcg_.factor(a_);  // (false: block Jacobi until the next refresh)
  ++refreshes_;
  factor_h_ = h;
  factor_step_ = steps_;
  factor_iterations_ = -1;
}

bool SoftBody::solve_factorized() noexcept {
  try {
    if (!factorization_analysed_) {
      // (the analysis allocates: once, on the first step that needs it)
      solver_.analyze(fem_.pattern());
      held_ = fixed_;
      solver_.set_constrained(fem_.pattern(), held_);
      factorization_analysed_ = true;
    }
    // the nodes in contact held whole (the factorization holds rows, not normals)
    std::vector<bool> held = fixed_;
    for (std::uint32_t n : contacts_.nodes())
      held[3 * n] = held[3 * n + 1] = held[3 * n + 2] = true;
    if (held != held_) {
      held_ = held;
      solver_.set_constrained(fem_.pattern(), held_);
    }
    last_step_factorized_ = solver_.solve(a_, rhs_, nullptr, v_next_);
    return last_step_factorized_;
  } catch (...) {
    return false;  // out of memory: the step fails, the body is frozen
  }
}

bool SoftBody::solve_step(double h) noexcept {
  last_step_factorized_ = false;
  if (def_.solver == SoftSolver::pcg) {
    refresh_preconditioner(h);
    // the start of the iteration: the velocity extrapolated along the quadratic through the
    // last three (the line through two, early on)
    if (steps_ > 2) {
      v_next_ = 3.0 * (v_ - v_prev_) + v_prev2_;
    } else if (steps_ > 1) {
      v_next_ = 2.0 * v_ - v_prev_;
    } else {
      v_next_ = v_;
    }
    const PcgResult r = pcg_.solve(a_, rhs_, v_next_, def_.pcg);
    last_pcg_iterations_ = r.iterations;
    if (factor_iterations_ < 0) factor_iterations_ = r.iterations;
    if (r.converged) {
      contacts_.settle(a_, rhs_, v_next_, h);  // each held node's push, from A v - b
      return true;
    }
    ++pcg_fallbacks_;
  } else {
    last_pcg_iterations_ = 0;
  }
  // (the factorization holds its nodes in contact whole and changes A and b in their rows:
  // the contacts are kept as they were)
  return solve_factorized();
}

bool SoftBody::solve_step_systems(const Eigen::VectorXd* const* b, Eigen::VectorXd* const* u,
                                  int count) noexcept {
  if (frozen_ || steps_ == 0 || count < 1 || count > ConstrainedPcg::kMaxColumns) return false;
  for (int c = 0; c < count; ++c) {
    if (b[c]->size() != fem_.dofs() || !b[c]->allFinite()) return false;
    if (u[c]->size() != b[c]->size()) *u[c] = Eigen::VectorXd::Zero(b[c]->size());
  }
  bool converged[ConstrainedPcg::kMaxColumns] = {};
  if (def_.solver == SoftSolver::pcg) {
    PcgResult r[ConstrainedPcg::kMaxColumns];
    pcg_.solve(a_, b, u, count, def_.pcg, r);
    for (int c = 0; c < count; ++c) converged[c] = r[c].converged;
  }
  for (int c = 0; c < count; ++c) {
    if (converged[c]) continue;
    if (!last_step_factorized_) return false;
    try {
      if (!solver_.resolve(*b[c], *u[c])) return false;  // the factorization of this matrix
    } catch (...) {
      return false;
    }
  }
  return true;
}

void SoftBody::step(double dt_s) noexcept {
  if (frozen_) return;
  const auto t0 = std::chrono::steady_clock::now();
  x0_ = x_;
  const Eigen::VectorXd& x0 = x0_;
  if (!(dt_s > 0.0) || !std::isfinite(dt_s)) return fault(SoftFault::bad_step, x0);
  if (!f_ext_.allFinite()) return fault(SoftFault::non_finite, x0);
  const double h = dt_s;
  const SoftMaterialDef& m = def_.material;
  elastic_force_.setZero();
  const double elastic_energy0 = fem_.assemble_step(x_, def_.corotational, k_, elastic_force_);
  const Eigen::VectorXd& mass = fem_.lumped_mass();
  force_ = f_ext_ + elastic_force_;
  for (Eigen::Index i = 0; i < force_.size(); ++i) force_[i] += mass[i] * def_.gravity_m_s2[i % 3];
  // A = (1 + h alpha) M + (h^2 + h beta) K, on K's pattern (M is diagonal)
  const double ck = h * h + h * m.rayleigh_beta_s, cm = 1.0 + h * m.rayleigh_alpha_per_s;
  const double* kv = k_.valuePtr();
  double* av = a_.valuePtr();
  for (Eigen::Index i = 0; i < k_.nonZeros(); ++i) av[i] = ck * kv[i];
  const auto& diagonal = fem_.diagonal();
  for (std::size_t i = 0; i < diagonal.size(); ++i)
    av[diagonal[i]] += cm * mass[static_cast<Eigen::Index>(i)];
  rhs_ = mass.cwiseProduct(v_) + h * force_;
  last_assembly_ms_ = ms_since(t0);
  const auto t1 = std::chrono::steady_clock::now();
  if (!rhs_.allFinite()) return fault(SoftFault::non_finite, x0);
  contacts_.detect(x_, v_, h, fixed_);
  pcg_.set_normals(contacts_.nodes(), contacts_.normals());
  if (!solve_step(h)) return fault(SoftFault::solve_failed, x0);
  last_solve_ms_ = ms_since(t1);
  x_ = x0 + h * v_next_;
  v_prev2_ = v_prev_;
  v_prev_ = v_;
  v_ = v_next_;
  contacts_.project(x_, v_, mass, h, fixed_);
  ++steps_;
  last_step_s_ = h;
  if (!x_.allFinite() || !v_.allFinite()) return fault(SoftFault::non_finite, x0);
  double fastest = 0.0;
  for (Eigen::Index i = 0; i < v_.size(); i += 3)
    fastest = std::max(fastest, v_.segment<3>(i).squaredNorm());
  if (std::sqrt(fastest) > def_.max_speed_m_s) return fault(SoftFault::too_fast, x0);
  // the elastic energy where the step ended, from its quadratic model (K symmetric: the
  // transposed product reads each column once)
  delta_ = x_ - x0;
  k_delta_.noalias() = k_.transpose() * delta_;
  last_elastic_energy_j_ =
      elastic_energy0 - elastic_force_.dot(delta_) + 0.5 * delta_.dot(k_delta_);
  const double energy = kinetic_energy() + last_elastic_energy_j_;
  if (!std::isfinite(energy)) return fault(SoftFault::non_finite, x0);
  if (energy > energy_limit_) return fault(SoftFault::energy, x0);
  last_step_ms_ = ms_since(t0);
}

}  // namespace hapto::engine
