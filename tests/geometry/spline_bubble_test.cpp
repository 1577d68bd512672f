// The bicubic B-spline bubble of Fig. 1-2 (Catmull-Clark limit of the cell's faces, OpenSubdiv):
// counts, closedness, exact limit points of the cube, and where it leaves a concave cell.
#include "geometry/spline_bubble.h"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <string>

#include "geometry/exceptions.h"
#include "geometry/verify.h"

namespace bubbles::geometry {
namespace {

HexCell cell_file(const std::string& name) {
  std::ifstream in(std::string(BUBBLES_SOURCE_DIR) + "/data/cells/" + name);
  std::string text, line;
  while (std::getline(in, line)) text += line.substr(0, line.find('#')) + "\n";
  return parse_cell(text, name);
}

bool has_point(const SplineBubble& b, const Vec3& p, double tol) {
  for (const Vec3& q : b.positions)
    if ((q - p).norm() < tol) return true;
  return false;
}

TEST(SplineBubble, CountsAndAClosedConsistentlyOrientedSurface) {
  double previous_volume = 0;
  for (int d = 0; d <= 4; ++d) {
    const SplineBubble b = spline_bubble(unit_cube(), d);
    const int quads = 6 << (2 * d);
    EXPECT_EQ(static_cast<int>(b.positions.size()), quads + 2) << d;
    ASSERT_EQ(static_cast<int>(b.triangles.size()), 2 * quads) << d;
    // Every directed edge once and its reverse once: closed, manifold, consistently oriented.
    std::map<std::pair<int, int>, int> directed;
    for (const Tri& t : b.triangles)
      for (int k = 0; k < 3; ++k) ++directed[{t[k], t[(k + 1) % 3]}];
    for (const auto& [e, n] : directed) {
      EXPECT_EQ(n, 1);
      EXPECT_EQ(directed.count({e.second, e.first}), 1u);
    }
    // Outward: the signed volume is positive; at depth 0 it is the cube of the corner limit
    // points (1/4..3/4)^3 = 1/8, and it grows with the depth (the cube's limit is convex).
    double volume = 0;
    for (const Tri& t : b.triangles)
      volume += b.positions[t[0]].dot(b.positions[t[1]].cross(b.positions[t[2]])) / 6;
    if (d == 0) {
      EXPECT_NEAR(volume, 0.125, 1e-14);
    }
    EXPECT_GT(volume, previous_volume) << d;
    EXPECT_LT(volume, 1.0) << d;
    previous_volume = volume;
  }
}

TEST(SplineBubble, CubeLimitPointsAreCatmullClarksMasks) {
  // Corner of valence 3: (n^2 v + 4 sum(edge neighbours) + sum(face opposites)) / (n (n + 5))
  // = (4 (1,0,0)+(0,1,0)+(0,0,1)) + (1,1,0)+(1,0,1)+(0,1,1)) / 24 = (1/4, 1/4, 1/4).
  const SplineBubble d0 = spline_bubble(unit_cube(), 0);
  EXPECT_NEAR((d0.positions[0] - Vec3(0.25, 0.25, 0.25)).norm(), 0, 1e-14);
  EXPECT_NEAR((d0.positions[6] - Vec3(0.75, 0.75, 0.75)).norm(), 0, 1e-14);
  // Face point of the face x = 0 after one step (valence 4): (16 v + 4 sum e + sum f) / 36 with
  // v.x = 0, edge points x = 1/8, corner points x = 2/9: x = (2 + 8/9) / 36 = 13/162.
  const SplineBubble d1 = spline_bubble(unit_cube(), 1);
  EXPECT_TRUE(has_point(d1, Vec3(13.0 / 162.0, 0.5, 0.5), 1e-14));
  // The limit does not depend on the depth: coarse limit points are among the fine ones.
  const SplineBubble d3 = spline_bubble(unit_cube(), 3);
  for (const Vec3& p : d1.positions) EXPECT_TRUE(has_point(d3, p, 1e-12)) << p.transpose();
}

TEST(SplineBubble, LeavesTheDeeplyConcaveCellWhereTheBubbleDoesNot) {
  VerifyOptions o;
  o.check_self_intersection = false;
  o.max_listed = 100000;
  // The cube and the mildly concave cell of data/cells/concave.txt: the limit stays inside
  // (Catmull-Clark shrinks more than the 40% dent).
  EXPECT_TRUE(verify_surface(spline_bubble(unit_cube(), 4).positions,
                             spline_bubble(unit_cube(), 4).triangles, unit_cube(), o)
                  .contained());
  const HexCell mild = cell_file("concave.txt");
  const SplineBubble m = spline_bubble(mild, 4);
  EXPECT_EQ(verify_surface(m.positions, m.triangles, mild, o).vertices_outside, 0);
  // Fig. 1's cell (corner 6 pushed 80% in): the spline leaves it, and only near corner 6.
  const HexCell deep = cell_file("fig01-concave.txt");
  const SplineBubble s = spline_bubble(deep, 4);
  const VerifyReport r = verify_surface(s.positions, s.triangles, deep, o);
  EXPECT_GE(r.vertices_outside, 20);  // 42 of 1538 at depth 4
  for (const int v : r.outside_vertices)
    EXPECT_LT((s.positions[v] - deep.corners[6]).norm(), 0.5) << s.positions[v].transpose();
}

TEST(SplineBubble, RejectsBadDepth) {
  EXPECT_THROW(spline_bubble(unit_cube(), -1), InvalidInput);
  EXPECT_THROW(spline_bubble(unit_cube(), kMaxSplineDepth + 1), InvalidInput);
}

}  // namespace
}  // namespace bubbles::geometry
