// wrist.cpp: eq. (3) term by term.
#include "hapto/device/model/wrist.hpp"

#include <cmath>

namespace hapto::device {

Eigen::Matrix3d wrist_rotation(const Eigen::Vector3d& theta) {
  const double cx = std::cos(theta.x()), sx = std::sin(theta.x());
  const double cy = std::cos(theta.y()), sy = std::sin(theta.y());
  const double cz = std::cos(theta.z()), sz = std::sin(theta.z());
  Eigen::Matrix3d R;
  R << cy * cz, -cy * sz, sy,                                    //
      cx * sz + sx * sy * cz, cx * cz - sx * sy * sz, -sx * cy,  //
      sx * sz - cx * sy * cz, sx * cz + cx * sy * sz, cx * cy;
  return R;
}

}  // namespace hapto::device
