// Obstacles (geometry/obstacle.h): closed meshes in a CGAL AABB tree, with batch queries; and
// the procedural shapes (geometry/obstacle_shapes.h).
#include <pybind11/stl.h>

#include "geometry/obstacle.h"
#include "geometry/obstacle_shapes.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"

namespace bubbles::python {

using namespace geometry;
using namespace pybind11::literals;

namespace {

py::tuple shape_tuple(ShapeMesh&& s) {
  py::array_t<std::int32_t> tris = triangles_array(s.triangles);
  return py::make_tuple(owned_points(std::move(s.positions)), tris);
}

}  // namespace

void bind_obstacle(py::module_& m) {
  py::class_<Obstacle, std::shared_ptr<Obstacle>>(
      m, "Obstacle",
      "A closed, outward-oriented triangle mesh in an AABB tree (geometry/obstacle.h). Queries "
      "are const and thread-safe; batch queries release the GIL.")
      .def(py::init([](const std::string& name, const DoubleArray& vertices,
                       const IntArray& triangles, bool reorient, bool check_self_intersection) {
             std::vector<Vec3> p = to_points(vertices, "vertices");
             std::vector<Tri> t = to_triangles(triangles, "triangles");
             py::gil_scoped_release release;
             return std::make_shared<Obstacle>(name, std::move(p), std::move(t),
                                               ObstacleOptions{reorient, check_self_intersection});
           }),
           "name"_a, "vertices"_a, "triangles"_a, "reorient"_a = false,
           "check_self_intersection"_a = true,
           "Builds and validates the obstacle. Raises InvalidInput, starting \"obstacle "
           "'<name>'\" and naming the vertex, edge or triangle, for an empty, open, non-manifold, "
           "inconsistently oriented, self-intersecting or inward mesh (unless reorient).")
      .def_property_readonly("name", &Obstacle::name)
      .def_property_readonly("vertices", [](const Obstacle& o) { return points_array(o.positions()); })
      .def_property_readonly("triangles",
                             [](const Obstacle& o) { return triangles_array(o.triangles()); })
      .def_property_readonly("volume", &Obstacle::volume)
      .def_property_readonly("reoriented", &Obstacle::reoriented)
      .def_property_readonly("is_wall", &Obstacle::is_wall,
                             "True for the open wall of gridded data (a simulation's 'walls').")
      .def_property_readonly("bounds",
                             [](const Obstacle& o) {
                               const ObstacleBounds b = o.bounds();
                               return py::make_tuple(vec3_array(b.lo), vec3_array(b.hi));
                             })
      .def(
          "inside",
          [](const Obstacle& o, const DoubleArray& points) {
            const std::vector<Vec3> p = to_points(points, "points");
            py::array_t<bool> out(static_cast<py::ssize_t>(p.size()));
            static_assert(sizeof(bool) == sizeof(std::uint8_t), "bool is one byte");
            auto* dst = reinterpret_cast<std::uint8_t*>(out.mutable_data());
            py::gil_scoped_release release;
            o.inside(p.data(), p.size(), dst);
            return out;
          },
          "points"_a,
          "(n,) bool: exactly inside the closed solid (points on the surface count as inside).")
      .def(
          "distance",
          [](const Obstacle& o, const DoubleArray& points) {
            const std::vector<Vec3> p = to_points(points, "points");
            py::array_t<double> out(static_cast<py::ssize_t>(p.size()));
            double* dst = out.mutable_data();
            py::gil_scoped_release release;
            o.distance(p.data(), p.size(), dst);
            return out;
          },
          "points"_a, "(n,) unsigned distance to the surface.")
      .def(
          "signed_distance",
          [](const Obstacle& o, const DoubleArray& points) {
            const std::vector<Vec3> p = to_points(points, "points");
            py::array_t<double> out(static_cast<py::ssize_t>(p.size()));
            double* dst = out.mutable_data();
            py::gil_scoped_release release;
            o.signed_distance(p.data(), p.size(), dst);
            return out;
          },
          "points"_a, "(n,) distance, negative strictly inside, positive outside.")
      .def(
          "closest",
          [](const Obstacle& o, const DoubleArray& points) {
            const std::vector<Vec3> p = to_points(points, "points");
            std::vector<ClosestPoint> c(p.size());
            {
              py::gil_scoped_release release;
              o.closest(p.data(), p.size(), c.data());
            }
            std::vector<Vec3> point(c.size()), normal(c.size());
            py::array_t<std::int32_t> tri(static_cast<py::ssize_t>(c.size()));
            py::array_t<double> dist(static_cast<py::ssize_t>(c.size()));
            for (std::size_t i = 0; i < c.size(); ++i) {
              point[i] = c[i].point;
              normal[i] = c[i].normal;
              tri.mutable_data()[i] = c[i].triangle;
              dist.mutable_data()[i] = c[i].distance;
            }
            return py::dict("point"_a = owned_points(std::move(point)),
                            "normal"_a = owned_points(std::move(normal)), "triangle"_a = tri,
                            "distance"_a = dist);
          },
          "points"_a,
          "The closest surface points: a dict of arrays point (n, 3), normal (n, 3) (outward "
          "normal of the tangent plane), triangle (n,) and distance (n,).")
      .def(
          "segment_hits",
          [](const Obstacle& o, const DoubleArray& a, const DoubleArray& b) {
            return o.segment_hits(to_vec3(a, "a"), to_vec3(b, "b"));
          },
          "a"_a, "b"_a, "Exact: does the closed segment [a, b] touch or cross the surface?")
      .def(
          "intersects_cell",
          [](const Obstacle& o, const DoubleArray& cell) {
            const HexCell c = to_cell(cell);
            py::gil_scoped_release release;
            return o.intersects_hex(c.corners);
          },
          "cell"_a,
          "Exact: do the cell's bounding volume and the obstacle's solid share a point? (the "
          "split test)")
      .def("__repr__", [](const Obstacle& o) {
        return "Obstacle('" + o.name() + "', triangles=" + std::to_string(o.triangles().size()) +
               ")";
      });

  m.def(
      "icosphere",
      [](const DoubleArray& centre, double radius, int subdivisions) {
        return shape_tuple(icosphere(to_vec3(centre, "centre"), radius, subdivisions));
      },
      "centre"_a, "radius"_a, "subdivisions"_a = 3,
      "(vertices, triangles) of an icosphere inscribed in the sphere (20 * 4^s triangles).");
  m.def(
      "box_mesh",
      [](const DoubleArray& lo, const DoubleArray& hi) {
        return shape_tuple(box_mesh(to_vec3(lo, "lo"), to_vec3(hi, "hi")));
      },
      "lo"_a, "hi"_a, "(vertices, triangles) of the axis-aligned box [lo, hi].");
  m.def(
      "cylinder_mesh",
      [](const DoubleArray& base, const DoubleArray& top, double radius, int segments) {
        return shape_tuple(
            cylinder_mesh(to_vec3(base, "base"), to_vec3(top, "top"), radius, segments));
      },
      "base"_a, "top"_a, "radius"_a, "segments"_a = 32,
      "(vertices, triangles) of a capped cylinder from base to top.");
}

}  // namespace bubbles::python
