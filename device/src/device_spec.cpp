// device_spec.cpp: device names (parsing only; device_make.cpp makes what they mean).
#include "hapto/device/device_spec.hpp"

#include <stdexcept>

#include "hapto/core/yaml_reader.hpp"

namespace hapto::device {

DeviceSpec parse_device_spec(const std::string& text, const std::string& where, int line,
                             int column, const std::string& field) {
  // "kind" or "kind:argument"
  const std::size_t colon = text.find(':');
  const std::string kind = text.substr(0, colon);
  const bool has_argument = colon != std::string::npos;
  const std::string argument = has_argument ? text.substr(colon + 1) : "";
  const auto fail = [&](const std::string& what) {
    throw InputError(where, line, column, field, what);
  };
  DeviceSpec spec;
  spec.text = text;
  spec.file = argument;
  if (kind == "sim") {
    spec.kind = DeviceKind::sim;
    if (has_argument && argument.empty()) fail("sim: needs a model file: sim:MODEL.yaml");
  } else if (kind == "ideal") {
    spec.kind = DeviceKind::ideal;
    if (has_argument) fail("ideal takes no argument: ideal");
  } else if (kind == "pointer") {
    spec.kind = DeviceKind::pointer;
    if (has_argument) fail("pointer takes no argument: pointer");
  } else if (kind == "serial") {
    spec.kind = DeviceKind::serial;
    if (argument.empty()) fail("serial needs a path: serial:/dev/ttyACM0");
  } else {
    fail("unknown device '" + text +
         "' (expected sim, sim:MODEL.yaml, ideal, pointer or serial:PATH)");
  }
  return spec;
}

}  // namespace hapto::device
