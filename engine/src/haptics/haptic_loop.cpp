// haptic_loop.cpp: the tick, its safety checks, and the real-time thread.
#include "hapto/engine/haptics/haptic_loop.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "hapto/core/clock.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/wrist.hpp"

namespace hapto::engine {

namespace {

double now_s() noexcept { return monotonic_seconds(); }

}  // namespace

HapticLoop::HapticLoop(device::Device& device, const HapticWorld& world, HapticLoopDef def)
    : device_(device),
      world_(world),
      bodies_(def.bodies, def.grasp),
      def_(def),
      gravity_(device::LumpedGravity::from_point_mass(device.model())),
      period_s_(1.0 / def.rate_hz) {
  if (!(def_.rate_hz >= 500.0 && def_.rate_hz <= 4000.0)) {
    throw std::invalid_argument("HapticLoopDef.rate_hz must be within 500 .. 4000 Hz");
  }
  if (!(def_.workspace.scale > 0.0)) {
    throw std::invalid_argument("HapticLoopDef.workspace.scale must be positive");
  }
  if (!(def_.max_joint_rate_rad_per_s > 0.0)) {
    throw std::invalid_argument("HapticLoopDef.max_joint_rate_rad_per_s must be positive");
  }
  check(def_.passivity);
  pc_.def = def_.passivity;
  inside_.assign(static_cast<std::size_t>(world_.object_count()), 0);
  started_inside_ = inside_;
  // a device on virtual time says so by accepting a zero advance; its runs must be
  // repeatable, so wall-clock checks (the compute budget) do not apply to it
  virtual_time_ = device_.advance(0.0);
}

HapticLoop::~HapticLoop() { stop(); }

void HapticLoop::tick() noexcept {
  const double t0 = now_s();
  if (last_tick_wall_ >= 0.0) period_.record(t0 - last_tick_wall_);
  last_tick_wall_ = t0;
  ++counters_.ticks;
  const device::DeviceModel& model = device_.model();
  const bool ramp_down = ramp_down_requested_.load(std::memory_order_relaxed);
  std::uint32_t flags = next_flags_ | (ramp_down ? kRecordRampDown : 0u);
  next_flags_ = 0;

  // read: a failed read, a fault bit, or angles and rates no hand gives mean zero
  // torque this tick
  const bool read_ok = device_.read(sample_);
  device::JointCommand cmd;
  bool write_zero = sample_faulted(read_ok);

  // kinematics in the device frame, then the world (a faulted tick shows the last pose)
  Eigen::Vector3d p_D = last_p_D_, v_D = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
  if (!write_zero) {
    const device::FkResult fk =
        device::forward_kinematics(model.geometry, sample_.alpha, model.limits);
    if (fk.status == device::KinStatus::out_of_limits) {
      ++counters_.joint_limit_faults;
      write_zero = true;
    } else if (fk.status != device::KinStatus::ok && fk.status != device::KinStatus::singular) {
      ++counters_.kinematic_faults;
      write_zero = true;
    } else {
      p_D = fk.p;
      last_p_D_ = p_D;
      J = device::jacobian(model.geometry, sample_.alpha, p_D);
      v_D = J * sample_.alpha_dot;
    }
  }
  const WorkspaceMap& map = def_.workspace;
  const Eigen::Vector3d p_W = map.offset + map.rotation * (map.scale * p_D);
  const Eigen::Vector3d v_W = map.rotation * (map.scale * v_D);

  // dynamic bodies: the newest poses move their objects (and the proxy on them)
  const double tol = def_.proxy.tolerance_rel * world_.scale();
  bodies_.update_poses(world_, proxy_, tol);

  // proxy and force in the world; back to the device frame
  Eigen::Vector3d F_D = Eigen::Vector3d::Zero();
  ContactForce cf;
  CouplingForce coupling;
  double scale = 0.0;
  if (!write_zero) {
    if (!proxy_placed_) place_proxy(p_W);
    if (inside_count_ > 0) release_objects_left(p_W);
    proxy_step(world_, def_.proxy, p_W, proxy_);
    // damping acts on the velocity relative to the surface touched
    const int touched = proxy_.plane_count > 0 ? proxy_.planes[0].object : -1;
    const Eigen::Vector3d v_rel = v_W - bodies_.surface_velocity(touched, proxy_.position);
    cf = contact_force(world_, proxy_, p_W, v_rel);
    // a grasped body pulls the hand through the coupling
    ToolPose tool;
    tool.p_W = p_W;
    tool.R_W = map.rotation * device::wrist_rotation(sample_.wrist);
    tool.v_W = v_W;
    tool.gripper = sample_.gripper;
    coupling = bodies_.couple(world_, tool);
    Eigen::Vector3d F_W = cf.force + coupling.force_on_hand;
    // passivity control: the damping that dissipates what the environment generated
    if (pc_.def.enabled) {
      const Eigen::Vector3d F_pc = pc_.step(F_W, v_W, period_s_);
      // its extra damping goes with the contact (its reaction reaches the touched body)
      cf.force += F_pc - F_W;
      F_W = F_pc;
    }
    F_D = map.rotation.transpose() * F_W;
    // fade in after start and after a fault kept the force off for longer than a late
    // frame or two (and out when a stop is asked for), then clip
    if (ramp_start_ < 0.0) ramp_start_ = sample_.t;
    if (last_force_t_ >= 0.0 && sample_.t - last_force_t_ > def_.fade_in_after_off_s) {
      ramp_start_ = sample_.t;
    }
    const double fade_in = def_.force_ramp_s > 0.0
                               ? std::clamp((sample_.t - ramp_start_) / def_.force_ramp_s, 0.0, 1.0)
                               : 1.0;
    // (the clip before the ramp: however deep the hand is, the force rises no faster than
    // max_force_n per force_ramp_s)
    const double f = F_D.norm();
    const double clip = f > def_.max_force_n ? def_.max_force_n / f : 1.0;
    scale = clip * std::min(fade_in, ramp_down_factor(ramp_down));
    F_D *= scale;
    // runaway: the handle moving faster than any hand does
    if (v_D.norm() > def_.max_speed_m_per_s) {
      ++counters_.runaway;
      ++counters_.watchdog_events;
      disabled_until_ = sample_.t + def_.watchdog_hold_s;
    }
    if (sample_.t < disabled_until_) write_zero = true;
  }

  // torque: tau = J^T F + G(alpha), and the gripper's from the finger force; anything
  // not finite is a fault
  inbox_.read(input_);
  if (!write_zero) {
    cmd.tau = J.transpose() * F_D;
    // (at once, at start and after a fault alike: it carries the device's own weight, and
    // fading it in would let a device on a flaky link sag out of its workspace)
    if (def_.gravity_compensation) cmd.tau += gravity_.torque(sample_.alpha, J);
    // a stop fades gravity compensation out too: after it the device is limp
    if (ramp_down) {
      const double down = ramp_down_factor(true);
      cmd.tau *= down;
      if (down <= 0.0) write_zero = true;
    }
    cmd.gripper_tau =
        (input_.gripper_force_n + scale * coupling.finger_force_n) * def_.gripper_lever_m;
    if (!cmd.tau.allFinite() || !std::isfinite(cmd.gripper_tau) || !p_W.allFinite() ||
        !F_D.allFinite()) {
      ++counters_.non_finite;
      write_zero = true;
    }
  }
  if (write_zero) {
    device_.write_zero();
    F_D.setZero();
    scale = 0.0;
    if (ramp_down) ramped_down_.store(true);
  } else {
    device_.write(cmd);
    last_force_t_ = sample_.t;
  }

  // the bodies get the reaction of exactly what the hand was sent
  // (walls are static: their part has no body to push)
  const Eigen::Vector3d f_contact = scale * (cf.force - cf.wall_force);
  coupling.force_on_hand *= scale;
  coupling.torque_on_body *= scale;
  bodies_.accumulate(cf.object, proxy_.position, f_contact, coupling, period_s_, counters_.ticks);

  // compute time and its budget
  const double compute = now_s() - t0 + injected_delay_s_;
  compute_.record(compute);
  if (compute > def_.compute_budget_s && !virtual_time_) {
    ++counters_.budget_overruns;
    trip_watchdog();
  }

  // publish
  state_.t = sample_.t;
  t_now_.store(sample_.t, std::memory_order_relaxed);
  state_.tick = counters_.ticks;
  state_.tool_W = p_W;
  state_.tool_v_W = v_W;
  state_.proxy_W = proxy_.position;
  state_.force_W = map.rotation * F_D;
  state_.tau = device_.last_sent().tau;
  state_.gripper_angle = sample_.gripper;
  state_.gripper_tau = device_.last_sent().gripper_tau;
  state_.in_contact = proxy_.in_contact;
  state_.force_enabled = !write_zero;
  state_.grasped_body = bodies_.grasped();
  state_.poses_step = bodies_.poses_step();
  state_.force_scale = scale;
  state_.passivity_energy_j = pc_.energy_j;
  state_.passivity_damping = pc_.damping_n_s_per_m;
  mailbox_.write(state_);

  // the recording: what was read, what was sent, which poses were used
  if (recorder_) {
    TickRecord r;
    r.tick = counters_.ticks;
    r.sample = sample_;
    r.sent = device_.last_sent();
    r.poses_step = bodies_.poses_step();
    r.flags = flags;
    recorder_->push_tick(r);
  }
}

bool HapticLoop::sample_faulted(bool read_ok) noexcept {
  if (!read_ok || (sample_.status & (device::kStatusLinkFault | device::kStatusWatchdog))) {
    ++counters_.device_faults;
    return true;
  }
  ++counters_.served_ticks;
  if (t_start_ < 0.0) t_start_ = sample_.t;
  t_last_served_ = sample_.t;
  // the delta's angles are checked by forward kinematics; the wrist, the gripper and every
  // rate here (written so that NaN fails)
  const device::JointLimits& lim = device_.model().limits;
  const double m = device::kJointLimitMarginRad;
  const bool angles_ok = device::within_limits(sample_.wrist, lim.wrist_min, lim.wrist_max) &&
                         sample_.gripper >= lim.gripper_min - m &&
                         sample_.gripper <= lim.gripper_max + m;
  const double w = def_.max_joint_rate_rad_per_s;
  const bool rates_ok = sample_.alpha_dot.cwiseAbs().maxCoeff() <= w &&
                        sample_.wrist_dot.cwiseAbs().maxCoeff() <= w &&
                        std::abs(sample_.gripper_dot) <= w;
  if (angles_ok && rates_ok) return false;
  ++counters_.joint_limit_faults;
  return true;
}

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

double HapticLoop::ramp_down_factor(bool requested) noexcept {
  if (!requested) return 1.0;
  if (ramp_down_start_ < 0.0) ramp_down_start_ = sample_.t;
  const double down =
      def_.force_ramp_down_s > 0.0
          ? std::clamp(1.0 - (sample_.t - ramp_down_start_) / def_.force_ramp_down_s, 0.0, 1.0)
          : 0.0;
  if (down <= 0.0) ramped_down_.store(true);
  return down;
}

void HapticLoop::trip_watchdog() noexcept {
  ++counters_.watchdog_events;
  disabled_until_ = sample_.t + def_.watchdog_hold_s;
  next_flags_ |= kRecordWatchdogBefore;
}

void HapticLoop::setup_realtime() {
  // each setting is tried and its outcome reported, never required
  rt_ = RealtimeReport{"not requested", "not requested", "not requested"};
  if (def_.lock_memory) {
    rt_.memory_lock = mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? "ok" : std::strerror(errno);
  }
  if (def_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(def_.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    rt_.affinity = rc == 0 ? "ok" : std::strerror(rc);
  }
  if (def_.sched_fifo) {
    sched_param sp{};
    sp.sched_priority = def_.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    rt_.sched_fifo = rc == 0 ? "ok" : std::strerror(rc);
  }
}

void HapticLoop::run() noexcept {
  double deadline = now_s() + period_s_;
  while (!stop_requested_.load(std::memory_order_relaxed)) {
    tick();
    // virtual time: the device's clock moves instead of ours
    if (device_.advance(period_s_)) continue;
    const double now = now_s();
    if (now > deadline) {
      ++counters_.missed_deadlines;
      if (++consecutive_misses_ >= def_.watchdog_missed_deadlines) {
        trip_watchdog();
        consecutive_misses_ = 0;
      }
      // far behind (a stall): start a fresh schedule instead of racing to catch up
      if (now > deadline + 10.0 * period_s_) deadline = now;
    } else {
      consecutive_misses_ = 0;
      sleep_until_seconds(deadline);
    }
    deadline += period_s_;
  }
  // leaving: zero torque
  device_.write_zero();
}

void HapticLoop::start() {
  if (running_.load()) return;
  stop_requested_.store(false);
  std::atomic<bool> ready{false};
  thread_ = std::thread([this, &ready] {
    setup_realtime();
    running_.store(true);
    ready.store(true);
    run();
    running_.store(false);
  });
  while (!ready.load()) std::this_thread::yield();
}

void HapticLoop::stop() noexcept {
  stop_requested_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace hapto::engine
