// identification_test.cpp: least-squares fit of the lumped gravity parameters.
//
// Properties: the fit recovers a model that is exactly of the lumped form; from >= 20
// reference-model poses it cuts the worst torque error at least 10x below the nominal
// point-mass model on poses it never saw; poses that cannot determine the parameters
// are refused with a message.
#include <random>

#include <gtest/gtest.h>

#include "hapto/device/model/identification.hpp"
#include "hapto/device/model/reference_model.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::device {
namespace {

using testing::delta7;

std::vector<StaticPose> poses_from(const DeviceModel& m, int n, std::uint32_t seed,
                                   const LumpedGravity* truth) {
  std::mt19937 rng(seed);
  std::vector<StaticPose> out;
  const Eigen::Vector3d lo = m.workspace.centre - m.workspace.half_extent;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (static_cast<int>(out.size()) < n) {
    const Eigen::Vector3d p =
        lo + 2.0 * m.workspace.half_extent.cwiseProduct(Eigen::Vector3d(u(rng), u(rng), u(rng)));
    const IkResult ik = inverse_kinematics(m.geometry, p);
    if (ik.status != KinStatus::ok) continue;
    const Eigen::Vector3d tau = truth ? truth->torque(ik.alpha, jacobian(m.geometry, ik.alpha, p))
                                      : reference_gravity(m, ik.alpha).tau;
    out.push_back({ik.alpha, tau});
  }
  return out;
}

double worst_error(const DeviceModel& m, const LumpedGravity& model,
                   const std::vector<StaticPose>& test) {
  double worst = 0.0;
  for (const StaticPose& s : test) {
    const Eigen::Vector3d p = forward_kinematics(m.geometry, s.alpha).p;
    worst = std::max(
        worst,
        (model.torque(s.alpha, jacobian(m.geometry, s.alpha, p)) - s.tau).cwiseAbs().maxCoeff());
  }
  return worst;
}

TEST(Identification, RecoversAModelOfTheLumpedForm) {
  LumpedGravity truth;
  truth.m_e = 1.234;
  truth.c = Eigen::Vector3d(0.02, -0.011, -0.013);
  truth.s = Eigen::Vector3d(-0.03, 0.017, 0.016);
  const IdentificationResult id = identify_gravity(delta7(), poses_from(delta7(), 20, 1, &truth));
  EXPECT_NEAR(id.model.m_e, truth.m_e, 1e-9);
  EXPECT_LE((id.model.c - truth.c).norm(), 1e-9);
  EXPECT_LE((id.model.s - truth.s).norm(), 1e-9);
  EXPECT_LE(id.residual_rms_nm, 1e-10);
}

TEST(Identification, CutsTheReferenceErrorTenfoldOnUnseenPoses) {
  const DeviceModel& m = delta7();
  const IdentificationResult id = identify_gravity(m, poses_from(m, 24, 2, nullptr));
  const std::vector<StaticPose> unseen = poses_from(m, 200, 3, nullptr);
  const double nominal = worst_error(m, LumpedGravity::from_point_mass(m), unseen);
  const double fitted = worst_error(m, id.model, unseen);
  EXPECT_GT(nominal, 0.0);
  EXPECT_LE(fitted, nominal / 10.0) << "nominal " << nominal << " fitted " << fitted;
}

TEST(Identification, RefusesPosesThatCannotDetermineTheParameters) {
  const DeviceModel& m = delta7();
  EXPECT_THROW(identify_gravity(m, poses_from(m, 2, 4, nullptr)), std::invalid_argument);
  // the same pose repeated determines only three numbers
  const std::vector<StaticPose> one = poses_from(m, 1, 5, nullptr);
  const std::vector<StaticPose> same(10, one[0]);
  try {
    identify_gravity(m, same);
    FAIL() << "expected a refusal";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("determine"), std::string::npos) << e.what();
  }
  std::vector<StaticPose> bad = poses_from(m, 10, 6, nullptr);
  bad[3].tau[1] = std::nan("");
  EXPECT_THROW(identify_gravity(m, bad), std::invalid_argument);
}

}  // namespace
}  // namespace hapto::device
