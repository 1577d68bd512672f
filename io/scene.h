#pragma once
// Scene files (docs/scenes.md): one JSON file describes the field, the obstacles, the seeds,
// the integration, the bubble surfaces, the life cycle, the colouring and the outputs of a run.
// docs/scenes.md lists every key with its type, default and meaning.
//
// Reading and building are separate steps: load_scene() parses and validates the file into a
// plain Scene (of the other files it reads only the seeds' corner files, a "cell" seed's and a
// "cells" seed's, but every referenced file must exist); build_scene() reads the data files and
// builds the field, the obstacles and the seed cells; make_simulation() puts them into a
// flow::Simulation.
//
// Every error is a bubbles::InvalidInput (bad content) or bubbles::IoError (a file that is
// missing or cannot be read, a JSON syntax error) whose message starts with "scene '<file>': "
// and then names the key path (e.g. `seeds[2].size`) and what is wrong: a missing key, a wrong
// type, an unknown key (with "did you mean" when a known key is close), a value out of range, a
// file not found, or the line and column of a syntax error.
#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "flow/colour.h"
#include "flow/field.h"
#include "flow/grid_field.h"
#include "flow/panel_flow.h"
#include "flow/scene_objects.h"
#include "flow/seeds.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"
#include "geometry/surface.h"
#include "io/mesh_io.h"
#include "io/plot3d.h"

namespace bubbles::io {

/// A procedural closed mesh (geometry/obstacle_shapes.h).
struct SceneShape {
  enum class Kind : std::uint8_t { sphere, box, cylinder };
  Kind kind = Kind::sphere;
  Vec3 centre = Vec3::Zero();  ///< all shapes
  double radius = 0.5;         ///< sphere, cylinder
  int subdivisions = 3;        ///< sphere: icosphere refinements (0..8)
  Vec3 size = Vec3::Ones();    ///< box: edge lengths along x, y, z
  Vec3 axis = Vec3(0, 0, 1);   ///< cylinder: direction of its axis (normalised on load)
  double length = 1;           ///< cylinder: distance between the caps
  int segments = 32;           ///< cylinder: points on each rim (>= 3)
};
const char* to_string(SceneShape::Kind kind);

/// A closed surface: a mesh file (OFF, PLY, OBJ, STL) or a procedural shape, placed by
/// p -> scale * p + translate (applied to mesh files only; shapes are placed by their centre).
struct SceneSurface {
  std::filesystem::path file;  ///< absolute; empty: use `shape`
  SceneShape shape;
  double scale = 1;
  Vec3 translate = Vec3::Zero();
  geometry::ObstacleOptions options;  ///< reorient, check_self_intersection
};

struct SceneField {
  enum class Kind : std::uint8_t { analytic, vtk, plot3d, panel_flow };
  Kind kind = Kind::analytic;
  /// Kind::analytic: the factory name (flow::analytic_field_names()) and the parameters given.
  std::string name = "uniform";
  std::map<std::string, double> parameters;
  /// Kind::vtk: the VTK legacy file (absolute) and the point-data vectors to use (empty: first).
  std::filesystem::path file;
  std::string vectors;
  /// Kind::plot3d: grid (XYZ) and solution (Q) files (absolute) and the format options.
  std::filesystem::path grid, solution;
  Plot3dOptions plot3d;
  /// Kind::vtk and Kind::plot3d: which boundary faces of the grid are walls ("walls" in the
  /// scene, docs/scenes.md), and whether they are also an obstacle that bubbles split at
  /// (flow::SimulationOptions::wall_obstacles).
  flow::WallOptions walls;
  bool walls_are_obstacles = true;
  /// Kind::panel_flow: the body, its obstacle name, the free stream and the solver options;
  /// with `add_as_obstacle` the body is also an obstacle of the simulation (erosion, split).
  SceneSurface body;
  std::string body_name;
  Vec3 free_stream = Vec3(1, 0, 0);
  flow::PanelFlowOptions panel;
  bool add_as_obstacle = true;
};
const char* to_string(SceneField::Kind kind);

struct SceneObstacle {
  std::string key;   ///< e.g. "obstacles[1]", for messages
  std::string name;  ///< default: the file's stem, or the shape's kind
  SceneSurface surface;
};

/// One entry of "seeds" (docs/scenes.md, seeds). A box, grid_cell or cell seed is one bubble; a
/// rake, grid or cells seed is several, named "<name>[k]" (rake, cells) or "<name>[i,j,k]" (grid)
/// with the keys "<key>.sizes[k]", "<key>.cells[k]" and "<key>.cells[i,j,k]" (seed_cell_count()).
struct SceneSeed {
  enum class Kind : std::uint8_t { box, grid_cell, rake, cell, grid, cells };
  Kind kind = Kind::box;
  std::string key;                    ///< e.g. "seeds[2]", for messages
  std::string name;                   ///< default: the key; rake cube k is named "<name>[k]"
  flow::BoxSeed box;                  ///< Kind::box; Kind::grid: the box the grid fills
  std::array<int, 3> index{0, 0, 0};  ///< Kind::grid_cell: (i, j, k)
  int block = 0;  ///< Kind::grid_cell: the block of a multi-block field (0 for one grid)
  Vec3 start = Vec3::Zero(), end = Vec3::Zero();  ///< Kind::rake
  std::vector<double> sizes;                      ///< Kind::rake: one cube edge per cube
  /// Kind::rake: given as `count` + `size` (then every entry of `sizes` is that size); written
  /// back in that form.
  bool rake_count = false;
  geometry::HexCell cell;                ///< Kind::cell: the 8 corners, VTK order
  std::array<int, 3> counts{1, 1, 1};    ///< Kind::grid: bubbles along the box's axes
  double fill = flow::kGridSeedFill;     ///< Kind::grid: bubble edge / tile edge, in (0, 1]
  std::filesystem::path file;            ///< Kind::cells: the cells file (absolute)
  std::vector<geometry::HexCell> cells;  ///< Kind::cells: read from `file` by load_scene()
  std::vector<int> lines;                ///< Kind::cells: the file's line of each cell (from 1)
};
const char* to_string(SceneSeed::Kind kind);
/// How many seed cells build_scene() makes of `s`: the rake's cubes, the grid's nx ny nz bubbles,
/// the cells file's cells, else 1. Thread-safe.
std::size_t seed_cell_count(const SceneSeed& s);

/// What the bubbles are coloured by (flow/colour.h: one scalar, one range rule, one set of maps).
using flow::ColourScalar;
using flow::to_string;

struct SceneColour {
  ColourScalar scalar = ColourScalar::relative_volume;
  std::string map = "viridis";          ///< flow::colour_map name: viridis, coolwarm, grey
  bool auto_range = true;               ///< range from the data of each output step
  double range_min = 0, range_max = 1;  ///< used when !auto_range; range_min < range_max
  bool checker = false;                 ///< checker texture (texture coordinates in the PLY)
  /// A point array of the field's dataset (io/point_arrays.h: "Pressure", "Density",
  /// "Momentum_magnitude", a VTK array's name) that colours each vertex, interpolated there;
  /// empty: the per-bubble `scalar` colours.
  std::string array;
};

struct SceneOutput {
  bool ply = true, off = false, vtp = true;  ///< formats of the bubble surfaces
  bool ply_binary = true;
  /// Positions of the bubble files (PLY, OFF, VTP): float64, exact, by default; float32 widens
  /// each bubble's margin to float32's spacing of its coordinates (geometry::fit_for_float32).
  PositionPrecision precision = PositionPrecision::float64;
  int every = 1;  ///< write every n-th step (step 0 and the last step always)
  /// Traces (flow/traces.h): corners traced as streamlines, hex edges as ribbons (corner
  /// pairs, each a hex edge), hex faces as stream tubes (0..5).
  std::vector<int> streamlines;
  std::vector<std::array<int, 2>> ribbons;
  std::vector<int> tubes;
  /// Fig. 1-2: also write each live bubble's Catmull-Clark (bicubic B-spline) limit surface
  /// (geometry/spline_bubble.h) per output step, with the count of its vertices outside the cell.
  bool spline_reference = false;
  /// Point arrays of the field's dataset written per vertex into the bubble files (PLY, VTP),
  /// besides colour.array; `all_point_arrays`: every one the dataset has.
  std::vector<std::string> point_arrays;
  bool all_point_arrays = false;
  bool traces() const { return !streamlines.empty() || !ribbons.empty() || !tubes.empty(); }
};

/// A parsed scene. Plain values; `simulation` carries the integration ("method", "dt"), the
/// life cycle and "threads".
struct Scene {
  std::filesystem::path source;     ///< the scene file as given to load_scene()
  std::filesystem::path directory;  ///< its directory (absolute): relative paths resolve here
  std::string description;
  SceneField field;
  std::vector<SceneObstacle> obstacles;
  std::vector<SceneSeed> seeds;
  int steps = 100;
  flow::SimulationOptions simulation;
  geometry::SurfaceOptions surface;
  SceneColour colour;
  SceneOutput output;
};

/// Reads and validates the scene file. Checks every key (types, ranges, unknown and duplicate
/// keys), that every referenced file exists, and the analytic field's parameters (by building
/// it); reads no data file (only the seeds' corner files: a "cell" seed's 24 numbers, a "cells"
/// seed's 24 numbers a line). Throws IoError when the
/// scene file is missing or unreadable, has a JSON syntax error (with its line and column) or names
/// a file that does not exist; InvalidInput for everything else. See the file comment for messages.
Scene load_scene(const std::filesystem::path& path);

/// Parses scene text; `source` names it in messages and relative paths resolve against
/// `directory`. load_scene() is this on the file's content.
Scene parse_scene(const std::string& text, const std::filesystem::path& source,
                  const std::filesystem::path& directory);

/// The built scene (flow/scene_objects.h): one type for the CLI, the viewer and the bindings.
using SceneSeedCell = flow::SeedCell;
using SceneObjects = flow::SceneObjects;
using flow::make_simulation;

/// Reads the data files and builds the field, the obstacles (the panel-flow body first, when
/// it is added as one) and the seed cells, each seed checked with flow::check_seed against the
/// field and every obstacle. Errors keep their type (InvalidInput, IoError) and are prefixed
/// "scene '<file>': <key>: ", e.g. "seeds[1]: seed 'seeds[1]': corner 3 ... outside_domain".
SceneObjects build_scene(const Scene& scene);

}  // namespace bubbles::io
