// Files (io/): mesh reading (OFF, PLY, OBJ, STL) and writing (OFF, PLY), field files (VTK
// legacy and XML, PLOT3D) and scenes (io/scene.h: load, build, make a simulation, run). Kept apart
// from the other bindings because io/ changes more often than geometry/ and flow/.
#include <pybind11/stl.h>

#include "io/grid_fields.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"
#include "io/run_directory.h"
#include "io/run_series.h"
#include "io/scene.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml_reader.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/field_types.h"
#include "python/src/simulation_handle.h"
#include "python/src/surface_args.h"
#include "python/src/surface_result.h"

namespace bubbles::python {

using namespace pybind11::literals;

namespace {

io::PositionPrecision parse_precision(const std::string& name) {
  if (name == "float64") return io::PositionPrecision::float64;
  if (name == "float32") return io::PositionPrecision::float32;
  throw InvalidInput("precision: unknown '" + name + "' (expected float64 or float32)");
}

io::ExportOptions export_options(bool binary, bool normals, bool tex_coords,
                                 const std::string& precision, py::object scalar, double scalar_min,
                                 double scalar_max, const std::string& colour_map) {
  io::ExportOptions o;
  o.precision = parse_precision(precision);
  o.binary = binary;
  o.normals = normals;
  o.tex_coords = tex_coords;
  if (!scalar.is_none()) {
    auto a = DoubleArray::ensure(scalar);
    if (!a || a.ndim() != 1) throw InvalidInput("scalar: expected one value per vertex");
    o.scalar.assign(a.data(), a.data() + a.size());
  }
  o.scalar_min = scalar_min;
  o.scalar_max = scalar_max;
  o.colour_map = colour_map;
  return o;
}

const io::ExportOptions kExportDefaults{};

std::string precision_name(io::PositionPrecision p) {
  return p == io::PositionPrecision::float64 ? "float64" : "float32";
}

/// The surface options as the keyword arguments of surface() / Simulation.surfaces().
py::dict surface_kwargs(const geometry::SurfaceOptions& o) {
  return py::dict(
      "depth"_a = o.depth, "fairing"_a = std::string(geometry::to_string(o.fairing)),
      "iterations_per_level"_a = o.iterations_per_level, "final_iterations"_a = o.final_iterations,
      "finishing_pairs"_a = o.finishing_pairs, "finishing_lambda"_a = o.finishing_lambda,
      "finishing_mu"_a = o.finishing_mu, "normalised_frame"_a = o.normalised_frame,
      "radial_iterations"_a = o.radial_iterations,
      "radial_threshold_deg"_a = o.radial_threshold_deg,
      "radial_volume_weight"_a = o.radial_volume_weight,
      "radial_volume_weight_hard"_a = o.radial_volume_weight_hard,
      "radial_volume_floor"_a = o.radial_volume_floor,
      "radial_volume_weight_floor"_a = o.radial_volume_weight_floor,
      "refinish_rounds"_a = o.refinish_rounds,
      "refinish_threshold_deg"_a = o.refinish_threshold_deg,
      "sliver_edge_ratio"_a = o.sliver_edge_ratio, "lambda_"_a = o.lambda,
      "hibernate_face_centres"_a = o.hibernate_face_centres,
      "hard_rule"_a = hard_rule_name(o.hard_rule), "containment_margin"_a = o.containment_margin,
      "adaptive"_a = o.adaptive.enabled, "max_triangles"_a = o.adaptive.max_triangles,
      "adaptive_threshold_deg"_a = o.adaptive.angle_threshold_deg,
      "adaptive_rounds"_a = o.adaptive.rounds,
      "adaptive_radial_iterations"_a = o.adaptive.radial_iterations);
}

std::shared_ptr<SimulationHandle> simulation_of(const io::SceneObjects& objects) {
  auto h = std::make_shared<SimulationHandle>();
  h->field = mutable_field(objects.field);
  py::gil_scoped_release release;
  h->sim = io::make_simulation(objects);
  return h;
}

void bind_meshes(py::module_& m) {
  m.def(
      "read_mesh",
      [](const std::string& path) {
        io::MeshData d;
        {
          py::gil_scoped_release release;
          d = io::read_mesh(path);
        }
        py::array_t<std::int32_t> tris = triangles_array(d.triangles);
        return py::dict("vertices"_a = owned_points(std::move(d.positions)), "triangles"_a = tris,
                        "colours"_a = owned_points(std::move(d.colours)),
                        "normals"_a = owned_points(std::move(d.normals)));
      },
      "path"_a,
      "Reads OFF, PLY, OBJ or STL: a dict of vertices (n, 3), triangles (m, 3) int32, colours "
      "and normals ((n, 3), or (0, 3) when the file has none). Raises IoError naming the file "
      "when it cannot be read, is not a mesh, is empty or has non-triangle faces.");
  m.def(
      "write_surface",
      [](const std::string& path, const DoubleArray& vertices, bool binary, bool normals,
         bool tex_coords, const std::string& precision, py::object scalar, double scalar_min,
         double scalar_max, const std::string& colour_map) {
        const std::vector<Vec3> p = to_points(vertices, "vertices");
        int depth = -1;
        for (int d = 0; d <= geometry::kMaxDepth; ++d)
          if (static_cast<std::size_t>(geometry::vertex_count(d)) == p.size()) depth = d;
        if (depth < 0)
          throw InvalidInput("vertices: " + std::to_string(p.size()) +
                             " vertices match no bubble depth (2 + 24 * 4^depth)");
        const io::ExportOptions o =
            export_options(binary, normals, tex_coords, precision, std::move(scalar), scalar_min,
                           scalar_max, colour_map);
        py::gil_scoped_release release;
        io::write_surface(path, geometry::surface_topology(depth), p, o);
      },
      "path"_a, "vertices"_a, "binary"_a = kExportDefaults.binary,
      "normals"_a = kExportDefaults.normals, "tex_coords"_a = kExportDefaults.tex_coords,
      "precision"_a = precision_name(kExportDefaults.precision), "scalar"_a = py::none(),
      "scalar_min"_a = kExportDefaults.scalar_min, "scalar_max"_a = kExportDefaults.scalar_max,
      "colour_map"_a = kExportDefaults.colour_map,
      "Writes a bubble surface (vertices indexed like topology(depth)) to .off or .ply, "
      "atomically. Raises IoError naming the file on failure (leaving no partial file) and "
      "InvalidInput for bad arguments.");
  m.def(
      "write_surface",
      [](const std::string& path, const SurfaceResult& surface, bool binary, bool normals,
         bool tex_coords, const std::string& precision, py::object scalar, double scalar_min,
         double scalar_max, const std::string& colour_map) {
        const io::ExportOptions o =
            export_options(binary, normals, tex_coords, precision, std::move(scalar), scalar_min,
                           scalar_max, colour_map);
        py::gil_scoped_release release;
        io::write_surface(path, surface.surface, o);
      },
      "path"_a, "surface"_a, "binary"_a = kExportDefaults.binary,
      "normals"_a = kExportDefaults.normals, "tex_coords"_a = kExportDefaults.tex_coords,
      "precision"_a = precision_name(kExportDefaults.precision), "scalar"_a = py::none(),
      "scalar_min"_a = kExportDefaults.scalar_min, "scalar_max"_a = kExportDefaults.scalar_max,
      "colour_map"_a = kExportDefaults.colour_map,
      "Writes a Surface from surface(), uniform or adaptive (its own triangles and texture "
      "coordinates), as `bubbles surface` writes it (io::write_surface).");
  m.def(
      "write_mesh",
      [](const std::string& path, const DoubleArray& vertices, const IntArray& triangles,
         bool binary, bool normals, const std::string& precision, py::object scalar,
         double scalar_min, double scalar_max, const std::string& colour_map) {
        const std::vector<Vec3> p = to_points(vertices, "vertices");
        const std::vector<Tri> t = to_triangles(triangles, "triangles");
        const io::ExportOptions o =
            export_options(binary, normals, false, precision, std::move(scalar), scalar_min,
                           scalar_max, colour_map);
        py::gil_scoped_release release;
        io::write_mesh(path, p, t, o);
      },
      "path"_a, "vertices"_a, "triangles"_a, "binary"_a = kExportDefaults.binary,
      "normals"_a = kExportDefaults.normals,
      "precision"_a = precision_name(kExportDefaults.precision), "scalar"_a = py::none(),
      "scalar_min"_a = kExportDefaults.scalar_min, "scalar_max"_a = kExportDefaults.scalar_max,
      "colour_map"_a = kExportDefaults.colour_map,
      "Writes an arbitrary triangle mesh (no texture coordinates) to .off or .ply, atomically.");
}

void bind_field_files(py::module_& m) {
  m.def(
      "read_vtk_field",
      [](const std::string& path, const std::string& vectors, double wall_speed_fraction,
         const std::vector<std::string>& wall_sides, bool blanked_walls) -> FieldPtr {
        const flow::WallOptions walls =
            wall_options(wall_speed_fraction, wall_sides, blanked_walls);
        io::VtkReadOptions options;
        options.vectors = vectors;
        py::gil_scoped_release release;
        return FieldPtr(io::make_field(io::read_vtk_dataset(path, options), walls));
      },
      "path"_a, "vectors"_a = "", "wall_speed_fraction"_a = flow::WallOptions{}.wall_speed_fraction,
      "wall_sides"_a = std::vector<std::string>{}, "blanked_walls"_a = true,
      "The field of a VTK file, legacy (gzip-compressed or not: structured points, rectilinear "
      "or structured grid) or XML (.vti, .vtr, .vts, .vtm multi-block), told apart by content; "
      "`vectors` names the point array (empty: the first). Raises IoError naming the file, the "
      "place and what is wrong.");
  m.def(
      "read_plot3d_field",
      [](const std::string& grid, const std::string& solution, double wall_speed_fraction,
         const std::vector<std::string>& wall_sides, bool blanked_walls) -> FieldPtr {
        const flow::WallOptions walls =
            wall_options(wall_speed_fraction, wall_sides, blanked_walls);
        py::gil_scoped_release release;
        return FieldPtr(io::make_field(io::read_plot3d(grid, solution), walls));
      },
      "grid"_a, "solution"_a, "wall_speed_fraction"_a = flow::WallOptions{}.wall_speed_fraction,
      "wall_sides"_a = std::vector<std::string>{}, "blanked_walls"_a = true,
      "The field (velocity = momentum / density) of a PLOT3D grid and Q file, formats detected; "
      "several blocks make a multi-block field. Raises IoError naming the file.");
}

void bind_scenes(py::module_& m) {
  py::class_<io::Scene, std::shared_ptr<io::Scene>>(
      m, "Scene", "A parsed and validated scene file (io/scene.h, docs/scenes.md).")
      .def_property_readonly("source", [](const io::Scene& s) { return s.source.string(); })
      .def_property_readonly("directory", [](const io::Scene& s) { return s.directory.string(); })
      .def_readonly("description", &io::Scene::description)
      .def_readonly("steps", &io::Scene::steps)
      .def_property_readonly(
          "surface_options", [](const io::Scene& s) { return surface_kwargs(s.surface); },
          "The scene's surface keywords, for surface() or Simulation.surfaces().")
      .def("__repr__", [](const io::Scene& s) { return "Scene('" + s.source.string() + "')"; });

  py::class_<io::SceneObjects, std::shared_ptr<io::SceneObjects>>(
      m, "SceneObjects", "The field, obstacles and seed cells of a scene, built (build_scene).")
      .def_property_readonly("field",
                             [](const io::SceneObjects& o) { return mutable_field(o.field); })
      .def_property_readonly("obstacles",
                             [](const io::SceneObjects& o) {
                               std::vector<std::shared_ptr<geometry::Obstacle>> out;
                               for (const auto& ob : o.obstacles)
                                 out.push_back(std::const_pointer_cast<geometry::Obstacle>(ob));
                               return out;
                             })
      .def_property_readonly(
          "seeds",
          [](const io::SceneObjects& o) {
            py::list out;
            for (const io::SceneSeedCell& s : o.seeds)
              out.append(py::make_tuple(s.name, cell_array(s.cell)));
            return out;
          },
          "(name, cell) per seed bubble.")
      .def_readonly("steps", &io::SceneObjects::steps)
      .def_property_readonly(
          "point_arrays",
          [](const io::SceneObjects& o) {
            return o.point_arrays ? o.point_arrays->names() : std::vector<std::string>{};
          },
          "The names of the field's dataset's point arrays (Pressure, Density, a VTK array's "
          "name), which colour.array and output.point_arrays may name; empty for analytic and "
          "panel-flow fields.")
      .def(
          "sample_point_array",
          [](const io::SceneObjects& o, const std::string& name, const DoubleArray& points) {
            if (!o.point_arrays)
              throw InvalidInput("sample_point_array: the scene's field has no point arrays");
            const std::size_t k = o.point_arrays->find(name);
            if (k == o.point_arrays->size())
              throw InvalidInput("sample_point_array: no point array '" + name + "' (there are " +
                                 o.point_arrays->names_text() + ")");
            const std::vector<Vec3> p = to_points(points, "points");
            std::vector<double> values;
            {
              py::gil_scoped_release release;
              values = o.point_arrays->sample(k, p);
            }
            const auto n = static_cast<py::ssize_t>(values.size());
            return owned_array(std::move(values), {n});
          },
          "name"_a, "points"_a,
          "The point array `name` interpolated at `points` ((n, 3)) as the bubble files carry it "
          "per vertex: (n,) float64, NaN where the field has no valid data.")
      .def_property_readonly("surface_options",
                             [](const io::SceneObjects& o) { return surface_kwargs(o.surface); });

  m.def(
      "load_scene",
      [](const std::string& path) {
        py::gil_scoped_release release;
        return std::make_shared<io::Scene>(io::load_scene(path));
      },
      "path"_a,
      "Reads and validates a scene file (reads no data file). Raises IoError or InvalidInput "
      "whose message starts \"scene '<file>': \" and names the key path.");
  m.def(
      "build_scene",
      [](const io::Scene& scene) {
        py::gil_scoped_release release;
        return std::make_shared<io::SceneObjects>(io::build_scene(scene));
      },
      "scene"_a, "Reads the data files and builds the field, the obstacles and the seed cells.");
  m.def("make_simulation", &simulation_of, "objects"_a,
        "A Simulation with the scene's field, options, obstacles and seeds.");
  m.def(
      "run_scene",
      [](const std::string& path, py::object steps, py::object output) {
        std::shared_ptr<io::Scene> scene;
        std::shared_ptr<io::SceneObjects> objects;
        {
          py::gil_scoped_release release;
          scene = std::make_shared<io::Scene>(io::load_scene(path));
        }
        if (!steps.is_none()) {
          const int n = steps.cast<int>();
          if (n < 0) throw InvalidInput("run_scene: steps must be >= 0, got " + std::to_string(n));
          scene->steps = n;
        }
        {
          py::gil_scoped_release release;
          objects = std::make_shared<io::SceneObjects>(io::build_scene(*scene));
        }
        std::shared_ptr<SimulationHandle> h = simulation_of(*objects);
        if (output.is_none()) {
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> held(h->mutex);
          h->sim->run(scene->steps);
          return h;
        }
        // The files of `bubbles run --out` through the same loop and writer (io/run_series.h);
        // Ctrl-C stops between steps, leaving complete files, and raises KeyboardInterrupt.
        const std::string out = py::str(output);
        bool interrupted = false;
        {
          py::gil_scoped_release release;
          std::lock_guard<std::mutex> held(h->mutex);
          io::RunDirectory dir(out);
          io::RunHooks hooks;
          hooks.stop = [&interrupted] {
            py::gil_scoped_acquire acquire;
            interrupted = PyErr_CheckSignals() != 0;
            return interrupted;
          };
          io::run_series(*h->sim, dir, *scene, objects->point_arrays, hooks);
        }
        if (interrupted) throw py::error_already_set();
        return h;
      },
      "path"_a, "steps"_a = py::none(), "output"_a = py::none(),
      "Loads, builds and runs a scene file for `steps` steps (default: the scene's) and returns "
      "the Simulation. With `output` (a directory) it writes the run's files as `bubbles run "
      "--out` does, through the same writer: the step files with the scene's colour.array and "
      "output.point_arrays per vertex, bubbles.pvd, summary.csv, events.jsonl and the traces; the "
      "directory is the run's (an earlier run's files there are replaced, no other file is "
      "touched). Raises IoError naming the file, InvalidInput for a bad scene; KeyboardInterrupt "
      "stops between steps with the files so far complete.");
}

}  // namespace

void bind_io(py::module_& m) {
  bind_meshes(m);
  bind_field_files(m);
  bind_scenes(m);
}

}  // namespace bubbles::python
