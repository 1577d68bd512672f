// The real datasets of data/real become fields (io/grid_fields): the blunt fin (PLOT3D,
// curvilinear) and the carotid (VTK, uniform) reproduce their stored vectors at the grid points,
// are valid with speeds in the ranges of SOURCES.md inside, and outside_domain beyond their box.
#include "io/grid_fields.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "io/plot3d.h"
#include "io/vtk_legacy.h"

namespace bubbles::io {
namespace {

const std::string kData = std::string(BUBBLES_SOURCE_DIR) + "/data/real/";

// Samples `f` at every grid point of `block` and compares with the stored vectors.
void expect_reproduces_grid_points(const flow::VectorField& f, const StructuredBlock& block) {
  std::vector<Vec3> pts;
  for (int k = 0; k < block.dims[2]; ++k)
    for (int j = 0; j < block.dims[1]; ++j)
      for (int i = 0; i < block.dims[0]; ++i) pts.push_back(block.point(i, j, k));
  std::vector<Vec3> v(pts.size());
  std::vector<flow::Validity> s(pts.size());
  std::vector<std::int64_t> hints(pts.size(), -1);
  f.sample(pts.data(), pts.size(), v.data(), s.data(), hints.data());
  double scale = 0;
  for (const Vec3& q : block.vectors) scale = std::max(scale, q.norm());
  std::size_t bad = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (s[i] != flow::Validity::valid || (v[i] - block.vectors[i]).norm() > 1e-9 * scale) {
      if (++bad <= 5)
        ADD_FAILURE() << f.describe() << ": point " << i << " " << flow::to_string(s[i]) << " "
                      << v[i].transpose() << " vs stored " << block.vectors[i].transpose();
    }
  }
  EXPECT_EQ(bad, 0u);
}

// Random points of the grid's domain: random cell, random cell coordinates, mapped as the field
// maps them (for a uniform grid this is just a random point of the box).
std::vector<Vec3> random_domain_points(const StructuredBlock& b, std::size_t count) {
  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u01(0, 1);
  std::vector<Vec3> out;
  for (std::size_t n = 0; n < count; ++n) {
    std::array<int, 3> c;
    for (std::size_t a = 0; a < 3; ++a)
      c[a] = std::uniform_int_distribution<int>(0, b.dims[a] - 2)(rng);
    flow::CellCorners corners;
    for (int q = 0; q < 8; ++q)
      corners[static_cast<std::size_t>(q)] =
          b.point(c[0] + (q & 1), c[1] + ((q >> 1) & 1), c[2] + ((q >> 2) & 1));
    out.push_back(flow::trilinear_map(corners, Vec3(u01(rng), u01(rng), u01(rng))));
  }
  return out;
}

void expect_valid_with_speeds_up_to(const flow::VectorField& f, const std::vector<Vec3>& pts,
                                    double max_speed) {
  std::vector<Vec3> v(pts.size());
  std::vector<flow::Validity> s(pts.size());
  f.sample(pts.data(), pts.size(), v.data(), s.data());
  double top = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    EXPECT_EQ(s[i], flow::Validity::valid) << pts[i].transpose();
    top = std::max(top, v[i].norm());
  }
  EXPECT_LE(top, max_speed);
  EXPECT_GT(top, 0.2 * max_speed);  // the field is not silently zero
}

void expect_outside_beyond_bounds(const flow::VectorField& f) {
  const flow::Bounds b = f.bounds();
  const Vec3 mid = 0.5 * (b.lo + b.hi), size = b.hi - b.lo;
  std::vector<Vec3> pts;
  for (int a = 0; a < 3; ++a) {
    pts.push_back(mid + 0.501 * size[a] * Vec3::Unit(a));
    pts.push_back(mid - 0.501 * size[a] * Vec3::Unit(a));
  }
  pts.push_back(b.hi + 0.01 * size);
  std::vector<Vec3> v(pts.size());
  std::vector<flow::Validity> s(pts.size());
  f.sample(pts.data(), pts.size(), v.data(), s.data());
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_EQ(s[i], flow::Validity::outside_domain) << pts[i].transpose();
}

TEST(GridFieldsReal, BluntFin) {
  const StructuredDataset d = read_plot3d(kData + "bluntfinxyz.bin", kData + "bluntfinq.bin");
  ASSERT_EQ(d.blocks.size(), 1u);
  const auto f = make_grid_field(d);
  ASSERT_NE(dynamic_cast<const flow::CurvilinearGridField*>(f.get()), nullptr);
  // SOURCES.md: x from -7.82 to 14.36, y from 0 to 8.33, z from 0 to 5.72; |v| up to 3.12.
  EXPECT_NEAR(f->bounds().lo.x(), -7.82, 0.01);
  EXPECT_NEAR(f->bounds().hi.x(), 14.36, 0.01);
  EXPECT_NEAR(f->bounds().hi.y(), 8.33, 0.01);
  EXPECT_NEAR(f->bounds().hi.z(), 5.72, 0.01);
  expect_reproduces_grid_points(*f, d.blocks[0]);
  expect_valid_with_speeds_up_to(*f, random_domain_points(d.blocks[0], 5000), 3.125);
  expect_outside_beyond_bounds(*f);
}

TEST(GridFieldsReal, Carotid) {
  const StructuredDataset d = read_vtk_legacy(kData + "carotid.vtk.gz");
  const auto f = make_grid_field(d);
  ASSERT_NE(dynamic_cast<const flow::UniformGridField*>(f.get()), nullptr);
  // SOURCES.md: 76 x 49 x 45, origin (100, 80, 1), spacing 1; |v| reaches 22.7.
  EXPECT_EQ(f->bounds().lo, Vec3(100, 80, 1));
  EXPECT_EQ(f->bounds().hi, Vec3(175, 128, 45));
  expect_reproduces_grid_points(*f, d.blocks[0]);
  expect_valid_with_speeds_up_to(*f, random_domain_points(d.blocks[0], 5000), 22.75);
  expect_outside_beyond_bounds(*f);
}

TEST(GridFieldsReal, RejectsWhatIsNotASingleBlockField) {
  StructuredDataset two;
  two.blocks.resize(2);
  try {
    make_grid_field(two);
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("2 blocks"), std::string::npos) << e.what();
  }
  StructuredBlock no_vectors;
  no_vectors.dims = {2, 2, 2};
  EXPECT_THROW(make_grid_field(no_vectors), InvalidInput);
  StructuredBlock rect;
  rect.kind = StructuredBlock::Kind::rectilinear;
  rect.dims = {2, 2, 2};
  rect.x_coords = {1, 0};  // decreasing
  rect.y_coords = rect.z_coords = {0, 1};
  rect.vectors.assign(8, Vec3::Zero());
  EXPECT_THROW(make_grid_field(rect), InvalidInput);
}

}  // namespace
}  // namespace bubbles::io
