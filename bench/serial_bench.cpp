// serial_bench.cpp: the serial link's round trip, host <-> hapto-emulator over a real pty.
//
// The host holds the device at the workspace centre (reference gravity + joint
// spring-damper) and sends one command per millisecond on absolute deadlines; between
// deadlines it sleeps in ppoll() on the pty and reads as soon as bytes arrive. Latency
// of command S: from its write() to the read() of the first state frame whose
// command_echo is S (the emulator takes the newest command at its next 1 ms tick, so
// 0-1 ms of the figure is the tick phase). A command the emulator never echoes was
// superseded by a newer one in the same tick.
//
// Run length: HAPTO_SERIAL_BENCH_S seconds (default 60), e.g.
//   HAPTO_SERIAL_BENCH_S=5 build/bin/bench_serial
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "hapto/core/clock.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/model/reference_dynamics.hpp"
#include "hapto/device/serial/serial_device.hpp"

extern char** environ;

namespace {

using namespace hapto::device;

double now_s() { return hapto::monotonic_seconds(); }

// the emulator process: spawned, its pty read from the first line, SIGTERM at the end
class Emulator {
 public:
  Emulator() {
    int out[2];
    if (::pipe2(out, O_CLOEXEC) != 0) throw std::runtime_error("pipe2");
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, out[1], 1);
    std::string exe = HAPTO_EMULATOR;
    char* argv[] = {exe.data(), nullptr};
    const int rc = posix_spawn(&pid_, exe.c_str(), &fa, nullptr, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    ::close(out[1]);
    if (rc != 0) throw std::runtime_error("cannot start " + exe);
    std::string line;
    char c = 0;
    while (line.size() < 200 && ::read(out[0], &c, 1) == 1 && c != '\n') line += c;
    ::close(out[0]);
    if (line.rfind("pty ", 0) != 0) throw std::runtime_error("hapto-emulator said " + line);
    path_ = line.substr(4);
  }
  ~Emulator() {
    ::kill(pid_, SIGTERM);
    int st = 0;
    ::waitpid(pid_, &st, 0);
  }
  Emulator(const Emulator&) = delete;
  Emulator& operator=(const Emulator&) = delete;
  const std::string& path() const { return path_; }

 private:
  pid_t pid_ = -1;
  std::string path_;
};

// when each command left, and what came back
struct Echoes {
  static constexpr std::size_t kRing = 1u << 16;
  std::vector<double> sent_at = std::vector<double>(kRing, -1.0);
  std::vector<double> latency;
  std::uint32_t last_echo = 0;
  static void on(void* ctx, std::uint32_t, const protocol::StatePayload& s) {
    auto* e = static_cast<Echoes*>(ctx);
    if (s.command_echo == 0 || s.command_echo == e->last_echo) return;
    e->last_echo = s.command_echo;
    const double t = e->sent_at[s.command_echo % kRing];
    if (t > 0.0 && e->latency.size() < e->latency.capacity()) e->latency.push_back(now_s() - t);
  }
};

double percentile(std::vector<double>& v, double q) {
  if (v.empty()) return 0.0;
  const auto k = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  std::nth_element(v.begin(), v.begin() + static_cast<long>(k), v.end());
  return v[k];
}

void BM_SerialRoundTrip1kHz(benchmark::State& state) {
  const char* env = std::getenv("HAPTO_SERIAL_BENCH_S");
  const double seconds = env != nullptr ? std::max(0.1, std::atof(env)) : 60.0;
  const DeviceModel model = default_device_model();
  const Eigen::Vector3d ac = inverse_kinematics(model.geometry, model.workspace.centre).alpha;
  for (auto _ : state) {
    Emulator emu;
    SerialDevice dev(emu.path(), model);
    Echoes echoes;
    echoes.latency.reserve(static_cast<std::size_t>(seconds * 1100.0) + 1000);
    dev.set_state_observer(&Echoes::on, &echoes);
    dev.open();

    // commands on 1 ms deadlines, reads as bytes arrive
    JointSample s;
    const double start = now_s();
    double next = start;
    std::uint64_t late_sends = 0;
    while (now_s() - start < seconds) {
      const double wait = next - now_s();
      if (wait > 0.0) {
        pollfd p{dev.native_handle(), POLLIN, 0};
        timespec ts{0, static_cast<long>(wait * 1e9)};
        if (::ppoll(&p, 1, &ts, nullptr) > 0) dev.read(s);
        continue;
      }
      dev.read(s);
      JointCommand c;
      ReferenceDynamics d;
      if (s.sequence > 0 && reference_dynamics(model, s.alpha, d)) {
        c.tau = d.G + 5.0 * (ac - s.alpha) - 0.15 * s.alpha_dot;
      }
      echoes.sent_at[(dev.last_command_sequence() + 1) % Echoes::kRing] = now_s();
      dev.write(c);
      next += 1e-3;
      if (now_s() - next > 0.05) {
        next = now_s();
        ++late_sends;
      }
    }
    const double elapsed = now_s() - start;
    dev.read(s);

    // the figures
    const SerialCounters& k = dev.counters();
    std::vector<double>& l = echoes.latency;
    state.counters["seconds"] = elapsed;
    state.counters["commands_sent"] = static_cast<double>(k.commands_sent);
    state.counters["commands_echoed"] = static_cast<double>(l.size());
    state.counters["commands_lost"] = static_cast<double>(k.device.rx_lost);
    state.counters["states_received"] = static_cast<double>(k.frames_ok);
    state.counters["states_lost"] = static_cast<double>(k.lost);
    state.counters["state_loss_pct"] =
        100.0 * static_cast<double>(k.lost) /
        static_cast<double>(std::max<std::uint64_t>(1, k.lost + k.frames_ok));
    state.counters["crc_errors"] = static_cast<double>(k.crc_errors);
    state.counters["link_faults"] = static_cast<double>(k.link_faults);
    state.counters["dropped_writes"] = static_cast<double>(k.dropped_writes);
    state.counters["watchdog_trips"] = static_cast<double>(k.device.watchdog_trips);
    state.counters["late_sends"] = static_cast<double>(late_sends);
    state.counters["rtt_p50_ms"] = 1e3 * percentile(l, 0.50);
    state.counters["rtt_p99_ms"] = 1e3 * percentile(l, 0.99);
    state.counters["rtt_p999_ms"] = 1e3 * percentile(l, 0.999);
    state.counters["rtt_max_ms"] = l.empty() ? 0.0 : 1e3 * *std::max_element(l.begin(), l.end());
  }
}
BENCHMARK(BM_SerialRoundTrip1kHz)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
