// haptic_loop.cpp: the tick, stage by stage, and the guard's rules.
#include "hapto/engine/haptics/haptic_loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "hapto/core/clock.hpp"
#include "hapto/engine/haptics/virtual_fixtures.hpp"

namespace hapto::engine {

device::KinematicDeviceDef kinematic_def_of(const HapticLoopDef& def) {
  // (checked here, so that the error names the field the caller set)
  if (!(def.max_joint_rate_rad_per_s > 0.0)) {
    throw std::invalid_argument("HapticLoopDef.max_joint_rate_rad_per_s must be positive");
  }
  device::KinematicDeviceDef k;
  k.gravity_compensation = def.gravity_compensation;
  k.gripper_lever_m = def.gripper_lever_m;
  k.max_joint_rate_rad_per_s = def.max_joint_rate_rad_per_s;
  return k;
}

HapticLoop::HapticLoop(device::HapticDevice& device, const HapticWorld& world, HapticLoopDef def,
                       HapticExchange* exchange)
    : HapticLoop(nullptr, &device, world, def, exchange) {}

HapticLoop::HapticLoop(device::Device& joints, const HapticWorld& world, HapticLoopDef def,
                       HapticExchange* exchange)
    : HapticLoop(std::make_unique<device::KinematicDevice>(joints, kinematic_def_of(def)), nullptr,
                 world, def, exchange) {}

HapticLoop::HapticLoop(std::unique_ptr<device::KinematicDevice> owned, device::HapticDevice* device,
                       const HapticWorld& world, HapticLoopDef def, HapticExchange* exchange)
    : owned_device_(std::move(owned)),
      device_(device ? *device : *owned_device_),
      world_(world),
      owned_exchange_(exchange ? nullptr : std::make_unique<HapticExchange>()),
      exchange_(exchange ? *exchange : *owned_exchange_),
      bodies_(def.bodies, def.grasp, exchange_),
      soft_(exchange_),
      def_(def),
      period_s_(1.0 / def.rate_hz) {
  if (!(def_.rate_hz >= 500.0 && def_.rate_hz <= 4000.0)) {
    throw std::invalid_argument("HapticLoopDef.rate_hz must be within 500 .. 4000 Hz");
  }
  if (!(def_.workspace.scale > 0.0)) {
    throw std::invalid_argument("HapticLoopDef.workspace.scale must be positive");
  }
  check(def_.passivity);
  pc_.def = def_.passivity;
  inside_.assign(static_cast<std::size_t>(world_.object_count()), 0);
  started_inside_ = inside_;
  stick_slip_.assign(static_cast<std::size_t>(world_.object_count()), StickSlipState{});
  for (int i = 0; i < world_.object_count(); ++i) {
    if (world_.material(i).effects.any()) effect_objects_.push_back(i);
    // no surface (a fluid region): never met by the proxy; its effects still act
    if (!world_.material(i).surface) world_.set_enabled(i, false);
  }
  // a device on virtual time says so by accepting a zero advance; its runs must be
  // repeatable, so wall-clock checks (the compute budget) do not apply to it
  virtual_time_ = device_.advance(0.0);
}

HapticLoop::~HapticLoop() { stop(); }

void HapticLoop::tick() noexcept {
  TickData k;
  k.wall_start_s = def_.wall_clock();
  if (last_tick_wall_ >= 0.0) period_.record(k.wall_start_s - last_tick_wall_);
  last_tick_wall_ = k.wall_start_s;
  ++counters_.ticks;
  k.ramp_down = ramp_down_requested_.load(std::memory_order_relaxed);
  k.flags = next_flags_ | (k.ramp_down ? kRecordRampDown : 0u);
  next_flags_ = 0;

  // read: the device's sample and the other threads' inputs
  read_stage(k);
  // kinematics: the tool in the device frame, then the world
  kinematics_stage(k);
  // bodies: the newest poses move their objects (and the proxy on them)
  bodies_stage(k);
  // contact: proxy, force and coupling in the world, back to the device frame
  contact_stage(k);
  // guard: every safety rule; anything wrong gives zero force
  guard_stage(k);
  // write: the force, or zero
  write_stage(k);
  // publish and record: the bodies' impulses, the state, the recording
  publish_stage(k);
  record_stage(k);
}

void HapticLoop::read_stage(TickData& k) noexcept {
  const bool read_ok = device_.read(k.sample);
  exchange_.input.read(input_);
  // a failed read or a link fault: no sample at all
  if (!read_ok || (k.sample.status & (device::kStatusLinkFault | device::kStatusWatchdog))) {
    ++counters_.device_faults;
    k.zero = true;
    return;
  }
  ++counters_.served_ticks;
  t_latest_ = k.sample.t;
  if (t_start_ < 0.0) t_start_ = k.sample.t;
  t_last_served_ = k.sample.t;
  // a sample the mechanism cannot give (angles beyond the limits, rates no hand gives) or
  // one without a pose
  if (k.sample.status & device::kStatusJointLimit) {
    ++counters_.joint_limit_faults;
    k.zero = true;
  } else if (k.sample.status & device::kStatusKinematics) {
    ++counters_.kinematic_faults;
    k.zero = true;
  }
}

void HapticLoop::kinematics_stage(TickData& k) noexcept {
  // (a faulted tick shows the last pose, at rest)
  if (!k.zero) {
    last_p_D_ = k.sample.p_DT;
    k.v_D = k.sample.v_DT;
  }
  k.p_D = last_p_D_;
  const WorkspaceMap& map = def_.workspace;
  k.p_W = map.to_world(k.p_D);
  k.v_W = map.rotation * (map.scale * k.v_D);
  k.R_W = map.rotation * k.sample.R_DT;
}

void HapticLoop::bodies_stage(TickData&) noexcept {
  const double tol = def_.proxy.tolerance_rel * world_.scale();
  bodies_.update_poses(world_, proxy_, tol);
  // soft bodies: their newest surfaces, the proxy carried on them
  if (!soft_.empty()) soft_.update_surfaces(world_, proxy_, def_.proxy.radius, tol);
}

void HapticLoop::contact_stage(TickData& k) noexcept {
  if (k.zero) return;
  if (!proxy_placed_) place_proxy(k.p_W);
  if (inside_count_ > 0) release_objects_left(k.p_W);
  proxy_step(world_, def_.proxy, k.p_W, proxy_);
  // damping acts on the velocity relative to the surface touched
  const int touched = proxy_.plane_count > 0 ? proxy_.planes[0].object : -1;
  const Eigen::Vector3d v_rel = k.v_W - bodies_.surface_velocity(touched, proxy_.position);
  k.contact = contact_force(world_, proxy_, k.p_W, v_rel);
  // soft tissue: the local model between its steps
  if (!soft_.empty() && def_.soft_local_model) soft_.soften(world_, k.contact);
  // effects: the touched object's on the contact, the others' fields on the hand
  if (!effect_objects_.empty()) effects(k);
  // guidance fixtures: fields on the hand
  for (const GuidanceDef& guide : world_.guidance())
    k.field_force += guidance_force(guide, k.p_W, k.v_W);
  // a grasped body pulls the hand through the coupling
  ToolPose tool;
  tool.p_W = k.p_W;
  tool.R_W = k.R_W;
  tool.v_W = k.v_W;
  tool.gripper = k.sample.gripper_rad;
  k.coupling = bodies_.couple(world_, tool);
  Eigen::Vector3d F_W = k.contact.force + k.coupling.force_on_hand + k.field_force;
  // passivity control: the damping that dissipates what the environment generated
  if (pc_.def.enabled) {
    const Eigen::Vector3d F_pc = pc_.step(F_W, k.v_W, period_s_);
    // its extra damping goes with the contact (its reaction reaches the touched body)
    k.contact.force += F_pc - F_W;
    F_W = F_pc;
  }
  k.F_D = def_.workspace.rotation.transpose() * F_W;
}

void HapticLoop::effects(TickData& k) noexcept {
  for (const int object : effect_objects_) {
    const EffectsDef& e = world_.material(object).effects;
    StickSlipState& stick = stick_slip_[static_cast<std::size_t>(object)];
    const bool touched = proxy_.in_contact && k.contact.object == object;
    if (touched) {
      // on the contact: its reaction reaches the touched body with the rest of it
      if (e.has_vibration())
        k.contact.force += vibration_force(e.vibration, k.sample.t, k.contact.normal);
      if (e.has_stick_slip())
        k.contact.force += stick_slip_force(e.stick_slip, stick, proxy_.position, k.contact.normal);
      if (e.has_texture())
        k.contact.force +=
            texture_force(e.texture, world_.material(object).stiffness_n_per_m, world_.pose(object),
                          proxy_.position, k.contact.normal, k.contact.penetration);
    } else {
      release(stick);
    }
    // fields (static objects only: the scene refuses them on a body); the drag acts inside
    // the solid whether or not its surface is felt there (a hand that starts inside)
    if (e.has_viscosity() && world_.contains(object, k.p_W))
      k.field_force += viscous_force(e.viscosity, k.v_W);
    if (e.has_magnet() && !touched && world_.enabled(object)) {
      const WorldClosest c = world_.closest_object(object, proxy_.position, e.magnet.range_m);
      if (c.found && c.object == object && c.distance > 0.0)
        k.field_force +=
            magnet_pull_n(e.magnet, c.distance) * (c.point - proxy_.position) / c.distance;
    }
  }
}

void HapticLoop::guard_stage(TickData& k) noexcept {
  if (!k.zero) {
    // fade in after start and after a fault kept the force off for longer than a late
    // frame or two (and out when a stop is asked for), after the clip: however deep the
    // hand is, the force rises no faster than max_force_n per force_ramp_s
    const double f = k.F_D.norm();
    const double clip = f > def_.max_force_n ? def_.max_force_n / f : 1.0;
    k.scale = clip * std::min(fade_in_factor(k.sample.t), ramp_down_factor(k.ramp_down));
    k.F_D *= k.scale;
    check_runaway(k);
    // the watchdog's hold (a runaway, missed deadlines, an overrun budget)
    if (k.sample.t < disabled_until_) k.zero = true;
  }
  // a stop fades the device's own weight out too: after it the device is limp
  if (k.ramp_down) {
    k.weight_hold = ramp_down_factor(true);
    if (k.weight_hold <= 0.0) k.zero = true;
  }
  // anything not finite
  if (!k.zero &&
      (!k.p_W.allFinite() || !k.F_D.allFinite() || !std::isfinite(k.scale) ||
       !std::isfinite(input_.gripper_force_n) || !std::isfinite(k.coupling.finger_force_n))) {
    ++counters_.non_finite;
    k.zero = true;
  }
  check_compute_budget(k);
  if (k.zero) {
    k.F_D.setZero();
    k.scale = 0.0;
    if (k.ramp_down) ramped_down_.store(true);
  }
}

void HapticLoop::write_stage(TickData& k) noexcept {
  if (k.zero) {
    device_.write_zero();
    last_command_ = device::ToolCommand{};
    last_command_.weight_hold = 0.0;
    return;
  }
  device::ToolCommand& c = last_command_;
  c.f_D = k.F_D;
  c.tau_D.setZero();
  c.gripper_force_n = input_.gripper_force_n + k.scale * k.coupling.finger_force_n;
  c.weight_hold = k.weight_hold;
  device_.write(c);
  last_force_t_ = k.sample.t;
}

void HapticLoop::publish_stage(TickData& k) noexcept {
  // the bodies get the reaction of exactly what the hand was sent
  // (walls are static: their part has no body to push)
  const Eigen::Vector3d f_contact = k.scale * (k.contact.force - k.contact.wall_force);
  k.coupling.force_on_hand *= k.scale;
  k.coupling.torque_on_body *= k.scale;
  bodies_.accumulate(k.contact.object, proxy_.position, f_contact, k.coupling, period_s_,
                     counters_.ticks);

  const device::JointTelemetry* joints = device_.joints();
  state_.t = k.sample.t;
  t_now_.store(k.sample.t, std::memory_order_relaxed);
  ticks_now_.store(counters_.ticks, std::memory_order_relaxed);
  faults_now_.store(counters_.device_faults, std::memory_order_relaxed);
  state_.tick = counters_.ticks;
  state_.tool_W = k.p_W;
  state_.tool_v_W = k.v_W;
  state_.proxy_W = proxy_.position;
  state_.proxy_radius_m = def_.proxy.radius;
  state_.force_W = def_.workspace.rotation * k.F_D;
  max_force_n_ = std::max(max_force_n_, state_.force_W.norm());
  state_.tau = joints ? joints->sent.tau : Eigen::Vector3d::Zero();
  state_.gripper_angle = k.sample.gripper_rad;
  state_.gripper_tau = joints ? joints->sent.gripper_tau : 0.0;
  state_.in_contact = proxy_.in_contact;
  state_.contact_object = proxy_.in_contact ? k.contact.object : -1;
  state_.contact_point_W = proxy_.position - def_.proxy.radius * k.contact.normal;
  state_.contact_triangle = proxy_.plane_count > 0 ? proxy_.planes[0].triangle : 0;
  state_.soft_step = soft_.surface_step(state_.contact_object);
  state_.force_enabled = !k.zero;
  state_.grasped_body = bodies_.grasped();
  state_.poses_step = bodies_.poses_step();
  state_.force_scale = k.scale;
  state_.passivity_energy_j = pc_.energy_j;
  state_.passivity_damping = pc_.damping_n_s_per_m;
  state_.compute_s = last_compute_s_;
  state_.watchdog_events = counters_.watchdog_events;
  state_.missed_deadlines = counters_.missed_deadlines;
  exchange_.state.write(state_);
}

void HapticLoop::record_stage(const TickData& k) noexcept {
  // what was read, what was sent (at the joints where there are joints), which poses and
  // which soft surfaces
  if (!recorder_) return;
  TickRecord r;
  r.tick = counters_.ticks;
  if (const device::JointTelemetry* joints = device_.joints()) {
    r.sample = joints->sample;
    r.sent = joints->sent;
  } else {
    r.cartesian = true;
    r.tool = k.sample;
    r.tool_sent = last_command_;
  }
  r.poses_step = bodies_.poses_step();
  r.flags = k.flags;
  // the soft surfaces it held, where they changed (before the tick: never cut from it)
  soft_.for_each_unrecorded([&](std::uint32_t channel, std::uint64_t publication) {
    recorder_->push_surface({r.tick, channel, publication});
  });
  recorder_->push_tick(r);
}

// ---- the guard's rules ----

double HapticLoop::fade_in_factor(double t) noexcept {
  if (ramp_start_ < 0.0) ramp_start_ = t;
  if (last_force_t_ >= 0.0 && t - last_force_t_ > def_.fade_in_after_off_s) ramp_start_ = t;
  if (def_.force_ramp_s <= 0.0) return 1.0;
  return std::clamp((t - ramp_start_) / def_.force_ramp_s, 0.0, 1.0);
}

double HapticLoop::ramp_down_factor(bool requested) noexcept {
  if (!requested) return 1.0;
  if (ramp_down_start_ < 0.0) ramp_down_start_ = t_latest_;
  const double down =
      def_.force_ramp_down_s > 0.0
          ? std::clamp(1.0 - (t_latest_ - ramp_down_start_) / def_.force_ramp_down_s, 0.0, 1.0)
          : 0.0;
  if (down <= 0.0) ramped_down_.store(true);
  return down;
}

void HapticLoop::check_runaway(const TickData& k) noexcept {
  if (!(k.v_D.norm() > def_.max_speed_m_per_s)) return;
  ++counters_.runaway;
  hold_force_off();
}

void HapticLoop::check_compute_budget(const TickData& k) noexcept {
  const double compute = def_.wall_clock() - k.wall_start_s + injected_delay_s_;
  compute_.record(compute);
  last_compute_s_ = compute;
  if (compute > def_.compute_budget_s && !virtual_time_) {
    ++counters_.budget_overruns;
    trip_watchdog();
  }
}

void HapticLoop::hold_force_off() noexcept {
  ++counters_.watchdog_events;
  disabled_until_ = t_latest_ + def_.watchdog_hold_s;
}

void HapticLoop::trip_watchdog() noexcept {
  hold_force_off();
  // an event of the wall clock, not of the tick's inputs: the recording says so
  next_flags_ |= kRecordWatchdogBefore;
}

// ---- the proxy's placement ----

void HapticLoop::restart_proxy_at(const Eigen::Vector3d& p_W) noexcept {
  proxy_ = ProxyState{};
  proxy_.position = p_W;
}

void HapticLoop::place_proxy(const Eigen::Vector3d& p_W) noexcept {
  restart_proxy_at(p_W);
  proxy_placed_ = true;
  // a hand inside an object would meet its surface from within and be pulled back in:
  // that object is not felt until the hand is out of it
  for (int o = 0; o < world_.object_count(); ++o) {
    const auto i = static_cast<std::size_t>(o);
    if (inside_[i] || !world_.enabled(o) || !world_.contains(o, p_W)) continue;
    inside_[i] = 1;
    ++inside_count_;
    if (!started_inside_[i]) ++counters_.started_inside;
    started_inside_[i] = 1;
    world_.set_enabled(o, false);
  }
}

void HapticLoop::release_objects_left(const Eigen::Vector3d& p_W) noexcept {
  for (int o = 0; o < world_.object_count(); ++o) {
    const auto i = static_cast<std::size_t>(o);
    if (!inside_[i]) continue;
    if (world_.contains(o, p_W)) {
      world_.set_enabled(o, false);  // (a released grasp may have turned it on)
      continue;
    }
    inside_[i] = 0;
    --inside_count_;
    world_.set_enabled(o, true);
    // a free proxy was last at the hand, maybe still inside: it starts again at the hand,
    // outside, so its first move does not meet the surface from within
    if (proxy_.plane_count == 0) restart_proxy_at(p_W);
  }
}

}  // namespace hapto::engine
