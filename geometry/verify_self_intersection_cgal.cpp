// Self-intersection of a triangle set, exact (verify_cgal_internal.h says how the filters and
// the box hierarchy keep it fast without changing an answer), and control_mesh_self_intersects.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <array>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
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
    const Point pu = s.point<Point>(A[ai]), pv = s.point<Point>(A[ai2]), pr = s.point<Point>(r),
                pt = s.point<Point>(t);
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
    const Triangle ta(s.point<Point>(A[0]), s.point<Point>(A[1]), s.point<Point>(A[2]));
    const Triangle tb(s.point<Point>(B[0]), s.point<Point>(B[1]), s.point<Point>(B[2]));
    return CGAL::do_intersect(ta, Segment(s.point<Point>(s1), s.point<Point>(s2))) ||
           CGAL::do_intersect(tb, Segment(s.point<Point>(q1), s.point<Point>(q2)));
  }
  if (separated_by_plane(s, i, s, j, eps) || separated_by_plane(s, j, s, i, eps)) return false;
  return CGAL::do_intersect(
      Triangle(s.point<Point>(A[0]), s.point<Point>(A[1]), s.point<Point>(A[2])),
      Triangle(s.point<Point>(B[0]), s.point<Point>(B[1]), s.point<Point>(B[2])));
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

}  // namespace

namespace verify_internal {

int count_self_intersections(const TriSet& s, int max_listed,
                             std::vector<std::array<int, 2>>* listed, bool stop_at_first) {
  SelfCollider collider{s, self_eps(s), max_listed};
  collider.listed = listed;
  collider.stop_at_first = stop_at_first;
  collider.run();
  return collider.count;
}

}  // namespace verify_internal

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
  return count_self_intersections(set, 0, nullptr, true) > 0;
}

}  // namespace bubbles::geometry
