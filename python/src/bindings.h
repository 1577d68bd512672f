#pragma once
// The registration functions of the binding sources, one per area, called by module.cpp in
// dependency order (errors first, io last).
#include <pybind11/pybind11.h>

namespace bubbles::python {

void bind_errors(pybind11::module_& m);
void bind_cell(pybind11::module_& m);
void bind_surface(pybind11::module_& m);
void bind_metrics(pybind11::module_& m);
void bind_obstacle(pybind11::module_& m);
void bind_field(pybind11::module_& m);
void bind_simulation(pybind11::module_& m);
void bind_recording(pybind11::module_& m);
void bind_io(pybind11::module_& m);

}  // namespace bubbles::python
