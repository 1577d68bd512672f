// The verifier's star certificates (geometry/verify_star.cpp): which faired bubbles they
// certify embedded and inside, never one CGAL finds self-intersecting or outside, and the
// ray's covering degree.
#include "tests/geometry/verify_test_support.h"

namespace bubbles::geometry {
namespace {

using namespace verify_test;

/// Whether the star certificates hold for s in cell: embedded, and every vertex certainly inside.
struct Certified {
  bool embedded = false, inside = false;
};

Certified certificates(const Soup& s, const HexCell& cell) {
  using namespace verify_internal;
  Certified c;
  Vec3 control[kControlVertices];
  control_positions(cell.corners, control);
  const int nv = static_cast<int>(s.positions.size());
  Star star;
  if (!choose_centre(control[0].data(), s.positions[0].data(), nv, star)) return c;
  TriSet set;
  set.build(s.positions[0].data(), s.triangles.data(), static_cast<int>(s.triangles.size()), false);
  StarScratch w;
  c.embedded = certify_embedded(set, nv, star, w);
  TriSet ctl;
  ctl.build(control[0].data(), control_triangles(), kControlTriangles, false);
  Cones cones;
  if (!build_cones(ctl, star, w, cones)) return c;
  c.inside = true;
  for (int v = 0; v < nv; ++v) {
    c.inside = c.inside && locate_vertex(cones, s.positions[v].data(), 0).inside;
  }
  return c;
}

TEST(VerifyStar, FairedBubblesAreCertifiedEmbeddedAndInside) {
  // The fast path's coverage: the certificates hold for faired bubbles of the convex kind (the
  // benchmark's), and never for a surface CGAL finds self-intersecting or not contained.
  for (CellKind kind : kCellKinds) {
    int made = 0, embedded = 0, inside = 0;
    for (std::uint64_t seed = 1; seed <= 6; ++seed) {
      Soup s;
      HexCell cell;
      Vec3 k;
      if (!faired(kind, seed, 2, s, cell, k)) continue;
      ++made;
      const Certified c = certificates(s, cell);
      embedded += c.embedded;
      inside += c.inside;
      if (kind == CellKind::convex) {
        EXPECT_TRUE(c.embedded) << seed;
        EXPECT_TRUE(c.inside) << seed;
      }
      Soup t = s;  // through the centre and past the far side
      t.positions[7] = k - 1.3 * (s.positions[7] - k);
      const CgalCounts cg = cgal_counts(t, cell);
      const Certified ct = certificates(t, cell);
      if (cg.pairs > 0) {
        EXPECT_FALSE(ct.embedded) << to_string(kind) << " " << seed;
      }
      if (cg.outside + cg.on_boundary > 0) {
        EXPECT_FALSE(ct.inside) << to_string(kind) << " " << seed;
      }
    }
    int adaptive = 0, adaptive_certified = 0;
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      Soup s;
      HexCell cell;
      Vec3 k;
      if (!faired(kind, seed, 2, s, cell, k, true)) continue;
      ++adaptive;
      const Certified c = certificates(s, cell);
      adaptive_certified += c.embedded && c.inside;
    }
    std::printf(
        "[ info ] %s: %d faired, %d certified embedded, %d certified inside; adaptive %d of %d\n",
        std::string(to_string(kind)).c_str(), made, embedded, inside, adaptive_certified, adaptive);
  }
}

TEST(VerifyStar, RayCountsTheCoveringDegree) {
  // Two nested copies face away from k everywhere; the ray crosses both: degree 2, refused
  // (the sphere check refuses them too, Euler characteristic 4).
  using namespace verify_internal;
  Soup s;
  HexCell cell;
  Vec3 k;
  ASSERT_TRUE(faired(CellKind::concave, 2, 1, s, cell, k));
  const int n = static_cast<int>(s.positions.size());
  for (int v = 0; v < n; ++v) s.positions.push_back(k + 0.8 * (s.positions[v] - k));
  const int nt = static_cast<int>(s.triangles.size());
  for (int t = 0; t < nt; ++t) {
    const Tri tri = s.triangles[t];
    s.triangles.push_back({tri[0] + n, tri[1] + n, tri[2] + n});
  }
  Vec3 control[kControlVertices];
  control_positions(cell.corners, control);
  Star star;
  ASSERT_TRUE(choose_centre(control[0].data(), s.positions[0].data(), 2 * n, star));
  TriSet set;
  set.build(s.positions[0].data(), s.triangles.data(), 2 * nt, false);
  StarScratch w;
  const int facing = facing_sign(set, star);
  ASSERT_NE(facing, 0);
  EXPECT_EQ(radial_degree(set, 2 * n, star, facing, w), 2);
  set.build(s.positions[0].data(), s.triangles.data(), nt, false);  // one copy
  EXPECT_EQ(radial_degree(set, n, star, facing, w), 1);
  EXPECT_FALSE(is_combinatorial_sphere(s.triangles.data(), 2 * nt, 2 * n, w.sphere));
  EXPECT_TRUE(is_combinatorial_sphere(s.triangles.data(), nt, n, w.sphere));
}

}  // namespace
}  // namespace bubbles::geometry
