// fuzz_scratch.hpp: the files the fuzz targets write their inputs to.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

namespace hapto_fuzz {

// a scratch folder per process (named after the target), removed at exit
struct Scratch {
  explicit Scratch(const std::string& target)
      : dir(std::filesystem::temp_directory_path() /
            ("hapto_" + target + "_" + std::to_string(static_cast<long>(getpid())))) {
    std::filesystem::create_directories(dir);
  }
  ~Scratch() {
    std::error_code ec;
    std::filesystem::remove_all(dir, ec);
  }
  const std::filesystem::path dir;
};

// data written to NAME in the scratch folder; its path
inline std::string write_scratch_file(const Scratch& scratch, const std::string& name,
                                      const std::uint8_t* data, std::size_t size) {
  const std::string path = (scratch.dir / name).string();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();  // the scratch folder must be writable
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace hapto_fuzz
