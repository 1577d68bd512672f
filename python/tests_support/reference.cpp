// The C++ side of the Python bindings' tests: prints what the library itself computes, as C99
// hex floats (exact), for pytest to compare with the bindings bit for bit.
//
//   bubbles_python_reference cell KIND SEED
//   bubbles_python_reference surface KIND SEED DEPTH FAIRING ITERATIONS FINAL [FINISHING_PAIRS]
//   bubbles_python_reference metrics KIND SEED DEPTH
//   bubbles_python_reference loop KIND SEED DEPTH
//   bubbles_python_reference sample FIELD X Y Z            (analytic field, default parameters)
//   bubbles_python_reference simulation STEPS               (the fixed population below)
//   bubbles_python_reference scene FILE STEPS
//   bubbles_python_reference extras KIND SEED          (check_cell, control mesh, roles, ...)
//   bubbles_python_reference obstacle X Y Z            (an icosphere's queries at a point)
//   bubbles_python_reference vtk FILE X Y Z            (a VTK field file sampled at a point)
//   bubbles_python_reference plot3d GRID Q X Y Z       (a PLOT3D field sampled at a point)
//
// Output: one "name value value ..." line per quantity.
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string>
#include <vector>

#include "flow/analytic.h"
#include "flow/seeds.h"
#include "flow/simulation.h"
#include "geometry/loop_reference.h"
#include "geometry/metrics.h"
#include "geometry/obstacle_shapes.h"
#include "geometry/spline_bubble.h"
#include "geometry/surface.h"
#include "geometry/verify.h"
#include "io/grid_fields.h"
#include "io/plot3d.h"
#include "io/scene.h"
#include "io/vtk_xml_reader.h"

using namespace bubbles;
using geometry::Vec3;

namespace {

void print(const char* name, const std::vector<double>& values) {
  std::printf("%s", name);
  for (double v : values) std::printf(" %a", v);
  std::printf("\n");
}

void print_points(const char* name, const std::vector<Vec3>& points) {
  std::vector<double> flat;
  for (const Vec3& p : points) flat.insert(flat.end(), {p.x(), p.y(), p.z()});
  print(name, flat);
}

void print_cell(const char* name, const geometry::HexCell& cell) {
  print_points(name, std::vector<Vec3>(cell.corners.begin(), cell.corners.end()));
}

Vec3 point_arg(char** argv) {
  return Vec3(std::strtod(argv[0], nullptr), std::strtod(argv[1], nullptr),
              std::strtod(argv[2], nullptr));
}

geometry::HexCell cell_arg(char** argv) {
  return geometry::random_cell(geometry::parse_cell_kind(argv[0]), std::stoull(argv[1]));
}

/// The population of the simulation test: a rake of three cubes and a box in the potential flow
/// past a unit sphere, with a slightly larger icosphere obstacle around it (erosion, splits).
void simulation(int steps) {
  std::shared_ptr<const flow::VectorField> field = flow::make_analytic_field("potential_sphere");
  flow::SimulationOptions options;
  options.dt = 0.05;
  flow::Simulation sim(field, options);
  const geometry::ShapeMesh ball = geometry::icosphere(Vec3::Zero(), 1.05, 3);
  sim.add_obstacle(std::make_shared<geometry::Obstacle>("ball", ball.positions, ball.triangles));
  const std::vector<geometry::HexCell> rake =
      flow::seed_rake(Vec3(-3, -0.4, 0), Vec3(-3, 0.4, 0), {0.3, 0.2, 0.3});
  for (std::size_t i = 0; i < rake.size(); ++i) sim.add_seed(rake[i], "rake" + std::to_string(i));
  flow::BoxSeed box;
  box.centre = Vec3(-2.5, 0, 0.6);
  box.size = Vec3(0.4, 0.2, 0.3);
  sim.add_seed(flow::seed_box(box), "box");
  sim.run(steps);
  std::vector<Vec3> corners;
  std::vector<double> volumes, parents;
  for (const flow::Bubble& b : sim.bubbles()) {
    corners.insert(corners.end(), b.cell.corners.begin(), b.cell.corners.end());
    volumes.push_back(b.volume);
    parents.push_back(static_cast<double>(b.parent));
  }
  print_points("corners", corners);
  print("volumes", volumes);
  print("parents", parents);
  print("events", {static_cast<double>(sim.events().size())});
  std::vector<geometry::Surface> surfaces;
  sim.build_surfaces(geometry::SurfaceOptions{}, surfaces);
  std::vector<Vec3> all;
  for (const geometry::Surface& s : surfaces)
    all.insert(all.end(), s.positions.begin(), s.positions.end());
  print_points("surfaces", all);
}

int run(int argc, char** argv) {
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "cell" && argc == 4) {
    print_cell("cell", cell_arg(argv + 2));
  } else if (what == "surface" && (argc == 8 || argc == 9)) {
    geometry::SurfaceOptions o;
    o.depth = std::atoi(argv[4]);
    o.fairing = geometry::parse_fairing_operator(argv[5]);
    o.iterations_per_level = std::atoi(argv[6]);
    o.final_iterations = std::atoi(argv[7]);
    if (argc == 9) o.finishing_pairs = std::atoi(argv[8]);
    const geometry::Surface s = geometry::make_surface(cell_arg(argv + 2), o);
    print_points("vertices", s.positions);
    print_points("kernel_point", {s.kernel_point});
    print("status", {static_cast<double>(s.status)});
  } else if (what == "metrics" && argc == 5) {
    const geometry::HexCell cell = cell_arg(argv + 2);
    geometry::SurfaceOptions o;
    o.depth = std::atoi(argv[4]);
    const geometry::Surface s = geometry::make_surface(cell, o);
    const auto& tris = geometry::surface_triangles(s);  // its own if adaptive (the default)
    const geometry::SurfaceMetrics m = geometry::surface_metrics(s.positions, tris, cell);
    print("volume", {m.volume, m.bounding_volume, m.volume_ratio});
    print("axes", {m.axes.extents[0], m.axes.extents[1], m.axes.extents[2], m.axes.aspect_ratio});
    print("smooth", {m.smooth.mean_dihedral_deg, m.smooth.max_dihedral_deg,
                     m.smooth.p95_dihedral_deg, m.smooth.willmore});
    const std::vector<Vec3> control = geometry::refined_control_positions(cell, o.depth);
    print("hausdorff",
          {geometry::hausdorff_distance(s.positions, tris, control,
                                        geometry::surface_topology(o.depth).finest().triangles)});
    const geometry::VerifyReport r = geometry::verify_surface(s.positions, tris, cell);
    print("verify", {double(r.vertices), double(r.triangles), double(r.vertices_outside),
                     double(r.vertices_on_boundary), double(r.triangles_crossing),
                     double(r.self_intersecting_pairs), double(r.valid())});
  } else if (what == "loop" && argc == 5) {
    const geometry::HexCell cell = cell_arg(argv + 2);
    const int depth = std::atoi(argv[4]);
    print_points("opensubdiv", geometry::opensubdiv_loop_positions(cell, depth));
    print_points("opensubdiv_limit", geometry::opensubdiv_loop_limit(cell, depth));
    print_points("loop", geometry::loop_positions(cell, depth));
    print_points("loop_limit", geometry::loop_limit_positions(cell, depth));
  } else if (what == "sample" && argc == 6) {
    const auto field = flow::make_analytic_field(argv[2]);
    const Vec3 p(std::strtod(argv[3], nullptr), std::strtod(argv[4], nullptr),
                 std::strtod(argv[5], nullptr));
    Vec3 v;
    flow::Validity validity;
    field->sample(&p, 1, &v, &validity);
    print_points("velocity", {v});
    print("validity", {static_cast<double>(validity)});
  } else if (what == "extras" && argc == 4) {
    const geometry::HexCell cell = cell_arg(argv + 2);
    print("check", {geometry::check_cell(cell).volume, double(geometry::check_cell(cell).defect)});
    print_points("control", geometry::refined_control_positions(cell, 2));
    std::vector<double> roles;
    for (std::uint8_t r : geometry::vertex_roles(cell, geometry::SurfaceOptions{}))
      roles.push_back(r);
    print("roles", roles);
    const geometry::SplineBubble spline = geometry::spline_bubble(cell, 2);
    print_points("spline", spline.positions);
    print_points("trilinear", {geometry::trilinear(cell, 0.25, 0.5, 0.75)});
    flow::BoxSeed box;
    box.centre = cell.corners[0];
    box.size = Vec3(0.3, 0.2, 0.1);
    print_cell("box", flow::seed_box(box));
  } else if (what == "obstacle" && argc == 5) {
    const geometry::ShapeMesh ball = geometry::icosphere(Vec3(0.1, 0, 0), 0.5, 2);
    const geometry::Obstacle o("ball", ball.positions, ball.triangles);
    const Vec3 p = point_arg(argv + 2);
    const geometry::ClosestPoint c = o.closest(p);
    print("signed_distance", {o.signed_distance(p), o.distance(p), double(o.inside(p))});
    print_points("closest", {c.point, c.normal});
    print("triangle", {double(c.triangle)});
  } else if (what == "vtk" && argc == 6) {
    const auto field = io::make_field(io::read_vtk_dataset(argv[2]));
    const Vec3 p = point_arg(argv + 3);
    Vec3 v;
    flow::Validity validity;
    field->sample(&p, 1, &v, &validity);
    print_points("velocity", {v});
    print("validity", {static_cast<double>(validity)});
  } else if (what == "plot3d" && argc == 7) {
    const auto field = io::make_field(io::read_plot3d(argv[2], argv[3]));
    const Vec3 p = point_arg(argv + 4);
    Vec3 v;
    flow::Validity validity;
    field->sample(&p, 1, &v, &validity);
    print_points("velocity", {v});
    print("validity", {static_cast<double>(validity)});
  } else if (what == "simulation" && argc == 3) {
    simulation(std::atoi(argv[2]));
  } else if (what == "scene" && argc == 4) {
    const io::SceneObjects objects = io::build_scene(io::load_scene(argv[2]));
    const auto sim = io::make_simulation(objects);
    sim->run(std::atoi(argv[3]));
    std::vector<Vec3> corners;
    for (const flow::Bubble& b : sim->bubbles())
      corners.insert(corners.end(), b.cell.corners.begin(), b.cell.corners.end());
    print_points("corners", corners);
    print("events", {static_cast<double>(sim->events().size())});
  } else {
    std::fprintf(stderr,
                 "usage: see the comment at the top of python/tests_support/reference.cpp\n");
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    return run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
}
