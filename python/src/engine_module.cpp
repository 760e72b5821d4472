// engine_module.cpp: hapto.Engine: a scene on the dual-rate engine in virtual time, on a
// simulated device (sim, sim:MODEL.yaml or ideal), frames on demand (frame()). run() and step()
// release the GIL around chunks of ticks and look for Ctrl-C between them (KeyboardInterrupt within
// a few milliseconds); the ticks run so far stay run, and the engine may go on.
#include <pybind11/stl.h>
#include <stdlib.h>  // mkdtemp

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>

#include "bindings.hpp"
#include "hapto/core/errors.hpp"
#include "hapto/core/png_file.hpp"
#include "hapto/device/device_spec.hpp"
#include "hapto/device/kinematic_device.hpp"
#include "hapto/engine/runtime/engine.hpp"
#include "hapto/engine/runtime/run_health.hpp"
#include "hapto/engine/scene/scene_device.hpp"
#include "hapto/view/scene_frames.hpp"
#include "py_device.hpp"
#include "scene.hpp"

namespace hapto::python {

namespace {

constexpr long kChunkTicks = 16;  // ticks between two looks for Ctrl-C

double wall_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// every tick the engine hands out, column by column
struct Trace {
  std::vector<double> t, tool, tool_v, proxy, force, tau;
  std::vector<char> contact;
  engine::TraceFigures figures;  // max force and energy, as `hapto run` figures them
  void add(const engine::HapticState& s) {
    figures.add(s);
    t.push_back(s.t);
    for (int k = 0; k < 3; ++k) {
      tool.push_back(s.tool_W[k]);
      tool_v.push_back(s.tool_v_W[k]);
      proxy.push_back(s.proxy_W[k]);
      force.push_back(s.force_W[k]);
      tau.push_back(s.tau[k]);
    }
    contact.push_back(s.in_contact ? 1 : 0);
  }
};

py::array_t<double> column(const std::vector<double>& v, bool three) {
  const std::size_t n = three ? v.size() / 3 : v.size();
  py::array_t<double> a = new_array(
      n, three ? std::initializer_list<py::ssize_t>{3} : std::initializer_list<py::ssize_t>{},
      false);
  std::copy(v.begin(), v.end(), a.mutable_data());
  return a;
}

py::array_t<double> vec(const Eigen::Vector3d& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_data()[k] = v[k];
  return a;
}

class PyEngine {
 public:
  PyEngine(std::shared_ptr<Scene> scene, const std::string& device_name)
      : scene_(std::move(scene)), device_name_(device_name) {
    const engine::SceneModel& sm = scene_->model;
    device::DeviceSpec spec;
    try {
      spec = device::parse_device_spec(device_name, "Engine", 0, 0, "device");
    } catch (const InputError& e) {
      throw py::value_error(e.what());
    }
    if (!spec.simulated()) {
      throw py::value_error("Engine: device: '" + device_name +
                            "' runs on the wall clock; hapto.Engine runs in virtual time only "
                            "(sim, sim:MODEL.yaml or ideal)");
    }
    def_ = engine::engine_def_for(sm);
    def_.frame_rate_hz = 0.0;  // no frames while it runs (frame() renders one on demand)
    if (spec.kind == device::DeviceKind::ideal) {
      device_ = engine::open_scene_ideal_device(sm, device::IdealDeviceDef{});
    } else {
      device_ = std::make_unique<device::KinematicDevice>(
          engine::open_scene_sim_device(sm, device::device_model_of(spec), true),
          engine::kinematic_def_of(def_.haptic));
    }
    start();
  }

  // a device written in Python (py_device.hpp)
  PyEngine(std::shared_ptr<Scene> scene, py::object device)
      : scene_(std::move(scene)), device_name_("python") {
    def_ = engine::engine_def_for(scene_->model);
    def_.frame_rate_hz = 0.0;
    auto d = std::make_unique<PyDevice>(std::move(device), def_.haptic.rate_hz);
    py_device_ = d.get();
    device_ = std::move(d);
    start();
  }

  void start() {
    if (!scene_->model.def.more_hands.empty())
      throw py::value_error(scene_->path + ": devices: hapto.Engine runs one device; a scene of " +
                            std::to_string(1 + scene_->model.def.more_hands.size()) +
                            " devices runs with `hapto run`");
    engine_ = std::make_unique<engine::Engine>(scene_->model, *device_, def_);
    engine_->set_trace_sink([this](const engine::HapticState& s) { trace_.add(s); });
  }

  // the Python device's last error and how many calls failed (None, 0 for another device)
  py::object device_error() const {
    return py_device_ && !py_device_->error().empty() ? py::object(py::str(py_device_->error()))
                                                      : py::object(py::none());
  }
  long long device_errors() const { return py_device_ ? py_device_->errors() : 0; }

  double rate() const { return def_.haptic.rate_hz; }
  long long ticks() const { return ticks_.load(); }

  // n ticks in chunks, the GIL released around each, Ctrl-C looked for between them
  void run_ticks(long long n) {
    const double T = 1.0 / rate();
    const double t0 = wall_seconds();
    struct AddWall {
      PyEngine& e;
      double t0;
      ~AddWall() { e.wall_s_ += wall_seconds() - t0; }
    } add_wall{*this, t0};
    while (n > 0) {
      const long chunk = static_cast<long>(std::min<long long>(n, kChunkTicks));
      {
        py::gil_scoped_release nogil;
        engine_->run_for(static_cast<double>(chunk) * T);
      }
      n -= chunk;
      ticks_ += chunk;
      if (py_device_ && py_device_->take_interrupt()) {  // Ctrl-C inside the device's code
        interrupted_ = true;
        PyErr_SetNone(PyExc_KeyboardInterrupt);
        throw py::error_already_set();
      }
      if (PyErr_CheckSignals() != 0) {
        interrupted_ = true;
        throw py::error_already_set();
      }
    }
  }

  py::dict state() const {
    const engine::HapticState& s = engine_->haptic().state();
    py::dict d;
    d["t"] = s.t;
    d["tick"] = s.tick;
    d["tool"] = vec(s.tool_W);
    d["tool_v"] = vec(s.tool_v_W);
    d["proxy"] = vec(s.proxy_W);
    d["force"] = vec(s.force_W);
    d["tau"] = vec(s.tau);
    d["gripper_angle"] = s.gripper_angle;
    d["gripper_tau"] = s.gripper_tau;
    d["in_contact"] = s.in_contact;
    d["force_enabled"] = s.force_enabled;
    d["grasped_body"] = s.grasped_body;
    d["force_scale"] = s.force_scale;
    d["passivity_energy_j"] = s.passivity_energy_j;
    d["passivity_damping"] = s.passivity_damping;
    return d;
  }

  py::dict trace() const {
    py::dict d;
    d["t"] = column(trace_.t, false);
    d["tool"] = column(trace_.tool, true);
    d["tool_v"] = column(trace_.tool_v, true);
    d["proxy"] = column(trace_.proxy, true);
    d["force"] = column(trace_.force, true);
    d["tau"] = column(trace_.tau, true);
    py::array_t<bool> c(static_cast<py::ssize_t>(trace_.contact.size()));
    for (std::size_t i = 0; i < trace_.contact.size(); ++i) c.mutable_data()[i] = trace_.contact[i];
    d["contact"] = c;
    return d;
  }

  // the scene as it is now, rendered off screen by the frame sink `hapto capture` uses
  // (view::SceneFrames: EGL, surfaceless when headless) into a scratch folder, its PNG read
  // back; camera: an index into the scene's cameras or a camera's name
  py::array_t<std::uint8_t> frame(py::handle camera, int width, int height) const {
    const engine::SceneModel& sm = scene_->model;
    char tmpl[] = "/tmp/hapto-frame-XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("Engine.frame: cannot make a scratch folder");
    const std::string dir = tmpl;
    struct Remove {
      std::string dir;
      ~Remove() {
        std::error_code ec;
        std::filesystem::remove_all(dir, ec);
      }
    } remove{dir};
    view::SceneFramesDef fd;
    fd.folder = dir;
    fd.width = width;
    fd.height = height;
    view::SceneFrames sink(sm, fd);
    const std::vector<render::CameraDef>& cams = sink.model()->cameras();
    if (py::isinstance<py::str>(camera)) {
      const std::string name = py::cast<std::string>(camera);
      std::string names;
      int found = -1;
      for (std::size_t i = 0; i < cams.size(); ++i) {
        if (cams[i].name == name) found = static_cast<int>(i);
        names += (i > 0 ? ", '" : "'") + cams[i].name + "'";
      }
      if (found < 0)
        throw py::value_error("Engine.frame: camera: the scene has no camera '" + name +
                              "' (it has " + names + ")");
      sink.set_camera(found);
    } else if (!camera.is_none()) {
      sink.set_camera(static_cast<int>(integer_arg(camera, "Engine.frame", "camera", 0,
                                                   static_cast<long long>(cams.size()) - 1)));
    }
    engine::FrameInput in;
    in.t = engine_->haptic().state().t;
    in.haptic = engine_->haptic().state();
    engine::BodyPoses poses;
    if (const engine::PhysicsWorld* physics = engine_->physics()) {
      physics->write_poses(poses);
      in.poses = &poses;
      in.physics = physics;
    }
    image::Image img;
    {
      py::gil_scoped_release nogil;
      sink.frame(in);
      sink.finish();
      if (!sink.error()) img = image::read_png(dir + "/frame_000000.png");
    }
    if (sink.error()) throw std::runtime_error("Engine.frame: " + *sink.error());
    py::array_t<std::uint8_t> a(std::vector<py::ssize_t>{img.height, img.width, 3});
    std::copy(img.rgb.begin(), img.rgb.end(), a.mutable_data());
    return a;
  }

  // the keys of `hapto run --json` (cli/run_command.cpp), in its order, over the same
  // figures (engine::assess_run, engine::fault_counters, engine::TraceFigures)
  py::dict summary() const {
    const engine::HapticLoop& loop = engine_->haptic();
    const engine::LoopCounters& c = loop.counters();
    const engine::SceneModel& sm = scene_->model;
    const engine::RunHealth health = engine::assess_run(loop, sm);
    const auto u = [](std::uint64_t v) { return static_cast<long long>(v); };
    py::dict d;
    d["scene"] = scene_->path;
    d["device"] = device_name_;
    d["mode"] = "virtual-time";
    d["duration_s"] = static_cast<double>(ticks_.load()) / rate();
    d["wall_time_s"] = wall_s_;
    d["haptic_rate_hz"] = health.haptic_rate_hz;
    d["ticks"] = u(c.ticks);
    d["tick_us_p50"] = 1e6 * loop.compute_time().quantile(0.5);
    d["tick_us_p99"] = 1e6 * loop.compute_time().quantile(0.99);
    d["tick_us_p99_9"] = 1e6 * loop.compute_time().quantile(0.999);
    d["tick_us_max"] = 1e6 * loop.compute_time().max();
    d["period_us_p99"] = 1e6 * loop.period().quantile(0.99);
    for (const engine::FaultCounter& f : engine::fault_counters(c)) d[f.key] = u(f.value);
    d["device_failed"] = health.device_failed;
    d["warnings"] = health.warnings;
    d["max_force_n"] = trace_.figures.max_force_n();
    d["energy_into_hand_j"] = trace_.figures.energy_into_hand_j();
    d["frames_rendered"] = 0;
    d["physics_steps"] = u(engine_->counters().physics_steps);
    d["physics_step_us_p50"] = 1e6 * engine_->physics_step_time().quantile(0.5);
    d["physics_step_us_p99"] = 1e6 * engine_->physics_step_time().quantile(0.99);
    d["dynamic_bodies"] =
        static_cast<long long>(engine_->physics() ? engine_->physics()->bodies().size() : 0);
    // the soft bodies, as `hapto run` gives them (docs/soft.md, In scenes)
    const engine::SoftWorld* soft = engine_->soft();
    d["soft_bodies"] = static_cast<long long>(soft ? soft->size() : 0);
    d["soft_faults"] = static_cast<long long>(soft ? soft->faults() : 0);
    d["soft_frozen"] = static_cast<long long>(soft ? soft->frozen() : 0);
    d["soft_steps"] = static_cast<long long>(soft ? soft->step_time().count() : 0);
    d["soft_step_ms_p50"] = soft ? 1e3 * soft->step_time().quantile(0.5) : 0.0;
    d["soft_step_ms_p99"] = soft ? 1e3 * soft->step_time().quantile(0.99) : 0.0;
    d["soft_step_ms_max"] = soft ? soft->step_ms_max() : 0.0;
    double soft_max_m = 0.0;
    for (std::size_t i = 0; soft && i < soft->size(); ++i)
      soft_max_m = std::max(soft_max_m, soft->max_displacement_m(i));
    d["soft_max_displacement_m"] = soft_max_m;
    // every device, as `hapto run` lists them (here always the one)
    py::list devices;
    for (std::size_t i = 0; i < engine_->hand_count(); ++i) {
      const engine::HapticLoop& hand = engine_->haptic(i);
      py::dict h;
      h["name"] = device_name_;
      h["ticks"] = u(hand.counters().ticks);
      h["max_force_n"] = hand.max_force_n();
      h["missed_deadlines"] = u(hand.counters().missed_deadlines);
      h["watchdog_events"] = u(hand.counters().watchdog_events);
      h["device_faults"] = u(hand.counters().device_faults);
      devices.append(h);
    }
    d["devices"] = devices;
    d["renderer"] = "";
    d["stopped_by_signal"] = interrupted_;
    d["out_dir"] = py::none();  // nothing is written
    return d;
  }

 private:
  std::shared_ptr<Scene> scene_;  // outlives the device and the engine
  std::string device_name_;
  engine::EngineDef def_;
  std::unique_ptr<device::HapticDevice> device_;
  PyDevice* py_device_ = nullptr;  // device_, when it is written in Python
  std::unique_ptr<engine::Engine> engine_;
  Trace trace_;
  std::atomic<long long> ticks_{0};
  double wall_s_ = 0.0;
  bool interrupted_ = false;
};

}  // namespace

void init_engine(py::module_& m) {
  py::class_<PyEngine>(m, "Engine",
                       "a scene on the dual-rate engine in virtual time (a simulated device)")
      .def(py::init([](py::handle scene, py::object device) {
             std::shared_ptr<Scene> s = py::isinstance<Scene>(scene)
                                            ? py::cast<std::shared_ptr<Scene>>(scene)
                                            : load_scene(text_arg(scene, "Engine", "scene"));
             if (!device.is_none() && !py::isinstance<py::str>(device) &&
                 !py::hasattr(device, "__fspath__") &&
                 (py::hasattr(device, "read") || py::hasattr(device, "write"))) {
               return std::make_unique<PyEngine>(std::move(s), device);  // a Python device
             }
             const std::string name =
                 device.is_none() ? s->model.def.device : text_arg(device, "Engine", "device");
             return std::make_unique<PyEngine>(std::move(s), name);
           }),
           py::arg("scene"), py::arg("device") = py::none(),
           "scene: a hapto.scene.Scene or a scene file; device: sim, sim:MODEL.yaml or ideal "
           "(None: the scene's own), or an object with read() and write(force): a device "
           "written in Python (virtual time only)")
      .def(
          "run",
          [](PyEngine& e, py::handle seconds) {
            const double s = number_arg(seconds, "Engine.run", "seconds", 0.0, 86400.0);
            e.run_ticks(std::llround(s * e.rate()));
          },
          py::arg("seconds"), "run this many seconds of virtual time (rounded to whole ticks)")
      .def(
          "step",
          [](PyEngine& e, py::handle ticks) {
            e.run_ticks(integer_arg(ticks, "Engine.step", "ticks", 0, 1LL << 40));
          },
          py::arg("ticks") = 1, "run this many haptic ticks")
      .def_property_readonly("ticks", &PyEngine::ticks,
                             "ticks run so far (readable from another thread during run())")
      .def_property_readonly("rate_hz", &PyEngine::rate, "the haptic rate [Hz]")
      .def_property_readonly("device_error", &PyEngine::device_error,
                             "a Python device's last error (None: none)")
      .def_property_readonly("device_errors", &PyEngine::device_errors,
                             "how many of a Python device's calls failed")
      .def("state", &PyEngine::state, "the newest haptic state, a dict of numbers and arrays")
      .def("trace", &PyEngine::trace,
           "every tick since the start: t (N,), tool, tool_v, proxy, force, tau (N, 3), contact")
      .def(
          "frame",
          [](const PyEngine& e, py::handle camera, py::handle width, py::handle height) {
            return e.frame(
                camera, static_cast<int>(integer_arg(width, "Engine.frame", "width", 16, 7680)),
                static_cast<int>(integer_arg(height, "Engine.frame", "height", 16, 4320)));
          },
          py::arg("camera") = py::none(), py::arg("width") = 640, py::arg("height") = 480,
          "the scene now, rendered off screen as `hapto capture` renders it: an (height, "
          "width, 3) uint8 array; camera: the scene's camera by index or name (None: the first)")
      .def("summary", &PyEngine::summary, "the keys of `hapto run --json`");
}

}  // namespace hapto::python
