// peg_guidance_test.cpp: the guidance fixture of scenes/peg_in_hole.yaml along the hole's
// axis, in the whole engine (virtual time, Bullet's peg, the grasp by virtual coupling).
//
// Setup: the shipped scene, its scripted hand made imprecise: from the carry on, every
// waypoint 1 mm off the hole's axis along x (four times the 0.25 mm clearance). Run once
// with the scene's fixture and once with it removed, to the end of the insertion.
// Expected properties:
//   - with the fixture the peg goes into the hole (its foot below the plate's top, centred
//     within the clearance); without it the imprecise hand does not do better;
//   - the lateral force the hand feels from the peg (the force on the hand less the
//     fixture's own pull) while it is lowered through the plate is smaller with the
//     fixture, in mean and at its peak: the fixture does the aligning the walls would.
#include <algorithm>
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "hapto/device/model/model_io.hpp"
#include "hapto/engine/haptics/virtual_fixtures.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::engine {
namespace {

struct Insertion {
  double mean_lateral_n = 0.0, peak_lateral_n = 0.0;  // from the peg, during the descent
  Eigen::Vector3d peg_W = Eigen::Vector3d::Zero();    // where the peg ends
};

Insertion insert(bool with_fixture) {
  SceneDef def = parse_scene_file(std::string(HAPTO_SOURCE_DIR) + "/scenes/peg_in_hole.yaml");
  EXPECT_EQ(def.guidance.size(), 1u);
  const std::vector<GuidanceDef> guides = with_fixture ? def.guidance : std::vector<GuidanceDef>{};
  def.guidance = guides;
  for (HandWaypoint& w : def.run.hand)
    if (w.t_s >= 4.2) w.position_m.x() += 0.001;  // over the hole, 1 mm off its axis
  const SceneModel scene = compile_scene(def);
  const auto dev = open_scene_sim_device(scene, device::default_device_model());
  EngineDef ed = engine_def_for(scene);
  ed.frame_rate_hz = 0.0;
  Engine eng(scene, *dev, ed);
  Insertion out;
  int n = 0;
  const double T = 1.0 / ed.haptic.rate_hz;
  for (long k = 0; k < std::lround(8.4 / T); ++k) {
    eng.run_for(T);
    const double t = (k + 1) * T;
    const HapticState& s = eng.haptic().state();
    if (t < 6.4 || t > 8.2) continue;  // lowered through the plate from 6.2 s to 8.2 s
    Eigen::Vector3d from_peg = s.force_W;
    for (const GuidanceDef& g : guides)
      from_peg -= s.force_scale * guidance_force(g, s.tool_W, s.tool_v_W);
    const double lateral = std::hypot(from_peg.x(), from_peg.y());
    out.mean_lateral_n += lateral;
    out.peak_lateral_n = std::max(out.peak_lateral_n, lateral);
    ++n;
  }
  out.mean_lateral_n /= std::max(n, 1);
  out.peg_W = eng.physics()->pose(0).X_WB.translation();
  return out;
}

TEST(PegGuidance, TheHoleAxisFixtureLowersTheLateralForceOfAnImpreciseInsertion) {
  const Insertion guided = insert(true), free = insert(false);
  RecordProperty("mean_lateral_guided_n", std::to_string(guided.mean_lateral_n));
  RecordProperty("mean_lateral_free_n", std::to_string(free.mean_lateral_n));
  RecordProperty("peak_lateral_guided_n", std::to_string(guided.peak_lateral_n));
  RecordProperty("peak_lateral_free_n", std::to_string(free.peak_lateral_n));
  RecordProperty("peg_offset_guided_m",
                 std::to_string(std::hypot(guided.peg_W.x(), guided.peg_W.y())));
  RecordProperty("peg_offset_free_m", std::to_string(std::hypot(free.peg_W.x(), free.peg_W.y())));
  RecordProperty("peg_z_guided_m", std::to_string(guided.peg_W.z()));
  RecordProperty("peg_z_free_m", std::to_string(free.peg_W.z()));
  // guided: in the hole, centred within the clearance, its foot (2 cm below its centre)
  // below the plate's top (z = 3 mm)
  EXPECT_LT(std::hypot(guided.peg_W.x(), guided.peg_W.y()), 0.5e-3) << guided.peg_W.transpose();
  EXPECT_LT(guided.peg_W.z() - 0.02, 0.003) << guided.peg_W.transpose();
  EXPECT_LE(guided.peg_W.z(), free.peg_W.z());  // the free one no deeper (it stays on the rim)
  EXPECT_LT(guided.mean_lateral_n, 0.5 * free.mean_lateral_n)
      << guided.mean_lateral_n << " vs " << free.mean_lateral_n;
  EXPECT_LT(guided.peak_lateral_n, free.peak_lateral_n);
}

}  // namespace
}  // namespace hapto::engine
