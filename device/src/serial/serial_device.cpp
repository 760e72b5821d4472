// serial_device.cpp: the host side of the serial link: termios, drain, decode, link
// state, counts -> angles, torques -> set-points.
#include "hapto/device/serial/serial_device.hpp"

#include "hapto/core/clock.hpp"
#include "hapto/core/errors.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <ctime>
#include <stdexcept>

namespace hapto::device {

namespace {

using namespace protocol;

constexpr double kTwoPi = 6.283185307179586;

double monotonic_s() noexcept { return monotonic_seconds(); }

// the link is gone when poll reports a hang-up or an error
bool hung_up(int fd) noexcept {
  pollfd p{fd, POLLIN, 0};
  if (::poll(&p, 1, 0) < 0) return errno != EINTR;
  return (p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0;
}

}  // namespace

const char* to_string(LinkState s) noexcept {
  switch (s) {
    case LinkState::waiting:
      return "waiting";
    case LinkState::ok:
      return "ok";
    case LinkState::stale:
      return "stale";
    case LinkState::fault:
      return "fault";
    case LinkState::closed:
      return "closed";
  }
  return "?";
}

SerialDevice::SerialDevice(std::string path, DeviceModel model, SerialDef def)
    : Device(std::move(model)),
      path_(std::move(path)),
      def_(def),
      scale_(link_scale(this->model())) {
  // the definition must describe a usable state machine
  if (!(def_.connect_timeout_s > 0.0) || !(def_.stale_fault_s > 0.0) ||
      !(def_.error_budget > 0.0) || !(def_.error_leak >= 0.0) || def_.recover_frames < 1 ||
      !(def_.velocity_cutoff_hz >= 0.0) || def_.max_chunks_per_read < 1) {
    throw std::invalid_argument("serial:" + path_ + ": SerialDef has a value out of range");
  }
}

SerialDevice::~SerialDevice() { close(); }

void SerialDevice::open() {
  close();
  // non-blocking, not our controlling terminal
  const int fd = ::open(path_.c_str(), O_RDWR | O_NOCTTY | O_NONBLOCK | O_CLOEXEC);
  if (fd < 0) {
    throw InputError("serial:" + path_, 0, 0, "device",
                     std::string("cannot open: ") + std::strerror(errno));
  }
  const auto fail = [&](const char* what) {
    const int e = errno;
    ::close(fd);
    throw InputError("serial:" + path_, 0, 0, "device",
                     std::string(what) + ": " + std::strerror(e));
  };
  if (!::isatty(fd)) fail("not a serial (tty) device");

  // raw bytes, no flow control, reads return at once
  termios t{};
  if (::tcgetattr(fd, &t) != 0) fail("cannot read the terminal settings");
  ::cfmakeraw(&t);
  t.c_cflag |= CLOCAL | CREAD;
  t.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
  t.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  t.c_cc[VMIN] = 0;
  t.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &t) != 0) fail("cannot set raw mode");
  // one host per device; not fatal where the driver refuses
  (void)::ioctl(fd, TIOCEXCL);

  // a fresh link: the stale timer starts now
  fd_ = fd;
  state_ = LinkState::waiting;
  decoder_.reset();
  tracker_.reset();
  take_errors();
  error_level_ = 0.0;
  good_run_ = 0;
  q_time_s_ = -1.0;
  pending_size_ = 0;
  tx_sequence_ = 0;  // the device sees sequence 1 as a new host
  last_frame_s_ = monotonic_s();
  fault_s_ = 0.0;
}

void SerialDevice::close() noexcept {
  if (fd_ >= 0) {
    // leave the amplifiers off: the unsent tail, then one zero command
    last_command_ = CommandPayload{};
    const std::size_t n = encode_command(++tx_sequence_, last_command_, tx_);
    if (pending_size_ > 0) (void)::write(fd_, pending_.data(), pending_size_);
    (void)::write(fd_, tx_.data(), n);
    (void)::ioctl(fd_, TIOCNXCL);
    ::close(fd_);
    fd_ = -1;
  }
  pending_size_ = 0;
  state_ = LinkState::closed;
}

void SerialDevice::link_lost(double now) noexcept {
  // EOF, EIO or hang-up: the device is gone until open() again
  if (state_ != LinkState::fault && state_ != LinkState::closed) ++counters_.link_faults;
  ++counters_.link_closed;
  state_ = LinkState::closed;
  fault_s_ = now;
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pending_size_ = 0;
}

void SerialDevice::enter_fault(double now) noexcept {
  if (state_ == LinkState::fault || state_ == LinkState::closed) return;
  ++counters_.link_faults;
  state_ = LinkState::fault;
  fault_s_ = now;
  good_run_ = 0;
}

void SerialDevice::take_errors() noexcept {
  // every rejected frame and every gap raises the error level and breaks the good run; a
  // damaged state frame is both (the decoder refuses it, then the sequence shows its gap)
  // and counts once: the larger of the two counts is charged
  const std::uint64_t now_seen =
      std::max<std::uint64_t>(decoder_.counters().errors(), tracker_.counters().gaps) +
      foreign_frames_;
  if (now_seen > errors_seen_) {
    error_level_ += static_cast<double>(now_seen - errors_seen_);
    good_run_ = 0;
  }
  errors_seen_ = now_seen;
}

void SerialDevice::on_frame(const Frame& frame, double now) noexcept {
  take_errors();
  // the device sends state frames only
  if (frame.type != FrameType::state) {
    ++foreign_frames_;
    take_errors();
    return;
  }
  ++counters_.frames_ok;
  const SeqVerdict v = tracker_.track(frame.sequence);
  take_errors();
  if (!is_newest(v)) return;
  if (v == SeqVerdict::restart) q_time_s_ = -1.0;

  // a good newest frame: the link is alive
  fresh_ = true;
  ++good_run_;
  error_level_ = std::max(0.0, error_level_ - def_.error_leak);
  last_state_ = frame.state;
  last_sequence_ = frame.sequence;
  last_frame_s_ = now;

  // counts -> joint angles
  const StatePayload& s = frame.state;
  std::array<double, kJoints> q{};
  for (int j = 0; j < kJoints; ++j) {
    const double per = j < 3 ? scale_.delta_rad_per_count
                             : (j < 6 ? scale_.wrist_rad_per_count : scale_.gripper_rad_per_count);
    q[static_cast<std::size_t>(j)] =
        static_cast<double>(s.counts[static_cast<std::size_t>(j)]) * per;
  }

  // velocities: difference quotient over device time, then a first-order low-pass
  const double t = 1e-6 * static_cast<double>(s.time_us);
  const double dt = t - q_time_s_;
  if (q_time_s_ >= 0.0 && dt > 0.0 && dt <= 0.1) {
    const double a =
        def_.velocity_cutoff_hz > 0.0 ? dt / (dt + 1.0 / (kTwoPi * def_.velocity_cutoff_hz)) : 1.0;
    for (std::size_t j = 0; j < q.size(); ++j) q_dot_[j] += a * ((q[j] - q_[j]) / dt - q_dot_[j]);
  } else {
    q_dot_.fill(0.0);
  }
  q_ = q;
  q_time_s_ = t;
  if (observer_ != nullptr) observer_(observer_context_, frame.sequence, frame.state);
}

void SerialDevice::sync_counters() noexcept {
  const DecoderCounters& d = decoder_.counters();
  counters_.crc_errors = d.crc_errors;
  counters_.truncated = d.truncated;
  counters_.oversized = d.oversized;
  counters_.bad_length = d.bad_length;
  counters_.bad_version = d.bad_version;
  counters_.bad_type = d.bad_type + foreign_frames_;
  counters_.bytes_skipped = d.bytes_skipped;
  const SequenceCounters& s = tracker_.counters();
  counters_.lost = s.lost;
  counters_.out_of_order = s.out_of_order;
  counters_.duplicates = s.duplicates;
  counters_.restarts = s.restarts;
  counters_.device = last_state_.counters;
}

bool SerialDevice::read(JointSample& sample) noexcept {
  ++counters_.reads;
  const double now = monotonic_s();
  fresh_ = false;

  // drain what the kernel holds, a bounded number of chunks
  for (int k = 0; fd_ >= 0 && k < def_.max_chunks_per_read; ++k) {
    const ssize_t n = ::read(fd_, rx_.data(), rx_.size());
    if (n > 0) {
      decoder_.feed(std::span<const std::uint8_t>(rx_.data(), static_cast<std::size_t>(n)),
                    [&](const Frame& f) { on_frame(f, now); });
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    // nothing now (0 with VMIN=0, or EAGAIN), unless the other end hung up
    if (n == 0 || errno == EAGAIN || errno == EWOULDBLOCK) {
      if (hung_up(fd_)) link_lost(now);
      break;
    }
    link_lost(now);
    break;
  }
  take_errors();

  // the link state: errors over budget, stale too long, recovery
  if (!fresh_) ++counters_.stale_reads;
  if (state_ != LinkState::closed) {
    if (error_level_ >= def_.error_budget) enter_fault(now);
    if (state_ == LinkState::fault) {
      if (fresh_ && good_run_ >= def_.recover_frames) {
        state_ = LinkState::ok;
        error_level_ = 0.0;
      }
    } else if (fresh_) {
      state_ = LinkState::ok;
    } else if (now - last_frame_s_ >=
               (state_ == LinkState::waiting ? def_.connect_timeout_s : def_.stale_fault_s)) {
      enter_fault(now);
    } else if (state_ == LinkState::ok) {
      state_ = LinkState::stale;
    }
  }
  sync_counters();

  // the newest state, with what is wrong with it
  sample.t = 1e-6 * static_cast<double>(last_state_.time_us);
  sample.sequence = last_sequence_;
  sample.alpha = Eigen::Vector3d(q_[0], q_[1], q_[2]);
  sample.alpha_dot = Eigen::Vector3d(q_dot_[0], q_dot_[1], q_dot_[2]);
  sample.wrist = Eigen::Vector3d(q_[3], q_[4], q_[5]);
  sample.wrist_dot = Eigen::Vector3d(q_dot_[3], q_dot_[4], q_dot_[5]);
  sample.gripper = q_[6];
  sample.gripper_dot = q_dot_[6];
  sample.status = kStatusOk;
  if (!fresh_) sample.status |= kStatusStale;
  if (state_ == LinkState::fault || state_ == LinkState::closed) sample.status |= kStatusLinkFault;
  if (last_state_.status & kDeviceWatchdog) sample.status |= kStatusWatchdog;
  return fresh_ && state_ != LinkState::closed;
}

bool SerialDevice::write_bytes(const std::uint8_t* data, std::size_t size) noexcept {
  // a write error other than a full buffer means the link is gone
  const auto failed = [&]() {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      ++counters_.dropped_writes;
    } else {
      link_lost(monotonic_s());
    }
    return false;
  };
  // first the tail of an earlier frame, or the device would lose the framing
  if (pending_size_ > 0) {
    const ssize_t n = ::write(fd_, pending_.data(), pending_size_);
    if (n < 0) return failed();
    const std::size_t done = static_cast<std::size_t>(n);
    if (done < pending_size_) {
      std::memmove(pending_.data(), pending_.data() + done, pending_size_ - done);
      pending_size_ -= done;
      ++counters_.dropped_writes;
      return false;
    }
    pending_size_ = 0;
  }
  // then the frame; a partial write keeps its tail for the next tick
  const ssize_t n = ::write(fd_, data, size);
  if (n < 0) return failed();
  const std::size_t done = static_cast<std::size_t>(n);
  if (done < size) {
    std::memcpy(pending_.data(), data + done, size - done);
    pending_size_ = size - done;
    ++counters_.partial_writes;
  }
  return true;
}

bool SerialDevice::send(const JointCommand& command) noexcept {
  // only a live link carries torque; every other state sends zero with enable off
  const bool live = fd_ >= 0 && (state_ == LinkState::ok || state_ == LinkState::stale);
  CommandPayload c;
  if (live) {
    for (int i = 0; i < 3; ++i) {
      c.setpoint[static_cast<std::size_t>(i)] =
          to_setpoint(command.tau[i], scale_.delta_nm_per_unit);
    }
    c.setpoint[3] = to_setpoint(command.gripper_tau, scale_.gripper_nm_per_unit);
    c.flags = kCommandEnable;
  }
  last_command_ = c;
  if (fd_ < 0) return false;

  // one frame per tick, never blocking
  const std::size_t n = encode_command(++tx_sequence_, c, tx_);
  if (!write_bytes(tx_.data(), n)) return false;
  ++counters_.commands_sent;
  if (!live) ++counters_.zero_commands;
  return live;
}

std::unique_ptr<Device> make_serial_device(const std::string& path, DeviceModel model) {
  return std::make_unique<SerialDevice>(path, std::move(model));
}

}  // namespace hapto::device
