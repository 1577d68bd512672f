// Exact verification (verify_surface, control_mesh_self_intersects) on procedural fixtures
// with planted defects and against CGAL's generic calls (the star certificates:
// verify_star_test.cpp; the Hausdorff distance: distance_test.cpp).
#include "tests/geometry/verify_test_support.h"

namespace bubbles::geometry {
namespace {

using namespace verify_test;

// (a) ---------------------------------------------------------------------------------------

TEST(VerifySurface, ShrunkCubeControlMeshIsValid) {
  for (int depth : {0, 1, 2}) {
    Soup s = refined_control(cube(), depth);
    shrink(s, Vec3(0.5, 0.5, 0.5), 0.9);
    const VerifyReport r = verify_surface(s.positions, s.triangles, cube());
    EXPECT_EQ(r.vertices, static_cast<int>(s.positions.size()));
    EXPECT_EQ(r.triangles, static_cast<int>(s.triangles.size()));
    EXPECT_EQ(r.vertices_outside, 0) << "depth " << depth;
    EXPECT_EQ(r.vertices_on_boundary, 0);
    EXPECT_EQ(r.triangles_crossing, 0);
    EXPECT_EQ(r.self_intersecting_pairs, 0);
    EXPECT_TRUE(r.contained());
    EXPECT_TRUE(r.valid());
    EXPECT_EQ(r.verdict(), "valid: contained, no self-intersection");
  }
}

TEST(VerifySurface, UnshrunkControlMeshLiesOnTheBoundary) {
  // Every vertex on the boundary, every triangle touching it; coplanar neighbours on the flat
  // faces are not self-intersections.
  for (int depth : {0, 2}) {
    const Soup s = refined_control(cube(), depth);
    const VerifyReport r = verify_surface(s.positions, s.triangles, cube());
    EXPECT_EQ(r.vertices_on_boundary, r.vertices);
    EXPECT_EQ(r.vertices_outside, 0);
    EXPECT_EQ(r.triangles_crossing, r.triangles);
    EXPECT_EQ(r.self_intersecting_pairs, 0);
    EXPECT_FALSE(r.contained());
  }
}

// (b) ---------------------------------------------------------------------------------------

TEST(VerifySurface, VertexPushedOutsideIsReported) {
  Soup s = refined_control(cube(), 1);
  shrink(s, Vec3(0.5, 0.5, 0.5), 0.9);
  // Vertex 20 is the centre of face 0 (x = 0): push it through that face.
  ASSERT_NEAR(s.positions[20].x(), 0.05, 1e-15);
  s.positions[20] = Vec3(-0.2, 0.5, 0.5);
  const VerifyReport r = verify_surface(s.positions, s.triangles, cube());
  EXPECT_EQ(r.vertices_outside, 1);
  ASSERT_EQ(r.outside_vertices.size(), 1u);
  EXPECT_EQ(r.outside_vertices[0], 20);
  EXPECT_EQ(r.vertices_on_boundary, 0);
  EXPECT_GE(r.triangles_crossing, 1);
  EXPECT_EQ(r.triangles_crossing, 8);  // the 8 triangles around the moved vertex
  EXPECT_FALSE(r.contained());
  EXPECT_FALSE(r.valid());
  EXPECT_NE(r.verdict().find("not contained"), std::string::npos) << r.verdict();
}

TEST(VerifySurface, WholeComponentOutside) {
  // A second, disjoint copy far away: all of its vertices outside, no triangle crossing.
  Soup s = refined_control(cube(), 1);
  shrink(s, Vec3(0.5, 0.5, 0.5), 0.9);
  const int n = static_cast<int>(s.positions.size());
  Soup t = s;
  for (Vec3& p : t.positions) p += Vec3(3, 0, 0);
  s.positions.insert(s.positions.end(), t.positions.begin(), t.positions.end());
  for (Tri tri : t.triangles) s.triangles.push_back({tri[0] + n, tri[1] + n, tri[2] + n});
  VerifyOptions opt;
  opt.max_listed = 5;
  const VerifyReport r = verify_surface(s.positions, s.triangles, cube(), opt);
  EXPECT_EQ(r.vertices_outside, n);
  EXPECT_EQ(r.outside_vertices.size(), 5u);
  EXPECT_EQ(r.outside_vertices[0], n);
  EXPECT_EQ(r.triangles_crossing, 0);
  EXPECT_FALSE(r.contained());
  EXPECT_EQ(r.self_intersecting_pairs, 0);
}

// (c) ---------------------------------------------------------------------------------------

TEST(VerifySurface, VertexThroughOppositeSideSelfIntersects) {
  Soup s = refined_control(cube(), 1);
  shrink(s, Vec3(0.5, 0.5, 0.5), 0.9);
  // Vertex 25 is the centre of the top face (z = 0.95): move it below the bottom face
  // (z = 0.05), still inside the cell. Its fan now pierces the bottom of the surface.
  ASSERT_NEAR(s.positions[25].z(), 0.95, 1e-15);
  s.positions[25] = Vec3(0.5, 0.5, 0.02);
  const VerifyReport r = verify_surface(s.positions, s.triangles, cube());
  EXPECT_TRUE(r.contained()) << r.verdict();
  EXPECT_GE(r.self_intersecting_pairs, 1);
  EXPECT_FALSE(r.valid());
  EXPECT_FALSE(r.intersecting_pairs.empty());
  for (const auto& p : r.intersecting_pairs) EXPECT_LT(p[0], p[1]);
  EXPECT_NE(r.verdict().find("self-intersecting"), std::string::npos) << r.verdict();

  VerifyOptions no_si;
  no_si.check_self_intersection = false;
  const VerifyReport r2 = verify_surface(s.positions, s.triangles, cube(), no_si);
  EXPECT_EQ(r2.self_intersecting_pairs, 0);
  EXPECT_TRUE(r2.valid());
}

TEST(VerifySurface, CoplanarFoldOverOfEdgeNeighbours) {
  // Two triangles sharing an edge, the second folded flat onto the first.
  const std::vector<Vec3> pos = {Vec3(0.2, 0.2, 0.5), Vec3(0.8, 0.2, 0.5), Vec3(0.5, 0.8, 0.5),
                                 Vec3(0.5, 0.6, 0.5)};
  const std::vector<Tri> folded = {{0, 1, 2}, {1, 0, 3}};
  EXPECT_EQ(verify_surface(pos, folded, cube()).self_intersecting_pairs, 1);
  // Unfolded (the fourth vertex on the other side of the shared edge): fine.
  std::vector<Vec3> flat = pos;
  flat[3] = Vec3(0.5, 0.1, 0.5);
  EXPECT_EQ(verify_surface(flat, folded, cube()).self_intersecting_pairs, 0);
}

TEST(VerifySurface, DegenerateTriangleCountsLikeCgal) {
  Soup s = refined_control(cube(), 1);
  shrink(s, Vec3(0.5, 0.5, 0.5), 0.9);
  // Collapse triangle 0 onto a line: move its first vertex to the midpoint of the other two.
  const Tri t = s.triangles[0];
  s.positions[t[0]] = 0.5 * (s.positions[t[1]] + s.positions[t[2]]);
  const VerifyReport r = verify_surface(s.positions, s.triangles, cube());
  std::vector<std::pair<CMesh::Face_index, CMesh::Face_index>> pairs;
  const CMesh m = to_cgal(s);
  PMP::self_intersections(m, std::back_inserter(pairs));
  EXPECT_EQ(r.self_intersecting_pairs, static_cast<int>(pairs.size()));
  EXPECT_GE(r.self_intersecting_pairs, 1);
}

// (d) ---------------------------------------------------------------------------------------

TEST(VerifySurface, VertexExactlyOnTheBoundary) {
  const Vec3 on_boundary[] = {
      Vec3(0.5, 0.5, 1.0),    // the top face centre (a control vertex)
      Vec3(0.3, 0.625, 1.0),  // inside a control triangle of the top face
      Vec3(0.5, 0.75, 1.0),   // on a control edge (face centre to edge midpoint)
      Vec3(1.0, 1.0, 1.0),    // a corner
  };
  for (const Vec3& q : on_boundary) {
    Soup s = refined_control(cube(), 1);
    shrink(s, Vec3(0.5, 0.5, 0.5), 0.9);
    s.positions[25] = q;
    const VerifyReport r = verify_surface(s.positions, s.triangles, cube());
    EXPECT_EQ(r.vertices_on_boundary, 1) << q.transpose();
    EXPECT_EQ(r.vertices_outside, 0) << q.transpose();
    EXPECT_GE(r.triangles_crossing, 1);
    EXPECT_FALSE(r.contained());
  }
  // A jittered (non-planar) cell: a vertex exactly at a control vertex is on the boundary;
  // the corner pushed out along the diagonal is outside, pulled in is inside.
  std::mt19937_64 rng(7);
  const HexCell cell = jittered_cube(rng, 0.15);
  Soup s = refined_control(cell, 1);
  shrink(s, centre(cell), 0.9);
  for (int v : {0, 9, 22}) {
    Soup t = s;
    Vec3 control[kControlVertices];
    control_positions(cell.corners, control);
    t.positions[v] = control[v];
    const VerifyReport r = verify_surface(t.positions, t.triangles, cell);
    EXPECT_EQ(r.vertices_on_boundary, 1) << "vertex " << v;
    EXPECT_EQ(r.vertices_outside, 0);
    t.positions[v] = centre(cell) + 1.01 * (control[v] - centre(cell));
    const VerifyReport r2 = verify_surface(t.positions, t.triangles, cell);
    EXPECT_EQ(r2.vertices_on_boundary, 0) << "vertex " << v;
    EXPECT_EQ(r2.vertices_outside, 1);
  }
}

// (e) ---------------------------------------------------------------------------------------

TEST(VerifySurface, AgreesWithCgalGenericCalls) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> unit(0, 1);
  int valid = 0, outside = 0, boundary = 0, self = 0;
  const int cases = 300;
  for (int i = 0; i < cases; ++i) {
    const HexCell cell = jittered_cube(rng, 0.15);
    const int depth = i % 5 == 0 ? 2 : (i % 5 == 1 ? 0 : 1);
    Soup s = refined_control(cell, depth);
    shrink(s, centre(cell), 0.8 + 0.22 * unit(rng));
    const double noise[] = {0, 0.004, 0.02, 0.12};
    const double amp = noise[i % 4];
    for (Vec3& p : s.positions) {
      p += amp * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1);
    }
    if (i % 7 == 3) {
      // Snap a few vertices exactly onto control vertices (exactly on the boundary).
      Vec3 control[kControlVertices];
      control_positions(cell.corners, control);
      for (int k = 0; k < 3; ++k) {
        const int v = static_cast<int>(unit(rng) * kControlVertices) % kControlVertices;
        s.positions[v] = control[v];
      }
    }
    const VerifyReport r = verify_surface(s.positions, s.triangles, cell);

    // PMP::self_intersections, does_self_intersect, Side_of_triangle_mesh, do_intersect.
    const CgalCounts c = cgal_counts(s, cell);
    ASSERT_EQ(r.self_intersecting_pairs, c.pairs) << "case " << i;
    ASSERT_EQ(r.self_intersecting_pairs > 0, PMP::does_self_intersect(to_cgal(s))) << "case " << i;
    ASSERT_EQ(r.vertices_outside, c.outside) << "case " << i;
    ASSERT_EQ(r.vertices_on_boundary, c.on_boundary) << "case " << i;
    ASSERT_EQ(r.triangles_crossing, c.crossing) << "case " << i;

    valid += r.valid();
    outside += r.vertices_outside > 0;
    boundary += r.vertices_on_boundary > 0;
    self += r.self_intersecting_pairs > 0;
  }
  // The fixture must exercise every outcome.
  std::printf(
      "[ info ] %d cases: %d valid, %d with vertices outside, %d on the boundary, %d "
      "self-intersecting\n",
      cases, valid, outside, boundary, self);
  EXPECT_GE(valid, 30);
  EXPECT_GE(outside, 30);
  EXPECT_GE(boundary, 10);
  EXPECT_GE(self, 30);
  EXPECT_LE(valid, cases - 30);
}

TEST(VerifySurface, SelfIntersectionAgreesWithCgalUnderLargeMoves) {
  // Depth-2 refined control meshes (flat, coplanar neighbourhoods) with small noise and a few
  // vertices moved a lot, sometimes collapsing a triangle or snapping a vertex onto a neighbour:
  // the pair count must equal PMP::self_intersections' exactly.
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> unit(0, 1);
  int self = 0;
  for (int i = 0; i < 120; ++i) {
    const HexCell cell = i % 3 == 0 ? cube() : jittered_cube(rng, 0.15);
    Soup s = refined_control(cell, 2);
    shrink(s, centre(cell), 0.9);
    const double amp = i % 2 ? 0 : 1e-3 * unit(rng);
    for (Vec3& p : s.positions) {
      p += amp * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1);
    }
    const int n = static_cast<int>(s.positions.size());
    const int moves = 1 + i % 4;
    for (int k = 0; k < moves; ++k) {
      const int v = static_cast<int>(unit(rng) * n) % n;
      const double big = (i % 5 == 0) ? 0.05 : 0.4;
      s.positions[v] += big * Vec3(2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1);
    }
    if (i % 6 == 1) {  // collapse a triangle onto a segment
      const Tri t = s.triangles[static_cast<int>(unit(rng) * s.triangles.size())];
      s.positions[t[0]] = 0.5 * (s.positions[t[1]] + s.positions[t[2]]);
    }
    if (i % 6 == 4) {  // move a vertex exactly onto the far end of one of its triangles' edges
      const Tri t = s.triangles[static_cast<int>(unit(rng) * s.triangles.size())];
      s.positions[t[0]] = s.positions[t[1]] + (s.positions[t[1]] - s.positions[t[2]]);
    }
    const VerifyReport r = verify_surface(s.positions, s.triangles, cell);
    const CMesh mesh = to_cgal(s);
    std::vector<std::pair<CMesh::Face_index, CMesh::Face_index>> pairs;
    PMP::self_intersections(mesh, std::back_inserter(pairs));
    ASSERT_EQ(r.self_intersecting_pairs, static_cast<int>(pairs.size())) << "case " << i;
    self += r.self_intersecting_pairs > 0;
  }
  EXPECT_GE(self, 30);
  EXPECT_LE(self, 110);
}

TEST(VerifySurface, FairedBubblesOfEveryKindAgreeWithCgal) {
  // Faired bubbles are what the star certificates are for: each must verify valid, with the
  // counts of CGAL's generic calls; and variants made to fail must agree with CGAL too.
  std::mt19937_64 rng(2026);
  std::uniform_real_distribution<double> unit(0, 1);
  int faired_count = 0, outside = 0, boundary = 0, self = 0;
  for (CellKind kind : kCellKinds) {
    for (std::uint64_t seed = 1; seed <= 3; ++seed) {
      Soup s;
      HexCell cell;
      Vec3 k;
      if (!faired(kind, seed, 2, s, cell, k)) continue;
      ++faired_count;
      const std::string name = std::string(to_string(kind)) + " seed " + std::to_string(seed);
      const VerifyReport r = expect_agrees(s, cell, name);
      EXPECT_TRUE(r.valid()) << name << ": " << r.verdict();
      const int n = static_cast<int>(s.positions.size());
      Soup t = s;  // a vertex pushed out along its ray
      const int v = static_cast<int>(unit(rng) * n) % n;
      t.positions[v] = k + 1.5 * (s.positions[v] - k);
      outside += expect_agrees(t, cell, name + " pushed out").vertices_outside > 0;
      t = s;  // a vertex exactly on a control vertex (on the boundary)
      Vec3 control[kControlVertices];
      control_positions(cell.corners, control);
      t.positions[v] = control[v % kControlVertices];
      boundary += expect_agrees(t, cell, name + " on boundary").vertices_on_boundary > 0;
      t = s;  // a vertex pulled through the centre and past the far side: its fan crosses it
      t.positions[v] = k - 1.3 * (s.positions[v] - k);
      self += expect_agrees(t, cell, name + " through").self_intersecting_pairs > 0;
      t = s;  // a small tangential push: a fold or a graze, decided exactly
      const Vec3 d = s.positions[(v + 1) % n] - s.positions[v];
      t.positions[v] += 0.9 * d;
      expect_agrees(t, cell, name + " fold");
      t = s;  // every vertex moved radially by noise: still star-shaped, maybe not contained
      for (Vec3& p : t.positions) p = k + (1 + 0.02 * (2 * unit(rng) - 1)) * (p - k);
      expect_agrees(t, cell, name + " radial noise");
    }
  }
  std::printf(
      "[ info ] %d faired bubbles; variants: %d outside, %d on the boundary, %d "
      "self-intersecting\n",
      faired_count, outside, boundary, self);
  EXPECT_GE(faired_count, 20);
  EXPECT_GE(outside, faired_count / 2);
  EXPECT_GE(boundary, faired_count / 2);
  EXPECT_GE(self, faired_count / 2);
}

TEST(VerifySurface, AdaptiveBubblesAgreeWithCgal) {
  // Non-uniformly refined surfaces (their own triangle lists, T-junction-free red-green
  // refinement): the same verdicts as CGAL, valid as made, and a vertex pushed out or through.
  int refined = 0;
  for (CellKind kind : kCellKinds) {
    Soup s;
    HexCell cell;
    Vec3 k;
    if (!faired(kind, 3, 2, s, cell, k, true)) continue;
    refined += s.triangles.size() > 768;
    const std::string name = std::string(to_string(kind)) + " adaptive";
    EXPECT_TRUE(expect_agrees(s, cell, name).valid()) << name;
    const int v = static_cast<int>(s.positions.size()) - 1;  // the refinement's last vertex
    Soup t = s;
    t.positions[v] = k + 1.5 * (s.positions[v] - k);
    expect_agrees(t, cell, name + " pushed out");
    t.positions[v] = k - 1.3 * (s.positions[v] - k);
    expect_agrees(t, cell, name + " through");
  }
  EXPECT_GE(refined, 3);  // the fixture must hold refined surfaces
}

TEST(VerifySurface, TwoNestedOrCoincidentCopiesAreNotEmbedded) {
  // A surface covering every direction twice is not a sphere the star certificate accepts:
  // two nested copies do not intersect, two coincident copies intersect everywhere.
  Soup s;
  HexCell cell;
  Vec3 k;
  ASSERT_TRUE(faired(CellKind::convex, 5, 1, s, cell, k));
  const int n = static_cast<int>(s.positions.size());
  for (double scale : {0.9, 1.0}) {
    Soup t = s;
    for (int v = 0; v < n; ++v) t.positions.push_back(k + scale * (s.positions[v] - k));
    for (const Tri& tri : s.triangles) t.triangles.push_back({tri[0] + n, tri[1] + n, tri[2] + n});
    const VerifyReport r = expect_agrees(t, cell, "scale " + std::to_string(scale));
    if (scale < 1) {
      EXPECT_TRUE(r.valid()) << r.verdict();
    } else {
      EXPECT_GT(r.self_intersecting_pairs, 0);
    }
  }
}

TEST(VerifySurface, FarFromTheOriginAgreesWithCgal) {
  // Coordinates near 1e6 with a unit cell: the filters' bounds must still hold (or refuse).
  Soup s;
  HexCell cell;
  Vec3 k;
  ASSERT_TRUE(faired(CellKind::twisted, 4, 2, s, cell, k));
  const Vec3 shift(1e6, -2e6, 3e6);
  for (Vec3& p : s.positions) p += shift;
  for (Vec3& p : cell.corners) p += shift;
  k += shift;
  EXPECT_TRUE(expect_agrees(s, cell, "far").valid());
  Soup t = s;
  t.positions[11] = k + 1.5 * (s.positions[11] - k);
  expect_agrees(t, cell, "far pushed out");
  t.positions[11] = k - 1.3 * (s.positions[11] - k);
  expect_agrees(t, cell, "far through");
}

TEST(VerifySurface, RejectsBadInput) {
  Soup s = refined_control(cube(), 0);
  s.triangles[3][1] = 99;
  EXPECT_THROW(verify_surface(s.positions, s.triangles, cube()), InvalidInput);
  s = refined_control(cube(), 0);
  s.positions[4].y() = std::nan("");
  EXPECT_THROW(verify_surface(s.positions, s.triangles, cube()), InvalidInput);
}

// (f) ---------------------------------------------------------------------------------------

TEST(ControlMesh, CubeAndMildTwistsDoNotSelfIntersect) {
  EXPECT_FALSE(control_mesh_self_intersects(cube()));
  for (double deg : {5.0, 10.0, 30.0, 45.0}) {
    EXPECT_FALSE(control_mesh_self_intersects(twisted_cube(deg))) << deg;
    EXPECT_FALSE(control_mesh_self_intersects(twisted_cube(-deg))) << deg;
  }
  std::mt19937_64 rng(3);
  for (int i = 0; i < 50; ++i) {
    EXPECT_FALSE(control_mesh_self_intersects(jittered_cube(rng, 0.15))) << i;
  }
}

TEST(ControlMesh, HalfTurnAndFoldedCellsSelfIntersect) {
  // A twisted square prism stays an embedded polyhedron for every twist below a half turn
  // (CGAL agrees, see below): only the half turn, where the four side-face centres meet on the
  // axis, intersects.
  EXPECT_FALSE(control_mesh_self_intersects(twisted_cube(170)));
  EXPECT_TRUE(control_mesh_self_intersects(twisted_cube(180)));
  EXPECT_TRUE(control_mesh_self_intersects(twisted_cube(-180)));
  HexCell swapped = cube();  // corners 5 and 6 exchanged: faces 1, 2 and 5 become bow ties
  std::swap(swapped.corners[5], swapped.corners[6]);
  EXPECT_TRUE(control_mesh_self_intersects(swapped));
  HexCell pushed = cube();  // corner 6 pushed through the bottom face
  pushed.corners[6] = Vec3(0.2, 0.3, -0.2);
  EXPECT_TRUE(control_mesh_self_intersects(pushed));
}

TEST(ControlMesh, AgreesWithCgalDoesSelfIntersect) {
  std::vector<HexCell> cells;
  for (int deg = -180; deg <= 180; deg += 5) cells.push_back(twisted_cube(deg));
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> unit(0, 1);
  for (int i = 0; i < 60; ++i) {
    HexCell c = jittered_cube(rng, 0.15);
    // Pull one corner toward the opposite corner, part of the way or through the cell.
    const int opposite[8] = {6, 7, 4, 5, 2, 3, 0, 1};
    const int k = i % 8;
    const double t = 0.3 + 1.5 * unit(rng);
    c.corners[k] += t * (c.corners[opposite[k]] - c.corners[k]);
    cells.push_back(c);
  }
  HexCell swapped = cube();
  std::swap(swapped.corners[5], swapped.corners[6]);
  cells.push_back(swapped);
  int intersecting = 0, clean = 0;
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const bool cgal = PMP::does_self_intersect(to_cgal(refined_control(cells[i], 0)));
    EXPECT_EQ(control_mesh_self_intersects(cells[i]), cgal) << "cell " << i;
    intersecting += cgal;
    clean += !cgal;
  }
  EXPECT_GE(intersecting, 10);
  EXPECT_GE(clean, 10);
}

}  // namespace
}  // namespace bubbles::geometry
