#include "flow/panel_flow.h"

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <utility>

#include "geometry/exceptions.h"

namespace bubbles::flow {

namespace {

constexpr double kInv4Pi = 0.07957747154594767;  // 1 / (4 pi)

// int_T (p - q) / |p - q|^3 dA(q) for the flat triangle T (no 1/(4 pi)). In-plane part: the
// tangential gradient integrated by the divergence theorem in the plane gives a line integral
// of 1/|p - q| along each edge, ln((ra + rb + l) / (ra + rb - l)). Normal part: the solid angle
// of T seen from p, positive on the outer side (Van Oosterom and Strackee 1983).
inline Vec3 exact_influence(const PanelPotentialFlow::Panel& P, const Vec3& p) {
  const Vec3 R0 = P.v[0] - p, R1 = P.v[1] - p, R2 = P.v[2] - p;
  const double r[3] = {R0.norm(), R1.norm(), R2.norm()};
  Vec3 out = Vec3::Zero();
  for (int k = 0; k < 3; ++k) {
    const double s = r[k] + r[(k + 1) % 3], l = P.len[k];
    // s - l -> 0 on the edge's line segment, where the velocity is log-singular: clamp so that
    // sampling there stays finite.
    const double d = std::max(s - l, 1e-12 * l);
    out += std::log((s + l) / d) * P.edge_n[k];
  }
  const double num = R0.dot(R1.cross(R2));
  const double den = r[0] * r[1] * r[2] + R0.dot(R1) * r[2] + R0.dot(R2) * r[1] + R1.dot(R2) * r[0];
  // Corners counter-clockwise seen from outside make num negative on the outer side.
  out -= 2 * std::atan2(num, den) * P.normal;
  return out;
}

inline Vec3 far_influence(const PanelPotentialFlow::Panel& P, const Vec3& p) {
  const Vec3 d = p - P.centroid;
  const double r2 = d.squaredNorm();
  return (P.area / (r2 * std::sqrt(r2))) * d;
}

inline Vec3 influence(const PanelPotentialFlow::Panel& P, const Vec3& p) {
  return (p - P.centroid).squaredNorm() > P.far2 ? far_influence(P, p) : exact_influence(P, p);
}

std::string vec_str(const Vec3& v) {
  std::ostringstream s;
  s << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

}  // namespace

PanelPotentialFlow::PanelPotentialFlow(std::shared_ptr<const geometry::Obstacle> obstacle,
                                       const Vec3& free_stream, const PanelFlowOptions& options)
    : obstacle_(std::move(obstacle)), free_stream_(free_stream), options_(options) {
  if (!obstacle_) throw InvalidInput("panel_flow: obstacle is null");
  const std::string who = "panel_flow '" + obstacle_->name() + "': ";
  if (!free_stream_.allFinite())
    throw InvalidInput(who + "free stream must be finite, got " + vec_str(free_stream_));
  if (!(options_.far_field_factor >= 2))
    throw InvalidInput(who + "far_field_factor must be >= 2, got " +
                       std::to_string(options_.far_field_factor));
  const auto& tris = obstacle_->triangles();
  if (static_cast<long long>(tris.size()) > options_.max_panels)
    throw InvalidInput(who + std::to_string(tris.size()) +
                       " panels exceed max_panels = " + std::to_string(options_.max_panels) +
                       " (the dense solve needs 8 N^2 bytes and O(N^3) time)");
  const auto& pos = obstacle_->positions();
  panels_.reserve(tris.size());
  for (const auto& t : tris) {
    Panel P;
    for (int k = 0; k < 3; ++k) P.v[k] = pos[t[k]];
    const Vec3 c = (P.v[1] - P.v[0]).cross(P.v[2] - P.v[0]);
    P.area = 0.5 * c.norm();
    P.normal = c.normalized();  // Obstacle rejects degenerate triangles, so c != 0
    P.centroid = (P.v[0] + P.v[1] + P.v[2]) / 3;
    double diam = 0;
    for (int k = 0; k < 3; ++k) {
      const Vec3 e = P.v[(k + 1) % 3] - P.v[k];
      P.len[k] = e.norm();
      P.edge_n[k] = e.cross(P.normal) / P.len[k];
      diam = std::max(diam, P.len[k]);
    }
    const double far = options_.far_field_factor * diam;
    P.far2 = far * far;  // infinity when the factor is
    panels_.push_back(P);
  }
  solve();
}

PanelPotentialFlow::PanelPotentialFlow(std::string name, std::vector<Vec3> positions,
                                       std::vector<geometry::Tri> triangles,
                                       const Vec3& free_stream, const PanelFlowOptions& options)
    : PanelPotentialFlow(std::make_shared<const geometry::Obstacle>(
                             std::move(name), std::move(positions), std::move(triangles)),
                         free_stream, options) {}

void PanelPotentialFlow::solve() {
  const auto n = static_cast<Eigen::Index>(panels_.size());
  Eigen::MatrixXd A(n, n);
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Panel& Pi = panels_[i];
    b[i] = -Pi.normal.dot(free_stream_);
    for (Eigen::Index j = 0; j < n; ++j)
      // A panel's own centroid lies in its plane, where the solid angle jumps from 2 pi to
      // -2 pi: take the outer side's limit, sigma / 2; the in-plane part is normal to n_i.
      A(i, j) = i == j ? 0.5 : kInv4Pi * Pi.normal.dot(influence(panels_[j], Pi.centroid));
  }
  sigma_.assign(panels_.size(), 0.0);
  if (n == 0) return;
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(A);
  const Eigen::VectorXd s = lu.solve(b);
  const double r = (A * s - b).lpNorm<Eigen::Infinity>();
  // PartialPivLU does not report singularity; a non-finite or large residual is the symptom.
  const double scale = std::max(b.lpNorm<Eigen::Infinity>(), 1e-300);
  if (!s.allFinite() || !(r <= 1e-6 * scale + 1e-300))
    throw InvalidInput("panel_flow '" + obstacle_->name() +
                       "': the panel system is singular (residual " + std::to_string(r) + ")");
  for (Eigen::Index j = 0; j < n; ++j) sigma_[j] = s[j];
  residual_ = r;
}

void PanelPotentialFlow::sample(const Vec3* points, std::size_t n, Vec3* velocity,
                                Validity* validity, std::int64_t* /*hints*/) const {
  // The inside test in chunks through the batch call, without allocating.
  constexpr std::size_t kChunk = 64;
  std::array<std::uint8_t, kChunk> inside;
  const Panel* panels = panels_.data();
  const double* sigma = sigma_.data();
  const std::size_t np = panels_.size();
  for (std::size_t start = 0; start < n; start += kChunk) {
    const std::size_t m = std::min(kChunk, n - start);
    obstacle_->inside(points + start, m, inside.data());
    for (std::size_t i = 0; i < m; ++i) {
      const std::size_t k = start + i;
      if (inside[i]) {
        velocity[k].setZero();
        validity[k] = Validity::inside_obstacle;
        continue;
      }
      const Vec3 p = points[k];
      Vec3 sum = Vec3::Zero();
      for (std::size_t j = 0; j < np; ++j) sum += sigma[j] * influence(panels[j], p);
      velocity[k] = free_stream_ + kInv4Pi * sum;
      validity[k] = Validity::valid;
    }
  }
}

std::string PanelPotentialFlow::describe() const {
  std::ostringstream s;
  s << "panel_flow(mesh='" << obstacle_->name() << "', panels=" << panels_.size()
    << ", U=" << vec_str(free_stream_) << ", residual=" << residual_ << ")";
  return s.str();
}

Vec3 PanelPotentialFlow::panel_velocity_exact(std::size_t j, const Vec3& p) const {
  return kInv4Pi * exact_influence(panels_.at(j), p);
}

Vec3 PanelPotentialFlow::panel_velocity_far(std::size_t j, const Vec3& p) const {
  return kInv4Pi * far_influence(panels_.at(j), p);
}

}  // namespace bubbles::flow
