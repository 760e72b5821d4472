// haptic_loop_thread.cpp: the real-time thread that runs the tick at absolute deadlines.
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

#include "hapto/core/clock.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"

namespace hapto::engine {

void HapticLoop::setup_realtime() {
  // each setting is tried and its outcome reported, never required
  rt_ = RealtimeReport{"not requested", "not requested", "not requested"};
  if (def_.lock_memory) {
    rt_.memory_lock = mlockall(MCL_CURRENT | MCL_FUTURE) == 0 ? "ok" : std::strerror(errno);
  }
  if (def_.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(def_.cpu, &set);
    const int rc = pthread_setaffinity_np(pthread_self(), sizeof set, &set);
    rt_.affinity = rc == 0 ? "ok" : std::strerror(rc);
  }
  if (def_.sched_fifo) {
    sched_param sp{};
    sp.sched_priority = def_.fifo_priority;
    const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    rt_.sched_fifo = rc == 0 ? "ok" : std::strerror(rc);
  }
}

void HapticLoop::run() noexcept {
  double deadline = monotonic_seconds() + period_s_;
  while (!stop_requested_.load(std::memory_order_relaxed)) {
    tick();
    // virtual time: the device's clock moves instead of ours
    if (device_.advance(period_s_)) continue;
    const double now = monotonic_seconds();
    if (now > deadline) {
      ++counters_.missed_deadlines;
      if (++consecutive_misses_ >= def_.watchdog_missed_deadlines) {
        trip_watchdog();
        consecutive_misses_ = 0;
      }
      // far behind (a stall): start a fresh schedule instead of racing to catch up
      if (now > deadline + 10.0 * period_s_) deadline = now;
    } else {
      consecutive_misses_ = 0;
      sleep_until_seconds(deadline);
    }
    deadline += period_s_;
  }
  // leaving: zero torque
  device_.write_zero();
}

void HapticLoop::start() {
  if (running_.load()) return;
  stop_requested_.store(false);
  std::atomic<bool> ready{false};
  thread_ = std::thread([this, &ready] {
    setup_realtime();
    running_.store(true);
    ready.store(true);
    run();
    running_.store(false);
  });
  while (!ready.load()) std::this_thread::yield();
}

void HapticLoop::stop() noexcept {
  stop_requested_.store(true);
  if (thread_.joinable()) thread_.join();
}

}  // namespace hapto::engine
