// Exact verification of a bubble surface against its cell's bounding volume (verify.h): the
// checks of the input, the triangle set's build, and the report. Containment is decided in
// verify_containment_cgal.cpp, self-intersection in verify_self_intersection_cgal.cpp; what makes
// them fast without changing an answer is said in verify_cgal_internal.h.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "geometry/exceptions.h"
#include "geometry/topology.h"
#include "geometry/verify.h"
#include "geometry/verify_cgal_internal.h"

namespace bubbles::geometry {
namespace verify_internal {
namespace {

using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = K::Point_3;

/// Bound on the rounding error of a 2x2 minor of coordinate differences, relative to the
/// product of the bounds of the two coordinates (about 8 units in the last place; rounded up).
constexpr double kMinorEps = 2e-15;

inline bool certainly_nonzero_minor(double v, double m1, double m2) {
  const double b = m1 * m2;
  return b >= 1e-280 && b <= 1e280 && std::abs(v) > kMinorEps * b;
}

}  // namespace

// The shared control mesh of topology.h (the bounding volume's 48 triangles).
const Tri* control_triangles() {
  return surface_topology(0).levels[0].triangles.data();
}

void TriSet::build(const double* positions, const Tri* triangles, int count, bool hierarchy) {
  pos = positions;
  tris = triangles;
  n = count;
  planes.resize(n);
  degenerate.resize(n);
  nodes.resize(n);
  for (int k = 0; k < 3; ++k) max_extent[k] = max_abs[k] = 0;
  for (int t = 0; t < n; ++t) {
    const double* a = p(tris[t][0]);
    const double* b = p(tris[t][1]);
    const double* c = p(tris[t][2]);
    Box& box = nodes[t];
    double m[3];
    for (int k = 0; k < 3; ++k) {
      box.lo[k] = std::min({a[k], b[k], c[k]});
      box.hi[k] = std::max({a[k], b[k], c[k]});
      max_extent[k] = std::max(max_extent[k], box.hi[k] - box.lo[k]);
      max_abs[k] = std::max({max_abs[k], std::abs(box.lo[k]), std::abs(box.hi[k])});
    }
    const double pqx = b[0] - a[0], pqy = b[1] - a[1], pqz = b[2] - a[2];
    const double prx = c[0] - a[0], pry = c[1] - a[1], prz = c[2] - a[2];
    m[0] = std::max(std::abs(pqx), std::abs(prx));
    m[1] = std::max(std::abs(pqy), std::abs(pry));
    m[2] = std::max(std::abs(pqz), std::abs(prz));
    Plane& pl = planes[t];
    pl.a[0] = a[0];
    pl.a[1] = a[1];
    pl.a[2] = a[2];
    pl.n[0] = pqy * prz - pqz * pry;
    pl.n[1] = pqz * prx - pqx * prz;
    pl.n[2] = pqx * pry - pqy * prx;
    const bool surely_proper = certainly_nonzero_minor(pl.n[2], m[0], m[1]) ||
                               certainly_nonzero_minor(pl.n[1], m[0], m[2]) ||
                               certainly_nonzero_minor(pl.n[0], m[1], m[2]);
    degenerate[t] =
        surely_proper
            ? 0
            : static_cast<std::uint8_t>(CGAL::collinear(
                  point<Point>(tris[t][0]), point<Point>(tris[t][1]), point<Point>(tris[t][2])));
  }
  level_begin.assign(1, 0);
  level_begin.push_back(n);
  if (hierarchy) build_hierarchy();
}

void TriSet::build_hierarchy() {
  if (has_hierarchy()) return;
  int count_k = n, begin_k = 0;
  while (count_k > 1) {
    const int next = (count_k + 3) / 4;
    const int begin_next = static_cast<int>(nodes.size());
    nodes.resize(nodes.size() + next);
    qnodes.resize(nodes.size());
    for (int i = 0; i < next; ++i) {
      Box box = nodes[begin_k + 4 * i];
      QNode& q = qnodes[begin_next + i];
      for (int j = 4 * i; j < 4 * i + 4; ++j) {
        if (j >= count_k) {
          for (int k = 0; k < 3; ++k) {
            q.lo[k][j - 4 * i] = std::numeric_limits<float>::infinity();
            q.hi[k][j - 4 * i] = -std::numeric_limits<float>::infinity();
          }
          continue;
        }
        const Box& c = nodes[begin_k + j];
        const FBox fc = to_fbox(c);
        for (int k = 0; k < 3; ++k) {
          box.lo[k] = std::min(box.lo[k], c.lo[k]);
          box.hi[k] = std::max(box.hi[k], c.hi[k]);
          q.lo[k][j - 4 * i] = fc.lo[k];
          q.hi[k][j - 4 * i] = fc.hi[k];
        }
      }
      nodes[begin_next + i] = box;
    }
    level_begin.push_back(begin_next + next);
    begin_k = begin_next;
    count_k = next;
  }
}

}  // namespace verify_internal

VerifyReport verify_surface(const std::vector<Vec3>& positions, const std::vector<Tri>& triangles,
                            const HexCell& cell, const VerifyOptions& options) {
  VerifyReport report;
  const int nv = static_cast<int>(positions.size());
  const int nt = static_cast<int>(triangles.size());
  report.vertices = nv;
  report.triangles = nt;
  for (int v = 0; v < nv; ++v) {
    if (!positions[v].allFinite()) {
      throw InvalidInput("verify_surface: vertex " + std::to_string(v) +
                         " has a non-finite coordinate");
    }
  }
  for (int i = 0; i < 8; ++i) {
    if (!cell.corners[i].allFinite()) {
      throw InvalidInput("verify_surface: cell corner " + std::to_string(i) +
                         " has a non-finite coordinate");
    }
  }
  for (int t = 0; t < nt; ++t) {
    for (int k = 0; k < 3; ++k) {
      if (triangles[t][k] < 0 || triangles[t][k] >= nv) {
        throw InvalidInput("verify_surface: triangle " + std::to_string(t) + " has vertex index " +
                           std::to_string(triangles[t][k]) + " out of range (" +
                           std::to_string(nv) + " vertices)");
      }
    }
  }
  if (nv == 0) return report;

  thread_local verify_internal::TriSet s;
  thread_local verify_internal::StarScratch star_scratch;
  s.build(positions[0].data(), triangles.data(), nt, false);
  // The star certificates first (verify_cgal_internal.h); the box hierarchy only when one fails.
  std::array<Vec3, kControlVertices> control;
  control_positions(cell.corners, control.data());
  verify_internal::Star star;
  const bool have_star =
      verify_internal::choose_centre(control[0].data(), positions[0].data(), nv, star);
  verify_internal::check_containment(s, positions, triangles, cell, have_star ? &star : nullptr,
                                     options, report);

  if (options.check_self_intersection && nt > 0) {
    if (!have_star || !verify_internal::certify_embedded(s, nv, star, star_scratch)) {
      s.build_hierarchy();
      report.self_intersecting_pairs = verify_internal::count_self_intersections(
          s, options.max_listed, &report.intersecting_pairs, false);
    }
  }
  return report;
}

std::string VerifyReport::verdict() const {
  std::ostringstream out;
  if (valid()) {
    out << "valid: contained, no self-intersection";
    return out.str();
  }
  out << "invalid: ";
  if (contained()) {
    out << "contained";
  } else {
    out << "not contained (" << vertices_outside << " of " << vertices << " vertices outside, "
        << vertices_on_boundary << " on the boundary, " << triangles_crossing << " of " << triangles
        << " triangles meeting the boundary)";
  }
  if (self_intersecting_pairs == 0) {
    out << ", no self-intersection";
  } else {
    out << ", " << self_intersecting_pairs << " self-intersecting triangle pair"
        << (self_intersecting_pairs == 1 ? "" : "s");
  }
  return out.str();
}

}  // namespace bubbles::geometry
