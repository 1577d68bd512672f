// Refinishing (SurfaceOptions::refinish_rounds, docs/fairing.md "Refinishing"): the finishing
// again in the cell's frame and the radial smoothing after it keep every guarantee, and they
// lower the largest neighbour angle where the radial smoothing alone leaves folds.
#include <gtest/gtest.h>

#include <string>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/verify.h"

using namespace bubbles::geometry;

namespace {

double largest_angle(const Surface& s) {
  return smoothness(s.positions, surface_triangles(s)).max_dihedral_deg;
}

}  // namespace

// Measured on these cells (40 a kind, seeds 9100-9139, the default then 1 round): the sums of
// the largest angles slab 1513 -> 1466, reflex 1607 -> 1491, twisted 787 -> 767, and twisted
// cells above 20 degrees 15 -> 7.
TEST(Refinishing, LowersTheFoldsOfSlabsReflexAndTwistedCellsAndVerifiesExactly) {
  SurfaceOptions once;
  once.refinish_rounds = 1;
  SurfaceWorkspace w;
  Surface s;
  for (const CellKind kind : {CellKind::slab, CellKind::reflex, CellKind::twisted}) {
    double sum_default = 0, sum_once = 0;
    int above_default = 0, above_once = 0;
    for (int i = 0; i < 40; ++i) {
      const HexCell cell = random_cell(kind, 9100 + i);
      const std::string what = std::string(to_string(kind)) + " seed " + std::to_string(9100 + i);
      make_surface(cell, SurfaceOptions{}, w, s);
      const double a = largest_angle(s);
      make_surface(cell, once, w, s);
      ASSERT_EQ(s.status, SurfaceStatus::ok) << what;
      const VerifyReport r = verify_surface(s.positions, surface_triangles(s), cell);
      EXPECT_TRUE(r.valid()) << what << ": " << r.verdict();
      const double b = largest_angle(s);
      sum_default += a;
      sum_once += b;
      above_default += a > 20;
      above_once += b > 20;
    }
    EXPECT_LT(sum_once, sum_default) << to_string(kind);
    if (kind == CellKind::twisted) {
      EXPECT_LT(above_once, above_default);
    }
  }
}

TEST(Refinishing, ZeroRoundsIsTheDefaultAndBadCountsAreRejected) {
  const HexCell cell = random_cell(CellKind::sheared, 9200);
  SurfaceOptions zero;
  zero.refinish_rounds = 0;
  EXPECT_EQ(make_surface(cell, zero).positions, make_surface(cell).positions);
  SurfaceOptions one;
  one.refinish_rounds = 1;
  EXPECT_NE(make_surface(cell, one).positions, make_surface(cell).positions);
  for (const int bad : {-1, 101}) {
    SurfaceOptions o;
    o.refinish_rounds = bad;
    try {
      make_surface(cell, o);
      ADD_FAILURE() << "no error for " << bad;
    } catch (const bubbles::InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find("refinish_rounds"), std::string::npos) << e.what();
    }
  }
}
