// report_test.cpp: the figures of `hapto device report` for the default model.
//
// Properties (section IV and the foundation issue): the workspace box and the paper's
// sample points are reachable; FK/IK and the Jacobian agree to the stated tolerances;
// the point-mass error stays under 0.03 N m and 3 %; joint 1 opposes joints 2-3, which
// nearly coincide; the identified model is at least 10x better.
#include <gtest/gtest.h>

#include "hapto/lab/report.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::lab {
namespace {

using namespace hapto::device;

TEST(DeviceReport, DefaultModelMeetsTheFoundationFigures) {
  const DeviceReport r = make_device_report(device::testing::delta7());
  EXPECT_TRUE(r.workspace_reach.ok);
  EXPECT_TRUE(r.paper_points_reach.ok);  // Table I and Fig. 10, 5 mm around each
  EXPECT_GT(r.paper_points_reach.min_joint_margin_rad, 0.05);
  EXPECT_LE(r.fk_roundtrip_max_error_m, 1e-9);
  EXPECT_LE(r.jacobian_fd_max_rel_error, 1e-6);
  EXPECT_LT(r.gravity_max_torque_error_nm, 0.03);
  EXPECT_LT(r.gravity_max_torque_error_pct, 3.0);
  EXPECT_LE(r.identified_max_torque_error_nm, r.gravity_max_torque_error_nm / 10.0);
  EXPECT_GE(r.identification.poses, 20);
  EXPECT_TRUE(r.joint1_opposite_to_joints23);
  EXPECT_LT(r.joints23_max_difference_nm, 0.05 * r.actuation_torque_max_nm);
  EXPECT_EQ(r.trajectory.size(), 201u);
}

TEST(DeviceReport, PaperPointsAreInsideTheWorkspaceBoxOrReachable) {
  const DeviceModel& m = testing::delta7();
  for (const Eigen::Vector3d& p : table1_points()) {
    const Eigen::Vector3d d = (p - m.workspace.centre).cwiseAbs();
    EXPECT_TRUE((d.array() <= m.workspace.half_extent.array()).all()) << p.transpose();
  }
  EXPECT_EQ(inverse_kinematics(m.geometry, fig10_point(), &m.limits).status, KinStatus::ok);
}

TEST(DeviceReport, AWorseModelShowsALargerError) {
  // doubling the end-effector mass in the controller's model must show up in the report
  DeviceModel m = testing::delta7();
  m.point_mass.m_e *= 2.0;
  const DeviceReport r = make_device_report(m);
  EXPECT_GT(r.gravity_max_torque_error_nm, 0.05);
}

TEST(Capability, DefaultModelReproducesSectionVB) {
  const DeviceReport rep = make_device_report(device::testing::delta7());
  const double expect[6] = {6.0, 6.0, 6.0, 6.0, 4.0, 14.0};  // +x -x +y -y +z -z
  for (int k = 0; k < 6; ++k) {
    EXPECT_NEAR(rep.capability_centre.n[k], expect[k], 0.15 * expect[k]) << AxisForces::names[k];
  }
  // Fig. 10: about 11 N of weight before compensation, within 20 %
  EXPECT_NEAR(rep.gravity_load_fig10_n, 11.0, 0.2 * 11.0);
}

}  // namespace
}  // namespace hapto::lab
