// bindings.hpp: the parts of the _hapto extension (one file per submodule) and the
// argument helpers they share. Every argument a user gives is checked here: a wrong type
// is a TypeError, a wrong shape or value a ValueError, each naming the argument; every
// array handed back owns its memory (nothing aliases what C++ may free).
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cstddef>
#include <initializer_list>
#include <string>

namespace hapto::python {

namespace py = pybind11;

// the submodules, filled by PYBIND11_MODULE (module.cpp)
void init_errors(py::module_& m);     // errors_module.cpp: hapto.InputError
void init_device(py::module_& m);     // device_module.cpp: hapto.device
void init_scene(py::module_& m);      // scene_module.cpp: hapto.scene
void init_engine(py::module_& m);     // engine_module.cpp: hapto.Engine
void init_passivity(py::module_& m);  // passivity_module.cpp: hapto.passivity
void init_recording(py::module_& m);  // recording_module.cpp: hapto.read_recording
void init_probe(py::module_& m);      // probe_module.cpp: hapto.touch
void init_eval(py::module_& m);       // eval_module.cpp: hapto.eval

// poses of 3 numbers: a (3,) or (N, 3) array-like of real numbers, as a C-contiguous
// float64 (N, 3) array (a copy only when the input is not one already)
struct Poses {
  py::array_t<double, py::array::c_style | py::array::forcecast> array;
  std::size_t n = 0;
  bool single = false;  // the input was one pose, shape (3,)
  const double* data() const { return array.data(); }
};
Poses as_poses(py::handle obj, const char* name);

// a new float64 array of shape (n, tail...), or (tail...) for a single pose
py::array_t<double> new_array(std::size_t n, std::initializer_list<py::ssize_t> tail, bool single);

// one real number within [lo, hi]: TypeError for a non-number (bool included), ValueError
// out of range or not finite; `where` names the function ("passivity.boundary")
double number_arg(py::handle obj, const char* where, const char* name, double lo, double hi);
// one integer within [lo, hi]
long long integer_arg(py::handle obj, const char* where, const char* name, long long lo,
                      long long hi);
// a str (a path or a name): TypeError otherwise (os.PathLike paths are accepted)
std::string text_arg(py::handle obj, const char* where, const char* name);

}  // namespace hapto::python
