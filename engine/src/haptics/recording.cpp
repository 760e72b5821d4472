// recording.cpp: the recording file (little-endian, append-only records).
//
// "HAPTOREC" u32 version, then the header (strings as u32 length + bytes, doubles, u8),
// then records: u8 tag ('T' tick at the joints, 'C' tick of a Cartesian device, 'S' step)
// and its fields in a fixed order. Version 2 added 'C'; version 3 the header's hand, hands
// (u32 each) and run_id (u64) after physics, for a run of several hands (one file each);
// version 4 the soft bodies' orderings: 'S' gains the tick of the hand state its soft step
// read (u64 state_tick after impulses_tick), and 'F' records (u64 tick, u32 channel, u64
// publication) say from which tick on the hand held which published surface of a channel
// (the channel's publications counted, one per step of its body; 0: the rest surface). An
// 'F' record is written before the tick record it belongs to. Version 1 to 3 files read
// unchanged (hand 0 of 1 before 3; no soft steps before 4).
#include "hapto/engine/haptics/recording.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "hapto/core/input_files.hpp"

namespace hapto::engine {

namespace {

constexpr char kMagic[8] = {'H', 'A', 'P', 'T', 'O', 'R', 'E', 'C'};
constexpr std::uint32_t kVersion = kRecordingVersion;
constexpr std::uint32_t kOldestVersion = 1;  // the versions this build reads
// the most hands a recording holds (a scene lists at most kMaxHands; this is the file's)
constexpr std::uint32_t kMaxRecordedHands = 64;
// the most soft channels (soft bodies felt) a recording names
constexpr std::uint32_t kMaxRecordedChannels = 4096;
// ticks popped per batch when draining (their surfaces written first)
constexpr std::size_t kDrainBatch = 256;
// the largest recording read back: 6 h at 1 kHz [bytes]
constexpr std::uintmax_t kMaxRecordingBytes = std::uintmax_t{4} << 30;

// a fixed-size byte image of a record, built field by field
struct Bytes {
  unsigned char data[512];
  std::size_t n = 0;
  template <typename T>
  void put(const T& v) {
    std::memcpy(data + n, &v, sizeof v);
    n += sizeof v;
  }
  void put3(const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) put(v[i]);
  }
};

struct Reader {
  const std::string& buf;
  std::size_t at = 0;
  bool ok = true;
  template <typename T>
  T get() {
    T v{};
    if (at + sizeof v > buf.size()) {
      ok = false;
      return v;
    }
    std::memcpy(&v, buf.data() + at, sizeof v);
    at += sizeof v;
    return v;
  }
  Eigen::Vector3d get3() {
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = get<double>();
    return v;
  }
  std::string str(std::size_t max_len) {
    const auto len = get<std::uint32_t>();
    if (!ok || len > max_len || at + len > buf.size()) {
      ok = false;
      return {};
    }
    std::string s(buf.data() + at, len);
    at += len;
    return s;
  }
};

void encode_cartesian(const TickRecord& r, Bytes& b) {
  b.put('C');
  b.put(r.tick);
  b.put(r.tool.t);
  b.put(r.tool.sequence);
  b.put(r.tool.status);
  b.put3(r.tool.p_DT);
  for (int c = 0; c < 3; ++c) b.put3(r.tool.R_DT.col(c));
  b.put3(r.tool.v_DT);
  b.put3(r.tool.w_DT);
  b.put(r.tool.gripper_rad);
  b.put(r.tool.gripper_rate_rad_per_s);
  b.put3(r.tool_sent.f_D);
  b.put3(r.tool_sent.tau_D);
  b.put(r.tool_sent.gripper_force_n);
  b.put(r.tool_sent.weight_hold);
  b.put(r.poses_step);
  b.put(r.flags);
}

void encode(const TickRecord& r, Bytes& b) {
  if (r.cartesian) return encode_cartesian(r, b);
  b.put('T');
  b.put(r.tick);
  b.put(r.sample.t);
  b.put(r.sample.sequence);
  b.put(r.sample.status);
  b.put3(r.sample.alpha);
  b.put3(r.sample.alpha_dot);
  b.put3(r.sample.wrist);
  b.put3(r.sample.wrist_dot);
  b.put(r.sample.gripper);
  b.put(r.sample.gripper_dot);
  b.put3(r.sent.tau);
  b.put(r.sent.gripper_tau);
  b.put(r.poses_step);
  b.put(r.flags);
}

void encode(const StepRecord& r, Bytes& b) {
  b.put('S');
  b.put(r.step);
  b.put(r.impulses_tick);
  b.put(r.state_tick);
}

void encode(const SurfaceRecord& r, Bytes& b) {
  b.put('F');
  b.put(r.tick);
  b.put(r.channel);
  b.put(r.publication);
}

// a device or a FIFO is written in place; a regular file (or a new one) is not
bool written_in_place(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode);
}

}  // namespace

Recorder::Recorder(const std::string& path, const RecordingHeader& h)
    : path_(path), batch_(kDrainBatch) {
  if (written_in_place(path)) {
    file_ = std::fopen(path.c_str(), "wb");
  } else {
    std::string temp = path + ".XXXXXX";
    const int fd = ::mkstemp(temp.data());
    if (fd >= 0) {
      (void)::fchmod(fd, 0644);
      file_ = ::fdopen(fd, "wb");
      if (file_) {
        temp_path_ = temp;
      } else {
        ::close(fd);
        std::remove(temp.c_str());
      }
    }
  }
  if (!file_) {
    throw std::runtime_error(path + ": cannot write the recording: " + std::strerror(errno));
  }
  std::vector<unsigned char> head(kMagic, kMagic + 8);
  auto put = [&](const void* p, std::size_t n) {
    const auto* c = static_cast<const unsigned char*>(p);
    head.insert(head.end(), c, c + n);
  };
  put(&kVersion, 4);
  for (const std::string* s : {&h.scene, &h.device}) {
    const auto len = static_cast<std::uint32_t>(s->size());
    put(&len, 4);
    put(s->data(), s->size());
  }
  put(&h.haptic_rate_hz, 8);
  put(&h.physics_step_s, 8);
  const std::uint8_t physics = h.physics ? 1 : 0;
  put(&physics, 1);
  put(&h.hand, 4);
  put(&h.hands, 4);
  put(&h.run_id, 8);
  if (std::fwrite(head.data(), 1, head.size(), file_) != head.size() || std::fflush(file_) != 0) {
    error_ = path + ": writing the recording failed: " + std::strerror(errno);
  }
  open_.store(true);
}

Recorder::~Recorder() { close(); }

bool Recorder::drain() noexcept {
  if (!file_) return error_.empty();
  if (!error_.empty()) {
    // a failed disk: keep emptying the rings so the threads never see them full
    TickRecord t;
    StepRecord s;
    SurfaceRecord f;
    while (ticks_.pop(t)) {
    }
    while (steps_.pop(s)) {
    }
    while (surfaces_.pop(f)) {
    }
    return false;
  }
  Bytes b;
  bool ok = true;
  // a batch of ticks, then every surface record queued so far (those of the batch's ticks
  // were pushed before them), then the batch: a cut file holds each tick's surfaces
  for (bool more = true; ok && more;) {
    std::size_t n = 0;
    while (n < batch_.size() && ticks_.pop(batch_[n])) ++n;
    more = n == batch_.size();
    SurfaceRecord f;
    while (ok && surfaces_.pop(f)) {
      b.n = 0;
      encode(f, b);
      ok = std::fwrite(b.data, 1, b.n, file_) == b.n;
    }
    for (std::size_t i = 0; ok && i < n; ++i) {
      b.n = 0;
      encode(batch_[i], b);
      ok = std::fwrite(b.data, 1, b.n, file_) == b.n;
    }
  }
  StepRecord s;
  while (ok && steps_.pop(s)) {
    b.n = 0;
    encode(s, b);
    ok = std::fwrite(b.data, 1, b.n, file_) == b.n;
  }
  if (ok) ok = std::fflush(file_) == 0;
  if (!ok) error_ = path_ + ": writing the recording failed: " + std::strerror(errno);
  return ok;
}

bool Recorder::close() noexcept {
  if (!file_) return error_.empty();
  open_.store(false);
  bool ok = drain();
  if (ok && !temp_path_.empty()) ok = ::fsync(::fileno(file_)) == 0;  // durable, then renamed
  const bool closed = std::fclose(file_) == 0;
  file_ = nullptr;
  if (!closed || (!ok && error_.empty())) {
    error_ = path_ + ": closing the recording failed: " + std::strerror(errno);
  }
  if (temp_path_.empty()) return error_.empty();
  if (error_.empty() && std::rename(temp_path_.c_str(), path_.c_str()) != 0) {
    error_ = path_ + ": renaming the recording into place failed: " + std::strerror(errno);
  }
  if (!error_.empty()) error_ += " (what was recorded is in " + temp_path_ + ")";
  return error_.empty();
}

void Recorder::discard() noexcept {
  open_.store(false);
  if (file_) std::fclose(file_);
  file_ = nullptr;
  if (!temp_path_.empty()) std::remove(temp_path_.c_str());
}

namespace {

// a soft surface record after the ones before it: a channel a recording can name, ticks in
// order, each channel's publications rising (InputError at its byte otherwise)
void check_surface(const std::string& path, std::size_t at, const SurfaceRecord& f,
                   const std::vector<SurfaceRecord>& before, std::vector<std::uint64_t>& last) {
  const std::string field = "byte " + std::to_string(at);
  if (f.channel >= kMaxRecordedChannels) {
    throw InputError(path, 0, 0, field,
                     "soft surface record of channel " + std::to_string(f.channel) + " (at most " +
                         std::to_string(kMaxRecordedChannels) + "; a corrupt recording)");
  }
  if (!before.empty() && f.tick < before.back().tick) {
    throw InputError(path, 0, 0, field,
                     "soft surface record of tick " + std::to_string(f.tick) + " after tick " +
                         std::to_string(before.back().tick) + " (a corrupt recording)");
  }
  // (last holds each channel's last publication + 1; 0: none yet)
  if (last.size() <= f.channel) last.resize(f.channel + 1, 0);
  if (last[f.channel] > 0 && f.publication < last[f.channel]) {
    throw InputError(path, 0, 0, field,
                     "soft surface record of channel " + std::to_string(f.channel) +
                         ": publication " + std::to_string(f.publication) + " after " +
                         std::to_string(last[f.channel] - 1) + " (a corrupt recording)");
  }
  last[f.channel] = f.publication + 1;
}

}  // namespace

bool is_recording_file(const std::string& path) {
  std::FILE* f = written_in_place(path) ? nullptr : std::fopen(path.c_str(), "rb");
  if (!f) return false;
  char head[sizeof kMagic] = {};
  const bool ok = std::fread(head, 1, sizeof head, f) == sizeof head &&
                  std::memcmp(head, kMagic, sizeof kMagic) == 0;
  std::fclose(f);
  return ok;
}

Recording read_recording(const std::string& path) {
  // a regular file within the limit (InputError naming the path otherwise)
  const std::string buf = read_input_file(path, kMaxRecordingBytes, "recording");
  if (buf.size() < 12 || std::memcmp(buf.data(), kMagic, 8) != 0) {
    throw InputError(path, 0, 0, "header", "not a hapto recording (no HAPTOREC header)");
  }
  Reader r{buf, 8};
  const auto version = r.get<std::uint32_t>();
  if (version < kOldestVersion || version > kVersion) {
    throw InputError(path, 0, 0, "version",
                     std::to_string(version) + " (this build reads " +
                         std::to_string(kOldestVersion) + " to " + std::to_string(kVersion) + ")");
  }
  Recording rec;
  rec.path = path;
  rec.header.version = version;
  rec.header.scene = r.str(1 << 16);
  rec.header.device = r.str(1 << 16);
  rec.header.haptic_rate_hz = r.get<double>();
  rec.header.physics_step_s = r.get<double>();
  rec.header.physics = r.get<std::uint8_t>() != 0;
  if (version >= 3) {
    rec.header.hand = r.get<std::uint32_t>();
    rec.header.hands = r.get<std::uint32_t>();
    rec.header.run_id = r.get<std::uint64_t>();
  }
  if (!r.ok) throw InputError(path, 0, 0, "header", "cut short");
  if (rec.header.hands < 1 || rec.header.hands > kMaxRecordedHands) {
    throw InputError(path, 0, 0, "hands",
                     std::to_string(rec.header.hands) + " is outside [1, " +
                         std::to_string(kMaxRecordedHands) + "] (a corrupt recording)");
  }
  if (rec.header.hand >= rec.header.hands) {
    throw InputError(path, 0, 0, "hand",
                     std::to_string(rec.header.hand) + " of " + std::to_string(rec.header.hands) +
                         " hands (a corrupt recording)");
  }
  // the rates the engine accepts (HapticLoopDef.rate_hz, PhysicsDef.step_s)
  const auto check = [&](const char* field, double v, double lo, double hi, const char* unit) {
    if (!(std::isfinite(v) && v >= lo && v <= hi)) {
      char what[128];
      std::snprintf(what, sizeof what, "%g is outside [%g, %g] %s (a corrupt recording)", v, lo, hi,
                    unit);
      throw InputError(path, 0, 0, field, what);
    }
  };
  check("haptic_rate_hz", rec.header.haptic_rate_hz, 500.0, 4000.0, "Hz");
  check("physics_step_s", rec.header.physics_step_s, 1e-6, 0.1, "s");
  // records until the end; a record cut by a stop is dropped
  std::vector<std::uint64_t> surface_step;  // per channel, its last surface record's step
  while (r.at < buf.size()) {
    const std::size_t start = r.at;
    const char tag = r.get<char>();
    if (tag == 'T') {
      TickRecord t;
      t.tick = r.get<std::uint64_t>();
      t.sample.t = r.get<double>();
      t.sample.sequence = r.get<std::uint32_t>();
      t.sample.status = r.get<std::uint32_t>();
      t.sample.alpha = r.get3();
      t.sample.alpha_dot = r.get3();
      t.sample.wrist = r.get3();
      t.sample.wrist_dot = r.get3();
      t.sample.gripper = r.get<double>();
      t.sample.gripper_dot = r.get<double>();
      t.sent.tau = r.get3();
      t.sent.gripper_tau = r.get<double>();
      t.poses_step = r.get<std::uint64_t>();
      t.flags = r.get<std::uint32_t>();
      if (r.ok) rec.ticks.push_back(t);
    } else if (tag == 'C' && version >= 2) {
      TickRecord t;
      t.cartesian = true;
      t.tick = r.get<std::uint64_t>();
      t.tool.t = r.get<double>();
      t.tool.sequence = r.get<std::uint32_t>();
      t.tool.status = r.get<std::uint32_t>();
      t.tool.p_DT = r.get3();
      for (int c = 0; c < 3; ++c) t.tool.R_DT.col(c) = r.get3();
      t.tool.v_DT = r.get3();
      t.tool.w_DT = r.get3();
      t.tool.gripper_rad = r.get<double>();
      t.tool.gripper_rate_rad_per_s = r.get<double>();
      t.tool_sent.f_D = r.get3();
      t.tool_sent.tau_D = r.get3();
      t.tool_sent.gripper_force_n = r.get<double>();
      t.tool_sent.weight_hold = r.get<double>();
      t.poses_step = r.get<std::uint64_t>();
      t.flags = r.get<std::uint32_t>();
      if (r.ok) rec.ticks.push_back(t);
    } else if (tag == 'S') {
      StepRecord s;
      s.step = r.get<std::uint64_t>();
      s.impulses_tick = r.get<std::uint64_t>();
      if (version >= 4) s.state_tick = r.get<std::uint64_t>();
      if (r.ok) rec.steps.push_back(s);
    } else if (tag == 'F' && version >= 4) {
      SurfaceRecord f;
      f.tick = r.get<std::uint64_t>();
      f.channel = r.get<std::uint32_t>();
      f.publication = r.get<std::uint64_t>();
      if (r.ok) {
        check_surface(path, start, f, rec.surfaces, surface_step);
        rec.surfaces.push_back(f);
      }
    } else {
      throw InputError(path, 0, 0, "byte " + std::to_string(start),
                       "unknown record tag (a corrupt recording)");
    }
    if (!r.ok) {
      rec.truncated = true;
      break;
    }
  }
  return rec;
}

std::string recording_hand_path(const std::string& path, std::size_t hand) {
  if (hand == 0) return path;
  const std::filesystem::path p(path);
  const std::string name =
      p.stem().string() + ".hand" + std::to_string(hand) + p.extension().string();
  return (p.parent_path() / name).string();
}

namespace {

// the first hand's file name for a file of hand `hand` named by recording_hand_path
std::string first_hand_path(const std::string& path, std::uint32_t hand) {
  const std::filesystem::path p(path);
  std::string stem = p.stem().string();
  const std::string tag = ".hand" + std::to_string(hand);
  if (stem.size() > tag.size() && stem.compare(stem.size() - tag.size(), tag.size(), tag) == 0) {
    stem.resize(stem.size() - tag.size());
  }
  return (p.parent_path() / (stem + p.extension().string())).string();
}

// hand i's header against the first's: one run, one scene, the same rates
void check_sibling(const std::string& path, const std::string& first, const Recording& rec,
                   const Recording& head, std::uint32_t hand) {
  const RecordingHeader& h = rec.header;
  const RecordingHeader& f = head.header;
  const std::string of = " (" + first + " records " + std::to_string(f.hands) + " hands)";
  if (h.hands != f.hands) {
    throw InputError(path, 0, 0, "hands",
                     std::to_string(h.hands) + " hands, not " + std::to_string(f.hands) +
                         ": a file of another run" + of);
  }
  if (h.hand != hand) {
    throw InputError(path, 0, 0, "hand",
                     "hand " + std::to_string(h.hand) + "'s stream where hand " +
                         std::to_string(hand) + "'s belongs" + of);
  }
  if (h.run_id != f.run_id) {
    throw InputError(path, 0, 0, "run_id",
                     "another run's (" + std::to_string(h.run_id) + ", " + first + "'s is " +
                         std::to_string(f.run_id) + "): a file left from an earlier run");
  }
  if (h.scene != f.scene) {
    throw InputError(path, 0, 0, "scene",
                     "'" + h.scene + "', " + first + "'s is '" + f.scene + "'");
  }
  if (h.haptic_rate_hz != f.haptic_rate_hz || h.physics_step_s != f.physics_step_s ||
      h.physics != f.physics) {
    const char* field = h.haptic_rate_hz != f.haptic_rate_hz   ? "haptic_rate_hz"
                        : h.physics_step_s != f.physics_step_s ? "physics_step_s"
                                                               : "physics";
    throw InputError(path, 0, 0, field, std::string("differs from ") + first + "'s");
  }
  // every file holds the same physics steps (one may hold a last few more)
  const std::size_t n = std::min(rec.steps.size(), head.steps.size());
  for (std::size_t k = 0; k < n; ++k) {
    if (rec.steps[k].step != head.steps[k].step) {
      throw InputError(path, 0, 0, "steps",
                       "step record " + std::to_string(k) + " is step " +
                           std::to_string(rec.steps[k].step) + ", " + first + "'s is step " +
                           std::to_string(head.steps[k].step) + " (a corrupt recording)");
    }
  }
}

}  // namespace

std::vector<Recording> read_recordings(const std::string& path) {
  std::vector<Recording> hands;
  hands.push_back(read_recording(path));
  const RecordingHeader head = hands.front().header;
  hands.reserve(head.hands);
  if (head.hand != 0) {
    throw InputError(path, 0, 0, "hand",
                     "hand " + std::to_string(head.hand) + "'s stream of a recording of " +
                         std::to_string(head.hands) + " hands: replay the first hand's file, " +
                         first_hand_path(path, head.hand));
  }
  for (std::uint32_t i = 1; i < head.hands; ++i) {
    const std::string sibling = recording_hand_path(path, i);
    std::error_code ec;
    if (!std::filesystem::exists(sibling, ec)) {
      throw InputError(sibling, 0, 0, "recording",
                       "missing: " + path + " records " + std::to_string(head.hands) +
                           " hands, hand " + std::to_string(i) + "'s stream belongs here");
    }
    Recording rec = read_recording(sibling);
    check_sibling(sibling, path, rec, hands.front(), i);
    hands.push_back(std::move(rec));
  }
  return hands;
}

}  // namespace hapto::engine
