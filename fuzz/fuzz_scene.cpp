// fuzz_scene.cpp: parse_scene_text on arbitrary bytes.
//
// Expected outcome for bad input: hapto::InputError. Anything else (a crash, another
// exception escaping, a leak, a timeout) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/engine/scene/scene_def.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const hapto::engine::SceneDef scene = hapto::engine::parse_scene_text(text, "fuzz/scene.yaml");
    (void)scene;
  } catch (const hapto::InputError&) {
    // refused with a located message: the expected outcome for bad input
  }
  return 0;
}
