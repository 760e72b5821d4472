// run_health.hpp: what a run's fault counters say, and the figures of its trace: one
// implementation for `hapto run`'s summary (cli/run_command.cpp) and hapto.Engine.summary()
// (python/src/engine_module.cpp), each of which only writes these figures under its keys.
//
// A run whose device faulted on most ticks (a link with no firmware behind it, an
// emulator killed mid-run) rendered nothing, and must not look like a good run: its
// health says so, the rate counts only the device time actually served, and `hapto run`
// exits 1. Every fault counter of the loop is reported, zero or not.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "hapto/engine/haptics/haptic_loop.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {

struct RunHealth {
  double haptic_rate_hz = 0.0;        // ticks served per second of device time served
  double fault_fraction = 0.0;        // of the ticks: a device, kinematic or joint-limit fault
  bool device_failed = false;         // more than half the ticks faulted
  std::vector<std::string> warnings;  // the scene's, then the run's (for stderr and summaries)
};

RunHealth assess_run(const HapticLoop& loop, const SceneModel& scene);

// one fault counter under its stable key (the summaries' "missed_deadlines", ...)
struct FaultCounter {
  const char* key;
  std::uint64_t value;
};

// every fault counter of the loop, in the summaries' order
std::array<FaultCounter, 9> fault_counters(const LoopCounters& c);

// the figures of a run's trace, tick by tick as the engine hands the states out
class TraceFigures {
 public:
  void add(const HapticState& s);
  // the largest |F| rendered [N]
  double max_force_n() const { return max_force_n_; }
  // the energy the haptic side put into the hand: sum of F . v dt over the ticks after the
  // first [J]
  double energy_into_hand_j() const { return energy_j_; }

 private:
  double max_force_n_ = 0.0;
  double energy_j_ = 0.0;
  double last_t_ = 0.0;
  bool any_ = false;
};

}  // namespace hapto::engine
