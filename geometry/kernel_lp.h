#pragma once
// Internal: the linear program behind find_kernel_point (kept apart so CGAL stays in one .cpp).
#include <vector>

#include "geometry/topology.h"

namespace bubbles::geometry {

/// The point of the bounding volume's kernel farthest from every control plane (a Chebyshev
/// centre of the 48 half-spaces), or false when the kernel is empty.
bool deepest_kernel_point(const std::array<Vec3, kControlVertices>& control,
                          const std::vector<Tri>& triangles, Vec3& out);

}  // namespace bubbles::geometry
