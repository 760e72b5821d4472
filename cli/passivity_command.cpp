// passivity_command.cpp: `hapto passivity` and `hapto passivity sweep`: reads the flags and
// runs one mode (cli/passivity/: one_dof.cpp, device.cpp, sweep.cpp, scene.cpp).
#include "cli/passivity_command.hpp"

#include <iostream>
#include <stdexcept>

#include "cli/args.hpp"
#include "cli/passivity/passivity_modes.hpp"
#include "cli/report_files.hpp"

namespace hapto::cli {

int run_passivity_command(const std::vector<std::string>& argv) {
  const Args a("passivity", argv, passivity::flag_specs(), 1);
  if (a.help()) {
    std::cout << a.usage(passivity::kSummary);
    return 0;
  }
  const bool sweep = !a.positional().empty() && a.positional()[0] == "sweep";
  if (!a.positional().empty() && !sweep)
    throw UsageError("passivity: unknown subcommand '" + a.positional()[0] + "' (expected sweep)");
  try {
    const bool device = a.has("--device") || a.has("--scene");
    if (device && sweep) throw UsageError("passivity sweep: --device is not supported");
    const passivity::Setup s = passivity::parse_setup(a, !device);
    // the folder before the runs: new, empty, or --force (its earlier files replaced)
    if (a.has("--out"))
      prepare_out_dir(a, "", {"*.png", "*.svg", "*.csv", "summary.json", "sweep.json"});
    if (a.has("--scene")) return passivity::run_scene(a, s);
    if (device) return passivity::run_device(a, s);
    return sweep ? passivity::run_sweep(a, s) : passivity::run_one_dof(a, s);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("passivity: ") + e.what());
  }
}

}  // namespace hapto::cli
