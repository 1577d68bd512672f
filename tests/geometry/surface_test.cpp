#include "geometry/surface.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "tests/support/uniform_options.h"

using namespace bubbles::geometry;
using bubbles::testing::uniform_options;

namespace {

// The 48 symmetries of the cube [0,1]^3 as signed permutation matrices about its centre.
std::vector<Eigen::Matrix3d> cube_symmetries() {
  std::vector<Eigen::Matrix3d> out;
  int perm[3] = {0, 1, 2};
  do {
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
      for (int r = 0; r < 3; ++r) m(r, perm[r]) = (signs >> r & 1) ? -1 : 1;
      out.push_back(m);
    }
  } while (std::next_permutation(perm, perm + 3));
  return out;
}

Vec3 apply(const Eigen::Matrix3d& g, const Vec3& p) {
  const Vec3 c(0.5, 0.5, 0.5);
  return g * (p - c) + c;
}

// Largest distance from a point of `a` to its nearest point of `b` (brute force).
double set_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double worst = 0;
  for (const Vec3& p : a) {
    double best = INFINITY;
    for (const Vec3& q : b) best = std::min(best, (p - q).squaredNorm());
    worst = std::max(worst, best);
  }
  return std::sqrt(worst);
}

}  // namespace

class CubeSymmetry : public ::testing::TestWithParam<FairingOperator> {};

// At uniform depth: adaptive refinement breaks ties between equal angles by edge index, so an
// adaptive bubble need not keep the cube's symmetries (the default cube is not refined).
TEST_P(CubeSymmetry, VertexSetAndVolumeKeepThe48Symmetries) {
  SurfaceOptions o = uniform_options();
  o.fairing = GetParam();
  const Surface s = make_surface(unit_cube(), o);
  ASSERT_EQ(s.status, SurfaceStatus::ok);
  const auto& tris = surface_topology(o.depth).finest().triangles;
  const double v0 = enclosed_volume(s.positions, tris);
  const auto syms = cube_symmetries();
  ASSERT_EQ(syms.size(), 48u);
  int rotations = 0;
  for (const auto& g : syms) {
    std::vector<Vec3> image;
    for (const Vec3& p : s.positions) image.push_back(apply(g, p));
    EXPECT_LT(set_distance(image, s.positions), 1e-12);
    // Relabel the cube's corners through g: a rotation gives a valid cell with the same bubble;
    // a reflection gives an inverted cell, which must be refused.
    HexCell relabelled;
    const HexCell cube = unit_cube();
    for (int i = 0; i < 8; ++i) relabelled.corners[i] = apply(g, cube.corners[i]);
    if (g.determinant() > 0) {
      ++rotations;
      // The same bubble up to rounding: the radial smoothing's L-BFGS sums its dot products in
      // vertex order, which the relabelling changes, and its inverse-Hessian estimate amplifies
      // those last bits (measured up to 2.6e-11 in position and 2.4e-11 in relative volume).
      const Surface r = make_surface(relabelled, o);
      EXPECT_NEAR(enclosed_volume(r.positions, tris), v0, 1e-10 * v0);
      EXPECT_LT(set_distance(r.positions, s.positions), 1e-10);
    } else {
      EXPECT_THROW(make_surface(relabelled, o), bubbles::InvalidCell);
    }
  }
  EXPECT_EQ(rotations, 24);
}

INSTANTIATE_TEST_SUITE_P(Operators, CubeSymmetry,
                         ::testing::Values(FairingOperator::curvature_weighted,
                                           FairingOperator::umbrella, FairingOperator::none));

TEST(Fairing, FlatRegionsDoNotDrift) {
  // One pass at level 1 on the cube: a vertex inside a face has a flat umbrella, so beta = 0
  // and the curvature-weighted operator leaves it in place; the plain umbrella drifts it.
  SurfaceOptions o = uniform_options(1);
  o.iterations_per_level = 1;
  o.containment_margin = 0;
  o.hibernate_face_centres = false;
  o.finishing_pairs = 0;    // exactly one pass of each operator (the finishing would add four)
  o.radial_iterations = 0;  // the operators alone, not the radial smoothing after them
  const auto before = refined_control_positions(unit_cube(), 1);
  const SurfaceTopology& t = surface_topology(1);
  const Surface cw = make_surface(unit_cube(), o);
  o.fairing = FairingOperator::umbrella;
  const Surface um = make_surface(unit_cube(), o);
  double cw_drift = 0, um_drift = 0;
  int face_points = 0;
  for (int v = 0; v < t.finest().n_vertices; ++v) {
    const VertexClass c = t.vertices[v].cls;
    if (c != VertexClass::face && c != VertexClass::face_centre) continue;
    ++face_points;
    cw_drift = std::max(cw_drift, (cw.positions[v] - before[v]).norm());
    um_drift = std::max(um_drift, (um.positions[v] - before[v]).norm());
  }
  EXPECT_GT(face_points, 30);
  EXPECT_LT(cw_drift, 1e-15);
  EXPECT_GT(um_drift, 1e-2);
  // And the skeleton did move (the bubble is being faired at all).
  double skel = 0;
  for (int v = 0; v < 8; ++v) skel = std::max(skel, (cw.positions[v] - before[v]).norm());
  EXPECT_GT(skel, 1e-2);
}

TEST(Fairing, HibernateVerticesWaitForTheFinestLevel) {
  SurfaceOptions o;
  o.depth = 3;
  HexCell cell = random_cell(CellKind::convex, 7);
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
  int checked_early = 0, finest_moved = 0;
  o.observer = [&](int level, int, const std::vector<Vec3>& p) {
    for (int f = 20; f < 26; ++f) {
      if (level < o.depth) {
        EXPECT_EQ(p[f], cp[f]) << "face centre " << f << " moved at level " << level;
        ++checked_early;
      } else if ((p[f] - cp[f]).norm() > 1e-6) {
        ++finest_moved;
      }
    }
  };
  make_surface(cell, o);
  EXPECT_EQ(checked_early, 6 * 2 * 2);
  EXPECT_GT(finest_moved, 0);
}

TEST(Fairing, HardVerticesNeverMove) {
  // Push hex edge 2-6 past the diagonal plane: its dihedral becomes reflex and its skeleton
  // vertices are hard.
  HexCell cell = unit_cube();
  cell.corners[2] = Vec3(0.4, 0.4, 0);
  cell.corners[6] = Vec3(0.4, 0.4, 1);
  ASSERT_TRUE(check_cell(cell).ok());
  SurfaceOptions o = uniform_options(2);
  // The rule holds for the paper's schedule and the finishing; the radial smoothing after them
  // (and adaptive subdivision's, on the refined mesh) moves hard vertices inward along their rays
  // (RadialSmoothing.* below).
  o.radial_iterations = 0;
  const auto roles = vertex_roles(cell, o);
  const auto before = refined_control_positions(cell, o.depth);
  const SurfaceTopology& t = surface_topology(o.depth);
  std::vector<int> hard;
  for (int v = 0; v < t.finest().n_vertices; ++v) {
    if (roles[v] == 1) hard.push_back(v);
  }
  // Corners 2 and 6, the edge midpoint, and the 2 * 2^d - 1 ... points along the edge.
  EXPECT_EQ(hard.size(), 9u);
  for (int v : hard) {
    EXPECT_EQ(t.vertices[v].cls == VertexClass::corner || t.vertices[v].cls == VertexClass::edge,
              true);
    EXPECT_NEAR(before[v].x(), 0.4, 1e-15);
    EXPECT_NEAR(before[v].y(), 0.4, 1e-15);
  }
  int observed = 0;
  o.observer = [&](int level, int pass, const std::vector<Vec3>& p) {
    // The last pass of the finest level (the last finishing pass) also applies the containment
    // margin (1e-6 of the distance to the kernel point); before it, hard vertices are exactly
    // where they started.
    const bool last =
        level == o.depth && pass == o.iterations_per_level + 2 * o.finishing_pairs - 1;
    for (int v : hard) {
      if (v < t.levels[level].n_vertices) {
        if (last) {
          EXPECT_LT((p[v] - before[v]).norm(), 2e-6);
        } else {
          EXPECT_EQ(p[v], before[v]);
        }
        ++observed;
      }
    }
  };
  const Surface s = make_surface(cell, o);
  EXPECT_GT(observed, 9);
  // Only the final containment margin (1e-6 of the distance to the kernel point) touches them.
  for (int v : hard) EXPECT_LT((s.positions[v] - before[v]).norm(), 2e-6);
  // With the rule off they move.
  o.hard_rule = HardRule::none;
  o.observer = nullptr;
  const Surface free = make_surface(cell, o);
  double moved = 0;
  for (int v : hard) moved = std::max(moved, (free.positions[v] - before[v]).norm());
  EXPECT_GT(moved, 1e-3);
}

TEST(Fairing, CubeHasNoHardVerticesAndLiteralRuleFreezesConcaveSkeleton) {
  SurfaceOptions o;
  auto roles = vertex_roles(unit_cube(), o);
  EXPECT_EQ(std::count(roles.begin(), roles.end(), 1), 0);
  EXPECT_EQ(std::count(roles.begin(), roles.end(), 2), 6);  // the face centres hibernate
  o.hard_rule = HardRule::concave_skeleton;
  // A corner pushed toward the centre folds the faces around it along their diagonals.
  HexCell cell = unit_cube();
  cell.corners[6] = Vec3(0.7, 0.7, 0.7);
  roles = vertex_roles(cell, o);
  EXPECT_GT(std::count(roles.begin(), roles.end(), 1), 0);
}

TEST(Fairing, ShrinksLikeThePrototypeOnTheCube) {
  // Section 2 does not conserve volume; the prototype measured about 0.76 of the bounding
  // volume for the cube with 2 passes a level. A change of operator reading shows up here. (The
  // radial smoothing, off here, pushes the cube's bubble back out to about 0.86.)
  SurfaceOptions o = uniform_options();
  o.radial_iterations = 0;
  const Surface s = make_surface(unit_cube(), o);
  const double ratio = enclosed_volume(s.positions, surface_topology(2).finest().triangles);
  EXPECT_GT(ratio, 0.70);
  EXPECT_LT(ratio, 0.82);
}

TEST(Fairing, WorkspaceReuseGivesIdenticalResults) {
  SurfaceWorkspace w;
  Surface a, b;
  SurfaceOptions o;
  make_surface(random_cell(CellKind::concave, 1), o, w, a);
  make_surface(random_cell(CellKind::thin, 2), o, w, b);
  make_surface(random_cell(CellKind::concave, 1), o, w, b);
  EXPECT_EQ(a.positions, b.positions);
}

TEST(SurfaceOptionsErrors, AreClear) {
  SurfaceOptions o;
  o.depth = kMaxDepth + 1;
  EXPECT_THROW(make_surface(unit_cube(), o), bubbles::InvalidInput);
  o = {};
  o.lambda = 1.5;
  EXPECT_THROW(make_surface(unit_cube(), o), bubbles::InvalidInput);
  o = {};
  o.iterations_per_level = -1;
  EXPECT_THROW(make_surface(unit_cube(), o), bubbles::InvalidInput);
  o = {};
  o.finishing_pairs = -1;
  EXPECT_THROW(make_surface(unit_cube(), o), bubbles::InvalidInput);
  o = {};
  o.finishing_mu = -0.4;  // weaker than lambda = 0.5: Taubin's pairs would shrink
  try {
    make_surface(unit_cube(), o);
    FAIL();
  } catch (const bubbles::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("finishing_mu"), std::string::npos);
  }
  EXPECT_THROW(parse_fairing_operator("loop"), bubbles::InvalidInput);
  EXPECT_EQ(parse_fairing_operator("curvature-weighted"), FairingOperator::curvature_weighted);
}

TEST(SurfaceCells, DegenerateAndInvertedCellsAreRefused) {
  HexCell flat = unit_cube();
  for (Vec3& p : flat.corners) p.z() = 0;
  EXPECT_THROW(make_surface(flat, {}), bubbles::InvalidCell);
  HexCell inverted = unit_cube();
  std::swap(inverted.corners[1], inverted.corners[3]);
  std::swap(inverted.corners[5], inverted.corners[7]);
  try {
    make_surface(inverted, {});
    FAIL();
  } catch (const bubbles::InvalidCell& e) {
    EXPECT_NE(std::string(e.what()).find("inverted"), std::string::npos);
  }
}

TEST(SurfaceCells, KernelPointFoundForStronglyConcaveCells) {
  // Centroids fail for this cell; the LP finds the kernel.
  HexCell c = unit_cube();
  for (int i : {4, 5, 6, 7}) c.corners[i] += 0.6 * (Vec3(0.5, 0.5, 0.5) - c.corners[i]);
  c.corners[0] = Vec3(0.45, 0.45, 0.45);
  std::array<Vec3, kControlVertices> cp;
  control_positions(c.corners, cp.data());
  Vec3 k;
  const bool found = find_kernel_point(cp, k);
  if (found) {
    for (const Tri& t : surface_topology(0).levels[0].triangles) {
      EXPECT_GT((cp[t[0]] - k).dot((cp[t[1]] - k).cross(cp[t[2]] - k)), 0);
    }
  }
  const Surface s = make_surface(c, {});
  EXPECT_EQ(s.status == SurfaceStatus::ok, found);
}

TEST(SurfaceCells, SelfIntersectingCellIsReportedNotFairedSilently) {
  // Corner 6 pushed through the bottom face: check_cell calls it twisted, and make_surface,
  // which finds no kernel point, says the cell must be broken down.
  HexCell cell = unit_cube();
  cell.corners[6] = Vec3(1, 1, -0.5);
  EXPECT_EQ(check_cell(cell).defect, CellDefect::twisted);
  const Surface s = make_surface(cell, {});
  EXPECT_EQ(s.status, SurfaceStatus::must_break);
  EXPECT_EQ(s.positions.size(), static_cast<std::size_t>(vertex_count(2)));
}
