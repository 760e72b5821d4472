// image.hpp: an 8-bit RGB image in memory (plots, captured frames).
#pragma once

#include <cstdint>
#include <vector>

namespace hapto::image {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes per pixel
  Rgb at(int x, int y) const;     // throws std::out_of_range outside the image
};

// the row order of pixels handed over by another source (OpenGL reads bottom row first)
enum class RowOrder { top_first, bottom_first };

// an alpha-less copy of width x height RGBA pixels (4 bytes each, rows packed), its rows
// reordered to top first. throws std::invalid_argument for a non-positive size or null data.
Image rgb_from_rgba(int width, int height, const std::uint8_t* rgba, RowOrder order);

}  // namespace hapto::image
