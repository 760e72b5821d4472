// run_command.hpp: `hapto run`, the main job: a scene on the dual-rate engine.
#pragma once

#include <string>
#include <vector>

namespace hapto::cli {

int run_run_command(const std::vector<std::string>& argv);
// `hapto replay FILE`
int run_replay_command(const std::vector<std::string>& argv);

// the embedded copy of scenes/default.yaml (the main job runs it with no scene given)
const char* embedded_default_scene_yaml();

}  // namespace hapto::cli
