// The radial certificates of verify_cgal_internal.h ("Star certificates"): a surface that is a
// combinatorial sphere, every triangle strictly facing away from one centre and the ray through
// one triangle crossing no other, is embedded; a control polyhedron certified the same way is
// the union of its cones' tetrahedra, so a point of a cone strictly below that cone's control
// plane is strictly inside. Only floating-point filters with certified bounds are used here;
// whatever they cannot decide makes a certificate fail, and the caller then takes the general
// exact path. Free of CGAL (compiled without -frounding-math: round-to-nearest is all the
// filters assume; contraction into fused multiply-adds only removes roundings).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "geometry/topology.h"
#include "geometry/verify_cgal_internal.h"

namespace bubbles::geometry::verify_internal {
namespace {

/// Neighbour of control triangle c across its edge (c[i], c[i + 1]), and the triangles around
/// each control vertex with the index of their edge opposite it; the same for every cell.
struct ControlAdjacency {
  std::array<std::array<int, 3>, kControlTriangles> nb;
  std::array<int, kControlVertices + 1> star_begin;
  std::array<int, 3 * kControlTriangles> star_cone, star_edge;
};

const ControlAdjacency& control_adjacency() {
  static const ControlAdjacency adj = [] {
    ControlAdjacency a;
    const Tri* t = control_triangles();
    for (int c = 0; c < kControlTriangles; ++c) {
      for (int i = 0; i < 3; ++i) {
        a.nb[c][i] = -1;
        const int u = t[c][i], v = t[c][(i + 1) % 3];
        for (int d = 0; d < kControlTriangles; ++d) {
          for (int j = 0; j < 3; ++j) {
            if (t[d][j] == v && t[d][(j + 1) % 3] == u) a.nb[c][i] = d;
          }
        }
      }
    }
    int at = 0;
    for (int w = 0; w < kControlVertices; ++w) {
      a.star_begin[w] = at;
      for (int c = 0; c < kControlTriangles; ++c) {
        for (int i = 0; i < 3; ++i) {
          if (t[c][i] != w) continue;
          a.star_cone[at] = c;
          a.star_edge[at++] = (i + 1) % 3;  // edge (c[i + 1], c[i + 2])
        }
      }
    }
    a.star_begin[kControlVertices] = at;
    return a;
  }();
  return adj;
}

using Mask = std::uint64_t;  // a set of control triangles (cones)
static_assert(kControlTriangles <= 64, "cone sets are 64-bit masks");

inline Mask bit(int c) {
  return Mask{1} << c;
}

inline int lowest(Mask m) {
  return __builtin_ctzll(m);
}

/// Bits set in m (SWAR: the baseline x86-64 target has no popcnt instruction).
inline int count(Mask m) {
  m = m - ((m >> 1) & 0x5555555555555555ULL);
  m = (m & 0x3333333333333333ULL) + ((m >> 2) & 0x3333333333333333ULL);
  m = (m + (m >> 4)) & 0x0F0F0F0F0F0F0F0FULL;
  return static_cast<int>((m * 0x0101010101010101ULL) >> 56);
}

/// The cones of one vertex's location.
Mask location_mask(const Cones& cones, const VertexCone& vc) {
  if (vc.kind == VertexCone::star) return cones.star_mask[vc.extra];
  Mask m = bit(vc.cone);
  if (vc.kind == VertexCone::pair) m |= bit(cones.nb[vc.cone][vc.extra]);
  return m;
}

/// True when every point of space strictly inside the lateral planes of the outer edges of the
/// cone set S (edges to cones not in S) lies in a closed cone of S. Two shapes are known to
/// have it: a tree of cones joined by shared edges (from any cone, cross a shared plane the point
/// is strictly beyond; in a tree the walk cannot come back, so it ends in a cone holding the
/// point), and the full star of a control vertex w (the planes through k, w and w's neighbours
/// cut space into the star's sectors, each closed by its outer lateral to a closed cone).
bool covered_by_outer_planes(const Cones& cones, Mask set) {
  if ((set & (set - 1)) == 0) return true;
  const Tri& first = cones.tris[lowest(set)];
  for (int k = 0; k < 3; ++k) {
    if (cones.star_mask[first[k]] == set) return true;
  }
  // A tree: connected with (number of cones - 1) shared edges.
  int edges = 0;
  for (Mask m = set; m; m &= m - 1) edges += count(cones.nb_mask[lowest(m)] & set);
  if (edges != 2 * (count(set) - 1)) return false;
  Mask reach = set & (~set + 1), grown = reach;
  do {
    reach = grown;
    for (Mask m = reach; m; m &= m - 1) grown |= cones.nb_mask[lowest(m)] & set;
  } while (grown != reach);
  return reach == set;
}

/// Every point strictly inside the lateral planes of S's outer edges. Point q is not tested on
/// the cones of skip[q], a subset of S whose outer laterals it is known to be inside (they
/// include every outer lateral of S on those cones).
bool points_within(const Cones& cones, Mask set, const double* const* pts, const Mask* skip,
                   int np) {
  for (Mask m = set; m; m &= m - 1) {
    const int c = lowest(m);
    for (int e = 0; e < 3; ++e) {
      if (set & bit(cones.nb[c][e])) continue;
      for (int q = 0; q < np; ++q) {
        if (skip[q] & bit(c)) continue;
        if (filtered_side(cones.lateral[c][e], pts[q], cones.eps) != cones.inside) return false;
      }
    }
  }
  return true;
}

/// Every point strictly below the control plane of every cone of S (but those of skip[q]).
bool points_below(const Cones& cones, Mask set, const double* const* pts, const Mask* skip,
                  int np) {
  for (Mask m = set; m; m &= m - 1) {
    const int c = lowest(m);
    for (int q = 0; q < np; ++q) {
      if (skip[q] & bit(c)) continue;
      if (filtered_side(cones.plane[c], pts[q], cones.eps) != cones.below) return false;
    }
  }
  return true;
}

/// Plane through the centre and the points u, v: filtered_side(plane, x) is the certified sign
/// of orientation(k, u, v, x).
Plane centre_plane(const Star& st, const double* u, const double* v) {
  return make_plane(st.k, u, v);
}

}  // namespace

Star make_star(const double k[3], const double* positions, int nv, const double* control, int nc) {
  Star st;
  double m[3] = {0, 0, 0};
  for (int a = 0; a < 3; ++a) st.k[a] = k[a];
  auto widen = [&](const double* x) {
    for (int a = 0; a < 3; ++a) m[a] = std::max(m[a], std::abs(x[a] - k[a]));
  };
  for (int v = 0; v < nv; ++v) widen(positions + 3 * static_cast<std::size_t>(v));
  for (int v = 0; v < nc; ++v) widen(control + 3 * v);
  // Any two of these points (and points of their triangles) differ by at most 2m per axis; the
  // safety factor of orientation_eps covers the rounding of m itself.
  for (int a = 0; a < 3; ++a) st.m[a] = 2 * m[a];
  st.eps = orientation_eps(st.m);
  return st;
}

bool check_sphere(const Tri* tris, int nt, int nv, SphereScratch& w);

bool choose_centre(const double* control, const double* positions, int nv, Star& out) {
  double cand[3][3] = {{0, 0, 0}, {0, 0, 0}, {0, 0, 0}};
  for (int v = 0; v < kControlVertices; ++v) {
    for (int a = 0; a < 3; ++a) {
      if (v < 8) cand[0][a] += control[3 * v + a] / 8;
      cand[1][a] += control[3 * v + a] / kControlVertices;
    }
  }
  for (int v = 0; v < nv; ++v) {
    for (int a = 0; a < 3; ++a) cand[2][a] += positions[3 * static_cast<std::size_t>(v) + a] / nv;
  }
  const Tri* tris = control_triangles();
  for (const auto& k : cand) {
    const Star st = make_star(k, positions, nv, control, kControlVertices);
    int sign = 0;
    bool ok = true;
    for (int c = 0; c < kControlTriangles && ok; ++c) {
      const Plane pl =
          make_plane(control + 3 * tris[c][0], control + 3 * tris[c][1], control + 3 * tris[c][2]);
      const int side = filtered_side(pl, st.k, st.eps);
      if (c == 0) sign = side;
      ok = side != 0 && side == sign;
    }
    if (ok) {
      out = st;
      return true;
    }
  }
  return false;
}

bool is_combinatorial_sphere(const Tri* tris, int nt, int nv, SphereScratch& w) {
  // The answer depends on the triangle list and nv only: bubbles of one depth share theirs, so
  // the last list checked is kept and compared (a copy and a memcmp, far cheaper than the check).
  if (w.known_nv == nv && static_cast<int>(w.known.size()) == nt &&
      std::equal(w.known.begin(), w.known.end(), tris)) {
    return w.known_result;
  }
  w.known.assign(tris, tris + nt);
  w.known_nv = nv;
  w.known_result = check_sphere(tris, nt, nv, w);
  return w.known_result;
}

bool check_sphere(const Tri* tris, int nt, int nv, SphereScratch& w) {
  if (nt < 4 || nt % 2 != 0) return false;
  w.offset.assign(nv + 1, 0);
  for (int t = 0; t < nt; ++t) {
    const Tri& x = tris[t];
    if (x[0] == x[1] || x[1] == x[2] || x[0] == x[2]) return false;
    for (int k = 0; k < 3; ++k) ++w.offset[x[k] + 1];
  }
  int used = 0;
  for (int v = 0; v < nv; ++v) {
    used += w.offset[v + 1] > 0;
    w.offset[v + 1] += w.offset[v];
  }
  // Euler characteristic V - E + F with E = 3F / 2 (every edge in two triangles, checked below).
  if (used - nt / 2 != 2) return false;
  w.link.resize(3 * static_cast<std::size_t>(nt));
  w.fill.assign(w.offset.begin(), w.offset.end() - 1);
  for (int t = 0; t < nt; ++t) {
    const Tri& x = tris[t];
    for (int k = 0; k < 3; ++k) w.link[w.fill[x[k]]++] = {x[(k + 1) % 3], x[(k + 2) % 3]};
  }
  // Every vertex's link must be one cycle: the triangles (v, a_i, a_i+1) around v in order.
  // Then every edge lies in exactly two triangles, once in each direction, and the surface is a
  // closed oriented 2-manifold.
  for (int v = 0; v < nv; ++v) {
    const int b = w.offset[v], e = w.offset[v + 1], deg = e - b;
    if (deg == 0) continue;
    if (deg < 3) return false;
    // Follow the link from its first entry, taking the first entry that starts where the last
    // ended: closing after exactly deg steps visits every entry once (a repeated start vertex
    // leaves an entry unvisited, so some entry would be taken twice and the walk never close).
    const std::array<int, 2>* l = w.link.data() + b;
    int at = l[0][1], steps = 1;
    while (at != l[0][0]) {
      int i = 0;
      while (i < deg && l[i][0] != at) ++i;
      if (i == deg || ++steps > deg) return false;
      at = l[i][1];
    }
    if (steps != deg) return false;
  }
  return true;
}

int facing_sign(const TriSet& s, const Star& st) {
  if (s.n == 0) return 0;
  const int sign = filtered_side(s.planes[0], st.k, st.eps);
  if (sign == 0) return 0;
  for (int t = 1; t < s.n; ++t) {
    if (filtered_side(s.planes[t], st.k, st.eps) != sign) return 0;
  }
  return sign;
}

int radial_degree(const TriSet& s, int nv, const Star& st, int facing, StarScratch& w) {
  if (s.n == 0 || facing == 0) return -1;
  // A triangle (a, b, c) facing `facing` has orientation(k, a, b, c) = -facing (an odd
  // permutation of orientation(a, b, c, k)); the ray from k through p lies in the triangle's
  // open cone exactly when orientation(k, p, x, y) = -facing for its three edges (x, y).
  const int inside = -facing;
  const Tri& t0 = s.tris[0];
  double p[3];
  for (int a = 0; a < 3; ++a) {
    p[a] = (s.p(t0[0])[a] + s.p(t0[1])[a] + s.p(t0[2])[a]) / 3;
    // The bound of st.eps must cover p - k too (rounding of p far from the origin).
    if (!(std::abs(p[a] - st.k[a]) <= st.m[a])) return -1;
  }
  // One plane through k and p per vertex v: n = (p - k) x (v - k), so that
  // filtered_side(plane_v, w) is the sign of orientation(k, p, v, w).
  w.planes.resize(nv);
  w.done.assign(nv, 0);
  int hits = 0;
  for (int t = 0; t < s.n; ++t) {
    const Tri& x = s.tris[t];
    for (int k = 0; k < 3; ++k) {
      if (!w.done[x[k]]) {
        w.planes[x[k]] = centre_plane(st, p, s.p(x[k]));
        w.done[x[k]] = 1;
      }
    }
    bool all_inside = true, outside = false;
    for (int k = 0; k < 3 && !outside; ++k) {
      const int side = filtered_side(w.planes[x[k]], s.p(x[(k + 1) % 3]), st.eps);
      if (side != inside) all_inside = false;
      if (side == -inside) outside = true;
    }
    if (outside) continue;
    if (!all_inside) return -1;  // the ray may graze an edge: undecided
    ++hits;
  }
  return hits;
}

bool certify_embedded(const TriSet& s, int nv, const Star& st, StarScratch& w) {
  if (!is_combinatorial_sphere(s.tris, s.n, nv, w.sphere)) return false;
  const int facing = facing_sign(s, st);
  // A closed surface whose triangles all face away from k covers the sphere of directions by a
  // branched covering (across an edge its two triangles lie on opposite sides of the plane
  // through k and the edge); one hit along a ray makes its degree 1, so it is connected and, by
  // Riemann-Hurwitz with Euler characteristic 2, unbranched: a homeomorphism, so no two points
  // of the surface are on one ray and no two triangles meet but in their shared vertex or edge.
  return facing != 0 && radial_degree(s, nv, st, facing, w) == 1;
}

bool build_cones(const TriSet& ctl, const Star& st, StarScratch& w, Cones& cones) {
  cones.ok = false;
  if (ctl.n != kControlTriangles) return false;
  const int facing = facing_sign(ctl, st);
  if (facing == 0 || radial_degree(ctl, kControlVertices, st, facing, w) != 1) return false;
  // Certified as for the surface: every ray from k meets the boundary once, so the 48 cones
  // tile space around k and the bounding volume is the union of the tetrahedra (k, C).
  const ControlAdjacency& adj = control_adjacency();
  cones.inside = -facing;
  cones.below = facing;
  for (int c = 0; c < kControlTriangles; ++c) {
    const Tri& t = ctl.tris[c];
    for (int i = 0; i < 3; ++i) {
      cones.lateral[c][i] = centre_plane(st, ctl.p(t[i]), ctl.p(t[(i + 1) % 3]));
      cones.nb[c][i] = adj.nb[c][i];
      if (cones.nb[c][i] < 0) return false;
    }
    cones.plane[c] = ctl.planes[c];
    cones.tris = ctl.tris;
    cones.nb_mask[c] = bit(adj.nb[c][0]) | bit(adj.nb[c][1]) | bit(adj.nb[c][2]);
  }
  for (int v = 0; v < kControlVertices; ++v) {
    cones.star_mask[v] = 0;
    for (int i = adj.star_begin[v]; i < adj.star_begin[v + 1]; ++i) {
      cones.star_mask[v] |= bit(adj.star_cone[i]);
    }
  }
  cones.eps = st.eps;
  cones.ok = true;
  return true;
}

VertexCone locate_vertex(const Cones& cones, const double* x, int hint) {
  VertexCone vc;
  int c = hint >= 0 && hint < kControlTriangles ? hint : 0;
  for (int step = 0; step < 4 * kControlTriangles; ++step) {
    int next = -1, uncertain[3], nu = 0;
    for (int i = 0; i < 3; ++i) {
      const int side = filtered_side(cones.lateral[c][i], x, cones.eps);
      if (side == -cones.inside) {
        next = cones.nb[c][i];
        break;
      }
      if (side != cones.inside) uncertain[nu++] = i;
    }
    if (next >= 0) {
      c = next;
      continue;
    }
    // Strictly inside the other laterals of c; near the planes of the uncertain edges: on the
    // face shared with one neighbour, or near the ray through the control vertex two share.
    vc.cone = c;
    if (nu == 0) {
      vc.kind = VertexCone::single;
    } else if (nu == 1) {
      vc.kind = VertexCone::pair;
      vc.extra = uncertain[0];
    } else if (nu == 2) {
      vc.kind = VertexCone::star;
      // Edges i < j share c[j] when adjacent (0-1: c1, 1-2: c2), else (0-2) c[0] = c[i].
      const int i = uncertain[0], j = uncertain[1];
      vc.extra = control_triangles()[c][(j == i + 1) ? j : i];
    } else {
      vc.cone = -1;  // near k itself
      return vc;
    }
    vc.below_own = filtered_side(cones.plane[c], x, cones.eps) == cones.below;
    if (vc.kind == VertexCone::single) {
      vc.set = bit(c);
      vc.inside = vc.below_own;
    } else {
      vc.set = location_mask(cones, vc);
      const Mask skip = 0;
      vc.inside = covered_by_outer_planes(cones, vc.set) &&
                  points_within(cones, vc.set, &x, &skip, 1) &&
                  points_below(cones, vc.set, &x, &skip, 1);
    }
    return vc;
  }
  return vc;  // the walk cycled (possible in a badly shaped cone complex): undecided
}

bool triangle_inside(const Cones& cones, const TriSet& s, int t, const VertexCone* vcs,
                     std::uint64_t& confined) {
  confined = ~Mask{0};
  const Tri& x = s.tris[t];
  const VertexCone* v[3] = {&vcs[x[0]], &vcs[x[1]], &vcs[x[2]]};
  for (int k = 0; k < 3; ++k) {
    if (v[k]->cone < 0) return false;
  }
  const bool all_inside = v[0]->inside && v[1]->inside && v[2]->inside;
  // All three inside for one cone set S (covered by its outer planes): the triangle is inside
  // by the same convex conditions. Most triangles end here.
  if (all_inside && v[0]->set == v[1]->set && v[1]->set == v[2]->set) return true;
  // The union S of the three sets: when S is covered by its outer planes and the three
  // vertices are strictly inside those planes, so is the triangle (a convex condition): it lies
  // in the closed cones of S and can meet the boundary only in S's control triangles (a point
  // of another control triangle in a cone of S is on their shared edge or vertex). Below every
  // plane of S too, each of its points is strictly inside.
  const Mask set = v[0]->set | v[1]->set | v[2]->set;
  // A set known covered: a single cone, or the set of a vertex found inside.
  auto known = [&](int k) { return v[k]->kind == VertexCone::single || v[k]->inside; };
  bool covered = false;
  for (int k = 0; k < 3; ++k) covered = covered || (set == v[k]->set && known(k));
  if (!covered && !covered_by_outer_planes(cones, set)) return false;
  const double* pts[3] = {s.p(x[0]), s.p(x[1]), s.p(x[2])};
  Mask skip[3];
  for (int k = 0; k < 3; ++k) skip[k] = known(k) ? v[k]->set : 0;
  if (!points_within(cones, set, pts, skip, 3)) return false;
  confined = set;
  // Below the planes: a vertex found inside passed them for its own set already.
  for (int k = 0; k < 3; ++k) skip[k] = v[k]->inside ? v[k]->set : 0;
  return points_below(cones, set, pts, skip, 3);
}

}  // namespace bubbles::geometry::verify_internal
