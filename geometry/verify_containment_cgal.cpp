// Containment of a surface in its cell's bounding volume, exact: the surface triangles that meet
// the boundary, then union-find over the others and one exact point-in-polyhedron test per class
// (verify_cgal_internal.h, point 3).
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "geometry/verify_cgal_internal.h"

namespace bubbles::geometry {
using namespace verify_internal;
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;

// ------------------------------------------------------------------------------------------
// Exact intersection of possibly degenerate triangles (CGAL's do_intersect requires
// non-degenerate arguments): a collinear triangle is the segment between its extreme points,
// a triangle with three equal vertices is a point.

struct Shape {
  int dim;  // 2 triangle, 1 segment, 0 point
  Point p[3];
};

Shape make_shape(const Point& a, const Point& b, const Point& c) {
  if (!CGAL::collinear(a, b, c)) return {2, {a, b, c}};
  if (a == b && b == c) return {0, {a, a, a}};
  if (CGAL::collinear_are_ordered_along_line(b, a, c)) return {1, {b, c, c}};
  if (CGAL::collinear_are_ordered_along_line(a, b, c)) return {1, {a, c, c}};
  return {1, {a, b, b}};
}

bool shapes_intersect(const Shape& s, const Shape& t) {
  if (s.dim < t.dim) return shapes_intersect(t, s);
  if (s.dim == 2) {
    const Triangle ts(s.p[0], s.p[1], s.p[2]);
    if (t.dim == 2) return CGAL::do_intersect(ts, Triangle(t.p[0], t.p[1], t.p[2]));
    if (t.dim == 1) return CGAL::do_intersect(ts, Segment(t.p[0], t.p[1]));
    return ts.has_on(t.p[0]);
  }
  if (s.dim == 1) {
    const Segment ss(s.p[0], s.p[1]);
    if (t.dim == 1) return CGAL::do_intersect(ss, Segment(t.p[0], t.p[1]));
    return ss.has_on(t.p[0]);
  }
  return s.p[0] == t.p[0];
}

/// Triangle t of s as a shape.
Shape shape(const TriSet& s, int t) {
  return make_shape(s.point<Point>(s.tris[t][0]), s.point<Point>(s.tris[t][1]),
                    s.point<Point>(s.tris[t][2]));
}

// ------------------------------------------------------------------------------------------
// Point in the closed control polyhedron, exact.

enum class Side : std::int8_t { unknown = -1, inside, boundary, outside };

struct Control {
  std::array<Vec3, kControlVertices> positions;
  TriSet set;
  Box box;
};

void build_control(const HexCell& cell, Control& ctl) {
  control_positions(cell.corners, ctl.positions.data());
  ctl.set.build(ctl.positions[0].data(), control_triangles(), kControlTriangles, false);
  for (int k = 0; k < 3; ++k) {
    ctl.box.lo[k] = ctl.box.hi[k] = ctl.positions[0][k];
    for (const Vec3& p : ctl.positions) {
      ctl.box.lo[k] = std::min(ctl.box.lo[k], p[k]);
      ctl.box.hi[k] = std::max(ctl.box.hi[k], p[k]);
    }
  }
}

/// Directions for the parity ray, far from axes and from each other; used in turn whenever a
/// ray hits an edge or a vertex of the polyhedron.
Vec3 ray_direction(int attempt) {
  const double golden = 0.6180339887498949;
  const double u = std::fmod(0.3711 + attempt * golden, 1.0);
  const double v = std::fmod(0.1279 + attempt * 0.7548776662466927, 1.0);
  const double z = 2 * u - 1, phi = 2 * M_PI * v, r = std::sqrt(std::max(0.0, 1 - z * z));
  return Vec3(r * std::cos(phi) + 1e-3, r * std::sin(phi) + 2e-3, z + 3e-3);
}

/// Exact orientation(p, q, r, s): CGAL's static filter for Orientation_3 inline, CGAL itself
/// (interval arithmetic, then exact) when the filter cannot decide.
CGAL::Orientation exact_orientation(const Point& p, const Point& q, const Point& r,
                                    const Point& s) {
  const double pqx = q.x() - p.x(), pqy = q.y() - p.y(), pqz = q.z() - p.z();
  const double prx = r.x() - p.x(), pry = r.y() - p.y(), prz = r.z() - p.z();
  const double psx = s.x() - p.x(), psy = s.y() - p.y(), psz = s.z() - p.z();
  const double mx = std::max({std::abs(pqx), std::abs(prx), std::abs(psx)});
  const double my = std::max({std::abs(pqy), std::abs(pry), std::abs(psy)});
  const double mz = std::max({std::abs(pqz), std::abs(prz), std::abs(psz)});
  const double lo = std::min({mx, my, mz}), hi = std::max({mx, my, mz});
  if (lo >= 1e-90 && hi <= 1e100) {
    const double nx = pqy * prz - pqz * pry, ny = pqz * prx - pqx * prz, nz = pqx * pry - pqy * prx;
    const double det = (nz * psz + ny * psy) + nx * psx;
    const double eps = kOrientationEps * mx * my * mz;
    if (det > eps) return CGAL::POSITIVE;
    if (det < -eps) return CGAL::NEGATIVE;
  }
  return CGAL::orientation(p, q, r, s);
}

Side classify_point(const Control& ctl, const double* pd) {
  const TriSet& s = ctl.set;
  const Point p(pd[0], pd[1], pd[2]);
  // On the boundary?
  for (int t = 0; t < s.n; ++t) {
    const Box& b = s.nodes[t];
    if (pd[0] < b.lo[0] || pd[0] > b.hi[0] || pd[1] < b.lo[1] || pd[1] > b.hi[1] ||
        pd[2] < b.lo[2] || pd[2] > b.hi[2]) {
      continue;
    }
    if (s.degenerate[t]) {
      if (shapes_intersect(shape(s, t), Shape{0, {p, p, p}})) return Side::boundary;
      continue;
    }
    const Point a = s.point<Point>(s.tris[t][0]), b2 = s.point<Point>(s.tris[t][1]),
                c = s.point<Point>(s.tris[t][2]);
    if (exact_orientation(a, b2, c, p) == CGAL::COPLANAR && Triangle(a, b2, c).has_on(p)) {
      return Side::boundary;
    }
  }
  const Box& box = ctl.box;
  if (pd[0] < box.lo[0] || pd[0] > box.hi[0] || pd[1] < box.lo[1] || pd[1] > box.hi[1] ||
      pd[2] < box.lo[2] || pd[2] > box.hi[2]) {
    return Side::outside;
  }
  // Parity of the crossings of a segment from p to a point q outside the bounding box.
  double size = 1;
  for (int k = 0; k < 3; ++k) size += box.hi[k] - box.lo[k];
  for (int attempt = 0; attempt < 256; ++attempt) {
    const Vec3 dir = ray_direction(attempt);
    double reach = 4 * size;
    Vec3 qd;
    for (;;) {
      qd = Vec3(pd[0], pd[1], pd[2]) + reach * dir;
      bool out = false;
      for (int k = 0; k < 3; ++k) out = out || qd[k] < box.lo[k] || qd[k] > box.hi[k];
      if (out) break;
      reach *= 2;
    }
    const Point q(qd[0], qd[1], qd[2]);
    int crossings = 0;
    bool degenerate = false;
    for (int t = 0; t < s.n && !degenerate; ++t) {
      if (s.degenerate[t]) continue;  // no area; rays through it hit its neighbours' edges
      const Point a = s.point<Point>(s.tris[t][0]), b = s.point<Point>(s.tris[t][1]),
                  c = s.point<Point>(s.tris[t][2]);
      const CGAL::Orientation oq = exact_orientation(a, b, c, q);
      if (oq == CGAL::COPLANAR) {
        degenerate = true;
        break;
      }
      const CGAL::Orientation op = exact_orientation(a, b, c, p);
      // op == COPLANAR: the segment meets the plane only at p, which is not on the triangle.
      if (op == CGAL::COPLANAR || op == oq) continue;
      const CGAL::Orientation o1 = exact_orientation(p, q, a, b);
      const CGAL::Orientation o2 = exact_orientation(p, q, b, c);
      const CGAL::Orientation o3 = exact_orientation(p, q, c, a);
      const bool pos = o1 == CGAL::POSITIVE || o2 == CGAL::POSITIVE || o3 == CGAL::POSITIVE;
      const bool neg = o1 == CGAL::NEGATIVE || o2 == CGAL::NEGATIVE || o3 == CGAL::NEGATIVE;
      if (pos && neg) continue;  // passes beside the triangle
      if (o1 == CGAL::COPLANAR || o2 == CGAL::COPLANAR || o3 == CGAL::COPLANAR) {
        degenerate = true;  // through an edge or a vertex: try another direction
        break;
      }
      ++crossings;
    }
    if (!degenerate) return (crossings % 2) ? Side::inside : Side::outside;
  }
  throw Error("verify_surface: no non-degenerate ray found to classify a point");
}

// ------------------------------------------------------------------------------------------

struct Scratch {
  Control control;
  Cones cones;
  StarScratch star;
  std::vector<std::uint8_t> crossing;
  std::vector<VertexCone> where;
  std::vector<int> parent;
  std::vector<Side> side;
};

int find_root(std::vector<int>& parent, int v) {
  while (parent[v] != v) {
    parent[v] = parent[parent[v]];
    v = parent[v];
  }
  return v;
}

void unite(std::vector<int>& parent, int a, int b) {
  a = find_root(parent, a);
  b = find_root(parent, b);
  if (a != b) parent[std::max(a, b)] = std::min(a, b);
}

/// Exact: does surface triangle t meet control triangle c?
bool meets_control(const TriSet& s, int t, const TriSet& ctl, int c, double eps) {
  if (!ctl.degenerate[c] && separated_by_plane(ctl, c, s, t, eps)) return false;
  if (!s.degenerate[t] && separated_by_plane(s, t, ctl, c, eps)) return false;
  return shapes_intersect(shape(s, t), shape(ctl, c));
}

/// Marks the surface triangles under node (level, idx) that meet control triangle c, whose
/// float box is cb.
void mark_crossing(const TriSet& s, int level, int idx, const TriSet& ctl, int c, const FBox& cb,
                   double eps, std::vector<std::uint8_t>& crossing) {
  if (level == 0) {
    if (!crossing[idx] && meets_control(s, idx, ctl, c, eps)) crossing[idx] = 1;
    return;
  }
  const QNode& q = s.qnode(level, idx);
  for (int mask = overlap4(cb, q); mask; mask &= mask - 1) {
    mark_crossing(s, level - 1, 4 * idx + lowest_bit(mask), ctl, c, cb, eps, crossing);
  }
}

/// Exact: does surface triangle t meet the boundary? Only the control triangles in `among`
/// (bit c for triangle c) are tested: the others are known not to meet it.
bool meets_boundary(const TriSet& s, int t, const TriSet& ctl, double eps, std::uint64_t among) {
  const Box& a = s.nodes[t];
  for (int c = 0; c < ctl.n; ++c) {
    if (!(among >> c & 1)) continue;
    const Box& b = ctl.nodes[c];
    bool overlap = true;
    for (int k = 0; k < 3; ++k) overlap = overlap && a.lo[k] <= b.hi[k] && b.lo[k] <= a.hi[k];
    if (overlap && meets_control(s, t, ctl, c, eps)) return true;
  }
  return false;
}

/// Every vertex's location among the cones; each walk starts from the previous vertex's cone
/// (neighbours are numbered close together).
void locate_vertices(const TriSet& s, int nv, Scratch& w) {
  w.where.resize(nv);
  int hint = 0;
  for (int v = 0; v < nv; ++v) {
    w.where[v] = locate_vertex(w.cones, s.p(v), hint);
    if (w.where[v].cone >= 0) hint = w.where[v].cone;
  }
}

}  // namespace

namespace verify_internal {

void check_containment(TriSet& s, const std::vector<Vec3>& positions,
                       const std::vector<Tri>& triangles, const HexCell& cell, const Star* star,
                       const VerifyOptions& options, VerifyReport& report) {
  const int nv = static_cast<int>(positions.size());
  const int nt = static_cast<int>(triangles.size());
  thread_local Scratch scratch;
  Control& ctl = scratch.control;
  build_control(cell, ctl);

  // Surface triangles meeting the boundary.
  std::vector<std::uint8_t>& crossing = scratch.crossing;
  crossing.assign(nt, 0);
  const bool by_cones = star && build_cones(ctl.set, *star, scratch.star, scratch.cones);
  if (by_cones) {
    locate_vertices(s, nv, scratch);
    double m[3];
    s.difference_bound(ctl.set, m);
    const double eps = orientation_eps(m);
    for (int t = 0; t < nt; ++t) {
      std::uint64_t among;
      if (!triangle_inside(scratch.cones, s, t, scratch.where.data(), among)) {
        crossing[t] = meets_boundary(s, t, ctl.set, eps, among);
      }
    }
  } else if (nt > 0) {
    s.build_hierarchy();
    double m[3];
    s.difference_bound(ctl.set, m);
    const double eps = orientation_eps(m);
    const FBox root = to_fbox(s.node(s.top(), 0));
    for (int c = 0; c < kControlTriangles; ++c) {
      const FBox cb = to_fbox(ctl.set.nodes[c]);
      bool hit = true;
      for (int k = 0; k < 3; ++k) hit = hit && cb.lo[k] <= root.hi[k] && root.lo[k] <= cb.hi[k];
      if (hit) mark_crossing(s, s.top(), 0, ctl.set, c, cb, eps, crossing);
    }
  }
  for (int t = 0; t < nt; ++t) report.triangles_crossing += crossing[t];

  if (by_cones) {
    bool all_inside = true;
    for (int v = 0; v < nv && all_inside; ++v) all_inside = scratch.where[v].inside;
    if (all_inside) return;  // no vertex outside or on the boundary
  }

  // Containment: classes of vertices joined by triangles that do not meet the boundary.
  std::vector<int>& parent = scratch.parent;
  parent.resize(nv);
  for (int v = 0; v < nv; ++v) parent[v] = v;
  for (int t = 0; t < nt; ++t) {
    if (crossing[t]) continue;
    unite(parent, triangles[t][0], triangles[t][1]);
    unite(parent, triangles[t][0], triangles[t][2]);
  }
  std::vector<Side>& side = scratch.side;
  side.assign(nv, Side::unknown);
  if (by_cones) {
    // A class holding a vertex certified inside by its cone is inside.
    for (int v = 0; v < nv; ++v) {
      if (scratch.where[v].inside) side[find_root(parent, v)] = Side::inside;
    }
  }
  for (int v = 0; v < nv; ++v) {
    const int r = find_root(parent, v);
    if (side[r] == Side::unknown) side[r] = classify_point(ctl, positions[r].data());
    const Side sv = side[r];
    if (sv == Side::outside) {
      ++report.vertices_outside;
      if (static_cast<int>(report.outside_vertices.size()) < options.max_listed) {
        report.outside_vertices.push_back(v);
      }
    } else if (sv == Side::boundary) {
      ++report.vertices_on_boundary;
    }
  }
}

}  // namespace verify_internal
}  // namespace bubbles::geometry
