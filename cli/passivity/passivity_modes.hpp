// passivity_modes.hpp: the modes of `hapto passivity` (cli/passivity_command.cpp chooses
// one), each in its own file under cli/passivity/, and what they share beyond the setup.
#pragma once

#include <string>

#include "cli/args.hpp"
#include "cli/passivity/passivity_setup.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::cli::passivity {

// one_dof.cpp: one configuration of the 1-DOF bench (and the PC demo with --pc)
int run_one_dof(const Args& a, const Setup& s);
// device.cpp: --device ideal, sim or sim:MODEL.yaml
int run_device(const Args& a, const Setup& s);
// sweep.cpp: `hapto passivity sweep`, the K-B and K-delay maps
int run_sweep(const Args& a, const Setup& s);
// scene.cpp: --scene FILE, each wall on the scene's device (exit status 1: one is not stable)
int run_scene(const Args& a, const Setup& s);

// device.cpp: the simulated device --device names (UsageError for any other kind)
device::DeviceModel device_model(const std::string& name);

}  // namespace hapto::cli::passivity
