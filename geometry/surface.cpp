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

// acos to 2e-8 radians (Abramowitz & Stegun 4.4.46); an even function of the symmetric input,
// so symmetric cells stay symmetric. Written without branches (nearly parallel normals put
// x at 1 +- rounding, which a branch would mispredict); for x already in [-1, 1], 1 - |x| >= 0.
inline double fast_acos(double x) {
  const double a = std::fabs(x);
  double r = -0.0012624911;
  r = r * a + 0.0066700901;
  r = r * a - 0.0170881256;
  r = r * a + 0.0308918810;
  r = r * a - 0.0501743046;
  r = r * a + 0.0889789874;
  r = r * a - 0.2145988016;
  r = r * a + 1.5707963050;
  r *= std::sqrt(1.0 - a);
  return x < 0 ? M_PI - r : r;
}

// min(max(x, -1), 1): std::clamp's value, as selects rather than branches.
inline double clamp_unit(double x) {
  const double lo = x < -1.0 ? -1.0 : x;
  return lo > 1.0 ? 1.0 : lo;
}

// k = acos(clamp(x, -1, 1)) / pi for x[0..n), in place. With SSE2 two at a time (the same
// operations per lane, so the same bits): compilers keep branches in the scalar form, and
// nearly parallel normals put x at 1 +- rounding, where branches mispredict.
void curvatures_from_dots(double* x, int n) {
  int i = 0;
#if defined(__SSE2__)
  const __m128d one = _mm_set1_pd(1.0), minus_one = _mm_set1_pd(-1.0), zero = _mm_setzero_pd();
  const __m128d abs_mask = _mm_castsi128_pd(_mm_set1_epi64x(0x7fffffffffffffff));
  for (; i + 2 <= n; i += 2) {
    // max/min with the constant first keep a NaN, as clamp_unit does.
    const __m128d c = _mm_min_pd(one, _mm_max_pd(minus_one, _mm_loadu_pd(x + i)));
    const __m128d a = _mm_and_pd(c, abs_mask);
    __m128d r = _mm_set1_pd(-0.0012624911);
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0066700901));
    r = _mm_sub_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0170881256));
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0308918810));
    r = _mm_sub_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0501743046));
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.0889789874));
    r = _mm_sub_pd(_mm_mul_pd(r, a), _mm_set1_pd(0.2145988016));
    r = _mm_add_pd(_mm_mul_pd(r, a), _mm_set1_pd(1.5707963050));
    r = _mm_mul_pd(r, _mm_sqrt_pd(_mm_sub_pd(one, a)));
    const __m128d neg = _mm_cmplt_pd(c, zero);
    r = _mm_or_pd(_mm_and_pd(neg, _mm_sub_pd(_mm_set1_pd(M_PI), r)), _mm_andnot_pd(neg, r));
    _mm_storeu_pd(x + i, _mm_mul_pd(r, _mm_set1_pd(M_1_PI)));
  }
#endif
  for (; i < n; ++i) x[i] = fast_acos(clamp_unit(x[i])) * M_1_PI;
}

// Cone of each control element seen from the kernel point: the containment frame.
struct Frame {
  const TopologyLevel* l0;  // the control mesh, looked up once per bubble
  Vec3 c;
  std::array<Vec3, kControlVertices> d;  // control vertex - c
  std::array<double, kControlVertices> inv_len2;
  std::array<std::array<double, 3>, kControlEdges> edge_ginv;  // inverse Gram of (A, B)
  std::array<Eigen::Matrix3d, kControlTriangles> tri_inv;      // inverse of [A B C]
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
  f.l0 = &l0;
  f.c = c;
  f.margin = margin;
  // Rounding in a determinant of vectors no longer than the cell's extent stays far below this.
  double ext = 0;
  for (const Vec3& q : cp) ext = std::max(ext, max_abs(q - c));
  f.det_floor = 1e-13 * ext * ext * ext;
  for (int v = 0; v < kControlVertices; ++v) {
    f.d[v] = cp[v] - c;
    f.inv_len2[v] = 1.0 / f.d[v].squaredNorm();
  }
  for (int e = 0; e < kControlEdges; ++e) {
    const Vec3& A = f.d[l0.edges[e][0]];
    const Vec3& B = f.d[l0.edges[e][1]];
    const double g00 = A.dot(A), g01 = A.dot(B), g11 = B.dot(B);
    const double inv = 1.0 / (g00 * g11 - g01 * g01);
    f.edge_ginv[e] = {g11 * inv, -g01 * inv, g00 * inv};
  }
  for (int t = 0; t < kControlTriangles; ++t) {
    Eigen::Matrix3d m;
    m.col(0) = f.d[l0.triangles[t][0]];
    m.col(1) = f.d[l0.triangles[t][1]];
    m.col(2) = f.d[l0.triangles[t][2]];
    f.tri_inv[t] = m.inverse();
  }
}

// Clamps cone coordinates to the cone and keeps their sum at most 1 - margin (the outer face).
template <int N>
inline void clamp_coords(double* s, double margin) {
  double sum = 0;
  for (int i = 0; i < N; ++i) {
    s[i] = std::max(0.0, s[i]);
    sum += s[i];
  }
  const double cap = 1.0 - margin;
  if (sum > cap) {
    const double k = cap / sum;
    for (int i = 0; i < N; ++i) s[i] *= k;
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
  if (!(o.containment_margin >= 0 && o.containment_margin <= 0.1)) {
    throw InvalidInput("containment_margin " + std::to_string(o.containment_margin) +
                       " must lie in [0, 0.1]");
  }
}

// Per-depth facts the passes look up for every vertex, built once per depth: the vertices of
// each level grouped by the kind of their home cone, so that projection runs without a switch.
struct LevelPlan {
  std::array<std::vector<int>, 3> by_home;  // indexed by HomeKind
  // Edges at each vertex in increasing edge index (the order a scatter over the edge list
  // would add them in), with the vertex at their other end.
  std::vector<int> edge_offsets, vertex_edges, edge_other;
};
struct DepthPlan {
  std::vector<LevelPlan> levels;
};

const DepthPlan& depth_plan(int depth) {
  static std::array<std::once_flag, kMaxDepth + 1> once;
  static std::array<DepthPlan, kMaxDepth + 1> plans;
  std::call_once(once[depth], [depth] {
    const SurfaceTopology& topo = surface_topology(depth);
    DepthPlan& plan = plans[depth];
    plan.levels.resize(depth + 1);
    for (int l = 0; l <= depth; ++l) {
      const TopologyLevel& L = topo.levels[l];
      LevelPlan& lp = plan.levels[l];
      for (int v = 0; v < L.n_vertices; ++v) {
        lp.by_home[static_cast<int>(topo.vertices[v].home_kind)].push_back(v);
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

// A point of the vertex's home cone near q: q's cone coordinates, clamped. One function per kind
// of home (vertex, edge, triangle), so that each pass projects a list of vertices of one kind.
inline Vec3 project_vertex(const Frame& f, int home, const Vec3& q) {
  const Vec3 w = q - f.c;
  double r = w.dot(f.d[home]) * f.inv_len2[home];
  clamp_coords<1>(&r, f.margin);
  return f.c + r * f.d[home];
}

inline Vec3 project_edge(const Frame& f, int home, const Vec3& q) {
  const Vec3 w = q - f.c;
  const Vec3& A = f.d[f.l0->edges[home][0]];
  const Vec3& B = f.d[f.l0->edges[home][1]];
  const auto& g = f.edge_ginv[home];
  const double wa = w.dot(A), wb = w.dot(B);
  double s[2] = {g[0] * wa + g[1] * wb, g[1] * wa + g[2] * wb};
  clamp_coords<2>(s, f.margin);
  return f.c + s[0] * A + s[1] * B;
}

inline Vec3 project_triangle(const Frame& f, int home, const Vec3& q) {
  const Vec3 w = q - f.c;
  const Vec3 st = f.tri_inv[home] * w;
  double s[3] = {st.x(), st.y(), st.z()};
  clamp_coords<3>(s, f.margin);
  const Tri& t = f.l0->triangles[home];
  return f.c + s[0] * f.d[t[0]] + s[1] * f.d[t[1]] + s[2] * f.d[t[2]];
}

// One Jacobi pass over level `level`: proposals from the operator, projection into each vertex's
// cone, then the orientation guard. `d` is the paper's depth in gamma (levels still to come).
// The loops work on raw pointers (the vectors are sized once per bubble) so that the compiler
// keeps them in registers; the arithmetic of every vertex and triangle is unchanged.
void fair_pass(const SurfaceTopology& topo, const DepthPlan& plan, int level, int d, bool finest,
               bool move_nothing, const Frame& f, const SurfaceOptions& o, SurfaceWorkspace& w,
               Surface& out) {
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
  const Tri* __restrict tris = L.triangles.data();
  const std::array<int, 2>* __restrict edges = L.edges.data();
  const int* __restrict ring_off = L.ring_offsets.data();
  const bool cw = o.fairing == FairingOperator::curvature_weighted;
  // Hard vertices never move; hibernate ones wait for the finest level.
  const std::uint8_t frozen_mask = move_nothing ? 0 : finest ? kHard : (kHard | kHibernate);

  if (move_nothing) {
    for (int v = 0; v < n; ++v) proposed[v] = p[v];
  } else if (cw) {
    // Written on plain doubles, with the exact operation order of the Eigen expressions they
    // replace (Vec3 dot and norm sum (x + y) + z): the curvature k = acos(N_a . N_b) / pi is
    // ill-conditioned for nearly parallel normals, so any change of rounding here would move
    // vertices by far more than the rounding itself.
    double* __restrict fn = w.face_normals.data()->data();
    double* __restrict nrm = w.normals.data()->data();
    double* __restrict ksum = w.ksum.data();
    double* __restrict kp = w.kp.data()->data();
    const double* __restrict pp = p->data();
    const int* __restrict face_off = L.face_offsets.data();
    const int* __restrict vfaces = L.vertex_faces.data();
    for (int t = 0; t < nt; ++t) {
      const double* a = pp + 3 * tris[t][0];
      const double* b = pp + 3 * tris[t][1];
      const double* c = pp + 3 * tris[t][2];
      const double u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
      const double v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
      fn[3 * t] = u1 * v2 - u2 * v1;
      fn[3 * t + 1] = u2 * v0 - u0 * v2;
      fn[3 * t + 2] = u0 * v1 - u1 * v0;
    }
    for (int v = 0; v < n; ++v) {
      double x = 0, y = 0, z = 0;
      for (int k = face_off[v]; k < face_off[v + 1]; ++k) {
        const double* q = fn + 3 * vfaces[k];
        x += q[0];
        y += q[1];
        z += q[2];
      }
      const double len = std::sqrt((x * x + y * y) + z * z);
      if (len > 0) {
        x /= len;
        y /= len;
        z /= len;
      } else {
        x = y = z = 0;
      }
      nrm[3 * v] = x;
      nrm[3 * v + 1] = y;
      nrm[3 * v + 2] = z;
    }
    // k_i is symmetric in the edge (v, u): evaluate it once per edge. Each vertex then gathers
    // its edges in edge order, which sums exactly as a scatter over the edge list would, without
    // the chains of stores and reloads a scatter makes at vertices shared by consecutive edges.
    double* __restrict kedge = w.kedge.data();
    for (int e = 0; e < ne; ++e) {
      const double* na = nrm + 3 * edges[e][0];
      const double* nb = nrm + 3 * edges[e][1];
      kedge[e] = (na[0] * nb[0] + na[1] * nb[1]) + na[2] * nb[2];
    }
    curvatures_from_dots(kedge, ne);
    const int* __restrict edge_off = lp.edge_offsets.data();
    const int* __restrict vedges = lp.vertex_edges.data();
    const int* __restrict other = lp.edge_other.data();
    for (int v = 0; v < n; ++v) {
      double ks = 0, x = 0, y = 0, z = 0;
      for (int i = edge_off[v]; i < edge_off[v + 1]; ++i) {
        const double k = kedge[vedges[i]];
        const double* q = pp + 3 * other[i];
        ks += k;
        x += k * q[0];
        y += k * q[1];
        z += k * q[2];
      }
      ksum[v] = ks;
      kp[3 * v] = x;
      kp[3 * v + 1] = y;
      kp[3 * v + 2] = z;
    }
    const double gamma_d = static_cast<double>(d);
    for (int v = 0; v < n; ++v) {
      proposed[v] = p[v];
      if (role[v] & frozen_mask) continue;
      ++out.stats.moves;
      // All k_i zero (a flat umbrella): eq. 3 is 0/0 and the vertex must not move.
      const double ks = ksum[v];
      if (!(ks > 1e-300)) continue;
      const double* q = pp + 3 * v;
      const double cx = kp[3 * v] / ks - q[0], cy = kp[3 * v + 1] / ks - q[1],
                   cz = kp[3 * v + 2] / ks - q[2];
      const double clen = std::sqrt((cx * cx + cy * cy) + cz * cz);
      if (!(clen > 0)) continue;
      // alpha * beta = |N . C^|: see docs/fairing.md (N inward, alpha = -1 where the weighted
      // centroid lies outside).
      const double* nv = nrm + 3 * v;
      const double ab = std::abs((nv[0] * cx + nv[1] * cy) + nv[2] * cz) / clen;
      const double kbar = ks / (ring_off[v + 1] - ring_off[v]);
      const double gamma = (kbar + gamma_d) / (1.0 + gamma_d);
      const double step = ab * gamma;
      proposed[v] = Vec3(q[0] + step * cx, q[1] + step * cy, q[2] + step * cz);
    }
  } else {
    const int* __restrict ring = L.ring.data();
    for (int v = 0; v < n; ++v) {
      proposed[v] = p[v];
      if (role[v] & frozen_mask) continue;
      ++out.stats.moves;
      if (o.fairing != FairingOperator::umbrella) continue;
      const int b = ring_off[v], e = ring_off[v + 1];
      Vec3 mean = Vec3::Zero();
      for (int k = b; k < e; ++k) mean += p[ring[k]];
      proposed[v] = p[v] + o.lambda * (mean / (e - b) - p[v]);
    }
  }

  // Projection, by kind of home cone. `proposed` holds the operator's target on entry.
  int shortened = 0;
  const auto project_all = [&](const std::vector<int>& list, auto&& proj) {
    for (const int v : list) {
      const int home = topo.vertices[v].home;
      const Vec3& target = proposed[v];
      if (role[v] & frozen_mask) {
        cand[v] = p[v];
        continue;
      }
      const Vec3 q = proj(f, home, target);
      // Shortened: the cone clipped a real part of the move (not just rounding off its plane).
      if (!move_nothing &&
          (q - target).squaredNorm() > 1e-12 * (target - p[v]).squaredNorm() + 1e-300) {
        ++shortened;
      }
      cand[v] = q;
    }
  };
  project_all(lp.by_home[static_cast<int>(HomeKind::vertex)], project_vertex);
  project_all(lp.by_home[static_cast<int>(HomeKind::edge)], project_edge);
  project_all(lp.by_home[static_cast<int>(HomeKind::triangle)], project_triangle);
  out.stats.moves_shortened += shortened;
  for (int v = 0; v < n; ++v) {
    proposed[v] = cand[v];
    scale[v] = 1.0;
    rel[v] = cand[v] - f.c;
  }

  // Orientation guard: every triangle must keep facing away from the kernel point, which makes
  // the surface a radial graph around it and so free of self-intersection. A triangle can only
  // change its verdict when one of its vertices changed, so after the first full round only
  // the triangles around the vertices just shortened are checked again.
  int* __restrict todo = w.todo.data();
  int n_todo = 0;
  const auto check = [&](int t) {
    const Tri& tri = tris[t];
    const double* a = rel[tri[0]].data();
    const double* b = rel[tri[1]].data();
    const double* c = rel[tri[2]].data();
    // det3(a, b, c) = a . (b x c), in Eigen's order.
    const double det = (a[0] * (b[1] * c[2] - b[2] * c[1]) + a[1] * (b[2] * c[0] - b[0] * c[2])) +
                       a[2] * (b[0] * c[1] - b[1] * c[0]);
    if (!(det > f.det_floor)) {
      for (int k = 0; k < 3; ++k) {
        const int v = tri[k];
        if (!bad[v] && scale[v] > 0 && cand[v] != p[v]) {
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
  std::copy(cand, cand + n, p);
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
  w.ksum.resize(nv);
  w.kp.resize(nv);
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
  for (int l = 1; l <= o.depth; ++l) {
    split_positions(topo.levels[l - 1], out.positions);
    if (!fair) continue;
    const bool finest = l == o.depth;
    const int passes = o.iterations_per_level + (finest ? o.final_iterations : 0);
    for (int it = 0; it < passes; ++it) {
      fair_pass(topo, plan, l, o.depth - l, finest, false, frame, o, w, out);
      if (o.observer) o.observer(l, it, out.positions);
    }
  }
  // Final pass that moves nothing but projects every vertex into its cone with the margin, so
  // that vertices left on the control surface end strictly inside.
  fair_pass(topo, plan, o.depth, 0, true, true, frame, o, w, out);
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
