// run_health.cpp: a run's faults and warnings from the loop's counters.
#include "cli/run_health.hpp"

#include <cstdio>

namespace hapto::cli {

RunHealth assess_run(const engine::HapticLoop& loop, const engine::SceneModel& scene) {
  RunHealth h;
  h.warnings = scene.warnings;  // the scene's own, located (compile_scene)
  const engine::LoopCounters& c = loop.counters();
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
  for (const engine::SceneObjectInfo& o : scene.objects) {
    if (o.world_index >= 0 && loop.started_inside(o.world_index)) {
      h.warnings.push_back("the hand started inside '" + o.name +
                           "': it was not felt until the hand was out of it");
    }
  }
  return h;
}

void add_fault_counters(Json& j, const engine::LoopCounters& c) {
  const auto n = [](std::uint64_t v) { return static_cast<long long>(v); };
  j.value("missed_deadlines", n(c.missed_deadlines));
  j.value("device_faults", n(c.device_faults));
  j.value("kinematic_faults", n(c.kinematic_faults));
  j.value("joint_limit_faults", n(c.joint_limit_faults));
  j.value("non_finite", n(c.non_finite));
  j.value("runaway", n(c.runaway));
  j.value("budget_overruns", n(c.budget_overruns));
  j.value("watchdog_events", n(c.watchdog_events));
  j.value("served_ticks", n(c.served_ticks));
}

}  // namespace hapto::cli
