#pragma once
// Traces of one bubble's corners (docs/flow.md; paper section 4, Fig. 10 and 14): the
// corner paths as streamlines, two corners of a hex edge as a stream ribbon, the four corners of
// a hex face as a stream tube (the swept 4-sided stream polygon). Every vertex carries the
// scalars of its step: time, the speed of its corner and the bubble's relative volume V/V0.
//
// Pure geometry on a recorded history: these functions neither sample a field nor advect.
#include <array>
#include <vector>

#include "geometry/types.h"

namespace bubbles::flow {

using geometry::Tri;
using geometry::Vec3;

/// The history of one bubble, one entry per recorded step, all four vectors the same length.
struct BubbleHistory {
  std::vector<std::array<Vec3, 8>> corners_per_step;  ///< VTK corner order
  std::vector<double> time;
  std::vector<std::array<double, 8>> speed;  ///< |v| at each corner
  std::vector<double> relative_volume;       ///< V / V0
};

/// The path of one corner: vertex s is the corner at step s.
struct TracePolyline {
  int corner = 0;
  std::vector<Vec3> positions;
  std::vector<double> time, speed, relative_volume;  ///< per vertex
};

/// A triangle mesh with per-vertex scalars.
struct TraceMesh {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
  std::vector<double> time, speed, relative_volume;  ///< per vertex
};

/// The 8 corner paths, element c for corner c; positions and scalars are copied unchanged.
/// Throws InvalidInput when the history's vectors differ in length or it has no step.
std::vector<TracePolyline> streamlines(const BubbleHistory& history);

/// The stream ribbon between corners `a` and `b`, which must be the two ends of a hex edge
/// (geometry::kHexEdges, either order; InvalidInput otherwise). A triangle strip: vertex 2s is
/// corner a and 2s + 1 corner b at step s, exactly; 2 (steps - 1) triangles, consistently
/// oriented (normal along (b - a) x (a(s+1) - a(s))).
TraceMesh stream_ribbon(const BubbleHistory& history, int a, int b);

/// The stream tube of hex face `face` (0..5, geometry::kHexFaces): the sides swept by the face's
/// 4-sided polygon, vertex 4s + m being face corner m at step s, exactly. 8 (steps - 1)
/// triangles (each side quad split along its diagonal from corner m at step s to corner m + 1 at
/// step s + 1); no caps, so the tube is open at both ends but every side edge is shared by two
/// triangles with opposite directions. Orientation is outward (normals away from the tube's
/// axis): with the polygon's start cap traversed against the sweep and its end cap along it,
/// the closed mesh has positive volume. The sweep direction is taken over the whole history
/// (sum over steps of the polygon's vector area dotted with the motion of its centroid), so one
/// orientation holds for the whole tube. A face that only slides within its own plane sweeps a
/// flat sheet with no outside; its orientation is then arbitrary (but still consistent). Throws
/// InvalidInput for a face out of range.
TraceMesh stream_tube(const BubbleHistory& history, int face);

}  // namespace bubbles::flow
