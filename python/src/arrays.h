#pragma once
// NumPy conversions shared by the binding sources: arrays in (checked shapes, clear errors) and
// arrays out (copies the caller owns, or zero-copy views whose lifetime is tied to an owner).
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/types.h"

namespace bubbles::python {

namespace py = pybind11;
using geometry::HexCell;
using geometry::Tri;
using geometry::Vec3;

using DoubleArray = py::array_t<double, py::array::c_style | py::array::forcecast>;
using IntArray = py::array_t<std::int64_t, py::array::c_style | py::array::forcecast>;

/// An (n, 3) float array as positions; `what` names the argument in the InvalidInput message.
std::vector<Vec3> to_points(const DoubleArray& a, const char* what);
/// An (m, 3) integer array as triangles (values must fit int32).
std::vector<Tri> to_triangles(const IntArray& a, const char* what);
/// An (8, 3) array (VTK corner order) as a cell.
HexCell to_cell(const DoubleArray& a, const char* what = "cell");
Vec3 to_vec3(const DoubleArray& a, const char* what);

/// A new (8, 3) array holding the cell's corners.
py::array_t<double> cell_array(const HexCell& cell);
py::array_t<double> vec3_array(const Vec3& v);
/// Copies into a new array the caller owns: (n, 3) float64.
py::array_t<double> points_array(const std::vector<Vec3>& points);
/// (m, 3) int32.
py::array_t<std::int32_t> triangles_array(const std::vector<Tri>& triangles);

/// A read-only view of `n_rows` x `row` elements of T at `data`, kept alive by `owner` (a Python
/// object holding the memory): no copy. Read-only because the memory belongs to the owner.
template <class T>
py::array readonly_view(const T* data, std::vector<py::ssize_t> shape, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::vector<py::ssize_t>{}, data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A strided read-only view (e.g. one field of an array of structs), kept alive by `owner`.
template <class T>
py::array readonly_strided_view(const T* data, std::vector<py::ssize_t> shape,
                                std::vector<py::ssize_t> strides, py::handle owner) {
  py::array a(py::dtype::of<T>(), std::move(shape), std::move(strides), data, owner);
  py::detail::array_proxy(a.ptr())->flags &= ~py::detail::npy_api::NPY_ARRAY_WRITEABLE_;
  return a;
}

/// A handle that keeps nothing alive, for views of memory with static lifetime (the shared
/// surface topologies, built once per depth and never freed).
py::handle static_owner();

/// Moves `v` to the heap and returns an array over it that frees it when the array dies.
template <class T>
py::array owned_array(std::vector<T>&& v, std::vector<py::ssize_t> shape) {
  if (v.empty()) return py::array(py::dtype::of<T>(), std::move(shape), std::vector<py::ssize_t>{});
  auto* heap = new std::vector<T>(std::move(v));
  py::capsule free_when_done(heap, [](void* p) { delete static_cast<std::vector<T>*>(p); });
  return py::array(py::dtype::of<T>(), std::move(shape), std::vector<py::ssize_t>{}, heap->data(), free_when_done);
}
/// Positions moved into an (n, 3) float64 array without copying the coordinates.
py::array owned_points(std::vector<Vec3>&& points);

}  // namespace bubbles::python
