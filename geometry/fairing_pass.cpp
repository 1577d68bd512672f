// One fairing pass of make_surface: propose, project into the cones, orientation guard
// (geometry/fairing_pass.h; docs/fairing.md says how each step reads the paper).
#include "geometry/fairing_pass.h"

#include <algorithm>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace bubbles::geometry::internal {

void build_frame(const std::array<Vec3, kControlVertices>& cp, const Vec3& c, double margin,
                 Frame& f) {
  const TopologyLevel& l0 = surface_topology(0).levels[0];
  f.c = c;
  f.margin = margin;
  // Rounding in a determinant of vectors no longer than the cell's extent stays far below this.
  double ext = 0;
  for (const Vec3& q : cp) ext = std::max(ext, max_abs(q - c));
  f.det_floor = 1e-13 * ext * ext * ext;
  std::array<Vec3, kControlVertices> d;
  for (int v = 0; v < kControlVertices; ++v) d[v] = cp[v] - c;
  // Row i of M and column i of D; unused ones stay zero.
  const auto set = [&f](int cone, int i, const Vec3& row, const Vec3& col) {
    for (int k = 0; k < 3; ++k) {
      f.cones[cone].m[3 * i + k] = row[k];
      f.cones[cone].d[3 * i + k] = col[k];
    }
  };
  for (Cone& k : f.cones) k = Cone{};
  for (int v = 0; v < kControlVertices; ++v) {
    set(cone_index(HomeKind::vertex, v), 0, d[v] / d[v].squaredNorm(), d[v]);
  }
  for (int e = 0; e < kControlEdges; ++e) {
    const Vec3& A = d[l0.edges[e][0]];
    const Vec3& B = d[l0.edges[e][1]];
    // The inverse Gram matrix of (A, B) applied to (A, B): the dual basis of the edge's plane.
    const double g00 = A.dot(A), g01 = A.dot(B), g11 = B.dot(B);
    const double inv = 1.0 / (g00 * g11 - g01 * g01);
    const int k = cone_index(HomeKind::edge, e);
    set(k, 0, (g11 * inv) * A - (g01 * inv) * B, A);
    set(k, 1, (g00 * inv) * B - (g01 * inv) * A, B);
  }
  for (int t = 0; t < kControlTriangles; ++t) {
    Eigen::Matrix3d m;
    for (int i = 0; i < 3; ++i) m.col(i) = d[l0.triangles[t][i]];
    const Eigen::Matrix3d inv = m.inverse();
    for (int i = 0; i < 3; ++i) {
      set(cone_index(HomeKind::triangle, t), i, inv.row(i).transpose(), m.col(i));
    }
  }
}

void add_dependent_rays(const SurfaceTopology& topo, const std::vector<int>& home_cone,
                        const std::vector<std::uint8_t>& roles, Frame& f) {
  f.vertex_cone.clear();
  f.rays.clear();
  const TopologyLevel& F = topo.finest();
  const int n = F.n_vertices;
  bool any = false;
  for (int v = 0; v < n; ++v) any = any || (roles[v] & kDependent);
  if (!any) return;
  // The refined control positions relative to c: the split is linear, so midpoints of the
  // control vertices' columns.
  std::vector<Vec3> d(n);
  for (int v = 0; v < kControlVertices; ++v) {
    const double* col = f.cones[cone_index(HomeKind::vertex, v)].d;
    d[v] = Vec3(col[0], col[1], col[2]);
  }
  for (int l = 0; l < topo.depth; ++l) {
    const TopologyLevel& L = topo.levels[l];
    for (std::size_t e = 0; e < L.edges.size(); ++e) {
      d[L.n_vertices + e] = 0.5 * (d[L.edges[e][0]] + d[L.edges[e][1]]);
    }
  }
  f.vertex_cone.assign(home_cone.begin(), home_cone.begin() + n);
  for (int v = 0; v < n; ++v) {
    if (!(roles[v] & kDependent)) continue;
    Cone k{};
    const Vec3 row = d[v] / d[v].squaredNorm();
    for (int i = 0; i < 3; ++i) {
      k.m[i] = row[i];
      k.d[i] = d[v][i];
    }
    f.vertex_cone[v] = kCones + static_cast<int>(f.rays.size());
    f.rays.push_back(k);
  }
}

namespace {

// The polynomial factor P(a) of Abramowitz & Stegun 4.4.46: acos(a) = sqrt(1 - a) * P(a) to
// 2e-8 radians for 0 <= a <= 1.
inline double acos_poly(double a) {
  double r = -0.0012624911;
  r = r * a + 0.0066700901;
  r = r * a - 0.0170881256;
  r = r * a + 0.0308918810;
  r = r * a - 0.0501743046;
  r = r * a + 0.0889789874;
  r = r * a - 0.2145988016;
  return r * a + 1.5707963050;
}

// k = angle(na, nb) / pi for unit normals, well conditioned. acos(x) is ill-conditioned at
// x = +-1 (nearly parallel normals: a rounding of 1e-16 in the dot becomes 1e-8 in the angle),
// so the sqrt(1 - |x|) factor is taken from the exact identities 1 - na.nb = |na - nb|^2 / 2 and
// 1 + na.nb = |na + nb|^2 / 2 instead of from the rounded dot; P(|x|) is smooth, so its rounding
// stays at 1e-16. An even function of the symmetric inputs, so symmetric cells stay symmetric.
inline double edge_curvature(const double* na, const double* nb) {
  const double x = (na[0] * nb[0] + na[1] * nb[1]) + na[2] * nb[2];
  const double dx = na[0] - nb[0], dy = na[1] - nb[1], dz = na[2] - nb[2];
  const double sx = na[0] + nb[0], sy = na[1] + nb[1], sz = na[2] + nb[2];
  const double dm = (dx * dx + dy * dy) + dz * dz, dp = (sx * sx + sy * sy) + sz * sz;
  const bool neg = x < 0;
  const double r = std::sqrt(0.5 * (neg ? dp : dm)) * acos_poly(std::fabs(x)) * M_1_PI;
  return neg ? 1.0 - r : r;
}

// edge_curvature for every edge into k[0..ne). With SSE2 two edges at a time (the same
// operations per lane, so the same bits): compilers keep branches in the scalar form, and the
// sign of the dot is unpredictable.
void edge_curvatures(const double* __restrict nrm, const std::array<int, 2>* __restrict edges,
                     int ne, double* __restrict k) {
  int e = 0;
#if defined(__SSE2__)
  const __m128d half = _mm_set1_pd(0.5), zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  for (; e + 2 <= ne; e += 2) {
    const double* a0 = nrm + 3 * edges[e][0];
    const double* b0 = nrm + 3 * edges[e][1];
    const double* a1 = nrm + 3 * edges[e + 1][0];
    const double* b1 = nrm + 3 * edges[e + 1][1];
    const __m128d ax = _mm_set_pd(a1[0], a0[0]), ay = _mm_set_pd(a1[1], a0[1]),
                  az = _mm_set_pd(a1[2], a0[2]);
    const __m128d bx = _mm_set_pd(b1[0], b0[0]), by = _mm_set_pd(b1[1], b0[1]),
                  bz = _mm_set_pd(b1[2], b0[2]);
    const __m128d x =
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(ax, bx), _mm_mul_pd(ay, by)), _mm_mul_pd(az, bz));
    const __m128d dx = _mm_sub_pd(ax, bx), dy = _mm_sub_pd(ay, by), dz = _mm_sub_pd(az, bz);
    const __m128d sx = _mm_add_pd(ax, bx), sy = _mm_add_pd(ay, by), sz = _mm_add_pd(az, bz);
    const __m128d dm =
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(dx, dx), _mm_mul_pd(dy, dy)), _mm_mul_pd(dz, dz));
    const __m128d dp =
        _mm_add_pd(_mm_add_pd(_mm_mul_pd(sx, sx), _mm_mul_pd(sy, sy)), _mm_mul_pd(sz, sz));
    const __m128d neg = _mm_cmplt_pd(x, zero);
    const __m128d d = _mm_or_pd(_mm_and_pd(neg, dp), _mm_andnot_pd(neg, dm));
    const __m128d a = _mm_and_pd(x, abs_mask);
    __m128d r = _mm_set1_pd(-0.0012624911);
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0066700901));
    r = _mm_sub_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0170881256));
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0308918810));
    r = _mm_sub_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0501743046));
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0889789874));
    r = _mm_sub_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.2145988016));
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(1.5707963050));
    r = _mm_mul_pd(_mm_mul_pd(_mm_sqrt_pd(_mm_mul_pd(half, d)), r), _mm_set1_pd(M_1_PI));
    r = _mm_or_pd(_mm_and_pd(neg, _mm_sub_pd(one, r)), _mm_andnot_pd(neg, r));
    _mm_storeu_pd(k + e, r);
  }
#endif
  for (; e < ne; ++e) k[e] = edge_curvature(nrm + 3 * edges[e][0], nrm + 3 * edges[e][1]);
}

// The operator's proposals, one function per operator. Each writes proposed[v] for every vertex
// of the level outside frozen_mask, reading only the previous positions p (Jacobi), and returns
// how many it proposed. The loops work on raw pointers (the buffers are sized once per bubble)
// so that the compiler keeps them in registers.

// Scale-dependent umbrella (Fujiwara's weights 1/|e|, as in Desbrun et al. 1999): the move is a
// weighted mean of unit edge vectors, so it scales with the vertex's short edges. The plain
// umbrella moves a vertex by a fraction of its long edges, which on a needle's end or a slab's
// rim is several times the cell's thickness.
int propose_scale_dependent(const TopologyLevel& L, const LevelPlan& lp, double step,
                            std::uint8_t frozen_mask, const Vec3* p, SurfaceWorkspace& w) {
  const int n = L.n_vertices;
  const int ne = static_cast<int>(L.edges.size());
  const double* __restrict pp = p->data();
  Vec3* __restrict proposed = w.proposed.data();
  const std::uint8_t* __restrict role = w.fixed.data();
  const std::array<int, 2>* __restrict edges = L.edges.data();
  double* __restrict inv_len = w.kedge.data();
  const auto squared_length = [&](int e) {
    const double* a = pp + 3 * edges[e][0];
    const double* b = pp + 3 * edges[e][1];
    const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
    return (dx * dx + dy * dy) + dz * dz;
  };
  int e = 0;
#if defined(__SSE2__)
  // Two edges at a time: the scalar square root and division are a latency chain the compiler
  // does not vectorize (errno). The same correctly rounded operations, so the same bits.
  const __m128d zero = _mm_setzero_pd(), one = _mm_set1_pd(1.0);
  for (; e + 2 <= ne; e += 2) {
    const __m128d len2 = _mm_set_pd(squared_length(e + 1), squared_length(e));
    const __m128d inv = _mm_div_pd(one, _mm_sqrt_pd(len2));
    _mm_storeu_pd(inv_len + e, _mm_and_pd(_mm_cmpgt_pd(len2, zero), inv));
  }
#endif
  for (; e < ne; ++e) {
    const double len2 = squared_length(e);
    inv_len[e] = len2 > 0 ? 1.0 / std::sqrt(len2) : 0.0;
  }
  const int* __restrict edge_off = lp.edge_offsets.data();
  const int* __restrict vedges = lp.vertex_edges.data();
  const int* __restrict other = lp.edge_other.data();
  int moves = 0;
  for (int v = 0; v < n; ++v) {
    if (role[v] & frozen_mask) continue;
    ++moves;
    const double* q = pp + 3 * v;
    double ws = 0, x = 0, y = 0, z = 0;
    for (int i = edge_off[v]; i < edge_off[v + 1]; ++i) {
      const double k = inv_len[vedges[i]];
      const double* u = pp + 3 * other[i];
      ws += k;
      x += k * (u[0] - q[0]);
      y += k * (u[1] - q[1]);
      z += k * (u[2] - q[2]);
    }
    const double s = ws > 0 ? step / ws : 0.0;
    proposed[v] = Vec3(q[0] + s * x, q[1] + s * y, q[2] + s * z);
  }
  return moves;
}

// The paper's curvature-weighted umbrella (eqs. 3-7) with `levels_to_come` the d of gamma.
int propose_curvature_weighted(const TopologyLevel& L, const LevelPlan& lp, int levels_to_come,
                               std::uint8_t frozen_mask, const Vec3* p, SurfaceWorkspace& w) {
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  const int ne = static_cast<int>(L.edges.size());
  const double* __restrict pp = p->data();
  Vec3* __restrict proposed = w.proposed.data();
  const std::uint8_t* __restrict role = w.fixed.data();
  const Tri* __restrict tris = L.triangles.data();
  const std::array<int, 2>* __restrict edges = L.edges.data();
  double* __restrict fn = w.face_normals.data()->data();
  double* __restrict nrm = w.normals.data()->data();
  const int* __restrict face_off = L.face_offsets.data();
  const int* __restrict vfaces = L.vertex_faces.data();
  for (int t = 0; t < nt; ++t) {
    const double* a = pp + 3 * tris[t][0];
    const double* b = pp + 3 * tris[t][1];
    const double* cc = pp + 3 * tris[t][2];
    const double u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
    const double v0 = cc[0] - a[0], v1 = cc[1] - a[1], v2 = cc[2] - a[2];
    fn[3 * t] = u1 * v2 - u2 * v1;
    fn[3 * t + 1] = u2 * v0 - u0 * v2;
    fn[3 * t + 2] = u0 * v1 - u1 * v0;
  }
  int n_zero = 0;
  for (int v = 0; v < n; ++v) {
    double x = 0, y = 0, z = 0;
    for (int k = face_off[v]; k < face_off[v + 1]; ++k) {
      const double* q = fn + 3 * vfaces[k];
      x += q[0];
      y += q[1];
      z += q[2];
    }
    const double len2 = (x * x + y * y) + z * z;
    // One division instead of three; the normal stays unit to rounding.
    const double inv = len2 > 0 ? 1.0 / std::sqrt(len2) : 0.0;
    n_zero += !(len2 > 0);
    nrm[3 * v] = x * inv;
    nrm[3 * v + 1] = y * inv;
    nrm[3 * v + 2] = z * inv;
  }
  // k_i is symmetric in the edge (v, u): evaluate it once per edge.
  double* __restrict kedge = w.kedge.data();
  edge_curvatures(nrm, edges, ne, kedge);
  if (n_zero > 0) {
    // A vertex whose incident areas cancel has no normal (stored as 0): the identities above
    // need unit normals, so its edges get acos(0) / pi as the plain dot product gives.
    const auto none = [nrm](int v) {
      return nrm[3 * v] == 0 && nrm[3 * v + 1] == 0 && nrm[3 * v + 2] == 0;
    };
    for (int e = 0; e < ne; ++e) {
      if (none(edges[e][0]) || none(edges[e][1])) kedge[e] = acos_poly(0.0) * M_1_PI;
    }
  }
  // Per vertex: gather k_i and k_i p_i over its edges, move (eq. 4).
  const int* __restrict edge_off = lp.edge_offsets.data();
  const int* __restrict vedges = lp.vertex_edges.data();
  const int* __restrict other = lp.edge_other.data();
  const double* __restrict inv_valence = lp.inv_valence.data();
  const double gamma_d = static_cast<double>(levels_to_come);
  const double inv_gamma_den = 1.0 / (1.0 + gamma_d);
  int moves = 0;
  for (int v = 0; v < n; ++v) {
    if (role[v] & frozen_mask) continue;
    ++moves;
    double ks = 0, x = 0, y = 0, z = 0;
    for (int i = edge_off[v]; i < edge_off[v + 1]; ++i) {
      const double k = kedge[vedges[i]];
      const double* q = pp + 3 * other[i];
      ks += k;
      x += k * q[0];
      y += k * q[1];
      z += k * q[2];
    }
    const double* q = pp + 3 * v;
    double t[3] = {q[0], q[1], q[2]};
    // C = sum k_i p_i / ks - p = C' / ks with C' = sum k_i p_i - ks p: |N . C^| does not
    // depend on ks, so one square root and one division give the step along C'.
    const double cx = x - ks * q[0], cy = y - ks * q[1], cz = z - ks * q[2];
    const double clen2 = (cx * cx + cy * cy) + cz * cz;
    // All k_i zero (a flat umbrella): eq. 3 is 0/0 and the vertex must not move.
    if (ks > 1e-300 && clen2 > 0) {
      // alpha * beta = |N . C^|: see docs/fairing.md (N inward, alpha = -1 where the weighted
      // centroid lies outside).
      const double* nv = nrm + 3 * v;
      const double gamma = (ks * inv_valence[v] + gamma_d) * inv_gamma_den;
      const double step =
          std::abs((nv[0] * cx + nv[1] * cy) + nv[2] * cz) * gamma / (std::sqrt(clen2) * ks);
      t[0] += step * cx;
      t[1] += step * cy;
      t[2] += step * cz;
    }
    proposed[v] = Vec3(t[0], t[1], t[2]);
  }
  return moves;
}

// The plain umbrella (eqs. 1-2) with damping `lambda`; with operator none the proposal is the
// vertex itself.
int propose_umbrella(const TopologyLevel& L, bool umbrella, double lambda, std::uint8_t frozen_mask,
                     const Vec3* p, SurfaceWorkspace& w) {
  const int n = L.n_vertices;
  Vec3* __restrict proposed = w.proposed.data();
  const std::uint8_t* __restrict role = w.fixed.data();
  const int* __restrict ring_off = L.ring_offsets.data();
  const int* __restrict ring = L.ring.data();
  int moves = 0;
  for (int v = 0; v < n; ++v) {
    if (role[v] & frozen_mask) continue;
    ++moves;
    Vec3 target = p[v];
    if (umbrella) {
      const int b = ring_off[v], e = ring_off[v + 1];
      Vec3 mean = Vec3::Zero();
      for (int k = b; k < e; ++k) mean += p[ring[k]];
      target = p[v] + lambda * (mean / (e - b) - p[v]);
    }
    proposed[v] = target;
  }
  return moves;
}

// Step 1 of a pass: the proposals of the pass's operator (margin_only: every vertex proposes
// to stay). Returns the number of moves proposed.
int propose(const TopologyLevel& L, const LevelPlan& lp, const PassPlan& pass,
            const SurfaceOptions& o, std::uint8_t frozen_mask, const Vec3* p, SurfaceWorkspace& w) {
  switch (pass.kind) {
    case PassKind::margin_only:
      std::copy(p, p + L.n_vertices, w.proposed.begin());
      return 0;
    case PassKind::finishing:
      return propose_scale_dependent(L, lp, pass.step, frozen_mask, p, w);
    case PassKind::schedule:
      break;
  }
  if (o.fairing == FairingOperator::curvature_weighted) {
    return propose_curvature_weighted(L, lp, pass.levels_to_come, frozen_mask, p, w);
  }
  return propose_umbrella(L, o.fairing == FairingOperator::umbrella, o.lambda, frozen_mask, p, w);
}

// Step 2: projects every proposal of the level into its vertex's cone and starts the guard's
// state (candidate, its position relative to c, scale 1). Frozen vertices stay where they are,
// or with stands_in_for_margin go to their cone's margin. `moving` says whether the proposals
// are moves whose clipping counts as shortened. Returns the number of moves shortened. A loop
// of its own: short loop bodies let the processor overlap the division and square root chains
// of consecutive vertices.
int project_into_cones(int n, const PassPlan& pass, std::uint8_t frozen_mask, bool moving,
                       const int* __restrict cone, const Frame& f, const Vec3* p,
                       SurfaceWorkspace& w) {
  const double* __restrict pp = p->data();
  Vec3* __restrict proposed = w.proposed.data();
  Vec3* __restrict cand = w.candidate.data();
  Vec3* __restrict rel = w.relative.data();
  double* __restrict scale = w.scale.data();
  const std::uint8_t* __restrict role = w.fixed.data();
  const double* c = f.c.data();
  const double cap = 1.0 - f.margin;
  int shortened = 0;
  // Projects the target t of vertex v into v's cone and starts v's guard state.
  const auto place = [&](int v, const double* target, bool counted) {
    const double t[3] = {target[0], target[1], target[2]};  // target may be proposed[v]
    double q[3];
    project(f.cone(cone[v]), c, cap, t, q);
    // Shortened: the cone clipped a real part of the move (not just rounding off its plane).
    const double* o0 = pp + 3 * v;
    const double ex = q[0] - t[0], ey = q[1] - t[1], ez = q[2] - t[2];
    const double mx = t[0] - o0[0], my = t[1] - o0[1], mz = t[2] - o0[2];
    shortened +=
        counted && (ex * ex + ey * ey) + ez * ez > 1e-12 * ((mx * mx + my * my) + mz * mz) + 1e-300;
    cand[v] = proposed[v] = Vec3(q[0], q[1], q[2]);
    rel[v] = Vec3(q[0] - c[0], q[1] - c[1], q[2] - c[2]);
    scale[v] = 1.0;
  };
  for (int v = 0; v < n; ++v) {
    if (!(role[v] & frozen_mask)) {
      place(v, proposed[v].data(), moving);
    } else if (pass.stands_in_for_margin) {
      place(v, pp + 3 * v, false);
    } else {
      cand[v] = proposed[v] = p[v];
      rel[v] = p[v] - f.c;
      scale[v] = 1.0;
    }
  }
  return shortened;
}

// Step 3, the orientation guard: every triangle must keep facing away from the kernel point,
// which makes the surface a radial graph around it and so free of self-intersection. A triangle
// can only change its verdict when one of its vertices changed, so after the first full round
// only the triangles around the vertices just shortened are checked again. With
// stands_in_for_margin the frozen vertices are left at their margin point: that step is radial
// toward c, which scales the determinants of their triangles by a positive factor and so cannot
// flip one. Returns the number of halvings and undoings (a vertex counts once a round).
int guard_orientation(const TopologyLevel& L, const PassPlan& pass, std::uint8_t frozen_mask,
                      const int* __restrict cone, const Frame& f, const Vec3* p,
                      SurfaceWorkspace& w) {
  const int nt = static_cast<int>(L.triangles.size());
  const Tri* __restrict tris = L.triangles.data();
  const Vec3* __restrict proposed = w.proposed.data();
  Vec3* __restrict cand = w.candidate.data();
  Vec3* __restrict rel = w.relative.data();
  double* __restrict scale = w.scale.data();
  std::uint8_t* __restrict bad = w.bad.data();
  const std::uint8_t* __restrict role = w.fixed.data();
  const double* c = f.c.data();
  const double cap = 1.0 - f.margin;
  const bool reproject = pass.stands_in_for_margin;
  const std::uint8_t unshortened = reproject ? frozen_mask : 0;
  int* __restrict todo = w.todo.data();
  int n_todo = 0;
  const auto check = [&](int t) {
    const Tri& tri = tris[t];
    const double* a = rel[tri[0]].data();
    const double* b = rel[tri[1]].data();
    const double* cc = rel[tri[2]].data();
    const double det =
        (a[0] * (b[1] * cc[2] - b[2] * cc[1]) + a[1] * (b[2] * cc[0] - b[0] * cc[2])) +
        a[2] * (b[0] * cc[1] - b[1] * cc[0]);
    if (!(det > f.det_floor)) {
      for (int k = 0; k < 3; ++k) {
        const int v = tri[k];
        if (!bad[v] && scale[v] > 0 && cand[v] != p[v] && !(role[v] & unshortened)) {
          bad[v] = 1;
          todo[n_todo++] = v;
        }
      }
    }
  };
  for (int t = 0; t < nt; ++t) check(t);
  const int* __restrict face_off = L.face_offsets.data();
  const int* __restrict vfaces = L.vertex_faces.data();
  int* __restrict changed = w.changed.data();
  int reverted = 0;
  for (int round = 0; n_todo > 0; ++round) {
    const int n_changed = n_todo;
    for (int i = 0; i < n_changed; ++i) {
      const int v = todo[i];
      bad[v] = 0;
      scale[v] = round < 3 ? 0.5 * scale[v] : 0.0;
      cand[v] = p[v] + scale[v] * (proposed[v] - p[v]);
      // As the final margin pass would: a point between p (possibly on the boundary) and the
      // projected proposal, taken to its cone's margin.
      if (reproject) project(f.cone(cone[v]), c, cap, cand[v].data(), cand[v].data());
      rel[v] = cand[v] - f.c;
      changed[i] = v;
    }
    reverted += n_changed;
    n_todo = 0;
    for (int i = 0; i < n_changed; ++i) {
      const int v = changed[i];
      for (int k = face_off[v]; k < face_off[v + 1]; ++k) check(vfaces[k]);
    }
  }
  return reverted;
}

}  // namespace

void fair_pass(const SurfaceTopology& topo, const DepthPlan& plan, const PassPlan& pass,
               const Frame& frame, const SurfaceOptions& options, SurfaceWorkspace& work,
               Surface& out) {
  const TopologyLevel& L = topo.levels[pass.level];
  const Vec3* p = out.positions.data();
  // Hard vertices never move; hibernate ones wait for the finest level.
  const std::uint8_t frozen_mask = pass.kind == PassKind::margin_only ? 0
                                   : pass.finest_level                ? kHard
                                                                      : (kHard | kHibernate);
  const int* cone = frame.vertex_cone.empty() ? plan.cone.data() : frame.vertex_cone.data();
  const bool moving = pass.kind == PassKind::finishing ||
                      (pass.kind == PassKind::schedule && options.fairing != FairingOperator::none);
  out.stats.moves += propose(L, plan.levels[pass.level], pass, options, frozen_mask, p, work);
  out.stats.moves_shortened +=
      project_into_cones(L.n_vertices, pass, frozen_mask, moving, cone, frame, p, work);
  out.stats.moves_reverted += guard_orientation(L, pass, frozen_mask, cone, frame, p, work);
  // The candidates become the positions by swapping buffers rather than copying; the entries
  // past n are not live yet (the next split writes the ones it needs).
  out.positions.swap(work.candidate);
}

}  // namespace bubbles::geometry::internal
