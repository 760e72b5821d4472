// height_map.hpp: a relief over a surface (the texture effect's height map, effects_def.hpp),
// one value in [0, 1] per pixel, sampled bilinearly between pixel centres and tiled: the
// image covers one tile, u in [0, 1) along its columns (left to right) and v in [0, 1)
// along its rows (top to bottom), and repeats beyond it. at() and gradient() are noexcept
// and allocation-free: the haptic tick calls them.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace hapto::engine {

struct HeightMap {
  int width = 0, height = 0;  // [pixels]
  std::vector<float> h;       // row-major, top row first, each in [0, 1]

  // the height at (u, v) [tiles]; 0 for an empty map
  double at(double u, double v) const noexcept;
  // (dh/du, dh/dv) [per tile] of the bilinear surface at (u, v)
  Eigen::Vector2d gradient(double u, double v) const noexcept;
};

// the heights of an 8-bit RGB image: its luminance (0.2126 R + 0.7152 G + 0.0722 B) / 255
// (grey images give their grey); throws std::invalid_argument for a size that does not
// match or is not positive
HeightMap height_map_from_rgb(int width, int height, const std::vector<std::uint8_t>& rgb);

}  // namespace hapto::engine
