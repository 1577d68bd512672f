// Exact verification of a bubble surface against its cell's bounding volume (verify.h).
//
// Every answer is decided by exact predicates (CGAL's Epick kernel: orientation, collinear,
// coplanar_orientation, do_intersect) and is the same as CGAL's generic calls give
// (Polygon_mesh_processing::self_intersections, Side_of_triangle_mesh, Triangle_3 do_intersect).
// The speed comes from work that never changes an answer:
//  1. A bounding-box hierarchy built bottom-up over the triangles in input order, 4 consecutive
//     triangles a node. topology.h numbers the children of triangle t as 4t..4t+3, so for a
//     bubble the nodes of level k are exactly the triangles of refinement level depth - k. Any
//     other order is still correct, only slower.
//  2. A static floating-point filter before each exact test: triangle B cannot meet triangle A
//     when B's three vertices are strictly on one side of A's plane. The sign of the orientation
//     determinant is taken from double arithmetic only when it exceeds CGAL's own error bound
//     for Orientation_3 (evaluated with per-call bounds on the coordinate differences); the
//     uncertain cases go to CGAL.
//  3. Containment by components: a surface triangle that does not meet the boundary of the
//     bounding volume lies in one open region, so union-find over the vertices of those
//     triangles leaves classes that are entirely inside or entirely outside, and one exact
//     point-in-polyhedron test per class gives exact per-vertex counts.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "geometry/verify.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace bubbles::geometry {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;
using Segment = K::Segment_3;
using Triangle = K::Triangle_3;

static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions are read as packed doubles");

/// Error bound constant of CGAL's static filter for Orientation_3
/// (Filtered_kernel/internal/Static_filters/Orientation_3.h: 5.1107127829973299e-15), rounded up.
constexpr double kOrientationEps = 5.2e-15;
/// Bound on the rounding error of a 2x2 minor of coordinate differences, relative to the
/// product of the bounds of the two coordinates (about 8 units in the last place; rounded up).
constexpr double kMinorEps = 2e-15;

// ------------------------------------------------------------------------------------------
// The control polyhedron: 26 control vertices, 48 triangles (topology.h numbering).

// The shared control mesh of topology.h (the bounding volume's 48 triangles).
const Tri* control_triangles() { return surface_topology(0).levels[0].triangles.data(); }

// ------------------------------------------------------------------------------------------
// Filtered orientation.

struct Box {
  double lo[3], hi[3];
};

inline bool overlap(const Box& a, const Box& b) {
  return a.lo[0] <= b.hi[0] && b.lo[0] <= a.hi[0] && a.lo[1] <= b.hi[1] && b.lo[1] <= a.hi[1] &&
         a.lo[2] <= b.hi[2] && b.lo[2] <= a.hi[2];
}

/// Single-precision boxes, rounded outward, for the 4-wide box tests of the hierarchy.
struct FBox {
  float lo[3], hi[3];
};

/// The boxes of a node's (up to) 4 children, structure of arrays; absent children are empty.
struct QNode {
  alignas(16) float lo[3][4];
  alignas(16) float hi[3][4];
  FBox child(int c) const {
    return {{lo[0][c], lo[1][c], lo[2][c]}, {hi[0][c], hi[1][c], hi[2][c]}};
  }
};

// Outward rounding without nextafter: (float)x is within 2^-24 |x| of x; widening by
// 2^-22 |f| + FLT_MIN more than covers that and the rounding of the widening itself, so
// round_down(x) <= x <= round_up(x), each within 2^-21.5 |x| + 2 FLT_MIN of x.
inline float round_down(double x) {
  constexpr double fmax = 0.5 * std::numeric_limits<float>::max();
  if (x > fmax) return static_cast<float>(fmax);
  if (x < -fmax) return -std::numeric_limits<float>::infinity();
  const float f = static_cast<float>(x);
  return f - (std::abs(f) * 0x1p-22f + std::numeric_limits<float>::min());
}

inline float round_up(double x) {
  constexpr double fmax = 0.5 * std::numeric_limits<float>::max();
  if (x > fmax) return std::numeric_limits<float>::infinity();
  if (x < -fmax) return static_cast<float>(-fmax);
  const float f = static_cast<float>(x);
  return f + (std::abs(f) * 0x1p-22f + std::numeric_limits<float>::min());
}

inline FBox to_fbox(const Box& b) {
  FBox f;
  for (int k = 0; k < 3; ++k) {
    f.lo[k] = round_down(b.lo[k]);
    f.hi[k] = round_up(b.hi[k]);
  }
  return f;
}

/// Bit c set when box q overlaps child c of n.
inline int overlap4(const FBox& q, const QNode& n) {
#if defined(__SSE2__)
  __m128 m = _mm_and_ps(_mm_cmple_ps(_mm_set1_ps(q.lo[0]), _mm_load_ps(n.hi[0])),
                        _mm_cmple_ps(_mm_load_ps(n.lo[0]), _mm_set1_ps(q.hi[0])));
  m = _mm_and_ps(m, _mm_cmple_ps(_mm_set1_ps(q.lo[1]), _mm_load_ps(n.hi[1])));
  m = _mm_and_ps(m, _mm_cmple_ps(_mm_load_ps(n.lo[1]), _mm_set1_ps(q.hi[1])));
  m = _mm_and_ps(m, _mm_cmple_ps(_mm_set1_ps(q.lo[2]), _mm_load_ps(n.hi[2])));
  m = _mm_and_ps(m, _mm_cmple_ps(_mm_load_ps(n.lo[2]), _mm_set1_ps(q.hi[2])));
  return _mm_movemask_ps(m);
#else
  int mask = 0;
  for (int c = 0; c < 4; ++c) {
    bool o = true;
    for (int k = 0; k < 3; ++k) o = o && q.lo[k] <= n.hi[k][c] && n.lo[k][c] <= q.hi[k];
    mask |= o << c;
  }
  return mask;
#endif
}

inline int lowest_bit(int mask) {
  int c = 0;
  while (!(mask & (1 << c))) ++c;
  return c;
}

/// Plane of triangle (a, b, c): a and n = (b - a) x (c - a), so that n . (s - a) is the
/// orientation determinant of (a, b, c, s) evaluated with the same operation tree as CGAL's
/// filter (three 2x2 minors of two coordinates each, combined with the third coordinate).
struct Plane {
  double a[3];
  double n[3];
};

/// Sign of orientation(a, b, c, s) when the double evaluation is certain, 0 when it is not.
/// `eps` must bound kOrientationEps * Mx * My * Mz where M bounds every |coordinate difference|
/// (b - a, c - a and s - a) on that axis; eps = +inf disables the filter.
inline int filtered_side(const Plane& pl, const double* s, double eps) {
  const double dx = s[0] - pl.a[0], dy = s[1] - pl.a[1], dz = s[2] - pl.a[2];
  const double det = (pl.n[2] * dz + pl.n[1] * dy) + pl.n[0] * dx;
  return (det > eps) - (det < -eps);
}

/// eps for coordinate differences bounded by m[0..2], or +inf when under- or overflow could
/// break the bound (then every decision goes to CGAL).
double orientation_eps(const double m[3]) {
  constexpr double kSafety = 1.0 + 1e-6;  // covers rounding of the bounds themselves
  const double mx = m[0] * kSafety, my = m[1] * kSafety, mz = m[2] * kSafety;
  const double lo = std::min({mx, my, mz}), hi = std::max({mx, my, mz});
  if (!(lo >= 1e-90) || !(hi <= 1e100)) return HUGE_VAL;
  return kOrientationEps * kSafety * mx * my * mz;
}

inline bool certainly_nonzero_minor(double v, double m1, double m2) {
  const double b = m1 * m2;
  return b >= 1e-280 && b <= 1e280 && std::abs(v) > kMinorEps * b;
}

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

// ------------------------------------------------------------------------------------------
// A set of triangles with planes, degeneracy flags and (optionally) a box hierarchy.

struct TriSet {
  const double* pos = nullptr;
  const Tri* tris = nullptr;
  int n = 0;
  std::vector<Plane> planes;
  std::vector<std::uint8_t> degenerate;
  std::vector<Box> nodes;        // all levels; level 0 = the triangles
  std::vector<int> level_begin;  // level k: nodes[level_begin[k] .. level_begin[k + 1])
  std::vector<QNode> qnodes;     // indexed like nodes; the children of node (k >= 1, i)
  double max_extent[3] = {0, 0, 0};
  double max_abs[3] = {0, 0, 0};  // largest |coordinate| of a vertex of a triangle

  const double* p(int v) const { return pos + 3 * static_cast<std::size_t>(v); }
  Point point(int v) const { return Point(p(v)[0], p(v)[1], p(v)[2]); }
  Shape shape(int t) const {
    return make_shape(point(tris[t][0]), point(tris[t][1]), point(tris[t][2]));
  }
  int top() const { return static_cast<int>(level_begin.size()) - 2; }  // top level index
  int level_size(int k) const { return level_begin[k + 1] - level_begin[k]; }
  const Box& node(int k, int i) const { return nodes[level_begin[k] + i]; }
  const QNode& qnode(int k, int i) const { return qnodes[level_begin[k] + i]; }
  /// Bound on |s - a| per axis for a vertex s and a triangle corner a of two triangles whose
  /// single-precision boxes overlap (plus `other`'s extents when the triangles come from two
  /// sets): both extents plus the outward rounding of the float boxes.
  void difference_bound(const TriSet& other, double m[3]) const {
    for (int k = 0; k < 3; ++k) {
      m[k] =
          max_extent[k] + other.max_extent[k] + 0x1p-20 * (max_abs[k] + other.max_abs[k]) + 1e-36;
    }
  }

  void build(const double* positions, const Tri* triangles, int count, bool hierarchy) {
    pos = positions;
    tris = triangles;
    n = count;
    planes.resize(n);
    degenerate.resize(n);
    nodes.resize(n);
    for (int k = 0; k < 3; ++k) max_extent[k] = max_abs[k] = 0;
    for (int t = 0; t < n; ++t) {
      const double* a = p(tris[t][0]);
      const double* b = p(tris[t][1]);
      const double* c = p(tris[t][2]);
      Box& box = nodes[t];
      double m[3];
      for (int k = 0; k < 3; ++k) {
        box.lo[k] = std::min({a[k], b[k], c[k]});
        box.hi[k] = std::max({a[k], b[k], c[k]});
        max_extent[k] = std::max(max_extent[k], box.hi[k] - box.lo[k]);
        max_abs[k] = std::max({max_abs[k], std::abs(box.lo[k]), std::abs(box.hi[k])});
      }
      const double pqx = b[0] - a[0], pqy = b[1] - a[1], pqz = b[2] - a[2];
      const double prx = c[0] - a[0], pry = c[1] - a[1], prz = c[2] - a[2];
      m[0] = std::max(std::abs(pqx), std::abs(prx));
      m[1] = std::max(std::abs(pqy), std::abs(pry));
      m[2] = std::max(std::abs(pqz), std::abs(prz));
      Plane& pl = planes[t];
      pl.a[0] = a[0];
      pl.a[1] = a[1];
      pl.a[2] = a[2];
      pl.n[0] = pqy * prz - pqz * pry;
      pl.n[1] = pqz * prx - pqx * prz;
      pl.n[2] = pqx * pry - pqy * prx;
      const bool surely_proper = certainly_nonzero_minor(pl.n[2], m[0], m[1]) ||
                                 certainly_nonzero_minor(pl.n[1], m[0], m[2]) ||
                                 certainly_nonzero_minor(pl.n[0], m[1], m[2]);
      degenerate[t] = surely_proper ? 0
                                    : static_cast<std::uint8_t>(CGAL::collinear(
                                          point(tris[t][0]), point(tris[t][1]), point(tris[t][2])));
    }
    level_begin.assign(1, 0);
    level_begin.push_back(n);
    if (!hierarchy) return;
    int count_k = n, begin_k = 0;
    while (count_k > 1) {
      const int next = (count_k + 3) / 4;
      const int begin_next = static_cast<int>(nodes.size());
      nodes.resize(nodes.size() + next);
      qnodes.resize(nodes.size());
      for (int i = 0; i < next; ++i) {
        Box box = nodes[begin_k + 4 * i];
        QNode& q = qnodes[begin_next + i];
        for (int j = 4 * i; j < 4 * i + 4; ++j) {
          if (j >= count_k) {
            for (int k = 0; k < 3; ++k) {
              q.lo[k][j - 4 * i] = std::numeric_limits<float>::infinity();
              q.hi[k][j - 4 * i] = -std::numeric_limits<float>::infinity();
            }
            continue;
          }
          const Box& c = nodes[begin_k + j];
          const FBox fc = to_fbox(c);
          for (int k = 0; k < 3; ++k) {
            box.lo[k] = std::min(box.lo[k], c.lo[k]);
            box.hi[k] = std::max(box.hi[k], c.hi[k]);
            q.lo[k][j - 4 * i] = fc.lo[k];
            q.hi[k][j - 4 * i] = fc.hi[k];
          }
        }
        nodes[begin_next + i] = box;
      }
      level_begin.push_back(begin_next + next);
      begin_k = begin_next;
      count_k = next;
    }
  }
};

/// True if the three vertices of triangle `t` of `other` are certainly strictly on one side of
/// the plane of triangle `a` of `set` (then the two triangles are disjoint).
inline bool separated_by_plane(const TriSet& set, int a, const TriSet& other, int t, double eps) {
  const Plane& pl = set.planes[a];
  const int s0 = filtered_side(pl, other.p(other.tris[t][0]), eps);
  if (s0 == 0) return false;
  return filtered_side(pl, other.p(other.tris[t][1]), eps) == s0 &&
         filtered_side(pl, other.p(other.tris[t][2]), eps) == s0;
}

// ------------------------------------------------------------------------------------------
// Self-intersection of one triangle set (semantics of PMP::self_intersections: degenerate
// triangles are reported as the pair (t, t) and not tested further; triangles sharing an edge
// intersect iff they are coplanar and fold over; triangles sharing a vertex intersect iff the
// edge opposite the shared vertex of one meets the other; others iff they intersect at all).

/// Exact test of two non-degenerate triangles of `s`.
bool pair_intersects(const TriSet& s, int i, int j, double eps) {
  const Tri& A = s.tris[i];
  const Tri& B = s.tris[j];
  int shared = 0, ai = -1, bj = -1, ai2 = -1, bj2 = -1;
  for (int a = 0; a < 3; ++a) {
    for (int b = 0; b < 3; ++b) {
      if (A[a] == B[b]) {
        if (shared == 0) {
          ai = a;
          bj = b;
        } else {
          ai2 = a;
          bj2 = b;
        }
        ++shared;
      }
    }
  }
  if (shared >= 3) return true;  // the same triangle twice
  if (shared == 2) {
    // Shared edge (A[ai], A[ai2]); r, t the opposite vertices.
    const int r = A[3 - ai - ai2];
    const int t = B[3 - bj - bj2];
    if (filtered_side(s.planes[i], s.p(t), eps) != 0) return false;
    const Point pu = s.point(A[ai]), pv = s.point(A[ai2]), pr = s.point(r), pt = s.point(t);
    if (!CGAL::coplanar(pu, pv, pr, pt)) return false;
    return CGAL::coplanar_orientation(pu, pv, pr, pt) == CGAL::POSITIVE;
  }
  if (shared == 1) {
    // B's edge opposite the shared vertex strictly on one side of A's plane (or vice versa):
    // B meets A's plane only in the shared vertex, which is not on A's opposite edge.
    const int s1 = B[(bj + 1) % 3], s2 = B[(bj + 2) % 3];
    const int fs = filtered_side(s.planes[i], s.p(s1), eps);
    if (fs != 0 && filtered_side(s.planes[i], s.p(s2), eps) == fs) return false;
    const int q1 = A[(ai + 1) % 3], q2 = A[(ai + 2) % 3];
    const int fq = filtered_side(s.planes[j], s.p(q1), eps);
    if (fq != 0 && filtered_side(s.planes[j], s.p(q2), eps) == fq) return false;
    const Triangle ta(s.point(A[0]), s.point(A[1]), s.point(A[2]));
    const Triangle tb(s.point(B[0]), s.point(B[1]), s.point(B[2]));
    return CGAL::do_intersect(ta, Segment(s.point(s1), s.point(s2))) ||
           CGAL::do_intersect(tb, Segment(s.point(q1), s.point(q2)));
  }
  if (separated_by_plane(s, i, s, j, eps) || separated_by_plane(s, j, s, i, eps)) return false;
  return CGAL::do_intersect(Triangle(s.point(A[0]), s.point(A[1]), s.point(A[2])),
                            Triangle(s.point(B[0]), s.point(B[1]), s.point(B[2])));
}

struct SelfCollider {
  const TriSet& s;
  double eps;
  int max_listed;
  int count = 0;
  std::vector<std::array<int, 2>>* listed = nullptr;
  bool stop_at_first = false;

  bool done() const { return stop_at_first && count > 0; }

  void report(int i, int j) {
    ++count;
    if (listed && static_cast<int>(listed->size()) < max_listed) {
      listed->push_back({std::min(i, j), std::max(i, j)});
    }
  }

  /// The vertices of triangle j that are not vertices of triangle i (at least one) certainly
  /// strictly on one side of i's plane. Then i and j do not intersect, whatever their adjacency
  /// (no shared vertex: j misses i's plane; one: j meets it only in the shared vertex, which is
  /// not on i's opposite edge; two: the four points are not coplanar).
  bool separated_except_shared(int i, int j) const {
    const Tri& A = s.tris[i];
    const Tri& B = s.tris[j];
    const Plane& pl = s.planes[i];
    int ref = 0;
    for (int k = 0; k < 3; ++k) {
      const int b = B[k];
      if (b == A[0] || b == A[1] || b == A[2]) continue;
      const int side = filtered_side(pl, s.p(b), eps);
      if (side == 0 || (ref != 0 && side != ref)) return false;
      ref = side;
    }
    return ref != 0;
  }

  /// Triangles i and j, boxes overlapping: the filter in both directions, then the exact test.
  void leaf(int i, int j) {
    if (s.degenerate[i] || s.degenerate[j]) return;
    if (separated_except_shared(i, j) || separated_except_shared(j, i)) return;
    if (pair_intersects(s, i, j, eps)) report(i, j);
  }

  /// Nodes (la, a) and (lb, b), whose boxes ba and bb overlap.
  void cross(int la, int a, const FBox& ba, int lb, int b, const FBox& bb) {
    if (done()) return;
    if (la == 0 && lb == 0) {
      leaf(a, b);
    } else if (la == 1 && lb == 1) {
      // Both children are triangles: loop instead of recursing.
      const QNode& qa = s.qnode(1, a);
      const QNode& qb = s.qnode(1, b);
      const int mask_b = overlap4(ba, qb);
      if (mask_b == 0) return;
      for (int mask = overlap4(bb, qa); mask; mask &= mask - 1) {
        const int c = lowest_bit(mask);
        for (int m2 = overlap4(qa.child(c), qb) & mask_b; m2; m2 &= m2 - 1) {
          leaf(4 * a + c, 4 * b + lowest_bit(m2));
        }
      }
    } else if (la >= lb) {
      const QNode& q = s.qnode(la, a);
      for (int mask = overlap4(bb, q); mask; mask &= mask - 1) {
        const int c = lowest_bit(mask);
        cross(la - 1, 4 * a + c, q.child(c), lb, b, bb);
      }
    } else {
      const QNode& q = s.qnode(lb, b);
      for (int mask = overlap4(ba, q); mask; mask &= mask - 1) {
        const int c = lowest_bit(mask);
        cross(la, a, ba, lb - 1, 4 * b + c, q.child(c));
      }
    }
  }

  void self(int level, int idx) {
    if (level == 0 || done()) return;
    const QNode& q = s.qnode(level, idx);
    const int n = std::min(4, s.level_size(level - 1) - 4 * idx);
    for (int i = 0; i < n; ++i) {
      const FBox bi = q.child(i);
      for (int mask = overlap4(bi, q) & (0xF << (i + 1)) & 0xF; mask; mask &= mask - 1) {
        const int j = lowest_bit(mask);
        if (level == 1) {
          leaf(4 * idx + i, 4 * idx + j);
        } else {
          cross(level - 1, 4 * idx + i, bi, level - 1, 4 * idx + j, q.child(j));
        }
      }
    }
    if (level == 1) return;
    for (int i = 0; i < n; ++i) self(level - 1, 4 * idx + i);
  }

  void run() {
    for (int t = 0; t < s.n && !done(); ++t) {
      if (s.degenerate[t]) report(t, t);
    }
    if (s.n > 1) self(s.top(), 0);
  }
};

double self_eps(const TriSet& s) {
  double m[3];
  s.difference_bound(s, m);
  return orientation_eps(m);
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
      if (shapes_intersect(s.shape(t), Shape{0, {p, p, p}})) return Side::boundary;
      continue;
    }
    const Point a = s.point(s.tris[t][0]), b2 = s.point(s.tris[t][1]), c = s.point(s.tris[t][2]);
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
      const Point a = s.point(s.tris[t][0]), b = s.point(s.tris[t][1]), c = s.point(s.tris[t][2]);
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
  TriSet surface;
  Control control;
  std::vector<std::uint8_t> crossing;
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
  return shapes_intersect(s.shape(t), ctl.shape(c));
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

}  // namespace

VerifyReport verify_surface(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles,
                            const HexCell& cell, const VerifyOptions& options) {
  VerifyReport report;
  const int nv = static_cast<int>(positions.size());
  const int nt = static_cast<int>(triangles.size());
  report.vertices = nv;
  report.triangles = nt;
  for (int v = 0; v < nv; ++v) {
    if (!positions[v].allFinite()) {
      throw InvalidInput("verify_surface: vertex " + std::to_string(v) +
                         " has a non-finite coordinate");
    }
  }
  for (int i = 0; i < 8; ++i) {
    if (!cell.corners[i].allFinite()) {
      throw InvalidInput("verify_surface: cell corner " + std::to_string(i) +
                         " has a non-finite coordinate");
    }
  }
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      if (triangles[t][k] < 0 || triangles[t][k] >= nv) {
        throw InvalidInput("verify_surface: triangle " + std::to_string(t) + " has vertex index " +
                           std::to_string(triangles[t][k]) + " out of range (" +
                           std::to_string(nv) + " vertices)");
      }
    }
  }
  if (nv == 0) return report;

  thread_local Scratch scratch;
  TriSet& s = scratch.surface;
  Control& ctl = scratch.control;
  build_control(cell, ctl);
  s.build(positions[0].data(), triangles.data(), nt, true);

  // Surface triangles meeting the boundary.
  std::vector<std::uint8_t>& crossing = scratch.crossing;
  crossing.assign(nt, 0);
  if (nt > 0) {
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

  if (options.check_self_intersection && nt > 0) {
    SelfCollider collider{s, self_eps(s), options.max_listed};
    collider.listed = &report.intersecting_pairs;
    collider.run();
    report.self_intersecting_pairs = collider.count;
  }
  return report;
}

std::string VerifyReport::verdict() const {
  std::ostringstream out;
  if (valid()) {
    out << "valid: contained, no self-intersection";
    return out.str();
  }
  out << "invalid: ";
  if (contained()) {
    out << "contained";
  } else {
    out << "not contained (" << vertices_outside << " of " << vertices << " vertices outside, "
        << vertices_on_boundary << " on the boundary, " << triangles_crossing << " of " << triangles
        << " triangles meeting the boundary)";
  }
  if (self_intersecting_pairs == 0) {
    out << ", no self-intersection";
  } else {
    out << ", " << self_intersecting_pairs << " self-intersecting triangle pair"
        << (self_intersecting_pairs == 1 ? "" : "s");
  }
  return out.str();
}

bool control_mesh_self_intersects(const HexCell& cell) {
  for (int i = 0; i < 8; ++i) {
    if (!cell.corners[i].allFinite()) {
      throw InvalidInput("control_mesh_self_intersects: cell corner " + std::to_string(i) +
                         " has a non-finite coordinate");
    }
  }
  std::array<Vec3, kControlVertices> pos;
  control_positions(cell.corners, pos.data());
  thread_local TriSet set;
  set.build(pos[0].data(), control_triangles(), kControlTriangles, true);
  SelfCollider collider{set, self_eps(set), 0};
  collider.stop_at_first = true;
  collider.run();
  return collider.count > 0;
}

}  // namespace bubbles::geometry
