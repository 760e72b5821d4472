// view_command.hpp: `hapto view [SCENE]`, the live window on the real-time engine.
#pragma once

#include <string>
#include <vector>

namespace hapto::cli {

int run_view_command(const std::vector<std::string>& argv);

}  // namespace hapto::cli
