// wait_until.hpp: a test waits for the readiness it needs, never on a wall-clock margin.
#pragma once

#include <chrono>
#include <thread>

namespace hapto_test {

// polls ready() every millisecond until it holds; false once timeout_s has passed. The
// timeout bounds a hang (a broken build), it is no margin: keep it far above any wait a
// loaded machine could need
template <typename Ready>
bool wait_until(Ready ready, double timeout_s = 120.0) {
  using Clock = std::chrono::steady_clock;
  const auto until = Clock::now() + std::chrono::duration<double>(timeout_s);
  while (!ready()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return true;
}

}  // namespace hapto_test
