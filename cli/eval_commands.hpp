// eval_commands.hpp: `hapto experiment gravity|static|tracking` (formerly `hapto eval`), one of
// the paper's section V experiments.
#pragma once

#include <string>
#include <vector>

namespace hapto::cli {

struct EvalOutcome {
  std::string text;  // one line for a terminal
  std::string json;  // the summary object
};

// runs one experiment ("gravity", "static", "tracking") on a device; with out_dir, writes
// CSV, PNG plots and summary.json there
// quick: shorter phases and ramps (for smoke runs; the figures are then rougher)
EvalOutcome run_experiment(const std::string& which, const std::string& device,
                           const std::string& out_dir, bool quick = false);

// `hapto experiment ...`; name is the command word the user typed ("experiment", or the
// deprecated "eval"), used in its usage and messages
int run_experiment_command(const std::vector<std::string>& argv,
                           const std::string& name = "experiment");

}  // namespace hapto::cli
