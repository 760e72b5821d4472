// run_command.hpp: `hapto run`, the main job: a scene on the dual-rate engine.
#pragma once

#include <string>
#include <vector>

#include "cli/args.hpp"
#include "cli/json.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/scene/scene_model.hpp"

namespace hapto::cli {

int run_run_command(const std::vector<std::string>& argv);
// `hapto replay FILE`
int run_replay_command(const std::vector<std::string>& argv);

// the embedded copy of scenes/default.yaml (the main job runs it with no scene given)
const char* embedded_default_scene_yaml();

// what `run` and `view` run: the scene given (or the embedded default) and the device,
// --device or the scene's device: line (its errors located there)
struct SceneChoice {
  bool have_scene = false;
  std::string scene_file;
  engine::SceneModel scene;
  std::string device_name;
  device::DeviceSpec device_spec;
};
SceneChoice choose_scene_and_device(const Args& args);

// the summary's `devices` array: each hand's name, ticks, largest force and counters
void write_devices_json(Json& j, const engine::Engine& engine,
                        const std::vector<std::string>& device_names);

}  // namespace hapto::cli
