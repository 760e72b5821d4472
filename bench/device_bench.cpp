// device_bench.cpp: per-call cost of the kinematics and gravity stages of the haptic tick.
#include <benchmark/benchmark.h>

#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/model/reference_model.hpp"
#include "hapto/device/sim/sim_device.hpp"

namespace {

using namespace hapto::device;

const DeviceModel& model() {
  static const DeviceModel m = default_device_model();
  return m;
}

// a small cycle of poses so that branch prediction sees realistic variety
struct Poses {
  std::vector<Eigen::Vector3d> p, alpha;
  Poses() {
    const Workspace& ws = model().workspace;
    for (int k = 0; k < 64; ++k) {
      const double t = 0.1 * k;
      const Eigen::Vector3d q =
          ws.centre + 0.7 * ws.half_extent.cwiseProduct(
                                Eigen::Vector3d(std::sin(t), std::cos(1.3 * t), std::sin(0.7 * t)));
      p.push_back(q);
      alpha.push_back(inverse_kinematics(model().geometry, q).alpha);
    }
  }
};
const Poses& poses() {
  static const Poses s;
  return s;
}

void BM_ForwardKinematics(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(forward_kinematics(model().geometry, poses().alpha[k++ & 63]));
  }
}
BENCHMARK(BM_ForwardKinematics);

// the haptic tick's FK: the joint-limit check in front of it (issue 20)
void BM_ForwardKinematicsWithLimits(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(
        forward_kinematics(model().geometry, poses().alpha[k++ & 63], model().limits));
  }
}
BENCHMARK(BM_ForwardKinematicsWithLimits);

void BM_InverseKinematics(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(inverse_kinematics(model().geometry, poses().p[k++ & 63]));
  }
}
BENCHMARK(BM_InverseKinematics);

void BM_Jacobian(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state) {
    const std::size_t i = k++ & 63;
    benchmark::DoNotOptimize(jacobian(model().geometry, poses().alpha[i], poses().p[i]));
  }
}
BENCHMARK(BM_Jacobian);

void BM_GravityTorquePointMass(benchmark::State& state) {
  const LumpedGravity G = LumpedGravity::from_point_mass(model());
  const Eigen::Matrix3d J = jacobian(model().geometry, poses().alpha[0], poses().p[0]);
  std::size_t k = 0;
  for (auto _ : state) benchmark::DoNotOptimize(G.torque(poses().alpha[k++ & 63], J));
}
BENCHMARK(BM_GravityTorquePointMass);

// what the haptic tick does per sample: FK, J and the compensation torque
void BM_FkJacobianGravity(benchmark::State& state) {
  const LumpedGravity G = LumpedGravity::from_point_mass(model());
  std::size_t k = 0;
  for (auto _ : state) {
    const Eigen::Vector3d& a = poses().alpha[k++ & 63];
    const FkResult fk = forward_kinematics(model().geometry, a);
    const Eigen::Matrix3d J = jacobian(model().geometry, a, fk.p);
    benchmark::DoNotOptimize(G.torque(a, J));
  }
}
BENCHMARK(BM_FkJacobianGravity);

void BM_ConditionNumber(benchmark::State& state) {
  const Eigen::Matrix3d J = jacobian(model().geometry, poses().alpha[3], poses().p[3]);
  for (auto _ : state) benchmark::DoNotOptimize(condition_number(J));
}
BENCHMARK(BM_ConditionNumber);

// the reference model (automatic differentiation through all links): not for the tick
void BM_ReferenceGravity(benchmark::State& state) {
  std::size_t k = 0;
  for (auto _ : state)
    benchmark::DoNotOptimize(reference_gravity(model(), poses().alpha[k++ & 63]));
}
BENCHMARK(BM_ReferenceGravity);

// the simulated device: one haptic period (1 ms = 10 RK4 steps of the reference plant)
void BM_SimDeviceMillisecond(benchmark::State& state) {
  SimDef def;
  def.plant.cable = state.range(0) != 0;
  SimDevice dev(model(), def);
  dev.open();
  dev.clamp_to_sensor(model().workspace.centre);  // the experiments' fixture holds it
  const LumpedGravity G = LumpedGravity::from_point_mass(model());
  JointCommand cmd;
  JointSample s;
  for (auto _ : state) {
    // compensate gravity, as the experiments do
    dev.read(s);
    const FkResult fk = forward_kinematics(model().geometry, s.alpha);
    cmd.tau = G.torque(s.alpha, jacobian(model().geometry, s.alpha, fk.p));
    dev.write(cmd);
    dev.advance(1e-3);
  }
  if ((dev.plant().position() - model().workspace.centre).norm() > 0.01) {
    state.SkipWithError("the device left the fixture");
  }
  state.counters["x_real_time"] = benchmark::Counter(1e-3 * static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimDeviceMillisecond)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
