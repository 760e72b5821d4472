// device_make.cpp: the devices and models device names mean.
#include <stdexcept>

#include "hapto/device/device_spec.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/device/sim/ideal_device.hpp"
#include "hapto/device/sim/pointer_device.hpp"
#include "hapto/device/sim/sim_device.hpp"
#ifdef HAPTO_HAS_SERIAL
#include "hapto/device/serial/serial_device.hpp"
#endif

namespace hapto::device {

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
    case DeviceKind::pointer:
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
  if (spec.kind == DeviceKind::pointer) return std::make_unique<PointerDevice>();
  return std::make_unique<KinematicDevice>(make_device(spec), kinematics);
}

}  // namespace hapto::device
