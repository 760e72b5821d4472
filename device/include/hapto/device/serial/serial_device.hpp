// serial_device.hpp: the host driver of the prototype's serial link ("serial:PATH").
//
// The microcontroller streams one state frame per millisecond over a USB CDC serial
// device (/dev/ttyACM0) and takes one command frame per host tick (protocol.hpp). read()
// drains what the kernel has without blocking, decodes it, keeps the newest state and
// turns counts into joint angles; send() turns joint torques into current set-points.
//
// Link state (docs/protocol.md): waiting -> ok <-> stale -> fault -> (recover_frames good
// frames) ok; closed (EOF, EIO, hang-up) until open() again. In waiting, fault and
// closed every command goes out as zero current with the enable flag off.
//
// read() and send() neither allocate, lock, throw nor block.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "hapto/device/device.hpp"
#include "hapto/device/serial/protocol.hpp"

namespace hapto::device {

struct SerialDef {
  double connect_timeout_s = 0.5;     // waiting: link fault when no state frame came this long
  double stale_fault_s = 0.010;       // link fault after this long without a new state frame
  double error_budget = 8.0;          // link fault when the leaky error count reaches this
  double error_leak = 1.0 / 16.0;     // taken off the error count per good frame
  int recover_frames = 10;            // consecutive good frames that clear a fault
  double velocity_cutoff_hz = 100.0;  // first-order low-pass on the differences; 0: raw
  int max_chunks_per_read = 16;       // bound on the drain per read(), 4 KiB each
};

enum class LinkState : std::uint8_t {
  waiting,  // open, no state frame yet (fault after connect_timeout_s)
  ok,       // a new state frame in the last read
  stale,    // none in the last read, the last one younger than stale_fault_s
  fault,    // stale too long or too many errors: commands are zero until recovery
  closed,   // not open, or the link went away (EOF, EIO, hang-up)
};
const char* to_string(LinkState s) noexcept;

struct SerialCounters {
  // what arrived (decoder and sequence tracker, state frames only)
  std::uint64_t frames_ok = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t truncated = 0;
  std::uint64_t oversized = 0;   // length above the largest payload
  std::uint64_t bad_length = 0;  // length not the one of its type
  std::uint64_t bad_version = 0;
  std::uint64_t bad_type = 0;  // unknown types and command frames from the device
  std::uint64_t bytes_skipped = 0;
  std::uint64_t lost = 0;
  std::uint64_t out_of_order = 0;
  std::uint64_t duplicates = 0;
  std::uint64_t restarts = 0;
  // the host's side
  std::uint64_t reads = 0;
  std::uint64_t stale_reads = 0;     // reads without a new state frame
  std::uint64_t link_faults = 0;     // entries into fault or closed
  std::uint64_t link_closed = 0;     // EOF, EIO or hang-up seen
  std::uint64_t commands_sent = 0;   // command frames handed to the kernel
  std::uint64_t zero_commands = 0;   // of those, forced to zero by the link state
  std::uint64_t dropped_writes = 0;  // kernel buffer full: command not sent
  std::uint64_t partial_writes = 0;  // frame tail kept and sent first next tick
  // the device's own counters from its newest state frame
  protocol::DeviceCounters device;
};

class SerialDevice final : public Device {
 public:
  // throws std::invalid_argument when the model's drive train cannot scale the link
  SerialDevice(std::string path, DeviceModel model, SerialDef def = {});
  ~SerialDevice() override;

  // open(2) O_RDWR|O_NOCTTY|O_NONBLOCK, exclusive, raw termios (no flow control,
  // VMIN=VTIME=0); throws std::runtime_error naming the path
  void open() override;
  // sends one zero command with enable off, then closes
  void close() noexcept override;
  bool is_open() const noexcept override { return fd_ >= 0; }

  // true when a new state frame arrived since the last read; sample always holds the
  // newest state and status says stale, link fault or device watchdog
  bool read(JointSample& sample) noexcept override;

  const std::string& path() const noexcept { return path_; }
  LinkState link_state() const noexcept { return state_; }
  const SerialCounters& counters() const noexcept { return counters_; }
  // the newest state frame as it came (echo of the applied command, device counters)
  const protocol::StatePayload& last_state() const noexcept { return last_state_; }
  // the command frame last handed to send(), after the link-state guard
  const protocol::CommandPayload& last_command() const noexcept { return last_command_; }
  std::uint32_t last_command_sequence() const noexcept { return tx_sequence_; }
  // host monotonic clock [s] of the newest state frame and of the current fault
  double last_frame_time() const noexcept { return last_frame_s_; }
  double fault_time() const noexcept { return fault_s_; }
  // the leaky error count (docs/protocol.md): the link faults when it reaches error_budget
  double error_level() const noexcept { return error_level_; }
  // the file descriptor, for callers that poll() between ticks; -1 when closed
  int native_handle() const noexcept { return fd_; }

  // called from read() for every newest state frame in order (recording, tests); must not
  // block or allocate; nullptr to remove
  using StateObserver = void (*)(void* context, std::uint32_t sequence,
                                 const protocol::StatePayload& state);
  void set_state_observer(StateObserver fn, void* context) noexcept {
    observer_ = fn;
    observer_context_ = context;
  }

 protected:
  bool send(const JointCommand& command) noexcept override;

 private:
  void on_frame(const protocol::Frame& frame, double now) noexcept;
  void take_errors() noexcept;
  void enter_fault(double now) noexcept;
  void link_lost(double now) noexcept;
  bool write_bytes(const std::uint8_t* data, std::size_t size) noexcept;
  void sync_counters() noexcept;

  std::string path_;
  SerialDef def_;
  protocol::LinkScale scale_;
  int fd_ = -1;
  LinkState state_ = LinkState::closed;

  // receive side
  protocol::Decoder decoder_;
  protocol::SequenceTracker tracker_;
  std::array<std::uint8_t, 4096> rx_{};
  std::uint64_t foreign_frames_ = 0;  // valid frames that are not state frames
  std::uint64_t errors_seen_ = 0;     // max(decoder errors, gaps) + foreign already charged
  double error_level_ = 0.0;          // leaky error count
  int good_run_ = 0;                  // consecutive good frames
  bool fresh_ = false;                // a newest frame arrived in this read
  protocol::StatePayload last_state_;
  std::uint32_t last_sequence_ = 0;
  double last_frame_s_ = 0.0, fault_s_ = 0.0;

  // joints: 3 delta, 3 wrist, gripper; velocity estimate by filtered differences
  std::array<double, protocol::kJoints> q_{}, q_dot_{};
  double q_time_s_ = -1.0;  // device time of q_ [s]; < 0: none yet

  // send side
  std::uint32_t tx_sequence_ = 0;
  protocol::CommandPayload last_command_;
  std::array<std::uint8_t, protocol::kMaxFrameSize> tx_{};
  std::array<std::uint8_t, protocol::kMaxFrameSize> pending_{};  // unsent frame tail
  std::size_t pending_size_ = 0;

  SerialCounters counters_;
  StateObserver observer_ = nullptr;
  void* observer_context_ = nullptr;
};

// what open_device("serial:PATH") builds (not yet opened)
std::unique_ptr<Device> make_serial_device(const std::string& path, DeviceModel model);

}  // namespace hapto::device
