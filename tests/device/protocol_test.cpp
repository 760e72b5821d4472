// protocol_test.cpp: the serial link's frames, decoder, sequence tracker and scaling.
//
// Setup: frames with seeded random payloads (std::mt19937_64, fixed seeds), encoded into
// byte streams that are split, concatenated, interleaved with garbage, cut short and
// bit-flipped, then fed to one Decoder.
// Properties: the CRC is CRC-16/CCITT-FALSE (check value 0x29B1); every intact frame
// comes out exactly once, unchanged and in order, whatever the chunking and whatever
// precedes it; no damaged frame is ever accepted, and each is counted under its cause;
// the tracker counts gaps, late and duplicate frames and survives wrap-around; counts
// and set-points scale with the model's drive train, saturate, and map NaN to zero.
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "hapto/device/serial/protocol.hpp"
#include "tests/device/test_models.hpp"

namespace hapto::device::protocol {
namespace {

using Bytes = std::vector<std::uint8_t>;

StatePayload random_state(std::mt19937_64& rng) {
  StatePayload s;
  s.time_us = rng();
  for (auto& c : s.counts) c = static_cast<std::int32_t>(rng());
  for (auto& a : s.applied) a = static_cast<std::int16_t>(rng());
  s.status = static_cast<std::uint32_t>(rng());
  s.command_echo = static_cast<std::uint32_t>(rng());
  s.counters.watchdog_trips = static_cast<std::uint32_t>(rng());
  s.counters.rx_ok = static_cast<std::uint32_t>(rng());
  s.counters.rx_crc_errors = static_cast<std::uint32_t>(rng());
  s.counters.rx_framing_errors = static_cast<std::uint32_t>(rng());
  s.counters.rx_lost = static_cast<std::uint32_t>(rng());
  return s;
}

CommandPayload random_command(std::mt19937_64& rng) {
  CommandPayload c;
  for (auto& p : c.setpoint) p = static_cast<std::int16_t>(rng());
  c.flags = static_cast<std::uint16_t>(rng());
  return c;
}

// one encoded frame and what it holds
struct Sent {
  Frame frame;
  Bytes bytes;
};

Sent make_state(std::uint32_t seq, const StatePayload& s) {
  Sent out;
  out.frame.type = FrameType::state;
  out.frame.sequence = seq;
  out.frame.state = s;
  out.bytes.resize(kStateFrameSize);
  EXPECT_EQ(encode_state(seq, s, out.bytes), kStateFrameSize);
  return out;
}

Sent make_command(std::uint32_t seq, const CommandPayload& c) {
  Sent out;
  out.frame.type = FrameType::command;
  out.frame.sequence = seq;
  out.frame.command = c;
  out.bytes.resize(kCommandFrameSize);
  EXPECT_EQ(encode_command(seq, c, out.bytes), kCommandFrameSize);
  return out;
}

// alternately state and command frames with random payloads
std::vector<Sent> random_frames(std::mt19937_64& rng, int n) {
  std::vector<Sent> v;
  for (int k = 0; k < n; ++k) {
    const auto seq = static_cast<std::uint32_t>(rng());
    v.push_back(k % 2 == 0 ? make_state(seq, random_state(rng))
                           : make_command(seq, random_command(rng)));
  }
  return v;
}

bool same(const Frame& a, const Frame& b) {
  if (a.type != b.type || a.sequence != b.sequence) return false;
  return a.type == FrameType::state ? a.state == b.state : a.command == b.command;
}

// a decoder that keeps what it decodes
struct Sink {
  Decoder decoder;
  std::vector<Frame> frames;
  void feed(const Bytes& b, std::size_t from = 0, std::size_t to = SIZE_MAX) {
    to = std::min(to, b.size());
    decoder.feed(std::span<const std::uint8_t>(b.data() + from, to - from),
                 [&](const Frame& f) { frames.push_back(f); });
  }
};

void append(Bytes& to, const Bytes& from) { to.insert(to.end(), from.begin(), from.end()); }

// ---- CRC and round trips ----

TEST(Protocol, CrcIsCcittFalseWithCheckValue29B1) {
  const std::string check = "123456789";
  const auto* p = reinterpret_cast<const std::uint8_t*>(check.data());
  EXPECT_EQ(crc16(std::span<const std::uint8_t>(p, check.size())), 0x29B1);
  EXPECT_EQ(crc16(std::span<const std::uint8_t>()), 0xFFFF);  // the initial value
  // incremental: the CRC of a prefix continues over the rest
  const std::uint16_t head = crc16(std::span<const std::uint8_t>(p, 4));
  EXPECT_EQ(crc16(std::span<const std::uint8_t>(p + 4, 5), head), 0x29B1);
}

TEST(Protocol, StateAndCommandFramesRoundTripForRandomPayloads) {
  std::mt19937_64 rng(20240601);
  Sink sink;
  for (int k = 0; k < 500; ++k) {
    const Sent s = make_state(static_cast<std::uint32_t>(rng()), random_state(rng));
    const Sent c = make_command(static_cast<std::uint32_t>(rng()), random_command(rng));
    sink.feed(s.bytes);
    sink.feed(c.bytes);
    ASSERT_EQ(sink.frames.size(), 2u * static_cast<std::size_t>(k) + 2u);
    EXPECT_TRUE(same(sink.frames[sink.frames.size() - 2], s.frame)) << k;
    EXPECT_TRUE(same(sink.frames.back(), c.frame)) << k;
  }
  EXPECT_EQ(sink.decoder.counters().errors(), 0u);
  EXPECT_EQ(sink.decoder.counters().bytes_skipped, 0u);
  EXPECT_EQ(sink.decoder.pending(), 0u);
}

TEST(Protocol, EncodersRefuseBuffersTooSmall) {
  std::array<std::uint8_t, kStateFrameSize - 1> small{};
  EXPECT_EQ(encode_state(1, StatePayload{}, small), 0u);
  std::array<std::uint8_t, kCommandFrameSize - 1> tiny{};
  EXPECT_EQ(encode_command(1, CommandPayload{}, tiny), 0u);
  std::array<std::uint8_t, kCommandFrameSize> exact{};
  EXPECT_EQ(encode_command(1, CommandPayload{}, exact), kCommandFrameSize);
}

// the worked example of docs/protocol.md, byte for byte
TEST(Protocol, WorkedExampleOfTheDocs) {
  CommandPayload c;
  c.setpoint = {1000, -1000, 0, 32767};
  c.flags = kCommandEnable;
  std::array<std::uint8_t, kCommandFrameSize> out{};
  ASSERT_EQ(encode_command(42, c, out), kCommandFrameSize);
  const Bytes expected = {0xA5, 0x5A, 0x01, 0x02, 0x2A, 0x00, 0x00, 0x00, 0x0A, 0x00,
                          0xE8, 0x03, 0x18, 0xFC, 0x00, 0x00, 0xFF, 0x7F, 0x01, 0x00};
  for (std::size_t i = 0; i < expected.size(); ++i) EXPECT_EQ(out[i], expected[i]) << i;
  const std::uint16_t crc = crc16(std::span<const std::uint8_t>(out.data() + 2, 18));
  EXPECT_EQ(out[20], crc & 0xFF);
  EXPECT_EQ(out[21], crc >> 8);
  EXPECT_EQ(crc, 0x84FE) << std::hex << crc;  // quoted in docs/protocol.md

  // the first state frame of the emulator, at rest at the centre
  StatePayload s;
  s.time_us = 1000;
  s.counts = {-1631, -1091, -1091, 0, 0, 0, 0};
  std::array<std::uint8_t, kStateFrameSize> state{};
  ASSERT_EQ(encode_state(1, s, state), kStateFrameSize);
  const Bytes head = {0xA5, 0x5A, 0x01, 0x01, 0x01, 0x00, 0x00, 0x00, 0x48, 0x00, 0xE8, 0x03, 0x00,
                      0x00, 0x00, 0x00, 0x00, 0x00, 0xA1, 0xF9, 0xFF, 0xFF, 0xBD, 0xFB, 0xFF, 0xFF};
  for (std::size_t i = 0; i < head.size(); ++i) EXPECT_EQ(state[i], head[i]) << i;
  EXPECT_EQ(state[82], 0x3C);
  EXPECT_EQ(state[83], 0x7D);
}

// ---- chunking ----

TEST(Decoder, AStreamSplitAtEveryPositionGivesTheSameFrames) {
  std::mt19937_64 rng(7);
  const std::vector<Sent> sent = random_frames(rng, 3);
  Bytes stream;
  for (const Sent& s : sent) append(stream, s.bytes);
  for (std::size_t cut = 0; cut <= stream.size(); ++cut) {
    Sink sink;
    sink.feed(stream, 0, cut);
    sink.feed(stream, cut);
    ASSERT_EQ(sink.frames.size(), sent.size()) << cut;
    for (std::size_t k = 0; k < sent.size(); ++k) EXPECT_TRUE(same(sink.frames[k], sent[k].frame));
    EXPECT_EQ(sink.decoder.counters().errors(), 0u) << cut;
  }
  // and one byte at a time
  Sink bytewise;
  for (std::size_t i = 0; i < stream.size(); ++i) bytewise.feed(stream, i, i + 1);
  EXPECT_EQ(bytewise.frames.size(), sent.size());
}

TEST(Decoder, ManyFramesInOneChunkAndRandomChunkSizes) {
  std::mt19937_64 rng(11);
  const std::vector<Sent> sent = random_frames(rng, 200);
  Bytes stream;
  for (const Sent& s : sent) append(stream, s.bytes);
  Sink whole;
  whole.feed(stream);
  ASSERT_EQ(whole.frames.size(), sent.size());
  Sink chunks;
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t n = 1 + rng() % 300;
    chunks.feed(stream, at, at + n);
    at += n;
  }
  ASSERT_EQ(chunks.frames.size(), sent.size());
  for (std::size_t k = 0; k < sent.size(); ++k) {
    EXPECT_TRUE(same(whole.frames[k], sent[k].frame));
    EXPECT_TRUE(same(chunks.frames[k], sent[k].frame));
  }
}

// ---- garbage and resynchronisation ----

TEST(Decoder, PartialSyncBytesBetweenFramesAreSkippedNotErrors) {
  std::mt19937_64 rng(3);
  const std::vector<Sent> sent = random_frames(rng, 6);
  const std::vector<Bytes> junk = {{0xA5}, {0xA5, 0xA5}, {0x5A}, {0x5A, 0xA5}, {0x00, 0xA5, 0x00}};
  Bytes stream;
  std::size_t junk_bytes = 0;
  for (std::size_t k = 0; k < sent.size(); ++k) {
    const Bytes& j = junk[k % junk.size()];
    append(stream, j);
    junk_bytes += j.size();
    append(stream, sent[k].bytes);
  }
  Sink sink;
  sink.feed(stream);
  ASSERT_EQ(sink.frames.size(), sent.size());
  for (std::size_t k = 0; k < sent.size(); ++k) EXPECT_TRUE(same(sink.frames[k], sent[k].frame));
  EXPECT_EQ(sink.decoder.counters().errors(), 0u);
  EXPECT_EQ(sink.decoder.counters().bytes_skipped, junk_bytes);
}

TEST(Decoder, RandomGarbageBetweenFramesNeverHidesOrInventsAFrame) {
  std::mt19937_64 rng(99);
  const std::vector<Sent> sent = random_frames(rng, 300);
  Bytes stream;
  for (const Sent& s : sent) {
    // up to 100 random bytes, a fifth of them sync bytes, sometimes a whole false header
    const std::size_t n = rng() % 100;
    for (std::size_t i = 0; i < n; ++i) {
      const std::uint64_t r = rng();
      stream.push_back(r % 5 == 0 ? (r % 2 ? kSync0 : kSync1) : static_cast<std::uint8_t>(r >> 8));
    }
    if (rng() % 4 == 0) append(stream, {kSync0, kSync1, kVersion, 1, 9, 9, 9, 9, 72, 0});
    append(stream, s.bytes);
  }
  Sink sink;
  for (std::size_t at = 0; at < stream.size(); at += 61) sink.feed(stream, at, at + 61);
  ASSERT_EQ(sink.frames.size(), sent.size());
  for (std::size_t k = 0; k < sent.size(); ++k)
    EXPECT_TRUE(same(sink.frames[k], sent[k].frame)) << k;
  EXPECT_GT(sink.decoder.counters().bytes_skipped, 0u);
}

// every single-bit error: sync bits lose the frame silently, header bits are refused
// by the header check, all others are CRC errors; the next frame always comes through
TEST(Decoder, FlippedBitsAreNeverAcceptedAndCountedByWhereTheyHit) {
  std::mt19937_64 rng(5);
  Sink sink;
  const Sent good = make_state(77, random_state(rng));
  std::uint64_t crc_expected = 0, header_expected = 0;
  for (int which = 0; which < 2; ++which) {
    const Sent f = which == 0 ? make_state(12345, random_state(rng))
                              : make_command(54321, random_command(rng));
    for (std::size_t bit = 0; bit < 8 * f.bytes.size(); ++bit) {
      Bytes bad = f.bytes;
      bad[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      const std::size_t before = sink.frames.size();
      sink.feed(bad);
      sink.feed(good.bytes);
      ASSERT_EQ(sink.frames.size(), before + 1) << "bit " << bit;
      EXPECT_TRUE(same(sink.frames.back(), good.frame)) << "bit " << bit;
      const std::size_t byte = bit / 8;
      if (byte == 2 || byte == 3 || byte == 8 || byte == 9) {
        ++header_expected;
      } else if (byte >= 4) {
        ++crc_expected;
      }
    }
  }
  const DecoderCounters& c = sink.decoder.counters();
  EXPECT_EQ(c.crc_errors, crc_expected);
  EXPECT_EQ(c.bad_version + c.bad_type + c.bad_length + c.oversized, header_expected);
  EXPECT_EQ(c.truncated, 0u);
  EXPECT_EQ(c.bad_version, 16u);  // 8 bits x 2 frames
  EXPECT_EQ(c.bad_type, 16u);
}

TEST(Decoder, ATruncatedFrameIsCountedAndTheNextFramesComeThrough) {
  std::mt19937_64 rng(13);
  for (int which = 0; which < 2; ++which) {
    const Sent cut =
        which == 0 ? make_state(1, random_state(rng)) : make_command(1, random_command(rng));
    const Sent a = make_state(2, random_state(rng));
    const Sent b = make_command(3, random_command(rng));
    for (std::size_t keep = 1; keep < cut.bytes.size(); ++keep) {
      Bytes stream(cut.bytes.begin(), cut.bytes.begin() + static_cast<long>(keep));
      append(stream, a.bytes);
      append(stream, b.bytes);
      Sink sink;
      sink.feed(stream);
      ASSERT_EQ(sink.frames.size(), 2u) << keep;
      EXPECT_TRUE(same(sink.frames[0], a.frame));
      EXPECT_TRUE(same(sink.frames[1], b.frame));
      const DecoderCounters& c = sink.decoder.counters();
      // a lone sync byte is just skipped; longer stubs are errors; past the header they
      // are truncated when the next frame's sync pair lies inside (a stub one byte short
      // holds only its first byte, and counts as a CRC error)
      if (keep >= 2) {
        EXPECT_GE(c.errors(), 1u) << keep;
      }
      if (keep >= kHeaderSize && keep + 2 <= cut.bytes.size()) {
        EXPECT_EQ(c.truncated, 1u) << keep;
      }
      if (keep + 1 == cut.bytes.size()) {
        EXPECT_EQ(c.crc_errors, 1u) << keep;
      }
    }
  }
}

TEST(Decoder, OversizedAndWrongLengthsAreRefusedAndResynced) {
  std::mt19937_64 rng(17);
  const Sent good = make_state(5, random_state(rng));
  Sink sink;
  // a 200-byte payload, complete with a valid CRC
  Bytes big(kHeaderSize + 200 + kCrcSize);
  const Bytes payload(200, 0x11);
  ASSERT_EQ(encode_raw(kVersion, 1, 4, payload, big), big.size());
  sink.feed(big);
  sink.feed(good.bytes);
  // a header claiming 65535 bytes, then nothing of it
  sink.feed(Bytes{kSync0, kSync1, kVersion, 1, 0, 0, 0, 0, 0xFF, 0xFF});
  sink.feed(good.bytes);
  // state and command payloads one byte short and one byte long
  for (const std::size_t n : {kStatePayloadSize - 1, kCommandPayloadSize + 1}) {
    Bytes f(kHeaderSize + n + kCrcSize);
    const std::uint8_t type = n > 20 ? 1 : 2;
    ASSERT_EQ(encode_raw(kVersion, type, 6, Bytes(n, 0x22), f), f.size());
    sink.feed(f);
    sink.feed(good.bytes);
  }
  ASSERT_EQ(sink.frames.size(), 4u);
  for (const Frame& f : sink.frames) EXPECT_TRUE(same(f, good.frame));
  EXPECT_EQ(sink.decoder.counters().oversized, 2u);
  EXPECT_EQ(sink.decoder.counters().bad_length, 2u);
  EXPECT_EQ(sink.decoder.counters().crc_errors, 0u);
}

TEST(Decoder, UnknownVersionsAndTypesAreRefusedEvenWithAValidCrc) {
  std::mt19937_64 rng(19);
  const Sent good = make_command(9, random_command(rng));
  Bytes payload(kCommandPayloadSize, 0);
  Sink sink;
  for (const std::uint8_t version : {0, 2, 255}) {
    Bytes f(kCommandFrameSize);
    ASSERT_EQ(encode_raw(version, 2, 8, payload, f), f.size());
    sink.feed(f);
    sink.feed(good.bytes);
  }
  for (const std::uint8_t type : {0, 3, 200}) {
    Bytes f(kCommandFrameSize);
    ASSERT_EQ(encode_raw(kVersion, type, 8, payload, f), f.size());
    sink.feed(f);
    sink.feed(good.bytes);
  }
  ASSERT_EQ(sink.frames.size(), 6u);
  for (const Frame& f : sink.frames) EXPECT_TRUE(same(f, good.frame));
  EXPECT_EQ(sink.decoder.counters().bad_version, 3u);
  EXPECT_EQ(sink.decoder.counters().bad_type, 3u);
}

// a long random mix of every kind of damage, in random chunks
TEST(Decoder, AMixOfDamageDeliversExactlyTheIntactFrames) {
  std::mt19937_64 rng(2024);
  std::vector<Frame> intact;
  Bytes stream;
  for (int k = 0; k < 2000; ++k) {
    const Sent f = k % 3 == 0 ? make_command(static_cast<std::uint32_t>(k), random_command(rng))
                              : make_state(static_cast<std::uint32_t>(k), random_state(rng));
    Bytes b = f.bytes;
    switch (rng() % 6) {
      case 0:  // a flipped bit
        b[rng() % b.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
        if (b == f.bytes) intact.push_back(f.frame);
        break;
      case 1:  // cut short
        b.resize(rng() % b.size());
        break;
      case 2:  // garbage before it
        for (int i = static_cast<int>(rng() % 20); i > 0; --i) {
          stream.push_back(static_cast<std::uint8_t>(rng()));
        }
        intact.push_back(f.frame);
        break;
      default:
        intact.push_back(f.frame);
    }
    append(stream, b);
  }
  Sink sink;
  for (std::size_t at = 0; at < stream.size();) {
    const std::size_t n = 1 + rng() % 200;
    sink.feed(stream, at, at + n);
    at += n;
  }
  ASSERT_EQ(sink.frames.size(), intact.size());
  for (std::size_t k = 0; k < intact.size(); ++k) EXPECT_TRUE(same(sink.frames[k], intact[k])) << k;
  EXPECT_GT(sink.decoder.counters().crc_errors, 0u);
  EXPECT_GT(sink.decoder.counters().truncated, 0u);
}

// ---- sequence tracker ----

TEST(SequenceTracker, CountsGapsLateAndDuplicateFrames) {
  SequenceTracker t;
  EXPECT_EQ(t.track(1), SeqVerdict::first);
  EXPECT_EQ(t.track(2), SeqVerdict::next);
  EXPECT_EQ(t.track(5), SeqVerdict::gap);  // 3 and 4 missing
  EXPECT_EQ(t.counters().lost, 2u);
  EXPECT_EQ(t.track(3), SeqVerdict::late);  // came after all
  EXPECT_EQ(t.counters().lost, 1u);
  EXPECT_EQ(t.counters().out_of_order, 1u);
  EXPECT_EQ(t.track(3), SeqVerdict::duplicate);
  EXPECT_EQ(t.track(5), SeqVerdict::duplicate);
  EXPECT_EQ(t.counters().duplicates, 2u);
  EXPECT_EQ(t.track(6), SeqVerdict::next);
  EXPECT_EQ(t.newest(), 6u);
  EXPECT_EQ(t.counters().gaps, 1u);
  EXPECT_FALSE(is_newest(SeqVerdict::late));
  EXPECT_TRUE(is_newest(SeqVerdict::gap));
}

TEST(SequenceTracker, WrapsAroundAndDetectsARestart) {
  SequenceTracker t;
  t.track(0xFFFFFFFEu);
  EXPECT_EQ(t.track(0xFFFFFFFFu), SeqVerdict::next);
  EXPECT_EQ(t.track(0u), SeqVerdict::next);
  EXPECT_EQ(t.track(2u), SeqVerdict::gap);
  EXPECT_EQ(t.counters().lost, 1u);
  // the sender rebooted: far behind the window
  EXPECT_EQ(t.track(5000u), SeqVerdict::gap);
  EXPECT_EQ(t.track(1u), SeqVerdict::restart);
  EXPECT_EQ(t.track(2u), SeqVerdict::next);
  EXPECT_EQ(t.counters().restarts, 1u);
  // a jump of 2^16 or more ahead is a restart too, not 65535 lost frames
  EXPECT_EQ(t.track(2u + (1u << 16)), SeqVerdict::restart);
  // senders count from 1: a new sender inside the window is a restart, not late frames
  EXPECT_EQ(t.track(3u + (1u << 16)), SeqVerdict::next);
  EXPECT_EQ(t.track(4u + (1u << 16)), SeqVerdict::next);
  EXPECT_EQ(t.track(1u), SeqVerdict::restart);
  EXPECT_EQ(t.track(1u), SeqVerdict::duplicate);
  EXPECT_EQ(t.counters().restarts, 3u);
  // except right after 0, where 1 is the wrap-around's next
  SequenceTracker w;
  w.track(0u);
  EXPECT_EQ(w.track(1u), SeqVerdict::next);
}

TEST(SequenceTracker, RandomLossMatchesTheFramesLeftOut) {
  std::mt19937_64 rng(31);
  SequenceTracker t;
  std::uint64_t left_out = 0;
  std::uint32_t seq = 100;
  t.track(seq);
  for (int k = 0; k < 10000; ++k) {
    ++seq;
    if (rng() % 10 == 0) {
      ++left_out;
      continue;
    }
    t.track(seq);
  }
  t.track(++seq);  // the last one closes any trailing gap
  EXPECT_EQ(t.counters().lost, left_out);
  EXPECT_EQ(t.counters().out_of_order, 0u);
}

// ---- scaling ----

TEST(LinkScale, CountsAndSetPointsFollowTheDriveTrain) {
  const DeviceModel& m = testing::delta7();
  const LinkScale s = link_scale(m);
  constexpr double kTwoPi = 6.283185307179586;
  EXPECT_DOUBLE_EQ(s.delta_rad_per_count, kTwoPi / (2000 * 12.0));
  EXPECT_DOUBLE_EQ(s.wrist_rad_per_count, kTwoPi / 4096);
  EXPECT_DOUBLE_EQ(s.gripper_rad_per_count, kTwoPi / (1024 * 8.0));
  // +-peak joint torque is +-32767
  EXPECT_EQ(to_setpoint(m.joint_torque_peak, s.delta_nm_per_unit), 32767);
  EXPECT_EQ(to_setpoint(-m.joint_torque_peak, s.delta_nm_per_unit), -32767);
  EXPECT_EQ(to_setpoint(m.gripper_torque_peak, s.gripper_nm_per_unit), 32767);
  EXPECT_EQ(to_setpoint(10.0 * m.joint_torque_peak, s.delta_nm_per_unit), 32767);
  EXPECT_EQ(to_setpoint(std::nan(""), s.delta_nm_per_unit), 0);
  EXPECT_EQ(to_setpoint(-INFINITY, s.delta_nm_per_unit), -32767);
  // a set-point unit is peak/32767 of joint torque
  EXPECT_NEAR(s.delta_nm_per_unit * 32767, 0.0234 * 12.0 * 4.0, 1e-12);
  // angles to whole counts and back within half a count
  for (const double a : {0.0, 0.1234, -1.3, 1.59}) {
    const std::int32_t c = to_counts(a, s.delta_rad_per_count);
    EXPECT_LE(std::abs(c * s.delta_rad_per_count - a), 0.5 * s.delta_rad_per_count);
  }
  EXPECT_EQ(to_counts(std::nan(""), s.delta_rad_per_count), 0);
  EXPECT_EQ(to_counts(INFINITY, s.delta_rad_per_count), INT32_MAX);
}

TEST(LinkScale, AModelWithoutEncoderCountsIsRefusedByName) {
  DeviceModel m = testing::delta7();
  m.drive.encoder_counts_per_rev = 0;
  try {
    link_scale(m);
    FAIL() << "accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("drive.encoder_counts_per_rev"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace hapto::device::protocol
