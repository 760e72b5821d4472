// protocol.hpp: the framed binary protocol between the host and the device's
// microcontroller (docs/protocol.md has the byte tables and a worked example).
//
// Frame (little-endian): sync A5 5A | version | type | sequence u32 | length u16 |
// payload | CRC-16/CCITT-FALSE over version..payload (u16). The device sends one state
// frame per millisecond, the host one command frame per tick.
//
// Nothing here allocates: encoders write into caller buffers and the Decoder keeps one
// fixed buffer. Nothing throws except link_scale() on a model without a drive train.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>

#include "hapto/device/model/model.hpp"

namespace hapto::device::protocol {

inline constexpr std::uint8_t kSync0 = 0xA5;
inline constexpr std::uint8_t kSync1 = 0x5A;
inline constexpr std::uint8_t kVersion = 1;

enum class FrameType : std::uint8_t {
  state = 1,    // device -> host
  command = 2,  // host -> device
};

inline constexpr std::size_t kHeaderSize = 10;  // sync, version, type, sequence, length
inline constexpr std::size_t kCrcSize = 2;
inline constexpr std::size_t kStatePayloadSize = 72;
inline constexpr std::size_t kCommandPayloadSize = 10;
inline constexpr std::size_t kMaxPayload = kStatePayloadSize;  // larger lengths: oversized
inline constexpr std::size_t kMaxFrameSize = kHeaderSize + kMaxPayload + kCrcSize;
inline constexpr std::size_t kStateFrameSize = kHeaderSize + kStatePayloadSize + kCrcSize;
inline constexpr std::size_t kCommandFrameSize = kHeaderSize + kCommandPayloadSize + kCrcSize;

inline constexpr int kJoints = 7;  // encoders: 3 delta motors, 3 wrist joints, gripper motor
inline constexpr int kMotors = 4;  // set-points: 3 delta motors, gripper motor
inline constexpr int kWristCountsPerRev = 4096;  // wrist encoders sit on the joints, direct
inline constexpr int kSetpointFull = 32767;      // +-32767 is +-peak current

// bits of StatePayload::status (the device's own view; the host maps them to StatusBits)
enum DeviceStatus : std::uint32_t {
  kDeviceEnabled = 1u << 0,     // amplifiers on: an enabled command is being applied
  kDeviceWatchdog = 1u << 1,    // torque zeroed: no valid command for the watchdog time
  kDeviceRxError = 1u << 2,     // a bad frame arrived since the last state frame
  kDeviceLate = 1u << 3,        // the firmware loop missed its deadline this tick
  kDevicePlantFault = 1u << 4,  // a sensor read failed (counts are the last good ones)
};

// bits of CommandPayload::flags
enum CommandFlags : std::uint16_t {
  kCommandEnable = 1u << 0,  // apply the set-points; off: amplifiers off, zero current
};

// counters the device keeps about what it received (wrap at 2^32)
struct DeviceCounters {
  std::uint32_t watchdog_trips = 0;
  std::uint32_t rx_ok = 0;  // valid command frames
  std::uint32_t rx_crc_errors = 0;
  std::uint32_t rx_framing_errors = 0;  // truncated, oversized, bad length/version/type
  std::uint32_t rx_lost = 0;            // gaps in the command sequence
  bool operator==(const DeviceCounters&) const = default;
};

// device -> host, once per device tick
struct StatePayload {
  std::uint64_t time_us = 0;                    // device clock [us]
  std::array<std::int32_t, kJoints> counts{};   // encoder counts from the calibrated zero
  std::array<std::int16_t, kMotors> applied{};  // set-points applied during this tick
  std::uint32_t status = 0;                     // DeviceStatus
  std::uint32_t command_echo = 0;  // sequence of the command applied in this tick; 0: none
  DeviceCounters counters;
  bool operator==(const StatePayload&) const = default;
};

// host -> device, once per host tick
struct CommandPayload {
  std::array<std::int16_t, kMotors> setpoint{};  // current set-points, +-32767 = +-peak
  std::uint16_t flags = 0;                       // CommandFlags
  bool operator==(const CommandPayload&) const = default;
};

// one decoded frame; state or command is valid according to type
struct Frame {
  FrameType type = FrameType::state;
  std::uint32_t sequence = 0;
  StatePayload state;
  CommandPayload command;
};

// CRC-16/CCITT-FALSE: poly 0x1021, init 0xFFFF, no reflection, xorout 0; check 0x29B1
std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc = 0xFFFF) noexcept;

// whole frames into out; the size written, 0 when out is too small
std::size_t encode_state(std::uint32_t sequence, const StatePayload& s,
                         std::span<std::uint8_t> out) noexcept;
std::size_t encode_command(std::uint32_t sequence, const CommandPayload& c,
                           std::span<std::uint8_t> out) noexcept;
// any header and payload, for tests and tools (bad versions, types, lengths)
std::size_t encode_raw(std::uint8_t version, std::uint8_t type, std::uint32_t sequence,
                       std::span<const std::uint8_t> payload, std::span<std::uint8_t> out) noexcept;

// payload bytes <-> structs (size must be the type's payload size)
void put_state(const StatePayload& s, std::span<std::uint8_t, kStatePayloadSize> out) noexcept;
void put_command(const CommandPayload& c,
                 std::span<std::uint8_t, kCommandPayloadSize> out) noexcept;
StatePayload get_state(std::span<const std::uint8_t, kStatePayloadSize> in) noexcept;
CommandPayload get_command(std::span<const std::uint8_t, kCommandPayloadSize> in) noexcept;

// what the decoder rejected, and why
struct DecoderCounters {
  std::uint64_t frames_ok = 0;
  std::uint64_t crc_errors = 0;
  std::uint64_t truncated = 0;   // another frame began inside it (bytes went missing)
  std::uint64_t oversized = 0;   // length above kMaxPayload
  std::uint64_t bad_length = 0;  // length not the one of its type
  std::uint64_t bad_version = 0;
  std::uint64_t bad_type = 0;
  std::uint64_t bytes_skipped = 0;  // bytes outside any frame (garbage, rejected frames)
  std::uint64_t errors() const noexcept {
    return crc_errors + truncated + oversized + bad_length + bad_version + bad_type;
  }
};

// streaming decoder: feed it byte chunks of any size and split; it resynchronises on the
// sync bytes and rescans a rejected frame's bytes from its second byte, so a good frame
// after a bad one is never lost. One fixed buffer, no allocation.
class Decoder {
 public:
  // calls on_frame(const Frame&) for every valid frame, in stream order
  template <typename OnFrame>
  void feed(std::span<const std::uint8_t> bytes, OnFrame&& on_frame) {
    for (const std::uint8_t b : bytes) {
      push(b);
      while (next(frame_)) on_frame(static_cast<const Frame&>(frame_));
    }
  }

  // forget a partial frame (after reopening the link); counters stay
  void reset() noexcept { head_ = size_ = 0; }
  const DecoderCounters& counters() const noexcept { return counters_; }
  std::size_t pending() const noexcept { return size_; }  // bytes of an incomplete frame

 private:
  void push(std::uint8_t b) noexcept;
  bool next(Frame& out) noexcept;  // true with a frame; false when it needs more bytes
  void reject(std::uint64_t& counter, std::size_t candidate) noexcept;
  bool frame_start_inside(std::size_t candidate) const noexcept;
  std::uint8_t at(std::size_t i) const noexcept { return buf_[head_ + i]; }

  std::array<std::uint8_t, 2 * kMaxFrameSize> buf_{};
  std::size_t head_ = 0, size_ = 0;  // unresolved bytes: buf_[head_, head_ + size_)
  Frame frame_;
  DecoderCounters counters_;
};

// what a sequence number says about a frame
enum class SeqVerdict : std::uint8_t {
  first,      // the first frame seen: the baseline
  next,       // newest + 1
  gap,        // newer, with frames missing before it (counted as lost)
  late,       // older than the newest, not seen before (out of order; one lost fewer)
  duplicate,  // seen before
  restart,    // 1 again (senders count from 1), behind the 64-frame window, or 2^16
              // ahead: the sender restarted
};

// the newest frames are first, next, gap and restart; the others carry older data
inline bool is_newest(SeqVerdict v) noexcept {
  return v == SeqVerdict::first || v == SeqVerdict::next || v == SeqVerdict::gap ||
         v == SeqVerdict::restart;
}

struct SequenceCounters {
  std::uint64_t gaps = 0;          // gap events
  std::uint64_t lost = 0;          // frames missing (minus those that came late)
  std::uint64_t out_of_order = 0;  // late: older than the newest, inside the window
  std::uint64_t duplicates = 0;
  std::uint64_t restarts = 0;
};

// counts lost, out-of-order and duplicate frames over a 64-frame window
class SequenceTracker {
 public:
  static constexpr std::uint32_t kRestartDistance = 1u << 16;  // a jump this far ahead

  SeqVerdict track(std::uint32_t sequence) noexcept;
  void reset() noexcept { started_ = false; }
  const SequenceCounters& counters() const noexcept { return counters_; }
  std::uint32_t newest() const noexcept { return newest_; }

 private:
  bool started_ = false;
  std::uint32_t newest_ = 0;
  std::uint64_t window_ = 0;  // bit k: newest_ - k was received
  SequenceCounters counters_;
};

// counts and set-points in SI units, from a model's drive train
struct LinkScale {
  double delta_rad_per_count = 0.0;    // 2 pi / (counts per motor rev * capstan ratio)
  double wrist_rad_per_count = 0.0;    // 2 pi / kWristCountsPerRev
  double gripper_rad_per_count = 0.0;  // 2 pi / (gripper counts per rev * gripper ratio)
  double delta_nm_per_unit = 0.0;      // joint torque per set-point unit: k_t ratio i_peak/32767
  double gripper_nm_per_unit = 0.0;
};

// throws std::invalid_argument naming the field when the drive train has a zero or
// negative count, ratio, torque constant or peak current
LinkScale link_scale(const DeviceModel& model);

// angle -> whole counts, rounded; saturates at the int32 range, NaN -> 0
std::int32_t to_counts(double angle, double rad_per_count) noexcept;
// joint torque -> set-point, rounded; saturates at +-kSetpointFull, NaN -> 0
std::int16_t to_setpoint(double torque, double nm_per_unit) noexcept;

}  // namespace hapto::device::protocol
