// evaluate_command.hpp: `hapto evaluate`, the paper's whole evaluation in one run.
#pragma once

#include <string>
#include <vector>

namespace hapto::cli {

// the device report of the embedded default model plus the section V experiments on the
// simulated device, all into one folder (default hapto-out/)
int run_evaluate_command(const std::vector<std::string>& argv);

}  // namespace hapto::cli
