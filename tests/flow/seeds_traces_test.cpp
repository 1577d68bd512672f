// Seeds (flow/seeds), traces (flow/traces) and colour scalars (flow/scalars): box volumes and
// orientation under random rotations, rakes, grid-cell seeds, seed errors that name the seed and
// corner, ribbons and tubes built exactly from the corners with consistent outward orientation.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>
#include <utility>
#include <vector>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/scalars.h"
#include "flow/seeds.h"
#include "flow/traces.h"
#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/obstacle.h"
#include "geometry/obstacle_shapes.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

Eigen::Matrix3d random_rotation(std::mt19937_64& rng) {
  std::normal_distribution<double> g;
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  return q.normalized().toRotationMatrix();
}

// Expects `fn` to throw InvalidInput whose message contains every one of `parts`.
template <class Fn>
void expect_error(Fn&& fn, const std::vector<std::string>& parts) {
  try {
    fn();
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    for (const auto& p : parts)
      EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what() << " / " << p;
  }
}

// A bubble that moves across all its faces (along its own (1, 1, 1) diagonal), turning and
// growing about its centre, so every trace sees a non-trivial motion. (A face whose polygon only
// slides within its own plane sweeps a flat sheet, which has no outside to test.)
BubbleHistory moving_history(int steps, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  BoxSeed box;
  box.size = Vec3(0.5, 0.8, 1.1);
  box.orientation = random_rotation(rng);
  const HexCell c0 = seed_box(box);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Vec3(0.2, 0.3, 1).normalized()).matrix();
  const Vec3 t = box.orientation * Vec3(0.3, 0.25, 0.35);
  BubbleHistory h;
  std::array<Vec3, 8> c = c0.corners;
  Vec3 centre = box.centre;
  const double v0 = geometry::bounding_volume(c0);
  for (int s = 0; s < steps; ++s) {
    h.corners_per_step.push_back(c);
    h.time.push_back(0.1 * s);
    std::array<double, 8> speed;
    for (int k = 0; k < 8; ++k) speed[k] = 1 + k + 10 * s;
    h.speed.push_back(speed);
    h.relative_volume.push_back(geometry::bounding_volume({c}) / v0);
    for (auto& p : c) p = centre + t + R * (1.05 * (p - centre));
    centre += t;
  }
  return h;
}

double signed_volume(const std::vector<Vec3>& pos, const std::vector<geometry::Tri>& tris) {
  return geometry::enclosed_volume(pos, tris);
}

}  // namespace

TEST(Seeds, BoxVolumeAndOrientationUnderRandomRotations) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.1, 3);
  for (int trial = 0; trial < 20; ++trial) {
    BoxSeed box;
    box.centre = Vec3(u(rng), -u(rng), u(rng));
    box.size = Vec3(u(rng), u(rng), u(rng));
    box.orientation = random_rotation(rng);
    const HexCell cell = seed_box(box);
    const geometry::CellCheck check = geometry::check_cell(cell);
    EXPECT_TRUE(check.ok()) << check.message;
    EXPECT_NEAR(check.volume, box.size.prod(), 1e-12 * box.size.prod());
    Vec3 centroid = Vec3::Zero();
    for (const auto& p : cell.corners) centroid += p / 8;
    EXPECT_LT((centroid - box.centre).norm(), 1e-12);
    // Edge 0-1 runs along the first axis with the first size.
    EXPECT_LT(((cell.corners[1] - cell.corners[0]) - box.size.x() * box.orientation.col(0)).norm(),
              1e-12);
  }
}

TEST(Seeds, BoxErrors) {
  BoxSeed box;
  box.size = Vec3(1, 0, 1);
  expect_error([&] { seed_box(box); }, {"size", "y"});
  box.size = Vec3(1, 1, 1);
  box.orientation = Eigen::Vector3d(1, 1, -1).asDiagonal();  // a reflection
  expect_error([&] { seed_box(box); }, {"orientation"});
}

TEST(Seeds, RakeCountPositionsSizes) {
  const Vec3 a(0, 0, 0), b(3, 6, -3);
  const std::vector<double> sizes = {0.1, 0.2, 0.3, 0.4};
  const auto rake = seed_rake(a, b, sizes);
  ASSERT_EQ(rake.size(), sizes.size());
  for (std::size_t m = 0; m < rake.size(); ++m) {
    Vec3 centroid = Vec3::Zero();
    for (const auto& p : rake[m].corners) centroid += p / 8;
    EXPECT_LT((centroid - (a + (b - a) * (m / 3.0))).norm(), 1e-12);
    EXPECT_NEAR(geometry::bounding_volume(rake[m]), std::pow(sizes[m], 3), 1e-14);
    EXPECT_NEAR((rake[m].corners[6] - rake[m].corners[0]).norm(), sizes[m] * std::sqrt(3.0), 1e-14);
  }
  const auto one = seed_rake(a, b, {0.5});
  Vec3 centroid = Vec3::Zero();
  for (const auto& p : one[0].corners) centroid += p / 8;
  EXPECT_LT((centroid - (a + b) / 2).norm(), 1e-12);
  expect_error([&] { seed_rake(a, b, {}); }, {"no sizes"});
  expect_error([&] { seed_rake(a, b, {0.1, -1}); }, {"size 1"});
}

TEST(Seeds, GridTilesTheBoxWithGapsAndKeepsItsOrientation) {
  BoxSeed box;
  box.centre = Vec3(1, -2, 0.5);
  box.size = Vec3(3, 2, 1);
  box.orientation = Eigen::AngleAxisd(0.3, Vec3(1, 2, 3).normalized()).toRotationMatrix();
  const auto grid = seed_grid(box, {3, 2, 1}, 0.5);
  ASSERT_EQ(grid.size(), 6u);
  double volume = 0;
  for (const auto& cell : grid) volume += geometry::bounding_volume(cell);
  // Six tiles of 1 x 1 x 1, each bubble half the tile's edges: 6 / 8 of the tile volume in all.
  EXPECT_NEAR(volume, 6 * 0.125, 1e-12);
  // Bubble (2, 1, 0), the last, sits in the box's +x +y tile; its edges follow the box's axes.
  Vec3 centroid = Vec3::Zero();
  for (const auto& p : grid[5].corners) centroid += p / 8;
  EXPECT_LT((centroid - (box.centre + box.orientation * Vec3(1, 0.5, 0))).norm(), 1e-12);
  EXPECT_LT((grid[5].corners[1] - grid[5].corners[0] - box.orientation * Vec3(0.5, 0, 0)).norm(),
            1e-12);
  // Neighbours along x: one tile apart, a gap of half a tile between them.
  Vec3 c0 = Vec3::Zero(), c1 = Vec3::Zero();
  for (int c = 0; c < 8; ++c) c0 += grid[0].corners[c] / 8, c1 += grid[1].corners[c] / 8;
  EXPECT_NEAR((c1 - c0).norm(), 1, 1e-12);
  expect_error([&] { seed_grid(box, {0, 1, 1}, 0.5); }, {"count 0", ">= 1"});
  expect_error([&] { seed_grid(box, {1, 1, 1}, 1.5); }, {"fill", "(0, 1]"});
  expect_error([&] { seed_grid(box, {1000, 1000, 2}, 0.8); }, {"more than 1000000"});
}

namespace {
// A curvilinear grid on a sheared, optionally mirrored lattice, with a uniform field.
CurvilinearGridField sheared_grid(bool mirrored) {
  const GridDims d{4, 3, 5};
  std::vector<Vec3> points, vectors;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        const double x = mirrored ? -i : i;
        points.emplace_back(x + 0.3 * j, j + 0.1 * k, k + 0.05 * i * j);
        vectors.emplace_back(1, 0, 0);
      }
  return CurvilinearGridField(d, std::move(points), std::move(vectors));
}
}  // namespace

TEST(Seeds, GridCell) {
  for (bool mirrored : {false, true}) {
    const CurvilinearGridField grid = sheared_grid(mirrored);
    const HexCell cell = seed_grid_cell(grid, 1, 0, 2);
    const geometry::CellCheck check = geometry::check_cell(cell);
    EXPECT_TRUE(check.ok()) << check.message;
    EXPECT_GT(check.volume, 0);
    // The 8 corners are the grid's corners of that cell, as a set; in the same (VTK) order when
    // the grid is right-handed, so that the seed needs no mirroring.
    const HexCell g = grid.corners({1, 0, 2});
    for (const Vec3& p : g.corners) {
      int found = 0;
      for (const Vec3& q : cell.corners) found += (p - q).norm() == 0;
      EXPECT_EQ(found, 1);
    }
    if (!mirrored) {
      EXPECT_EQ(g.corners, cell.corners);
    }
    EXPECT_NO_THROW(check_seed(cell, grid, nullptr, "grid cell"));
  }
  const CurvilinearGridField grid = sheared_grid(false);
  expect_error([&] { seed_grid_cell(grid, 3, 0, 0); }, {"(3, 0, 0)", "4 x 3 x 5"});
  expect_error([&] { seed_grid_cell(grid, 0, -1, 0); }, {"(0, -1, 0)"});
}

TEST(Seeds, CheckSeedNamesSeedAndCorner) {
  // Outside a grid's domain: the +x corners of a box poking out of the grid.
  const CurvilinearGridField grid = sheared_grid(false);
  BoxSeed box;
  box.centre = Vec3(3.4, 1, 1.5);  // the +x face of the grid is at x = 3 + 0.3 j
  box.size = Vec3::Constant(0.5);
  expect_error([&] { check_seed(seed_box(box), grid, nullptr, "poker"); },
               {"seed 'poker'", "corner 1", "outside the domain"});

  // Inside the sphere of potential flow (the field's own obstacle).
  const PotentialSphereField sphere;
  box.centre = Vec3(-1.1, 0, 0);  // corner 1 at r = 0.92
  expect_error([&] { check_seed(seed_box(box), sphere, nullptr, "rake 2"); },
               {"seed 'rake 2'", "corner 1", "inside an obstacle"});
  box.centre = Vec3(-3, 0, 0);
  EXPECT_NO_THROW(check_seed(seed_box(box), sphere, nullptr, "upstream"));

  // Inside an explicit obstacle mesh, in a uniform field.
  const UniformField uniform;
  const auto mesh = geometry::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  const geometry::Obstacle wall("wall", mesh.positions, mesh.triangles);
  box.centre = Vec3(-0.2, 1.2, 0.5);  // only corner 1 (+x, -y) reaches into the wall
  expect_error([&] { check_seed(seed_box(box), uniform, &wall, "s"); },
               {"seed 's'", "corner 1", "obstacle 'wall'"});

  // A degenerate cell.
  HexCell flat = seed_box(BoxSeed{});
  for (auto& p : flat.corners) p.z() = 0;
  expect_error([&] { check_seed(flat, uniform, nullptr, "flat"); }, {"seed 'flat'"});
}

TEST(Traces, StreamlinesEqualInputs) {
  const BubbleHistory h = moving_history(6, 1);
  const auto lines = streamlines(h);
  ASSERT_EQ(lines.size(), 8u);
  for (int c = 0; c < 8; ++c) {
    EXPECT_EQ(lines[c].corner, c);
    ASSERT_EQ(lines[c].positions.size(), 6u);
    for (int s = 0; s < 6; ++s) {
      EXPECT_EQ(lines[c].positions[s], h.corners_per_step[s][c]);
      EXPECT_EQ(lines[c].speed[s], h.speed[s][c]);
      EXPECT_EQ(lines[c].time[s], h.time[s]);
      EXPECT_EQ(lines[c].relative_volume[s], h.relative_volume[s]);
    }
  }
  BubbleHistory bad = h;
  bad.time.pop_back();
  expect_error([&] { streamlines(bad); }, {"lengths differ"});
}

TEST(Traces, Ribbons) {
  const int steps = 7;
  const BubbleHistory h = moving_history(steps, 2);
  for (const auto& e : geometry::kHexEdges) {
    const TraceMesh r = stream_ribbon(h, e[1], e[0]);
    ASSERT_EQ(r.triangles.size(), std::size_t(2 * (steps - 1)));
    ASSERT_EQ(r.positions.size(), std::size_t(2 * steps));
    for (int s = 0; s < steps; ++s) {
      EXPECT_EQ(r.positions[2 * s], h.corners_per_step[s][e[1]]);
      EXPECT_EQ(r.positions[2 * s + 1], h.corners_per_step[s][e[0]]);
      EXPECT_EQ(r.speed[2 * s + 1], h.speed[s][e[0]]);
      EXPECT_EQ(r.time[2 * s], h.time[s]);
      EXPECT_EQ(r.relative_volume[2 * s], h.relative_volume[s]);
    }
    // Consistent orientation: every interior edge is traversed once in each direction.
    std::map<std::pair<int, int>, int> directed;
    for (const auto& t : r.triangles)
      for (int m = 0; m < 3; ++m) ++directed[{t[m], t[(m + 1) % 3]}];
    for (const auto& [edge, count] : directed) {
      EXPECT_EQ(count, 1);
      (void)edge;
    }
  }
  expect_error([&] { stream_ribbon(h, 0, 6); }, {"0 and 6", "hex edge"});
  expect_error([&] { stream_ribbon(h, 0, 2); }, {"0 and 2"});
}

TEST(Traces, TubesWatertightAndOutward) {
  const int steps = 9;
  for (std::uint64_t seed : {3u, 4u, 5u}) {
    const BubbleHistory h = moving_history(steps, seed);
    for (int face = 0; face < 6; ++face) {
      const TraceMesh t = stream_tube(h, face);
      ASSERT_EQ(t.triangles.size(), std::size_t(8 * (steps - 1)));
      ASSERT_EQ(t.positions.size(), std::size_t(4 * steps));
      const auto& f = geometry::kHexFaces[face];
      for (int s = 0; s < steps; ++s)
        for (int m = 0; m < 4; ++m) {
          EXPECT_EQ(t.positions[4 * s + m], h.corners_per_step[s][f[m]]);
          EXPECT_EQ(t.speed[4 * s + m], h.speed[s][f[m]]);
        }
      // Watertight sides: each directed edge once; its reverse present unless it is a rim edge.
      std::map<std::pair<int, int>, int> directed;
      for (const auto& tri : t.triangles)
        for (int m = 0; m < 3; ++m) ++directed[{tri[m], tri[(m + 1) % 3]}];
      int rim = 0;
      for (const auto& [e, count] : directed) {
        EXPECT_EQ(count, 1);
        if (!directed.count({e.second, e.first})) {
          ++rim;
          const bool start = e.first < 4 && e.second < 4;
          const bool end = e.first >= 4 * (steps - 1) && e.second >= 4 * (steps - 1);
          EXPECT_TRUE(start || end) << e.first << "-" << e.second;
        }
      }
      EXPECT_EQ(rim, 8);
      // Outward step by step and as a whole: each slab between steps s and s + 1, and the whole
      // tube, closed by the polygon at its start facing against the sweep and the polygon at its
      // end facing along it, encloses a positive volume.
      const auto capped_volume = [&](int first, int last) {
        std::vector<geometry::Tri> closed(t.triangles.begin() + 8 * first,
                                          t.triangles.begin() + 8 * last);
        const Vec3 sweep = t.positions[4 * last] - t.positions[4 * first];
        for (int o : {4 * first, 4 * last}) {
          geometry::Tri t1{o, o + 1, o + 2}, t2{o, o + 2, o + 3};
          const Vec3 n =
              (t.positions[o + 2] - t.positions[o]).cross(t.positions[o + 3] - t.positions[o + 1]);
          if ((n.dot(sweep) > 0) != (o == 4 * last)) {
            std::swap(t1[1], t1[2]);
            std::swap(t2[1], t2[2]);
          }
          closed.push_back(t1);
          closed.push_back(t2);
        }
        return signed_volume(t.positions, closed);
      };
      for (int s = 0; s + 1 < steps; ++s)
        EXPECT_GT(capped_volume(s, s + 1), 0) << "face " << face << " step " << s;
      EXPECT_GT(capped_volume(0, steps - 1), 0) << "face " << face;
    }
  }
  const BubbleHistory h = moving_history(3, 1);
  expect_error([&] { stream_tube(h, 6); }, {"face 6"});
}

TEST(Scalars, VolumeRelativeVolumeSpeed) {
  const BubbleHistory h = moving_history(5, 9);
  EXPECT_EQ(h.relative_volume[0], 1.0);
  BoxSeed box;
  box.size = Vec3(0.5, 2, 3);
  const HexCell cell = seed_box(box);
  EXPECT_NEAR(volume(cell), 3.0, 1e-12);
  EXPECT_NEAR(relative_volume(cell, volume(cell)), 1.0, 1e-15);
  EXPECT_NEAR(relative_volume(cell, 1.5), 2.0, 1e-12);
  expect_error([&] { relative_volume(cell, 0); }, {"reference volume"});

  Uniform u;
  u.velocity = Vec3(3, -4, 12);
  const UniformField uniform(u);
  EXPECT_NEAR(mean_speed(uniform, cell), 13.0, 1e-12);
  // Invalid corners are left out; all invalid gives NaN.
  const PotentialSphereField sphere;
  box.centre = Vec3::Zero();
  box.size = Vec3::Constant(0.5);
  EXPECT_TRUE(std::isnan(mean_speed(sphere, seed_box(box))));
}
