// Multi-block fields (flow/multiblock_field): a linear field reproduced exactly across blocks of
// different kinds, hints naming block and cell, the first valid block winning in overlaps with
// and without hints, overset holes (blanked in one block, valid in the next), outside points and
// walls of the block a point left, and the constructor's errors.
#include "flow/multiblock_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "flow/grid_walls.h"
#include "geometry/exceptions.h"

using namespace bubbles;
using namespace bubbles::flow;

namespace {

const Eigen::Matrix3d kA =
    (Eigen::Matrix3d() << 0.3, -1.2, 0.5, 0.7, 0.1, -0.4, -0.2, 0.9, -0.6).finished();
const Vec3 kB(0.25, -1.5, 2.0);
Vec3 linear(const Vec3& x) {
  return kA * x + kB;
}

// A curvilinear block over [x0, x0 + 1] x [0, 1] x [0, 1] with its inside warped (the faces stay
// planes, so two such blocks share their interface exactly).
std::unique_ptr<GridField> curvilinear_block(double x0, int n, Vec3 (*field)(const Vec3&),
                                             std::vector<int> iblank = {}) {
  std::vector<Vec3> pts, vec;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const double x = double(i) / n, y = double(j) / n, z = double(k) / n;
        const double bump = 0.05 * std::sin(M_PI * x) * std::sin(M_PI * y) * std::sin(M_PI * z);
        pts.push_back(Vec3(x0 + x + bump, y + 0.5 * bump, z));
        vec.push_back(field(pts.back()));
      }
  return std::make_unique<CurvilinearGridField>(GridDims{n + 1, n + 1, n + 1}, std::move(pts),
                                                std::move(vec), std::move(iblank));
}

std::unique_ptr<GridField> uniform_block(const Vec3& origin, double h, int n,
                                         Vec3 (*field)(const Vec3&)) {
  std::vector<Vec3> vec;
  for (int k = 0; k <= n; ++k)
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) vec.push_back(field(origin + h * Vec3(i, j, k)));
  return std::make_unique<UniformGridField>(GridDims{n + 1, n + 1, n + 1}, origin,
                                            Vec3::Constant(h), std::move(vec));
}

MultiBlockField make(std::unique_ptr<GridField> a, std::unique_ptr<GridField> b) {
  std::vector<std::unique_ptr<GridField>> blocks;
  blocks.push_back(std::move(a));
  blocks.push_back(std::move(b));
  return MultiBlockField(std::move(blocks));
}

TEST(MultiBlockField, LinearFieldExactAcrossBlocksWithHints) {
  // Curvilinear [0, 1] x [0, 1]^2 and uniform [1, 2] x [0, 1]^2.
  const auto f =
      make(curvilinear_block(0, 5, linear), uniform_block(Vec3(1, 0, 0), 0.25, 4, linear));
  EXPECT_EQ(f.bounds().lo, Vec3(0, 0, 0));
  EXPECT_EQ(f.bounds().hi, Vec3(2, 1, 1));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> ux(0, 2), u01(0, 1);
  std::vector<Vec3> pts;
  for (int s = 0; s < 2000; ++s) pts.push_back(Vec3(ux(rng), u01(rng), u01(rng)));
  for (int s = 0; s < 50; ++s) pts.push_back(Vec3(1, u01(rng), u01(rng)));  // on the interface
  std::vector<Vec3> v(pts.size()), vh(pts.size());
  std::vector<Validity> s(pts.size()), sh(pts.size());
  std::vector<std::int64_t> hints(pts.size(), -1);
  f.sample(pts.data(), pts.size(), v.data(), s.data());
  for (int pass = 0; pass < 2; ++pass) {
    f.sample(pts.data(), pts.size(), vh.data(), sh.data(), hints.data());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      ASSERT_EQ(s[i], Validity::valid) << pts[i].transpose();
      EXPECT_LT((v[i] - linear(pts[i])).lpNorm<Eigen::Infinity>(), 1e-12) << pts[i].transpose();
      EXPECT_EQ(sh[i], Validity::valid);
      EXPECT_EQ(vh[i], v[i]);
      // The hint names the block that holds the point: the curvilinear block up to its warped
      // interior, which at x = 1 is the plane of the interface (block 0 wins there).
      const std::int64_t b = MultiBlockField::hint_block(hints[i]);
      const std::int64_t expected = pts[i].x() <= 0.9 || pts[i].x() == 1 ? 0
                                    : pts[i].x() > 1 + 1e-9              ? 1
                                                                         : b;
      EXPECT_EQ(b, expected) << pts[i].transpose();
      if (b == 0) {
        const std::int64_t c = MultiBlockField::hint_cell(hints[i]);
        EXPECT_GE(c, 0);
        EXPECT_LT(c, f.block(0).cell_count());
      } else {
        EXPECT_EQ(MultiBlockField::hint_cell(hints[i]), -1);  // uniform: no cell hint
      }
    }
  }
  // Hints encode and decode.
  EXPECT_EQ(MultiBlockField::hint_block(MultiBlockField::encode_hint(3, 17)), 3);
  EXPECT_EQ(MultiBlockField::hint_cell(MultiBlockField::encode_hint(3, 17)), 17);
  EXPECT_EQ(MultiBlockField::hint_cell(MultiBlockField::encode_hint(2, -1)), -1);
  EXPECT_EQ(MultiBlockField::hint_block(-1), -1);
  EXPECT_NE(f.describe().find("multi-block field of 2 blocks; [0] curvilinear grid field 6x6x6"),
            std::string::npos)
      << f.describe();
}

Vec3 field_one(const Vec3&) {
  return Vec3(1, 0, 0);
}
Vec3 field_two(const Vec3&) {
  return Vec3(2, 0, 0);
}

// Block 0 = [0, 1]^3 with v = (1, 0, 0), block 1 = [0.5, 1.5] x [0, 1]^2 with v = (2, 0, 0).
TEST(MultiBlockField, FirstValidBlockWinsInOverlaps) {
  const auto f = make(uniform_block(Vec3::Zero(), 0.25, 4, field_one),
                      uniform_block(Vec3(0.5, 0, 0), 0.25, 4, field_two));
  const Vec3 overlap(0.75, 0.5, 0.5), only_b(1.25, 0.5, 0.5);
  Vec3 v;
  Validity s;
  std::int64_t h = MultiBlockField::encode_hint(1, -1);  // a hint naming the second block
  f.sample(&overlap, 1, &v, &s, &h);
  EXPECT_EQ(v, Vec3(1, 0, 0));
  EXPECT_EQ(MultiBlockField::hint_block(h), 0);
  f.sample(&only_b, 1, &v, &s, &h);
  EXPECT_EQ(v, Vec3(2, 0, 0));
  EXPECT_EQ(MultiBlockField::hint_block(h), 1);
  h = MultiBlockField::encode_hint(99, 5);  // garbage: ignored
  f.sample(&overlap, 1, &v, &s, &h);
  EXPECT_EQ(v, Vec3(1, 0, 0));
}

TEST(MultiBlockField, BlankedInOneBlockValidInTheNext) {
  // Block 0 blanks the point (2, 2, 2) of its 4^3 cells: its 8 cells around (0.5, 0.5, 0.5).
  std::vector<int> iblank(125, 1);
  iblank[2 + 5 * (2 + 5 * 2)] = 0;
  std::vector<std::unique_ptr<GridField>> blocks;
  blocks.push_back(curvilinear_block(0, 4, linear, iblank));
  blocks.push_back(uniform_block(Vec3(0.25, 0.25, 0.25), 0.125, 4, linear));  // covers the hole
  const MultiBlockField f(std::move(blocks));
  const Vec3 hole(0.48, 0.52, 0.5);
  Vec3 v;
  Validity s;
  f.sample(&hole, 1, &v, &s);
  EXPECT_EQ(s, Validity::valid);
  EXPECT_LT((v - linear(hole)).norm(), 1e-12);
  // Alone, block 0 says blanked; and blanked when no block holds the point valid.
  std::vector<std::unique_ptr<GridField>> one;
  one.push_back(curvilinear_block(0, 4, linear, iblank));
  const MultiBlockField g(std::move(one));
  g.sample(&hole, 1, &v, &s);
  EXPECT_EQ(s, Validity::blanked);
  EXPECT_EQ(v, Vec3::Zero());
}

// At rest on z = 0, 1 from z = 0.25 up.
Vec3 plate(const Vec3& x) {
  return Vec3(std::min(1.0, 4 * x.z()), 0, 0);
}

// Block 0 at rest on its k- side (a plate), block 1 not: below block 0's plate a point is inside
// an obstacle (from its hint, or by the nearest block), below block 1 and beyond the ends it is
// outside the domain; the interface between the blocks is open.
TEST(MultiBlockField, OutsidePointsTakeTheWallsOfTheBlockTheyLeft) {
  const auto f =
      make(curvilinear_block(0, 4, plate), uniform_block(Vec3(1, 0, 0), 0.25, 4, linear));
  EXPECT_EQ(f.block(0).wall_face_count(GridSide::k_min), 16u);
  EXPECT_FALSE(f.block(1).has_walls());
  EXPECT_FALSE(f.block(0).is_wall({GridSide::i_max, {1, 1}}));  // the interface
  const Vec3 below_plate(0.5, 0.5, -0.1), below_other(1.5, 0.5, -0.1), beyond(2.2, 0.5, 0.5);
  Vec3 v;
  Validity s;
  f.sample(&below_plate, 1, &v, &s);
  EXPECT_EQ(s, Validity::inside_obstacle);
  f.sample(&below_other, 1, &v, &s);
  EXPECT_EQ(s, Validity::outside_domain);
  f.sample(&beyond, 1, &v, &s);
  EXPECT_EQ(s, Validity::outside_domain);
  // A point that was in block 0 near the interface and went below the plate: from its hint.
  Vec3 p(0.9, 0.5, 0.05);
  std::int64_t h = -1;
  f.sample(&p, 1, &v, &s, &h);
  ASSERT_EQ(s, Validity::valid);
  ASSERT_EQ(MultiBlockField::hint_block(h), 0);
  p = Vec3(0.95, 0.5, -0.05);
  f.sample(&p, 1, &v, &s, &h);
  EXPECT_EQ(s, Validity::inside_obstacle);
  EXPECT_EQ(MultiBlockField::hint_block(h), 0);  // kept
  const Vec3 nan = Vec3::Constant(NAN);
  f.sample(&nan, 1, &v, &s);
  EXPECT_EQ(s, Validity::outside_domain);
  // The wall mesh of the blocks: block 0's plate only.
  const WallMesh m = extract_wall_mesh(f);
  EXPECT_EQ(m.triangles.size(), 32u);
  for (int b : m.blocks) EXPECT_EQ(b, 0);
}

TEST(MultiBlockField, RejectsNoBlocksAndNull) {
  EXPECT_THROW(MultiBlockField(std::vector<std::unique_ptr<GridField>>{}), InvalidInput);
  std::vector<std::unique_ptr<GridField>> blocks;
  blocks.push_back(uniform_block(Vec3::Zero(), 1, 1, linear));
  blocks.push_back(nullptr);
  try {
    MultiBlockField f(std::move(blocks));
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("block 1 is null"), std::string::npos) << e.what();
  }
}

}  // namespace
