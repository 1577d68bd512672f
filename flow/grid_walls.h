#pragma once
// Walls implied by gridded data (docs/flow.md): the boundary faces of a grid field that
// WallOptions makes walls (flow/grid_field.h), as a triangle mesh for display.
//
// The mesh is open (a plate and the side of a fin are not a closed solid). The fields answer
// Validity::inside_obstacle beyond a wall, and erosion of corners works from that validity;
// wall_obstacle() makes the same faces a geometry::Obstacle of kind wall, so that bubbles split
// at walls and erode against them as at meshes (docs/lifecycle.md, walls).
#include <array>
#include <memory>
#include <vector>

#include "flow/grid_field.h"
#include "geometry/obstacle.h"
#include "geometry/types.h"

namespace bubbles::flow {

class MultiBlockField;

/// Wall faces as an indexed triangle mesh: each wall face (a bilinear quad) as its two triangles,
/// vertices shared between faces of one block. Triangles are counter-clockwise seen from the
/// fluid, i.e. their normals point into the grid (at an IBLANK hole: into the live cell), as an
/// obstacle's outward normals would; triangles of zero area (a collapsed face) are left out.
/// The boundary wall faces come first, then the hole faces (WallOptions::blanked_walls).
struct WallMesh {
  std::vector<Vec3> positions;
  std::vector<geometry::Tri> triangles;
  /// Per triangle: the boundary face it comes from; for a hole face, the side of the live cell
  /// that faces the hole, with cell {-1, -1}.
  std::vector<BoundaryFace> faces;
  /// Per triangle: the live cell (i, j, k) beside the hole, or {-1, -1, -1} for a boundary face.
  std::vector<std::array<int, 3>> hole_cells;
  std::vector<int> blocks;  ///< per triangle: the block (0 for a single grid)
};

/// The wall faces of `field`; empty when it has none.
WallMesh extract_wall_mesh(const GridField& field);
/// The wall faces of every block, in block order; a block's hole face is left out when the
/// centre of the blanked cell beyond it is valid data in another block (an overset hole).
WallMesh extract_wall_mesh(const MultiBlockField& field);

/// The walls of a GridField or MultiBlockField as one obstacle named "walls"
/// (geometry::ObstacleSurface::wall), its vertices welded where two grid points (a periodic
/// seam, two blocks) have the same coordinates exactly; null when the field is of another kind
/// or has no walls. Builds an AABB tree: call once per field, not per step. Thread-safe.
std::shared_ptr<const geometry::Obstacle> wall_obstacle(const VectorField& field);

}  // namespace bubbles::flow
