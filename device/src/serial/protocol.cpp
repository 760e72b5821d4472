// protocol.cpp: CRC, little-endian payloads, the streaming decoder, the sequence tracker.
#include "hapto/device/serial/protocol.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

namespace hapto::device::protocol {

namespace {

constexpr double kTwoPi = 6.283185307179586;

// the CRC-16/CCITT-FALSE table, one entry per leading byte
constexpr std::array<std::uint16_t, 256> make_crc_table() {
  std::array<std::uint16_t, 256> t{};
  for (unsigned i = 0; i < 256; ++i) {
    unsigned c = i << 8;
    for (int k = 0; k < 8; ++k) c = (c & 0x8000u) ? ((c << 1) ^ 0x1021u) : (c << 1);
    t[i] = static_cast<std::uint16_t>(c & 0xFFFFu);
  }
  return t;
}
constexpr std::array<std::uint16_t, 256> kCrcTable = make_crc_table();

// little-endian writers and readers at a byte offset
template <typename T>
void put(std::uint8_t* p, T v) noexcept {
  using U = std::make_unsigned_t<T>;
  const U u = static_cast<U>(v);
  for (std::size_t k = 0; k < sizeof(T); ++k) p[k] = static_cast<std::uint8_t>(u >> (8 * k));
}

template <typename T>
T get(const std::uint8_t* p) noexcept {
  using U = std::make_unsigned_t<T>;
  U u = 0;
  for (std::size_t k = 0; k < sizeof(T); ++k) u = static_cast<U>(u | (U(p[k]) << (8 * k)));
  return static_cast<T>(u);
}

std::size_t expected_length(std::uint8_t type) noexcept {
  if (type == static_cast<std::uint8_t>(FrameType::state)) return kStatePayloadSize;
  if (type == static_cast<std::uint8_t>(FrameType::command)) return kCommandPayloadSize;
  return 0;
}

}  // namespace

std::uint16_t crc16(std::span<const std::uint8_t> bytes, std::uint16_t crc) noexcept {
  for (const std::uint8_t b : bytes) {
    crc = static_cast<std::uint16_t>((crc << 8) ^ kCrcTable[((crc >> 8) ^ b) & 0xFFu]);
  }
  return crc;
}

// ---- payloads ----

void put_state(const StatePayload& s, std::span<std::uint8_t, kStatePayloadSize> out) noexcept {
  std::uint8_t* p = out.data();
  put<std::uint64_t>(p + 0, s.time_us);
  for (int j = 0; j < kJoints; ++j)
    put<std::int32_t>(p + 8 + 4 * j, s.counts[static_cast<std::size_t>(j)]);
  for (int m = 0; m < kMotors; ++m)
    put<std::int16_t>(p + 36 + 2 * m, s.applied[static_cast<std::size_t>(m)]);
  put<std::uint32_t>(p + 44, s.status);
  put<std::uint32_t>(p + 48, s.command_echo);
  put<std::uint32_t>(p + 52, s.counters.watchdog_trips);
  put<std::uint32_t>(p + 56, s.counters.rx_ok);
  put<std::uint32_t>(p + 60, s.counters.rx_crc_errors);
  put<std::uint32_t>(p + 64, s.counters.rx_framing_errors);
  put<std::uint32_t>(p + 68, s.counters.rx_lost);
}

StatePayload get_state(std::span<const std::uint8_t, kStatePayloadSize> in) noexcept {
  const std::uint8_t* p = in.data();
  StatePayload s;
  s.time_us = get<std::uint64_t>(p + 0);
  for (int j = 0; j < kJoints; ++j)
    s.counts[static_cast<std::size_t>(j)] = get<std::int32_t>(p + 8 + 4 * j);
  for (int m = 0; m < kMotors; ++m)
    s.applied[static_cast<std::size_t>(m)] = get<std::int16_t>(p + 36 + 2 * m);
  s.status = get<std::uint32_t>(p + 44);
  s.command_echo = get<std::uint32_t>(p + 48);
  s.counters.watchdog_trips = get<std::uint32_t>(p + 52);
  s.counters.rx_ok = get<std::uint32_t>(p + 56);
  s.counters.rx_crc_errors = get<std::uint32_t>(p + 60);
  s.counters.rx_framing_errors = get<std::uint32_t>(p + 64);
  s.counters.rx_lost = get<std::uint32_t>(p + 68);
  return s;
}

void put_command(const CommandPayload& c,
                 std::span<std::uint8_t, kCommandPayloadSize> out) noexcept {
  std::uint8_t* p = out.data();
  for (int m = 0; m < kMotors; ++m)
    put<std::int16_t>(p + 2 * m, c.setpoint[static_cast<std::size_t>(m)]);
  put<std::uint16_t>(p + 8, c.flags);
}

CommandPayload get_command(std::span<const std::uint8_t, kCommandPayloadSize> in) noexcept {
  const std::uint8_t* p = in.data();
  CommandPayload c;
  for (int m = 0; m < kMotors; ++m)
    c.setpoint[static_cast<std::size_t>(m)] = get<std::int16_t>(p + 2 * m);
  c.flags = get<std::uint16_t>(p + 8);
  return c;
}

// ---- frames ----

std::size_t encode_raw(std::uint8_t version, std::uint8_t type, std::uint32_t sequence,
                       std::span<const std::uint8_t> payload,
                       std::span<std::uint8_t> out) noexcept {
  const std::size_t total = kHeaderSize + payload.size() + kCrcSize;
  if (payload.size() > 0xFFFFu || out.size() < total) return 0;
  // header, payload, then the CRC of everything after the sync bytes
  std::uint8_t* p = out.data();
  p[0] = kSync0;
  p[1] = kSync1;
  p[2] = version;
  p[3] = type;
  put<std::uint32_t>(p + 4, sequence);
  put<std::uint16_t>(p + 8, static_cast<std::uint16_t>(payload.size()));
  if (!payload.empty()) std::memcpy(p + kHeaderSize, payload.data(), payload.size());
  const std::uint16_t crc = crc16(std::span<const std::uint8_t>(p + 2, total - kCrcSize - 2));
  put<std::uint16_t>(p + total - kCrcSize, crc);
  return total;
}

std::size_t encode_state(std::uint32_t sequence, const StatePayload& s,
                         std::span<std::uint8_t> out) noexcept {
  std::array<std::uint8_t, kStatePayloadSize> payload;
  put_state(s, payload);
  return encode_raw(kVersion, static_cast<std::uint8_t>(FrameType::state), sequence, payload, out);
}

std::size_t encode_command(std::uint32_t sequence, const CommandPayload& c,
                           std::span<std::uint8_t> out) noexcept {
  std::array<std::uint8_t, kCommandPayloadSize> payload;
  put_command(c, payload);
  return encode_raw(kVersion, static_cast<std::uint8_t>(FrameType::command), sequence, payload,
                    out);
}

// ---- decoder ----

void Decoder::push(std::uint8_t b) noexcept {
  // compact when the tail reaches the end; size_ < kMaxFrameSize here (see next())
  if (head_ + size_ == buf_.size()) {
    std::memmove(buf_.data(), buf_.data() + head_, size_);
    head_ = 0;
  }
  buf_[head_ + size_] = b;
  ++size_;
}

bool Decoder::frame_start_inside(std::size_t candidate) const noexcept {
  // the sync pair (and the version byte when it is inside) past the first byte
  for (std::size_t i = 1; i + 1 < candidate; ++i) {
    if (at(i) != kSync0 || at(i + 1) != kSync1) continue;
    if (i + 2 >= candidate || at(i + 2) == kVersion) return true;
  }
  return false;
}

void Decoder::reject(std::uint64_t& counter, std::size_t candidate) noexcept {
  // a frame that another frame's start cut short counts as truncated
  if (frame_start_inside(candidate)) {
    ++counters_.truncated;
  } else {
    ++counter;
  }
  // rescan from the second byte: the next frame may start inside this one
  ++counters_.bytes_skipped;
  ++head_;
  --size_;
}

bool Decoder::next(Frame& out) noexcept {
  while (size_ > 0) {
    // hunt for the sync pair
    if (at(0) != kSync0 || (size_ >= 2 && at(1) != kSync1)) {
      ++counters_.bytes_skipped;
      ++head_;
      --size_;
      continue;
    }
    if (size_ < kHeaderSize) return false;

    // the header: version, type, then a length that fits the type
    const std::uint8_t version = at(2);
    const std::uint8_t type = at(3);
    const std::uint16_t length = get<std::uint16_t>(&buf_[head_ + 8]);
    const std::size_t expected = expected_length(type);
    if (version != kVersion) {
      reject(counters_.bad_version, kHeaderSize);
      continue;
    }
    if (expected == 0) {
      reject(counters_.bad_type, kHeaderSize);
      continue;
    }
    if (length > kMaxPayload) {
      reject(counters_.oversized, kHeaderSize);
      continue;
    }
    if (length != expected) {
      reject(counters_.bad_length, kHeaderSize);
      continue;
    }

    // the whole frame, then its CRC
    const std::size_t total = kHeaderSize + length + kCrcSize;
    if (size_ < total) return false;
    const std::uint8_t* p = &buf_[head_];
    const std::uint16_t crc = crc16(std::span<const std::uint8_t>(p + 2, total - kCrcSize - 2));
    if (crc != get<std::uint16_t>(p + total - kCrcSize)) {
      reject(counters_.crc_errors, total);
      continue;
    }

    // a good frame
    out.type = static_cast<FrameType>(type);
    out.sequence = get<std::uint32_t>(p + 4);
    if (out.type == FrameType::state) {
      out.state = get_state(
          std::span<const std::uint8_t, kStatePayloadSize>(p + kHeaderSize, kStatePayloadSize));
    } else {
      out.command = get_command(
          std::span<const std::uint8_t, kCommandPayloadSize>(p + kHeaderSize, kCommandPayloadSize));
    }
    ++counters_.frames_ok;
    head_ += total;
    size_ -= total;
    if (size_ == 0) head_ = 0;
    return true;
  }
  head_ = 0;
  return false;
}

// ---- sequence tracker ----

SeqVerdict SequenceTracker::track(std::uint32_t sequence) noexcept {
  // the first frame sets the baseline
  if (!started_) {
    started_ = true;
    newest_ = sequence;
    window_ = 1;
    return SeqVerdict::first;
  }
  const std::uint32_t ahead = sequence - newest_;  // modulo 2^32
  const std::uint32_t behind = newest_ - sequence;
  if (ahead == 0) {
    ++counters_.duplicates;
    return SeqVerdict::duplicate;
  }
  // senders count from 1: 1 again, far ahead, or behind the window is a restart
  if ((sequence == 1 && newest_ != 0) || (ahead >= kRestartDistance && behind >= 64)) {
    ++counters_.restarts;
    newest_ = sequence;
    window_ = 1;
    return SeqVerdict::restart;
  }
  // newer: shift the window, count the missing ones
  if (ahead < kRestartDistance) {
    window_ = (ahead >= 64 ? 0 : window_ << ahead) | 1u;
    newest_ = sequence;
    if (ahead == 1) return SeqVerdict::next;
    ++counters_.gaps;
    counters_.lost += ahead - 1;
    return SeqVerdict::gap;
  }
  // older, inside the window: either late (one lost fewer) or a duplicate
  const std::uint64_t bit = std::uint64_t{1} << behind;
  if (window_ & bit) {
    ++counters_.duplicates;
    return SeqVerdict::duplicate;
  }
  ++counters_.out_of_order;
  window_ |= bit;
  if (counters_.lost > 0) --counters_.lost;
  return SeqVerdict::late;
}

// ---- scaling ----

LinkScale link_scale(const DeviceModel& model) {
  const DriveTrain& d = model.drive;
  // every factor must be positive, or counts and currents mean nothing
  const auto need = [&](double v, const char* field) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument("device model '" + model.name + "': drive." + field +
                                  " must be positive for the serial link (is " + std::to_string(v) +
                                  ")");
    }
  };
  need(d.capstan_ratio, "capstan_ratio");
  need(d.torque_constant, "torque_constant_nm_per_a");
  need(d.current_peak, "current_peak_a");
  need(d.encoder_counts_per_rev, "encoder_counts_per_rev");
  need(d.gripper_ratio, "gripper.ratio");
  need(d.gripper_torque_constant, "gripper.torque_constant_nm_per_a");
  need(d.gripper_current_peak, "gripper.current_peak_a");
  need(d.gripper_encoder_counts_per_rev, "gripper.encoder_counts_per_rev");
  LinkScale s;
  s.delta_rad_per_count = kTwoPi / (d.encoder_counts_per_rev * d.capstan_ratio);
  s.wrist_rad_per_count = kTwoPi / kWristCountsPerRev;
  s.gripper_rad_per_count = kTwoPi / (d.gripper_encoder_counts_per_rev * d.gripper_ratio);
  s.delta_nm_per_unit = d.torque_constant * d.capstan_ratio * d.current_peak / kSetpointFull;
  s.gripper_nm_per_unit =
      d.gripper_torque_constant * d.gripper_ratio * d.gripper_current_peak / kSetpointFull;
  return s;
}

std::int32_t to_counts(double angle, double rad_per_count) noexcept {
  const double c = std::round(angle / rad_per_count);
  if (std::isnan(c)) return 0;
  constexpr double lo = std::numeric_limits<std::int32_t>::min();
  constexpr double hi = std::numeric_limits<std::int32_t>::max();
  return static_cast<std::int32_t>(std::clamp(c, lo, hi));
}

std::int16_t to_setpoint(double torque, double nm_per_unit) noexcept {
  const double u = std::round(torque / nm_per_unit);
  if (std::isnan(u)) return 0;
  constexpr double full = kSetpointFull;
  return static_cast<std::int16_t>(std::clamp(u, -full, full));
}

}  // namespace hapto::device::protocol
