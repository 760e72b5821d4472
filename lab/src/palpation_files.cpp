// palpation_files.cpp: a palpation's force map as a picture and as a table (palpation.hpp).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "hapto/core/output_files.hpp"
#include "hapto/lab/palpation.hpp"
#include "hapto/lab/plot_map.hpp"

namespace hapto::lab {

void write_force_map_png(const std::string& path, const PalpationMap& map,
                         const std::string& object) {
  plot::MapDef def;
  char title[160];
  std::snprintf(title, sizeof title, "%s: force at %.1f mm deep, %d x %d grid (%.1f mm)",
                object.c_str(), 1e3 * map.depth_m, map.grid, map.grid, 1e3 * map.spacing_m);
  def.title = title;
  def.x_label = "x [mm]";
  def.y_label = "y [mm]";
  def.width = 900;
  def.height = 760;
  for (int i = 0; i < map.grid; ++i) {
    def.x.push_back(1e3 * map.x(i));
    def.y.push_back(1e3 * map.y(i));
  }
  for (const PalpationPoint& pt : map.points) {
    def.value.push_back(pt.scanned ? pt.force_n : std::numeric_limits<double>::quiet_NaN());
  }
  def.colours = plot::MapColours::sequential;
  def.scale_bands = 6;
  def.scale_unit = "N";
  // the scale spans the forces pressed, the softest pale, the stiffest dark
  double softest = map.max_grid_force_n;
  for (const PalpationPoint& pt : map.points)
    if (pt.scanned) softest = std::min(softest, pt.force_n);
  def.value_limit = map.max_grid_force_n > 0.0 ? map.max_grid_force_n : 1.0;
  def.value_floor = std::clamp(softest, 0.0, 0.95 * def.value_limit);
  // the outline, and a ring round the stiffest point
  plot::Series outline{"outline", {}, {}, {40, 40, 40}, false};
  for (const Eigen::Vector2d& p : map.outline_xy) {
    outline.x.push_back(1e3 * p.x());
    outline.y.push_back(1e3 * p.y());
  }
  plot::Series ring{"stiffest point", {}, {}, {20, 90, 200}, false};
  const double r = 0.35 * 1e3 * map.spacing_m;
  for (int k = 0; k <= 48; ++k) {
    const double a = 2.0 * M_PI * k / 48.0;
    ring.x.push_back(1e3 * map.stiffest_point_W.x() + r * std::cos(a));
    ring.y.push_back(1e3 * map.stiffest_point_W.y() + r * std::sin(a));
  }
  def.overlay = {outline, ring};
  plot::write_map_png(path, def);
}

void write_force_map_csv(const std::string& path, const PalpationMap& map) {
  std::string text = "ix,iy,x_m,y_m,z_m,on_upper_surface,force_n,depth_m,in_contact\n";
  char row[256];
  for (int iy = 0; iy < map.grid; ++iy) {
    for (int ix = 0; ix < map.grid; ++ix) {
      const PalpationPoint& pt = map.at(ix, iy);
      std::snprintf(row, sizeof row, "%d,%d,%.6f,%.6f,%.6f,%d,%.6f,%.6f,%d\n", ix, iy, map.x(ix),
                    map.y(iy), pt.scanned ? pt.surface_W.z() : std::nan(""), pt.scanned ? 1 : 0,
                    pt.force_n, pt.depth_m, pt.in_contact ? 1 : 0);
      text += row;
    }
  }
  write_file_atomic(path, text);
}

}  // namespace hapto::lab
