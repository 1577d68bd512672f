// The descent of the radial smoothing (geometry/radial_pass.h; docs/fairing.md, "Radial
// smoothing"): projected L-BFGS on the radii, its initial inverse Hessian a multilevel step
// scale over the refinement's levels. It replaced a heavy-ball gradient descent that was not
// converged after 60 steps: the energy is stiff for a radius change of one vertex (it bends the
// vertex's own edges) and soft for a change spread over a wide patch, and a per-vertex step can
// only be right for one of them.
#include <algorithm>
#include <cmath>

#include "geometry/radial_pass.h"

namespace bubbles::geometry::internal {
namespace {

// The descent's loops over the radii are compiled twice, for the baseline and for AVX2, chosen
// with the kernels (RadialState::avx2): the helpers are always inlined into both. No FMA, and
// the sums keep their order, so both give the same bits (as the kernels do). AVX2 measured
// 1.10x on the default bubble (docs/performance.md).
#if defined(__GNUC__) || defined(__clang__)
#define BUBBLES_DESCENT_INLINE __attribute__((always_inline)) inline
#if defined(__x86_64__)
#define BUBBLES_DESCENT_AVX2 1
#endif
#else
#define BUBBLES_DESCENT_INLINE inline
#endif

// L-BFGS pairs kept: 3 to 10 measured within noise of each other; each pair costs two passes
// over the radii in each loop of the recursion.
constexpr int kMemory = 4;
// The step scale before the first pair: the old descent's first step. Then s.y / y.D.y with D
// the finest level's scale (w.precond) alone: y.B.y measured no better and cost a second
// application of B an iteration.
constexpr double kFirstScale = 0.1;
// The coarse levels' step scales relative to the finest one's: 0.01-0.3 measured, 0.03 best on
// needles and slabs together (larger is better on reflex cells, worse on needles).
constexpr double kCoarseScale = 0.03;
constexpr double kArmijo = 1e-4;
constexpr int kMaxHalvings = 20;
// Stop when two iterations in a row lower the energy by less than this times max(1, |E|) (one
// alone may be a stall before the active set changes): cube-like cells stop after about 30
// iterations, within 0.1 degree of their converged angles.
constexpr double kTolerance = 3e-5;

// 1 where vertex v may move this iteration, 0 where it stays put: the descent may not move it
// (precond 0: dependent), or it sits on a bound that its slope pushes it through (the active
// set). "On a bound" to a relative 1e-9: a vertex whose start radius rounded to just inside its
// bound must be held like its mirror image that rounded onto it, or the multilevel scale spreads
// the difference to their neighbours (the cube's bubble lost its symmetry by 1e-5 that way). As
// a factor rather than a branch: which vertices are held follows the data.
BUBBLES_DESCENT_INLINE double free_factor(const SurfaceWorkspace& w, const double* x,
                                          const double* g, int v) {
  constexpr double kOnBound = 1e-9;
  const double hi = w.radius_max[v];
  const bool held = (w.precond[v] == 0) |
                    ((x[v] <= kMinRadius * hi * (1 + kOnBound)) & (g[v] > 0)) |
                    ((x[v] >= hi * (1 - kOnBound)) & (g[v] < 0));
  return held ? 0.0 : 1.0;
}

// d = B g, B the multilevel step scale: g restricted to every coarser level (a vertex born on an
// edge gives half its value to each end), scaled there by each vertex's coarse scale, the
// corrections interpolated back (a vertex born on an edge takes the mean of its ends) and added
// to the finest level's precond * g: the additive multilevel (BPX) form of the per-vertex scale.
// Symmetric positive semi-definite, so a masked slope stays a descent direction. d may not alias
// g.
BUBBLES_DESCENT_INLINE void scale_slope(const RadialLevels& h, int n, const double* precond,
                                        const double* g, double* d) {
  for (int v = 0; v < n; ++v) d[v] = precond[v] * g[v];
  if (h.levels == 0) return;
  const int first = h.top - h.levels;
  for (int l = h.top - 1; l >= first; --l) {
    double* c = h.work + h.offset[l];
    const double* f = l + 1 == h.top ? g : h.work + h.offset[l + 1];
    for (int v = 0; v < h.count[l]; ++v) c[v] = f[v];
    for (int v = h.count[l]; v < h.count[l + 1]; ++v) {
      c[h.info[v].parent[0]] += 0.5 * f[v];
      c[h.info[v].parent[1]] += 0.5 * f[v];
    }
  }
  for (int l = first; l < h.top; ++l) {
    double* c = h.work + h.offset[l];
    const double* sc = h.scale + h.offset[l];
    for (int v = 0; v < h.count[l]; ++v) c[v] *= sc[v];
    if (l == first) continue;
    const double* p = h.work + h.offset[l - 1];
    for (int v = 0; v < h.count[l - 1]; ++v) c[v] += p[v];
    for (int v = h.count[l - 1]; v < h.count[l]; ++v) {
      c[v] += 0.5 * (p[h.info[v].parent[0]] + p[h.info[v].parent[1]]);
    }
  }
  const double* p = h.work + h.offset[h.top - 1];
  const int nc = h.count[h.top - 1];
  for (int v = 0; v < nc; ++v) d[v] += p[v];
  for (int v = nc; v < n; ++v) d[v] += 0.5 * (p[h.info[v].parent[0]] + p[h.info[v].parent[1]]);
}

// The L-BFGS memory in work.lbfgs: kMemory pairs (s, y) of n entries, a ring buffer, a scratch
// vector q and the free factors of this iteration.
struct Memory {
  int n = 0, count = 0, head = 0;  // pairs kept, the next slot
  double *s = nullptr, *y = nullptr, *q = nullptr, *free = nullptr;
  double rho[kMemory] = {}, alpha[kMemory] = {};
  double gamma = kFirstScale;
  int slot(int age) const { return (head - 1 - age + 2 * kMemory) % kMemory; }  // 0: newest
};

// In four interleaved partial sums: one sum's chain of dependent additions was most of the
// descent's own time.
BUBBLES_DESCENT_INLINE double dot(const double* __restrict a, const double* __restrict b, int n) {
  double s0 = 0, s1 = 0, s2 = 0, s3 = 0;
  int v = 0;
  for (; v + 4 <= n; v += 4) {
    s0 += a[v] * b[v];
    s1 += a[v + 1] * b[v + 1];
    s2 += a[v + 2] * b[v + 2];
    s3 += a[v + 3] * b[v + 3];
  }
  for (; v < n; ++v) s0 += a[v] * b[v];
  return (s0 + s1) + (s2 + s3);
}

// The search direction into d from the slope g at x: minus the two-loop recursion over the
// memory applied to the free vertices' slope, with gamma B as the initial inverse Hessian; held
// vertices get 0. Returns g.d (negative for a descent direction).
BUBBLES_DESCENT_INLINE double direction(const RadialLevels& h, const SurfaceWorkspace& w,
                                        const double* x, const double* g, Memory& m,
                                        double* __restrict d) {
  const int n = m.n;
  double* __restrict free = m.free;
  double* __restrict q = m.q;
  for (int v = 0; v < n; ++v) {
    free[v] = free_factor(w, x, g, v);
    d[v] = free[v] * g[v];
  }
  for (int age = 0; age < m.count; ++age) {
    const int i = m.slot(age);
    const double a = m.rho[i] * dot(m.s + i * n, d, n);
    m.alpha[i] = a;
    const double* __restrict y = m.y + i * n;
    for (int v = 0; v < n; ++v) d[v] -= a * y[v];
  }
  for (int v = 0; v < n; ++v) q[v] = free[v] * d[v];
  scale_slope(h, n, w.precond.data(), q, d);
  for (int v = 0; v < n; ++v) d[v] *= m.gamma;
  for (int age = m.count - 1; age >= 0; --age) {
    const int i = m.slot(age);
    const double b = m.rho[i] * dot(m.y + i * n, d, n);
    const double* __restrict s = m.s + i * n;
    for (int v = 0; v < n; ++v) d[v] += (m.alpha[i] - b) * s[v];
  }
  for (int v = 0; v < n; ++v) d[v] = -free[v] * d[v];
  return dot(g, d, n);
}

}  // namespace

RadialLevels radial_levels(const SurfaceTopology& topo, const Surface& out, SurfaceWorkspace& w) {
  RadialLevels h;
  const int depth = topo.depth;
  // One level (depth 0, or the adaptive refinement's mesh, which has no hierarchy): the
  // per-vertex scale alone.
  if (depth < 1 || static_cast<int>(topo.vertices.size()) != topo.finest().n_vertices) return h;
  h.levels = depth;
  h.top = depth;
  h.info = topo.vertices.data();
  int total = 0;
  for (int l = 0; l <= depth; ++l) h.count[l] = topo.levels[l].n_vertices;
  for (int l = 0; l < depth; ++l) {
    h.offset[l] = total;
    total += h.count[l];
  }
  w.hierarchy.resize(2 * total);
  h.scale = w.hierarchy.data();
  h.work = h.scale + total;
  for (int l = 0; l < depth; ++l) {
    const TopologyLevel& L = topo.levels[l];
    for (int v = 0; v < h.count[l]; ++v) {
      double m = INFINITY;
      for (int k = L.ring_offsets[v]; k < L.ring_offsets[v + 1]; ++k) {
        m = std::min(m, (out.positions[L.ring[k]] - out.positions[v]).squaredNorm());
      }
      h.scale[h.offset[l] + v] = kCoarseScale * m;
    }
  }
  return h;
}

std::size_t radial_descent_scratch(int n) {
  return static_cast<std::size_t>(2 * kMemory + 2) * n;
}

namespace {

// radial_descent's body, inlined into its baseline and AVX2 versions.
BUBBLES_DESCENT_INLINE int descend(const RadialState& s, const RadialLevels& levels,
                                   int max_iterations, SlavedRadii* slaved, SurfaceWorkspace& w) {
  const int n = s.n;
  w.lbfgs.resize(radial_descent_scratch(n));
  Memory m;
  m.n = n;
  m.s = w.lbfgs.data();
  m.y = m.s + kMemory * n;
  m.q = m.y + kMemory * n;
  m.free = m.q + n;
  const double* r_max = w.radius_max.data();
  double* g = w.slope.data();
  double* d = w.search.data();
  double e = radial_energy(s, w.radius.data());
  radial_slope(s, w.radius.data(), g);
  if (slaved) slaved->chain(w.radius.data(), r_max, g);
  int evaluations = 1, small = 0;
  for (int it = 0; it < max_iterations; ++it) {
    double* x = w.radius.data();
    double* xt = w.radius_trial.data();
    const double slope = direction(levels, w, x, g, m, d);
    if (!(slope < 0)) {
      // Not a descent direction (curvature pairs from across a change of the active set):
      // start again from the scaled slope; at a stationary point, stop.
      if (m.count == 0) break;
      m.count = 0;
      m.gamma = kFirstScale;
      --it;
      continue;
    }
    // Armijo backtracking along the projected path x + t d, clamped into the bounds.
    double t = 1, et = INFINITY;
    bool accepted = false;
    for (int halvings = 0; halvings < kMaxHalvings && !accepted; ++halvings, t *= 0.5) {
      for (int v = 0; v < n; ++v) {
        xt[v] = std::clamp(x[v] + t * d[v], kMinRadius * r_max[v], r_max[v]);
        m.q[v] = xt[v] - x[v];
      }
      const double decrease = dot(g, m.q, n);
      const bool valid = !slaved || slaved->apply(xt, r_max);
      et = valid ? radial_energy(s, xt) : INFINITY;
      ++evaluations;
      accepted = et <= e + kArmijo * decrease;
    }
    if (!accepted) break;
    // The new pair: s = xt - x, y = slope(xt) - slope(x) (y holds -slope(x) meanwhile).
    double* sn = m.s + m.head * n;
    double* yn = m.y + m.head * n;
    for (int v = 0; v < n; ++v) {
      sn[v] = xt[v] - x[v];
      yn[v] = -g[v];
    }
    radial_slope(s, xt, g);
    if (slaved) slaved->chain(xt, r_max, g);
    for (int v = 0; v < n; ++v) {
      yn[v] += g[v];
      m.q[v] = w.precond[v] * yn[v];
    }
    w.radius.swap(w.radius_trial);
    const double sy = dot(sn, yn, n);
    const double ydy = dot(m.q, yn, n);
    if (sy > 1e-12 * ydy && ydy > 0) {
      // Positive curvature along the step: keep the pair (else drop it, as L-BFGS must).
      m.rho[m.head] = 1.0 / sy;
      m.gamma = sy / ydy;
      m.head = (m.head + 1) % kMemory;
      m.count = std::min(m.count + 1, kMemory);
    } else if (m.count == kMemory) {
      m.count = kMemory - 1;  // the new pair overwrote the oldest one's slot
    }
    const double drop = e - et;
    e = et;
    small = drop <= kTolerance * std::max(1.0, std::abs(e)) ? small + 1 : 0;
    if (small == 2) break;
  }
  return evaluations;
}

int descend_portable(const RadialState& s, const RadialLevels& levels, int max_iterations,
                     SlavedRadii* slaved, SurfaceWorkspace& w) {
  return descend(s, levels, max_iterations, slaved, w);
}

#if defined(BUBBLES_DESCENT_AVX2)
__attribute__((target("avx2"))) int descend_avx2(const RadialState& s, const RadialLevels& levels,
                                                 int max_iterations, SlavedRadii* slaved,
                                                 SurfaceWorkspace& w) {
  return descend(s, levels, max_iterations, slaved, w);
}
#endif

}  // namespace

int radial_descent(const RadialState& s, const RadialLevels& levels, int max_iterations,
                   SlavedRadii* slaved, SurfaceWorkspace& w) {
#if defined(BUBBLES_DESCENT_AVX2)
  if (s.avx2) return descend_avx2(s, levels, max_iterations, slaved, w);
#endif
  return descend_portable(s, levels, max_iterations, slaved, w);
}

}  // namespace bubbles::geometry::internal
