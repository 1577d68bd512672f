#pragma once
// What the verifier tests share (verify_test.cpp, verify_star_test.cpp, distance_test.cpp): the
// surface soups, procedural cells and CGAL's generic calls that the verdicts are checked against.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/intersections.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/hex_cell.h"
#include "geometry/metrics.h"
#include "geometry/surface.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "geometry/verify_cgal_internal.h"

namespace bubbles::geometry::verify_test {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using CPoint = K::Point_3;
using CMesh = CGAL::Surface_mesh<CPoint>;
namespace PMP = CGAL::Polygon_mesh_processing;

struct Soup {
  std::vector<Vec3> positions;
  std::vector<Tri> triangles;
};

inline HexCell cube() {
  HexCell c;
  const double uvw[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                            {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};
  for (int i = 0; i < 8; ++i) c.corners[i] = Vec3(uvw[i][0], uvw[i][1], uvw[i][2]);
  return c;
}

/// Unit cube with corners moved by up to `jitter` in each coordinate.
inline HexCell jittered_cube(std::mt19937_64& rng, double jitter) {
  std::uniform_real_distribution<double> u(-jitter, jitter);
  HexCell c = cube();
  for (Vec3& p : c.corners) p += Vec3(u(rng), u(rng), u(rng));
  return c;
}

/// The cube with its top face (corners 4-7) rotated by `degrees` about the vertical axis.
inline HexCell twisted_cube(double degrees) {
  HexCell c = cube();
  const double a = degrees * M_PI / 180, ca = std::cos(a), sa = std::sin(a);
  for (int i = 4; i < 8; ++i) {
    const Vec3 d = c.corners[i] - Vec3(0.5, 0.5, 1);
    c.corners[i] = Vec3(0.5 + ca * d.x() - sa * d.y(), 0.5 + sa * d.x() + ca * d.y(), 1);
  }
  return c;
}

inline Vec3 centre(const HexCell& cell) {
  Vec3 c = Vec3::Zero();
  for (const Vec3& p : cell.corners) c += p;
  return c / 8;
}

/// The refined control mesh of the cell at `depth` (every vertex on the bounding volume's
/// boundary): new vertices are midpoints of their parent edges.
inline Soup refined_control(const HexCell& cell, int depth) {
  const SurfaceTopology& topo = surface_topology(depth);
  Soup s;
  s.positions.resize(topo.finest().n_vertices);
  control_positions(cell.corners, s.positions.data());
  for (int v = kControlVertices; v < topo.finest().n_vertices; ++v) {
    const VertexInfo& info = topo.vertices[v];
    s.positions[v] = 0.5 * (s.positions[info.parent[0]] + s.positions[info.parent[1]]);
  }
  s.triangles = topo.finest().triangles;
  return s;
}

inline void shrink(Soup& s, const Vec3& c, double factor) {
  for (Vec3& p : s.positions) p = c + factor * (p - c);
}

inline CMesh to_cgal(const Soup& s) {
  CMesh m;
  std::vector<CMesh::Vertex_index> v;
  for (const Vec3& p : s.positions) v.push_back(m.add_vertex(CPoint(p.x(), p.y(), p.z())));
  for (const Tri& t : s.triangles) {
    const auto f = m.add_face(v[t[0]], v[t[1]], v[t[2]]);
    EXPECT_NE(f, CMesh::null_face());
  }
  return m;
}

inline CPoint cp(const Vec3& p) {
  return CPoint(p.x(), p.y(), p.z());
}

/// The counts of CGAL's generic calls for `s` in `cell`: PMP::self_intersections pairs,
/// Side_of_triangle_mesh of the control polyhedron at every vertex, and brute-force
/// do_intersect of every surface triangle with every control triangle.
struct CgalCounts {
  int pairs = 0, outside = 0, on_boundary = 0, crossing = 0;
};

inline CgalCounts cgal_counts(const Soup& s, const HexCell& cell) {
  CgalCounts c;
  const CMesh mesh = to_cgal(s);
  std::vector<std::pair<CMesh::Face_index, CMesh::Face_index>> pairs;
  PMP::self_intersections(mesh, std::back_inserter(pairs));
  c.pairs = static_cast<int>(pairs.size());
  const Soup ctl = refined_control(cell, 0);
  const CMesh ctl_mesh = to_cgal(ctl);
  CGAL::Side_of_triangle_mesh<CMesh, K> side(ctl_mesh);
  for (const Vec3& p : s.positions) {
    const CGAL::Bounded_side b = side(cp(p));
    c.outside += b == CGAL::ON_UNBOUNDED_SIDE;
    c.on_boundary += b == CGAL::ON_BOUNDARY;
  }
  for (const Tri& t : s.triangles) {
    const K::Triangle_3 a(cp(s.positions[t[0]]), cp(s.positions[t[1]]), cp(s.positions[t[2]]));
    for (const Tri& u : ctl.triangles) {
      const K::Triangle_3 b(cp(ctl.positions[u[0]]), cp(ctl.positions[u[1]]),
                            cp(ctl.positions[u[2]]));
      if (CGAL::do_intersect(a, b)) {
        ++c.crossing;
        break;
      }
    }
  }
  return c;
}

/// verify_surface agrees with CGAL's generic calls on s; returns its report.
inline VerifyReport expect_agrees(const Soup& s, const HexCell& cell, const std::string& label) {
  const VerifyReport r = verify_surface(s.positions, s.triangles, cell);
  const CgalCounts c = cgal_counts(s, cell);
  EXPECT_EQ(r.self_intersecting_pairs, c.pairs) << label;
  EXPECT_EQ(r.vertices_outside, c.outside) << label;
  EXPECT_EQ(r.vertices_on_boundary, c.on_boundary) << label;
  EXPECT_EQ(r.triangles_crossing, c.crossing) << label;
  return r;
}

/// A faired depth-`depth` bubble of a random cell as a soup, with its kernel point; adaptive
/// (non-uniformly refined, its own triangles) when `adaptive`.
inline bool faired(CellKind kind, std::uint64_t seed, int depth, Soup& s, HexCell& cell,
                   Vec3& kernel, bool adaptive = false) {
  cell = random_cell(kind, seed);
  SurfaceOptions o;
  o.depth = depth;
  o.adaptive.enabled = adaptive;
  const Surface surf = make_surface(cell, o);
  if (surf.status != SurfaceStatus::ok) return false;
  s.positions = surf.positions;
  s.triangles = surface_triangles(surf);
  kernel = surf.kernel_point;
  return true;
}

}  // namespace bubbles::geometry::verify_test
