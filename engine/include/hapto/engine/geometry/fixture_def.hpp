// fixture_def.hpp: guidance virtual fixtures (scenes' fixtures:, evaluated by the haptic
// loop: engine/haptics/virtual_fixtures.hpp, docs/haptics.md "Virtual fixtures"). A
// forbidden region is not here: it is a shape of the haptic world like any object (the
// god-object proxy keeps the tool out of it), only neither drawn nor simulated.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace hapto::engine {

enum class GuideShape { line, polyline, plane };

// a spring of stiffness K pulling the tool onto the guide, with damping B across it only
// (motion along a line, or within a plane, is free): F = -K d - B v_across, where d runs
// from the guide's nearest point to the tool. Within range_m the spring rises as K d to
// range_m / 2 and falls back to 0 at range_m (continuous: the tool is let go gently); a
// range of 0 holds everywhere. |F| is clipped at max_force_n.
struct GuidanceDef {
  std::string name;
  GuideShape shape = GuideShape::line;
  // line: one point on it; polyline: its vertices (at least 2); plane: one point on it
  std::vector<Eigen::Vector3d> points_W{Eigen::Vector3d::Zero()};
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitZ();  // line: along it; plane: normal
  double stiffness_n_per_m = 0.0;                          // K
  double damping_n_s_per_m = 0.0;                          // B
  double range_m = 0.0;                                    // 0: everywhere
  double max_force_n = std::numeric_limits<double>::infinity();
};

}  // namespace hapto::engine
