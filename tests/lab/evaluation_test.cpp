// evaluation_test.cpp: the paper's section V experiments on the simulated device.
//
// Setup: the default model as a simulated device in virtual time, clamped to the Fig. 9
// sensor fixture, driven by the impedance controller of Fig. 5 at 1 kHz.
// Properties: the weight felt before compensation is the reference model's; the
// compensation residual stays below the paper's 0.7 N with the nominal point-mass model
// and below 0.1 N with gravity identified on the device; the static ramps reproduce the
// capability of section V-B; the tracking error is a fraction of the 5 N amplitude; a
// device without a sensor is refused with a message.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "hapto/device/sim/sim_device.hpp"
#include "hapto/lab/evaluation.hpp"
#include "hapto/lab/report.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::lab {
namespace {

using namespace hapto::device;

DeviceFactory sim_factory() {
  return [] {
    auto d = std::make_unique<SimDevice>(testing::delta7());
    d->open();
    return std::unique_ptr<Device>(std::move(d));
  };
}

const GravityResult& gravity() {
  static const GravityResult r = run_gravity_experiment(sim_factory());
  return r;
}

TEST(GravityExperiment, ResidualsAreBelowThePapersFigures) {
  const GravityResult& r = gravity();
  ASSERT_EQ(r.points.size(), 9u);
  for (const GravityPoint& p : r.points) {
    std::printf("  (%.3f %.3f %.3f) before %.2f N  nominal %.3f +- %.3f  identified %.3f +- %.3f\n",
                p.p.x(), p.p.y(), p.p.z(), p.before_n.norm(), p.residual_mean_n, p.residual_std_n,
                p.residual_identified_mean_n, p.residual_identified_std_n);
    EXPECT_GT(p.before_n.norm(), 3.0);  // the weight is really there before compensation
    EXPECT_LT(p.residual_mean_n, 0.7);
    EXPECT_LT(p.residual_identified_mean_n, 0.2);
  }
  EXPECT_LT(r.mean_residual_n, 0.7);
  EXPECT_LT(r.mean_residual_identified_n, 0.1);
  EXPECT_LT(r.mean_residual_identified_n, r.mean_residual_n);
  EXPECT_GE(r.identification_poses, 20);
}

TEST(GravityExperiment, Fig10LoadMatchesTheReferenceModel) {
  const GravityResult& r = gravity();
  const DeviceReport rep = make_device_report(testing::delta7());
  EXPECT_NEAR(r.fig10_load_n, rep.gravity_load_fig10_n, 0.02 * rep.gravity_load_fig10_n);
  ASSERT_FALSE(r.fig10_fz_n.empty());
  // the curve: about -load before compensation, near zero at the end
  EXPECT_NEAR(r.fig10_fz_n[r.fig10_fz_n.size() / 4], -r.fig10_load_n, 0.5);
  EXPECT_LT(std::abs(r.fig10_fz_n.back()), 0.7);
}

TEST(StaticExperiment, MaximumContinuousForceMatchesSectionVB) {
  const StaticResult r = run_static_experiment(sim_factory());
  const DeviceReport rep = make_device_report(testing::delta7());
  for (int k = 0; k < 6; ++k) {
    std::printf("  %s measured %.2f N, model capability %.2f N\n", AxisForces::names[k],
                r.max_continuous_force_n[k], rep.capability_centre.n[k]);
    // what the sensor measures at nominal current is what the model predicts, within the
    // compensation residual
    EXPECT_NEAR(r.max_continuous_force_n[k], rep.capability_centre.n[k], 0.5)
        << AxisForces::names[k];
  }
  for (const StaticAxis& a : r.axes) {
    EXPECT_GT(a.t_s.size(), 100u);
    EXPECT_GT(a.max_positive_n, 0.0);
    EXPECT_LT(a.max_negative_n, 0.0);
  }
}

TEST(TrackingExperiment, FollowsTheTriangleWithinAFractionOfItsAmplitude) {
  const TrackingResult r = run_tracking_experiment(sim_factory());
  for (const TrackingAxis& a : r.axes) {
    std::printf("  %s rms %.3f N max %.3f N\n", a.axis.c_str(), a.rms_error_n, a.max_error_n);
    EXPECT_GT(a.rms_error_n, 0.0);
    EXPECT_LT(a.rms_error_n, 0.5);
    EXPECT_LT(a.max_error_n, 1.0);
    double peak = 0.0;
    for (double m : a.measured_n) peak = std::max(peak, std::abs(m));
    EXPECT_NEAR(peak, 5.0, 1.0);
  }
}

}  // namespace
}  // namespace hapto::lab

namespace hapto::lab {
namespace {

using namespace hapto::device;

// released at each Table I point with gravity identified on the device: it stays put
TEST(GravityCompensation, FreeDeviceWithIdentifiedModelHoldsStill) {
  const LumpedGravity identified = gravity().identified;
  for (const Eigen::Vector3d& p : table1_points()) {
    SimDevice dev(testing::delta7());
    dev.open();
    ASSERT_TRUE(dev.place_at(p));
    ImpedanceController ctl(dev, identified);
    for (int k = 0; k < 5000; ++k) ctl.tick(Eigen::Vector3d::Zero(), true);
    const double drift = (dev.plant().position() - p).norm();
    EXPECT_LE(drift, 1e-3) << p.transpose();
  }
  // without compensation the same device falls by centimetres within a second
  SimDevice dev(testing::delta7());
  dev.open();
  ASSERT_TRUE(dev.place_at(table1_points()[4]));
  ImpedanceController ctl(dev, identified);
  for (int k = 0; k < 300; ++k) ctl.tick(Eigen::Vector3d::Zero(), false);
  EXPECT_GT((dev.plant().position() - table1_points()[4]).norm(), 5e-3);
}

TEST(Evaluation, ADeviceWithoutASensorIsRefused) {
  // a device that is not simulated has no built-in fixture
  class Bare final : public Device {
   public:
    Bare() : Device(testing::delta7()) {}
    void open() override {}
    void close() noexcept override {}
    bool is_open() const noexcept override { return true; }
    bool read(JointSample&) noexcept override { return false; }

   protected:
    bool send(const JointCommand&) noexcept override { return true; }
  };
  const DeviceFactory make = [] { return std::unique_ptr<Device>(std::make_unique<Bare>()); };
  try {
    run_static_experiment(make);
    FAIL() << "expected a refusal";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("force sensor"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace hapto::lab
