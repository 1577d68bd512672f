// The default surface options with adaptive subdivision off, for tests of the uniform pipeline:
// its vertex order (vertex_count(depth) vertices on surface_topology(depth)'s triangles), the
// paper's counts and the properties stated per uniform vertex.
#pragma once

#include "geometry/surface.h"

namespace bubbles::testing {

inline geometry::SurfaceOptions uniform_options(int depth = geometry::SurfaceOptions{}.depth) {
  geometry::SurfaceOptions o;
  o.depth = depth;
  o.adaptive.enabled = false;
  return o;
}

}  // namespace bubbles::testing
