#include "geometry/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

#include "geometry/surface.h"

using namespace bubbles::geometry;

namespace {

HexCell box(double a, double b, double c) {
  HexCell h = unit_cube();
  for (Vec3& p : h.corners) p = p.cwiseProduct(Vec3(a, b, c)) + Vec3(10, -20, 5);
  return h;
}

}  // namespace

TEST(Metrics, BoxVolumeAndPrincipalAxesAreExact) {
  // The control polyhedron of a box is the box: its moments are known in closed form.
  const HexCell cell = box(3, 2, 1);
  const auto p = refined_control_positions(cell, 1);
  const auto& tris = surface_topology(1).finest().triangles;
  EXPECT_NEAR(enclosed_volume(p, tris), 6.0, 1e-12);
  EXPECT_NEAR(bounding_volume(cell), 6.0, 1e-12);
  const ShapeAxes ax = principal_axes(p, tris);
  EXPECT_LT((ax.centroid - Vec3(11.5, -19, 5.5)).norm(), 1e-12);
  EXPECT_NEAR(ax.extents[0], 3 / std::sqrt(12.0), 1e-12);
  EXPECT_NEAR(ax.extents[1], 2 / std::sqrt(12.0), 1e-12);
  EXPECT_NEAR(ax.extents[2], 1 / std::sqrt(12.0), 1e-12);
  EXPECT_NEAR(ax.aspect_ratio, 3.0, 1e-12);
  EXPECT_NEAR(std::abs(ax.axes[0].x()), 1.0, 1e-12);
  EXPECT_NEAR(std::abs(ax.axes[2].z()), 1.0, 1e-12);
}

TEST(Metrics, SphereVolumeAndWillmoreEnergyConverge) {
  // Project the depth-4 refined cube onto a sphere of radius 2: volume -> 4/3 pi r^3 and the
  // discrete Willmore energy -> 4 pi (scale invariant).
  auto p = refined_control_positions(unit_cube(), 4);
  const Vec3 c(0.5, 0.5, 0.5);
  for (Vec3& q : p) q = c + 2.0 * (q - c).normalized();
  const auto& tris = surface_topology(4).finest().triangles;
  const double v = enclosed_volume(p, tris);
  EXPECT_NEAR(v, 4.0 / 3.0 * M_PI * 8, 0.01 * v);
  EXPECT_LT(v, 4.0 / 3.0 * M_PI * 8);  // inscribed polyhedron
  const Smoothness s = smoothness(p, tris);
  EXPECT_NEAR(s.willmore, 4 * M_PI, 0.05 * 4 * M_PI);
  EXPECT_LT(s.max_dihedral_deg, 10);
  const ShapeAxes ax = principal_axes(p, tris);
  EXPECT_NEAR(ax.aspect_ratio, 1.0, 1e-3);
}

TEST(Metrics, DihedralAnglesOfTheCubeControlMesh) {
  // Flat faces (0 degrees) and the 90 degree hex edges.
  const auto p = refined_control_positions(unit_cube(), 0);
  const Smoothness s = smoothness(p, surface_topology(0).levels[0].triangles);
  EXPECT_NEAR(s.max_dihedral_deg, 90, 1e-9);
  // 72 control edges: 24 on hex edges at 90 degrees, 48 inside faces at 0.
  EXPECT_NEAR(s.mean_dihedral_deg, 90.0 * 24 / 72, 1e-9);
}

TEST(Metrics, FairedBubbleIsSmootherThanItsControlSurface) {
  const HexCell cell = random_cell(CellKind::concave, 11);
  const auto& tris = surface_topology(2).finest().triangles;
  const Surface s = make_surface(cell, {});
  const SurfaceMetrics faired = surface_metrics(s.positions, tris, cell);
  const SurfaceMetrics raw = surface_metrics(refined_control_positions(cell, 2), tris, cell);
  EXPECT_LT(faired.smooth.max_dihedral_deg, raw.smooth.max_dihedral_deg);
  EXPECT_LT(faired.smooth.willmore, raw.smooth.willmore);
  EXPECT_LT(faired.volume_ratio, 1.0);
  EXPECT_GT(faired.volume_ratio, 0.5);
  EXPECT_NEAR(raw.volume_ratio, 1.0, 1e-12);
}
