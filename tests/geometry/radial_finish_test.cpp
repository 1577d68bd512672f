// The uniform surface's stages after the radial smoothing (geometry/radial_finish.cpp;
// docs/fairing.md "Refinishing" and "The volume floor"): the refinishing rounds on surfaces that
// still bend above their threshold and the larger outward push on surfaces under the volume
// floor keep every guarantee, run only where their conditions hold, and do what they are for.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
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

double volume_ratio(const Surface& s, const HexCell& cell) {
  return enclosed_volume(s.positions, surface_triangles(s)) / bounding_volume(cell);
}

template <class Options>
void expect_rejected(const HexCell& cell, const std::string& name, Options set) {
  SurfaceOptions o;
  set(o);
  try {
    make_surface(cell, o);
    ADD_FAILURE() << "no error for " << name;
  } catch (const bubbles::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
  }
}

}  // namespace

// Measured on these cells (40 a kind, seeds 9100-9139, without refinishing and then the
// default, both with the volume floor): the sums of the largest angles slab 1491 -> 1454,
// reflex 1607 -> 1491, twisted 789 -> 779, and twisted cells above 20 degrees 16 -> 10.
TEST(Refinishing, LowersTheFoldsOfSlabsReflexAndTwistedCellsAndVerifiesExactly) {
  SurfaceOptions none;
  none.refinish_rounds = 0;
  const SurfaceOptions defaults;
  ASSERT_GT(defaults.refinish_rounds, 0);
  SurfaceWorkspace w;
  Surface s;
  for (const CellKind kind : {CellKind::slab, CellKind::reflex, CellKind::twisted}) {
    double sum_none = 0, sum_default = 0;
    int above_none = 0, above_default = 0;
    for (int i = 0; i < 40; ++i) {
      const HexCell cell = random_cell(kind, 9100 + i);
      const std::string what = std::string(to_string(kind)) + " seed " + std::to_string(9100 + i);
      make_surface(cell, none, w, s);
      const double a = largest_angle(s);
      make_surface(cell, defaults, w, s);
      ASSERT_EQ(s.status, SurfaceStatus::ok) << what;
      const VerifyReport r = verify_surface(s.positions, surface_triangles(s), cell);
      EXPECT_TRUE(r.valid()) << what << ": " << r.verdict();
      const double b = largest_angle(s);
      sum_none += a;
      sum_default += b;
      above_none += a > 20;
      above_default += b > 20;
    }
    EXPECT_LT(sum_default, sum_none) << to_string(kind);
    if (kind == CellKind::twisted) {
      EXPECT_LT(above_default, above_none);
    }
  }
}

// A surface whose radial smoothing leaves it below the threshold is not refinished, bit for
// bit; threshold 0 refinishes it anyway. Uniform surfaces with the floor off, so that the
// threshold is the only thing deciding.
TEST(Refinishing, RunsOnlyOnSurfacesBendingAboveItsThreshold) {
  SurfaceOptions none;
  none.adaptive.enabled = false;
  none.radial_volume_floor = 0;
  none.refinish_rounds = 0;
  SurfaceOptions conditional = none;
  conditional.refinish_rounds = 1;
  SurfaceOptions always = conditional;
  always.refinish_threshold_deg = 0;
  int below = 0, above = 0;
  for (const CellKind kind : {CellKind::convex, CellKind::concave, CellKind::sheared}) {
    for (int i = 0; i < 30; ++i) {
      const HexCell cell = random_cell(kind, 9300 + i);
      const std::string what = std::string(to_string(kind)) + " seed " + std::to_string(9300 + i);
      const Surface plain = make_surface(cell, none);
      const Surface c = make_surface(cell, conditional), a = make_surface(cell, always);
      EXPECT_NE(a.positions, plain.positions) << what;
      EXPECT_EQ(a.stats.refinish_rounds, 1) << what;
      EXPECT_EQ(plain.stats.refinish_rounds, 0) << what;
      if (largest_angle(plain) <= conditional.refinish_threshold_deg) {
        ++below;
        EXPECT_EQ(c.positions, plain.positions) << what;
        EXPECT_EQ(c.stats.refinish_rounds, 0) << what;
      } else {
        ++above;
        EXPECT_EQ(c.positions, a.positions) << what;
        EXPECT_EQ(c.stats.refinish_rounds, 1) << what;
      }
    }
  }
  // Both branches are exercised: most convex and concave cells stay below 20 degrees, most
  // sheared ones do not.
  EXPECT_GE(below, 20);
  EXPECT_GE(above, 10);
}

// The floor raises the volume of exactly the surfaces under it, keeps them exact, and leaves
// the others bit for bit; twisted cells, whose median is near the floor, have both.
TEST(VolumeFloor, PushesOutOnlyTheSurfacesUnderItAndVerifiesExactly) {
  SurfaceOptions off;
  off.adaptive.enabled = false;
  off.radial_volume_floor = 0;
  SurfaceOptions on = off;
  on.radial_volume_floor = SurfaceOptions{}.radial_volume_floor;
  ASSERT_GT(on.radial_volume_floor, 0);
  int under = 0, over = 0;
  for (int i = 0; i < 40; ++i) {
    const HexCell cell = random_cell(CellKind::twisted, 9400 + i);
    const std::string what = "twisted seed " + std::to_string(9400 + i);
    const Surface a = make_surface(cell, off), b = make_surface(cell, on);
    ASSERT_EQ(b.status, SurfaceStatus::ok) << what;
    EXPECT_FALSE(a.stats.volume_floor) << what;
    if (volume_ratio(a, cell) >= on.radial_volume_floor) {
      ++over;
      EXPECT_EQ(b.positions, a.positions) << what;
      EXPECT_FALSE(b.stats.volume_floor) << what;
      continue;
    }
    ++under;
    EXPECT_TRUE(b.stats.volume_floor) << what;
    EXPECT_GT(volume_ratio(b, cell), volume_ratio(a, cell) + 1e-3) << what;
    const VerifyReport r = verify_surface(b.positions, surface_triangles(b), cell);
    EXPECT_TRUE(r.valid()) << what << ": " << r.verdict();
  }
  EXPECT_GE(under, 10);
  EXPECT_GE(over, 10);
}

TEST(RadialFinish, ZeroTurnsEachStageOffAndBadValuesAreRejected) {
  const HexCell cell = random_cell(CellKind::sheared, 9200);
  SurfaceOptions zero;
  zero.refinish_rounds = 0;
  zero.radial_volume_floor = 0;
  SurfaceOptions ignored = zero;  // settings of the stages turned off
  ignored.refinish_threshold_deg = 0;
  ignored.radial_volume_weight_floor = 1;
  EXPECT_EQ(make_surface(cell, zero).positions, make_surface(cell, ignored).positions);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const int bad : {-1, 101}) {
    expect_rejected(cell, "refinish_rounds", [&](SurfaceOptions& o) { o.refinish_rounds = bad; });
  }
  for (const double bad : {-1.0, 180.0, nan}) {
    expect_rejected(cell, "refinish_threshold_deg",
                    [&](SurfaceOptions& o) { o.refinish_threshold_deg = bad; });
  }
  for (const double bad : {-0.1, 1.0, nan}) {
    expect_rejected(cell, "radial_volume_floor",
                    [&](SurfaceOptions& o) { o.radial_volume_floor = bad; });
  }
  for (const double bad : {-1.0, 101.0, nan}) {
    expect_rejected(cell, "radial_volume_weight_floor",
                    [&](SurfaceOptions& o) { o.radial_volume_weight_floor = bad; });
  }
}
