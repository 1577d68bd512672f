#pragma once
// The containment margin a bubble needs so that it is still contained after its positions are
// rounded to float32 (a float32 PLY or OFF file): SurfaceOptions::containment_margin is relative
// (a vertex ends at most 1 - margin of the way from the kernel point to the bounding volume),
// while float32 rounding is absolute (half a unit in the last place of the coordinate), so a thin,
// tiny or far-away cell needs a larger margin than the default 1e-6.
#include "geometry/hex_cell.h"
#include "geometry/types.h"

namespace bubbles::geometry {

/// The relative containment margin that keeps every vertex of a bubble star-shaped about
/// `kernel_point` inside the cell's bounding volume after rounding each coordinate to float32:
/// twice the largest rounding displacement (sqrt(3) * 2^-24 * the largest coordinate magnitude
/// of the cell) over the smallest distance from the kernel point to the plane of a control
/// triangle. Not capped: a result above SurfaceOptions' limit (0.1) means the cell is too small
/// or too far from the origin for float32. Throws InvalidInput when the kernel point lies on a
/// control triangle's plane. Thread-safe.
double float32_margin(const HexCell& cell, const Vec3& kernel_point);

}  // namespace bubbles::geometry
