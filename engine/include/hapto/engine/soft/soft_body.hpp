// soft_body.hpp: a deformable body on a tet mesh, stepped by backward Euler.
//
//   SoftBodyDef def;                 // material, gravity, limits: defaults as Box2D's defs
//   SoftBody body(mesh, def);        // throws hapto::InputError on a bad mesh or material
//   body.fix_below_z(0.001);         // or fix_in_box, fix_nodes
//   body.step(0.001);                // never throws; a blow-up freezes the body
//
// One step (docs/soft.md), h = dt, K the co-rotated stiffness at the step's start:
//   ((1 + h alpha) M + (h^2 + h beta) K) v1 = M v0 + h (f_elastic(x0) + f_ext + M g)
//   x1 = x0 + h v1
// with the fixed nodes' rows and columns held at v = 0, and the normal velocity of the
// nodes resting on an obstacle (add_obstacle, soft_contact.hpp). The matrix has one pattern
// for the body's life. It is solved by conjugate gradients started from the last velocity,
// preconditioned by an incomplete Cholesky factor of the step matrix kept across steps and
// refreshed every PcgDef::refresh_steps steps (constrained_pcg.hpp), or with
// SoftSolver::direct by a sparse LDL^T analysed once and factorized each step; a PCG that
// does not converge within its iterations falls back to the factorization for that step
// (counted in pcg_fallbacks(); the nodes in contact are held whole in it).
//
// A step whose state goes non-finite, whose solve fails, whose fastest node exceeds
// max_speed_m_s or whose energy exceeds the limit is undone: the body keeps its last good
// positions at rest, is frozen (later steps do nothing) and counts a fault.
#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/soft/constrained_pcg.hpp"
#include "hapto/engine/soft/corotational_fem.hpp"
#include "hapto/engine/soft/soft_contact.hpp"
#include "hapto/engine/soft/soft_material.hpp"
#include "hapto/engine/soft/tet_mesh.hpp"

namespace hapto::engine {

// how the step's linear system is solved
enum class SoftSolver : std::uint8_t {
  pcg,     // preconditioned conjugate gradients, warm-started (the default)
  direct,  // sparse LDL^T factorization every step
};

struct SoftBodyDef {
  SoftMaterialDef material;
  // one per element to override material (stiff inclusions); empty = material everywhere
  std::vector<SoftMaterialDef> element_materials;
  Eigen::Vector3d gravity_m_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);
  bool corotational = true;      // false: linear elasticity (small rotations only)
  double max_speed_m_s = 100.0;  // a node faster than this is a blow-up
  // kinetic + elastic energy above this is a blow-up [J]; <= 0: 1/2 m max_speed^2
  double max_energy_j = 0.0;
  std::string name = "soft body";  // for errors
  SoftSolver solver = SoftSolver::pcg;
  PcgDef pcg;  // tolerance and iteration limit of SoftSolver::pcg
};

enum class SoftFault : std::uint8_t { none, bad_step, solve_failed, non_finite, too_fast, energy };
const char* to_string(SoftFault fault) noexcept;

class SoftBody {
 public:
  SoftBody(TetMesh mesh, const SoftBodyDef& def);

  // fixed nodes (held where they are, at zero velocity); each adds to those fixed before
  void fix_below_z(double z_m);
  void fix_in_box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi);
  void fix_nodes(const std::vector<std::uint32_t>& nodes);  // InputError if out of range
  std::size_t fixed_count() const noexcept;
  bool is_fixed(std::size_t node) const noexcept { return fixed_[3 * node]; }

  // a static object the body rests on (soft_contact.hpp); the nodes inside it now are
  // left out of it
  void add_obstacle(const SoftObstacle& obstacle);
  std::size_t obstacle_count() const noexcept { return obstacles_; }
  // the obstacles' total force on the body at the last step [N], and the nodes touching
  const Eigen::Vector3d& contact_force_n() const noexcept { return contacts_.force_n(); }
  std::size_t contact_nodes() const noexcept { return contacts_.touching(); }

  // an external force on a node, held until changed [N]
  void set_external_force(std::size_t node, const Eigen::Vector3d& f_n) noexcept;
  void clear_external_forces() noexcept;

  void step(double dt_s) noexcept;

  // the last step's own system, for the haptic coupling (docs/soft.md, Feeling it): solves
  // A u_c = b_c for up to ConstrainedPcg::kMaxColumns right-hand sides (the contact model's
  // three loads, the PCG's passes shared) with the matrix and solver that step used (the
  // fixed rows held at 0), each u_c warm-starting its solve. A unit load pattern w moves
  // the nodes by h^2 A^-1 w over the next step. False before the first step, on a frozen
  // body, or when a solve fails.
  bool solve_step_systems(const Eigen::VectorXd* const* b, Eigen::VectorXd* const* u,
                          int count) noexcept;
  double last_step_s() const noexcept { return last_step_s_; }  // its h [s]

  const Eigen::VectorXd& positions() const noexcept { return x_; }  // x, y, z per node
  const Eigen::VectorXd& velocities() const noexcept { return v_; }
  Eigen::Vector3d position(std::size_t node) const noexcept {
    return x_.segment<3>(3 * static_cast<Eigen::Index>(node));
  }
  // for tests and for the state a scene starts in; non-finite values are refused (false)
  bool set_state(const Eigen::VectorXd& x, const Eigen::VectorXd& v) noexcept;

  double kinetic_energy() const noexcept;
  double elastic_energy() const noexcept { return fem_.elastic_energy(x_); }
  // the elastic energy the last step's guard took [J]: E at the step's end from the step's
  // own quadratic model, E0 - f_el . dx + 1/2 dx^T K dx (exact for these elements: at the
  // step's rotations E is quadratic in x), without another pass over the elements
  double last_elastic_energy_j() const noexcept { return last_elastic_energy_j_; }
  double mass_kg() const noexcept { return fem_.lumped_mass().sum() / 3.0; }

  bool frozen() const noexcept { return frozen_; }
  std::uint64_t faults() const noexcept { return faults_; }
  SoftFault last_fault() const noexcept { return last_fault_; }
  std::uint64_t steps() const noexcept { return steps_; }
  double last_step_ms() const noexcept { return last_step_ms_; }
  // time of the last step's parts [ms]: rotations + assembly, the solve
  double last_assembly_ms() const noexcept { return last_assembly_ms_; }
  double last_solve_ms() const noexcept { return last_solve_ms_; }
  // SoftSolver::pcg: the last step's iterations, and the steps it needed the factorization
  int last_pcg_iterations() const noexcept { return last_pcg_iterations_; }
  std::uint64_t pcg_fallbacks() const noexcept { return pcg_fallbacks_; }
  // the incomplete Cholesky factorizations made (PcgPreconditioner::incomplete_cholesky)
  std::uint64_t preconditioner_refreshes() const noexcept { return refreshes_; }

  const CorotationalFem& fem() const noexcept { return fem_; }
  const TetMesh& mesh() const noexcept { return fem_.mesh(); }

 private:
  void fault(SoftFault why, const Eigen::VectorXd& x0) noexcept;
  void constraints_changed();
  bool solve_step(double h) noexcept;  // A v_next = rhs
  void refresh_preconditioner(double h) noexcept;
  bool solve_factorized() noexcept;

  SoftBodyDef def_;
  CorotationalFem fem_;
  Eigen::VectorXd x_, v_, f_ext_, force_, rhs_, v_next_;
  Eigen::VectorXd x0_, elastic_force_, delta_, k_delta_;  // the step's work vectors
  // the velocities before the last two steps (the warm start's trend)
  Eigen::VectorXd v_prev_, v_prev2_;
  SparseMatrixd k_, a_;
  ConstrainedSolver solver_;
  ConstrainedPcg pcg_;
  bool factorization_analysed_ = false;
  bool last_step_factorized_ = false;  // the last step's matrix is factorized in solver_
  std::vector<bool> fixed_;
  double energy_limit_ = 0.0;
  bool frozen_ = false;
  std::uint64_t faults_ = 0, steps_ = 0;
  SoftFault last_fault_ = SoftFault::none;
  double last_step_s_ = 0.0, last_elastic_energy_j_ = 0.0;
  double last_step_ms_ = 0.0, last_assembly_ms_ = 0.0, last_solve_ms_ = 0.0;
  int last_pcg_iterations_ = 0;
  std::uint64_t pcg_fallbacks_ = 0;
  // the kept incomplete factor: made at step factor_step_ for step factor_h_, its first
  // solve's iterations (-1: none yet)
  std::uint64_t refreshes_ = 0, factor_step_ = 0;
  double factor_h_ = 0.0;
  int factor_iterations_ = -1;
  SoftContacts contacts_;
  std::size_t obstacles_ = 0;
  std::vector<bool> held_;  // the factorization's held rows: fixed_, and nodes in contact
};

}  // namespace hapto::engine
