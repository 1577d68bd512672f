#pragma once
// Procedural closed triangle meshes for tests and demos: an icosphere, an axis-aligned box and a
// capped cylinder. Every mesh is a closed, consistently outward-oriented 2-manifold without
// degenerate or intersecting triangles, so it can be passed straight to `Obstacle`.
#include <vector>

#include "geometry/types.h"

namespace bubbles::geometry {

/// An indexed triangle mesh (positions + triangles, counter-clockwise seen from outside).
struct ShapeMesh {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
};

/// Icosahedron around `centre` with every vertex on the sphere of `radius`, refined 1-to-4
/// `subdivisions` times (0..8) with the new vertices projected onto the sphere: 20 * 4^s
/// triangles, 10 * 4^s + 2 vertices. The mesh is inscribed: it lies in the shell between
/// `icosphere_inner_radius` and `radius`. Throws InvalidInput for a non-finite centre, a radius
/// that is not finite and positive or subdivisions outside 0..8.
ShapeMesh icosphere(const Vec3& centre, double radius, int subdivisions);

/// Smallest distance from the centre to the icosphere's surface (the closest face plane). The
/// mesh approximates the sphere to within `radius - icosphere_inner_radius(mesh, centre)`.
double icosphere_inner_radius(const ShapeMesh& mesh, const Vec3& centre);

/// The axis-aligned box [lo, hi]: 8 vertices, 12 triangles (two per face). Throws InvalidInput
/// unless lo < hi in every coordinate and both are finite.
ShapeMesh box_mesh(const Vec3& lo, const Vec3& hi);

/// A cylinder of `radius` around the axis from `base` to `top`, with flat caps fanned around
/// their centres: `segments` (>= 3) points on each rim, 2 * segments + 2 vertices and
/// 4 * segments triangles. The rim points are on the true circle, so the side is inscribed.
/// Throws InvalidInput for non-finite input, base == top, radius <= 0 or segments < 3.
ShapeMesh cylinder_mesh(const Vec3& base, const Vec3& top, double radius, int segments);

}  // namespace bubbles::geometry
