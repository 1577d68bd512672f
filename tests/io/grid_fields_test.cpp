// The real datasets of data/real become fields (io/grid_fields): the blunt fin (PLOT3D,
// curvilinear) and the carotid (VTK, uniform) reproduce their stored vectors at the grid points,
// are valid with speeds in the ranges of SOURCES.md inside, and outside_domain beyond their box
// except beyond the blunt fin's walls (its fin and plate, found from the data); a two-block
// PLOT3D file becomes a multi-block field that reproduces a linear field across both blocks.
#include "io/grid_fields.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>
#include <vector>

#include "flow/grid_walls.h"
#include "flow/multiblock_field.h"
#include "flow/scene_objects.h"
#include "flow/simulation.h"
#include "geometry/exceptions.h"
#include "io/plot3d.h"
#include "io/scene.h"
#include "io/scene_writer.h"
#include "io/vtk_legacy.h"
#include "tests/support/plot3d_writer.h"
#include "tests/support/temp_dir_test.h"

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
    geometry::HexCell cell;
    for (std::size_t q = 0; q < 8; ++q) {
      const auto& d = geometry::kUnitCubeCorners[q];
      cell.corners[q] = b.point(c[0] + d[0], c[1] + d[1], c[2] + d[2]);
    }
    out.push_back(geometry::trilinear(cell, Vec3(u01(rng), u01(rng), u01(rng))));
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

// Points beyond the middle of each side of the box (x+, x-, y+, y-, z+, z-) and beyond its top
// corner: outside_domain unless `expected` says otherwise.
void expect_beyond_bounds(const flow::VectorField& f,
                          std::vector<flow::Validity> expected =
                              std::vector<flow::Validity>(7, flow::Validity::outside_domain)) {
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
    EXPECT_EQ(s[i], expected[i]) << pts[i].transpose() << ": " << flow::to_string(s[i]);
}

// The wall rule checked against the stored vectors, face by face: a face is a wall exactly when
// its 4 points are slower than 1e-3 of the largest speed.
void expect_face_rule_holds(const flow::GridField& f, const StructuredBlock& b) {
  double top = 0;
  for (const Vec3& v : b.vectors) top = std::max(top, v.norm());
  EXPECT_EQ(f.max_speed(), top);
  for (int side = 0; side < 6; ++side) {
    const auto s = static_cast<flow::GridSide>(side);
    const int a = side / 2, o0 = a == 0 ? 1 : 0, o1 = a == 2 ? 1 : 2;
    const auto n = f.boundary_cells(s);
    std::size_t walls = 0;
    for (int v = 0; v < n[1]; ++v)
      for (int u = 0; u < n[0]; ++u) {
        bool slow = true;
        for (int c = 0; c < 4; ++c) {
          std::array<int, 3> ijk{};
          ijk[std::size_t(a)] = side % 2 ? b.dims[std::size_t(a)] - 1 : 0;
          ijk[std::size_t(o0)] = u + (c & 1);
          ijk[std::size_t(o1)] = v + (c >> 1);
          slow = slow && b.vectors[b.index(ijk[0], ijk[1], ijk[2])].norm() < 1e-3 * top;
        }
        EXPECT_EQ(f.is_wall({s, {u, v}}), slow) << flow::to_string(s) << " " << u << " " << v;
        walls += slow;
      }
    EXPECT_EQ(f.wall_face_count(s), walls);
  }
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
  // Beyond y- (y < 0 at the box's middle x = 3.27) is inside the fin, beyond z- under the plate.
  using V = flow::Validity;
  expect_beyond_bounds(*f,
                       {V::outside_domain, V::outside_domain, V::outside_domain, V::inside_obstacle,
                        V::outside_domain, V::inside_obstacle, V::outside_domain});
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
  const auto& g = dynamic_cast<const flow::GridField&>(*f);
  std::cout << "carotid: max speed " << g.max_speed() << "; wall faces per side:";
  for (int side = 0; side < 6; ++side) {
    const auto s = static_cast<flow::GridSide>(side);
    const auto n = g.boundary_cells(s);
    std::cout << " " << flow::to_string(s) << " " << g.wall_face_count(s) << "/" << n[0] * n[1];
  }
  std::cout << "\n";
  // Around the vessels the box holds tissue at rest (below 1e-3 of the top speed), so most of
  // each side is a wall and the faces where the vessels cross it are open; beyond y- the
  // middle of the side is such an opening.
  expect_face_rule_holds(g, d.blocks[0]);
  EXPECT_GT(g.wall_face_count(flow::GridSide::k_max), 3500u);
  EXPECT_LT(g.wall_face_count(flow::GridSide::j_min), 1800u);
  using V = flow::Validity;
  expect_beyond_bounds(
      *f, {V::inside_obstacle, V::inside_obstacle, V::inside_obstacle, V::outside_domain,
           V::inside_obstacle, V::inside_obstacle, V::inside_obstacle});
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

// The blunt fin's walls from its data (WallOptions defaults): every face of j- (the fin: a
// quarter circle of radius 0.5 about (0.5, 0), then the flat side y = 0.5) and of k- (the plate
// z = 0) is at rest; i- (the symmetry plane y = 0 ahead of the fin), i+ (outflow x = 14.36),
// j+ (far field) and k+ (top) are open.
TEST(GridFieldsReal, BluntFinWallsAreTheFinAndThePlate) {
  const StructuredDataset d = read_plot3d(kData + "bluntfinxyz.bin", kData + "bluntfinq.bin");
  const auto f = make_grid_field(d);
  std::cout << "blunt fin: max speed " << f->max_speed() << "; wall faces per side:";
  for (int side = 0; side < 6; ++side) {
    const auto s = static_cast<flow::GridSide>(side);
    const auto n = f->boundary_cells(s);
    std::cout << " " << flow::to_string(s) << " " << f->wall_face_count(s) << "/" << n[0] * n[1];
    const bool wall = s == flow::GridSide::j_min || s == flow::GridSide::k_min;
    EXPECT_EQ(f->wall_face_count(s), wall ? std::size_t(n[0]) * std::size_t(n[1]) : 0u)
        << flow::to_string(s);
  }
  std::cout << "\n";
  EXPECT_EQ(f->wall_face_count(flow::GridSide::j_min), 39u * 31u);
  EXPECT_EQ(f->wall_face_count(flow::GridSide::k_min), 39u * 31u);
  EXPECT_NEAR(f->max_speed(), 3.12, 0.005);  // SOURCES.md
  expect_face_rule_holds(*f, d.blocks[0]);

  using V = flow::Validity;
  auto at = [&](const Vec3& p, std::int64_t* hint = nullptr) {
    Vec3 v;
    V s;
    f->sample(&p, 1, &v, &s, hint);
    return s;
  };
  // Without hints (the nearest boundary face decides).
  EXPECT_EQ(at(Vec3(3, 0.25, 2)), V::inside_obstacle);   // inside the fin's flat part
  EXPECT_EQ(at(Vec3(0.3, 0.1, 4)), V::inside_obstacle);  // inside the rounded nose
  EXPECT_EQ(at(Vec3(5, 3, -0.1)), V::inside_obstacle);   // under the plate
  EXPECT_EQ(at(Vec3(-3, -0.1, 1)), V::outside_domain);   // across the symmetry plane
  EXPECT_EQ(at(Vec3(14.5, 3, 2)), V::outside_domain);    // past the outflow
  EXPECT_EQ(at(Vec3(5, 3, 5.8)), V::outside_domain);     // above the top
  EXPECT_EQ(at(Vec3(-7.9, 4, 2)), V::outside_domain);    // upstream of the far field
  // With hints: a point beside the fin, then through its side; one above the plate, then under.
  std::int64_t hint = -1;
  ASSERT_EQ(at(Vec3(3, 0.56, 2), &hint), V::valid);
  EXPECT_EQ(at(Vec3(3, 0.45, 2), &hint), V::inside_obstacle);
  hint = -1;
  ASSERT_EQ(at(Vec3(5, 3, 0.02), &hint), V::valid);
  EXPECT_EQ(at(Vec3(5, 3, -0.02), &hint), V::inside_obstacle);
  hint = -1;
  ASSERT_EQ(at(Vec3(14.3, 3, 2), &hint), V::valid);
  EXPECT_EQ(at(Vec3(14.4, 3, 2), &hint), V::outside_domain);

  // The wall mesh: the fin's triangles on its profile, the plate's at z = 0, normals into the
  // fluid (away from the fin's inside, up from the plate).
  const flow::WallMesh m = flow::extract_wall_mesh(*f);
  std::cout << "blunt fin wall mesh: " << m.positions.size() << " vertices, " << m.triangles.size()
            << " triangles\n";
  // Two triangles per wall face, but for 77 of zero area: in the plate's first row of faces
  // (cell j = 0) the points j = 0 and j = 1 coincide at k = 0 for i >= 1 (the grid's corner
  // where plate and fin meet), and those triangles are left out.
  EXPECT_EQ(m.triangles.size(), 2u * 2u * 1209u - 77u);
  std::map<std::pair<int, std::array<int, 2>>, int> per_face;
  for (const auto& face : m.faces) ++per_face[{static_cast<int>(face.side), face.cell}];
  for (const auto& [key, count] : per_face)
    EXPECT_TRUE(count == 2 || (key.first == int(flow::GridSide::k_min) && key.second[1] == 0));
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const auto& tri = m.triangles[t];
    const Vec3 a = m.positions[std::size_t(tri[0])], b = m.positions[std::size_t(tri[1])],
               c = m.positions[std::size_t(tri[2])];
    const Vec3 n = (b - a).cross(c - a), centre = (a + b + c) / 3;
    if (m.faces[t].side == flow::GridSide::k_min) {
      EXPECT_EQ(a.z(), 0);
      EXPECT_GT(n.z(), 0);
    } else {
      ASSERT_EQ(m.faces[t].side, flow::GridSide::j_min);
      for (const Vec3& q : {a, b, c}) {
        const double off = q.x() < 0.5 ? std::hypot(q.x() - 0.5, q.y()) - 0.5 : q.y() - 0.5;
        EXPECT_LT(std::abs(off), 0.002) << q.transpose();
      }
      // Away from the fin's axis (the segment y = 0, x >= 0.5).
      const Vec3 axis(std::max(centre.x(), 0.5), 0, centre.z());
      EXPECT_GT(n.dot(centre - axis), 0) << centre.transpose();
    }
  }
}

// A linear field v = A x + b in a two-block PLOT3D file (float64, big-endian, multi-block):
// block 0 over [0, 1] x [0, 1]^2 (warped inside), block 1 over [1, 2] x [0, 1]^2 (other
// resolution); momentum = density * v with a varying density. make_field gives a multi-block
// field that reproduces v exactly (to rounding) across both blocks and their interface.
class MultiBlockPlot3d : public bubbles::testing::TempDirTest {};

Vec3 linear_v(const Vec3& x) {
  const Eigen::Matrix3d A =
      (Eigen::Matrix3d() << 0.3, -1.2, 0.5, 0.7, 0.1, -0.4, -0.2, 0.9, -0.6).finished();
  return A * x + Vec3(0.25, -1.5, 2.0);
}

bubbles::testing::Plot3dBlockData linear_block(double x0, std::array<int, 3> dims, double warp) {
  bubbles::testing::Plot3dBlockData b;
  b.dims = dims;
  b.params = {0.5, 0, 1e6, 0};
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const double x = double(i) / (dims[0] - 1), y = double(j) / (dims[1] - 1),
                     z = double(k) / (dims[2] - 1);
        const double bump = warp * std::sin(M_PI * x) * std::sin(M_PI * y) * std::sin(M_PI * z);
        const Vec3 p(x0 + x + bump, y - bump, z + 0.5 * bump);
        b.xyz.push_back(p);
        b.iblank.push_back(1);
        const double rho = 1 + 0.3 * p.x() + 0.1 * p.y();
        const Vec3 m = rho * linear_v(p);
        b.q.push_back({rho, m.x(), m.y(), m.z(), 2.5});
      }
  return b;
}

TEST_F(MultiBlockPlot3d, LinearFieldAcrossTwoBlocks) {
  const std::vector<bubbles::testing::Plot3dBlockData> blocks = {linear_block(0, {5, 4, 6}, 0.06),
                                                                 linear_block(1, {3, 5, 4}, 0.0)};
  Plot3dFormat format;
  format.big_endian = true;
  format.float64 = true;
  format.multi_block = true;
  auto write = [&](const std::string& name, const std::string& bytes) {
    std::ofstream(file(name), std::ios::binary) << bytes;
    return file(name);
  };
  const std::string grid = write("two.xyz", bubbles::testing::plot3d_grid_bytes(blocks, format));
  const std::string q = write("two.q", bubbles::testing::plot3d_q_bytes(blocks, format));
  Plot3dFormats found;
  const StructuredDataset d = read_plot3d(grid, q, {}, &found);
  ASSERT_EQ(d.blocks.size(), 2u);
  EXPECT_TRUE(found.grid.multi_block);
  EXPECT_TRUE(found.grid.float64);

  const auto f = make_field(d);
  const auto* mb = dynamic_cast<const flow::MultiBlockField*>(f.get());
  ASSERT_NE(mb, nullptr) << f->describe();
  ASSERT_EQ(mb->block_count(), 2u);
  EXPECT_EQ(f->bounds().lo, Vec3(0, 0, 0));
  EXPECT_EQ(f->bounds().hi, Vec3(2, 1, 1));
  // Random points of both blocks and of the interface, twice with hints (second time from the
  // hints of the first).
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> ux(0, 2), u01(0, 1);
  std::vector<Vec3> pts;
  for (int s = 0; s < 3000; ++s) pts.push_back(Vec3(ux(rng), u01(rng), u01(rng)));
  for (int s = 0; s < 100; ++s) pts.push_back(Vec3(1, u01(rng), u01(rng)));
  std::vector<Vec3> v(pts.size());
  std::vector<flow::Validity> s(pts.size());
  std::vector<std::int64_t> hints(pts.size(), -1);
  std::size_t in_block[2] = {0, 0};
  for (int pass = 0; pass < 2; ++pass) {
    f->sample(pts.data(), pts.size(), v.data(), s.data(), hints.data());
    for (std::size_t i = 0; i < pts.size(); ++i) {
      ASSERT_EQ(s[i], flow::Validity::valid) << pts[i].transpose();
      EXPECT_LT((v[i] - linear_v(pts[i])).lpNorm<Eigen::Infinity>(), 1e-12) << pts[i].transpose();
      if (pass == 1) ++in_block[flow::MultiBlockField::hint_block(hints[i])];
    }
  }
  EXPECT_GT(in_block[0], 1300u);
  EXPECT_GT(in_block[1], 1300u);
  expect_beyond_bounds(*f);  // no walls: the field moves everywhere

  // make_grid_field keeps taking single blocks; make_field takes one block too.
  EXPECT_THROW(make_grid_field(d), InvalidInput);
  StructuredDataset one;
  one.blocks.push_back(d.blocks[1]);
  EXPECT_NE(dynamic_cast<const flow::GridField*>(make_field(one).get()), nullptr);
  EXPECT_THROW(make_field(StructuredDataset{}), InvalidInput);
  StructuredDataset bad = d;
  bad.blocks[1].vectors.clear();
  try {
    make_field(bad);
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("block 1 of 2"), std::string::npos) << e.what();
  }
}

}  // namespace
// A scene of a multi-block PLOT3D file: the field is the multi-block field, a grid_cell seed
// names its block, the point arrays span both blocks, and save_scene writes the block back.
TEST_F(MultiBlockPlot3d, ASceneOfSeveralBlocksRunsAndSeedsByBlock) {
  const std::vector<bubbles::testing::Plot3dBlockData> blocks = {linear_block(0, {5, 4, 6}, 0.06),
                                                                 linear_block(1, {3, 5, 4}, 0.0)};
  Plot3dFormat format;
  format.float64 = true;
  format.multi_block = true;
  std::ofstream(file("two.xyz"), std::ios::binary)
      << bubbles::testing::plot3d_grid_bytes(blocks, format);
  std::ofstream(file("two.q"), std::ios::binary)
      << bubbles::testing::plot3d_q_bytes(blocks, format);
  auto scene_with = [&](const std::string& seed) {
    const std::string path = file("two.json");
    std::ofstream(path) << R"({"field": {"type": "plot3d", "grid": "two.xyz", "solution": "two.q"},
      "seeds": [)" << seed
                        << R"(], "integration": {"dt": 0.01, "steps": 3},
      "colour": {"array": "Density"}})";
    return load_scene(path);
  };
  const Scene scene = scene_with(R"({"type": "grid_cell", "name": "b1", "i": 0, "j": 1, "k": 1,
                                      "block": 1})");
  const flow::SceneObjects objects = build_scene(scene);
  const auto* mb = dynamic_cast<const flow::MultiBlockField*>(objects.field.get());
  ASSERT_NE(mb, nullptr) << objects.field->describe();
  ASSERT_EQ(objects.seeds.size(), 1u);
  // The seed is block 1's cell (0, 1, 1): its lowest corner is that block's point (0, 1, 1).
  const Vec3 lowest = blocks[1].xyz[0 + 3 * (1 + 5 * 1)];
  EXPECT_EQ(objects.seeds[0].cell.corners[0], lowest);
  // Density = 1 + 0.3 x + 0.1 y is affine: sampled exactly in both blocks.
  ASSERT_TRUE(objects.point_arrays);
  const std::size_t density = objects.point_arrays->find("Density");
  ASSERT_LT(density, objects.point_arrays->size());
  const std::vector<Vec3> pts = {Vec3(0.3, 0.4, 0.5), Vec3(1.6, 0.7, 0.2)};
  const std::vector<double> rho = objects.point_arrays->sample(density, pts);
  for (std::size_t i = 0; i < pts.size(); ++i)
    EXPECT_NEAR(rho[i], 1 + 0.3 * pts[i].x() + 0.1 * pts[i].y(), 1e-12) << i;
  auto sim = flow::make_simulation(objects);
  sim->run(3);
  EXPECT_EQ(sim->alive().size(), 1u);
  // Written back: the block survives.
  save_scene(scene, dir_ / "saved.json");
  EXPECT_EQ(load_scene(dir_ / "saved.json").seeds[0].block, 1);
  // A block past the last is an error naming the seed and the count.
  try {
    build_scene(scene_with(R"({"type": "grid_cell", "i": 0, "j": 0, "k": 0, "block": 2})"));
    FAIL() << "no throw";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("seeds[0]"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("block 2 is past the field's 2 blocks"), std::string::npos)
        << e.what();
  }
}

}  // namespace bubbles::io
