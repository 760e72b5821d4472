// device_spec.cpp: device names, and the devices and models they mean.
#include "hapto/device/device_spec.hpp"

#include <stdexcept>

#include "hapto/core/yaml_reader.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/device/sim/sim_device.hpp"
#ifdef HAPTO_HAS_SERIAL
#include "hapto/device/serial/serial_device.hpp"
#endif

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
  } else if (kind == "serial") {
    spec.kind = DeviceKind::serial;
    if (argument.empty()) fail("serial needs a path: serial:/dev/ttyACM0");
  } else {
    fail("unknown device '" + text + "' (expected sim, sim:MODEL.yaml, ideal or serial:PATH)");
  }
  return spec;
}

DeviceModel device_model_of(const DeviceSpec& spec) {
  if (spec.kind == DeviceKind::sim && !spec.file.empty()) return load_device_model(spec.file);
  return default_device_model();
}

std::unique_ptr<Device> make_device(const DeviceSpec& spec) {
  switch (spec.kind) {
    case DeviceKind::sim:
      return std::make_unique<SimDevice>(device_model_of(spec));
    case DeviceKind::serial:
#ifdef HAPTO_HAS_SERIAL
      return make_serial_device(spec.file, default_device_model());
#else
      throw std::runtime_error("this build has no serial link");
#endif
    case DeviceKind::ideal:
      break;
  }
  throw std::invalid_argument("device '" + spec.text + "' has no joints");
}

std::unique_ptr<HapticDevice> make_haptic_device(const DeviceSpec& spec,
                                                 const KinematicDeviceDef& kinematics) {
  if (spec.kind == DeviceKind::ideal) {
    IdealDeviceDef def;
    def.virtual_time = false;
    return std::make_unique<IdealDevice>(def);
  }
  return std::make_unique<KinematicDevice>(make_device(spec), kinematics);
}

}  // namespace hapto::device
