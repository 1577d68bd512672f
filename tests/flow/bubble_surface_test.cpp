// flow::bubble_surface, the one rule for a cell that cannot be faired: a good cell gets exactly
// make_surface's surface; a cell that is not star-shaped keeps make_surface's must_break; a
// degenerate or inverted cell (which make_surface rejects) gets its control surface and
// must_break instead of an exception. The simulation and the viewer use this rule.
#include "flow/bubble_surface.h"

#include <gtest/gtest.h>

#include "flow/simulation.h"
#include "geometry/exceptions.h"

namespace bubbles::flow {
namespace {

using geometry::SurfaceStatus;

TEST(BubbleSurface, AGoodCellGetsExactlyMakeSurfacesSurface) {
  geometry::SurfaceOptions o;
  geometry::SurfaceWorkspace work;
  geometry::Surface s;
  for (std::uint64_t seed = 1; seed <= 20; ++seed) {
    const HexCell cell = geometry::random_cell(geometry::CellKind::concave, seed);
    const geometry::Surface ref = geometry::make_surface(cell, o);
    bubble_surface(cell, o, work, s);
    EXPECT_EQ(s.status, ref.status) << seed;
    EXPECT_EQ(s.positions, ref.positions) << seed;
    EXPECT_EQ(s.kernel_point, ref.kernel_point) << seed;
  }
}

TEST(BubbleSurface, ACellThatCannotBeFairedKeepsItsControlSurfaceAndMustBreak) {
  geometry::SurfaceOptions o;
  o.depth = 3;
  geometry::SurfaceWorkspace work;
  geometry::Surface s;
  // Not star-shaped (corner 6 pushed through the bottom face): make_surface's own verdict.
  HexCell twisted = geometry::unit_cube();
  twisted.corners[6] = Vec3(1, 1, -0.5);
  bubble_surface(twisted, o, work, s);
  EXPECT_EQ(s.status, SurfaceStatus::must_break);
  EXPECT_EQ(s.positions.size(), static_cast<std::size_t>(geometry::vertex_count(3)));

  // Flattened to a plane and inverted (mirrored): make_surface throws; the rule does not.
  HexCell flat = geometry::unit_cube();
  for (Vec3& p : flat.corners) p.z() = 0;
  HexCell inverted = geometry::unit_cube();
  for (Vec3& p : inverted.corners) p.z() = -p.z();
  for (const HexCell& cell : {flat, inverted}) {
    EXPECT_THROW(geometry::make_surface(cell, o), InvalidCell);
    bubble_surface(cell, o, work, s);
    EXPECT_EQ(s.status, SurfaceStatus::must_break);
    EXPECT_EQ(s.depth, 3);
    EXPECT_EQ(s.positions, geometry::refined_control_positions(cell, 3));
    Vec3 centroid = Vec3::Zero();
    for (const Vec3& p : cell.corners) centroid += p / 8.0;
    EXPECT_EQ(s.kernel_point, centroid);
  }
  // Bad options are still an error.
  o.depth = -1;
  EXPECT_THROW(bubble_surface(flat, o, work, s), InvalidInput);
}

}  // namespace
}  // namespace bubbles::flow
