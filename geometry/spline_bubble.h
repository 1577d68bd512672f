#pragma once
// The spline bubble of the paper's Fig. 1-2: the Catmull-Clark limit surface of the cell's 6
// quad faces (its 8 corners are the control points), computed with OpenSubdiv's CATMARK scheme.
// Away from the 8 valence-3 corners the limit is made of bicubic uniform B-spline patches, so
// this is the "bicubic B-spline bubble through the same control points" the paper compares the
// subdivision bubble with. Unlike the bubble surface (geometry/surface.h) it has no containment
// guarantee: near a reflex edge of a concave cell it leaves the cell (count with verify_surface).
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/types.h"

namespace bubbles::geometry {

/// A closed triangle mesh of limit points.
struct SplineBubble {
  std::vector<Vec3> positions;  ///< limit positions of the vertices of the refined quad mesh
  std::vector<Tri> triangles;   ///< each refined quad split into two, outward oriented
};

/// Largest refinement depth accepted by spline_bubble().
inline constexpr int kMaxSplineDepth = 7;

/// The Catmull-Clark limit surface of the cell's faces (kHexFaces), sampled at the vertices of
/// the uniform refinement to `depth` (0..kMaxSplineDepth): 6 * 4^depth quads, 6 * 4^depth + 2
/// vertices, 12 * 4^depth triangles (depth d + 1 has as many triangles as a bubble surface of
/// depth d). Every position is a convex combination of the 8 corners, so the surface lies in
/// their convex hull, but not necessarily in the cell. Throws InvalidInput for a bad depth.
SplineBubble spline_bubble(const HexCell& cell, int depth);

}  // namespace bubbles::geometry
