// The Hausdorff distance between two triangle surfaces (geometry/distance_cgal.cpp).
#include "tests/geometry/verify_test_support.h"

namespace bubbles::geometry {
namespace {

using namespace verify_test;

TEST(Hausdorff, ShrunkCubeMatchesCornerDistance) {
  const Soup a = refined_control(cube(), 0);
  for (double s : {0.9, 0.8, 0.5}) {
    Soup b = a;
    shrink(b, Vec3(0.5, 0.5, 0.5), s);
    const double expected = std::sqrt(3.0) * (1 - s) / 2;  // corner to corner
    const double ab = hausdorff_distance(a.positions, a.triangles, b.positions, b.triangles);
    const double ba = hausdorff_distance(b.positions, b.triangles, a.positions, a.triangles);
    EXPECT_NEAR(ab, expected, 1e-12) << s;
    EXPECT_EQ(ab, ba);
  }
  EXPECT_EQ(hausdorff_distance(a.positions, a.triangles, a.positions, a.triangles), 0);
}

TEST(Hausdorff, RefinedAndCoarseFlatSurfacesCoincide) {
  // The refined control mesh lies on the control mesh: distance zero up to rounding.
  const Soup a = refined_control(cube(), 0);
  const Soup b = refined_control(cube(), 2);
  EXPECT_NEAR(hausdorff_distance(a.positions, a.triangles, b.positions, b.triangles), 0, 1e-15);
}

TEST(Hausdorff, RejectsEmptySurface) {
  const Soup a = refined_control(cube(), 0);
  EXPECT_THROW(hausdorff_distance(a.positions, a.triangles, a.positions, {}), InvalidInput);
}

}  // namespace
}  // namespace bubbles::geometry
