// clock.hpp: the monotonic clock in seconds, and absolute-deadline sleeps.
#pragma once

#include <cerrno>
#include <ctime>

namespace hapto {

// CLOCK_MONOTONIC [s]
inline double monotonic_seconds() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// a clock read on real time [s]: monotonic_seconds, or one a test steps by hand so that a
// rule of the wall clock (a compute budget, a hold) is tested without a wall-clock margin
using WallClock = double (*)() noexcept;

// sleep until the absolute monotonic time t [s] (clock_nanosleep with TIMER_ABSTIME)
inline void sleep_until_seconds(double t) noexcept {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t);
  ts.tv_nsec = static_cast<long>((t - static_cast<double>(ts.tv_sec)) * 1e9);
  if (ts.tv_nsec >= 1000000000L) {
    ts.tv_sec += 1;
    ts.tv_nsec -= 1000000000L;
  }
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
}

}  // namespace hapto
