// py_device.hpp: a device written in Python, for hapto.Engine in virtual time only (each
// call takes the GIL: far too slow and too jittery for a real-time loop). The object has
// read(), returning the tool position [m] in the device's frame, or (position, velocity),
// and write(force), taking the force [N] on the hand as a (3,) array; advance(dt), if it
// has one, moves its time on by one haptic period. Whatever goes wrong in it (an exception,
// a wrong shape, a number that is not finite) is a device fault for that tick: read()
// reports no sample, the engine sends zero force, and the fault is counted; nothing
// crosses into C++. The last error is kept (error()).
#pragma once

#include <functional>
#include <string>

#include "bindings.hpp"
#include "hapto/device/haptic_device.hpp"

namespace hapto::python {

class PyDevice final : public device::HapticDevice {
 public:
  explicit PyDevice(py::object obj, double rate_hz);
  ~PyDevice() override;

  void open() override { open_ = true; }
  void close() noexcept override { open_ = false; }
  bool is_open() const noexcept override { return open_; }
  bool read(device::ToolSample& sample) noexcept override;
  bool write(const device::ToolCommand& command) noexcept override;
  bool write_zero() noexcept override;
  bool advance(double dt) noexcept override;
  const device::HapticCapabilities& capabilities() const noexcept override { return caps_; }

  const std::string& error() const { return error_; }
  long long errors() const { return errors_; }
  // a KeyboardInterrupt raised inside the device's code (Ctrl-C there): taken once
  bool take_interrupt() {
    const bool i = interrupt_;
    interrupt_ = false;
    return i;
  }

 private:
  bool call(const char* what, const std::function<void()>& f) noexcept;
  py::object obj_;
  device::HapticCapabilities caps_;
  bool open_ = false;
  double t_ = 0.0;
  std::uint32_t sequence_ = 0;
  std::string error_;
  long long errors_ = 0;
  bool interrupt_ = false;
};

}  // namespace hapto::python
