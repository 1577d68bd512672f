// io::Scene to io::SceneObjects: the data files read and the field, obstacles and seed cells
// built; a library error is rethrown with the scene file and key path in front (io/scene_error.h).
#include <iterator>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "flow/analytic.h"
#include "flow/multiblock_field.h"
#include "geometry/exceptions.h"
#include "geometry/obstacle_shapes.h"
#include "io/grid_fields.h"
#include "io/mesh_io.h"
#include "io/point_arrays.h"
#include "io/scene.h"
#include "io/scene_error.h"
#include "io/vtk_legacy.h"
#include "io/vtk_xml_reader.h"

namespace bubbles::io {

namespace {

geometry::ShapeMesh surface_mesh(const SceneSurface& s) {
  if (!s.file.empty()) {
    MeshData m = read_mesh(s.file.string());
    for (Vec3& p : m.positions) p = s.scale * p + s.translate;
    return {std::move(m.positions), std::move(m.triangles)};
  }
  const SceneShape& sh = s.shape;
  switch (sh.kind) {
    case SceneShape::Kind::sphere:
      return geometry::icosphere(sh.centre, sh.radius, sh.subdivisions);
    case SceneShape::Kind::box:
      return geometry::box_mesh(sh.centre - 0.5 * sh.size, sh.centre + 0.5 * sh.size);
    case SceneShape::Kind::cylinder:
      return geometry::cylinder_mesh(sh.centre - 0.5 * sh.length * sh.axis,
                                     sh.centre + 0.5 * sh.length * sh.axis, sh.radius, sh.segments);
  }
  return {};
}

std::shared_ptr<const geometry::Obstacle> make_obstacle(const std::string& name,
                                                        const SceneSurface& s) {
  geometry::ShapeMesh m = surface_mesh(s);
  try {
    return std::make_shared<const geometry::Obstacle>(name, std::move(m.positions),
                                                      std::move(m.triangles), s.options);
  } catch (const InvalidInput& e) {
    // Name the mesh file too: the obstacle's name is only its stem.
    if (s.file.empty()) throw;
    throw InvalidInput("mesh file '" + s.file.string() + "': " + e.what());
  }
}

}  // namespace

SceneObjects build_scene(const Scene& scene) {
  using scene_detail::with_key;
  const std::string file = scene.source.string();
  SceneObjects out;
  out.source = scene.source;
  out.steps = scene.steps;
  out.simulation = scene.simulation;
  out.simulation.wall_obstacles = scene.field.walls_are_obstacles;
  out.surface = scene.surface;

  const SceneField& f = scene.field;
  with_key(file, "field", [&] {
    switch (f.kind) {
      case SceneField::Kind::analytic:
        out.field = flow::make_analytic_field(f.name, f.parameters);
        break;
      case SceneField::Kind::vtk: {
        VtkReadOptions options;
        options.vectors = f.vectors;
        const StructuredDataset data = read_vtk_dataset(f.file.string(), options);  // or XML
        out.field = make_field(data, f.walls);
        out.point_arrays = make_point_arrays(data, out.field);
        break;
      }
      case SceneField::Kind::plot3d: {
        const StructuredDataset data = read_plot3d(f.grid.string(), f.solution.string(), f.plot3d);
        out.field = make_field(data, f.walls);  // several blocks: a multi-block field
        out.point_arrays = make_point_arrays(data, out.field);
        break;
      }
      case SceneField::Kind::panel_flow: {
        auto body = make_obstacle(f.body_name, f.body);
        out.field = std::make_shared<const flow::PanelPotentialFlow>(body, f.free_stream, f.panel);
        if (f.add_as_obstacle) out.obstacles.push_back(body);
        break;
      }
    }
  });

  select_point_arrays(scene, out.point_arrays.get());  // the arrays asked for must be there

  for (const SceneObstacle& ob : scene.obstacles)
    with_key(file, ob.key, [&] { out.obstacles.push_back(make_obstacle(ob.name, ob.surface)); });

  for (const SceneSeed& s : scene.seeds) {
    std::vector<SceneSeedCell> cells;
    std::vector<std::string> places;  // a cells seed's: where in its file each cell is
    with_key(file, s.key, [&] {
      switch (s.kind) {
        case SceneSeed::Kind::box:
          cells.push_back({s.key, s.name, flow::seed_box(s.box)});
          break;
        case SceneSeed::Kind::grid_cell: {
          // One grid, or block `block` of a multi-block field (PLOT3D or a .vtm).
          const flow::VectorField* field = out.field.get();
          if (const auto* blocks = dynamic_cast<const flow::MultiBlockField*>(field)) {
            if (s.block >= static_cast<int>(blocks->block_count()))
              throw InvalidInput("block " + std::to_string(s.block) + " is past the field's " +
                                 std::to_string(blocks->block_count()) + " blocks");
            field = &blocks->block(static_cast<std::size_t>(s.block));
          } else if (s.block != 0) {
            throw InvalidInput("block " + std::to_string(s.block) +
                               " given, but the field is one grid (block 0)");
          }
          const auto* grid = dynamic_cast<const flow::CurvilinearGridField*>(field);
          if (!grid)
            throw InvalidInput(
                "a grid_cell seed needs a curvilinear grid field (PLOT3D, or VTK "
                "STRUCTURED_GRID); the field is " +
                field->describe());
          cells.push_back(
              {s.key, s.name, flow::seed_grid_cell(*grid, s.index[0], s.index[1], s.index[2])});
          break;
        }
        case SceneSeed::Kind::rake: {
          const std::vector<geometry::HexCell> cubes = flow::seed_rake(s.start, s.end, s.sizes);
          for (std::size_t k = 0; k < cubes.size(); ++k)
            cells.push_back({s.key + ".sizes[" + std::to_string(k) + "]",
                             s.name + "[" + std::to_string(k) + "]", cubes[k]});
          break;
        }
        case SceneSeed::Kind::cell:
          cells.push_back({s.key, s.name, s.cell});
          break;
        case SceneSeed::Kind::grid: {
          const std::vector<geometry::HexCell> boxes = flow::seed_grid(s.box, s.counts, s.fill);
          std::size_t n = 0;
          for (int k = 0; k < s.counts[2]; ++k)
            for (int j = 0; j < s.counts[1]; ++j)
              for (int i = 0; i < s.counts[0]; ++i) {
                const std::string ijk = "[" + std::to_string(i) + "," + std::to_string(j) + "," +
                                        std::to_string(k) + "]";
                cells.push_back({s.key + ".cells" + ijk, s.name + ijk, boxes[n++]});
              }
          break;
        }
        case SceneSeed::Kind::cells:
          for (std::size_t k = 0; k < s.cells.size(); ++k) {
            const std::string n = "[" + std::to_string(k) + "]";
            cells.push_back({s.key + ".cells" + n, s.name + n, s.cells[k]});
            places.push_back("cells file '" + s.file.string() + "', line " +
                             std::to_string(s.lines[k]) + ": ");
          }
          break;
      }
    });
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const SceneSeedCell& cell = cells[c];
      with_key(file, cell.key, [&] {
        with_prefix(c < places.size() ? places[c] : std::string(), [&] {
          if (out.obstacles.empty()) flow::check_seed(cell.cell, *out.field, nullptr, cell.name);
          for (const auto& ob : out.obstacles)
            flow::check_seed(cell.cell, *out.field, ob.get(), cell.name);
        });
      });
    }
    out.seeds.insert(out.seeds.end(), std::make_move_iterator(cells.begin()),
                     std::make_move_iterator(cells.end()));
  }
  return out;
}

}  // namespace bubbles::io
