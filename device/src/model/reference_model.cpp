// reference_model.cpp: potential energy of every link, differentiated automatically.
#include "hapto/device/model/reference_model.hpp"

#include <unsupported/Eigen/AutoDiff>

#include "hapto/device/model/wrist.hpp"

namespace hapto::device {

namespace {

using Ad = Eigen::AutoDiffScalar<Eigen::Vector3d>;
using Mat3 = Eigen::Matrix3d;

template <typename T>
Eigen::Matrix<T, 3, 3> rot_x(const T& t) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 3, 3> m;
  m << T(1.0), T(0.0), T(0.0), T(0.0), cos(t), -sin(t), T(0.0), sin(t), cos(t);
  return m;
}

template <typename T>
Eigen::Matrix<T, 3, 3> rot_y(const T& t) {
  using std::cos;
  using std::sin;
  Eigen::Matrix<T, 3, 3> m;
  m << cos(t), T(0.0), sin(t), T(0.0), T(1.0), T(0.0), -sin(t), T(0.0), cos(t);
  return m;
}

// potential energy m g z of one body whose com is com_L in a frame (R_DL, p_DL)
template <typename T>
T body_potential(const LinkBody& body, double scale, double gravity,
                 const Eigen::Matrix<T, 3, 3>& R_DL, const Vec3<T>& p_DL) {
  const Vec3<T> p_com = p_DL + R_DL * body.com.cast<T>();
  return T(body.mass * scale * gravity) * p_com.z();
}

// total potential energy through the full kinematics; false where FK fails
template <typename T>
bool potential(const DeviceModel& model, const Vec3<T>& alpha, const Eigen::Vector3d& theta, T& V) {
  using std::acos;
  using std::atan2;
  using std::cos;
  using std::sin;
  const DeltaGeometry& g = model.geometry;
  const ReferenceBodies& rb = model.reference;
  const double gz = model.gravity;
  Vec3<T> p;
  if (!forward_kinematics_t<T>(g, alpha, p)) return false;
  V = T(0.0);
  for (int i = 0; i < 3; ++i) {
    const double k = rb.chain_mass_scale[i];
    const Mat3 R_DC = chain_rotation(i);
    const Eigen::Matrix<T, 3, 3> R_DCt = R_DC.cast<T>();
    // capstan and the proximal bar turn with alpha_i about y of C_i
    const Eigen::Matrix<T, 3, 3> R_DK = R_DCt * rot_y(alpha[i]);
    const Vec3<T> p_DK = (R_DC * Eigen::Vector3d(0.0, 0.0, g.a)).cast<T>();
    V += body_potential(rb.capstan, k, gz, R_DK, p_DK);
    V += body_potential(rb.proximal_link, k, gz, R_DK, p_DK);
    // passive angles beta_i, gamma_i from the rod direction in C_i, eq. (2)
    const Vec3<T> elbow_C(T(g.R) * sin(alpha[i]), T(0.0), T(g.a) + T(g.R) * cos(alpha[i]));
    const Vec3<T> end_C = R_DCt.transpose() * p + Vec3<T>(T(0.0), T(0.0), T(g.b));
    const Vec3<T> u = (end_C - elbow_C) / T(g.l);
    const T gamma = acos(u.y());
    const T beta = atan2(u.x(), u.z());
    const Eigen::Matrix<T, 3, 3> R_DR = R_DCt * rot_y(beta) * rot_x(gamma);
    // the two rods of the parallelogram, spaced along y of C_i
    for (const double side : {-0.5, 0.5}) {
      const Vec3<T> origin_C = elbow_C + Vec3<T>(T(0.0), T(side * rb.rod_spacing), T(0.0));
      V += body_potential(rb.rod, k, gz, R_DR, Vec3<T>(R_DCt * origin_C));
    }
    // distal bar rides on the platform
    V += body_potential(rb.distal_link, k, gz, R_DCt, Vec3<T>(R_DCt * end_C));
  }
  // platform, wrist links and handle: rotations do not depend on alpha
  const Eigen::Matrix<T, 3, 3> I3 = Eigen::Matrix<T, 3, 3>::Identity();
  V += body_potential(rb.platform, 1.0, gz, I3, p);
  const Mat3 R1 = Eigen::AngleAxisd(theta.x(), Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Mat3 R2 = R1 * Eigen::AngleAxisd(theta.y(), Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Mat3 R3 = wrist_rotation(theta);
  V += body_potential(rb.wrist[0], 1.0, gz, Eigen::Matrix<T, 3, 3>(R1.cast<T>()), p);
  V += body_potential(rb.wrist[1], 1.0, gz, Eigen::Matrix<T, 3, 3>(R2.cast<T>()), p);
  V += body_potential(rb.wrist[2], 1.0, gz, Eigen::Matrix<T, 3, 3>(R3.cast<T>()), p);
  V += body_potential(rb.handle, 1.0, gz, Eigen::Matrix<T, 3, 3>(R3.cast<T>()), p);
  return true;
}

}  // namespace

ReferenceGravity reference_gravity(const DeviceModel& model, const Eigen::Vector3d& alpha,
                                   const Eigen::Vector3d& theta) {
  ReferenceGravity out;
  if (!alpha.allFinite() || !theta.allFinite()) {
    out.status = KinStatus::not_finite;
    return out;
  }
  // seed each alpha_i with the unit derivative e_i
  Vec3<Ad> a;
  for (int i = 0; i < 3; ++i) a[i] = Ad(alpha[i], 3, i);
  Ad V;
  if (!potential<Ad>(model, a, theta, V)) {
    out.status = KinStatus::unreachable;
    return out;
  }
  out.potential = V.value();
  out.tau = V.derivatives();
  return out;
}

double reference_total_mass(const DeviceModel& model) {
  const ReferenceBodies& rb = model.reference;
  double chains = 0.0;
  for (double k : rb.chain_mass_scale) {
    chains +=
        k * (rb.capstan.mass + rb.proximal_link.mass + 2.0 * rb.rod.mass + rb.distal_link.mass);
  }
  double m = chains + rb.platform.mass + rb.handle.mass;
  for (const LinkBody& w : rb.wrist) m += w.mass;
  return m;
}

}  // namespace hapto::device
