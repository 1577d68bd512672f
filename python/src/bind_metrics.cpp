// Exact verification (geometry/verify.h), the metrics (geometry/metrics.h), the OpenSubdiv Loop
// reference and limit (geometry/loop_reference.h) and the Catmull-Clark spline bubble
// (geometry/spline_bubble.h). Surfaces come in as (n, 3) vertices and (m, 3) triangles.
#include <pybind11/stl.h>

#include "geometry/loop_reference.h"
#include "geometry/metrics.h"
#include "geometry/spline_bubble.h"
#include "geometry/verify.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"

namespace bubbles::python {

using namespace geometry;
using namespace pybind11::literals;

namespace {

py::array pairs_array(const std::vector<std::array<int, 2>>& pairs) {
  py::array_t<std::int32_t> a({static_cast<py::ssize_t>(pairs.size()), py::ssize_t{2}});
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    a.mutable_data()[2 * i] = pairs[i][0];
    a.mutable_data()[2 * i + 1] = pairs[i][1];
  }
  return std::move(a);
}

py::array axes_array(const std::array<Vec3, 3>& axes) {
  py::array_t<double> a({3, 3});
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) a.mutable_data()[3 * r + k] = axes[r][k];
  return std::move(a);
}

void bind_verify(py::module_& m) {
  py::class_<VerifyReport>(m, "VerifyReport", "The exact verdict of verify().")
      .def_readonly("vertices", &VerifyReport::vertices)
      .def_readonly("triangles", &VerifyReport::triangles)
      .def_readonly("vertices_outside", &VerifyReport::vertices_outside,
                    "Strictly outside the closed bounding volume.")
      .def_readonly("vertices_on_boundary", &VerifyReport::vertices_on_boundary)
      .def_readonly("triangles_crossing", &VerifyReport::triangles_crossing,
                    "Surface triangles that touch or cross the boundary.")
      .def_readonly("self_intersecting_pairs", &VerifyReport::self_intersecting_pairs)
      .def_property_readonly(
          "outside_vertices",
          [](const VerifyReport& r) {
            py::array_t<std::int32_t> a(static_cast<py::ssize_t>(r.outside_vertices.size()));
            std::copy(r.outside_vertices.begin(), r.outside_vertices.end(), a.mutable_data());
            return a;
          },
          "Indices of up to max_listed vertices outside, int32.")
      .def_property_readonly(
          "intersecting_pairs", [](const VerifyReport& r) { return pairs_array(r.intersecting_pairs); },
          "(k, 2) int32: up to max_listed pairs of intersecting triangles.")
      .def_property_readonly("contained", &VerifyReport::contained)
      .def_property_readonly("valid", &VerifyReport::valid,
                             "Contained and no self-intersection.")
      .def_property_readonly("verdict", &VerifyReport::verdict)
      .def("__bool__", &VerifyReport::valid)
      .def("__repr__", [](const VerifyReport& r) { return "VerifyReport(" + r.verdict() + ")"; });

  m.def(
      "verify",
      [](const DoubleArray& vertices, const IntArray& triangles, const DoubleArray& cell,
         int max_listed, bool check_self_intersection) {
        const std::vector<Vec3> p = to_points(vertices, "vertices");
        const std::vector<Tri> t = to_triangles(triangles, "triangles");
        const HexCell c = to_cell(cell);
        for (std::size_t i = 0; i < t.size(); ++i)
          for (int k : t[i])
            if (static_cast<std::size_t>(k) >= p.size())
              throw InvalidInput("triangles: triangle " + std::to_string(i) + " has vertex index " +
                                 std::to_string(k) + " but there are " + std::to_string(p.size()) +
                                 " vertices");
        py::gil_scoped_release release;
        return verify_surface(p, t, c, VerifyOptions{max_listed, check_self_intersection});
      },
      "vertices"_a, "triangles"_a, "cell"_a, "max_listed"_a = VerifyOptions{}.max_listed,
      "check_self_intersection"_a = VerifyOptions{}.check_self_intersection,
      "Verifies a closed triangle surface (any topology) against the cell's bounding volume, "
      "exactly (CGAL predicates): counts, offending vertices and triangle pairs, valid. "
      "Releases the GIL; thread-safe.");
}

std::vector<Vec3> points_of(const DoubleArray& a) { return to_points(a, "vertices"); }
std::vector<Tri> triangles_of(const IntArray& a) { return to_triangles(a, "triangles"); }

void bind_measures(py::module_& m) {
  py::class_<ShapeAxes>(m, "ShapeAxes", "Principal axes of the solid enclosed by a surface.")
      .def_property_readonly("centroid", [](const ShapeAxes& s) { return vec3_array(s.centroid); })
      .def_property_readonly("axes", [](const ShapeAxes& s) { return axes_array(s.axes); },
                             "(3, 3): unit principal axes as rows, longest first.")
      .def_readonly("extents", &ShapeAxes::extents,
                    "Standard deviation of the solid along each axis.")
      .def_readonly("aspect_ratio", &ShapeAxes::aspect_ratio, "extents[0] / extents[2].");
  py::class_<Smoothness>(m, "Smoothness", "Dihedral statistics and Willmore energy.")
      .def_readonly("mean_dihedral_deg", &Smoothness::mean_dihedral_deg,
                    "Mean angle between normals of edge-adjacent triangles.")
      .def_readonly("max_dihedral_deg", &Smoothness::max_dihedral_deg,
                    "The largest neighbour angle.")
      .def_readonly("p95_dihedral_deg", &Smoothness::p95_dihedral_deg)
      .def_readonly("willmore", &Smoothness::willmore,
                    "Discrete Willmore energy sum(H^2 A), 4 pi for a round sphere.");
  py::class_<SurfaceMetrics>(m, "SurfaceMetrics", "surface_metrics(): volume, shape, smoothness.")
      .def_readonly("volume", &SurfaceMetrics::volume)
      .def_readonly("bounding_volume", &SurfaceMetrics::bounding_volume)
      .def_readonly("volume_ratio", &SurfaceMetrics::volume_ratio, "volume / bounding_volume.")
      .def_readonly("axes", &SurfaceMetrics::axes)
      .def_readonly("smooth", &SurfaceMetrics::smooth);

  m.def(
      "enclosed_volume",
      [](const DoubleArray& v, const IntArray& t) {
        return enclosed_volume(points_of(v), triangles_of(t));
      },
      "vertices"_a, "triangles"_a,
      "Signed volume enclosed by a closed, outward-oriented triangle surface.");
  m.def("bounding_volume", [](const DoubleArray& cell) { return bounding_volume(to_cell(cell)); },
        "cell"_a, "Signed volume of the cell's bounding volume (the 48-triangle control polyhedron).");
  m.def(
      "principal_axes",
      [](const DoubleArray& v, const IntArray& t) {
        return principal_axes(points_of(v), triangles_of(t));
      },
      "vertices"_a, "triangles"_a, "Principal axes of the enclosed solid (second moments).");
  m.def(
      "smoothness",
      [](const DoubleArray& v, const IntArray& t) {
        return smoothness(points_of(v), triangles_of(t));
      },
      "vertices"_a, "triangles"_a, "Dihedral angle statistics and Willmore energy.");
  m.def(
      "surface_metrics",
      [](const DoubleArray& v, const IntArray& t, const DoubleArray& cell) {
        return surface_metrics(points_of(v), triangles_of(t), to_cell(cell));
      },
      "vertices"_a, "triangles"_a, "cell"_a,
      "Volume, bounding volume, their ratio, principal axes and smoothness of a surface.");
  m.def(
      "hausdorff_distance",
      [](const DoubleArray& va, const IntArray& ta, const DoubleArray& vb, const IntArray& tb) {
        const std::vector<Vec3> pa = points_of(va), pb = points_of(vb);
        const std::vector<Tri> a = triangles_of(ta), b = triangles_of(tb);
        py::gil_scoped_release release;
        return hausdorff_distance(pa, a, pb, b);
      },
      "vertices_a"_a, "triangles_a"_a, "vertices_b"_a, "triangles_b"_a,
      "Two-sided Hausdorff distance between two triangle surfaces (exact point-triangle "
      "distances from vertices, triangle centroids and edge midpoints). Releases the GIL.");
}

void bind_loop(py::module_& m) {
  m.def(
      "opensubdiv_loop_topology",
      [](int depth) {
        py::list out;
        for (const OsdLevelTopology& l : opensubdiv_loop_topology(depth)) {
          py::array_t<std::int32_t> parent_vertex(static_cast<py::ssize_t>(l.parent_vertex.size()));
          std::copy(l.parent_vertex.begin(), l.parent_vertex.end(), parent_vertex.mutable_data());
          out.append(py::dict("n_vertices"_a = l.n_vertices,
                              "triangles"_a = triangles_array(l.triangles),
                              "parent_edge"_a = pairs_array(l.parent_edge),
                              "parent_vertex"_a = parent_vertex));
        }
        return out;
      },
      "depth"_a,
      "OpenSubdiv's uniform Loop refinement topology of the control mesh, one dict per level.");
  m.def(
      "opensubdiv_loop_positions",
      [](const DoubleArray& cell, int depth) {
        const HexCell c = to_cell(cell);
        std::vector<Vec3> p;
        {
          py::gil_scoped_release release;
          p = opensubdiv_loop_positions(c, depth);
        }
        return owned_points(std::move(p));
      },
      "cell"_a, "depth"_a, "OpenSubdiv Loop refinement positions, OpenSubdiv's vertex order.");
  m.def(
      "opensubdiv_loop_limit",
      [](const DoubleArray& cell, int depth) {
        const HexCell c = to_cell(cell);
        std::vector<Vec3> p;
        {
          py::gil_scoped_release release;
          p = opensubdiv_loop_limit(c, depth);
        }
        return owned_points(std::move(p));
      },
      "cell"_a, "depth"_a, "OpenSubdiv's Loop limit positions of the depth-`depth` vertices.");
  m.def(
      "loop_positions",
      [](const DoubleArray& cell, int depth) {
        return owned_points(loop_positions(to_cell(cell), depth));
      },
      "cell"_a, "depth"_a,
      "Loop refinement with the project's stencils, in topology(depth) vertex order (matches "
      "OpenSubdiv to 1e-9).");
  m.def(
      "loop_limit_positions",
      [](const DoubleArray& cell, int depth) {
        return owned_points(loop_limit_positions(to_cell(cell), depth));
      },
      "cell"_a, "depth"_a, "Loop limit positions in topology(depth) vertex order.");
  m.def(
      "spline_bubble",
      [](const DoubleArray& cell, int depth) {
        SplineBubble s = spline_bubble(to_cell(cell), depth);
        return py::make_tuple(owned_points(std::move(s.positions)), triangles_array(s.triangles));
      },
      "cell"_a, "depth"_a,
      "The Catmull-Clark limit surface of the cell's faces (the bicubic B-spline bubble of "
      "Fig. 1-2) as (vertices, triangles); no containment guarantee.");
}

}  // namespace

void bind_metrics(py::module_& m) {
  bind_verify(m);
  bind_measures(m);
  bind_loop(m);
}

}  // namespace bubbles::python
