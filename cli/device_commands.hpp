// device_commands.hpp: the `hapto device ...` subcommands and the main job.
#pragma once

#include <string>
#include <vector>

#include "hapto/device/model/model.hpp"
#include "hapto/lab/report.hpp"

namespace hapto::cli {

// argv: the words after "device"; returns the exit status
int run_device_command(const std::vector<std::string>& argv);

// the report as JSON (the keys of `device report --json`) and as text
std::string device_report_json(const device::DeviceModel& model, const lab::DeviceReport& rep,
                               const std::string& out_dir);
void print_device_report(const device::DeviceModel& model, const lab::DeviceReport& rep);

}  // namespace hapto::cli
