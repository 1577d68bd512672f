#include "geometry/hex_cell.h"

#include <gtest/gtest.h>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"

using namespace bubbles::geometry;

TEST(HexCell, UnitCubeIsValidWithVolumeOne) {
  const CellCheck c = check_cell(unit_cube());
  EXPECT_TRUE(c.ok()) << c.message;
  EXPECT_NEAR(c.volume, 1.0, 1e-15);
}

TEST(HexCell, BoundingVolumeIsTighterThanTheConvexHullForConcaveCells) {
  // Corner 6 pushed to the centre: the hull of the 8 corners is the cube minus a corner
  // tetrahedron; the control polyhedron is smaller still.
  HexCell c = unit_cube();
  c.corners[6] = Vec3(0.5, 0.5, 0.5);
  const double hull = 1.0 - 1.0 / 6.0 * 0.5;  // not exact: any value below the cube's
  EXPECT_LT(bounding_volume(c), hull);
  EXPECT_GT(bounding_volume(c), 0.5);
}

TEST(HexCell, DefectsAreDetectedAndNamed) {
  HexCell flat = unit_cube();
  for (Vec3& p : flat.corners) p.z() = 0.5;
  EXPECT_EQ(check_cell(flat).defect, CellDefect::degenerate);

  HexCell inverted = unit_cube();
  for (Vec3& p : inverted.corners) p.x() = -p.x();  // a mirror image
  const CellCheck ci = check_cell(inverted);
  EXPECT_EQ(ci.defect, CellDefect::inverted);
  EXPECT_NE(ci.message.find("inverted"), std::string::npos);

  // Corner 6 pushed through the bottom face: the side faces pass through each other while the
  // signed volume stays positive. (A twisted prism stays a valid polyhedron up to a half turn.)
  HexCell twisted = unit_cube();
  twisted.corners[6] = Vec3(1, 1, -0.5);
  const CellCheck ct = check_cell(twisted);
  EXPECT_EQ(ct.defect, CellDefect::twisted) << ct.message;
  EXPECT_THROW(require_valid_cell(twisted), bubbles::InvalidCell);

  HexCell nan = unit_cube();
  nan.corners[3].x() = NAN;
  const CellCheck cn = check_cell(nan);
  EXPECT_EQ(cn.defect, CellDefect::degenerate);
  EXPECT_NE(cn.message.find("corner 3"), std::string::npos);
}

TEST(HexCell, RandomCellsOfEveryKindAreValidAndReproducible) {
  for (CellKind k : {CellKind::convex, CellKind::concave, CellKind::thin, CellKind::twisted}) {
    for (std::uint64_t s = 0; s < 200; ++s) {
      const HexCell a = random_cell(k, s), b = random_cell(k, s);
      for (int i = 0; i < 8; ++i) ASSERT_EQ(a.corners[i], b.corners[i]);
      const CellCheck c = check_cell(a);
      ASSERT_TRUE(c.ok()) << to_string(k) << " seed " << s << ": " << c.message;
    }
  }
  EXPECT_NE(random_cell(CellKind::convex, 1).corners[0],
            random_cell(CellKind::convex, 2).corners[0]);
}

TEST(HexCell, PresetsAndParsing) {
  for (const char* name : {"cube", "concave", "twisted", "thin", "random"}) {
    EXPECT_TRUE(check_cell(preset_cell(name, 3)).ok()) << name;
  }
  EXPECT_THROW(preset_cell("sphere"), bubbles::InvalidInput);
  const HexCell c = parse_cell("0 0 0, 1 0 0, 1 1 0, 0 1 0, 0 0 1, 1 0 1, 1 1 1, 0 1 1", "--cell");
  for (int i = 0; i < 8; ++i) EXPECT_EQ(c.corners[i], unit_cube().corners[i]);
  try {
    parse_cell("0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 x 1 0 1 1", "--cell");
    FAIL();
  } catch (const bubbles::InvalidInput& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("--cell"), std::string::npos);
    EXPECT_NE(m.find("number 20"), std::string::npos);
    EXPECT_NE(m.find("'x'"), std::string::npos);
  }
  EXPECT_THROW(parse_cell("1 2 3", "f"), bubbles::InvalidInput);
  EXPECT_THROW(parse_cell("0 0 0 1 0 0 1 1 0 0 1 0 0 0 1 1 0 1 1 1 1 0 1 inf", "f"),
               bubbles::InvalidInput);
}

TEST(HexCell, TrilinearMapHitsTheCorners) {
  const HexCell c = random_cell(CellKind::twisted, 5);
  const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int i = 0; i < 8; ++i) {
    EXPECT_LT((trilinear(c, uvw[i][0], uvw[i][1], uvw[i][2]) - c.corners[i]).norm(), 1e-14);
  }
}
