// The project's Loop stencils against OpenSubdiv, and properties of the Loop limit of bubble
// control meshes.
#include "geometry/loop_reference.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <numeric>
#include <thread>
#include <unordered_map>

#include "geometry/exceptions.h"
#include "geometry/verify.h"

namespace bubbles::geometry {
namespace {

std::uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b);
}

/// For each level l of `osd`, maps OpenSubdiv's vertex index to the project's, derived from the
/// parent relations only: level 0 is the identity (both number the control mesh alike); a child
/// of parent vertex v maps to map[v]; a child of parent edge (a, b) maps to V_{l-1} + the index of
/// the project's level-(l-1) edge {map[a], map[b]}. Fails the test if the result is not a
/// bijection.
void vertex_maps(const std::vector<OsdLevelTopology>& osd, const SurfaceTopology& ours,
                 std::vector<std::vector<int>>& maps) {
  ASSERT_EQ(osd.size(), ours.levels.size());
  maps.assign(osd.size(), {});
  ASSERT_EQ(osd[0].n_vertices, kControlVertices);
  maps[0].resize(kControlVertices);
  std::iota(maps[0].begin(), maps[0].end(), 0);
  for (std::size_t l = 1; l < osd.size(); ++l) {
    const TopologyLevel& parent = ours.levels[l - 1];
    ASSERT_EQ(osd[l].n_vertices, ours.levels[l].n_vertices) << "level " << l;
    std::unordered_map<std::uint64_t, int> edge_index;
    for (std::size_t e = 0; e < parent.edges.size(); ++e) {
      edge_index.emplace(edge_key(parent.edges[e][0], parent.edges[e][1]), static_cast<int>(e));
    }
    const std::vector<int>& up = maps[l - 1];
    std::vector<int>& map = maps[l];
    map.assign(osd[l].n_vertices, -1);
    std::vector<int> hits(ours.levels[l].n_vertices, 0);
    for (int v = 0; v < osd[l].n_vertices; ++v) {
      const int pv = osd[l].parent_vertex[v];
      const auto pe = osd[l].parent_edge[v];
      ASSERT_TRUE((pv >= 0) != (pe[0] >= 0))
          << "level " << l << " vertex " << v << " needs exactly one parent vertex or edge";
      if (pv >= 0) {
        map[v] = up[pv];
      } else {
        const auto it = edge_index.find(edge_key(up[pe[0]], up[pe[1]]));
        ASSERT_NE(it, edge_index.end()) << "level " << l << ": OpenSubdiv parent edge of vertex "
                                        << v << " is not an edge of the project's topology";
        map[v] = parent.n_vertices + it->second;
      }
      ASSERT_GE(map[v], 0);
      ASSERT_LT(map[v], ours.levels[l].n_vertices);
      ++hits[map[v]];
    }
    for (int u = 0; u < ours.levels[l].n_vertices; ++u) {
      ASSERT_EQ(hits[u], 1) << "level " << l << ": project vertex " << u << " is the image of "
                            << hits[u] << " OpenSubdiv vertices";
    }
  }
}

/// The triangle rotated so that its smallest index comes first (orientation kept).
Tri canonical(Tri t) {
  std::rotate(t.begin(), std::min_element(t.begin(), t.end()), t.end());
  return t;
}

std::vector<Tri> canonical_sorted(std::vector<Tri> tris) {
  for (Tri& t : tris) t = canonical(t);
  std::sort(tris.begin(), tris.end());
  return tris;
}

std::vector<HexCell> test_cells() {
  std::vector<HexCell> cells{unit_cube()};
  for (CellKind kind : {CellKind::convex, CellKind::concave, CellKind::thin, CellKind::twisted}) {
    for (std::uint64_t seed : {1u, 2u, 3u, 17u}) cells.push_back(random_cell(kind, seed));
  }
  return cells;
}

double diagonal(const HexCell& cell) {
  Vec3 lo = cell.corners[0], hi = cell.corners[0];
  for (const Vec3& p : cell.corners) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

TEST(LoopReference, SplitTopologyMatchesOpenSubdiv) {
  for (int depth = 0; depth <= 3; ++depth) {
    SCOPED_TRACE("depth " + std::to_string(depth));
    const auto osd = opensubdiv_loop_topology(depth);
    const SurfaceTopology& ours = surface_topology(depth);
    std::vector<std::vector<int>> maps;
    vertex_maps(osd, ours, maps);
    if (HasFatalFailure()) return;
    for (int l = 0; l <= depth; ++l) {
      std::vector<Tri> mapped = osd[l].triangles;
      for (Tri& t : mapped) {
        for (int& v : t) v = maps[l][v];
      }
      ASSERT_EQ(mapped.size(), ours.levels[l].triangles.size()) << "level " << l;
      EXPECT_EQ(canonical_sorted(mapped), canonical_sorted(ours.levels[l].triangles))
          << "level " << l << ": triangle sets (with orientation) differ";
    }
  }
}

// topology.h promises OpenSubdiv's child triangle order: triangle i of each level is OpenSubdiv's
// triangle i, corner for corner. (OpenSubdiv's children of (a, b, c) are (a, ab, ca), (ab, b, bc),
// (ca, bc, c), (bc, ca, ab); the same triangle with other first corners would still pass
// SplitTopologyMatchesOpenSubdiv but number the next level's children differently.)
TEST(LoopReference, ChildTriangleOrderMatchesOpenSubdiv) {
  const int depth = 3;
  const auto osd = opensubdiv_loop_topology(depth);
  const SurfaceTopology& ours = surface_topology(depth);
  std::vector<std::vector<int>> maps;
  vertex_maps(osd, ours, maps);
  if (HasFatalFailure()) return;
  for (int l = 0; l <= depth; ++l) {
    int differing = 0, rotated = 0, first = -1;
    for (std::size_t t = 0; t < osd[l].triangles.size(); ++t) {
      Tri m = osd[l].triangles[t];
      for (int& v : m) v = maps[l][v];
      const Tri& mine = ours.levels[l].triangles[t];
      if (m != mine) {
        if (first < 0) first = static_cast<int>(t);
        ++differing;
        if (canonical(m) == canonical(mine)) ++rotated;
      }
    }
    EXPECT_EQ(differing, 0) << "level " << l << ": " << differing << " triangles differ from "
                            << "OpenSubdiv's (" << rotated << " only by the rotation of their "
                            << "corners), the first is " << first;
  }
}

TEST(LoopReference, OpenSubdivVertexOrderIsParentVerticesThenEdges) {
  const auto osd = opensubdiv_loop_topology(2);
  for (int l = 1; l <= 2; ++l) {
    const int parents = osd[l - 1].n_vertices;
    for (int v = 0; v < osd[l].n_vertices; ++v) {
      EXPECT_EQ(osd[l].parent_vertex[v], v < parents ? v : -1) << "level " << l << " vertex " << v;
    }
  }
}

void expect_close(const std::vector<Vec3>& osd, const std::vector<Vec3>& ours,
                  const std::vector<int>& map, double tolerance, const std::string& what) {
  ASSERT_EQ(osd.size(), ours.size()) << what;
  ASSERT_EQ(osd.size(), map.size()) << what;
  double worst = 0;
  int worst_vertex = -1;
  for (std::size_t v = 0; v < osd.size(); ++v) {
    const double d = (osd[v] - ours[map[v]]).norm();
    if (d > worst) {
      worst = d;
      worst_vertex = static_cast<int>(v);
    }
  }
  EXPECT_LE(worst, tolerance) << what << ": OpenSubdiv vertex " << worst_vertex;
}

TEST(LoopReference, PositionsAndLimitMatchOpenSubdiv) {
  const std::vector<HexCell> cells = test_cells();
  for (int depth = 0; depth <= 3; ++depth) {
    std::vector<std::vector<int>> maps;
    vertex_maps(opensubdiv_loop_topology(depth), surface_topology(depth), maps);
    if (HasFatalFailure()) return;
    for (std::size_t c = 0; c < cells.size(); ++c) {
      const std::string what = "depth " + std::to_string(depth) + " cell " + std::to_string(c);
      const double tol = 1e-9 * std::max(1.0, diagonal(cells[c]));
      expect_close(opensubdiv_loop_positions(cells[c], depth), loop_positions(cells[c], depth),
                   maps[depth], tol, what + " positions");
      expect_close(opensubdiv_loop_limit(cells[c], depth), loop_limit_positions(cells[c], depth),
                   maps[depth], tol, what + " limit");
    }
  }
}

TEST(LoopReference, DepthZeroIsTheControlMesh) {
  const HexCell cell = random_cell(CellKind::concave, 5);
  std::array<Vec3, kControlVertices> control;
  control_positions(cell.corners, control.data());
  const auto p = loop_positions(cell, 0);
  ASSERT_EQ(p.size(), static_cast<std::size_t>(kControlVertices));
  for (int v = 0; v < kControlVertices; ++v) EXPECT_EQ(p[v], control[v]) << v;
}

TEST(LoopReference, RejectsBadDepth) {
  const HexCell cell = unit_cube();
  EXPECT_THROW(loop_positions(cell, -1), InvalidInput);
  EXPECT_THROW(loop_limit_positions(cell, kMaxDepth + 1), InvalidInput);
  EXPECT_THROW(opensubdiv_loop_positions(cell, kMaxDepth + 1), InvalidInput);
  EXPECT_THROW(opensubdiv_loop_topology(-1), InvalidInput);
}

// The limit point of a vertex does not depend on the level it is evaluated from: the first
// V_{d-1} vertices of depth d are the vertices of depth d-1.
TEST(LoopReference, LimitIsIndependentOfDepth) {
  for (const HexCell& cell : test_cells()) {
    const double tol = 1e-12 * std::max(1.0, diagonal(cell));
    std::vector<Vec3> coarse = loop_limit_positions(cell, 0);
    for (int depth = 1; depth <= 4; ++depth) {
      const std::vector<Vec3> fine = loop_limit_positions(cell, depth);
      for (std::size_t v = 0; v < coarse.size(); ++v) {
        ASSERT_LE((fine[v] - coarse[v]).norm(), tol) << "depth " << depth << " vertex " << v;
      }
      coarse = fine;
    }
  }
}

// The unit cube's control mesh has the cube's 48 symmetries; so must its Loop limit.
TEST(LoopReference, CubeLimitHasTheCubeSymmetries) {
  const HexCell cube = unit_cube();
  const Vec3 centre(0.5, 0.5, 0.5);
  for (int depth = 1; depth <= 3; ++depth) {
    const std::vector<Vec3> limit = loop_limit_positions(cube, depth);
    for (const Vec3& p : limit) {
      ASSERT_TRUE((p.array() >= -1e-15).all() && (p.array() <= 1 + 1e-15).all())
          << "limit point outside the convex hull of the control points";
    }
    std::array<int, 3> perm{0, 1, 2};
    int symmetries = 0;
    do {
      for (int signs = 0; signs < 8; ++signs) {
        ++symmetries;
        std::vector<int> hits(limit.size(), 0);
        double worst = 0;
        for (const Vec3& p : limit) {
          Vec3 q;
          for (int k = 0; k < 3; ++k) {
            const double x = p[perm[k]] - centre[perm[k]];
            q[k] = centre[k] + ((signs >> k) & 1 ? -x : x);
          }
          int best = -1;
          double best_d = 1e300;
          for (std::size_t u = 0; u < limit.size(); ++u) {
            const double d = (limit[u] - q).squaredNorm();
            if (d < best_d) {
              best_d = d;
              best = static_cast<int>(u);
            }
          }
          ++hits[best];
          worst = std::max(worst, std::sqrt(best_d));
        }
        EXPECT_LE(worst, 1e-12) << "depth " << depth << " symmetry " << symmetries;
        EXPECT_EQ(std::count(hits.begin(), hits.end(), 1), static_cast<long>(limit.size()))
            << "depth " << depth << " symmetry " << symmetries << " is not a bijection";
      }
    } while (std::next_permutation(perm.begin(), perm.end()));
    EXPECT_EQ(symmetries, 48);
  }
}

TEST(LoopReference, StencilsAreThreadSafe) {
  const HexCell cell = random_cell(CellKind::twisted, 9);
  const int depth = 5;  // not built by any other test
  std::vector<std::vector<Vec3>> results(4);
  std::vector<std::thread> threads;
  for (auto& r : results) {
    threads.emplace_back([&r, &cell] { r = loop_positions(cell, depth); });
  }
  for (auto& t : threads) t.join();
  for (const auto& r : results) {
    ASSERT_EQ(r.size(), static_cast<std::size_t>(vertex_count(depth)));
    EXPECT_EQ(r, results[0]);
  }
}

// Earlier measurements: the Loop limit surface of a jittered unit cube is not contained in the
// cell's bounding volume (the control polyhedron), which is why the project fairs with explicit
// containment instead of using the Loop surface. Checked exactly with verify_surface: on every one
// of these jittered cubes (corners moved up to 0.15) some limit vertices lie strictly outside.
TEST(LoopReference, LoopLimitOfJitteredCubesLeavesTheControlPolyhedron) {
  VerifyOptions options;
  options.check_self_intersection = false;
  for (int depth = 2; depth <= 3; ++depth) {
    const auto& triangles = surface_topology(depth).finest().triangles;
    for (int seed = 1; seed <= 10; ++seed) {
      const HexCell cell = random_cell(CellKind::convex, seed);
      const VerifyReport report =
          verify_surface(loop_limit_positions(cell, depth), triangles, cell, options);
      EXPECT_GT(report.vertices_outside, 0)
          << "depth " << depth << " seed " << seed << ": " << report.verdict();
      EXPECT_FALSE(report.contained()) << "depth " << depth << " seed " << seed;
    }
    // The unit cube: the limit lies in the convex hull of the control points, which is the cube,
    // so no vertex is outside (the face-centre limits lie on the faces, up to rounding).
    const HexCell cube = unit_cube();
    const VerifyReport cube_report =
        verify_surface(loop_limit_positions(cube, depth), triangles, cube, options);
    EXPECT_EQ(cube_report.vertices_outside, 0) << cube_report.verdict();
  }
}

}  // namespace
}  // namespace bubbles::geometry
