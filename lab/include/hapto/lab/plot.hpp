#pragma once
// small png line-plot renderer for the hapto command-line reports.
#include <cstdint>
#include <string>
#include <vector>

#include "hapto/render/image.hpp"

namespace hapto::plot {

using Rgb = hapto::image::Rgb;
using Image = hapto::image::Image;

struct Series {
  std::string label;         // shown in the legend (series with no label are left out)
  std::vector<double> x, y;  // same length; x need not be monotonic (hysteresis loops)
  Rgb colour{0, 0, 0};
  bool dashed = false;
};

struct PlotDef {
  std::string title, x_label, y_label;
  int width = 800, height = 500;  // pixels, each in [100, 8000]
  std::vector<Series> series;
  int text_scale = 0;  // font magnification in [1, 8]; 0 picks one from the image size
};

// inclusive pixel rectangle.
struct Box {
  int left = 0, top = 0, right = -1, bottom = -1;
  bool empty() const { return right < left || bottom < top; }
  bool contains(int x, int y) const { return x >= left && x <= right && y >= top && y <= bottom; }
};

struct PixelPos {
  double x = 0, y = 0;
};

// where everything goes; render_line_plot draws exactly this layout, so tests and callers
// can locate data points in the image.
struct PlotFrame {
  Box area;              // plot frame (the frame lines are on its border)
  Box legend;            // legend box, empty when no series has a label
  int title_bottom = 0;  // first row below the title band
  int text_scale = 1;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // padded data range shown
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::string> x_tick_labels, y_tick_labels;

  // data coordinates to pixel centres (y grows downwards); a line through a point covers
  // at least pixel (round(x), round(y)).
  PixelPos to_pixel(double x, double y) const;
};

// validates def and computes the layout; throws std::invalid_argument like render_line_plot.
PlotFrame layout_plot(const PlotDef& def);

// throws std::invalid_argument on bad input: x/y size mismatch, width or height outside
// [100, 8000], no series, no finite point at all, text_scale outside [0, 8], or text too
// large for the image. characters outside printable ascii are drawn as '?'.
Image render_line_plot(const PlotDef& def);

// renders def and writes it atomically to path (see write_png in hapto/render/png_file.hpp).
void write_line_plot_png(const std::string& path, const PlotDef& def);

// tick helpers, exposed for tests: the smallest 1, 2 or 5 x 10^k step >= raw, the multiples
// of step inside [lo, hi], and a short label for a tick value ("-0.25", "1e-05").
double nice_step(double raw);
std::vector<double> nice_ticks(double lo, double hi, double step);
std::string format_tick(double value, double step);

}  // namespace hapto::plot
