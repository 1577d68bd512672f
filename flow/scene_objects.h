#pragma once
// A scene built and ready to run: the field, the obstacles, the named seed cells and the
// options. io::build_scene() makes one from a scene file; the viewer, the Python module and
// tests make one in code. make_simulation() is the one way every program (`bubbles run`,
// `render`, `view`, the ParaView filter) turns it into a simulation at step 0.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "flow/field.h"
#include "flow/point_arrays.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"
#include "geometry/surface.h"

namespace bubbles::flow {

/// One seed bubble: its cell, its name and where it came from.
struct SeedCell {
  std::string key;   ///< the scene key it came from, e.g. "seeds[1]" or "seeds[1].sizes[2]"
  std::string name;  ///< the bubble's name
  geometry::HexCell cell;
};

struct SceneObjects {
  std::filesystem::path source;  ///< the scene file, for messages (empty: built in code)
  std::shared_ptr<const VectorField> field;  ///< required
  /// The field's dataset's own point arrays (flow/point_arrays.h), for colouring surface vertices
  /// by them; null when the field has none (analytic or panel flow).
  std::shared_ptr<const PointArrays> point_arrays;
  std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles;
  std::vector<SeedCell> seeds;  ///< all added at step 0, in order
  int steps = 100;              ///< the run's length
  SimulationOptions simulation;
  geometry::SurfaceOptions surface;  ///< depth and fairing of the bubbles' surfaces
};

/// A simulation of the scene at step 0: the obstacles added in order, then the seeds in order.
/// Throws InvalidInput when there is no field or the options are bad, and what add_seed throws
/// for a rejected seed; messages start "scene '<source>': <key>: " (the key is "options" or the
/// seed's key) when the scene has a source. Thread-safe for distinct scenes.
std::unique_ptr<Simulation> make_simulation(const SceneObjects& scene);

}  // namespace bubbles::flow
