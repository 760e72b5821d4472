// run_health.hpp: what a run's fault counters say, for its summary and its stderr.
//
// A run whose device faulted on most ticks (a link with no firmware behind it, an
// emulator killed mid-run) rendered nothing, and must not look like a good run: its
// summary says so, the rate counts only the device time actually served, and `hapto run`
// exits 1. Every fault counter of the loop is reported, zero or not.
#pragma once

#include <string>
#include <vector>

#include "cli/json.hpp"
#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::cli {

struct RunHealth {
  double haptic_rate_hz = 0.0;        // ticks served per second of device time served
  double fault_fraction = 0.0;        // of the ticks: a device, kinematic or joint-limit fault
  bool device_failed = false;         // more than half the ticks faulted
  std::vector<std::string> warnings;  // for stderr and the summary's "warnings"
};

RunHealth assess_run(const engine::HapticLoop& loop, const engine::SceneModel& scene);

// every fault counter of the loop, under its stable key
void add_fault_counters(Json& j, const engine::LoopCounters& c);

}  // namespace hapto::cli
