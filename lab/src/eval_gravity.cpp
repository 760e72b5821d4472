// eval_gravity.cpp: gravity compensation error at the Table I points (Figs. 10-11), and
// identification of the gravity parameters on the device with the sensor fixture.
#include <cmath>
#include <stdexcept>

#include "hapto/core/parallel_for.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/workspace.hpp"
#include "hapto/lab/evaluation.hpp"
#include "hapto/lab/report.hpp"

namespace hapto::lab {

namespace {

std::unique_ptr<ForceSensor> sensor_for(device::Device& dev) {
  std::unique_ptr<ForceSensor> s = builtin_force_sensor(dev);
  if (!s) {
    throw std::runtime_error("device '" + dev.capabilities().name +
                             "' has no force sensor: the experiments need the Fig. 9 fixture "
                             "(built into the simulated device; on hardware, implement "
                             "hapto::device::ForceSensor for your sensor)");
  }
  return s;
}

struct PointRun {
  Eigen::Vector3d before = Eigen::Vector3d::Zero();
  double mean = 0.0, std = 0.0;
  std::vector<double> t, fz;
};

// clamp at p; no torque for settle_s, then compensation with `gravity`
PointRun run_point(const DeviceFactory& make, const Eigen::Vector3d& p,
                   const device::LumpedGravity& gravity, const EvalDef& def, bool trace) {
  std::unique_ptr<device::Device> dev = make();
  std::unique_ptr<ForceSensor> sensor = sensor_for(*dev);
  if (!sensor->clamp(p)) throw std::runtime_error("cannot clamp the device at a Table I point");
  ImpedanceController ctl(*dev, gravity);
  const int n_settle = static_cast<int>(std::lround(def.settle_s / ctl.period_s()));
  const int n_comp = static_cast<int>(std::lround(def.compensated_s / ctl.period_s()));
  const int n_avg = static_cast<int>(std::lround(def.average_last_s / ctl.period_s()));
  PointRun out;
  double sum = 0.0, sum2 = 0.0;
  int n_before = 0;
  for (int k = 0; k < n_settle + n_comp; ++k) {
    const bool compensate = k >= n_settle;
    ctl.tick(Eigen::Vector3d::Zero(), compensate);
    const Eigen::Vector3d f = sensor->force();
    if (trace) {
      out.t.push_back((k + 1) * ctl.period_s());
      out.fz.push_back(f.z());
    }
    // the weight: the second half of the uncompensated phase
    if (!compensate && k >= n_settle / 2) {
      out.before += f;
      ++n_before;
    }
    // the residual: the last average_last_s of the compensated phase
    if (k >= n_settle + n_comp - n_avg) {
      sum += f.norm();
      sum2 += f.squaredNorm();
    }
  }
  if (n_before > 0) out.before /= n_before;
  out.mean = sum / n_avg;
  out.std = std::sqrt(std::max(0.0, sum2 / n_avg - out.mean * out.mean));
  return out;
}

}  // namespace

device::IdentificationResult identify_on_device(device::Device& device, ForceSensor& sensor,
                                                const EvalDef& def) {
  // static poses on a grid of the workspace; at rest with zero torque the sensor carries
  // the weight: 0 = -G + J^T F_on_device, F_on_device = -F_sensor, so G = -J^T F_sensor
  std::vector<device::StaticPose> poses;
  const device::DeltaGeometry& g = device.model().geometry;
  device::LumpedGravity none;
  for (const Eigen::Vector3d& p :
       device::workspace_grid(device.model().workspace, def.identification_grid_n)) {
    if (!sensor.clamp(p)) continue;
    ImpedanceController ctl(device, none);
    const int n = static_cast<int>(std::lround(def.identification_settle_s / ctl.period_s()));
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), alpha = Eigen::Vector3d::Zero();
    int m = 0;
    for (int k = 0; k < n; ++k) {
      ctl.tick(Eigen::Vector3d::Zero(), false);
      if (k >= n / 2) {
        f += sensor.force();
        alpha += ctl.last_sample().alpha;
        ++m;
      }
    }
    f /= m;
    alpha /= m;
    const device::FkResult fk = device::forward_kinematics(g, alpha);
    if (fk.status != device::KinStatus::ok) continue;
    poses.push_back({alpha, -device::jacobian(g, alpha, fk.p).transpose() * f});
  }
  sensor.release();
  return device::identify_gravity(device.model(), poses);
}

GravityResult run_gravity_experiment(const DeviceFactory& make, const EvalDef& def) {
  GravityResult out;
  // identify on a fresh device first
  {
    std::unique_ptr<device::Device> dev = make();
    std::unique_ptr<ForceSensor> sensor = sensor_for(*dev);
    const device::IdentificationResult id = identify_on_device(*dev, *sensor, def);
    out.identified = id.model;
    out.identification_poses = id.poses;
  }
  std::unique_ptr<device::Device> probe = make();
  const device::LumpedGravity nominal = device::LumpedGravity::from_point_mass(probe->model());
  probe.reset();

  // one run per point and model; the last point is Fig. 10's
  std::vector<Eigen::Vector3d> points = table1_points();
  points.push_back(fig10_point());
  const int n = static_cast<int>(points.size());
  std::vector<PointRun> runs(static_cast<std::size_t>(2 * n));
  parallel_for(2 * n, def.threads, [&](int job) {
    const int i = job / 2;
    const bool identified = job % 2 == 1;
    runs[static_cast<std::size_t>(job)] =
        run_point(make, points[static_cast<std::size_t>(i)], identified ? out.identified : nominal,
                  def, i == n - 1 && !identified);
  });
  for (int i = 0; i < n - 1; ++i) {
    GravityPoint gp;
    gp.p = points[static_cast<std::size_t>(i)];
    const PointRun& a = runs[static_cast<std::size_t>(2 * i)];
    const PointRun& b = runs[static_cast<std::size_t>(2 * i + 1)];
    gp.before_n = a.before;
    gp.residual_mean_n = a.mean;
    gp.residual_std_n = a.std;
    gp.residual_identified_mean_n = b.mean;
    gp.residual_identified_std_n = b.std;
    out.mean_residual_n += a.mean / (n - 1);
    out.mean_residual_identified_n += b.mean / (n - 1);
    out.points.push_back(gp);
  }
  const PointRun& fig10 = runs[static_cast<std::size_t>(2 * (n - 1))];
  out.fig10_load_n = -fig10.before.z();
  out.fig10_t_s = fig10.t;
  out.fig10_fz_n = fig10.fz;
  return out;
}

}  // namespace hapto::lab
