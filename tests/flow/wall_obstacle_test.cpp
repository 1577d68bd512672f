// Grids' walls as obstacles (flow/grid_walls.h wall_obstacle, SimulationOptions::wall_obstacles):
// on a procedural O-grid around a cylindrical post, a bubble whose corners pass either side of
// the post splits at its wall instead of crossing it, and at every step no corner and no surface
// vertex of any bubble is inside the post. The post's wall is the grid's i- side, a polygon of
// chords (the grid's own cells are bounded by them), tested exactly in 2-D.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "flow/grid_field.h"
#include "flow/grid_walls.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "tests/support/simulation_helpers.h"

namespace bubbles::flow {
namespace {

constexpr double kRadius = 0.5;
constexpr int kRadial = 25, kAround = 97, kHeight = 3;  // points; the j seam repeats j = 0

double angle(int j) {
  return 2 * M_PI * j / (kAround - 1);
}

// Potential flow past a cylinder of kRadius in a unit stream along +x (slip at the wall, so only
// the side rule makes the post a wall), on an O-grid: i radial from the post to 5 radii, j
// around, k along the axis. `suction` adds a sink at the axis, radial speed -suction at the
// wall, which carries corners into it.
std::shared_ptr<CurvilinearGridField> post_grid(bool wall = true, double suction = 0) {
  std::vector<Vec3> points, vectors;
  for (int k = 0; k < kHeight; ++k)
    for (int j = 0; j < kAround; ++j)
      for (int i = 0; i < kRadial; ++i) {
        const double r = kRadius * std::pow(5.0, double(i) / (kRadial - 1));
        const double t = j == kAround - 1 ? 0 : angle(j);  // the seam's points are identical
        points.emplace_back(r * std::cos(t), r * std::sin(t), double(k) / (kHeight - 1));
        const double q = kRadius * kRadius / (r * r);
        const double ur = (1 - q) * std::cos(t) - suction * kRadius / r;
        const double ut = -(1 + q) * std::sin(t);
        vectors.emplace_back(ur * std::cos(t) - ut * std::sin(t),
                             ur * std::sin(t) + ut * std::cos(t), 0);
      }
  WallOptions walls;
  walls.wall_speed_fraction = 0;
  walls.wall_sides[static_cast<std::size_t>(GridSide::i_min)] = wall;
  return std::make_shared<CurvilinearGridField>(GridDims{kRadial, kAround, kHeight},
                                                std::move(points), std::move(vectors),
                                                std::vector<int>{}, walls);
}

// Exactly inside or on the post's chord polygon (convex, counter-clockwise): no edge has the
// point strictly on its outer side.
bool in_post(const Vec3& p) {
  for (int j = 0; j + 1 < kAround; ++j) {
    const double ax = kRadius * std::cos(angle(j)), ay = kRadius * std::sin(angle(j));
    const double bx = kRadius * std::cos(angle(j + 1)), by = kRadius * std::sin(angle(j + 1));
    if ((bx - ax) * (p.y() - ay) - (by - ay) * (p.x() - ax) < 0) return false;
  }
  return true;
}

using testing::box_between;
using testing::event_count;
using testing::serial_options;

TEST(WallObstacle, IsTheGridsWallFacesWeldedAcrossTheSeam) {
  const auto field = post_grid();
  const auto walls = wall_obstacle(*field);
  ASSERT_TRUE(walls);
  EXPECT_TRUE(walls->is_wall());
  EXPECT_EQ(walls->name(), "walls");
  // 96 faces around x 2 along the axis, two triangles each; the seam's 3 points welded.
  EXPECT_EQ(walls->triangles().size(), std::size_t(2 * (kAround - 1) * (kHeight - 1)));
  EXPECT_EQ(walls->positions().size(), std::size_t((kAround - 1) * kHeight));
  // Behind the wall is inside the post; in front is the fluid, also across the seam (x > 0, y = 0).
  EXPECT_TRUE(walls->inside(Vec3(0.2, 0.0, 0.5)));
  EXPECT_TRUE(walls->inside(Vec3(0.49, 1e-9, 0.5)));
  EXPECT_FALSE(walls->inside(Vec3(0.51, 0.0, 0.5)));
  EXPECT_FALSE(walls->inside(Vec3(-0.7, 0.1, 0.5)));
  // Beside the wall's rim (past the grid's ends along the axis) is not behind it.
  EXPECT_FALSE(walls->inside(Vec3(0.2, 0.0, 1.5)));
  EXPECT_FALSE(wall_obstacle(*post_grid(false)));
  Simulation sim(field);
  ASSERT_EQ(sim.obstacles().size(), 1u);
  EXPECT_EQ(sim.obstacles()[0], sim.obstacles()[0]);
  EXPECT_TRUE(sim.obstacles()[0]->is_wall());
  SimulationOptions off;
  off.wall_obstacles = false;
  EXPECT_TRUE(Simulation(field, off).obstacles().empty());
}

// Runs the simulation up to `steps`, asserting at every step that no corner and no surface
// vertex of a live bubble is in the post and that no live cell meets its wall; returns the
// surface vertices checked.
std::size_t run_clear_of_the_post(Simulation& sim, int steps) {
  const auto& walls = *sim.obstacles()[0];
  geometry::SurfaceOptions so;
  so.depth = 1;
  std::vector<geometry::Surface> surfaces;
  std::size_t checked = 0;
  for (int step = 0; step < steps && !sim.alive().empty(); ++step) {
    sim.step();
    sim.build_surfaces(so, surfaces);
    for (std::size_t a = 0; a < sim.alive().size(); ++a) {
      const Bubble& b = sim.bubbles()[sim.alive()[a]];
      for (const Vec3& p : b.cell.corners) EXPECT_FALSE(in_post(p)) << "step " << step;
      EXPECT_FALSE(walls.intersects_hex(b.cell.corners)) << "bubble " << b.id << " step " << step;
      for (const Vec3& p : surfaces[a].positions) {
        EXPECT_FALSE(in_post(p)) << "bubble " << b.id << " step " << step;
        ++checked;
      }
      if (::testing::Test::HasFailure()) return checked;
    }
  }
  return checked;
}

TEST(WallObstacle, ABubbleAcrossThePostSplitsAndNothingEntersIt) {
  Simulation sim(post_grid(), serial_options());
  // Upstream, straddling the stagnation line: its corners go round either side of the post.
  sim.add_seed(box_between(Vec3(-1.6, -0.3, 0.2), Vec3(-1.0, 0.3, 0.8)), "across");
  EXPECT_GT(run_clear_of_the_post(sim, 200), 10000u);
  // Measured: 19 splits (the first into two children, one each side; then trims as the halves
  // slide round the post), 21 bubbles.
  EXPECT_GE(event_count(sim, EventKind::split), 1);
  bool two = false;
  for (const Event& e : sim.events())
    two = two || (e.kind == EventKind::split && e.children[1] >= 0);
  EXPECT_TRUE(two);
}

TEST(WallObstacle, CornersCarriedIntoTheWallErodeAndNothingEntersIt) {
  Simulation sim(post_grid(true, 0.4), serial_options());
  sim.add_seed(box_between(Vec3(-1.3, 0.1, 0.2), Vec3(-0.8, 0.6, 0.8)), "sucked");
  EXPECT_GT(run_clear_of_the_post(sim, 150), 1000u);
  EXPECT_GE(event_count(sim, EventKind::erode), 1);
}

TEST(WallObstacle, WithoutItTheSameBubbleCrossesThePostAsABar) {
  // The behaviour walls as obstacles fix: all corners valid, the cell across the post.
  const auto field = post_grid();
  SimulationOptions o = serial_options();
  o.wall_obstacles = false;
  Simulation sim(field, o);
  sim.add_seed(box_between(Vec3(-1.6, -0.3, 0.2), Vec3(-1.0, 0.3, 0.8)), "across");
  const auto walls = wall_obstacle(*field);
  bool crossed = false;
  for (int step = 0; step < 200 && !sim.alive().empty() && !crossed; ++step) {
    sim.step();
    for (std::int64_t id : sim.alive())
      crossed = crossed || walls->intersects_hex(sim.bubbles()[id].cell.corners);
  }
  EXPECT_TRUE(crossed);
  EXPECT_EQ(event_count(sim, EventKind::split), 0);
}

}  // namespace
}  // namespace bubbles::flow
