// Gridded fields (flow/grid_field): affine fields reproduced exactly on every grid kind (the
// interpolation is isoparametric, so this holds on warped curvilinear cells too), second-order
// convergence for a quadratic field, outside and blanked points, hints, curvilinear location
// (Newton inversion of geometry::trilinear, tested itself in tests/geometry/hex_cell_test.cpp),
// batch = point-by-point, and the constructors' errors.
#include "flow/grid_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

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
Vec3 quadratic(const Vec3& x) {
  return Vec3(x.y() * x.z(), x.x() * x.x() - x.z(), x.x() * x.y() + x.z() * x.z());
}

// An affine map of the index space: rotated, sheared and scaled cells (all parallelepipeds).
Vec3 affine_grid(int i, int j, int k) {
  const Eigen::Matrix3d M =
      (Eigen::Matrix3d() << 0.9, 0.3, -0.1, -0.2, 0.7, 0.25, 0.15, -0.1, 1.1).finished();
  return M * Vec3(i, j, k) * 0.2 + Vec3(1, -2, 0.5);
}

// A smooth warp of [0, 1]^3 (bent, twisted), one-to-one, so that the cells of a grid on it are
// non-affine hexahedra.
Vec3 warp(double x, double y, double z) {
  const double t = 0.4 * z;  // a twist about the z axis growing with z
  const double bx = x + 0.08 * std::sin(3 * y + 1) * std::cos(2 * z);
  const double by = y + 0.08 * std::sin(2 * x + 2 * z);
  const double bz = z + 0.06 * std::sin(3 * x) * std::sin(2 * y + 0.5);
  return Vec3(std::cos(t) * bx - std::sin(t) * by, std::sin(t) * bx + std::cos(t) * by, bz);
}
// The warped grid's point (i, j, k) with n cells per axis.
Vec3 warped_grid(int i, int j, int k, int n) {
  return warp(double(i) / n, double(j) / n, double(k) / n);
}

template <class Position>
CurvilinearGridField make_curvilinear(GridDims d, Position pos, Vec3 (*field)(const Vec3&),
                                      std::vector<int> iblank = {}) {
  std::vector<Vec3> points, vectors;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i) {
        points.push_back(pos(i, j, k));
        vectors.push_back(field(points.back()));
      }
  return CurvilinearGridField(d, std::move(points), std::move(vectors), std::move(iblank));
}

CurvilinearGridField warped_field(int n, Vec3 (*field)(const Vec3&), std::vector<int> iblank = {}) {
  return make_curvilinear(
      {n + 1, n + 1, n + 1}, [n](int i, int j, int k) { return warped_grid(i, j, k, n); }, field,
      std::move(iblank));
}

// Random points inside a curvilinear grid: a random cell, random cell coordinates.
std::vector<Vec3> points_in(const CurvilinearGridField& f, std::size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<Vec3> out;
  for (std::size_t s = 0; s < count; ++s) {
    std::array<int, 3> c;
    for (std::size_t a = 0; a < 3; ++a)
      c[a] = std::uniform_int_distribution<int>(0, f.dims()[a] - 2)(rng);
    out.push_back(geometry::trilinear(f.corners(c), Vec3(u01(rng), u01(rng), u01(rng))));
  }
  return out;
}

double max_error(const VectorField& f, const std::vector<Vec3>& pts, Vec3 (*exact)(const Vec3&)) {
  std::vector<Vec3> v(pts.size());
  std::vector<Validity> s(pts.size());
  f.sample(pts.data(), pts.size(), v.data(), s.data());
  double e = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(s[i], Validity::valid) << f.describe() << " at " << pts[i].transpose();
    e = std::max(e, (v[i] - exact(pts[i])).lpNorm<Eigen::Infinity>());
  }
  return e;
}

// ---- Uniform and rectilinear -------------------------------------------------------------------

UniformGridField uniform_linear() {
  const GridDims d{6, 5, 7};
  const Vec3 origin(-1, 0.5, 2), spacing(0.3, 0.25, -0.2);  // a flipped z axis
  std::vector<Vec3> v;
  for (int k = 0; k < d[2]; ++k)
    for (int j = 0; j < d[1]; ++j)
      for (int i = 0; i < d[0]; ++i)
        v.push_back(linear(origin + Vec3(i * spacing.x(), j * spacing.y(), k * spacing.z())));
  return UniformGridField(d, origin, spacing, v);
}

RectilinearGridField rectilinear_linear(std::vector<int> iblank = {}) {
  const std::vector<double> x{-1, -0.9, -0.5, 0.2, 0.25, 1.0}, y{0, 0.1, 0.7, 0.8},
      z{2, 2.05, 2.5, 3.5, 3.6};
  std::vector<Vec3> v;
  for (double zz : z)
    for (double yy : y)
      for (double xx : x) v.push_back(linear(Vec3(xx, yy, zz)));
  return RectilinearGridField(x, y, z, v, std::move(iblank));
}

std::vector<Vec3> points_in_box(const Bounds& b, std::size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < count; ++i) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(b.lo[a], b.hi[a])(rng);
    out.push_back(p);
  }
  return out;
}

TEST(UniformGridField, ReproducesLinearFieldExactly) {
  const auto f = uniform_linear();
  EXPECT_NEAR(f.bounds().lo.z(), 0.8, 1e-15);
  EXPECT_NEAR(f.bounds().hi.z(), 2.0, 1e-15);
  auto pts = points_in_box(f.bounds(), 2000, 1);
  pts.push_back(f.bounds().lo);  // corners of the box are inside
  pts.push_back(f.bounds().hi);
  EXPECT_LT(max_error(f, pts, linear), 1e-12);
}

TEST(RectilinearGridField, ReproducesLinearFieldExactlyOnUnevenSpacing) {
  const auto f = rectilinear_linear();
  auto pts = points_in_box(f.bounds(), 2000, 2);
  pts.push_back(f.bounds().lo);
  pts.push_back(f.bounds().hi);
  EXPECT_LT(max_error(f, pts, linear), 1e-12);
}

TEST(RectilinearGridField, HintsGiveTheSameAnswer) {
  const auto f = rectilinear_linear();
  const auto pts = points_in_box(f.bounds(), 500, 3);
  std::vector<Vec3> a(pts.size()), b(pts.size());
  std::vector<Validity> sa(pts.size()), sb(pts.size());
  std::vector<std::int64_t> hints(pts.size(), 0);  // a far cell for most points
  f.sample(pts.data(), pts.size(), a.data(), sa.data());
  f.sample(pts.data(), pts.size(), b.data(), sb.data(), hints.data());
  f.sample(pts.data(), pts.size(), b.data(), sb.data(), hints.data());  // now the right cells
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(sb[i], Validity::valid);
    EXPECT_EQ(a[i], b[i]);
  }
}

TEST(GridFields, OutsidePointsAreOutsideDomain) {
  const auto u = uniform_linear();
  const auto r = rectilinear_linear();
  const auto c = warped_field(4, linear);
  for (const VectorField* f :
       {static_cast<const VectorField*>(&u), static_cast<const VectorField*>(&r),
        static_cast<const VectorField*>(&c)}) {
    const Bounds b = f->bounds();
    const Vec3 mid = 0.5 * (b.lo + b.hi), size = b.hi - b.lo;
    std::vector<Vec3> pts;
    for (int a = 0; a < 3; ++a) {
      pts.push_back(mid + 0.51 * size[a] * Vec3::Unit(a));
      pts.push_back(mid - 0.51 * size[a] * Vec3::Unit(a));
    }
    pts.push_back(Vec3::Constant(NAN));
    pts.push_back(b.hi + Vec3::Constant(1e-3));
    std::vector<Vec3> v(pts.size(), Vec3::Ones());
    std::vector<Validity> s(pts.size());
    std::vector<std::int64_t> hints(pts.size(), 0);
    f->sample(pts.data(), pts.size(), v.data(), s.data(), hints.data());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      EXPECT_EQ(s[i], Validity::outside_domain) << f->describe() << " at " << pts[i].transpose();
      EXPECT_EQ(v[i], Vec3::Zero());
    }
  }
}

TEST(RectilinearGridField, BlankedCellsReportBlanked) {
  std::vector<int> iblank(6 * 4 * 5, 1);
  iblank[0] = 0;  // point (0, 0, 0): only cell (0, 0, 0) touches it
  const auto f = rectilinear_linear(iblank);
  Vec3 v;
  Validity s;
  const Vec3 in_blanked(-0.95, 0.05, 2.02), elsewhere(0.5, 0.5, 3);
  f.sample(&in_blanked, 1, &v, &s);
  EXPECT_EQ(s, Validity::blanked);
  EXPECT_EQ(v, Vec3::Zero());
  f.sample(&elsewhere, 1, &v, &s);
  EXPECT_EQ(s, Validity::valid);
}

// ---- Curvilinear ---------------------------------------------------------------------------

TEST(CurvilinearGridField, ReproducesLinearFieldExactlyOnAffineGrid) {
  const auto f = make_curvilinear({7, 6, 5}, affine_grid, linear);
  EXPECT_LT(max_error(f, points_in(f, 2000, 4), linear), 1e-12);
}

// Isoparametric interpolation: p = sum w_c x_c and v = sum w_c (A x_c + b) = A p + b, so a
// linear field is exact even on non-affine cells, up to the Newton tolerance.
TEST(CurvilinearGridField, ReproducesLinearFieldOnWarpedGrid) {
  const auto f = warped_field(8, linear);
  EXPECT_LT(max_error(f, points_in(f, 2000, 5), linear), 1e-12);
}

TEST(CurvilinearGridField, QuadraticFieldConvergesAtSecondOrder) {
  double previous = 0;
  for (int n : {4, 8, 16}) {
    const auto f = warped_field(n, quadratic);
    // The same physical points for every n, clear of the boundary (whose discrete shape changes
    // with n).
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(0.05, 0.95);
    std::vector<Vec3> pts;
    for (int s = 0; s < 500; ++s) pts.push_back(warp(u(rng), u(rng), u(rng)));
    const double e = max_error(f, pts, quadratic);
    if (previous > 0) {
      EXPECT_GT(previous / e, 3.0) << "n = " << n;  // 4 for second order
      EXPECT_LT(previous / e, 5.5) << "n = " << n;
    }
    previous = e;
  }
}

// corners() is in VTK order: corner c is grid point (i, j, k) + kUnitCubeCorners[c], so the one
// trilinear map sends each corner of the unit cube to its grid point, and locating a grid point
// gives the vector stored there.
TEST(CurvilinearGridField, CornersAreInVtkOrder) {
  const auto f = warped_field(3, quadratic);
  const std::array<int, 3> cell{1, 0, 2};
  const geometry::HexCell c = f.corners(cell);
  for (std::size_t i = 0; i < 8; ++i) {
    const auto& b = geometry::kUnitCubeCorners[i];
    const std::array<int, 3> ijk{cell[0] + b[0], cell[1] + b[1], cell[2] + b[2]};
    EXPECT_EQ(c.corners[i], f.grid_point(ijk)) << i;
    EXPECT_EQ(geometry::trilinear(c, b[0], b[1], b[2]), f.grid_point(ijk)) << i;
    Vec3 v;
    Validity s;
    const Vec3 p = f.grid_point(ijk);
    f.sample(&p, 1, &v, &s);
    ASSERT_EQ(s, Validity::valid);
    EXPECT_LT((v - quadratic(p)).lpNorm<Eigen::Infinity>(), 1e-12) << i;
  }
}

TEST(CurvilinearGridField, LocatesTheCellOfRandomPoints) {
  const int n = 8;
  const auto f = warped_field(n, linear);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u01(0.001, 0.999);  // clear of shared faces
  for (int s = 0; s < 1000; ++s) {
    const std::array<int, 3> c{int(rng() % n), int(rng() % n), int(rng() % n)};
    const Vec3 uvw(u01(rng), u01(rng), u01(rng));
    const Vec3 p = geometry::trilinear(f.corners(c), uvw);
    CellLocation loc;
    ASSERT_TRUE(f.locate(p, loc));
    EXPECT_EQ(loc.cell, c);
    EXPECT_LT((loc.uvw - uvw).norm(), 1e-10);
    // From a far hint (the opposite corner cell) the walk still finds it.
    CellLocation from_far;
    ASSERT_TRUE(f.locate(p, from_far, f.cell_index({n - 1 - c[0], n - 1 - c[1], n - 1 - c[2]})));
    EXPECT_EQ(from_far.cell, c);
  }
}

TEST(CurvilinearGridField, HintsGiveTheSameAnswer) {
  const auto f = warped_field(8, quadratic);
  auto pts = points_in(f, 1000, 8);
  std::vector<Vec3> plain(pts.size()), hinted(pts.size());
  std::vector<Validity> sp(pts.size()), sh(pts.size());
  std::vector<std::int64_t> hints(pts.size(), -1);
  f.sample(pts.data(), pts.size(), plain.data(), sp.data());
  f.sample(pts.data(), pts.size(), hinted.data(), sh.data(), hints.data());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(sh[i], sp[i]);
    EXPECT_LT((hinted[i] - plain[i]).norm(), 1e-12);
    EXPECT_GE(hints[i], 0);
  }
  // Move every point a little (a corner after one step): the cached cell or a neighbour holds it.
  for (auto& p : pts) p += Vec3(0.01, -0.005, 0.008);
  f.sample(pts.data(), pts.size(), plain.data(), sp.data());
  f.sample(pts.data(), pts.size(), hinted.data(), sh.data(), hints.data());
  // And from a far, stale hint for every point.
  std::vector<std::int64_t> far(pts.size(), f.cell_count() - 1);
  std::vector<Vec3> from_far(pts.size());
  std::vector<Validity> sf(pts.size());
  f.sample(pts.data(), pts.size(), from_far.data(), sf.data(), far.data());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(sh[i], sp[i]);
    EXPECT_EQ(sf[i], sp[i]);
    if (sp[i] != Validity::valid) continue;
    EXPECT_LT((hinted[i] - plain[i]).norm(), 1e-12);
    EXPECT_LT((from_far[i] - plain[i]).norm(), 1e-12);
  }
}

TEST(CurvilinearGridField, BatchEqualsPointByPoint) {
  const auto f = warped_field(6, quadratic);
  auto pts = points_in(f, 300, 9);
  pts.push_back(Vec3(5, 5, 5));  // one outside
  std::vector<Vec3> batch(pts.size());
  std::vector<Validity> sb(pts.size());
  f.sample(pts.data(), pts.size(), batch.data(), sb.data());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    Vec3 v;
    Validity s;
    f.sample(&pts[i], 1, &v, &s);
    EXPECT_EQ(s, sb[i]);
    EXPECT_EQ(v, batch[i]);
  }
}

TEST(CurvilinearGridField, BlankedCornerBlanksItsCells) {
  const int n = 4;
  std::vector<int> iblank((n + 1) * (n + 1) * (n + 1), 1);
  iblank[2 + (n + 1) * (2 + (n + 1) * 2)] = 0;  // point (2, 2, 2)
  const auto f = warped_field(n, linear, iblank);
  const Vec3 centre(0.5, 0.5, 0.5);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 p = geometry::trilinear(f.corners({i, j, k}), centre);
        Vec3 v;
        Validity s;
        f.sample(&p, 1, &v, &s);
        const bool touches = (i == 1 || i == 2) && (j == 1 || j == 2) && (k == 1 || k == 2);
        EXPECT_EQ(s, touches ? Validity::blanked : Validity::valid) << i << " " << j << " " << k;
      }
}

TEST(GridFields, ConstructorsRejectBadInput) {
  const std::vector<Vec3> v8(8, Vec3::Ones());
  EXPECT_THROW(UniformGridField({2, 2, 2}, Vec3::Zero(), Vec3(1, 0, 1), v8), InvalidInput);
  EXPECT_THROW(UniformGridField({2, 2, 1}, Vec3::Zero(), Vec3::Ones(), v8), InvalidInput);
  EXPECT_THROW(UniformGridField({2, 2, 3}, Vec3::Zero(), Vec3::Ones(), v8), InvalidInput);
  std::vector<Vec3> bad = v8;
  bad[3] = Vec3(NAN, 0, 0);
  EXPECT_THROW(UniformGridField({2, 2, 2}, Vec3::Zero(), Vec3::Ones(), bad), InvalidInput);
  std::vector<int> iblank(8, 1);
  iblank[3] = 0;  // NaN is fine where blanked
  EXPECT_NO_THROW(UniformGridField({2, 2, 2}, Vec3::Zero(), Vec3::Ones(), bad, iblank));
  EXPECT_THROW(UniformGridField({2, 2, 2}, Vec3::Zero(), Vec3::Ones(), v8, {1, 1}), InvalidInput);
  EXPECT_THROW(RectilinearGridField({0, 1}, {0, 0}, {0, 1}, v8), InvalidInput);
  EXPECT_THROW(RectilinearGridField({1, 0}, {0, 1}, {0, 1}, v8), InvalidInput);
  EXPECT_THROW(RectilinearGridField({0, NAN}, {0, 1}, {0, 1}, v8), InvalidInput);
  std::vector<Vec3> pts(8, Vec3::Zero());
  EXPECT_THROW(CurvilinearGridField({2, 2, 2}, std::vector<Vec3>(7), v8), InvalidInput);
  pts[5] = Vec3(INFINITY, 0, 0);
  try {
    CurvilinearGridField({2, 2, 2}, pts, v8);
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("point 5"), std::string::npos) << e.what();
  }
}

TEST(GridFields, Describe) {
  EXPECT_NE(uniform_linear().describe().find("uniform grid field 6x5x7"), std::string::npos);
  EXPECT_NE(rectilinear_linear().describe().find("rectilinear grid field 6x4x5"),
            std::string::npos);
  EXPECT_NE(warped_field(3, linear).describe().find("curvilinear grid field 4x4x4"),
            std::string::npos);
}

}  // namespace
