// flow::PointArrays: a dataset's point arrays interpolated with the field's own cell location and
// trilinear weights (flow/point_arrays.h): exact for an affine array on uniform, rectilinear and
// curvilinear grids, the velocity's weights to the bit, NaN where the field has no valid data, the
// multi-block rule of flow/multiblock_field.h, and surfaces sampled in parallel as one by one.
#include "flow/point_arrays.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>
#include <vector>

#include "flow/analytic.h"
#include "flow/grid_field.h"
#include "flow/multiblock_field.h"
#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"

namespace bubbles::flow {
namespace {

// An affine array a + b . p, with coefficients that are not round numbers.
double affine(const Vec3& p) {
  return 1.25 + 0.731 * p.x() - 2.17 * p.y() + 0.389 * p.z();
}

// One value per grid point, i fastest.
template <class PointAt>
std::vector<double> per_point(const GridDims& d, PointAt point, double (*f)(const Vec3&)) {
  std::vector<double> v;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) v.push_back(f(point(i, j, k)));
  return v;
}

// A swirling vector field given at the points, so that velocity and arrays differ per point.
Vec3 swirl(const Vec3& p) {
  return Vec3(-p.y() + 0.3 * p.z() * p.z(), p.x() + 0.1, 0.5 + std::sin(p.x()));
}

template <class PointAt>
std::vector<Vec3> vectors_at(const GridDims& d, PointAt point) {
  std::vector<Vec3> v;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) v.push_back(swirl(point(i, j, k)));
  return v;
}

const GridDims kDims{6, 5, 4};

Vec3 uniform_point(int i, int j, int k) {
  return Vec3(-1 + 0.4 * i, 0.5 + 0.3 * j, 2 + 0.55 * k);
}

const std::vector<double> kX{-1, -0.7, -0.1, 0.3, 1.2, 1.3}, kY{0, 0.1, 0.5, 1.4, 2},
    kZ{-3, -2.5, -1, 0.25};
Vec3 rect_point(int i, int j, int k) {
  return Vec3(kX[i], kY[j], kZ[k]);
}

// A warped curvilinear grid: a sheared, bent, non-affine map of the index cube (cells stay
// positively oriented).
Vec3 curved_point(int i, int j, int k) {
  const double u = i / 5.0, v = j / 4.0, w = k / 3.0;
  const double r = 1 + u, t = 0.9 * v;
  return Vec3(r * std::cos(t) + 0.1 * w, r * std::sin(t) + 0.05 * u * w, 0.8 * w + 0.1 * u * v);
}

std::shared_ptr<const GridField> uniform_grid(std::vector<int> iblank = {}) {
  return std::make_shared<UniformGridField>(kDims, uniform_point(0, 0, 0), Vec3(0.4, 0.3, 0.55),
                                            vectors_at(kDims, uniform_point), std::move(iblank));
}
std::shared_ptr<const GridField> rect_grid() {
  return std::make_shared<RectilinearGridField>(kX, kY, kZ, vectors_at(kDims, rect_point));
}
std::shared_ptr<const GridField> curved_grid() {
  std::vector<Vec3> pts;
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i) pts.push_back(curved_point(i, j, k));
  return std::make_shared<CurvilinearGridField>(kDims, pts, vectors_at(kDims, curved_point));
}

// Points inside the grid: trilinear images of random cell coordinates of random cells, so that
// they are inside on a curved grid too.
template <class PointAt>
std::vector<Vec3> inside_points(PointAt point, std::size_t n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> t(0, 1);
  std::vector<Vec3> out;
  for (std::size_t s = 0; s < n; ++s) {
    const int i = static_cast<int>(rng() % (kDims[0] - 1)), j = static_cast<int>(rng() % (kDims[1] - 1)),
              k = static_cast<int>(rng() % (kDims[2] - 1));
    geometry::HexCell cell;
    for (int c = 0; c < 8; ++c) {
      const auto& o = geometry::kUnitCubeCorners[c];
      cell.corners[c] = point(i + o[0], j + o[1], k + o[2]);
    }
    out.push_back(geometry::trilinear(cell, t(rng), t(rng), t(rng)));
  }
  return out;
}

struct GridCase {
  const char* name;
  std::shared_ptr<const GridField> (*make)();
  Vec3 (*point)(int, int, int);
};

std::shared_ptr<const GridField> uniform_default() { return uniform_grid(); }

class PointArraysGrids : public ::testing::TestWithParam<GridCase> {};

TEST_P(PointArraysGrids, AnAffineArrayIsExactAndTheVelocityWeightsAreShared) {
  const GridCase& g = GetParam();
  const auto field = g.make();
  PointArrays arrays(field);
  arrays.add("affine", {per_point(kDims, g.point, affine)});
  // The x component of the vectors as an array: interpolated with the velocity's own weights
  // in the velocity's own order, it must be the sampled velocity's x to the last bit.
  std::vector<double> vx;
  for (const Vec3& v : field->vectors()) vx.push_back(v.x());
  arrays.add("vx", {vx});
  ASSERT_EQ(arrays.find("vx"), 1u);
  ASSERT_EQ(arrays.find("nope"), 2u);

  const std::vector<Vec3> pts = inside_points(g.point, 400, 7);
  std::vector<std::vector<double>> values;
  arrays.sample({0, 1}, pts.data(), pts.size(), values);
  ASSERT_EQ(values.size(), 2u);
  std::vector<Vec3> velocity(pts.size());
  std::vector<Validity> validity(pts.size());
  field->sample(pts.data(), pts.size(), velocity.data(), validity.data());
  double worst = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ASSERT_EQ(validity[i], Validity::valid) << g.name << " point " << i;
    worst = std::max(worst, std::abs(values[0][i] - affine(pts[i])));
    EXPECT_EQ(values[1][i], velocity[i].x()) << g.name << " point " << i;
  }
  // Exact to rounding (the curvilinear cell coordinates come from a Newton inversion).
  EXPECT_LT(worst, 1e-12) << g.name;
  // At the grid points themselves the array's own values come back.
  for (int k = 0; k < kDims[2]; ++k)
    for (int j = 0; j < kDims[1]; ++j)
      for (int i = 0; i < kDims[0]; ++i) {
        const Vec3 p = g.point(i, j, k);
        EXPECT_NEAR(arrays.sample(0, {p})[0], affine(p), 1e-12) << g.name << " " << i << j << k;
      }
}

INSTANTIATE_TEST_SUITE_P(AllGrids, PointArraysGrids,
                         ::testing::Values(GridCase{"uniform", uniform_default, uniform_point},
                                           GridCase{"rectilinear", rect_grid, rect_point},
                                           GridCase{"curvilinear", curved_grid, curved_point}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(PointArrays, NoValueOutsideOrInABlankedCell) {
  std::vector<int> iblank(static_cast<std::size_t>(kDims[0] * kDims[1] * kDims[2]), 1);
  iblank[2 + kDims[0] * (2 + kDims[1] * 1)] = 0;  // point (2, 2, 1)
  PointArrays arrays(uniform_grid(iblank));
  arrays.add("affine", {per_point(kDims, uniform_point, affine)});
  const Vec3 centre_of_blanked_cell =
      0.5 * (uniform_point(1, 1, 0) + uniform_point(2, 2, 1));  // cell (1, 1, 0) has (2, 2, 1)
  const Vec3 far_cell = 0.5 * (uniform_point(4, 3, 2) + uniform_point(5, 4, 3));
  const std::vector<double> v =
      arrays.sample(0, {centre_of_blanked_cell, uniform_point(0, 0, 0) - Vec3(1, 0, 0), far_cell,
                        Vec3::Constant(NAN)});
  EXPECT_TRUE(std::isnan(v[0]));
  EXPECT_TRUE(std::isnan(v[1]));
  EXPECT_NEAR(v[2], affine(far_cell), 1e-12);
  EXPECT_TRUE(std::isnan(v[3]));
}

TEST(PointArrays, MultiBlockTakesTheFirstBlockHoldingThePointValid) {
  // Block 0 covers x in [0, 2], block 1 x in [1, 3] (overlapping); block 0 blanks its points with
  // x = 2 so that, in its last column of cells, block 1 gives the value.
  const GridDims d{5, 3, 3};
  auto p0 = [](int i, int j, int k) { return Vec3(0.5 * i, 0.5 * j, 0.5 * k); };
  auto p1 = [](int i, int j, int k) { return Vec3(1 + 0.5 * i, 0.5 * j, 0.5 * k); };
  std::vector<int> blank0(45, 1);
  for (int k = 0; k < 3; ++k)
    for (int j = 0; j < 3; ++j) blank0[4 + 5 * (j + 3 * k)] = 0;
  std::vector<std::unique_ptr<GridField>> blocks;
  blocks.push_back(std::make_unique<UniformGridField>(d, Vec3::Zero(), Vec3::Constant(0.5),
                                                      vectors_at(d, p0), blank0));
  blocks.push_back(std::make_unique<UniformGridField>(d, Vec3(1, 0, 0), Vec3::Constant(0.5),
                                                      vectors_at(d, p1)));
  auto field = std::make_shared<MultiBlockField>(std::move(blocks));
  PointArrays arrays(field);
  // Different constants per block tell which block answered.
  arrays.add("which", {std::vector<double>(45, 10.0), std::vector<double>(45, 20.0)});
  const std::vector<Vec3> pts{Vec3(0.3, 0.4, 0.6), Vec3(1.2, 0.5, 0.5), Vec3(1.75, 0.2, 0.2),
                              Vec3(2.6, 0.9, 0.1), Vec3(3.5, 0.5, 0.5)};
  const std::vector<double> v = arrays.sample(0, pts);
  // (The weights sum to 1 up to rounding.)
  EXPECT_NEAR(v[0], 10.0, 1e-13);  // block 0 only
  EXPECT_NEAR(v[1], 10.0, 1e-13);  // both: the first
  EXPECT_NEAR(v[2], 20.0, 1e-13);  // block 0's cell is blanked there
  EXPECT_NEAR(v[3], 20.0, 1e-13);  // block 1 only
  EXPECT_TRUE(std::isnan(v[4]));
  // The velocity comes from the same blocks (flow/multiblock_field.h).
  std::vector<Vec3> vel(pts.size());
  std::vector<Validity> ok(pts.size());
  field->sample(pts.data(), pts.size(), vel.data(), ok.data());
  EXPECT_EQ(ok[4], Validity::outside_domain);
  GridWeights w;
  ASSERT_TRUE(arrays.locate(pts[2], w));
  EXPECT_EQ(w.block, 1u);
  Vec3 blended = Vec3::Zero();
  for (int c = 0; c < 8; ++c) blended += w.weights[c] * field->block(1).vectors()[w.points[c]];
  EXPECT_EQ(blended, vel[2]);
}

TEST(PointArrays, SurfacesInParallelGiveTheValuesOfOneByOne) {
  const auto field = curved_grid();
  PointArrays arrays(field);
  arrays.add("affine", {per_point(kDims, curved_point, affine)});
  std::vector<double> sq = per_point(kDims, curved_point, [](const Vec3& p) { return p.squaredNorm(); });
  arrays.add("square", {sq});
  std::vector<std::vector<Vec3>> surfaces;
  for (unsigned s = 0; s < 40; ++s) surfaces.push_back(inside_points(curved_point, 50 + s, s));
  surfaces.back().push_back(Vec3(100, 0, 0));  // outside: NaN
  std::vector<const std::vector<Vec3>*> ptrs;
  for (const auto& s : surfaces) ptrs.push_back(&s);
  std::vector<std::vector<double>> one, two;
  arrays.sample_surfaces({1, 0}, ptrs, one, 1);
  arrays.sample_surfaces({1, 0}, ptrs, two, 2);
  ASSERT_EQ(one.size(), 2u);
  std::size_t at = 0;
  for (const auto& s : surfaces) {
    const std::vector<double> a = arrays.sample(0, s), q = arrays.sample(1, s);
    for (std::size_t i = 0; i < s.size(); ++i, ++at) {
      if (std::isnan(a[i])) {
        EXPECT_TRUE(std::isnan(one[1][at]) && std::isnan(two[1][at]));
        continue;
      }
      EXPECT_EQ(one[1][at], a[i]);
      EXPECT_EQ(one[0][at], q[i]);
      EXPECT_EQ(two[1][at], a[i]);
      EXPECT_EQ(two[0][at], q[i]);
    }
  }
  EXPECT_EQ(at, one[0].size());
  EXPECT_TRUE(std::isnan(one[0].back()));
}

TEST(PointArrays, RejectsWhatCannotCarryArrays) {
  EXPECT_THROW(PointArrays(nullptr), InvalidInput);
  EXPECT_THROW(PointArrays(make_analytic_field("uniform", {})), InvalidInput);
  PointArrays arrays(uniform_grid());
  const std::size_t n = static_cast<std::size_t>(kDims[0] * kDims[1] * kDims[2]);
  EXPECT_THROW(arrays.add("", {std::vector<double>(n, 0.0)}), InvalidInput);
  EXPECT_THROW(arrays.add("short", {std::vector<double>(n - 1, 0.0)}), InvalidInput);
  EXPECT_THROW(arrays.add("blocks", {std::vector<double>(n), std::vector<double>(n)}),
               InvalidInput);
  arrays.add("a", {std::vector<double>(n, 1.0)});
  EXPECT_THROW(arrays.add("a", {std::vector<double>(n, 1.0)}), InvalidInput);
  EXPECT_EQ(arrays.names_text(), "a");
  std::vector<std::vector<double>> v;
  const Vec3 p = uniform_point(1, 1, 1);
  EXPECT_THROW(arrays.sample({1}, &p, 1, v), InvalidInput);
}

}  // namespace
}  // namespace bubbles::flow
