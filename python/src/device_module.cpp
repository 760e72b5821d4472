// device_module.cpp: hapto.device: a device model and its kinematics, gravity torque and
// force capability, each over one pose (3,) or many (N, 3), looped in C++ without the GIL.
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "bindings.hpp"
#include "hapto/device/model/capability.hpp"
#include "hapto/device/model/gravity.hpp"
#include "hapto/device/model/kinematics.hpp"
#include "hapto/device/model/model_io.hpp"
#include "hapto/lab/report.hpp"

namespace hapto::python {

namespace {

using device::KinStatus;
using Vec = Eigen::Map<const Eigen::Vector3d>;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

struct Model {
  device::DeviceModel model;
  device::LumpedGravity gravity;
  explicit Model(device::DeviceModel m)
      : model(std::move(m)), gravity(device::LumpedGravity::from_point_mass(model)) {}
};

// per pose: a status code (KinStatus, 0 = ok), shape () for one pose or (N,)
py::array_t<std::int8_t> new_status(const Poses& in) {
  return in.single ? py::array_t<std::int8_t>(std::vector<py::ssize_t>{})
                   : py::array_t<std::int8_t>(static_cast<py::ssize_t>(in.n));
}

void put(double* out, const Eigen::Vector3d& v) {
  for (int k = 0; k < 3; ++k) out[k] = v[k];
}
void put_nan(double* out, int count) {
  for (int k = 0; k < count; ++k) out[k] = kNaN;
}

py::tuple fk(const Model& m, py::handle alpha) {
  const Poses in = as_poses(alpha, "alpha");
  py::array_t<double> p = new_array(in.n, {3}, in.single);
  py::array_t<std::int8_t> status = new_status(in);
  double* out = p.mutable_data();
  std::int8_t* st = status.mutable_data();
  const double* a = in.data();
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < in.n; ++i) {
      const device::FkResult r =
          device::forward_kinematics(m.model.geometry, Vec(a + 3 * i), m.model.limits);
      st[i] = static_cast<std::int8_t>(r.status);
      if (r.status == KinStatus::ok)
        put(out + 3 * i, r.p);
      else
        put_nan(out + 3 * i, 3);
    }
  }
  return py::make_tuple(p, status);
}

py::tuple ik(const Model& m, py::handle position) {
  const Poses in = as_poses(position, "p");
  py::array_t<double> alpha = new_array(in.n, {3}, in.single);
  py::array_t<std::int8_t> status = new_status(in);
  double* out = alpha.mutable_data();
  std::int8_t* st = status.mutable_data();
  const double* p = in.data();
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < in.n; ++i) {
      const device::IkResult r =
          device::inverse_kinematics(m.model.geometry, Vec(p + 3 * i), &m.model.limits);
      st[i] = static_cast<std::int8_t>(r.status);
      if (r.status == KinStatus::ok)
        put(out + 3 * i, r.alpha);
      else
        put_nan(out + 3 * i, 3);
    }
  }
  return py::make_tuple(alpha, status);
}

// J(alpha) (row-major 3x3) and, with gravity, G(alpha); NaN where FK fails
template <bool kGravity>
py::array_t<double> per_pose(const Model& m, py::handle alpha) {
  const Poses in = as_poses(alpha, "alpha");
  py::array_t<double> r =
      kGravity ? new_array(in.n, {3}, in.single) : new_array(in.n, {3, 3}, in.single);
  double* out = r.mutable_data();
  const double* a = in.data();
  const int width = kGravity ? 3 : 9;
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < in.n; ++i) {
      double* o = out + width * i;
      const Vec al(a + 3 * i);
      const device::FkResult f = device::forward_kinematics(m.model.geometry, al);
      if (f.status != KinStatus::ok) {
        put_nan(o, width);
        continue;
      }
      const Eigen::Matrix3d J = device::jacobian(m.model.geometry, al, f.p);
      if constexpr (kGravity) {
        put(o, m.gravity.torque(al, J));
      } else {
        for (int row = 0; row < 3; ++row)
          for (int col = 0; col < 3; ++col) o[3 * row + col] = J(row, col);
      }
    }
  }
  return r;
}

// the largest continuous force along +x, -x, +y, -y, +z, -z at p (gravity compensated,
// the joints at their nominal torque); NaN where p has no IK inside the limits
py::array_t<double> capability(const Model& m, py::handle position) {
  const Poses in = as_poses(position, "p");
  py::array_t<double> r = new_array(in.n, {6}, in.single);
  double* out = r.mutable_data();
  const double* p = in.data();
  {
    py::gil_scoped_release nogil;
    for (std::size_t i = 0; i < in.n; ++i) {
      const Vec pi(p + 3 * i);
      const device::IkResult ikr =
          device::inverse_kinematics(m.model.geometry, pi, &m.model.limits);
      if (ikr.status != KinStatus::ok) {
        put_nan(out + 6 * i, 6);
        continue;
      }
      const Eigen::Matrix3d J = device::jacobian(m.model.geometry, ikr.alpha, pi);
      const device::AxisForces f =
          device::max_axis_forces(m.gravity.torque(ikr.alpha, J), J, m.model.joint_torque_nominal);
      for (int k = 0; k < 6; ++k) out[6 * i + k] = f.n[static_cast<std::size_t>(k)];
    }
  }
  return r;
}

py::array_t<double> vec(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  put(a.mutable_data(), v);
  return a;
}

// the dict of `hapto device report --json` (cli/device_commands.cpp), key for key
py::dict report(const Model& d) {
  lab::DeviceReport r;
  {
    py::gil_scoped_release nogil;
    r = lab::make_device_report(d.model);
  }
  const device::DeviceModel& m = d.model;
  py::dict j, g, w, cap;
  j["model"] = m.name;
  j["model_source"] = m.source;
  g["a_m"] = m.geometry.a;
  g["b_m"] = m.geometry.b;
  g["capstan_radius_m"] = m.geometry.R;
  g["rod_length_m"] = m.geometry.l;
  j["geometry"] = g;
  w["centre_m"] = vec(m.workspace.centre);
  w["half_extent_m"] = vec(m.workspace.half_extent);
  w["reachable"] = r.workspace_reach.ok;
  w["min_joint_margin_rad"] = r.workspace_reach.min_joint_margin_rad;
  w["max_condition_number"] = r.workspace_reach.max_condition;
  w["paper_points_reachable"] = r.paper_points_reach.ok;
  j["workspace"] = w;
  j["fk_roundtrip_max_error_m"] = r.fk_roundtrip_max_error_m;
  j["jacobian_fd_max_rel_error"] = r.jacobian_fd_max_rel_error;
  j["jacobian_condition_max"] = r.jacobian_condition_max;
  j["gravity_max_torque_error_nm"] = r.gravity_max_torque_error_nm;
  j["gravity_max_torque_error_pct"] = r.gravity_max_torque_error_pct;
  j["actuation_torque_max_nm"] = r.actuation_torque_max_nm;
  j["identified_max_torque_error_nm"] = r.identified_max_torque_error_nm;
  j["identification_poses"] = r.identification.poses;
  for (std::size_t k = 0; k < 6; ++k) cap[device::AxisForces::names[k]] = r.capability_centre.n[k];
  j["capability_centre_n"] = cap;
  j["gravity_load_fig10_n"] = r.gravity_load_fig10_n;
  j["joint_torque_nominal_nm"] = m.joint_torque_nominal;
  j["joint1_opposite_to_joints23"] = r.joint1_opposite_to_joints23;
  return j;
}

}  // namespace

void init_device(py::module_& m) {
  py::tuple names(5);
  for (int s = 0; s <= static_cast<int>(KinStatus::not_finite); ++s) {
    names[static_cast<std::size_t>(s)] = device::to_string(static_cast<KinStatus>(s));
  }
  m.attr("STATUS") = names;
  m.attr("OK") = 0;
  py::tuple axes(6);
  for (std::size_t k = 0; k < 6; ++k) axes[k] = device::AxisForces::names[k];
  m.attr("AXES") = axes;

  py::class_<Model>(m, "DeviceModel",
                    "a device model (device/models/*.yaml); every method takes one pose of "
                    "shape (3,) or N poses of shape (N, 3)")
      .def_property_readonly("name", [](const Model& d) { return d.model.name; })
      .def_property_readonly("source", [](const Model& d) { return d.model.source; })
      .def_property_readonly(
          "geometry",
          [](const Model& d) {
            py::dict g;  // the keys of `hapto device report --json`'s "geometry"
            g["a_m"] = d.model.geometry.a;
            g["b_m"] = d.model.geometry.b;
            g["capstan_radius_m"] = d.model.geometry.R;
            g["rod_length_m"] = d.model.geometry.l;
            return g;
          },
          "the delta's geometry, with the keys of `hapto device report --json`")
      .def_property_readonly(
          "workspace",
          [](const Model& d) {
            py::dict w;
            w["centre_m"] = vec(d.model.workspace.centre);
            w["half_extent_m"] = vec(d.model.workspace.half_extent);
            return w;
          },
          "the workspace box (centre and half extent, device frame)")
      .def_property_readonly("joint_limits_rad",
                             [](const Model& d) {
                               return py::make_tuple(d.model.limits.alpha_min,
                                                     d.model.limits.alpha_max);
                             })
      .def_property_readonly("joint_torque_nominal_nm",
                             [](const Model& d) { return d.model.joint_torque_nominal; })
      .def("fk", &fk, py::arg("alpha"),
           "forward kinematics: (p, status) for joint angles alpha [rad]; p [m] is NaN where "
           "status != OK (hapto.device.STATUS names the codes)")
      .def("ik", &ik, py::arg("p"),
           "inverse kinematics inside the joint limits: (alpha, status) for positions p [m]")
      .def("jacobian", &per_pose<false>, py::arg("alpha"),
           "dp/dalpha, shape (3, 3) or (N, 3, 3); NaN where FK fails")
      .def("gravity_torque", &per_pose<true>, py::arg("alpha"),
           "the joint torques [N m] that hold the device against gravity (point-mass model); "
           "NaN where FK fails")
      .def("capability", &capability, py::arg("p"),
           "the largest continuous force [N] along hapto.device.AXES at positions p, shape (6,) "
           "or (N, 6); NaN where p is out of reach")
      .def("report", &report,
           "the device report: the dict of `hapto device report --json` (workspace, "
           "kinematic checks, gravity-model errors, capability)")
      .def("__repr__", [](const Model& d) {
        return "<hapto.device.DeviceModel '" + d.model.name + "' from " + d.model.source + ">";
      });

  m.def(
      "load_model",
      [](py::object path) {
        if (path.is_none()) return Model(device::default_device_model());
        const std::string file = text_arg(path, "device.load_model", "path");
        py::gil_scoped_release nogil;
        return Model(device::load_device_model(file));
      },
      py::arg("path") = py::none(),
      "a device model from a YAML file, or the embedded delta7 when path is None");
}

}  // namespace hapto::python
