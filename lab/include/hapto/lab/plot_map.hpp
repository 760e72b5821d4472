#pragma once
// plot_map.hpp: a heat map of cells (a K-B stability map) with line plots drawn over it.
//
// The frame, ticks, legend and overlay lines are those of render_line_plot (plot.hpp); the
// cells fill the plot area under the grid, which darkens them slightly. Values map to a
// diverging colour scale: blue below zero (stable: the oscillation decays), white at zero,
// red above; or a sequential one (maps of a quantity >= 0: a force map) from pale yellow at
// zero to dark red at the limit. A scale (swatches of the colour bands, labelled with
// their values) can go in the legend.
#include <string>
#include <vector>

#include "hapto/lab/plot.hpp"

namespace hapto::lab::plot {

enum class MapColours { diverging, sequential };

struct MapDef {
  std::string title, x_label, y_label;
  int width = 900, height = 600;
  std::vector<double> x, y;     // cell centres, ascending and evenly spaced (>= 2 each)
  std::vector<double> value;    // value[iy * x.size() + ix]; NaN: left blank; +-inf saturate
  double value_limit = 0.0;     // colours saturate at +-limit; 0: the largest finite |value|
  double value_floor = 0.0;     // sequential colours start here (below it: as at it)
  std::vector<Series> overlay;  // lines over the cells (labelled ones get a legend row)
  MapColours colours = MapColours::diverging;
  int scale_bands = 0;     // > 0: the legend shows this many colour bands with their values
  std::string scale_unit;  // after the bands' values ("N")
};

// blue (-limit) .. white (0) .. red (+limit), with a square-root ramp so small values show
Rgb diverging_colour(double v, double limit);
// pale yellow (floor) .. orange .. dark red (limit), linear; below the floor as at it
Rgb sequential_colour(double v, double limit, double floor = 0.0);

// throws std::invalid_argument on bad input (sizes, fewer than two cells along an axis,
// uneven spacing), and whatever render_line_plot throws
Image render_map(const MapDef& def);
// PNG at path and SVG beside it, as write_line_plot_png
void write_map_png(const std::string& path, const MapDef& def);

}  // namespace hapto::lab::plot
