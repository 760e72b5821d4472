// proxy.hpp: the god-object (Zilles & Salisbury 1995; Ruspini 1997), as a point.
//
// The proxy follows the device but never crosses a surface. Each tick it moves towards
// the device position by swept segments (so a 5 cm jump or a 1 mm plate cannot be
// passed through); every surface it meets becomes a constraint plane, and the target
// is the point nearest the device that satisfies up to three planes at once (faces,
// edges, vertices, creases and concave corners), found exactly by an active-set
// enumeration. Friction holds the proxy inside a static cone and lets it slide on the
// dynamic cone. As a sphere of radius r, the proxy's centre is swept by closest-point
// queries r/2 apart (conservative: no surface can slip between two samples) and each
// contact's tangent plane, offset by r, constrains the centre. State is per thread and
// preallocated: step() allocates nothing.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "hapto/engine/haptics/haptic_world.hpp"

namespace hapto::engine {

struct ProxyDef {
  double tolerance_rel = 1e-6;  // proxy offset from a surface, times the world's scale
  int max_iterations = 12;      // sweeps per tick (bounded work)
  double radius = 0.0;          // 0: a point proxy; > 0: a sphere proxy of this radius [m]
  int max_samples = 256;        // sphere sweep: samples per tick, radius/2 apart; a longer
                                // jump is finished in later ticks (it never tunnels)
};

struct ConstraintPlane {
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // towards the free side
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  int object = -1;
  std::uint32_t triangle = 0;  // meshes: for force shading
};

// the sphere proxy's last closest-point query: the next tick's first query is usually at
// the same point, of the same world revision, and is answered from it
struct ClosestMemo {
  bool valid = false;
  std::uint64_t world_revision = 0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  double radius = 0.0;
  WorldClosest result;
};

struct ProxyState {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // proxy p_WP [m]
  std::array<ConstraintPlane, 3> planes;
  int plane_count = 0;  // constraints active at the end of the last step
  bool in_contact = false;
  bool sticking = false;     // held by friction this tick
  bool sliding = false;      // slid on the dynamic cone this tick
  int iterations = 0;        // sweeps used by the last step
  ClosestMemo last_closest;  // sphere proxy: its last closest-point query
};

// the force to display and its parts, world frame
struct ContactForce {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // on the hand [N]
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // contact normal (unit), zero if free
  double penetration = 0.0;                          // |device - proxy| along the normal [m]
  int object = -1;
  Eigen::Vector3d wall_force = Eigen::Vector3d::Zero();  // the walls' part of `force` [N]
};

// move the proxy towards the device position p_WD (world frame)
void proxy_step(const HapticWorld& world, const ProxyDef& def, const Eigen::Vector3d& p_WD,
                ProxyState& state) noexcept;

// what a sphere proxy of radius r at p_W touches: the nearest surface point within its
// reach (r, and 2 % of r or 2 tolerances beyond), the query proxy_step() starts with; kept
// in the state, so that query at the same point of the same world is answered from it
WorldClosest sphere_touching(const HapticWorld& world, double r, double tol,
                             const Eigen::Vector3d& p_W, ProxyState& state) noexcept;

// F = K (p_WP - p_WD) - B v_n in contact (damping along the normal only), friction and
// force shading applied; plus every wall's -K d - B v_n
ContactForce contact_force(const HapticWorld& world, const ProxyState& state,
                           const Eigen::Vector3d& p_WD, const Eigen::Vector3d& v_WD) noexcept;

// the point nearest `goal` with n_i . (x - q_i) >= 0 for the given planes (exact, <= 3)
Eigen::Vector3d project_onto_constraints(const Eigen::Vector3d& goal, const ConstraintPlane* planes,
                                         int count) noexcept;

}  // namespace hapto::engine
