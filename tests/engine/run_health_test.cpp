// run_health_test.cpp: the figures `hapto run` and hapto.Engine.summary() share
// (engine/runtime/run_health.hpp) and the scene check `hapto scene check` and
// hapto.scene.check() share (engine/scene/scene_check.hpp).
//
// Properties: each fault counter is read from its own field under its own key (distinct
// values, none lost or swapped); the trace's max force is the largest |F| and its energy
// the sum of F . v dt over the ticks after the first, whatever the order of the states; a
// shipped scene checks valid with its objects, a missing file and a broken one are errors
// naming the file, and the display's check runs on what loaded, its refusal an error.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

#include "hapto/core/errors.hpp"
#include "hapto/engine/runtime/run_health.hpp"
#include "hapto/engine/scene/scene_check.hpp"

namespace hapto::engine {
namespace {

TEST(RunFigures, EveryFaultCounterComesFromItsOwnField) {
  LoopCounters c;
  c.missed_deadlines = 11;
  c.device_faults = 12;
  c.kinematic_faults = 13;
  c.joint_limit_faults = 14;
  c.non_finite = 15;
  c.runaway = 16;
  c.budget_overruns = 17;
  c.watchdog_events = 18;
  c.served_ticks = 19;
  c.ticks = 99;
  const auto table = fault_counters(c);
  std::set<std::string> keys;
  std::set<std::uint64_t> values;
  for (const FaultCounter& f : table) {
    keys.insert(f.key);
    values.insert(f.value);
  }
  EXPECT_EQ(keys.size(), table.size());
  EXPECT_EQ(values.size(), table.size());
  EXPECT_EQ(values.count(c.ticks), 0u);  // ticks is no fault counter
  const auto value_of = [&](const std::string& key) {
    for (const FaultCounter& f : table)
      if (key == f.key) return f.value;
    throw std::runtime_error("no key " + key);
  };
  EXPECT_EQ(value_of("device_faults"), c.device_faults);
  EXPECT_EQ(value_of("kinematic_faults"), c.kinematic_faults);
  EXPECT_EQ(value_of("joint_limit_faults"), c.joint_limit_faults);
  EXPECT_EQ(value_of("served_ticks"), c.served_ticks);
  EXPECT_EQ(value_of("watchdog_events"), c.watchdog_events);
}

TEST(RunFigures, MaxForceAndEnergyIntoTheHandFollowTheirDefinitions) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.0, 2.0), dt(1e-4, 2e-3);
  std::vector<HapticState> states(200);
  double t = 0.3;
  for (HapticState& s : states) {
    s.t = t;
    t += dt(rng);
    s.force_W = Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.tool_v_W = Eigen::Vector3d(u(rng), u(rng), u(rng));
  }
  TraceFigures f;
  EXPECT_EQ(f.max_force_n(), 0.0);
  EXPECT_EQ(f.energy_into_hand_j(), 0.0);
  double max_force = 0.0, energy = 0.0;
  for (std::size_t k = 0; k < states.size(); ++k) {
    f.add(states[k]);
    max_force = std::max(max_force, states[k].force_W.norm());
    if (k > 0) {
      energy += states[k].force_W.dot(states[k].tool_v_W) * (states[k].t - states[k - 1].t);
    }
    EXPECT_DOUBLE_EQ(f.max_force_n(), max_force);
    EXPECT_NEAR(f.energy_into_hand_j(), energy, 1e-12);
  }
  // a force along the velocity puts energy in, one against it takes it out
  TraceFigures along, against;
  for (int k = 0; k < 10; ++k) {
    HapticState s;
    s.t = 1e-3 * k;
    s.tool_v_W = Eigen::Vector3d(0.1, 0.0, 0.0);
    s.force_W = Eigen::Vector3d(2.0, 0.0, 0.0);
    along.add(s);
    s.force_W = -s.force_W;
    against.add(s);
  }
  EXPECT_NEAR(along.energy_into_hand_j(), 9 * 2.0 * 0.1 * 1e-3, 1e-15);
  EXPECT_NEAR(against.energy_into_hand_j(), -along.energy_into_hand_j(), 1e-15);
}

std::string scene_path(const std::string& name) {
  return std::string(HAPTO_SOURCE_DIR) + "/scenes/" + name + ".yaml";
}

TEST(SceneCheckFigures, AShippedSceneIsValidAndTheDisplayCheckSeesWhatLoaded) {
  std::size_t seen_objects = 0;
  const SceneCheck r = check_scene(scene_path("default"),
                                   [&](const SceneModel& m) { seen_objects = m.objects.size(); });
  EXPECT_TRUE(r.valid());
  EXPECT_TRUE(r.errors.empty());
  EXPECT_EQ(r.path, scene_path("default"));
  ASSERT_FALSE(r.model.objects.empty());
  EXPECT_EQ(seen_objects, r.model.objects.size());
  for (const SceneObjectInfo& o : r.model.objects) {
    const auto figures = cleaning_figures(o.clean);
    EXPECT_EQ(figures[0].value, o.clean.degenerate_dropped);
    EXPECT_EQ(figures[4].value, o.clean.non_manifold_edges);
    EXPECT_STREQ(figures[3].key, "open_edges");
  }
}

TEST(SceneCheckFigures, BadFilesAndARefusedDisplayAreErrorsNotThrows) {
  const std::string missing = "/nonexistent/hapto/scene.yaml";
  const SceneCheck a = check_scene(missing);
  EXPECT_FALSE(a.valid());
  ASSERT_EQ(a.errors.size(), 1u);
  EXPECT_NE(a.errors[0].find(missing), std::string::npos) << a.errors[0];

  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("hapto_scene_check_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string broken = (dir / "broken.yaml").string();
  std::ofstream(broken) << "name: broken\nobjects:\n  - name: a\n    shape: [1, 2\n";
  const SceneCheck b = check_scene(broken);
  EXPECT_FALSE(b.valid());
  ASSERT_EQ(b.errors.size(), 1u);
  EXPECT_NE(b.errors[0].find(broken), std::string::npos) << b.errors[0];
  std::filesystem::remove_all(dir);

  bool ran = false;
  const SceneCheck c = check_scene(scene_path("default"), [&](const SceneModel&) {
    ran = true;
    throw InputError("scene.yaml", 3, 5, "display", "no texture");
  });
  EXPECT_TRUE(ran);
  EXPECT_FALSE(c.valid());
  ASSERT_EQ(c.errors.size(), 1u);
  EXPECT_NE(c.errors[0].find("no texture"), std::string::npos) << c.errors[0];
}

}  // namespace
}  // namespace hapto::engine
