#pragma once
// The one rule for a bubble whose cell cannot be faired, used wherever a bubble's surface is
// built (bubbles run, the viewer, the ParaView filter, Python): make_surface's own must_break
// status for a cell that is not star-shaped (its control surface, unfaired), and the same for a
// cell make_surface rejects as degenerate or inverted (advection can flatten a cell between
// life-cycle checks). The paper (§4) makes this a warning that the bubble must break, not a
// failure: the bubble is still drawn and written, and its status says so.
#include "geometry/hex_cell.h"
#include "geometry/surface.h"

namespace bubbles::flow {

/// out = make_surface(cell, options) using `work`; if that throws InvalidCell, out holds the
/// cell's refined control positions at options.depth (geometry::refined_control_positions),
/// kernel point the corner centroid, and status must_break. Throws InvalidInput for bad options.
/// Thread-safe for distinct `work` and `out`; allocates nothing once `work` and `out` are warm
/// (except on the InvalidCell path).
void bubble_surface(const geometry::HexCell& cell, const geometry::SurfaceOptions& options,
                    geometry::SurfaceWorkspace& work, geometry::Surface& out);

}  // namespace bubbles::flow
