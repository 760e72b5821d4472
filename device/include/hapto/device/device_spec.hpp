// device_spec.hpp: the one parser of device names, as flags, scenes and recordings give
// them.
//
//   sim              the simulated delta with the built-in model
//   sim:MODEL.yaml   the simulated delta of a model file
//   serial:PATH      the paper's prototype (or hapto-emulator) over the framed protocol
#pragma once

#include <memory>
#include <string>

#include "hapto/device/device.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

enum class DeviceKind { sim, serial };

struct DeviceSpec {
  DeviceKind kind = DeviceKind::sim;
  std::string file;  // sim: the model file ("" for the built-in model); serial: the port
  std::string text;  // the name as given

  // runs on the host's simulation (and may run on virtual time)
  bool simulated() const noexcept { return kind == DeviceKind::sim; }
};

// the device a name means; hapto::InputError naming `where` (a file or "--device"), its
// line and column and `field` for a name that is none of the above
DeviceSpec parse_device_spec(const std::string& text, const std::string& where = "--device",
                             int line = 0, int column = 0, const std::string& field = "device");

// the model of the device: the model file of sim:FILE, else the built-in model (a serial
// device is the prototype the built-in model describes)
DeviceModel device_model_of(const DeviceSpec& spec);

// the device, not yet opened (open() may throw std::runtime_error with the reason)
std::unique_ptr<Device> make_device(const DeviceSpec& spec);

}  // namespace hapto::device
