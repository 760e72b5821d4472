// plot_map.cpp: cells under a line plot's frame.
#include "hapto/lab/plot_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "hapto/render/png_file.hpp"

namespace hapto::plot {

namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kGrid{225, 225, 225};

[[noreturn]] void bad(const std::string& what) {
  throw std::invalid_argument("render_map: " + what);
}

double step_of(const std::vector<double>& v, const char* name) {
  if (v.size() < 2) bad(std::string(name) + " needs at least two cells");
  const double s = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
  if (!(s > 0.0) || !std::isfinite(s)) bad(std::string(name) + " must be ascending and finite");
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (std::abs(v[i] - v[i - 1] - s) > 1e-6 * s) bad(std::string(name) + " must be evenly spaced");
  }
  return s;
}

std::uint8_t mix(double a, double b, double t) {
  return static_cast<std::uint8_t>(std::lround(a + (b - a) * t));
}

}  // namespace

Rgb diverging_colour(double v, double limit) {
  if (std::isnan(v)) return kWhite;
  const double t = std::sqrt(std::min(1.0, std::abs(v) / std::max(limit, 1e-300)));
  // towards a strong blue (33, 102, 172) or red (178, 24, 43)
  return v < 0.0 ? Rgb{mix(255, 33, t), mix(255, 102, t), mix(255, 172, t)}
                 : Rgb{mix(255, 178, t), mix(255, 24, t), mix(255, 43, t)};
}

Image render_map(const MapDef& def) {
  const double dx = step_of(def.x, "x"), dy = step_of(def.y, "y");
  if (def.value.size() != def.x.size() * def.y.size()) {
    bad("value has " + std::to_string(def.value.size()) + " cells, expected " +
        std::to_string(def.x.size() * def.y.size()));
  }
  double limit = def.value_limit;
  if (!(limit > 0.0)) {
    limit = 0.0;
    for (const double v : def.value)
      if (std::isfinite(v)) limit = std::max(limit, std::abs(v));
    if (!(limit > 0.0)) limit = 1.0;
  }
  // the frame spans the cells: two unlabelled white corner points (painted over below)
  PlotDef p;
  p.title = def.title;
  p.x_label = def.x_label;
  p.y_label = def.y_label;
  p.width = def.width;
  p.height = def.height;
  const double x0 = def.x.front() - 0.5 * dx, x1 = def.x.back() + 0.5 * dx;
  const double y0 = def.y.front() - 0.5 * dy, y1 = def.y.back() + 0.5 * dy;
  p.series.push_back(Series{"", {x0}, {y0}, kWhite, false});
  p.series.push_back(Series{"", {x1}, {y1}, kWhite, false});
  for (const Series& s : def.overlay) p.series.push_back(s);
  const PlotFrame f = layout_plot(p);
  Image img = render_line_plot(p);

  // cells fill what is still background (white or grid) inside the frame, legend excepted
  const Box& a = f.area;
  for (int py = a.top + 1; py < a.bottom; ++py) {
    for (int px = a.left + 1; px < a.right; ++px) {
      if (f.legend.contains(px, py)) continue;
      const std::size_t i = (static_cast<std::size_t>(py) * img.width + px) * 3;
      const Rgb c{img.rgb[i], img.rgb[i + 1], img.rgb[i + 2]};
      const bool grid = c == kGrid;
      if (!(c == kWhite) && !grid) continue;
      const double x = f.x_min + (px - a.left) * (f.x_max - f.x_min) / (a.right - a.left);
      const double y = f.y_min + (a.bottom - py) * (f.y_max - f.y_min) / (a.bottom - a.top);
      const long ix = std::lround(std::floor((x - x0) / dx)),
                 iy = std::lround(std::floor((y - y0) / dy));
      if (ix < 0 || iy < 0 || ix >= static_cast<long>(def.x.size()) ||
          iy >= static_cast<long>(def.y.size()))
        continue;
      Rgb cell = diverging_colour(
          def.value[static_cast<std::size_t>(iy) * def.x.size() + static_cast<std::size_t>(ix)],
          limit);
      if (grid) cell = Rgb{mix(cell.r, 0, 0.12), mix(cell.g, 0, 0.12), mix(cell.b, 0, 0.12)};
      img.rgb[i] = cell.r;
      img.rgb[i + 1] = cell.g;
      img.rgb[i + 2] = cell.b;
    }
  }
  return img;
}

void write_map_png(const std::string& path, const MapDef& def) {
  image::write_png(path, render_map(def));
}

}  // namespace hapto::plot
