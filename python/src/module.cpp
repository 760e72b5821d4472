// module.cpp: the compiled part of the hapto package (python/hapto/__init__.py imports
// it): one submodule per area, each defined in its own file.
#include "bindings.hpp"
#include "interruptible.hpp"

namespace py = pybind11;

PYBIND11_MODULE(_hapto, m) {
  namespace hp = hapto::python;
  m.doc() = "hapto: the haptic rendering engine (the compiled part of the hapto package)";
  hp::init_errors(m);
  py::module_ device = m.def_submodule("device", "the device model: kinematics, gravity, force");
  hp::init_device(device);
  py::module_ scene = m.def_submodule("scene", "scene files: check and load");
  hp::init_scene(scene);
  hp::init_engine(m);
  py::module_ passivity = m.def_submodule("passivity", "the 1-DOF virtual-wall passivity bench");
  hp::init_passivity(passivity);
  hp::init_recording(m);
  hp::init_probe(m);
  py::module_ eval = m.def_submodule("eval", "the paper's experiments (section V)");
  hp::init_eval(eval);
  // the interpreter's exit waits for the calls Ctrl-C left running (interruptible.hpp)
  py::module_::import("atexit").attr("register")(py::cpp_function(&hp::join_abandoned));
}
