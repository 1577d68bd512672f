#pragma once
// The containment margin a bubble needs so that it is still contained after its positions are
// rounded to float32 (a float32 PLY or OFF file): SurfaceOptions::containment_margin is relative
// (a vertex ends at most 1 - margin of the way from the kernel point to the bounding volume),
// while float32 rounding is absolute (half a unit in the last place of the coordinate), so a thin,
// tiny or far-away cell needs a larger margin than the default 1e-6.
#include "geometry/hex_cell.h"
#include "geometry/surface.h"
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

/// Makes `surface` (built from `cell` with `options`) fit for a float32 file: when its status is
/// ok and float32_margin() exceeds options.containment_margin, rebuilds it with that margin.
/// Returns the margin float32 needs (0 for a surface that is not ok, which is left as it is). A
/// result above 0.1, the largest margin make_surface accepts, means that the cell cannot be
/// written as float32: the surface is then left as built and the caller must say so (write
/// float64). Throws what make_surface throws. Thread-safe for distinct `work` and `surface`.
double fit_for_float32(const HexCell& cell, const SurfaceOptions& options, SurfaceWorkspace& work,
                       Surface& surface);

/// The largest containment margin make_surface accepts (SurfaceOptions::containment_margin).
inline constexpr double kMaxContainmentMargin = 0.1;

}  // namespace bubbles::geometry
