// main.cpp: hapto-emulator, the prototype's firmware on a pseudo-terminal.
//
// One thread: wait for a host to open the pty, then tick at 1 kHz on absolute
// CLOCK_MONOTONIC deadlines: read the host's bytes, run one firmware tick (1 ms of
// virtual time), write its state frame. Signals come through a signalfd read each tick,
// so there is no handler and no global state.
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <exception>
#include <span>

#include "firmware.hpp"
#include "hapto/device/model/model_io.hpp"
#include "options.hpp"
#include "pty.hpp"

namespace hapto::emulator {

namespace {

constexpr long kTickNs = 1000000;

double seconds(const timespec& t) {
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

timespec now_ts() {
  timespec t{};
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t;
}

void add_ns(timespec& t, long ns) {
  t.tv_nsec += ns;
  while (t.tv_nsec >= 1000000000L) {
    t.tv_nsec -= 1000000000L;
    ++t.tv_sec;
  }
}

// SIGINT/SIGTERM, blocked and read from a descriptor
class Signals {
 public:
  Signals() {
    sigemptyset(&set_);
    sigaddset(&set_, SIGINT);
    sigaddset(&set_, SIGTERM);
    sigprocmask(SIG_BLOCK, &set_, nullptr);
    fd_ = signalfd(-1, &set_, SFD_NONBLOCK | SFD_CLOEXEC);
    ::signal(SIGPIPE, SIG_IGN);
  }
  ~Signals() {
    if (fd_ >= 0) ::close(fd_);
  }
  Signals(const Signals&) = delete;
  Signals& operator=(const Signals&) = delete;
  bool received() const {
    signalfd_siginfo info{};
    return fd_ >= 0 && ::read(fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info);
  }

 private:
  sigset_t set_{};
  int fd_ = -1;
};

// writes that never block; the tail of a partly written frame goes first next time
class Outbox {
 public:
  explicit Outbox(int fd) : fd_(fd) {}
  // false when the host is gone
  bool send(const std::uint8_t* data, std::size_t size) {
    if (tail_ > 0) {
      const ssize_t n = ::write(fd_, pending_.data(), tail_);
      if (n < 0) return blocked();
      const auto done = static_cast<std::size_t>(n);
      std::memmove(pending_.data(), pending_.data() + done, tail_ - done);
      tail_ -= done;
      if (tail_ > 0) {
        ++blocked_;
        return true;
      }
    }
    const ssize_t n = ::write(fd_, data, size);
    if (n < 0) return blocked();
    const auto done = static_cast<std::size_t>(n);
    std::memcpy(pending_.data(), data + done, size - done);
    tail_ = size - done;
    return true;
  }
  std::uint64_t blocked_frames() const { return blocked_; }

 private:
  bool blocked() {
    if (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) {
      ++blocked_;
      return true;
    }
    return false;
  }
  int fd_;
  std::array<std::uint8_t, device::protocol::kMaxFrameSize> pending_{};
  std::size_t tail_ = 0;
  std::uint64_t blocked_ = 0;
};

// a run's deadline: --duration from the start, 0 for none
struct Deadline {
  double start = seconds(now_ts());
  double duration_s = 0.0;
  bool expired() const { return duration_s > 0.0 && seconds(now_ts()) - start >= duration_s; }
};

// until a host opens the pty; false on a signal or when the duration runs out
bool wait_for_host(const PtyMaster& pty, const Signals& signals, const Deadline& deadline,
                   const char*& why) {
  while (!pty.host_present()) {
    if (signals.received()) {
      why = "signal";
      return false;
    }
    if (deadline.expired()) {
      why = "duration reached while waiting for a host";
      return false;
    }
    usleep(1000);
  }
  return true;
}

enum class Ended { host_closed, signal, close_after, duration };
constexpr const char* kWhy[] = {"host closed the pty", "signal", "--close-after-ms",
                                "duration reached"};

// the 1 kHz loop until a signal, the host closing, --close-after-ms or the duration
Ended serve(const Options& o, Firmware& fw, const PtyMaster& pty, const Signals& signals,
            const Deadline& deadline) {
  std::array<std::uint8_t, 4096> rx{};
  std::array<std::uint8_t, device::protocol::kMaxFrameSize> tx{};
  Outbox out(pty.fd());
  std::uint64_t late_ticks = 0, skips = 0;
  timespec next = now_ts();
  Ended ended = Ended::host_closed;
  for (;;) {
    // the next deadline; far behind (a stalled VM): give up catching up
    add_ns(next, kTickNs);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &next, nullptr) == EINTR) {
    }
    const double behind = seconds(now_ts()) - seconds(next);
    const bool late = behind > 1e-3;
    late_ticks += late ? 1 : 0;
    if (behind > 0.05) {
      next = now_ts();
      ++skips;
    }
    if (signals.received()) {
      ended = Ended::signal;
      break;
    }

    // the host's bytes, bounded; EIO or EOF: the host closed its side
    bool closed = false;
    for (int k = 0; k < 16; ++k) {
      const ssize_t n = ::read(pty.fd(), rx.data(), rx.size());
      if (n > 0) {
        fw.receive(std::span<const std::uint8_t>(rx.data(), static_cast<std::size_t>(n)));
        continue;
      }
      if (n < 0 && errno == EINTR) continue;
      closed = !(n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK));
      break;
    }

    // one tick, at most one state frame
    const std::size_t n = fw.tick(tx, late);
    if (n > 0 && !out.send(tx.data(), n)) closed = true;
    if (closed || !pty.host_present()) break;
    if (o.close_after_ms >= 0 && fw.time_ms() >= static_cast<std::uint64_t>(o.close_after_ms)) {
      ended = Ended::close_after;
      break;
    }
    if (deadline.expired()) {
      ended = Ended::duration;
      break;
    }
  }

  // what happened, for the person at the terminal
  const TxCounters& t = fw.tx();
  const device::protocol::DeviceCounters& c = fw.counters();
  std::fprintf(stderr,
               "hapto-emulator: %s after %llu ms: state frames %llu (dropped %llu, stalled %llu, "
               "corrupted %llu, blocked %llu); commands ok %u, crc %u, framing %u, lost %u; "
               "watchdog trips %u; late ticks %llu, skips %llu\n",
               kWhy[static_cast<int>(ended)], static_cast<unsigned long long>(fw.time_ms()),
               static_cast<unsigned long long>(t.built), static_cast<unsigned long long>(t.dropped),
               static_cast<unsigned long long>(t.stalled),
               static_cast<unsigned long long>(t.corrupted),
               static_cast<unsigned long long>(out.blocked_frames()), c.rx_ok, c.rx_crc_errors,
               c.rx_framing_errors, c.rx_lost, c.watchdog_trips,
               static_cast<unsigned long long>(late_ticks), static_cast<unsigned long long>(skips));
  return ended;
}

int run(const Options& o) {
  // signals first, so that none is lost while starting
  Signals signals;
  device::DeviceModel model;
  try {
    model = o.model.empty() ? device::default_device_model() : device::load_device_model(o.model);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hapto-emulator: %s\n", e.what());
    return 3;
  }
  Firmware fw(std::move(model), o.firmware);
  PtyMaster pty;
  std::printf("pty %s\n", pty.slave_path().c_str());
  std::fflush(stdout);

  Deadline deadline;
  deadline.duration_s = o.duration_s;
  // the loop's real-time class, where the system allows it (tried, said, never required)
  if (o.sched_fifo > 0) {
    sched_param sp{};
    sp.sched_priority = o.sched_fifo;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (rc != 0) std::fprintf(stderr, "hapto-emulator: no SCHED_FIFO: %s\n", std::strerror(rc));
  }
  // serve each host in turn; with --duration 0 the first host's leaving ends the run
  const char* why = "";
  while (wait_for_host(pty, signals, deadline, why)) {
    const Ended e = serve(o, fw, pty, signals, deadline);
    if (e != Ended::host_closed || o.duration_s == 0.0) return 0;
    fw.host_left();
  }
  std::fprintf(stderr, "hapto-emulator: %s\n", why);
  return 0;
}

}  // namespace

}  // namespace hapto::emulator

int main(int argc, char** argv) {
  using namespace hapto::emulator;
  Options o;
  try {
    o = parse_options(argc, argv);
  } catch (const UsageError& e) {
    std::fprintf(stderr, "hapto-emulator: %s\n\n%s", e.what(), usage());
    return 2;
  }
  if (o.help) {
    std::fputs(usage(), stdout);
    return 0;
  }
  try {
    return run(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "hapto-emulator: %s\n", e.what());
    return 1;
  }
}
