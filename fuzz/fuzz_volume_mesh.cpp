// fuzz_volume_mesh.cpp: read_volume_mesh (gmsh, VTK legacy, TetGen, and TetMesh's checks)
// on arbitrary bytes written to temporary files.
//
// The first byte picks the format (its value less '0', modulo 3: '0' .msh, '1' .vtk,
// '2' TetGen); for TetGen the rest is split at its first 0x01 byte into the .node file and
// the .ele file. Expected outcome for bad input: hapto::InputError. Anything else (a
// crash, another exception escaping, a leak, a timeout, an allocation above the fuzzer's
// limit) is a finding.
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "fuzz_scratch.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/engine/soft/volume_mesh_file.hpp"

namespace {

std::string write_file(const char* name, const std::uint8_t* data, std::size_t size) {
  static const hapto_fuzz::Scratch scratch("fuzz_volume");
  return hapto_fuzz::write_scratch_file(scratch, name, data, size);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const auto pick = static_cast<std::uint8_t>(data[0] - '0') % 3;
  const std::uint8_t* rest = data + 1;
  const std::size_t n = size - 1;
  std::string path;
  if (pick == 0) path = write_file("input.msh", rest, n);
  if (pick == 1) path = write_file("input.vtk", rest, n);
  if (pick == 2) {
    const std::uint8_t* split = std::find(rest, rest + n, std::uint8_t{1});
    write_file("input.node", rest, static_cast<std::size_t>(split - rest));
    const std::uint8_t* ele = split == rest + n ? split : split + 1;
    path = write_file("input.ele", ele, static_cast<std::size_t>(rest + n - ele));
  }
  try {
    const hapto::engine::TetMesh mesh = hapto::engine::read_volume_mesh(path);
    // what a TetMesh promises: indices in range, finite nodes, positive volumes
    for (const std::uint32_t v : mesh.connectivity()) {
      if (v >= mesh.node_count()) __builtin_trap();
    }
    for (const auto& p : mesh.nodes()) {
      if (!p.allFinite()) __builtin_trap();
    }
    for (std::size_t e = 0; e < mesh.element_count(); ++e) {
      if (!(mesh.volume(e) > 0.0)) __builtin_trap();
    }
  } catch (const hapto::InputError&) {
    // refused, naming the file: the expected outcome for bad input
  }
  return 0;
}
