// touch_probe.cpp: press, slide, measure.
#include "hapto/lab/touch_probe.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <vector>

#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/haptics/proxy.hpp"

namespace hapto::lab {

TouchResult run_touch_probe(const engine::TriangleMesh& mesh, const TouchDef& def) {
  TouchResult out;
  // the world: the mesh alone, with the probe's stiffness
  engine::HapticWorldDef wd;
  engine::Material mat;
  mat.stiffness_n_per_m = def.stiffness;
  auto bvh = std::make_shared<const engine::MeshBvh>(mesh);
  out.bvh_build_ms = bvh->build_ms();
  out.triangles = mesh.triangles.size();
  wd.meshes.push_back({bvh, Eigen::Isometry3d::Identity(), mat});
  const engine::HapticWorld world(std::move(wd));

  // the device stages of the tick, at the workspace centre
  const device::DeviceModel model = device::default_device_model();
  const device::LumpedGravity gravity = device::LumpedGravity::from_point_mass(model);
  const Eigen::Vector3d alpha =
      device::inverse_kinematics(model.geometry, model.workspace.centre).alpha;

  const double R = def.sphere_radius, r_in = R - def.depth;
  engine::ProxyDef pdef;
  pdef.radius = def.proxy_radius;
  engine::ProxyState s;
  s.position = Eigen::Vector3d(0, 0, R + 0.005 + def.proxy_radius);
  // every sliding tick's time, for exact quantiles (the loop's 0.1 us histogram would
  // round sub-microsecond ticks to its bins)
  std::vector<double> ticks;
  ticks.reserve(static_cast<std::size_t>(std::max(0, def.ticks)));
  double sum_f = 0.0;
  long n_f = 0;
  const int total = def.press_ticks + def.ticks;
  const double omega = def.speed_m_per_s / r_in;  // [rad/s]
  for (int k = 0; k < total; ++k) {
    // the scripted device: press along -z, then a tilted great circle
    Eigen::Vector3d x;
    if (k < def.press_ticks) {
      const double f = static_cast<double>(k + 1) / def.press_ticks;
      const double z0 = R + 0.005 + def.proxy_radius;
      x = Eigen::Vector3d(0, 0, z0 + f * (r_in - z0));
    } else {
      const double a = omega * 1e-3 * (k - def.press_ticks);
      const Eigen::Vector3d u = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.2 * a, Eigen::Vector3d::UnitX()) *
                                Eigen::Vector3d(std::sin(a), 0.0, std::cos(a));
      x = r_in * u;
    }
    // the timed tick: proxy, force, torque
    const auto t0 = std::chrono::steady_clock::now();
    engine::proxy_step(world, pdef, x, s);
    const engine::ContactForce cf = engine::contact_force(world, s, x, Eigen::Vector3d::Zero());
    const device::FkResult fk = device::forward_kinematics(model.geometry, alpha);
    const Eigen::Matrix3d J = device::jacobian(model.geometry, alpha, fk.p);
    const Eigen::Vector3d tau = J.transpose() * cf.force + gravity.torque(alpha, J);
    const auto t1 = std::chrono::steady_clock::now();
    if (!tau.allFinite()) ++out.contact_lost_ticks;
    if (k < def.press_ticks) continue;
    ticks.push_back(std::chrono::duration<double>(t1 - t0).count());
    // against K times the distance to the facets (untimed)
    if (!s.in_contact) {
      ++out.contact_lost_ticks;
      continue;
    }
    const engine::ClosestPoint c = bvh->closest(x, 4.0 * def.depth + 0.01);
    const double expect = def.stiffness * (c.distance + def.proxy_radius);
    const double got = cf.force.norm();
    sum_f += got;
    ++n_f;
    if (c.found && expect > 0.0)
      out.force_rel_error_max = std::max(out.force_rel_error_max, std::abs(got - expect) / expect);
  }
  out.force_mean_n = n_f ? sum_f / static_cast<double>(n_f) : 0.0;
  if (!ticks.empty()) {
    // the q-quantile: the sample at rank ceil(q n) - 1 of the sorted times
    const auto quantile = [&](double q) {
      const auto n = static_cast<double>(ticks.size());
      const auto k = static_cast<std::ptrdiff_t>(std::max(0.0, std::ceil(q * n) - 1.0));
      std::nth_element(ticks.begin(), ticks.begin() + k, ticks.end());
      return ticks[static_cast<std::size_t>(k)];
    };
    out.tick_us_p50 = 1e6 * quantile(0.5);
    out.tick_us_p99 = 1e6 * quantile(0.99);
    out.tick_us_max = 1e6 * *std::max_element(ticks.begin(), ticks.end());
  }
  return out;
}

}  // namespace hapto::lab
