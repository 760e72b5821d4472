// recording.hpp: what a run records so it can be replayed bit for bit.
//
// The haptic thread records, per tick, the joint sample it read, the command that left
// the host, and which physics step's body poses it used; the physics thread records, per
// step, which haptic tick's impulse sums it applied. Those two orderings are all the
// non-determinism a two-thread run has: replaying them in virtual time through the same
// engine gives the same forces, bit for bit (replay.hpp). Both threads push fixed-size
// records into their own lock-free single-producer rings; a writer drains them into an
// append-only file, so a run stopped at any moment leaves a readable recording (a cut
// last record is dropped and reported).
//
// Several hands (a scene's devices:) record one file per hand: FILE for the first, and
// beside it FILE's name with .handI before its extension for hand I (rec.haptorec,
// rec.hand1.haptorec, ...; recording_hand_path). Each file is one hand's stream in the
// format above, its ticks and every physics step with the tick of that hand's impulse
// sums the step applied; the header ties them together (hand, hands, run_id) and
// read_recordings() reads and checks the whole set.
//
// Soft bodies add two more orderings (version 4): which soft step's published surface
// each tick held (a SurfaceRecord, naming the channel's publication, whenever a tick holds
// a newer one of a channel), and
// which tick's hand state each physics step's soft step read (StepRecord::state_tick).
#pragma once

#include <atomic>
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "hapto/core/errors.hpp"
#include "hapto/device/device.hpp"
#include "hapto/device/haptic_device.hpp"

namespace hapto::engine {

enum RecordFlags : std::uint32_t {
  kRecordWatchdogBefore = 1u << 0,  // the watchdog turned force off just before this tick
  kRecordRampDown = 1u << 1,        // a stop ramp was under way during this tick
};

struct TickRecord {
  std::uint64_t tick = 0;
  // a device with joints (the delta): what was read and sent at the joints ('T' records)
  device::JointSample sample;
  device::JointCommand sent;
  // a Cartesian device: what was read and sent there ('C' records)
  bool cartesian = false;
  device::ToolSample tool;
  device::ToolCommand tool_sent;
  std::uint64_t poses_step = 0;  // physics step whose poses the tick had
  std::uint32_t flags = 0;
};

struct StepRecord {
  std::uint64_t step = 0;           // after this step
  std::uint64_t impulses_tick = 0;  // the impulse sums applied were those of this tick
  std::uint64_t state_tick = 0;     // the soft bodies read the hand state of this tick (v4)
};

// from this tick on, the hand held the surface of soft channel `channel` (its index in the
// exchange's soft channels) of that channel's publication `publication` (one per step of
// the body; 0: the rest surface) (v4)
struct SurfaceRecord {
  std::uint64_t tick = 0;
  std::uint32_t channel = 0;
  std::uint64_t publication = 0;
};

struct RecordingHeader {
  std::string scene;   // scene file
  std::string device;  // device name as opened
  double haptic_rate_hz = 1000.0;
  double physics_step_s = 1e-3;
  bool physics = true;
  // the hand this file records, of how many, and the run they were recorded in (files of
  // one run share it); version 1 and 2 files read as hand 0 of 1, run 0
  std::uint32_t hand = 0;
  std::uint32_t hands = 1;
  std::uint64_t run_id = 0;
  // the file's format version (a recording made now: kRecordingVersion); before 4 a file
  // holds no soft steps and cannot replay a scene with soft bodies
  std::uint32_t version = 4;
};

inline constexpr std::uint32_t kRecordingVersion = 4;

struct Recording {
  std::string path;  // the file read (read_recording), for errors found in replay
  RecordingHeader header;
  std::vector<TickRecord> ticks;
  std::vector<StepRecord> steps;
  std::vector<SurfaceRecord> surfaces;  // in tick order
  bool truncated = false;               // the file ended inside a record
};

// a single-producer single-consumer ring of fixed-size records (drops when full)
template <typename T>
class RecordRing {
 public:
  explicit RecordRing(std::size_t capacity_pow2 = 1u << 15)
      : slots_(capacity_pow2), mask_(capacity_pow2 - 1) {
    HAPTO_ASSERT(capacity_pow2 > 0 && (capacity_pow2 & mask_) == 0,
                 "a RecordRing's capacity is a power of two");
  }
  bool push(const T& r) noexcept {
    const std::uint64_t h = head_.load(std::memory_order_relaxed);
    if (h - tail_.load(std::memory_order_acquire) >= slots_.size()) {
      dropped_.fetch_add(1, std::memory_order_relaxed);
      return false;
    }
    slots_[h & mask_] = r;
    head_.store(h + 1, std::memory_order_release);
    return true;
  }
  bool pop(T& r) noexcept {
    const std::uint64_t t = tail_.load(std::memory_order_relaxed);
    if (t == head_.load(std::memory_order_acquire)) return false;
    r = slots_[t & mask_];
    tail_.store(t + 1, std::memory_order_release);
    return true;
  }
  std::uint64_t dropped() const noexcept { return dropped_.load(); }

 private:
  std::vector<T> slots_;
  std::size_t mask_;
  std::atomic<std::uint64_t> head_{0}, tail_{0}, dropped_{0};
};

// records pushed by the two threads, drained into a file by a third (or by the caller).
// A regular file is written under a temporary name beside it (PATH.XXXXXX) and renamed
// over PATH by close(), so an earlier file there stays whole until the run ends (a killed
// run leaves its recording under the temporary name); a device or FIFO is written directly.
class Recorder {
 public:
  // creates the file and writes the header; std::runtime_error naming the file
  Recorder(const std::string& path, const RecordingHeader& header);
  ~Recorder();

  // (after close() nothing more is queued: a run goes on unrecorded)
  void push_tick(const TickRecord& r) noexcept {
    if (open_.load(std::memory_order_relaxed)) ticks_.push(r);
  }
  void push_step(const StepRecord& r) noexcept {
    if (open_.load(std::memory_order_relaxed)) steps_.push(r);
  }
  // (the haptic thread, before the tick's push_tick: a cut file never holds a tick without
  // the surfaces it held)
  void push_surface(const SurfaceRecord& r) noexcept {
    if (open_.load(std::memory_order_relaxed)) surfaces_.push(r);
  }
  // write what is queued; false (and error() says why) when the disk refuses
  bool drain() noexcept;
  // drain, close and rename into place; false on a write error (what was written then
  // stays under the temporary name, which error() names)
  bool close() noexcept;
  // close and remove the temporary file instead of renaming it into place: an earlier
  // recording at path stays (a run whose other hands' files could not be created)
  void discard() noexcept;
  const std::string& error() const noexcept { return error_; }
  std::uint64_t dropped() const noexcept {
    return ticks_.dropped() + steps_.dropped() + surfaces_.dropped();
  }
  const std::string& path() const noexcept { return path_; }
  // closed (or never opened): the file is whole and in place, unless error() says otherwise
  bool closed() const noexcept { return !open_.load(); }

 private:
  std::string path_;
  std::string temp_path_;  // empty when writing path_ directly
  std::FILE* file_ = nullptr;
  RecordRing<TickRecord> ticks_;
  RecordRing<StepRecord> steps_;
  RecordRing<SurfaceRecord> surfaces_;
  std::vector<TickRecord> batch_;  // ticks popped, written after the surfaces pushed before them
  std::string error_;
  std::atomic<bool> open_{false};
};

// read a recording; InputError naming the file, the field and what is wrong
Recording read_recording(const std::string& path);

// the file of hand `hand` of a recording named `path`: path itself for hand 0, else
// .handI inserted before the extension (rec.haptorec -> rec.hand1.haptorec, rec ->
// rec.hand1)
std::string recording_hand_path(const std::string& path, std::size_t hand);

// the first hand's recording at path and, when it records several hands, every other
// hand's beside it (recording_hand_path), in hand order. InputError naming the file at
// fault and its field: a missing one (recording), a file of another hand, another count
// of hands or another run (hand, hands, run_id), another scene, rate or step (scene,
// haptic_rate_hz, physics_step_s, physics), steps that differ (steps); path naming a
// hand other than the first (hand)
std::vector<Recording> read_recordings(const std::string& path);

// path is a regular file that starts as a hapto recording does
bool is_recording_file(const std::string& path);

}  // namespace hapto::engine
