// palpation.hpp: `hapto palpate`, a force map of a soft organ that finds what is stiffer
// inside it.
//
//   PalpationDef def;
//   def.object = "liver";                       // a soft object of the scene
//   PalpationMap map = palpate(scene, def);     // InputError for a bad object or def
//   write_force_map_png(out + "/force_map.png", map, "liver");
//   write_force_map_csv(out + "/force_map.csv", map);
//
// The scene's simulated device (the delta), held by a scripted hand, presses a fingertip
// (a sphere proxy) into the object's upper surface at each point of an N x N grid over its
// footprint, to a constant depth along the surface normal, through the real haptic loop
// and the soft body's own steps, in virtual time. The force kept at a point is the mean
// normal force on the hand over the end of the hold, when the tissue has settled. A stiff
// inclusion under the surface pushes back harder above it: the stiffest point of the map
// lies over it (docs/soft.md, Palpation).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::lab {

struct PalpationDef {
  std::string object;              // the soft object scanned (by name)
  double depth_m = 0.005;          // indentation along the surface normal [m]
  int grid = 15;                   // N x N points, square cells over the footprint
  double proxy_radius_m = 0.006;   // the fingertip's sphere proxy [m]
  double min_normal_z = 0.5;       // the upper surface: the normal's z at least this
  bool refine = true;              // then the 8 points half a cell round the stiffest grid point
  double clearance_m = 0.004;      // the fingertip's gap above the surface between presses
  double travel_speed_m_s = 0.15;  // between points (up, across, down)
  double press_s = 0.12;           // from the gap down to the depth
  double hold_s = 0.18;            // held at the depth; the force is kept over its end
  double average_s = 0.04;         // the end of the hold averaged
  double lift_s = 0.04;            // back up to the gap
  double settle_s = 0.6;           // the tissue settles under gravity before the scan
  double hand_stiffness_n_per_m = 10000.0;  // the scripted hand's grip (stiff: it holds
  double hand_damping_n_s_per_m = 300.0;    // the depth against the tissue's push)
};

struct PalpationPoint {
  bool scanned = false;                                 // on the upper surface (else not pressed)
  Eigen::Vector3d surface_W = Eigen::Vector3d::Zero();  // where the grid line meets it
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // outward, unit
  double force_n = 0.0;     // the normal force on the hand, mean over the hold's end [N]
  double depth_m = 0.0;     // the fingertip's depth reached, along the normal [m]
  bool in_contact = false;  // throughout the averaging
};

struct PalpationMap {
  int grid = 0;
  double spacing_m = 0.0;                              // between grid points, x and y
  Eigen::Vector2d first_xy = Eigen::Vector2d::Zero();  // grid point (0, 0), world x, y
  std::vector<PalpationPoint> points;                  // points[iy * grid + ix]
  std::size_t scanned = 0;
  // the grid point of the largest force, and the point of the largest force of all the
  // presses (the grid's and, with refine, those round its stiffest point)
  Eigen::Vector3d stiffest_grid_point_W = Eigen::Vector3d::Zero();
  double max_grid_force_n = 0.0;
  std::vector<PalpationPoint> refined;  // the presses round it (none without refine)
  Eigen::Vector3d stiffest_point_W = Eigen::Vector3d::Zero();
  double max_force_n = 0.0;
  double depth_m = 0.0;                     // as asked
  double duration_s = 0.0;                  // the scan in virtual time (the settling too)
  double compute_s = 0.0;                   // what it took this machine (wall clock)
  std::vector<Eigen::Vector2d> outline_xy;  // the footprint's outline (convex hull)
  std::uint64_t soft_steps = 0, soft_faults = 0, haptic_faults = 0;

  double x(int ix) const { return first_xy.x() + ix * spacing_m; }
  double y(int iy) const { return first_xy.y() + iy * spacing_m; }
  const PalpationPoint& at(int ix, int iy) const { return points[iy * grid + ix]; }
};

// InputError naming the field for a def out of bounds, an object that is not a soft one
// of the scene, or a scene whose device is not simulated
void check(const PalpationDef& def, const engine::SceneModel& scene);
PalpationMap palpate(const engine::SceneModel& scene, const PalpationDef& def);

// the map as a colour map with a scale over the footprint's outline (PNG, an SVG beside
// it), and as CSV (one row per grid point); both written whole or not at all
void write_force_map_png(const std::string& path, const PalpationMap& map,
                         const std::string& object);
void write_force_map_csv(const std::string& path, const PalpationMap& map);

}  // namespace hapto::lab
