#pragma once
// Exact verification of a bubble surface against its cell's bounding volume (the closed
// control polyhedron), decided with CGAL's exact predicates. This is the ground truth of the
// test suite and a user-facing feature ("containment verification tests").
#include <string>
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/types.h"

namespace bubbles::geometry {

struct VerifyReport {
  int vertices = 0, triangles = 0;
  int vertices_outside = 0;      ///< strictly outside the closed bounding volume
  int vertices_on_boundary = 0;  ///< exactly on its boundary
  int triangles_crossing = 0;    ///< surface triangles that intersect the boundary (touch or cross)
  int self_intersecting_pairs = 0;    ///< pairs of surface triangles that intersect other than
                                      ///< in their shared vertex or edge
  std::vector<int> outside_vertices;  ///< up to `max_listed` of them
  std::vector<std::array<int, 2>> intersecting_pairs;  ///< up to `max_listed` of them
  /// Contained: no vertex outside and no triangle crossing the boundary (so the surface lies in
  /// the open interior); valid: contained and no self-intersection.
  bool contained() const { return vertices_outside == 0 && triangles_crossing == 0; }
  bool valid() const { return contained() && self_intersecting_pairs == 0; }
  std::string verdict() const;  ///< one line, e.g. "valid: contained, no self-intersection"
};

struct VerifyOptions {
  int max_listed = 20;
  bool check_self_intersection = true;
};

/// Verifies a closed triangle surface (any topology) against the cell. Exact.
VerifyReport verify_surface(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles,
                            const HexCell& cell, const VerifyOptions& options = {});

/// True if two non-adjacent control triangles of the cell intersect, or two adjacent ones overlap
/// (exact). Used by check_cell for the "twisted" defect.
bool control_mesh_self_intersects(const HexCell& cell);

}  // namespace bubbles::geometry
