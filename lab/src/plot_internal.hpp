#pragma once
// plot_internal.hpp: the cairo drawing shared by line plots, bar charts and maps (plot*.cpp).
#include <cairo.h>

#include <functional>
#include <string>
#include <vector>

#include "hapto/lab/plot.hpp"

namespace hapto::lab::plot::detail {

struct Range {
  double lo = 0, hi = 1;
};

struct LegendEntry {
  std::string label;
  Rgb colour;
  bool dashed = false;
  bool swatch = false;  // a filled box (bars) instead of a line sample
};

// everything the shared frame needs: text, size, the data range shown (final, padded), the
// legend rows, and the polylines (data coordinates) the legend should avoid covering.
struct Chart {
  const char* who = "render_line_plot";  // prefix of error messages
  std::string title, x_label, y_label;
  int width = 800, height = 500, text_scale = 0;
  Range x, y;
  std::vector<LegendEntry> legend;
  std::vector<Series> avoid;
  bool categories = false;  // x ticks at 0, 1, ... labelled by category
  std::vector<std::string> category_names;
  bool translucent_grid = false;  // grid darkens what is under it (maps)
};

using Painter = std::function<void(cairo_t*, const PlotFrame&)>;

[[noreturn]] void bad(const char* who, const std::string& what);
void check_size(const char* who, int width, int height, int text_scale);
Range pad_range(const char* who, double lo, double hi);

PlotFrame layout(const Chart& c);

void set_colour(cairo_t* cr, Rgb c);
// clip to the inside of the plot frame
void clip_to_area(cairo_t* cr, const PlotFrame& f);
// the polylines of series, clipped to the frame (non-finite points break a line)
void draw_series(cairo_t* cr, const PlotFrame& f, const std::vector<Series>& series);

// background, cells (under the grid), grid, data (over the grid), frame, ticks, text, legend
Image render(const Chart& c, const PlotFrame& f, const Painter& under, const Painter& over);
// PNG at path, SVG at svg_path_for(path)
void write(const std::string& path, const Chart& c, const PlotFrame& f, const Painter& under,
           const Painter& over);

}  // namespace hapto::lab::plot::detail
