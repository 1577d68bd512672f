// Cells (geometry/hex_cell.h): an (8, 3) float64 array of corners in VTK order; the presets,
// random cells by kind and seed, check_cell and the cell parser.
#include <pybind11/stl.h>

#include "geometry/hex_cell.h"
#include "geometry/verify.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"

namespace bubbles::python {

using namespace geometry;
using namespace pybind11::literals;

void bind_cell(py::module_& m) {
  py::enum_<CellDefect>(m, "CellDefect", "Why a cell cannot carry a bubble.")
      .value("none", CellDefect::none)
      .value("degenerate", CellDefect::degenerate)
      .value("inverted", CellDefect::inverted)
      .value("twisted", CellDefect::twisted);

  py::class_<CellCheck>(m, "CellCheck", "Outcome of check_cell.")
      .def_readonly("defect", &CellCheck::defect)
      .def_readonly("volume", &CellCheck::volume,
                    "Signed volume of the bounding volume (control polyhedron).")
      .def_readonly("message", &CellCheck::message, "Empty when defect is none.")
      .def_property_readonly("ok", &CellCheck::ok)
      .def("__bool__", &CellCheck::ok)
      .def("__repr__", [](const CellCheck& c) {
        return "CellCheck(" + std::string(c.ok() ? "ok" : c.message) +
               ", volume=" + std::to_string(c.volume) + ")";
      });

  m.attr("HEX_EDGES") = py::cast(kHexEdges);
  m.attr("HEX_FACES") = py::cast(kHexFaces);
  // The kinds in enum order, asked of the library so that kinds it gains appear here too.
  py::list kinds;
  for (int i = 0; i < 256; ++i) {
    const std::string_view name = to_string(static_cast<CellKind>(i));
    if (name == "?" || name.empty()) break;
    kinds.append(py::str(name.data(), name.size()));
  }
  m.attr("CELL_KINDS") = py::tuple(kinds);
  m.attr("PRESETS") = py::make_tuple("cube", "concave", "twisted", "thin", "random");

  m.def("unit_cube", [] { return cell_array(unit_cube()); },
        "The axis-aligned unit cube [0,1]^3 as an (8, 3) array, VTK corner order.");
  m.def(
      "random_cell",
      [](const std::string& kind, std::uint64_t seed) {
        return cell_array(random_cell(parse_cell_kind(kind), seed));
      },
      "kind"_a, "seed"_a,
      "A random cell of a kind in CELL_KINDS ('convex', 'concave', 'thin', 'twisted', ...), "
      "reproducible from seed "
      "(same seed, same cell, any platform). Raises InvalidInput for an unknown kind.");
  m.def(
      "preset_cell",
      [](const std::string& name, std::uint64_t seed) {
        return cell_array(preset_cell(name, seed));
      },
      "name"_a, "seed"_a = 1,
      "Named presets of the command line: 'cube', 'concave', 'twisted', 'thin', 'random' (random "
      "uses seed and a random kind). Raises InvalidInput on an unknown name.");
  m.def(
      "parse_cell",
      [](const std::string& text, const std::string& source) {
        return cell_array(parse_cell(text, source));
      },
      "text"_a, "source"_a = "<text>",
      "Parses 24 whitespace- or comma-separated numbers (corner 0 x y z, corner 1 ...). Raises "
      "InvalidInput naming source and the offending token.");
  m.def(
      "check_cell",
      [](const DoubleArray& cell, double degenerate_tolerance) {
        const HexCell c = to_cell(cell);
        py::gil_scoped_release release;  // the twisted test is exact (CGAL)
        return check_cell(c, CellCheckOptions{degenerate_tolerance});
      },
      "cell"_a, "degenerate_tolerance"_a = 1e-9,
      "Classifies the cell: none, degenerate (|volume| < tolerance * diagonal^3), inverted or "
      "twisted (control faces intersect, exact CGAL test). Thread-safe; releases the GIL.");
  m.def(
      "require_valid_cell",
      [](const DoubleArray& cell, double degenerate_tolerance) {
        const HexCell c = to_cell(cell);
        py::gil_scoped_release release;
        require_valid_cell(c, CellCheckOptions{degenerate_tolerance});
      },
      "cell"_a, "degenerate_tolerance"_a = 1e-9,
      "Raises InvalidCell with check_cell's message when the cell has a defect.");
  m.def(
      "trilinear",
      [](const DoubleArray& cell, double u, double v, double w) {
        return vec3_array(trilinear(to_cell(cell), u, v, w));
      },
      "cell"_a, "u"_a, "v"_a, "w"_a, "Maps (u, v, w) in [0,1]^3 through the cell's trilinear map.");
  m.def(
      "control_mesh_self_intersects",
      [](const DoubleArray& cell) {
        const HexCell c = to_cell(cell);
        py::gil_scoped_release release;
        return control_mesh_self_intersects(c);
      },
      "cell"_a, "True if control triangles of the cell intersect (exact; the twisted defect).");
}

}  // namespace bubbles::python
