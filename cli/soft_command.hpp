// soft_command.hpp: `hapto soft beam|indent|patch|convergence`, the soft-body FEM against
// elasticity theory (engine/soft/soft_validation.hpp, docs/soft.md, docs/cli.md, issue 15).
#pragma once

#include <string>
#include <vector>

namespace hapto::cli {

int run_soft_command(const std::vector<std::string>& argv);

}  // namespace hapto::cli
