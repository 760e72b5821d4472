// fuzz_texture.cpp: the texture path on arbitrary bytes written to a temporary PNG file:
// engine::read_texture_header (the check `scene check` and the loader make from the IHDR)
// and, when it accepts the file, image::read_png_memory (the decoding the loader then does).
//
// Expected outcome for bad input: hapto::InputError from the header check, or
// std::runtime_error from the decoder. Anything else (a crash, another exception, a leak, an
// allocation above the fuzzer's limit, which a declared canvas beyond 8192 x 8192 would
// be) is a finding; so is a decoded image other than the size its header declared.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "hapto/core/png_file.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/texture_check.hpp"

namespace {

// the scratch file of this process, removed at exit
struct Scratch {
  std::filesystem::path file =
      std::filesystem::temp_directory_path() /
      ("hapto_fuzz_texture_" + std::to_string(static_cast<long>(getpid())) + ".png");
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove(file, ec);
  }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const Scratch scratch;
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  std::FILE* f = std::fopen(scratch.file.c_str(), "wb");
  if (f == nullptr) __builtin_trap();  // the temporary folder must be writable
  if (size > 0 && std::fwrite(bytes.data(), 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  hapto::engine::TextureSize declared;
  try {
    declared = hapto::engine::read_texture_header(scratch.file.string());
  } catch (const hapto::InputError&) {
    return 0;  // refused from its header, naming the path
  }
  try {
    const hapto::image::Image img =
        hapto::image::read_png_memory(bytes, hapto::engine::kMaxTextureSide);
    if (img.width != declared.width || img.height != declared.height ||
        img.rgb.size() != static_cast<std::size_t>(img.width) * img.height * 3) {
      __builtin_trap();
    }
  } catch (const std::runtime_error&) {
    // libpng's refusal (truncated data, bad CRC, ...)
  }
  return 0;
}
