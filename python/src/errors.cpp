// The library's error hierarchy (geometry/exceptions.h) as Python exceptions with the same
// messages: bubbles.Error (a RuntimeError), InvalidInput (also a ValueError), InvalidCell (an
// InvalidInput) and IoError (also an OSError), so that callers may catch either the library's
// names or Python's usual ones.
#include <Python.h>

#include "geometry/exceptions.h"
#include "python/src/bindings.h"

namespace bubbles::python {

namespace py = pybind11;

namespace {

PyObject* new_exception(py::module_& m, const char* name, const char* doc, py::tuple bases) {
  const std::string qualified = std::string("bubbles.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module keeps a reference for its lifetime
  return type;
}

}  // namespace

void bind_errors(py::module_& m) {
  static PyObject* error = new_exception(m, "Error", "Base of every error the library raises.",
                                         py::make_tuple(py::handle(PyExc_RuntimeError)));
  static PyObject* invalid_input = new_exception(
      m, "InvalidInput",
      "A value out of range or malformed (bad depth, bad option, bad array shape).",
      py::make_tuple(py::handle(error), py::handle(PyExc_ValueError)));
  static PyObject* invalid_cell = new_exception(
      m, "InvalidCell", "A hexahedral cell that cannot carry a bubble: degenerate, inverted, twisted.",
      py::make_tuple(py::handle(invalid_input)));
  static PyObject* io_error = new_exception(
      m, "IoError", "A file could not be read or written, or its content is not as expected.",
      py::make_tuple(py::handle(error), py::handle(PyExc_OSError)));
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const InvalidCell& e) {
      PyErr_SetString(invalid_cell, e.what());
    } catch (const InvalidInput& e) {
      PyErr_SetString(invalid_input, e.what());
    } catch (const IoError& e) {
      PyErr_SetString(io_error, e.what());
    } catch (const bubbles::Error& e) {
      PyErr_SetString(error, e.what());
    }
  });
}

}  // namespace bubbles::python
