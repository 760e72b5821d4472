// palpate_command.hpp: `hapto palpate SCENE --object NAME`, a force map of a soft organ
// scanned by the scripted hand (lab/palpation.hpp, docs/soft.md, Palpation).
#pragma once

#include <string>
#include <vector>

namespace hapto::cli {

int run_palpate_command(const std::vector<std::string>& argv);

}  // namespace hapto::cli
