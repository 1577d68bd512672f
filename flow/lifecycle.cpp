#include "flow/lifecycle.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/metrics.h"
#include "geometry/topology.h"

namespace bubbles::flow {

using geometry::kUnitCubeCorners;
using geometry::Vec3;

namespace {

// The corner whose (u, v, w) bits (its row of kUnitCubeCorners) are b.
int corner_of(const std::array<int, 3>& b) {
  return geometry::unit_cube_corner(b[0], b[1], b[2]);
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

// The erosion shared by erode() and erode_in_field(): Jacobi sweeps (targets and flags from the
// state at the start of each sweep, so the result does not depend on corner order) moving each
// flagged corner toward the centre of its unflagged neighbours; `place(corner, centre, out)`
// returns false to let a corner wait for a later sweep. All 8 flagged: extinguished, unchanged.
template <class Place>
ErodeResult sweep_erode(HexCell& cell, std::array<bool, 8> inside, int max_iterations,
                        const Place& place) {
  ErodeResult r;
  for (int i = 0; i < 8; ++i) r.still_inside += inside[i] ? 1 : 0;
  if (r.still_inside == 8) {
    r.extinguished = true;
    r.valid = geometry::check_cell(cell).ok();
    return r;
  }
  if (r.still_inside == 0) {
    r.valid = geometry::check_cell(cell).ok();
    return r;
  }
  for (int it = 0; it < max_iterations && r.still_inside > 0; ++it) {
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
      if (!place(before.corners[i], centre, placed)) continue;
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
  std::array<bool, 8> inside{};
  for (int i = 0; i < 8; ++i) inside[i] = obstacle.inside(cell.corners[i]);
  const double clearance = options.clearance * cell_size(cell);
  return sweep_erode(cell, inside, options.max_iterations,
                     [&](const Vec3& p, const Vec3& centre, Vec3& out) {
                       return place_outside(p, centre, clearance, obstacle, out);
                     });
}

BreakMeasure break_measure(const HexCell& cell) {
  // thread_local: the break test runs for every bubble every step; no allocation once warm.
  thread_local std::vector<Vec3> cp(geometry::kControlVertices);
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
      if (kUnitCubeCorners[i][d] != 0) continue;
      std::array<int, 3> b = kUnitCubeCorners[i];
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
    std::array<int, 3> b0 = kUnitCubeCorners[i], b1 = kUnitCubeCorners[i];
    b0[d] = 0;
    b1[d] = 1;
    const Vec3& p0 = cell.corners[corner_of(b0)];
    const Vec3& p1 = cell.corners[corner_of(b1)];
    const Vec3 mid = 0.5 * (p0 + p1);
    const bool s = kUnitCubeCorners[i][d] != 0;
    halves[0].corners[i] = s ? mid : p0;
    halves[1].corners[i] = s ? p1 : mid;
  }
  return halves;
}

namespace {

bool valid_at(const VectorField& field, const Vec3& p) {
  Vec3 v;
  Validity val;
  field.sample(&p, 1, &v, &val, nullptr);
  return val == Validity::valid;
}

// The corner of `kept` (a corner whose bit d is `side`) paired with its partner across d.
int partner(int corner, int d) {
  std::array<int, 3> b = kUnitCubeCorners[corner];
  b[d] ^= 1;
  return corner_of(b);
}

// One side's child of a split: corners with bit d == side kept, the others at parameter t[c]
// along the edge from the kept partner toward them (t in (0, 1]).
HexCell split_child(const HexCell& cell, int d, int side, const std::array<double, 8>& t) {
  HexCell child;
  for (int c = 0; c < 8; ++c) {
    if (kUnitCubeCorners[c][d] == side) {
      child.corners[c] = cell.corners[c];
    } else {
      const Vec3& k = cell.corners[partner(c, d)];
      child.corners[c] = k + t[c] * (cell.corners[c] - k);
    }
  }
  return child;
}

bool usable_child(const HexCell& child, const geometry::Obstacle& obstacle) {
  return geometry::check_cell(child).ok() && !obstacle.intersects_hex(child.corners);
}

}  // namespace

ErodeResult erode_in_field(HexCell& cell, std::uint8_t invalid_mask, const VectorField& field,
                           const FieldErodeOptions& options) {
  if (options.bisection_steps < 1 || options.max_iterations < 1)
    throw InvalidInput("erode_in_field: bisection_steps and max_iterations must be at least 1");
  std::array<bool, 8> invalid{};
  for (int i = 0; i < 8; ++i) invalid[i] = (invalid_mask >> i) & 1u;
  return sweep_erode(cell, invalid, options.max_iterations,
                     [&](const Vec3& x, const Vec3& centre, Vec3& out) {
                       if (!valid_at(field, centre)) return false;
                       // Keep the valid end: lo is always a valid parameter (0 = the centre).
                       double lo = 0, hi = 1;
                       for (int k = 0; k < options.bisection_steps; ++k) {
                         const double mid = 0.5 * (lo + hi);
                         if (valid_at(field, centre + mid * (x - centre)))
                           lo = mid;
                         else
                           hi = mid;
                       }
                       out = centre + lo * (x - centre);
                       return true;
                     });
}

SplitResult split_at_obstacle(const HexCell& cell, const geometry::Obstacle& obstacle,
                              const SplitOptions& options) {
  if (!(std::isfinite(options.clearance) && options.clearance >= 0))
    throw InvalidInput("split_at_obstacle: clearance must be finite and >= 0");
  if (!(options.min_child_fraction >= 0 && options.min_child_fraction < 1))
    throw InvalidInput("split_at_obstacle: min_child_fraction must be in [0, 1)");
  SplitResult best_trim, best_two;
  const double parent_volume = geometry::bounding_volume(cell);
  if (!(parent_volume > 0)) return best_trim;
  const double clearance = options.clearance * cell_size(cell);
  constexpr double kMinT = 1e-3;  // never collapse a child onto its kept face
  constexpr int kShrinkSteps = 12;
  // The obstacle reaches deep into the cell when it holds one of the control points (corners,
  // edge midpoints, face centres) or the centroid: then the cell splits around it into two;
  // otherwise it only grazes the bounding volume between those points and one trimmed child is
  // kept (docs/lifecycle.md).
  bool deep = false;
  {
    std::array<Vec3, geometry::kControlVertices> cp;
    geometry::control_positions(cell.corners, cp.data());
    Vec3 centre = Vec3::Zero();
    for (const Vec3& p : cell.corners) centre += p / 8.0;
    deep = obstacle.inside(centre);
    for (const Vec3& p : cp) deep = deep || obstacle.inside(p);
  }
  for (int d = 0; d < 3; ++d) {
    // t[side][c]: parameter of the new corner c of that side's child.
    std::array<std::array<double, 8>, 2> t;
    std::array<bool, 2> possible{true, true};
    for (int side = 0; side < 2; ++side) {
      t[side].fill(1.0);
      Vec3 face = Vec3::Zero();
      for (int c = 0; c < 8; ++c)
        if (kUnitCubeCorners[c][d] == side) face += 0.25 * cell.corners[c];
      if (obstacle.inside(face)) {
        possible[side] = false;
        continue;
      }
      // The tangent plane at the obstacle point nearest the kept face, moved out by the
      // clearance: the new corners go where the edges toward the other side cross it.
      const geometry::ClosestPoint cp = obstacle.closest(face);
      const Vec3 q = cp.point + clearance * cp.normal;
      for (int c = 0; c < 8; ++c) {
        if (kUnitCubeCorners[c][d] == side) continue;
        const Vec3& k = cell.corners[partner(c, d)];
        const double denom = cp.normal.dot(cell.corners[c] - k);
        const double num = cp.normal.dot(q - k);
        if (denom < 0) t[side][c] = std::clamp(num / denom, kMinT, 1.0);
        if (num >= 0) t[side][c] = kMinT;  // the kept corner is already behind the plane
      }
    }
    // One part from its edge parameters, pulled back toward its kept face until it is a valid
    // cell clear of the obstacle; its volume, or 0 when it cannot be made clear or is too small.
    auto make_part = [&](int side, std::array<double, 8> ts, HexCell& child) {
      child = split_child(cell, d, side, ts);
      bool ok = usable_child(child, obstacle);
      for (int k = 0; k < kShrinkSteps && !ok; ++k) {
        for (int c = 0; c < 8; ++c)
          if (kUnitCubeCorners[c][d] != side) ts[c] = std::max(kMinT, 0.7 * ts[c]);
        child = split_child(cell, d, side, ts);
        ok = usable_child(child, obstacle);
      }
      const double v = ok ? geometry::bounding_volume(child) : 0.0;
      return v >= options.min_child_fraction * parent_volume ? v : 0.0;
    };
    // A trim: the better single part, each part on its own.
    std::array<HexCell, 2> part;
    std::array<double, 2> vol{0, 0};
    for (int side = 0; side < 2; ++side)
      if (possible[side]) vol[side] = make_part(side, t[side], part[side]);
    const int trim_side = vol[1] > vol[0] ? 1 : 0;
    if (vol[trim_side] > best_trim.volume_ratio * parent_volume) {
      best_trim = SplitResult{};
      best_trim.direction = d;
      best_trim.children = 1;
      best_trim.cells[0] = part[trim_side];
      best_trim.volume_ratio = vol[trim_side] / parent_volume;
    }
    if (!deep || !possible[0] || !possible[1]) continue;
    // A split in two: the two parts share no volume, so on every edge their parameters add up to
    // at most 1 (scaled down together where they do not).
    for (int c = 0; c < 8; ++c) {
      if (kUnitCubeCorners[c][d] != 1) continue;  // each edge once, from its high corner
      const int lo = partner(c, d);
      // The low part's new corner on this edge is c (parameter from lo); the high part's is lo
      // (parameter from c).
      double& a = t[0][c];
      double& b = t[1][lo];
      if (a + b > 1) {
        const double scale = 1.0 / (a + b);
        a *= scale;
        b *= scale;
      }
    }
    std::array<HexCell, 2> two;
    const double v0 = make_part(0, t[0], two[0]);
    const double v1 = v0 > 0 ? make_part(1, t[1], two[1]) : 0.0;
    if (v0 > 0 && v1 > 0 && v0 + v1 > best_two.volume_ratio * parent_volume) {
      best_two = SplitResult{};
      best_two.direction = d;
      best_two.children = 2;
      best_two.cells = two;
      best_two.volume_ratio = (v0 + v1) / parent_volume;
    }
  }
  // Deep: a split in two whenever some direction gives two parts; else (or grazing) a trim.
  return best_two.children == 2 ? best_two : best_trim;
}

}  // namespace bubbles::flow
