#pragma once
// Loop subdivision of the bubble control mesh: OpenSubdiv (the reference) and the project's
// own stencil implementation on the shared topology (checked against OpenSubdiv to 1e-9).
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/topology.h"

namespace bubbles::geometry {

/// Topology of OpenSubdiv's uniform Loop refinement of the control mesh, level by level.
struct OsdLevelTopology {
  int n_vertices = 0;
  std::vector<Tri> triangles;
  /// For each child vertex of this level that came from a parent edge: its parent edge's two
  /// end vertices (parent-level indices); {-1,-1} for vertices that came from parent vertices.
  std::vector<std::array<int, 2>> parent_edge;
  /// For each child vertex that came from a parent vertex: that vertex (parent-level index);
  /// -1 for vertices that came from parent edges. At level 0 every entry of both is -1.
  std::vector<int> parent_vertex;
};
std::vector<OsdLevelTopology> opensubdiv_loop_topology(int depth);

/// OpenSubdiv Loop refinement of the cell's control mesh to `depth` (built from scratch:
/// refiner + primvar interpolation). Positions in OpenSubdiv's vertex order.
std::vector<Vec3> opensubdiv_loop_positions(const HexCell& cell, int depth);
/// OpenSubdiv's limit positions of the depth-`depth` vertices (PrimvarRefiner::Limit).
std::vector<Vec3> opensubdiv_loop_limit(const HexCell& cell, int depth);

/// Loop refinement evaluated with the project's own precomputed stencils on the shared
/// topology (vertex order of surface_topology(depth)). Matches OpenSubdiv to 1e-9.
std::vector<Vec3> loop_positions(const HexCell& cell, int depth);
/// Loop limit positions of the depth-`depth` vertices, in surface_topology(depth) order.
std::vector<Vec3> loop_limit_positions(const HexCell& cell, int depth);

}  // namespace bubbles::geometry
