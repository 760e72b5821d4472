// virtual_fixtures.hpp: the force of a guidance fixture (fixture_def.hpp) on the tool.
// Pure functions, noexcept and allocation-free: they run in the haptic tick.
#pragma once

#include <Eigen/Core>

#include "hapto/engine/geometry/fixture_def.hpp"

namespace hapto::engine {

// the guide's point nearest p_W, and the unit direction along it there (line and
// polyline) or its unit normal (plane)
struct GuideNearest {
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();
};
GuideNearest nearest_on_guide(const GuidanceDef& guide, const Eigen::Vector3d& p_W) noexcept;

// the spring's magnitude at distance d from the guide [N] (its range profile, unclipped)
double guidance_spring_n(const GuidanceDef& guide, double distance_m) noexcept;

// -K d - B v_across on a tool at p_W moving at v_W, clipped at max_force_n [N]
Eigen::Vector3d guidance_force(const GuidanceDef& guide, const Eigen::Vector3d& p_W,
                               const Eigen::Vector3d& v_W) noexcept;

}  // namespace hapto::engine
