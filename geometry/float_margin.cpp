#include "geometry/float_margin.h"

#include <algorithm>
#include <cmath>

#include "geometry/exceptions.h"
#include "geometry/surface.h"
#include "geometry/topology.h"

namespace bubbles::geometry {

double float32_margin(const HexCell& cell, const Vec3& kernel_point) {
  const std::vector<Vec3> cp = refined_control_positions(cell, 0);
  double magnitude = kernel_point.cwiseAbs().maxCoeff();
  for (const Vec3& p : cp) magnitude = std::max(magnitude, p.cwiseAbs().maxCoeff());
  // Round-to-nearest moves a coordinate by at most half a unit in the last place: 2^-24 relative.
  const double rounding = std::sqrt(3.0) * std::ldexp(magnitude, -24);
  double nearest = INFINITY;
  for (const Tri& t : surface_topology(0).levels[0].triangles) {
    const Vec3 n = (cp[t[1]] - cp[t[0]]).cross(cp[t[2]] - cp[t[0]]);
    const double len = n.norm();
    if (!(len > 0)) continue;  // a degenerate control triangle bounds nothing
    nearest = std::min(nearest, std::abs(n.dot(kernel_point - cp[t[0]])) / len);
  }
  if (!(nearest > 0)) {
    throw InvalidInput("float32_margin: the kernel point lies on the bounding volume");
  }
  return 2.0 * rounding / nearest;
}

double fit_for_float32(const HexCell& cell, const SurfaceOptions& options, SurfaceWorkspace& work,
                       Surface& surface) {
  if (surface.status != SurfaceStatus::ok) return 0;
  const double needed = float32_margin(cell, surface.kernel_point);
  if (needed > options.containment_margin && needed <= kMaxContainmentMargin) {
    SurfaceOptions wider = options;
    wider.containment_margin = needed;
    make_surface(cell, wider, work, surface);
  }
  return needed;
}

}  // namespace bubbles::geometry
