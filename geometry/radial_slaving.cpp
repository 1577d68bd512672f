// The sliver strips of the radial smoothing (docs/fairing.md, "Collapsed hex edges"): which
// vertices are dependent, and their radii as a function of the others' (SlavedRadii,
// geometry/radial_pass.h).
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <vector>

#include "geometry/radial_pass.h"

namespace bubbles::geometry::internal {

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

// The dependent vertices' radii as a function of the others' (docs/fairing.md, "Collapsed hex
// edges"). In the normalised frame (Frame::normalising, A; a point c + r u of the cell's frame
// is at distance r |A u| along A u / |A u| there), 1 / r of each dependent vertex is the mean of
// 1 / r over its ring, each neighbour weighted by 1 / |u_a - u_b| of the normalised directions:
// a chain of vertices then interpolates 1 / r linearly in angle (1 / r is linear in the
// direction over a plane), so the rows across a strip a thousandth of a radian wide take the
// slope of their surroundings instead of a step, and along the strip 1 / r follows the
// vertices beside it. Then clamped into [kMinRadius, 1] r_max like every radial move. The
// descent moves the other vertices only and differentiates through the interpolation.
bool SlavedRadii::build(const TopologyLevel& L, const std::vector<std::uint8_t>& dependent,
                        const double* u, const double* radius, const Eigen::Matrix3d& normalising) {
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

bool SlavedRadii::apply(double* r, const double* r_max) {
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

void SlavedRadii::chain(const double* r, const double* r_max, double* slope) {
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

}  // namespace bubbles::geometry::internal
