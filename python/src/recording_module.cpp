// recording_module.cpp: hapto.read_recording(path): a recording (`hapto run --record`) as
// numpy structured arrays, one record per tick and per physics step, read by the same
// engine::read_recording as `hapto replay` (hapto.InputError with its message for a bad
// file). The fields are those of engine::TickRecord and engine::StepRecord, by name.
#include <cstring>

#include "bindings.hpp"
#include "hapto/engine/haptics/recording.hpp"

namespace hapto::python {

namespace {

// the dtype of a tick: the fields of engine::TickRecord, its samples and commands nested
py::object tick_dtype(const py::module_& np) {
  using py::make_tuple;
  py::list sample, sent, tool, tool_sent, tick;
  sample.append(make_tuple("t", "f8"));
  sample.append(make_tuple("sequence", "u4"));
  sample.append(make_tuple("status", "u4"));
  for (const char* k : {"alpha", "alpha_dot", "wrist", "wrist_dot"})
    sample.append(make_tuple(k, "f8", make_tuple(3)));
  sample.append(make_tuple("gripper", "f8"));
  sample.append(make_tuple("gripper_dot", "f8"));
  sent.append(make_tuple("tau", "f8", make_tuple(3)));
  sent.append(make_tuple("gripper_tau", "f8"));
  tool.append(make_tuple("t", "f8"));
  tool.append(make_tuple("sequence", "u4"));
  tool.append(make_tuple("status", "u4"));
  tool.append(make_tuple("p_DT", "f8", make_tuple(3)));
  tool.append(make_tuple("R_DT", "f8", make_tuple(3, 3)));
  tool.append(make_tuple("v_DT", "f8", make_tuple(3)));
  tool.append(make_tuple("w_DT", "f8", make_tuple(3)));
  tool.append(make_tuple("gripper_rad", "f8"));
  tool.append(make_tuple("gripper_rate_rad_per_s", "f8"));
  tool_sent.append(make_tuple("f_D", "f8", make_tuple(3)));
  tool_sent.append(make_tuple("tau_D", "f8", make_tuple(3)));
  tool_sent.append(make_tuple("gripper_force_n", "f8"));
  tool_sent.append(make_tuple("weight_hold", "f8"));
  tick.append(make_tuple("tick", "u8"));
  tick.append(make_tuple("cartesian", "?"));
  tick.append(make_tuple("sample", sample));
  tick.append(make_tuple("sent", sent));
  tick.append(make_tuple("tool", tool));
  tick.append(make_tuple("tool_sent", tool_sent));
  tick.append(make_tuple("poses_step", "u8"));
  tick.append(make_tuple("flags", "u4"));
  return np.attr("dtype")(tick);
}

// one field of a structured array (a view), "sample.alpha" walking into nested ones
py::array field(const py::array& a, std::initializer_list<const char*> path) {
  py::object v = a;
  for (const char* k : path) v = v[py::str(k)];
  return py::reinterpret_borrow<py::array>(v);
}

template <typename T, typename Get>
void fill(const py::array& a, std::initializer_list<const char*> path, std::size_t n, Get get) {
  py::array f = field(a, path);
  auto m = f.mutable_unchecked<T, 1>();
  for (std::size_t i = 0; i < n; ++i) m(static_cast<py::ssize_t>(i)) = get(i);
}

template <typename Get>
void fill3(const py::array& a, std::initializer_list<const char*> path, std::size_t n, Get get) {
  py::array f = field(a, path);
  auto m = f.mutable_unchecked<double, 2>();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d v = get(i);
    for (int k = 0; k < 3; ++k) m(static_cast<py::ssize_t>(i), k) = v[k];
  }
}

py::dict read(py::handle path_arg) {
  const std::string path = text_arg(path_arg, "read_recording", "path");
  engine::Recording r;
  {
    py::gil_scoped_release nogil;
    r = engine::read_recording(path);  // hapto::InputError: hapto.InputError
  }
  const py::module_ np = py::module_::import("numpy");
  const std::vector<engine::TickRecord>& t = r.ticks;
  const std::size_t n = t.size();
  py::array ticks = np.attr("zeros")(n, tick_dtype(np));
  fill<std::uint64_t>(ticks, {"tick"}, n, [&](std::size_t i) { return t[i].tick; });
  fill<bool>(ticks, {"cartesian"}, n, [&](std::size_t i) { return t[i].cartesian; });
  fill<double>(ticks, {"sample", "t"}, n, [&](std::size_t i) { return t[i].sample.t; });
  fill<std::uint32_t>(ticks, {"sample", "sequence"}, n,
                      [&](std::size_t i) { return t[i].sample.sequence; });
  fill<std::uint32_t>(ticks, {"sample", "status"}, n,
                      [&](std::size_t i) { return t[i].sample.status; });
  fill3(ticks, {"sample", "alpha"}, n, [&](std::size_t i) { return t[i].sample.alpha; });
  fill3(ticks, {"sample", "alpha_dot"}, n, [&](std::size_t i) { return t[i].sample.alpha_dot; });
  fill3(ticks, {"sample", "wrist"}, n, [&](std::size_t i) { return t[i].sample.wrist; });
  fill3(ticks, {"sample", "wrist_dot"}, n, [&](std::size_t i) { return t[i].sample.wrist_dot; });
  fill<double>(ticks, {"sample", "gripper"}, n, [&](std::size_t i) { return t[i].sample.gripper; });
  fill<double>(ticks, {"sample", "gripper_dot"}, n,
               [&](std::size_t i) { return t[i].sample.gripper_dot; });
  fill3(ticks, {"sent", "tau"}, n, [&](std::size_t i) { return t[i].sent.tau; });
  fill<double>(ticks, {"sent", "gripper_tau"}, n,
               [&](std::size_t i) { return t[i].sent.gripper_tau; });
  fill<double>(ticks, {"tool", "t"}, n, [&](std::size_t i) { return t[i].tool.t; });
  fill<std::uint32_t>(ticks, {"tool", "sequence"}, n,
                      [&](std::size_t i) { return t[i].tool.sequence; });
  fill<std::uint32_t>(ticks, {"tool", "status"}, n,
                      [&](std::size_t i) { return t[i].tool.status; });
  fill3(ticks, {"tool", "p_DT"}, n, [&](std::size_t i) { return t[i].tool.p_DT; });
  {
    py::array f = field(ticks, {"tool", "R_DT"});
    auto m = f.mutable_unchecked<double, 3>();
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m(static_cast<py::ssize_t>(i), a, b) = t[i].tool.R_DT(a, b);
  }
  fill3(ticks, {"tool", "v_DT"}, n, [&](std::size_t i) { return t[i].tool.v_DT; });
  fill3(ticks, {"tool", "w_DT"}, n, [&](std::size_t i) { return t[i].tool.w_DT; });
  fill<double>(ticks, {"tool", "gripper_rad"}, n,
               [&](std::size_t i) { return t[i].tool.gripper_rad; });
  fill<double>(ticks, {"tool", "gripper_rate_rad_per_s"}, n,
               [&](std::size_t i) { return t[i].tool.gripper_rate_rad_per_s; });
  fill3(ticks, {"tool_sent", "f_D"}, n, [&](std::size_t i) { return t[i].tool_sent.f_D; });
  fill3(ticks, {"tool_sent", "tau_D"}, n, [&](std::size_t i) { return t[i].tool_sent.tau_D; });
  fill<double>(ticks, {"tool_sent", "gripper_force_n"}, n,
               [&](std::size_t i) { return t[i].tool_sent.gripper_force_n; });
  fill<double>(ticks, {"tool_sent", "weight_hold"}, n,
               [&](std::size_t i) { return t[i].tool_sent.weight_hold; });
  fill<std::uint64_t>(ticks, {"poses_step"}, n, [&](std::size_t i) { return t[i].poses_step; });
  fill<std::uint32_t>(ticks, {"flags"}, n, [&](std::size_t i) { return t[i].flags; });

  py::list step_fields;
  step_fields.append(py::make_tuple("step", "u8"));
  step_fields.append(py::make_tuple("impulses_tick", "u8"));
  const std::size_t ns = r.steps.size();
  py::array steps = np.attr("zeros")(ns, np.attr("dtype")(step_fields));
  fill<std::uint64_t>(steps, {"step"}, ns, [&](std::size_t i) { return r.steps[i].step; });
  fill<std::uint64_t>(steps, {"impulses_tick"}, ns,
                      [&](std::size_t i) { return r.steps[i].impulses_tick; });

  using namespace pybind11::literals;
  return py::dict("scene"_a = r.header.scene, "device"_a = r.header.device,
                  "haptic_rate_hz"_a = r.header.haptic_rate_hz,
                  "physics_step_s"_a = r.header.physics_step_s, "physics"_a = r.header.physics,
                  "truncated"_a = r.truncated, "ticks"_a = ticks, "steps"_a = steps);
}

}  // namespace

void init_recording(py::module_& m) {
  m.def("read_recording", &read, py::arg("path"),
        "a recording (hapto run --record): a dict of its header (scene, device, "
        "haptic_rate_hz, physics_step_s, physics), truncated, and the structured arrays "
        "ticks and steps");
}

}  // namespace hapto::python
