// serial_test.cpp: the host driver against the real hapto-emulator over a real pty.
//
// Setup: each test spawns build/bin/hapto-emulator (posix_spawn), reads "pty PATH" from
// its first line, opens PATH with SerialDevice and runs a 1 kHz host loop on absolute
// deadlines. The host holds the device at the workspace centre with the reference
// model's gravity torque plus a joint-space spring-damper:
//
//        host (this test)                         hapto-emulator
//   read -> hold(alpha) -> write  <== pty ==>  decode -> SimDevice (1 ms) -> state frame
//
// Properties: frames arrive at 1 kHz of device time, in sequence, and the host's angles
// equal a local replica of the emulator's simulated device count for count; torques move
// the device their way; corrupted and dropped frames are counted and never used; a stall
// turns into stale samples, then a link fault with zero torque, then recovery; the
// emulator's watchdog zeroes torque 10 ms of device time after the last command; a
// closed link is a link fault with zero commands and no crash; NaN becomes zero torque;
// garbage does not crash the emulator; read() and send() allocate nothing.
// Timing: generous wall-clock timeouts for a loaded machine; the 10 ms rules are checked
// on frame timestamps (device time) and on the driver's own clock.
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <new>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/core/clock.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/reference_dynamics.hpp"
#include "hapto/device/serial/serial_device.hpp"
#include "hapto/device/sim/sim_device.hpp"
#include "tests/device/emulator_process.hpp"
#include "tests/device/test_models.hpp"

extern char** environ;

// ---- allocation counting (this thread only) ----

namespace {
thread_local std::uint64_t t_allocations = 0;
}

void* operator new(std::size_t n) {
  ++t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  ++t_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace hapto::device {
namespace {

using namespace protocol;
using testing::delta7;

double now_s() { return hapto::monotonic_seconds(); }

// the emulator process: tests/device/emulator_process.hpp
using testing_emulator::Emulator;

bool exited_cleanly(int status) {
  return status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

// ---- the host side ----

struct Logged {
  std::uint32_t sequence;
  StatePayload state;
};

// every newest state frame, in order (reserved up front: the observer must not allocate)
struct FrameLog {
  std::vector<Logged> frames;
  FrameLog() { frames.reserve(20000); }
  static void on(void* ctx, std::uint32_t seq, const StatePayload& s) {
    auto* log = static_cast<FrameLog*>(ctx);
    if (log->frames.size() < log->frames.capacity()) log->frames.push_back({seq, s});
  }
};

// reference gravity + a joint spring-damper towards alpha_c, plus J^T force
JointCommand hold(const JointSample& s, const Eigen::Vector3d& alpha_c,
                  const Eigen::Vector3d& force = Eigen::Vector3d::Zero()) {
  JointCommand c;
  ReferenceDynamics d;
  if (s.sequence == 0 || !reference_dynamics(delta7(), s.alpha, d)) return c;
  c.tau = d.G + 5.0 * (alpha_c - s.alpha) - 0.15 * s.alpha_dot + d.J.transpose() * force;
  return c;
}

Eigen::Vector3d centre_alpha() {
  return inverse_kinematics(delta7().geometry, delta7().workspace.centre).alpha;
}

Eigen::Vector3d position(const JointSample& s) {
  return forward_kinematics(delta7().geometry, s.alpha).p;
}

// one emulator and one host driver on its pty
struct Link {
  Emulator emu;
  SerialDevice dev;
  FrameLog log;
  JointSample sample;
  explicit Link(const std::vector<std::string>& flags = {})
      : emu(flags), dev(emu.path(), delta7()) {
    dev.set_state_observer(&FrameLog::on, &log);
    dev.open();
  }

  // runs tick(k) once per millisecond on absolute deadlines until it returns false or
  // timeout_s of wall time passed; false on the timeout
  template <typename F>
  bool every_ms(double timeout_s, F&& tick) {
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const double until = now_s() + timeout_s;
    for (int k = 0; now_s() < until; ++k) {
      if (!tick(k)) return true;
      next.tv_nsec += 1000000;
      if (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
      }
    }
    return false;
  }

  // hold at the centre until device time t_ms (or timeout)
  bool hold_until(std::uint64_t t_ms, double timeout_s = 10.0) {
    const Eigen::Vector3d ac = centre_alpha();
    return every_ms(timeout_s, [&](int) {
      dev.read(sample);
      dev.write(hold(sample, ac));
      return dev.last_state().time_us < 1000 * t_ms;
    });
  }
};

// replays the logged frames on a local simulated device with the set-points each frame
// says were applied; the number of frames that agree count for count, stopping at a gap
std::size_t replica_agreement(const std::vector<Logged>& frames) {
  SimDevice sim(delta7(), SimDef{});
  sim.open();
  const LinkScale sc = link_scale(delta7());
  JointSample s;
  sim.read(s);
  for (std::size_t k = 0; k < frames.size(); ++k) {
    const StatePayload& f = frames[k].state;
    if (f.time_us != 1000 * (k + 1)) return k;
    JointCommand c;
    for (int i = 0; i < 3; ++i)
      c.tau[i] = f.applied[static_cast<std::size_t>(i)] * sc.delta_nm_per_unit;
    c.gripper_tau = f.applied[3] * sc.gripper_nm_per_unit;
    sim.write(c);
    sim.advance(1e-3);
    sim.read(s);
    for (int i = 0; i < 3; ++i) {
      if (to_counts(s.alpha[i], sc.delta_rad_per_count) != f.counts[static_cast<std::size_t>(i)])
        return k;
      if (to_counts(s.wrist[i], sc.wrist_rad_per_count) !=
          f.counts[static_cast<std::size_t>(3 + i)]) {
        return k;
      }
    }
    if (to_counts(s.gripper, sc.gripper_rad_per_count) != f.counts[6]) return k;
  }
  return frames.size();
}

// ---- opening ----

TEST(SerialDevice, OpenErrorsNameThePath) {
  SerialDevice missing("/nonexistent/ttyACM9", delta7());
  try {
    missing.open();
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("serial:/nonexistent/ttyACM9"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  // a regular file is not a terminal
  SerialDevice file(std::string(HAPTO_SOURCE_DIR) + "/README.md", delta7());
  try {
    file.open();
    FAIL() << "opened";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("not a serial (tty) device"), std::string::npos)
        << e.what();
  }
  // never opened: no sample, and the command goes nowhere as zero
  JointSample s;
  EXPECT_FALSE(missing.read(s));
  EXPECT_TRUE(s.status & kStatusLinkFault);
  JointCommand c;
  c.tau = Eigen::Vector3d(0.1, 0.1, 0.1);
  EXPECT_FALSE(missing.write(c));
  EXPECT_EQ(missing.last_command(), CommandPayload{});
}

TEST(SerialDevice, OpenDeviceBuildsItFromTheName) {
  Emulator emu({});
  std::unique_ptr<Device> dev = open_device("serial:" + emu.path());
  ASSERT_TRUE(dev->is_open());
  JointSample s;
  bool got = false;
  for (int k = 0; k < 5000 && !got; ++k) {
    got = dev->read(s);
    usleep(1000);
  }
  EXPECT_TRUE(got);
  EXPECT_GT(s.t, 0.0);
}

// ---- streaming ----

TEST(SerialLink, StreamsAt1kHzAndMatchesTheEmulatorsDeviceCountForCount) {
  // the firmware's loop in the real-time class, as on the microcontroller (where allowed):
  // the stream's pace is what this measures, not the machine's other load
  Link link({"--sched-fifo", "70"});
  const double wall0 = now_s();
  ASSERT_TRUE(link.hold_until(400));
  const double wall = now_s() - wall0;
  const std::vector<Logged>& f = link.log.frames;
  ASSERT_GE(f.size(), 300u);

  // the first frame: device time 1 ms, at rest at the centre within one count per joint
  EXPECT_EQ(f.front().sequence, 1u);
  EXPECT_EQ(f.front().state.time_us, 1000u);
  const LinkScale sc = link_scale(delta7());
  JointSample first;
  for (int i = 0; i < 3; ++i) {
    first.alpha[i] = f.front().state.counts[static_cast<std::size_t>(i)] * sc.delta_rad_per_count;
  }
  const Eigen::Matrix3d J = jacobian(delta7().geometry, centre_alpha(), delta7().workspace.centre);
  const double one_count_m = J.colwise().norm().sum() * sc.delta_rad_per_count;
  EXPECT_LE((position(first) - delta7().workspace.centre).norm(), one_count_m);

  // every millisecond of device time, none missing, none damaged
  for (std::size_t k = 1; k < f.size(); ++k) {
    ASSERT_EQ(f[k].sequence, f[k - 1].sequence + 1) << k;
    ASSERT_EQ(f[k].state.time_us, f[k - 1].state.time_us + 1000) << k;
  }
  EXPECT_EQ(link.dev.counters().lost, 0u);
  EXPECT_EQ(link.dev.counters().crc_errors, 0u);
  EXPECT_GE(1e-6 * static_cast<double>(f.back().state.time_us), 0.5 * wall) << "device time lags";

  // the host's angles are the emulator's device, count for count
  EXPECT_EQ(replica_agreement(f), f.size());
  const LinkScale s = sc;
  EXPECT_NEAR(link.sample.alpha[0], f.back().state.counts[0] * s.delta_rad_per_count, 1e-12);

  // and the hold kept it near the centre, enabled
  EXPECT_LE((position(link.sample) - delta7().workspace.centre).norm(), 0.003);
  EXPECT_TRUE(f.back().state.status & kDeviceEnabled);
  EXPECT_EQ(link.dev.last_command().flags, kCommandEnable);
  std::printf("  400 ms: %zu frames, %llu link faults, %llu stale reads of %llu\n", f.size(),
              static_cast<unsigned long long>(link.dev.counters().link_faults),
              static_cast<unsigned long long>(link.dev.counters().stale_reads),
              static_cast<unsigned long long>(link.dev.counters().reads));
}

TEST(SerialLink, ATorqueCommandMovesTheDeviceThatWay) {
  Link link;
  ASSERT_TRUE(link.hold_until(100));
  const Eigen::Vector3d ac = centre_alpha();
  // +3 N along x for 150 ms, then -3 N for 150 ms
  const auto push = [&](const Eigen::Vector3d& force, std::uint64_t until_ms) {
    return link.every_ms(10.0, [&](int) {
      link.dev.read(link.sample);
      link.dev.write(hold(link.sample, ac, force));
      return link.dev.last_state().time_us < 1000 * until_ms;
    });
  };
  const Eigen::Vector3d p0 = position(link.sample);
  ASSERT_TRUE(push(Eigen::Vector3d(3.0, 0.0, 0.0), 250));
  const Eigen::Vector3d p1 = position(link.sample);
  ASSERT_TRUE(push(Eigen::Vector3d(-3.0, 0.0, 0.0), 400));
  const Eigen::Vector3d p2 = position(link.sample);
  // the hold's spring resists: a fraction of a millimetre, a dozen encoder counts
  EXPECT_GT(p1.x() - p0.x(), 0.0005) << p0.transpose() << " -> " << p1.transpose();
  EXPECT_LT(p2.x() - p1.x(), -0.0005) << p1.transpose() << " -> " << p2.transpose();
  // mostly along x
  EXPECT_GT(std::abs(p1.x() - p0.x()), 2.0 * std::abs(p1.y() - p0.y()));
}

// ---- fault injection ----

TEST(SerialLink, CorruptedFramesAreCountedAndNeverUsed) {
  Link link({"--corrupt-every", "20"});
  const Eigen::Vector3d ac = centre_alpha();
  double most = 0.0;  // the error level's highest, read after every read
  ASSERT_TRUE(link.every_ms(10.0, [&](int) {
    link.dev.read(link.sample);
    link.dev.write(hold(link.sample, ac));
    most = std::max(most, link.dev.error_level());
    return link.dev.last_state().time_us < 400000;
  }));
  const SerialCounters& c = link.dev.counters();
  const std::uint32_t newest = link.log.frames.back().sequence;
  // every 20th frame is missing from the sequence and counted as a CRC error
  EXPECT_EQ(c.lost, (newest - 1) / 20);
  EXPECT_GE(c.crc_errors, c.lost);
  EXPECT_LE(c.crc_errors, c.lost + 1);
  for (const Logged& f : link.log.frames) {
    EXPECT_NE(f.sequence % 20, 0u);
    EXPECT_EQ(f.state.time_us, 1000u * f.sequence);  // no damaged payload got through
  }
  // 5 % damaged frames stay inside the error budget: each is one error (the gap it leaves
  // is the same fault), and 19 good frames leak 19/16 of it, so the level never passes 1
  // whatever the host's reads batch together (a stall's own fault, stale_fault_s, is
  // another rule: SerialLink.AStallGoesStale...)
  EXPECT_GT(most, 0.0);
  EXPECT_LE(most, 1.0 + 1e-12);
}

TEST(SerialLink, DroppedFramesAreCountedAsLost) {
  Link link({"--drop-every", "25"});
  ASSERT_TRUE(link.hold_until(400));
  const SerialCounters& c = link.dev.counters();
  const std::uint32_t newest = link.log.frames.back().sequence;
  EXPECT_EQ(c.lost, (newest - 1) / 25);
  EXPECT_EQ(c.crc_errors, 0u);
  EXPECT_EQ(c.out_of_order, 0u);
  EXPECT_GE(newest, 400u);
}

// per host tick: what the driver saw and sent
struct Tick {
  double t_read;  // test clock just before read()
  bool fresh;
  LinkState state;
  double last_frame_s, fault_s;
  std::uint64_t device_us;  // newest frame's device time
  CommandPayload sent;
};

TEST(SerialLink, AStallGoesStaleThenLinkFaultWithZeroTorqueThenRecovers) {
  Link link({"--stall-after-ms", "150", "--stall-ms", "100"});
  const Eigen::Vector3d ac = centre_alpha();
  std::vector<Tick> ticks;
  ticks.reserve(20000);
  ASSERT_TRUE(link.every_ms(10.0, [&](int) {
    const double t = now_s();
    const bool fresh = link.dev.read(link.sample);
    link.dev.write(hold(link.sample, ac));
    ticks.push_back({t, fresh, link.dev.link_state(), link.dev.last_frame_time(),
                     link.dev.fault_time(), link.dev.last_state().time_us,
                     link.dev.last_command()});
    return link.dev.last_state().time_us < 400000;
  }));
  const SerialCounters& c = link.dev.counters();
  ASSERT_GE(c.link_faults, 1u);

  // the stall's fault: raised by the first read at least stale_fault_s after the last frame
  std::size_t k = 0;
  while (k < ticks.size() &&
         !(ticks[k].state == LinkState::fault && ticks[k].device_us >= 150000)) {
    ++k;
  }
  ASSERT_LT(k, ticks.size());
  ASSERT_GT(k, 0u);
  ASSERT_NE(ticks[k - 1].state, LinkState::fault);
  const double silent = ticks[k].fault_s - ticks[k].last_frame_s;
  EXPECT_GE(silent, SerialDef{}.stale_fault_s);
  EXPECT_LT(ticks[k - 1].t_read - ticks[k].last_frame_s, SerialDef{}.stale_fault_s);
  // the command of that very tick is zero with enable off
  EXPECT_EQ(ticks[k].sent, CommandPayload{});
  std::printf("  link fault %.1f ms after the last frame (threshold %.0f ms)\n", 1e3 * silent,
              1e3 * SerialDef{}.stale_fault_s);

  // zero for as long as the fault lasts, then enabled again after recovery
  std::size_t r = k;
  while (r < ticks.size() && ticks[r].state == LinkState::fault) {
    EXPECT_EQ(ticks[r].sent, CommandPayload{}) << r;
    ++r;
  }
  ASSERT_LT(r, ticks.size()) << "never recovered";
  EXPECT_TRUE(ticks.back().state == LinkState::ok || ticks.back().state == LinkState::stale);
  EXPECT_EQ(ticks.back().sent.flags, kCommandEnable);
  EXPECT_GT(c.stale_reads, 10u);
  EXPECT_GE(c.lost, 100u);  // the stalled frames never came
}

TEST(SerialLink, TheEmulatorWatchdogZeroesTorqueTenMillisecondsAfterTheLastCommand) {
  Link link;
  ASSERT_TRUE(link.hold_until(100));
  const std::uint32_t last_sent = link.dev.last_command_sequence();
  const CommandPayload last_cmd = link.dev.last_command();
  const std::uint32_t trips_before = link.dev.last_state().counters.watchdog_trips;
  const std::size_t from = link.log.frames.size();
  // the host stops sending for 60 ms of device time, but keeps reading
  const std::uint64_t pause_end = link.dev.last_state().time_us / 1000 + 60;
  ASSERT_TRUE(link.every_ms(10.0, [&](int) {
    link.dev.read(link.sample);
    return link.dev.last_state().time_us < 1000 * pause_end;
  }));
  const bool host_saw_it = (link.sample.status & kStatusWatchdog) != 0;
  ASSERT_TRUE(link.hold_until(pause_end + 30));

  // the first frame that applied the last command, the first with the watchdog bit
  const std::vector<Logged>& f = link.log.frames;
  std::size_t a = from, w = from;
  while (a < f.size() && f[a].state.command_echo != last_sent) ++a;
  ASSERT_LT(a, f.size());
  w = a;
  while (w < f.size() && !(f[w].state.status & kDeviceWatchdog)) ++w;
  ASSERT_LT(w, f.size());
  // frame times are tick ends: the command ran from t_a - 1 ms, zero torque from t_w - 1 ms
  const double zero_after_ms = 1e-3 * static_cast<double>(f[w].state.time_us - f[a].state.time_us);
  EXPECT_LE(zero_after_ms, 10.0);
  EXPECT_GE(zero_after_ms, 10.0);  // not early either: exactly the watchdog time
  for (std::size_t k = a; k < w; ++k) EXPECT_EQ(f[k].state.applied, last_cmd.setpoint) << k;
  // zero and disabled until the host sends again, counted once
  std::size_t k = w;
  for (; k < f.size() && f[k].state.command_echo == last_sent; ++k) {
    EXPECT_EQ(f[k].state.applied, (std::array<std::int16_t, 4>{})) << k;
    EXPECT_FALSE(f[k].state.status & kDeviceEnabled) << k;
  }
  ASSERT_LT(k, f.size());
  EXPECT_FALSE(f[k].state.status & kDeviceWatchdog);  // re-armed by the next command
  EXPECT_EQ(f.back().state.counters.watchdog_trips, trips_before + 1);
  EXPECT_TRUE(host_saw_it);
  EXPECT_FALSE(link.sample.status & kStatusWatchdog);
}

TEST(SerialLink, AClosedLinkIsALinkFaultAndTheNextCommandIsZero) {
  Link link({"--close-after-ms", "100"});
  const Eigen::Vector3d ac = centre_alpha();
  bool closed_seen = false;
  bool next_write = true;
  CommandPayload next_cmd;
  ASSERT_TRUE(link.every_ms(10.0, [&](int) {
    const bool fresh = link.dev.read(link.sample);
    const bool sent = link.dev.write(hold(link.sample, ac));
    if (link.dev.link_state() == LinkState::closed) {
      closed_seen = true;
      EXPECT_FALSE(fresh);
      next_write = sent;
      next_cmd = link.dev.last_command();
      return false;
    }
    return true;
  }));
  ASSERT_TRUE(closed_seen);
  EXPECT_TRUE(link.sample.status & kStatusLinkFault);
  EXPECT_FALSE(next_write);
  EXPECT_EQ(next_cmd, CommandPayload{});
  EXPECT_EQ(link.dev.counters().link_closed, 1u);
  EXPECT_GE(link.dev.counters().link_faults, 1u);
  EXPECT_FALSE(link.dev.is_open());
  EXPECT_GE(link.log.frames.back().state.time_us, 50000u);  // it streamed until near the end
  // and more of the same neither crashes nor sends anything
  for (int k = 0; k < 10; ++k) {
    EXPECT_FALSE(link.dev.read(link.sample));
    EXPECT_FALSE(link.dev.write(hold(link.sample, ac)));
  }
  EXPECT_TRUE(exited_cleanly(link.emu.wait_exit(5.0)));
}

TEST(SerialLink, NanCommandsBecomeZeroTorqueAndAreCounted) {
  Link link;
  ASSERT_TRUE(link.hold_until(100));
  JointCommand bad = hold(link.sample, centre_alpha());
  bad.tau[1] = std::nan("");
  link.dev.write(bad);
  const std::uint32_t nan_seq = link.dev.last_command_sequence();
  EXPECT_EQ(link.dev.command_counters().non_finite, 1u);
  EXPECT_EQ(link.dev.last_command().setpoint, (std::array<std::int16_t, 4>{}));
  // give the emulator 3 ticks to take it (less than its watchdog)
  const std::uint64_t t = link.dev.last_state().time_us / 1000;
  ASSERT_TRUE(link.every_ms(10.0, [&](int) {
    link.dev.read(link.sample);
    return link.dev.last_state().time_us < 1000 * (t + 3);
  }));
  ASSERT_TRUE(link.hold_until(t + 20));
  bool applied_zero = false;
  for (const Logged& f : link.log.frames) {
    if (f.state.command_echo != nan_seq) continue;
    EXPECT_EQ(f.state.applied, (std::array<std::int16_t, 4>{}));
    applied_zero = true;
  }
  EXPECT_TRUE(applied_zero);
}

TEST(SerialLink, GarbageFromTheHostDoesNotCrashTheEmulator) {
  Link link;
  ASSERT_TRUE(link.hold_until(50));
  // 16 KiB of seeded noise, rich in sync bytes, with broken frames, 256 bytes a tick
  std::mt19937_64 rng(4242);
  std::vector<std::uint8_t> junk;
  while (junk.size() < 16384) {
    const std::uint64_t r = rng();
    switch (r % 8) {
      case 0:
        junk.insert(junk.end(), {kSync0, kSync1, kVersion, 2, 0, 0, 0, 0, 0xFF, 0xFF});
        break;
      case 1: {
        std::array<std::uint8_t, kCommandFrameSize> f{};
        encode_command(static_cast<std::uint32_t>(r), CommandPayload{}, f);
        f[12] ^= 0x10;  // CRC error
        junk.insert(junk.end(), f.begin(), f.end());
        break;
      }
      default:
        junk.push_back(r % 3 == 0 ? kSync0 : static_cast<std::uint8_t>(r >> 16));
    }
  }
  std::size_t at = 0;
  ASSERT_TRUE(link.every_ms(10.0, [&](int) {
    link.dev.read(link.sample);
    const std::size_t n = std::min<std::size_t>(256, junk.size() - at);
    const ssize_t w = ::write(link.dev.native_handle(), junk.data() + at, n);
    if (w > 0) at += static_cast<std::size_t>(w);
    return at < junk.size();
  }));
  const std::uint32_t echo_before = link.dev.last_state().command_echo;
  ASSERT_TRUE(link.hold_until(link.dev.last_state().time_us / 1000 + 50));
  EXPECT_TRUE(link.emu.running());
  const DeviceCounters& d = link.dev.last_state().counters;
  EXPECT_GT(d.rx_crc_errors, 0u);
  EXPECT_GT(d.rx_framing_errors, 0u);
  EXPECT_GT(link.dev.last_state().command_echo, echo_before);  // valid commands still work
  EXPECT_TRUE(link.dev.last_state().status & kDeviceEnabled);
  EXPECT_TRUE(exited_cleanly(link.emu.stop()));
}

TEST(SerialLink, WithADurationTheEmulatorServesTheNextHostToo) {
  Emulator emu({"--duration", "30"});
  const Eigen::Vector3d ac = centre_alpha();
  // the first host runs to echo 200; the echoes 30..100 can then only be the second's
  const std::uint32_t lo[2] = {200, 30}, hi[2] = {1u << 30, 100};
  std::uint32_t device_ms[2] = {0, 0};
  for (int session = 0; session < 2; ++session) {
    // a new driver each time, at once: its command sequence starts again at 1
    SerialDevice dev(emu.path(), delta7());
    dev.open();
    JointSample s;
    timespec next{};
    clock_gettime(CLOCK_MONOTONIC, &next);
    const double until = now_s() + 10.0;
    const auto done = [&]() {
      const std::uint32_t e = dev.last_state().command_echo;
      return e >= lo[session] && e <= hi[session] && dev.link_state() == LinkState::ok;
    };
    while (now_s() < until && !done()) {
      dev.read(s);
      dev.write(hold(s, ac));
      next.tv_nsec += 1000000;
      if (next.tv_nsec >= 1000000000L) {
        next.tv_nsec -= 1000000000L;
        ++next.tv_sec;
      }
      clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr);
    }
    // the device took this host's commands and enabled the amplifiers
    EXPECT_TRUE(done()) << session << ": echo " << dev.last_state().command_echo;
    EXPECT_TRUE(dev.last_state().status & kDeviceEnabled) << session;
    device_ms[session] = static_cast<std::uint32_t>(dev.last_state().time_us / 1000);
  }
  EXPECT_GT(device_ms[1], device_ms[0]);  // the device clock ran on
  EXPECT_TRUE(emu.running());
  EXPECT_TRUE(exited_cleanly(emu.stop()));
}

TEST(Emulator, RefusesBadFlagsAndModelsWithTheirExitStatus) {
  // --help: 0; an unknown flag or a bad value: 2; a missing model file: 3
  const auto status = [](const std::string& args) {
    const int st =
        std::system((std::string(HAPTO_EMULATOR) + " " + args + " >/dev/null 2>&1").c_str());
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  };
  EXPECT_EQ(status("--help"), 0);
  EXPECT_EQ(status("--bogus 1"), 2);
  EXPECT_EQ(status("--drop-every x"), 2);
  EXPECT_EQ(status("--stall-ms 5"), 2);
  EXPECT_EQ(status("--model /nonexistent/model.yaml"), 3);
}

// ---- no allocation in the tick ----

TEST(SerialDevice, ReadSendAndTheDecoderAllocateNothing) {
  Link link;
  ASSERT_TRUE(link.hold_until(30));
  link.dev.set_state_observer(nullptr, nullptr);
  const Eigen::Vector3d ac = centre_alpha();
  std::uint64_t during = 0;
  // until 200 more frames have arrived (however slow the emulator runs), at least 200 ticks
  const std::uint64_t frames_before = link.dev.counters().frames_ok;
  ASSERT_TRUE(link.every_ms(30.0, [&](int k) {
    std::uint64_t before = t_allocations;
    link.dev.read(link.sample);
    during += t_allocations - before;
    const JointCommand c = hold(link.sample, ac);
    before = t_allocations;
    link.dev.write(c);
    during += t_allocations - before;
    return k < 200 || link.dev.counters().frames_ok < frames_before + 200;
  }));
  EXPECT_EQ(during, 0u);

  // the decoder in memory: frames, garbage, errors
  Decoder dec;
  std::array<std::uint8_t, kStateFrameSize> f{};
  std::uint64_t frames = 0;
  const std::uint64_t before = t_allocations;
  for (std::uint32_t k = 0; k < 1000; ++k) {
    encode_state(k, StatePayload{}, f);
    if (k % 7 == 0) f[20] ^= 1;
    dec.feed(f, [&](const Frame&) { ++frames; });
  }
  EXPECT_EQ(t_allocations - before, 0u);
  EXPECT_EQ(frames, 1000u - 143u);
}

}  // namespace
}  // namespace hapto::device
