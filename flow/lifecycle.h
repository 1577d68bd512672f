#pragma once
// The geometric life-cycle operations on one bubble cell: erosion against an obstacle (paper
// §3.1.1) and the break of an over-stretched bubble into two halves (§3.2). Both work on the 8
// corners only; the population bookkeeping (ids, events) is the caller's.
#include <array>
#include <cstdint>

#include "flow/field.h"
#include "geometry/hex_cell.h"
#include "geometry/obstacle.h"

namespace bubbles::flow {

using geometry::HexCell;

/// The 3 hex-edge neighbours of each corner (from kHexEdges), ascending.
inline constexpr std::array<std::array<int, 3>, 8> kCornerNeighbours = {
    {{1, 3, 4}, {0, 2, 5}, {1, 3, 6}, {0, 2, 7}, {0, 5, 7}, {1, 4, 6}, {2, 5, 7}, {3, 4, 6}}};

/// The cell's length scale for erosion clearances: the mean length of its 12 hex edges (well
/// defined even for a flattened or inverted cell, unlike a volume-based size).
double cell_size(const HexCell& cell);

struct ErodeOptions {
  /// How far outside the obstacle a moved corner is put, relative to cell_size().
  double clearance = 1e-3;
  /// Sweeps over the inside corners. Every sweep moves every inside corner that has an outside
  /// neighbour; the hex graph has diameter 3, so 3 sweeps reach every corner unless a corner's
  /// target cannot be placed outside (a pathological obstacle), which the result reports.
  int max_iterations = 8;
};

struct ErodeResult {
  int moved = 0;                ///< corners repositioned
  std::uint8_t moved_mask = 0;  ///< bit i set when corner i was repositioned
  int iterations = 0;           ///< sweeps that moved at least one corner
  int still_inside = 0;         ///< corners left inside (0 unless extinguished or pathological)
  bool extinguished = false;    ///< all 8 corners were inside: the cell is left unchanged
  bool valid = true;            ///< geometry::check_cell(cell).ok() after erosion
};

/// Erosion (§3.1.1). A corner inside the obstacle (Obstacle::inside, surface counts as inside)
/// is moved toward the centre c of its neighbours that are outside at the start of the sweep
/// (Jacobi sweeps, so the result does not depend on corner order): to the point of the segment
/// from the corner toward c where the signed distance first reaches clearance * cell_size()
/// (bisection; the point lies at distance >= clearance and within 1e-3 clearance above it of
/// the surface). When c itself is not at least that far outside, the corner goes to the
/// obstacle's closest point to c plus clearance along the outward normal there (falling back
/// to the closest point to the corner itself). Corners with no outside neighbour wait for a
/// later sweep. Untouched corners keep their exact coordinates. With all 8 corners inside the
/// cell is unchanged and `extinguished` is set; `valid` is then the input cell's validity.
/// Throws InvalidInput for a clearance that is not finite and positive or max_iterations < 1.
ErodeResult erode(HexCell& cell, const geometry::Obstacle& obstacle,
                  const ErodeOptions& options = {});

/// The bubble's shape measures used by the break rule, from the principal axes of the cell's
/// bounding volume (the 48-triangle control polyhedron, geometry::principal_axes).
struct BreakMeasure {
  /// Length along the longest principal axis: sqrt(12) * its standard deviation, which is the
  /// edge length for a box (and grows as the bubble is stretched, even in a divergence-free
  /// flow where the volume does not).
  double size = 0;
  double aspect_ratio = 1;      ///< longest / shortest principal standard deviation
  geometry::Vec3 longest_axis;  ///< unit
};
BreakMeasure break_measure(const HexCell& cell);

struct BreakOptions {
  /// A bubble breaks only when BreakMeasure::size > min_size. The default 0 lets the aspect
  /// ratio decide alone; set it to stop ever-smaller bubbles breaking again (e.g. the seed size).
  double min_size = 0;
  /// ... and BreakMeasure::aspect_ratio > max_aspect_ratio. 4 lets a 4:1 box through and breaks
  /// anything longer into halves of ratio above 2.
  double max_aspect_ratio = 4;
};

/// §3.2: true when both the size and the aspect ratio are strictly over their thresholds.
bool should_break(const HexCell& cell, const BreakOptions& options = {});

/// The hex parametric direction (0 = u: corner 0 -> 1, 1 = v: 0 -> 3, 2 = w: 0 -> 4) whose mean
/// edge vector is best aligned (largest |cosine|) with the cell's longest principal axis.
int break_direction(const HexCell& cell);

/// Cuts the cell in half across break_direction(): the 4 edges along it are cut at their
/// midpoints, which become corners shared by both halves (the "centre plane"; a plane exactly
/// when those 4 midpoints are coplanar, e.g. for a parallelepiped). halves[0] holds the
/// parametric low side (containing corner 0). Both halves are in VTK order with the parent's
/// orientation, so a valid convex parent gives positive halves. Their bounding volumes sum to
/// the parent's to rounding for any cell, planar faces or not: the control polyhedron's volume
/// equals the trilinear solid's (a face fanned around its centroid through its edge midpoints
/// has the bilinear patch's flux), and the halves are the parent's trilinear map restricted to
/// the two half parameter boxes. Tested to 1e-12 relative (observed ~1e-15).
std::array<HexCell, 2> break_in_half(const HexCell& cell);

/// Erosion against the field's own invalid region (Validity::inside_obstacle or blanked: an
/// analytic field's solid, a grid's walls or IBLANK holes), for fields without an obstacle mesh.
/// Corners whose mask bit is set are invalid; each is moved toward the centre c of its valid
/// neighbours (Jacobi sweeps as in erode()), to the valid point of the segment from c toward the
/// corner closest to the corner (bisection on the field's validity, `bisection_steps` halvings),
/// which is valid by construction. A corner whose centre c is itself invalid waits a sweep; one
/// that no sweep can place stays counted in still_inside. All 8 invalid: extinguished.
struct FieldErodeOptions {
  int bisection_steps = 30;
  int max_iterations = 8;
};
ErodeResult erode_in_field(HexCell& cell, std::uint8_t invalid_mask, const VectorField& field,
                           const FieldErodeOptions& options = {});

struct SplitOptions {
  /// New vertices stop this far (relative to cell_size()) in front of the obstacle's tangent
  /// plane.
  double clearance = 1e-2;
  /// A child whose volume is below this fraction of the parent's is dropped (eroded away).
  double min_child_fraction = 0.1;
};

/// Outcome of split_at_obstacle().
struct SplitResult {
  int children = 0;              ///< 0 (nothing kept), 1 or 2
  std::array<HexCell, 2> cells;  ///< the first `children` are valid
  int direction = -1;            ///< the parametric direction cut (0 u, 1 v, 2 w)
  double volume_ratio = 0;       ///< children's volume / parent's
};

/// Split (§3.1.2): the cell's corners are all outside `obstacle` but its bounding volume meets it.
/// For each parametric direction the cell is cut into a low and a high part; each part keeps
/// its 4 corners and gets 4 new ones on the 4 edges along the direction, where those edges meet
/// the obstacle's tangent plane (at the closest point to the kept face's centre, pushed out by
/// the clearance), shrunk further toward the kept face until the part no longer meets the
/// obstacle (exact test). When the obstacle holds one of the cell's 26 control points or its
/// centroid ("deep") both parts are kept; otherwise it only grazes the bounding volume and only
/// the larger part is kept (a trim). The direction whose kept parts conserve the most volume wins. Children
/// never meet the obstacle and are valid cells (geometry::check_cell). See docs/lifecycle.md.
SplitResult split_at_obstacle(const HexCell& cell, const geometry::Obstacle& obstacle,
                              const SplitOptions& options = {});

}  // namespace bubbles::flow
