#pragma once
// Seed cells for bubbles (docs/flow.md; paper section 4, Fig. 12): oriented boxes, cells of
// a curvilinear grid taken by (i, j, k), rakes of cubes along a line and grids of boxes filling a
// box; and the check that a
// seed lies in valid flow, whose error names the seed and the offending corner.
//
// Every seed is a HexCell in VTK_HEXAHEDRON order with positive orientation (geometry/hex_cell.h).
#include <array>
#include <string>
#include <vector>

#include "flow/field.h"
#include "flow/grid_field.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"

namespace bubbles::flow {

using geometry::HexCell;

/// A box of edge lengths `size` (along the box's own axes), centred at `centre`, its axes the
/// columns of `orientation` (a rotation: orthonormal, determinant +1).
struct BoxSeed {
  Vec3 centre = Vec3::Zero();
  Vec3 size = Vec3::Ones();
  Eigen::Matrix3d orientation = Eigen::Matrix3d::Identity();
};

/// The box as a cell: corner c at centre + orientation * ((uvw_c - 0.5) .* size), uvw_c the
/// unit-cube position of VTK corner c. Its bounding volume is size.prod(). Throws InvalidInput
/// when the centre is not finite, a size component is not finite and > 0, or the orientation is
/// not a rotation (to 1e-9; a reflection would invert the cell).
HexCell seed_box(const BoxSeed& box);

/// Cell (i, j, k) of a curvilinear grid: the cell whose lowest corner is grid point (i, j, k),
/// 0 <= i < ni - 1 and so on. The grid's corners are reordered into VTK order; on a left-handed
/// grid (negative Jacobian at the cell centre) the u direction is mirrored (VTK corners 0<->1,
/// 3<->2, 4<->5, 7<->6) so that the cell is positively oriented - the same region of space.
/// Throws InvalidInput naming (i, j, k) and the grid's dims when the index is out of range.
HexCell seed_grid_cell(const CurvilinearGridField& grid, int i, int j, int k);

/// A rake (Fig. 12): one axis-aligned cube per entry of `sizes` (its edge length), centred at
/// evenly spaced points from `start` to `end` inclusive (the midpoint when there is one size).
/// Throws InvalidInput when `sizes` is empty, a size is not finite and > 0, or an end point is
/// not finite.
std::vector<HexCell> seed_rake(const Vec3& start, const Vec3& end,
                               const std::vector<double>& sizes);

/// Default bubble edge of a grid seed relative to its tile: neighbours keep a gap of 20% of a tile.
inline constexpr double kGridSeedFill = 0.8;
/// Most bubbles one seed may make (a grid's nx ny nz, a rake's count, a cells file's cells):
/// beyond this a scene is much more likely a typo than a run that fits in memory.
inline constexpr long long kMaxSeedCells = 1000000;

/// A grid seed (docs/scenes.md): `box` cut into counts[0] x counts[1] x counts[2] equal tiles along
/// its own axes, each holding one bubble - the tile scaled by `fill` about the tile's centre, with
/// the box's orientation - so that neighbours do not touch when fill < 1. Bubble (i, j, k) is
/// element i + nx (j + ny k) (i fastest); its centre is centre + orientation * (((i + 0.5) / nx -
/// 0.5) size_x, ...). Throws InvalidInput when a count is < 1, the product is above
/// kMaxSeedCells, fill is not in (0, 1], or seed_box rejects the box. Thread-safe.
std::vector<HexCell> seed_grid(const BoxSeed& box, const std::array<int, 3>& counts, double fill);

/// Throws InvalidInput, with a message starting "seed '<name>'", when the cell cannot start a
/// bubble in `field`: it is degenerate, inverted or twisted (geometry::check_cell); a corner is
/// not valid field data (outside the domain, inside the field's own obstacle, blanked; the
/// message names the corner, its position and the reason); or, when `obstacle` is not null, a
/// corner is inside or on the obstacle (naming the corner and the obstacle). Returns normally
/// when the seed is fine. Corners are checked in order 0..7 and the first failure is reported.
void check_seed(const HexCell& cell, const VectorField& field, const geometry::Obstacle* obstacle,
                const std::string& name);

}  // namespace bubbles::flow
