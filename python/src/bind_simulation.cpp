// The Simulation (flow/simulation.h): seeds, obstacles, step/run, the bubbles as arrays, the
// events as dicts and the surfaces of the live bubbles in batch.
//
// The bubble arrays are copies (a snapshot): a view into the simulation's storage would dangle
// at the next step, which may reallocate it. Calls on one Simulation from several Python threads
// are serialised by a lock taken with the GIL released; step/run/surfaces release the GIL.
// Histories of corners live in flow::Recording (bound in bind_recording.cpp), not here.
#include <pybind11/stl.h>

#include <mutex>

#include "flow/simulation.h"
#include "python/src/arrays.h"
#include "python/src/bindings.h"
#include "python/src/field_types.h"
#include "python/src/simulation_handle.h"
#include "python/src/surface_args.h"

namespace bubbles::python {

using namespace flow;
using namespace pybind11::literals;

namespace {

const SimulationOptions kSimulationDefaults{};

template <class T, class Get>
py::array_t<T> per_bubble(const Simulation& sim, Get get) {
  const std::vector<Bubble>& b = sim.bubbles();
  py::array_t<T> a(static_cast<py::ssize_t>(b.size()));
  for (std::size_t i = 0; i < b.size(); ++i) a.mutable_data()[i] = get(b[i]);
  return a;
}

py::dict event_dict(const Event& e) {
  return py::dict("kind"_a = to_string(e.kind), "step"_a = e.step, "time"_a = e.time,
                  "bubble"_a = e.bubble,
                  "children"_a = py::make_tuple(e.children[0], e.children[1]),
                  "place"_a = vec3_array(e.place), "detail"_a = e.detail);
}

/// Surfaces of the live bubbles: arrays the caller owns (copied out of the C++ surfaces).
/// Uniform (adaptive=False): vertices (k, n, 3), the depth's shared triangles. Adaptive: every
/// bubble's own mesh, concatenated: vertices (V, 3), triangles (T, 3) with indices local to
/// their bubble, tex_coords (T, 3, 2), and bubble i's rows vertex_offsets[i]:vertex_offsets[i+1]
/// and triangle_offsets[i]:triangle_offsets[i+1].
struct SurfaceBatch {
  int depth = 0;
  bool adaptive = false;
  py::object ids, vertices, status, kernel_points;
  // Adaptive only (None for a uniform batch).
  py::object triangles = py::none(), tex_coords = py::none(), vertex_offsets = py::none(),
             triangle_offsets = py::none();
};

SurfaceBatch build_batch(SimulationHandle& s, const geometry::SurfaceOptions& options) {
  std::vector<geometry::Surface> surfaces;
  std::vector<std::int64_t> ids;
  {
    auto held = lock(s);
    py::gil_scoped_release release;
    s.sim->build_surfaces(options, surfaces);
    ids = s.sim->alive();
  }
  const auto k = static_cast<py::ssize_t>(surfaces.size());
  py::array_t<double> kernels({k, py::ssize_t{3}});
  py::array_t<std::uint8_t> status(k);
  for (py::ssize_t b = 0; b < k; ++b) {
    const geometry::Surface& sf = surfaces[b];
    for (int c = 0; c < 3; ++c) kernels.mutable_data()[3 * b + c] = sf.kernel_point[c];
    status.mutable_data()[b] = static_cast<std::uint8_t>(sf.status);
  }
  SurfaceBatch out;
  out.depth = options.depth;
  out.adaptive = options.adaptive.enabled;
  out.ids = owned_array(std::move(ids), {k});
  out.status = status;
  out.kernel_points = kernels;
  if (!out.adaptive) {
    const auto n = static_cast<py::ssize_t>(geometry::vertex_count(options.depth));
    py::array_t<double> vertices({k, n, py::ssize_t{3}});
    for (py::ssize_t b = 0; b < k; ++b)
      std::copy(surfaces[b].positions.data()->data(), surfaces[b].positions.data()->data() + 3 * n,
                vertices.mutable_data() + 3 * n * b);
    out.vertices = vertices;
    return out;
  }
  // Adaptive: each bubble's own triangles (surface_triangles: the topology's when nothing was
  // refined, or for a must_break control surface).
  std::vector<std::int64_t> voff(static_cast<std::size_t>(k) + 1, 0), toff(voff);
  for (py::ssize_t b = 0; b < k; ++b) {
    voff[b + 1] = voff[b] + static_cast<std::int64_t>(surfaces[b].positions.size());
    toff[b + 1] = toff[b] + static_cast<std::int64_t>(geometry::surface_triangles(surfaces[b]).size());
  }
  py::array_t<double> vertices({static_cast<py::ssize_t>(voff[k]), py::ssize_t{3}});
  py::array_t<std::int32_t> triangles({static_cast<py::ssize_t>(toff[k]), py::ssize_t{3}});
  py::array_t<double> tex({static_cast<py::ssize_t>(toff[k]), py::ssize_t{3}, py::ssize_t{2}});
  for (py::ssize_t b = 0; b < k; ++b) {
    const geometry::Surface& sf = surfaces[b];
    std::copy(sf.positions.data()->data(), sf.positions.data()->data() + 3 * sf.positions.size(),
              vertices.mutable_data() + 3 * voff[b]);
    const auto& tris = geometry::surface_triangles(sf);
    std::copy(tris.data()->data(), tris.data()->data() + 3 * tris.size(),
              triangles.mutable_data() + 3 * toff[b]);
    const auto& tc = geometry::surface_tex_coords(sf);
    std::copy(tc.data()->data()->data(), tc.data()->data()->data() + 6 * tc.size(),
              tex.mutable_data() + 6 * toff[b]);
  }
  out.vertices = vertices;
  out.triangles = triangles;
  out.tex_coords = tex;
  out.vertex_offsets = owned_array(std::move(voff), {k + 1});
  out.triangle_offsets = owned_array(std::move(toff), {k + 1});
  return out;
}

}  // namespace

SimulationOptions simulation_options(const std::string& method, double dt, bool erode,
                                     double erode_clearance, int erode_max_iterations, bool split,
                                     double split_clearance, double split_min_child_fraction,
                                     bool wall_obstacles, bool break_enabled, double break_min_size,
                                     double break_max_aspect_ratio, int max_bubbles, int threads) {
  SimulationOptions o;
  o.method = parse_method(method);
  o.dt = dt;
  o.erode = erode;
  o.erode_options.clearance = erode_clearance;
  o.erode_options.max_iterations = erode_max_iterations;
  o.split = split;
  o.split_options.clearance = split_clearance;
  o.split_options.min_child_fraction = split_min_child_fraction;
  o.wall_obstacles = wall_obstacles;
  o.break_enabled = break_enabled;
  o.break_options.min_size = break_min_size;
  o.break_options.max_aspect_ratio = break_max_aspect_ratio;
  o.max_bubbles = max_bubbles;
  o.threads = threads;
  return o;
}

namespace {

using SimulationClass = py::class_<SimulationHandle, std::shared_ptr<SimulationHandle>>;

void bind_surface_batch(py::module_& m) {
  py::class_<SurfaceBatch>(m, "SurfaceBatch",
                           "Surfaces of the live bubbles (arrays owned by the caller).")
      .def_readonly("depth", &SurfaceBatch::depth)
      .def_readonly("adaptive", &SurfaceBatch::adaptive,
                    "True when built with adaptive=True: then vertices, triangles and tex_coords "
                    "are every bubble's own, concatenated, and the offsets say whose rows are "
                    "whose.")
      .def_readonly("ids", &SurfaceBatch::ids, "(k,) int64 bubble ids, in alive order.")
      .def_readonly("vertices", &SurfaceBatch::vertices,
                    "Uniform: (k, n, 3) float64. Adaptive: (V, 3) float64, bubble i's vertices "
                    "are rows vertex_offsets[i]:vertex_offsets[i + 1].")
      .def_readonly("status", &SurfaceBatch::status, "(k,) uint8: 0 ok, 1 must_break.")
      .def_readonly("kernel_points", &SurfaceBatch::kernel_points, "(k, 3) float64.")
      .def_property_readonly(
          "triangles",
          [](const SurfaceBatch& b) -> py::object {
            if (b.adaptive) return b.triangles;
            const auto& tris = geometry::surface_topology(b.depth).finest().triangles;
            return readonly_view(tris.data()->data(), {static_cast<py::ssize_t>(tris.size()), 3},
                                 static_owner());
          },
          "Uniform: (m, 3) int32 triangles shared by every surface (read-only view). Adaptive: "
          "(T, 3) int32, bubble i's rows triangle_offsets[i]:triangle_offsets[i + 1], indices "
          "local to bubble i's vertices.")
      .def_property_readonly(
          "tex_coords",
          [](const SurfaceBatch& b) -> py::object {
            if (b.adaptive) return b.tex_coords;
            const auto& tc = geometry::surface_topology(b.depth).finest().tex_coords;
            return readonly_view(tc.data()->data()->data(),
                                 {static_cast<py::ssize_t>(tc.size()), 3, 2}, static_owner());
          },
          "Texture coordinates per triangle corner, like triangles: (m, 3, 2) shared, or "
          "(T, 3, 2) float64 per bubble.")
      .def_readonly("vertex_offsets", &SurfaceBatch::vertex_offsets,
                    "Adaptive: (k + 1,) int64 row offsets into vertices; None for a uniform batch.")
      .def_readonly("triangle_offsets", &SurfaceBatch::triangle_offsets,
                    "Adaptive: (k + 1,) int64 row offsets into triangles and tex_coords; None for "
                    "a uniform batch.")
      .def(
          "bubble",
          [](py::object self, py::ssize_t i) -> py::tuple {
            const SurfaceBatch& b = self.cast<const SurfaceBatch&>();
            const py::ssize_t k = py::len(b.ids);
            if (i < 0) i += k;
            if (i < 0 || i >= k)
              throw py::index_error("SurfaceBatch.bubble: index out of range (" +
                                    std::to_string(k) + " surfaces)");
            py::object tris = self.attr("triangles");
            if (!b.adaptive) return py::make_tuple(b.vertices[py::int_(i)], tris);
            const auto v = b.vertex_offsets.cast<py::array_t<std::int64_t>>();
            const auto t = b.triangle_offsets.cast<py::array_t<std::int64_t>>();
            const py::slice vs(v.at(i), v.at(i + 1), 1), ts(t.at(i), t.at(i + 1), 1);
            return py::make_tuple(b.vertices[vs], tris[ts]);
          },
          "i"_a,
          "(vertices, triangles) of the i-th surface (views into this batch): vertices[i] and "
          "the shared triangles for a uniform batch, the bubble's rows for an adaptive one.")
      .def("__len__", [](const SurfaceBatch& b) { return py::len(b.ids); });
}

/// Construction, obstacles, seeds, stepping and the surfaces.
void bind_simulation_steps(SimulationClass& cls) {
  const SimulationOptions& d = kSimulationDefaults;
  cls.def(py::init([](FieldPtr field, const std::string& method, double dt, bool erode,
                      double erode_clearance, int erode_max_iterations, bool split,
                      double split_clearance, double split_min_child_fraction, bool wall_obstacles,
                      bool break_enabled, double break_min_size, double break_max_aspect_ratio,
                      int max_bubbles,
                      int threads) {
            if (!field) throw InvalidInput("Simulation: field must not be None");
            auto h = std::make_shared<SimulationHandle>();
            h->field = field;
            h->sim = std::make_unique<Simulation>(
                field,
                simulation_options(method, dt, erode, erode_clearance, erode_max_iterations, split,
                                   split_clearance, split_min_child_fraction, wall_obstacles,
                                   break_enabled,
                                   break_min_size, break_max_aspect_ratio, max_bubbles, threads));
            return h;
          }),
          "field"_a, "method"_a = std::string(to_string(d.method)), "dt"_a = d.dt,
          "erode"_a = d.erode, "erode_clearance"_a = d.erode_options.clearance,
          "erode_max_iterations"_a = d.erode_options.max_iterations, "split"_a = d.split,
          "split_clearance"_a = d.split_options.clearance,
          "split_min_child_fraction"_a = d.split_options.min_child_fraction,
          "wall_obstacles"_a = d.wall_obstacles, "break_enabled"_a = d.break_enabled, "break_min_size"_a = d.break_options.min_size,
          "break_max_aspect_ratio"_a = d.break_options.max_aspect_ratio,
          "max_bubbles"_a = d.max_bubbles, "threads"_a = d.threads,
          "One keyword per SimulationOptions field (nested erode/split/break options "
          "flattened), with the C++ defaults. Raises InvalidInput for bad options, naming it.")
      .def_property_readonly("field", [](const SimulationHandle& s) { return s.field; })
      .def_property_readonly(
          "obstacles",
          [](SimulationHandle& s) {
            auto held = lock(s);
            std::vector<std::shared_ptr<geometry::Obstacle>> out;
            for (const auto& o : s.sim->obstacles())
              out.push_back(std::const_pointer_cast<geometry::Obstacle>(o));
            return out;
          },
          "The obstacles in order: the field's walls first (named 'walls', is_wall) unless "
          "wall_obstacles=False, then those added.")
      .def(
          "add_obstacle",
          [](SimulationHandle& s, std::shared_ptr<geometry::Obstacle> obstacle) {
            if (!obstacle) throw InvalidInput("add_obstacle: obstacle must not be None");
            auto held = lock(s);
            s.sim->add_obstacle(std::move(obstacle));
          },
          "obstacle"_a, "Adds an obstacle mesh (before the first step).")
      .def(
          "add_seed",
          [](SimulationHandle& s, const DoubleArray& cell, const std::string& name) {
            const HexCell c = to_cell(cell);
            auto held = lock(s);
            return s.sim->add_seed(c, name);
          },
          "cell"_a, "name"_a = "seed",
          "Adds a seed bubble at the current step and returns its id. Raises InvalidInput, naming "
          "the seed, for a bad cell, a corner outside the domain or inside an obstacle.")
      .def(
          "step",
          [](SimulationHandle& s) {
            auto held = lock(s);
            py::gil_scoped_release release;
            s.sim->step();
          },
          "Advances every live bubble by one dt, then applies the life cycle. Releases the GIL.")
      .def(
          "run",
          [](SimulationHandle& s, int n) {
            if (n < 0) throw InvalidInput("run: n must be >= 0, got " + std::to_string(n));
            auto held = lock(s);
            py::gil_scoped_release release;
            s.sim->run(n);
          },
          "n"_a, "step() n times. Releases the GIL.")
      .def_property_readonly("step_index",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               return s.sim->step_index();
                             })
      .def_property_readonly("time",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               return s.sim->time();
                             })
      .def_property_readonly("total_volume",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               return s.sim->total_volume();
                             })
      .def_property_readonly(
          "alive",
          [](SimulationHandle& s) {
            auto h = lock(s);
            std::vector<std::int64_t> ids = s.sim->alive();
            const auto n = static_cast<py::ssize_t>(ids.size());
            return owned_array(std::move(ids), {n});
          },
          "(k,) int64 ids of the live bubbles, ascending.");
}

/// The bubbles' state as arrays (copies) and the events as dicts.
void bind_simulation_state(SimulationClass& cls) {
  cls.def(
         "__len__",
         [](SimulationHandle& s) {
           auto h = lock(s);
           return s.sim->bubbles().size();
         },
         "Bubbles ever, alive or ended.")
      .def_property_readonly(
          "ids",
          [](SimulationHandle& s) {
            auto h = lock(s);
            return per_bubble<std::int64_t>(*s.sim, [](const Bubble& b) { return b.id; });
          },
          "(n,) int64, every bubble ever (the index).")
      .def_property_readonly(
          "parents",
          [](SimulationHandle& s) {
            auto h = lock(s);
            return per_bubble<std::int64_t>(*s.sim, [](const Bubble& b) { return b.parent; });
          },
          "(n,) int64 parent ids, -1 for seeds.")
      .def_property_readonly("birth_steps",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               return per_bubble<std::int32_t>(
                                   *s.sim, [](const Bubble& b) { return b.birth_step; });
                             })
      .def_property_readonly(
          "end_steps",
          [](SimulationHandle& s) {
            auto h = lock(s);
            return per_bubble<std::int32_t>(*s.sim, [](const Bubble& b) { return b.end_step; });
          },
          "(n,) int32, -1 while alive.")
      .def_property_readonly("alive_mask",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               return per_bubble<bool>(*s.sim,
                                                       [](const Bubble& b) { return b.alive(); });
                             })
      .def_property_readonly(
          "volumes",
          [](SimulationHandle& s) {
            auto h = lock(s);
            return per_bubble<double>(*s.sim, [](const Bubble& b) { return b.volume; });
          },
          "(n,) float64 bounding volumes of the current (or last) cells.")
      .def_property_readonly(
          "initial_volumes",
          [](SimulationHandle& s) {
            auto h = lock(s);
            return per_bubble<double>(*s.sim, [](const Bubble& b) { return b.initial_volume; });
          },
          "(n,) reference volumes V0 (continuous across splits and breaks).")
      .def_property_readonly("relative_volumes",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               return per_bubble<double>(
                                   *s.sim, [](const Bubble& b) { return b.relative_volume(); });
                             })
      .def_property_readonly(
          "speeds",
          [](SimulationHandle& s) {
            auto h = lock(s);
            return per_bubble<double>(*s.sim, [](const Bubble& b) { return b.speed; });
          },
          "(n,) mean corner speeds (NaN when no corner is valid).")
      .def_property_readonly(
          "corners",
          [](SimulationHandle& s) {
            auto h = lock(s);
            const std::vector<Bubble>& b = s.sim->bubbles();
            py::array_t<double> a(
                {static_cast<py::ssize_t>(b.size()), py::ssize_t{8}, py::ssize_t{3}});
            for (std::size_t i = 0; i < b.size(); ++i)
              for (int c = 0; c < 8; ++c)
                for (int k = 0; k < 3; ++k)
                  a.mutable_data()[24 * i + 3 * c + k] = b[i].cell.corners[c][k];
            return a;
          },
          "(n, 8, 3) float64 current (or last) corners of every bubble, VTK order.")
      .def_property_readonly("names",
                             [](SimulationHandle& s) {
                               auto h = lock(s);
                               py::list out;
                               for (const Bubble& b : s.sim->bubbles()) out.append(b.name);
                               return out;
                             })
      .def_property_readonly(
          "end_reasons",
          [](SimulationHandle& s) {
            auto h = lock(s);
            py::list out;
            for (const Bubble& b : s.sim->bubbles()) out.append(to_string(b.end_reason));
            return out;
          },
          "Per bubble: alive, split, broken, extinguished, left_domain or collapsed.")
      .def_property_readonly(
          "events",
          [](SimulationHandle& s) {
            auto h = lock(s);
            py::list out;
            for (const Event& e : s.sim->events()) out.append(event_dict(e));
            return out;
          },
          "Every event so far as dicts: kind (seed, erode, split, break, extinguish, leave), step, "
          "time, bubble, children, place, detail.");
}

void bind_simulation_surfaces(SimulationClass& cls) {
  cls.def(
      "surfaces",
      [](SimulationHandle& s, BUBBLES_SURFACE_PARAMS, py::object observer) {
        if (!observer.is_none())
          throw InvalidInput(
              "surfaces: observer is not supported (surfaces are built in parallel)");
        return build_batch(s, BUBBLES_SURFACE_OPTIONS(py::none()));
      },
      BUBBLES_SURFACE_KWARGS,
      "The surfaces of the live bubbles, in alive order, built in parallel (surface()'s "
      "keywords). With adaptive=True every bubble has its own mesh: the batch's vertices, "
      "triangles and tex_coords are concatenated with vertex_offsets / triangle_offsets "
      "(SurfaceBatch). Releases the GIL.");
}

}  // namespace

void bind_simulation(py::module_& m) {
  bind_surface_batch(m);
  SimulationClass cls(
      m, "Simulation",
      "A population of stream bubbles advected in lock-step through a steady field, with erosion, "
      "split, break, retirement and extinction (flow/simulation.h, docs/lifecycle.md). "
      "Deterministic: any thread count gives identical ids, events and positions.");
  bind_simulation_steps(cls);
  bind_simulation_state(cls);
  bind_simulation_surfaces(cls);
}

}  // namespace bubbles::python
