#pragma once
// Measurements of a bubble surface: volume, shape, smoothness and distance between surfaces.
#include <vector>

#include "geometry/hex_cell.h"
#include "geometry/types.h"

namespace bubbles::geometry {

/// Signed volume enclosed by a closed, outward-oriented triangle surface (divergence theorem).
double enclosed_volume(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles);

/// Signed volume of the cell's bounding volume (the 48-triangle control polyhedron).
double bounding_volume(const HexCell& cell);

/// The solid's volume (signed), centroid and covariance (second central moments of volume
/// divided by the volume), enclosed by the closed, outward-oriented triangles over p[0..n)
/// (divergence theorem, tetrahedra from the vertices' mean). Without volume (0 or not finite)
/// only `volume` is set. Pure; thread-safe.
struct SolidMoments {
  double volume = 0;
  Vec3 centroid = Vec3::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
};
SolidMoments solid_moments(const Vec3* p, std::size_t n, const std::vector<Tri>& triangles);

struct ShapeAxes {
  Vec3 centroid = Vec3::Zero();
  std::array<Vec3, 3> axes;         ///< unit principal axes, longest first
  std::array<double, 3> extents{};  ///< standard deviation of the solid along each axis
  double aspect_ratio = 1;          ///< extents[0] / extents[2]
};
/// Principal axes of the solid enclosed by the surface (second moments of volume).
ShapeAxes principal_axes(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles);

struct Smoothness {
  double mean_dihedral_deg = 0;  ///< mean angle between normals of edge-adjacent triangles
  double max_dihedral_deg = 0;
  double p95_dihedral_deg = 0;
  double willmore = 0;  ///< discrete Willmore energy sum(H^2 A) with the cotangent Laplacian;
                        ///< 4*pi for a round sphere
};
Smoothness smoothness(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles);

struct SurfaceMetrics {
  double volume = 0, bounding_volume = 0, volume_ratio = 0;
  ShapeAxes axes;
  Smoothness smooth;
};
SurfaceMetrics surface_metrics(const std::vector<Vec3>& positions,
                               const std::vector<Tri>& triangles, const HexCell& cell);

/// Two-sided Hausdorff distance between two triangle surfaces, exact point-triangle distances
/// (CGAL AABB tree) from every vertex and every triangle centroid and edge midpoint of each
/// surface to the other surface.
double hausdorff_distance(const std::vector<Vec3>& pos_a, const std::vector<Tri>& tri_a,
                          const std::vector<Vec3>& pos_b, const std::vector<Tri>& tri_b);

}  // namespace bubbles::geometry
