#include "hapto/lab/plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string_view>

#include "font5x7.hpp"
#include "hapto/render/png_file.hpp"

namespace hapto::plot {
namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kInk{25, 25, 25};  // frame, ticks and text
constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kLegendEdge{150, 150, 150};
constexpr int kMinSize = 100, kMaxSize = 8000, kMaxTextScale = 8;
constexpr double kDashOn = 9.0, kDashOff = 6.0;  // dash pattern, pixels along the line
constexpr int kMaxTicks = 1000;                  // guard against degenerate steps

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument("render_line_plot: " + what);
}

bool finite(double x, double y) { return std::isfinite(x) && std::isfinite(y); }

// ---- pixels and text

void fill(Image& img, Box b, Rgb c) {
  b.left = std::max(b.left, 0);
  b.top = std::max(b.top, 0);
  b.right = std::min(b.right, img.width - 1);
  b.bottom = std::min(b.bottom, img.height - 1);
  for (int y = b.top; y <= b.bottom; ++y) {
    for (int x = b.left; x <= b.right; ++x) {
      const std::size_t i = (static_cast<std::size_t>(y) * img.width + x) * 3;
      img.rgb[i] = c.r;
      img.rgb[i + 1] = c.g;
      img.rgb[i + 2] = c.b;
    }
  }
}

Box intersect(const Box& a, const Box& b) {
  return {std::max(a.left, b.left), std::max(a.top, b.top), std::min(a.right, b.right),
          std::min(a.bottom, b.bottom)};
}

void outline(Image& img, const Box& b, Rgb c) {
  fill(img, {b.left, b.top, b.right, b.top}, c);
  fill(img, {b.left, b.bottom, b.right, b.bottom}, c);
  fill(img, {b.left, b.top, b.left, b.bottom}, c);
  fill(img, {b.right, b.top, b.right, b.bottom}, c);
}

int text_width(std::string_view s, int scale) {
  return s.empty() ? 0 : static_cast<int>(s.size()) * font::kCellWidth * scale - scale;
}

// draws s with its top-left corner at (x, y); pixels outside the image are dropped.
void draw_text(Image& img, int x, int y, std::string_view s, int scale, Rgb c) {
  for (const char ch : s) {
    const std::uint8_t* rows = font::glyph(ch);
    for (int r = 0; r < font::kGlyphHeight; ++r) {
      for (int col = 0; col < font::kGlyphWidth; ++col) {
        if ((rows[r] & (0x10 >> col)) == 0) continue;
        const int px = x + col * scale, py = y + r * scale;
        fill(img, {px, py, px + scale - 1, py + scale - 1}, c);
      }
    }
    x += font::kCellWidth * scale;
  }
}

// ---- lines

// colour and dash state carried along a polyline, so dashes continue across segments.
struct Pen {
  Rgb colour;
  bool dashed = false;
  double travelled = 0;  // pixels along the line so far
  bool ink() const { return !dashed || std::fmod(travelled, kDashOn + kDashOff) < kDashOn; }
};

// 2x2 brush: lines are 2 px wide and always cover the rounded point itself.
void stamp(Image& img, const Box& clip, int x, int y, Rgb c) {
  fill(img, intersect({x, y, x + 1, y + 1}, clip), c);
}

// bresenham from (x0, y0) to (x1, y1), both ends included.
void draw_segment(Image& img, const Box& clip, int x0, int y0, int x1, int y1, Pen& pen) {
  const int dx = std::abs(x1 - x0), dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1, sy = y0 < y1 ? 1 : -1;
  int err = dx + dy;
  for (;;) {
    if (pen.ink()) stamp(img, clip, x0, y0, pen.colour);
    if (x0 == x1 && y0 == y1) break;
    const int e2 = 2 * err;
    int moved = 0;
    if (e2 >= dy) {
      err += dy;
      x0 += sx;
      ++moved;
    }
    if (e2 <= dx) {
      err += dx;
      y0 += sy;
      ++moved;
    }
    pen.travelled += moved == 2 ? std::numbers::sqrt2 : 1.0;
  }
}

struct Pt {
  int x, y;
};

Pt pixel(const PlotFrame& f, double x, double y) {
  const PixelPos p = f.to_pixel(x, y);
  return {static_cast<int>(std::lround(p.x)), static_cast<int>(std::lround(p.y))};
}

// non-finite points end a run of the polyline; a point alone in its run becomes a dot.
void draw_series(Image& img, const PlotFrame& f, const Series& s) {
  const Box clip{f.area.left + 1, f.area.top + 1, f.area.right - 1, f.area.bottom - 1};
  Pen pen{s.colour, s.dashed};
  const std::size_t n = s.x.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!finite(s.x[i], s.y[i])) continue;
    const Pt p = pixel(f, s.x[i], s.y[i]);
    const bool prev = i > 0 && finite(s.x[i - 1], s.y[i - 1]);
    const bool next = i + 1 < n && finite(s.x[i + 1], s.y[i + 1]);
    if (next) {
      const Pt q = pixel(f, s.x[i + 1], s.y[i + 1]);
      draw_segment(img, clip, p.x, p.y, q.x, q.y, pen);
    } else {
      if (!prev) fill(img, intersect({p.x - 1, p.y - 1, p.x + 1, p.y + 1}, clip), s.colour);
      pen.travelled = 0;
    }
  }
}

// ---- layout

struct Range {
  double lo, hi;
};

// pads [lo, hi] by 5% of its width on each side; a zero-width range is widened symmetrically.
Range pad_range(double lo, double hi) {
  const double mid = lo / 2 + hi / 2;
  double half = hi / 2 - lo / 2;
  if (half <= std::abs(mid) * 1e-12) {
    half = mid != 0 ? std::abs(mid) * 0.1 : 1.0;
  } else {
    half *= 1.1;
  }
  const Range r{mid - half, mid + half};
  if (!std::isfinite(r.hi - r.lo)) bad("data range too large to plot");
  return r;
}

struct Axis {
  double step = 1;
  std::vector<double> ticks;
  std::vector<std::string> labels;
  int label_width = 0;  // widest label, pixels
};

Axis make_axis(Range r, int target, int scale) {
  Axis a;
  a.step = nice_step((r.hi - r.lo) / std::max(target, 3));
  a.ticks = nice_ticks(r.lo, r.hi, a.step);
  for (const double t : a.ticks) {
    a.labels.push_back(format_tick(t, a.step));
    a.label_width = std::max(a.label_width, text_width(a.labels.back(), scale));
  }
  return a;
}

int auto_text_scale(int width, int height) {
  return std::clamp(std::min(width / 800, height / 500), 1, kMaxTextScale);
}

struct LegendGeom {
  int pad, sample, row;  // inner padding, width of the line sample, row pitch
};

LegendGeom legend_geom(int s) { return {4 * s, 24 * s, font::kCellHeight * s + 3 * s}; }

// counts line samples (every few pixels) that each candidate box would hide.
std::array<int, 4> hidden_samples(const PlotDef& def, const PlotFrame& f,
                                  const std::array<Box, 4>& boxes) {
  std::array<int, 4> hits{};
  const auto count = [&](double x, double y) {
    const int px = static_cast<int>(std::lround(x)), py = static_cast<int>(std::lround(y));
    for (std::size_t b = 0; b < boxes.size(); ++b) hits[b] += boxes[b].contains(px, py);
  };
  for (const Series& s : def.series) {
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!finite(s.x[i], s.y[i])) continue;
      const PixelPos p = f.to_pixel(s.x[i], s.y[i]);
      count(p.x, p.y);
      if (i + 1 >= s.x.size() || !finite(s.x[i + 1], s.y[i + 1])) continue;
      const PixelPos q = f.to_pixel(s.x[i + 1], s.y[i + 1]);
      const int steps = static_cast<int>(std::hypot(q.x - p.x, q.y - p.y) / 4);
      for (int k = 1; k <= steps; ++k) {
        const double t = static_cast<double>(k) / (steps + 1);
        count(p.x + (q.x - p.x) * t, p.y + (q.y - p.y) * t);
      }
    }
  }
  return hits;
}

// legend in the plot corner that hides the least data (top-right on ties).
Box place_legend(const PlotDef& def, const PlotFrame& f) {
  const int s = f.text_scale;
  const LegendGeom g = legend_geom(s);
  int rows = 0, label_width = 0;
  for (const Series& ser : def.series) {
    if (ser.label.empty()) continue;
    ++rows;
    label_width = std::max(label_width, text_width(ser.label, s));
  }
  if (rows == 0) return {};
  const int w = 4 * g.pad + g.sample + label_width, h = 2 * g.pad + rows * g.row - 4 * s;
  const int inset = 2 * g.pad;
  const int l = f.area.left + inset, r = f.area.right - inset - w + 1;
  const int t = f.area.top + inset, b = f.area.bottom - inset - h + 1;
  const std::array<Box, 4> boxes{Box{r, t, r + w - 1, t + h - 1}, Box{l, t, l + w - 1, t + h - 1},
                                 Box{r, b, r + w - 1, b + h - 1}, Box{l, b, l + w - 1, b + h - 1}};
  const std::array<int, 4> hits = hidden_samples(def, f, boxes);
  return boxes[std::min_element(hits.begin(), hits.end()) - hits.begin()];
}

void draw_legend(Image& img, const PlotDef& def, const PlotFrame& f) {
  if (f.legend.empty()) return;
  const int s = f.text_scale;
  const LegendGeom g = legend_geom(s);
  fill(img, f.legend, kWhite);
  outline(img, f.legend, kLegendEdge);
  const int x = f.legend.left + g.pad;
  int y = f.legend.top + g.pad;
  for (const Series& ser : def.series) {
    if (ser.label.empty()) continue;
    const int mid = y + (font::kGlyphHeight * s) / 2 - 1;
    Pen pen{ser.colour, ser.dashed};
    draw_segment(img, f.legend, x, mid, x + g.sample - 1, mid, pen);
    draw_text(img, x + g.sample + 2 * g.pad, y, ser.label, s, kInk);
    y += g.row;
  }
}

}  // namespace

PixelPos PlotFrame::to_pixel(double x, double y) const {
  const double fx = (x - x_min) / (x_max - x_min), fy = (y - y_min) / (y_max - y_min);
  return {area.left + fx * (area.right - area.left), area.bottom - fy * (area.bottom - area.top)};
}

double nice_step(double raw) {
  if (!(raw > 0) || !std::isfinite(raw)) return 1.0;
  const double base = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / base, eps = 1e-9;
  return (f <= 1 + eps ? 1 : f <= 2 + eps ? 2 : f <= 5 + eps ? 5 : 10) * base;
}

std::vector<double> nice_ticks(double lo, double hi, double step) {
  std::vector<double> out;
  if (!(step > 0) || !std::isfinite(lo) || !std::isfinite(hi) || !(lo <= hi)) return out;
  const double first = std::ceil(lo / step - 1e-9), last = std::floor(hi / step + 1e-9);
  if (!(last - first < kMaxTicks)) return out;
  for (int k = 0; k <= static_cast<int>(last - first); ++k) {
    const double v = (first + k) * step;
    out.push_back(std::abs(v) < step * 1e-9 ? 0.0 : v);  // no "-0"
  }
  return out;
}

std::string format_tick(double value, double step) {
  if (!(step > 0) || !std::isfinite(step)) step = 1;
  if (std::abs(value) < step * 1e-9) value = 0;
  // fixed notation with as many decimals as the step needs, %g style for extreme magnitudes
  const int k = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const double mag = std::max(std::abs(value), step);
  char buf[64];
  if (k >= -4 && mag < 1e6) {
    std::snprintf(buf, sizeof buf, "%.*f", std::max(0, -k), value);
  } else {
    const int e = static_cast<int>(std::floor(std::log10(mag) + 1e-9));
    std::snprintf(buf, sizeof buf, "%.*g", std::clamp(e - k + 1, 1, 15), value);
  }
  return buf;
}

PlotFrame layout_plot(const PlotDef& def) {
  // input checks
  if (def.width < kMinSize || def.width > kMaxSize || def.height < kMinSize ||
      def.height > kMaxSize) {
    bad("width and height must be in [100, 8000], got " + std::to_string(def.width) + "x" +
        std::to_string(def.height));
  }
  if (def.text_scale < 0 || def.text_scale > kMaxTextScale) {
    bad("text_scale must be in [0, 8], got " + std::to_string(def.text_scale));
  }
  if (def.series.empty()) bad("no series to plot");
  double x_lo = std::numeric_limits<double>::infinity(), x_hi = -x_lo, y_lo = x_lo, y_hi = -x_lo;
  for (std::size_t i = 0; i < def.series.size(); ++i) {
    const Series& s = def.series[i];
    if (s.x.size() != s.y.size()) {
      bad("series " + std::to_string(i) + " '" + s.label + "' has " + std::to_string(s.x.size()) +
          " x values but " + std::to_string(s.y.size()) + " y values");
    }
    for (std::size_t j = 0; j < s.x.size(); ++j) {
      if (!finite(s.x[j], s.y[j])) continue;
      x_lo = std::min(x_lo, s.x[j]);
      x_hi = std::max(x_hi, s.x[j]);
      y_lo = std::min(y_lo, s.y[j]);
      y_hi = std::max(y_hi, s.y[j]);
    }
  }
  if (x_lo > x_hi) bad("no finite data points in any series");

  PlotFrame f;
  const Range xr = pad_range(x_lo, x_hi), yr = pad_range(y_lo, y_hi);
  f.x_min = xr.lo;
  f.x_max = xr.hi;
  f.y_min = yr.lo;
  f.y_max = yr.hi;
  const int s = def.text_scale > 0 ? def.text_scale : auto_text_scale(def.width, def.height);
  f.text_scale = s;
  const int ch = font::kCellHeight * s, cw = font::kCellWidth * s, pad = 6 * s, tick = 4 * s;

  // from the top: title band (one size larger), horizontal y label, plot area
  int y = pad;
  if (!def.title.empty()) y += font::kCellHeight * (s + 1) + pad;
  f.title_bottom = y;
  if (!def.y_label.empty()) y += ch + pad / 2;
  f.area.top = y + ch / 2;
  // from the bottom: tick marks, tick labels, x label
  f.area.bottom =
      def.height - 1 - pad - tick - pad / 2 - ch - (def.x_label.empty() ? 0 : pad / 2 + ch);

  // y tick labels set the left margin; x ticks are thinned until their labels fit
  const Axis ya = make_axis(yr, (f.area.bottom - f.area.top) / (5 * ch), s);
  f.area.left = pad + ya.label_width + pad / 2 + tick;
  const int plot_w = def.width - 1 - 2 * pad - f.area.left;
  Axis xa;
  for (int target = plot_w / (8 * cw);; --target) {
    xa = make_axis(xr, target, s);
    const double spacing = plot_w * xa.step / (xr.hi - xr.lo);
    if (target <= 3 || spacing >= xa.label_width + 2 * cw) break;
  }
  f.area.right = def.width - 1 - std::max(2 * pad, xa.label_width / 2 + pad);
  if (f.area.right - f.area.left < 10 || f.area.bottom - f.area.top < 10) {
    bad("image too small for its text; increase width/height or lower text_scale");
  }
  f.x_ticks = std::move(xa.ticks);
  f.x_tick_labels = std::move(xa.labels);
  f.y_ticks = ya.ticks;
  f.y_tick_labels = ya.labels;
  f.legend = place_legend(def, f);
  return f;
}

Image render_line_plot(const PlotDef& def) {
  const PlotFrame f = layout_plot(def);
  const int s = f.text_scale, ch = font::kCellHeight * s, pad = 6 * s, tick = 4 * s;
  Image img{def.width, def.height,
            std::vector<std::uint8_t>(static_cast<std::size_t>(def.width) * def.height * 3, 255)};
  const Box& a = f.area;

  // grid, then the data on top of it
  for (const double t : f.x_ticks) {
    const int px = pixel(f, t, f.y_min).x;
    fill(img, {px, a.top + 1, px, a.bottom - 1}, kGrid);
  }
  for (const double t : f.y_ticks) {
    const int py = pixel(f, f.x_min, t).y;
    fill(img, {a.left + 1, py, a.right - 1, py}, kGrid);
  }
  for (const Series& ser : def.series) draw_series(img, f, ser);

  // frame, tick marks and tick labels
  outline(img, a, kInk);
  for (std::size_t i = 0; i < f.x_ticks.size(); ++i) {
    const int px = pixel(f, f.x_ticks[i], f.y_min).x;
    fill(img, {px, a.bottom + 1, px, a.bottom + tick}, kInk);
    const std::string& label = f.x_tick_labels[i];
    draw_text(img, px - text_width(label, s) / 2, a.bottom + tick + pad / 2, label, s, kInk);
  }
  for (std::size_t i = 0; i < f.y_ticks.size(); ++i) {
    const int py = pixel(f, f.x_min, f.y_ticks[i]).y;
    fill(img, {a.left - tick, py, a.left - 1, py}, kInk);
    const std::string& label = f.y_tick_labels[i];
    draw_text(img, a.left - tick - pad / 2 - text_width(label, s),
              py - (font::kGlyphHeight * s) / 2, label, s, kInk);
  }

  // title (larger when it fits), y label above the axis, x label under the tick labels
  const int title_scale = text_width(def.title, s + 1) <= def.width - 2 * pad ? s + 1 : s;
  draw_text(img, std::max(pad, (def.width - text_width(def.title, title_scale)) / 2), pad,
            def.title, title_scale, kInk);
  draw_text(img, pad, f.title_bottom, def.y_label, s, kInk);
  draw_text(img, (a.left + a.right - text_width(def.x_label, s)) / 2,
            a.bottom + tick + pad / 2 + ch + pad / 2, def.x_label, s, kInk);

  draw_legend(img, def, f);
  return img;
}

void write_line_plot_png(const std::string& path, const PlotDef& def) {
  write_png(path, render_line_plot(def));
}

}  // namespace hapto::plot
