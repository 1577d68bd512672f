#pragma once
// The filter's Seeds and Obstacles inputs as the bubbles library's types.
#include <memory>
#include <string>
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"

class vtkDataObject;
class vtkDataSet;

namespace bubbles::paraview {

enum class SeedMode : int {
  automatic = 0,  ///< hexahedra when the data has 3-D cells, otherwise the points
  cells = 1,      ///< every cell must be a hexahedron or a voxel
  points = 2,     ///< every distinct point is the centre of an axis-aligned cube
};

struct SeedOptions {
  SeedMode mode = SeedMode::automatic;
  /// Edge length of the cube seeded at each point, > 0 (points mode).
  double size = 0.1;
};

/// The seed cells, in VTK hexahedron order, in the data's cell (or first-appearance point) order.
/// Cells: VTK_HEXAHEDRON as is, VTK_VOXEL reordered; a 3-D cell of any other type is an error
/// naming the cell id and type ("seeds that are not hexahedra"). Points: exact duplicates (a
/// Box source repeats its corners per face) are seeded once. `data` may be composite: its leaves
/// are taken in order. Throws InvalidInput naming the place and what is wrong; no seed at all is
/// an error too.
std::vector<geometry::HexCell> seeds_from_vtk(vtkDataObject* data, const SeedOptions& options);

/// Closed surfaces as obstacles: every leaf of `data` with polygons is triangulated and its
/// coincident points merged; each connected leaf becomes one geometry::Obstacle named
/// "Obstacles block N" (its closedness, orientation and self-intersection are checked by the
/// Obstacle constructor, whose InvalidInput message names the triangle or edge). Inward-oriented
/// meshes are flipped (ObstacleOptions::reorient): ParaView's sources differ in orientation.
/// Null data gives no obstacles.
std::vector<std::shared_ptr<const geometry::Obstacle>> obstacles_from_vtk(vtkDataObject* data);

}  // namespace bubbles::paraview
