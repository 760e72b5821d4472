// ideal_device_test.cpp: the ideal Cartesian device against the closed forms of a point
// mass.
//
//      F (constant)          m, damping b, no hand
//   ------> [m] ~~~ b
//
// Expected properties: with no damping x(t) = x0 + F t^2 / 2m; with damping
// v(t) = F/b (1 - e^{-bt/m}) and x(t) = x0 + F/b t - F m / b^2 (1 - e^{-bt/m}) (both to
// rounding: the integrator is exact for a constant force); on the hand's spring alone the
// mass oscillates with period 2 pi sqrt(m/k); commands are clipped to max_force_n, NaN is
// zero force and counted; a bad def names its field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>

#include "hapto/device/sim/ideal_device.hpp"

namespace hapto::device {
namespace {

constexpr double kPi = 3.14159265358979323846;

void push(IdealDevice& d, const Eigen::Vector3d& f, double seconds) {
  ToolCommand c;
  c.f_D = f;
  d.write(c);
  for (int k = 0; k < static_cast<int>(std::lround(seconds * 1000.0)); ++k) d.advance(1e-3);
}

TEST(IdealDevice, AConstantForceAcceleratesTheMassAsNewtonSays) {
  IdealDeviceDef def;
  def.mass_kg = 0.2;
  def.start_position = {0.01, -0.02, 0.03};
  IdealDevice d(def);
  d.open();
  const Eigen::Vector3d F(1.0, -2.0, 0.5);
  push(d, F, 0.25);
  const double t = 0.25;
  const Eigen::Vector3d x = def.start_position + F * (t * t / (2 * def.mass_kg));
  EXPECT_LE((d.position() - x).norm(), 1e-12);
  EXPECT_LE((d.velocity() - F * (t / def.mass_kg)).norm(), 1e-12);
  ToolSample s;
  ASSERT_TRUE(d.read(s));
  EXPECT_NEAR(s.t, t, 1e-12);
  EXPECT_EQ(s.p_DT, d.position());
  EXPECT_EQ(s.status, kStatusOk);
}

TEST(IdealDevice, DampingGivesTheExponentialApproachToTerminalVelocity) {
  IdealDeviceDef def;
  def.mass_kg = 0.1;
  def.damping_n_s_per_m = 2.0;
  IdealDevice d(def);
  d.open();
  const Eigen::Vector3d F(0.0, 0.0, 3.0);
  push(d, F, 0.2);
  const double t = 0.2, b = def.damping_n_s_per_m, m = def.mass_kg, e = std::exp(-b * t / m);
  EXPECT_NEAR(d.velocity().z(), F.z() / b * (1.0 - e), 1e-12);
  EXPECT_NEAR(d.position().z(), F.z() / b * t - F.z() * m / (b * b) * (1.0 - e), 1e-12);
  EXPECT_EQ(d.capabilities().max_stiffness_n_per_m, 2.0 * b * def.rate_hz);
}

TEST(IdealDevice, OnTheHandsSpringItOscillatesAtItsNaturalPeriod) {
  IdealDeviceDef def;
  def.mass_kg = 0.3;
  IdealDevice d(def);
  d.open();
  HandDef hand;
  hand.active = true;
  hand.stiffness_n_per_m = 300.0;
  hand.damping_n_s_per_m = 0.0;
  hand.target = [](double, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = Eigen::Vector3d(0.01, 0.0, 0.0);
    v.setZero();
  };
  d.set_hand(hand);
  // upward zero crossings of x - 0.01 (from rest at 0: a cosine about 0.01)
  std::vector<double> crossings;
  double prev = d.position().x() - 0.01;
  for (int k = 0; k < 2000; ++k) {
    d.advance(1e-3);
    const double now = d.position().x() - 0.01;
    if (prev < 0.0 && now >= 0.0) crossings.push_back(d.time() - 1e-3 * now / (now - prev));
    prev = now;
  }
  ASSERT_GE(crossings.size(), 3u);
  const double period = (crossings.back() - crossings.front()) / double(crossings.size() - 1);
  EXPECT_NEAR(period, 2 * kPi * std::sqrt(def.mass_kg / hand.stiffness_n_per_m), 2e-3 * period);
}

TEST(IdealDevice, CommandsAreClippedAndNanIsZeroForce) {
  IdealDeviceDef def;
  def.max_force_n = 5.0;
  IdealDevice d(def);
  d.open();
  ToolCommand c;
  c.f_D = {30.0, 40.0, 0.0};
  d.write(c);
  EXPECT_NEAR(d.applied_force().norm(), 5.0, 1e-12);
  EXPECT_NEAR(d.applied_force().x() / d.applied_force().y(), 0.75, 1e-12);  // same direction
  c.f_D.x() = std::numeric_limits<double>::quiet_NaN();
  d.write(c);
  EXPECT_TRUE(d.applied_force().isZero(0.0));
  EXPECT_EQ(d.non_finite_commands(), 1u);
  c.f_D = {1.0, 0.0, 0.0};
  d.write(c);
  d.write_zero();
  EXPECT_TRUE(d.applied_force().isZero(0.0));
}

TEST(IdealDevice, OnRealTimeTheClockMovesAndAdvanceDeclines) {
  IdealDeviceDef def;
  def.virtual_time = false;
  IdealDevice d(def);
  d.open();
  EXPECT_FALSE(d.advance(1e-3));
  ToolSample a, b;
  ASSERT_TRUE(d.read(a));
  // the clock moves on its own: read until it has (no wall-clock margin)
  do {
    ASSERT_TRUE(d.read(b));
  } while (b.t <= a.t);
  EXPECT_GT(b.sequence, a.sequence);
}

TEST(IdealDevice, ABadDefIsRefusedNamingItsField) {
  const auto refused = [](IdealDeviceDef def, const char* field) {
    try {
      IdealDevice d(def);
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      return;
    }
    ADD_FAILURE() << field << ": accepted";
  };
  IdealDeviceDef def;
  def.mass_kg = 0.0;
  refused(def, "mass_kg");
  def = {};
  def.damping_n_s_per_m = -1.0;
  refused(def, "damping_n_s_per_m");
  def = {};
  def.max_force_n = std::numeric_limits<double>::infinity();
  refused(def, "max_force_n");
  def = {};
  def.start_position.x() = std::numeric_limits<double>::quiet_NaN();
  refused(def, "start_position");
}

TEST(IdealDevice, AClosedDeviceReadsNothing) {
  IdealDevice d;
  ToolSample s;
  EXPECT_FALSE(d.read(s));
  EXPECT_TRUE(s.status & kStatusLinkFault);
}

}  // namespace
}  // namespace hapto::device
