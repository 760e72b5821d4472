// device_safety_test.cpp: what the haptic loop does when the device misbehaves.
//
//   hand pushes the handle 2 cm into a stiff plane      link stalls 0.6 s, the handle
//             |                                          sinks limp, then frames resume
//   ==========x==========  plane (K = 4000 N/m)         -> the force fades back in
//
// Expected properties:
// - every device model that is accepted runs the simulated device through the loop,
//   held at the workspace centre, without a single fault; each numeric value of the
//   shipped model, set to zero or to 1 % of itself, is either refused (naming its line and
//   field) or runs so;
// - after any fault that zeroed the force (here a link stall), the force fades back in
//   over the ramp: no tick-to-tick step larger than the ramp's, no runaway trips;
// - joint angles beyond the model's limits (an encoder word of 2^31 - 1) and joint rates
//   beyond any hand's are faults: zero torque, counted;
// - a hand that starts inside a closed mesh or a primitive is not pulled back into it:
//   that object is not felt until the hand is outside, and is felt again after.
#include <cctype>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/serial/protocol.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace hapto::engine {
namespace {

const device::DeviceModel& delta7() {
  static const device::DeviceModel m = device::default_device_model();
  return m;
}

const Eigen::Vector3d& centre() { return delta7().workspace.centre; }

HapticLoopDef virtual_time_def() {
  HapticLoopDef def;
  def.compute_budget_s = 1e9;  // virtual time: the wall clock says nothing
  return def;
}

// the simulated device behind a link that delivers no sample between two device times
// (as hapto-emulator --stall-after-ms/--stall-ms does): the plant goes on, limp, under
// the hand; the loop's reads fail
class StallingLink final : public device::Device {
 public:
  StallingLink(device::SimDevice& sim, double from_s, double to_s)
      : Device(sim.model()), sim_(sim), from_s_(from_s), to_s_(to_s) {}
  void open() override {}
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(device::JointSample& s) noexcept override {
    const bool ok = sim_.read(s);
    if (s.t >= from_s_ && s.t < to_s_) {
      s.status |= device::kStatusLinkFault;
      return false;
    }
    return ok;
  }
  bool advance(double dt) noexcept override { return sim_.advance(dt); }

 protected:
  bool send(const device::JointCommand& c) noexcept override { return sim_.write(c); }

 private:
  device::SimDevice& sim_;
  double from_s_, to_s_;
};

void hold_hand_at(device::SimDevice& dev, const Eigen::Vector3d& p_D, double stiffness) {
  device::HandDef hand;
  hand.active = true;
  hand.stiffness_n_per_m = stiffness;
  hand.damping_n_s_per_m = 20.0;
  hand.target = [p_D](double, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    p = p_D;
    v.setZero();
  };
  dev.set_hand(hand);
}

HapticWorld plane_at(double z, double K) {
  HapticWorldDef def;
  PrimitiveDef plane;
  plane.kind = ShapeKind::plane;
  plane.X_WS.translation() = Eigen::Vector3d(centre().x(), centre().y(), z);
  plane.material.stiffness_n_per_m = K;
  def.primitives.push_back(plane);
  return HapticWorld(std::move(def));
}

TEST(DeviceSafety, ForceFadesBackInAfterALinkStall) {
  // a stiff hand pushes 2 cm into the plane: the clip (20 N) holds it; during the stall
  // the limp handle sinks further
  device::SimDevice sim(delta7());
  sim.open();
  hold_hand_at(sim, centre() - Eigen::Vector3d(0, 0, 0.02), 1500.0);
  StallingLink link(sim, 1.0, 1.6);
  const HapticWorld world = plane_at(centre().z(), 4000.0);
  HapticLoopDef def = virtual_time_def();
  HapticLoop loop(link, world, def);
  // after the stall (from the first tick that sends force again at t_resume):
  // above_envelope: how far the force rises above the ramp's line
  // max_force_n (t - t_resume) / force_ramp_s
  double f_before = 0.0, f_prev = 0.0, max_rise_after = 0.0, above_envelope = 0.0, f_end = 0.0;
  double t_resume = -1.0;
  std::uint64_t runaway_before = 0;
  for (int k = 0; k < 3000; ++k) {
    loop.tick();
    link.advance(1e-3);
    const HapticState& s = loop.state();
    const double t = s.t, f = s.force_W.norm();
    if (t < 1.0) f_before = f, runaway_before = loop.counters().runaway;
    if (t >= 1.6 && t_resume < 0.0 && s.force_enabled) t_resume = t;
    if (t_resume >= 0.0) {
      max_rise_after = std::max(max_rise_after, f - f_prev);
      const double envelope = def.max_force_n * (t - t_resume) / def.force_ramp_s;
      above_envelope = std::max(above_envelope, f - envelope);
    }
    f_prev = f;
    f_end = f;
  }
  ASSERT_GT(loop.counters().device_faults, 500u);  // the stall was seen
  ASSERT_GE(t_resume, 1.6);
  EXPECT_GT(f_before, 0.9 * def.max_force_n);  // pressed at the clip before it
  EXPECT_LT(above_envelope, 1e-9);
  // one tick of the ramp is 0.04 N; the surface following the moving hand adds a little
  // (before the fade-in after faults: 20 N in one tick)
  EXPECT_LT(max_rise_after, 0.2) << "largest rise after recovery";
  EXPECT_EQ(loop.counters().runaway, runaway_before);
  EXPECT_GT(f_end, 0.9 * def.max_force_n);  // and it is all back
}

// a device whose sample is whatever the test sets
class FixedSampleDevice final : public device::Device {
 public:
  FixedSampleDevice() : Device(delta7()) {
    sample.alpha = device::inverse_kinematics(delta7().geometry, centre()).alpha;
  }
  void open() override {}
  void close() noexcept override {}
  bool is_open() const noexcept override { return true; }
  bool read(device::JointSample& s) noexcept override {
    sample.t += 1e-3;
    s = sample;
    return true;
  }
  device::JointSample sample;

 protected:
  bool send(const device::JointCommand&) noexcept override { return true; }
};

TEST(DeviceSafety, AnglesBeyondTheJointLimitsAreAFault) {
  // 2^31 - 1 encoder counts, as a broken firmware sends them: 562,000 rad
  const device::protocol::LinkScale sf = device::protocol::link_scale(delta7());
  const double huge = 2147483647.0 * sf.delta_rad_per_count;
  ASSERT_GT(huge, 1e5);
  // its sine and cosine give a pose FK alone accepts
  const Eigen::Vector3d wrapped = Eigen::Vector3d::Constant(huge);
  const HapticWorld world = plane_at(centre().z() - 0.05, 1000.0);
  FixedSampleDevice dev;
  HapticLoop loop(dev, world, virtual_time_def());
  for (int k = 0; k < 20; ++k) loop.tick();
  ASSERT_EQ(loop.counters().joint_limit_faults, 0u);
  ASSERT_FALSE(dev.last_sent().tau.isZero(0.0));  // gravity compensation is on
  dev.sample.alpha = wrapped;
  for (int k = 0; k < 10; ++k) loop.tick();
  EXPECT_EQ(loop.counters().joint_limit_faults, 10u);
  EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  // what the other threads see of a faulted tick: the last pose, not the frame's origin
  EXPECT_LT((loop.state().tool_W - centre()).norm(), 1e-9);
  // just inside the margin past a stop is still a pose; past it is not
  dev.sample.alpha =
      Eigen::Vector3d::Constant(delta7().limits.alpha_max + 0.5 * device::kJointLimitMarginRad);
  const device::FkResult near =
      device::forward_kinematics(delta7().geometry, dev.sample.alpha, delta7().limits);
  EXPECT_NE(near.status, device::KinStatus::out_of_limits);
  dev.sample.alpha =
      Eigen::Vector3d::Constant(delta7().limits.alpha_max + 2.0 * device::kJointLimitMarginRad);
  EXPECT_EQ(device::forward_kinematics(delta7().geometry, dev.sample.alpha, delta7().limits).status,
            device::KinStatus::out_of_limits);
  // a wrist or gripper beyond its stops, and a rate no hand gives, are faults too
  const std::uint64_t before = loop.counters().joint_limit_faults;
  dev.sample.alpha = device::inverse_kinematics(delta7().geometry, centre()).alpha;
  dev.sample.wrist = Eigen::Vector3d(0.0, 0.0, 100.0);
  loop.tick();
  dev.sample.wrist.setZero();
  dev.sample.gripper = -1.0;
  loop.tick();
  dev.sample.gripper = 0.1;
  dev.sample.alpha_dot = Eigen::Vector3d(0.0, 2.0 * HapticLoopDef{}.max_joint_rate_rad_per_s, 0.0);
  loop.tick();
  EXPECT_EQ(loop.counters().joint_limit_faults, before + 3);
  EXPECT_TRUE(dev.last_sent().tau.isZero(0.0));
  dev.sample.alpha_dot.setZero();
  for (int k = 0; k < 10; ++k) loop.tick();  // (the compensation fades back in)
  EXPECT_EQ(loop.counters().joint_limit_faults, before + 3);
  EXPECT_FALSE(dev.last_sent().tau.isZero(0.0));
}

// the hand starts at the workspace centre, inside the object, and is pulled along d out
// of it, to 1 cm past the exit point, over 1.5 s; it then comes back 1.3 cm onto the
// surface it left, from outside
struct InsideRun {
  double max_force_inside_n = 0.0;   // while the hand is inside
  double max_force_leaving_n = 0.0;  // from leaving until it turns back
  double max_force_back_n = 0.0;     // pressing the surface again from outside
  std::uint64_t started_inside = 0;
};

InsideRun run_out_of(const HapticWorld& world, const Eigen::Vector3d& d, double exit_m) {
  device::SimDevice dev(delta7());
  dev.open();
  device::HandDef hand;
  hand.active = true;
  hand.stiffness_n_per_m = 600.0;
  hand.damping_n_s_per_m = 15.0;
  const Eigen::Vector3d c = centre();
  hand.target = [c, d, exit_m](double t, Eigen::Vector3d& p, Eigen::Vector3d& v) {
    const double out = std::clamp((t - 0.2) / 1.5, 0.0, 1.0);
    const double back = std::clamp((t - 2.2) / 0.5, 0.0, 1.0);
    p = c + d * ((exit_m + 0.01) * out - 0.013 * back);
    v.setZero();
  };
  dev.set_hand(hand);
  HapticLoop loop(dev, world, virtual_time_def());
  InsideRun r;
  for (int k = 0; k < 3000; ++k) {
    loop.tick();
    dev.advance(1e-3);
    const HapticState& s = loop.state();
    const double f = s.force_W.norm(), along = (s.tool_W - c).dot(d);
    double& slot = s.t >= 2.2               ? r.max_force_back_n
                   : along < exit_m - 0.002 ? r.max_force_inside_n
                                            : r.max_force_leaving_n;
    slot = std::max(slot, f);
  }
  r.started_inside = loop.counters().started_inside;
  EXPECT_TRUE(loop.started_inside(0));
  return r;
}

TEST(DeviceSafety, AHandStartingInsideAClosedMeshIsNotTrappedInIt) {
  // the Stanford bunny, 8 cm across, around the workspace centre
  TriangleMesh bunny =
      import_mesh(std::string(HAPTO_SOURCE_DIR) + "/../shared/meshes/stanford-bunny.obj");
  Eigen::Vector3f lo = bunny.vertices[0], hi = lo;
  for (const auto& v : bunny.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const float k = 0.08f / (hi - lo).maxCoeff();
  for (auto& v : bunny.vertices) v = (v - 0.5f * (lo + hi)) * k;
  HapticWorldDef def;
  MeshObjectDef m;
  m.bvh = std::make_shared<const MeshBvh>(bunny);
  m.X_WM.translation() = centre();
  m.material.stiffness_n_per_m = 800.0;
  def.meshes.push_back(m);
  const HapticWorld world(std::move(def));
  ASSERT_TRUE(world.contains(0, centre()));
  // out along +y or -y: the side where nothing else of the bunny lies within 2.5 cm past
  // the exit point
  for (const double sign : {1.0, -1.0}) {
    const Eigen::Vector3d d(0.0, sign, 0.0);
    const RayHit exit = m.bvh->cast(Eigen::Vector3d::Zero(), 0.1 * d);
    ASSERT_TRUE(exit.hit);
    const double exit_m = 0.1 * exit.t;
    const Eigen::Vector3d e = exit_m * d;
    if (m.bvh->cast(e + 1e-3 * d, e + 0.025 * d).hit || exit_m > 0.04) continue;
    ASSERT_FALSE(world.contains(0, centre() + e + 1e-3 * d));
    const InsideRun r = run_out_of(world, d, exit_m);
    EXPECT_EQ(r.started_inside, 1u);
    EXPECT_LT(r.max_force_inside_n, 1e-9);
    EXPECT_LT(r.max_force_leaving_n, 1e-9);  // no pull back in as the hand leaves
    EXPECT_GT(r.max_force_back_n, 0.5);      // felt again from outside
    return;
  }
  FAIL() << "no clean way out of the bunny along y";
}

TEST(DeviceSafety, AHandStartingInsideAPrimitiveIsNotTrappedInIt) {
  // a 3 cm ball 1 cm below the centre: out through its top, 2 cm up
  HapticWorldDef def;
  PrimitiveDef ball;
  ball.kind = ShapeKind::sphere;
  ball.radius = 0.03;
  ball.X_WS.translation() = centre() + Eigen::Vector3d(0, 0, -0.01);
  ball.material.stiffness_n_per_m = 800.0;
  def.primitives.push_back(ball);
  const HapticWorld world(std::move(def));
  const InsideRun r = run_out_of(world, Eigen::Vector3d::UnitZ(), 0.02);
  EXPECT_EQ(r.started_inside, 1u);
  EXPECT_LT(r.max_force_inside_n, 1e-9);
  EXPECT_LT(r.max_force_leaving_n, 1e-9);
  EXPECT_GT(r.max_force_back_n, 0.5);
}

// each number of the model text, outside comments: where it starts and how long it is
struct NumberToken {
  std::size_t at = 0, length = 0;
  int line = 0;
  double value = 0.0;
};

std::vector<NumberToken> numbers_in(const std::string& text) {
  std::vector<NumberToken> out;
  int line = 1;
  bool comment = false, after_colon = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') {
      ++line;
      comment = after_colon = false;
      continue;
    }
    if (comment) continue;
    if (c == '#') comment = true;
    if (c == ':') after_colon = true;
    const bool starts = std::isdigit(static_cast<unsigned char>(c)) || c == '-' || c == '.';
    const bool boundary = i == 0 || std::string(" [,").find(text[i - 1]) != std::string::npos;
    if (!after_colon || !starts || !boundary) continue;
    std::size_t end = i;
    while (end < text.size() &&
           std::string("0123456789.-+eE").find(text[end]) != std::string::npos) {
      ++end;
    }
    out.push_back({i, end - i, line, std::stod(text.substr(i, end - i))});
    i = end - 1;
  }
  return out;
}

// the loop's faults over 0.2 s with the hand holding the handle at the workspace centre
std::uint64_t faults_held_at_centre(const device::DeviceModel& model) {
  device::SimDevice dev(model);
  dev.open();
  hold_hand_at(dev, model.workspace.centre, 2000.0);
  const HapticWorld world = plane_at(model.workspace.centre.z() - 0.2, 1000.0);
  HapticLoop loop(dev, world, virtual_time_def());
  for (int k = 0; k < 200; ++k) {
    loop.tick();
    dev.advance(1e-3);
  }
  const LoopCounters& c = loop.counters();
  return c.device_faults + c.kinematic_faults + c.joint_limit_faults + c.non_finite + c.runaway;
}

TEST(DeviceSafety, EveryAcceptedDeviceModelRunsWithoutFaults) {
  const std::string text = device::embedded_delta7_yaml();
  const std::vector<NumberToken> tokens = numbers_in(text);
  ASSERT_GT(tokens.size(), 60u);
  ASSERT_EQ(faults_held_at_centre(device::default_device_model()), 0u);
  int refused = 0, ran = 0;
  for (const NumberToken& tok : tokens) {
    for (const double v : {0.0, 0.01 * tok.value}) {
      if (v == tok.value) continue;
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.6g", v);
      const std::string changed = text.substr(0, tok.at) + buf + text.substr(tok.at + tok.length);
      const std::string what = "line " + std::to_string(tok.line) + ": " +
                               text.substr(tok.at, tok.length) + " -> " + buf;
      device::DeviceModel model;
      try {
        model = device::parse_device_model(changed, "swept.yaml");
      } catch (const InputError& e) {
        ++refused;
        EXPECT_GT(e.line(), 0) << what << ": " << e.what();
        EXPECT_FALSE(e.field().empty()) << what << ": " << e.what();
        continue;
      }
      ++ran;
      EXPECT_EQ(faults_held_at_centre(model), 0u) << what << " is accepted but breaks the plant";
    }
  }
  EXPECT_GT(refused, 10);
  EXPECT_GT(ran, 60);
}

}  // namespace
}  // namespace hapto::engine
