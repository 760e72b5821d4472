// main.cpp: links hapto::device from the install tree and checks a kinematic round trip.
#include <cstdio>

#include <hapto/device/model/kinematics.hpp>
#include <hapto/device/model/model_io.hpp>

int main() {
  const hapto::device::DeviceModel m = hapto::device::default_device_model();
  const auto ik = hapto::device::inverse_kinematics(m.geometry, m.workspace.centre);
  const auto fk = hapto::device::forward_kinematics(m.geometry, ik.alpha);
  const double err = (fk.p - m.workspace.centre).norm();
  std::printf("consumer: %s round trip %.3g m\n", m.name.c_str(), err);
  return err < 1e-9 ? 0 : 1;
}
