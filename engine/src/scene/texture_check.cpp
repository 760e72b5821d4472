// texture_check.cpp: a PNG's IHDR read and checked before anything is decoded; height maps.
#include "hapto/engine/scene/texture_check.hpp"

#include <array>
#include <cstdio>
#include <cstring>

#include "hapto/core/input_files.hpp"
#include "hapto/core/png_file.hpp"

namespace hapto::engine {

namespace {

constexpr std::array<unsigned char, 8> kPngSignature = {0x89, 'P',  'N',  'G',
                                                        '\r', '\n', 0x1A, '\n'};
constexpr std::size_t kHeaderBytes = 33;  // signature, IHDR length, type, 13 bytes, CRC

std::uint32_t big_endian_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) << 24 | static_cast<std::uint32_t>(p[1]) << 16 |
         static_cast<std::uint32_t>(p[2]) << 8 | static_cast<std::uint32_t>(p[3]);
}

}  // namespace

TextureSize read_texture_header(const std::string& path) {
  const InputFile f = open_input_file(path, kMaxTextureFileBytes, "texture");
  std::array<unsigned char, kHeaderBytes> h{};
  const std::size_t n = std::fread(h.data(), 1, h.size(), f.get());
  if (n < kPngSignature.size() || std::memcmp(h.data(), kPngSignature.data(), 8) != 0) {
    throw InputError(path, 0, 0, "", "not a PNG file (textures are PNG)");
  }
  if (n < kHeaderBytes) throw InputError(path, 0, 0, "", "the PNG is cut short before its header");
  if (big_endian_u32(h.data() + 8) != 13 || std::memcmp(h.data() + 12, "IHDR", 4) != 0) {
    throw InputError(path, 0, 0, "", "the PNG does not start with its IHDR header");
  }
  const std::uint32_t w = big_endian_u32(h.data() + 16), ht = big_endian_u32(h.data() + 20);
  const auto side = static_cast<std::uint32_t>(kMaxTextureSide);
  if (w == 0 || ht == 0 || w > side || ht > side) {
    throw InputError(path, 0, 0, "",
                     "the PNG declares " + std::to_string(w) + " x " + std::to_string(ht) +
                         " pixels: a texture has 1 to " + std::to_string(kMaxTextureSide) +
                         " pixels a side");
  }
  return {static_cast<int>(w), static_cast<int>(ht)};
}

HeightMap load_height_map(const std::string& path) {
  (void)read_texture_header(path);  // before anything is decoded
  image::Image img;
  try {
    img = image::read_png(path);
  } catch (const std::exception& e) {
    throw InputError(path, 0, 0, "", e.what());
  }
  return height_map_from_rgb(img.width, img.height, img.rgb);
}

}  // namespace hapto::engine
