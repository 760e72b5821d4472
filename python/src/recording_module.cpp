// recording_module.cpp: hapto.read_recording(path): a recording (`hapto run --record`) as
// numpy structured arrays, one record per tick and per physics step, read by the same
// engine::read_recording as `hapto replay` (hapto.InputError with its message for a bad
// file). The fields are those of engine::TickRecord and engine::StepRecord, by name.
#include <cstring>
#include <type_traits>
#include <utility>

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

// the members of one part of each record (sample, sent, tool, tool_sent) into its fields
template <typename S, typename M, typename Part>
void members(const py::array& a, const char* part, std::size_t n, Part get,
             std::initializer_list<std::pair<const char*, M S::*>> list) {
  for (const auto& [key, member] : list) {
    if constexpr (std::is_same_v<M, Eigen::Vector3d>) {
      fill3(a, {part, key}, n, [&](std::size_t i) { return get(i).*member; });
    } else {
      fill<M>(a, {part, key}, n, [&](std::size_t i) { return get(i).*member; });
    }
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
  // the samples and commands, member by member, in the dtype's nested fields
  using JS = device::JointSample;
  using JC = device::JointCommand;
  using TS = device::ToolSample;
  using TC = device::ToolCommand;
  using V = Eigen::Vector3d;
  const auto sample = [&](std::size_t i) -> const JS& { return t[i].sample; };
  const auto sent = [&](std::size_t i) -> const JC& { return t[i].sent; };
  const auto tool = [&](std::size_t i) -> const TS& { return t[i].tool; };
  const auto tool_sent = [&](std::size_t i) -> const TC& { return t[i].tool_sent; };
  members<JS, double>(
      ticks, "sample", n, sample,
      {{"t", &JS::t}, {"gripper", &JS::gripper}, {"gripper_dot", &JS::gripper_dot}});
  members<JS, std::uint32_t>(ticks, "sample", n, sample,
                             {{"sequence", &JS::sequence}, {"status", &JS::status}});
  members<JS, V>(ticks, "sample", n, sample,
                 {{"alpha", &JS::alpha},
                  {"alpha_dot", &JS::alpha_dot},
                  {"wrist", &JS::wrist},
                  {"wrist_dot", &JS::wrist_dot}});
  members<JC, V>(ticks, "sent", n, sent, {{"tau", &JC::tau}});
  members<JC, double>(ticks, "sent", n, sent, {{"gripper_tau", &JC::gripper_tau}});
  members<TS, double>(ticks, "tool", n, tool,
                      {{"t", &TS::t},
                       {"gripper_rad", &TS::gripper_rad},
                       {"gripper_rate_rad_per_s", &TS::gripper_rate_rad_per_s}});
  members<TS, std::uint32_t>(ticks, "tool", n, tool,
                             {{"sequence", &TS::sequence}, {"status", &TS::status}});
  members<TS, V>(ticks, "tool", n, tool,
                 {{"p_DT", &TS::p_DT}, {"v_DT", &TS::v_DT}, {"w_DT", &TS::w_DT}});
  {
    py::array f = field(ticks, {"tool", "R_DT"});
    auto m = f.mutable_unchecked<double, 3>();
    for (std::size_t i = 0; i < n; ++i)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) m(static_cast<py::ssize_t>(i), a, b) = t[i].tool.R_DT(a, b);
  }
  members<TC, V>(ticks, "tool_sent", n, tool_sent, {{"f_D", &TC::f_D}, {"tau_D", &TC::tau_D}});
  members<TC, double>(
      ticks, "tool_sent", n, tool_sent,
      {{"gripper_force_n", &TC::gripper_force_n}, {"weight_hold", &TC::weight_hold}});
  fill<std::uint64_t>(ticks, {"poses_step"}, n, [&](std::size_t i) { return t[i].poses_step; });
  fill<std::uint32_t>(ticks, {"flags"}, n, [&](std::size_t i) { return t[i].flags; });

  py::list step_fields;
  step_fields.append(py::make_tuple("step", "u8"));
  step_fields.append(py::make_tuple("impulses_tick", "u8"));
  step_fields.append(py::make_tuple("state_tick", "u8"));
  const std::size_t ns = r.steps.size();
  py::array steps = np.attr("zeros")(ns, np.attr("dtype")(step_fields));
  fill<std::uint64_t>(steps, {"step"}, ns, [&](std::size_t i) { return r.steps[i].step; });
  fill<std::uint64_t>(steps, {"impulses_tick"}, ns,
                      [&](std::size_t i) { return r.steps[i].impulses_tick; });
  fill<std::uint64_t>(steps, {"state_tick"}, ns,
                      [&](std::size_t i) { return r.steps[i].state_tick; });

  py::list surface_fields;
  surface_fields.append(py::make_tuple("tick", "u8"));
  surface_fields.append(py::make_tuple("channel", "u4"));
  surface_fields.append(py::make_tuple("publication", "u8"));
  const std::size_t nf = r.surfaces.size();
  py::array surfaces = np.attr("zeros")(nf, np.attr("dtype")(surface_fields));
  fill<std::uint64_t>(surfaces, {"tick"}, nf, [&](std::size_t i) { return r.surfaces[i].tick; });
  fill<std::uint32_t>(surfaces, {"channel"}, nf,
                      [&](std::size_t i) { return r.surfaces[i].channel; });
  fill<std::uint64_t>(surfaces, {"publication"}, nf,
                      [&](std::size_t i) { return r.surfaces[i].publication; });

  using namespace pybind11::literals;
  return py::dict(
      "scene"_a = r.header.scene, "device"_a = r.header.device,
      "haptic_rate_hz"_a = r.header.haptic_rate_hz, "physics_step_s"_a = r.header.physics_step_s,
      "physics"_a = r.header.physics, "hand"_a = r.header.hand, "hands"_a = r.header.hands,
      "run_id"_a = r.header.run_id, "version"_a = r.header.version, "truncated"_a = r.truncated,
      "ticks"_a = ticks, "steps"_a = steps, "surfaces"_a = surfaces);
}

}  // namespace

void init_recording(py::module_& m) {
  m.def("read_recording", &read, py::arg("path"),
        "a recording (hapto run --record): a dict of its header (scene, device, "
        "haptic_rate_hz, physics_step_s, physics, hand, hands, run_id), truncated, and the "
        "structured arrays ticks and steps");
}

}  // namespace hapto::python
