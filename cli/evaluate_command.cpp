// evaluate_command.cpp: `hapto evaluate`: the device report and the three experiments, into
// one output folder.
#include "cli/evaluate_command.hpp"

#include <filesystem>
#include <iostream>

#include "cli/args.hpp"
#include "cli/device_commands.hpp"
#include "cli/eval_commands.hpp"
#include "cli/json.hpp"
#include "cli/report_files.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/lab/report.hpp"

namespace hapto::cli {

int run_evaluate_command(const std::vector<std::string>& argv) {
  Args args("evaluate", argv,
            {{"--out", "DIR", "output folder (default hapto-out)"},
             {"--quick", "", "shorter experiments (a smoke run)"},
             kForceFlag,
             {"--json", "", "print one JSON object on stdout"}});
  if (args.help()) {
    std::cout << args.usage(
        "The device report of the embedded default model, then the gravity, static and\n"
        "tracking experiments of section V on the simulated device.");
    return 0;
  }
  const std::string out = prepare_out_dir(args, "hapto-out",
                                          {"device-report", "eval-gravity", "eval-static",
                                           "eval-tracking", "summary.json"})
                              .string();
  const bool quick = args.has("--quick");
  const bool json = args.has("--json");

  // the device report
  const device::DeviceModel model = device::default_device_model();
  const lab::DeviceReport rep = lab::make_device_report(model);
  const std::string report_dir = (std::filesystem::path(out) / "device-report").string();
  write_device_report_files(report_dir, model, rep);
  const std::string report_json = device_report_json(model, rep, report_dir);
  write_file_atomic((std::filesystem::path(report_dir) / "report.json").string(),
                    report_json + "\n");
  if (!json) {
    print_device_report(model, rep);
    std::cout << "  wrote " << report_dir << "\n" << std::flush;
  }

  // the experiments on the simulated device
  Json all;
  all.begin_object().embed("device_report", report_json);
  for (const char* which : {"gravity", "static", "tracking"}) {
    const std::string dir = (std::filesystem::path(out) / (std::string("eval-") + which)).string();
    const EvalOutcome o = run_experiment(which, "sim", dir, quick);
    all.embed(which, o.json);
    if (!json) std::cout << o.text << "\n  wrote " << dir << "\n" << std::flush;
  }
  all.value("out_dir", out).end_object();  // escaped: a folder name may hold a quote
  write_file_atomic((std::filesystem::path(out) / "summary.json").string(), all.str() + "\n");
  if (json) std::cout << all.str() << "\n";
  return rep.workspace_reach.ok ? 0 : 1;
}

}  // namespace hapto::cli
