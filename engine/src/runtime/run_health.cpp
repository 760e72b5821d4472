// run_health.cpp: a run's faults and warnings from the loop's counters, and its trace's
// figures.
#include "hapto/engine/runtime/run_health.hpp"

#include <algorithm>
#include <cstdio>

namespace hapto::engine {

RunHealth assess_run(const HapticLoop& loop, const SceneModel& scene) {
  RunHealth h;
  h.warnings = scene.warnings;  // the scene's own, located (compile_scene)
  const LoopCounters& c = loop.counters();
  // the rate from the device's own clock, over the samples it actually delivered
  const double served_s = loop.served_device_time();
  if (served_s > 0.0 && c.served_ticks > 1) {
    h.haptic_rate_hz = static_cast<double>(c.served_ticks - 1) / served_s;
  }
  const std::uint64_t faulted = c.device_faults + c.kinematic_faults + c.joint_limit_faults;
  h.fault_fraction =
      c.ticks > 0 ? static_cast<double>(faulted) / static_cast<double>(c.ticks) : 0.0;
  h.device_failed = c.ticks > 0 && 2 * faulted > c.ticks;
  char buf[256];
  if (h.device_failed) {
    std::snprintf(buf, sizeof buf,
                  "the device faulted on %.1f %% of the ticks (%llu of %llu): no force was "
                  "rendered on them",
                  100.0 * h.fault_fraction, static_cast<unsigned long long>(faulted),
                  static_cast<unsigned long long>(c.ticks));
    h.warnings.emplace_back(buf);
  }
  if (c.joint_limit_faults > 0) {
    std::snprintf(buf, sizeof buf,
                  "%llu ticks read joint angles beyond the model's limits or joint rates beyond "
                  "any hand's: zero torque on them",
                  static_cast<unsigned long long>(c.joint_limit_faults));
    h.warnings.emplace_back(buf);
  }
  for (const SceneObjectInfo& o : scene.objects) {
    if (o.world_index >= 0 && loop.started_inside(o.world_index)) {
      h.warnings.push_back("the hand started inside '" + o.name +
                           "': it was not felt until the hand was out of it");
    }
  }
  return h;
}

std::array<FaultCounter, 9> fault_counters(const LoopCounters& c) {
  return {{{"missed_deadlines", c.missed_deadlines},
           {"device_faults", c.device_faults},
           {"kinematic_faults", c.kinematic_faults},
           {"joint_limit_faults", c.joint_limit_faults},
           {"non_finite", c.non_finite},
           {"runaway", c.runaway},
           {"budget_overruns", c.budget_overruns},
           {"watchdog_events", c.watchdog_events},
           {"served_ticks", c.served_ticks}}};
}

void TraceFigures::add(const HapticState& s) {
  max_force_n_ = std::max(max_force_n_, s.force_W.norm());
  if (any_) energy_j_ += s.force_W.dot(s.tool_v_W) * (s.t - last_t_);
  last_t_ = s.t;
  any_ = true;
}

}  // namespace hapto::engine
