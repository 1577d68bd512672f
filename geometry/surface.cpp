#include "geometry/surface.h"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <string>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "geometry/exceptions.h"
#include "geometry/kernel_lp.h"

namespace bubbles::geometry {
namespace {

// Connectivity facts about the control mesh that do not depend on the cell.
struct ControlTables {
  // Per control edge: its two triangles and their vertices opposite the edge; the hex edge it
  // lies on (-1 inside a face).
  std::array<std::array<int, 2>, kControlEdges> edge_tris{}, edge_opposite{};
  std::array<int, kControlEdges> hex_edge{};
};

const ControlTables& control_tables() {
  static const ControlTables tables = [] {
    ControlTables t;
    const SurfaceTopology& topo = surface_topology(0);
    const TopologyLevel& l0 = topo.levels[0];
    for (int e = 0; e < kControlEdges; ++e) {
      const int a = l0.edges[e][0], b = l0.edges[e][1];
      int found = 0;
      for (int f = 0; f < kControlTriangles && found < 2; ++f) {
        const Tri& tri = l0.triangles[f];
        for (int k = 0; k < 3; ++k) {
          const int u = tri[k], v = tri[(k + 1) % 3];
          if ((u == a && v == b) || (u == b && v == a)) {
            t.edge_tris[e][found] = f;
            t.edge_opposite[e][found] = tri[(k + 2) % 3];
            ++found;
          }
        }
      }
      // A skeleton control edge joins a corner and an edge midpoint of the same hex edge.
      t.hex_edge[e] = -1;
      const int corner = a < 8 ? a : b, other = a < 8 ? b : a;
      if (corner < 8 && other >= 8 && other < 20) {
        const auto& he = kHexEdges[other - 8];
        if (he[0] == corner || he[1] == corner) t.hex_edge[e] = other - 8;
      }
    }
    return t;
  }();
  return tables;
}

inline double det3(const Vec3& a, const Vec3& b, const Vec3& c) {
  return a.dot(b.cross(c));
}

inline double max_abs(const Vec3& v) {
  return v.cwiseAbs().maxCoeff();
}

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

// Cone of each control element seen from the kernel point: the containment frame.
// Every home cone (control vertex, edge or triangle) is one 3x3 pair: the cone coordinates of
// q are s = M (q - c) (rows a kind does not have are zero) and the point of coordinates s is
// c + D s, so that projection is the same branch-free code for every vertex.
struct Cone {
  double m[9];  // rows of M
  double d[9];  // columns of D: the control vertices - c
};
inline constexpr int kCones = kControlVertices + kControlEdges + kControlTriangles;
inline int cone_index(HomeKind kind, int home) {
  return kind == HomeKind::vertex ? home
         : kind == HomeKind::edge ? kControlVertices + home
                                  : kControlVertices + kControlEdges + home;
}

struct Frame {
  Vec3 c;
  std::array<Cone, kCones> cones;
  double margin;
  double det_floor;  // orientation determinants at or below this are treated as flipped
};

bool in_kernel(const std::array<Vec3, kControlVertices>& cp, const std::vector<Tri>& tris,
               const Vec3& c) {
  for (const Tri& t : tris) {
    const Vec3 a = cp[t[0]] - c, b = cp[t[1]] - c, d = cp[t[2]] - c;
    const double thr = 1e-9 * max_abs(a) * max_abs(b) * max_abs(d);
    if (!(det3(a, b, d) > thr)) return false;
  }
  return true;
}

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

// The point of cone k near q: q's cone coordinates clamped to >= 0 and scaled to sum to at most
// cap = 1 - margin (the outer face). Written with selects rather than branches. out may be q.
inline void project(const Cone& k, const double* c, double cap, const double* q, double* out) {
  const double wx = q[0] - c[0], wy = q[1] - c[1], wz = q[2] - c[2];
  double s[3];
  for (int i = 0; i < 3; ++i) {
    const double si = (k.m[3 * i] * wx + k.m[3 * i + 1] * wy) + k.m[3 * i + 2] * wz;
    s[i] = si > 0 ? si : 0.0;
  }
  const double sum = (s[0] + s[1]) + s[2];
  const double shrink = sum > cap ? cap / sum : 1.0;
  for (int i = 0; i < 3; ++i) s[i] *= shrink;
  for (int j = 0; j < 3; ++j) {
    out[j] = c[j] + ((s[0] * k.d[j] + s[1] * k.d[3 + j]) + s[2] * k.d[6 + j]);
  }
}

enum Role : std::uint8_t { kSoft = 0, kHard = 1, kHibernate = 2 };

void compute_roles(const std::array<Vec3, kControlVertices>& cp, const SurfaceOptions& o,
                   const SurfaceTopology& topo, std::vector<std::uint8_t>& roles) {
  const ControlTables& ct = control_tables();
  const TopologyLevel& l0 = topo.levels[0];
  std::array<bool, kControlEdges> hard_edge{};
  std::array<bool, kControlVertices> hard_vertex{};
  if (o.hard_rule != HardRule::none) {
    for (int e = 0; e < kControlEdges; ++e) {
      if (o.hard_rule == HardRule::reflex_hex_edges && ct.hex_edge[e] < 0) continue;
      // Reflex: the far vertex of one triangle lies strictly outside the other's plane.
      const Tri& t0 = l0.triangles[ct.edge_tris[e][0]];
      const Vec3& a = cp[t0[0]];
      const Vec3 n = (cp[t0[1]] - a).cross(cp[t0[2]] - a);
      const Vec3 far = cp[ct.edge_opposite[e][1]] - a;
      const double thr = 1e-12 * n.norm() * far.norm();
      if (n.dot(far) > thr) {
        hard_edge[e] = true;
        for (int end : l0.edges[e]) {
          if (on_skeleton(topo.vertices[end].cls)) hard_vertex[end] = true;
        }
      }
    }
  }
  const int n = static_cast<int>(topo.vertices.size());
  roles.resize(n);
  for (int v = 0; v < n; ++v) {
    const VertexInfo& vi = topo.vertices[v];
    std::uint8_t r = kSoft;
    if (vi.cls == VertexClass::face_centre && o.hibernate_face_centres) r = kHibernate;
    if (on_skeleton(vi.cls)) {
      if (vi.home_kind == HomeKind::vertex && hard_vertex[vi.home]) r = kHard;
      if (vi.home_kind == HomeKind::edge && hard_edge[vi.home]) r = kHard;
    }
    roles[v] = r;
  }
}

void validate(const SurfaceOptions& o) {
  if (o.depth < 0 || o.depth > kMaxDepth) {
    throw InvalidInput("surface depth " + std::to_string(o.depth) + " is out of range 0.." +
                       std::to_string(kMaxDepth));
  }
  if (o.iterations_per_level < 0 || o.iterations_per_level > 1000) {
    throw InvalidInput("iterations_per_level " + std::to_string(o.iterations_per_level) +
                       " is out of range 0..1000");
  }
  if (o.final_iterations < 0 || o.final_iterations > 1000) {
    throw InvalidInput("final_iterations " + std::to_string(o.final_iterations) +
                       " is out of range 0..1000");
  }
  if (!(o.lambda > 0 && o.lambda < 1)) {
    throw InvalidInput("umbrella damping lambda " + std::to_string(o.lambda) +
                       " must lie in (0, 1)");
  }
  if (o.finishing_pairs < 0 || o.finishing_pairs > 1000) {
    throw InvalidInput("finishing_pairs " + std::to_string(o.finishing_pairs) +
                       " is out of range 0..1000");
  }
  if (!(o.finishing_lambda > 0 && o.finishing_lambda < 1)) {
    throw InvalidInput("finishing_lambda " + std::to_string(o.finishing_lambda) +
                       " must lie in (0, 1)");
  }
  if (!(o.finishing_mu > -1 && o.finishing_mu < -o.finishing_lambda)) {
    throw InvalidInput("finishing_mu " + std::to_string(o.finishing_mu) +
                       " must lie in (-1, -finishing_lambda)");
  }
  if (!(o.containment_margin >= 0 && o.containment_margin <= 0.1)) {
    throw InvalidInput("containment_margin " + std::to_string(o.containment_margin) +
                       " must lie in [0, 0.1]");
  }
}

// Per-depth facts the passes look up for every vertex, built once per depth: the vertices of
// each level grouped by the kind of their home cone, so that projection runs without a switch.
struct LevelPlan {
  std::vector<double> inv_valence;  // 1 / ring size of each vertex
  // Edges at each vertex in increasing edge index (the order a scatter over the edge list
  // would add them in), with the vertex at their other end.
  std::vector<int> edge_offsets, vertex_edges, edge_other;
};
struct DepthPlan {
  std::vector<LevelPlan> levels;
  std::vector<int> cone;  // cone_index of each vertex's home
};

const DepthPlan& depth_plan(int depth) {
  static std::array<std::once_flag, kMaxDepth + 1> once;
  static std::array<DepthPlan, kMaxDepth + 1> plans;
  std::call_once(once[depth], [depth] {
    const SurfaceTopology& topo = surface_topology(depth);
    DepthPlan& plan = plans[depth];
    plan.levels.resize(depth + 1);
    for (const VertexInfo& vi : topo.vertices) {
      plan.cone.push_back(cone_index(vi.home_kind, vi.home));
    }
    for (int l = 0; l <= depth; ++l) {
      const TopologyLevel& L = topo.levels[l];
      LevelPlan& lp = plan.levels[l];
      lp.inv_valence.resize(L.n_vertices);
      for (int v = 0; v < L.n_vertices; ++v) {
        lp.inv_valence[v] = 1.0 / (L.ring_offsets[v + 1] - L.ring_offsets[v]);
      }
      const int ne = static_cast<int>(L.edges.size());
      lp.edge_offsets.assign(L.n_vertices + 1, 0);
      for (const auto& e : L.edges) {
        ++lp.edge_offsets[e[0] + 1];
        ++lp.edge_offsets[e[1] + 1];
      }
      for (int v = 0; v < L.n_vertices; ++v) lp.edge_offsets[v + 1] += lp.edge_offsets[v];
      lp.vertex_edges.resize(2 * ne);
      lp.edge_other.resize(2 * ne);
      std::vector<int> fill(lp.edge_offsets.begin(), lp.edge_offsets.end() - 1);
      for (int e = 0; e < ne; ++e) {
        for (int k = 0; k < 2; ++k) {
          const int v = L.edges[e][k];
          lp.vertex_edges[fill[v]] = e;
          lp.edge_other[fill[v]++] = L.edges[e][1 - k];
        }
      }
    }
  });
  return plans[depth];
}

// One Jacobi pass over level `level`: proposals from the operator, projection into each vertex's
// cone, then the orientation guard. `d` is the paper's depth in gamma (levels still to come).
// A nonzero `finishing_step` replaces the operator by the scale-dependent umbrella with that
// step (the finishing passes).
// With `project_frozen` (the last pass at the finest level, standing in for the final
// margin pass) frozen vertices do not move but are projected too, and vertices the guard
// shortens are projected again: the final pass's result, without its own sweep.
// The loops work on raw pointers (the vectors are sized once per bubble) so that the compiler
// keeps them in registers.
void fair_pass(const SurfaceTopology& topo, const DepthPlan& plan, int level, int d, bool finest,
               bool move_nothing, bool project_frozen, double finishing_step, const Frame& f,
               const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  const TopologyLevel& L = topo.levels[level];
  const LevelPlan& lp = plan.levels[level];
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  const int ne = static_cast<int>(L.edges.size());
  Vec3* __restrict p = out.positions.data();
  Vec3* __restrict proposed = w.proposed.data();
  Vec3* __restrict cand = w.candidate.data();
  Vec3* __restrict rel = w.relative.data();
  double* __restrict scale = w.scale.data();
  std::uint8_t* __restrict bad = w.bad.data();
  const std::uint8_t* __restrict role = w.fixed.data();
  const int* __restrict cone = plan.cone.data();
  const Tri* __restrict tris = L.triangles.data();
  const std::array<int, 2>* __restrict edges = L.edges.data();
  const double* __restrict pp = p->data();
  const double* c = f.c.data();
  const double cap = 1.0 - f.margin;
  // Hard vertices never move; hibernate ones wait for the finest level.
  const std::uint8_t frozen_mask = move_nothing ? 0 : finest ? kHard : (kHard | kHibernate);

  // Projects the operator's target t of vertex v into v's cone and starts v's guard state.
  int shortened = 0;
  const auto place = [&](int v, const double* target, bool moving) {
    const double t[3] = {target[0], target[1], target[2]};  // target may be proposed[v]
    double q[3];
    project(f.cones[cone[v]], c, cap, t, q);
    // Shortened: the cone clipped a real part of the move (not just rounding off its plane).
    const double* o0 = pp + 3 * v;
    const double ex = q[0] - t[0], ey = q[1] - t[1], ez = q[2] - t[2];
    const double mx = t[0] - o0[0], my = t[1] - o0[1], mz = t[2] - o0[2];
    shortened +=
        moving && (ex * ex + ey * ey) + ez * ez > 1e-12 * ((mx * mx + my * my) + mz * mz) + 1e-300;
    cand[v] = proposed[v] = Vec3(q[0], q[1], q[2]);
    rel[v] = Vec3(q[0] - c[0], q[1] - c[1], q[2] - c[2]);
    scale[v] = 1.0;
  };
  // A frozen vertex stays where it is (or, with project_frozen, goes to its cone's margin).
  const auto keep = [&](int v) {
    if (project_frozen) {
      place(v, pp + 3 * v, false);
    } else {
      cand[v] = proposed[v] = p[v];
      rel[v] = p[v] - f.c;
      scale[v] = 1.0;
    }
  };

  int moves = 0;
  if (move_nothing) {
    for (int v = 0; v < n; ++v) place(v, pp + 3 * v, false);
  } else if (finishing_step != 0) {
    // Scale-dependent umbrella (Fujiwara's weights 1/|e|, as in Desbrun et al. 1999): the move
    // is a weighted mean of unit edge vectors, so it scales with the vertex's short edges. The
    // plain umbrella moves a vertex by a fraction of its long edges, which on a needle's end
    // or a slab's rim is several times the cell's thickness.
    double* __restrict inv_len = w.kedge.data();
    for (int e = 0; e < ne; ++e) {
      const double* a = pp + 3 * edges[e][0];
      const double* b = pp + 3 * edges[e][1];
      const double dx = b[0] - a[0], dy = b[1] - a[1], dz = b[2] - a[2];
      const double len2 = (dx * dx + dy * dy) + dz * dz;
      inv_len[e] = len2 > 0 ? 1.0 / std::sqrt(len2) : 0.0;
    }
    const int* __restrict edge_off = lp.edge_offsets.data();
    const int* __restrict vedges = lp.vertex_edges.data();
    const int* __restrict other = lp.edge_other.data();
    for (int v = 0; v < n; ++v) {
      if (role[v] & frozen_mask) {
        keep(v);
        continue;
      }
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
      const double s = ws > 0 ? finishing_step / ws : 0.0;
      proposed[v] = Vec3(q[0] + s * x, q[1] + s * y, q[2] + s * z);
    }
    for (int v = 0; v < n; ++v) {
      if (!(role[v] & frozen_mask)) place(v, proposed[v].data(), true);
    }
  } else if (o.fairing == FairingOperator::curvature_weighted) {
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
    // Per vertex: gather k_i and k_i p_i over its edges, move (eq. 4), project.
    const int* __restrict edge_off = lp.edge_offsets.data();
    const int* __restrict vedges = lp.vertex_edges.data();
    const int* __restrict other = lp.edge_other.data();
    const double* __restrict inv_valence = lp.inv_valence.data();
    const double gamma_d = static_cast<double>(d), inv_gamma_den = 1.0 / (1.0 + gamma_d);
    for (int v = 0; v < n; ++v) {
      if (role[v] & frozen_mask) {
        keep(v);
        continue;
      }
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
    // Projection in a loop of its own: short loop bodies let the processor overlap the
    // division and square root chains of consecutive vertices.
    for (int v = 0; v < n; ++v) {
      if (!(role[v] & frozen_mask)) place(v, proposed[v].data(), true);
    }
  } else {
    const int* __restrict ring_off = L.ring_offsets.data();
    const int* __restrict ring = L.ring.data();
    const bool umbrella = o.fairing == FairingOperator::umbrella;
    for (int v = 0; v < n; ++v) {
      if (role[v] & frozen_mask) {
        keep(v);
        continue;
      }
      ++moves;
      Vec3 target = p[v];
      if (umbrella) {
        const int b = ring_off[v], e = ring_off[v + 1];
        Vec3 mean = Vec3::Zero();
        for (int k = b; k < e; ++k) mean += p[ring[k]];
        target = p[v] + o.lambda * (mean / (e - b) - p[v]);
      }
      place(v, target.data(), umbrella);
    }
  }
  out.stats.moves += moves;
  out.stats.moves_shortened += shortened;

  // Orientation guard: every triangle must keep facing away from the kernel point, which makes
  // the surface a radial graph around it and so free of self-intersection. A triangle can only
  // change its verdict when one of its vertices changed, so after the first full round only
  // the triangles around the vertices just shortened are checked again. With project_frozen the
  // frozen vertices are left at their margin point: that step is radial toward c, which scales
  // the determinants of their triangles by a positive factor and so cannot flip one.
  const std::uint8_t unshortened = project_frozen ? frozen_mask : 0;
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
  for (int round = 0; n_todo > 0; ++round) {
    const int n_changed = n_todo;
    for (int i = 0; i < n_changed; ++i) {
      const int v = todo[i];
      bad[v] = 0;
      scale[v] = round < 3 ? 0.5 * scale[v] : 0.0;
      cand[v] = p[v] + scale[v] * (proposed[v] - p[v]);
      // As the final margin pass would: a point between p (possibly on the boundary) and the
      // projected proposal, taken to its cone's margin.
      if (project_frozen) project(f.cones[cone[v]], c, cap, cand[v].data(), cand[v].data());
      rel[v] = cand[v] - f.c;
      changed[i] = v;
    }
    out.stats.moves_reverted += n_changed;
    n_todo = 0;
    for (int i = 0; i < n_changed; ++i) {
      const int v = changed[i];
      for (int k = face_off[v]; k < face_off[v + 1]; ++k) check(vfaces[k]);
    }
  }
  // The candidates become the positions by swapping buffers rather than copying; the entries
  // past n are not live yet (the next split writes the ones it needs).
  out.positions.swap(w.candidate);
}

void split_positions(const TopologyLevel& L, std::vector<Vec3>& p) {
  const int base = L.n_vertices;
  const int ne = static_cast<int>(L.edges.size());
  for (int e = 0; e < ne; ++e) p[base + e] = 0.5 * (p[L.edges[e][0]] + p[L.edges[e][1]]);
}

}  // namespace

std::string_view to_string(FairingOperator op) {
  switch (op) {
    case FairingOperator::none:
      return "none";
    case FairingOperator::umbrella:
      return "umbrella";
    case FairingOperator::curvature_weighted:
      return "curvature-weighted";
  }
  return "?";
}

FairingOperator parse_fairing_operator(std::string_view name) {
  for (FairingOperator op :
       {FairingOperator::none, FairingOperator::umbrella, FairingOperator::curvature_weighted}) {
    if (name == to_string(op)) return op;
  }
  throw InvalidInput("unknown fairing operator '" + std::string(name) +
                     "': expected none, umbrella or curvature-weighted");
}

bool find_kernel_point(const std::array<Vec3, kControlVertices>& cp, Vec3& kernel) {
  const std::vector<Tri>& tris = surface_topology(0).levels[0].triangles;
  Vec3 corners = Vec3::Zero(), all = Vec3::Zero();
  for (int i = 0; i < 8; ++i) corners += cp[i];
  for (const Vec3& q : cp) all += q;
  corners /= 8.0;
  all /= static_cast<double>(kControlVertices);
  // Volume centroid of the bounding volume (tetrahedra from the corner centroid).
  Vec3 vc = Vec3::Zero();
  double vol = 0;
  for (const Tri& t : tris) {
    const double v = det3(cp[t[0]] - corners, cp[t[1]] - corners, cp[t[2]] - corners);
    vol += v;
    vc += v * (corners + cp[t[0]] + cp[t[1]] + cp[t[2]]) / 4.0;
  }
  if (vol > 0) vc /= vol;
  for (const Vec3& c : {corners, vc, all}) {
    if (in_kernel(cp, tris, c)) {
      kernel = c;
      return true;
    }
  }
  Vec3 deep;
  if (deepest_kernel_point(cp, tris, deep) && in_kernel(cp, tris, deep)) {
    kernel = deep;
    return true;
  }
  return false;
}

void make_surface(const HexCell& cell, const SurfaceOptions& o, SurfaceWorkspace& w, Surface& out) {
  validate(o);
  const SurfaceTopology& topo = surface_topology(o.depth);
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
  {
    // Cheap orientation check (the exact twisted test is check_cell's).
    const std::vector<Tri>& tris = topo.levels[0].triangles;
    Vec3 lo = cp[0], hi = cp[0];
    double six_v = 0;
    for (const Vec3& q : cp) {
      if (!q.allFinite()) throw InvalidCell("cell has a non-finite corner coordinate");
      lo = lo.cwiseMin(q);
      hi = hi.cwiseMax(q);
    }
    for (const Tri& t : tris) six_v += det3(cp[t[0]] - cp[0], cp[t[1]] - cp[0], cp[t[2]] - cp[0]);
    const double diag = (hi - lo).norm();
    if (!(std::abs(six_v / 6) >= 1e-9 * diag * diag * diag) || diag == 0) {
      throw InvalidCell("degenerate cell: bounding volume " + std::to_string(six_v / 6) +
                        " is near zero");
    }
    if (six_v < 0) {
      throw InvalidCell("inverted cell: negative orientation (bounding volume " +
                        std::to_string(six_v / 6) + "); corners must follow VTK hexahedron order");
    }
  }
  const int nv = vertex_count(o.depth), nt = triangle_count(o.depth);
  out.depth = o.depth;
  out.positions.resize(nv);
  out.stats = {};
  w.proposed.resize(nv);
  w.candidate.resize(nv);
  w.normals.resize(nv);
  w.face_normals.resize(nt);
  w.scale.resize(nv);
  w.relative.resize(nv);
  w.bad.assign(nv, 0);
  w.kedge.resize(topo.finest().edges.size());
  w.todo.resize(nv);
  w.changed.resize(nv);
  compute_roles(cp, o, topo, w.fixed);

  std::copy(cp.begin(), cp.end(), out.positions.begin());
  Vec3 kernel;
  if (!find_kernel_point(cp, kernel)) {
    // Not star-shaped: no guarantee can be built; give the unfaired control surface and say so.
    out.status = SurfaceStatus::must_break;
    out.kernel_point = cp[0];
    for (int l = 0; l < o.depth; ++l) split_positions(topo.levels[l], out.positions);
    return;
  }
  out.status = SurfaceStatus::ok;
  out.kernel_point = kernel;
  Frame frame;
  build_frame(cp, kernel, o.containment_margin, frame);

  const DepthPlan& plan = depth_plan(o.depth);
  const bool fair = o.fairing != FairingOperator::none;
  const bool finishing = fair && o.depth > 0 && o.finishing_pairs > 0;
  const int finest_passes = o.iterations_per_level + o.final_iterations;
  const bool merge_final = fair && o.depth > 0 && finest_passes > 0 && !finishing;
  for (int l = 1; l <= o.depth; ++l) {
    split_positions(topo.levels[l - 1], out.positions);
    if (!fair) continue;
    const bool finest = l == o.depth;
    const int passes = o.iterations_per_level + (finest ? o.final_iterations : 0);
    for (int it = 0; it < passes; ++it) {
      const bool last = finest && it == passes - 1;
      fair_pass(topo, plan, l, o.depth - l, finest, false, last && merge_final, 0.0, frame, o, w,
                out);
      if (o.observer) o.observer(l, it, out.positions);
    }
  }
  if (finishing) {
    for (int i = 0; i < 2 * o.finishing_pairs; ++i) {
      const bool last = i == 2 * o.finishing_pairs - 1;
      const double step = i % 2 == 0 ? o.finishing_lambda : o.finishing_mu;
      fair_pass(topo, plan, o.depth, 0, true, false, last, step, frame, o, w, out);
      if (o.observer) o.observer(o.depth, finest_passes + i, out.positions);
    }
  }
  // Final projection of every vertex into its cone with the margin, so that vertices left on
  // the control surface (hard ones, flat regions) end strictly inside. The last fairing pass
  // does it when there is one (so the observer sees the margin applied in that pass);
  // otherwise it is a pass of its own that moves nothing.
  if (!merge_final && !finishing) {
    fair_pass(topo, plan, o.depth, 0, true, true, false, 0.0, frame, o, w, out);
  }
}

Surface make_surface(const HexCell& cell, const SurfaceOptions& options) {
  SurfaceWorkspace w;
  Surface s;
  make_surface(cell, options, w, s);
  return s;
}

std::vector<Vec3> refined_control_positions(const HexCell& cell, int depth) {
  const SurfaceTopology& topo = surface_topology(depth);
  std::vector<Vec3> p(vertex_count(depth));
  control_positions(cell.corners, p.data());
  for (int l = 0; l < depth; ++l) split_positions(topo.levels[l], p);
  return p;
}

std::vector<std::uint8_t> vertex_roles(const HexCell& cell, const SurfaceOptions& options) {
  validate(options);
  const SurfaceTopology& topo = surface_topology(options.depth);
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
  std::vector<std::uint8_t> roles;
  compute_roles(cp, options, topo, roles);
  return roles;
}

}  // namespace bubbles::geometry
