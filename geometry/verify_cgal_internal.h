#pragma once
// Internal to the geometry/verify_*_cgal.cpp files, not installed (cmake/install.cmake excludes
// it): the triangle sets, box hierarchy and floating-point filters that the exact verification
// of verify.h shares between containment and self-intersection. Free of CGAL, so that CGAL stays
// in the *_cgal.cpp files (docs/architecture.md); the exact predicates are called there.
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
//  3. Containment by components (verify_containment_cgal.cpp): a surface triangle that does not
//     meet the boundary of the bounding volume lies in one open region, so union-find over the
//     vertices of those triangles leaves classes that are entirely inside or entirely outside,
//     and one exact point-in-polyhedron test per class gives exact per-vertex counts.
//
// Nothing here holds global state; a TriSet is used by one thread at a time.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "geometry/topology.h"
#include "geometry/verify.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace bubbles::geometry::verify_internal {

static_assert(sizeof(Vec3) == 3 * sizeof(double), "positions are read as packed doubles");

/// Error bound constant of CGAL's static filter for Orientation_3
/// (Filtered_kernel/internal/Static_filters/Orientation_3.h: 5.1107127829973299e-15), rounded up.
constexpr double kOrientationEps = 5.2e-15;

/// The shared control mesh of topology.h (the bounding volume's 48 triangles, kControlTriangles
/// of them). Never throws.
const Tri* control_triangles();

// ------------------------------------------------------------------------------------------
// Filtered orientation.

struct Box {
  double lo[3], hi[3];
};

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
inline double orientation_eps(const double m[3]) {
  constexpr double kSafety = 1.0 + 1e-6;  // covers rounding of the bounds themselves
  const double mx = m[0] * kSafety, my = m[1] * kSafety, mz = m[2] * kSafety;
  const double lo = std::min({mx, my, mz}), hi = std::max({mx, my, mz});
  if (!(lo >= 1e-90) || !(hi <= 1e100)) return HUGE_VAL;
  return kOrientationEps * kSafety * mx * my * mz;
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
  /// Vertex v as a point of a kernel (the CGAL files pass their Point_3).
  template <class P>
  P point(int v) const {
    return P(p(v)[0], p(v)[1], p(v)[2]);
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

  /// Points the set at `count` triangles over `positions` (both must outlive the set's use) and
  /// computes planes, degeneracy flags (exact: CGAL's collinear when the filter cannot tell) and,
  /// when `hierarchy`, the box hierarchy. Reuses the set's storage; never throws but bad_alloc.
  void build(const double* positions, const Tri* triangles, int count, bool hierarchy);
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

/// Self-intersection of a set built with its hierarchy (semantics of PMP::self_intersections:
/// degenerate triangles are reported as the pair (t, t) and not tested further). Returns the
/// number of intersecting pairs (1 at most when `stop_at_first`) and lists the first
/// `max_listed` as (smaller, larger) in `listed` when it is not null. Exact; never throws but
/// bad_alloc. verify_self_intersection_cgal.cpp.
int count_self_intersections(const TriSet& s, int max_listed,
                             std::vector<std::array<int, 2>>* listed, bool stop_at_first);

/// Containment of `surface` (built with its hierarchy over `positions` and `triangles`, at least
/// one vertex, indices checked) in the bounding volume of `cell`: fills triangles_crossing,
/// vertices_outside, outside_vertices (the first options.max_listed) and vertices_on_boundary of
/// `report`. Exact. Throws Error when no ray classifies a point (not seen in practice). Uses
/// thread-local scratch storage: safe to call from several threads at once.
/// verify_containment_cgal.cpp.
void check_containment(const TriSet& surface, const std::vector<Vec3>& positions,
                       const std::vector<Tri>& triangles, const HexCell& cell,
                       const VerifyOptions& options, VerifyReport& report);

}  // namespace bubbles::geometry::verify_internal
