// firmware.cpp: the emulated firmware's tick: commands in, watchdog, plant, state out.
#include "firmware.hpp"

#include <cmath>

namespace hapto::emulator {

using namespace device::protocol;

namespace {

device::SimDef virtual_time(device::SimDef def) {
  def.virtual_time = true;
  return def;
}

}  // namespace

Firmware::Firmware(device::DeviceModel model, FirmwareDef def)
    : def_(std::move(def)),
      sim_(std::move(model), virtual_time(def_.sim)),
      scale_(link_scale(sim_.model())),
      rng_(def_.seed) {
  sim_.open();
  if (def_.hand_n_per_m > 0.0) {
    device::HandDef hand;
    hand.active = true;
    hand.stiffness_n_per_m = def_.hand_n_per_m;
    sim_.set_hand(hand);  // no target: it holds the grasp point
  }
  // the encoders at power-up
  device::JointSample s;
  sim_.read(s);
  for (int i = 0; i < 3; ++i) {
    counts_[static_cast<std::size_t>(i)] = to_counts(s.alpha[i], scale_.delta_rad_per_count);
    counts_[static_cast<std::size_t>(3 + i)] = to_counts(s.wrist[i], scale_.wrist_rad_per_count);
  }
  counts_[6] = to_counts(s.gripper, scale_.gripper_rad_per_count);
}

void Firmware::count_rx_errors() noexcept {
  // CRC errors apart, every other rejection is a framing error
  const DecoderCounters& d = decoder_.counters();
  const auto crc = static_cast<std::uint32_t>(d.crc_errors);
  const auto framing = static_cast<std::uint32_t>(d.errors() - d.crc_errors + foreign_);
  if (crc != counters_.rx_crc_errors || framing != counters_.rx_framing_errors) rx_error_ = true;
  counters_.rx_crc_errors = crc;
  counters_.rx_framing_errors = framing;
  counters_.rx_lost = static_cast<std::uint32_t>(tracker_.counters().lost);
}

void Firmware::receive(std::span<const std::uint8_t> bytes) noexcept {
  decoder_.feed(bytes, [&](const Frame& f) {
    if (f.type != FrameType::command) {
      ++foreign_;
      return;
    }
    ++counters_.rx_ok;
    // only the newest command counts; late and duplicate ones are dropped
    if (!is_newest(tracker_.track(f.sequence))) return;
    new_command_ = f.command;
    new_sequence_ = f.sequence;
    has_new_ = true;
  });
  count_rx_errors();
}

void Firmware::host_left() noexcept {
  decoder_.reset();
  tracker_.reset();
  has_new_ = false;
}

std::size_t Firmware::tick(std::span<std::uint8_t> out, bool late) noexcept {
  // a new valid command re-arms the watchdog
  if (has_new_) {
    has_new_ = false;
    has_command_ = true;
    command_ = new_command_;
    command_sequence_ = new_sequence_;
    command_tick_ = ticks_;
    watchdog_ = false;
  }
  // none for watchdog_ms: zero current until the next one
  if (has_command_ && !watchdog_ &&
      ticks_ - command_tick_ >= static_cast<std::uint64_t>(def_.watchdog_ms)) {
    watchdog_ = true;
    ++counters_.watchdog_trips;
  }
  const bool enabled = has_command_ && !watchdog_ && (command_.flags & kCommandEnable) != 0;

  // set-points -> joint torques, then 1 ms of plant
  StatePayload st;
  if (enabled) st.applied = command_.setpoint;
  device::JointCommand jc;
  for (int i = 0; i < 3; ++i)
    jc.tau[i] = st.applied[static_cast<std::size_t>(i)] * scale_.delta_nm_per_unit;
  jc.gripper_tau = st.applied[3] * scale_.gripper_nm_per_unit;
  sim_.write(jc);
  sim_.advance(kTick);
  ++ticks_;

  // the encoders; a failed read keeps the last counts and says so
  device::JointSample s;
  const bool read_ok =
      sim_.read(s) && s.alpha.allFinite() && s.wrist.allFinite() && std::isfinite(s.gripper);
  if (read_ok) {
    for (int i = 0; i < 3; ++i) {
      counts_[static_cast<std::size_t>(i)] = to_counts(s.alpha[i], scale_.delta_rad_per_count);
      counts_[static_cast<std::size_t>(3 + i)] = to_counts(s.wrist[i], scale_.wrist_rad_per_count);
    }
    counts_[6] = to_counts(s.gripper, scale_.gripper_rad_per_count);
  }

  // the state frame
  st.time_us = ticks_ * 1000;
  st.counts = counts_;
  st.status = (enabled ? kDeviceEnabled : 0u) | (watchdog_ ? kDeviceWatchdog : 0u) |
              (rx_error_ ? kDeviceRxError : 0u) | (late ? kDeviceLate : 0u) |
              (read_ok ? 0u : kDevicePlantFault);
  st.command_echo = has_command_ ? command_sequence_ : 0;
  st.counters = counters_;
  rx_error_ = false;
  const std::uint32_t seq = ++tx_sequence_;
  ++tx_.built;

  // fault injection: stall, drop, corrupt
  const auto t = static_cast<long>(ticks_);
  if (def_.stall_after_ms >= 0 && t > def_.stall_after_ms &&
      t <= def_.stall_after_ms + def_.stall_ms) {
    ++tx_.stalled;
    return 0;
  }
  if (def_.drop_every > 0 && seq % static_cast<std::uint32_t>(def_.drop_every) == 0) {
    ++tx_.dropped;
    return 0;
  }
  const std::size_t n = encode_state(seq, st, out);
  if (n > 0 && def_.corrupt_every > 0 &&
      seq % static_cast<std::uint32_t>(def_.corrupt_every) == 0) {
    const std::size_t byte = kHeaderSize + rng_() % kStatePayloadSize;
    out[byte] = static_cast<std::uint8_t>(out[byte] ^ (1u << (rng_() % 8)));
    ++tx_.corrupted;
  }
  return n;
}

}  // namespace hapto::emulator
