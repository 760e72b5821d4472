// fuzz_serial.cpp: the serial frame Decoder (and the SequenceTracker) on arbitrary bytes.
//
// The bytes are fed twice: in one chunk, and in chunks of 1..97 bytes whose sizes come from
// a generator seeded by the input. Invariants (a violation aborts with a message):
// - both feeds give the same frames and the same counters (chunking does not matter);
// - the stream is partitioned in order into skipped bytes, decoded frames and the pending
//   tail, so each decoded frame re-encodes to exactly the input bytes at its position;
// - every intact frame in the input that starts before the pending tail was decoded or
//   overlaps one that was (a good frame after a bad one is never lost);
// - nothing is pending beyond one frame, and the counters add up.
#include <algorithm>
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <span>
#include <vector>

#include "hapto/device/serial/protocol.hpp"

namespace proto = hapto::device::protocol;

namespace {

void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz_serial: invariant violated: %s\n", what);
  std::abort();
}

struct Decoded {
  proto::Frame frame;
  std::size_t start = 0, size = 0;  // where in the input
};

struct Run {
  std::vector<Decoded> frames;
  proto::DecoderCounters counters;
  std::size_t pending = 0;
};

bool same(const proto::DecoderCounters& a, const proto::DecoderCounters& b) {
  return a.frames_ok == b.frames_ok && a.crc_errors == b.crc_errors && a.truncated == b.truncated &&
         a.oversized == b.oversized && a.bad_length == b.bad_length &&
         a.bad_version == b.bad_version && a.bad_type == b.bad_type &&
         a.bytes_skipped == b.bytes_skipped;
}

bool same(const proto::Frame& a, const proto::Frame& b) {
  if (a.type != b.type || a.sequence != b.sequence) return false;
  return a.type == proto::FrameType::state ? a.state == b.state : a.command == b.command;
}

// feed the input in chunks of chunk(i) bytes; record each frame with its position
template <typename ChunkSize>
Run decode(std::span<const std::uint8_t> in, ChunkSize chunk) {
  proto::Decoder decoder;
  Run run;
  std::size_t framed = 0;  // bytes of the frames so far
  for (std::size_t at = 0, i = 0; at < in.size(); ++i) {
    const std::size_t n = std::min(chunk(i), in.size() - at);
    decoder.feed(in.subspan(at, n), [&](const proto::Frame& f) {
      Decoded d;
      d.frame = f;
      d.size =
          f.type == proto::FrameType::state ? proto::kStateFrameSize : proto::kCommandFrameSize;
      // everything before this frame was skipped or framed
      d.start = static_cast<std::size_t>(decoder.counters().bytes_skipped) + framed;
      framed += d.size;
      run.frames.push_back(d);
    });
    at += n;
    check(decoder.pending() < proto::kMaxFrameSize, "more than one frame pending");
  }
  run.counters = decoder.counters();
  run.pending = decoder.pending();
  check(run.counters.bytes_skipped + framed + run.pending == in.size(),
        "skipped + framed + pending bytes differ from the input");
  return run;
}

// an intact frame (sync, version, a known type of its length, a good CRC) at p
bool intact_frame_at(std::span<const std::uint8_t> in, std::size_t p, std::size_t& size) {
  if (in.size() - p < proto::kHeaderSize) return false;
  const std::uint8_t* h = in.data() + p;
  if (h[0] != proto::kSync0 || h[1] != proto::kSync1 || h[2] != proto::kVersion) return false;
  const std::size_t length = h[8] | static_cast<std::size_t>(h[9]) << 8;
  if (h[3] == static_cast<std::uint8_t>(proto::FrameType::state)) {
    if (length != proto::kStatePayloadSize) return false;
  } else if (h[3] == static_cast<std::uint8_t>(proto::FrameType::command)) {
    if (length != proto::kCommandPayloadSize) return false;
  } else {
    return false;
  }
  size = proto::kHeaderSize + length + proto::kCrcSize;
  if (in.size() - p < size) return false;
  const std::uint16_t crc = proto::crc16(in.subspan(p + 2, size - proto::kCrcSize - 2));
  return (in[p + size - 2] | in[p + size - 1] << 8) == crc;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  // chunk sizes 1..97 from a linear congruential generator seeded by the input
  std::uint32_t seed = 2166136261u;
  for (std::size_t i = 0; i < std::min<std::size_t>(size, 16); ++i)
    seed = (seed ^ data[i]) * 16777619u;
  std::uint32_t state = seed;
  const Run chunked = decode(in, [&](std::size_t) {
    state = state * 1664525u + 1013904223u;
    return std::size_t{1} + (state >> 16) % 97;
  });
  const Run whole = decode(in, [&](std::size_t) { return std::max<std::size_t>(size, 1); });

  // chunking does not matter
  check(same(chunked.counters, whole.counters), "counters depend on the chunking");
  check(chunked.pending == whole.pending, "pending bytes depend on the chunking");
  check(chunked.frames.size() == whole.frames.size(), "frames depend on the chunking");
  for (std::size_t i = 0; i < whole.frames.size(); ++i) {
    check(same(chunked.frames[i].frame, whole.frames[i].frame), "a frame depends on the chunking");
    check(chunked.frames[i].start == whole.frames[i].start,
          "a frame's position depends on the chunking");
  }
  check(whole.counters.frames_ok == whole.frames.size(), "frames_ok differs from the frames");
  check(whole.counters.errors() <= whole.counters.bytes_skipped,
        "more refused frames than skipped bytes");

  // each frame re-encodes to the input bytes at its position
  std::array<std::uint8_t, proto::kMaxFrameSize> out{};
  for (const Decoded& d : whole.frames) {
    const std::size_t n = d.frame.type == proto::FrameType::state
                              ? proto::encode_state(d.frame.sequence, d.frame.state, out)
                              : proto::encode_command(d.frame.sequence, d.frame.command, out);
    check(n == d.size, "a frame re-encodes to another size");
    check(d.start + n <= size, "a frame lies beyond the input");
    check(std::memcmp(out.data(), data + d.start, n) == 0,
          "a frame re-encodes to other bytes than the input's");
  }

  // no intact frame that starts before the pending tail is lost
  const std::size_t resolved = size - whole.pending;
  std::size_t next = 0;  // index of the first decoded frame that may overlap
  for (std::size_t p = 0; p < resolved; ++p) {
    std::size_t n = 0;
    if (!intact_frame_at(in, p, n)) continue;
    while (next < whole.frames.size() && whole.frames[next].start + whole.frames[next].size <= p) {
      ++next;
    }
    const bool overlaps = next < whole.frames.size() && whole.frames[next].start < p + n;
    check(overlaps, "an intact frame was lost");
  }

  // the sequence tracker takes any sequence of numbers; each frame gets one verdict
  proto::SequenceTracker tracker;
  std::uint64_t newest = 0, tracked = 0;
  for (const Decoded& d : whole.frames) {
    if (proto::is_newest(tracker.track(d.frame.sequence))) ++newest;
    ++tracked;
    check(tracker.counters().duplicates + tracker.counters().out_of_order + newest == tracked,
          "the tracker's verdicts do not add up");
  }
  return 0;
}
