#pragma once
// A solid obstacle in the flow (paper section 3.1): a closed, outward-oriented triangle mesh (or
// the open wall of gridded data, ObstacleSurface::wall) held in an AABB tree, answering inside / distance / closest-point-with-tangent-plane queries for
// erosion, and cell-versus-obstacle intersection for the split rule.
//
// The mesh is validated once, at construction; every query afterwards is const and safe to call
// from many threads at once on the same Obstacle (the tree and its distance-query accelerator
// are built eagerly, and no query mutates shared state). CGAL lives in obstacle_cgal.cpp only.
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "geometry/types.h"

namespace bubbles::geometry {

/// What the triangles bound.
enum class ObstacleSurface : std::uint8_t {
  /// A closed, outward-oriented surface bounding a solid (a mesh file, a shape).
  closed,
  /// An open surface whose front side (the side the triangles' normals point to, i.e. counter-
  /// clockwise seen from there) is the fluid: the walls of gridded data, whose back side is
  /// outside the grid (docs/lifecycle.md, walls). It need not be closed, manifold or free of
  /// self-intersection (a grid's seams and collapsed faces are not), and triangles without area
  /// are dropped instead of refused.
  wall,
};

struct ObstacleOptions {
  /// A mesh that is consistently oriented but inward (negative enclosed volume) is an error
  /// naming the volume by default, because a flipped file usually means a wrong export. With
  /// `reorient` every triangle is flipped instead (and `triangles()` returns the flipped ones).
  bool reorient = false;
  /// The exact self-intersection check (CGAL Polygon_mesh_processing) costs O(n log n) at
  /// construction; switch it off only for meshes already known to be clean.
  /// Ignored for walls, which are never checked.
  bool check_self_intersection = true;
  /// Last, so that ObstacleOptions{reorient, check_self_intersection} still reads as before.
  ObstacleSurface surface = ObstacleSurface::closed;
};

/// Axis-aligned bounds of the obstacle's vertices.
struct ObstacleBounds {
  Vec3 lo, hi;
};

/// Which feature of the closest triangle the closest point lies on.
enum class ClosestFeature : std::uint8_t {
  face,    ///< the interior of the triangle
  edge,    ///< edge `feature_index` = (corner k, corner k+1 mod 3) of the triangle
  vertex,  ///< corner `feature_index` of the triangle
};

/// The point of the surface nearest a query point, and the tangent plane there.
struct ClosestPoint {
  Vec3 point = Vec3::Zero();  ///< on the surface (on triangle `triangle`, to rounding)
  int triangle = -1;          ///< index into Obstacle::triangles()
  /// Outward unit normal of the tangent plane through `point`: the triangle's normal on a face;
  /// at an edge or a vertex the angle-weighted pseudo-normal (Baerentzen and Aanaes 2005: the
  /// normalised sum of the adjacent face normals, each weighted by its angle at the vertex, or
  /// the plain sum of the two faces at an edge). With it, the sign of (q - point) . normal is
  /// the side of q, also where the closest point is on an edge or vertex.
  Vec3 normal = Vec3::Zero();
  ClosestFeature feature = ClosestFeature::face;
  int feature_index = 0;  ///< local edge or corner (0..2) for edge / vertex features
  double distance = 0;    ///< |q - point|
};

class Obstacle {
 public:
  /// Builds and validates the obstacle. Throws bubbles::InvalidInput, with a message that starts
  /// with "obstacle '<name>'" and names the vertex, edge or triangle index, when the mesh
  ///  - is empty, has a vertex index out of range or a non-finite vertex used by a triangle;
  ///  - has a degenerate triangle (a repeated vertex or three collinear points, exactly);
  ///  - is not closed (an edge used by one triangle), has a non-manifold edge (used by more than
  ///    two), is inconsistently oriented (two triangles traversing an edge in the same direction)
  ///    or has a non-manifold vertex (its triangles form more than one fan);
  ///  - self-intersects (two triangles meet other than in their shared vertex or edge; exact);
  ///  - encloses a negative volume (inward orientation) unless options.reorient, or zero volume.
  /// Vertices used by no triangle are kept but ignored. Several disjoint closed components are
  /// allowed (a point is inside when it is inside an odd number of them).
  /// For ObstacleSurface::wall only the first three checks apply (empty, index, non-finite), and
  /// it throws when no triangle has an area; triangles() then holds the triangles kept.
  Obstacle(std::string name, std::vector<Vec3> positions, std::vector<Tri> triangles,
           const ObstacleOptions& options = {});
  ~Obstacle();
  Obstacle(Obstacle&&) noexcept;             ///< the moved-from obstacle may only be destroyed
  Obstacle& operator=(Obstacle&&) noexcept;  ///< or assigned to
  Obstacle(const Obstacle&) = delete;
  Obstacle& operator=(const Obstacle&) = delete;

  const std::string& name() const;
  const std::vector<Vec3>& positions() const;
  const std::vector<Tri>& triangles() const;  ///< outward-oriented (flipped if reoriented)
  ObstacleBounds bounds() const;
  double volume() const;    ///< enclosed volume, positive (0 for a wall)
  bool reoriented() const;  ///< true if options.reorient flipped the mesh
  bool is_wall() const;     ///< ObstacleSurface::wall

  /// Exact: is `p` in the closed solid bounded by the surface? Points exactly on the surface
  /// count as inside, so that "not inside" always means strictly in the free flow (an eroded
  /// corner must end up strictly outside). Decided by CGAL::Side_of_triangle_mesh (ray parity
  /// with exact predicates, re-shooting a random ray whenever one grazes an edge or vertex).
  /// For a wall, "inside" means behind it, decided at the closest point: exactly (CGAL's
  /// orientation predicate) when that is inside a triangle, by the pseudo-normal when it is on
  /// an edge or vertex between triangles, and never when it is on the wall's rim (an edge of one
  /// triangle, or a vertex on one): a point past the rim is beside the wall, and a point behind
  /// a wall that reaches the grid's edge is outside the grid, which the field says.
  bool inside(const Vec3& p) const;
  /// inside() of p[0..n) into out[0..n) (1 inside or on the surface, 0 outside).
  void inside(const Vec3* p, std::size_t n, std::uint8_t* out) const;

  /// Unsigned Euclidean distance from `p` to the surface (floating point, not exact).
  double distance(const Vec3& p) const;
  void distance(const Vec3* p, std::size_t n, double* out) const;

  /// Distance with the sign of the exact side: negative strictly inside, positive outside, 0 on
  /// the surface (and within rounding of it the sign follows inside()).
  double signed_distance(const Vec3& p) const;
  void signed_distance(const Vec3* p, std::size_t n, double* out) const;

  /// The closest surface point, its triangle and the tangent plane there (see ClosestPoint).
  /// Among equally close triangles one is chosen arbitrarily but deterministically.
  ClosestPoint closest(const Vec3& p) const;
  void closest(const Vec3* p, std::size_t n, ClosestPoint* out) const;

  /// Exact: does the closed segment [a, b] touch or cross the surface? (a == b: is a on it?)
  bool segment_hits(const Vec3& a, const Vec3& b) const;

  /// Exact: do the closed solid of a hex cell (its 48-triangle control polyhedron,
  /// topology.h / control_positions) and the closed solid of the obstacle share a point? True
  /// when the two surfaces touch or cross, when the obstacle (any of its components) lies inside
  /// the cell, and when the cell lies inside the obstacle. This is the paper's split test: all
  /// corners valid yet the cell meets the obstacle. Meaningful for valid cells
  /// (require_valid_cell); degenerate control triangles are tested as segments or points.
  /// For a wall: true when the surfaces touch or cross or a wall component lies inside the cell
  /// (a cell wholly behind a wall has its corners in invalid data, which the field reports).
  bool intersects_hex(const std::array<Vec3, 8>& corners) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace bubbles::geometry
