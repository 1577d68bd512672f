#include "flow/bubble_surface.h"

#include "geometry/exceptions.h"

namespace bubbles::flow {

void bubble_surface(const geometry::HexCell& cell, const geometry::SurfaceOptions& options,
                    geometry::SurfaceWorkspace& work, geometry::Surface& out) {
  try {
    geometry::make_surface(cell, options, work, out);
  } catch (const InvalidCell&) {
    out.depth = options.depth;
    out.positions = geometry::refined_control_positions(cell, options.depth);
    geometry::Vec3 centroid = geometry::Vec3::Zero();
    for (const geometry::Vec3& p : cell.corners) centroid += p / 8.0;
    out.kernel_point = centroid;
    out.stats = {};
    out.status = geometry::SurfaceStatus::must_break;
  }
}

}  // namespace bubbles::flow
