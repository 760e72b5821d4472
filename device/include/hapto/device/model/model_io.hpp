// model_io.hpp: loading device models from YAML (device/models/*.yaml).
//
// Every error is a hapto::InputError naming the file, line, column and field. A model
// loads only if it is complete, its values are in physical ranges (a length written in
// millimetres is refused), and its workspace box is reachable inside the joint limits.
#pragma once

#include <string>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

// the default model file, device/models/delta7.yaml, as installed or in the source tree
std::string default_model_path();

// the default model compiled into the program, so that the main job runs anywhere
const char* embedded_delta7_yaml();

DeviceModel load_device_model(const std::string& path);
DeviceModel parse_device_model(const std::string& yaml_text, const std::string& file_name);

// the embedded default: parse_device_model(embedded_delta7_yaml(), "delta7.yaml")
DeviceModel default_device_model();

}  // namespace hapto::device
