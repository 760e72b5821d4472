// plot_map.cpp: cells under a line plot's frame.
#include "hapto/lab/plot_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "plot_internal.hpp"

namespace hapto::lab::plot {

namespace {

constexpr Rgb kWhite{255, 255, 255};
constexpr const char* kWho = "render_map";

double step_of(const std::vector<double>& v, const char* name) {
  if (v.size() < 2) detail::bad(kWho, std::string(name) + " needs at least two cells");
  const double s = (v.back() - v.front()) / static_cast<double>(v.size() - 1);
  if (!(s > 0.0) || !std::isfinite(s)) {
    detail::bad(kWho, std::string(name) + " must be ascending and finite");
  }
  for (std::size_t i = 1; i < v.size(); ++i) {
    if (std::abs(v[i] - v[i - 1] - s) > 1e-6 * s) {
      detail::bad(kWho, std::string(name) + " must be evenly spaced");
    }
  }
  return s;
}

std::uint8_t mix(double a, double b, double t) {
  return static_cast<std::uint8_t>(std::lround(a + (b - a) * t));
}

double value_limit(const MapDef& def) {
  if (def.value_limit > 0.0) return def.value_limit;
  double limit = 0.0;
  for (const double v : def.value)
    if (std::isfinite(v)) limit = std::max(limit, std::abs(v));
  return limit > 0.0 ? limit : 1.0;
}

Rgb colour_of(const MapDef& def, double v, double limit) {
  return def.colours == MapColours::sequential ? sequential_colour(v, limit, def.value_floor)
                                               : diverging_colour(v, limit);
}

std::string band_value(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// the colour bands, highest first, each swatch in its middle's colour
void add_scale(const MapDef& def, std::vector<detail::LegendEntry>& legend) {
  if (def.scale_bands <= 0) return;
  const double limit = value_limit(def);
  const double lo = def.colours == MapColours::sequential ? def.value_floor : -limit;
  const double band = (limit - lo) / def.scale_bands;
  for (int k = def.scale_bands - 1; k >= 0; --k) {
    const double a = lo + k * band, b = a + band;
    legend.push_back({band_value(a) + " - " + band_value(b) + " " + def.scale_unit,
                      colour_of(def, 0.5 * (a + b), limit), false, true});
  }
}

struct MapChart {
  detail::Chart chart;
  double dx = 1, dy = 1;
};

MapChart map_chart(const MapDef& def) {
  MapChart m;
  m.dx = step_of(def.x, "x");
  m.dy = step_of(def.y, "y");
  if (def.value.size() != def.x.size() * def.y.size()) {
    detail::bad(kWho, "value has " + std::to_string(def.value.size()) + " cells, expected " +
                          std::to_string(def.x.size() * def.y.size()));
  }
  detail::check_size(kWho, def.width, def.height, 0);
  for (std::size_t i = 0; i < def.overlay.size(); ++i) {
    const Series& s = def.overlay[i];
    if (s.x.size() != s.y.size()) {
      detail::bad(kWho, "overlay " + std::to_string(i) + " '" + s.label + "' has " +
                            std::to_string(s.x.size()) + " x values but " +
                            std::to_string(s.y.size()) + " y values");
    }
  }
  detail::Chart& c = m.chart;
  c.who = kWho;
  c.title = def.title;
  c.x_label = def.x_label;
  c.y_label = def.y_label;
  c.width = def.width;
  c.height = def.height;
  // the frame spans the cells exactly
  c.x = {def.x.front() - 0.5 * m.dx, def.x.back() + 0.5 * m.dx};
  c.y = {def.y.front() - 0.5 * m.dy, def.y.back() + 0.5 * m.dy};
  for (const Series& s : def.overlay) c.legend.push_back({s.label, s.colour, s.dashed, false});
  add_scale(def, c.legend);
  c.avoid = def.overlay;
  c.translucent_grid = true;
  return m;
}

detail::Painter cell_painter(const MapDef& def) {
  return [&def](cairo_t* cr, const PlotFrame& f) {
    const double limit = value_limit(def);
    // cells edge to edge, without anti-aliased seams between them
    cairo_set_antialias(cr, CAIRO_ANTIALIAS_NONE);
    for (std::size_t iy = 0; iy < def.y.size(); ++iy) {
      for (std::size_t ix = 0; ix < def.x.size(); ++ix) {
        const double v = def.value[iy * def.x.size() + ix];
        if (std::isnan(v)) continue;
        const double hx = (f.x_max - f.x_min) / (2.0 * def.x.size());
        const double hy = (f.y_max - f.y_min) / (2.0 * def.y.size());
        const PixelPos a = f.to_pixel(def.x[ix] - hx, def.y[iy] + hy);
        const PixelPos b = f.to_pixel(def.x[ix] + hx, def.y[iy] - hy);
        cairo_rectangle(cr, a.x + 0.5, a.y + 0.5, b.x - a.x, b.y - a.y);
        detail::set_colour(cr, colour_of(def, v, limit));
        cairo_fill(cr);
      }
    }
  };
}

detail::Painter overlay_painter(const MapDef& def) {
  return [&def](cairo_t* cr, const PlotFrame& f) { detail::draw_series(cr, f, def.overlay); };
}

}  // namespace

Rgb diverging_colour(double v, double limit) {
  if (std::isnan(v)) return kWhite;
  const double t = std::sqrt(std::min(1.0, std::abs(v) / std::max(limit, 1e-300)));
  // towards a strong blue (33, 102, 172) or red (178, 24, 43)
  return v < 0.0 ? Rgb{mix(255, 33, t), mix(255, 102, t), mix(255, 172, t)}
                 : Rgb{mix(255, 178, t), mix(255, 24, t), mix(255, 43, t)};
}

Rgb sequential_colour(double v, double limit, double floor) {
  if (std::isnan(v)) return kWhite;
  const double t = std::clamp((v - floor) / std::max(limit - floor, 1e-300), 0.0, 1.0);
  // pale yellow (255, 255, 204), orange (253, 141, 60), dark red (128, 0, 38)
  if (t < 0.5) return Rgb{mix(255, 253, 2 * t), mix(255, 141, 2 * t), mix(204, 60, 2 * t)};
  return Rgb{mix(253, 128, 2 * t - 1), mix(141, 0, 2 * t - 1), mix(60, 38, 2 * t - 1)};
}

Image render_map(const MapDef& def) {
  const MapChart m = map_chart(def);
  return detail::render(m.chart, detail::layout(m.chart), cell_painter(def), overlay_painter(def));
}

void write_map_png(const std::string& path, const MapDef& def) {
  const MapChart m = map_chart(def);
  detail::write(path, m.chart, detail::layout(m.chart), cell_painter(def), overlay_painter(def));
}

}  // namespace hapto::lab::plot
