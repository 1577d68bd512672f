// The deepest kernel point of a bounding volume by linear programming (CGAL's exact LP solver).
// Only reached when no centroid lies in the kernel, so its cost (about a millisecond) is rare.
#include <CGAL/Gmpzf.h>
#include <CGAL/QP_functions.h>
#include <CGAL/QP_models.h>

#include "geometry/kernel_lp.h"

namespace bubbles::geometry {

bool deepest_kernel_point(const std::array<Vec3, kControlVertices>& cp,
                          const std::vector<Tri>& triangles, Vec3& out) {
  using Program = CGAL::Quadratic_program<double>;
  using Solution = CGAL::Quadratic_program_solution<CGAL::Gmpzf>;
  Vec3 lo = cp[0], hi = cp[0];
  for (const Vec3& p : cp) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Vec3 mid = 0.5 * (lo + hi);
  const double scale = (hi - lo).norm();
  if (!(scale > 0)) return false;
  // Variables x, y, z (relative to the box centre, in units of scale) and t, the clearance.
  // Constraint per triangle: n.x + t <= n.a  with n the outward unit normal.
  Program lp(CGAL::SMALLER, false, 0, false, 0);
  int row = 0;
  for (const Tri& t : triangles) {
    const Vec3 a = (cp[t[0]] - mid) / scale, b = (cp[t[1]] - mid) / scale,
               c = (cp[t[2]] - mid) / scale;
    Vec3 n = (b - a).cross(c - a);
    const double len = n.norm();
    if (!(len > 0)) continue;
    n /= len;
    lp.set_a(0, row, n.x());
    lp.set_a(1, row, n.y());
    lp.set_a(2, row, n.z());
    lp.set_a(3, row, 1.0);
    lp.set_b(row, n.dot(a));
    ++row;
  }
  lp.set_u(3, true, 1.0);  // keeps the program bounded
  lp.set_c(3, -1.0);       // maximise t
  const Solution s = CGAL::solve_linear_program(lp, CGAL::Gmpzf());
  if (!s.is_optimal()) return false;
  double v[4];
  int i = 0;
  for (auto it = s.variable_values_begin(); it != s.variable_values_end() && i < 4; ++it, ++i) {
    v[i] = CGAL::to_double(*it);
  }
  if (!(v[3] > 0)) return false;
  out = mid + scale * Vec3(v[0], v[1], v[2]);
  return true;
}

}  // namespace bubbles::geometry
