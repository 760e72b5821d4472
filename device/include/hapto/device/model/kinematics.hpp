// kinematics.hpp: closed-form delta kinematics after section II-B/C of the paper.
//
// Chain i lives in its own frame C_i = Rot_x(phi_i) applied to chain 1 (eq. 1). In the
// chain-1 frame the actuated joint sits at (0, 0, a), the capstan turns about y by
// alpha (measured from z), the elbow is at (R sin a, 0, a + R cos a), and the rod end
// on the platform is at p + (0, 0, b). Eq. (2) follows: |p + b z - elbow| = l. Moving
// the platform radius to the base side gives one sphere per chain, centred at
//   s_i(alpha_i) = Rot_x(phi_i) (R sin alpha_i, 0, a - b + R cos alpha_i),
// of radius l; forward kinematics intersects the three spheres.
#pragma once

#include <cmath>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "hapto/device/model/model.hpp"

namespace hapto::device {

enum class KinStatus {
  ok = 0,
  unreachable,    // the spheres do not meet / the point is out of every arm's reach
  singular,       // at or too near a singular configuration
  out_of_limits,  // reachable only with a joint beyond its limit
  not_finite,     // NaN or Inf in the input
};
const char* to_string(KinStatus s);

template <typename T>
using Vec3 = Eigen::Matrix<T, 3, 1>;

struct FkResult {
  KinStatus status = KinStatus::ok;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // p_DP: platform centre in D [m]
};

struct IkResult {
  KinStatus status = KinStatus::ok;
  Eigen::Vector3d alpha = Eigen::Vector3d::Zero();  // [rad]
};

// rotation of chain frame i about the delta axis x, eq. (1); computed once
const Eigen::Matrix3d& chain_rotation(int i);

// sphere centre s_i (elbow shifted by the platform radius) in D
template <typename T>
Vec3<T> sphere_centre(const DeltaGeometry& g, int i, const T& alpha) {
  using std::cos;
  using std::sin;
  const Vec3<T> local(g.R * sin(alpha), T(0.0), (g.a - g.b) + g.R * cos(alpha));
  return chain_rotation(i).cast<T>() * local;
}

// elbow point (capstan-parallelogram joint) in D
Eigen::Vector3d elbow_point(const DeltaGeometry& g, int i, double alpha);

// forward kinematics in closed form, templated so that the reference model can
// differentiate it automatically. Returns false when the spheres do not meet or the
// three centres are collinear; p is then left unchanged. height (optional) receives the
// distance of p from the plane of the centres, which vanishes at the singularity.
template <typename T>
bool forward_kinematics_t(const DeltaGeometry& g, const Vec3<T>& alpha, Vec3<T>& p,
                          T* height = nullptr, double rel_singular_tol = 1e-9) {
  using std::sqrt;
  const Vec3<T> s0 = sphere_centre(g, 0, alpha[0]);
  const Vec3<T> u = sphere_centre(g, 1, alpha[1]) - s0;
  const Vec3<T> v = sphere_centre(g, 2, alpha[2]) - s0;
  const Vec3<T> w = u.cross(v);
  const T w2 = w.squaredNorm();
  // collinear centres: the circumcircle does not exist
  const double scale2 = g.l * g.l;
  if (!(w2 > T(rel_singular_tol * scale2 * scale2))) return false;
  // circumcentre c of the triangle of centres, in its plane
  const Vec3<T> c = s0 + (u.squaredNorm() * v.cross(w) + v.squaredNorm() * w.cross(u)) / (2.0 * w2);
  const T rho2 = (c - s0).squaredNorm();
  const T h2 = T(g.l * g.l) - rho2;
  if (!(h2 >= T(0.0))) return false;
  // the platform lies on the +x side of the plane of the elbows
  Vec3<T> n = w / sqrt(w2);
  if (n[0] < T(0.0)) n = -n;
  const T h = sqrt(h2);
  p = c + h * n;
  if (height != nullptr) *height = h;
  return true;
}

// forward kinematics with a status; singular when the platform lies in the plane of
// the sphere centres (within rel_tol of l)
FkResult forward_kinematics(const DeltaGeometry& g, const Eigen::Vector3d& alpha);

// how far past a joint limit a measured angle may read before it is a fault: the
// mechanical stops give a little, and the encoders count it [rad]
inline constexpr double kJointLimitMarginRad = 0.05;

// true when every angle lies within [min - margin, max + margin]
bool within_limits(const Eigen::Vector3d& value, const Eigen::Vector3d& min,
                   const Eigen::Vector3d& max, double margin = kJointLimitMarginRad) noexcept;

// forward kinematics of measured angles: out_of_limits for a joint angle beyond the
// model's limits (with kJointLimitMarginRad), which no mechanism in one piece reads; an
// angle 2 pi beyond its stop would otherwise give the same, plausible, pose
FkResult forward_kinematics(const DeltaGeometry& g, const Eigen::Vector3d& alpha,
                            const JointLimits& limits);

// inverse kinematics of each chain; the elbow-out branch. Checks joint limits when
// limits is given.
IkResult inverse_kinematics(const DeltaGeometry& g, const Eigen::Vector3d& p,
                            const JointLimits* limits = nullptr);

// Jacobian dp/dalpha from the loop-closure constraints |p - s_i| = l, eqs. (4)-(6):
// V J = D with rows v_i = p - s_i and D = diag(v_i . ds_i/dalpha_i). See
// docs/kinematics.md for the sign and offset corrections to the printed (5).
Eigen::Matrix3d jacobian(const DeltaGeometry& g, const Eigen::Vector3d& alpha,
                         const Eigen::Vector3d& p);

// time derivative of the Jacobian along alpha_dot (for C of eq. 9)
Eigen::Matrix3d jacobian_dot(const DeltaGeometry& g, const Eigen::Vector3d& alpha,
                             const Eigen::Vector3d& p, const Eigen::Vector3d& alpha_dot);

// 2-norm condition number of J (ratio of largest to smallest singular value)
double condition_number(const Eigen::Matrix3d& J);

// passive joint angles of eq. (2) for chain i: beta (about the elbow axis) and gamma
// (between the local y axis and the rod), from the rod direction
struct PassiveAngles {
  double beta = 0.0, gamma = 0.0;
};
PassiveAngles passive_angles(const DeltaGeometry& g, int i, double alpha, const Eigen::Vector3d& p);

}  // namespace hapto::device
