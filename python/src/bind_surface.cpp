// Bubble surfaces (geometry/surface.h) and the shared topology per depth (geometry/topology.h).
// A surface's vertices are a zero-copy view of the C++ positions, kept alive by the Surface
// object; the topology's arrays are read-only views of the shared topology (built once per depth
// and never freed).
#include <pybind11/functional.h>
#include <pybind11/stl.h>

#include <algorithm>
#include <cstddef>

#include "geometry/exceptions.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/surface_args.h"
#include "python/src/surface_result.h"

namespace bubbles::python {

using namespace geometry;
using namespace pybind11::literals;

std::string hard_rule_name(HardRule rule) {
  switch (rule) {
    case HardRule::reflex_hex_edges:
      return "reflex-hex-edges";
    case HardRule::concave_skeleton:
      return "concave-skeleton";
    case HardRule::none:
      return "none";
  }
  return "?";
}

HardRule parse_hard_rule(const std::string& name) {
  for (HardRule r : {HardRule::reflex_hex_edges, HardRule::concave_skeleton, HardRule::none})
    if (name == hard_rule_name(r)) return r;
  throw InvalidInput("hard_rule: unknown rule '" + name +
                     "' (expected reflex-hex-edges, concave-skeleton or none)");
}

namespace {

/// The library's own checks of the adaptive values (validate_surface_options, which
/// make_surface runs; it checks them when adaptive is on), run also when it is off, as the CLI and
/// the scene parser check their values either way; the message is prefixed with the Python
/// keywords.
void check_adaptive(const SurfaceOptions& o) {
  if (o.depth < 0 || o.depth > kMaxDepth) return;  // make_surface names the bad depth
  SurfaceOptions probe;
  probe.adaptive = o.adaptive;
  probe.adaptive.enabled = true;
  // The budget's range depends on the depth; depth 0 (valid without adaptive) is checked only
  // when adaptive is on, with the library's message.
  probe.depth = o.adaptive.enabled ? o.depth : std::max(o.depth, 1);
  try {
    validate_surface_options(probe);
  } catch (const InvalidInput& e) {
    throw InvalidInput(std::string("adaptive keywords (adaptive, max_triangles, "
                                   "adaptive_threshold_deg, adaptive_rounds, "
                                   "adaptive_radial_iterations): ") +
                       e.what());
  }
}

}  // namespace

SurfaceOptions surface_options(int depth, const std::string& fairing, int iterations_per_level,
                               int final_iterations, int finishing_pairs, double finishing_lambda,
                               double finishing_mu, bool normalised_frame, int radial_iterations,
                               double radial_threshold_deg, double radial_volume_weight,
                               double radial_volume_weight_hard, double radial_volume_floor,
                               double radial_volume_weight_floor, int refinish_rounds,
                               double refinish_threshold_deg, double sliver_edge_ratio,
                               double lambda, bool hibernate_face_centres,
                               const std::string& hard_rule, double containment_margin,
                               const AdaptiveArgs& adaptive, py::object observer) {
  SurfaceOptions o;
  o.depth = depth;
  o.fairing = parse_fairing_operator(fairing);
  o.iterations_per_level = iterations_per_level;
  o.final_iterations = final_iterations;
  o.finishing_pairs = finishing_pairs;
  o.finishing_lambda = finishing_lambda;
  o.finishing_mu = finishing_mu;
  o.normalised_frame = normalised_frame;
  o.radial_iterations = radial_iterations;
  o.radial_threshold_deg = radial_threshold_deg;
  o.radial_volume_weight = radial_volume_weight;
  o.radial_volume_weight_hard = radial_volume_weight_hard;
  o.radial_volume_floor = radial_volume_floor;
  o.radial_volume_weight_floor = radial_volume_weight_floor;
  o.refinish_rounds = refinish_rounds;
  o.refinish_threshold_deg = refinish_threshold_deg;
  o.sliver_edge_ratio = sliver_edge_ratio;
  o.lambda = lambda;
  o.hibernate_face_centres = hibernate_face_centres;
  o.hard_rule = parse_hard_rule(hard_rule);
  o.containment_margin = containment_margin;
  o.adaptive.enabled = adaptive.enabled;
  o.adaptive.max_triangles = adaptive.max_triangles;
  o.adaptive.angle_threshold_deg = adaptive.threshold_deg;
  o.adaptive.rounds = adaptive.rounds;
  o.adaptive.radial_iterations = adaptive.radial_iterations;
  check_adaptive(o);
  if (!observer.is_none()) {
    if (!PyCallable_Check(observer.ptr()))
      throw InvalidInput("observer: expected a callable(level, pass, positions) or None");
    const SurfaceTopology& topology = surface_topology(depth);  // validates the depth too
    o.observer = [observer, &topology](int level, int pass, const std::vector<Vec3>& positions) {
      py::gil_scoped_acquire gil;  // make_surface runs with the GIL released
      const std::size_t live = static_cast<std::size_t>(topology.levels[level].n_vertices);
      observer(level, pass,
               points_array(std::vector<Vec3>(positions.begin(), positions.begin() + live)));
    };
  }
  return o;
}

namespace {

/// vertex_class of a vertex that adaptive subdivision added.
constexpr std::uint8_t kAddedVertexClass = 255;

const char* status_name(SurfaceStatus s) {
  return s == SurfaceStatus::ok ? "ok" : "must_break";
}

py::array topology_triangles(const TopologyLevel& level) {
  return readonly_view(level.triangles.data()->data(),
                       {static_cast<py::ssize_t>(level.triangles.size()), 3}, static_owner());
}

py::array topology_tex_coords(const TopologyLevel& level) {
  static_assert(sizeof(Vec2) == 2 * sizeof(double), "Vec2 must be two packed doubles");
  return readonly_view(level.tex_coords.data()->data()->data(),
                       {static_cast<py::ssize_t>(level.tex_coords.size()), 3, 2}, static_owner());
}

py::array vertex_class_view(const SurfaceTopology& t) {
  static_assert(sizeof(VertexClass) == 1, "VertexClass is stored as one byte");
  return readonly_strided_view(reinterpret_cast<const std::uint8_t*>(&t.vertices[0].cls),
                               {static_cast<py::ssize_t>(t.vertices.size())},
                               {static_cast<py::ssize_t>(sizeof(VertexInfo))}, static_owner());
}

template <class T>
py::array int_vector_view(const std::vector<T>& v) {
  return readonly_view(v.data(), {static_cast<py::ssize_t>(v.size())}, static_owner());
}

void bind_topology(py::module_& m) {
  py::enum_<VertexClass>(m, "VertexClass", "Class of a surface vertex (geometry/topology.h).")
      .value("corner", VertexClass::corner)
      .value("edge", VertexClass::edge)
      .value("face_centre", VertexClass::face_centre)
      .value("face", VertexClass::face);

  py::class_<TopologyLevel>(m, "TopologyLevel",
                            "One level of the refinement hierarchy; arrays are read-only views.")
      .def_readonly("n_vertices", &TopologyLevel::n_vertices)
      .def_property_readonly("triangles", &topology_triangles, "(m, 3) int32, outward-oriented.")
      .def_property_readonly(
          "edges",
          [](const TopologyLevel& l) {
            return readonly_view(l.edges.data()->data(),
                                 {static_cast<py::ssize_t>(l.edges.size()), 2}, static_owner());
          },
          "(e, 2) int32 vertex pairs, OpenMesh edge order of this level's mesh.")
      .def_property_readonly("tex_coords", &topology_tex_coords,
                             "(m, 3, 2) float64 texture coordinates per triangle corner (one "
                             "chart per hex face, a 3 x 2 atlas).")
      .def_property_readonly(
          "control_triangle",
          [](const TopologyLevel& l) { return int_vector_view(l.control_triangle); },
          "(m,) int32: the control triangle each triangle lies in.")
      .def_property_readonly("ring_offsets",
                             [](const TopologyLevel& l) { return int_vector_view(l.ring_offsets); })
      .def_property_readonly(
          "ring", [](const TopologyLevel& l) { return int_vector_view(l.ring); },
          "1-ring neighbours in cyclic order: ring[ring_offsets[v]:ring_offsets[v + 1]].")
      .def_property_readonly("face_offsets",
                             [](const TopologyLevel& l) { return int_vector_view(l.face_offsets); })
      .def_property_readonly(
          "vertex_faces", [](const TopologyLevel& l) { return int_vector_view(l.vertex_faces); },
          "Incident triangles: vertex_faces[face_offsets[v]:face_offsets[v + 1]].");

  py::class_<SurfaceTopology>(m, "Topology",
                              "The connectivity shared by every bubble surface of a depth.")
      .def_readonly("depth", &SurfaceTopology::depth)
      .def_property_readonly(
          "levels",
          [](const SurfaceTopology& t) {
            py::list out;
            for (const TopologyLevel& l : t.levels)
              out.append(py::cast(&l, py::return_value_policy::reference));
            return out;
          },
          "levels[0] is the 48-triangle control mesh, levels[depth] the finest.")
      .def_property_readonly("n_vertices",
                             [](const SurfaceTopology& t) { return t.finest().n_vertices; })
      .def_property_readonly(
          "triangles", [](const SurfaceTopology& t) { return topology_triangles(t.finest()); },
          "(m, 3) int32 triangles of the finest level (read-only view).")
      .def_property_readonly(
          "tex_coords", [](const SurfaceTopology& t) { return topology_tex_coords(t.finest()); },
          "(m, 3, 2) float64 texture coordinates of the finest level per triangle corner.")
      .def_property_readonly("vertex_class", &vertex_class_view,
                             "(n,) uint8 VertexClass of every finest-level vertex.")
      .def_property_readonly(
          "vertex_parents",
          [](const SurfaceTopology& t) {
            return readonly_strided_view(&t.vertices[0].parent[0],
                                         {static_cast<py::ssize_t>(t.vertices.size()), 2},
                                         {static_cast<py::ssize_t>(sizeof(VertexInfo)),
                                          static_cast<py::ssize_t>(sizeof(std::int32_t))},
                                         static_owner());
          },
          "(n, 2) int32: endpoints of each vertex's parent edge (-1, -1 for control vertices).")
      .def_property_readonly(
          "vertex_birth_level",
          [](const SurfaceTopology& t) {
            return readonly_strided_view(
                &t.vertices[0].birth_level, {static_cast<py::ssize_t>(t.vertices.size())},
                {static_cast<py::ssize_t>(sizeof(VertexInfo))}, static_owner());
          },
          "(n,) int8: the level each vertex was born at (0 for control vertices).");

  m.attr("MAX_DEPTH") = kMaxDepth;
  m.def("topology", &surface_topology, "depth"_a, py::return_value_policy::reference,
        "The shared topology of depth 0..MAX_DEPTH, built on first use, thread-safe. Raises "
        "InvalidInput for a depth outside 0..MAX_DEPTH.");
  m.def("vertex_count", &vertex_count, "depth"_a, "2 + 24 * 4^depth.");
  m.def("triangle_count", &triangle_count, "depth"_a, "48 * 4^depth.");
}

}  // namespace

void bind_surface(py::module_& m) {
  bind_topology(m);

  py::class_<SurfaceResult, std::shared_ptr<SurfaceResult>>(
      m, "Surface",
      "A bubble surface: vertices indexed like topology(depth). Its arrays are read-only; "
      "vertices is a view of the C++ positions that keeps this Surface alive.")
      .def_property_readonly("depth", [](const SurfaceResult& r) { return r.surface.depth; })
      .def_property_readonly(
          "vertices",
          [](py::object self) {
            const Surface& s = self.cast<const SurfaceResult&>().surface;
            return readonly_view(s.positions.data()->data(),
                                 {static_cast<py::ssize_t>(s.positions.size()), 3}, self);
          },
          "(n, 3) float64 positions (zero-copy view).")
      .def_property_readonly(
          "triangles",
          [](py::object self) -> py::array {
            const Surface& s = self.cast<const SurfaceResult&>().surface;
            if (!is_adaptive(s)) return topology_triangles(surface_topology(s.depth).finest());
            return readonly_view(s.triangles.data()->data(),
                                 {static_cast<py::ssize_t>(s.triangles.size()), 3}, self);
          },
          "(m, 3) int32 outward-oriented triangles (read-only view): the shared topology's for "
          "a uniform surface, the surface's own (a view that keeps this Surface alive) for an "
          "adaptive one.")
      .def_property_readonly(
          "vertex_class",
          [](const SurfaceResult& r) -> py::array {
            const SurfaceTopology& t = surface_topology(r.surface.depth);
            if (!is_adaptive(r.surface)) return vertex_class_view(t);
            // The refinement's added vertices have no class recorded: kAddedVertexClass.
            std::vector<std::uint8_t> cls(r.surface.positions.size(), kAddedVertexClass);
            for (std::size_t v = 0; v < t.vertices.size(); ++v)
              cls[v] = static_cast<std::uint8_t>(t.vertices[v].cls);
            const auto n = static_cast<py::ssize_t>(cls.size());
            return owned_array(std::move(cls), {n});
          },
          "(n,) uint8 VertexClass per vertex: 0 corner, 1 edge, 2 face_centre, 3 face; 255 for "
          "the vertices adaptive subdivision added (indices >= uniform_vertex_count). A "
          "read-only view of the topology for a uniform surface, a copy for an adaptive one.")
      .def_property_readonly(
          "tex_coords",
          [](py::object self) -> py::array {
            const Surface& s = self.cast<const SurfaceResult&>().surface;
            if (!is_adaptive(s)) return topology_tex_coords(surface_topology(s.depth).finest());
            return readonly_view(s.tex_coords.data()->data()->data(),
                                 {static_cast<py::ssize_t>(s.tex_coords.size()), 3, 2}, self);
          },
          "(m, 3, 2) float64 texture coordinates per triangle corner (the surface's own for an "
          "adaptive one).")
      .def_property_readonly(
          "adaptive", [](const SurfaceResult& r) { return is_adaptive(r.surface); },
          "True when adaptive subdivision refined this surface (it has its own triangles); "
          "False for a uniform one, also when adaptive=True found nothing to refine.")
      .def_property_readonly(
          "uniform_vertex_count",
          [](const SurfaceResult& r) { return vertex_count(r.surface.depth); },
          "vertex_count(depth): the vertices indexed like topology(depth); an adaptive "
          "surface's added vertices follow them.")
      .def_property_readonly("cell", [](const SurfaceResult& r) { return cell_array(r.cell); })
      .def_property_readonly(
          "kernel_point", [](const SurfaceResult& r) { return vec3_array(r.surface.kernel_point); },
          "The point the surface is star-shaped around.")
      .def_property_readonly(
          "status", [](const SurfaceResult& r) { return status_name(r.surface.status); },
          "'ok' (faired, contained by construction) or 'must_break' (no kernel point: the "
          "unfaired control surface; the cell should be broken down).")
      .def_property_readonly(
          "ok", [](const SurfaceResult& r) { return r.surface.status == SurfaceStatus::ok; })
      .def_property_readonly(
          "stats",
          [](const SurfaceResult& r) {
            const SurfaceStats& s = r.surface.stats;
            return py::dict("moves"_a = s.moves, "moves_shortened"_a = s.moves_shortened,
                            "moves_reverted"_a = s.moves_reverted,
                            "refinish_rounds"_a = s.refinish_rounds,
                            "volume_floor"_a = static_cast<int>(s.volume_floor));
          },
          "Vertex moves attempted, shortened to stay in their cone, reverted; refinishing "
          "rounds run (0 below refinish_threshold_deg); 1 when the surface was smoothed again "
          "under radial_volume_floor.")
      .def("__repr__", [](const SurfaceResult& r) {
        return "Surface(depth=" + std::to_string(r.surface.depth) +
               (is_adaptive(r.surface) ? std::string(", adaptive") : std::string()) +
               ", vertices=" + std::to_string(r.surface.positions.size()) +
               ", triangles=" + std::to_string(surface_triangles(r.surface).size()) +
               ", status=" + status_name(r.surface.status) + ")";
      });

  m.def(
      "surface",
      [](const DoubleArray& cell, BUBBLES_SURFACE_PARAMS, py::object observer) {
        auto result = std::make_shared<SurfaceResult>();
        result->cell = to_cell(cell);
        const SurfaceOptions options = BUBBLES_SURFACE_OPTIONS(std::move(observer));
        {
          py::gil_scoped_release release;
          SurfaceWorkspace work;
          make_surface(result->cell, options, work, result->surface);
        }
        return result;
      },
      "cell"_a, BUBBLES_SURFACE_KWARGS,
      "The faired bubble surface of an (8, 3) cell (geometry::make_surface); one keyword per "
      "SurfaceOptions field with its C++ default (adaptive, max_triangles, adaptive_threshold_deg, "
      "adaptive_rounds, adaptive_radial_iterations are SurfaceOptions::adaptive's fields). With "
      "adaptive=True the surface is refined where it bends and has its own triangles and "
      "tex_coords (docs/adaptive-subdivision.md). fairing: 'none', 'umbrella' or "
      "'curvature-weighted'; hard_rule: 'reflex-hex-edges', 'concave-skeleton' or 'none'. "
      "Promises: if status == 'ok', every vertex lies strictly inside the cell's bounding volume "
      "and the surface does not intersect itself. Raises InvalidCell for degenerate / inverted "
      "cells and InvalidInput for bad options; does not run the exact twisted test (call "
      "check_cell first for untrusted cells). Releases the GIL; thread-safe.");

  m.def(
      "refined_control_positions",
      [](const DoubleArray& cell, int depth) {
        return owned_points(refined_control_positions(to_cell(cell), depth));
      },
      "cell"_a, "depth"_a = 2,
      "The refined control mesh (no fairing, no margin): every vertex on the bounding volume.");
  m.def(
      "vertex_roles",
      [](const DoubleArray& cell, BUBBLES_SURFACE_PARAMS, py::object observer) {
        const SurfaceOptions options = BUBBLES_SURFACE_OPTIONS(std::move(observer));
        std::vector<std::uint8_t> roles = vertex_roles(to_cell(cell), options);
        const auto n = static_cast<py::ssize_t>(roles.size());
        return owned_array(std::move(roles), {n});
      },
      "cell"_a, BUBBLES_SURFACE_KWARGS,
      "Per vertex of the finest level: 1 hard, 2 hibernate, 0 soft, as the fairing used it "
      "(the uniform surface's vertices; the adaptive keywords are checked, not used).");
  m.def(
      "kernel_point",
      [](const DoubleArray& cell) -> py::object {
        std::array<Vec3, kControlVertices> control;
        control_positions(to_cell(cell).corners, control.data());
        Vec3 kernel;
        if (!find_kernel_point(control, kernel)) return py::none();
        return vec3_array(kernel);
      },
      "cell"_a,
      "A point from which every control triangle faces outward, or None when the bounding "
      "volume has none (not star-shaped).");
}

}  // namespace bubbles::python
