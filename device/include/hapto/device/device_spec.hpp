// device_spec.hpp: the one parser of device names, as flags, scenes and recordings give
// them.
//
//   sim              the simulated delta with the built-in model
//   sim:MODEL.yaml   the simulated delta of a model file
//   serial:PATH      the paper's prototype (or hapto-emulator) over the framed protocol
//   ideal            a simulated 3-DOF Cartesian point mass, no kinematics (ideal_device.hpp)
//   pointer          a 3-DOF Cartesian tool moved by a pointer, no force output
//                    (pointer_device.hpp; `hapto view` moves it with the mouse)
#pragma once

#include <memory>
#include <string>

#include "hapto/device/device.hpp"
#include "hapto/device/haptic_device.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/device/model/model.hpp"

namespace hapto::device {

enum class DeviceKind { sim, serial, ideal, pointer };

struct DeviceSpec {
  DeviceKind kind = DeviceKind::sim;
  std::string file;  // sim: the model file ("" for the built-in model); serial: the port
  std::string text;  // the name as given

  // runs on the host's simulation (and may run on virtual time)
  bool simulated() const noexcept { return kind == DeviceKind::sim || kind == DeviceKind::ideal; }
  // a mechanism with joints underneath (the delta), not a Cartesian device
  bool has_joints() const noexcept { return kind == DeviceKind::sim || kind == DeviceKind::serial; }
};

// the device a name means; hapto::InputError naming `where` (a file or "--device"), its
// line and column and `field` for a name that is none of the above
DeviceSpec parse_device_spec(const std::string& text, const std::string& where = "--device",
                             int line = 0, int column = 0, const std::string& field = "device");

// the model of a device with joints: the model file of sim:FILE, else the built-in model (a
// serial device is the prototype the built-in model describes)
DeviceModel device_model_of(const DeviceSpec& spec);

// the joint-level device, not yet opened (open() may throw std::runtime_error with the
// reason); std::invalid_argument for a device without joints
std::unique_ptr<Device> make_device(const DeviceSpec& spec);

// the Cartesian device the engine speaks to, not yet opened: the delta's joint device under
// a KinematicDevice, the ideal device on the wall clock, or the pointer device
std::unique_ptr<HapticDevice> make_haptic_device(const DeviceSpec& spec,
                                                 const KinematicDeviceDef& kinematics = {});

}  // namespace hapto::device
