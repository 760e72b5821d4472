// workspace.cpp: grids and reach checks.
#include "hapto/device/model/workspace.hpp"

#include <algorithm>

namespace hapto::device {

std::vector<Eigen::Vector3d> workspace_grid(const Workspace& ws, int n) {
  std::vector<Eigen::Vector3d> out;
  if (n < 2) return {ws.centre};
  out.reserve(static_cast<std::size_t>(n * n * n));
  const Eigen::Vector3d lo = ws.centre - ws.half_extent;
  const Eigen::Vector3d step = 2.0 * ws.half_extent / (n - 1);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) out.push_back(lo + Eigen::Vector3d(i, j, k).cwiseProduct(step));
  return out;
}

ReachReport check_reach(const DeviceModel& model, const std::vector<Eigen::Vector3d>& points,
                        double margin_m) {
  ReachReport rep;
  rep.min_joint_margin_rad = std::numeric_limits<double>::infinity();
  const JointLimits& lim = model.limits;
  for (const Eigen::Vector3d& centre : points) {
    for (int k = -1; k < 6; ++k) {
      // the point itself, then the six points margin away along the axes
      Eigen::Vector3d p = centre;
      if (k >= 0) p[k / 2] += (k % 2 == 0 ? margin_m : -margin_m);
      const IkResult ik = inverse_kinematics(model.geometry, p, &lim);
      KinStatus st = ik.status;
      if (st == KinStatus::ok) {
        const FkResult fk = forward_kinematics(model.geometry, ik.alpha);
        if (fk.status != KinStatus::ok || (fk.p - p).norm() > 1e-9) st = KinStatus::singular;
      }
      if (st != KinStatus::ok) {
        if (rep.ok) {
          rep.ok = false;
          rep.status = st;
          rep.failing_point = p;
        }
        continue;
      }
      for (int i = 0; i < 3; ++i) {
        rep.min_joint_margin_rad = std::min(
            {rep.min_joint_margin_rad, ik.alpha[i] - lim.alpha_min, lim.alpha_max - ik.alpha[i]});
      }
      const FkResult fk = forward_kinematics(model.geometry, ik.alpha);
      rep.max_condition =
          std::max(rep.max_condition, condition_number(jacobian(model.geometry, ik.alpha, fk.p)));
    }
  }
  return rep;
}

}  // namespace hapto::device
