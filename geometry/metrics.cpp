#include "geometry/metrics.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <array>
#include <cmath>
#include <unordered_map>

#include "geometry/topology.h"

namespace bubbles::geometry {

namespace {

double enclosed_volume(const Vec3* p, std::size_t n, const std::vector<Tri>& tris) {
  if (n == 0) return 0;
  // Relative to the first vertex, to keep the sum well conditioned far from the origin.
  const Vec3 o = p[0];
  double six_v = 0;
  for (const Tri& t : tris) six_v += (p[t[0]] - o).dot((p[t[1]] - o).cross(p[t[2]] - o));
  return six_v / 6.0;
}

}  // namespace

double enclosed_volume(const std::vector<Vec3>& p, const std::vector<Tri>& tris) {
  return enclosed_volume(p.data(), p.size(), tris);
}

double bounding_volume(const HexCell& cell) {
  // On the stack: the simulation asks for every bubble's volume every step (the soak counted
  // two heap allocations per bubble per step here while this was a std::vector).
  std::array<Vec3, kControlVertices> cp;
  control_positions(cell.corners, cp.data());
  return enclosed_volume(cp.data(), cp.size(), surface_topology(0).levels[0].triangles);
}

SolidMoments solid_moments(const Vec3* p, std::size_t n, const std::vector<Tri>& tris) {
  SolidMoments m;
  if (n == 0) return m;
  Vec3 o = Vec3::Zero();
  for (std::size_t i = 0; i < n; ++i) o += p[i];
  o /= static_cast<double>(n);
  double vol = 0;
  Vec3 first = Vec3::Zero();
  Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
  for (const Tri& t : tris) {
    const Vec3 a = p[t[0]] - o, b = p[t[1]] - o, c = p[t[2]] - o;
    const double v = a.dot(b.cross(c)) / 6.0;
    const Vec3 sum = a + b + c;  // the fourth vertex is the origin
    vol += v;
    first += v * sum / 4.0;
    second += v / 20.0 *
              (a * a.transpose() + b * b.transpose() + c * c.transpose() + sum * sum.transpose());
  }
  m.volume = vol;
  if (!(std::abs(vol) > 0)) return m;
  const Vec3 c = first / vol;
  m.covariance = second / vol - c * c.transpose();
  m.centroid = c + o;
  return m;
}

ShapeAxes principal_axes(const std::vector<Vec3>& p, const std::vector<Tri>& tris) {
  ShapeAxes s;
  const SolidMoments m = solid_moments(p.data(), p.size(), tris);
  if (!(std::abs(m.volume) > 0)) return s;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(m.covariance);
  s.centroid = m.centroid;
  for (int k = 0; k < 3; ++k) {
    const int j = 2 - k;  // eigenvalues ascend; longest first
    s.axes[k] = es.eigenvectors().col(j).normalized();
    s.extents[k] = std::sqrt(std::max(0.0, es.eigenvalues()[j]));
  }
  s.aspect_ratio = s.extents[2] > 0 ? s.extents[0] / s.extents[2] : INFINITY;
  return s;
}

Smoothness smoothness(const std::vector<Vec3>& p, const std::vector<Tri>& tris) {
  Smoothness s;
  std::vector<Vec3> fn(tris.size());
  std::vector<double> area(p.size(), 0.0);
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const Tri& t = tris[f];
    const Vec3 n = (p[t[1]] - p[t[0]]).cross(p[t[2]] - p[t[0]]);
    const double a = 0.5 * n.norm();
    fn[f] = a > 0 ? Vec3(n.normalized()) : Vec3::Zero();
    for (int k = 0; k < 3; ++k) area[t[k]] += a / 3.0;
  }
  // Dihedral angles across edges (each edge seen from both triangles; keep one).
  std::unordered_map<std::uint64_t, int> first;
  first.reserve(tris.size() * 2);
  std::vector<double> angles;
  angles.reserve(tris.size() * 3 / 2);
  std::vector<Vec3> lap(p.size(), Vec3::Zero());
  for (std::size_t f = 0; f < tris.size(); ++f) {
    const Tri& t = tris[f];
    for (int k = 0; k < 3; ++k) {
      const int a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      // Cotangent weight of edge ab from the opposite corner c.
      const Vec3 u = p[a] - p[c], v = p[b] - p[c];
      const double cr = u.cross(v).norm();
      const double cot = cr > 0 ? u.dot(v) / cr : 0;
      lap[a] += 0.5 * cot * (p[b] - p[a]);
      lap[b] += 0.5 * cot * (p[a] - p[b]);
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                                static_cast<std::uint32_t>(std::max(a, b));
      auto [it, inserted] = first.emplace(key, static_cast<int>(f));
      if (!inserted) {
        const double c2 = std::clamp(fn[f].dot(fn[it->second]), -1.0, 1.0);
        angles.push_back(std::acos(c2) * 180 / M_PI);
      }
    }
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (area[i] > 0) {
      // Mean curvature normal: lap / (2 A) = H n  (lap here is the cotangent sum / 2).
      const Vec3 hn = lap[i] / area[i] / 2.0;
      s.willmore += hn.squaredNorm() * area[i];
    }
  }
  if (!angles.empty()) {
    double sum = 0;
    for (double a : angles) sum += a;
    s.mean_dihedral_deg = sum / angles.size();
    std::sort(angles.begin(), angles.end());
    s.max_dihedral_deg = angles.back();
    s.p95_dihedral_deg = angles[static_cast<std::size_t>(0.95 * (angles.size() - 1))];
  }
  return s;
}

SurfaceMetrics surface_metrics(const std::vector<Vec3>& p, const std::vector<Tri>& tris,
                               const HexCell& cell) {
  SurfaceMetrics m;
  m.volume = enclosed_volume(p, tris);
  m.bounding_volume = bounding_volume(cell);
  m.volume_ratio = m.bounding_volume != 0 ? m.volume / m.bounding_volume : 0;
  m.axes = principal_axes(p, tris);
  m.smooth = smoothness(p, tris);
  return m;
}

}  // namespace bubbles::geometry
