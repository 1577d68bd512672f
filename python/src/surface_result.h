#pragma once
// The Python `Surface` object (bind_surface.cpp): a bubble surface with the cell it was built
// from; the Python object owns the positions (and an adaptive surface's own triangles).
#include "geometry/hex_cell.h"
#include "geometry/surface.h"

namespace bubbles::python {

struct SurfaceResult {
  geometry::Surface surface;
  geometry::HexCell cell;
};

}  // namespace bubbles::python
