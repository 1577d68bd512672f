// Walls implied by gridded data (flow/grid_walls, WallOptions of flow/grid_field): boundary faces
// at rest are walls, a point that left the grid through one is inside_obstacle and through an
// open boundary outside_domain, with and without hints, on all three grids; the explicit list,
// the per-face rule, blanked faces and the threshold; the wall mesh's faces, orientation and
// area.
#include "flow/grid_walls.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "geometry/exceptions.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

// A smooth one-to-one warp of [0, 1]^3, so that the cells are non-affine hexahedra.
Vec3 warp(double x, double y, double z) {
  return Vec3(x + 0.06 * std::sin(3 * y + 1) * std::cos(2 * z), y + 0.07 * std::sin(2 * x + 2 * z),
              z + 0.05 * std::sin(3 * x) * std::sin(2 * y + 0.5));
}

// A warped n^3-cell grid whose velocity at point (i, j, k) is `speed(i, j, k)` times a fixed
// direction (the direction does not matter to the wall rule).
template <class Speed>
CurvilinearGridField warped(int n, Speed speed, const WallOptions& walls = {},
                            std::vector<int> iblank = {}) {
  std::vector<Vec3> points, vectors;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        points.push_back(warp(double(i) / n, double(j) / n, double(k) / n));
        vectors.push_back(speed(i, j, k) * Vec3(0.6, 0.0, 0.8));
      }
  return CurvilinearGridField({n + 1, n + 1, n + 1}, std::move(points), std::move(vectors),
                              std::move(iblank), walls);
}

// No-slip on k = 0 (the plate): speed grows with the distance from it, 1 far from it.
double plate_speed(int, int, int k) {
  return std::min(1.0, 0.4 * k);
}

Validity sample_one(const VectorField& f, const Vec3& p, std::int64_t* hint = nullptr) {
  Vec3 v = Vec3::Ones();
  Validity s;
  f.sample(&p, 1, &v, &s, hint);
  if (s != Validity::valid) {
    EXPECT_EQ(v, Vec3::Zero());
  }
  return s;
}

std::size_t total_walls(const GridField& f) {
  std::size_t n = 0;
  for (int s = 0; s < 6; ++s) n += f.wall_face_count(static_cast<GridSide>(s));
  return n;
}

TEST(GridWalls, RestingBoundaryIsAWallOthersAreOpen) {
  const int n = 6;
  const auto f = warped(n, plate_speed);
  EXPECT_TRUE(f.has_walls());
  EXPECT_DOUBLE_EQ(f.max_speed(), 1.0);
  EXPECT_EQ(f.wall_face_count(GridSide::k_min), std::size_t(n * n));
  EXPECT_EQ(total_walls(f), std::size_t(n * n));
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) {
      EXPECT_TRUE(f.is_wall({GridSide::k_min, {u, v}}));
      EXPECT_FALSE(f.is_wall({GridSide::k_max, {u, v}}));
    }
  EXPECT_FALSE(f.is_wall({GridSide::k_min, {n, 0}}));  // out of range
  EXPECT_NE(f.describe().find("walls on k- (36 of 36 faces)"), std::string::npos) << f.describe();
}

// Points just beyond each boundary face, found by extrapolating the boundary cell's trilinear
// map: beyond k- (the plate) they are inside_obstacle, beyond the other five sides
// outside_domain; from the cell's hint (the walk's exit) and without one (the nearest face).
TEST(GridWalls, PointsBeyondAWallAreInsideObstacle) {
  const int n = 6;
  const auto f = warped(n, plate_speed);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u01(0.05, 0.95), out(0.05, 0.6);
  int checked = 0;
  for (int side = 0; side < 6; ++side) {
    const int axis = side / 2;
    const bool hi = side % 2;
    for (int trial = 0; trial < 40; ++trial) {
      std::array<int, 3> cell{int(rng() % n), int(rng() % n), int(rng() % n)};
      cell[static_cast<std::size_t>(axis)] = hi ? n - 1 : 0;
      Vec3 uvw(u01(rng), u01(rng), u01(rng));
      uvw[axis] = hi ? 1 + out(rng) : -out(rng);
      const Vec3 p = geometry::trilinear(f.corners(cell), uvw);
      const Validity expected = side == static_cast<int>(GridSide::k_min)
                                    ? Validity::inside_obstacle
                                    : Validity::outside_domain;
      std::int64_t hint = f.cell_index(cell);
      EXPECT_EQ(sample_one(f, p, &hint), expected) << side << " " << p.transpose();
      EXPECT_EQ(hint, f.cell_index(cell));  // kept for a point that failed location
      EXPECT_EQ(sample_one(f, p), expected) << side << " " << p.transpose();
      BoundaryFace face;
      ASSERT_TRUE(f.exit_face(p, f.cell_index(cell), face));
      EXPECT_EQ(face.side, static_cast<GridSide>(side));
      ASSERT_TRUE(f.nearest_boundary_face(p, face));
      EXPECT_EQ(face.side, static_cast<GridSide>(side));
      ++checked;
    }
  }
  EXPECT_EQ(checked, 240);
  // Inside stays valid, NaN stays outside_domain.
  EXPECT_EQ(sample_one(f, warp(0.5, 0.5, 0.01)), Validity::valid);
  EXPECT_EQ(sample_one(f, Vec3::Constant(NAN)), Validity::outside_domain);
  // Far below the plate, and from a far hint.
  std::int64_t far = f.cell_index({n - 1, n - 1, n - 1});
  EXPECT_EQ(sample_one(f, Vec3(0.5, 0.5, -3), &far), Validity::inside_obstacle);
  EXPECT_EQ(sample_one(f, Vec3(0.5, 0.5, 4)), Validity::outside_domain);
}

// A point beyond both the plate (k-) and the i+ side, nearer to the plate's plane than to the
// i+ plane's: the face whose outward normal points most toward it wins the distance tie.
TEST(GridWalls, BeyondAnEdgeTheMoreFacingSideWins) {
  const auto f = warped(4, plate_speed);
  const Vec3 edge = warp(1, 0.5, 0);  // on the edge between i+ and k-
  EXPECT_EQ(sample_one(f, edge + Vec3(0.02, 0, -0.3)), Validity::inside_obstacle);
  EXPECT_EQ(sample_one(f, edge + Vec3(0.3, 0, -0.02)), Validity::outside_domain);
}

TEST(GridWalls, ExplicitSidesAndRuleOff) {
  WallOptions o;
  o.wall_speed_fraction = 0;  // the speed rule off: the plate is open
  o.wall_sides[static_cast<std::size_t>(GridSide::i_max)] = true;
  const int n = 4;
  const auto f = warped(n, plate_speed, o);
  EXPECT_EQ(f.wall_face_count(GridSide::i_max), std::size_t(n * n));
  EXPECT_EQ(total_walls(f), std::size_t(n * n));
  EXPECT_EQ(sample_one(f, warp(1.2, 0.5, 0.5)), Validity::inside_obstacle);
  EXPECT_EQ(sample_one(f, warp(0.5, 0.5, -0.2)), Validity::outside_domain);
  // Both rules together.
  o.wall_speed_fraction = 1e-3;
  const auto g = warped(n, plate_speed, o);
  EXPECT_EQ(total_walls(g), std::size_t(2 * n * n));
  EXPECT_EQ(sample_one(g, warp(0.5, 0.5, -0.2)), Validity::inside_obstacle);
}

// The rule is per face and needs all 4 points slow: at rest only for i <= 2 on the plate, the
// faces u = 0, 1 are walls and u = 2 (points i = 2, 3) is not.
TEST(GridWalls, PerFaceRuleNeedsAllFourPointsSlow) {
  const int n = 5;
  const auto f = warped(n, [](int i, int, int k) { return k == 0 && i <= 2 ? 0.0 : 1.0; });
  EXPECT_EQ(total_walls(f), std::size_t(2 * n));
  for (int v = 0; v < n; ++v)
    for (int u = 0; u < n; ++u) EXPECT_EQ(f.is_wall({GridSide::k_min, {u, v}}), u < 2) << u;
  EXPECT_EQ(sample_one(f, warp(0.2, 0.5, -0.1)), Validity::inside_obstacle);
  EXPECT_EQ(sample_one(f, warp(0.8, 0.5, -0.1)), Validity::outside_domain);
}

TEST(GridWalls, ThresholdIsAFractionOfTheMaximumSpeed) {
  // Plate points at 0.5e-3 and 2e-3 of the top speed 10 (at k = n): below / above 1e-3.
  for (double slow : {0.5e-3, 2e-3}) {
    const auto f = warped(3, [slow](int, int, int k) {
      return k == 0 ? slow * 10 : k == 3 ? 10 : 1;
    });
    EXPECT_DOUBLE_EQ(f.max_speed(), 10);
    EXPECT_EQ(f.wall_face_count(GridSide::k_min), slow < 1e-3 ? 9u : 0u) << slow;
  }
  // At rest everywhere: nothing to compare with, no walls.
  const auto still = warped(3, [](int, int, int) { return 0.0; });
  EXPECT_FALSE(still.has_walls());
  EXPECT_EQ(still.describe().find("walls"), std::string::npos);
  WallOptions bad;
  bad.wall_speed_fraction = NAN;
  EXPECT_THROW(warped(3, plate_speed, bad), InvalidInput);
}

TEST(GridWalls, FaceWithABlankedPointIsNotAWall) {
  const int n = 3;
  std::vector<int> iblank((n + 1) * (n + 1) * (n + 1), 1);
  iblank[0] = 0;  // point (0, 0, 0): only face (0, 0) of k- (and faces of i-, j-) touch it
  const auto f = warped(n, plate_speed, {}, iblank);
  EXPECT_EQ(f.wall_face_count(GridSide::k_min), std::size_t(n * n - 1));
  EXPECT_FALSE(f.is_wall({GridSide::k_min, {0, 0}}));
  EXPECT_TRUE(f.is_wall({GridSide::k_min, {1, 0}}));
}

// Uniform (with a flipped axis) and rectilinear grids: at rest on j+ ; beyond j+ is inside an
// obstacle, beyond j- or a corner farther along x is not.
TEST(GridWalls, UniformAndRectilinearGrids) {
  const GridDims d{5, 4, 3};
  const Vec3 origin(1, 2, 3), spacing(0.5, -0.25, 1);  // j+ is at y = 2 - 0.75 = 1.25
  std::vector<Vec3> v;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) v.push_back(j == d[1] - 1 ? Vec3::Zero() : Vec3(1, 2, 0));
  const UniformGridField u(d, origin, spacing, v);
  const RectilinearGridField r({1, 1.5, 2, 2.5, 3}, {1.25, 1.5, 1.75, 2}, {3, 4, 5}, [&] {
    // The same field with y increasing: j- is now at rest.
    std::vector<Vec3> w;
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) w.push_back(j == 0 ? Vec3::Zero() : Vec3(1, 2, 0));
    return w;
  }());
  EXPECT_EQ(u.wall_face_count(GridSide::j_max), 8u);
  EXPECT_EQ(total_walls(u), 8u);
  EXPECT_EQ(r.wall_face_count(GridSide::j_min), 8u);
  EXPECT_EQ(total_walls(r), 8u);
  for (const GridField* f :
       {static_cast<const GridField*>(&u), static_cast<const GridField*>(&r)}) {
    EXPECT_EQ(sample_one(*f, Vec3(2, 1.2, 4)), Validity::inside_obstacle) << f->describe();
    EXPECT_EQ(sample_one(*f, Vec3(2, 2.1, 4)), Validity::outside_domain) << f->describe();
    EXPECT_EQ(sample_one(*f, Vec3(2, 1.6, 2.5)), Validity::outside_domain) << f->describe();
    EXPECT_EQ(sample_one(*f, Vec3(3.3, 1.2, 4)), Validity::outside_domain);    // farther along x
    EXPECT_EQ(sample_one(*f, Vec3(3.02, 1.0, 4)), Validity::inside_obstacle);  // farther along y
    EXPECT_EQ(sample_one(*f, Vec3(2, 1.5, 4)), Validity::valid);
    EXPECT_EQ(sample_one(*f, Vec3::Constant(NAN)), Validity::outside_domain);
    BoundaryFace face;
    ASSERT_TRUE(f->exit_face(Vec3(2.6, 1.2, 4.5), -1, face));
    EXPECT_EQ(face.cell, (std::array<int, 2>{3, 1}));  // cell i = 3 (x in [2.5, 3]), k = 1
  }
}

// The wall mesh of the plate: 2 triangles per face on the grid points of k = 0, normals into the
// grid, and (on an affine grid) exactly the plate's area.
TEST(GridWalls, WallMeshOfThePlate) {
  const int n = 5;
  const auto f = warped(n, plate_speed);
  const WallMesh m = extract_wall_mesh(f);
  ASSERT_EQ(m.triangles.size(), std::size_t(2 * n * n));
  EXPECT_EQ(m.positions.size(), std::size_t((n + 1) * (n + 1)));
  ASSERT_EQ(m.faces.size(), m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    EXPECT_EQ(m.faces[t].side, GridSide::k_min);
    EXPECT_EQ(m.blocks[t], 0);
    const auto& tri = m.triangles[t];
    const Vec3 a = m.positions[std::size_t(tri[0])], b = m.positions[std::size_t(tri[1])],
               c = m.positions[std::size_t(tri[2])];
    // Into the grid: toward the centre of the boundary cell above the face.
    const auto& fc = m.faces[t].cell;
    const Vec3 inside = geometry::trilinear(f.corners({fc[0], fc[1], 0}), Vec3::Constant(0.5));
    EXPECT_GT((b - a).cross(c - a).dot(inside - (a + b + c) / 3), 0) << t;
  }
  for (const Vec3& p : m.positions) {
    // Every vertex is a k = 0 grid point: z is warp's z at z = 0.
    bool found = false;
    for (int j = 0; j <= n && !found; ++j)
      for (int i = 0; i <= n && !found; ++i) found = (p - f.grid_point({i, j, 0})).norm() == 0;
    EXPECT_TRUE(found) << p.transpose();
  }
  // Uniform grid at rest on k+ (z = 3 + 2 * 1): area 2 x 0.75 exactly.
  const GridDims d{5, 4, 3};
  std::vector<Vec3> v;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) v.push_back(k == 2 ? Vec3::Zero() : Vec3(1, 0, 0));
  const UniformGridField u(d, Vec3(1, 2, 3), Vec3(0.5, 0.25, 1), v);
  const WallMesh um = extract_wall_mesh(u);
  ASSERT_EQ(um.triangles.size(), 24u);
  double area = 0;
  for (const auto& tri : um.triangles) {
    const Vec3 a = um.positions[std::size_t(tri[0])], b = um.positions[std::size_t(tri[1])],
               c = um.positions[std::size_t(tri[2])];
    const Vec3 nrm = (b - a).cross(c - a);
    EXPECT_LT(nrm.z(), 0);  // into the grid: down from the top
    area += 0.5 * nrm.norm();
    EXPECT_EQ(a.z(), 5);
  }
  EXPECT_NEAR(area, 1.5, 1e-14);
  EXPECT_TRUE(extract_wall_mesh(warped(3, [](int, int, int) { return 1.0; })).triangles.empty());
}

}  // namespace
