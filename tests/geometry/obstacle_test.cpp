// Tests of geometry/obstacle: validation, exact side, distances and closest points against
// analytic truth (sphere, box), the real wing mesh against a brute-force ray count, and the
// cell-versus-obstacle test of the split rule.
#include "geometry/obstacle.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <thread>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle_shapes.h"
#include "io/mesh_io.h"

namespace bubbles::geometry {
namespace {

using ::testing::HasSubstr;

Obstacle make(const std::string& name, const ShapeMesh& m, const ObstacleOptions& o = {}) {
  return Obstacle(name, m.positions, m.triangles, o);
}

/// The message of the InvalidInput that building the obstacle throws ("" if none).
std::string error_of(const std::string& name, const ShapeMesh& m) {
  try {
    make(name, m);
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

/// Corners (VTK order) of the axis-aligned cell [lo, hi].
std::array<Vec3, 8> cube_cell(const Vec3& lo, const Vec3& hi) {
  std::array<Vec3, 8> c;
  const HexCell unit = unit_cube();
  for (int i = 0; i < 8; ++i) c[i] = lo + unit.corners[i].cwiseProduct(hi - lo);
  return c;
}

/// Appends mesh b to mesh a, merging b's vertices that coincide exactly with a's.
ShapeMesh merged(const ShapeMesh& a, const ShapeMesh& b) {
  ShapeMesh m = a;
  std::vector<int> map(b.positions.size());
  for (std::size_t v = 0; v < b.positions.size(); ++v) {
    auto it = std::find(a.positions.begin(), a.positions.end(), b.positions[v]);
    if (it != a.positions.end()) {
      map[v] = static_cast<int>(it - a.positions.begin());
    } else {
      map[v] = static_cast<int>(m.positions.size());
      m.positions.push_back(b.positions[v]);
    }
  }
  for (const Tri& f : b.triangles) m.triangles.push_back({map[f[0]], map[f[1]], map[f[2]]});
  return m;
}

const Vec3 kCentre(0.3, -0.2, 0.1);
constexpr double kRadius = 1.5;

TEST(ObstacleShapes, AreClosedOutwardAndHaveTheStatedCounts) {
  const ShapeMesh s = icosphere(kCentre, kRadius, 3);
  EXPECT_EQ(s.triangles.size(), 20u * 64);
  EXPECT_EQ(s.positions.size(), 10u * 64 + 2);
  const Obstacle sphere = make("sphere", s);
  EXPECT_LT(sphere.volume(), 4.0 / 3.0 * M_PI * std::pow(kRadius, 3));  // inscribed
  EXPECT_GT(sphere.volume(), 0.98 * 4.0 / 3.0 * M_PI * std::pow(kRadius, 3));

  const Obstacle box = make("box", box_mesh(Vec3(1, 2, 3), Vec3(3, 3, 6)));
  EXPECT_NEAR(box.volume(), 6.0, 1e-12);
  EXPECT_EQ(box.bounds().lo, Vec3(1, 2, 3));
  EXPECT_EQ(box.bounds().hi, Vec3(3, 3, 6));

  const int n = 24;
  const ShapeMesh c = cylinder_mesh(Vec3(0, 0, 0), Vec3(1, 2, 2), 0.5, n);
  EXPECT_EQ(c.triangles.size(), 4u * n);
  const Obstacle cyl = make("cylinder", c);
  // The inscribed n-gon prism: n/2 r^2 sin(2 pi / n) * height.
  EXPECT_NEAR(cyl.volume(), n / 2.0 * 0.25 * std::sin(2 * M_PI / n) * 3.0, 1e-12);
  EXPECT_TRUE(cyl.inside(Vec3(0.5, 1, 1)));
  EXPECT_FALSE(cyl.inside(Vec3(0.5, 1, 1) + 0.51 * Vec3(2, -1, 0).normalized()));

  EXPECT_THROW(icosphere(kCentre, -1, 2), InvalidInput);
  EXPECT_THROW(icosphere(kCentre, 1, 9), InvalidInput);
  EXPECT_THROW(box_mesh(Vec3(0, 0, 0), Vec3(1, 0, 1)), InvalidInput);
  EXPECT_THROW(cylinder_mesh(Vec3(0, 0, 0), Vec3(0, 0, 0), 1, 8), InvalidInput);
  EXPECT_THROW(cylinder_mesh(Vec3(0, 0, 0), Vec3(0, 0, 1), 1, 2), InvalidInput);
}

TEST(ObstacleSphere, SideDistanceAndClosestPointAgreeWithTheSphere) {
  const ShapeMesh mesh = icosphere(kCentre, kRadius, 4);
  const Obstacle sphere = make("sphere", mesh);
  // The mesh lies in the shell [inner, r]; its distance to the sphere is at most r - inner.
  const double inner = icosphere_inner_radius(mesh, kCentre);
  const double facet_error = kRadius - inner;
  ASSERT_GT(facet_error, 0);
  ASSERT_LT(facet_error, 0.01);

  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  int tested_in = 0, tested_out = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec3 p = kCentre + Vec3(u(rng), u(rng), u(rng));
    const double rho = (p - kCentre).norm();
    const double d = sphere.distance(p);
    EXPECT_NEAR(d, std::abs(rho - kRadius), facet_error + 1e-12);

    const ClosestPoint c = sphere.closest(p);
    EXPECT_NEAR(c.distance, d, 1e-12);
    EXPECT_NEAR((p - c.point).norm(), d, 1e-12);
    // On the mesh: in the shell, on its triangle's plane and inside the triangle.
    const double rc = (c.point - kCentre).norm();
    EXPECT_GE(rc, inner - 1e-12);
    EXPECT_LE(rc, kRadius + 1e-12);
    const Tri& f = sphere.triangles()[c.triangle];
    const Vec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &cc = mesh.positions[f[2]];
    const Vec3 n = (b - a).cross(cc - a);
    EXPECT_LT(std::abs(n.normalized().dot(c.point - a)), 1e-12);
    for (int k = 0; k < 3; ++k) {
      const Vec3& q0 = mesh.positions[f[k]];
      const Vec3& q1 = mesh.positions[f[(k + 1) % 3]];
      EXPECT_GE(n.dot((q1 - q0).cross(c.point - q0)), -1e-12);
    }
    // The tangent plane's normal is unit and outward (close to radial).
    EXPECT_NEAR(c.normal.norm(), 1.0, 1e-12);
    EXPECT_GT(c.normal.dot((c.point - kCentre).normalized()), 0.99);

    if (rho >= inner - 1e-9 && rho <= kRadius + 1e-9) continue;  // in the faceting band
    const bool in = rho < kRadius;
    (in ? tested_in : tested_out)++;
    EXPECT_EQ(sphere.inside(p), in) << "p = " << p.transpose();
    const double sd = sphere.signed_distance(p);
    EXPECT_EQ(sd < 0, in);
    EXPECT_NEAR(std::abs(sd), d, 0);
    EXPECT_EQ((p - c.point).dot(c.normal) < 0, in);
  }
  EXPECT_GT(tested_in, 200);
  EXPECT_GT(tested_out, 2000);
  // Vertices of the mesh are on the surface: inside, distance 0.
  EXPECT_TRUE(sphere.inside(mesh.positions[5]));
  EXPECT_EQ(sphere.distance(mesh.positions[5]), 0.0);
  EXPECT_EQ(sphere.signed_distance(mesh.positions[5]), 0.0);
}

TEST(ObstacleBox, DistancesAndClosestPointsAreExact) {
  const Vec3 lo(-1, 0, 2), hi(1, 3, 2.5);
  const Obstacle box = make("box", box_mesh(lo, hi));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-4, 4);
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p(u(rng), 1.5 + u(rng), 2.25 + u(rng));
    const ClosestPoint c = box.closest(p);
    const Vec3 below = (lo - p).cwiseMax(0.0), above = (p - hi).cwiseMax(0.0);
    const bool outside = (below + above).maxCoeff() > 0;
    if (outside) {
      // The clamped point; the normal is the sum of the unit normals of the faces it is on.
      const Vec3 expect = p.cwiseMax(lo).cwiseMin(hi);
      EXPECT_NEAR((c.point - expect).norm(), 0, 1e-12);
      EXPECT_NEAR(box.distance(p), (p - expect).norm(), 1e-12);
      EXPECT_NEAR(box.signed_distance(p), (p - expect).norm(), 1e-12);
      Vec3 n = Vec3::Zero();
      for (int k = 0; k < 3; ++k) n[k] = (p[k] > hi[k]) - (p[k] < lo[k]);
      EXPECT_NEAR((c.normal - n.normalized()).norm(), 0, 1e-12) << "p = " << p.transpose();
      const int faces = static_cast<int>(n.cwiseAbs().sum());
      EXPECT_EQ(c.feature, faces == 1   ? ClosestFeature::face
                           : faces == 2 ? ClosestFeature::edge
                                        : ClosestFeature::vertex);
      EXPECT_FALSE(box.inside(p));
    } else {
      // Inside: the nearest face, which is unique for random points.
      const Vec3 to_lo = p - lo, to_hi = hi - p;
      const double d = std::min(to_lo.minCoeff(), to_hi.minCoeff());
      EXPECT_NEAR(box.distance(p), d, 1e-12);
      EXPECT_NEAR(box.signed_distance(p), -d, 1e-12);
      Vec3 expect = p, n = Vec3::Zero();
      int k;
      if (to_lo.minCoeff(&k) <= to_hi.minCoeff()) {
        expect[k] = lo[k];
        n[k] = -1;
      } else {
        to_hi.minCoeff(&k);
        expect[k] = hi[k];
        n[k] = 1;
      }
      EXPECT_NEAR((c.point - expect).norm(), 0, 1e-12);
      EXPECT_NEAR((c.normal - n).norm(), 0, 1e-12);
      EXPECT_TRUE(box.inside(p));
    }
  }
  // Points on faces, edges and corners are on the surface, hence inside.
  EXPECT_TRUE(box.inside(Vec3(0, 3, 2.3)));
  EXPECT_TRUE(box.inside(Vec3(1, 3, 2.3)));
  EXPECT_TRUE(box.inside(hi));
  EXPECT_FALSE(box.inside(Vec3(0, 3 + 1e-15, 2.3)));
}

TEST(ObstacleBatch, EqualsSingleQueriesAndIsThreadSafe) {
  const Obstacle sphere = make("sphere", icosphere(kCentre, kRadius, 3));
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-2, 2);
  std::vector<Vec3> p(2000);
  for (Vec3& q : p) q = kCentre + Vec3(u(rng), u(rng), u(rng));
  const std::size_t n = p.size();
  std::vector<std::uint8_t> in(n);
  std::vector<double> d(n), sd(n);
  std::vector<ClosestPoint> c(n);
  sphere.inside(p.data(), n, in.data());
  sphere.distance(p.data(), n, d.data());
  sphere.signed_distance(p.data(), n, sd.data());
  sphere.closest(p.data(), n, c.data());
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_EQ(in[i] != 0, sphere.inside(p[i]));
    EXPECT_EQ(d[i], sphere.distance(p[i]));
    EXPECT_EQ(sd[i], sphere.signed_distance(p[i]));
    const ClosestPoint s = sphere.closest(p[i]);
    EXPECT_EQ(c[i].point, s.point);
    EXPECT_EQ(c[i].triangle, s.triangle);
    EXPECT_EQ(c[i].normal, s.normal);
  }
  // Concurrent const use of one obstacle gives the serial answers.
  std::vector<std::uint8_t> in2(n);
  std::vector<double> sd2(n);
  std::thread t1([&] { sphere.inside(p.data(), n, in2.data()); });
  std::thread t2([&] { sphere.signed_distance(p.data(), n, sd2.data()); });
  t1.join();
  t2.join();
  EXPECT_EQ(in, in2);
  EXPECT_EQ(sd, sd2);
}

/// Brute-force ray parity with double-precision Moller-Trumbore; false in `ok` when a hit is
/// too close to an edge, a vertex or the origin to be trusted.
int ray_crossings(const std::vector<Vec3>& pos, const std::vector<Tri>& tris, const Vec3& o,
                  const Vec3& dir, bool& ok) {
  int hits = 0;
  ok = true;
  for (const Tri& f : tris) {
    const Vec3 e1 = pos[f[1]] - pos[f[0]], e2 = pos[f[2]] - pos[f[0]];
    const Vec3 h = dir.cross(e2);
    const double det = e1.dot(h);
    if (std::abs(det) < 1e-14) continue;  // parallel: a generic ray meets no such triangle
    const Vec3 s = o - pos[f[0]];
    const double a = s.dot(h) / det;
    const Vec3 q = s.cross(e1);
    const double b = dir.dot(q) / det;
    const double t = e2.dot(q) / det;
    const double eps = 1e-9;
    if (a < -eps || b < -eps || a + b > 1 + eps || t < -eps) continue;
    if (a < eps || b < eps || a + b > 1 - eps || t < eps) {
      ok = false;
      return 0;
    }
    ++hits;
  }
  return hits;
}

TEST(ObstacleWing, TheRealWingIsClosedAndItsSideMatchesRayParity) {
  const io::MeshData data = io::read_mesh(BUBBLES_SOURCE_DIR "/data/meshes/wing.stl");
  EXPECT_EQ(data.triangles.size(), 128u);
  EXPECT_EQ(data.positions.size(), 66u);
  const Obstacle wing("wing.stl", data.positions, data.triangles);
  EXPECT_FALSE(wing.reoriented());
  EXPECT_GT(wing.volume(), 0);
  // Extent as in data/meshes/SOURCES.md.
  const ObstacleBounds b = wing.bounds();
  EXPECT_NEAR(b.lo.x(), 0.000383, 1e-6);
  EXPECT_NEAR(b.hi.x(), 0.195034, 1e-6);
  EXPECT_NEAR(b.lo.y(), -0.034566, 1e-6);
  EXPECT_NEAR(b.hi.y(), 0.007168, 1e-6);
  EXPECT_NEAR(b.lo.z(), -0.199969, 1e-6);
  EXPECT_NEAR(b.hi.z(), 0.200093, 1e-6);

  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0, 1);
  const Vec3 dir = Vec3(0.31, 0.77, -0.55).normalized();
  int checked = 0, inside = 0;
  for (int i = 0; i < 3000; ++i) {
    const Vec3 p = b.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(b.hi - b.lo);
    bool ok = false;
    const int hits = ray_crossings(wing.positions(), wing.triangles(), p, dir, ok);
    if (!ok) continue;
    ++checked;
    inside += hits % 2;
    EXPECT_EQ(wing.inside(p), hits % 2 == 1) << "p = " << p.transpose();
    EXPECT_EQ(wing.signed_distance(p) < 0, hits % 2 == 1);
  }
  EXPECT_GT(checked, 2900);
  EXPECT_GT(inside, 100);
}

TEST(ObstacleErrors, InvalidMeshesThrowNamingTheObstacleAndTheIndex) {
  const ShapeMesh box = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  ASSERT_EQ(error_of("box", box), "");

  ShapeMesh open = box;  // the +z face loses its triangle (4, 7, 6)
  open.triangles.pop_back();
  std::string e = error_of("open-box", open);
  EXPECT_THAT(e, HasSubstr("obstacle 'open-box'"));
  EXPECT_THAT(e, HasSubstr("edge (4, 6) of triangle 0 is a boundary edge"));
  EXPECT_THAT(e, HasSubstr("not closed"));

  // Two boxes sharing the edge x = y = 1 (vertices 3 and 7): closed, but four triangles there.
  const ShapeMesh two = merged(box, box_mesh(Vec3(1, 1, 0), Vec3(2, 2, 1)));
  e = error_of("edge-pair", two);
  EXPECT_THAT(e, HasSubstr("obstacle 'edge-pair'"));
  EXPECT_THAT(e, HasSubstr("edge (3, 7) is shared by 4 triangles"));
  EXPECT_THAT(e, HasSubstr("non-manifold edge"));

  // Two boxes sharing only the vertex (1, 1, 1) = 7: every edge is fine, the vertex is not.
  e = error_of("vertex-pair", merged(box, box_mesh(Vec3(1, 1, 1), Vec3(2, 2, 2))));
  EXPECT_THAT(e, HasSubstr("obstacle 'vertex-pair': vertex 7 is non-manifold"));

  ShapeMesh flipped = box;
  std::swap(flipped.triangles[5][1], flipped.triangles[5][2]);
  e = error_of("flipped", flipped);
  EXPECT_THAT(e, HasSubstr("obstacle 'flipped'"));
  EXPECT_THAT(e, HasSubstr("triangle 5"));
  EXPECT_THAT(e, HasSubstr("inconsistent orientation"));

  // A closed, consistently oriented mesh with a zero-area triangle: split edge (a, b) of
  // triangle 0 = (0, 4, 6) at its midpoint m on one side only, and close the slit with (a, b, m).
  ShapeMesh sliver = box;
  const int m = static_cast<int>(sliver.positions.size());
  sliver.positions.push_back(0.5 * (box.positions[0] + box.positions[4]));
  sliver.triangles[0] = {0, m, 6};
  sliver.triangles.push_back({m, 4, 6});
  sliver.triangles.push_back({0, 4, m});
  e = error_of("sliver", sliver);
  EXPECT_THAT(e, HasSubstr("obstacle 'sliver': triangle 13 is degenerate"));
  EXPECT_THAT(e, HasSubstr("collinear"));

  ShapeMesh repeated = box;
  repeated.triangles[7] = {2, 2, 3};
  EXPECT_THAT(error_of("repeated", repeated),
              HasSubstr("obstacle 'repeated': triangle 7 is degenerate (a repeated vertex"));

  ShapeMesh out_of_range = box;
  out_of_range.triangles[3][1] = 8;
  EXPECT_THAT(error_of("range", out_of_range),
              HasSubstr("obstacle 'range': triangle 3 has vertex index 8 out of range"));

  ShapeMesh nan = box;
  nan.positions[2].y() = std::nan("");
  EXPECT_THAT(error_of("nan", nan), HasSubstr("obstacle 'nan': vertex 2"));

  // Two overlapping boxes: each is fine, together they self-intersect.
  ShapeMesh overlap = box;
  const ShapeMesh other = box_mesh(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5));
  for (const Tri& f : other.triangles) overlap.triangles.push_back({f[0] + 8, f[1] + 8, f[2] + 8});
  overlap.positions.insert(overlap.positions.end(), other.positions.begin(), other.positions.end());
  e = error_of("overlap", overlap);
  EXPECT_THAT(e, HasSubstr("obstacle 'overlap': triangle "));
  EXPECT_THAT(e, HasSubstr("self-intersects"));

  // Inward orientation: an error by default, flipped on request.
  ShapeMesh inward = box;
  for (Tri& f : inward.triangles) std::swap(f[1], f[2]);
  e = error_of("inward", inward);
  EXPECT_THAT(e, HasSubstr("obstacle 'inward': the enclosed volume -1 is negative"));
  ObstacleOptions reorient;
  reorient.reorient = true;
  const Obstacle fixed = make("inward", inward, reorient);
  EXPECT_TRUE(fixed.reoriented());
  EXPECT_NEAR(fixed.volume(), 1.0, 1e-15);
  EXPECT_TRUE(fixed.inside(Vec3(0.5, 0.5, 0.5)));
  EXPECT_NEAR((fixed.closest(Vec3(0.5, 0.5, 2)).normal - Vec3(0, 0, 1)).norm(), 0, 1e-15);

  EXPECT_THAT(error_of("empty", ShapeMesh{}), HasSubstr("obstacle 'empty': the mesh has no"));
}

TEST(ObstacleHex, CellsAgainstASphere) {
  const Obstacle sphere = make("sphere", icosphere(Vec3(0, 0, 0), 1.0, 3));
  // Contains the sphere.
  EXPECT_TRUE(sphere.intersects_hex(cube_cell(Vec3(-2, -2, -2), Vec3(2, 2, 2))));
  // Far away.
  EXPECT_FALSE(sphere.intersects_hex(cube_cell(Vec3(5, 5, 5), Vec3(6, 6, 6))));
  // Inside the sphere's bounding box but outside the sphere (the corner of the box).
  EXPECT_FALSE(sphere.intersects_hex(cube_cell(Vec3(0.8, 0.8, 0.8), Vec3(1.0, 1.0, 1.0))));
  // Cutting through the surface.
  EXPECT_TRUE(sphere.intersects_hex(cube_cell(Vec3(0.5, 0.5, 0.5), Vec3(1.5, 1.5, 1.5))));
  // Inside the sphere.
  EXPECT_TRUE(sphere.intersects_hex(cube_cell(Vec3(-0.3, -0.3, -0.3), Vec3(0.3, 0.3, 0.3))));
  // A non-box cell: a sheared cube straddling the surface at x = 1.
  std::array<Vec3, 8> sheared = cube_cell(Vec3(0.9, -0.1, -0.1), Vec3(1.2, 0.1, 0.1));
  for (int i = 4; i < 8; ++i) sheared[i] += Vec3(0.05, 0.02, 0);
  EXPECT_TRUE(sphere.intersects_hex(sheared));
}

TEST(ObstacleSegment, HitsOnlyWhenItTouchesTheSurface) {
  const Obstacle box = make("box", box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  EXPECT_TRUE(box.segment_hits(Vec3(0.5, 0.5, 0.5), Vec3(2, 0.5, 0.5)));     // crosses
  EXPECT_TRUE(box.segment_hits(Vec3(-1, 0.5, 0.5), Vec3(2, 0.5, 0.5)));      // through
  EXPECT_FALSE(box.segment_hits(Vec3(0.2, 0.5, 0.5), Vec3(0.8, 0.5, 0.5)));  // inside
  EXPECT_FALSE(box.segment_hits(Vec3(2, 0, 0), Vec3(3, 1, 1)));              // outside
  EXPECT_TRUE(box.segment_hits(Vec3(1, 2, 0.5), Vec3(1, 1, 0.5)));           // ends on it
  EXPECT_TRUE(box.segment_hits(Vec3(1, 1, 1), Vec3(1, 1, 1)));               // a point on it
  EXPECT_FALSE(box.segment_hits(Vec3(0.5, 0.5, 0.5), Vec3(0.5, 0.5, 0.5)));
}

}  // namespace
}  // namespace bubbles::geometry
