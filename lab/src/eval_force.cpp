// eval_force.cpp: static response (Figs. 12-14) and force tracking (Figs. 15-17) at the
// centre of the workspace, one fresh device per axis.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hapto/core/parallel_for.hpp"
#include "hapto/lab/evaluation.hpp"

namespace hapto::lab {

namespace {

const char* kAxisName[3] = {"x", "y", "z"};

struct Rig {
  std::unique_ptr<device::Device> dev;
  std::unique_ptr<ForceSensor> sensor;
  std::unique_ptr<ImpedanceController> ctl;
};

Rig clamp_at_centre(const DeviceFactory& make) {
  Rig r;
  r.dev = make();
  r.sensor = builtin_force_sensor(*r.dev);
  if (!r.sensor) {
    throw std::runtime_error("device '" + r.dev->capabilities().name +
                             "' has no force sensor for the Fig. 9 fixture");
  }
  if (!r.sensor->clamp(r.dev->model().workspace.centre)) {
    throw std::runtime_error("cannot clamp the device at the workspace centre");
  }
  r.ctl = std::make_unique<ImpedanceController>(
      *r.dev, device::LumpedGravity::from_point_mass(r.dev->model()));
  return r;
}

// the ramp of section V-B along one axis: up until a motor reaches nominal current, down
// through zero until one does again, back to zero
StaticAxis static_axis(const DeviceFactory& make, int axis, const EvalDef& def) {
  Rig r = clamp_at_centre(make);
  const double T = r.ctl->period_s();
  const double step = def.ramp_n_per_s * T;
  const double tau_nom = r.dev->model().joint_torque_nominal;
  const int sample_every =
      std::max(1, static_cast<int>(std::lround(1.0 / (def.sensor_rate_hz * T))));
  StaticAxis out;
  out.axis = kAxisName[axis];
  double cmd = 0.0, dir = 1.0;
  int phase = 0;  // 0 up, 1 down, 2 back to zero
  const long max_ticks = static_cast<long>(std::lround(200.0 / T));
  for (long k = 0; k < max_ticks && phase < 3; ++k) {
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    F[axis] = cmd;
    r.ctl->tick(F, true);
    const double measured = r.sensor->force()[axis];
    if (k % sample_every == 0) {
      out.t_s.push_back((k + 1) * T);
      out.command_n.push_back(cmd);
      out.measured_n.push_back(measured);
    }
    // the nominal current reached: the extreme of this direction
    const bool at_limit = r.ctl->last_torque().cwiseAbs().maxCoeff() >= tau_nom;
    if (phase == 0 && at_limit) {
      out.max_positive_n = measured;
      dir = -1.0;
      phase = 1;
    } else if (phase == 1 && at_limit && cmd < 0.0) {
      out.max_negative_n = measured;
      dir = 1.0;
      phase = 2;
    } else if (phase == 2 && cmd >= 0.0) {
      phase = 3;
    }
    cmd += dir * step;
  }
  return out;
}

// triangle 0 -> +A -> -A -> 0 over one period
double triangle(double t, double amplitude, double period) {
  const double u = std::fmod(t / period, 1.0);
  if (u < 0.25) return amplitude * 4.0 * u;
  if (u < 0.75) return amplitude * (2.0 - 4.0 * u);
  return amplitude * (4.0 * u - 4.0);
}

TrackingAxis tracking_axis(const DeviceFactory& make, int axis, const EvalDef& def) {
  Rig r = clamp_at_centre(make);
  const double T = r.ctl->period_s();
  const int sample_every =
      std::max(1, static_cast<int>(std::lround(1.0 / (def.sensor_rate_hz * T))));
  TrackingAxis out;
  out.axis = kAxisName[axis];
  const long ticks = static_cast<long>(std::lround(def.tracking_period_s / T));
  double sum2 = 0.0;
  for (long k = 0; k < ticks; ++k) {
    const double t = k * T;
    Eigen::Vector3d F = Eigen::Vector3d::Zero();
    F[axis] = triangle(t, def.tracking_amplitude_n, def.tracking_period_s);
    r.ctl->tick(F, true);
    if (k % sample_every == 0) {
      const double measured = r.sensor->force()[axis];
      const double err = measured - F[axis];
      out.t_s.push_back(t);
      out.command_n.push_back(F[axis]);
      out.measured_n.push_back(measured);
      sum2 += err * err;
      out.max_error_n = std::max(out.max_error_n, std::abs(err));
    }
  }
  out.rms_error_n = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, out.t_s.size())));
  return out;
}

}  // namespace

StaticResult run_static_experiment(const DeviceFactory& make, const EvalDef& def) {
  StaticResult out;
  parallel_for(3, def.threads, [&](int axis) {
    out.axes[static_cast<std::size_t>(axis)] = static_axis(make, axis, def);
  });
  for (std::size_t a = 0; a < 3; ++a) {
    out.max_continuous_force_n[2 * a] = std::abs(out.axes[a].max_positive_n);
    out.max_continuous_force_n[2 * a + 1] = std::abs(out.axes[a].max_negative_n);
  }
  return out;
}

TrackingResult run_tracking_experiment(const DeviceFactory& make, const EvalDef& def) {
  TrackingResult out;
  parallel_for(3, def.threads, [&](int axis) {
    out.axes[static_cast<std::size_t>(axis)] = tracking_axis(make, axis, def);
  });
  return out;
}

}  // namespace hapto::lab
