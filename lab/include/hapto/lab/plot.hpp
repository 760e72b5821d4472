#pragma once
// plot.hpp: line plots and bar charts for the hapto reports, drawn with cairo (anti-aliased
// lines, real text) and written as a PNG with an SVG of the same plot beside it.
#include <cstdint>
#include <string>
#include <vector>

#include "hapto/core/image.hpp"

namespace hapto::lab::plot {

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
  int text_scale = 0;  // text magnification in [1, 8]; 0 picks one from the image size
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

// where everything goes; the renderers draw exactly this layout, so tests and callers can
// locate data points in the image.
struct PlotFrame {
  Box area;              // plot frame (the frame lines are on its border)
  Box legend;            // legend box, empty when no series has a label
  int title_bottom = 0;  // first row below the title band
  int text_scale = 1;
  double x_min = 0, x_max = 1, y_min = 0, y_max = 1;  // padded data range shown
  std::vector<double> x_ticks, y_ticks;
  std::vector<std::string> x_tick_labels, y_tick_labels;

  // data coordinates to pixel centres (y grows downwards); a line through a point covers
  // pixel (round(x), round(y)).
  PixelPos to_pixel(double x, double y) const;
};

// validates def and computes the layout; throws std::invalid_argument like render_line_plot.
PlotFrame layout_plot(const PlotDef& def);

// throws std::invalid_argument on bad input: x/y size mismatch, width or height outside
// [100, 8000], no series, no finite point at all, text_scale outside [0, 8], or text too
// large for the image. Non-finite points break a line; a point alone is drawn as a dot.
Image render_line_plot(const PlotDef& def);

// writes def to path (a PNG) and to path with the extension .svg (the same plot, vector),
// each atomically (see write_png in hapto/core/png_file.hpp): a failed write throws
// std::runtime_error naming the file and leaves any existing file there intact.
void write_line_plot_png(const std::string& path, const PlotDef& def);

// ---- bar charts: one group of bars per category, one bar per series in each group, each
// bar with an error bar (whiskers at value - error and value + error).

struct BarSeries {
  std::string label;          // legend row (left out when empty)
  std::vector<double> value;  // one per group, finite
  std::vector<double> error;  // one per group, finite and >= 0 (empty: no error bars)
  Rgb colour{0, 0, 0};
};

struct BarChartDef {
  std::string title, x_label, y_label;
  int width = 800, height = 500;
  std::vector<std::string> groups;  // category names, the x tick labels
  std::vector<BarSeries> series;
  int text_scale = 0;
};

// group g is centred on x = g; its bars share 80 % of the unit width.
struct BarSlot {
  double x_left = 0, x_right = 0;  // data x of the bar's sides
};
BarSlot bar_slot(const BarChartDef& def, std::size_t group, std::size_t series);

// throws std::invalid_argument naming the series and group for a NaN or infinite value or
// error, a negative error, sizes that do not match the groups, no groups or no series.
PlotFrame layout_bar_chart(const BarChartDef& def);
Image render_bar_chart(const BarChartDef& def);
// PNG at path and SVG beside it, as write_line_plot_png.
void write_bar_chart_png(const std::string& path, const BarChartDef& def);

// path with its extension replaced by .svg ("a/fig11.png" -> "a/fig11.svg")
std::string svg_path_for(const std::string& png_path);

// tick helpers, exposed for tests: the smallest 1, 2 or 5 x 10^k step >= raw, the multiples
// of step inside [lo, hi], and a short label for a tick value ("-0.25", "1e-05").
double nice_step(double raw);
std::vector<double> nice_ticks(double lo, double hi, double step);
std::string format_tick(double value, double step);

}  // namespace hapto::lab::plot
