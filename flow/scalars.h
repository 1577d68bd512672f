#pragma once
// Per-bubble scalars for colouring (docs/flow.md): volume, relative volume
// change V / V0 and speed.
#include "flow/field.h"
#include "geometry/hex_cell.h"

namespace bubbles::flow {

/// The bubble's volume: the signed volume of the cell's bounding volume (geometry::
/// bounding_volume, the control polyhedron), positive for a positively oriented cell.
double volume(const geometry::HexCell& cell);

/// volume(cell) / v0. Throws InvalidInput unless v0 is finite and > 0.
double relative_volume(const geometry::HexCell& cell, double v0);

/// Mean |v| over the cell's 8 corners, sampled from `field` in one batch; corners without valid
/// data are left out of the mean. Returns NaN when no corner is valid (never a silent zero).
double mean_speed(const VectorField& field, const geometry::HexCell& cell);

}  // namespace bubbles::flow
