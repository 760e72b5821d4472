// arrays.cpp: the checked conversions of every argument the bindings take.
#include <cmath>
#include <sstream>

#include "bindings.hpp"

namespace hapto::python {

namespace {

std::string shape_of(const py::array& a) {
  std::ostringstream os;
  os << '(';
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  os << (a.ndim() == 1 ? ",)" : ")");
  return os.str();
}

std::string type_name(py::handle obj) { return py::str(py::type::handle_of(obj).attr("__name__")); }

}  // namespace

Poses as_poses(py::handle obj, const char* name) {
  const std::string what = std::string(name) + ": expected a (3,) or (N, 3) array of real numbers";
  if (py::isinstance<py::str>(obj) || py::isinstance<py::bytes>(obj) || obj.is_none()) {
    throw py::type_error(what + ", got " + type_name(obj));
  }
  py::array a;
  if (py::isinstance<py::array>(obj)) {
    a = py::reinterpret_borrow<py::array>(obj);
  } else {
    try {
      a = py::module_::import("numpy").attr("asarray")(obj);
    } catch (py::error_already_set& e) {
      // a ragged list is a shape error; anything else is not numbers
      if (e.matches(PyExc_ValueError)) throw py::value_error(what + ": " + e.what());
      throw py::type_error(what + ": " + e.what());
    }
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    throw py::type_error(what + ", got dtype " + std::string(py::str(a.dtype())));
  }
  const bool one = a.ndim() == 1 && a.shape(0) == 3;
  if (!one && !(a.ndim() == 2 && a.shape(1) == 3)) {
    throw py::value_error(what + ", got shape " + shape_of(a));
  }
  Poses p;
  p.array = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!p.array) throw py::type_error(what + ": cannot convert it to float64");
  p.single = one;
  p.n = one ? 1 : static_cast<std::size_t>(a.shape(0));
  return p;
}

py::array_t<double> new_array(std::size_t n, std::initializer_list<py::ssize_t> tail, bool single) {
  std::vector<py::ssize_t> shape;
  shape.reserve(1 + tail.size());
  if (!single) shape.push_back(static_cast<py::ssize_t>(n));
  for (const py::ssize_t t : tail) shape.push_back(t);
  return py::array_t<double>(shape);
}

double number_arg(py::handle obj, const char* where, const char* name, double lo, double hi) {
  const std::string at = std::string(where) + ": " + name;
  if (py::isinstance<py::bool_>(obj) ||
      !(py::isinstance<py::float_>(obj) || py::isinstance<py::int_>(obj) ||
        py::hasattr(obj, "__float__"))) {
    throw py::type_error(at + ": expected a number, got " + type_name(obj));
  }
  if (py::isinstance<py::array>(obj) && py::reinterpret_borrow<py::array>(obj).size() != 1) {
    throw py::type_error(at + ": expected a number, got an array");
  }
  const double v = py::cast<double>(py::float_(py::reinterpret_borrow<py::object>(obj)));
  if (!std::isfinite(v) || v < lo || v > hi) {
    std::ostringstream os;
    os << at << ": expected " << lo << " <= " << name << " <= " << hi << ", got " << v;
    throw py::value_error(os.str());
  }
  return v;
}

long long integer_arg(py::handle obj, const char* where, const char* name, long long lo,
                      long long hi) {
  const std::string at = std::string(where) + ": " + name;
  if (py::isinstance<py::bool_>(obj) ||
      !(py::isinstance<py::int_>(obj) || py::hasattr(obj, "__index__"))) {
    throw py::type_error(at + ": expected an integer, got " + type_name(obj));
  }
  py::int_ i(py::reinterpret_steal<py::object>(PyNumber_Index(obj.ptr())));
  const long long v = py::cast<long long>(i);
  if (v < lo || v > hi) {
    std::ostringstream os;
    os << at << ": expected " << lo << " <= " << name << " <= " << hi << ", got " << v;
    throw py::value_error(os.str());
  }
  return v;
}

std::string text_arg(py::handle obj, const char* where, const char* name) {
  if (py::isinstance<py::str>(obj)) return py::cast<std::string>(obj);
  if (py::hasattr(obj, "__fspath__")) {
    py::object p = obj.attr("__fspath__")();
    if (py::isinstance<py::str>(p)) return py::cast<std::string>(p);
  }
  throw py::type_error(std::string(where) + ": " + name + ": expected a str, got " +
                       type_name(obj));
}

}  // namespace hapto::python
