// soft_stability_test.cpp: the coupled hand, delta and tissue do not gain energy (issue 16,
// item 3, "Stability").
//
// Set-up: scenes/soft_block.yaml (a 40 x 40 x 20 mm block fixed on a table, stepped every
// 4 ms) on the simulated delta (the joint-level plant through the engine's KinematicDevice)
// at 1 kHz in virtual time. The plant's Coulomb friction is off (it sticks small
// oscillations instead of letting them grow: docs/passivity.md), and so are its encoder
// counts and its cable; its current-loop lag stays. A scripted hand, a massless spring of
// 200 N/m, brings the handle down onto the block's middle and presses it in (damped by
// 60 N s/m while it settles), then lets its damping go and taps: its target steps 20 %
// deeper. What rings after the tap is the device, the proxy's spring, the tissue's local
// model and the FEM together.
//
// The measure: the coupled system's kinetic energy (the device's and the FEM's), its
// largest value over an early window after the tap against the largest over a late one.
// A coupling that gains energy (a buzzing wall) makes the late peak the larger; one that
// does not lets it fall.
//
// The closed form: the delta along z at the contact is a 1-DOF plant (m_eff, b_eff from the
// reference mass matrix and the joint friction, the hand spring, the current lag), and a
// spring K rendered with a zero-order hold on it is stable exactly while every pole of the
// sampled loop lies inside the unit circle (computed here, from the plant's own matrix
// exponential). Between soft steps the local model renders K_t = n^T (I + K C)^-1 K n on the
// last step's surface (C the step's compliance at the contact, haptic_soft.hpp), so the
// prediction for a soft block is the boundary for K_t, not for K.
//
// Properties (measured figures in docs/soft.md, Feeling it):
// - at the shipped scene's stiffness (800 N/m, a quarter of the boundary; the hand's
//   damping gone), for E = 1 kPa, 10 kPa, 100 kPa, 1 MPa, the energy after the tap does
//   not grow; from 10 kPa it falls (late below 0.8 of early) and the hand stays on the
//   block (at 1 kPa the surface under the hand rings at a quarter of the soft step rate,
//   in and out of contact: a limit), nothing faults;
// - at 6x the boundary, a 100 MPa body (K_t = K) gains energy and bounces off, as the
//   closed form says; with passivity control (already in the loop) it stays on and its
//   energy does not grow; a 1 MPa block there (K_t still 4x the boundary) is stable
//   without it: the tissue's compliance and damping in series with the proxy's spring;
// - at 1 kPa and 6x the boundary the local model renders K_t far below the boundary (the
//   closed form: stable) and the energy does not grow, where the plain coupling (the last
//   surface felt rigid between steps, K itself) buzzes.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>
#include <unsupported/Eigen/MatrixFunctions>

#include "hapto/core/input_files.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/model/reference_dynamics.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/runtime/engine.hpp"

namespace hapto::engine {
namespace {

constexpr double kTopZ_D = 0.04;   // the block's rest top in the device frame [m]
constexpr double kHandK = 200.0;   // the hand spring [N/m]
constexpr double kSettleB = 60.0;  // its damping while it settles [N s/m]
constexpr double kTap_s = 2.0;     // the tap: the damping goes, the target steps deeper
constexpr double kWindow_s = 1.0;  // early window [tap, tap + 1 s], late one after the gap
constexpr double kGap_s = 0.5;     // between the windows
constexpr double kT = 1e-3;        // the haptic period [s]

SceneModel soft_block(double E, double K, const std::string& damping) {
  std::string text = read_text_file(std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml");
  const auto replace = [&text](const std::string& a, const std::string& b) {
    text.replace(text.find(a), a.size(), b);
  };
  replace("youngs_modulus_pa: 25000", "youngs_modulus_pa: " + std::to_string(E));
  replace("damping: 0.3", "damping: " + damping);
  replace("haptic: { stiffness_n_per_m: 800 }",
          "haptic: { stiffness_n_per_m: " + std::to_string(K) + " }");
  return compile_scene(
      parse_scene_text(text, std::string(HAPTO_SOURCE_DIR) + "/scenes/soft_block.yaml"));
}

// the plant: the full simulated delta without Coulomb friction, encoder counts and cable
device::SimDef sim_def() {
  device::SimDef sd;
  sd.virtual_time = true;
  sd.plant.coulomb_nm = 0.0;
  sd.plant.cable = false;
  sd.quantize_encoders = false;
  sd.start_position = Eigen::Vector3d(0.045, 0.0, kTopZ_D + 0.005);
  return sd;
}

// the delta along z at p (frame D) as a 1-DOF plant, with the hand spring and the lag
struct OneDof {
  double mass_kg = 0.0, damping_n_s_per_m = 0.0, hand_n_per_m = kHandK, lag_s = 0.0;
};
OneDof one_dof_at(const device::DeviceModel& model, const device::PlantDef& plant,
                  const Eigen::Vector3d& p) {
  const device::IkResult ik = device::inverse_kinematics(model.geometry, p);
  device::ReferenceDynamics d;
  EXPECT_TRUE(ik.status == device::KinStatus::ok && device::reference_dynamics(model, ik.alpha, d));
  Eigen::Matrix3d M = d.M;  // the rotors move with the joints (no cable)
  M.diagonal().array() +=
      model.drive.rotor_inertia * model.drive.capstan_ratio * model.drive.capstan_ratio;
  const Eigen::Vector3d z = Eigen::Vector3d::UnitZ();
  OneDof o;
  o.mass_kg = 1.0 / z.dot(d.J * M.inverse() * d.J.transpose() * z);
  o.damping_n_s_per_m = plant.viscous_nm_s_per_rad / z.dot(d.J * d.J.transpose() * z);
  o.lag_s = plant.current_lag_s;
  return o;
}

// the sampled loop's spectral radius: states (x, v, motor force), the spring's force
// -K x_k held over [kT, (k + 1)T] (zero-order hold), through the lag
double spectral_radius(const OneDof& p, double K) {
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();  // (x, v, f; u held)
  A(0, 1) = 1.0;
  A(1, 0) = -p.hand_n_per_m / p.mass_kg;
  A(1, 1) = -p.damping_n_s_per_m / p.mass_kg;
  A(1, 2) = 1.0 / p.mass_kg;
  A(2, 2) = -1.0 / p.lag_s;
  A(2, 3) = 1.0 / p.lag_s;
  const Eigen::Matrix4d E = (A * kT).exp();
  Eigen::Matrix3d closed = E.topLeftCorner<3, 3>();
  closed.col(0) -= K * E.topRightCorner<3, 1>();
  return closed.eigenvalues().cwiseAbs().maxCoeff();
}

// the largest stable K: bisection in log K between a stable and an unstable stiffness
double exact_k_crit(const OneDof& p) {
  double lo = 10.0, hi = 1e7;
  EXPECT_LT(spectral_radius(p, lo), 1.0);
  EXPECT_GT(spectral_radius(p, hi), 1.0);
  while (hi / lo > 1.0 + 1e-9) {
    const double mid = std::sqrt(lo * hi);
    (spectral_radius(p, mid) < 1.0 ? lo : hi) = mid;
  }
  return lo;
}

// Boussinesq's stiffness of the block under the load patch (radius 0.75 cells) [N/m]
double tissue_stiffness(double E) {
  const double a = 0.75 * 0.005, nu = 0.45;
  return 3.14159265358979 * a * E / (2.0 * (1.0 - nu * nu));
}

struct Tap {
  double early_ke_j = 0.0, late_ke_j = 0.0;  // the largest kinetic energy in each window
  double force_n = 0.0;                      // on the hand at the tap
  double k_tick_n_per_m = 0.0;               // K_t of the local model at the tap
  double k_crit_n_per_m = 0.0;               // the exact boundary at the contact
  double predicted_ratio = 0.0;              // late / early for the 1-DOF loop at K_t
  bool left = false;                         // the hand left the block after the tap
  std::uint64_t soft_faults = 0, non_finite = 0;
};

struct TapDef {
  double E = 1e4;               // the block's Young's modulus [Pa]
  double K = 800.0;             // the proxy's stiffness [N/m]
  bool passivity = false;       // passivity control in the loop
  bool local_model = true;      // false: the plain coupling (the last surface, rigid)
  std::string damping = "0.3";  // the block's damping ratio (scenes.md)
};

Tap press_and_tap(const TapDef& d) {
  SceneModel scene = soft_block(d.E, d.K, d.damping);
  const device::DeviceModel model = device::default_device_model();
  const device::SimDef sd = sim_def();
  device::SimDevice dev(model, sd);
  dev.open();
  // the preload: a dent of about 2 mm, at most 1 N, from the top where gravity left it
  const double k_t = tissue_stiffness(d.E), preload = std::min(1.0, 2e-3 * k_t);
  auto top = std::make_shared<double>(kTopZ_D);
  const Eigen::Vector3d above = sd.start_position;
  device::HandDef hand;
  hand.active = true;
  hand.mass_kg = 0.0;
  hand.stiffness_n_per_m = kHandK;
  hand.damping_n_s_per_m = kSettleB;
  hand.target = [=](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double s = std::clamp((t - 0.3) / 0.6, 0.0, 1.0);
    const double z_press = *top - preload / k_t - preload / d.K - preload / kHandK;
    p = above;
    p.z() += (z_press - above.z()) * s * s * (3.0 - 2.0 * s);
    if (t >= kTap_s) p.z() -= 0.2 * preload / kHandK;
    v.setZero();
  };
  dev.set_hand(hand);

  EngineDef def = engine_def_for(scene);
  def.frame_rate_hz = 0.0;
  def.haptic.compute_budget_s = 1e9;
  def.haptic.force_ramp_s = 0.0;
  def.haptic.max_force_n = 100.0;
  def.haptic.passivity.enabled = d.passivity;
  def.haptic.soft_local_model = d.local_model;
  Engine engine(scene, dev, def);
  engine.run_for(0.3);  // the block sags under gravity
  const SoftBody& body = engine.soft()->body(0);
  std::size_t centre = 0;
  const Eigen::Vector3d c_W(0.0, 0.0, 0.02);
  for (std::size_t n = 0; n < body.mesh().node_count(); ++n)
    if ((body.mesh().nodes()[n] - c_W).norm() < (body.mesh().nodes()[centre] - c_W).norm())
      centre = n;
  *top = body.position(centre).z() + (kTopZ_D - c_W.z());
  engine.run_for(kTap_s - 0.3);

  Tap out;
  const HapticState& s = engine.haptic().state();
  EXPECT_TRUE(s.in_contact) << "E " << d.E << " K " << d.K;
  out.force_n = s.force_W.z();
  const Eigen::Matrix3d C = engine.soft()->contact_model(0, 0).compliance_m_per_n;
  const Eigen::Matrix3d Kt = (Eigen::Matrix3d::Identity() + d.K * C).inverse() * d.K;
  out.k_tick_n_per_m = d.local_model ? Kt(2, 2) : d.K;
  const OneDof plant = one_dof_at(model, sd.plant, dev.plant().position());
  out.k_crit_n_per_m = exact_k_crit(plant);
  // the 1-DOF loop's energy over the time from one window to the next: rho^(2 n)
  out.predicted_ratio =
      std::pow(spectral_radius(plant, out.k_tick_n_per_m), 2.0 * (kWindow_s + kGap_s) / kT);

  hand.damping_n_s_per_m = 0.0;  // the tap: nothing damps the hand
  dev.set_hand(hand);
  const int window = static_cast<int>(std::lround(kWindow_s / kT));
  const int gap = static_cast<int>(std::lround(kGap_s / kT));
  for (int k = 0; k < 2 * window + gap; ++k) {
    engine.run_for(kT);
    // the coupled system's kinetic energy: the device's and the tissue's
    const double ke = dev.plant().kinetic_energy() + engine.soft()->body(0).kinetic_energy();
    if (k < window) out.early_ke_j = std::max(out.early_ke_j, ke);
    if (k >= window + gap) out.late_ke_j = std::max(out.late_ke_j, ke);
    if (!engine.haptic().state().in_contact) out.left = true;
  }
  out.soft_faults = engine.soft()->faults();
  out.non_finite = engine.haptic().counters().non_finite;
  std::printf(
      "E %.0e Pa, K %.0f N/m, damping %s, %s%s: force %.3f N, K_t %.0f N/m, boundary %.0f N/m, "
      "kinetic energy early %.3g J, late %.3g J (x %.3g, 1-DOF at K_t x %.3g)%s\n",
      d.E, d.K, d.damping.c_str(), d.local_model ? "local model" : "plain coupling",
      d.passivity ? ", passivity control" : "", out.force_n, out.k_tick_n_per_m, out.k_crit_n_per_m,
      out.early_ke_j, out.late_ke_j, out.late_ke_j / out.early_ke_j, out.predicted_ratio,
      out.left ? ", left the block" : "");
  return out;
}

// the delta's exact boundary along z where the hand presses (the rest top's middle)
double boundary_at_the_press() {
  const device::DeviceModel model = device::default_device_model();
  const device::SimDef sd = sim_def();
  return exact_k_crit(one_dof_at(model, sd.plant, Eigen::Vector3d(0.045, 0.0, kTopZ_D)));
}

// at the shipped scene's 800 N/m, a quarter of the boundary, from 1 kPa to 1 MPa
class SoftStabilityAtTheScenesStiffness : public testing::TestWithParam<double> {};

TEST_P(SoftStabilityAtTheScenesStiffness, TheEnergyAfterATapDoesNotGrow) {
  const double E = GetParam();
  const Tap t = press_and_tap({.E = E});
  EXPECT_GT(t.force_n, 0.0);
  EXPECT_LT(t.k_tick_n_per_m, t.k_crit_n_per_m);
  EXPECT_LE(t.late_ke_j, t.early_ke_j);  // it does not grow
  // from 10 kPa it falls and the hand stays on; at 1 kPa the surface under the hand rings
  // at a quarter of the step rate, in and out of contact, neither growing nor dying
  // (docs/soft.md, Feeling it, "found")
  if (E > 1e3) {
    EXPECT_LT(t.late_ke_j, 0.8 * t.early_ke_j);
    EXPECT_FALSE(t.left);
  }
  EXPECT_EQ(t.soft_faults, 0u);
  EXPECT_EQ(t.non_finite, 0u);
}

INSTANTIATE_TEST_SUITE_P(FromOneKilopascalToOneMegapascal, SoftStabilityAtTheScenesStiffness,
                         testing::Values(1e3, 1e4, 1e5, 1e6));

// K at 6x the boundary: a 100 MPa body (K_t = K within 1 %) buzzes without passivity
// control, as the closed form says, and stays on with it
TEST(SoftStability, SixTimesAboveTheBoundaryPassivityControlHoldsAStiffBodyThatBuzzesWithoutIt) {
  const double K = 6.0 * boundary_at_the_press();
  const Tap stiff = press_and_tap({.E = 1e8, .K = K});
  const Tap held = press_and_tap({.E = 1e8, .K = K, .passivity = true});
  EXPECT_GT(stiff.k_tick_n_per_m, 0.99 * K);
  EXPECT_GT(stiff.predicted_ratio, 2.0);  // the closed form: it grows
  EXPECT_GT(stiff.late_ke_j, 2.0 * stiff.early_ke_j);
  EXPECT_TRUE(stiff.left);  // it bounced off
  EXPECT_FALSE(held.left);
  EXPECT_LT(held.late_ke_j, 1.25 * held.early_ke_j);
}

// there a 1 MPa block, whose series compliance and damping hold K_t and the contact's
// stiffness down, is stable without passivity control, though K_t is above the boundary
TEST(SoftStability, SixTimesAboveTheBoundaryAOneMegapascalBlockIsStableWithoutPassivityControl) {
  const double K = 6.0 * boundary_at_the_press();
  const Tap tissue = press_and_tap({.E = 1e6, .K = K});
  EXPECT_GT(tissue.k_tick_n_per_m, 2.0 * tissue.k_crit_n_per_m);
  EXPECT_LT(tissue.late_ke_j, 0.5 * tissue.early_ke_j);
  EXPECT_FALSE(tissue.left);
  EXPECT_EQ(tissue.soft_faults, 0u);
}

// on a 1 kPa block at 6x the boundary the local model renders K_t far below it between
// steps (the closed form: stable) and the energy does not grow; the plain coupling, which
// feels the last step's surface as rigid, buzzes there
TEST(SoftStability,
     OnASoftBlockTheLocalModelIsStableAboveTheRigidBoundaryAndThePlainCouplingIsNot) {
  const double K = 6.0 * boundary_at_the_press();
  const Tap model = press_and_tap({.E = 1e3, .K = K});
  const Tap plain = press_and_tap({.E = 1e3, .K = K, .local_model = false});
  EXPECT_LT(model.k_tick_n_per_m, 0.1 * model.k_crit_n_per_m);
  EXPECT_LT(model.predicted_ratio, 1.0);
  EXPECT_LE(model.late_ke_j, model.early_ke_j);
  EXPECT_EQ(model.soft_faults, 0u);
  // (it buzzes before the tap, the hand still damped, and pulls on the hand)
  EXPECT_GT(plain.early_ke_j, 100.0 * model.early_ke_j);
}

}  // namespace
}  // namespace hapto::engine
