#include "python/src/arrays.h"

#include <limits>

namespace bubbles::python {

namespace {

std::string shape_text(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) s += (i ? ", " : "") + std::to_string(a.shape(i));
  return s + (a.ndim() == 1 ? ",)" : ")");
}

void require_rows_of_3(const py::array& a, const char* what) {
  if (a.ndim() != 2 || a.shape(1) != 3)
    throw InvalidInput(std::string(what) + ": expected an array of shape (n, 3), got shape " +
                       shape_text(a));
}

}  // namespace

std::vector<Vec3> to_points(const DoubleArray& a, const char* what) {
  require_rows_of_3(a, what);
  const double* d = a.data();
  std::vector<Vec3> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < out.size(); ++i) out[i] = Vec3(d[3 * i], d[3 * i + 1], d[3 * i + 2]);
  return out;
}

std::vector<Tri> to_triangles(const IntArray& a, const char* what) {
  require_rows_of_3(a, what);
  const std::int64_t* d = a.data();
  std::vector<Tri> out(static_cast<std::size_t>(a.shape(0)));
  for (std::size_t i = 0; i < 3 * out.size(); ++i) {
    if (d[i] < 0 || d[i] > std::numeric_limits<int>::max())
      throw InvalidInput(std::string(what) + ": triangle " + std::to_string(i / 3) +
                         " has vertex index " + std::to_string(d[i]) +
                         ", outside 0..2147483647");
    out[i / 3][i % 3] = static_cast<int>(d[i]);
  }
  return out;
}

HexCell to_cell(const DoubleArray& a, const char* what) {
  if (a.ndim() != 2 || a.shape(0) != 8 || a.shape(1) != 3)
    throw InvalidInput(std::string(what) +
                       ": expected an array of shape (8, 3) (corners in VTK order), got shape " +
                       shape_text(a));
  HexCell cell;
  const double* d = a.data();
  for (int c = 0; c < 8; ++c) cell.corners[c] = Vec3(d[3 * c], d[3 * c + 1], d[3 * c + 2]);
  return cell;
}

Vec3 to_vec3(const DoubleArray& a, const char* what) {
  if (a.size() != 3 || a.ndim() != 1)
    throw InvalidInput(std::string(what) + ": expected 3 numbers, got shape " + shape_text(a));
  return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

py::array_t<double> cell_array(const HexCell& cell) {
  py::array_t<double> a({8, 3});
  double* d = a.mutable_data();
  for (int c = 0; c < 8; ++c)
    for (int k = 0; k < 3; ++k) d[3 * c + k] = cell.corners[c][k];
  return a;
}

py::array_t<double> vec3_array(const Vec3& v) {
  py::array_t<double> a(3);
  for (int k = 0; k < 3; ++k) a.mutable_data()[k] = v[k];
  return a;
}

py::array_t<double> points_array(const std::vector<Vec3>& points) {
  py::array_t<double> a({static_cast<py::ssize_t>(points.size()), py::ssize_t{3}});
  double* d = a.mutable_data();
  for (std::size_t i = 0; i < points.size(); ++i)
    for (int k = 0; k < 3; ++k) d[3 * i + k] = points[i][k];
  return a;
}

py::array_t<std::int32_t> triangles_array(const std::vector<Tri>& triangles) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(triangles.size()), py::ssize_t{3}});
  std::int32_t* d = a.mutable_data();
  for (std::size_t i = 0; i < triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) d[3 * i + k] = triangles[i][k];
  return a;
}

py::handle static_owner() {
  // One immortal capsule: a base object for views of memory that is never freed.
  static int anchor = 0;
  static py::capsule* owner = new py::capsule(&anchor, "bubbles.static", nullptr);
  return *owner;
}

py::array owned_points(std::vector<Vec3>&& points) {
  // Eigen::Vector3d is three packed doubles (no padding), so the vector's storage is an (n, 3)
  // C-contiguous float64 block.
  static_assert(sizeof(Vec3) == 3 * sizeof(double), "Vec3 must be three packed doubles");
  if (points.empty()) return py::array_t<double>(std::vector<py::ssize_t>{0, 3});
  auto* heap = new std::vector<Vec3>(std::move(points));
  py::capsule free_when_done(heap, [](void* p) { delete static_cast<std::vector<Vec3>*>(p); });
  return py::array(py::dtype::of<double>(),
                   {static_cast<py::ssize_t>(heap->size()), py::ssize_t{3}}, std::vector<py::ssize_t>{},
                   reinterpret_cast<const double*>(heap->data()), free_when_done);
}

}  // namespace bubbles::python
