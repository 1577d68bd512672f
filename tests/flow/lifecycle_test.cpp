// Erosion against an icosphere (§3.1.1) and the break into halves (§3.2), against exact truth:
// the surface distance of moved corners, untouched corners bit-identical, boxes breaking into
// exact half boxes.
#include "flow/lifecycle.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/obstacle_shapes.h"

using namespace bubbles;
using namespace bubbles::flow;
using geometry::Vec3;

namespace {

const geometry::Obstacle& sphere() {
  static const geometry::Obstacle obstacle = [] {
    geometry::ShapeMesh m = geometry::icosphere(Vec3::Zero(), 1.0, 4);
    return geometry::Obstacle("sphere", std::move(m.positions), std::move(m.triangles));
  }();
  return obstacle;
}

double sphere_inner_radius() {
  static const double r =
      geometry::icosphere_inner_radius(geometry::icosphere(Vec3::Zero(), 1.0, 4), Vec3::Zero());
  return r;
}

// An axis-aligned box cell [lo, lo + size].
HexCell box_cell(const Vec3& lo, const Vec3& size) {
  HexCell c = geometry::unit_cube();
  for (Vec3& p : c.corners) p = lo + p.cwiseProduct(size);
  return c;
}

int count_inside(const HexCell& c) {
  int n = 0;
  for (const Vec3& p : c.corners) n += sphere().inside(p) ? 1 : 0;
  return n;
}

// Runs erosion and checks every promise of erode() for a cell with `expected_inside` corners in
// the sphere.
void check_erosion(const HexCell& start, int expected_inside) {
  ASSERT_EQ(count_inside(start), expected_inside);
  HexCell cell = start;
  const ErodeOptions opt;
  const double clearance = opt.clearance * cell_size(start);
  const ErodeResult r = erode(cell, sphere(), opt);
  EXPECT_FALSE(r.extinguished);
  EXPECT_EQ(r.moved, expected_inside);
  EXPECT_EQ(r.still_inside, 0);
  EXPECT_TRUE(r.valid);
  EXPECT_TRUE(geometry::check_cell(cell).ok());
  // Faceting: the mesh lies between the inner radius and the sphere.
  const double facet = 1.0 - sphere_inner_radius();
  for (int i = 0; i < 8; ++i) {
    const bool moved = (r.moved_mask >> i) & 1u;
    EXPECT_EQ(moved, sphere().inside(start.corners[i])) << "corner " << i;
    EXPECT_FALSE(sphere().inside(cell.corners[i])) << "corner " << i;
    if (!moved) {
      EXPECT_EQ(cell.corners[i], start.corners[i]) << "corner " << i;  // bit-identical
      continue;
    }
    // Bisection keeps the outside end: at least the clearance, at most 1e-3 of it beyond.
    const double sd = sphere().signed_distance(cell.corners[i]);
    EXPECT_GE(sd, clearance * (1 - 1e-12)) << "corner " << i;
    EXPECT_LE(sd, clearance * (1 + 1e-3) + 1e-12) << "corner " << i;
    const double to_true_sphere = cell.corners[i].norm() - 1.0;
    EXPECT_GE(to_true_sphere, clearance - facet - 1e-12) << "corner " << i;
    EXPECT_LE(to_true_sphere, clearance * (1 + 1e-3) + 1e-12) << "corner " << i;
  }
}

}  // namespace

TEST(CornerNeighbours, MatchHexEdges) {
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) {
      const bool listed = std::count(kCornerNeighbours[i].begin(), kCornerNeighbours[i].end(), j);
      const bool edge = std::any_of(
          geometry::kHexEdges.begin(), geometry::kHexEdges.end(),
          [&](const auto& e) { return (e[0] == i && e[1] == j) || (e[0] == j && e[1] == i); });
      EXPECT_EQ(listed, edge) << i << " " << j;
    }
}

TEST(Erode, OneCornerInside) {
  check_erosion(box_cell({0.6, 0.6, 0.3}, {0.5, 0.5, 0.5}), 1);
}

TEST(Erode, TwoCornersInside) {
  check_erosion(box_cell({0.8, 0.5, -0.25}, {0.5, 0.5, 0.5}), 2);
}

TEST(Erode, FourCornersInside) {
  check_erosion(box_cell({0.9, -0.25, -0.25}, {0.5, 0.5, 0.5}), 4);
}

TEST(Erode, SevenCornersInsideTakesSeveralSweeps) {
  // Only corner 6 is outside: its neighbours move in the first sweep, the rest wait for them.
  // (0.6, 0.6, 0.6) is at radius 1.04, the corners with two coordinates 0.6 and one -0.4 at 0.94.
  HexCell c = box_cell({-0.4, -0.4, -0.4}, {1.0, 1.0, 1.0});
  check_erosion(c, 7);
  HexCell e = c;
  const ErodeResult r = erode(e, sphere());
  EXPECT_EQ(r.iterations, 3);  // the hex graph's diameter: 3 neighbours, then 3, then corner 0
}

TEST(Erode, AllInsideExtinguishesAndLeavesCellUnchanged) {
  const HexCell start = box_cell({-0.2, -0.2, -0.2}, {0.4, 0.4, 0.4});
  HexCell cell = start;
  const ErodeResult r = erode(cell, sphere());
  EXPECT_TRUE(r.extinguished);
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(r.still_inside, 8);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cell.corners[i], start.corners[i]);
}

TEST(Erode, CellAwayFromObstacleDoesNotMove) {
  const HexCell start = box_cell({2, 2, 2}, {0.5, 0.5, 0.5});
  HexCell cell = start;
  const ErodeResult r = erode(cell, sphere());
  EXPECT_FALSE(r.extinguished);
  EXPECT_EQ(r.moved, 0);
  EXPECT_EQ(r.moved_mask, 0);
  EXPECT_TRUE(r.valid);
  for (int i = 0; i < 8; ++i) EXPECT_EQ(cell.corners[i], start.corners[i]);
}

TEST(Erode, RejectsBadOptions) {
  HexCell cell = box_cell({2, 2, 2}, {0.5, 0.5, 0.5});
  EXPECT_THROW(erode(cell, sphere(), {0.0, 8}), InvalidInput);
  EXPECT_THROW(erode(cell, sphere(), {1e-3, 0}), InvalidInput);
}

namespace {

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

// A box with edge lengths `size` along the parametric u, v, w, rotated by r and moved to t.
HexCell rotated_box(const Vec3& size, const Eigen::Matrix3d& r, const Vec3& t) {
  HexCell c = geometry::unit_cube();
  for (Vec3& p : c.corners) p = r * p.cwiseProduct(size) + t;
  return c;
}

}  // namespace

TEST(Break, LongBoxBreaksIntoExactHalfBoxes) {
  std::mt19937_64 rng(7);
  for (int d = 0; d < 3; ++d) {
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::Matrix3d r = random_rotation(rng);
      const Vec3 t(0.3 * trial, -1.0, 2.5);
      Vec3 size = Vec3::Ones();
      size[d] = 4;
      const HexCell box = rotated_box(size, r, t);
      EXPECT_EQ(break_direction(box), d);
      const std::array<HexCell, 2> h = break_in_half(box);
      Vec3 half = size;
      half[d] = 2;
      Vec3 offset = Vec3::Zero();
      offset[d] = 2;
      const HexCell lo = rotated_box(half, r, t), hi = rotated_box(half, r, t + r * offset);
      for (int i = 0; i < 8; ++i) {
        // Midpoint rounding against a directly computed corner: a few ulps of |corner| ~ 5.
        EXPECT_LT((h[0].corners[i] - lo.corners[i]).norm(), 1e-14 * 8) << d << " " << i;
        EXPECT_LT((h[1].corners[i] - hi.corners[i]).norm(), 1e-14 * 8) << d << " " << i;
      }
      EXPECT_NEAR(geometry::bounding_volume(h[0]), 2.0, 1e-12);
      EXPECT_NEAR(geometry::bounding_volume(h[1]), 2.0, 1e-12);
      EXPECT_NEAR(geometry::bounding_volume(h[0]) + geometry::bounding_volume(h[1]),
                  geometry::bounding_volume(box), 1e-12);
      EXPECT_TRUE(geometry::check_cell(h[0]).ok());
      EXPECT_TRUE(geometry::check_cell(h[1]).ok());
    }
  }
}

TEST(Break, ShouldBreakOnlyWhenBothThresholdsPass) {
  std::mt19937_64 rng(11);
  const HexCell box = rotated_box({4, 1, 1}, random_rotation(rng), {1, 2, 3});
  const BreakMeasure m = break_measure(box);
  EXPECT_NEAR(m.size, 4.0, 1e-12);
  EXPECT_NEAR(m.aspect_ratio, 4.0, 1e-12);
  EXPECT_TRUE(should_break(box, {3.9, 3.9}));
  EXPECT_FALSE(should_break(box, {4.1, 3.9}));  // too small
  EXPECT_FALSE(should_break(box, {3.9, 4.1}));  // not elongated enough
  EXPECT_FALSE(should_break(box, {4.1, 4.1}));
  // Its halves (2 x 1 x 1) are below both.
  for (const HexCell& h : break_in_half(box)) EXPECT_FALSE(should_break(h, {3.9, 3.9}));
  // The default (size 0, ratio 4) lets the 4:1 box through; a 5:1 one breaks.
  EXPECT_FALSE(should_break(box));
  EXPECT_TRUE(should_break(rotated_box({5, 1, 1}, Eigen::Matrix3d::Identity(), Vec3::Zero())));
}

TEST(Break, ParallelepipedHalvesSumExactly) {
  // Planar faces: the halves' bounding volumes sum to the parent's to rounding.
  Eigen::Matrix3d a;
  a << 3.0, 0.7, -0.4, 0.2, 1.1, 0.3, 0.1, -0.2, 0.9;
  HexCell c = geometry::unit_cube();
  for (Vec3& p : c.corners) p = a * p + Vec3(0.5, -2, 1);
  const auto h = break_in_half(c);
  const double v = geometry::bounding_volume(c);
  EXPECT_NEAR(v, a.determinant(), 1e-12);
  EXPECT_NEAR(geometry::bounding_volume(h[0]), 0.5 * v, 1e-12);
  EXPECT_NEAR(geometry::bounding_volume(h[1]), 0.5 * v, 1e-12);
  EXPECT_TRUE(geometry::check_cell(h[0]).ok());
  EXPECT_TRUE(geometry::check_cell(h[1]).ok());
}

namespace {

// Volume of the trilinear solid: the integral of det(J) over [0,1]^3. det(J) has degree <= 2 in
// each parameter, so 3-point Gauss-Legendre per axis integrates it exactly.
double trilinear_volume(const HexCell& c) {
  const double g[3] = {0.5 - 0.5 * std::sqrt(0.6), 0.5, 0.5 + 0.5 * std::sqrt(0.6)};
  const double wt[3] = {5.0 / 18, 8.0 / 18, 5.0 / 18};
  const auto& x = c.corners;
  double v = 0;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) {
        const double u = g[i], s = g[j], w = g[k];
        const Vec3 du = (1 - s) * (1 - w) * (x[1] - x[0]) + s * (1 - w) * (x[2] - x[3]) +
                        (1 - s) * w * (x[5] - x[4]) + s * w * (x[6] - x[7]);
        const Vec3 dv = (1 - u) * (1 - w) * (x[3] - x[0]) + u * (1 - w) * (x[2] - x[1]) +
                        (1 - u) * w * (x[7] - x[4]) + u * w * (x[6] - x[5]);
        const Vec3 dw = (1 - u) * (1 - s) * (x[4] - x[0]) + u * (1 - s) * (x[5] - x[1]) +
                        u * s * (x[6] - x[2]) + (1 - u) * s * (x[7] - x[3]);
        v += wt[i] * wt[j] * wt[k] * du.dot(dv.cross(dw));
      }
  return v;
}

}  // namespace

TEST(Break, JitteredCellHalvesAreValidAndConserveVolume) {
  // The halves conserve the bounding volume to rounding even with non-planar faces, because
  //  (a) the control polyhedron's volume is the trilinear solid's volume (each face fanned
  //      around its centroid through its edge midpoints has the flux of the bilinear patch;
  //      checked here against exact Gauss quadrature), and
  //  (b) the halves are the parent's trilinear map restricted to the two half parameter boxes
  //      (edge midpoints are trilinear points), so their trilinear volumes add up exactly.
  // Hence a rounding-level tolerance: 1e-12 relative (observed ~1e-15).
  constexpr double kTolerance = 1e-12;
  double worst = 0;
  for (const geometry::CellKind kind :
       {geometry::CellKind::convex, geometry::CellKind::concave, geometry::CellKind::twisted}) {
    for (std::uint64_t seed = 1; seed <= 100; ++seed) {
      HexCell c = geometry::random_cell(kind, seed);
      // Stretch along u so the break direction is unambiguous and the cut crosses 4 faces.
      const Vec3 o = c.corners[0];
      const Vec3 e = (c.corners[1] - c.corners[0]).normalized();
      for (Vec3& p : c.corners) p += 2.0 * e * e.dot(p - o);
      ASSERT_TRUE(geometry::check_cell(c).ok()) << to_string(kind) << " " << seed;
      const double v = geometry::bounding_volume(c);
      EXPECT_NEAR(v, trilinear_volume(c), 1e-12 * v) << to_string(kind) << " " << seed;
      const auto h = break_in_half(c);
      EXPECT_TRUE(geometry::check_cell(h[0]).ok()) << to_string(kind) << " " << seed;
      EXPECT_TRUE(geometry::check_cell(h[1]).ok()) << to_string(kind) << " " << seed;
      const double rel =
          std::abs(geometry::bounding_volume(h[0]) + geometry::bounding_volume(h[1]) - v) / v;
      worst = std::max(worst, rel);
      EXPECT_LT(rel, kTolerance) << to_string(kind) << " " << seed;
    }
  }
  std::printf("worst relative volume defect of break: %.3g\n", worst);
}

namespace bubbles::flow {
namespace {

geometry::Obstacle ball(const Vec3& c, double r) {
  geometry::ShapeMesh m = geometry::icosphere(c, r, 3);
  return geometry::Obstacle("ball", std::move(m.positions), std::move(m.triangles));
}

HexCell cube_cell(double half) {
  HexCell c = geometry::unit_cube();
  for (Vec3& p : c.corners) p = (p - Vec3::Constant(0.5)) * (2 * half);
  return c;
}

void expect_clear_children(const SplitResult& r, const geometry::Obstacle& o) {
  for (int k = 0; k < r.children; ++k) {
    EXPECT_TRUE(geometry::check_cell(r.cells[k]).ok()) << "child " << k;
    EXPECT_FALSE(o.intersects_hex(r.cells[k].corners)) << "child " << k;
    for (const Vec3& p : r.cells[k].corners) EXPECT_FALSE(o.inside(p));
  }
}

TEST(Split, ABallInTheMiddleOfAFaceSplitsTheCellInTwoAroundIt) {
  // A ball of radius 0.3 sinks 0.2 into the +x face of the cube [-0.5, 0.5]^3; all corners are
  // outside it. The cut runs across y or z (not x, whose low part would lose the whole front).
  const HexCell cell = cube_cell(0.5);
  const geometry::Obstacle o = ball(Vec3(0.6, 0, 0), 0.3);
  ASSERT_TRUE(o.intersects_hex(cell.corners));
  const SplitResult r = split_at_obstacle(cell, o);
  ASSERT_EQ(r.children, 2);
  EXPECT_NE(r.direction, 0);
  expect_clear_children(r, o);
  // The ball takes 0.2 of the front; the tangent planes leave at least 60% of the volume
  // (measured: see docs/lifecycle.md) and never more than the parent.
  EXPECT_GT(r.volume_ratio, 0.6);
  EXPECT_LE(r.volume_ratio, 1.0);
  const double sum = geometry::bounding_volume(r.cells[0]) + geometry::bounding_volume(r.cells[1]);
  EXPECT_NEAR(sum / geometry::bounding_volume(cell), r.volume_ratio, 1e-12);
}

TEST(Split, AGrazingBallTrimsTheCellToOneChild) {
  // The ball dips 0.02 into the +x face between its control points (centred off the face's
  // centre and edge midpoints): a trim, which keeps nearly all of the volume.
  const HexCell cell = cube_cell(0.5);
  const geometry::Obstacle o = ball(Vec3(0.75, 0.25, 0.25), 0.27);
  ASSERT_TRUE(o.intersects_hex(cell.corners));
  const SplitResult r = split_at_obstacle(cell, o);
  ASSERT_EQ(r.children, 1);
  expect_clear_children(r, o);
  EXPECT_GT(r.volume_ratio, 0.85);
  EXPECT_LT(r.volume_ratio, 1.0);
}

TEST(Split, RandomBallsAroundRandomCellsGiveClearValidChildren) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int splits = 0, two = 0;
  double worst = 1;
  for (int trial = 0; trial < 60; ++trial) {
    const HexCell cell = geometry::random_cell(geometry::CellKind::convex, 100 + trial);
    Vec3 c = Vec3::Zero();
    for (const Vec3& p : cell.corners) c += p / 8;
    const double s = cell_size(cell);
    const geometry::Obstacle o = ball(c + 0.6 * s * Vec3(u(rng), u(rng), u(rng)), 0.25 * s);
    bool corner_inside = false;
    for (const Vec3& p : cell.corners) corner_inside = corner_inside || o.inside(p);
    if (corner_inside || !o.intersects_hex(cell.corners)) continue;
    const SplitResult r = split_at_obstacle(cell, o);
    ++splits;
    two += r.children == 2;
    expect_clear_children(r, o);
    if (r.children > 0) worst = std::min(worst, r.volume_ratio);
    EXPECT_LE(r.volume_ratio, 1.0 + 1e-12);
  }
  EXPECT_GT(splits, 20);
  EXPECT_GT(two, 0);
  // Stated in docs/lifecycle.md: every split or trim keeps at least 45% of the parent's volume
  // on these cells (measured worst 0.513).
  EXPECT_GT(worst, 0.45);
  std::printf("split: %d cases, %d in two, worst volume kept %.3f\n", splits, two, worst);
}

}  // namespace
}  // namespace bubbles::flow
