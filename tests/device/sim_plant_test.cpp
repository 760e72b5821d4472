// sim_plant_test.cpp: the simulated device's plant.
//
// Setup: the default delta7 model as the plant (reference model), integrated by RK4 at
// 10 kHz in virtual time.
// Properties: its gravity equals the automatic differentiation of the reference
// potential; its mass matrix is symmetric positive definite and reduces to m J^T J for a
// lone platform mass; with friction off, the change of kinetic plus potential energy
// equals the work of the motors and the hand over 10 s; runs are bit-for-bit repeatable;
// torque limits and the current lag hold; quantized encoders report whole counts.
#include <cmath>
#include <cstring>
#include <ctime>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/reference_dynamics.hpp"
#include "hapto/device/model/reference_model.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::device {
namespace {

using testing::delta7;
using testing::grid10;

constexpr double kPi = 3.14159265358979323846;

TEST(ReferenceDynamics, GravityEqualsTheDifferentiatedPotential) {
  for (std::size_t k = 0; k < grid10().size(); k += 29) {
    const Eigen::Vector3d a = inverse_kinematics(delta7().geometry, grid10()[k]).alpha;
    ReferenceDynamics d;
    ASSERT_TRUE(reference_dynamics(delta7(), a, d));
    EXPECT_LE((d.G - reference_gravity(delta7(), a).tau).norm(), 1e-10);
  }
}

TEST(ReferenceDynamics, MassMatrixIsSymmetricPositiveAndExactForAPointMass) {
  for (std::size_t k = 0; k < grid10().size(); k += 41) {
    const Eigen::Vector3d a = inverse_kinematics(delta7().geometry, grid10()[k]).alpha;
    ReferenceDynamics d;
    ASSERT_TRUE(reference_dynamics(delta7(), a, d));
    EXPECT_LE((d.M - d.M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * d.M.norm());
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(d.M).eigenvalues().minCoeff(), 0.0);
  }
  DeviceModel m = delta7();
  m.reference = ReferenceBodies{};
  m.reference.handle.mass = 0.7;
  const Eigen::Vector3d a = inverse_kinematics(m.geometry, m.workspace.centre).alpha;
  ReferenceDynamics d;
  ASSERT_TRUE(reference_dynamics(m, a, d));
  EXPECT_LE((d.M - 0.7 * d.J.transpose() * d.J).norm(), 1e-14);
}

TEST(ReferenceDynamics, RodKineticEnergyMatchesFiniteDifferencesOfItsPose) {
  // a model with only the rods: 1/2 a'^T M a' against the rods' com speed and spin from
  // positions at t +- h along a joint-space path
  DeviceModel m = delta7();
  const LinkBody rod = m.reference.rod;
  m.reference = ReferenceBodies{};
  m.reference.rod = rod;
  m.reference.rod.inertia.setZero();  // translation only: com speed is easy to difference
  const Eigen::Vector3d a0 = inverse_kinematics(m.geometry, m.workspace.centre).alpha;
  const Eigen::Vector3d rate(0.4, -0.3, 0.2);
  ReferenceDynamics d;
  ASSERT_TRUE(reference_dynamics(m, a0, d));
  const double T = 0.5 * rate.dot(d.M * rate);
  // com of the rod of chain i at alpha, as placed in reference_model.cpp
  auto com = [&](const Eigen::Vector3d& a, int i) {
    const DeltaGeometry& g = m.geometry;
    const Eigen::Vector3d p = forward_kinematics(g, a).p;
    const Eigen::Vector3d e(g.R * std::sin(a[i]), 0, g.a + g.R * std::cos(a[i]));
    const Eigen::Vector3d end = chain_rotation(i).transpose() * p + Eigen::Vector3d(0, 0, g.b);
    const Eigen::Vector3d u = (end - e) / g.l;
    const double gamma = std::acos(u.y()), beta = std::atan2(u.x(), u.z());
    const Eigen::Matrix3d R = chain_rotation(i) *
                              Eigen::AngleAxisd(beta, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(gamma, Eigen::Vector3d::UnitX());
    return Eigen::Vector3d(chain_rotation(i) * e + R * rod.com);
  };
  const double h = 1e-6;
  double T_fd = 0.0;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = (com(a0 + h * rate, i) - com(a0 - h * rate, i)) / (2 * h);
    T_fd += 0.5 * 2.0 * rod.mass * v.squaredNorm();  // two rods per chain
  }
  EXPECT_NEAR(T, T_fd, 1e-8 * T_fd);
}

// friction off, scripted torques and a scripted hand: dE = W_motor + W_hand
TEST(SimPlant, EnergyBalanceOverTenSecondsWithFrictionOff) {
  SimDef def;
  def.plant.viscous_nm_s_per_rad = 0.0;
  def.plant.coulomb_nm = 0.0;
  def.plant.cable = false;  // its damping would dissipate (checked separately below)
  def.quantize_encoders = false;
  SimDevice dev(delta7(), def);
  dev.open();
  const Eigen::Vector3d c = delta7().workspace.centre;
  HandDef hand;
  hand.active = true;
  hand.target = [c](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double w = 2 * kPi * 0.5;
    p = c + Eigen::Vector3d(0.01 * std::sin(w * t), 0.02 * std::sin(1.3 * w * t),
                            0.015 * std::cos(0.7 * w * t) - 0.015);
    v = Eigen::Vector3d(0.01 * w * std::cos(w * t), 0.026 * w * std::cos(1.3 * w * t),
                        -0.0105 * w * std::sin(0.7 * w * t));
  };
  dev.set_hand(hand);
  const SimPlant& plant = dev.plant();
  const double E0 = plant.kinetic_energy() + plant.potential_energy();
  for (int tick = 0; tick < 10000; ++tick) {
    const double t = 1e-3 * tick;
    JointCommand cmd;
    cmd.tau =
        Eigen::Vector3d(0.05 * std::sin(3 * t), 0.04 * std::cos(2 * t), 0.03 * std::sin(5 * t + 1));
    cmd.tau += LumpedGravity::from_point_mass(delta7()).torque(
        plant.alpha(), jacobian(delta7().geometry, plant.alpha(), plant.position()));
    dev.write(cmd);
    dev.advance(1e-3);
  }
  const double dE = plant.kinetic_energy() + plant.potential_energy() - E0;
  const double W = plant.motor_work() + plant.hand_work();
  const double scale = std::abs(plant.motor_work()) + std::abs(plant.hand_work());
  EXPECT_GT(scale, 0.01);  // real work was done
  EXPECT_LE(std::abs(dE - W), 1e-5 * scale) << "dE " << dE << " W " << W;
  EXPECT_NEAR(dev.time(), 10.0, 1e-9);
}

TEST(SimPlant, RunsAreBitForBitRepeatable) {
  auto run = [] {
    SimDevice dev(delta7());
    dev.open();
    JointSample s;
    for (int k = 0; k < 300; ++k) {
      JointCommand cmd;
      cmd.tau = Eigen::Vector3d(0.1 * std::sin(0.01 * k), 0.05, -0.02);
      dev.write(cmd);
      dev.advance(1e-3);
      dev.read(s);
    }
    return dev.plant().state();
  };
  const SimPlant::State a = run(), b = run();
  EXPECT_EQ(std::memcmp(a.data(), b.data(), sizeof(double) * SimPlant::kStates), 0);
}

TEST(SimPlant, CurrentLoopLagsAndTorqueSaturatesAtPeak) {
  SimDevice dev(delta7());
  dev.open();
  dev.clamp_to_sensor(delta7().workspace.centre);
  JointCommand cmd;
  cmd.tau = Eigen::Vector3d(10.0, 0.0, 0.0);  // far beyond the peak
  dev.write(cmd);
  EXPECT_EQ(dev.command_counters().saturated, 1u);
  const double lag = dev.plant().def().current_lag_s;
  dev.advance(lag);  // one time constant: 1 - 1/e of the way
  const double peak = delta7().joint_torque_peak;
  EXPECT_NEAR(dev.plant().motor_torque()[0], peak * (1 - std::exp(-1.0)), 0.01 * peak);
  dev.advance(20 * lag);
  EXPECT_NEAR(dev.plant().motor_torque()[0], peak, 1e-6 * peak);
}

TEST(SimDevice, EncodersReportWholeCountsAndNanBecomesZero) {
  SimDevice dev(delta7());
  dev.open();
  JointSample s;
  ASSERT_TRUE(dev.read(s));
  const double per_count =
      2 * kPi / (delta7().drive.encoder_counts_per_rev * delta7().drive.capstan_ratio);
  for (int i = 0; i < 3; ++i) {
    const double counts = s.alpha[i] / per_count;
    EXPECT_NEAR(counts, std::round(counts), 1e-6);
    EXPECT_NEAR(s.alpha[i], dev.plant().alpha()[i], 0.5 * per_count + 1e-12);
  }
  JointCommand bad;
  bad.tau = Eigen::Vector3d(0.1, std::nan(""), 0.0);
  dev.write(bad);
  EXPECT_EQ(dev.command_counters().non_finite, 1u);
  EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
}

// the scripted hand pulls the handle 2 cm along y over a second; the device follows
TEST(SimDevice, ScriptedHandLeadsTheHandle) {
  SimDevice dev(testing::delta7());
  dev.open();
  const Eigen::Vector3d c = testing::delta7().workspace.centre;
  HandDef hand;
  hand.active = true;
  hand.target = [c](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double s = std::min(t, 1.0);
    p = c + Eigen::Vector3d(0.0, 0.02 * s, 0.0);
    v = Eigen::Vector3d(0.0, t < 1.0 ? 0.02 : 0.0, 0.0);
  };
  dev.set_hand(hand);
  const LumpedGravity G = LumpedGravity::from_point_mass(testing::delta7());
  JointSample s;
  for (int k = 0; k < 1500; ++k) {
    dev.read(s);
    JointCommand cmd;
    cmd.tau =
        G.torque(s.alpha, jacobian(testing::delta7().geometry, s.alpha,
                                   forward_kinematics(testing::delta7().geometry, s.alpha).p));
    dev.write(cmd);
    dev.advance(1e-3);
  }
  const Eigen::Vector3d p = dev.plant().position();
  EXPECT_NEAR(p.y(), c.y() + 0.02, 2e-3);
  EXPECT_LT(std::abs(p.x() - c.x()) + std::abs(p.z() - c.z()), 3e-3);
  EXPECT_GT(dev.plant().hand_work(), 0.0);  // the hand did the pulling
}

// real time: the plant catches up with the monotonic clock on read
TEST(SimDevice, RealTimeModeFollowsTheClock) {
  SimDef def;
  def.virtual_time = false;
  SimDevice dev(testing::delta7(), def);
  dev.open();
  EXPECT_FALSE(dev.advance(1e-3));  // the caller does not drive the clock
  JointSample a, b;
  const double wall_0 = monotonic_seconds();
  ASSERT_TRUE(dev.read(a));
  const double wall_1 = monotonic_seconds();
  timespec ts{0, 30 * 1000 * 1000};
  nanosleep(&ts, nullptr);
  const double wall_2 = monotonic_seconds();
  ASSERT_TRUE(dev.read(b));
  const double wall_3 = monotonic_seconds();
  // the plant's clock moved as the wall's did between the reads (to an internal step)
  EXPECT_GE(b.t - a.t, (wall_2 - wall_1) - 1e-4);
  EXPECT_LE(b.t - a.t, (wall_3 - wall_0) + 1e-4);
  EXPECT_GT(b.sequence, a.sequence);
}

// a wall clock the test steps by hand
double g_clock_s = 0.0;
double stepped_clock() noexcept { return g_clock_s; }

// real time on a host that fell 1 s behind (a stall): the read integrates only the last
// max_catch_up_s and skips the rest, so one read costs a bounded time; its clock still
// follows the wall, and the motion equals max_catch_up_s of virtual time
TEST(SimDevice, RealTimeReadFarBehindSkipsAllButTheLastCatchUp) {
  g_clock_s = 50.0;
  SimDef def;
  def.virtual_time = false;
  def.quantize_encoders = false;
  def.wall_clock = &stepped_clock;
  SimDevice late(testing::delta7(), def);
  late.open();
  JointSample a, b;
  ASSERT_TRUE(late.read(a));
  g_clock_s += 1.0;
  ASSERT_TRUE(late.read(b));
  EXPECT_NEAR(b.t - a.t, 1.0, 1.01e-4);  // whole internal steps: within one
  EXPECT_NEAR(late.skipped_s(), 1.0 - def.max_catch_up_s, 1e-9);

  SimDef vdef;
  vdef.quantize_encoders = false;
  SimDevice ref(testing::delta7(), vdef);
  ref.open();
  JointSample r0, r;
  ASSERT_TRUE(ref.read(r0));
  ref.advance(def.max_catch_up_s);
  ASSERT_TRUE(ref.read(r));
  // unpowered, the device falls under its weight: 20 ms of that fall, not 1 s of it
  const double fall = (r.alpha - r0.alpha).norm();
  ASSERT_GT(fall, 1e-6);
  EXPECT_LT((b.alpha - r.alpha).norm(), 0.05 * fall);
  EXPECT_EQ(ref.skipped_s(), 0.0);
}

TEST(SimDevice, ACatchUpShorterThanOneStepIsRefused) {
  SimDef def;
  def.max_catch_up_s = 1e-5;
  EXPECT_THROW(SimDevice(testing::delta7(), def), std::invalid_argument);
}

}  // namespace
}  // namespace hapto::device
