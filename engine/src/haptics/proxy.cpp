// proxy.cpp: the god-object step and the contact force.
#include "hapto/engine/haptics/proxy.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>  // Matrix3d::inverse, determinant

namespace hapto::engine {

namespace {

bool satisfies(const Eigen::Vector3d& x, const ConstraintPlane* planes, int count, double slack) {
  for (int i = 0; i < count; ++i) {
    if (planes[i].normal.dot(x - planes[i].point) < -slack) return false;
  }
  return true;
}

// projection of goal onto the intersection of the planes in `subset` (a bit mask);
// false when they are dependent or a multiplier is negative (the plane would pull).
// Closed form on fixed-size matrices: nothing is allocated
bool project_subset(const Eigen::Vector3d& goal, const ConstraintPlane* planes, int count,
                    int subset, Eigen::Vector3d& x) {
  Eigen::Vector3d n[3];
  double c[3];
  int k = 0;
  for (int i = 0; i < count; ++i) {
    if (!(subset & (1 << i))) continue;
    n[k] = planes[i].normal;
    c[k] = planes[i].normal.dot(planes[i].point);
    ++k;
  }
  // x = goal + sum l_i n_i with n_j . x = c_j  =>  G l = r, G = N^T N (the Gram matrix)
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  Eigen::Vector3d r = Eigen::Vector3d::Zero();
  for (int i = 0; i < k; ++i) {
    r[i] = c[i] - n[i].dot(goal);
    for (int j = 0; j < k; ++j) G(i, j) = n[i].dot(n[j]);
  }
  // dependent planes: a (near-)singular Gram matrix, relative to its diagonal
  constexpr double kDependent = 1e-14;
  Eigen::Vector3d l = Eigen::Vector3d::Zero();
  if (k == 1) {
    if (!(G(0, 0) > 0.0)) return false;
    l[0] = r[0] / G(0, 0);
  } else if (k == 2) {
    const double det = G(0, 0) * G(1, 1) - G(0, 1) * G(1, 0);
    if (!(det > kDependent * G(0, 0) * G(1, 1))) return false;
    l[0] = (G(1, 1) * r[0] - G(0, 1) * r[1]) / det;
    l[1] = (G(0, 0) * r[1] - G(1, 0) * r[0]) / det;
  } else {
    const double det = G.determinant();
    if (!(det > kDependent * G(0, 0) * G(1, 1) * G(2, 2))) return false;
    l = G.inverse() * r;
  }
  for (int i = 0; i < k; ++i)
    if (l[i] < 0.0) return false;
  x = goal;
  for (int i = 0; i < k; ++i) x += l[i] * n[i];
  return true;
}

// world.closest(p_W, radius), from the memo when it holds the same query, or one reaching
// farther, at the same point of the same world revision (the nearest point within the
// farther reach is the nearest within `radius` when it lies inside it, and there is none
// otherwise); a new query reaches `memo_radius` (>= radius) and is kept
WorldClosest closest_memo(const HapticWorld& world, ClosestMemo& memo, const Eigen::Vector3d& p_W,
                          double radius, double memo_radius) {
  if (!(memo.valid && memo.world_revision == world.revision() && memo.p_W == p_W &&
        memo.radius >= radius)) {
    memo.result = world.closest(p_W, memo_radius);
    memo.valid = true;
    memo.world_revision = world.revision();
    memo.p_W = p_W;
    memo.radius = memo_radius;
  }
  if (memo.result.found && memo.result.distance < radius) return memo.result;
  WorldClosest none;  // (as world.closest answers when nothing is within the radius)
  none.distance = radius;
  return none;
}

// the radius of the sphere proxy's "already touching" query: 2 % of the radius beyond it
double touching_radius(double r, double tol) { return r + std::max(2.0 * tol, 0.02 * r); }

// the constraint plane on the centre of a sphere of radius r touching at c
ConstraintPlane sphere_plane(const WorldClosest& c, double r, double tol) {
  ConstraintPlane plane;
  plane.normal = c.normal;
  plane.point = c.point + (r + tol) * c.normal;
  plane.object = c.object;
  plane.triangle = c.triangle;
  return plane;
}

// sweep a sphere's centre from p_WP towards p_WT: false when nothing is met (stop =
// p_WT, or as far as max_samples allow); true with the last free position and the
// contact there
bool sweep_sphere(const HapticWorld& world, const ProxyDef& def, double tol, ClosestMemo& memo,
                  const Eigen::Vector3d& p_WP, const Eigen::Vector3d& p_WT, Eigen::Vector3d& stop,
                  WorldClosest& contact) {
  const double r = def.radius;
  const Eigen::Vector3d d = p_WT - p_WP;
  const double len = d.norm();
  const double step = 0.5 * r;
  const int n = std::min(def.max_samples, std::max(1, static_cast<int>(std::ceil(len / step))));
  const double reach = std::min(len, n * step);
  Eigen::Vector3d free = p_WP;
  for (int k = 1; k <= n; ++k) {
    const Eigen::Vector3d q = p_WP + d * (std::min(reach, k * step) / len);
    // (reaching as far as the next tick's touching query, which starts where the sweep
    // ended: that query is then this one's answer)
    const WorldClosest c = closest_memo(world, memo, q, r, touching_radius(r, tol));
    // a one-sided face the sphere is leaving (moving along its front normal) does not
    // hold it: that is the sphere coming out through it from behind
    if (c.found && !world.material(c.object).two_sided && c.normal.dot(d) > 0.0) {
      free = q;
      continue;
    }
    if (!c.found) {
      free = q;
      continue;
    }
    // the touching point between free (distance >= r) and q (< r): regula falsi on the
    // distance, which is nearly linear over half a radius, with the Illinois rule (the end
    // kept twice has its value halved) so a curved surface does not stall one end
    // (free lies at most a step beyond r from the surface: query that far)
    const double qr = r + step + 4.0 * tol;
    Eigen::Vector3d lo = free, hi = q;
    WorldClosest c_lo = closest_memo(world, memo, lo, qr, qr);
    double f_lo = c_lo.distance - (r + tol);
    // the values interpolated, Illinois-weighted (f_lo itself is the stopping test)
    double w_lo = f_lo, w_hi = c.distance - (r + tol);
    int last_kept = 0;  // the end the last step kept: +1 lo, -1 hi
    for (int it = 0; it < 8 && f_lo > tol; ++it) {
      const double t = w_lo / (w_lo - w_hi);
      const Eigen::Vector3d mid = lo + t * (hi - lo);
      const WorldClosest cm = closest_memo(world, memo, mid, qr, qr);
      const double f = cm.distance - (r + tol);
      if (f >= 0.0) {
        lo = mid;
        f_lo = w_lo = f;
        c_lo = cm;
        if (last_kept == -1) w_hi *= 0.5;
        last_kept = -1;
      } else {
        hi = mid;
        w_hi = f;
        if (last_kept == 1) w_lo *= 0.5;
        last_kept = 1;
      }
    }
    stop = lo;
    contact = c_lo;
    return contact.found;
  }
  stop = free;
  return false;
}

void sphere_step(const HapticWorld& world, const ProxyDef& def, const Eigen::Vector3d& p_WD,
                 ProxyState& s, double tol) {
  Eigen::Vector3d p_WP = s.position;
  // surfaces the sphere already touches constrain it from the start; "touches" reaches 2 %
  // of the radius out, since a sphere that slid along a tangent plane of a convex surface
  // last tick is a little off it now (by slide^2 / 2R), and finding that surface again by
  // a sweep and a regula falsi costs ten closest-point queries instead of one
  // (usually the last query of the sweep that ended there last tick, kept)
  const WorldClosest touching = sphere_touching(world, def.radius, tol, p_WP, s);
  const bool leaving = touching.found && !world.material(touching.object).two_sided &&
                       touching.normal.dot(p_WD - p_WP) > 0.0;
  if (touching.found && !leaving)
    s.planes[static_cast<std::size_t>(s.plane_count++)] = sphere_plane(touching, def.radius, tol);
  for (int it = 0; it < def.max_iterations; ++it) {
    ++s.iterations;
    const Eigen::Vector3d p_WT = project_onto_constraints(p_WD, s.planes.data(), s.plane_count);
    if ((p_WT - p_WP).norm() <= 0.1 * tol) break;
    WorldClosest c;
    Eigen::Vector3d stop;
    const bool hit = sweep_sphere(world, def, tol, s.last_closest, p_WP, p_WT, stop, c);
    p_WP = stop;
    if (!hit) break;
    if (s.plane_count == 3) {
      s.planes[0] = s.planes[1];
      s.planes[1] = s.planes[2];
      s.plane_count = 2;
    }
    s.planes[static_cast<std::size_t>(s.plane_count++)] = sphere_plane(c, def.radius, tol);
  }
  s.position = p_WP;
}

}  // namespace

WorldClosest sphere_touching(const HapticWorld& world, double r, double tol,
                             const Eigen::Vector3d& p_W, ProxyState& state) noexcept {
  const double reach = touching_radius(r, tol);
  return closest_memo(world, state.last_closest, p_W, reach, reach);
}

Eigen::Vector3d project_onto_constraints(const Eigen::Vector3d& goal, const ConstraintPlane* planes,
                                         int count) noexcept {
  if (satisfies(goal, planes, count, 0.0)) return goal;
  // every subset of active planes; the feasible KKT point nearest the goal wins
  Eigen::Vector3d best = goal;
  double best_d = std::numeric_limits<double>::infinity();
  const double slack = 1e-12;
  for (int subset = 1; subset < (1 << count); ++subset) {
    Eigen::Vector3d x;
    if (!project_subset(goal, planes, count, subset, x)) continue;
    if (!satisfies(x, planes, count, slack)) continue;
    const double d = (x - goal).squaredNorm();
    if (d < best_d) {
      best_d = d;
      best = x;
    }
  }
  return best_d < std::numeric_limits<double>::infinity() ? best : planes[0].point;
}

void proxy_step(const HapticWorld& world, const ProxyDef& def, const Eigen::Vector3d& p_WD,
                ProxyState& s) noexcept {
  const double tol = def.tolerance_rel * world.scale();
  if (!p_WD.allFinite()) return;  // keep the proxy where it is
  const Eigen::Vector3d p_WP_start = s.position;
  // the point proxy starts from last tick's planes on static, enabled objects: resting on a
  // face, it then needs one cast along it instead of two (finding the face again first);
  // planes of moving bodies are found afresh (their surfaces moved), and the sphere proxy
  // finds the surfaces it touches by a closest-point query
  int carried = 0;
  for (int i = 0; i < s.plane_count && def.radius <= 0.0; ++i) {
    const ConstraintPlane& c = s.planes[static_cast<std::size_t>(i)];
    if (c.object < 0 || c.object >= world.object_count() || world.movable(c.object) ||
        !world.enabled(c.object))
      continue;
    s.planes[static_cast<std::size_t>(carried++)] = c;
  }
  s.plane_count = carried;
  s.iterations = 0;
  Eigen::Vector3d p_WP = s.position;

  if (def.radius > 0.0) {
    // the sphere proxy: closest-point sweeps of its centre
    sphere_step(world, def, p_WD, s, tol);
    p_WP = s.position;
  }
  // the point proxy: sweep towards the constrained target until nothing is in the way
  for (int it = 0; it < def.max_iterations && def.radius <= 0.0; ++it) {
    ++s.iterations;
    const Eigen::Vector3d p_WT = project_onto_constraints(p_WD, s.planes.data(), s.plane_count);
    if ((p_WT - p_WP).norm() <= 0.1 * tol) break;
    const WorldHit h = world.cast(p_WP, p_WT);
    if (!h.hit) {
      p_WP = p_WT;
      // slid along a plane past a convex edge: the surface beyond may lie below; seat the
      // proxy on it and go on from there with that surface alone
      if (s.plane_count == 0) break;
      const ConstraintPlane& last = s.planes[static_cast<std::size_t>(s.plane_count - 1)];
      if (world.over_triangle(last.object, last.triangle, p_WP)) break;  // still on its face
      Eigen::Vector3d from = p_WP;
      WorldHit down = world.cast(from, p_WD);
      if (!down.hit) {
        // the slide went under a surface that rose beside it (a concave corner of a
        // deforming surface): the way from where the proxy started, outside, meets it
        from = p_WP_start;
        down = world.cast(from, p_WD);
      }
      if (!down.hit) {
        // nothing below: it slid off the surface's end, and the hand is free
        p_WP = p_WD;
        s.plane_count = 0;
        break;
      }
      // the mesh face it was on after all (the edge test's rounding): nothing to re-seat on
      // (a primitive's surface curves away from every plane: it is always re-seated on)
      const bool on_mesh = world.is_mesh_now(last.object);
      if (on_mesh && down.object == last.object && down.triangle == last.triangle) break;
      const bool close = down.t * (p_WD - from).norm() <= 4.0 * tol;
      s.plane_count = 0;
      Eigen::Vector3d n = down.normal;
      if (n.dot(p_WD - from) > 0.0) n = -n;
      p_WP = down.point + tol * n;
      s.planes[0] = ConstraintPlane{n, p_WP, down.object, down.triangle};
      s.plane_count = 1;
      // a face beyond (nearly) in the plane, as on a dense mesh: the proxy sits on it, the
      // way there checked by the cast; it slides on along it next tick, which saves a cast
      // now and one every tick after (it is over the face it rests on again)
      if (close) break;
      continue;
    }
    // stop at the surface, backed off along the normal facing the proxy
    Eigen::Vector3d n = h.normal;
    if (n.dot(p_WT - p_WP) > 0.0) n = -n;  // from the back: shells and plates are two-sided
    p_WP = h.point + tol * n;
    ConstraintPlane c;
    c.normal = n;
    c.point = p_WP;
    c.object = h.object;
    c.triangle = h.triangle;
    // keep at most three planes: drop the oldest
    if (s.plane_count == 3) {
      s.planes[0] = s.planes[1];
      s.planes[1] = s.planes[2];
      s.plane_count = 2;
    }
    s.planes[static_cast<std::size_t>(s.plane_count++)] = c;
  }
  // planes the final position no longer rests on are not in contact
  int kept = 0;
  for (int i = 0; i < s.plane_count; ++i) {
    const ConstraintPlane& c = s.planes[static_cast<std::size_t>(i)];
    const bool pressed =
        c.normal.dot(p_WD - c.point) < 0.0 && std::abs(c.normal.dot(p_WP - c.point)) <= 2.0 * tol;
    if (pressed) s.planes[static_cast<std::size_t>(kept++)] = c;
  }
  s.plane_count = kept;
  s.in_contact = kept > 0;

  // friction: a sticking proxy stays inside the static cone; a sliding one keeps
  // sliding on the dynamic cone until the hand comes back inside it
  const bool was_sliding = s.sliding;
  s.sticking = false;
  s.sliding = false;
  if (s.in_contact) {
    const Material& m = world.material(s.planes[0].object);
    if (m.static_friction > 0.0 || m.dynamic_friction > 0.0) {
      const Eigen::Vector3d back =
          project_onto_constraints(p_WP_start, s.planes.data(), s.plane_count);
      const double d_t = (back - p_WP).norm();
      const double d_n = (p_WP - p_WD).norm();
      const double mu_hold = was_sliding ? m.dynamic_friction : m.static_friction;
      if (d_t <= mu_hold * d_n) {
        if (!world.cast(p_WP, back).hit) {
          p_WP = back;
          s.sticking = true;
        }
      } else if (d_t > 0.0) {
        const Eigen::Vector3d slid =
            p_WP + (back - p_WP) * std::min(1.0, m.dynamic_friction * d_n / d_t);
        if (!world.cast(p_WP, slid).hit) p_WP = slid;
        s.sliding = true;
      }
    }
  }
  s.position = p_WP;
}

ContactForce contact_force(const HapticWorld& world, const ProxyState& s,
                           const Eigen::Vector3d& p_WD, const Eigen::Vector3d& v_WD) noexcept {
  ContactForce out;
  if (s.in_contact && s.plane_count > 0) {
    // the stiffest material in contact; the contact normal from the active planes
    double K = 0.0, B = 0.0;
    Eigen::Vector3d n = Eigen::Vector3d::Zero(), ns = Eigen::Vector3d::Zero();
    bool shading = false;
    for (int i = 0; i < s.plane_count; ++i) {
      const ConstraintPlane& c = s.planes[static_cast<std::size_t>(i)];
      const Material& m = world.material(c.object);
      K = std::max(K, m.stiffness_n_per_m);
      B = std::max(B, m.damping_n_s_per_m);
      shading = shading || m.force_shading;
      n += c.normal;
      // shaded where the proxy is now, not where the sweep first met the face
      if (m.force_shading)
        ns += world.shaded_normal(c.object, c.triangle, s.position, c.normal);
      else
        ns += c.normal;
    }
    n.normalize();
    Eigen::Vector3d f = K * (s.position - p_WD);
    // force shading: the normal part turns to the interpolated normal
    if (shading && ns.norm() > 0.0) {
      const double fn = f.dot(n);
      f += fn * (ns.normalized() - n);
    }
    // damping along the contact normal only
    f -= B * v_WD.dot(n) * n;
    out.force = f;
    out.normal = n;
    out.penetration = std::max(0.0, (s.position - p_WD).dot(n));
    out.object = s.planes[0].object;
  }
  // walls: F = -K d - B v_n while penetrating
  for (const WallDef& w : world.walls()) {
    const Eigen::Vector3d n = w.normal.normalized();
    const double d = -(p_WD - w.point).dot(n);  // penetration depth
    if (d <= 0.0) continue;
    const Eigen::Vector3d f =
        w.material.stiffness_n_per_m * d * n - w.material.damping_n_s_per_m * v_WD.dot(n) * n;
    out.force += f;
    out.wall_force += f;
  }
  return out;
}

}  // namespace hapto::engine
