// touch_probe.hpp: `hapto touch`, a check anyone can run that a mesh feels right.
//
// The mesh approximates a sphere of radius R centred at the origin. A scripted device
// presses D into it along -z from above, then slides around it at constant depth; each
// tick runs the proxy, the contact force and the device torque (J^T F + G). The force
// is compared with K times the device's distance to the facets (K (D - sag), the sag
// being how far the facet under the device lies inside the true sphere), plus K r for a
// sphere proxy of radius r, whose centre rests r off the surface.
#pragma once

#include <cstddef>

#include "hapto/engine/geometry/triangle_mesh.hpp"

namespace hapto::lab {

struct TouchDef {
  double sphere_radius = 0.05;  // R [m]
  double depth = 0.002;         // D [m]
  double stiffness = 1000.0;    // K [N/m]
  double proxy_radius = 0.0;    // 0: point proxy; > 0: sphere proxy [m]
  int ticks = 10000;            // sliding ticks at 1 kHz
  double speed_m_per_s = 0.1;   // sliding speed
  int press_ticks = 200;        // ticks to press in from 5 mm above
};

struct TouchResult {
  std::size_t triangles = 0;
  double bvh_build_ms = 0.0;
  double force_mean_n = 0.0;
  double force_rel_error_max = 0.0;
  long contact_lost_ticks = 0;
  double tick_us_p50 = 0.0, tick_us_p99 = 0.0, tick_us_max = 0.0;
};

TouchResult run_touch_probe(const engine::TriangleMesh& mesh, const TouchDef& def);

}  // namespace hapto::lab
