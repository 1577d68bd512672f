// IBLANK holes as walls (WallOptions::blanked_walls, flow/grid_walls.h): on a uniform grid whose
// points inside a cylindrical post are blanked, the faces between live cells and cells with a
// blanked corner make the wall mesh and the wall obstacle; a bubble whose corners pass either side
// of the hole splits at it instead of crossing it, and no corner and no surface vertex is ever in
// the hole. "In the hole" is decided by the grid itself: the point's cell has a blanked corner
// (Validity::blanked), which is exact for a uniform grid's cells.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <set>
#include <vector>

#include "flow/grid_field.h"
#include "flow/grid_walls.h"
#include "flow/multiblock_field.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "tests/support/simulation_helpers.h"

namespace bubbles::flow {
namespace {

constexpr double kRadius = 0.5, kH = 0.1;
constexpr int kNx = 51, kNy = 41, kNz = 3;  // x in [-2.5, 2.5], y in [-2, 2], z in [0, 1]
const Vec3 kOrigin(-2.5, -2.0, 0.0);
const Vec3 kSpacing(kH, kH, 0.5);

// Potential flow past a cylinder of kRadius along +x, its points inside the cylinder blanked
// (their vectors NaN: blanked data need not be finite). Open sides: only the hole is a wall.
std::unique_ptr<UniformGridField> make_holed_grid(bool blanked_walls = true) {
  std::vector<Vec3> vectors;
  std::vector<int> iblank;
  for (int k = 0; k < kNz; ++k)
    for (int j = 0; j < kNy; ++j)
      for (int i = 0; i < kNx; ++i) {
        const double x = kOrigin.x() + i * kH, y = kOrigin.y() + j * kH;
        const double r2 = x * x + y * y;
        if (r2 < kRadius * kRadius) {
          vectors.emplace_back(NAN, NAN, NAN);
          iblank.push_back(0);
          continue;
        }
        const double a2 = kRadius * kRadius;
        vectors.emplace_back(1 - a2 * (x * x - y * y) / (r2 * r2), -2 * a2 * x * y / (r2 * r2), 0);
        iblank.push_back(1);
      }
  WallOptions walls;
  walls.wall_speed_fraction = 0;
  walls.blanked_walls = blanked_walls;
  return std::make_unique<UniformGridField>(GridDims{kNx, kNy, kNz}, kOrigin, kSpacing,
                                            std::move(vectors), std::move(iblank), walls);
}
std::shared_ptr<UniformGridField> holed_grid(bool blanked_walls = true) {
  return make_holed_grid(blanked_walls);
}

bool in_hole(const VectorField& field, const Vec3& p) {
  Vec3 v;
  Validity valid;
  field.sample(&p, 1, &v, &valid);
  return valid == Validity::blanked;
}

using testing::box_between;
using testing::event_count;
using testing::serial_options;

TEST(HoleWalls, TheFacesBetweenLiveAndBlankedCellsAreTheWallMesh) {
  const auto field = holed_grid();
  // Count the hole faces independently: faces between a cell with a blanked corner and one
  // without, over every pair of neighbouring cells.
  auto blanked_cell = [&](int i, int j, int k) {
    for (int c = 0; c < 8; ++c) {
      const int ii = i + (c & 1), jj = j + ((c >> 1) & 1), kk = k + ((c >> 2) & 1);
      if (field->iblank()[static_cast<std::size_t>(ii + kNx * (jj + kNy * kk))] == 0) return true;
    }
    return false;
  };
  std::size_t expected = 0;
  for (int k = 0; k < kNz - 1; ++k)
    for (int j = 0; j < kNy - 1; ++j)
      for (int i = 0; i < kNx - 1; ++i) {
        if (i + 1 < kNx - 1) expected += blanked_cell(i, j, k) != blanked_cell(i + 1, j, k);
        if (j + 1 < kNy - 1) expected += blanked_cell(i, j, k) != blanked_cell(i, j + 1, k);
        if (k + 1 < kNz - 1) expected += blanked_cell(i, j, k) != blanked_cell(i, j, k + 1);
      }
  ASSERT_GT(expected, 40u);
  EXPECT_EQ(field->hole_face_count(), expected);
  EXPECT_NE(field->describe().find("IBLANK hole walls (" + std::to_string(expected) + " faces)"),
            std::string::npos)
      << field->describe();
  const WallMesh m = extract_wall_mesh(*field);
  ASSERT_EQ(m.triangles.size(), 2 * expected);
  ASSERT_EQ(m.hole_cells.size(), m.triangles.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& cell = m.hole_cells[t];
    ASSERT_GE(cell[0], 0);
    EXPECT_FALSE(blanked_cell(cell[0], cell[1], cell[2]));
    // The normal points into the live cell: its centre is in front of the triangle.
    const Vec3& a = m.positions[m.triangles[t][0]];
    const Vec3 n = (m.positions[m.triangles[t][1]] - a).cross(m.positions[m.triangles[t][2]] - a);
    const Vec3 centre =
        kOrigin + Vec3((cell[0] + 0.5) * kSpacing.x(), (cell[1] + 0.5) * kSpacing.y(),
                       (cell[2] + 0.5) * kSpacing.z());
    EXPECT_GT(n.dot(centre - a), 0) << "triangle " << t;
    // The face's centroid is on the hole's boundary: a little behind it is the hole.
    const Vec3 mid = (a + m.positions[m.triangles[t][1]] + m.positions[m.triangles[t][2]]) / 3.0;
    EXPECT_TRUE(in_hole(*field, mid - 1e-6 * n.normalized())) << "triangle " << t;
    EXPECT_FALSE(in_hole(*field, mid + 1e-6 * n.normalized())) << "triangle " << t;
  }
  const auto walls = wall_obstacle(*field);
  ASSERT_TRUE(walls);
  EXPECT_TRUE(walls->inside(Vec3(0, 0, 0.5)));
  EXPECT_FALSE(walls->inside(Vec3(-1.5, 0, 0.5)));
  // Off: no hole walls, so no walls at all on this grid.
  EXPECT_EQ(holed_grid(false)->hole_face_count(), 0u);
  EXPECT_TRUE(extract_wall_mesh(*holed_grid(false)).triangles.empty());
  EXPECT_FALSE(wall_obstacle(*holed_grid(false)));
}

TEST(HoleWalls, ABubbleAcrossTheHoleSplitsAndNothingEntersIt) {
  const auto field = holed_grid();
  Simulation sim(field, serial_options());
  ASSERT_EQ(sim.obstacles().size(), 1u);
  const auto& walls = *sim.obstacles()[0];
  sim.add_seed(box_between(Vec3(-1.6, -0.3, 0.2), Vec3(-1.0, 0.3, 0.8)), "across");
  geometry::SurfaceOptions so;
  so.depth = 1;
  std::vector<geometry::Surface> surfaces;
  std::size_t checked = 0;
  for (int step = 0; step < 200 && !sim.alive().empty(); ++step) {
    sim.step();
    sim.build_surfaces(so, surfaces);
    for (std::size_t a = 0; a < sim.alive().size(); ++a) {
      const Bubble& b = sim.bubbles()[sim.alive()[a]];
      for (const Vec3& p : b.cell.corners) ASSERT_FALSE(in_hole(*field, p)) << "step " << step;
      ASSERT_FALSE(walls.intersects_hex(b.cell.corners)) << "bubble " << b.id << " step " << step;
      for (const Vec3& p : surfaces[a].positions) {
        ASSERT_FALSE(in_hole(*field, p)) << "bubble " << b.id << " step " << step;
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 10000u);
  // Measured: 56 splits (the first into two children, one each side; then trims along the
  // hole's staircase of cell faces), 47 erosions, 60 bubbles.
  bool two = false;
  for (const Event& e : sim.events())
    two = two || (e.kind == EventKind::split && e.children[1] >= 0);
  EXPECT_TRUE(two) << event_count(sim, EventKind::split) << " splits, "
                   << event_count(sim, EventKind::erode) << " erosions";
}

TEST(HoleWalls, WithoutThemTheSameBubbleCrossesTheHole) {
  SimulationOptions o = serial_options();
  Simulation sim(holed_grid(false), o);
  EXPECT_TRUE(sim.obstacles().empty());
  sim.add_seed(box_between(Vec3(-1.6, -0.3, 0.2), Vec3(-1.0, 0.3, 0.8)), "across");
  const auto walls = wall_obstacle(*holed_grid());
  bool crossed = false;
  for (int step = 0; step < 200 && !sim.alive().empty() && !crossed; ++step) {
    sim.step();
    for (std::int64_t id : sim.alive())
      crossed = crossed || walls->intersects_hex(sim.bubbles()[id].cell.corners);
  }
  EXPECT_TRUE(crossed);
  EXPECT_EQ(event_count(sim, EventKind::split), 0);
}

TEST(HoleWalls, AHoleAnotherBlockCoversIsNotAWall) {
  // Two blocks: the holed grid, and a live grid over the hole (an overset patch). The patch's
  // data covers the hole's cells, so no hole face is a wall there.
  WallOptions open;
  open.wall_speed_fraction = 0;
  auto patch = [&](double x0, int nx) {
    const int ny = 11;
    std::vector<Vec3> v(static_cast<std::size_t>(nx * ny * kNz), Vec3(1, 0, 0));
    return std::make_unique<UniformGridField>(GridDims{nx, ny, kNz}, Vec3(x0, -1.0, 0.0),
                                              Vec3(0.2, 0.2, 0.5), std::move(v), std::vector<int>{},
                                              open);
  };
  std::vector<std::unique_ptr<GridField>> both;
  both.push_back(make_holed_grid());
  both.push_back(patch(-1.0, 11));
  EXPECT_TRUE(extract_wall_mesh(MultiBlockField(std::move(both))).triangles.empty());
  // A patch over the hole's half x > 0 only leaves the faces of the other half walls.
  std::vector<std::unique_ptr<GridField>> half;
  half.push_back(make_holed_grid());
  half.push_back(patch(0.0, 6));
  const WallMesh m = extract_wall_mesh(MultiBlockField(std::move(half)));
  ASSERT_FALSE(m.triangles.empty());
  EXPECT_LT(m.triangles.size(), extract_wall_mesh(*holed_grid()).triangles.size());
  for (const geometry::Tri& t : m.triangles) {
    const Vec3 mid = (m.positions[t[0]] + m.positions[t[1]] + m.positions[t[2]]) / 3.0;
    EXPECT_LE(mid.x(), 0.05 + 1e-12);
  }
}

}  // namespace
}  // namespace bubbles::flow
