// Open walls (ObstacleSurface::wall): the side rule at faces (exact), at edges and vertices
// between triangles (pseudo-normals, also in a valley) and past the rim (never behind), the
// dropped triangles without area, and intersects_hex for cells across, in front of and behind a
// wall and around a small wall patch.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"

namespace bubbles::geometry {
namespace {

struct Soup {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
};

// An n x n grid of quads over [x0, x0 + size] x [y0, y0 + size] at height z, two triangles a
// quad, counter-clockwise seen from above (the fluid is at z above).
Soup plate(int n, double size, double z = 0, double x0 = 0, double y0 = 0) {
  Soup s;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) s.positions.emplace_back(x0 + size * i / n, y0 + size * j / n, z);
  auto at = [n](int i, int j) { return i + (n + 1) * j; };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      s.triangles.push_back({at(i, j), at(i + 1, j), at(i + 1, j + 1)});
      s.triangles.push_back({at(i, j), at(i + 1, j + 1), at(i, j + 1)});
    }
  return s;
}

Obstacle wall(const std::string& name, Soup s) {
  ObstacleOptions o;
  o.surface = ObstacleSurface::wall;
  return Obstacle(name, std::move(s.positions), std::move(s.triangles), o);
}

std::array<Vec3, 8> cube_cell(const Vec3& lo, const Vec3& hi) {
  std::array<Vec3, 8> c;
  const HexCell unit = unit_cube();
  for (int i = 0; i < 8; ++i) c[i] = lo + unit.corners[i].cwiseProduct(hi - lo);
  return c;
}

TEST(ObstacleWall, BehindAPlateIsInsideExactlyAndPastItsRimIsNot) {
  Soup s = plate(4, 2.0);
  // Two triangles without area, which a wall drops: a repeated vertex and a collinear one.
  s.triangles.push_back({0, 0, 1});
  s.triangles.push_back({0, 1, 2});
  const Obstacle w = wall("plate", s);
  EXPECT_TRUE(w.is_wall());
  EXPECT_EQ(w.volume(), 0.0);
  EXPECT_EQ(w.triangles().size(), 32u);
  EXPECT_TRUE(w.inside(Vec3(1.3, 0.7, -0.1)));
  EXPECT_FALSE(w.inside(Vec3(1.3, 0.7, 0.1)));
  EXPECT_TRUE(w.inside(Vec3(1.3, 0.7, 0.0)));  // on the surface counts as inside
  // Exact at a face: the smallest offsets either side.
  EXPECT_TRUE(w.inside(Vec3(1.3, 0.7, -1e-300)));
  EXPECT_FALSE(w.inside(Vec3(1.3, 0.7, 1e-300)));
  // Under an inner vertex and an inner edge (pseudo-normals).
  EXPECT_TRUE(w.inside(Vec3(1.0, 1.0, -0.2)));
  EXPECT_TRUE(w.inside(Vec3(1.0, 0.3, -0.2)));
  EXPECT_FALSE(w.inside(Vec3(1.0, 1.0, 0.2)));
  // Past the rim, below the plate's plane: beside the wall, not behind it.
  EXPECT_FALSE(w.inside(Vec3(2.5, 1.0, -0.1)));
  EXPECT_FALSE(w.inside(Vec3(2.5, 2.5, -0.1)));
  EXPECT_FALSE(w.inside(Vec3(-0.5, 1.0, -3.0)));
  EXPECT_NEAR(w.signed_distance(Vec3(1.3, 0.7, -0.25)), -0.25, 1e-15);
  EXPECT_NEAR(w.signed_distance(Vec3(1.3, 0.7, 0.25)), 0.25, 1e-15);
  const ClosestPoint c = w.closest(Vec3(1.3, 0.7, 0.25));
  EXPECT_NEAR((c.normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);
}

TEST(ObstacleWall, AValleyOfTwoWallsHasItsBacksideInside) {
  // The plate z = 0 for x in [0, 1] and the wall x = 1 for z in [0, 1], sharing the edge x = 1,
  // z = 0; the fluid is above the plate and before the wall (x < 1, z > 0).
  Soup s;
  s.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {1, 0, 1}, {1, 1, 1}};
  s.triangles = {{0, 1, 2}, {0, 2, 3}, {1, 5, 2}, {1, 4, 5}};
  const Obstacle w = wall("valley", s);
  EXPECT_FALSE(w.inside(Vec3(0.9, 0.5, 0.1)));
  EXPECT_TRUE(w.inside(Vec3(1.1, 0.5, -0.1)));  // closest: the valley edge
  EXPECT_TRUE(w.inside(Vec3(0.5, 0.5, -0.1)));
  EXPECT_TRUE(w.inside(Vec3(1.1, 0.5, 0.5)));
  EXPECT_FALSE(w.inside(Vec3(0.5, 0.5, 0.5)));
}

TEST(ObstacleWall, CellsMeetAWallWhenTheyCrossItOrHoldAPatch) {
  const Obstacle w = wall("plate", plate(4, 2.0));
  EXPECT_TRUE(w.intersects_hex(cube_cell(Vec3(0.5, 0.5, -0.1), Vec3(0.8, 0.8, 0.1))));
  EXPECT_TRUE(w.intersects_hex(cube_cell(Vec3(0.5, 0.5, 0.0), Vec3(0.8, 0.8, 0.1))));  // touch
  EXPECT_FALSE(w.intersects_hex(cube_cell(Vec3(0.5, 0.5, 0.01), Vec3(0.8, 0.8, 0.1))));
  // Wholly behind: no surface meets, and a wall has no inside to hold the cell.
  EXPECT_FALSE(w.intersects_hex(cube_cell(Vec3(0.5, 0.5, -0.3), Vec3(0.8, 0.8, -0.1))));
  // Past the rim.
  EXPECT_FALSE(w.intersects_hex(cube_cell(Vec3(2.1, 0.5, -0.1), Vec3(2.4, 0.8, 0.1))));
  // A small patch wholly inside a large cell.
  const Obstacle patch = wall("patch", plate(1, 0.1, 0.5, 0.45, 0.45));
  EXPECT_TRUE(patch.intersects_hex(cube_cell(Vec3(0, 0, 0), Vec3(1, 1, 1))));
  EXPECT_FALSE(patch.intersects_hex(cube_cell(Vec3(0, 0, 0), Vec3(1, 1, 0.4))));
}

TEST(ObstacleWall, AWallWithoutAnAreaOrWithABadIndexThrowsNamingIt) {
  Soup flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}, {0, 0, 1}};
  EXPECT_THAT([&] { wall("line", flat); },
              ::testing::ThrowsMessage<InvalidInput>(
                  ::testing::HasSubstr("obstacle 'line': no triangle of the wall has an area")));
  Soup bad = plate(1, 1.0);
  bad.triangles.push_back({0, 1, 9});
  EXPECT_THAT([&] { wall("bad", bad); },
              ::testing::ThrowsMessage<InvalidInput>(::testing::HasSubstr(
                  "obstacle 'bad': triangle 2 has vertex index 9 out of range (4 vertices)")));
}

}  // namespace
}  // namespace bubbles::geometry
