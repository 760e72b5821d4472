// image.cpp: conversions into hapto::image::Image and reading PNG files.
#include <cstring>
#include <stdexcept>
#include <string>

#include <png.h>

#include "hapto/core/image.hpp"
#include "hapto/core/png_file.hpp"

namespace hapto::image {

Image rgb_from_rgba(int width, int height, const std::uint8_t* rgba, RowOrder order) {
  if (width <= 0 || height <= 0 || rgba == nullptr) {
    throw std::invalid_argument("rgb_from_rgba: need a positive size and pixels, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  }
  Image img;
  img.width = width;
  img.height = height;
  const auto w = static_cast<std::size_t>(width);
  img.rgb.resize(w * static_cast<std::size_t>(height) * 3);

  // one pass: source row y goes to output row y (top first) or height-1-y (bottom first)
  for (int y = 0; y < height; ++y) {
    const int out_y = order == RowOrder::top_first ? y : height - 1 - y;
    const std::uint8_t* src = rgba + static_cast<std::size_t>(y) * w * 4;
    std::uint8_t* dst = img.rgb.data() + static_cast<std::size_t>(out_y) * w * 3;
    for (std::size_t x = 0; x < w; ++x) {
      dst[3 * x + 0] = src[4 * x + 0];
      dst[3 * x + 1] = src[4 * x + 1];
      dst[3 * x + 2] = src[4 * x + 2];
    }
  }
  return img;
}

namespace {

// the pixels of a png whose header was read; png_image_free'd either way
Image finish_read(png_image& png, const std::string& what) {
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(static_cast<std::size_t>(png.width) * png.height * 3);
  if (png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw std::runtime_error(what + ": " + reason);
  }
  return img;
}

}  // namespace

Image read_png(const std::string& path) {
  // libpng's simplified api converts every colour type and depth to 8-bit rgb for us
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  const std::string what = "cannot read PNG '" + path + "'";
  if (png_image_begin_read_from_file(&png, path.c_str()) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw std::runtime_error(what + ": " + reason);
  }
  return finish_read(png, what);
}

Image read_png_memory(const std::string& bytes, int max_side) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  const std::string what = "cannot read the PNG";
  if (png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()) == 0) {
    const std::string reason = png.message;
    png_image_free(&png);
    throw std::runtime_error(what + ": " + reason);
  }
  if (png.width > static_cast<png_uint_32>(max_side) ||
      png.height > static_cast<png_uint_32>(max_side)) {
    const std::string size = std::to_string(png.width) + " x " + std::to_string(png.height);
    png_image_free(&png);
    throw std::runtime_error(what + ": it declares " + size + " pixels, more than " +
                             std::to_string(max_side) + " a side");
  }
  return finish_read(png, what);
}

}  // namespace hapto::image
