#pragma once
// Internal to the geometry/verify_*.cpp files, not installed (cmake/install.cmake excludes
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
//  4. Star certificates first (verify_star.cpp), for any closed surface: around a centre k from
//     which every control triangle certainly faces outward, (a) a surface that is a
//     combinatorial sphere with every triangle certainly facing away from k and one ray from k
//     crossing it once is embedded (a branched covering of the sphere of directions of degree
//     1, unbranched by Riemann-Hurwitz), so it has no self-intersection; (b) a vertex in a
//     control cone strictly below that cone's control plane is strictly inside, and a triangle
//     whose vertices are inside one union of cones that its outer lateral planes cover, and
//     below all their planes, does not meet the boundary. Only certified filters decide them:
//     whatever they cannot certify goes to 1-3 (the box hierarchy is then built on demand).
//     Faired bubbles, star-shaped around their kernel point by construction, end here.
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

/// The plane of triangle (a, b, c) as Plane: the operation tree of CGAL's Orientation_3 filter.
inline Plane make_plane(const double* a, const double* b, const double* c) {
  const double pqx = b[0] - a[0], pqy = b[1] - a[1], pqz = b[2] - a[2];
  const double prx = c[0] - a[0], pry = c[1] - a[1], prz = c[2] - a[2];
  return {{a[0], a[1], a[2]},
          {pqy * prz - pqz * pry, pqz * prx - pqx * prz, pqx * pry - pqy * prx}};
}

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
  /// computes planes, boxes, degeneracy flags (exact: CGAL's collinear when the filter cannot
  /// tell) and, when `hierarchy`, the box hierarchy. Reuses the set's storage; never throws but
  /// bad_alloc.
  void build(const double* positions, const Tri* triangles, int count, bool hierarchy);
  /// Builds the box hierarchy of a set built without it (no-op when it has one).
  void build_hierarchy();
  bool has_hierarchy() const { return n <= 1 || static_cast<int>(level_begin.size()) > 2; }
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
// Star certificates (verify_star.cpp): decided by the filters alone; a certificate that the
// filters cannot establish fails, and the caller takes the general exact path.

/// A centre k and the orientation bound for every test among k, the surface's and the control
/// polyhedron's vertices and points of their triangles: m bounds every coordinate difference.
struct Star {
  double k[3] = {0, 0, 0};
  double m[3] = {0, 0, 0};
  double eps = HUGE_VAL;
};

/// Star around k for `nv` surface and `nc` control positions (packed xyz). Never throws.
Star make_star(const double k[3], const double* positions, int nv, const double* control, int nc);

struct SphereScratch {
  std::vector<int> offset, fill;
  std::vector<std::array<int, 2>> link;
  std::vector<Tri> known;  // the last list checked, its nv and its answer
  int known_nv = -1;
  bool known_result = false;
};

struct StarScratch {
  SphereScratch sphere;
  std::vector<Plane> planes;
  std::vector<std::uint8_t> done;
};

/// True if the `nt` triangles over vertices [0, nv) form a closed oriented 2-manifold of Euler
/// characteristic 2 (every used vertex's link one cycle of at least 3, no repeated index).
/// Vertices used by no triangle are ignored. Combinatorial only; never throws but bad_alloc.
bool is_combinatorial_sphere(const Tri* tris, int nt, int nv, SphereScratch& w);

/// +1 or -1 when orientation(a, b, c, k) certainly has that sign for every triangle of s, else 0.
int facing_sign(const TriSet& s, const Star& st);

/// Number of triangles of s (vertices in [0, nv)) whose open cone from k holds the ray from k
/// through triangle 0's centroid, all facing `facing`; -1 when the filters cannot tell.
int radial_degree(const TriSet& s, int nv, const Star& st, int facing, StarScratch& w);

/// True when s (vertices in [0, nv)) is certainly embedded: a combinatorial sphere, every
/// triangle facing away from k and radial degree 1. Then no two triangles intersect but in
/// their shared vertex or edge, and none is degenerate. False says nothing.
bool certify_embedded(const TriSet& s, int nv, const Star& st, StarScratch& w);

/// The control polyhedron's cones from k, when it is certified star-shaped around k as above.
struct Cones {
  bool ok = false;
  int inside = 0;  // sign of orientation(k, u, v, x) for x inside the cone of edge (u, v)
  int below = 0;   // sign of orientation(c0, c1, c2, x) for x on k's side of control triangle c
  double eps = HUGE_VAL;
  Plane lateral[kControlTriangles][3];  // through k and edge (c[i], c[i + 1])
  int nb[kControlTriangles][3];         // the control triangle across that edge
  Plane plane[kControlTriangles];
  const Tri* tris = nullptr;                  // the control triangles
  std::uint64_t nb_mask[kControlTriangles];   // the three neighbours as a set of cones
  std::uint64_t star_mask[kControlVertices];  // the control triangles around each vertex
};

/// Certifies the control set `ctl` (built without hierarchy) star-shaped around k and fills
/// `cones`; false (cones.ok false) when it cannot. Never throws but bad_alloc.
bool build_cones(const TriSet& ctl, const Star& st, StarScratch& w, Cones& cones);

/// Where a point lies among the cones: strictly inside `cone` (single); near its face shared
/// with the neighbour across edge `extra` and strictly inside its other two laterals (pair); or
/// near the ray through control vertex `extra` (star). cone < 0: undecided. `inside`: the point
/// is certainly strictly inside the bounding volume.
struct VertexCone {
  enum Kind : std::uint8_t { single, pair, star };
  int cone = -1;
  int extra = 0;
  Kind kind = single;
  bool below_own = false;
  bool inside = false;
  std::uint64_t set = 0;  // the cones of the location (inside: for this set of cones)
};

/// Locates x by a walk through the cones from `hint`. Never throws.
VertexCone locate_vertex(const Cones& cones, const double* x, int hint);

/// True when surface triangle t certainly lies in the open bounding volume, given every
/// vertex's location. Else `confined` is the set of control triangles (bit c for triangle c)
/// that alone the triangle can meet (all bits when nothing is known).
bool triangle_inside(const Cones& cones, const TriSet& s, int t, const VertexCone* vcs,
                     std::uint64_t& confined);

/// Self-intersection of a set built with its hierarchy (semantics of PMP::self_intersections:
/// degenerate triangles are reported as the pair (t, t) and not tested further). Returns the
/// number of intersecting pairs (1 at most when `stop_at_first`) and lists the first
/// `max_listed` as (smaller, larger) in `listed` when it is not null. Exact; never throws but
/// bad_alloc. verify_self_intersection_cgal.cpp.
int count_self_intersections(const TriSet& s, int max_listed,
                             std::vector<std::array<int, 2>>* listed, bool stop_at_first);

/// Containment of `surface` (built over `positions` and `triangles`, at least one vertex, indices
/// checked) in the bounding volume of `cell`: by the control cones around `star` when it is not
/// null and certifies the polyhedron (triangles the cones cannot certify get the exact test),
/// else by the box hierarchy (built here if the set has none). Fills triangles_crossing,
/// vertices_outside, outside_vertices (the first options.max_listed) and vertices_on_boundary of
/// `report`. Exact. Throws Error when no ray classifies a point (not seen in practice). Uses
/// thread-local scratch storage: safe to call from several threads at once.
/// verify_containment_cgal.cpp.
void check_containment(TriSet& surface, const std::vector<Vec3>& positions,
                       const std::vector<Tri>& triangles, const HexCell& cell, const Star* star,
                       const VerifyOptions& options, VerifyReport& report);

/// A centre for the star certificates: the first of the control corners' centroid, the control
/// vertices' centroid and the surface vertices' centroid from which every control triangle
/// certainly faces outward; false when none does. verify_star.cpp.
bool choose_centre(const double* control, const double* positions, int nv, Star& out);

}  // namespace bubbles::geometry::verify_internal
