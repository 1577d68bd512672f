// The radial smoothing's energy and its slope (geometry/radial_pass.h): the loops that the
// descent runs a few dozen times a bubble, in their cheap form (docs/fairing.md, "Cost"):
// structures of arrays, gathers instead of scatters, no branches where the data decide, and
// AVX2 versions chosen at run time that give the portable code's bits.
#include <atomic>
#include <cmath>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// AVX2 kernels compiled for that target alone and chosen at run time (radial_kernels_avx2).
#define BUBBLES_RADIAL_AVX2 1
#include <immintrin.h>
#endif

#include "geometry/radial_pass.h"

namespace bubbles::geometry::internal {
namespace {

// The energy and its slope, one triangle, edge or corner at a time (the portable code, and the
// tails of the AVX2 code, which does the same operations in the same order four at a time, so
// that both give the same bits; docs/fairing.md, "Cost"). Callers copy the RadialState into a local
// first, so that its pointers stay in registers across the stores.

// The unit normal and inverse area-vector length of triangle t at the radii r.
inline void triangle_normal(const RadialState& s, const double* __restrict r, int t) {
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
inline double edge_energy(const RadialState& s, int k) {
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
inline void triangle_corners(const RadialState& s, const double* __restrict r, int t) {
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
inline double push_energy(const RadialState& s, const double* __restrict r) {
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
inline void vertex_slopes_fixed(const RadialState& s, double* __restrict out) {
  for (int v = 0; v < s.n; ++v) {
    const int* slots = s.vertex_corners + v * kStride;
    double sum = 0;
    for (int i = 0; i < kStride; ++i) sum += s.corner[slots[i]];
    out[v] = sum - s.push[v];
  }
}

inline void vertex_slopes(const RadialState& s, double* __restrict out) {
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
double energy_portable(const RadialState& state, const double* __restrict r) {
  const RadialState s = state;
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

void slope_portable(const RadialState& state, const double* __restrict r, double* __restrict out) {
  const RadialState s = state;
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

__attribute__((target("avx2"))) double energy_avx2(const RadialState& state,
                                                   const double* __restrict r) {
  const RadialState s = state;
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

__attribute__((target("avx2"))) void slope_avx2(const RadialState& state,
                                                const double* __restrict r,
                                                double* __restrict out) {
  const RadialState s = state;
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

}  // namespace

double radial_energy(const RadialState& s, const double* __restrict r) {
#if defined(BUBBLES_RADIAL_AVX2)
  if (s.avx2) return energy_avx2(s, r);
#endif
  return energy_portable(s, r);
}

void radial_slope(const RadialState& s, const double* __restrict r, double* __restrict out) {
#if defined(BUBBLES_RADIAL_AVX2)
  if (s.avx2) return slope_avx2(s, r, out);
#endif
  slope_portable(s, r, out);
}

namespace {
std::atomic<RadialKernels> g_kernels{RadialKernels::automatic};
}  // namespace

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

}  // namespace bubbles::geometry::internal
