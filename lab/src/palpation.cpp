// palpation.cpp: the scan behind `hapto palpate` (palpation.hpp): a grid over the settled
// soft surface, a scripted path through it, and the engine run in virtual time along it.
#include "hapto/lab/palpation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

#include "hapto/core/errors.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/geometry/mesh_bvh.hpp"
#include "hapto/engine/runtime/engine.hpp"

namespace hapto::lab {

namespace {

using engine::SceneModel;

// the path's corners, world frame; between two, a smooth step (zero speed at each)
struct Waypoint {
  double t = 0.0;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
};

class ScanPath {
 public:
  explicit ScanPath(const Eigen::Vector3d& start_W) { points_.push_back({0.0, start_W}); }
  double end_s() const { return points_.back().t; }
  const Eigen::Vector3d& end_W() const { return points_.back().p_W; }
  void go_to(const Eigen::Vector3d& p_W, double seconds) {
    points_.push_back({end_s() + std::max(seconds, 1e-3), p_W});
  }
  void hold(double seconds) { go_to(end_W(), seconds); }
  // where the hand is wanted at t, and how fast it moves there
  void at(double t, Eigen::Vector3d& p_W, Eigen::Vector3d& v_W) const {
    v_W.setZero();
    if (t >= end_s()) {
      p_W = end_W();
      return;
    }
    const auto next = std::upper_bound(points_.begin(), points_.end(), t,
                                       [](double s, const Waypoint& w) { return s < w.t; });
    const Waypoint& b = *next;
    const Waypoint& a = *(next - 1);
    const double T = b.t - a.t, s = (t - a.t) / T;
    p_W = a.p_W + (b.p_W - a.p_W) * (s * s * (3.0 - 2.0 * s));
    v_W = (b.p_W - a.p_W) * (6.0 * s * (1.0 - s) / T);
  }

 private:
  std::vector<Waypoint> points_;
};

// world <-> device frame: p_W = offset + R (scale p_D)
std::size_t soft_index(const SceneModel& scene, const std::string& name) {
  for (std::size_t i = 0; i < scene.soft.size(); ++i)
    if (scene.soft[i]->name == name) return i;
  std::string names;
  for (const auto& s : scene.soft) names += (names.empty() ? "" : ", ") + s->name;
  throw InputError(scene.def.file, 0, 0, "--object",
                   "'" + name + "' is not a soft object of the scene (" +
                       (names.empty() ? "it has none" : "soft: " + names) + ")");
}

void require(bool ok, const std::string& field, const std::string& what) {
  if (!ok) throw InputError("", 0, 0, field, what);
}

// the settled surface, world frame, with smooth normals
engine::TriangleMesh settled_surface(const engine::SoftWorld& soft, std::size_t body) {
  engine::TriangleMesh mesh;
  mesh.triangles = soft.model(body).surface.triangles;
  for (const Eigen::Vector3d& p : soft.surface_W(body)) mesh.vertices.push_back(p.cast<float>());
  engine::compute_vertex_normals(mesh);
  return mesh;
}

// the footprint's outline: the convex hull of the vertices seen from above (monotone chain)
std::vector<Eigen::Vector2d> outline_of(const engine::TriangleMesh& mesh) {
  std::vector<Eigen::Vector2d> p;
  for (const Eigen::Vector3f& v : mesh.vertices) p.emplace_back(v.x(), v.y());
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> hull(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {  // lower
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {  // upper
    while (k >= lower && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k);  // closed: the last point is the first
  return hull;
}

// where a vertical line at (x, y) meets the settled surface from above, with the smooth
// normal there; on the upper surface when that normal is steep enough
class SurfaceProbe {
 public:
  explicit SurfaceProbe(const engine::TriangleMesh& surface) : mesh_(surface), bvh_(mesh_) {
    lo_ = Eigen::Vector3d::Constant(1e300);
    hi_ = -lo_;
    for (const Eigen::Vector3f& v : mesh_.vertices) {
      lo_ = lo_.cwiseMin(v.cast<double>());
      hi_ = hi_.cwiseMax(v.cast<double>());
    }
  }
  const Eigen::Vector3d& lo() const { return lo_; }
  const Eigen::Vector3d& hi() const { return hi_; }
  PalpationPoint at(double x, double y, double min_normal_z) const {
    PalpationPoint pt;
    const Eigen::Vector3d a(x, y, hi_.z() + 0.01), b(x, y, lo_.z() - 0.01);
    const engine::RayHit hit = bvh_.cast(a, b);
    if (!hit.hit) return pt;
    const auto& tri = mesh_.triangles[hit.triangle];
    const auto& n = mesh_.vertex_normals;
    pt.normal_W = ((1.0 - hit.u - hit.v) * n[tri[0]] + hit.u * n[tri[1]] + hit.v * n[tri[2]])
                      .cast<double>()
                      .normalized();
    pt.surface_W = a + hit.t * (b - a);
    pt.scanned = pt.normal_W.z() >= min_normal_z;
    return pt;
  }

 private:
  engine::TriangleMesh mesh_;
  engine::MeshBvh bvh_;
  Eigen::Vector3d lo_, hi_;
};

// the grid over the footprint's box, square cells
void lay_grid(const SurfaceProbe& probe, const PalpationDef& def, PalpationMap& map) {
  const Eigen::Vector2d extent = (probe.hi() - probe.lo()).head<2>();
  const Eigen::Vector2d centre = 0.5 * (probe.hi() + probe.lo()).head<2>();
  map.grid = def.grid;
  map.spacing_m = extent.maxCoeff() / def.grid;
  map.first_xy = centre - Eigen::Vector2d::Constant(0.5 * (def.grid - 1) * map.spacing_m);
  map.points.clear();
  for (int iy = 0; iy < def.grid; ++iy) {
    for (int ix = 0; ix < def.grid; ++ix) {
      map.points.push_back(probe.at(map.x(ix), map.y(iy), def.min_normal_z));
      map.scanned += map.points.back().scanned ? 1 : 0;
    }
  }
}

// the order of the presses: along x, back and forth row by row
std::vector<int> serpentine(const PalpationMap& map) {
  std::vector<int> order;
  for (int iy = 0; iy < map.grid; ++iy) {
    for (int k = 0; k < map.grid; ++k) {
      const int ix = iy % 2 == 0 ? k : map.grid - 1 - k;
      if (map.at(ix, iy).scanned) order.push_back(iy * map.grid + ix);
    }
  }
  return order;
}

// over from a to b: up, across, down, with a hop above the higher of the two
void travel(ScanPath& path, const Eigen::Vector3d& b, double speed) {
  const Eigen::Vector3d a = path.end_W();
  const double across = (b - a).head<2>().norm();
  const double top = std::max(a.z(), b.z()) + std::clamp(0.25 * across, 0.002, 0.015);
  const Eigen::Vector3d up(a.x(), a.y(), top), over(b.x(), b.y(), top);
  path.go_to(up, (top - a.z()) / speed);
  path.go_to(over, across / speed);
  path.go_to(b, (top - b.z()) / speed);
}

// the mean normal force and depth over the averaging window, one tick at a time
void measure(engine::Engine& engine, double tick, const PalpationDef& def, PalpationPoint& pt) {
  const long ticks = std::max(1L, std::lround(def.average_s / tick));
  const Eigen::Vector3d touching_W = pt.surface_W + def.proxy_radius_m * pt.normal_W;
  double force = 0.0, depth = 0.0;
  bool contact = true;
  for (long k = 0; k < ticks; ++k) {
    engine.run_for(tick);
    const engine::HapticState& s = engine.haptic().state();
    force += s.force_W.dot(pt.normal_W);
    depth += (touching_W - s.tool_W).dot(pt.normal_W);
    contact = contact && s.in_contact;
  }
  pt.force_n = force / static_cast<double>(ticks);
  pt.depth_m = depth / static_cast<double>(ticks);
  pt.in_contact = contact;
}

// one press: over to the gap above the point, down to the depth, hold, measure, lift
void press(engine::Engine& eng, ScanPath& path, double tick, const PalpationDef& def,
           PalpationPoint& pt) {
  const double r = def.proxy_radius_m;
  const Eigen::Vector3d gap_W = pt.surface_W + (r + def.clearance_m) * pt.normal_W;
  const Eigen::Vector3d pressed_W = pt.surface_W + (r - def.depth_m) * pt.normal_W;
  travel(path, gap_W, def.travel_speed_m_s);
  path.go_to(pressed_W, def.press_s);
  path.hold(def.hold_s);
  const double measure_from = path.end_s() - def.average_s;
  path.go_to(gap_W, def.lift_s);
  eng.run_for(measure_from - eng.haptic().state().t);
  measure(eng, tick, def, pt);
}

// the stiffest of the points pressed, when it is stiffer than `force` (which it replaces)
void take_stiffest(const std::vector<PalpationPoint>& points, Eigen::Vector3d& p_W, double& force) {
  for (const PalpationPoint& pt : points) {
    if (pt.scanned && pt.force_n > force) {
      force = pt.force_n;
      p_W = pt.surface_W;
    }
  }
}

}  // namespace

void check(const PalpationDef& def, const SceneModel& scene) {
  (void)soft_index(scene, def.object);
  require(engine::simulated_device_model(scene.def.device).has_value(), "device",
          "'" + scene.def.device + "': palpate runs the simulated device (sim or sim:MODEL)");
  require(def.depth_m >= 1e-4 && def.depth_m <= 0.03, "--depth", "expected 0.0001 <= D <= 0.03 m");
  require(def.grid >= 2 && def.grid <= 64, "--grid", "expected 2 <= N <= 64");
  require(def.proxy_radius_m >= 0.0 && def.proxy_radius_m <= 0.02, "proxy_radius_m",
          "expected 0 <= r <= 0.02 m");
  require(def.min_normal_z > 0.0 && def.min_normal_z <= 1.0, "min_normal_z",
          "expected 0 < n_z <= 1");
  for (const double s : {def.press_s, def.hold_s, def.lift_s, def.settle_s})
    require(s >= 1e-3 && s <= 10.0, "timing", "expected 0.001 <= s <= 10");
  require(def.average_s >= 1e-3 && def.average_s <= def.hold_s, "average_s",
          "expected 0.001 s <= average_s <= hold_s");
  require(def.travel_speed_m_s > 0.0 && def.travel_speed_m_s <= 1.0, "travel_speed_m_s",
          "expected 0 < v <= 1 m/s");
  require(def.clearance_m >= 0.0 && def.clearance_m <= 0.05, "clearance_m",
          "expected 0 <= c <= 0.05 m");
  require(def.hand_stiffness_n_per_m > 0.0 && def.hand_damping_n_s_per_m >= 0.0, "hand",
          "expected a positive stiffness and a damping >= 0");
}

PalpationMap palpate(const SceneModel& scene, const PalpationDef& def) {
  check(def, scene);
  const auto wall0 = std::chrono::steady_clock::now();
  const std::size_t body = soft_index(scene, def.object);
  const engine::WorkspaceMap& ws = scene.def.workspace;

  // the device, held by a hand that follows the scan path, starting above the object
  Eigen::Vector3d top_W = Eigen::Vector3d::Constant(-1e300);
  for (const Eigen::Vector3d& p : scene.soft[body]->mesh.nodes()) top_W = top_W.cwiseMax(p);
  Eigen::Vector3d centre_W = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& p : scene.soft[body]->mesh.nodes()) centre_W += p;
  centre_W /= static_cast<double>(scene.soft[body]->mesh.node_count());
  const Eigen::Vector3d start_W(centre_W.x(), centre_W.y(), top_W.z() + 0.02);
  auto path = std::make_shared<ScanPath>(start_W);
  path->hold(def.settle_s);
  device::SimDef sd;
  sd.virtual_time = true;
  sd.start_position = ws.to_device(start_W);
  device::SimDevice joints(*engine::simulated_device_model(scene.def.device), sd);
  joints.open();
  device::HandDef hand;
  hand.active = true;
  hand.stiffness_n_per_m = def.hand_stiffness_n_per_m;
  hand.damping_n_s_per_m = def.hand_damping_n_s_per_m;
  hand.target = [path, ws](double t, Eigen::Vector3d& p_D, Eigen::Vector3d& v_D) {
    Eigen::Vector3d p_W, v_W;
    path->at(t, p_W, v_W);
    p_D = ws.to_device(p_W);
    v_D = ws.velocity_to_device(v_W);
  };
  hand.wrist = [](double) { return Eigen::Vector3d::Zero(); };  // the fingertip held level
  joints.set_hand(hand);
  engine::EngineDef ed = engine::engine_def_for(scene);
  ed.frame_rate_hz = 0.0;
  ed.haptic.proxy.radius = def.proxy_radius_m;
  device::KinematicDevice dev(joints, engine::kinematic_def_of(ed.haptic));
  engine::Engine eng(scene, dev, ed);

  // settle, then the grid on the settled surface
  eng.run_for(def.settle_s);
  PalpationMap map;
  map.depth_m = def.depth_m;
  const engine::TriangleMesh surface = settled_surface(*eng.soft(), body);
  map.outline_xy = outline_of(surface);
  const SurfaceProbe probe(surface);
  lay_grid(probe, def, map);
  if (map.scanned == 0) {
    throw InputError(scene.def.file, 0, 0, "--object",
                     def.object + ": no grid point lies on its upper surface");
  }

  // the grid, row by row; then the eight points half a cell round its stiffest one
  const double tick = 1.0 / ed.haptic.rate_hz;
  for (const int i : serpentine(map)) press(eng, *path, tick, def, map.points[i]);
  map.max_grid_force_n = -std::numeric_limits<double>::infinity();
  take_stiffest(map.points, map.stiffest_grid_point_W, map.max_grid_force_n);
  for (int k = 0; k < 9 && def.refine; ++k) {
    const Eigen::Vector2d d(k % 3 - 1, k / 3 - 1);
    if (k == 4) continue;  // the grid point itself
    const Eigen::Vector2d xy = map.stiffest_grid_point_W.head<2>() + 0.5 * map.spacing_m * d;
    map.refined.push_back(probe.at(xy.x(), xy.y(), def.min_normal_z));
    if (map.refined.back().scanned) press(eng, *path, tick, def, map.refined.back());
  }
  map.stiffest_point_W = map.stiffest_grid_point_W;
  map.max_force_n = map.max_grid_force_n;
  take_stiffest(map.refined, map.stiffest_point_W, map.max_force_n);
  eng.run_for(path->end_s() - eng.haptic().state().t);

  // the counters
  map.duration_s = eng.haptic().state().t;
  map.soft_steps = eng.soft()->body(body).steps();
  map.soft_faults = eng.soft()->body(body).faults();
  const engine::LoopCounters& c = eng.haptic().counters();
  map.haptic_faults = c.device_faults + c.kinematic_faults + c.joint_limit_faults + c.non_finite +
                      c.runaway + c.watchdog_events;
  map.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return map;
}

}  // namespace hapto::lab
