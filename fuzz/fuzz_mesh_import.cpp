// fuzz_mesh_import.cpp: import_mesh (the readers, the checks and clean_mesh) on arbitrary
// bytes written to a temporary file.
//
// The first byte picks the file's extension (its value less '0', modulo the table's size:
// the digits '0'..'6' pick obj, stl, ply, off, glb, dae, gltf); the rest is the file. Expected
// outcome for bad input: hapto::InputError. Anything else (a crash, another exception
// escaping, a leak, a timeout, an allocation above the fuzzer's limit) is a finding.
#include <unistd.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_scratch.hpp"
#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/mesh_import.hpp"

namespace {

// our readers (PLY, binary STL) and assimp's (OBJ, ASCII STL, OFF, glTF binary, COLLADA,
// glTF, whose node graph is checked first)
constexpr std::array<const char*, 7> kExtensions = {".obj", ".stl", ".ply", ".off",
                                                    ".glb", ".dae", ".gltf"};

std::string write_input(const char* extension, const std::uint8_t* data, std::size_t size) {
  static const hapto_fuzz::Scratch scratch("fuzz_mesh");
  return hapto_fuzz::write_scratch_file(scratch, std::string("input") + extension, data, size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  // counted from '0', so that a seed's name (its first byte) says its extension
  const auto pick = static_cast<std::uint8_t>(data[0] - '0');
  const char* extension = kExtensions[pick % kExtensions.size()];
  const std::string path = write_input(extension, data + 1, size - 1);
  try {
    hapto::engine::MeshCleanReport report;
    const hapto::engine::TriangleMesh mesh = hapto::engine::import_mesh(path, {}, &report);
    // what import_mesh promises of a mesh it returns
    if (mesh.triangles.empty() || mesh.vertex_normals.size() != mesh.vertices.size()) {
      __builtin_trap();
    }
    for (const auto& t : mesh.triangles) {
      for (const std::uint32_t v : t) {
        if (v >= mesh.vertices.size()) __builtin_trap();
      }
    }
    for (const auto& v : mesh.vertices) {
      if (!v.allFinite()) __builtin_trap();
    }
  } catch (const hapto::InputError&) {
    // refused, naming the path: the expected outcome for bad input
  }
  return 0;
}
