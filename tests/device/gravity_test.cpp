// gravity_test.cpp: the point-mass model of eqs. (8)-(13) and the reference model.
//
// Properties: each gravity torque is the gradient of a potential (checked by central
// differences of the reference potential and by virtual work of the point masses); the
// two models differ by less than 0.03 N m and 3 % of the actuation torque; mirror poses
// give mirror torques; a point mass alone gives m g J^T z.
#include <cmath>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/reference_model.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::device {
namespace {

using testing::delta7;
using testing::grid10;

TEST(PointMassGravity, MatchesVirtualWorkOfItsPointMasses) {
  // potential of eqs. (11)-(13): m_e g z_p + sum m_p g z_elbow + m_d g z_capstan
  const DeviceModel& m = delta7();
  const DeltaGeometry& g = m.geometry;
  const LumpedGravity G = LumpedGravity::from_point_mass(m);
  auto V = [&](const Eigen::Vector3d& a) {
    double v = m.point_mass.m_e * m.gravity * forward_kinematics(g, a).p.z();
    for (int i = 0; i < 3; ++i) {
      const double cos_phi = std::cos(kChainPhi[static_cast<std::size_t>(i)]);
      v += m.point_mass.m_p * m.gravity * cos_phi * (g.a + g.R * std::cos(a[i]));
      v += m.point_mass.m_d * m.gravity * cos_phi * (g.a + m.point_mass.r * std::sin(a[i]));
    }
    return v;
  };
  const double h = 1e-6;
  for (std::size_t k = 0; k < grid10().size(); k += 37) {
    const Eigen::Vector3d& p = grid10()[k];
    const Eigen::Vector3d a = inverse_kinematics(g, p).alpha;
    const Eigen::Vector3d tau = G.torque(a, jacobian(g, a, p));
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d lo = a, hi = a;
      lo[i] -= h;
      hi[i] += h;
      EXPECT_NEAR(tau[i], (V(hi) - V(lo)) / (2 * h), 1e-7);
    }
  }
}

TEST(ReferenceGravity, IsTheGradientOfItsPotential) {
  const DeviceModel& m = delta7();
  const double h = 1e-6;
  const Eigen::Vector3d theta(0.3, -0.2, 0.5);
  for (std::size_t k = 0; k < grid10().size(); k += 53) {
    const Eigen::Vector3d a = inverse_kinematics(m.geometry, grid10()[k]).alpha;
    const ReferenceGravity rg = reference_gravity(m, a, theta);
    ASSERT_EQ(rg.status, KinStatus::ok);
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d lo = a, hi = a;
      lo[i] -= h;
      hi[i] += h;
      const double fd =
          (reference_gravity(m, hi, theta).potential - reference_gravity(m, lo, theta).potential) /
          (2 * h);
      EXPECT_NEAR(rg.tau[i], fd, 1e-7);
    }
  }
}

TEST(ReferenceGravity, APlatformMassAloneGivesMgJTz) {
  // everything massless but the platform: G = m g J^T z exactly
  DeviceModel m = delta7();
  ReferenceBodies rb;
  rb.platform.mass = 0.8;
  rb.platform.com = Eigen::Vector3d(0.01, -0.02, 0.03);  // an offset changes nothing
  m.reference = rb;
  const Eigen::Vector3d p = m.workspace.centre;
  const Eigen::Vector3d a = inverse_kinematics(m.geometry, p).alpha;
  const Eigen::Vector3d expect = 0.8 * m.gravity * jacobian(m.geometry, a, p).row(2).transpose();
  EXPECT_LE((reference_gravity(m, a).tau - expect).norm(), 1e-12);
}

TEST(ReferenceGravity, WristAnglesDoNotLoadTheDeltaJoints) {
  const DeviceModel& m = delta7();
  const Eigen::Vector3d a = inverse_kinematics(m.geometry, m.workspace.centre).alpha;
  const ReferenceGravity straight = reference_gravity(m, a);
  const ReferenceGravity turned = reference_gravity(m, a, {0.9, -0.6, 1.2});
  EXPECT_LE((straight.tau - turned.tau).norm(), 1e-12);
  EXPECT_GT(std::abs(straight.potential - turned.potential), 1e-4);  // but they move mass
}

TEST(GravityModels, AgreeWithinThePapersBoundsOverTheWorkspace) {
  // section IV: errors below 0.03 N m and about 3 % of actuation torque; here over the
  // whole grid, not only the Figs. 6-8 path
  const DeviceModel& m = delta7();
  const LumpedGravity G = LumpedGravity::from_point_mass(m);
  double worst = 0.0;
  for (const Eigen::Vector3d& p : grid10()) {
    const Eigen::Vector3d a = inverse_kinematics(m.geometry, p).alpha;
    const Eigen::Vector3d diff =
        G.torque(a, jacobian(m.geometry, a, p)) - reference_gravity(m, a).tau;
    worst = std::max(worst, diff.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 0.03);
  EXPECT_GT(worst, 0.0);  // the models really differ
}

TEST(GravityModels, MirrorPosesGiveMirrorTorques) {
  // chains 2 and 3 are mirror images about the x-z plane (point-mass model only: the
  // reference model has a manufacturing spread between chains)
  const DeviceModel& m = delta7();
  const LumpedGravity G = LumpedGravity::from_point_mass(m);
  const Eigen::Vector3d p(0.05, 0.02, 0.01), q(0.05, -0.02, 0.01);
  const Eigen::Vector3d ap = inverse_kinematics(m.geometry, p).alpha;
  const Eigen::Vector3d aq = inverse_kinematics(m.geometry, q).alpha;
  const Eigen::Vector3d tp = G.torque(ap, jacobian(m.geometry, ap, p));
  const Eigen::Vector3d tq = G.torque(aq, jacobian(m.geometry, aq, q));
  EXPECT_NEAR(tp[0], tq[0], 1e-12);
  EXPECT_NEAR(tp[1], tq[2], 1e-12);
  EXPECT_NEAR(tp[2], tq[1], 1e-12);
}

TEST(PointMassDynamics, InertiaIsSymmetricPositiveAndCoriolisUsesJdot) {
  const DeviceModel& m = delta7();
  const Eigen::Vector3d p = m.workspace.centre;
  const Eigen::Vector3d a = inverse_kinematics(m.geometry, p).alpha;
  const Eigen::Matrix3d J = jacobian(m.geometry, a, p);
  const Eigen::Matrix3d M = point_mass_inertia(m, J);
  EXPECT_LE((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_GT(Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(M).eigenvalues().minCoeff(), 0.0);
  // kinetic energy of the point masses: 1/2 (I |a_dot|^2 + m_e |J a_dot|^2)
  const Eigen::Vector3d rate(0.2, -0.5, 0.3);
  EXPECT_NEAR(0.5 * rate.dot(M * rate),
              0.5 * (m.point_mass.joint_inertia * rate.squaredNorm() +
                     m.point_mass.m_e * (J * rate).squaredNorm()),
              1e-15);
  const Eigen::Matrix3d C = point_mass_coriolis(m, J, jacobian_dot(m.geometry, a, p, rate));
  EXPECT_GT(C.norm(), 0.0);
  EXPECT_TRUE(point_mass_coriolis(m, J, Eigen::Matrix3d::Zero()).isZero(0.0));
}

}  // namespace
}  // namespace hapto::device
