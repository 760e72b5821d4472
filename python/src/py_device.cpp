// py_device.cpp: the Python device (py_device.hpp).
#include "py_device.hpp"

#include <functional>

namespace hapto::python {

namespace {

Eigen::Vector3d vec3(py::handle obj, const char* what) {
  const Poses p = as_poses(obj, what);
  if (!p.single) throw py::value_error(std::string(what) + ": expected 3 numbers");
  const Eigen::Vector3d v(p.data()[0], p.data()[1], p.data()[2]);
  if (!v.allFinite()) throw py::value_error(std::string(what) + ": not finite");
  return v;
}

}  // namespace

PyDevice::PyDevice(py::object obj, double rate_hz) : obj_(std::move(obj)) {
  for (const char* m : {"read", "write"}) {
    if (!py::hasattr(obj_, m) || !PyCallable_Check(obj_.attr(m).ptr()))
      throw py::type_error(std::string("Engine: device: expected a device name or an object "
                                       "with read() and write(force); it has no ") +
                           m + "()");
  }
  caps_.name = "python";
  caps_.workspace = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Constant(0.1)};
  caps_.max_force_n = 1e3;
  caps_.rate_hz = rate_hz;
}

PyDevice::~PyDevice() {
  py::gil_scoped_acquire gil;
  obj_ = py::object();
}

bool PyDevice::call(const char* what, const std::function<void()>& f) noexcept {
  try {
    py::gil_scoped_acquire gil;
    try {
      f();
      return true;
    } catch (py::error_already_set& e) {
      if (e.matches(PyExc_KeyboardInterrupt)) interrupt_ = true;
      error_ = std::string("device.") + what + ": " + e.what();
    } catch (const std::exception& e) {
      error_ = std::string("device.") + what + ": " + e.what();
    }
    ++errors_;
  } catch (...) {  // (taking the GIL itself failed: the interpreter is going away)
    ++errors_;
  }
  return false;
}

bool PyDevice::read(device::ToolSample& s) noexcept {
  return call("read", [&] {
    const py::object r = obj_.attr("read")();
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    Eigen::Vector3d p;
    if (py::isinstance<py::tuple>(r) && py::len(r) == 2) {
      p = vec3(r[py::int_(0)], "read(): position");
      v = vec3(r[py::int_(1)], "read(): velocity");
    } else {
      p = vec3(r, "read(): position");
    }
    s = device::ToolSample{};
    s.t = t_;
    s.sequence = ++sequence_;
    s.p_DT = p;
    s.v_DT = v;
  });
}

bool PyDevice::write(const device::ToolCommand& c) noexcept {
  return call("write", [&] {
    py::array_t<double> f(3);
    for (int k = 0; k < 3; ++k) f.mutable_data()[k] = c.f_D[k];
    obj_.attr("write")(f);
  });
}

bool PyDevice::write_zero() noexcept { return write(device::ToolCommand{}); }

bool PyDevice::advance(double dt) noexcept {
  t_ += dt;
  if (dt > 0.0) {
    call("advance", [&] {
      if (py::hasattr(obj_, "advance")) obj_.attr("advance")(dt);
    });
  }
  return true;  // virtual time, always
}

}  // namespace hapto::python
