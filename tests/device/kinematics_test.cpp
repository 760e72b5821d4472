// kinematics_test.cpp: forward/inverse kinematics and the Jacobian of the delta.
//
//   seen from the handle, looking back along -x (y to the right, z up):
//                    o  chain 1 (phi = 0, top)
//                    |
//                    +---- y
//                  .   .
//   chain 2 (120) o     o chain 3 (240 deg)
//
// Properties: FK inverts IK to 1e-9 m over the workspace grid; each rod keeps its length;
// the Jacobian equals central differences of FK; J_dot equals differences of J along a
// path; bad inputs give a status, never NaN.
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "hapto/device/model/kinematics.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::device {
namespace {

using testing::delta7;
using testing::grid10;

TEST(Kinematics, FkOfIkReturnsThePointOnTheWholeGrid) {
  const DeltaGeometry& g = delta7().geometry;
  double worst = 0.0;
  for (const Eigen::Vector3d& p : grid10()) {
    const IkResult ik = inverse_kinematics(g, p, &delta7().limits);
    ASSERT_EQ(ik.status, KinStatus::ok) << p.transpose();
    const FkResult fk = forward_kinematics(g, ik.alpha);
    ASSERT_EQ(fk.status, KinStatus::ok);
    worst = std::max(worst, (fk.p - p).norm());
  }
  EXPECT_LE(worst, 1e-9);
}

TEST(Kinematics, IkOfFkReturnsTheJointAngles) {
  const DeltaGeometry& g = delta7().geometry;
  for (const Eigen::Vector3d& p : grid10()) {
    const Eigen::Vector3d alpha = inverse_kinematics(g, p).alpha;
    const IkResult back = inverse_kinematics(g, forward_kinematics(g, alpha).p);
    EXPECT_LE((back.alpha - alpha).cwiseAbs().maxCoeff(), 1e-9);
  }
}

TEST(Kinematics, EveryRodKeepsItsLengthAndMatchesEq2) {
  const DeltaGeometry& g = delta7().geometry;
  for (const Eigen::Vector3d& p : grid10()) {
    const Eigen::Vector3d alpha = inverse_kinematics(g, p).alpha;
    for (int i = 0; i < 3; ++i) {
      // eq. (2): p = Rot(phi) (R sin a + l sin b sin g, l cos g, a + R cos a + l cos b sin g - b)
      const PassiveAngles pa = passive_angles(g, i, alpha[i], p);
      const Eigen::Vector3d local(
          g.R * std::sin(alpha[i]) + g.l * std::sin(pa.beta) * std::sin(pa.gamma),
          g.l * std::cos(pa.gamma),
          g.a + g.R * std::cos(alpha[i]) + g.l * std::cos(pa.beta) * std::sin(pa.gamma) - g.b);
      EXPECT_LE((chain_rotation(i) * local - p).norm(), 1e-12);
      EXPECT_NEAR(
          (p + chain_rotation(i) * Eigen::Vector3d(0, 0, g.b) - elbow_point(g, i, alpha[i])).norm(),
          g.l, 1e-12);
    }
  }
}

TEST(Kinematics, JacobianMatchesCentralDifferencesOfFk) {
  const DeltaGeometry& g = delta7().geometry;
  const double h = 1e-6;
  double worst = 0.0;
  for (const Eigen::Vector3d& p : grid10()) {
    const Eigen::Vector3d alpha = inverse_kinematics(g, p).alpha;
    const Eigen::Matrix3d J = jacobian(g, alpha, p);
    Eigen::Matrix3d J_fd;
    for (int k = 0; k < 3; ++k) {
      Eigen::Vector3d lo = alpha, hi = alpha;
      lo[k] -= h;
      hi[k] += h;
      J_fd.col(k) = (forward_kinematics(g, hi).p - forward_kinematics(g, lo).p) / (2 * h);
    }
    worst = std::max(worst, (J - J_fd).cwiseAbs().maxCoeff() / J.cwiseAbs().maxCoeff());
  }
  EXPECT_LE(worst, 1e-6);
}

TEST(Kinematics, JacobianDotMatchesDifferencesAlongAPath) {
  const DeltaGeometry& g = delta7().geometry;
  const Eigen::Vector3d alpha0 = inverse_kinematics(g, delta7().workspace.centre).alpha;
  const Eigen::Vector3d rate(0.7, -0.4, 0.25);  // [rad/s]
  const double h = 1e-6;
  auto J_at = [&](double t) {
    const Eigen::Vector3d a = alpha0 + rate * t;
    return jacobian(g, a, forward_kinematics(g, a).p);
  };
  const Eigen::Matrix3d J_dot_fd = (J_at(h) - J_at(-h)) / (2 * h);
  const Eigen::Matrix3d J_dot = jacobian_dot(g, alpha0, forward_kinematics(g, alpha0).p, rate);
  EXPECT_LE((J_dot - J_dot_fd).cwiseAbs().maxCoeff(), 1e-6 * J_dot.cwiseAbs().maxCoeff());
}

TEST(Kinematics, ConditionNumberIsFiniteInsideAndGrowsTowardsSingularity) {
  const DeltaGeometry& g = delta7().geometry;
  const Eigen::Vector3d c = delta7().workspace.centre;
  const double k_centre = condition_number(jacobian(g, inverse_kinematics(g, c).alpha, c));
  EXPECT_GE(k_centre, 1.0);
  EXPECT_LT(k_centre, 10.0);
  // walking back along -x to the edge of reach, J degenerates
  Eigen::Vector3d p = c;
  double k_edge = k_centre;
  for (int step = 0; step < 10000; ++step) {
    const Eigen::Vector3d q = p - Eigen::Vector3d(1e-5, 0.0, 0.0);
    const IkResult ik = inverse_kinematics(g, q);
    if (ik.status != KinStatus::ok) break;
    p = q;
    k_edge = condition_number(jacobian(g, ik.alpha, p));
  }
  EXPECT_LT(p.x(), c.x() - 0.01);
  EXPECT_GT(k_edge, 10.0 * k_centre);
}

TEST(Kinematics, UnreachableAndBadInputsReturnAStatusNotNan) {
  const DeltaGeometry& g = delta7().geometry;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(inverse_kinematics(g, {1.0, 0.0, 0.0}).status, KinStatus::unreachable);
  EXPECT_EQ(inverse_kinematics(g, {nan, 0.0, 0.0}).status, KinStatus::not_finite);
  EXPECT_EQ(forward_kinematics(g, {inf, 0.0, 0.0}).status, KinStatus::not_finite);
  // rods too short for the spheres to meet
  DeltaGeometry short_rods = g;
  short_rods.l = 0.02;
  const FkResult far = forward_kinematics(short_rods, Eigen::Vector3d::Constant(0.3));
  EXPECT_EQ(far.status, KinStatus::unreachable);
  EXPECT_NE(far.status, KinStatus::ok);
  EXPECT_TRUE(far.p.allFinite());
  // reachable, but only beyond the joint limits
  const Eigen::Vector3d deep(0.19, 0.0, 0.0);
  const IkResult free_ik = inverse_kinematics(g, deep);
  if (free_ik.status == KinStatus::ok) {
    const bool beyond = free_ik.alpha.maxCoeff() > delta7().limits.alpha_max ||
                        free_ik.alpha.minCoeff() < delta7().limits.alpha_min;
    EXPECT_EQ(inverse_kinematics(g, deep, &delta7().limits).status,
              beyond ? KinStatus::out_of_limits : KinStatus::ok);
  }
}

TEST(Kinematics, SymmetricJointsGiveAPointOnTheAxis) {
  const DeltaGeometry& g = delta7().geometry;
  const FkResult fk = forward_kinematics(g, Eigen::Vector3d::Constant(0.3));
  ASSERT_EQ(fk.status, KinStatus::ok);
  EXPECT_NEAR(fk.p.y(), 0.0, 1e-12);
  EXPECT_NEAR(fk.p.z(), 0.0, 1e-12);
  EXPECT_GT(fk.p.x(), 0.0);
}

}  // namespace
}  // namespace hapto::device
