// eval_module.cpp: hapto.eval.gravity/static/tracking(device="sim", quick=False), the
// paper's experiments of section V (`hapto experiment gravity|static|tracking --json`,
// cli/eval_commands.cpp): the same lab::run_*_experiment with the same EvalDef
// (lab::quick_eval_def for quick=True), the CLI's keys in its order, then the curves the
// CLI writes as CSV (Figs. 10-17) as arrays.
#include "bindings.hpp"
#include "hapto/device/model/capability.hpp"
#include "hapto/lab/evaluation.hpp"
#include "interruptible.hpp"

namespace hapto::python {

namespace {

py::array_t<double> arr(const std::vector<double>& v) {
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> arr3(const Eigen::Vector3d& v) {
  return arr(std::vector<double>{v.x(), v.y(), v.z()});
}

struct Experiment {
  py::dict d;
  lab::DeviceFactory make;
  lab::EvalDef def;
};

// the device checked once, now (as the CLI does), so that a bad one fails before any run
Experiment start(const char* which, py::handle device, py::handle quick) {
  const std::string where = std::string("eval.") + which;
  const std::string name = text_arg(device, where.c_str(), "device");
  if (!py::isinstance<py::bool_>(quick))
    throw py::type_error(where + ": quick: expected True or False");
  std::unique_ptr<device::Device> probe;
  try {
    probe = device::open_device(name);
  } catch (const std::exception& e) {  // the name parser's message
    throw py::value_error(where + ": device: " + e.what());
  }
  if (!lab::builtin_force_sensor(*probe))
    throw py::value_error(where + ": device: '" + name +
                          "' has no force sensor: the experiments need the Fig. 9 fixture "
                          "(built into the simulated device)");
  Experiment x;
  x.d["experiment"] = which;
  x.d["device"] = name;
  x.make = [name] { return device::open_device(name); };
  x.def = py::cast<bool>(quick) ? lab::quick_eval_def() : lab::EvalDef{};
  return x;
}

py::dict axis_curves(const std::vector<double>& t, const std::vector<double>& command,
                     const std::vector<double>& measured) {
  py::dict c;
  c["t_s"] = arr(t);
  c["command_n"] = arr(command);
  c["measured_n"] = arr(measured);
  return c;
}

py::dict gravity(py::handle device, py::handle quick) {
  Experiment x = start("gravity", device, quick);
  const lab::GravityResult r = interruptible(
      [make = x.make, def = x.def] { return lab::run_gravity_experiment(make, def); });
  py::dict& d = x.d;
  d["mean_residual_n"] = r.mean_residual_n;
  d["mean_residual_identified_n"] = r.mean_residual_identified_n;
  d["fig10_load_n"] = r.fig10_load_n;
  d["identification_poses"] = r.identification_poses;
  py::list points;
  for (const lab::GravityPoint& p : r.points) {
    using namespace pybind11::literals;
    points.append(py::dict("position_m"_a = arr3(p.p), "before_n"_a = arr3(p.before_n),
                           "residual_mean_n"_a = p.residual_mean_n,
                           "residual_std_n"_a = p.residual_std_n,
                           "residual_identified_mean_n"_a = p.residual_identified_mean_n,
                           "residual_identified_std_n"_a = p.residual_identified_std_n));
  }
  d["points"] = points;
  d["fig10_t_s"] = arr(r.fig10_t_s);  // the Fig. 10 curve (fig10_response.csv)
  d["fig10_fz_n"] = arr(r.fig10_fz_n);
  return d;
}

py::dict static_response(py::handle device, py::handle quick) {
  Experiment x = start("static", device, quick);
  const lab::StaticResult r =
      interruptible([make = x.make, def = x.def] { return lab::run_static_experiment(make, def); });
  py::dict m, axes;
  for (std::size_t k = 0; k < 6; ++k) m[device::AxisForces::names[k]] = r.max_continuous_force_n[k];
  x.d["max_continuous_force_n"] = m;
  for (const lab::StaticAxis& a : r.axes)  // Figs. 12-14 (static_*.csv)
    axes[a.axis.c_str()] = axis_curves(a.t_s, a.command_n, a.measured_n);
  x.d["axes"] = axes;
  return x.d;
}

py::dict tracking(py::handle device, py::handle quick) {
  Experiment x = start("tracking", device, quick);
  const lab::TrackingResult r = interruptible(
      [make = x.make, def = x.def] { return lab::run_tracking_experiment(make, def); });
  py::dict rms, max, axes;
  for (const lab::TrackingAxis& a : r.axes) {
    rms[a.axis.c_str()] = a.rms_error_n;
    max[a.axis.c_str()] = a.max_error_n;
    axes[a.axis.c_str()] = axis_curves(a.t_s, a.command_n, a.measured_n);  // Figs. 15-17
  }
  x.d["rms_error_n"] = rms;
  x.d["max_error_n"] = max;
  x.d["axes"] = axes;
  return x.d;
}

}  // namespace

void init_eval(py::module_& m) {
  const char* doc =
      " (device: sim or sim:MODEL.yaml, a device with the Fig. 9 sensor fixture; quick: the "
      "shorter phases of --quick): the keys of `hapto experiment ... --json`, then the curves "
      "as arrays; Ctrl-C stops it";
  m.def("gravity", &gravity, py::kw_only(), py::arg("device") = "sim", py::arg("quick") = false,
        (std::string("gravity compensation at the Table I points, Figs. 10-11") + doc).c_str());
  m.def("static", &static_response, py::kw_only(), py::arg("device") = "sim",
        py::arg("quick") = false,
        (std::string("the static force response along +-x, +-y, +-z, Figs. 12-14") + doc).c_str());
  m.def("tracking", &tracking, py::kw_only(), py::arg("device") = "sim", py::arg("quick") = false,
        (std::string("force tracking of a triangular wave per axis, Figs. 15-17") + doc).c_str());
}

}  // namespace hapto::python
