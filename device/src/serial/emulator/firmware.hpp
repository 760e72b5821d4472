// firmware.hpp: what the prototype's microcontroller does each millisecond, around the
// simulated device instead of motors and encoders.
//
// Each tick: take the newest valid command frame that arrived, or zero current when
// there has been none for watchdog_ms (the watchdog), advance the plant by exactly 1 ms
// of virtual time, and encode one state frame. Fault injection (corrupt, drop, stall)
// acts on the outgoing state frames only. No allocation after construction.
#pragma once

#include <cstdint>
#include <random>
#include <span>

#include "hapto/device/serial/protocol.hpp"
#include "hapto/device/sim/sim_device.hpp"

namespace hapto::emulator {

namespace protocol = device::protocol;

struct FirmwareDef {
  int watchdog_ms = 10;       // zero torque after this long without a valid command
  int corrupt_every = 0;      // flip one payload bit of every Nth state frame; 0: never
  int drop_every = 0;         // leave out every Nth state frame; 0: never
  long stall_after_ms = -1;   // from this device time on [ms] ...
  long stall_ms = 0;          // ... send no state frame for this long
  std::uint64_t seed = 1;     // picks the flipped bits
  double hand_n_per_m = 0.0;  // an operator's hand holds the handle where it starts, this
                              // stiff [N/m]; 0: nobody holds it
  device::SimDef sim;         // the plant; virtual_time is forced on
};

// what happened to the outgoing state frames
struct TxCounters {
  std::uint64_t built = 0;      // state frames made (one per tick)
  std::uint64_t dropped = 0;    // left out by drop_every
  std::uint64_t stalled = 0;    // left out by the stall
  std::uint64_t corrupted = 0;  // sent with a flipped bit
};

class Firmware {
 public:
  static constexpr double kTick = 1e-3;  // [s]

  Firmware(device::DeviceModel model, FirmwareDef def);

  // bytes from the host: decode, keep the newest valid command
  void receive(std::span<const std::uint8_t> bytes) noexcept;
  // the host closed its side: forget its partial frame and its sequence (the next host
  // starts its own); the watchdog zeroes torque meanwhile
  void host_left() noexcept;
  // one tick; the state frame goes into out, its size is returned (0: none this tick);
  // late: the loop missed its deadline (reported in the status)
  std::size_t tick(std::span<std::uint8_t> out, bool late) noexcept;

  std::uint64_t time_ms() const noexcept { return ticks_; }
  const protocol::DeviceCounters& counters() const noexcept { return counters_; }
  const TxCounters& tx() const noexcept { return tx_; }
  bool watchdog() const noexcept { return watchdog_; }
  const device::SimDevice& device() const noexcept { return sim_; }

 private:
  void count_rx_errors() noexcept;

  FirmwareDef def_;
  device::SimDevice sim_;
  protocol::LinkScale scale_;

  // receive side
  protocol::Decoder decoder_;
  protocol::SequenceTracker tracker_;
  protocol::DeviceCounters counters_;
  std::uint64_t foreign_ = 0;  // valid frames that are not commands
  bool rx_error_ = false;      // a bad frame since the last state frame
  bool has_new_ = false;       // a newest command arrived since the last tick
  protocol::CommandPayload new_command_;
  std::uint32_t new_sequence_ = 0;

  // the command in effect and the watchdog
  bool has_command_ = false;
  protocol::CommandPayload command_;
  std::uint32_t command_sequence_ = 0;
  std::uint64_t command_tick_ = 0;  // tick at which it was taken
  bool watchdog_ = false;

  // send side
  std::uint64_t ticks_ = 0;
  std::uint32_t tx_sequence_ = 0;
  std::array<std::int32_t, protocol::kJoints> counts_{};
  TxCounters tx_;
  std::mt19937_64 rng_;
};

}  // namespace hapto::emulator
