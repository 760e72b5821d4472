// height_map.cpp: bilinear, periodic sampling of a height map.
#include "hapto/engine/geometry/height_map.hpp"

#include <cmath>
#include <stdexcept>

namespace hapto::engine {

namespace {

// the cell of the bilinear surface around a point of the tile: its corner pixels (wrapped)
// and the fractions across it
struct Cell {
  int x0, x1, y0, y1;
  double fx, fy;
};

int wrapped(long i, int n) noexcept {
  const long r = i % n;
  return static_cast<int>(r < 0 ? r + n : r);
}

Cell cell_at(const HeightMap& m, double u, double v) noexcept {
  // pixel centres sit at (i + 1/2) / width
  const double x = u * m.width - 0.5, y = v * m.height - 0.5;
  const double xf = std::floor(x), yf = std::floor(y);
  // a point far from the origin (or not finite) stays in range: wrap in double first
  const long xi = std::isfinite(xf) ? static_cast<long>(std::fmod(xf, double(m.width))) : 0;
  const long yi = std::isfinite(yf) ? static_cast<long>(std::fmod(yf, double(m.height))) : 0;
  Cell c;
  c.x0 = wrapped(xi, m.width);
  c.x1 = wrapped(xi + 1, m.width);
  c.y0 = wrapped(yi, m.height);
  c.y1 = wrapped(yi + 1, m.height);
  c.fx = std::isfinite(x) ? x - xf : 0.0;
  c.fy = std::isfinite(y) ? y - yf : 0.0;
  return c;
}

double pixel(const HeightMap& m, int x, int y) noexcept {
  return m.h[static_cast<std::size_t>(y) * static_cast<std::size_t>(m.width) +
             static_cast<std::size_t>(x)];
}

}  // namespace

double HeightMap::at(double u, double v) const noexcept {
  if (width <= 0 || height <= 0) return 0.0;
  const Cell c = cell_at(*this, u, v);
  const double top = (1 - c.fx) * pixel(*this, c.x0, c.y0) + c.fx * pixel(*this, c.x1, c.y0);
  const double bottom = (1 - c.fx) * pixel(*this, c.x0, c.y1) + c.fx * pixel(*this, c.x1, c.y1);
  return (1 - c.fy) * top + c.fy * bottom;
}

Eigen::Vector2d HeightMap::gradient(double u, double v) const noexcept {
  if (width <= 0 || height <= 0) return Eigen::Vector2d::Zero();
  const Cell c = cell_at(*this, u, v);
  const double h00 = pixel(*this, c.x0, c.y0), h10 = pixel(*this, c.x1, c.y0);
  const double h01 = pixel(*this, c.x0, c.y1), h11 = pixel(*this, c.x1, c.y1);
  // per pixel, then per tile (a tile is width pixels along u)
  const double dx = (1 - c.fy) * (h10 - h00) + c.fy * (h11 - h01);
  const double dy = (1 - c.fx) * (h01 - h00) + c.fx * (h11 - h10);
  return {dx * width, dy * height};
}

HeightMap height_map_from_rgb(int width, int height, const std::vector<std::uint8_t>& rgb) {
  if (width <= 0 || height <= 0 ||
      rgb.size() != 3u * static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    throw std::invalid_argument("height_map_from_rgb: the pixels do not match the size");
  }
  HeightMap m;
  m.width = width;
  m.height = height;
  m.h.resize(rgb.size() / 3);
  for (std::size_t i = 0; i < m.h.size(); ++i) {
    const double y = 0.2126 * rgb[3 * i] + 0.7152 * rgb[3 * i + 1] + 0.0722 * rgb[3 * i + 2];
    m.h[i] = static_cast<float>(y / 255.0);
  }
  return m;
}

}  // namespace hapto::engine
