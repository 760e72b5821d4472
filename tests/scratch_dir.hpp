// scratch_dir.hpp: folders and files the tests write, each test process its own.
#pragma once

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace hapto_test {

// a fresh, empty folder for one test under the system's temporary folder; parallel ctest
// runs every test in a process of its own, and the pid keeps their folders apart
inline std::filesystem::path fresh_scratch_dir(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("hapto_" + name + "_" + std::to_string(static_cast<long>(getpid())));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

// a folder of this test process, made empty when constructed and removed when destroyed
struct ScratchDir {
  explicit ScratchDir(const std::string& name) : path(fresh_scratch_dir(name)) {}
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path path;
};

// the whole of a file as text ("" when it cannot be read)
inline std::string read_whole_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace hapto_test
