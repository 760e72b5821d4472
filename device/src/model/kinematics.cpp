// kinematics.cpp: forward/inverse kinematics and Jacobian of the delta (section II).
#include "hapto/device/model/kinematics.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace hapto::device {

namespace {

// below this fraction of l the platform is taken to lie in the plane of the centres
constexpr double kFkSingularRel = 1e-6;
// IK: |cos| of the half-angle above this is the fold where both branches meet
constexpr double kIkSingularCos = 1.0 - 1e-12;

bool all_finite(const Eigen::Vector3d& v) { return v.allFinite(); }

// derivative of the sphere centre of chain i with respect to alpha_i, eq. (6)
Eigen::Vector3d sphere_centre_d(const DeltaGeometry& g, int i, double alpha) {
  const Eigen::Vector3d local(g.R * std::cos(alpha), 0.0, -g.R * std::sin(alpha));
  return chain_rotation(i) * local;
}

// second derivative, for the Jacobian rate
Eigen::Vector3d sphere_centre_dd(const DeltaGeometry& g, int i, double alpha) {
  const Eigen::Vector3d local(-g.R * std::sin(alpha), 0.0, -g.R * std::cos(alpha));
  return chain_rotation(i) * local;
}

}  // namespace

const Eigen::Matrix3d& chain_rotation(int i) {
  static const std::array<Eigen::Matrix3d, 3> rotations = [] {
    std::array<Eigen::Matrix3d, 3> r;
    for (std::size_t k = 0; k < 3; ++k)
      r[k] = Eigen::AngleAxisd(kChainPhi[k], Eigen::Vector3d::UnitX()).toRotationMatrix();
    return r;
  }();
  return rotations[static_cast<std::size_t>(i)];
}

const char* to_string(KinStatus s) {
  switch (s) {
    case KinStatus::ok:
      return "ok";
    case KinStatus::unreachable:
      return "unreachable";
    case KinStatus::singular:
      return "singular";
    case KinStatus::out_of_limits:
      return "out_of_limits";
    case KinStatus::not_finite:
      return "not_finite";
  }
  return "unknown";
}

Eigen::Vector3d elbow_point(const DeltaGeometry& g, int i, double alpha) {
  const Eigen::Vector3d local(g.R * std::sin(alpha), 0.0, g.a + g.R * std::cos(alpha));
  return chain_rotation(i) * local;
}

FkResult forward_kinematics(const DeltaGeometry& g, const Eigen::Vector3d& alpha) {
  FkResult out;
  if (!all_finite(alpha)) {
    out.status = KinStatus::not_finite;
    return out;
  }
  Eigen::Vector3d p;
  double height = 0.0;  // of p above the plane of the centres
  if (!forward_kinematics_t<double>(g, alpha, p, &height)) {
    out.status = KinStatus::unreachable;
    return out;
  }
  out.p = p;
  // platform (nearly) in the plane of the centres: the x direction is lost
  if (std::abs(height) < kFkSingularRel * g.l) out.status = KinStatus::singular;
  return out;
}

bool within_limits(const Eigen::Vector3d& value, const Eigen::Vector3d& min,
                   const Eigen::Vector3d& max, double margin) noexcept {
  // written so that NaN is outside
  for (int i = 0; i < 3; ++i) {
    if (!(value[i] >= min[i] - margin && value[i] <= max[i] + margin)) return false;
  }
  return true;
}

FkResult forward_kinematics(const DeltaGeometry& g, const Eigen::Vector3d& alpha,
                            const JointLimits& limits) {
  if (alpha.allFinite() && !within_limits(alpha, Eigen::Vector3d::Constant(limits.alpha_min),
                                          Eigen::Vector3d::Constant(limits.alpha_max))) {
    FkResult out;
    out.status = KinStatus::out_of_limits;
    return out;
  }
  return forward_kinematics(g, alpha);
}

IkResult inverse_kinematics(const DeltaGeometry& g, const Eigen::Vector3d& p,
                            const JointLimits* limits) {
  IkResult out;
  if (!all_finite(p)) {
    out.status = KinStatus::not_finite;
    return out;
  }
  const double c = g.a - g.b;
  for (int i = 0; i < 3; ++i) {
    // p in the chain frame; A sin(alpha) + B cos(alpha) = D from |p - s_i|^2 = l^2
    const Eigen::Vector3d q = chain_rotation(i).transpose() * p;
    const double A = 2.0 * g.R * q.x();
    const double B = 2.0 * g.R * (q.z() - c);
    const double D =
        q.x() * q.x() + q.y() * q.y() + (q.z() - c) * (q.z() - c) + g.R * g.R - g.l * g.l;
    const double rho = std::hypot(A, B);
    if (!(rho > 0.0) || std::abs(D) > rho) {
      out.status = KinStatus::unreachable;
      return out;
    }
    const double cos_half = D / rho;
    if (std::abs(cos_half) > kIkSingularCos) out.status = KinStatus::singular;
    // elbow-out branch: the elbow ahead of the line from the joint to p
    out.alpha[i] = std::atan2(A, B) - std::acos(cos_half);
  }
  if (limits != nullptr && out.status == KinStatus::ok) {
    for (int i = 0; i < 3; ++i) {
      if (out.alpha[i] < limits->alpha_min || out.alpha[i] > limits->alpha_max) {
        out.status = KinStatus::out_of_limits;
      }
    }
  }
  return out;
}

Eigen::Matrix3d jacobian(const DeltaGeometry& g, const Eigen::Vector3d& alpha,
                         const Eigen::Vector3d& p) {
  // rows v_i = p - s_i; d/dt |v_i|^2 = 0 gives v_i . p_dot = (v_i . ds_i) alpha_dot_i
  Eigen::Matrix3d V;
  Eigen::Vector3d d;
  for (int i = 0; i < 3; ++i) {
    // s_i and ds_i/dalpha_i from one sine and cosine (the tick's hot path)
    const double sa = std::sin(alpha[i]), ca = std::cos(alpha[i]);
    const Eigen::Matrix3d& Rx = chain_rotation(i);
    const Eigen::Vector3d s_i = Rx * Eigen::Vector3d(g.R * sa, 0.0, (g.a - g.b) + g.R * ca);
    const Eigen::Vector3d ds_i = Rx * Eigen::Vector3d(g.R * ca, 0.0, -g.R * sa);
    const Eigen::Vector3d v = p - s_i;
    V.row(i) = v.transpose();
    d[i] = v.dot(ds_i);
  }
  return V.inverse() * d.asDiagonal();
}

Eigen::Matrix3d jacobian_dot(const DeltaGeometry& g, const Eigen::Vector3d& alpha,
                             const Eigen::Vector3d& p, const Eigen::Vector3d& alpha_dot) {
  // differentiate V J = D: V_dot J + V J_dot = D_dot
  Eigen::Matrix3d V, V_dot;
  Eigen::Vector3d d;
  Eigen::Vector3d d_dot;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d v = p - sphere_centre(g, i, alpha[i]);
    V.row(i) = v.transpose();
    const Eigen::Vector3d ds = sphere_centre_d(g, i, alpha[i]);
    d[i] = v.dot(ds);
  }
  const Eigen::Matrix3d V_inv = V.inverse();
  const Eigen::Matrix3d J = V_inv * d.asDiagonal();
  const Eigen::Vector3d p_dot = J * alpha_dot;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d ds = sphere_centre_d(g, i, alpha[i]);
    const Eigen::Vector3d v_dot = p_dot - ds * alpha_dot[i];
    V_dot.row(i) = v_dot.transpose();
    const Eigen::Vector3d v = V.row(i).transpose();
    d_dot[i] = v_dot.dot(ds) + v.dot(sphere_centre_dd(g, i, alpha[i])) * alpha_dot[i];
  }
  return V_inv * (Eigen::Matrix3d(d_dot.asDiagonal()) - V_dot * J);
}

double condition_number(const Eigen::Matrix3d& J) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(J);
  const Eigen::Vector3d s = svd.singularValues();
  if (!(s[2] > 0.0)) return std::numeric_limits<double>::infinity();
  return s[0] / s[2];
}

PassiveAngles passive_angles(const DeltaGeometry& g, int i, double alpha,
                             const Eigen::Vector3d& p) {
  // rod direction in the chain frame is (sin b sin g, cos g, cos b sin g), eq. (2)
  const Eigen::Vector3d q = chain_rotation(i).transpose() * p;
  const Eigen::Vector3d e(g.R * std::sin(alpha), 0.0, g.a + g.R * std::cos(alpha));
  const Eigen::Vector3d u = (q + Eigen::Vector3d(0.0, 0.0, g.b) - e) / g.l;
  PassiveAngles out;
  out.gamma = std::acos(std::clamp(u.y(), -1.0, 1.0));
  out.beta = std::atan2(u.x(), u.z());
  return out;
}

}  // namespace hapto::device
