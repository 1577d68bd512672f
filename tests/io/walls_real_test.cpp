// The bundled blunt fin's walls (its fin and plate, found from the no-slip data) are an obstacle
// of the simulation (flow::SimulationOptions::wall_obstacles): bubbles released ahead of the
// fin's blunt nose split there, and at every step no corner and no surface vertex of any live
// bubble lies outside the grid's own cells (the field's cell location, independent of the
// wall triangles) and no live cell meets the walls.
#include <gtest/gtest.h>

#include <iostream>
#include <string>
#include <vector>

#include "flow/grid_walls.h"
#include "flow/simulation.h"
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
#include "io/grid_fields.h"
#include "io/plot3d.h"

namespace bubbles::io {
namespace {

const std::string kData = std::string(BUBBLES_SOURCE_DIR) + "/data/real/";

geometry::HexCell box(const Vec3& centre, const Vec3& half) {
  geometry::HexCell c;
  for (int i = 0; i < 8; ++i) {
    const auto& u = geometry::kUnitCubeCorners[i];
    c.corners[i] = centre + half.cwiseProduct(Vec3(2 * u[0] - 1, 2 * u[1] - 1, 2 * u[2] - 1));
  }
  return c;
}

TEST(WallsReal, BluntFinBubblesSplitAtTheNoseAndStayInTheFlow) {
  const std::shared_ptr<const flow::VectorField> field =
      make_grid_field(read_plot3d(kData + "bluntfinxyz.bin", kData + "bluntfinq.bin"));
  flow::SimulationOptions o;
  o.dt = 0.02;
  flow::Simulation sim(field, o);
  ASSERT_EQ(sim.obstacles().size(), 1u);
  const geometry::Obstacle& walls = *sim.obstacles()[0];
  ASSERT_TRUE(walls.is_wall());
  // Fin (j-) and plate (k-): 39 x 31 faces each, two triangles a face, less those without an
  // area (4,759 of 4,836 are kept: the rest are grid faces collapsed to a line or a point).
  EXPECT_LE(walls.triangles().size(), 2u * 2u * 39u * 31u);
  EXPECT_GT(walls.triangles().size(), 2u * 2u * 38u * 31u);
  // Six boxes ahead of the nose (a quarter circle of radius 0.5 about (0.5, 0)), near the
  // symmetry plane y = 0, at three heights over the plate.
  for (double x : {-1.25, -0.75})
    for (double z : {0.25, 0.55, 0.85})
      sim.add_seed(box(Vec3(x, 0.18, z), Vec3(0.2, 0.128, 0.12)), "nose");

  geometry::SurfaceOptions so;
  so.depth = 1;
  std::vector<geometry::Surface> surfaces;
  std::vector<Vec3> v;
  std::vector<flow::Validity> valid;
  std::size_t checked = 0;
  for (int step = 0; step < 400 && !sim.alive().empty(); ++step) {
    sim.step();
    sim.build_surfaces(so, surfaces);
    for (std::size_t a = 0; a < sim.alive().size(); ++a) {
      const flow::Bubble& b = sim.bubbles()[sim.alive()[a]];
      ASSERT_FALSE(walls.intersects_hex(b.cell.corners)) << "bubble " << b.id << " step " << step;
      std::vector<Vec3> points(b.cell.corners.begin(), b.cell.corners.end());
      points.insert(points.end(), surfaces[a].positions.begin(), surfaces[a].positions.end());
      v.resize(points.size());
      valid.resize(points.size());
      field->sample(points.data(), points.size(), v.data(), valid.data());
      for (std::size_t p = 0; p < points.size(); ++p)
        ASSERT_EQ(valid[p], flow::Validity::valid) << "bubble " << b.id << " step " << step
                                                   << " point " << p;
      checked += points.size();
    }
  }
  int splits = 0, erodes = 0;
  for (const flow::Event& e : sim.events()) {
    splits += e.kind == flow::EventKind::split;
    erodes += e.kind == flow::EventKind::erode;
  }
  std::cout << "blunt fin walls: " << splits << " splits, " << erodes << " erosions, "
            << sim.bubbles().size() << " bubbles, " << checked << " points checked\n";
  EXPECT_GE(splits, 1);
  EXPECT_GT(checked, 10000u);
}

}  // namespace
}  // namespace bubbles::io
