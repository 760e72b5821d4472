// errors_module.cpp: hapto.InputError, raised for every hapto::InputError (a bad file, a
// bad value in it): str(e) is the CLI's message (without its "hapto: " prefix), and
// .file, .line, .column (1-based, 0 if unknown) and .field say where.
#include "bindings.hpp"
#include "hapto/core/errors.hpp"

namespace hapto::python {

void init_errors(py::module_& m) {
  // a Python class of its own (so the attributes are plain instance attributes); kept for
  // the life of the process, as the translator below may run at any time
  static py::handle type = PyErr_NewExceptionWithDoc(
      "hapto.InputError",
      "bad user input: a file, a field or a value; str() is the located message, and "
      ".file, .line, .column (1-based, 0 if unknown) and .field say where",
      PyExc_Exception, nullptr);
  if (!type) throw py::error_already_set();
  m.attr("InputError") = py::reinterpret_borrow<py::object>(type);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InputError& e) {
      py::object err = py::reinterpret_borrow<py::object>(type)(e.what());
      err.attr("file") = e.file();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("field") = e.field();
      PyErr_SetObject(type.ptr(), err.ptr());
    }
  });
}

}  // namespace hapto::python
