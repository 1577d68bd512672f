// The radial smoothing of make_surface (geometry/fairing_pass.h; docs/fairing.md, "Radial
// smoothing"): after the schedule and the finishing, every vertex keeps its direction from the
// kernel point and only its distance changes, chosen to lower the angles between the normals of
// neighbouring triangles.
#include <algorithm>
#include <cmath>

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

// Positions c + radius * direction, unit triangle normals and their inverse doubled areas, the
// energy sum over edges of max(0, 1 - cos(theta) - (1 - cos(theta0)))^2 - volume_weight *
// sum(radius / radius_max), and its derivative by each radius into `slope`. Reads the radii in
// `radius`, writes w.candidate, w.face_normals, w.tri_inv_area, w.tri_grad and w.gradient.
double energy(const TopologyLevel& L, const DepthPlan& plan, const Vec3& c, double cos_floor,
              double volume_weight, const std::vector<double>& radius, SurfaceWorkspace& w,
              std::vector<double>& slope) {
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  const int ne = static_cast<int>(L.edges.size());
  Vec3* __restrict p = w.candidate.data();
  const Vec3* __restrict u = w.direction.data();
  for (int v = 0; v < n; ++v) p[v] = c + radius[v] * u[v];
  Vec3* __restrict nrm = w.face_normals.data();
  double* __restrict inv_area = w.tri_inv_area.data();
  for (int t = 0; t < nt; ++t) {
    const Tri& tri = L.triangles[t];
    const Vec3 a = (p[tri[1]] - p[tri[0]]).cross(p[tri[2]] - p[tri[0]]);
    const double len = a.norm();
    inv_area[t] = len > 0 ? 1.0 / len : 0.0;
    nrm[t] = a * inv_area[t];
  }
  Vec3* __restrict g = w.tri_grad.data();
  std::fill(g, g + nt, Vec3::Zero());
  std::uint8_t* __restrict touched = w.tri_touched.data();
  std::fill(touched, touched + nt, 0);
  double e = 0;
  for (int k = 0; k < ne; ++k) {
    const int f = plan.edge_triangles[k][0], h = plan.edge_triangles[k][1];
    const double cs = nrm[f].dot(nrm[h]);
    const double x = cos_floor - cs;  // (1 - cs) - (1 - cos(theta0))
    if (!(x > 0)) continue;
    e += x * x;
    const double de = -2 * x;  // dE / d cos
    g[f] += (de * inv_area[f]) * (nrm[h] - cs * nrm[f]);
    g[h] += (de * inv_area[h]) * (nrm[f] - cs * nrm[h]);
    touched[f] = touched[h] = 1;
  }
  Vec3* __restrict grad = w.gradient.data();
  std::fill(grad, grad + n, Vec3::Zero());
  for (int t = 0; t < nt; ++t) {
    if (!touched[t]) continue;
    const Tri& tri = L.triangles[t];
    // d(a x b area vector) / d p_i . delta = delta x (p_next - p_prev).
    for (int k = 0; k < 3; ++k) {
      grad[tri[k]] += (p[tri[(k + 1) % 3]] - p[tri[(k + 2) % 3]]).cross(g[t]);
    }
  }
  const double* __restrict rmax = w.radius_max.data();
  for (int v = 0; v < n; ++v) {
    e -= volume_weight * radius[v] / rmax[v];
    slope[v] = grad[v].dot(u[v]) - volume_weight / rmax[v];
  }
  return e;
}

// The orientation guard of the radial result: a triangle whose determinant about the kernel
// point is at or below `det_floor` gets its vertices' start radii back, until none is left.
// Scaling one vertex of a triangle toward c multiplies the determinant by a positive factor, so
// in exact arithmetic no triangle can fail; this catches what rounding might flip.
void guard(const TopologyLevel& L, const Vec3& c, double det_floor, SurfaceWorkspace& w) {
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  for (bool again = true; again;) {
    again = false;
    for (int t = 0; t < nt; ++t) {
      const Tri& tri = L.triangles[t];
      const Vec3 a = c + w.radius[tri[0]] * w.direction[tri[0]] - c;
      const Vec3 b = c + w.radius[tri[1]] * w.direction[tri[1]] - c;
      const Vec3 d = c + w.radius[tri[2]] * w.direction[tri[2]] - c;
      if (a.dot(b.cross(d)) > det_floor) continue;
      for (int k = 0; k < 3; ++k) {
        const int v = tri[k];
        if (v < n && w.radius[v] != w.radius_start[v]) {
          w.radius[v] = w.radius_start[v];
          again = true;
        }
      }
    }
  }
}

}  // namespace

void radial_smoothing(const SurfaceTopology& topo, const DepthPlan& plan, const Frame& f,
                      double det_floor, const SurfaceOptions& o, SurfaceWorkspace& w,
                      Surface& out) {
  const TopologyLevel& L = topo.finest();
  const int n = L.n_vertices;
  const int nt = static_cast<int>(L.triangles.size());
  w.direction.resize(n);
  w.gradient.resize(n);
  w.radius.resize(n);
  w.radius_max.resize(n);
  w.radius_start.resize(n);
  w.radius_trial.resize(n);
  w.velocity.assign(n, 0.0);
  w.precond.resize(n);
  w.slope.resize(n);
  w.slope_trial.resize(n);
  w.tri_grad.resize(nt);
  w.tri_inv_area.resize(nt);
  w.tri_touched.resize(nt);
  const Vec3 c = f.c;
  const double cap = 1.0 - f.margin;
  for (int v = 0; v < n; ++v) {
    // Into the cone first (the positions may come from the normalised frame, mapped back), then
    // the radius at which the cone coordinates sum to the cap.
    const Cone& k = f.cones[plan.cone[v]];
    double q[3];
    project(k, c.data(), cap, out.positions[v].data(), q);
    const Vec3 d = Vec3(q[0], q[1], q[2]) - c;
    const double r = d.norm();
    w.direction[v] = d / r;
    const Vec3& dir = w.direction[v];
    double sum = 0;
    for (int i = 0; i < 3; ++i) {
      sum += std::max(0.0, (k.m[3 * i] * dir[0] + k.m[3 * i + 1] * dir[1]) + k.m[3 * i + 2] * dir[2]);
    }
    w.radius_max[v] = sum > 0 ? cap / sum : r;
    w.radius[v] = w.radius_start[v] = std::min(r, w.radius_max[v]);
  }
  // Per vertex step scale: the squared length of its shortest edge, so that a slab's rim and a
  // cube's face move by the same fraction of their own edges. Hard vertices move too: they sit
  // on the boundary, so their rays only take them inward, which rounds the acute wedges beside a
  // valley edge (docs/fairing.md, "Radial smoothing").
  const double thr = 1.0 - std::cos(o.radial_threshold_deg * M_PI / 180.0);
  for (int v = 0; v < n; ++v) {
    double m = INFINITY;
    for (int k = L.ring_offsets[v]; k < L.ring_offsets[v + 1]; ++k) {
      m = std::min(m, (out.positions[L.ring[k]] - out.positions[v]).squaredNorm());
    }
    w.precond[v] = m;
  }
  const double cos_floor = 1.0 - thr;
  double e = energy(L, plan, c, cos_floor, o.radial_volume_weight, w.radius, w, w.slope);
  double step = kFirstStep;
  for (int it = 0; it < o.radial_iterations && step > 1e-8; ++it) {
    for (int v = 0; v < n; ++v) {
      const double move = kMomentum * w.velocity[v] - step * w.slope[v] * w.precond[v];
      w.radius_trial[v] =
          std::clamp(w.radius[v] + move, kMinRadius * w.radius_max[v], w.radius_max[v]);
    }
    const double e_trial =
        energy(L, plan, c, cos_floor, o.radial_volume_weight, w.radius_trial, w, w.slope_trial);
    if (e_trial < e) {
      for (int v = 0; v < n; ++v) w.velocity[v] = w.radius_trial[v] - w.radius[v];
      w.radius.swap(w.radius_trial);
      w.slope.swap(w.slope_trial);
      e = e_trial;
      step *= kStepGrowth;
    } else {
      std::fill(w.velocity.begin(), w.velocity.end(), 0.0);
      step *= 0.5;
    }
  }
  guard(L, c, det_floor, w);
  for (int v = 0; v < n; ++v) out.positions[v] = c + w.radius[v] * w.direction[v];
}

}  // namespace bubbles::geometry::internal
