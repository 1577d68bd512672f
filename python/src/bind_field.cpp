// Fields (flow/field.h, flow/analytic.h, flow/grid_field.h): analytic fields by name and
// parameters, grid fields from NumPy arrays, batch sampling; and the seeds (flow/seeds.h).
// Files (VTK legacy, PLOT3D) are read in bind_io.cpp.
#include <pybind11/stl.h>

#include <map>

#include "flow/seeds.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/field_types.h"

namespace bubbles::python {

using namespace flow;
using namespace pybind11::literals;

namespace {

/// Vectors given as (nk, nj, ni, 3) (C order: i fastest, the grids' point order) or as (n, 3)
/// with dims (ni, nj, nk).
std::vector<Vec3> grid_vectors(const DoubleArray& a, py::object dims_arg, GridDims& dims,
                               const char* what) {
  if (a.ndim() == 4 && a.shape(3) == 3) {
    const GridDims from_shape{static_cast<int>(a.shape(2)), static_cast<int>(a.shape(1)),
                              static_cast<int>(a.shape(0))};
    if (!dims_arg.is_none() && dims_arg.cast<GridDims>() != from_shape)
      throw InvalidInput(std::string(what) + ": dims do not match the (nk, nj, ni, 3) shape");
    dims = from_shape;
    auto flat = DoubleArray::ensure(a.attr("reshape")(-1, 3));
    return to_points(flat, what);
  }
  if (dims_arg.is_none())
    throw InvalidInput(std::string(what) +
                       ": give an (nk, nj, ni, 3) array, or an (n, 3) array and dims=(ni, nj, nk)");
  dims = dims_arg.cast<GridDims>();
  return to_points(a, what);
}

std::vector<int> grid_iblank(py::object iblank) {
  if (iblank.is_none()) return {};
  auto a = py::array_t<int, py::array::c_style | py::array::forcecast>::ensure(iblank);
  if (!a) throw InvalidInput("iblank: expected an integer array, one value per grid point");
  return std::vector<int>(a.data(), a.data() + a.size());
}

}  // namespace

WallOptions wall_options(double wall_speed_fraction, const std::vector<std::string>& wall_sides,
                         bool blanked_walls) {
  WallOptions w;
  w.wall_speed_fraction = wall_speed_fraction;
  w.blanked_walls = blanked_walls;
  for (const std::string& s : wall_sides) {
    bool found = false;
    for (int i = 0; i < 6; ++i)
      if (s == to_string(static_cast<GridSide>(i))) w.wall_sides[i] = found = true;
    if (!found)
      throw InvalidInput("wall_sides: unknown side '" + s + "' (expected i-, i+, j-, j+, k-, k+)");
  }
  return w;
}

namespace {

void bind_field_classes(py::module_& m) {
  m.attr("VALIDITY") = py::make_tuple("valid", "outside_domain", "inside_obstacle", "blanked");

  py::class_<VectorField, FieldPtr>(
      m, "Field",
      "A steady vector field sampled in batches (flow/field.h). Immutable; sampling is "
      "thread-safe and releases the GIL.")
      .def(
          "sample",
          [](const VectorField& f, const DoubleArray& points) {
            const std::vector<Vec3> p = to_points(points, "points");
            std::vector<Vec3> v(p.size());
            py::array_t<std::uint8_t> validity(static_cast<py::ssize_t>(p.size()));
            static_assert(sizeof(Validity) == 1, "Validity is one byte");
            auto* dst = reinterpret_cast<Validity*>(validity.mutable_data());
            {
              py::gil_scoped_release release;
              f.sample(p.data(), p.size(), v.data(), dst);
            }
            return py::make_tuple(owned_points(std::move(v)), validity);
          },
          "points"_a,
          "(velocity (n, 3), validity (n,) uint8) at the points; velocity is zero where "
          "validity != 0 (VALIDITY names the codes: valid, outside_domain, inside_obstacle, "
          "blanked).")
      .def_property_readonly(
          "bounds",
          [](const VectorField& f) {
            const Bounds b = f.bounds();
            return py::make_tuple(vec3_array(b.lo), vec3_array(b.hi));
          },
          "(lo, hi) of the domain (infinite for unbounded analytic fields).")
      .def("describe", &VectorField::describe, "One line naming the field and its parameters.")
      .def("__repr__", [](const VectorField& f) { return "Field(" + f.describe() + ")"; });

  py::class_<AnalyticVectorField, VectorField, std::shared_ptr<AnalyticVectorField>>(
      m, "AnalyticField", "An analytic field with its exact divergence (flow/analytic.h).")
      .def_property_readonly("name", &AnalyticVectorField::name)
      .def_property_readonly("divergence_free", &AnalyticVectorField::divergence_free)
      .def_property_readonly("parameters",
                             [](const AnalyticVectorField& f) {
                               py::dict d;
                               for (const FieldParameter& p : f.parameters())
                                 d[py::str(p.name)] = p.value;
                               return d;
                             })
      .def(
          "divergence",
          [](const AnalyticVectorField& f, const DoubleArray& points) {
            const std::vector<Vec3> p = to_points(points, "points");
            py::array_t<double> out(static_cast<py::ssize_t>(p.size()));
            for (std::size_t i = 0; i < p.size(); ++i) out.mutable_data()[i] = f.divergence(p[i]);
            return out;
          },
          "points"_a, "(n,) exact divergence at the points.");

  py::class_<GridField, VectorField, std::shared_ptr<GridField>>(
      m, "GridField", "Vectors at the points of a structured grid, trilinearly interpolated.")
      .def_property_readonly("dims", &GridField::dims, "(ni, nj, nk) points.")
      .def_property_readonly(
          "vectors",
          [](py::object self) {
            const GridField& g = self.cast<const GridField&>();
            return readonly_view(g.vectors().data()->data(),
                                 {static_cast<py::ssize_t>(g.vectors().size()), 3}, self);
          },
          "(n, 3) float64 per-point vectors, i fastest: a read-only view that keeps the field "
          "alive.")
      .def_property_readonly("max_speed", &GridField::max_speed)
      .def_property_readonly("has_walls", &GridField::has_walls)
      .def_property_readonly("hole_face_count", &GridField::hole_face_count,
                             "Faces between live cells and cells with a blanked corner that are "
                             "walls (0 without iblank or with blanked_walls=False).")
      .def_property_readonly("cell_count", &GridField::cell_count);

  m.def("analytic_field_names", &analytic_field_names,
        "The analytic field names: uniform, rotation, linear, saddle, rankine, burgers, abc, "
        "hill, potential_sphere, stokes_sphere, lorenz, vortical.");
  m.def(
      "analytic_field_defaults",
      [](const std::string& name) {
        py::dict d;
        for (const FieldParameter& p : analytic_field_defaults(name)) d[py::str(p.name)] = p.value;
        return d;
      },
      "name"_a, "The parameters of field `name` with their defaults, as a dict.");
  m.def(
      "analytic_field",
      [](const std::string& name, py::kwargs params) -> FieldPtr {
        std::map<std::string, double> p;
        for (auto item : params) p[item.first.cast<std::string>()] = item.second.cast<double>();
        return FieldPtr(make_analytic_field(name, p));
      },
      "name"_a,
      "Builds analytic field `name` with keyword parameters (others keep their defaults), e.g. "
      "analytic_field('rankine', core_radius=0.5). Raises InvalidInput naming an unknown field "
      "or parameter, or one out of range.");
}

void bind_grid_fields(py::module_& m) {
  m.def(
      "uniform_grid_field",
      [](const DoubleArray& vectors, const DoubleArray& origin, const DoubleArray& spacing,
         py::object dims, py::object iblank, double wall_speed_fraction,
         const std::vector<std::string>& wall_sides, bool blanked_walls) -> FieldPtr {
        GridDims d{};
        std::vector<Vec3> v = grid_vectors(vectors, dims, d, "vectors");
        return std::make_shared<UniformGridField>(
            d, to_vec3(origin, "origin"), to_vec3(spacing, "spacing"), std::move(v),
            grid_iblank(iblank), wall_options(wall_speed_fraction, wall_sides, blanked_walls));
      },
      "vectors"_a, "origin"_a, "spacing"_a, "dims"_a = py::none(), "iblank"_a = py::none(),
      "wall_speed_fraction"_a = WallOptions{}.wall_speed_fraction,
      "wall_sides"_a = std::vector<std::string>{}, "blanked_walls"_a = true,
      "A uniform grid: point (i, j, k) at origin + (i, j, k) * spacing. vectors is "
      "(nk, nj, ni, 3), or (n, 3) with dims=(ni, nj, nk). wall_sides lists boundaries that are "
      "walls ('i-', 'i+', 'j-', 'j+', 'k-', 'k+'); blanked_walls makes the faces of IBLANK holes "
      "walls too. Raises InvalidInput for bad sizes or values.");
  m.def(
      "rectilinear_grid_field",
      [](std::vector<double> x, std::vector<double> y, std::vector<double> z,
         const DoubleArray& vectors, py::object iblank, double wall_speed_fraction,
         const std::vector<std::string>& wall_sides, bool blanked_walls) -> FieldPtr {
        GridDims d{static_cast<int>(x.size()), static_cast<int>(y.size()),
                   static_cast<int>(z.size())};
        std::vector<Vec3> v = grid_vectors(vectors, py::cast(d), d, "vectors");
        return std::make_shared<RectilinearGridField>(
            std::move(x), std::move(y), std::move(z), std::move(v), grid_iblank(iblank),
            wall_options(wall_speed_fraction, wall_sides, blanked_walls));
      },
      "x"_a, "y"_a, "z"_a, "vectors"_a, "iblank"_a = py::none(),
      "wall_speed_fraction"_a = WallOptions{}.wall_speed_fraction,
      "wall_sides"_a = std::vector<std::string>{}, "blanked_walls"_a = true,
      "A rectilinear grid: point (i, j, k) at (x[i], y[j], z[k]) (strictly increasing).");
  m.def(
      "curvilinear_grid_field",
      [](const DoubleArray& points, const DoubleArray& vectors, py::object dims, py::object iblank,
         double wall_speed_fraction, const std::vector<std::string>& wall_sides,
         bool blanked_walls) -> FieldPtr {
        GridDims d{}, dp{};
        std::vector<Vec3> v = grid_vectors(vectors, dims, d, "vectors");
        std::vector<Vec3> p = grid_vectors(points, py::cast(d), dp, "points");
        return std::make_shared<CurvilinearGridField>(
            d, std::move(p), std::move(v), grid_iblank(iblank),
            wall_options(wall_speed_fraction, wall_sides, blanked_walls));
      },
      "points"_a, "vectors"_a, "dims"_a = py::none(), "iblank"_a = py::none(),
      "wall_speed_fraction"_a = WallOptions{}.wall_speed_fraction,
      "wall_sides"_a = std::vector<std::string>{}, "blanked_walls"_a = true,
      "A curvilinear grid: one position per point, arrays as for uniform_grid_field.");
}

void bind_seeds(py::module_& m) {
  m.def(
      "seed_box",
      [](const DoubleArray& centre, const DoubleArray& size, py::object orientation) {
        BoxSeed box;
        box.centre = to_vec3(centre, "centre");
        box.size = to_vec3(size, "size");
        if (!orientation.is_none()) {
          auto o = DoubleArray::ensure(orientation);
          if (!o || o.ndim() != 2 || o.shape(0) != 3 || o.shape(1) != 3)
            throw InvalidInput("orientation: expected a (3, 3) rotation matrix");
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c) box.orientation(r, c) = o.data()[3 * r + c];
        }
        return cell_array(seed_box(box));
      },
      "centre"_a, "size"_a, "orientation"_a = py::none(),
      "A box cell of edge lengths `size` along the columns of `orientation` (a rotation), "
      "centred at `centre`. Raises InvalidInput for a bad size or a non-rotation.");
  m.def(
      "seed_rake",
      [](const DoubleArray& start, const DoubleArray& end, const std::vector<double>& sizes) {
        const std::vector<HexCell> cells =
            seed_rake(to_vec3(start, "start"), to_vec3(end, "end"), sizes);
        py::array_t<double> out(
            {static_cast<py::ssize_t>(cells.size()), py::ssize_t{8}, py::ssize_t{3}});
        for (std::size_t i = 0; i < cells.size(); ++i)
          for (int c = 0; c < 8; ++c)
            for (int k = 0; k < 3; ++k)
              out.mutable_data()[24 * i + 3 * c + k] = cells[i].corners[c][k];
        return out;
      },
      "start"_a, "end"_a, "sizes"_a,
      "A rake (Fig. 12): one cube per size, centred at evenly spaced points from start to end; "
      "(k, 8, 3).");
  m.def(
      "seed_grid_cell",
      [](const GridField& grid, int i, int j, int k) {
        auto* curvilinear = dynamic_cast<const CurvilinearGridField*>(&grid);
        if (!curvilinear) throw InvalidInput("seed_grid_cell: the field is not a curvilinear grid");
        return cell_array(seed_grid_cell(*curvilinear, i, j, k));
      },
      "grid"_a, "i"_a, "j"_a, "k"_a, "Cell (i, j, k) of a curvilinear grid as a positive cell.");
  m.def(
      "check_seed",
      [](const DoubleArray& cell, const VectorField& field, const geometry::Obstacle* obstacle,
         const std::string& name) {
        const HexCell c = to_cell(cell);
        py::gil_scoped_release release;
        check_seed(c, field, obstacle, name);
      },
      "cell"_a, "field"_a, "obstacle"_a = nullptr, "name"_a = "seed",
      "Raises InvalidInput, starting \"seed '<name>'\", when the cell cannot start a bubble: a "
      "bad cell, a corner without valid field data, or a corner inside the obstacle.");
}

}  // namespace

void bind_field(py::module_& m) {
  bind_field_classes(m);
  bind_grid_fields(m);
  bind_seeds(m);
}

}  // namespace bubbles::python
