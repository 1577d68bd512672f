// The radial smoothing of make_surface (geometry/fairing_pass.h; docs/fairing.md, "Radial
// smoothing"): after the schedule and the finishing, every vertex keeps its direction from the
// kernel point and only its distance changes, chosen to lower the angles between the normals of
// neighbouring triangles. The descent evaluates the energy about 60 times a bubble, which made it
// most of make_surface's time: the loops below are the cheap form of it (docs/fairing.md, "Cost").
#include <Eigen/Sparse>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// AVX2 kernels compiled for that target alone and chosen at run time (radial_kernels_avx2).
#define BUBBLES_RADIAL_AVX2 1
#include <immintrin.h>
#endif

#include "geometry/fairing_pass.h"

namespace bubbles::geometry::internal {
namespace {

// Momentum and step control of the descent, and the smallest radius a vertex may take as a
// fraction of its cone's outer face (a bubble that keeps a fifth of its cell's size along every
// ray cannot collapse through the kernel point).
constexpr double kMomentum = 0.8;
constexpr double kFirstStep = 0.1;
constexpr double kStepGrowth = 1.3;
constexpr double kMinRadius = 0.2;

// The descent's state as structures of arrays (one array per coordinate, so that the loops over
// triangles and edges read contiguous data and the index tables of DepthPlan), viewed in the
// workspace's scratch buffers: a std::vector<Vec3> of m entries holds 3 m doubles.
//
// Every vertex is c + r_i u_i with u_i fixed, so the area vector of a triangle (i0, i1, i2),
// (p1 - p0) x (p2 - p0), is r1 r2 W0 + r2 r0 W1 + r0 r1 W2 with W0 = u1 x u2, W1 = u2 x u0,
// W2 = u0 x u1: computed once a bubble, they leave three radii to gather per triangle instead of
// nine coordinates, and the derivative by r0 is exactly r2 W1 + r1 W2.
struct State {
  int n, nt, ne;
  double cos_floor;
  const double* __restrict push;   // volume_weight / radius_max of each vertex (w.gradient)
  const double* __restrict wx[3];  // W_k of each triangle, by coordinate (w.proposed)
  const double* __restrict wy[3];
  const double* __restrict wz[3];
  // Per triangle t, nrm[4 t .. 4 t + 3]: its unit normal and 1 / |area vector| (w.face_normals).
  // Together rather than by coordinate: the edges and the slope read them at their neighbours'
  // indices, one 32-byte block a triangle instead of four cache lines.
  double* __restrict nrm;
  double* __restrict de;      // dE / dcos of each edge, 0 at or below the threshold (w.kedge)
  double* __restrict corner;  // each corner's part of dE / dr of its vertex (w.tri_grad)
  const int* __restrict tri;  // DepthPlan::tri_corner
  const int* __restrict side_edge;
  const int* __restrict side_nbr;
  const std::array<int, 2>* __restrict edge_tris;
  const int* __restrict vertex_corners;  // corner_stride slots a vertex
  int corner_stride;
  bool avx2;  // run the AVX2 kernels
};

inline double* soa(std::vector<Vec3>& b) {
  return b.data()->data();
}

// The energy and its slope, one triangle, edge or corner at a time (the portable code, and the
// tails of the AVX2 code, which does the same operations in the same order four at a time, so
// that both give the same bits; docs/fairing.md, "Cost"). Callers copy the State into a local
// first, so that its pointers stay in registers across the stores.

// The unit normal and inverse area-vector length of triangle t at the radii r.
inline void triangle_normal(const State& s, const double* __restrict r, int t) {
  const int nt = s.nt;
  const double r0 = r[s.tri[t]], r1 = r[s.tri[nt + t]], r2 = r[s.tri[2 * nt + t]];
  const double a = r1 * r2, b = r2 * r0, d = r0 * r1;
  const double cx = (a * s.wx[0][t] + b * s.wx[1][t]) + d * s.wx[2][t];
  const double cy = (a * s.wy[0][t] + b * s.wy[1][t]) + d * s.wy[2][t];
  const double cz = (a * s.wz[0][t] + b * s.wz[1][t]) + d * s.wz[2][t];
  const double len = std::sqrt((cx * cx + cy * cy) + cz * cz);
  const double inv = len > 0 ? 1.0 / len : 0.0;
  double* n = s.nrm + 4 * t;
  n[0] = cx * inv;
  n[1] = cy * inv;
  n[2] = cz * inv;
  n[3] = inv;
}

// Edge k: keeps dE / dcos and returns its energy, max(0, cos(theta0) - cos(theta))^2 (edges below
// the threshold cost nothing).
inline double edge_energy(const State& s, int k) {
  const int f = s.edge_tris[k][0], h = s.edge_tris[k][1];
  const double* a = s.nrm + 4 * f;
  const double* b = s.nrm + 4 * h;
  const double cs = (a[0] * b[0] + a[1] * b[1]) + a[2] * b[2];
  const double y = s.cos_floor - cs;
  const double x = y > 0 ? y : 0.0;  // as SSE2's and AVX2's max(y, 0), for NaN too
  s.de[k] = -2 * x;
  return x * x;
}

// Triangle t's parts of dE / dr of its three vertices: the gradient g of E by its area vector
// (dE / dcos through the unit normals of its three sides), dotted with d(area vector) / dr.
inline void triangle_corners(const State& s, const double* __restrict r, int t) {
  const int nt = s.nt;
  const double* m = s.nrm + 4 * t;
  const double mx = m[0], my = m[1], mz = m[2], ia = m[3];
  double gx = 0, gy = 0, gz = 0;
  for (int k = 0; k < 3; ++k) {
    const int h = s.side_nbr[k * nt + t];
    const double d = s.de[s.side_edge[k * nt + t]] * ia;
    const double* q = s.nrm + 4 * h;
    const double hx = q[0], hy = q[1], hz = q[2];
    const double cs = (mx * hx + my * hy) + mz * hz;
    gx = gx + d * (hx - cs * mx);
    gy = gy + d * (hy - cs * my);
    gz = gz + d * (hz - cs * mz);
  }
  const double s0 = (gx * s.wx[0][t] + gy * s.wy[0][t]) + gz * s.wz[0][t];
  const double s1 = (gx * s.wx[1][t] + gy * s.wy[1][t]) + gz * s.wz[1][t];
  const double s2 = (gx * s.wx[2][t] + gy * s.wy[2][t]) + gz * s.wz[2][t];
  const double r0 = r[s.tri[t]], r1 = r[s.tri[nt + t]], r2 = r[s.tri[2 * nt + t]];
  s.corner[t] = r2 * s1 + r1 * s2;
  s.corner[nt + t] = r0 * s2 + r2 * s0;
  s.corner[2 * nt + t] = r1 * s0 + r0 * s1;
}

// The outward push's part of the energy, -sum(push * r), in four interleaved partial sums.
// Named accumulators rather than an array indexed by v & 3, which the compiler kept in memory.
inline double push_energy(const State& s, const double* __restrict r) {
  double v0 = 0, v1 = 0, v2 = 0, v3 = 0;
  int v = 0;
  for (; v + 4 <= s.n; v += 4) {
    v0 += s.push[v] * r[v];
    v1 += s.push[v + 1] * r[v + 1];
    v2 += s.push[v + 2] * r[v + 2];
    v3 += s.push[v + 3] * r[v + 3];
  }
  double vol[4] = {v0, v1, v2, v3};
  for (; v < s.n; ++v) vol[v & 3] += s.push[v] * r[v];
  return -((vol[0] + vol[1]) + (vol[2] + vol[3]));
}

// dE / dr of every vertex from the corners: a fixed number of slots a vertex (the padding
// slots read a zero), so the loop has no exit to mispredict; unrolled for the usual stride 8
// (the valence of a face centre, the largest at every depth).
template <int kStride>
inline void vertex_slopes_fixed(const State& s, double* __restrict out) {
  for (int v = 0; v < s.n; ++v) {
    const int* slots = s.vertex_corners + v * kStride;
    double sum = 0;
    for (int i = 0; i < kStride; ++i) sum += s.corner[slots[i]];
    out[v] = sum - s.push[v];
  }
}

inline void vertex_slopes(const State& s, double* __restrict out) {
  if (s.corner_stride == 8) return vertex_slopes_fixed<8>(s, out);
  const int stride = s.corner_stride;
  for (int v = 0; v < s.n; ++v) {
    const int* slots = s.vertex_corners + v * stride;
    double sum = 0;
    for (int i = 0; i < stride; ++i) sum += s.corner[slots[i]];
    out[v] = sum - s.push[v];
  }
}

inline double sum4(const double* e) {
  return (e[0] + e[1]) + (e[2] + e[3]);
}

// The energy at the radii r (unit triangle normals, inverse area-vector lengths and dE / dcos
// of each edge kept for slope()). The edge sum runs in four interleaved partial sums, lane
// k & 3 for edge k. About half the edges are above the threshold, in no order, so the clamp
// must not be a branch: SSE2's max.
double energy_portable(const State& state, const double* __restrict r) {
  const State s = state;
  for (int t = 0; t < s.nt; ++t) triangle_normal(s, r, t);
  double e[4] = {0, 0, 0, 0};
  int k = 0;
#if defined(__SSE2__)
  const __m128d floor2 = _mm_set1_pd(s.cos_floor), zero = _mm_setzero_pd();
  const __m128d minus_two = _mm_set1_pd(-2.0);
  __m128d acc[2] = {zero, zero};
  for (; k + 4 <= s.ne; k += 4) {
    for (int j = 0; j < 2; ++j) {
      const int f0 = s.edge_tris[k + 2 * j][0], h0 = s.edge_tris[k + 2 * j][1];
      const int f1 = s.edge_tris[k + 2 * j + 1][0], h1 = s.edge_tris[k + 2 * j + 1][1];
      const double *a0 = s.nrm + 4 * f0, *a1 = s.nrm + 4 * f1;
      const double *b0 = s.nrm + 4 * h0, *b1 = s.nrm + 4 * h1;
      const __m128d cs =
          _mm_add_pd(_mm_add_pd(_mm_mul_pd(_mm_set_pd(a1[0], a0[0]), _mm_set_pd(b1[0], b0[0])),
                                _mm_mul_pd(_mm_set_pd(a1[1], a0[1]), _mm_set_pd(b1[1], b0[1]))),
                     _mm_mul_pd(_mm_set_pd(a1[2], a0[2]), _mm_set_pd(b1[2], b0[2])));
      const __m128d x = _mm_max_pd(_mm_sub_pd(floor2, cs), zero);
      _mm_storeu_pd(s.de + k + 2 * j, _mm_mul_pd(minus_two, x));
      acc[j] = _mm_add_pd(acc[j], _mm_mul_pd(x, x));
    }
  }
  _mm_storeu_pd(e, acc[0]);
  _mm_storeu_pd(e + 2, acc[1]);
#endif
  for (; k < s.ne; ++k) e[k & 3] += edge_energy(s, k);
  return sum4(e) + push_energy(s, r);
}

void slope_portable(const State& state, const double* __restrict r, double* __restrict out) {
  const State s = state;
  for (int t = 0; t < s.nt; ++t) triangle_corners(s, r, t);
  vertex_slopes(s, out);
}

#if defined(BUBBLES_RADIAL_AVX2)
// The same four triangles or edges at a time with AVX2 (gathers), chosen at run time
// (radial_kernels_avx2). No FMA: a fused multiply-add rounds once where the portable code rounds
// twice, and the bubbles would then depend on the processor.
#define BUBBLES_AVX2 __attribute__((target("avx2"), always_inline)) inline
// base[p[0..3]]. Loaded one by one: the processor's gather instruction was slower here.
BUBBLES_AVX2 __m256d gather4(const double* base, const int* p) {
  return _mm256_set_pd(base[p[3]], base[p[2]], base[p[1]], base[p[0]]);
}
// The 4 x 4 transpose of rows r[0..3] (in place): four triangles' (x, y, z, 1 / |area|) to
// four vectors of x, y, z and 1 / |area|, and back.
BUBBLES_AVX2 void transpose4(__m256d* r) {
  const __m256d t0 = _mm256_unpacklo_pd(r[0], r[1]), t1 = _mm256_unpackhi_pd(r[0], r[1]);
  const __m256d t2 = _mm256_unpacklo_pd(r[2], r[3]), t3 = _mm256_unpackhi_pd(r[2], r[3]);
  r[0] = _mm256_permute2f128_pd(t0, t2, 0x20);
  r[1] = _mm256_permute2f128_pd(t1, t3, 0x20);
  r[2] = _mm256_permute2f128_pd(t0, t2, 0x31);
  r[3] = _mm256_permute2f128_pd(t1, t3, 0x31);
}
// The normals and inverse lengths of triangles p[0..3], by coordinate, into v[0..3].
BUBBLES_AVX2 void load_normals(const double* nrm, const int* p, __m256d* v) {
  for (int i = 0; i < 4; ++i) v[i] = _mm256_loadu_pd(nrm + 4 * p[i]);
  transpose4(v);
}
// (a w0 + b w1) + d w2 of four consecutive entries, as the portable code sums it.
BUBBLES_AVX2 __m256d combine(__m256d a, __m256d b, __m256d d, const double* w0, const double* w1,
                             const double* w2) {
  return _mm256_add_pd(
      _mm256_add_pd(_mm256_mul_pd(a, _mm256_loadu_pd(w0)), _mm256_mul_pd(b, _mm256_loadu_pd(w1))),
      _mm256_mul_pd(d, _mm256_loadu_pd(w2)));
}

__attribute__((target("avx2"))) double energy_avx2(const State& state, const double* __restrict r) {
  const State s = state;
  const int nt = s.nt;
  const __m256d zero = _mm256_setzero_pd(), one = _mm256_set1_pd(1.0);
  int t = 0;
  for (; t + 4 <= nt; t += 4) {
    const __m256d r0 = gather4(r, s.tri + t);
    const __m256d r1 = gather4(r, s.tri + nt + t);
    const __m256d r2 = gather4(r, s.tri + 2 * nt + t);
    const __m256d a = _mm256_mul_pd(r1, r2), b = _mm256_mul_pd(r2, r0), d = _mm256_mul_pd(r0, r1);
    const __m256d cx = combine(a, b, d, s.wx[0] + t, s.wx[1] + t, s.wx[2] + t);
    const __m256d cy = combine(a, b, d, s.wy[0] + t, s.wy[1] + t, s.wy[2] + t);
    const __m256d cz = combine(a, b, d, s.wz[0] + t, s.wz[1] + t, s.wz[2] + t);
    const __m256d len = _mm256_sqrt_pd(_mm256_add_pd(
        _mm256_add_pd(_mm256_mul_pd(cx, cx), _mm256_mul_pd(cy, cy)), _mm256_mul_pd(cz, cz)));
    const __m256d inv =
        _mm256_and_pd(_mm256_cmp_pd(len, zero, _CMP_GT_OQ), _mm256_div_pd(one, len));
    __m256d rows[4] = {_mm256_mul_pd(cx, inv), _mm256_mul_pd(cy, inv), _mm256_mul_pd(cz, inv), inv};
    transpose4(rows);
    for (int i = 0; i < 4; ++i) _mm256_storeu_pd(s.nrm + 4 * (t + i), rows[i]);
  }
  for (; t < nt; ++t) triangle_normal(s, r, t);
  const __m256d floor4 = _mm256_set1_pd(s.cos_floor), minus_two = _mm256_set1_pd(-2.0);
  __m256d acc = zero;
  int k = 0;
  for (; k + 4 <= s.ne; k += 4) {
    const int f[4] = {s.edge_tris[k][0], s.edge_tris[k + 1][0], s.edge_tris[k + 2][0],
                      s.edge_tris[k + 3][0]};
    const int h[4] = {s.edge_tris[k][1], s.edge_tris[k + 1][1], s.edge_tris[k + 2][1],
                      s.edge_tris[k + 3][1]};
    __m256d a[4], b[4];
    load_normals(s.nrm, f, a);
    load_normals(s.nrm, h, b);
    const __m256d cs =
        _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(a[0], b[0]), _mm256_mul_pd(a[1], b[1])),
                      _mm256_mul_pd(a[2], b[2]));
    const __m256d x = _mm256_max_pd(_mm256_sub_pd(floor4, cs), zero);
    _mm256_storeu_pd(s.de + k, _mm256_mul_pd(minus_two, x));
    acc = _mm256_add_pd(acc, _mm256_mul_pd(x, x));
  }
  double e[4];
  _mm256_storeu_pd(e, acc);
  for (; k < s.ne; ++k) e[k & 3] += edge_energy(s, k);
  return sum4(e) + push_energy(s, r);
}

__attribute__((target("avx2"))) void slope_avx2(const State& state, const double* __restrict r,
                                                double* __restrict out) {
  const State s = state;
  const int nt = s.nt;
  int t = 0;
  for (; t + 4 <= nt; t += 4) {
    __m256d m[4];
    for (int i = 0; i < 4; ++i) m[i] = _mm256_loadu_pd(s.nrm + 4 * (t + i));
    transpose4(m);
    const __m256d mx = m[0], my = m[1], mz = m[2], ia = m[3];
    __m256d gx = _mm256_setzero_pd(), gy = gx, gz = gx;
    for (int k = 0; k < 3; ++k) {
      const int* h = s.side_nbr + k * nt + t;
      const __m256d d = _mm256_mul_pd(gather4(s.de, s.side_edge + k * nt + t), ia);
      __m256d q[4];
      load_normals(s.nrm, h, q);
      const __m256d hx = q[0], hy = q[1], hz = q[2];
      const __m256d cs = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(mx, hx), _mm256_mul_pd(my, hy)),
                                       _mm256_mul_pd(mz, hz));
      gx = _mm256_add_pd(gx, _mm256_mul_pd(d, _mm256_sub_pd(hx, _mm256_mul_pd(cs, mx))));
      gy = _mm256_add_pd(gy, _mm256_mul_pd(d, _mm256_sub_pd(hy, _mm256_mul_pd(cs, my))));
      gz = _mm256_add_pd(gz, _mm256_mul_pd(d, _mm256_sub_pd(hz, _mm256_mul_pd(cs, mz))));
    }
    __m256d sk[3];
    for (int k = 0; k < 3; ++k) {
      sk[k] = _mm256_add_pd(_mm256_add_pd(_mm256_mul_pd(gx, _mm256_loadu_pd(s.wx[k] + t)),
                                          _mm256_mul_pd(gy, _mm256_loadu_pd(s.wy[k] + t))),
                            _mm256_mul_pd(gz, _mm256_loadu_pd(s.wz[k] + t)));
    }
    const __m256d s0 = sk[0], s1 = sk[1], s2 = sk[2];
    const __m256d r0 = gather4(r, s.tri + t);
    const __m256d r1 = gather4(r, s.tri + nt + t);
    const __m256d r2 = gather4(r, s.tri + 2 * nt + t);
    _mm256_storeu_pd(s.corner + t, _mm256_add_pd(_mm256_mul_pd(r2, s1), _mm256_mul_pd(r1, s2)));
    _mm256_storeu_pd(s.corner + nt + t,
                     _mm256_add_pd(_mm256_mul_pd(r0, s2), _mm256_mul_pd(r2, s0)));
    _mm256_storeu_pd(s.corner + 2 * nt + t,
                     _mm256_add_pd(_mm256_mul_pd(r1, s0), _mm256_mul_pd(r0, s1)));
  }
  for (; t < nt; ++t) triangle_corners(s, r, t);
  vertex_slopes(s, out);
}
#undef BUBBLES_AVX2
#endif

double energy(const State& s, const double* __restrict r) {
#if defined(BUBBLES_RADIAL_AVX2)
  if (s.avx2) return energy_avx2(s, r);
#endif
  return energy_portable(s, r);
}

void slope(const State& s, const double* __restrict r, double* __restrict out) {
#if defined(BUBBLES_RADIAL_AVX2)
  if (s.avx2) return slope_avx2(s, r, out);
#endif
  slope_portable(s, r, out);
}

// The orientation guard of the radial result: a triangle whose determinant about the kernel
// point is at or below `det_floor` gets its vertices' start radii back, until none is left.
// Scaling one vertex of a triangle toward c multiplies the determinant by a positive factor, so
// in exact arithmetic no triangle can fail; this catches what rounding might flip.
void guard(const State& s, const Vec3& c, const double* u, double det_floor, SurfaceWorkspace& w) {
  const int n = s.n;
  const auto at = [&](int v) -> Vec3 {
    return Vec3(c[0] + w.radius[v] * u[v], c[1] + w.radius[v] * u[n + v],
                c[2] + w.radius[v] * u[2 * n + v]) -
           c;
  };
  for (bool again = true; again;) {
    again = false;
    for (int t = 0; t < s.nt; ++t) {
      const int i[3] = {s.tri[t], s.tri[s.nt + t], s.tri[2 * s.nt + t]};
      const Vec3 a = at(i[0]), b = at(i[1]), d = at(i[2]);
      if (a.dot(b.cross(d)) > det_floor) continue;
      for (int v : i) {
        if (w.radius[v] != w.radius_start[v]) {
          w.radius[v] = w.radius_start[v];
          again = true;
        }
      }
    }
  }
}

// The dependent vertices' radii as a function of the others' (docs/fairing.md, "Collapsed hex
// edges"). In the normalised frame (Frame::normalising, A; a point c + r u of the cell's frame
// is at distance r |A u| along A u / |A u| there), 1 / r of each dependent vertex is the mean of
// 1 / r over its ring, each neighbour weighted by 1 / |u_a - u_b| of the normalised directions:
// a chain of vertices then interpolates 1 / r linearly in angle (1 / r is linear in the
// direction over a plane), so the rows across a strip a thousandth of a radian wide take the
// slope of their surroundings instead of a step, and along the strip 1 / r follows the
// vertices beside it. Then clamped into [kMinRadius, 1] r_max like every radial move. The
// descent moves the other vertices only and differentiates through the interpolation.
struct Slaved {
  int m = 0;                // dependent vertices
  std::vector<int> vertex;  // dependent vertex of each unknown
  std::vector<int> index;   // unknown of each vertex, -1 for the rest
  struct Link {
    int i, b;
    double w;
  };
  std::vector<Link> links;  // unknown i's part of free vertex b's 1 / r, weight w
  Eigen::VectorXd reg;      // the regularisation's part of the right-hand side
  Eigen::SparseLU<Eigen::SparseMatrix<double>> solver, transposed;  // the matrix and its transpose
  Eigen::VectorXd rhs, rho, g;                                      // scratch

  // Sets the system up from the directions u (cell frame) and the start radii; false when it
  // cannot be solved.
  bool build(const TopologyLevel& L, const std::vector<std::uint8_t>& dependent, const double* u,
             const double* radius, const Eigen::Matrix3d& normalising) {
    const int n = L.n_vertices;
    index.assign(n, -1);
    vertex.clear();
    for (int v = 0; v < n; ++v) {
      if (dependent[v]) {
        index[v] = static_cast<int>(vertex.size());
        vertex.push_back(v);
      }
    }
    m = static_cast<int>(vertex.size());
    if (m == 0) return false;
    std::vector<Eigen::Triplet<double>> entries;
    links.clear();
    reg = Eigen::VectorXd::Zero(m);
    std::vector<Vec3> un(n);
    std::vector<double> gain(n);
    for (int v = 0; v < n; ++v) {
      const Vec3 q = normalising * Vec3(u[v], u[n + v], u[2 * n + v]);
      gain[v] = q.norm();
      un[v] = q / gain[v];
    }
    // A trace of the vertex's start value keeps a strip with no free neighbour well posed.
    constexpr double kTrace = 1e-12;
    for (int i = 0; i < m; ++i) {
      const int v = vertex[i];
      double total = 0;
      for (int k = L.ring_offsets[v]; k < L.ring_offsets[v + 1]; ++k) {
        total += 1.0 / std::max((un[L.ring[k]] - un[v]).norm(), 1e-300);
      }
      if (!(total > 0) || !std::isfinite(total)) return false;
      for (int k = L.ring_offsets[v]; k < L.ring_offsets[v + 1]; ++k) {
        const int b = L.ring[k];
        // 1 / r'_v = sum_b lambda_b / r'_b with r' = r |A u|: in the cell's 1 / r the weight
        // is lambda_b |A u_v| / |A u_b|.
        const double c = 1.0 / std::max((un[b] - un[v]).norm(), 1e-300) / total * gain[v] / gain[b];
        if (index[b] >= 0) {
          entries.emplace_back(i, index[b], -c);
        } else {
          links.push_back({i, b, c});
        }
      }
      entries.emplace_back(i, i, 1.0 + kTrace);
      reg[i] = kTrace / radius[v];
    }
    Eigen::SparseMatrix<double> a(m, m);
    a.setFromTriplets(entries.begin(), entries.end());
    a.makeCompressed();
    solver.compute(a);
    if (solver.info() != Eigen::Success) return false;
    Eigen::SparseMatrix<double> at = a.transpose();
    at.makeCompressed();
    transposed.compute(at);
    return transposed.info() == Eigen::Success;
  }

  // Writes the dependent radii of r from its free ones; false (r unchanged) on failure.
  bool apply(double* r, const double* r_max) {
    rhs = reg;
    for (const Link& l : links) rhs[l.i] += l.w / r[l.b];
    rho = solver.solve(rhs);
    if (!rho.allFinite() || !(rho.minCoeff() > 0)) return false;
    for (int i = 0; i < m; ++i) {
      const int v = vertex[i];
      r[v] = std::clamp(1.0 / rho[i], kMinRadius * r_max[v], r_max[v]);
    }
    return true;
  }

  // With r from apply: moves the slope of the dependent radii onto the free ones they depend on
  // (chain rule through the interpolation and 1 / r; zero through a clamped radius) and zeroes
  // the dependent ones.
  void chain(const double* r, const double* r_max, double* slope) {
    g.resize(m);
    for (int i = 0; i < m; ++i) {
      const int v = vertex[i];
      const bool clamped = r[v] <= kMinRadius * r_max[v] || r[v] >= r_max[v];
      g[i] = clamped ? 0.0 : -r[v] * r[v] * slope[v];  // dE / drho
      slope[v] = 0;
    }
    const Eigen::VectorXd y = transposed.solve(g);
    for (const Link& l : links) slope[l.b] -= y[l.i] * l.w / (r[l.b] * r[l.b]);
  }
};

// Sizes the radial smoothing's buffers in `w` and points `s` at them and at the plan's tables.
State make_state(const TopologyLevel& L, const DepthPlan& plan, const SurfaceOptions& o,
                 SurfaceWorkspace& w) {
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  w.direction.resize(n);
  w.gradient.resize(n);
  w.proposed.resize(3 * nt);
  w.radius.resize(n);
  w.radius_max.resize(n);
  w.radius_start.resize(n);
  w.radius_trial.resize(n);
  w.velocity.assign(n, 0.0);
  w.precond.resize(n);
  w.slope.resize(n);
  w.tri_grad.resize(nt + 1);                // 3 nt corners and the zero that padding slots point at
  w.face_normals.resize((4 * nt + 2) / 3);  // 4 doubles a triangle
  w.kedge.resize(L.edges.size());
  State s;
  s.n = n;
  s.nt = nt;
  s.ne = static_cast<int>(L.edges.size());
  s.cos_floor = std::cos(o.radial_threshold_deg * M_PI / 180.0);
  s.push = soa(w.gradient);
  double* wk = soa(w.proposed);
  for (int k = 0; k < 3; ++k) {
    s.wx[k] = wk + (3 * k) * nt;
    s.wy[k] = wk + (3 * k + 1) * nt;
    s.wz[k] = wk + (3 * k + 2) * nt;
  }
  s.nrm = soa(w.face_normals);
  s.de = w.kedge.data();
  s.corner = soa(w.tri_grad);
  s.corner[3 * nt] = 0.0;
  s.tri = plan.tri_corner.data();
  s.side_edge = plan.tri_side_edge.data();
  s.side_nbr = plan.tri_side_nbr.data();
  s.edge_tris = plan.edge_triangles.data();
  s.vertex_corners = plan.vertex_corners.data();
  s.corner_stride = plan.corner_stride;
  s.avx2 = radial_kernels_avx2();
  return s;
}

// Vertex v's direction u from the kernel point through q (a point of its cone, projected into
// it first), its radius, the radius at which it reaches its cone's margin and its outward push.
void start_vertex(const DepthPlan& plan, const Frame& f, const SurfaceOptions& o, int n, int v,
                  const Vec3& at, double* u, SurfaceWorkspace& w) {
  const Vec3 c = f.c;
  const double cap = 1.0 - f.margin;
  double* push = soa(w.gradient);
  // Into the cone first (the positions may come from the normalised frame, mapped back), then
  // the radius at which the cone coordinates sum to the cap.
  const Cone& k = f.cones[plan.cone[v]];
  double q[3];
  project(k, c.data(), cap, at.data(), q);
  const Vec3 d = Vec3(q[0], q[1], q[2]) - c;
  const double r = d.norm();
  const Vec3 dir = d / r;
  for (int i = 0; i < 3; ++i) u[i * n + v] = dir[i];
  double sum = 0;
  for (int i = 0; i < 3; ++i) {
    sum += std::max(0.0, (k.m[3 * i] * dir[0] + k.m[3 * i + 1] * dir[1]) + k.m[3 * i + 2] * dir[2]);
  }
  w.radius_max[v] = sum > 0 ? cap / sum : r;
  w.radius[v] = w.radius_start[v] = std::min(r, w.radius_max[v]);
  push[v] = o.radial_volume_weight / w.radius_max[v];
}

// W0, W1, W2 of every triangle from the directions u.
void triangle_products(const State& s, const double* u, SurfaceWorkspace& w) {
  const int n = s.n, nt = s.nt;
  double* wk = soa(w.proposed);
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      const int a = s.tri[((k + 1) % 3) * nt + t], b = s.tri[((k + 2) % 3) * nt + t];
      const Vec3 ua(u[a], u[n + a], u[2 * n + a]), ub(u[b], u[n + b], u[2 * n + b]);
      const Vec3 x = ua.cross(ub);
      for (int i = 0; i < 3; ++i) wk[(3 * k + i) * nt + t] = x[i];
    }
  }
}

// The start of the descent: each vertex's direction u (into `u`, by coordinate), its radius,
// the radius at which it reaches its cone's margin, its outward push and its step scale.
void start(const TopologyLevel& L, const DepthPlan& plan, const Frame& f, const SurfaceOptions& o,
           const Surface& out, const State& s, double* u, SurfaceWorkspace& w) {
  const int n = s.n;
  for (int v = 0; v < n; ++v) start_vertex(plan, f, o, n, v, out.positions[v], u, w);
  // Per vertex step scale: the squared length of its shortest edge, so that a slab's rim and a
  // cube's face move by the same fraction of their own edges. Hard vertices move too: they sit
  // on the boundary, so their rays only take them inward, which rounds the acute wedges beside a
  // valley edge (docs/fairing.md, "Radial smoothing").
  for (int v = 0; v < n; ++v) {
    double m = INFINITY;
    for (int k = L.ring_offsets[v]; k < L.ring_offsets[v + 1]; ++k) {
      m = std::min(m, (out.positions[L.ring[k]] - out.positions[v]).squaredNorm());
    }
    w.precond[v] = m;
  }
}

}  // namespace

namespace {
std::atomic<RadialKernels> g_kernels{RadialKernels::automatic};
}  // namespace

// Sliver strips (docs/fairing.md, "Collapsed hex edges"). A control triangle whose shortest side
// is below `ratio` times its longest (the fan triangles beside a nearly collapsed hex edge, and
// every triangle of a face collapsed to a segment) is a sliver: seen from the kernel point its
// cone is nearly a plane through c, so the vertices born in it have directions in a strip a
// fraction of a degree wide, and any difference of their radii across the strip turns their
// triangles edge-on (the 180-degree folds of such cells). Marks the dependent vertices (born in
// a sliver, on one of its edges or at one of its vertices) with kDependent in `roles` and
// returns how many there are.
int mark_sliver_vertices(const SurfaceTopology& topo, const Frame& f, double ratio,
                         std::vector<std::uint8_t>& roles) {
  const int n = topo.finest().n_vertices;
  if (!(ratio > 0)) return 0;
  const TopologyLevel& l0 = surface_topology(0).levels[0];
  std::array<Vec3, kControlVertices> d;
  for (int v = 0; v < kControlVertices; ++v) {
    const double* col = f.cones[cone_index(HomeKind::vertex, v)].d;
    d[v] = Vec3(col[0], col[1], col[2]);
  }
  std::array<bool, kControlTriangles> tri{};
  std::array<bool, kControlVertices> vert{};
  bool any = false;
  for (int t = 0; t < kControlTriangles; ++t) {
    const Tri& k = l0.triangles[t];
    const Vec3 a = d[k[0]], b = d[k[1]], c = d[k[2]];
    // The shortest side against the longest: a nearly collapsed hex edge or a face collapsed
    // to a segment (thin triangles without a short side, as a reflex cell's, are left alone).
    const double e0 = (b - a).squaredNorm(), e1 = (c - b).squaredNorm(), e2 = (a - c).squaredNorm();
    tri[t] = std::min({e0, e1, e2}) < ratio * ratio * std::max({e0, e1, e2});
    if (tri[t]) {
      any = true;
      for (int i : k) vert[i] = true;
    }
  }
  if (!any) return 0;
  std::array<bool, kControlEdges> edge{};
  for (int e = 0; e < kControlEdges; ++e) {
    const int a = l0.edges[e][0], b = l0.edges[e][1];
    for (int t = 0; t < kControlTriangles && !edge[e]; ++t) {
      if (!tri[t]) continue;
      const Tri& k = l0.triangles[t];
      const bool ha = k[0] == a || k[1] == a || k[2] == a;
      const bool hb = k[0] == b || k[1] == b || k[2] == b;
      edge[e] = ha && hb;
    }
  }
  int count = 0;
  for (int v = 0; v < n; ++v) {
    const VertexInfo& vi = topo.vertices[v];
    const bool dep = vi.home_kind == HomeKind::vertex ? vert[vi.home]
                     : vi.home_kind == HomeKind::edge ? edge[vi.home]
                                                      : tri[vi.home];
    if (dep) roles[v] |= kDependent;
    count += dep;
  }
  return count;
}

void set_radial_kernels(RadialKernels k) {
  g_kernels.store(k, std::memory_order_relaxed);
}

bool radial_kernels_avx2() {
#if defined(BUBBLES_RADIAL_AVX2)
  static const bool has = __builtin_cpu_supports("avx2");
  return has && g_kernels.load(std::memory_order_relaxed) == RadialKernels::automatic;
#else
  return false;
#endif
}

void radial_smoothing(const SurfaceTopology& topo, const DepthPlan& plan, const Frame& f,
                      double det_floor, const SurfaceOptions& o, SurfaceWorkspace& w,
                      Surface& out) {
  const TopologyLevel& L = topo.finest();
  const int n = L.n_vertices;
  const State s = make_state(L, plan, o, w);
  double* u = soa(w.direction);
  start(L, plan, f, o, out, s, u, w);
  // The dependent vertices (make_surface marks them; not on an adaptive mesh, whose roles
  // are not kept) follow the others through the interpolation of Slaved.
  // Counted first: only cells with slivers (rare, and Slaved allocates anyway) pay for the
  // flags, so the common bubble allocates nothing here.
  int n_dependent = 0;
  if (static_cast<int>(w.fixed.size()) == n) {
    for (int v = 0; v < n; ++v) n_dependent += (w.fixed[v] & kDependent) != 0;
  }
  std::vector<std::uint8_t> dependent;
  if (n_dependent > 0) {
    dependent.resize(n);
    for (int v = 0; v < n; ++v) dependent[v] = (w.fixed[v] & kDependent) != 0;
  }
  triangle_products(s, u, w);
  Slaved slaved;
  const bool slave = n_dependent > 0 &&
                     slaved.build(L, dependent, u, w.radius.data(), f.normalising) &&
                     slaved.apply(w.radius.data(), w.radius_max.data());
  if (slave) {
    for (int v = 0; v < n; ++v) {
      if (dependent[v]) w.precond[v] = 0;
    }
  }
  double e = energy(s, w.radius.data());
  slope(s, w.radius.data(), w.slope.data());
  if (slave) slaved.chain(w.radius.data(), w.radius_max.data(), w.slope.data());
  double step = kFirstStep;
  for (int it = 0; it < o.radial_iterations && step > 1e-8; ++it) {
    for (int v = 0; v < n; ++v) {
      const double move = kMomentum * w.velocity[v] - step * w.slope[v] * w.precond[v];
      w.radius_trial[v] =
          std::clamp(w.radius[v] + move, kMinRadius * w.radius_max[v], w.radius_max[v]);
    }
    const bool valid = !slave || slaved.apply(w.radius_trial.data(), w.radius_max.data());
    const double e_trial = valid ? energy(s, w.radius_trial.data()) : INFINITY;
    if (e_trial < e) {
      // The slope only at accepted points: a rejected trial costs the energy alone.
      slope(s, w.radius_trial.data(), w.slope.data());
      if (slave) slaved.chain(w.radius_trial.data(), w.radius_max.data(), w.slope.data());
      for (int v = 0; v < n; ++v) w.velocity[v] = w.radius_trial[v] - w.radius[v];
      w.radius.swap(w.radius_trial);
      e = e_trial;
      step *= kStepGrowth;
    } else {
      std::fill(w.velocity.begin(), w.velocity.end(), 0.0);
      step *= 0.5;
    }
  }
  const Vec3 c = f.c;
  guard(s, c, u, det_floor, w);
  for (int v = 0; v < n; ++v) {
    out.positions[v] = Vec3(c[0] + w.radius[v] * u[v], c[1] + w.radius[v] * u[n + v],
                            c[2] + w.radius[v] * u[2 * n + v]);
  }
}

}  // namespace bubbles::geometry::internal
