// The radial smoothing of make_surface (geometry/fairing_pass.h; docs/fairing.md, "Smoothness,
// second round"): after the schedule and the finishing, every vertex keeps its direction from the
// kernel point and only its distance changes, chosen to lower the angles between the normals of
// neighbouring triangles. This file sets it up (directions, bounds, step scales, the sliver
// strips' interpolation) and guards the result; the energy, the descent and the interpolation
// are in radial_kernels.cpp, radial_descent.cpp and radial_slaving.cpp (radial_pass.h).
#include "geometry/radial_pass.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace bubbles::geometry::internal {
namespace {

inline double* soa(std::vector<Vec3>& b) {
  return b.data()->data();
}

// Sizes the radial smoothing's buffers in `w` and points `s` at them and at the plan's tables.
RadialState make_state(const TopologyLevel& L, const DepthPlan& plan, const SurfaceOptions& o,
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
  w.search.resize(n);
  w.precond.resize(n);
  w.slope.resize(n);
  w.tri_grad.resize(nt + 1);                // 3 nt corners and the zero that padding slots point at
  w.face_normals.resize((4 * nt + 2) / 3);  // 4 doubles a triangle
  w.kedge.resize(L.edges.size());
  RadialState s;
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
void start_vertex(const DepthPlan& plan, const Frame& f, double volume_weight, int n, int v,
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
  push[v] = volume_weight / w.radius_max[v];
}

// W0, W1, W2 of every triangle from the directions u.
void triangle_products(const RadialState& s, const double* u, SurfaceWorkspace& w) {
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
void start(const TopologyLevel& L, const DepthPlan& plan, const Frame& f, double volume_weight,
           const Surface& out, const RadialState& s, double* u, SurfaceWorkspace& w) {
  const int n = s.n;
  for (int v = 0; v < n; ++v) start_vertex(plan, f, volume_weight, n, v, out.positions[v], u, w);
  // Per vertex step scale (the finest level's part of the descent's multilevel scale): the
  // squared length of its shortest edge, so that a slab's rim and a cube's face move by the same
  // fraction of their own edges. Hard vertices move too: they sit on the boundary, so their rays
  // only take them inward, which rounds the acute wedges beside a valley edge (docs/fairing.md,
  // "Radial smoothing").
  for (int v = 0; v < n; ++v) {
    double m = INFINITY;
    for (int k = L.ring_offsets[v]; k < L.ring_offsets[v + 1]; ++k) {
      m = std::min(m, (out.positions[L.ring[k]] - out.positions[v]).squaredNorm());
    }
    w.precond[v] = m;
  }
}

// The orientation guard of the radial result: a triangle whose determinant about the kernel
// point is at or below `det_floor` gets its vertices' start radii back, until none is left.
// Scaling one vertex of a triangle toward c multiplies the determinant by a positive factor, so
// in exact arithmetic no triangle can fail; this catches what rounding might flip.
void guard(const RadialState& s, const Vec3& c, const double* u, double det_floor,
           SurfaceWorkspace& w) {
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

}  // namespace

double radial_volume_weight_for(const SurfaceOptions& o, const std::vector<std::uint8_t>& roles) {
  for (const std::uint8_t r : roles) {
    if (r & kHard) return o.radial_volume_weight_hard;
  }
  return o.radial_volume_weight;
}

void reserve_radial(SurfaceWorkspace& w, int vertices, int triangles, int edges) {
  const std::size_t n = vertices, nt = triangles;
  for (auto* b : {&w.direction, &w.gradient}) b->reserve(n);
  w.proposed.reserve(3 * nt);
  for (auto* b : {&w.radius, &w.radius_max, &w.radius_start, &w.radius_trial, &w.search, &w.precond,
                  &w.slope}) {
    b->reserve(n);
  }
  w.tri_grad.reserve(nt + 1);
  w.face_normals.reserve((4 * nt + 2) / 3);
  w.kedge.reserve(edges);
  w.lbfgs.reserve(radial_descent_scratch(vertices));
}

void radial_smoothing(const SurfaceTopology& topo, const DepthPlan& plan, const Frame& f,
                      double det_floor, const SurfaceOptions& o, int max_iterations,
                      double volume_weight, SurfaceWorkspace& w, Surface& out) {
  const TopologyLevel& L = topo.finest();
  const int n = L.n_vertices;
  const RadialState s = make_state(L, plan, o, w);
  double* u = soa(w.direction);
  start(L, plan, f, volume_weight, out, s, u, w);
  // The dependent vertices (make_surface marks them; not on an adaptive mesh, whose roles
  // are not kept) follow the others through the interpolation of SlavedRadii.
  // Counted first: only cells with slivers (rare, and SlavedRadii allocates anyway) pay for the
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
  SlavedRadii slaved;
  const bool slave = n_dependent > 0 &&
                     slaved.build(L, dependent, u, w.radius.data(), f.normalising) &&
                     slaved.apply(w.radius.data(), w.radius_max.data());
  if (slave) {
    for (int v = 0; v < n; ++v) {
      if (dependent[v]) w.precond[v] = 0;
    }
  }
  radial_descent(s, radial_levels(topo, out, w), max_iterations, slave ? &slaved : nullptr, w);
  const Vec3 c = f.c;
  guard(s, c, u, det_floor, w);
  for (int v = 0; v < n; ++v) {
    out.positions[v] = Vec3(c[0] + w.radius[v] * u[v], c[1] + w.radius[v] * u[n + v],
                            c[2] + w.radius[v] * u[2 * n + v]);
  }
}

}  // namespace bubbles::geometry::internal
