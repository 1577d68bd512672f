#include "flow/lifecycle.h"

#include <cmath>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/topology.h"

namespace bubbles::flow {

using geometry::Vec3;

namespace {

// (u, v, w) bits of each VTK corner, and the corner of given bits.
constexpr std::array<std::array<int, 3>, 8> kCornerBits = {
    {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}}};
int corner_of(const std::array<int, 3>& b) {
  for (int i = 0; i < 8; ++i)
    if (kCornerBits[i] == b) return i;
  return -1;  // unreachable: every bit pattern is a corner
}

// Places a corner that is inside the obstacle. Returns false (and leaves `out` alone) when no
// outside point was found; the corner then waits for the next sweep.
bool place_outside(const Vec3& p, const Vec3& target, double clearance,
                   const geometry::Obstacle& obstacle, Vec3& out) {
  const double len = (target - p).norm();
  if (obstacle.signed_distance(target) >= clearance && len > 0) {
    // g(t) = sd(p + t (target - p)) - clearance: g(0) < 0 (p inside), g(1) >= 0. Keep the
    // outside end so the result is never closer than the clearance.
    double lo = 0, hi = 1;
    const double tol = 1e-3 * clearance / len;
    for (int i = 0; i < 200 && hi - lo > tol; ++i) {
      const double mid = 0.5 * (lo + hi);
      if (obstacle.signed_distance(p + mid * (target - p)) >= clearance)
        hi = mid;
      else
        lo = mid;
    }
    out = p + hi * (target - p);
    return true;
  }
  // The target itself is inside (or too close): slide onto the surface nearest to it, then
  // off along the normal; at a concave crease that can land inside again, so try the corner's
  // own nearest point next.
  for (const Vec3& q : {target, p}) {
    const geometry::ClosestPoint c = obstacle.closest(q);
    const Vec3 cand = c.point + clearance * c.normal;
    if (!obstacle.inside(cand)) {
      out = cand;
      return true;
    }
  }
  return false;
}

}  // namespace

double cell_size(const HexCell& cell) {
  double sum = 0;
  for (const auto& e : geometry::kHexEdges) sum += (cell.corners[e[1]] - cell.corners[e[0]]).norm();
  return sum / 12.0;
}

ErodeResult erode(HexCell& cell, const geometry::Obstacle& obstacle, const ErodeOptions& options) {
  if (!(std::isfinite(options.clearance) && options.clearance > 0))
    throw InvalidInput("erode: clearance must be finite and positive, got " +
                       std::to_string(options.clearance));
  if (options.max_iterations < 1)
    throw InvalidInput("erode: max_iterations must be at least 1, got " +
                       std::to_string(options.max_iterations));
  ErodeResult r;
  std::array<bool, 8> inside{};
  for (int i = 0; i < 8; ++i) {
    inside[i] = obstacle.inside(cell.corners[i]);
    r.still_inside += inside[i] ? 1 : 0;
  }
  if (r.still_inside == 8) {
    r.extinguished = true;
    r.valid = geometry::check_cell(cell).ok();
    return r;
  }
  if (r.still_inside == 0) {
    r.valid = geometry::check_cell(cell).ok();
    return r;
  }
  const double clearance = options.clearance * cell_size(cell);
  for (int it = 0; it < options.max_iterations && r.still_inside > 0; ++it) {
    // Jacobi sweep: targets and "outside" flags come from the state at the start of the sweep.
    const HexCell before = cell;
    const std::array<bool, 8> was_inside = inside;
    bool any = false;
    for (int i = 0; i < 8; ++i) {
      if (!was_inside[i]) continue;
      Vec3 centre = Vec3::Zero();
      int n = 0;
      for (const int j : kCornerNeighbours[i])
        if (!was_inside[j]) {
          centre += before.corners[j];
          ++n;
        }
      if (n == 0) continue;
      centre /= n;
      Vec3 placed;
      if (!place_outside(before.corners[i], centre, clearance, obstacle, placed)) continue;
      cell.corners[i] = placed;
      inside[i] = false;
      --r.still_inside;
      if (!(r.moved_mask & (1u << i))) ++r.moved;
      r.moved_mask = static_cast<std::uint8_t>(r.moved_mask | (1u << i));
      any = true;
    }
    if (any) ++r.iterations;
  }
  r.valid = geometry::check_cell(cell).ok();
  return r;
}

BreakMeasure break_measure(const HexCell& cell) {
  std::vector<Vec3> cp(geometry::kControlVertices);
  geometry::control_positions(cell.corners, cp.data());
  const geometry::ShapeAxes a =
      geometry::principal_axes(cp, geometry::surface_topology(0).levels[0].triangles);
  BreakMeasure m;
  m.size = std::sqrt(12.0) * a.extents[0];
  m.aspect_ratio = a.aspect_ratio;
  m.longest_axis = a.axes[0];
  return m;
}

bool should_break(const HexCell& cell, const BreakOptions& options) {
  const BreakMeasure m = break_measure(cell);
  return m.size > options.min_size && m.aspect_ratio > options.max_aspect_ratio;
}

int break_direction(const HexCell& cell) {
  const Vec3 axis = break_measure(cell).longest_axis;
  int best = 0;
  double best_cos = -1;
  for (int d = 0; d < 3; ++d) {
    // Sum of the 4 edges along d, each from its bit-0 to its bit-1 end.
    Vec3 e = Vec3::Zero();
    for (int i = 0; i < 8; ++i) {
      if (kCornerBits[i][d] != 0) continue;
      std::array<int, 3> b = kCornerBits[i];
      b[d] = 1;
      e += cell.corners[corner_of(b)] - cell.corners[i];
    }
    const double n = e.norm();
    const double c = n > 0 ? std::abs(e.dot(axis)) / n : 0;
    if (c > best_cos) {
      best_cos = c;
      best = d;
    }
  }
  return best;
}

std::array<HexCell, 2> break_in_half(const HexCell& cell) {
  const int d = break_direction(cell);
  std::array<HexCell, 2> halves;
  for (int i = 0; i < 8; ++i) {
    // Corner i of a half sits at parameter s in {0, 1} along d of that half, i.e. at parent
    // parameter s/2 (low half) or (1+s)/2 (high half); 1/2 is the cut edge's midpoint.
    std::array<int, 3> b0 = kCornerBits[i], b1 = kCornerBits[i];
    b0[d] = 0;
    b1[d] = 1;
    const Vec3& p0 = cell.corners[corner_of(b0)];
    const Vec3& p1 = cell.corners[corner_of(b1)];
    const Vec3 mid = 0.5 * (p0 + p1);
    const bool s = kCornerBits[i][d] != 0;
    halves[0].corners[i] = s ? mid : p0;
    halves[1].corners[i] = s ? p1 : mid;
  }
  return halves;
}

}  // namespace bubbles::flow
