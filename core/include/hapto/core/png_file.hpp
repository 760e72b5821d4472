#pragma once
// png_file.hpp: atomic PNG output for images (libpng 1.6), and reading them back.
#include <string>

#include "hapto/core/image.hpp"

namespace hapto::image {

// writes img as an 8-bit rgb png: first to path + ".tmp", then renamed over path, so a
// failed write never leaves a partial file at path nor touches an existing one.
// throws std::invalid_argument if img is malformed (size does not match width x height)
// and std::runtime_error naming path and the reason if writing fails; the temporary
// file is removed on failure.
void write_png(const std::string& path, const Image& img);

// reads any png (grey, palette, with alpha, 16-bit) as 8-bit rgb; alpha is dropped.
// throws std::runtime_error naming path and libpng's reason.
Image read_png(const std::string& path);

// a png held in memory, as read_png; one declaring more than max_side pixels a side is
// refused from its header, before anything is allocated. throws std::runtime_error with
// libpng's reason (a truncated file: "cannot read the PNG: ..."), not naming a file.
Image read_png_memory(const std::string& bytes, int max_side);

}  // namespace hapto::image
